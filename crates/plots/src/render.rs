//! What every figure shares: picking the backend from the path, the font, input checks, axis
//! ranges and styles.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::{PlotError, Result, Size};

/// The family name the embedded font is registered under, and the only one the figures use.
pub(crate) const FONT: &str = "sans-serif";

/// What a figure's drawing code returns: plotters' error for the backend in use.
pub(crate) type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that has passed its input checks and can draw itself on any backend.
pub(crate) trait Figure {
    /// Draws the whole figure on `root`, which is already filled white.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        fonts: &Fonts,
    ) -> DrawResult<DB>;
}

/// Output formats, chosen by the path's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Png,
    Svg,
}

fn format_of(path: &Path) -> Result<Format> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        _ => Err(PlotError::UnknownExtension {
            path: path.to_path_buf(),
        }),
    }
}

/// Registers the embedded Noto Sans once per process.
fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| register_font(FONT, FontStyle::Normal, ttf_noto_sans::REGULAR).is_ok());
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Checks the format and the size, then draws `figure` to `path`.
pub(crate) fn render(figure: &impl Figure, path: &Path, size: Size) -> Result<()> {
    let format = format_of(path)?;
    if size.width == 0 || size.height == 0 {
        return Err(PlotError::EmptySize {
            width: size.width,
            height: size.height,
        });
    }
    ensure_font()?;
    let fonts = Fonts::for_size(size);
    let dims = (size.width, size.height);
    let io_error = |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    };
    match format {
        Format::Png => {
            // Drawn into memory and encoded here rather than by the bitmap backend: its encoder
            // compresses little (a figure comes out about five times larger) and reports a
            // failed write as a string, where this gives the caller the typed io error.
            let mut pixels = vec![0u8; size.width as usize * size.height as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut pixels, dims).into_drawing_area();
                draw_on(figure, &root, &fonts)?;
            }
            write_png(path, size, &pixels)?;
        }
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, dims).into_drawing_area();
                draw_on(figure, &root, &fonts)?;
            }
            std::fs::write(path, svg).map_err(io_error)?;
        }
    }
    Ok(())
}

/// Writes 8-bit RGB `pixels` as a PNG, compressed hard (figures are mostly flat colour).
fn write_png(path: &Path, size: Size, pixels: &[u8]) -> Result<()> {
    let io_error = |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    };
    let encoding_error = |e: png::EncodingError| match e {
        png::EncodingError::IoError(source) => io_error(source),
        other => PlotError::Render {
            message: format!("PNG encoding: {other}"),
        },
    };
    let file = std::fs::File::create(path).map_err(io_error)?;
    let mut out = std::io::BufWriter::new(file);
    {
        let mut encoder = png::Encoder::new(&mut out, size.width, size.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Best);
        encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut writer = encoder.write_header().map_err(encoding_error)?;
        writer.write_image_data(pixels).map_err(encoding_error)?;
        writer.finish().map_err(encoding_error)?;
    }
    std::io::Write::flush(&mut out).map_err(io_error)
}

fn draw_on<DB: DrawingBackend>(
    figure: &impl Figure,
    root: &DrawingArea<DB, Shift>,
    fonts: &Fonts,
) -> Result<()> {
    let render_error = |e: DrawingAreaErrorKind<DB::ErrorType>| PlotError::Render {
        message: e.to_string(),
    };
    root.fill(&WHITE).map_err(render_error)?;
    figure.draw(root, fonts).map_err(render_error)?;
    root.present().map_err(render_error)
}

/// Font sizes, px, scaled with the image so a large figure stays legible.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fonts {
    /// Figure and panel titles.
    pub caption: f64,
    /// Axis descriptions.
    pub axis: f64,
    /// Tick labels and legend entries.
    pub tick: f64,
    /// Room for the x axis (ticks and description), px.
    pub x_area: u32,
    /// Room for the y axis (ticks and description), px.
    pub y_area: u32,
    /// Margin around each chart, px.
    pub margin: u32,
}

impl Fonts {
    fn for_size(size: Size) -> Self {
        let scale = (f64::from(size.width.min(size.height)) / 600.0).clamp(0.6, 4.0);
        Self {
            caption: 20.0 * scale,
            axis: 16.0 * scale,
            tick: 13.0 * scale,
            x_area: (45.0 * scale).round() as u32,
            y_area: (65.0 * scale).round() as u32,
            margin: (12.0 * scale).round() as u32,
        }
    }

    /// The font at `px` pixels.
    pub fn at(px: f64) -> FontDesc<'static> {
        (FONT, px).into_font()
    }
}

/// Stroke widths, px.
pub(crate) const THIN: u32 = 1;
/// Stroke width of the series a figure is about.
pub(crate) const THICK: u32 = 3;

/// A colour-blind-friendly palette (Okabe & Ito), cycled by series index.
pub(crate) fn colour(i: usize) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(120, 120, 120),
        RGBColor(0, 0, 0),
    ];
    PALETTE[i % PALETTE.len()]
}

