//! The CPG walking the simulated NAO (`nao-walk` on `nao-sim`): `walk`,
//! its `WalkResult`, and the GA's built-in walk fitness (`walk_fitness`,
//! `ga_run_walk`, `ga_resume_walk`).
//!
//! # Threads
//! A walk runs with the GIL released. The walk fitness is pure Rust, so a
//! population is evaluated in parallel on a rayon pool of the caller's size
//! (see [`crate::parallel`]), the GIL released, Ctrl-C checked every 50 ms.
//!
//! # The fitness's evaluation
//! As the CLI's `evolve` does (and the paper, §2.3): open loop, on flat
//! ground, `seconds` long, stopping at a fall; the fitness is eq. 6 on the
//! walk's metrics. It ignores the evaluation seed (a walk is deterministic),
//! so `walk_fitness` is a pure function of the genes.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use cpg_core::feedback::GyroFeedback;
use cpg_core::{ControllerConfig, CpgError, CpgParams, GENE_COUNT, Topology};
use ga::{Bounds, Ga};
use nao_sim::{CourseSpec, ObstacleCourse, RobotModel, Simulation};
use nao_walk::spec::{Experiment, SearchSpec, WalkSpec};
use nao_walk::{Push, StepView, WalkConfig, WalkError, WalkFitness, gene_bounds};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayLike2, PyArrayMethods,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::arrays;
use crate::errors::{self, Kind};
use crate::ga::{PyGaResult, Settings, create_checkpoint_dir, result};
use crate::network::{PyCpgParams, narrow, params_from_genes};
use crate::parallel::{self, Stop, Stoppable};

/// The text of the file at `path`: an `InputFileError` if it cannot be
/// read, an error of `kind` (with the path) if it is not UTF-8 text.
fn read_text(py: Python<'_>, path: &Path, what: &str, kind: Kind) -> PyResult<String> {
    match std::fs::read_to_string(path) {
        Ok(text) => Ok(text),
        Err(e) if e.kind() == std::io::ErrorKind::InvalidData => Err(errors::with_path(
            py,
            kind,
            format!("{what} {}: not UTF-8 text", path.display()),
            Some(path),
        )),
        Err(e) => Err(errors::input_file(py, what, path, &e)),
    }
}

/// The robot a walk uses: the built-in NAO, or a URDF file.
pub(crate) struct Body {
    pub(crate) model: RobotModel,
    /// The URDF file, `None` for the built-in NAO.
    path: Option<PathBuf>,
}

/// The built-in NAO, parsed once.
fn builtin() -> PyResult<RobotModel> {
    static MODEL: OnceLock<Result<RobotModel, String>> = OnceLock::new();
    match MODEL.get_or_init(|| nao_sim::nao::model().map_err(|e| e.to_string())) {
        Ok(m) => Ok(m.clone()),
        Err(e) => Err(Python::attach(|py| {
            errors::with_path(
                py,
                Kind::RobotModel,
                format!("the built-in NAO model is invalid: {e}"),
                None,
            )
        })),
    }
}

impl Body {
    /// Reads and checks the URDF at `path`, or takes the built-in NAO.
    pub(crate) fn load(py: Python<'_>, path: Option<PathBuf>) -> PyResult<Self> {
        let Some(path) = path else {
            return Ok(Self {
                model: builtin()?,
                path: None,
            });
        };
        let text = read_text(py, &path, "robot model (URDF)", Kind::RobotModel)?;
        let model = RobotModel::from_str(&text).map_err(|e| {
            errors::with_path(
                py,
                Kind::RobotModel,
                format!("robot model {}: {e}", path.display()),
                Some(&path),
            )
        })?;
        Ok(Self {
            model,
            path: Some(path),
        })
    }

    fn name(&self) -> String {
        self.path.as_ref().map_or_else(
            || "the built-in NAO".to_owned(),
            |p| p.display().to_string(),
        )
    }

    /// The Python exception for an error of a walk of this body.
    fn error(&self, py: Python<'_>, err: WalkError) -> PyErr {
        match err {
            WalkError::Sim(e) => self.sim_error(py, e),
            WalkError::Cpg(e) => errors::cpg(e),
            WalkError::NoDrivenJoints => errors::with_path(
                py,
                Kind::RobotModel,
                format!("robot model {}: {err}", self.name()),
                self.path.as_deref(),
            ),
            _ => errors::invalid(err.to_string()),
        }
    }

