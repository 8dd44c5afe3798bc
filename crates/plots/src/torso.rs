//! A top view of the torso's path over an obstacle course.

use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::render::{self, DrawResult, Figure, Fonts, THICK, colour, points};
use crate::{PlotError, Result, Size};

/// One obstacle seen from above: a rectangle `width` (along x) by `length` (along y).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Obstacle {
    /// Centre along the walking direction, m.
    pub x: f64,
    /// Centre across the walking direction, m (positive to the left).
    pub y: f64,
    /// Extent along x, m; `> 0`.
    pub width: f64,
    /// Extent along y, m; `> 0`.
    pub length: f64,
    /// Text written beside the rectangle, e.g. its shape (`"round"`, `"triangular"`).
    pub label: String,
}

/// The torso's ground-plane path and the obstacles it walked over.
///
/// `x` and `y` have one sample each per instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TorsoPath {
    /// Torso position along the walking direction, m.
    pub x: Vec<f64>,
    /// Torso position across the walking direction, m (positive to the left).
    pub y: Vec<f64>,
    /// The obstacles, possibly none.
    pub obstacles: Vec<Obstacle>,
}

const PLOT: &str = "torso_path";

impl TorsoPath {
    fn check(&self) -> Result<()> {
        render::check_finite(PLOT, "x", &self.x)?;
        render::check_series(PLOT, "y", &self.y, self.x.len())?;
        for (index, o) in self.obstacles.iter().enumerate() {
            for (field, value) in [
                ("x", o.x),
                ("y", o.y),
                ("width", o.width),
                ("length", o.length),
            ] {
                let series = format!("obstacles[{index}].{field}");
                if !value.is_finite() {
                    return Err(PlotError::NonFinite {
                        plot: PLOT,
                        series,
                        index,
                        value,
                    });
                }
                if matches!(field, "width" | "length") && value <= 0.0 {
                    return Err(PlotError::OutOfRange {
                        plot: PLOT,
                        series,
                        index,
                        value,
                        expected: "> 0",
                    });
                }
            }
        }
        Ok(())
    }

    /// The corners of each obstacle, `[(x0, y0), (x1, y1)]`.
    fn rectangles(&self) -> impl Iterator<Item = ([(f64, f64); 2], &Obstacle)> + '_ {
        self.obstacles.iter().map(|o| {
            let (hx, hy) = (0.5 * o.width, 0.5 * o.length);
            ([(o.x - hx, o.y - hy), (o.x + hx, o.y + hy)], o)
        })
    }
}

/// Renders a top view (x forward to the right, y left upwards, one scale on both axes) of the
/// torso path over the obstacles to `path`, a `.png` or `.svg` file.
///
/// # Errors
/// [`PlotError`] for an unknown extension, an empty size, an empty, non-finite or mis-sized path,
/// an obstacle with a non-finite field or no extent, or a file that cannot be written.
pub fn torso_path(data: &TorsoPath, path: impl AsRef<Path>, size: Size) -> Result<()> {
    data.check()?;
    render::render(data, path.as_ref(), size)
}

/// Widens one of the two ranges so that a metre spans as many pixels along x as along y.
fn equal_scale(x: Range<f64>, y: Range<f64>, (w, h): (u32, u32)) -> (Range<f64>, Range<f64>) {
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let per_px = ((x.end - x.start) / w).max((y.end - y.start) / h);
    let widen = |r: Range<f64>, px: f64| {
        let (mid, half) = (0.5 * (r.start + r.end), 0.5 * per_px * px);
        (mid - half)..(mid + half)
    };
    (widen(x, w), widen(y, h))
}

impl Figure for TorsoPath {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        fonts: &Fonts,
    ) -> DrawResult<DB> {
        let xs = self
            .x
            .iter()
            .copied()
            .chain(self.rectangles().flat_map(|(r, _)| [r[0].0, r[1].0]));
        let ys = self
            .y
            .iter()
            .copied()
            .chain(self.rectangles().flat_map(|(r, _)| [r[0].1, r[1].1]));
        let (x, y) = (render::padded_range(xs), render::padded_range(ys));

        let title = "Torso path, top view";
        let area = root.titled(title, Fonts::at(fonts.caption))?;
        // The plotting area is the titled area less the margins and the axis label areas.
        let (w, h) = area.dim_in_pixel();
        let plot_px = (
            w.saturating_sub(2 * fonts.margin + fonts.y_area),
            h.saturating_sub(2 * fonts.margin + fonts.x_area),
        );
        let (x, y) = equal_scale(x, y, plot_px);
        let mut chart = render::chart(&area, fonts, "", (x, "x forward [m]"), (y, "y left [m]"))?;

        let fill = RGBColor(150, 110, 70);
        let label_style =
            TextStyle::from(Fonts::at(fonts.tick)).pos(Pos::new(HPos::Center, VPos::Bottom));
        let mut first = true;
        for (corners, obstacle) in self.rectangles() {
            let drawn = chart.draw_series([
                Rectangle::new(corners, fill.mix(0.35).filled()),
                Rectangle::new(corners, fill.stroke_width(1)),
            ])?;
            if first {
                drawn.label("obstacle").legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 20, y + 5)], fill.mix(0.35).filled())
                });
                first = false;
            }
            let top = (obstacle.x, corners[1].1);
            chart.draw_series(std::iter::once(Text::new(
                obstacle.label.clone(),
                top,
                label_style.clone(),
            )))?;
        }

        let style = colour(0).stroke_width(THICK);
        chart
            .draw_series(LineSeries::new(points(&self.x, &self.y), style))?
            .label("torso")
            .legend(render::legend_line(style));
        let start = (self.x[0], self.y[0]);
        let end = (self.x[self.x.len() - 1], self.y[self.y.len() - 1]);
        let marker = 2 * THICK + 1;
        chart
            .draw_series(std::iter::once(Circle::new(
                start,
                marker,
                colour(2).filled(),
            )))?
            .label("start")
            .legend(move |(x, y)| Circle::new((x + 10, y), marker, colour(2).filled()));
        chart
            .draw_series(std::iter::once(Cross::new(
                end,
                marker,
                colour(1).stroke_width(2),
            )))?
            .label("end")
            .legend(move |(x, y)| Cross::new((x + 10, y), marker, colour(1).stroke_width(2)));
        render::draw_legend(&mut chart, fonts, SeriesLabelPosition::UpperLeft)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_scale_gives_both_axes_one_metre_per_pixel_ratio() {
        let (x, y) = equal_scale(0.0..4.0, -0.5..0.5, (800, 400));
        assert!(((x.end - x.start) / 800.0 - (y.end - y.start) / 400.0).abs() < 1e-12);
        assert_eq!(x, 0.0..4.0);
        assert!((y.start + 1.0).abs() < 1e-12 && (y.end - 1.0).abs() < 1e-12);
    }
}
