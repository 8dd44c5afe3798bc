//! The crate's one error type.

use std::path::PathBuf;

/// Why a figure could not be rendered.
///
/// Every check on the input runs before anything is written, so an input error leaves no file
/// behind.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The output path does not end in `.png` or `.svg` (compared case-insensitively).
    #[error("cannot tell the image format of {path:?}: the extension must be .png or .svg")]
    UnknownExtension {
        /// The path as given.
        path: PathBuf,
    },
    /// The requested image has a zero width or height.
    #[error("image size {width}x{height} px is empty")]
    EmptySize {
        /// Requested width, px.
        width: u32,
        /// Requested height, px.
        height: u32,
    },
    /// A series that the figure needs has no samples (or a figure has no series at all).
    #[error("{plot}: series `{series}` is empty")]
    EmptyData {
        /// The figure being drawn, e.g. `"oscillator"`.
        plot: &'static str,
        /// The series, e.g. `"time"` or `"legs_sagittal"`.
        series: String,
    },
    /// A sample is NaN or infinite.
    #[error("{plot}: series `{series}` has a non-finite value {value} at index {index}")]
    NonFinite {
        /// The figure being drawn.
        plot: &'static str,
        /// The series holding the value.
        series: String,
        /// Index of the first offending sample.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A series does not have one sample per time (or generation) point.
    #[error("{plot}: series `{series}` has {found} samples, expected {expected}")]
    LengthMismatch {
        /// The figure being drawn.
        plot: &'static str,
        /// The series with the wrong length.
        series: String,
        /// Length of the abscissa (time or generations).
        expected: usize,
        /// Length of the series.
        found: usize,
    },
    /// A finite value outside the range that makes sense for it (a negative standard deviation,
    /// an obstacle with no extent).
    #[error("{plot}: `{series}` at index {index} is {value}, but must be {expected}")]
    OutOfRange {
        /// The figure being drawn.
        plot: &'static str,
        /// The series or field holding the value.
        series: String,
        /// Index of the offending sample or obstacle.
        index: usize,
        /// The offending value.
        value: f64,
        /// What the value must be, e.g. `">= 0"`.
        expected: &'static str,
    },
    /// The output file could not be created or written.
    #[error("cannot write {path:?}")]
    Io {
        /// The output path.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The embedded font could not be registered with plotters.
    #[error("the embedded Noto Sans font could not be registered")]
    Font,
    /// plotters failed while drawing or encoding.
    #[error("drawing failed: {message}")]
    Render {
        /// plotters' description of the failure.
        message: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = PlotError> = std::result::Result<T, E>;