    fn sim_error(&self, py: Python<'_>, err: nao_sim::Error) -> PyErr {
        use nao_sim::Error as E;
        match err {
            E::BadOption { .. } => errors::invalid(err.to_string()),
            E::TerrainSyntax { .. } | E::BadObstacle { .. } => {
                errors::with_path(py, Kind::Terrain, err.to_string(), None)
            }
            _ => errors::with_path(
                py,
                Kind::RobotModel,
                format!("robot model {}: {err}", self.name()),
                self.path.as_deref(),
            ),
        }
    }
}

/// The obstacle course of a walk: a JSON file, `obstacles` random ones, or
/// flat ground.
fn course(
    py: Python<'_>,
    obstacles: Option<i64>,
    seed: u64,
    terrain: Option<PathBuf>,
) -> PyResult<ObstacleCourse> {
    match (terrain, obstacles) {
        (Some(_), Some(_)) => Err(errors::invalid(
            "give either terrain (a course file) or obstacles (a random course), not both",
        )),
        (Some(path), None) => {
            let text = read_text(py, &path, "terrain (JSON course)", Kind::Terrain)?;
            ObstacleCourse::from_json(&text).map_err(|e| {
                errors::with_path(
                    py,
                    Kind::Terrain,
                    format!("terrain {}: {e}", path.display()),
                    Some(&path),
                )
            })
        }
        (None, Some(n)) => {
            let n = usize::try_from(n)
                .ok()
                .filter(|&n| n <= 10_000)
                .ok_or_else(|| errors::invalid(format!("obstacles = {n} is not in [0, 10000]")))?;
            Ok(ObstacleCourse::random(seed, n, &CourseSpec::default()))
        }
        (None, None) => Ok(ObstacleCourse::flat()),
    }
}

/// The genes a `params` argument stands for: a `CpgParams`, a sequence of
/// 11 numbers, a gait file's path, or Table 4 for `None`.
pub(crate) fn params_arg(params: Option<&Bound<'_, PyAny>>) -> PyResult<CpgParams> {
    let Some(params) = params else {
        return Ok(CpgParams::TABLE_4);
    };
    if let Ok(p) = params.cast::<PyCpgParams>() {
        return Ok(p.get().inner);
    }
    if let Ok(path) = params.extract::<PathBuf>() {
        return gait_file(params.py(), &path);
    }
    let genes: Vec<f64> = params.extract().map_err(|_| {
        let ty = params
            .get_type()
            .name()
            .map_or_else(|_| "?".to_owned(), |n| n.to_string());
        PyTypeError::new_err(format!(
            "params must be a CpgParams, a sequence of {GENE_COUNT} floats or a gait file's \
             path, got {ty}"
        ))
    })?;
    params_from_genes(&genes)
}

/// The genes of a gait file (`best.json`, or any JSON object whose
/// `params` maps the 11 gene names to values).
fn gait_file(py: Python<'_>, path: &Path) -> PyResult<CpgParams> {
    let text = read_text(py, path, "gait file", Kind::Invalid)?;
    let bad = |detail: String| {
        errors::with_path(
            py,
            Kind::Invalid,
            format!("gait file {}: {detail}", path.display()),
            Some(path),
        )
    };
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let params = value
        .get("params")
        .ok_or_else(|| bad("no `params` object".to_owned()))?;
    serde_json::from_value(params.clone()).map_err(|e| bad(format!("`params`: {e}")))
}

/// The walk settings of the GA's fitness: open loop, flat ground, checked.
fn fitness_config(seconds: f64) -> PyResult<WalkConfig> {
    let config = WalkConfig {
        seconds,
        control: ControllerConfig::open_loop(),
        ..WalkConfig::default()
    };
    config
        .validate()
        .map_err(|e| errors::invalid(e.to_string()))?;
    Ok(config)
}

/// The most control steps (`seconds / dt`) a `walk` may record: each keeps
/// about 170 bytes of trajectories, and an allocation failure would abort.
const MAX_WALK_STEPS: f64 = 1_000_000.0;

