//! Fig. 7: phase resetting of the pacemaker oscillator.

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::render::{self, Chart, DrawResult, Figure, Fonts, THICK, colour, points};
use crate::{Result, Size};

/// The pacemaker's output and the foot forces over time, with the instants at which the phase
/// resetting mechanism held the pacemaker and released it.
///
/// `pacemaker`, `left_force` and `right_force` have one sample per entry of `time`;
/// `hold_starts` and `releases` are instants in s, possibly empty, drawn as vertical markers
/// across both panels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PhaseReset {
    /// Sample instants, s.
    pub time: Vec<f64>,
    /// The pacemaker oscillator's output `o`.
    pub pacemaker: Vec<f64>,
    /// Vertical force under the left sole, N.
    pub left_force: Vec<f64>,
    /// Vertical force under the right sole, N.
    pub right_force: Vec<f64>,
    /// Instants, s, at which a reset began: a hold of the pacemaker, or a
    /// jump of the network (which has no release). Labelled "reset instant".
    pub hold_starts: Vec<f64>,
    /// Instants, s, at which the pacemaker was released.
    pub releases: Vec<f64>,
}

const PLOT: &str = "phase_reset";

impl PhaseReset {
    fn check(&self) -> Result<()> {
        render::check_finite(PLOT, "time", &self.time)?;
        let n = self.time.len();
        render::check_series(PLOT, "pacemaker", &self.pacemaker, n)?;
        render::check_series(PLOT, "left_force", &self.left_force, n)?;
        render::check_series(PLOT, "right_force", &self.right_force, n)?;
        for (name, instants) in [
            ("hold_starts", &self.hold_starts),
            ("releases", &self.releases),
        ] {
            if !instants.is_empty() {
                render::check_finite(PLOT, name, instants)?;
            }
        }
        Ok(())
    }
}

/// Renders Fig. 7 (the pacemaker output above, the left and right foot forces below, reset
/// instants as vertical markers, with a legend) to `path`, a `.png` or `.svg` file.
///
/// # Errors
/// [`PlotError`](crate::PlotError) for an unknown extension, an empty size, an empty, non-finite
/// or mis-sized series, a non-finite reset instant, or a file that cannot be written.
pub fn phase_reset(data: &PhaseReset, path: impl AsRef<Path>, size: Size) -> Result<()> {
    data.check()?;
    render::render(data, path.as_ref(), size)
}

const HOLD: RGBColor = RGBColor(200, 30, 30);
const RELEASE: RGBColor = RGBColor(0, 140, 60);

impl PhaseReset {
    fn draw_markers<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut Chart<'a, DB>,
    ) -> DrawResult<DB> {
        let y = chart.y_range();
        for (instants, colour, label) in [
            (&self.hold_starts, HOLD, "reset instant"),
            (&self.releases, RELEASE, "release"),
        ] {
            if instants.is_empty() {
                continue;
            }
            let style = colour.stroke_width(2);
            chart
                .draw_series(
                    instants.iter().map(|&t| {
                        DashedPathElement::new(vec![(t, y.start), (t, y.end)], 6, 4, style)
                    }),
                )?
                .label(label)
                .legend(render::legend_line(style));
        }
        Ok(())
    }
}

impl Figure for PhaseReset {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        fonts: &Fonts,
    ) -> DrawResult<DB> {
        let panels = root.split_evenly((2, 1));
        let mut x = render::tight_range(&self.time);
        for &t in self.hold_starts.iter().chain(&self.releases) {
            x.start = x.start.min(t);
            x.end = x.end.max(t);
        }

        let y = render::padded_range(self.pacemaker.iter().copied());
        let mut top = render::chart(
            &panels[0],
            fonts,
            "Phase resetting of the pacemaker",
            (x.clone(), "time t [s]"),
            (y, "pacemaker output o"),
        )?;
        let style = colour(0).stroke_width(THICK);
        top.draw_series(LineSeries::new(points(&self.time, &self.pacemaker), style))?
            .label("pacemaker o")
            .legend(render::legend_line(style));
        self.draw_markers(&mut top)?;
        render::draw_legend(&mut top, fonts, SeriesLabelPosition::UpperRight)?;

        let forces = self.left_force.iter().chain(&self.right_force).copied();
        let y = render::padded_range(forces.chain(std::iter::once(0.0)));
        let mut bottom = render::chart(
            &panels[1],
            fonts,
            "Foot forces",
            (x, "time t [s]"),
            (y, "force [N]"),
        )?;
        for (i, (label, values)) in [
            ("left foot", &self.left_force),
            ("right foot", &self.right_force),
        ]
        .into_iter()
        .enumerate()
        {
            let style = colour(i + 1).stroke_width(2);
            bottom
                .draw_series(LineSeries::new(points(&self.time, values), style))?
                .label(label)
                .legend(render::legend_line(style));
        }
        self.draw_markers(&mut bottom)?;
        render::draw_legend(&mut bottom, fonts, SeriesLabelPosition::UpperRight)
    }
}
