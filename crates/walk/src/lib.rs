//! `nao-walk`: the CPG of `cpg-core` walking the NAO of `nao-sim`.
//!
//! [`walk`] runs the closed loop — foot forces and trunk pitch from the
//! simulated sensors into the CPG's feedback (phase resetting, pose
//! control), its joint targets into the simulated servos — and measures
//! the walk; [`fitness`] is the paper's eq. 6 on those measurements, and
//! [`WalkFitness`] the GA's fitness function built on both.
//!
//! # Example
//! ```no_run
//! use nao_walk::{WalkConfig, walk};
//!
//! let model = nao_sim::nao::model()?;
//! let out = walk(&model, cpg_core::CpgParams::TABLE_4, &WalkConfig::default(), &mut |_| {})?;
//! println!("{:.3} m/s, fell: {}", out.metrics.velocity_mps, out.metrics.fell);
//! # Ok::<(), nao_walk::WalkError>(())
//! ```
#![warn(missing_docs)]

mod config;
pub mod ensemble;
mod error;
pub mod firmware;
mod fitness;
pub mod memo;
mod pilot;
pub mod robustness;
mod run;
pub mod spec;

pub use config::{Push, WalkConfig, cpg_sim_options};
pub use error::WalkError;
pub use fitness::{
    ALPHA, Credit, GAMMA, KeepBy, MAX_SLIP_SHARE, MIN_FINE_SHARE, MIN_SWING_RATE_HZ, Robust,
    WalkFitness, clearance_factor, fitness, gene_bounds, params_from_genes, steps,
};
pub use pilot::Pilot;
pub use run::{Controller, StepView, WalkOutcome, walk, walk_with};
