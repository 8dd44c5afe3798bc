//! One walk: sensors → feedback → CPG → joint targets → physics, every step.

use cpg_core::{
    ControllerStep, CpgController, CpgParams, Joint, PAPER_OSCILLATORS, PaperNetwork,
    Sensors as CpgSensors, TimeStep,
};
use nao_sim::{JointId, RobotModel, Sensors, Simulation, WalkMetrics, WalkRecorder};

use crate::{WalkConfig, WalkError, fitness};

/// What the observer of a walk sees after each step.
#[derive(Debug)]
pub struct StepView<'a> {
    /// Simulated time, s.
    pub time_s: f64,
    /// The simulation, after the step.
    pub sim: &'a Simulation,
    /// The sensors read after the step.
    pub sensors: &'a Sensors,
    /// What the controller did in this step.
    pub control: &'a ControllerStep<PAPER_OSCILLATORS>,
    /// The joint targets sent (after the start-up ramp), in the
    /// simulation's joint order.
    pub targets: &'a [f32],
}

/// The result of a walk.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkOutcome {
    /// Distance, velocity, deviation, fall, oscillation, the torso's path.
    pub metrics: WalkMetrics,
    /// How many phase resets the controller started.
    pub phase_resets: u32,
    /// The paper's fitness of this walk ([`fitness`]).
    pub fitness: f64,
}

/// A first-order low-pass filter.
#[derive(Debug, Clone, Copy)]
struct LowPass {
    alpha: f32,
    value: Option<f32>,
}

impl LowPass {
    fn new(dt: f64, time_constant: f64) -> Self {
        let alpha = if time_constant > 0.0 {
            (dt / (dt + time_constant)) as f32
        } else {
            1.0
        };
        Self { alpha, value: None }
    }

    /// Starts over from `value`, as if it had been the input all along.
    fn restart(&mut self, value: f32) {
        self.value = Some(value);
    }

    fn update(&mut self, x: f32) -> f32 {
        let v = match self.value {
            Some(v) => v + self.alpha * (x - v),
            None => x,
        };
        self.value = Some(v);
        v
    }
}

/// Walks the robot described by `model` with the CPG's genes `params`.
///
/// `observer` is called after every step (pass `&mut |_| {}` for none).
pub fn walk(
    model: &RobotModel,
    params: CpgParams,
    config: &WalkConfig,
    observer: &mut dyn FnMut(&StepView<'_>),
) -> Result<WalkOutcome, WalkError> {
    config.validate()?;
    let mut sim = Simulation::new(model, config.sim.clone())?;
    let dt_s = f64::from(config.sim.dt);
    let dt = TimeStep::new(config.sim.dt)?;

    // The CPG joints present in this body, and the stand pose they start from.
    let driven: Vec<(JointId, Joint, f32)> = Joint::ALL
        .into_iter()
        .filter_map(|j| {
            let id = sim.joint_index(j.name())?;
            Some((id, j, sim.targets()[id.0]))
        })
        .collect();
    if driven.is_empty() {
        return Err(WalkError::NoDrivenJoints);
    }

    let mut control = config.control;
    let first = sim.sensors();
    // Eq. 7's reference: the trunk pitch of the stand pose.
    control.pose.theta_ref = first.trunk_pitch;
    let mut cpg = CpgController::new(PaperNetwork::paper(params), control)?;
    let warmup = (config.cpg_warmup_s / dt_s).round() as usize;
    let idle = CpgSensors {
        left_foot_n: 0.0,
        right_foot_n: 0.0,
        trunk_pitch_rad: first.trunk_pitch,
        trunk_pitch_rate_rad_s: 0.0,
    };
    let mut open = CpgController::new(
        cpg.network().clone(),
        cpg_core::ControllerConfig::open_loop(),
    )?;
    for _ in 0..warmup {
        open.step(dt, &idle);
    }
    cpg.network_mut().set_states(open.network().states())?;

    let mut pitch = LowPass::new(dt_s, config.pitch_filter_s);
    let mut recorder = WalkRecorder::new();
    let mut sensors = first;
    recorder.record(&sim, &sensors);
    let steps = (config.seconds / dt_s).round() as usize;
    let ramp_steps = (config.ramp_s / dt_s).round().max(1.0);
    // Eq. 7's reference is the gait's own mean pitch over the window after
    // the ramp (see WalkConfig::pose_reference_s): until the window closes
    // the controller sees zero pitch error, afterwards the filtered pitch
    // relative to that mean.
    let reference_from = ramp_steps as usize;
    let reference_to = reference_from + (config.pose_reference_s / dt_s).round() as usize;
    let (mut pitch_sum, mut gait_pitch) = (0.0_f64, None);
    for step in 0..steps {
        if step == reference_to && reference_to != reference_from {
            let mean = (pitch_sum / (reference_to - reference_from) as f64) as f32;
            gait_pitch = Some(mean);
            // The filter starts over from the mean: otherwise the stand
            // pose's pitch, still in a slow filter, would be an error that
            // pose control corrects for seconds after it starts.
            pitch.restart(mean);
        }
        let filtered = pitch.update(sensors.trunk_pitch);
        let trunk_pitch_rad = match gait_pitch {
            Some(mean) => control.pose.theta_ref + (filtered - mean),
            None if reference_to == reference_from => filtered,
            None => {
                if step >= reference_from {
                    pitch_sum += f64::from(sensors.trunk_pitch);
                }
                control.pose.theta_ref
            }
        };
        let input = CpgSensors {
            left_foot_n: sensors.foot_total[0],
            right_foot_n: sensors.foot_total[1],
            trunk_pitch_rad,
            // The gyrometer's y axis is the trunk's lateral axis, about
            // which it pitches.
            trunk_pitch_rate_rad_s: sensors.gyro[1],
        };
        let out = cpg.step(dt, &input);
        let blend = ((step + 1) as f32 / ramp_steps as f32).min(1.0);
        for &(id, joint, stand) in &driven {
            let target = stand + blend * (out.network.targets[joint] - stand);
            sim.set_target_clamped(id, target);
        }
        let (start, end) = (step as f64 * dt_s, (step + 1) as f64 * dt_s);
        for [x, y, z] in config
            .pushes
            .iter()
            .filter_map(|p| p.impulse_within(start, end))
        {
            sim.push(nao_sim::rapier3d::math::Vector::new(x, y, z))?;
        }
        sim.step();
        sensors = sim.sensors();
        let fell = recorder.record(&sim, &sensors);
        observer(&StepView {
            time_s: sim.time(),
            sim: &sim,
            sensors: &sensors,
            control: &out,
            targets: sim.targets(),
        });
        if fell && config.stop_on_fall {
            break;
        }
    }
    let metrics = recorder.metrics();
    Ok(WalkOutcome {
        fitness: fitness(&metrics),
        phase_resets: cpg.resets(),
        metrics,
    })
}
