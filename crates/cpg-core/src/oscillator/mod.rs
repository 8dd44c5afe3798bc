//! Matsuoka's oscillator (paper §2.1, eqs. 1–5): two mutually inhibiting
//! neurons with self-adaptation.
//!
//! Parameters ([`OscillatorParams`]), state ([`OscillatorState`]) and inputs
//! ([`Coupling`], [`Feedback`]) are kept apart; [`derivative`] is the one
//! place where eqs. 1–2 are written, and [`Integrator`] steps any state with it.

mod integrate;
mod limit_cycle;
mod params;
mod single;
mod state;

pub use integrate::{Integrator, Scaled, TimeStep};
pub use limit_cycle::LimitCycle;
pub use params::{OscillatorParams, TimeConstants};
pub use single::{Oscillator, OscillatorOutput};
pub use state::OscillatorState;

use crate::Real;

/// The interaction `s = w_ij u_j` received from a master oscillator (eq. 3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Coupling {
    /// Input to the extensor neuron, `s1 = w u1_master`.
    pub s1: Real,
    /// Input to the flexor neuron, `s2 = w u2_master`.
    pub s2: Real,
}

impl Coupling {
    /// No master: an isolated oscillator or the pacemaker.
    pub const NONE: Self = Self { s1: 0.0, s2: 0.0 };

    /// The coupling of eq. 3 from a master's state and the connection weight.
    #[inline]
    pub fn from_master(weight: Real, master: &OscillatorState) -> Self {
        Self {
            s1: weight * master.u1,
            s2: weight * master.u2,
        }
    }
}

/// The feedback inputs `f1`, `f2` of eqs. 1–2.
///
/// Zero has no effect; positive values raise a neuron's drive; negative
/// values inhibit it (switch it off), which the phase resetter uses.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Feedback {
    /// Feedback to the extensor neuron.
    pub f1: Real,
    /// Feedback to the flexor neuron.
    pub f2: Real,
}

impl Feedback {
    /// No feedback.
    pub const NONE: Self = Self { f1: 0.0, f2: 0.0 };
}

/// The neurons' firing rates `y = max(0, u)`.
///
/// Written as a comparison rather than `f32::max`, whose NaN handling
/// keeps the compiler from using a plain vector maximum.
#[inline(always)]
pub fn firing(u: Real) -> Real {
    if u > 0.0 { u } else { 0.0 }
}

/// The output of eq. 4, `o = -m1 y1 + m2 y2`.
#[inline]
pub fn output(params: &OscillatorParams, state: &OscillatorState) -> Real {
    -params.m1 * firing(state.u1) + params.m2 * firing(state.u2)
}

/// The right-hand side of eqs. 1–2: the time derivative of the state.
#[inline]
pub fn derivative(
    params: &OscillatorParams,
    tc: TimeConstants,
    x: &OscillatorState,
    coupling: Coupling,
    feedback: Feedback,
) -> OscillatorState {
    let y1 = firing(x.u1);
    let y2 = firing(x.u2);
    OscillatorState {
        u1: (-x.u1 - params.w0 * y2 - params.beta * x.v1
            + params.ue
            + feedback.f1
            + params.a * coupling.s1)
            * tc.inv_tau,
        v1: (-x.v1 + y1) * tc.inv_tau_adapt,
        u2: (-x.u2 - params.w0 * y1 - params.beta * x.v2
            + params.ue
            + feedback.f2
            + params.a * coupling.s2)
            * tc.inv_tau,
        v2: (-x.v2 + y2) * tc.inv_tau_adapt,
    }
}
