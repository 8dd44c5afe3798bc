//! Fig. 2: the state and output of one Matsuoka oscillator over time.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::render::{self, DrawResult, Figure, Fonts, THICK, THIN, colour, points};
use crate::{Result, Size};

/// One oscillator's trajectory, sampled at the instants in `time`.
///
/// Every series has one sample per entry of `time`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OscillatorTrace {
    /// Sample instants, s.
    pub time: Vec<f64>,
    /// Membrane potential of the extensor neuron, `u1`.
    pub u1: Vec<f64>,
    /// Self-inhibition (adaptation) of the extensor neuron, `v1`.
    pub v1: Vec<f64>,
    /// Membrane potential of the flexor neuron, `u2`.
    pub u2: Vec<f64>,
    /// Self-inhibition (adaptation) of the flexor neuron, `v2`.
    pub v2: Vec<f64>,
    /// The oscillator's output `o`, drawn thick.
    pub output: Vec<f64>,
}

const PLOT: &str = "oscillator";

impl OscillatorTrace {
    fn series(&self) -> [(&'static str, &[f64]); 5] {
        [
            ("u1", &self.u1),
            ("v1", &self.v1),
            ("u2", &self.u2),
            ("v2", &self.v2),
            ("o", &self.output),
        ]
    }

    fn check(&self) -> Result<()> {
        render::check_finite(PLOT, "time", &self.time)?;
        for (name, values) in self.series() {
            render::check_series(PLOT, name, values, self.time.len())?;
        }
        Ok(())
    }
}

/// Renders Fig. 2 (the oscillator's states `u1, v1, u2, v2` thin and its output `o` thick, against
/// time) to `path`, a `.png` or `.svg` file.
///
/// # Errors
/// [`PlotError`](crate::PlotError) for an unknown extension, an empty size, an empty, non-finite or
/// mis-sized series, or a file that cannot be written.
pub fn oscillator(data: &OscillatorTrace, path: impl AsRef<Path>, size: Size) -> Result<()> {
    data.check()?;
    render::render(data, path.as_ref(), size)
}

impl Figure for OscillatorTrace {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        fonts: &Fonts,
    ) -> DrawResult<DB> {
        let x = render::tight_range(&self.time);
        let y = render::padded_range(
            self.series()
                .into_iter()
                .flat_map(|(_, v)| v.iter().copied()),
        );
        let mut chart = render::chart(
            root,
            fonts,
            "Matsuoka oscillator",
            (x, "time t [s]"),
            (y, "state and output"),
        )?;
        for (i, (name, values)) in self.series().into_iter().enumerate() {
            let width = if name == "o" { THICK } else { THIN };
            let style = colour(i).stroke_width(width);
            chart
                .draw_series(LineSeries::new(points(&self.time, values), style))?
                .label(name)
                .legend(render::legend_line(style));
        }
        render::draw_legend(&mut chart, fonts, SeriesLabelPosition::UpperRight)
    }
}