/// Every step's signals, collected by the walk's observer.
#[derive(Debug, Default)]
struct Trace {
    names: Vec<String>,
    t: Vec<f64>,
    torso: Vec<f64>,
    angles: Vec<f32>,
    targets: Vec<f32>,
    fsr: Vec<f32>,
    pitch: Vec<f32>,
    roll: Vec<f32>,
    pacemaker: Vec<f32>,
    resets: Vec<bool>,
}

impl Trace {
    fn record(&mut self, v: &StepView<'_>, pacemaker: usize) {
        if self.names.is_empty() {
            self.names = v.sim.joint_names().map(str::to_owned).collect();
        }
        self.t.push(v.time_s);
        let p = v.sim.torso_pose().translation;
        self.torso
            .extend([f64::from(p.x), f64::from(p.y), f64::from(p.z)]);
        self.angles.extend_from_slice(&v.sensors.joint_angles);
        self.targets.extend_from_slice(v.targets);
        for foot in &v.sensors.fsr {
            self.fsr.extend_from_slice(foot);
        }
        self.pitch.push(v.sensors.trunk_pitch);
        self.roll.push(v.sensors.trunk_roll);
        self.pacemaker.push(v.control.network.outputs[pacemaker]);
        self.resets.push(v.control.reset_started);
    }
}

/// One simulated walk: its metrics (the fields of `nao_sim::WalkMetrics`),
/// the paper's fitness and the trajectories, one row after each control
/// step.
#[pyclass(name = "WalkResult", module = "nao_cpg", frozen, get_all)]
#[derive(Debug)]
pub struct PyWalkResult {
    /// Forward progress of the torso along +x, m, from the start to the
    /// last step (to the fall, if it fell).
    distance_m: f64,
    /// Average straight-line velocity, m/s: `distance_m / duration_s`.
    velocity_mps: f64,
    /// |y_end - y_start| of the torso, m.
    lateral_deviation_m: f64,
    /// The largest |y - y_start| during the walk, m.
    max_lateral_deviation_m: f64,
    /// Whether the robot fell.
    fell: bool,
    /// When it fell, s (None if it did not).
    fall_time_s: Option<f64>,
    /// Whether the trunk strongly oscillates (the fitness is then 0).
    strongly_oscillates: bool,
    /// RMS trunk roll/pitch rate after the first second, rad/s.
    rms_trunk_rate: f64,
    /// The larger RMS deviation of pitch and roll from their means, rad.
    rms_trunk_tilt: f64,
    /// Mean over the swings of the highest the swinging foot's lowest point
    /// rose above the ground plane, m (0 if no foot left the ground).
    swing_clearance_m: f64,
    /// How many swings (at least 0.1 s without foot force) it averages.
    swings: usize,
    /// Eq. 6: `80 vel - 100 dev`, 0 after a fall or strong oscillation.
    fitness: f64,
    /// Phase resets the controller started (0 open loop).
    phase_resets: u32,
    /// Duration of the measured walk, s (up to the fall if it fell).
    duration_s: f64,
    /// Whether the feedback (phase resetting, pose control) was off.
    open_loop: bool,
    /// How many obstacles the course had.
    obstacles: usize,
    /// The course walked, as JSON (the `terrain` file format): a random
    /// course (`obstacles=`, `seed=`) written out to walk it again.
    course: String,
    /// The time between two rows of the trajectories, s: the control
    /// period (10 ms), whatever the physics step.
    dt: f64,
    /// The torso's position (x, y, z) at t = 0, before the first step, m:
    /// (3,) float64.
    torso_start: Py<PyArray1<f64>>,
    /// Simulated time after each step, s: (n,) float64.
    t: Py<PyArray1<f64>>,
    /// The torso's position (x, y, z), m: (n, 3) float64.
    torso: Py<PyArray2<f64>>,
    /// The simulated joints' names, the columns of the joint arrays.
    joint_names: Vec<String>,
    /// Joint angles, rad: (n, J) float32.
    joint_angles: Py<PyArray2<f32>>,
    /// Joint targets sent to the servos, rad: (n, J) float32.
    joint_targets: Py<PyArray2<f32>>,
    /// Foot force sensors, N: (n, 2, 4) float32, [left, right] ×
    /// [front-left, front-right, rear-left, rear-right].
    fsr: Py<PyArray3<f32>>,
    /// Trunk pitch, rad, positive leaning forward: (n,) float32.
    trunk_pitch: Py<PyArray1<f32>>,
    /// Trunk roll, rad, positive leaning right: (n,) float32.
    trunk_roll: Py<PyArray1<f32>>,
    /// The pacemaker oscillator's output: (n,) float32.
    pacemaker: Py<PyArray1<f32>>,
    /// Whether the step started a phase reset: (n,) bool.
    resets: Py<PyArray1<bool>>,
}

