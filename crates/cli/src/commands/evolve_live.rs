//! `evolve --live`: each generation's fitness, and the best gait so far walking, on a Foxglove
//! WebSocket server while the search runs. The replays run on a thread of their own and only
//! while a client is subscribed, so a search nobody watches does not wait for them.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use cpg_core::CpgParams;
use ga::Search;
use nao_record::{LiveChannel, LiveServer, Outputs, Recorder};
use nao_sim::RobotModel;
use nao_walk::{WalkConfig, WalkFitness, params_from_genes, walk};
use serde_json::json;

use crate::live::Pacer;

/// The fitness topic: one message per generation, with the history so far, so that a client
/// that connects late still draws the whole curve.
const FITNESS_TOPIC: &str = "/evolve/fitness";
/// Which gait the walk topics show: one message at the start of each replay.
const REPLAY_TOPIC: &str = "/evolve/replay";

const TIME: &str =
    r#"{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}}"#;
const NUMBERS: &str = r#"{"type":"array","items":{"type":"number"}}"#;

fn fitness_schema() -> String {
    format!(
        r#"{{"$schema":"https://json-schema.org/draft/2020-12/schema","title":"nao_cpg.EvolveFitness","type":"object","description":"A generation of the genetic algorithm: its best and mean fitness, the best so far, and the history of all generations so far","properties":{{"timestamp":{TIME},"generation":{{"type":"integer"}},"generations":{{"type":"integer"}},"best":{{"type":"number"}},"mean":{{"type":"number"}},"std":{{"type":"number"}},"best_so_far":{{"type":"number"}},"evaluations":{{"type":"integer"}},"seconds":{{"type":"number"}},"history":{{"type":"object","properties":{{"generation":{NUMBERS},"best":{NUMBERS},"mean":{NUMBERS},"best_so_far":{NUMBERS}}}}}}}}}"#
    )
}

fn replay_schema() -> String {
    format!(
        r#"{{"$schema":"https://json-schema.org/draft/2020-12/schema","title":"nao_cpg.EvolveReplay","type":"object","description":"The gait the walk topics replay: the best so far after a generation","properties":{{"timestamp":{TIME},"generation":{{"type":"integer"}},"fitness":{{"type":"number"}},"params":{{"type":"object"}}}}}}"#
    )
}

