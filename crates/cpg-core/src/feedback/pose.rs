//! The pose controller of eq. 7 (paper §3.2): BIAS1 follows the trunk pitch,
//! with an optional integral term beyond the paper.
//!
//! Its gains are a [`PoseController`]; a [`PoseControl`] runs them, holding
//! the integral term's state.

use crate::{CpgError, Real};

/// The integral term's bound, rad of BIAS1: a third of BIAS1's gene range
/// (Table 3, −0.90..0). It keeps a long disturbance, or a fall, from winding
/// the integral up to a bias no gait could walk with.
pub const INTEGRAL_LIMIT_RAD: Real = 0.3;

/// `BIAS1_new = BIAS1 + K1 (θ_trunk − θ̂_trunk) + K_I ∫(θ_trunk − θ̂_trunk) dt`.
///
/// With `K_I` = 0 (the default) this is eq. 7 as published. Eq. 7 alone is
/// proportional: under a lasting disturbance (a steady push, a load, a
/// slope) the trunk settles off its reference by the disturbance's pitch
/// over 1 + the loop gain, and the loop gain it can take before the gait
/// falls is small on the simulated NAO (about 1.5 `K1`; `K1` = 2–3 falls).
/// The integral term removes that offset at a gain the walk tolerates.
#[derive(Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PoseController {
    /// `K1`, dimensionless (rad of BIAS1 per rad of trunk pitch). Default 10,
    /// the paper's value.
    pub k1: Real,
    /// `θ̂_trunk`, the reference trunk pitch, rad (NAO convention: positive
    /// pitches the trunk forward). Default 0.
    pub theta_ref: Real,
    /// `K_I`, 1/s (rad of BIAS1 per rad·s of accumulated pitch error), the
    /// integral term's gain; its term is bounded by [`INTEGRAL_LIMIT_RAD`].
    /// Default 0: the paper's eq. 7.
    #[cfg_attr(feature = "serde", serde(default))]
    pub ki: Real,
}

/// One application of eq. 7, term by term.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PoseCorrection {
    /// `θ_trunk − θ̂_trunk`, rad.
    pub error: Real,
    /// `K_I ∫(θ_trunk − θ̂_trunk) dt`, rad; 0 when `K_I` is.
    pub integral: Real,
    /// The whole correction, `K1 (θ_trunk − θ̂_trunk)` plus the integral term, rad.
    pub correction: Real,
    /// `BIAS1_new`, rad.
    pub bias1: Real,
}

impl Default for PoseController {
    fn default() -> Self {
        Self {
            k1: 10.0,
            theta_ref: 0.0,
            ki: 0.0,
        }
    }
}

// By hand, to leave out `ki` when it is the paper's 0: GA checkpoints name
// their problem by this text, and runs from before `ki` keep resuming.
impl core::fmt::Debug for PoseController {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let mut d = f.debug_struct("PoseController");
        d.field("k1", &self.k1).field("theta_ref", &self.theta_ref);
        if self.ki != 0.0 {
            d.field("ki", &self.ki);
        }
        d.finish()
    }
}

impl PoseController {
    /// Eq. 7 as published: gain `k1` and reference pitch `theta_ref`.
    pub fn new(k1: Real, theta_ref: Real) -> Result<Self, CpgError> {
        Self::with_integral(k1, theta_ref, 0.0)
    }

    /// Eq. 7 with an integral term of gain `ki`, 1/s.
    pub fn with_integral(k1: Real, theta_ref: Real, ki: Real) -> Result<Self, CpgError> {
        for (name, value) in [("k1", k1), ("theta_ref", theta_ref), ("ki", ki)] {
            if !value.is_finite() {
                return Err(CpgError::InvalidControllerParameter {
                    name,
                    value,
                    requirement: "must be finite",
                });
            }
        }
        Ok(Self { k1, theta_ref, ki })
    }

    /// The accumulated error `∫(θ_trunk − θ̂_trunk) dt`, rad·s, after `dt_s`
    /// more seconds at `theta_trunk`: rectangle rule, and held where the
    /// integral term reaches [`INTEGRAL_LIMIT_RAD`]. Stays 0 when `K_I` is.
    #[inline]
    pub fn integrate(&self, accumulated: Real, theta_trunk: Real, dt_s: Real) -> Real {
        if self.ki == 0.0 {
            return 0.0;
        }
        let bound = INTEGRAL_LIMIT_RAD / if self.ki < 0.0 { -self.ki } else { self.ki };
        let sum = accumulated + (theta_trunk - self.theta_ref) * dt_s;
        // By comparison rather than `clamp`, which panics on a NaN bound.
        if sum > bound {
            bound
        } else if sum < -bound {
            -bound
        } else {
            sum
        }
    }

    /// Eq. 7 for the gene's `bias1` and the measured trunk pitch
    /// `theta_trunk`, without an integral term.
    #[inline]
    pub fn correct(&self, bias1: Real, theta_trunk: Real) -> PoseCorrection {
        self.correct_with(bias1, theta_trunk, 0.0)
    }

    /// Eq. 7 plus the integral term of the `accumulated` error, rad·s (from
    /// [`PoseController::integrate`]).
    #[inline]
    pub fn correct_with(
        &self,
        bias1: Real,
        theta_trunk: Real,
        accumulated: Real,
    ) -> PoseCorrection {
        let error = theta_trunk - self.theta_ref;
        let integral = self.ki * accumulated;
        let correction = self.k1 * error + integral;
        PoseCorrection {
            error,
            integral,
            correction,
            bias1: bias1 + correction,
        }
    }
}

/// Eq. 7 as it runs, step after step: the gains and the integral term's
/// state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseControl {
    gains: PoseController,
    /// `∫(θ_trunk − θ̂_trunk) dt` so far, rad·s; stays 0 while `K_I` is.
    accumulated: Real,
}

impl PoseControl {
    /// Eq. 7 with these gains, nothing accumulated yet; fails if a gain or
    /// the reference is not finite.
    pub fn new(gains: PoseController) -> Result<Self, CpgError> {
        let gains = PoseController::with_integral(gains.k1, gains.theta_ref, gains.ki)?;
        Ok(Self {
            gains,
            accumulated: 0.0,
        })
    }

    /// The gains.
    pub fn gains(&self) -> &PoseController {
        &self.gains
    }

    /// The accumulated error `∫(θ_trunk − θ̂_trunk) dt`, rad·s.
    pub fn accumulated(&self) -> Real {
        self.accumulated
    }

    /// One control step of `dt_s` seconds at the trunk pitch `theta_trunk`:
    /// accumulates the error, then corrects the gene's `bias1` by eq. 7.
    #[inline]
    pub fn step(&mut self, dt_s: Real, bias1: Real, theta_trunk: Real) -> PoseCorrection {
        self.accumulated = self.gains.integrate(self.accumulated, theta_trunk, dt_s);
        self.gains
            .correct_with(bias1, theta_trunk, self.accumulated)
    }
}