#[pymethods]
impl PyWalkResult {
    /// The number of steps recorded (rows of the trajectories).
    fn __len__(&self, py: Python<'_>) -> usize {
        self.t.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let b = |v: bool| if v { "True" } else { "False" };
        format!(
            "WalkResult(distance_m={:.4}, velocity_mps={:.4}, lateral_deviation_m={:.4}, fell={}, \
             strongly_oscillates={}, fitness={:.4}, phase_resets={}, duration_s={:.3}, steps={})",
            self.distance_m,
            self.velocity_mps,
            self.lateral_deviation_m,
            b(self.fell),
            b(self.strongly_oscillates),
            self.fitness,
            self.phase_resets,
            self.duration_s,
            self.t.bind(py).len()
        )
    }
}

/// Walks the simulated NAO (or the robot of `urdf`) with the CPG's genes
/// `params` (a `CpgParams` or 11 numbers; Table 4 by default), the GIL
/// released, and returns a `WalkResult`: the metrics and one row of
/// trajectories after each control step.
///
/// - `seconds`: the walk's length, in (0, 3600] (default 16, the paper's).
/// - `open_loop`: no feedback (phase resetting, pose control and the gyro
///   feedback off), as the GA's fitness walks; default closed loop.
/// - `obstacles`, `seed`: a random course of that many obstacles drawn
///   from `seed`; or `terrain`: a course file (JSON); flat by default.
/// - `urdf`: a robot description file instead of the built-in NAO.
/// - `stop_on_fall`: end the walk at a fall (default); if false it runs
///   on, but the metrics stay those up to the fall.
/// - `dt`: the physics step, s, in (0, 0.05], a whole number of them in
///   the 10 ms control period (default 0.002).
/// - `reset_method`: how a phase reset reaches its phase, `"hold"` (the
///   paper's, default) or `"jump"` (see `CpgController`).
/// - `phase_reset`, `pose_control`: each feedback on (default) or off.
/// - `pose`: eq. 7's gains, a `PoseController` (default K1 = 10, no
///   integral term); its `theta_ref` is replaced by the stand pose's pitch,
///   or with `pose_reference` > 0 by the gait's own mean pitch over that
///   many seconds after the start-up ramp (pose control starts after them).
/// - `pushes`: pushes on the torso, each `(at_s, impulse)` (a blow of
///   `impulse`, three numbers in N s, world x forward, y left, z up) or
///   `(at_s, impulse, duration_s)` (spread over `duration_s` as a steady
///   force).
/// - `gyro`: the gyro feedback's gain K_G, s, from 0 to 1 (beyond the
///   paper: both ankle pitch targets take K_G times the trunk pitch rate,
///   bounded to 0.25 rad); default 0, off.
#[pyfunction]
#[pyo3(signature = (params=None, *, spec=None, seconds=16.0, open_loop=false, obstacles=None, seed=0, terrain=None, urdf=None, stop_on_fall=true, dt=None, reset_method="hold", phase_reset=true, pose_control=true, pose=None, pose_reference=0.0, pushes=None, gyro=0.0))]
#[allow(clippy::too_many_arguments)]
pub fn walk(
    py: Python<'_>,
    params: Option<&Bound<'_, PyAny>>,
    spec: Option<&Bound<'_, PyAny>>,
    seconds: f64,
    open_loop: bool,
    obstacles: Option<i64>,
    seed: u64,
    terrain: Option<PathBuf>,
    urdf: Option<PathBuf>,
    stop_on_fall: bool,
    dt: Option<f64>,
    reset_method: &str,
    phase_reset: bool,
    pose_control: bool,
    pose: Option<PyRef<'_, crate::feedback::PyPoseController>>,
    pose_reference: f64,
    pushes: Option<&Bound<'_, PyAny>>,
    gyro: f32,
) -> PyResult<PyWalkResult> {
    let params = params_arg(params)?;
    let keywords_given = seconds != 16.0
        || open_loop
        || obstacles.is_some()
        || terrain.is_some()
        || !stop_on_fall
        || dt.is_some()
        || reset_method != "hold"
        || !phase_reset
        || !pose_control
        || pose_reference != 0.0
        || pushes.is_some()
        || gyro != 0.0;
    let by_keywords = |py| -> PyResult<WalkConfig> {
        let mut config = WalkConfig {
            seconds,
            stop_on_fall,
            pose_reference_s: pose_reference,
            pushes: pushes.map(push_list).transpose()?.unwrap_or_default(),
            ..WalkConfig::default()
        };
        config.control = control_config(
            open_loop,
            reset_method,
            phase_reset,
            pose_control,
            pose,
            gyro,
        )?;
        if let Some(dt) = dt {
            config.sim.physics.dt = narrow(dt);
        }
        config.sim.terrain = course(py, obstacles, seed, terrain)?;
        Ok(config)
    };
    let mut config = match spec {
        Some(_) if keywords_given => {
            return Err(errors::invalid(
                "give the walk either as spec or as keyword settings, not both",
            ));
        }
        Some(spec) => walk_of_spec(spec)?,
        None => by_keywords(py)?,
    };
    config
        .validate()
        .map_err(|e| errors::invalid(e.to_string()))?;
    let step = f64::from(config.sim.physics.dt);
    // The simulation checks dt (0, 0.05] itself; here only the count.
    if step.is_finite() && step > 0.0 && seconds / step > MAX_WALK_STEPS {
        return Err(errors::invalid(format!(
            "seconds / dt = {seconds} / {step} is more than the {MAX_WALK_STEPS} steps a walk may \
             record"
        )));
    }
    let body = Body::load(py, urdf)?;
    let pacemaker = Topology::paper().pacemaker();
    let mut trace = Trace::default();
    let model = &body.model;
    let outcome = py
        .detach(|| nao_walk::walk(model, params, &config, &mut |v| trace.record(v, pacemaker)))
        .map_err(|e| body.error(py, e))?;
    if trace.names.is_empty() {
        // No step was taken: the names from the simulation itself.
        let sim = Simulation::new(model, config.sim.clone()).map_err(|e| body.sim_error(py, e))?;
        trace.names = sim.joint_names().map(str::to_owned).collect();
    }
    let n = trace.t.len();
    let joints = trace.names.len();
    let m = &outcome.metrics;
    let start = m
        .torso_path
        .first()
        .map_or([0.0; 3], |p| [p[1], p[2], p[3]]);
    Ok(PyWalkResult {
        distance_m: m.distance_m,
        velocity_mps: m.velocity_mps,
        lateral_deviation_m: m.lateral_deviation_m,
        max_lateral_deviation_m: m.max_lateral_deviation_m,
        fell: m.fell,
        fall_time_s: m.fall_time_s,
        strongly_oscillates: m.strongly_oscillates,
        rms_trunk_rate: m.rms_trunk_rate,
        rms_trunk_tilt: m.rms_trunk_tilt,
        swing_clearance_m: m.swing_clearance_m,
        swings: m.swings,
        fitness: outcome.fitness,
        phase_resets: outcome.phase_resets,
        duration_s: m.duration_s,
        open_loop: if spec.is_some() {
            !(config.control.phase_reset
                || config.control.pose_control
                || config.control.gyro.is_on())
        } else {
            open_loop
        },
        obstacles: config.sim.terrain.obstacles.len(),
        course: config.sim.terrain.to_json(),
        dt: f64::from(config.sim.physics.control_period_s),
        torso_start: PyArray1::from_slice(py, &start).unbind(),
        t: trace.t.into_pyarray(py).unbind(),
        torso: arrays::matrix(py, trace.torso, 3)?.unbind(),
        joint_angles: rows(py, trace.angles, n, joints)?,
        joint_targets: rows(py, trace.targets, n, joints)?,
        joint_names: trace.names,
        fsr: trace.fsr.into_pyarray(py).reshape([n, 2, 4])?.unbind(),
        trunk_pitch: trace.pitch.into_pyarray(py).unbind(),
        trunk_roll: trace.roll.into_pyarray(py).unbind(),
        pacemaker: trace.pacemaker.into_pyarray(py).unbind(),
        resets: trace.resets.into_pyarray(py).unbind(),
    })
}

