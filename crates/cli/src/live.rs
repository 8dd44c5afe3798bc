//! What `walk --live` and `evolve --live` share: starting the server, pacing a walk.

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use anyhow::Result;
use nao_record::LiveServer;

/// Starts the Foxglove WebSocket server on `addr` and says where to connect.
pub fn serve(addr: SocketAddr) -> Result<LiveServer> {
    let server = LiveServer::start(addr)?;
    let url = format!("ws://{}", server.local_addr());
    eprintln!("serving live on {url} (Foxglove: Open connection, Foxglove WebSocket, {url})");
    Ok(server)
}

/// Holds a walk to `speed` times real time.
#[derive(Debug)]
pub struct Pacer {
    start: Instant,
    speed: f64,
}

impl Pacer {
    /// A pace counted from now; `speed` is finite and above 0 (the parser sees to it).
    pub fn new(speed: f64) -> Self {
        Pacer {
            start: Instant::now(),
            speed,
        }
    }

    /// Sleeps until simulated time `time_s` is due.
    pub fn wait_until(&self, time_s: f64) {
        let due = Duration::from_secs_f64((time_s / self.speed).max(0.0));
        if let Some(left) = due.checked_sub(self.start.elapsed()) {
            std::thread::sleep(left);
        }
    }

    /// Wall-clock time since the pace started, s.
    pub fn elapsed_s(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
}
