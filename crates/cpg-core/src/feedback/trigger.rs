//! When to reset the phase: the timing of support-leg changes (paper §3.1).
//!
//! Walking steadily, support changes from left to right and back every half
//! gait period. If an interval between changes leaves the limits
//! `(1 ± tolerance) · T/2`, where `T` is the current gait period, the
//! interaction with the floor has gone out of step with the pattern, and the
//! pacemaker is reset so that its phase at this touchdown is the phase it
//! has at that leg's touchdowns in steady walking.
//!
//! That steady-walking touchdown phase depends on the body and the gait, so
//! it is learned online from in-limit changes (a circular running mean per
//! leg) rather than fixed: no reset is triggered until each leg has been
//! seen `learn_changes` times.

use super::Leg;
use crate::{CpgError, Real};

/// Tuning of the [`ResetTrigger`]; defaults per field.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ResetTriggerConfig {
    /// Allowed relative deviation of the interval between support changes
    /// from half the gait period. Default 0.3.
    pub tolerance: Real,
    /// In-limit support changes per leg needed to learn its touchdown phase
    /// before any reset. Default 3.
    pub learn_changes: u8,
    /// Weight of each new in-limit touchdown in the running mean of the
    /// touchdown phase. Default 0.2.
    pub learn_rate: Real,
    /// Support changes ignored after a reset, while the gait settles.
    /// Default 2.
    pub refractory_changes: u8,
}

impl Default for ResetTriggerConfig {
    fn default() -> Self {
        Self {
            tolerance: 0.3,
            learn_changes: 3,
            learn_rate: 0.2,
            refractory_changes: 2,
        }
    }
}

impl ResetTriggerConfig {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), CpgError> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(CpgError::InvalidControllerParameter {
                name: "tolerance",
                value: self.tolerance,
                requirement: "must be in (0, 1)",
            });
        }
        if !(self.learn_rate > 0.0 && self.learn_rate <= 1.0) {
            return Err(CpgError::InvalidControllerParameter {
                name: "learn_rate",
                value: self.learn_rate,
                requirement: "must be in (0, 1]",
            });
        }
        Ok(())
    }
}

/// How a support change was judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Verdict {
    /// The first change seen, or one before any period is known.
    Unmeasured,
    /// Within the limits.
    InLimits,
    /// Sooner than the lower limit: a reset was asked for.
    TooSoon,
    /// Later than the upper limit: a reset was asked for.
    TooLate,
    /// Out of limits, but the touchdown phase is not learned yet.
    OutOfLimitsLearning,
    /// Ignored while the gait settles after a reset.
    Refractory,
}

/// The judgement of one support change, term by term.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SupportChange {
    /// The new support leg.
    pub leg: Leg,
    /// Seconds since the previous change.
    pub interval_s: Option<Real>,
    /// The limits the interval was held to, seconds.
    pub limits_s: Option<(Real, Real)>,
    /// The pacemaker's phase at this change.
    pub phase: Option<Real>,
    /// The verdict.
    pub verdict: Verdict,
    /// For a reset: the lead time to the pacemaker's next zero phase, s.
    pub reset_lead_s: Option<Real>,
}

/// Judges support-leg changes and decides on phase resets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResetTrigger {
    config: ResetTriggerConfig,
    since_change: Option<Real>,
    touchdown_phase: [Real; 2],
    seen: [u8; 2],
    refractory: u8,
}

/// Wraps a phase difference into `[-0.5, 0.5)`.
fn wrap(d: Real) -> Real {
    let w = d - ((d + 0.5) as i32) as Real;
    if w < -0.5 { w + 1.0 } else { w }
}

impl ResetTrigger {
    /// A trigger with the given tuning.
    pub fn new(config: ResetTriggerConfig) -> Result<Self, CpgError> {
        config.validate()?;
        Ok(Self {
            config,
            since_change: None,
            touchdown_phase: [0.0; 2],
            seen: [0; 2],
            refractory: 0,
        })
    }

    /// The learned touchdown phase of a leg, once learned.
    pub fn touchdown_phase(&self, leg: Leg) -> Option<Real> {
        (self.seen[leg.index()] >= self.config.learn_changes)
            .then_some(self.touchdown_phase[leg.index()])
    }

