//! The emulator: QEMU's mps2-an386 with the image, its UART on a local TCP socket, its output
//! kept for error messages, killed when dropped.

use std::io::{ErrorKind, Read};
use std::net::{TcpListener, TcpStream};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::{Duration, Instant};

use super::{FirmwareError, FirmwareOptions};

/// A QEMU process, killed on drop, and the tail of what it printed.
#[derive(Debug)]
pub(super) struct Qemu {
    child: Child,
    output: Arc<Mutex<Vec<u8>>>,
}

/// Keeps at most this much of QEMU's output for error messages.
const OUTPUT_TAIL: usize = 2048;

impl Qemu {
    pub(super) fn spawn(options: &FirmwareOptions, port: u16) -> Result<Self, FirmwareError> {
        let mut child = Command::new(&options.qemu)
            .args(["-cpu", "cortex-m4", "-machine", "mps2-an386"])
            .args(["-display", "none", "-monitor", "none"])
            // Each instruction advances the emulated clock 1 ns: the firmware's timer counts
            // instructions, and runs are deterministic.
            .args(["-icount", "shift=0"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .arg("-serial")
            .arg(format!("tcp:127.0.0.1:{port},nodelay=on"))
            .args(&options.qemu_args)
            .arg("-kernel")
            .arg(&options.elf)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|source| FirmwareError::Spawn {
                qemu: options.qemu.clone(),
                source,
            })?;
        let output = Arc::new(Mutex::new(Vec::new()));
        for pipe in [
            child
                .stdout
                .take()
                .map(|p| Box::new(p) as Box<dyn Read + Send>),
            child
                .stderr
                .take()
                .map(|p| Box::new(p) as Box<dyn Read + Send>),
        ]
        .into_iter()
        .flatten()
        {
            let output = Arc::clone(&output);
            thread::spawn(move || collect(pipe, &output));
        }
        Ok(Self { child, output })
    }

    /// QEMU's exit, if it has exited (waiting up to `grace` for it).
    pub(super) fn exited(&mut self, when: &str, grace: Duration) -> Option<FirmwareError> {
        let deadline = Instant::now() + grace;
        loop {
            if let Ok(Some(status)) = self.child.try_wait() {
                // The pipes' readers may still be copying its last words.
                thread::sleep(Duration::from_millis(20));
                let output = self.output.lock().map(|o| o.clone()).unwrap_or_default();
                let output = String::from_utf8_lossy(&output).trim().to_string();
                return Some(FirmwareError::Exited {
                    status: status.to_string(),
                    when: when.to_string(),
                    output: if output.is_empty() {
                        String::new()
                    } else {
                        format!(": {output}")
                    },
                });
            }
            if Instant::now() >= deadline {
                return None;
            }
            thread::sleep(Duration::from_millis(10));
        }
    }
}

impl Drop for Qemu {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn collect(mut pipe: Box<dyn Read + Send>, output: &Mutex<Vec<u8>>) {
    let mut buf = [0u8; 512];
    while let Ok(n) = pipe.read(&mut buf) {
        if n == 0 {
            break;
        }
        if let Ok(mut out) = output.lock() {
            out.extend_from_slice(&buf[..n]);
            let excess = out.len().saturating_sub(OUTPUT_TAIL);
            out.drain(..excess);
        }
    }
}

/// Waits for QEMU to connect to the board's UART.
pub(super) fn accept(
    listener: &TcpListener,
    qemu: &mut Qemu,
    timeout: Duration,
) -> Result<TcpStream, FirmwareError> {
    listener.set_nonblocking(true)?;
    let deadline = Instant::now() + timeout;
    loop {
        match listener.accept() {
            Ok((stream, _)) => {
                stream.set_nonblocking(false)?;
                return Ok(stream);
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => {}
            Err(e) => return Err(e.into()),
        }
        if let Some(exit) = qemu.exited("before connecting to the serial link", Duration::ZERO) {
            return Err(exit);
        }
        if Instant::now() >= deadline {
            return Err(FirmwareError::Timeout {
                when: "connecting to the serial link".into(),
                timeout_ms: timeout.as_millis(),
            });
        }
        thread::sleep(Duration::from_millis(5));
    }
}