/// The controller `walk`'s (and `Pilot`'s) keywords ask for.
pub(crate) fn control_config(
    open_loop: bool,
    reset_method: &str,
    phase_reset: bool,
    pose_control: bool,
    pose: Option<PyRef<'_, crate::feedback::PyPoseController>>,
    gyro: f32,
) -> PyResult<ControllerConfig> {
    let mut control = ControllerConfig {
        reset_method: crate::feedback::parse_reset_method(reset_method)?,
        phase_reset,
        pose_control,
        gyro: GyroFeedback::new(gyro).map_err(errors::cpg)?,
        ..ControllerConfig::default()
    };
    if let Some(pose) = pose {
        control.pose = pose.controller();
    }
    if open_loop {
        control = ControllerConfig::open_loop();
    }
    Ok(control)
}

/// `walk`'s `pushes`: a sequence of `(at_s, impulse)` or `(at_s, impulse,
/// duration_s)`, `impulse` any three numbers (a list, a tuple, a numpy
/// array). The walk checks the values; here only the shapes and types.
fn push_list(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Push>> {
    let shape = |i: usize, why: &str| {
        PyTypeError::new_err(format!(
            "pushes[{i}] must be (at_s, impulse) or (at_s, impulse, duration_s) with impulse \
             three numbers in N s: {why}"
        ))
    };
    let mut out = Vec::new();
    for (i, item) in obj
        .try_iter()
        .map_err(|e| PyTypeError::new_err(format!("pushes must be a sequence: {e}")))?
        .enumerate()
    {
        let item = item?;
        let fields: Vec<Bound<'_, PyAny>> = item
            .try_iter()
            .map_err(|e| shape(i, &e.to_string()))?
            .collect::<PyResult<_>>()?;
        if !(2..=3).contains(&fields.len()) {
            return Err(shape(i, &format!("it has {} items", fields.len())));
        }
        let at_s = fields[0]
            .extract::<f64>()
            .map_err(|e| shape(i, &e.to_string()))?;
        let impulse: Vec<f64> = fields[1]
            .try_iter()
            .map_err(|e| shape(i, &e.to_string()))?
            .map(|v| v?.extract::<f64>())
            .collect::<PyResult<_>>()
            .map_err(|e| shape(i, &e.to_string()))?;
        let [x, y, z] = impulse[..] else {
            return Err(shape(
                i,
                &format!("the impulse has {} numbers", impulse.len()),
            ));
        };
        let duration_s: f64 = match fields.get(2) {
            Some(d) => d.extract::<f64>().map_err(|e| shape(i, &e.to_string()))?,
            None => 0.0,
        };
        out.push(Push {
            duration_s,
            ..Push::blow(at_s, [narrow(x), narrow(y), narrow(z)])
        });
    }
    Ok(out)
}

/// `v` as an (n, cols) array (cols may be 0).
fn rows(py: Python<'_>, v: Vec<f32>, n: usize, cols: usize) -> PyResult<Py<PyArray2<f32>>> {
    Ok(v.into_pyarray(py).reshape([n, cols])?.unbind())
}

/// The rows of `genes`, an (n, 11) array-like, each checked as CPG genes (a `GeneError`
/// naming the individual and the gene).
pub(crate) fn genome_rows(py: Python<'_>, genes: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<f64>>> {
    population_rows(py, &arrays::float_matrix(genes, "genes")?)
}

/// The rows of a 2-D genes array, each checked as CPG genes (a `GeneError`
/// naming the individual and the gene).
fn population_rows(
    py: Python<'_>,
    genes: &PyArrayLike2<'_, f64, AllowTypeChange>,
) -> PyResult<Vec<Vec<f64>>> {
    let shape = genes.shape();
    if shape[1] != GENE_COUNT {
        return Err(errors::invalid(format!(
            "genes must have shape (individuals, {GENE_COUNT}), got {shape:?}"
        )));
    }
    let view = genes.as_array();
    view.rows()
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            let row = r.to_vec();
            let narrowed: [f32; GENE_COUNT] = std::array::from_fn(|k| narrow(row[k]));
            match CpgParams::new(narrowed) {
                Ok(_) => Ok(row),
                Err(
                    e @ (CpgError::GeneNotFinite { gene, .. }
                    | CpgError::GeneOutOfBounds { gene, .. }),
                ) => Err(errors::raise(
                    py,
                    Kind::Gene,
                    format!("individual {i}: {e}"),
                    Some(gene.name()),
                )),
                Err(e) => Err(errors::cpg(e)),
            }
        })
        .collect()
}

