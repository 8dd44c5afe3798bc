//! The controller side of a walk, free of any physics engine: cpg-core's [`Pilot`] set up from
//! a [`WalkConfig`]. Rapier's walk ([`crate::walk`]), the MuJoCo cross-check (through the
//! Python bindings) and the firmware drive their robots with it.

use cpg_core::TimeStep;
pub use cpg_core::{Pilot, PilotConfig};

use crate::{WalkConfig, WalkError};

impl WalkConfig {
    /// The pilot's settings for this walk: its times in control periods.
    pub fn pilot_config(&self) -> Result<PilotConfig, WalkError> {
        self.validate()?;
        let period = self.sim.physics.control_period_s;
        let dt_s = f64::from(period);
        let steps = |seconds: f64| (seconds / dt_s).round() as u32;
        Ok(PilotConfig {
            control: self.control,
            dt: TimeStep::new(period)?,
            warmup_steps: steps(self.cpg_warmup_s),
            ramp_steps: steps(self.ramp_s).max(1),
            pose_reference_steps: steps(self.pose_reference_s),
            pitch_filter_s: self.pitch_filter_s,
        })
    }
}
