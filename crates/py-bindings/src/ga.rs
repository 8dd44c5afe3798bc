//! The genetic algorithm with a Python fitness function: `ga_run`,
//! `ga_resume`, `ga_evaluate_population` and the evaluation seeds.
//!
//! # Threads
//! `ga::Fitness` is `Sync` and the `ga` crate evaluates a generation on
//! rayon. A Python callable needs the GIL, so it is evaluated serially, on
//! the calling thread, with the GIL held throughout: the GA runs inside a
//! rayon pool of one thread that *is* the calling thread
//! (`use_current_thread`), made once per calling thread. No other thread
//! ever waits for the GIL, so nothing can deadlock, Ctrl-C reaches the
//! fitness function as usual, and the bindings never start rayon's global
//! pool, so a process that forks (multiprocessing, Ray's workers) has no
//! pool threads to lose. Results are those of any thread count: the GA is
//! reproducible from its seed by design.

use std::cell::OnceCell;
use std::path::PathBuf;
use std::sync::Mutex;

use ga::{
    Bounds, Convergence, Crossover, Fitness, Ga, GaConfig, GaError, Mutation, NegativeFitness,
    SelectBy,
};
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyTypeError};
use pyo3::prelude::*;

use crate::arrays;
use crate::errors;

/// A Python callable `(genes: ndarray, seed: int) -> float` as a fitness.
struct PyFitness {
    callable: Py<PyAny>,
    /// The first Python exception raised by the fitness or the callback;
    /// once set, every further evaluation fails at once, which stops the run.
    error: Mutex<Option<PyErr>>,
}

impl PyFitness {
    fn new(callable: &Bound<'_, PyAny>) -> PyResult<Self> {
        if !callable.is_callable() {
            return Err(PyTypeError::new_err(format!(
                "fitness must be a callable (genes, seed) -> float, got {}",
                callable.get_type().name()?
            )));
        }
        Ok(Self {
            callable: callable.clone().unbind(),
            error: Mutex::new(None),
        })
    }

    fn fail(&self, err: PyErr) -> String {
        let message = err.to_string();
        if let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(err);
        }
        message
    }

    fn stopped(&self) -> bool {
        self.error.lock().map_or(true, |e| e.is_some())
    }

    /// The stored Python exception, if any; otherwise the GA's error mapped.
    fn into_error(self, err: GaError) -> PyErr {
        match self.error.into_inner() {
            Ok(Some(e)) => e,
            _ => errors::ga(err),
        }
    }

    fn take_error(&self) -> Option<PyErr> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }
}

impl Fitness for PyFitness {
    fn evaluate(&self, genes: &[f64], seed: u64) -> Result<f64, String> {
        if self.stopped() {
            return Err("stopped after an earlier Python exception".into());
        }
        Python::attach(|py| {
            let genes = PyArray1::from_slice(py, genes);
            let value = self.callable.bind(py).call1((genes, seed))?;
            value.extract::<f64>().map_err(|_| {
                let ty = value
                    .get_type()
                    .name()
                    .map_or_else(|_| "?".to_string(), |n| n.to_string());
                PyTypeError::new_err(format!("fitness must return a float, got {ty}"))
            })
        })
        .map_err(|e| self.fail(e))
    }
}

/// Runs `f` on the calling thread as the only worker of a rayon pool, so
/// that the `ga` crate's parallel evaluation is serial and keeps the GIL.
fn on_calling_thread<R: Send>(f: impl FnOnce() -> R + Send) -> PyResult<R> {
    thread_local! {
        static POOL: OnceCell<Result<rayon::ThreadPool, String>> = const { OnceCell::new() };
    }
    POOL.with(|cell| {
        let pool = cell.get_or_init(|| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .use_current_thread()
                .build()
                .map_err(|e| e.to_string())
        });
        match pool {
            Ok(pool) => Ok(pool.install(f)),
            Err(e) => Err(PyRuntimeError::new_err(format!(
                "cannot evaluate on the calling thread: {e}"
            ))),
        }
    })
}

