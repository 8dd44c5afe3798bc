//! The CPG walking the simulated NAO (`nao-walk` on `nao-sim`): `walk`,
//! its `WalkResult`, and the GA's built-in walk fitness (`walk_fitness`,
//! `ga_run_walk`, `ga_resume_walk`).
//!
//! # Settings
//! Every setting is the experiment spec's (`nao_walk::spec`): a walk is a
//! `nao_cpg.spec.WalkSpec`, a search an `Experiment` with a `search`, read
//! here through their checked JSON, so that Python walks and scores exactly
//! what `nao-cpg walk` and `nao-cpg evolve` do for the same spec.
//!
//! # Threads
//! A walk runs with the GIL released. The walk fitness is pure Rust, so a
//! population is evaluated in parallel on a rayon pool of the caller's size
//! (see [`crate::parallel`]), the GIL released, Ctrl-C checked every 50 ms.
//! It ignores the evaluation seed (a walk is deterministic), so
//! `walk_fitness` is a pure function of the genes and the experiment.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use cpg_core::{CpgError, CpgParams, GENE_COUNT, Topology};
use ga::Ga;
use nao_sim::{RobotModel, Simulation};
use nao_walk::spec::{Experiment, Feedback, GaitFile, SearchSpec, WalkSpec};
use nao_walk::{StepView, WalkError, WalkFitness};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayLike2, PyArrayMethods,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays;
use crate::errors::{self, Kind};
use crate::ga::{PyGaResult, create_checkpoint_dir, result};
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
    /// The URDF's text, `None` for the built-in NAO.
    text: Option<String>,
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
                text: None,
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
            text: Some(text),
        })
    }

    /// The URDF's text, which names a search's checkpoints with its spec.
    fn urdf(&self) -> &str {
        self.text
            .as_deref()
            .unwrap_or_else(|| nao_sim::nao::urdf_string())
    }

    /// Checks that the simulation of `config` can be built with this body, so that a robot
    /// that cannot walk is a `RobotModelError` now rather than a failed evaluation later.
    fn check(&self, py: Python<'_>, sim: &nao_sim::SimOptions) -> PyResult<()> {
        Simulation::new(&self.model, sim.clone()).map_err(|e| self.sim_error(py, e))?;
        Ok(())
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

/// The gait a `params` argument stands for, with the walk it replays (as `nao-cpg walk
/// --params` replays it): a gait file's own, or for bare genes (a `CpgParams`, 11 numbers,
/// Table 4 for `None`) the paper's feedback for 16 s on flat ground.
pub(crate) fn gait_arg(params: Option<&Bound<'_, PyAny>>) -> PyResult<GaitFile> {
    let Some(params) = params else {
        return Ok(GaitFile::bare(CpgParams::TABLE_4));
    };
    if let Ok(p) = params.cast::<PyCpgParams>() {
        return Ok(GaitFile::bare(p.get().inner));
    }
    if let Ok(path) = params.extract::<PathBuf>() {
        return gait_file(params.py(), &path);
    }
    let genes: Vec<f64> = params.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "params must be a CpgParams, a sequence of {GENE_COUNT} floats or a gait file's \
             path, got {}",
            type_name(params)
        ))
    })?;
    Ok(GaitFile::bare(params_from_genes(&genes)?))
}

/// The name of `obj`'s type, for an error message.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// A gait file (`best.json`, or any JSON object whose `params` maps the 11 gene names to
/// values), read as `nao-cpg walk --params` reads it.
fn gait_file(py: Python<'_>, path: &Path) -> PyResult<GaitFile> {
    let text = read_text(py, path, "gait file", Kind::Invalid)?;
    GaitFile::from_json(&text).map_err(|e| {
        errors::with_path(
            py,
            Kind::Invalid,
            format!("gait file {}: {e}", path.display()),
            Some(path),
        )
    })
}

