//! The controller as a robot runs it: the CPG's warm-up before the walk, the ramp from the
//! stand pose into the CPG's targets, and the trunk pitch filtered and measured against the
//! gait's own mean for eq. 7 ([`PitchReference`]). One control period in: the raw sensor
//! readings; out: the targets of the driven joints.
//!
//! The host's simulated walks and the firmware run this same type, so that the image that is
//! flashed computes what the simulation was tuned with, bit for bit.

use crate::feedback::PitchReference;
use crate::{
    ControllerConfig, ControllerStep, CpgController, CpgError, CpgParams, JOINT_COUNT, Joint,
    JointAngles, LimitCycle, OscillatorParams, PAPER_OSCILLATORS, PaperNetwork, Real, Sensors,
    TimeStep,
};

/// How the pilot starts a walk and conditions the pitch. Step counts are in control periods.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PilotConfig {
    /// The feedback (its pose reference θ_ref is replaced by the first reading's pitch).
    pub control: ControllerConfig,
    /// The control period.
    pub dt: TimeStep,
    /// Periods the CPG runs open loop on a robot standing still before the walk, so that the
    /// walk starts on its limit cycle rather than in its start-up transient.
    pub warmup_steps: u32,
    /// Periods over which the targets blend from the stand pose into the CPG's; at least 1.
    pub ramp_steps: u32,
    /// Periods after the ramp over which the gait's own mean pitch is measured to become
    /// eq. 7's reference; 0: the stand pose's pitch, as in the paper.
    pub pose_reference_steps: u32,
    /// Time constant of the low-pass filter on the pitch that pose control sees, s; 0: none.
    /// In `f64` so that every target computes the filter's factor with the same bits.
    pub pitch_filter_s: f64,
}

/// The CPG controller of a walk with its start-up (see the module's documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Pilot {
    cpg: CpgController<PAPER_OSCILLATORS>,
    dt: TimeStep,
    /// The driven joints in the order of the targets; the first `joint_count` are used.
    joints: [Joint; JOINT_COUNT],
    joint_count: u8,
    /// Their stand angles, rad.
    stand: JointAngles,
    pitch: PitchReference,
    step: u32,
    ramp_steps: u32,
}

impl Pilot {
    /// A pilot for the genes `params`, driving `joints` (each once, at most [`JOINT_COUNT`])
    /// from their stand angles (rad). `first` is the reading of the robot standing before the
    /// walk: its trunk pitch is eq. 7's reference, as the paper's stand pose is.
    pub fn new(
        params: CpgParams,
        config: &PilotConfig,
        joints: &[(Joint, Real)],
        first: &Sensors,
    ) -> Result<Self, CpgError> {
        let cycle = Self::limit_cycle()?;
        Self::with_limit_cycle(params, config, joints, first, cycle)
    }

    /// The limit cycle of the paper's oscillators (Table 1, whatever the genes), which every
    /// pilot's phase resetting steers to: measured by integration, so worth keeping by a caller
    /// that starts many walks ([`Self::with_limit_cycle`]).
    pub fn limit_cycle() -> Result<LimitCycle, CpgError> {
        LimitCycle::of(&OscillatorParams::TABLE_1)
    }

    /// [`Self::new`] with [`Self::limit_cycle`] given, not measured again.
    pub fn with_limit_cycle(
        params: CpgParams,
        config: &PilotConfig,
        joints: &[(Joint, Real)],
        first: &Sensors,
        cycle: LimitCycle,
    ) -> Result<Self, CpgError> {
        if joints.is_empty() || joints.len() > JOINT_COUNT {
            return Err(CpgError::InvalidDrivenJoints {
                count: joints.len(),
            });
        }
        if let Some(i) = (1..joints.len()).find(|&i| joints[..i].iter().any(|j| j.0 == joints[i].0))
        {
            return Err(CpgError::JointListedTwice { joint: joints[i].0 });
        }
        if let Some(&(joint, _)) = joints.iter().find(|j| !j.1.is_finite()) {
            return Err(CpgError::StandAngleNotFinite { joint });
        }
        if !first.trunk_pitch_rad.is_finite() {
            return Err(CpgError::InvalidControllerParameter {
                name: "first trunk_pitch_rad",
                value: first.trunk_pitch_rad,
                requirement: "eq. 7's reference must be finite",
            });
        }
        if config.ramp_steps == 0 {
            return Err(CpgError::InvalidControllerParameter {
                name: "ramp_steps",
                value: 0.0,
                requirement: "must be at least 1",
            });
        }
        let dt = config.dt;
        // Eq. 7's reference is learned over the window after the ramp.
        let pitch = PitchReference::new(
            first.trunk_pitch_rad,
            dt,
            config.pitch_filter_s,
            config.ramp_steps,
            config.pose_reference_steps,
        )?;
        let mut control = config.control;
        control.pose.theta_ref = first.trunk_pitch_rad;
        let mut cpg = CpgController::with_limit_cycle(PaperNetwork::paper(params), control, cycle)?;
        // Open loop on a robot standing still: the walk starts on the CPG's limit cycle.
        let idle = Sensors {
            left_foot_n: 0.0,
            right_foot_n: 0.0,
            trunk_pitch_rad: first.trunk_pitch_rad,
            trunk_pitch_rate_rad_s: 0.0,
        };
        let mut open = CpgController::with_limit_cycle(
            cpg.network().clone(),
            ControllerConfig::open_loop(),
            cycle,
        )?;
        for _ in 0..config.warmup_steps {
            open.step(dt, &idle);
        }
        cpg.network_mut().set_states(open.network().states())?;
        let mut driven = Joint::ALL;
        let mut stand = JointAngles([0.0; JOINT_COUNT]);
        for (slot, &(joint, angle)) in driven.iter_mut().zip(joints) {
            *slot = joint;
            stand.0[joint.index()] = angle;
        }
        Ok(Self {
            cpg,
            dt,
            joints: driven,
            stand,
            joint_count: joints.len() as u8,
            pitch,
            step: 0,
            ramp_steps: config.ramp_steps,
        })
    }

    /// The driven joints, in the order of the targets.
    pub fn joints(&self) -> &[Joint] {
        &self.joints[..usize::from(self.joint_count)]
    }

    /// The stand angle of `joint`, rad (0 for joints not driven).
    pub fn stand_angle(&self, joint: Joint) -> Real {
        self.stand[joint]
    }

    /// The control period, s.
    pub fn period_s(&self) -> Real {
        self.dt.seconds()
    }

    /// The CPG controller (its network, its resets).
    pub fn controller(&self) -> &CpgController<PAPER_OSCILLATORS> {
        &self.cpg
    }

    /// One control period: `sensors` are the raw readings at its start (the trunk pitch
    /// unfiltered); writes the targets to hold until the next one into `targets`, rad, in
    /// [`Self::joints`] order (extra entries are left alone), and returns what the controller
    /// did.
    pub fn step(
        &mut self,
        sensors: &Sensors,
        targets: &mut [Real],
    ) -> ControllerStep<PAPER_OSCILLATORS> {
        let step = self.step;
        let input = Sensors {
            trunk_pitch_rad: self.pitch.pitch(sensors.trunk_pitch_rad),
            ..*sensors
        };
        let out = self.cpg.step(self.dt, &input);
        let blend = ((step as Real + 1.0) / self.ramp_steps as Real).min(1.0);
        for (target, &joint) in targets.iter_mut().zip(self.joints()) {
            let stand = self.stand[joint];
            *target = stand + blend * (out.network.targets[joint] - stand);
        }
        self.step = self.step.saturating_add(1);
        out
    }
}
