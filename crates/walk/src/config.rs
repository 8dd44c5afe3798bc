//! How a walk is run.

use cpg_core::{ControllerConfig, Joint, PAPER_DRIVEN_JOINTS, PAPER_HELD_JOINTS};
use nao_sim::SimOptions;

use crate::WalkError;

/// Everything about a walk except the CPG's genes.
#[derive(Debug, Clone)]
pub struct WalkConfig {
    /// Duration, s. Default 16, the paper's evaluation time.
    pub seconds: f64,
    /// The feedback: closed loop (phase resetting and pose control) by
    /// default, [`ControllerConfig::open_loop`] for none. The CPG runs
    /// once per control period (`sim.physics.control_period_s`, 10 ms: the NAO's
    /// motion board's 100 Hz), whatever the physics step.
    pub control: ControllerConfig,
    /// The body's simulation settings, terrain included. Default
    /// [`cpg_sim_options`].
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
    /// Seconds, after the start-up ramp, over which the gait's own mean
    /// trunk pitch is measured to become eq. 7's reference θ_ref; pose
    /// control acts only after that window. Default 0: θ_ref is the stand
    /// pose's pitch, as in the paper, and pose control acts from the first
    /// step. Why the option: a gait evolved open loop walks with its own
    /// lean (0.15–0.2 rad forward measured), and against the stand pose's
    /// pitch K1 = 10 shifts BIAS1 by 1–2 rad before any disturbance; against
    /// the gait's own mean it corrects only the disturbance. Measured on
    /// such a gait it still fell within 1–6 s of pose control starting, at
    /// K1 = ±3 and ±10, while a gait evolved closed loop needs pose control
    /// during the ramp and falls at 1.7 s with a 2 s window.
    pub pose_reference_s: f64,
    /// Stop as soon as the robot has fallen (the GA's early stop). Default true.
    pub stop_on_fall: bool,
    /// Pushes on the torso during the walk. Default none.
    pub pushes: Vec<Push>,
}

/// A push: an impulse on the torso's centre of mass (a disturbance the feedback must survive),
/// delivered within the step that begins at or after `at_s`, or spread over `duration_s` as a
/// steady force.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Push {
    /// Time of the push from the start of the walk, s.
    pub at_s: f64,
    /// The impulse, world frame (x forward, y left, z up), N s.
    pub impulse_n_s: [f32; 3],
    /// How long the push lasts, s. 0 (the default): a blow, within one step. Longer: a steady
    /// force of `impulse_n_s / duration_s` N from `at_s` on, each step taking the share of the
    /// impulse that falls within it (a hand leaning on the robot, a tow, wind).
    #[serde(default)]
    pub duration_s: f64,
}

impl Push {
    /// A blow of `impulse_n_s` at `at_s`.
    pub fn blow(at_s: f64, impulse_n_s: [f32; 3]) -> Self {
        Self {
            at_s,
            impulse_n_s,
            duration_s: 0.0,
        }
    }

    /// A steady force of `force_n` N from `at_s` for `duration_s` s.
    pub fn steady(at_s: f64, force_n: [f32; 3], duration_s: f64) -> Self {
        Self {
            at_s,
            impulse_n_s: force_n.map(|f| f * duration_s as f32),
            duration_s,
        }
    }

    /// The share of the impulse delivered in the step over `[start, end)` s, N s.
    pub(crate) fn impulse_within(&self, start: f64, end: f64) -> Option<[f32; 3]> {
        let share = if self.duration_s == 0.0 {
            if (start..end).contains(&self.at_s) {
                1.0
            } else {
                0.0
            }
        } else {
            let overlap = end.min(self.at_s + self.duration_s) - start.max(self.at_s);
            overlap.max(0.0) / self.duration_s
        };
        (share > 0.0).then(|| self.impulse_n_s.map(|j| j * share as f32))
    }
}

/// The simulation the CPG walks in: nao-sim's defaults with the joints cpg-core's network
/// drives required and those the paper holds locked at Table 2's angles (13 bodies).
pub fn cpg_sim_options() -> SimOptions {
    let driven = PAPER_DRIVEN_JOINTS.map(Joint::name);
    let held = PAPER_HELD_JOINTS.map(|(joint, angle)| (joint.name(), angle));
    SimOptions::reduced(&driven, &held)
}

impl Default for WalkConfig {
    fn default() -> Self {
        Self {
            seconds: 16.0,
            control: ControllerConfig::default(),
            sim: cpg_sim_options(),
            cpg_warmup_s: 3.0,
            ramp_s: 1.0,
            pitch_filter_s: 0.5,
            pose_reference_s: 0.0,
            stop_on_fall: true,
            pushes: Vec::new(),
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
            ("pose_reference_s", self.pose_reference_s),
        ] {
            if !(value.is_finite() && (0.0..=60.0).contains(&value)) {
                return bad(name, value, "must be in [0, 60] s");
            }
        }
        for push in &self.pushes {
            if !(push.at_s.is_finite() && push.at_s >= 0.0) {
                return bad("push at_s", push.at_s, "must be a finite time >= 0 s");
            }
            if let Some(&v) = push.impulse_n_s.iter().find(|v| !v.is_finite()) {
                return bad("push impulse_n_s", f64::from(v), "must be finite");
            }
            if !(push.duration_s.is_finite() && push.duration_s >= 0.0) {
                return bad(
                    "push duration_s",
                    push.duration_s,
                    "must be a finite time >= 0 s",
                );
            }
        }
        Ok(())
    }
}