/// Rejects an empty series or one holding NaN or infinity.
pub(crate) fn check_finite(plot: &'static str, series: &str, values: &[f64]) -> Result<()> {
    if values.is_empty() {
        return Err(PlotError::EmptyData {
            plot,
            series: series.to_owned(),
        });
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PlotError::NonFinite {
            plot,
            series: series.to_owned(),
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// [`check_finite`], and one sample per abscissa point.
pub(crate) fn check_series(
    plot: &'static str,
    series: &str,
    values: &[f64],
    expected: usize,
) -> Result<()> {
    if values.len() != expected && !values.is_empty() {
        return Err(PlotError::LengthMismatch {
            plot,
            series: series.to_owned(),
            expected,
            found: values.len(),
        });
    }
    check_finite(plot, series, values)
}

/// The span of `values` with 5 % head room on each side; a flat series gets a unit span.
pub(crate) fn padded_range(values: impl IntoIterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() || !hi.is_finite() {
        return -1.0..1.0;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(1.0) {
        let half = 0.5 * lo.abs().max(1.0);
        return (lo - half)..(hi + half);
    }
    (lo - 0.05 * span)..(hi + 0.05 * span)
}

/// The span of the abscissa, without head room; a single point gets a unit span.
pub(crate) fn tight_range(values: &[f64]) -> Range<f64> {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi - lo > f64::EPSILON * lo.abs().max(1.0) {
        lo..hi
    } else {
        (lo - 0.5)..(hi + 0.5)
    }
}

/// Pairs the abscissa with one series for a line.
pub(crate) fn points<'a>(x: &'a [f64], y: &'a [f64]) -> impl Iterator<Item = (f64, f64)> + 'a {
    x.iter().copied().zip(y.iter().copied())
}

/// A short horizontal stroke for a legend entry.
pub(crate) fn legend_line(style: ShapeStyle) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style)
}

/// Draws the legend of `chart` in the given corner.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    fonts: &Fonts,
    position: SeriesLabelPosition,
) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.5))
        .label_font(Fonts::at(fonts.tick))
        .draw()
}

/// The chart type every figure uses.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Builds a chart (titled unless `title` is empty) with the shared margins and a light grid, axes described.
pub(crate) fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    fonts: &Fonts,
    title: &str,
    x: (Range<f64>, &str),
    y: (Range<f64>, &str),
) -> std::result::Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut builder = ChartBuilder::on(area);
    if !title.is_empty() {
        builder.caption(title, Fonts::at(fonts.caption));
    }
    let mut chart = builder
        .margin(fonts.margin)
        .x_label_area_size(fonts.x_area)
        .y_label_area_size(fonts.y_area)
        .build_cartesian_2d(x.0, y.0)?;
    let (x_decimals, y_decimals) = (
        tick_decimals(&chart.x_range()),
        tick_decimals(&chart.y_range()),
    );
    let x_tick = move |v: &f64| format_tick(*v, x_decimals);
    let y_tick = move |v: &f64| format_tick(*v, y_decimals);
    chart
        .configure_mesh()
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .x_desc(x.1)
        .y_desc(y.1)
        .axis_desc_style(Fonts::at(fonts.axis))
        .label_style(Fonts::at(fonts.tick))
        .light_line_style(BLACK.mix(0.06))
        .bold_line_style(BLACK.mix(0.15))
        .draw()?;
    Ok(chart)
}

/// Decimals enough for ticks on `range`: plotters puts at most ten ticks on an axis, at steps of
/// 1, 2 or 5 times a power of ten, so a tenth of the span bounds the step from below.
fn tick_decimals(range: &Range<f64>) -> usize {
    let step = (range.end - range.start) / 10.0;
    if step.is_finite() && step > 0.0 {
        (-step.log10()).ceil().clamp(0.0, 12.0) as usize
    } else {
        3
    }
}

/// A tick label with `decimals` decimals, never `-0`.
fn format_tick(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_owned(),
        _ => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_have_enough_decimals_and_no_negative_zero() {
        assert_eq!(tick_decimals(&(0.0..39.0)), 0);
        assert_eq!(tick_decimals(&(-0.55..0.55)), 1);
        assert_eq!(tick_decimals(&(-0.088..0.088)), 2);
        assert_eq!(format_tick(-1e-17, 1), "0.0");
        assert_eq!(format_tick(-0.25, 2), "-0.25");
        assert_eq!(format_tick(35.0, 0), "35");
    }

    #[test]
    fn padded_range_widens_flat_series() {
        let r = padded_range([2.0, 2.0]);
        assert!(r.start < 2.0 && r.end > 2.0);
        let r = padded_range([0.0, 10.0]);
        assert!((r.start + 0.5).abs() < 1e-12 && (r.end - 10.5).abs() < 1e-12);
    }
}
