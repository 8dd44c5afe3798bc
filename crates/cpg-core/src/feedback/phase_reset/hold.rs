//! [`ResetMethod::Hold`](super::ResetMethod::Hold): the pacemaker held
//! through its feedback inputs `f1`, `f2` and released at zero phase (paper
//! §3.1, Fig. 5).
//!
//! The paper switches the pacemaker's neurons off with negative feedback
//! for a controlled time and then on again, so that its output restarts at
//! the required phase. Here that idea is made exact: while a reset is held,
//! the feedback
//!
//! 1. cancels the neuron's own dynamics and sets each membrane potential `u`
//!    to a commanded value within a few steps (feedback linearisation of
//!    eqs. 1–2 with the input held over the step), and
//! 2. chooses those commanded values so that the adaptation variables `v`
//!    converge on the limit cycle's zero-phase state: a neuron whose `v` is
//!    too high is switched off (`u < 0`, negative feedback, `v` decays), one
//!    whose `v` is too low fires harder;
//! 3. in the last moments, sets both `u` to their zero-phase values, the
//!    flexor a hair below the extensor so that the output is just negative.
//!
//! At the requested instant the feedback returns to zero: the pacemaker is
//! then on its limit cycle at zero phase, its output crosses upward right
//! away, and the slaves, which follow the pacemaker, fall into step.

use crate::math::exp_neg;
use crate::oscillator::{
    Coupling, Feedback, LimitCycle, OscillatorParams, OscillatorState, TimeConstants, TimeStep,
    firing,
};
use crate::{CpgError, Real};

/// Tuning of the [`PhaseResetter`]. Defaults are documented per field.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PhaseResetConfig {
    /// Fraction of the remaining error in `u` removed per control step, in
    /// (0, 1]. Default 0.5.
    pub track_gain: Real,
    /// Gain `G` of the adaptation steering `y = v* + G (v* - v)`: `v`
    /// converges `1 + G` times faster than by itself. Default 4.
    pub steer_gain: Real,
    /// How long before release both `u` are set to their zero-phase values,
    /// as a fraction of the period. Default 0.04.
    pub align_fraction: Real,
    /// The shortest lead time a reset accepts, as a fraction of the period.
    /// Default 0.2; with less, `v` cannot reach the cycle and the phase
    /// after release is off.
    pub min_lead_fraction: Real,
}

impl Default for PhaseResetConfig {
    fn default() -> Self {
        Self {
            track_gain: 0.5,
            steer_gain: 4.0,
            align_fraction: 0.04,
            min_lead_fraction: 0.2,
        }
    }
}

impl PhaseResetConfig {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), CpgError> {
        let bad = |name, value, requirement| CpgError::InvalidControllerParameter {
            name,
            value,
            requirement,
        };
        if !(self.track_gain > 0.0 && self.track_gain <= 1.0) {
            return Err(bad("track_gain", self.track_gain, "must be in (0, 1]"));
        }
        if !(self.steer_gain >= 0.0 && self.steer_gain.is_finite()) {
            return Err(bad(
                "steer_gain",
                self.steer_gain,
                "must be >= 0 and finite",
            ));
        }
        if !(self.align_fraction > 0.0 && self.align_fraction < 0.5) {
            return Err(bad(
                "align_fraction",
                self.align_fraction,
                "must be in (0, 0.5)",
            ));
        }
        if !(self.min_lead_fraction >= self.align_fraction && self.min_lead_fraction <= 2.0) {
            return Err(bad(
                "min_lead_fraction",
                self.min_lead_fraction,
                "must be in [align_fraction, 2]",
            ));
        }
        Ok(())
    }
}

/// Drives the pacemaker to zero phase at a requested instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseResetter {
    config: PhaseResetConfig,
    cycle: LimitCycle,
    /// Seconds left until release, while a reset is held.
    remaining: Option<Real>,
}

/// What the resetter did in one control step, term by term.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ResetStep {
    /// The feedback to apply to the pacemaker over this step.
    pub feedback: Feedback,
    /// The membrane potentials commanded for the end of this step
    /// (`u1`, `u2`), while holding.
    pub command: Option<(Real, Real)>,
    /// Whether this step released the pacemaker (the reset is complete and
    /// the zero phase follows now).
    pub released: bool,
}

impl ResetStep {
    const IDLE: Self = Self {
        feedback: Feedback::NONE,
        command: None,
        released: false,
    };
}

