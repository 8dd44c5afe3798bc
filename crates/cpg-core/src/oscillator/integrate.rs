//! Fixed-step integration, kept apart from the equations it integrates.

use crate::{CpgError, Real};

/// A validated, positive and finite time step in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TimeStep(Real);

impl TimeStep {
    /// A time step of `dt` seconds; fails unless `dt` is positive and finite.
    pub fn new(dt: Real) -> Result<Self, CpgError> {
        if dt.is_finite() && dt > 0.0 {
            Ok(Self(dt))
        } else {
            Err(CpgError::NonPositiveTimeStep { dt })
        }
    }

    /// The step in seconds.
    #[inline]
    pub fn seconds(self) -> Real {
        self.0
    }
}

/// The fixed-step scheme that advances a state by one [`TimeStep`].
///
/// Inputs (coupling and feedback from outside the integrated state) are held
/// constant over a step, as a controller running at that rate would hold them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Integrator {
    /// Forward Euler: one derivative evaluation, first order. Cheapest; needs
    /// steps well below `τ` (a few ms at `k_f` = 0.2).
    ForwardEuler,
    /// The classical fourth-order Runge–Kutta scheme: four evaluations. The
    /// default: accurate to well under 1% in frequency at 10 ms steps over
    /// the whole `k_f` range.
    #[default]
    RungeKutta4,
}

impl Integrator {
    /// Advances `x` by `dt` under the rate function `f`.
    ///
    /// `S` is any state that can be scaled and added (one oscillator, or a
    /// whole network as an array). No allocation.
    #[inline]
    pub fn step<S, F>(self, x: &S, dt: TimeStep, f: F) -> S
    where
        S: Copy + Scaled,
        F: Fn(&S) -> S,
    {
        let h = dt.seconds();
        match self {
            Integrator::ForwardEuler => x.add_scaled(&f(x), h),
            Integrator::RungeKutta4 => {
                let k1 = f(x);
                let k2 = f(&x.add_scaled(&k1, 0.5 * h));
                let k3 = f(&x.add_scaled(&k2, 0.5 * h));
                let k4 = f(&x.add_scaled(&k3, h));
                // x + h/6 (k1 + 2 k2 + 2 k3 + k4), summed in one fixed order
                // so that every build gives the same bits.
                x.add_scaled(&k1, h / 6.0)
                    .add_scaled(&k2, h / 3.0)
                    .add_scaled(&k3, h / 3.0)
                    .add_scaled(&k4, h / 6.0)
            }
        }
    }
}

/// A state that supports `x + k·d`, all the integrator needs.
pub trait Scaled {
    /// Returns `self + k * d`.
    fn add_scaled(&self, d: &Self, k: Real) -> Self;
}

impl Scaled for super::OscillatorState {
    #[inline]
    fn add_scaled(&self, d: &Self, k: Real) -> Self {
        *self + *d * k
    }
}

impl<S: Scaled + Copy, const N: usize> Scaled for [S; N] {
    #[inline]
    fn add_scaled(&self, d: &Self, k: Real) -> Self {
        let mut out = *self;
        for (o, di) in out.iter_mut().zip(d) {
            *o = o.add_scaled(di, k);
        }
        out
    }
}
