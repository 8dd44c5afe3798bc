//! A small CSV writer to a file or standard output, and the sampling loop
//! shared by the commands that write time series.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use anyhow::{Context, Result, bail};
use cpg_core::TimeStep;

use crate::args::CsvOut;

/// Opens `path` for writing, `-` meaning standard output.
pub fn open(path: &Path) -> Result<Box<dyn Write>> {
    if path.as_os_str() == "-" {
        return Ok(Box::new(BufWriter::new(io::stdout().lock())));
    }
    let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    Ok(Box::new(BufWriter::new(file)))
}

/// Validates the duration and step; returns the step and the step count.
pub fn steps(out: &CsvOut) -> Result<(TimeStep, u64)> {
    let dt = TimeStep::new(out.dt).context("invalid --dt")?;
    if !(out.seconds.is_finite() && out.seconds >= 0.0) {
        bail!(
            "--seconds must be a non-negative number of seconds, got {}",
            out.seconds
        );
    }
    let n = (out.seconds / f64::from(out.dt)).round();
    if n > 1e9 {
        bail!(
            "--seconds {} at --dt {} is more than 10^9 steps",
            out.seconds,
            out.dt
        );
    }
    Ok((dt, n as u64))
}

/// Writes one row of numbers, comma-separated.
pub fn row(w: &mut dyn Write, t: f64, values: impl IntoIterator<Item = f32>) -> io::Result<()> {
    write!(w, "{t:.6}")?;
    for v in values {
        write!(w, ",{v}")?;
    }
    writeln!(w)
}
