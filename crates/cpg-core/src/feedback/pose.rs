//! The pose controller of eq. 7 (paper §3.2): BIAS1 follows the trunk pitch,
//! with an optional integral term beyond the paper.
//!
//! Its gains are a [`PoseController`]; a [`PoseControl`] runs them, holding
//! the integral term's state; a [`PitchReference`] conditions the pitch
//! eq. 7 is given on a walk, low-pass filtered and measured against the
//! gait's own mean pitch.

use crate::oscillator::TimeStep;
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

/// The trunk pitch eq. 7 is given on a walk, one reading per control step.
///
/// Low-pass filtered, so that eq. 7 acts on the pitch averaged over about a
/// step rather than turning its oscillation within each step into a swing
/// of BIAS1. And, with a reference window, measured against the gait's own
/// mean pitch: a gait walks with its own lean, which against the stand
/// pose's pitch eq. 7 would correct as if it were a disturbance. Until the
/// window closes eq. 7 is given its reference, so it sees no error;
/// afterwards `θ̂_trunk + (θ_filtered − mean)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchReference {
    /// Eq. 7's `θ̂_trunk`, rad.
    theta_ref: Real,
    filter: LowPass,
    /// Control steps seen.
    step: u32,
    /// The window, in steps: from `from` until `to`; empty for none.
    from: u32,
    to: u32,
    /// The raw pitch summed over the window so far, rad.
    sum: f64,
    /// The window's mean pitch, once it closed, rad.
    gait_pitch: Option<Real>,
}

impl PitchReference {
    /// The pitch for eq. 7 with the reference `theta_ref` (rad) at the
    /// control period `dt`: filtered with the time constant `filter_s`
    /// (0: none), and measured against
    /// the mean over the `window_steps` readings from step `window_from`
    /// on (none: the reading against `theta_ref`).
    ///
    /// Fails unless `filter_s` is a finite time >= 0 s. In `f64` so that
    /// every target computes the filter's factor with the same bits.
    pub fn new(
        theta_ref: Real,
        dt: TimeStep,
        filter_s: f64,
        window_from: u32,
        window_steps: u32,
    ) -> Result<Self, CpgError> {
        if !(filter_s.is_finite() && filter_s >= 0.0) {
            return Err(CpgError::InvalidControllerParameter {
                name: "pitch_filter_s",
                value: filter_s as Real,
                requirement: "must be a finite time >= 0 s",
            });
        }
        Ok(Self {
            theta_ref,
            filter: LowPass::new(f64::from(dt.seconds()), filter_s),
            step: 0,
            from: window_from,
            to: window_from.saturating_add(window_steps),
            sum: 0.0,
            gait_pitch: None,
        })
    }

    /// The gait's mean pitch over the window, rad, once it closed.
    pub fn gait_pitch(&self) -> Option<Real> {
        self.gait_pitch
    }

    /// The pitch to give eq. 7 this control step, rad, from the raw reading
    /// `theta_trunk`.
    pub fn pitch(&mut self, theta_trunk: Real) -> Real {
        let step = self.step;
        self.step = self.step.saturating_add(1);
        if step == self.to && self.to != self.from {
            let mean = (self.sum / f64::from(self.to - self.from)) as Real;
            self.gait_pitch = Some(mean);
            // Otherwise the stand pose's pitch, still in a slow filter, would
            // be an error that eq. 7 corrects for seconds after it starts.
            self.filter.restart(mean);
        }
        let filtered = self.filter.update(theta_trunk);
        match self.gait_pitch {
            Some(mean) => self.theta_ref + (filtered - mean),
            None if self.to == self.from => filtered,
            None => {
                if step >= self.from {
                    self.sum += f64::from(theta_trunk);
                }
                self.theta_ref
            }
        }
    }
}

/// A first-order low-pass filter.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LowPass {
    alpha: Real,
    value: Option<Real>,
}

impl LowPass {
    fn new(dt_s: f64, time_constant_s: f64) -> Self {
        let alpha = if time_constant_s > 0.0 {
            (dt_s / (dt_s + time_constant_s)) as Real
        } else {
            1.0
        };
        Self { alpha, value: None }
    }

    /// Starts over from `value`, as if it had been the input all along.
    fn restart(&mut self, value: Real) {
        self.value = Some(value);
    }

    fn update(&mut self, x: Real) -> Real {
        let v = match self.value {
            Some(v) => v + self.alpha * (x - v),
            None => x,
        };
        self.value = Some(v);
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Unfiltered, with a window of four readings after two: eq. 7 sees its
    /// reference until the window closes, then the reading's offset from
    /// the window's mean added to the reference. (Readings in 64ths, so
    /// that the mean is exact.)
    #[test]
    fn the_reference_is_the_windows_mean_pitch() {
        let dt = TimeStep::new(0.01).unwrap();
        let theta_ref = 0.03;
        let mut r = PitchReference::new(theta_ref, dt, 0.0, 2, 4).unwrap();
        for raw in [0.5, -0.5, 1.0 / 64.0, 2.0 / 64.0, 3.0 / 64.0, 4.0 / 64.0] {
            assert_eq!(r.pitch(raw), theta_ref, "reading {raw}");
        }
        assert_eq!(r.gait_pitch(), None);
        let mean = 2.5 / 64.0;
        assert_eq!(r.pitch(mean), theta_ref);
        assert_eq!(r.gait_pitch(), Some(mean));
        let moved = r.pitch(mean + 0.1) - theta_ref;
        assert!((moved - 0.1).abs() < 1e-6, "{moved}");
    }

    /// Without a window the reading is passed through, filtered: a step
    /// of the reading is followed by `1 − (1 − α)^n`, α = dt / (dt + T).
    #[test]
    fn without_a_window_the_filtered_reading_is_passed() {
        let dt = TimeStep::new(0.01).unwrap();
        let mut r = PitchReference::new(0.0, dt, 0.09, 0, 0).unwrap();
        assert_eq!(r.pitch(0.0), 0.0);
        let alpha = 0.01 / (0.01 + 0.09);
        for n in 1..=20 {
            let expected = 0.2 * (1.0 - (1.0 - alpha) * (1.0f64 - alpha).powi(n - 1));
            let got = f64::from(r.pitch(0.2));
            assert!(
                (got - expected).abs() < 1e-6,
                "step {n}: {got} vs {expected}"
            );
        }
        assert_eq!(r.gait_pitch(), None);
        assert!(PitchReference::new(0.0, dt, -1.0, 0, 0).is_err());
        assert!(PitchReference::new(0.0, dt, f64::NAN, 0, 0).is_err());
    }
}