/// The walk fitness of every row of `genes` (an (n, 11) array-like), as
/// the GA computes it (eq. 6 on an open-loop walk of `seconds` on flat
/// ground, stopped at a fall), in parallel on `threads` threads (default:
/// one per CPU), the GIL released. A pure function of the genes (and
/// `seconds`, `urdf`): the same values wherever it runs.
#[pyfunction]
#[pyo3(signature = (genes, *, seconds=16.0, threads=None, urdf=None))]
pub fn walk_fitness<'py>(
    py: Python<'py>,
    genes: &Bound<'py, PyAny>,
    seconds: f64,
    threads: Option<usize>,
    urdf: Option<PathBuf>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let rows = genome_rows(py, genes)?;
    let fitness = walk_fitness_of(py, seconds, urdf)?;
    let values = parallel::evaluate_walks(py, &fitness, &rows, threads)?;
    Ok(PyArray1::from_vec(py, values))
}

/// The walk fitness of the GA: the built-in NAO or the URDF's robot,
/// evaluated as the CLI's `evolve` does. The body is built once here, so
/// that a robot that cannot walk is a `RobotModelError` now rather than a
/// failed evaluation later.
fn walk_fitness_of(py: Python<'_>, seconds: f64, urdf: Option<PathBuf>) -> PyResult<WalkFitness> {
    let config = fitness_config(seconds)?;
    let body = Body::load(py, urdf)?;
    Simulation::new(&body.model, config.sim.clone()).map_err(|e| body.sim_error(py, e))?;
    Ok(WalkFitness::paper(body.model, config))
}

