//! `cpg-core`: the Central Pattern Generator of Cristiano, Puig and García,
//! *Locomotion Control of a Biped Robot through a Feedback CPG Network*
//! (ROBOT 2013), for a NAO humanoid.
//!
//! - [`oscillator`]: Matsuoka's oscillator (eqs. 1–5, Table 1).
//! - [`network`]: the pacemaker/slave network of Fig. 3 as data, the 11
//!   genes with Table 3's bounds and Table 4's values, and the mapping of
//!   oscillator outputs to the NAO's joint targets: [`PAPER_DRIVEN_JOINTS`]
//!   from the network, [`PAPER_HELD_JOINTS`] at Table 2's angles.
//! - [`phase`]: the pacemaker's phase from its zero crossings.
//! - [`feedback`]: phase resetting from support-leg changes (§3.1), the
//!   pose controller of eq. 7, and (beyond the paper) gyro feedback to the
//!   ankles.
//! - [`controller`]: all of it in one closed loop.
//! - [`pilot`]: the controller with a walk's start-up: warm-up, ramp from
//!   the stand pose, and eq. 7's pitch filtered and against a learned
//!   reference.
//!
//! Everything is `f32`, fixed-step and deterministic: the same inputs give
//! the same bits on a PC and on a Cortex-M4F. Nothing allocates; state lives
//! in arrays sized by the topology.
//!
//! # Features
//! - `std` (default): implements `std::error::Error` for [`CpgError`].
//!   Without it the crate is `#![no_std]` and needs neither an allocator
//!   nor libm.
//! - `serde`: `Serialize`/`Deserialize` for parameters, configuration and
//!   each step's output;
//!   deserialised [`CpgParams`] are validated like [`CpgParams::new`].
//!
//! # Limitations
//! - The paper's Fig. 3 (topology) and Fig. 5 (phase resetting) are not in
//!   its text; the default topology follows one published reading (see
//!   [`Topology::paper`]) and the resetter is this crate's own design (see
//!   [`feedback`]).
//!
//! # Example
//! ```
//! use cpg_core::{CpgParams, Joint, NetworkInputs, PaperNetwork, TimeStep};
//!
//! let mut net = PaperNetwork::paper(CpgParams::TABLE_4);
//! let dt = TimeStep::new(0.01)?;
//! let mut lowest: f32 = 0.0;
//! for _ in 0..500 {
//!     let out = net.step(dt, &NetworkInputs::OPEN_LOOP);
//!     lowest = lowest.min(out.targets[Joint::LHipPitch]);
//! }
//! // BIAS1 = -0.606 and the hip swings around it.
//! assert!(lowest < -0.62 && lowest > -0.9);
//! # Ok::<(), cpg_core::CpgError>(())
//! ```
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

pub mod controller;
mod error;
pub mod feedback;
mod math;
pub mod network;
pub mod oscillator;
pub mod phase;
pub mod pilot;
#[cfg(feature = "serde")]
mod serde_array;

/// The scalar type: `f32`, which the Cortex-M4F computes in hardware.
pub type Real = f32;

pub use controller::{ControllerConfig, ControllerStep, CpgController, ResetMethod, Sensors};
pub use error::CpgError;
pub use network::{
    CpgParams, GENE_COUNT, Gene, JOINT_COUNT, Joint, JointAngles, Network, NetworkInputs,
    NetworkOutput, PAPER_DRIVEN_JOINTS, PAPER_HELD_JOINTS, PAPER_OSCILLATORS, PaperNetwork,
    Topology,
};
pub use oscillator::{
    Coupling, Feedback, Integrator, LimitCycle, Oscillator, OscillatorParams, OscillatorState,
    TimeStep,
};
pub use phase::PhaseTracker;
pub use pilot::{Pilot, PilotConfig};
