//! Figures for nao-cpg, after Cristiano, Puig & García (ROBOT 2013), rendered with
//! [plotters] to PNG or SVG from plain data structs.
//!
//! Each figure is a function taking its data, an output path and a [`Size`]; the format follows
//! the path's extension (`.png` or `.svg`, any case):
//!
//! | function | figure |
//! | --- | --- |
//! | [`oscillator`] | Fig. 2: `u1, v1, u2, v2` and the output `o` of one oscillator |
//! | [`joint_targets`] | the network's joint targets, stacked panels per joint group |
//! | [`fitness_history`] | Fig. 6: best and mean fitness per generation, optional `± 1 std` band |
//! | [`phase_reset`] | Fig. 7: pacemaker output, foot forces, reset markers |
//! | [`torso_path`] | a top view of the torso path over the obstacles, equal axis scales |
//!
//! Text is drawn with Noto Sans Regular (Apache-2.0), embedded in the binary through the
//! `ttf-noto-sans` crate and registered with plotters' `ab_glyph` font backend, so rendering
//! needs neither fontconfig nor any installed font.
//!
//! The crate has no Cargo features. It knows nothing of the simulator: callers copy their
//! recordings into the data structs.
//!
//! Known limitations: SVG text names the `sans-serif` family, so a viewer lays it out with its
//! own sans-serif font, not the embedded one; legends sit in a fixed corner and can cover data.
//!
//! ```
//! use nao_cpg_plots::{FitnessHistory, PlotError, Size, fitness_history};
//!
//! let dir = tempfile::tempdir()?;
//! let history = FitnessHistory {
//!     best: vec![0.2, 0.5, 0.9],
//!     mean: vec![0.1, 0.3, 0.6],
//!     std: Some(vec![0.05, 0.1, 0.1]),
//! };
//! let svg = dir.path().join("fitness.svg");
//! fitness_history(&history, &svg, Size { width: 640, height: 480 })?;
//! assert!(std::fs::read_to_string(&svg)?.contains("generation"));
//!
//! let bad = FitnessHistory { best: vec![f64::NAN], mean: vec![0.0], std: None };
//! let err = fitness_history(&bad, dir.path().join("bad.png"), Size { width: 640, height: 480 });
//! assert!(matches!(err, Err(PlotError::NonFinite { index: 0, .. })));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod error;
mod fitness;
mod joints;
mod oscillator;
mod phase_reset;
mod render;
mod torso;

pub use error::{PlotError, Result};
pub use fitness::{FitnessHistory, fitness_history};
pub use joints::{JointTargets, joint_targets};
pub use oscillator::{OscillatorTrace, oscillator};
pub use phase_reset::{PhaseReset, phase_reset};
pub use torso::{Obstacle, TorsoPath, torso_path};

/// A named series, `(name, samples)`: one sample per abscissa point of the figure.
pub type Series = (String, Vec<f64>);

/// The size of the rendered image, px (SVG: its `width` and `height` attributes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Size {
    /// Width, px; `> 0`.
    pub width: u32,
    /// Height, px; `> 0`.
    pub height: u32,
}

impl Default for Size {
    /// 800 × 600 px.
    fn default() -> Self {
        Self {
            width: 800,
            height: 600,
        }
    }
}