/// The checkpoint name of the walk search `walk_fitness_of` evaluates: its spec's, as the
/// CLI's `evolve` names a run of the same spec and body.
fn walk_problem(py: Python<'_>, seconds: f64, urdf: Option<&Path>) -> PyResult<String> {
    let spec = Experiment::search(
        WalkSpec {
            seconds,
            ..WalkSpec::default()
        },
        SearchSpec::default(),
    );
    let text = match urdf {
        Some(path) => read_text(py, path, "robot model (URDF)", Kind::RobotModel)?,
        None => nao_sim::nao::urdf_string().to_owned(),
    };
    Ok(spec.problem(&text))
}

/// Runs the GA with `fitness` on `threads` threads, the callback called per
/// generation on the calling thread.
fn drive_walk(
    py: Python<'_>,
    fitness: &WalkFitness,
    threads: Option<usize>,
    callback: Option<&Bound<'_, PyAny>>,
    run: impl FnOnce(
        &Stoppable<'_, WalkFitness>,
        &mut dyn FnMut(&ga::Progress<'_>),
    ) -> Result<ga::Outcome, ga::GaError>
    + Send,
) -> PyResult<PyGaResult> {
    parallel::check_callback(callback)?;
    let pool = parallel::pool(threads)?;
    let stop = Stop::default();
    let stoppable = Stoppable {
        inner: fitness,
        stop: &stop,
    };
    let outcome = parallel::supervise(py, &pool, &stop, callback, |observer| {
        run(&stoppable, observer)
    })?;
    if let Some(e) = stop.take() {
        return Err(e);
    }
    result(py, outcome.map_err(errors::ga)?)
}

/// The paper's GA over Table 3's bounds with the built-in walk fitness
/// (`walk_fitness`), evaluated on `threads` Rust threads with the GIL
/// released; `callback(GenerationStats)` is called on the calling thread
/// after each generation. The settings are `ga.run`'s; the result is the
/// same at any thread count.
#[pyfunction]
#[pyo3(signature = (*, population=200, generations=50, seed=0, seconds=16.0, threads=None, checkpoint_dir=None, callback=None, urdf=None, crossover_probability=0.8, mutation_probability=0.1, elites=1, crossover="blend", blend_alpha=0.5, mutation="uniform", mutation_sigma=0.1, negative_fitness="clamp", convergence_epsilon=0.01, convergence_window=25))]
#[allow(clippy::too_many_arguments)]
pub fn ga_run_walk(
    py: Python<'_>,
    population: usize,
    generations: usize,
    seed: u64,
    seconds: f64,
    threads: Option<usize>,
    checkpoint_dir: Option<PathBuf>,
    callback: Option<Bound<'_, PyAny>>,
    urdf: Option<PathBuf>,
    crossover_probability: f64,
    mutation_probability: f64,
    elites: usize,
    crossover: &str,
    blend_alpha: f64,
    mutation: &str,
    mutation_sigma: f64,
    negative_fitness: &str,
    convergence_epsilon: f64,
    convergence_window: usize,
) -> PyResult<PyGaResult> {
    let config = Settings {
        population,
        generations,
        crossover_probability,
        mutation_probability,
        elites,
        crossover,
        blend_alpha,
        mutation,
        mutation_sigma,
        negative_fitness,
        convergence_epsilon,
        convergence_window,
        seed,
    }
    .config()?;
    let problem = walk_problem(py, seconds, urdf.as_deref())?;
    let fitness = walk_fitness_of(py, seconds, urdf)?;
    let bounds = Bounds::new(gene_bounds()).map_err(errors::ga)?;
    let ga = Ga::new(config, bounds, problem).map_err(errors::ga)?;
    create_checkpoint_dir(checkpoint_dir.as_deref())?;
    let dir: Option<&Path> = checkpoint_dir.as_deref();
    drive_walk(py, &fitness, threads, callback.as_ref(), |f, observer| {
        ga.run(f, dir, observer)
    })
}

/// Continues a `ga_run_walk` run checkpointed in `checkpoint_dir`; `seconds`
/// and `urdf` must be the run's own.
#[pyfunction]
#[pyo3(signature = (checkpoint_dir, *, seconds=16.0, threads=None, callback=None, urdf=None))]
pub fn ga_resume_walk(
    py: Python<'_>,
    checkpoint_dir: PathBuf,
    seconds: f64,
    threads: Option<usize>,
    callback: Option<Bound<'_, PyAny>>,
    urdf: Option<PathBuf>,
) -> PyResult<PyGaResult> {
    let problem = walk_problem(py, seconds, urdf.as_deref())?;
    let fitness = walk_fitness_of(py, seconds, urdf)?;
    drive_walk(py, &fitness, threads, callback.as_ref(), |f, observer| {
        Ga::resume(&problem, f, &checkpoint_dir, observer)
    })
}

/// The walk of a spec: a `nao_cpg.spec.WalkSpec` or `Experiment` (anything with `to_json()`),
/// or its JSON text.
fn walk_of_spec(spec: &Bound<'_, PyAny>) -> PyResult<WalkConfig> {
    let text: String = if spec.hasattr("to_json")? {
        spec.call_method0("to_json")?.extract()?
    } else {
        spec.extract().map_err(|_| {
            errors::invalid("spec must be a nao_cpg.spec.WalkSpec or Experiment, or its JSON")
        })?
    };
    Experiment::from_json(&text)
        .and_then(|e| e.walk.config())
        .map_err(|e| errors::invalid(e.to_string()))
}

/// The canonical form of an experiment spec's JSON: every setting checked (the first bad one
/// named in `InvalidInputError`), every default written out.
#[pyfunction]
pub fn spec_canonical(text: &str) -> PyResult<String> {
    Experiment::from_json(text)
        .map(|e| e.canonical())
        .map_err(|e| errors::invalid(e.to_string()))
}

/// The built-in NAO H25 V5's URDF (what `walk` simulates without `urdf`),
/// to edit and pass back as a file.
#[pyfunction]
pub fn nao_urdf() -> &'static str {
    nao_sim::nao::urdf_string()
}
