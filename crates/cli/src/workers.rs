//! The worker threads chosen on the command line.

use anyhow::{Context, Result, bail};

/// A rayon pool of `--threads` workers, or one per core when absent.
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        if t == 0 {
            bail!("--threads must be at least 1");
        }
        pool = pool.num_threads(t);
    }
    pool.build().context("cannot start the worker threads")
}
