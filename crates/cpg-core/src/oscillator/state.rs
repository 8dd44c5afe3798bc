//! The four state variables of one oscillator.

use crate::Real;
use core::ops::{Add, Mul};

/// The state `(u1, v1, u2, v2)` of one oscillator: membrane potentials `u`
/// and adaptation (self-inhibition) variables `v` of the extensor (1) and
/// flexor (2) neurons. The same type holds a state's time derivative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OscillatorState {
    /// Extensor membrane potential.
    pub u1: Real,
    /// Extensor adaptation.
    pub v1: Real,
    /// Flexor membrane potential.
    pub u2: Real,
    /// Flexor adaptation.
    pub v2: Real,
}

impl OscillatorState {
    /// The all-zero state: an exact but unstable equilibrium of the symmetric
    /// oscillator, from which it never starts to oscillate.
    pub const ZERO: Self = Self {
        u1: 0.0,
        v1: 0.0,
        u2: 0.0,
        v2: 0.0,
    };

    /// The default initial state: slightly asymmetric, so that the extensor
    /// wins first and oscillation starts.
    pub const START: Self = Self {
        u1: 0.1,
        v1: 0.0,
        u2: 0.0,
        v2: 0.0,
    };

    /// Whether all four variables are finite.
    pub fn is_finite(&self) -> bool {
        self.u1.is_finite() && self.v1.is_finite() && self.u2.is_finite() && self.v2.is_finite()
    }

    /// The largest absolute difference of any variable to `other`.
    pub fn max_abs_diff(&self, other: &Self) -> Real {
        (self.u1 - other.u1)
            .abs()
            .max((self.v1 - other.v1).abs())
            .max((self.u2 - other.u2).abs())
            .max((self.v2 - other.v2).abs())
    }
}

impl Add for OscillatorState {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            u1: self.u1 + o.u1,
            v1: self.v1 + o.v1,
            u2: self.u2 + o.u2,
            v2: self.v2 + o.v2,
        }
    }
}

impl Mul<Real> for OscillatorState {
    type Output = Self;
    #[inline]
    fn mul(self, k: Real) -> Self {
        Self {
            u1: self.u1 * k,
            v1: self.v1 * k,
            u2: self.u2 * k,
            v2: self.v2 * k,
        }
    }
}