fn stamp(ns: u64) -> serde_json::Value {
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

/// The best gait so far, as handed to the replay thread.
#[derive(Debug, Clone, Copy)]
struct Gait {
    generation: usize,
    fitness: f64,
    params: CpgParams,
}

#[derive(Debug, Default)]
struct Latest {
    gait: Option<Gait>,
    /// Bumped with every new gait.
    version: u64,
}

/// What the search and the replay thread share.
#[derive(Debug, Default)]
struct Shared {
    latest: Mutex<Latest>,
    wake: Condvar,
    stop: AtomicBool,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Latest> {
        // Plain data: a panic elsewhere leaves it usable.
        self.latest.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// The live side of a search: the server, its fitness topic and the replay thread.
#[derive(Debug)]
pub struct LiveEvolve {
    server: LiveServer,
    fitness: LiveChannel,
    started: Instant,
    shared: Arc<Shared>,
    replay: Option<JoinHandle<()>>,
}

impl LiveEvolve {
    /// Streams on `server`; the replays walk as `fitness` evaluates (its first course), at
    /// `speed`.
    pub fn start(server: LiveServer, speed: f64, fitness: &WalkFitness) -> Result<Self> {
        let fitness_channel =
            server.json_channel(FITNESS_TOPIC, "nao_cpg.EvolveFitness", &fitness_schema())?;
        let replay_channel =
            server.json_channel(REPLAY_TOPIC, "nao_cpg.EvolveReplay", &replay_schema())?;
        let started = Instant::now();
        let shared = Arc::new(Shared::default());
        let mut config = fitness.config.clone();
        config.sim.terrain = fitness.terrains()[0].clone();
        let replayer = Replayer {
            server: server.clone(),
            channel: replay_channel,
            shared: shared.clone(),
            model: fitness.model.clone(),
            config,
            speed,
            started,
        };
        let replay = std::thread::Builder::new()
            .name("live-replay".to_owned())
            .spawn(move || replayer.run())
            .context("cannot start the live replay thread")?;
        Ok(LiveEvolve {
            server,
            fitness: fitness_channel,
            started,
            shared,
            replay: Some(replay),
        })
    }

    /// After a generation is told: publishes its fitness and hands the best so far to the
    /// replay thread (which takes it up when its current replay ends).
    pub fn generation(&self, search: &Search) -> Result<()> {
        let (Some(p), Some(outcome)) = (search.progress(), search.outcome()) else {
            return Ok(());
        };
        let ns = self.started.elapsed().as_nanos() as u64;
        let h = &outcome.history;
        self.fitness.publish(
            ns,
            &json!({
                "timestamp": stamp(ns),
                "generation": p.stats.generation,
                "generations": p.generations,
                "best": p.stats.best,
                "mean": p.stats.mean,
                "std": p.stats.std,
                "best_so_far": p.stats.best_so_far,
                "evaluations": p.stats.evaluations,
                "seconds": p.stats.seconds,
                "history": {
                    "generation": h.iter().map(|s| s.generation).collect::<Vec<_>>(),
                    "best": h.iter().map(|s| s.best).collect::<Vec<_>>(),
                    "mean": h.iter().map(|s| s.mean).collect::<Vec<_>>(),
                    "best_so_far": h.iter().map(|s| s.best_so_far).collect::<Vec<_>>(),
                },
            }),
        )?;
        let params = params_from_genes(&p.best.genes).map_err(anyhow::Error::msg)?;
        let mut latest = self.shared.lock();
        latest.gait = Some(Gait {
            generation: p.stats.generation,
            fitness: p.best.fitness,
            params,
        });
        latest.version += 1;
        drop(latest);
        self.shared.wake.notify_all();
        Ok(())
    }
}

impl Drop for LiveEvolve {
    /// Ends the replay (its walk finishes unpaced and unrecorded), then the server.
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Release);
        self.shared.wake.notify_all();
        if let Some(replay) = self.replay.take() {
            let _ = replay.join();
        }
        self.server.stop();
    }
}

/// The replay thread's side.
struct Replayer {
    server: LiveServer,
    channel: LiveChannel,
    shared: Arc<Shared>,
    model: RobotModel,
    config: WalkConfig,
    speed: f64,
    started: Instant,
}

impl Replayer {
    fn stopping(&self) -> bool {
        self.shared.stop.load(Ordering::Acquire)
    }

    /// Replays the newest gait again and again while someone is subscribed.
    fn run(self) {
        let mut seen = 0;
        let mut gait = None;
        // Where the last replay's clock ended: the next starts after it.
        let mut clock_ns = 0u64;
        loop {
            {
                let mut latest = self.shared.lock();
                loop {
                    if self.stopping() {
                        return;
                    }
                    if latest.version != seen {
                        seen = latest.version;
                        gait = latest.gait;
                    }
                    if gait.is_some() && self.server.has_subscribers() {
                        break;
                    }
                    // Polled: a client's subscription does not wake this thread.
                    latest = self
                        .shared
                        .wake
                        .wait_timeout(latest, Duration::from_millis(200))
                        .unwrap_or_else(PoisonError::into_inner)
                        .0;
                }
            }
            let Some(g) = gait else { continue };
            let offset = clock_ns.max(self.started.elapsed().as_nanos() as u64);
            match self.replay(g, offset) {
                Ok(end_ns) => clock_ns = end_ns,
                Err(e) => {
                    eprintln!("live replay stopped: {e:#}");
                    return;
                }
            }
            // A pause between replays, so that a restart shows as one.
            std::thread::sleep(Duration::from_millis(500));
        }
    }

    /// One walk of `g` on the live server from `offset_ns`; returns where its clock ended.
    fn replay(&self, g: Gait, offset_ns: u64) -> Result<u64> {
        self.channel.publish(
            offset_ns,
            &json!({
                "timestamp": stamp(offset_ns),
                "generation": g.generation,
                "fitness": g.fitness,
                "params": g.params,
            }),
        )?;
        let mut recorder = Recorder::starting_at(
            Outputs::live(&self.server),
            &self.model,
            &self.config.sim,
            offset_ns,
        )?;
        let pacer = Pacer::new(self.speed);
        let mut error = None;
        let mut end_s = 0.0;
        walk(&self.model, g.params, &self.config, &mut |step| {
            if error.is_some() || self.stopping() {
                return;
            }
            end_s = step.time_s;
            error = recorder.record(step).err();
            pacer.wait_until(step.time_s);
        })?;
        if let Some(e) = error {
            return Err(e.into());
        }
        recorder.finish()?;
        Ok(offset_ns + (end_s * 1e9) as u64 + 1)
    }
}
