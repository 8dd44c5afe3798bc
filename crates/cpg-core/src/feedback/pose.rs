//! The pose controller of eq. 7 (paper §3.2): BIAS1 follows the trunk pitch.

use crate::{CpgError, Real};

/// `BIAS1_new = BIAS1 + K1 (θ_trunk − θ̂_trunk)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PoseController {
    /// `K1`, dimensionless (rad of BIAS1 per rad of trunk pitch). Default 10,
    /// the paper's value.
    pub k1: Real,
    /// `θ̂_trunk`, the reference trunk pitch, rad (NAO convention: positive
    /// pitches the trunk forward). Default 0.
    pub theta_ref: Real,
}

/// One application of eq. 7, term by term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseCorrection {
    /// `θ_trunk − θ̂_trunk`, rad.
    pub error: Real,
    /// `K1 (θ_trunk − θ̂_trunk)`, rad.
    pub correction: Real,
    /// `BIAS1_new`, rad.
    pub bias1: Real,
}

impl Default for PoseController {
    fn default() -> Self {
        Self {
            k1: 10.0,
            theta_ref: 0.0,
        }
    }
}

impl PoseController {
    /// A controller with gain `k1` and reference pitch `theta_ref`.
    pub fn new(k1: Real, theta_ref: Real) -> Result<Self, CpgError> {
        for (name, value) in [("k1", k1), ("theta_ref", theta_ref)] {
            if !value.is_finite() {
                return Err(CpgError::InvalidControllerParameter {
                    name,
                    value,
                    requirement: "must be finite",
                });
            }
        }
        Ok(Self { k1, theta_ref })
    }

    /// Eq. 7 for the gene's `bias1` and the measured trunk pitch `theta_trunk`.
    #[inline]
    pub fn correct(&self, bias1: Real, theta_trunk: Real) -> PoseCorrection {
        let error = theta_trunk - self.theta_ref;
        let correction = self.k1 * error;
        PoseCorrection {
            error,
            correction,
            bias1: bias1 + correction,
        }
    }
}
