//! Rust fitness functions in parallel without the GIL: a rayon pool of the
//! caller's size, run from a helper thread while the calling thread waits
//! with the GIL released, taking it back to call the Python callback once
//! per generation and, every 50 ms, to check for signals (Ctrl-C).
//!
//! A Python exception (from the callback, or a `KeyboardInterrupt`) stops
//! the run: every later evaluation fails at once ([`Stoppable`]), the GA
//! returns, and the exception is raised in place of the GA's error.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, mpsc};
use std::time::Duration;

use ga::Fitness;
use pyo3::exceptions::{PyRuntimeError, PyTypeError};
use pyo3::prelude::*;

use crate::errors;
use crate::ga::PyGenerationStats;

/// How often the waiting thread checks for signals.
const POLL: Duration = Duration::from_millis(50);

/// The first Python exception of a run, which stops it.
#[derive(Debug, Default)]
pub struct Stop {
    stopped: AtomicBool,
    error: Mutex<Option<PyErr>>,
}

impl Stop {
    fn fail(&self, err: PyErr) {
        if let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(err);
        }
        self.stopped.store(true, Ordering::SeqCst);
    }

    fn stopped(&self) -> bool {
        self.stopped.load(Ordering::SeqCst)
    }

    /// The exception that stopped the run, if any.
    pub fn take(&self) -> Option<PyErr> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }
}

/// A fitness that fails at once after the run was stopped.
#[derive(Debug)]
pub struct Stoppable<'a, F> {
    pub inner: &'a F,
    pub stop: &'a Stop,
}

impl<F: Fitness> Fitness for Stoppable<'_, F> {
    fn evaluate(&self, genes: &[f64], seed: u64) -> Result<f64, String> {
        if self.stop.stopped() {
            return Err("stopped by a Python exception".into());
        }
        self.inner.evaluate(genes, seed)
    }

    fn checks_kept(&self) -> bool {
        self.inner.checks_kept()
    }

    fn keep_score(&self, genes: &[f64], seed: u64) -> Result<f64, String> {
        if self.stop.stopped() {
            return Err("stopped by a Python exception".into());
        }
        self.inner.keep_score(genes, seed)
    }
}

/// The walk fitness of each of `genes` (with `keep`, their keep scores: see
/// [`ga::Fitness::keep_score`]) on a pool of `threads` threads (one per CPU when `None`), the
/// GIL released and Ctrl-C honoured; in `genes`' order.
pub fn evaluate_walks(
    py: Python<'_>,
    fitness: &nao_walk::WalkFitness,
    genes: &[Vec<f64>],
    threads: Option<usize>,
    keep: bool,
) -> PyResult<Vec<f64>> {
    let pool = pool(threads)?;
    let stop = Stop::default();
    let stoppable = Stoppable {
        inner: fitness,
        stop: &stop,
    };
    // The walk fitness ignores the evaluation seed.
    let ask = ga::Ask {
        generation: 0,
        candidates: genes
            .iter()
            .enumerate()
            .map(|(index, g)| ga::Candidate {
                index,
                genes: g.clone(),
                seed: 0,
            })
            .collect(),
        keep,
    };
    let values = supervise(py, &pool, &stop, None, |_| ga::evaluate_ask(&stoppable, &ask))?;
    if let Some(e) = stop.take() {
        return Err(e);
    }
    values.map_err(errors::ga)
}

/// The most worker threads a call may ask for.
const MAX_THREADS: usize = 1024;

/// A rayon pool of `threads` threads (rayon's default, one per CPU, when
/// `None`).
pub fn pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    let mut builder = rayon::ThreadPoolBuilder::new().thread_name(|i| format!("nao-cpg-{i}"));
    if let Some(t) = threads {
        if !(1..=MAX_THREADS).contains(&t) {
            return Err(errors::invalid(format!(
                "threads = {t} is not in [1, {MAX_THREADS}]"
            )));
        }
        builder = builder.num_threads(t);
    }
    builder
        .build()
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start the worker threads: {e}")))
}

/// Checks that `callback` is callable.
pub fn check_callback(callback: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
    match callback {
        Some(cb) if !cb.is_callable() => Err(PyTypeError::new_err(
            "callback must be a callable (GenerationStats) -> None",
        )),
        _ => Ok(()),
    }
}

/// Runs `work` inside `pool`, from a helper thread, with the GIL released.
///
/// `work` gets an observer for the GA: each generation it reports is
/// passed to `callback` on the calling thread, with the GIL, while the GA
/// waits. Signals are checked on the calling thread every [`POLL`]; a
/// pending one, or an exception of the callback, is recorded in `stop`
/// (the caller raises it).
pub fn supervise<R: Send>(
    py: Python<'_>,
    pool: &rayon::ThreadPool,
    stop: &Stop,
    callback: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&mut dyn FnMut(&ga::Progress<'_>)) -> R + Send,
) -> PyResult<R> {
    let (report, reports) = mpsc::channel::<PyGenerationStats>();
    let (ack, acks) = mpsc::channel::<()>();
    let reports = Mutex::new(reports);
    let joined = std::thread::scope(|s| {
        let worker = s.spawn(move || {
            let mut observer = move |p: &ga::Progress<'_>| {
                if report.send(PyGenerationStats::from(p.stats)).is_ok() {
                    // Wait until the callback has seen it.
                    let _ = acks.recv();
                }
            };
            pool.install(|| work(&mut observer))
        });
        loop {
            let next = py.detach(|| match reports.lock() {
                Ok(r) => r.recv_timeout(POLL),
                Err(_) => Err(mpsc::RecvTimeoutError::Disconnected),
            });
            match next {
                Ok(stats) => {
                    if let Some(cb) = callback
                        && !stop.stopped()
                        && let Err(e) = Py::new(py, stats).and_then(|s| cb.call1((s,)).map(drop))
                    {
                        stop.fail(e);
                    }
                    let _ = ack.send(());
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(e) = py.check_signals() {
                        stop.fail(e);
                    }
                }
                // The worker is done (or panicked): its sender is gone.
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
        }
        py.detach(|| worker.join())
    });
    joined.map_err(|_| PyRuntimeError::new_err("a worker thread panicked"))
}