/// One generation's statistics.
#[pyclass(name = "GenerationStats", module = "nao_cpg.ga", frozen, get_all)]
#[derive(Debug)]
pub struct PyGenerationStats {
    /// The generation, from 0.
    generation: usize,
    /// Its best fitness.
    best: f64,
    /// Its mean fitness.
    mean: f64,
    /// The standard deviation of its fitness.
    std: f64,
    /// How many individuals scored 0 or less.
    zero: usize,
    /// The best fitness of the run so far.
    best_so_far: f64,
    /// Evaluations in the generation.
    evaluations: usize,
    /// Wall-clock seconds of its evaluation.
    seconds: f64,
}

impl From<&ga::GenerationStats> for PyGenerationStats {
    fn from(s: &ga::GenerationStats) -> Self {
        Self {
            generation: s.generation,
            best: s.best,
            mean: s.mean,
            std: s.std,
            zero: s.zero,
            best_so_far: s.best_so_far,
            evaluations: s.evaluations,
            seconds: s.seconds,
        }
    }
}

#[pymethods]
impl PyGenerationStats {
    fn __repr__(&self) -> String {
        format!(
            "GenerationStats(generation={}, best={}, mean={}, std={}, zero={}, best_so_far={})",
            self.generation, self.best, self.mean, self.std, self.zero, self.best_so_far
        )
    }
}

/// How a GA run ended.
#[pyclass(name = "GaResult", module = "nao_cpg.ga", frozen, get_all)]
#[derive(Debug)]
pub struct PyGaResult {
    /// The best genes found: (genes,) float64.
    best_genes: Py<PyArray1<f64>>,
    /// Their fitness.
    best_fitness: f64,
    /// The generation they were evaluated in.
    best_generation: usize,
    /// The last evaluated population: (population, genes) float64.
    population: Py<PyArray2<f64>>,
    /// Its fitness: (population,) float64.
    fitness: Py<PyArray1<f64>>,
    /// Every generation's statistics.
    history: Vec<Py<PyGenerationStats>>,
    /// Whether the run stopped early on convergence.
    converged: bool,
}

#[pymethods]
impl PyGaResult {
    fn __repr__(&self) -> String {
        format!(
            "GaResult(best_fitness={}, best_generation={}, generations={}, converged={})",
            self.best_fitness,
            self.best_generation,
            self.history.len(),
            self.converged
        )
    }
}

pub(crate) fn result(py: Python<'_>, o: ga::Outcome) -> PyResult<PyGaResult> {
    let genes = o.population.first().map_or(0, |i| i.genes.len());
    let flat: Vec<f64> = o
        .population
        .iter()
        .flat_map(|i| i.genes.iter().copied())
        .collect();
    let fitness: Vec<f64> = o.population.iter().map(|i| i.fitness).collect();
    let history = o
        .history
        .iter()
        .map(|s| Py::new(py, PyGenerationStats::from(s)))
        .collect::<PyResult<_>>()?;
    Ok(PyGaResult {
        best_genes: PyArray1::from_vec(py, o.best.genes).unbind(),
        best_fitness: o.best.fitness,
        best_generation: o.best.generation,
        population: arrays::matrix(py, flat, genes.max(1))?.unbind(),
        fitness: PyArray1::from_vec(py, fitness).unbind(),
        history,
        converged: o.converged,
    })
}

pub(crate) fn bounds(b: &PyArrayLike2<'_, f64, AllowTypeChange>) -> PyResult<Bounds> {
    let shape = b.shape();
    if shape.len() != 2 || shape[1] != 2 {
        return Err(errors::invalid(format!(
            "bounds must have shape (genes, 2) of [lower, upper] rows, got {shape:?}"
        )));
    }
    let view = b.as_array();
    let pairs = view.rows().into_iter().map(|r| (r[0], r[1])).collect();
    Bounds::new(pairs).map_err(errors::ga)
}

/// A named choice of the spec (one spelling for the CLI, Python and files).
fn named<T: nao_walk::spec::Named>(name: &str) -> PyResult<T> {
    nao_walk::spec::parse_name(name).map_err(|e| errors::invalid(e.to_string()))
}