/// The JSON text a spec argument stands for: an instance of `nao_cpg.spec.<class>` (its
/// checked `to_json()`), or JSON text as is; a `TypeError` naming `name` for anything else.
fn spec_json(arg: &Bound<'_, PyAny>, name: &str, class: &str) -> PyResult<String> {
    let spec = arg.py().import("nao_cpg.spec")?;
    if arg.is_instance(&spec.getattr(class)?)? {
        return arg.call_method0("to_json")?.extract();
    }
    arg.extract::<String>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name} must be a nao_cpg.spec.{class} or a spec's JSON text, got {}",
            type_name(arg)
        ))
    })
}

/// The experiment of JSON text, checked: an `InvalidParameterError` names the first bad
/// setting.
fn experiment_of_json(text: &str) -> PyResult<Experiment> {
    Experiment::from_json(text).map_err(|e| errors::invalid(e.to_string()))
}

/// The walk a `spec` argument stands for: a `nao_cpg.spec.WalkSpec`, or an experiment's JSON
/// text (its walk).
pub(crate) fn walk_arg(spec: &Bound<'_, PyAny>) -> PyResult<WalkSpec> {
    Ok(experiment_of_json(&spec_json(spec, "spec", "WalkSpec")?)?.walk)
}

/// The search an `experiment` argument stands for: a `nao_cpg.spec.Experiment` or its JSON
/// text; `None` is the paper's search (eq. 6 on a 16 s open-loop walk on flat ground, the
/// GA's defaults). One without a search is an `InvalidParameterError`.
fn experiment_arg(experiment: Option<&Bound<'_, PyAny>>) -> PyResult<Experiment> {
    let Some(arg) = experiment else {
        return Ok(Experiment::search(
            WalkSpec::default(),
            SearchSpec::default(),
        ));
    };
    let experiment = experiment_of_json(&spec_json(arg, "experiment", "Experiment")?)?;
    if experiment.search.is_none() {
        return Err(errors::invalid(
            "the experiment has no search: give it one (search=SearchSpec() is the paper's)",
        ));
    }
    Ok(experiment)
}

