//! How a walk is run.

use cpg_core::ControllerConfig;
use nao_sim::SimOptions;

use crate::WalkError;

/// Everything about a walk except the CPG's genes.
#[derive(Debug, Clone)]
pub struct WalkConfig {
    /// Duration, s. Default 16, the paper's evaluation time.
    pub seconds: f64,
    /// The feedback: closed loop (phase resetting and pose control) by
    /// default, [`ControllerConfig::open_loop`] for none. The CPG runs at
    /// the simulation's rate (100 Hz at the default 10 ms step, the NAO's
    /// own motion-control rate), one controller step per physics step.
    pub control: ControllerConfig,
    /// The body's simulation settings, terrain included.
    pub sim: SimOptions,
    /// Seconds the CPG runs on its own before the walk, so that it starts
    /// on its limit cycle rather than in its start-up transient. Default 3.
    pub cpg_warmup_s: f64,
    /// Seconds over which the joint targets blend from the stand pose into
    /// the CPG's, so the gait does not start with a jump. Default 1.
    pub ramp_s: f64,
    /// Time constant of the low-pass filter on the trunk pitch that the
    /// pose controller sees, s. Default 0.5: eq. 7's K1 = 10 would turn
    /// the pitch's oscillation within each step into a ±0.3 rad swing of
    /// BIAS1, so it acts on the pitch averaged over about a step. 0
    /// disables the filter.
    pub pitch_filter_s: f64,
    /// Stop as soon as the robot has fallen (the GA's early stop). Default true.
    pub stop_on_fall: bool,
}

impl Default for WalkConfig {
    fn default() -> Self {
        Self {
            seconds: 16.0,
            control: ControllerConfig::default(),
            sim: SimOptions::default(),
            cpg_warmup_s: 3.0,
            ramp_s: 1.0,
            pitch_filter_s: 0.5,
            stop_on_fall: true,
        }
    }
}

impl WalkConfig {
    /// Checks the walk's own settings (the simulation checks its own).
    pub fn validate(&self) -> Result<(), WalkError> {
        let bad = |name, value, requirement| {
            Err(WalkError::InvalidSetting {
                name,
                value,
                requirement,
            })
        };
        if !(self.seconds.is_finite() && self.seconds > 0.0 && self.seconds <= 3600.0) {
            return bad("seconds", self.seconds, "must be in (0, 3600]");
        }
        for (name, value) in [
            ("cpg_warmup_s", self.cpg_warmup_s),
            ("ramp_s", self.ramp_s),
            ("pitch_filter_s", self.pitch_filter_s),
        ] {
            if !(value.is_finite() && (0.0..=60.0).contains(&value)) {
                return bad(name, value, "must be in [0, 60] s");
            }
        }
        Ok(())
    }
}