fn crossover(name: &str, alpha: f64) -> PyResult<Crossover> {
    Ok(match named(name)? {
        Crossover::Blend { .. } => Crossover::Blend { alpha },
        other => other,
    })
}

fn mutation(name: &str, sigma: f64) -> PyResult<Mutation> {
    // Checked whichever operator is chosen: a bad value is never silently ignored.
    if !(sigma.is_finite() && sigma > 0.0) {
        return Err(errors::invalid(format!(
            "mutation_sigma = {sigma} is invalid: must be finite and > 0"
        )));
    }
    Ok(match named(name)? {
        Mutation::Gaussian { .. } => Mutation::Gaussian { sigma },
        other => other,
    })
}

fn negative(name: &str) -> PyResult<NegativeFitness> {
    named(name)
}

/// Runs the GA with the fitness, and the callback after each generation.
fn drive(
    py: Python<'_>,
    fitness: PyFitness,
    callback: Option<Bound<'_, PyAny>>,
    run: impl FnOnce(&PyFitness, &mut dyn FnMut(&ga::Progress<'_>)) -> Result<ga::Outcome, GaError>
    + Send,
) -> PyResult<PyGaResult> {
    if let Some(cb) = &callback
        && !cb.is_callable()
    {
        return Err(PyTypeError::new_err(
            "callback must be a callable (GenerationStats) -> None",
        ));
    }
    let callback = callback.map(Bound::unbind);
    let outcome = on_calling_thread(|| {
        let mut observer = |p: &ga::Progress<'_>| {
            let Some(cb) = &callback else { return };
            if fitness.stopped() {
                return;
            }
            let called = Python::attach(|py| {
                let stats = Py::new(py, PyGenerationStats::from(p.stats))?;
                cb.bind(py).call1((stats,)).map(drop)
            });
            if let Err(e) = called {
                fitness.fail(e);
            }
        };
        run(&fitness, &mut observer)
    })?;
    match outcome {
        Ok(o) => match fitness.take_error() {
            // The callback failed after the last generation.
            Some(e) => Err(e),
            None => result(py, o),
        },
        Err(e) => Err(fitness.into_error(e)),
    }
}

/// The largest population `ga_run` accepts: the `ga` crate allocates a
/// generation up front, and an allocation failure would abort the process.
const MAX_POPULATION: usize = 10_000_000;

/// The GA's settings as Python passes them.
pub(crate) struct Settings<'a> {
    pub population: usize,
    pub generations: usize,
    pub crossover_probability: f64,
    pub mutation_probability: f64,
    pub elites: usize,
    pub crossover: &'a str,
    pub blend_alpha: f64,
    pub mutation: &'a str,
    pub mutation_sigma: f64,
    pub negative_fitness: &'a str,
    pub convergence_epsilon: f64,
    pub convergence_window: usize,
    pub seed: u64,
}

impl Settings<'_> {
    /// The `GaConfig` (checked further by `Ga::new`).
    pub(crate) fn config(&self) -> PyResult<GaConfig> {
        let population = self.population;
        if population > MAX_POPULATION {
            return Err(errors::invalid(format!(
                "population = {population} is more than the bindings allow ({MAX_POPULATION})"
            )));
        }
        Ok(GaConfig {
            population,
            generations: self.generations,
            crossover_probability: self.crossover_probability,
            mutation_probability: self.mutation_probability,
            elites: self.elites,
            crossover: crossover(self.crossover, self.blend_alpha)?,
            mutation: mutation(self.mutation, self.mutation_sigma)?,
            negative_fitness: negative(self.negative_fitness)?,
            // A Python fitness has no keep checks, so its parents weigh by their fitness.
            select_by: SelectBy::Fitness,
            convergence: Convergence {
                epsilon: self.convergence_epsilon,
                window: self.convergence_window,
            },
            seed: self.seed,
        })
    }
}

/// Creates the checkpoint folder, if any; a `CheckpointError` if it cannot.
pub(crate) fn create_checkpoint_dir(dir: Option<&std::path::Path>) -> PyResult<()> {
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir).map_err(|e| {
            errors::ga(GaError::Io {
                action: "create",
                path: dir.to_path_buf(),
                source: e,
            })
        })?;
    }
    Ok(())
}