/// The feedback a `feedback` argument stands for: a `nao_cpg.spec.Feedback`, checked as a
/// walk's feedback is.
pub(crate) fn feedback_arg(feedback: &Bound<'_, PyAny>) -> PyResult<Feedback> {
    let py = feedback.py();
    let spec = py.import("nao_cpg.spec")?;
    if !feedback.is_instance(&spec.getattr("Feedback")?)? {
        return Err(PyTypeError::new_err(format!(
            "feedback must be a nao_cpg.spec.Feedback, got {}",
            type_name(feedback)
        )));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("feedback", feedback)?;
    let walk = spec.getattr("WalkSpec")?.call((), Some(&kwargs))?;
    Ok(walk_arg(&walk)?.feedback)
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
    /// The feet's mean forward slip, m: how far along +x the point under each
    /// foot's centre of pressure slid while the foot bore force.
    forward_slip_m: f64,
    /// How far along +x the feet were carried in their swings, m (mean of the two).
    swing_advance_m: f64,
    /// Whether it steps rather than slides, by the search's `--keep-by steps` rule
    /// (`nao_walk::steps`): no fall, at least `MIN_SWING_RATE_HZ` swings per second of the
    /// walk's length, forward slip at most `MAX_SLIP_SHARE` of its distance.
    stepping: bool,
    /// Eq. 6: `80 vel - 100 dev`, 0 after a fall or strong oscillation.
    fitness: f64,
    /// Phase resets the controller started (0 open loop).
    phase_resets: u32,
    /// Duration of the measured walk, s (up to the fall if it fell).
    duration_s: f64,
    /// Whether the feedback (phase resetting, pose control, the gyro
    /// feedback) was all off.
    open_loop: bool,
    /// How many obstacles the course had.
    obstacles: usize,
    /// The course walked, as JSON (nao-sim's terrain format, the obstacles of
    /// `spec.Course`): a random course written out to walk it again.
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
/// `params`, the GIL released, and returns a `WalkResult`: the metrics and
/// one row of trajectories after each control step.
///
/// - `params`: a `CpgParams`, 11 numbers, or a gait file's path (a
///   `best.json`); Table 4 by default.
/// - `spec`: the walk, a `nao_cpg.spec.WalkSpec` (or an experiment's JSON
///   text): its duration, feedback, ground, pushes and physics. By default
///   the walk the gait replays, as `nao-cpg walk --params` replays it: a
///   gait file's own (its `replay`, or its evaluation on its first course),
///   and for bare genes the paper's closed loop (phase resetting and eq. 7,
///   `Feedback.paper()`) for 16 s on flat ground. `WalkSpec()` itself is the
///   paper's evaluation: open loop, as the GA's fitness walks.
/// - `urdf`: a robot description file instead of the built-in NAO.
#[pyfunction]
#[pyo3(signature = (params=None, spec=None, *, urdf=None))]
pub fn walk(
    py: Python<'_>,
    params: Option<&Bound<'_, PyAny>>,
    spec: Option<&Bound<'_, PyAny>>,
    urdf: Option<PathBuf>,
) -> PyResult<PyWalkResult> {
    let gait = gait_arg(params)?;
    let walk = match spec {
        Some(spec) => walk_arg(spec)?,
        None => gait.replay_walk(),
    };
    let config = walk.config().map_err(|e| errors::invalid(e.to_string()))?;
    let step = f64::from(config.sim.physics.dt);
    // The simulation checks dt (0, 0.05] itself; here only the count.
    if step.is_finite() && step > 0.0 && config.seconds / step > MAX_WALK_STEPS {
        return Err(errors::invalid(format!(
            "seconds / dt = {} / {step} is more than the {MAX_WALK_STEPS} steps a walk may \
             record",
            config.seconds
        )));
    }
    let body = Body::load(py, urdf)?;
    let pacemaker = Topology::paper().pacemaker();
    let mut trace = Trace::default();
    let model = &body.model;
    let params = gait.params;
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
        forward_slip_m: m.forward_slip_m,
        swing_advance_m: m.swing_advance_m,
        stepping: nao_walk::steps(m, config.seconds),
        fitness: outcome.fitness,
        phase_resets: outcome.phase_resets,
        duration_s: m.duration_s,
        open_loop: !walk.feedback.is_closed_loop(),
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

/// The walk fitness of every row of `genes` (an (n, 11) array-like), as the
/// search of `experiment` scores it (`Experiment::fitness`: its walk, its
/// courses, its shaping; by default the paper's, eq. 6 on a 16 s open-loop
/// walk on flat ground, stopped at a fall), in parallel on `threads` threads
/// (default: one per CPU), the GIL released. A pure function of the genes
/// (and the experiment, `urdf`): the same values wherever it runs.
#[pyfunction]
#[pyo3(signature = (genes, experiment=None, *, threads=None, urdf=None))]
pub fn walk_fitness<'py>(
    py: Python<'py>,
    genes: &Bound<'py, PyAny>,
    experiment: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    urdf: Option<PathBuf>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let rows = genome_rows(py, genes)?;
    let experiment = experiment_arg(experiment)?;
    let body = Body::load(py, urdf)?;
    let fitness = search_fitness(py, &experiment, &body)?;
    let values = parallel::evaluate_walks(py, &fitness, &rows, threads, false)?;
    Ok(PyArray1::from_vec(py, values))
}

/// The fitness of `experiment`'s search on `body`, the body's simulation built once here.
fn search_fitness(py: Python<'_>, experiment: &Experiment, body: &Body) -> PyResult<WalkFitness> {
    let fitness = experiment
        .fitness(body.model.clone())
        .map_err(|e| body.error(py, e))?;
    body.check(py, &fitness.config.sim)?;
    Ok(fitness)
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

/// Runs the search of `experiment` (by default the paper's: eq. 6 on a 16 s
/// open-loop walk on flat ground, the GA's defaults) as `nao-cpg evolve
/// --spec` runs it: the same fitness, the GA of `experiment.search.ga` over
/// Table 3's bounds, the same bits. Evaluated on `threads` Rust threads with
/// the GIL released; `callback(GenerationStats)` is called on the calling
/// thread after each generation. With `checkpoint_dir`, the experiment is
/// written there as `evolve.json` and a checkpoint after each generation, so
/// that `ga_resume_walk(checkpoint_dir)` (or `nao-cpg evolve --resume`)
/// continues the run.
#[pyfunction]
#[pyo3(signature = (experiment=None, *, threads=None, checkpoint_dir=None, callback=None, urdf=None))]
pub fn ga_run_walk(
    py: Python<'_>,
    experiment: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
    checkpoint_dir: Option<PathBuf>,
    callback: Option<Bound<'_, PyAny>>,
    urdf: Option<PathBuf>,
) -> PyResult<PyGaResult> {
    let experiment = experiment_arg(experiment)?;
    let body = Body::load(py, urdf)?;
    let fitness = search_fitness(py, &experiment, &body)?;
    let ga = experiment
        .ga(body.urdf())
        .map_err(|e| errors::invalid(e.to_string()))?;
    create_checkpoint_dir(checkpoint_dir.as_deref())?;
    if let Some(dir) = &checkpoint_dir {
        let path = dir.join(Experiment::SEARCH_FILE);
        std::fs::write(&path, experiment.to_json() + "\n").map_err(|e| {
            errors::ga(ga::GaError::Io {
                action: "write",
                path,
                source: e,
            })
        })?;
    }
    let dir: Option<&Path> = checkpoint_dir.as_deref();
    drive_walk(py, &fitness, threads, callback.as_ref(), |f, observer| {
        ga.run(f, dir, observer)
    })
}

/// Continues the `ga_run_walk` (or `nao-cpg evolve`) run checkpointed in
/// `checkpoint_dir`, evaluating as the experiment its `evolve.json` holds;
/// `urdf` must be the run's own.
#[pyfunction]
#[pyo3(signature = (checkpoint_dir, *, threads=None, callback=None, urdf=None))]
pub fn ga_resume_walk(
    py: Python<'_>,
    checkpoint_dir: PathBuf,
    threads: Option<usize>,
    callback: Option<Bound<'_, PyAny>>,
    urdf: Option<PathBuf>,
) -> PyResult<PyGaResult> {
    let experiment = Experiment::read_search(&checkpoint_dir)
        .map_err(|e| errors::raise(py, Kind::Checkpoint, e.to_string(), None))?;
    let body = Body::load(py, urdf)?;
    let fitness = search_fitness(py, &experiment, &body)?;
    let problem = experiment.problem(body.urdf());
    drive_walk(py, &fitness, threads, callback.as_ref(), |f, observer| {
        Ga::resume(&problem, f, &checkpoint_dir, observer)
    })
}

/// The walk `params` replays, as an experiment's JSON (`nao_cpg.spec.replay` reads it): what
/// `walk(params)` walks without a spec.
#[pyfunction]
#[pyo3(signature = (params=None))]
pub fn replay_spec(params: Option<&Bound<'_, PyAny>>) -> PyResult<String> {
    Ok(Experiment::walk(gait_arg(params)?.replay_walk()).to_json())
}

/// The canonical form of an experiment spec's JSON: every setting checked (the first bad one
/// named in `InvalidParameterError`), every default written out.
#[pyfunction]
pub fn spec_canonical(text: &str) -> PyResult<String> {
    Experiment::from_json(text)
        .map(|e| e.canonical())
        .map_err(|e| errors::invalid(e.to_string()))
}

/// The 11 genes a `params` argument stands for (a gait file's `params`, bare genes, Table 4 for
/// `None`), read as `walk` reads them: the MuJoCo side's reader of gait files.
#[pyfunction]
#[pyo3(signature = (params=None))]
pub fn gait_genes(params: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f64>> {
    Ok(gait_arg(params)?.params.genes().map(f64::from).to_vec())
}

/// The walk of an experiment spec's JSON in a line (`WalkSpec.describe`): `gyro 0.06, flat,
/// dt 2 ms, 1 substep, 4 PGS, 10 ms control`, as `nao-cpg gaits` writes it.
#[pyfunction]
pub fn spec_describe(text: &str) -> PyResult<String> {
    Experiment::from_json(text)
        .map(|e| e.walk.describe())
        .map_err(|e| errors::invalid(e.to_string()))
}

/// The built-in NAO H25 V5's URDF (what `walk` simulates without `urdf`),
/// to edit and pass back as a file.
#[pyfunction]
pub fn nao_urdf() -> &'static str {
    nao_sim::nao::urdf_string()
}
