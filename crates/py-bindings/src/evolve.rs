//! `nao-cpg evolve` from Python as ask and tell: [`PyEvolveJob`] is the command's own job
//! (parsed by the command's own options, writing the command's output folder), whose
//! generations Python evaluates where it likes — on this process's threads, or as Ray tasks
//! that rebuild the fitness from [`PyEvolveFitness`].

use clap::Parser;
use nao_cpg_cli::args::EvolveArgs;
use nao_cpg_cli::commands::evolve::{EvolveJob, fitness_of_settings};
use nao_sim::RobotModel;
use nao_walk::WalkFitness;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::{self, Kind};
use crate::parallel;
use crate::walk::genome_rows;

/// A genome to walk as Python sees it: its index in the generation, its genes, its seed.
type Candidate = (usize, Vec<f64>, u64);

/// The command line of `evolve` as the Python module takes it.
#[derive(Debug, Parser)]
#[command(name = "python -m nao_cpg.evolve", no_binary_name = true, args_override_self = true)]
struct Command {
    #[command(flatten)]
    args: EvolveArgs,
}

/// An error of the job, with its causes: a `CheckpointError` for a checkpoint or output that
/// cannot be read or written, a `FitnessError` for a failed walk, an `InvalidParameterError`
/// for bad options or settings.
pub(crate) fn job_error(py: Python<'_>, err: &anyhow::Error) -> PyErr {
    let message = err
        .chain()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(": ");
    let kind = match err.chain().find_map(|c| c.downcast_ref::<ga::GaError>()) {
        Some(
            ga::GaError::Io { .. }
            | ga::GaError::CorruptCheckpoint { .. }
            | ga::GaError::ForeignCheckpoint { .. },
        ) => Kind::Checkpoint,
        Some(ga::GaError::Fitness(_)) => Kind::Fitness,
        _ if err
            .chain()
            .any(|c| c.downcast_ref::<std::io::Error>().is_some()) =>
        {
            Kind::Checkpoint
        }
        _ => Kind::Invalid,
    };
    errors::raise(py, kind, message, None)
}

/// `nao-cpg evolve`'s options (`args`) with `--preset NAME` replaced by the options it stands
/// for, which come first; with `command_default`, the command's default preset where none is
/// named.
#[pyfunction]
#[pyo3(signature = (args, command_default=false))]
pub fn evolve_argv(args: Vec<String>, command_default: bool) -> PyResult<Vec<String>> {
    use nao_cpg_cli::preset::{SearchPreset, expand};
    let args: Vec<std::ffi::OsString> = args.into_iter().map(Into::into).collect();
    let default = command_default.then_some(SearchPreset::DEFAULT);
    let expanded = expand(&args, default).map_err(PyValueError::new_err)?;
    Ok(expanded
        .into_iter()
        .map(|a| a.to_string_lossy().into_owned())
        .collect())
}

/// The help of `python -m nao_cpg.evolve`'s options: those of `nao-cpg evolve`, without the
/// MuJoCo check's, which the module lists as its own.
#[pyfunction]
pub fn evolve_help() -> String {
    use clap::CommandFactory;
    use nao_cpg_cli::args::MujocoCheckArgs;
    let command = Command::command();
    let theirs: Vec<_> = command
        .get_arguments()
        .filter(|a| a.get_help_heading() == Some(MujocoCheckArgs::HEADING))
        .map(|a| a.get_id().clone())
        .collect();
    theirs
        .into_iter()
        .fold(command, |c, id| c.mut_arg(id, |a| a.hide(true)))
        .render_help()
        .to_string()
}

/// A search in its output folder, built from `nao-cpg evolve`'s options (`argv`, without the
/// program name): a fresh run in `--out`, or `--resume DIR`. Each generation: `ask()`, evaluate
/// its genomes, `tell()` their fitness; then `finish()`.
#[pyclass(name = "EvolveJob", module = "nao_cpg")]
#[derive(Debug)]
pub struct PyEvolveJob {
    job: EvolveJob,
}

#[pymethods]
impl PyEvolveJob {
    #[new]
    fn new(py: Python<'_>, argv: Vec<String>) -> PyResult<Self> {
        let argv = evolve_argv(argv, false)?;
        let command = Command::try_parse_from(&argv)
            .map_err(|e| PyValueError::new_err(e.render().to_string()))?;
        if command.args.live.live.is_some() {
            // The stream lives in the command's own loop, which a Python search replaces.
            return Err(PyValueError::new_err(
                "--live streams from the command only: run `nao-cpg evolve --preset paper --live`",
            ));
        }
        if command.args.print_spec {
            return Err(PyValueError::new_err(
                "--print-spec prints from the command only: run `nao-cpg evolve --print-spec`",
            ));
        }
        if command.args.mujoco.any() {
            // The check is Python's own loop (nao_cpg.evolve), not the job's.
            return Err(PyValueError::new_err(
                "--transfer, --transfer-kept, --transfer-runs and --transfer-contact are \
                 options of `python -m nao_cpg.evolve`, whose loop walks MuJoCo; a job \
                 built here would ignore them",
            ));
        }
        let job = py
            .detach(|| EvolveJob::new(&command.args))
            .map_err(|e| job_error(py, &e))?;
        Ok(Self { job })
    }

    /// Adds `options` (the MuJoCo check the Python loop runs) to the command best.json gives
    /// for this search again.
    fn add_to_command(&mut self, options: &str) {
        self.job.add_to_command(options);
    }