/// Runs the paper's GA (§2.3) maximising `fitness(genes, seed)` over
/// `bounds`, an array-like of `[lower, upper]` rows.
#[pyfunction]
#[pyo3(signature = (fitness, bounds, *, population=200, generations=50, crossover_probability=0.8, mutation_probability=0.1, elites=1, crossover="blend", blend_alpha=0.5, mutation="uniform", mutation_sigma=0.1, negative_fitness="clamp", convergence_epsilon=0.01, convergence_window=25, seed=0, checkpoint_dir=None, problem="python", callback=None))]
#[allow(clippy::too_many_arguments)]
pub fn ga_run(
    py: Python<'_>,
    fitness: &Bound<'_, PyAny>,
    bounds: &Bound<'_, PyAny>,
    population: usize,
    generations: usize,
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
    seed: u64,
    checkpoint_dir: Option<PathBuf>,
    problem: &str,
    callback: Option<Bound<'_, PyAny>>,
) -> PyResult<PyGaResult> {
    let fitness = PyFitness::new(fitness)?;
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
    let bounds = arrays::float_matrix(bounds, "bounds")?;
    let ga = Ga::new(config, self::bounds(&bounds)?, problem).map_err(errors::ga)?;
    create_checkpoint_dir(checkpoint_dir.as_deref())?;
    let dir = checkpoint_dir.as_deref();
    drive(py, fitness, callback, |f, observer| {
        ga.run(f, dir, observer)
    })
}

/// Continues the run checkpointed in `checkpoint_dir` (same `problem`),
/// with the checkpoint's settings.
#[pyfunction]
#[pyo3(signature = (fitness, checkpoint_dir, *, problem="python", callback=None))]
pub fn ga_resume(
    py: Python<'_>,
    fitness: &Bound<'_, PyAny>,
    checkpoint_dir: PathBuf,
    problem: &str,
    callback: Option<Bound<'_, PyAny>>,
) -> PyResult<PyGaResult> {
    let fitness = PyFitness::new(fitness)?;
    drive(py, fitness, callback, |f, observer| {
        Ga::resume(problem, f, &checkpoint_dir, observer)
    })
}

/// The fitness of every row of `genes` (a 2-D array-like), as the GA
/// evaluates generation `generation` of a run seeded with `seed`: row `i`
/// gets seed `evaluation_seed(seed, generation, i)`, and a non-finite
/// fitness counts as 0. A pure function of its inputs, so a population can
/// be evaluated anywhere (with Ray, say) and compared bit for bit.
#[pyfunction]
#[pyo3(signature = (fitness, genes, seed, generation))]
pub fn ga_evaluate_population<'py>(
    py: Python<'py>,
    fitness: &Bound<'py, PyAny>,
    genes: &Bound<'py, PyAny>,
    seed: u64,
    generation: usize,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let fitness = PyFitness::new(fitness)?;
    let rows: Vec<Vec<f64>> = arrays::float_matrix(genes, "genes")?
        .as_array()
        .rows()
        .into_iter()
        .map(|r| r.to_vec())
        .collect();
    let values = on_calling_thread(|| ga::evaluate_population(&fitness, &rows, seed, generation))?;
    match values {
        Ok(v) => Ok(PyArray1::from_vec(py, v)),
        Err(e) => Err(fitness.into_error(e)),
    }
}

/// The seed the GA passes to the fitness of individual `index` of
/// `generation` in a run seeded with `seed`.
#[pyfunction]
pub fn ga_evaluation_seed(seed: u64, generation: usize, index: usize) -> u64 {
    ga::evaluation_seed(seed, generation, index)
}

/// `ga_evaluation_seed` for individuals `0..count`: (count,) uint64.
#[pyfunction]
pub fn ga_evaluation_seeds(
    py: Python<'_>,
    seed: u64,
    generation: usize,
    count: usize,
) -> PyResult<Bound<'_, PyArray1<u64>>> {
    let mut v = arrays::buffer(count)?;
    v.extend((0..count).map(|i| ga::evaluation_seed(seed, generation, i)));
    Ok(PyArray1::from_vec(py, v))
}
