//! A small CSV writer to a file or standard output, the sampling loop shared by the commands
//! that write time series, and the thinning of a series for its plot.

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

/// The CSV given by `--csv`, if any, opened.
pub fn open_optional(out: &CsvOut) -> Result<Option<Box<dyn Write>>> {
    out.csv.as_deref().map(open).transpose()
}

/// Checks, before any work, that the folder of the plot file given by `--plot` exists.
pub fn check_plot_path(out: &CsvOut) -> Result<()> {
    if let Some(path) = &out.plot {
        let folder = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if !folder.is_dir() {
            bail!(
                "cannot create {}: there is no folder {}",
                path.display(),
                folder.display()
            );
        }
    }
    Ok(())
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

/// The most samples a plot is drawn from; a longer series is thinned to every k-th sample.
pub const PLOT_POINTS: u64 = 4000;

/// Which of the samples `0..=n` a plot keeps: every `stride`-th, and the last.
#[derive(Debug, Clone, Copy)]
pub struct Thinning {
    stride: u64,
    last: u64,
}

impl Thinning {
    /// For samples `0..=n`.
    pub fn new(n: u64) -> Self {
        Thinning {
            stride: n.div_ceil(PLOT_POINTS).max(1),
            last: n,
        }
    }

    /// Whether sample `i` is plotted.
    pub fn keeps(&self, i: u64) -> bool {
        i.is_multiple_of(self.stride) || i == self.last
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_at_most_plot_points_and_the_ends() {
        for n in [0, 1, 10, 3999, 4000, 4001, 10_000, 123_457] {
            let t = Thinning::new(n);
            let kept: Vec<u64> = (0..=n).filter(|&i| t.keeps(i)).collect();
            assert!(kept.len() as u64 <= PLOT_POINTS + 2, "{n}: {}", kept.len());
            assert_eq!(kept.first(), Some(&0));
            assert_eq!(kept.last(), Some(&n));
            if n <= PLOT_POINTS {
                assert_eq!(kept.len() as u64, n + 1);
            }
        }
    }
}
