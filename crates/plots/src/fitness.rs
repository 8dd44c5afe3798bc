//! Fig. 6: the genetic algorithm's progress.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::render::{self, DrawResult, Figure, Fonts, THICK, colour};
use crate::{PlotError, Result, Size};

/// Fitness statistics per generation; entry `i` of each vector belongs to generation `i`
/// (generation 0 is the initial population).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FitnessHistory {
    /// The best fitness in each generation.
    pub best: Vec<f64>,
    /// The mean fitness of each generation.
    pub mean: Vec<f64>,
    /// The standard deviation of each generation's fitness; when given, a band of
    /// `mean ± std` is shaded. Must be `>= 0`.
    pub std: Option<Vec<f64>>,
}

const PLOT: &str = "fitness_history";

impl FitnessHistory {
    fn check(&self) -> Result<()> {
        render::check_finite(PLOT, "best", &self.best)?;
        render::check_series(PLOT, "mean", &self.mean, self.best.len())?;
        if let Some(std) = &self.std {
            render::check_series(PLOT, "std", std, self.best.len())?;
            if let Some(index) = std.iter().position(|&s| s < 0.0) {
                return Err(PlotError::OutOfRange {
                    plot: PLOT,
                    series: "std".into(),
                    index,
                    value: std[index],
                    expected: ">= 0",
                });
            }
        }
        Ok(())
    }

    fn generations(&self) -> Vec<f64> {
        (0..self.best.len()).map(|g| g as f64).collect()
    }
}

/// Renders Fig. 6 (best and mean fitness per generation, optionally a `± 1 std` band) to `path`,
/// a `.png` or `.svg` file.
///
/// # Errors
/// [`PlotError`] for an unknown extension, an empty size, an empty, non-finite or mis-sized
/// series, a negative standard deviation, or a file that cannot be written.
pub fn fitness_history(data: &FitnessHistory, path: impl AsRef<Path>, size: Size) -> Result<()> {
    data.check()?;
    render::render(data, path.as_ref(), size)
}

impl Figure for FitnessHistory {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        fonts: &Fonts,
    ) -> DrawResult<DB> {
        let generations = self.generations();
        let band: Option<(Vec<f64>, Vec<f64>)> = self.std.as_ref().map(|std| {
            let upper = self.mean.iter().zip(std).map(|(m, s)| m + s).collect();
            let lower = self.mean.iter().zip(std).map(|(m, s)| m - s).collect();
            (upper, lower)
        });
        let all = self
            .best
            .iter()
            .chain(&self.mean)
            .chain(band.iter().flat_map(|(u, l)| u.iter().chain(l)));
        let y = render::padded_range(all.copied());
        let x = render::tight_range(&generations);
        let mut chart = render::chart(
            root,
            fonts,
            "Genetic algorithm",
            (x, "generation"),
            (y, "fitness"),
        )?;

        let mean_colour = colour(0);
        if let Some((upper, lower)) = &band {
            let outline: Vec<(f64, f64)> = generations
                .iter()
                .zip(upper)
                .map(|(&g, &u)| (g, u))
                .chain(generations.iter().zip(lower).rev().map(|(&g, &l)| (g, l)))
                .collect();
            let fill = mean_colour.mix(0.2).filled();
            chart
                .draw_series(std::iter::once(Polygon::new(outline, fill)))?
                .label("mean ± 1 std")
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], fill));
        }
        let mean_style = mean_colour.stroke_width(2);
        chart
            .draw_series(LineSeries::new(
                generations.iter().copied().zip(self.mean.iter().copied()),
                mean_style,
            ))?
            .label("mean")
            .legend(render::legend_line(mean_style));
        let best_style = colour(1).stroke_width(THICK);
        chart
            .draw_series(
                LineSeries::new(
                    generations.iter().copied().zip(self.best.iter().copied()),
                    best_style,
                )
                .point_size(THICK),
            )?
            .label("best")
            .legend(render::legend_line(best_style));
        render::draw_legend(&mut chart, fonts, SeriesLabelPosition::LowerRight)
    }
}
