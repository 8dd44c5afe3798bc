//! Fixed-step integration, kept apart from the equations it integrates.

use crate::{CpgError, Real};

/// A validated, positive and finite time step in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "Real"))]
pub struct TimeStep(Real);

impl TryFrom<Real> for TimeStep {
    type Error = CpgError;

    fn try_from(dt: Real) -> Result<Self, CpgError> {
        Self::new(dt)
    }
}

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
    /// Advances `x` by `dt` under the rate function `f`, which writes the
    /// time derivative of its first argument into its second.
    ///
    /// `S` is any state that can be scaled and added (one oscillator, or a
    /// whole network). No allocation; the stages are updated in place, since
    /// for a network each copy of the state is a few hundred bytes.
    #[inline]
    pub fn step<S, F>(self, x: &mut S, dt: TimeStep, f: F)
    where
        S: Copy + Scaled,
        F: Fn(&S, &mut S),
    {
        let h = dt.seconds();
        let mut k = *x;
        f(x, &mut k);
        match self {
            Integrator::ForwardEuler => x.add_scaled(&k, h),
            Integrator::RungeKutta4 => {
                // x + h/6 (k1 + 2 k2 + 2 k3 + k4), accumulated in this fixed
                // order so that every build gives the same bits.
                let x0 = *x;
                let mut stage = x0;
                x.add_scaled(&k, h / 6.0);
                stage.add_scaled(&k, 0.5 * h);
                f(&stage, &mut k);
                x.add_scaled(&k, h / 3.0);
                stage = x0;
                stage.add_scaled(&k, 0.5 * h);
                f(&stage, &mut k);
                x.add_scaled(&k, h / 3.0);
                stage = x0;
                stage.add_scaled(&k, h);
                f(&stage, &mut k);
                x.add_scaled(&k, h / 6.0);
            }
        }
    }
}

/// A state that supports `x += k·d`, all the integrator needs.
pub trait Scaled {
    /// Sets `self` to `self + k * d`.
    fn add_scaled(&mut self, d: &Self, k: Real);
}

impl Scaled for super::OscillatorState {
    #[inline]
    fn add_scaled(&mut self, d: &Self, k: Real) {
        *self = *self + *d * k;
    }
}
