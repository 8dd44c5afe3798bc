//! Matsuoka's oscillator (paper §2.1, eqs. 1–5): two mutually inhibiting
//! neurons with self-adaptation.
//!
//! Parameters ([`OscillatorParams`]), state ([`OscillatorState`]) and inputs
//! ([`Coupling`], [`Feedback`]) are kept apart; eqs. 1–2 are written once,
//! over any number of oscillators side by side, and [`derivative`] is their
//! one-oscillator case; [`Integrator`] steps any state with them.

mod integrate;
mod limit_cycle;
mod params;
mod single;
mod state;

pub(crate) use integrate::Update;
pub use integrate::{Integrator, Scaled, TimeStep};
pub use limit_cycle::LimitCycle;
pub use params::{OscillatorParams, TimeConstants};
pub use single::{Oscillator, OscillatorOutput};
pub use state::OscillatorState;

use crate::Real;
use core::array::from_fn;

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
///
/// The one-lane case of the lane-generic equations a network's step runs
/// too, so both compute the same bits.
#[inline]
pub fn derivative(
    params: &OscillatorParams,
    tc: TimeConstants,
    x: &OscillatorState,
    coupling: Coupling,
    feedback: Feedback,
) -> OscillatorState {
    let inputs = LaneInputs {
        feedback: [[feedback.f1], [feedback.f2]],
        gain: [params.a],
        coupled: [[coupling.s1], [coupling.s2]],
    };
    let [[u1], [v1], [u2], [v2]] =
        derivative_lanes(params, tc, [[x.u1], [x.v1], [x.u2], [x.v2]], &inputs);
    OscillatorState { u1, v1, u2, v2 }
}

/// `[u1, v1, u2, v2]` of `L` oscillators, one array per variable: the
/// layout that lets one writing of eqs. 1–2 serve one oscillator and a
/// network's vector lanes alike.
pub(crate) type Lanes<const L: usize> = [[Real; L]; 4];

/// The inputs of eqs. 1–2 from outside the state of `L` oscillators, held
/// constant over a step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneInputs<const L: usize> {
    /// `[f1, f2]`.
    pub feedback: [[Real; L]; 2],
    /// What multiplies `coupled` in eq. 1's coupling term: `a` for a
    /// coupling given as `s`, or `a·w` for a network that passes its
    /// masters' potentials (see [`crate::network`]).
    pub gain: [Real; L],
    /// `[s1, s2]`, or the masters' `[u1, u2]`.
    pub coupled: [[Real; L]; 2],
}

/// Eqs. 1–2 for `L` oscillators at once, lane by lane: the one place they
/// are written. Element-wise, so that a network's lanes become vector
/// operations, and each lane's terms are summed in the same order, so that
/// every lane count gives the same bits.
#[inline(always)]
pub(crate) fn derivative_lanes<const L: usize>(
    params: &OscillatorParams,
    tc: TimeConstants,
    x: Lanes<L>,
    inputs: &LaneInputs<L>,
) -> Lanes<L> {
    let (w0, beta, ue) = (params.w0, params.beta, params.ue);
    let (inv_tau, inv_tau_adapt) = (tc.inv_tau, tc.inv_tau_adapt);
    let [u1, v1, u2, v2] = x;
    let [f1, f2] = &inputs.feedback;
    let [s1, s2] = &inputs.coupled;
    let g = &inputs.gain;
    let y1 = u1.map(firing);
    let y2 = u2.map(firing);
    // Eq. 1 for either neuron `(u, v)`, inhibited by the other's `y`, with
    // feedback `f` and coupling `g·s`.
    let du = |u: Real, y: Real, v: Real, f: Real, g: Real, s: Real| {
        (-u - w0 * y - beta * v + ue + f + g * s) * inv_tau
    };
    [
        from_fn(|l| du(u1[l], y2[l], v1[l], f1[l], g[l], s1[l])),
        from_fn(|l| (-v1[l] + y1[l]) * inv_tau_adapt),
        from_fn(|l| du(u2[l], y1[l], v2[l], f2[l], g[l], s2[l])),
        from_fn(|l| (-v2[l] + y2[l]) * inv_tau_adapt),
    ]
}
