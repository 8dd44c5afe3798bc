//! The CPG network's joint targets, one panel per joint group.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::render::{self, DrawResult, Figure, Fonts, THIN, colour, points};
use crate::{PlotError, Result, Series, Size};

/// Joint targets against time, in three groups drawn as stacked panels (top to bottom:
/// legs in the sagittal plane, legs in the coronal plane, arms).
///
/// Each series is `(joint name, targets)` with one target, rad, per entry of `time`. An empty
/// group is left out of the figure; at least one group must hold a series.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointTargets {
    /// Sample instants, s.
    pub time: Vec<f64>,
    /// Hip, knee and ankle pitch targets, e.g. `("LHipPitch", ..)`.
    pub legs_sagittal: Vec<Series>,
    /// Hip and ankle roll targets.
    pub legs_coronal: Vec<Series>,
    /// Shoulder pitch targets.
    pub arms: Vec<Series>,
}

const PLOT: &str = "joint_targets";

impl JointTargets {
    fn groups(&self) -> [(&'static str, &[Series]); 3] {
        [
            ("Legs, sagittal plane", &self.legs_sagittal),
            ("Legs, coronal plane", &self.legs_coronal),
            ("Arms", &self.arms),
        ]
    }

    fn check(&self) -> Result<()> {
        render::check_finite(PLOT, "time", &self.time)?;
        let mut any = false;
        for (_, group) in self.groups() {
            for (name, values) in group {
                render::check_series(PLOT, name, values, self.time.len())?;
                any = true;
            }
        }
        if any {
            Ok(())
        } else {
            Err(PlotError::EmptyData {
                plot: PLOT,
                series: "legs_sagittal, legs_coronal, arms".into(),
            })
        }
    }
}

/// Renders the joint targets as stacked panels to `path`, a `.png` or `.svg` file.
///
/// # Errors
/// [`PlotError`] for an unknown extension, an empty size, no series at all, an empty, non-finite
/// or mis-sized series, or a file that cannot be written.
pub fn joint_targets(data: &JointTargets, path: impl AsRef<Path>, size: Size) -> Result<()> {
    data.check()?;
    render::render(data, path.as_ref(), size)
}

impl Figure for JointTargets {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        fonts: &Fonts,
    ) -> DrawResult<DB> {
        let groups: Vec<_> = self
            .groups()
            .into_iter()
            .filter(|(_, g)| !g.is_empty())
            .collect();
        let panels = root.split_evenly((groups.len(), 1));
        let x = render::tight_range(&self.time);
        let mut colour_index = 0;
        for ((title, group), panel) in groups.into_iter().zip(&panels) {
            let y = render::padded_range(group.iter().flat_map(|(_, v)| v.iter().copied()));
            let mut chart = render::chart(
                panel,
                fonts,
                title,
                (x.clone(), "time t [s]"),
                (y, "target [rad]"),
            )?;
            for (name, values) in group {
                let style = colour(colour_index).stroke_width(THIN + 1);
                colour_index += 1;
                chart
                    .draw_series(LineSeries::new(points(&self.time, values), style))?
                    .label(name.as_str())
                    .legend(render::legend_line(style));
            }
            render::draw_legend(&mut chart, fonts, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    }
}
