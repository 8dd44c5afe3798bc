//! Gyro feedback to the ankles (beyond the paper): both ankle pitch targets
//! follow the trunk's pitch rate.

use crate::{CpgError, Real};

/// The correction's bound, rad of ankle pitch: about an eighth of the
/// NAO's ankle pitch range (−1.19..0.92 rad). In a fall the rate grows without
/// bound, and the ankles must not be driven to their stops by it.
pub const GYRO_LIMIT_RAD: Real = 0.25;

/// `Δθ_ankle = K_G · ω_pitch`, added to the left and right ankle pitch
/// targets, bounded to ±[`GYRO_LIMIT_RAD`].
///
/// Why: the paper's feedback acts on the pattern (phase resetting) and on
/// the posture averaged over a step (eq. 7); neither acts within a step, and
/// the simulated gaits fall within a step on low obstacles, pitching over
/// their feet. Pitching forward (ω > 0, NAO convention) presses the
/// toes down and pitching back lifts them, which damps the body's rocking
/// over its feet: the ankle strategy of human balance, and the gyro
/// feedback of the NAO's own walking engines. With `K_G` = 0 (the default)
/// the controller is the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GyroFeedback {
    /// `K_G`, s (rad of ankle pitch per rad/s of trunk pitch rate), from 0
    /// to [`GyroFeedback::MAX_GAIN_S`]. Default 0: off.
    pub k_g: Real,
}

impl GyroFeedback {
    /// The largest `K_G` accepted, s: at 1 s a rocking of 0.25 rad/s
    /// already reaches the bound.
    pub const MAX_GAIN_S: Real = 1.0;

    /// Gyro feedback of gain `k_g`, s.
    pub fn new(k_g: Real) -> Result<Self, CpgError> {
        // A negative gain feeds the rocking back in phase (measured: at
        // K_G = -0.05 a gait that falls on a third of its courses fell on
        // all of them), so it is refused rather than offered.
        if !(0.0..=Self::MAX_GAIN_S).contains(&k_g) {
            return Err(CpgError::InvalidControllerParameter {
                name: "k_g",
                value: k_g,
                requirement: "must be from 0 to 1 s",
            });
        }
        Ok(Self { k_g })
    }

    /// Whether it acts at all.
    #[inline]
    pub fn is_on(&self) -> bool {
        self.k_g != 0.0
    }

    /// The ankle pitch correction, rad, for the trunk pitch rate
    /// `pitch_rate_rad_s` (positive pitching forward).
    #[inline]
    pub fn correct(&self, pitch_rate_rad_s: Real) -> Real {
        let delta = self.k_g * pitch_rate_rad_s;
        // A NaN rate (a failed gyrometer read) gives no correction rather
        // than a NaN target.
        if delta.is_nan() {
            0.0
        } else {
            delta.clamp(-GYRO_LIMIT_RAD, GYRO_LIMIT_RAD)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_correction_is_proportional_to_the_rate_within_its_bound() {
        let g = GyroFeedback::new(0.05).unwrap();
        assert_eq!(g.correct(2.0), 0.05 * 2.0);
        assert_eq!(g.correct(-2.0), -0.05 * 2.0);
        assert_eq!(g.correct(100.0), GYRO_LIMIT_RAD);
        assert_eq!(g.correct(-100.0), -GYRO_LIMIT_RAD);
        assert_eq!(g.correct(Real::NAN), 0.0);
        assert_eq!(GyroFeedback::default().correct(3.0), 0.0);
        assert!(!GyroFeedback::default().is_on());
        assert!(g.is_on());
    }

    #[test]
    fn a_gain_out_of_range_or_nan_is_refused_by_name() {
        for bad in [-0.01, 1.5, Real::NAN, Real::INFINITY] {
            match GyroFeedback::new(bad) {
                Err(CpgError::InvalidControllerParameter { name, .. }) => assert_eq!(name, "k_g"),
                other => panic!("{bad}: {other:?}"),
            }
        }
        assert!(GyroFeedback::new(0.0).is_ok());
        assert!(GyroFeedback::new(1.0).is_ok());
    }
}
