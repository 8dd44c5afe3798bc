//! The walk's controller without a physics engine (`Pilot`), and the simulated NAO's facts a
//! second engine needs to build the same robot: servo gains and limits, locked joints, stand
//! pose, the perturbed runs.

use std::path::PathBuf;

use cpg_core::{CpgParams, Joint, PAPER_HELD_JOINTS, Sensors};
use nao_sim::nao;
use nao_walk::{Pilot, WalkConfig};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors;
use crate::walk::{Body, feedback_arg, gait_arg, walk_arg};

/// The CPG controller of `walk`, stepped by hand: each control period, the
/// raw sensor readings in, the 12 joint targets (rad) to hold until the
/// next period out. It does what `walk` does around the CPG: the warm-up,
/// the start-up ramp from the stand pose, the pitch filter and eq. 7's
/// reference (set from the first reading).
///
/// `params` is `walk`'s; `spec` (a `nao_cpg.spec.WalkSpec`) is the walk whose
/// controller this is (its feedback, warm-up and ramp, control period), by
/// default the one `walk(params)` replays (for bare genes the paper's
/// feedback); `feedback` (a `nao_cpg.spec.Feedback`) replaces its feedback.
#[pyclass(name = "Pilot", module = "nao_cpg")]
#[derive(Debug)]
pub struct PyPilot {
    params: CpgParams,
    config: WalkConfig,
    stand: Vec<(Joint, f32)>,
    pilot: Option<Pilot>,
}

#[pymethods]
impl PyPilot {
    #[new]
    #[pyo3(signature = (params=None, feedback=None, *, spec=None))]
    fn new(
        params: Option<&Bound<'_, PyAny>>,
        feedback: Option<&Bound<'_, PyAny>>,
        spec: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let gait = gait_arg(params)?;
        let mut walk = match spec {
            Some(spec) => walk_arg(spec)?,
            None => gait.replay_walk(),
        };
        if let Some(feedback) = feedback {
            walk.feedback = feedback_arg(feedback)?;
        }
        let config = walk.config().map_err(|e| errors::invalid(e.to_string()))?;
        let pose: std::collections::HashMap<&str, f32> = nao::STAND_POSE.into_iter().collect();
        let stand = Joint::ALL
            .into_iter()
            .map(|j| (j, pose.get(j.name()).copied().unwrap_or(0.0)))
            .collect();
        Ok(Self {
            params: gait.params,
            config,
            stand,
            pilot: None,
        })
    }

    /// The 12 driven joints, in the order of `step`'s targets.
    #[getter]
    fn joint_names(&self) -> Vec<&'static str> {
        self.stand.iter().map(|(j, _)| j.name()).collect()
    }

    /// The driven joints' stand angles, rad, the targets the ramp starts from.
    #[getter]
    fn stand<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_iter(py, self.stand.iter().map(|&(_, q)| q))
    }

    /// The control period, s: how long each `step`'s targets are held.
    #[getter]
    fn control_dt(&self) -> f32 {
        self.config.sim.physics.control_period_s
    }

    /// Phase resets started so far.
    #[getter]
    fn phase_resets(&self) -> u32 {
        self.pilot.as_ref().map_or(0, |p| p.controller().resets())
    }

    /// One control period: foot forces (N), trunk pitch (rad, positive
    /// leaning forward) and its rate (rad/s), read at the period's start;
    /// returns the joint targets (rad, float32) in `joint_names` order. The
    /// first call's reading is the robot standing before the walk.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        left_foot_n: f32,
        right_foot_n: f32,
        trunk_pitch_rad: f32,
        trunk_pitch_rate_rad_s: f32,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let sensors = Sensors {
            left_foot_n,
            right_foot_n,
            trunk_pitch_rad,
            trunk_pitch_rate_rad_s,
        };
        if self.pilot.is_none() {
            if !trunk_pitch_rad.is_finite() {
                return Err(errors::invalid(format!(
                    "the first reading's trunk_pitch_rad is {trunk_pitch_rad}: eq. 7's reference \
                     must be finite"
                )));
            }
            let pilot = self
                .config
                .pilot_config()
                .map_err(|e| errors::invalid(e.to_string()))
                .and_then(|config| {
                    Pilot::new(self.params, &config, &self.stand, &sensors)
                        .map_err(|e| errors::invalid(e.to_string()))
                })?;
            self.pilot = Some(pilot);
        }
        let mut targets = vec![0.0; self.stand.len()];
        if let Some(pilot) = self.pilot.as_mut() {
            pilot.step(&sensors, &mut targets);
        }
        Ok(targets.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Pilot(control_dt={}, started={})",
            self.config.sim.physics.control_period_s,
            self.pilot.is_some()
        )
    }
}