impl PhaseResetter {
    /// A resetter for oscillators with these parameters (it measures their
    /// limit cycle once, see [`LimitCycle::of`]).
    pub fn new(params: &OscillatorParams, config: PhaseResetConfig) -> Result<Self, CpgError> {
        // A bad config is refused before the cycle's 20 000 integration steps, not after.
        config.validate()?;
        Self::with_limit_cycle(LimitCycle::of(params)?, config)
    }

    /// A resetter for oscillators whose limit cycle is `cycle` (as [`LimitCycle::of`] measured
    /// it): for a caller that builds many, since measuring takes 20 000 integration steps.
    pub fn with_limit_cycle(cycle: LimitCycle, config: PhaseResetConfig) -> Result<Self, CpgError> {
        config.validate()?;
        Ok(Self {
            config,
            cycle,
            remaining: None,
        })
    }

    /// The limit cycle the resetter steers to.
    pub fn limit_cycle(&self) -> &LimitCycle {
        &self.cycle
    }

    /// The configuration.
    pub fn config(&self) -> &PhaseResetConfig {
        &self.config
    }

    /// Whether a reset is being held.
    pub fn is_active(&self) -> bool {
        self.remaining.is_some()
    }

    /// The shortest lead time accepted at a given period.
    pub fn min_lead(&self, period_s: Real) -> Real {
        self.config.min_lead_fraction * period_s
    }

    /// Asks for the pacemaker's next zero phase `lead_s` seconds from now,
    /// replacing any reset in progress. `period_s` is the current period.
    pub fn request(&mut self, lead_s: Real, period_s: Real) -> Result<(), CpgError> {
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(CpgError::InvalidControllerParameter {
                name: "period_s",
                value: period_s,
                requirement: "must be > 0 and finite",
            });
        }
        let min_s = self.min_lead(period_s);
        if !(lead_s.is_finite() && lead_s >= min_s) {
            return Err(CpgError::ResetTooSoon {
                requested_s: lead_s,
                min_s,
            });
        }
        self.remaining = Some(lead_s);
        Ok(())
    }

    /// Abandons a reset in progress.
    pub fn cancel(&mut self) {
        self.remaining = None;
    }

    /// The feedback for the next control step of length `dt`, given the
    /// pacemaker's state and coupling (none for a pacemaker) at its start.
    pub fn step(
        &mut self,
        dt: TimeStep,
        x: &OscillatorState,
        params: &OscillatorParams,
        tc: TimeConstants,
        coupling: Coupling,
    ) -> ResetStep {
        let Some(remaining) = self.remaining else {
            return ResetStep::IDLE;
        };
        let h = dt.seconds();
        // Release at the step boundary nearest the requested instant.
        if remaining < 0.5 * h {
            self.remaining = None;
            return ResetStep {
                released: true,
                ..ResetStep::IDLE
            };
        }
        self.remaining = Some(remaining - h);

        let z = self.cycle.zero_phase_state;
        let period = self.cycle.period(tc.tau / params.tau0);
        let (u1_cmd, u2_cmd) = if remaining <= self.config.align_fraction * period {
            // A hair apart, flexor below extensor: the output is just
            // negative at release and crosses upward as the cycle resumes.
            let eps = 1e-3 * params.ue.abs();
            (z.u1.max(z.u2) + eps, z.u1.max(z.u2) - eps)
        } else {
            let g = self.config.steer_gain;
            let off = -0.25 * params.ue.abs();
            let steer = |v: Real, v_target: Real| {
                let y = v_target + g * (v_target - v);
                if y > 0.0 { y } else { off }
            };
            (steer(x.v1, z.v1), steer(x.v2, z.v2))
        };

        // With f held over the step, tau u' = -u + c + f relaxes u toward
        // c + f with time constant tau, so a step moves u by
        // (1 - e^{-h/tau}) (c + f - u). Choose f so that this move is
        // `track_gain` of the way to the command.
        let k = self.config.track_gain / (1.0 - exp_neg(-h * tc.inv_tau));
        let c1 =
            -params.w0 * firing(x.u2) - params.beta * x.v1 + params.ue + params.a * coupling.s1;
        let c2 =
            -params.w0 * firing(x.u1) - params.beta * x.v2 + params.ue + params.a * coupling.s2;
        let f1 = x.u1 - c1 + k * (u1_cmd - x.u1);
        let f2 = x.u2 - c2 + k * (u2_cmd - x.u2);
        ResetStep {
            feedback: Feedback { f1, f2 },
            command: Some((u1_cmd, u2_cmd)),
            released: false,
        }
    }
}
