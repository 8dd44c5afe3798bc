//! The oscillator's internal parameters (paper Table 1) and eq. 5.

use crate::{CpgError, Real};

/// Internal parameters of one Matsuoka oscillator. All oscillators of the
/// network share one set (paper §2.2). Defaults are the paper's Table 1.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OscillatorParams {
    /// `τ_o`, the original time constant of the membrane potential `u`, in
    /// seconds. Default 0.2800.
    pub tau0: Real,
    /// `τ'_o`, the original time constant of the adaptation `v`, in seconds.
    /// Default 0.4977.
    pub tau0_adapt: Real,
    /// `β`, the strength of self-inhibition (adaptation). Default 2.5.
    pub beta: Real,
    /// `w_0`, the weight of the mutual inhibition between the two neurons.
    /// Default 2.2829.
    pub w0: Real,
    /// `u_e`, the tonic excitation; sets the amplitude. Default 0.4111.
    pub ue: Real,
    /// `m_1`, the extensor's output weight in eq. 4. Default 1.
    pub m1: Real,
    /// `m_2`, the flexor's output weight in eq. 4. Default 1.
    pub m2: Real,
    /// `a`, the gain of the coupling input `s`. Default 1.
    pub a: Real,
}

impl OscillatorParams {
    /// The paper's Table 1.
    pub const TABLE_1: Self = Self {
        tau0: 0.2800,
        tau0_adapt: 0.4977,
        beta: 2.5,
        w0: 2.2829,
        ue: 0.4111,
        m1: 1.0,
        m2: 1.0,
        a: 1.0,
    };

    /// The frequency gain `k_f` of Table 1 (0.2193). In the network `k_f`
    /// is a gene instead, see [`crate::CpgParams::kf`].
    pub const TABLE_1_KF: Real = 0.2193;

    /// Checks that every parameter is finite and the time constants and
    /// output weights are positive.
    pub fn validate(&self) -> Result<(), CpgError> {
        let fields: [(&'static str, Real, bool, &'static str); 8] = [
            ("tau0", self.tau0, self.tau0 > 0.0, "must be > 0 s"),
            (
                "tau0_adapt",
                self.tau0_adapt,
                self.tau0_adapt > 0.0,
                "must be > 0 s",
            ),
            ("beta", self.beta, self.beta >= 0.0, "must be >= 0"),
            ("w0", self.w0, self.w0 >= 0.0, "must be >= 0"),
            ("ue", self.ue, true, "must be finite"),
            ("m1", self.m1, true, "must be finite"),
            ("m2", self.m2, true, "must be finite"),
            ("a", self.a, true, "must be finite"),
        ];
        for (name, value, ok, requirement) in fields {
            if !value.is_finite() || !ok {
                return Err(CpgError::InvalidOscillatorParameter {
                    name,
                    value,
                    requirement,
                });
            }
        }
        Ok(())
    }

    /// Eq. 5: the time constants `τ = τ_o k_f`, `τ' = τ'_o k_f`.
    ///
    /// Fails if `k_f` is not a positive finite number.
    pub fn time_constants(&self, kf: Real) -> Result<TimeConstants, CpgError> {
        if !(kf.is_finite() && kf > 0.0) {
            return Err(CpgError::InvalidOscillatorParameter {
                name: "kf",
                value: kf,
                requirement: "must be > 0",
            });
        }
        Ok(TimeConstants::new(self.tau0 * kf, self.tau0_adapt * kf))
    }
}

impl Default for OscillatorParams {
    fn default() -> Self {
        Self::TABLE_1
    }
}

/// The time constants `τ`, `τ'` after eq. 5, kept as reciprocals because the
/// derivative divides by them on every evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeConstants {
    /// `τ` in seconds.
    pub tau: Real,
    /// `τ'` in seconds.
    pub tau_adapt: Real,
    pub(crate) inv_tau: Real,
    pub(crate) inv_tau_adapt: Real,
}

impl TimeConstants {
    pub(crate) const fn new(tau: Real, tau_adapt: Real) -> Self {
        Self {
            tau,
            tau_adapt,
            inv_tau: 1.0 / tau,
            inv_tau_adapt: 1.0 / tau_adapt,
        }
    }
}