/// The servo of every actuated joint of the robot `walk` simulates (the
/// built-in NAO, or `urdf`): a list of dicts with `name`, `kp` (N m/rad),
/// `kd` (N m s/rad), `effort_nm`, `stall_nm`, `velocity_rad_s` (the
/// no-load speed of the torque-speed line), `lower`, `upper` (rad),
/// `armature` (kg m^2), and the physics settings as `dt`,
/// `control_period_s`, `speed_limited` of each.
#[pyfunction]
#[pyo3(signature = (urdf=None))]
pub fn servo_model(py: Python<'_>, urdf: Option<PathBuf>) -> PyResult<Bound<'_, PyList>> {
    let body = Body::load(py, urdf)?;
    let options = nao_walk::cpg_sim_options();
    let locked: Vec<&str> = options
        .locked_joints
        .iter()
        .map(|(n, _)| n.as_str())
        .collect();
    let out = PyList::empty(py);
    for joint in body.model.joints.iter().filter(|j| {
        j.kind != nao_sim::JointKind::Fixed
            && j.mimic.is_none()
            && !locked.contains(&j.name.as_str())
    }) {
        let stall = options
            .stall_torques
            .iter()
            .find(|(n, _)| *n == joint.name)
            .map_or(joint.limits.effort, |(_, t)| *t);
        let d = PyDict::new(py);
        d.set_item("name", &joint.name)?;
        d.set_item("kp", options.physics.motor_stiffness)?;
        d.set_item("kd", options.physics.motor_damping)?;
        d.set_item("effort_nm", joint.limits.effort)?;
        d.set_item("stall_nm", stall)?;
        d.set_item("velocity_rad_s", joint.limits.velocity)?;
        d.set_item("lower", joint.limits.lower)?;
        d.set_item("upper", joint.limits.upper)?;
        d.set_item("armature", options.physics.armature)?;
        d.set_item("speed_limited", options.physics.speed_limited)?;
        d.set_item("dt", options.physics.dt)?;
        d.set_item("control_period_s", options.physics.control_period_s)?;
        out.append(d)?;
    }
    Ok(out)
}

/// The joints the simulation holds still, name -> angle (rad).
#[pyfunction]
pub fn locked_joints(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    angles(py, &PAPER_HELD_JOINTS.map(|(joint, q)| (joint.name(), q)))
}

/// The stand pose the walks start from, name -> angle (rad).
#[pyfunction]
pub fn stand_pose(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    angles(py, &nao::STAND_POSE)
}

/// A dict of joint angles, in the table's order.
fn angles<'py>(py: Python<'py>, table: &[(&str, f32)]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for &(name, q) in table {
        d.set_item(name, q)?;
    }
    Ok(d)
}

/// A blow as `walk(pushes=)` takes it: `(at_s, (jx, jy, jz))`, the impulse in N s.
type Blow = (f64, (f32, f32, f32));

/// The pushes of perturbed runs 0..n (run 0 none, the nominal walk), each a
/// list of blows.
#[pyfunction]
pub fn perturbations(n: usize) -> PyResult<Vec<Vec<Blow>>> {
    if n > 10_000 {
        return Err(errors::invalid(format!(
            "{n} perturbed runs is more than 10000"
        )));
    }
    Ok(nao_walk::ensemble::perturbations(n)
        .into_iter()
        .map(|pushes| {
            pushes
                .into_iter()
                .map(|p| {
                    let [x, y, z] = p.impulse_n_s;
                    (p.at_s, (x, y, z))
                })
                .collect()
        })
        .collect())
}