    /// The output folder.
    #[getter]
    fn out(&self) -> String {
        self.job.out().display().to_string()
    }

    /// The generation asked next (after the end: the last one).
    #[getter]
    fn generation(&self) -> usize {
        self.job.search().generation()
    }

    /// `--quiet`: whether to show no progress.
    #[getter]
    fn quiet(&self) -> bool {
        self.job.quiet()
    }

    /// Whether the search has ended.
    #[getter]
    fn finished(&self) -> bool {
        self.job.search().is_finished()
    }

    /// The evaluation settings as JSON (`evolve.json`): with `urdf`, what a worker needs to
    /// build the same fitness (`EvolveFitness(settings, urdf)`).
    #[getter]
    fn settings(&self, py: Python<'_>) -> PyResult<String> {
        self.job.settings_json().map_err(|e| job_error(py, &e))
    }

    /// The URDF text of the body (None: the built-in NAO).
    #[getter]
    fn urdf(&self) -> Option<String> {
        self.job.urdf().map(str::to_string)
    }

    /// The genomes of the current generation still to evaluate, as `(generation,
    /// [(index, genes, seed), ...])`; None once the search has finished.
    fn ask(&mut self) -> Option<(usize, Vec<Candidate>)> {
        let ask = self.job.ask()?;
        Some((
            ask.generation,
            ask.candidates
                .into_iter()
                .map(|c| (c.index, c.genes, c.seed))
                .collect(),
        ))
    }

    /// Whether the genomes `ask()` hands out now are asked for their keep scores (a search
    /// with `--keep-pushes`: the few that could be kept, after the generation's fitness), to
    /// evaluate with `evaluate(genes, keep=True)`.
    #[getter]
    fn keep_asked(&self) -> bool {
        self.job.search().asks_keep()
    }

    /// The fitness (or keep scores, as asked) of the genomes asked for `generation`, in their
    /// order. Once that completes the generation, writes the checkpoint, history.csv and
    /// best.json.
    fn tell(&mut self, py: Python<'_>, generation: usize, fitness: Vec<f64>) -> PyResult<()> {
        self.job
            .tell(generation, &fitness)
            .map(|_| ())
            .map_err(|e| job_error(py, &e))
    }

    /// Evaluates `genes` (an (n, 11) array-like of genomes) on this process's threads
    /// (`threads`, default the job's `--threads`, else one per CPU), the GIL released; the
    /// values the command computes (with `keep`, their keep scores).
    #[pyo3(signature = (genes, *, threads=None, keep=false))]
    fn evaluate(
        &self,
        py: Python<'_>,
        genes: &Bound<'_, PyAny>,
        threads: Option<usize>,
        keep: bool,
    ) -> PyResult<Vec<f64>> {
        let rows = genome_rows(py, genes)?;
        parallel::evaluate_walks(
            py,
            self.job.fitness(),
            &rows,
            threads.or(self.job.threads()),
            keep,
        )
    }

    /// The distance, m, of Rapier's walk `run` of `genes` (0: the nominal walk, k: pushed run
    /// k of the keep check) on the search's flat ground, if this process's `evaluate` walked it
    /// lately; else None (walked elsewhere, long ago, or the search walks courses).
    fn walked_distance(&self, genes: Vec<f64>, run: usize) -> PyResult<Option<f64>> {
        let params = nao_walk::params_from_genes(&genes).map_err(errors::invalid)?;
        let fitness = self.job.fitness();
        Ok(if fitness.courses.is_empty() {
            fitness.walked(params, 0, run).map(|m| m.distance_m)
        } else {
            None
        })
    }

    /// After the last generation: replays the best gait and writes best.json with its figures,
    /// history.csv and the fitness plots; prints the command's summary.
    fn finish(&self, py: Python<'_>) -> PyResult<()> {
        py.detach(|| self.job.finish())
            .map_err(|e| job_error(py, &e))
    }
}

/// The fitness of an `EvolveJob`, rebuilt from its `settings` and `urdf` (None: the built-in
/// NAO) in another process: what a Ray task evaluates.
#[pyclass(name = "EvolveFitness", module = "nao_cpg", frozen)]
#[derive(Debug)]
pub struct PyEvolveFitness {
    fitness: WalkFitness,
}

#[pymethods]
impl PyEvolveFitness {
    #[new]
    #[pyo3(signature = (settings, urdf=None))]
    fn new(py: Python<'_>, settings: &str, urdf: Option<&str>) -> PyResult<Self> {
        let model = match urdf {
            Some(text) => RobotModel::from_str(text)
                .map_err(|e| errors::raise(py, Kind::RobotModel, e.to_string(), None))?,
            None => nao_sim::nao::model()
                .map_err(|e| errors::raise(py, Kind::RobotModel, e.to_string(), None))?,
        };
        let fitness = fitness_of_settings(settings, model).map_err(|e| job_error(py, &e))?;
        Ok(Self { fitness })
    }

    /// The fitness (with `keep`, the keep score) of each genome in `genes` (a list of
    /// genomes), on `threads` threads (default one: a Ray task holds one CPU), the GIL
    /// released.
    #[pyo3(signature = (genes, *, threads=1, keep=false))]
    fn evaluate(
        &self,
        py: Python<'_>,
        genes: &Bound<'_, PyAny>,
        threads: usize,
        keep: bool,
    ) -> PyResult<Vec<f64>> {
        let rows = genome_rows(py, genes)?;
        parallel::evaluate_walks(py, &self.fitness, &rows, Some(threads), keep)
    }
}
