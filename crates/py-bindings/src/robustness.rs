//! `nao-cpg robustness` from Python: [`PyRobustnessJob`] is the command's own job (its
//! options, its report); its courses are walked where Python likes — on this process's
//! threads, or as Ray tasks that rebuild the job from the driver's options, gait and body.

use clap::Parser;
use cpg_core::CpgParams;
use nao_cpg_cli::args::RobustnessArgs;
use nao_cpg_cli::commands::robustness::RobustnessJob;
use nao_sim::RobotModel;
use nao_walk::robustness::CourseRun;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::{self, Kind};
use crate::evolve::job_error;
use crate::parallel;

/// The command line of `robustness` as the Python module takes it.
#[derive(Debug, Parser)]
#[command(name = "python -m nao_cpg.robustness", no_binary_name = true)]
struct Command {
    #[command(flatten)]
    args: RobustnessArgs,
}

fn parse(argv: &[String]) -> PyResult<RobustnessArgs> {
    Command::try_parse_from(argv)
        .map(|c| c.args)
        .map_err(|e| PyValueError::new_err(e.render().to_string()))
}

/// The help of `python -m nao_cpg.robustness`'s options: those of `nao-cpg robustness`.
#[pyfunction]
pub fn robustness_help() -> String {
    use clap::CommandFactory;
    Command::command().render_help().to_string()
}

/// Open against closed loop on seeded obstacle courses, built from `nao-cpg robustness`'s
/// options (`argv`, without the program name). Walk the courses with `run(indices)` (here or
/// in workers: `RobustnessJob.worker(argv, params, urdf)`), then `report(runs)` prints what
/// the command prints.
#[pyclass(name = "RobustnessJob", module = "nao_cpg", frozen)]
#[derive(Debug)]
pub struct PyRobustnessJob {
    job: RobustnessJob,
    argv: Vec<String>,
}

#[pymethods]
impl PyRobustnessJob {
    #[new]
    fn new(py: Python<'_>, argv: Vec<String>) -> PyResult<Self> {
        let args = parse(&argv)?;
        let job = py
            .detach(|| RobustnessJob::new(args))
            .map_err(|e| job_error(py, &e))?;
        Ok(Self { job, argv })
    }

    /// The job in a worker: the driver's `argv`, and the gait (`params`, JSON) and body
    /// (`urdf` text, None for the built-in NAO) it read from their files.
    #[staticmethod]
    #[pyo3(signature = (argv, params, urdf=None))]
    fn worker(
        py: Python<'_>,
        argv: Vec<String>,
        params: &str,
        urdf: Option<String>,
    ) -> PyResult<Self> {
        let args = parse(&argv)?;
        let params: CpgParams = serde_json::from_str(params).map_err(|e| {
            errors::raise(
                py,
                Kind::Invalid,
                format!("invalid gait parameters: {e}"),
                None,
            )
        })?;
        let model = match &urdf {
            Some(text) => RobotModel::from_str(text),
            None => nao_sim::nao::model(),
        }
        .map_err(|e| errors::raise(py, Kind::RobotModel, e.to_string(), None))?;
        let job = RobustnessJob::with(args, params, model, urdf).map_err(|e| job_error(py, &e))?;
        Ok(Self { job, argv })
    }

    /// How many courses.
    #[getter]
    fn courses(&self) -> usize {
        self.job.courses()
    }

    /// The options the job was built from.
    #[getter]
    fn argv(&self) -> Vec<String> {
        self.argv.clone()
    }

    /// The gait walked, as JSON.
    #[getter]
    fn params(&self, py: Python<'_>) -> PyResult<String> {
        serde_json::to_string(&self.job.params())
            .map_err(|e| errors::raise(py, Kind::Invalid, e.to_string(), None))
    }

    /// The URDF text of the body (None: the built-in NAO).
    #[getter]
    fn urdf(&self) -> Option<String> {
        self.job.urdf().map(str::to_string)
    }

    /// Walks the courses `indices`, each open then closed loop, on `threads` threads (default
    /// the job's `--threads`, else one per CPU), the GIL released: one JSON text per course,
    /// for `report`.
    #[pyo3(signature = (indices, *, threads=None))]
    fn run(
        &self,
        py: Python<'_>,
        indices: Vec<usize>,
        threads: Option<usize>,
    ) -> PyResult<Vec<String>> {
        if let Some(&i) = indices.iter().find(|&&i| i >= self.job.courses()) {
            return Err(errors::invalid(format!(
                "course {i} does not exist: the run has {}",
                self.job.courses()
            )));
        }
        let pool = parallel::pool(threads.or(self.job.threads()))?;
        let pairs = py
            .detach(|| pool.install(|| self.job.walk(&indices)))
            .map_err(|e| errors::raise(py, Kind::Fitness, format!("{e:#}"), None))?;
        pairs
            .iter()
            .map(|pair| {
                serde_json::to_string(pair)
                    .map_err(|e| errors::raise(py, Kind::Invalid, e.to_string(), None))
            })
            .collect()
    }

    /// Prints the report of the courses' results (`runs`: what `run` returned for courses
    /// 0, 1, ..., in order), as the command does.
    fn report(&self, py: Python<'_>, runs: Vec<String>) -> PyResult<()> {
        let pairs = runs
            .iter()
            .enumerate()
            .map(|(i, text)| {
                serde_json::from_str::<(CourseRun, CourseRun)>(text).map_err(|e| {
                    errors::raise(
                        py,
                        Kind::Invalid,
                        format!("the result of course {i} is invalid: {e}"),
                        None,
                    )
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        self.job.report(pairs).map_err(|e| job_error(py, &e))
    }
}