    /// Lets `dt` seconds pass.
    pub fn advance(&mut self, dt: Real) {
        if let Some(s) = self.since_change.as_mut() {
            *s += dt;
        }
    }

    /// Judges a change of support to `leg`, given the gait period and the
    /// pacemaker's phase now, and the resetter's shortest lead time.
    pub fn on_support_change(
        &mut self,
        leg: Leg,
        period_s: Option<Real>,
        phase: Option<Real>,
        min_lead_s: Real,
    ) -> SupportChange {
        let interval_s = self.since_change.replace(0.0);
        let mut change = SupportChange {
            leg,
            interval_s,
            limits_s: None,
            phase,
            verdict: Verdict::Unmeasured,
            reset_lead_s: None,
        };
        let (Some(interval), Some(period), Some(phase)) = (interval_s, period_s, phase) else {
            return change;
        };
        let half = 0.5 * period;
        let limits = (
            (1.0 - self.config.tolerance) * half,
            (1.0 + self.config.tolerance) * half,
        );
        change.limits_s = Some(limits);
        if self.refractory > 0 {
            self.refractory -= 1;
            change.verdict = Verdict::Refractory;
            return change;
        }
        let i = leg.index();
        if interval >= limits.0 && interval <= limits.1 {
            change.verdict = Verdict::InLimits;
            self.touchdown_phase[i] = if self.seen[i] == 0 {
                phase
            } else {
                let p = self.touchdown_phase[i]
                    + self.config.learn_rate * wrap(phase - self.touchdown_phase[i]);
                p - (p as i32) as Real + if p < 0.0 { 1.0 } else { 0.0 }
            };
            self.seen[i] = self.seen[i].saturating_add(1);
            return change;
        }
        let Some(target) = self.touchdown_phase(leg) else {
            change.verdict = Verdict::OutOfLimitsLearning;
            return change;
        };
        change.verdict = if interval < limits.0 {
            Verdict::TooSoon
        } else {
            Verdict::TooLate
        };
        // The phase should be `target` now, so the next zero phase is
        // (1 - target) periods away, or one more period if that is too soon.
        let mut lead = (1.0 - target) * period;
        while lead < min_lead_s {
            lead += period;
        }
        change.reset_lead_s = Some(lead);
        self.refractory = self.config.refractory_changes;
        change
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_phase_differences() {
        for (d, w) in [
            (0.0, 0.0),
            (0.7, -0.3),
            (-0.7, 0.3),
            (0.25, 0.25),
            (-0.25, -0.25),
        ] {
            assert!((wrap(d) - w).abs() < 1e-6, "{d}: {}", wrap(d));
        }
    }

    #[test]
    fn learns_then_resets_on_a_late_touchdown() {
        let mut t = ResetTrigger::new(ResetTriggerConfig::default()).unwrap();
        let period = 1.0;
        let mut leg = Leg::Left;
        // Steady walking: a change every half period, left at phase 0.1,
        // right at phase 0.6.
        t.on_support_change(leg, Some(period), Some(0.1), 0.2);
        for k in 0..8 {
            t.advance(0.5);
            leg = leg.other();
            let phase = if leg == Leg::Left { 0.1 } else { 0.6 };
            let c = t.on_support_change(leg, Some(period), Some(phase), 0.2);
            assert_eq!(c.verdict, Verdict::InLimits, "change {k}");
        }
        assert!((t.touchdown_phase(Leg::Right).unwrap() - 0.6).abs() < 1e-5);
        // The right foot lands 0.3 s late, at phase 0.9: reset so that the
        // phase is 0.6 now, i.e. the next zero phase 0.4 s from now.
        t.advance(0.8);
        let c = t.on_support_change(Leg::Right, Some(period), Some(0.9), 0.2);
        assert_eq!(c.verdict, Verdict::TooLate);
        assert!((c.reset_lead_s.unwrap() - 0.4).abs() < 1e-5);
        t.advance(0.5);
        let c = t.on_support_change(Leg::Left, Some(period), Some(0.1), 0.2);
        assert_eq!(c.verdict, Verdict::Refractory);
    }
}
