//! One walk: sensors → feedback → CPG → joint targets → physics, every control period.

use std::sync::OnceLock;

use cpg_core::{
    ControllerStep, CpgError, CpgParams, Joint, LimitCycle, PAPER_OSCILLATORS,
    Sensors as CpgSensors,
};
use nao_sim::{JointId, RobotModel, Sensors, Simulation, WalkMetrics, WalkRecorder};

use crate::firmware::{FirmwareOptions, FirmwarePilot, FirmwareReport};
use crate::{Pilot, WalkConfig, WalkError, fitness};

/// Who computes a walk's joint targets.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum Controller {
    /// cpg-core's pilot in this process.
    #[default]
    Host,
    /// The same pilot in the controller firmware, on an emulated Cortex-M4F.
    Firmware(FirmwareOptions),
}

/// A started controller.
enum Driver {
    Host(Box<Pilot>),
    Firmware(Box<FirmwarePilot>),
}

impl Driver {
    fn step(
        &mut self,
        sensors: &CpgSensors,
        targets: &mut [f32],
    ) -> Result<ControllerStep<PAPER_OSCILLATORS>, WalkError> {
        match self {
            Self::Host(pilot) => Ok(pilot.step(sensors, targets)),
            Self::Firmware(pilot) => Ok(pilot.step(sensors, targets)?),
        }
    }

    fn resets(&self) -> u32 {
        match self {
            Self::Host(pilot) => pilot.controller().resets(),
            Self::Firmware(pilot) => pilot.resets(),
        }
    }
}

/// What the controller reads of the simulated sensors.
fn cpg_input(sensors: &Sensors) -> CpgSensors {
    CpgSensors {
        left_foot_n: sensors.foot_total[0],
        right_foot_n: sensors.foot_total[1],
        trunk_pitch_rad: sensors.trunk_pitch,
        // The gyrometer's y axis is the trunk's lateral axis, about which it pitches.
        trunk_pitch_rate_rad_s: sensors.gyro[1],
    }
}

/// What the observer of a walk sees after each control period.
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
    /// What the firmware reported, when it was the controller.
    pub firmware: Option<FirmwareReport>,
}

/// Walks the robot described by `model` with the CPG's genes `params`.
///
/// `observer` is called after every control period (pass `&mut |_| {}` for none).
pub fn walk(
    model: &RobotModel,
    params: CpgParams,
    config: &WalkConfig,
    observer: &mut dyn FnMut(&StepView<'_>),
) -> Result<WalkOutcome, WalkError> {
    walk_with(model, params, config, &Controller::Host, observer)
}

/// [`Pilot::limit_cycle`], measured once per process: it is the same for every walk, and
/// measuring it twice per walk took 4% of a search.
fn paper_limit_cycle() -> Result<LimitCycle, CpgError> {
    static CYCLE: OnceLock<Result<LimitCycle, CpgError>> = OnceLock::new();
    *CYCLE.get_or_init(Pilot::limit_cycle)
}

/// [`walk`] with the joint targets computed by `controller`.
pub fn walk_with(
    model: &RobotModel,
    params: CpgParams,
    config: &WalkConfig,
    controller: &Controller,
    observer: &mut dyn FnMut(&StepView<'_>),
) -> Result<WalkOutcome, WalkError> {
    config.validate()?;
    let mut sim = Simulation::new(model, config.sim.clone())?;
    let dt_s = f64::from(config.sim.physics.dt);

    // The CPG joints present in this body, and the stand pose they start from.
    let driven: Vec<(JointId, Joint, f32)> = Joint::ALL
        .into_iter()
        .filter_map(|j| {
            let id = sim.joint_index(j.name())?;
            Some((id, j, sim.targets()[id.0]))
        })
        .collect();
    let stand: Vec<(Joint, f32)> = driven.iter().map(|&(_, j, q)| (j, q)).collect();
    let mut sensors = sim.sensors();
    let first = cpg_input(&sensors);
    let pilot_config = config.pilot_config()?;
    let mut pilot = match controller {
        Controller::Host => Driver::Host(Box::new(Pilot::with_limit_cycle(
            params,
            &pilot_config,
            &stand,
            &first,
            paper_limit_cycle()?,
        )?)),
        Controller::Firmware(options) => Driver::Firmware(Box::new(FirmwarePilot::start(
            options,
            params,
            &pilot_config,
            &stand,
            &first,
        )?)),
    };
    let mut targets = vec![0.0; driven.len()];
    let mut recorder = WalkRecorder::new();
    recorder.record(&sim, &sensors);
    let periods =
        (config.seconds / f64::from(config.sim.physics.control_period_s)).round() as usize;
    let per_period = sim.steps_per_control();
    for _ in 0..periods {
        let out = pilot.step(&cpg_input(&sensors), &mut targets)?;
        for (&(id, _, _), &q) in driven.iter().zip(&targets) {
            sim.set_target_clamped(id, q);
        }
        // Pushes at the physics step's resolution; the targets are held for the period.
        for _ in 0..per_period {
            let start = sim.time();
            for [x, y, z] in config
                .pushes
                .iter()
                .filter_map(|p| p.impulse_within(start, start + dt_s))
            {
                sim.push(nao_sim::rapier3d::math::Vector::new(x, y, z))?;
            }
            sim.step();
        }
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
    if let Driver::Firmware(f) = &mut pilot {
        f.finish()?;
    }
    Ok(WalkOutcome {
        fitness: fitness(&metrics),
        phase_resets: pilot.resets(),
        metrics,
        firmware: match pilot {
            Driver::Host(_) => None,
            Driver::Firmware(f) => Some(f.report().clone()),
        },
    })
}
