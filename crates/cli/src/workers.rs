//! The worker threads chosen on the command line.

use anyhow::{Context, Result, bail};

/// A rayon pool of `--threads` workers, or one per core when absent.
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        // More threads than this only exhaust the machine: walks are CPU-bound.
        if !(1..=1024).contains(&t) {
            bail!("--threads must be from 1 to 1024, got {t}");
        }
        pool = pool.num_threads(t);
    }
    pool.build().context("cannot start the worker threads")
}
