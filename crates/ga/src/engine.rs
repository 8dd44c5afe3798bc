//! The generational loop.

use std::path::Path;

use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::operators::{Roulette, cross, mutate};
use crate::search::{Ask, Search};
use crate::{Bounds, GaConfig, GaError, SelectBy};

/// A fitness function over genes: the GA knows nothing else of the problem.
///
/// `seed` is derived from the run's seed, the generation and the
/// individual's place in it, for problems that draw random numbers (a
/// random obstacle course, say). An evaluation must be a pure function of
/// `genes` and `seed`: that is what makes a run reproducible at any thread
/// count, resumable, and distributable.
pub trait Fitness: Sync {
    /// The fitness of one individual; higher is better. A non-finite value
    /// counts as 0. An error stops the run (after the last complete
    /// generation was checkpointed).
    fn evaluate(&self, genes: &[f64], seed: u64) -> Result<f64, String>;

    /// Whether the fitness uses its seed. One that does not is a function of the genes alone,
    /// and the run then never evaluates the same genes twice in a row of generations (an
    /// elite, an unchanged child: see [`Search::reuse_evaluations`]).
    fn depends_on_seed(&self) -> bool {
        true
    }

    /// Whether the search keeps (as elites, and as the reported best) only individuals whose
    /// fitness holds under [`Self::keep_score`]. False: the paper's GA, which keeps the best
    /// fitness as it is.
    fn checks_kept(&self) -> bool {
        false
    }

    /// A stricter score of the genes, for the few individuals the search would keep: an
    /// individual's keep score is the lower of its fitness and this (a robust gait's, say:
    /// the same walk under pushes). Selection still goes by the fitness, so the search keeps
    /// its slope; only what it carries over unchanged and reports must hold. Asked only with
    /// [`Self::checks_kept`], of the individuals that could be kept.
    fn keep_score(&self, genes: &[f64], seed: u64) -> Result<f64, String> {
        let _ = (genes, seed);
        Ok(f64::INFINITY)
    }
}

impl<F> Fitness for F
where
    F: Fn(&[f64], u64) -> Result<f64, String> + Sync,
{
    fn evaluate(&self, genes: &[f64], seed: u64) -> Result<f64, String> {
        self(genes, seed)
    }
}

/// Genes with their fitness.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    /// The genes, within the bounds.
    pub genes: Vec<f64>,
    /// Their fitness.
    pub fitness: f64,
    /// The generation it was evaluated in.
    pub generation: usize,
    /// Its keep score (the lower of its fitness and [`Fitness::keep_score`]), if it was
    /// checked: only in a search that [checks what it keeps](Fitness::checks_kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kept: Option<f64>,
}

impl Individual {
    /// What ranks it for keeping: its keep score if it was checked, else its fitness (in a
    /// search that checks, an unchecked individual never ranks above the last one kept).
    pub fn keep_rank(&self) -> f64 {
        self.kept.unwrap_or(self.fitness)
    }

    /// Whether it ranks above `other` for keeping: by [`Self::keep_rank`], then (among
    /// individuals that hold equally, none at all say) by fitness.
    pub fn keeps_over(&self, other: &Individual) -> bool {
        (self.keep_rank(), self.fitness) > (other.keep_rank(), other.fitness)
    }
}

/// Statistics of one evaluated generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats {
    /// The generation, from 0.
    pub generation: usize,
    /// Its best fitness.
    pub best: f64,
    /// Its mean fitness.
    pub mean: f64,
    /// The standard deviation of its fitness.
    pub std: f64,
    /// How many of its individuals scored 0 or less.
    pub zero: usize,
    /// The best fitness of the run so far.
    pub best_so_far: f64,
    /// Genomes evaluated in this generation; the others' fitness was known from the
    /// generation before (see [`Search::reuse_evaluations`]).
    pub evaluations: usize,
    /// Wall-clock seconds its evaluation took (not part of the result:
    /// it differs between runs).
    pub seconds: f64,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The best individual found.
    pub best: Individual,
    /// Every generation's statistics.
    pub history: Vec<GenerationStats>,
    /// The last evaluated population.
    pub population: Vec<Individual>,
    /// Whether it stopped early on convergence.
    pub converged: bool,
}

/// Seeds for generation `g`: evaluation of individual `i`, and breeding.
fn mix(seed: u64, a: u64, b: u64) -> u64 {
    // SplitMix64 finaliser over a simple combination: distinct inputs give
    // unrelated outputs.
    let mut z =
        seed ^ a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of individual `index` of `generation`, as passed to
/// [`Fitness::evaluate`].
pub fn evaluation_seed(run_seed: u64, generation: usize, index: usize) -> u64 {
    mix(run_seed, generation as u64 + 1, index as u64 + 1)
}

fn breeding_rng(run_seed: u64, generation: usize) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(mix(run_seed, generation as u64 + 1, 0))
}

/// Evaluates every individual; in parallel with the `parallel` feature.
/// Results come back in population order whatever the thread count.
pub fn evaluate_population<F: Fitness + ?Sized>(
    fitness: &F,
    genes: &[Vec<f64>],
    run_seed: u64,
    generation: usize,
) -> Result<Vec<f64>, GaError> {
    evaluate_all(fitness, genes.len(), false, |i| {
        (&genes[i][..], evaluation_seed(run_seed, generation, i))
    })
}

/// Evaluates the candidates of `ask` with their seeds; in parallel with the `parallel`
/// feature, results in the candidates' order whatever the thread count.
/// With [`Ask::keep`], their [`Fitness::keep_score`]s instead of their fitness.
pub fn evaluate_ask<F: Fitness + ?Sized>(fitness: &F, ask: &Ask) -> Result<Vec<f64>, GaError> {
    evaluate_all(fitness, ask.candidates.len(), ask.keep, |i| {
        let c = &ask.candidates[i];
        (&c.genes[..], c.seed)
    })
}

fn evaluate_all<'a, F: Fitness + ?Sized>(
    fitness: &F,
    n: usize,
    keep: bool,
    item: impl Fn(usize) -> (&'a [f64], u64) + Sync,
) -> Result<Vec<f64>, GaError> {
    let one = |i: usize| {
        let (genes, seed) = item(i);
        let f = if keep {
            fitness.keep_score(genes, seed)
        } else {
            fitness.evaluate(genes, seed)
        }
        .map_err(GaError::Fitness)?;
        Ok(if f.is_finite() || (keep && f == f64::INFINITY) {
            f
        } else {
            0.0
        })
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(one).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..n).map(one).collect()
    }
}

/// A genetic algorithm over bounded real genes.
#[derive(Debug, Clone)]
pub struct Ga {
    config: GaConfig,
    bounds: Bounds,
    problem: String,
}

/// What the run tells its observer after each generation.
#[derive(Debug)]
pub struct Progress<'a> {
    /// The generation's statistics.
    pub stats: &'a GenerationStats,
    /// The best individual so far.
    pub best: &'a Individual,
    /// The configured number of generations.
    pub generations: usize,
    /// Individuals per generation.
    pub population: usize,
}

impl Ga {
    /// A GA with validated settings. `problem` names the fitness problem
    /// in checkpoints, so that a checkpoint resumes only the same problem.
    pub fn new(
        config: GaConfig,
        bounds: Bounds,
        problem: impl Into<String>,
    ) -> Result<Self, GaError> {
        config.validate()?;
        Ok(Self {
            config,
            bounds,
            problem: problem.into(),
        })
    }

    /// The settings.
    pub fn config(&self) -> &GaConfig {
        &self.config
    }

    /// The name of the fitness problem, as checkpoints hold it.
    pub fn problem(&self) -> &str {
        &self.problem
    }

    /// The search space.
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// Runs from a random initial population. With `checkpoints`, writes a
    /// checkpoint there after every generation.
    pub fn run<F: Fitness + ?Sized>(
        &self,
        fitness: &F,
        checkpoints: Option<&Path>,
        observer: &mut dyn FnMut(&Progress<'_>),
    ) -> Result<Outcome, GaError> {
        self.run_from(fitness, &[], checkpoints, observer)
    }

    /// Runs from an initial population whose first individuals are
    /// `initial` (for example the best of an earlier run on an easier
    /// problem) and whose others are random, drawn exactly as [`Self::run`]
    /// draws them. Each must have one gene per bound, within it; at most a
    /// population's worth.
    pub fn run_from<F: Fitness + ?Sized>(
        &self,
        fitness: &F,
        initial: &[Vec<f64>],
        checkpoints: Option<&Path>,
        observer: &mut dyn FnMut(&Progress<'_>),
    ) -> Result<Outcome, GaError> {
        let search = self
            .start(initial)?
            .reuse_evaluations(!fitness.depends_on_seed())
            .check_kept(fitness.checks_kept());
        drive(search, fitness, checkpoints, observer)
    }

    /// The ask/tell search of [`Self::run_from`], before its first generation: the caller
    /// evaluates each [`Search::ask`] wherever it likes and [`Search::tell`]s the fitness.
    pub fn start(&self, initial: &[Vec<f64>]) -> Result<Search, GaError> {
        self.check_initial(initial)?;
        let mut rng = ChaCha8Rng::seed_from_u64(mix(self.config.seed, 0, 0));
        let mut genes: Vec<Vec<f64>> = (0..self.config.population)
            .map(|_| {
                self.bounds
                    .as_slice()
                    .iter()
                    .map(|&(lo, hi)| lo + rng.random::<f64>() * (hi - lo))
                    .collect()
            })
            .collect();
        genes[..initial.len()].clone_from_slice(initial);
        Ok(Search::new(
            self.clone(),
            0,
            genes,
            Vec::new(),
            None,
            Vec::new(),
        ))
    }

    fn check_initial(&self, initial: &[Vec<f64>]) -> Result<(), GaError> {
        let invalid = |index, reason| Err(GaError::InvalidInitial { index, reason });
        if initial.len() > self.config.population {
            return invalid(
                self.config.population,
                format!(
                    "{} given, more than the population of {}",
                    initial.len(),
                    self.config.population
                ),
            );
        }
        for (index, genes) in initial.iter().enumerate() {
            if genes.len() != self.bounds.len() {
                return invalid(
                    index,
                    format!(
                        "{} genes, the bounds have {}",
                        genes.len(),
                        self.bounds.len()
                    ),
                );
            }
            for (gene, (&g, &(lo, hi))) in genes.iter().zip(self.bounds.as_slice()).enumerate() {
                if !(lo..=hi).contains(&g) {
                    return invalid(index, format!("gene {gene} = {g} is outside [{lo}, {hi}]"));
                }
            }
        }
        Ok(())
    }

    /// Continues the run checkpointed in `dir`, which must be of the same
    /// problem; its settings are the checkpoint's.
    pub fn resume<F: Fitness + ?Sized>(
        problem: &str,
        fitness: &F,
        dir: &Path,
        observer: &mut dyn FnMut(&Progress<'_>),
    ) -> Result<Outcome, GaError> {
        let search = Search::resume(problem, dir)?
            .reuse_evaluations(!fitness.depends_on_seed())
            .check_kept(fitness.checks_kept());
        drive(search, fitness, Some(dir), observer)
    }

    /// The next generation: the elites unchanged, the rest bred from
    /// roulette-selected parents by crossover and mutation.
    pub(crate) fn breed(&self, population: &[Individual], generation: usize) -> Vec<Vec<f64>> {
        let c = &self.config;
        let mut rng = breeding_rng(c.seed, generation);
        let fitness: Vec<f64> = population.iter().map(|i| i.fitness).collect();
        let mut order: Vec<usize> = (0..population.len()).collect();
        // In a search that checks what it keeps, only what held is carried over, best first;
        // the other elites' places are bred.
        let checked = population.iter().any(|i| i.kept.is_some());
        if checked {
            order.retain(|&i| population[i].kept.is_some_and(|k| k > 0.0));
        }
        let rank: Vec<f64> = population.iter().map(Individual::keep_rank).collect();
        // Stable sort: equal ranks keep population order.
        order.sort_by(|&a, &b| rank[b].total_cmp(&rank[a]));
        let mut next: Vec<Vec<f64>> = order[..c.elites.min(order.len())]
            .iter()
            .map(|&i| population[i].genes.clone())
            .collect();
        let weights = match c.select_by {
            SelectBy::Fitness => &fitness,
            SelectBy::Kept => &rank,
        };
        let wheel = Roulette::new(weights, c.negative_fitness);
        while next.len() < c.population {
            let mut a = population[wheel.spin(&mut rng)].genes.clone();
            let mut b = population[wheel.spin(&mut rng)].genes.clone();
            if rng.random_bool(c.crossover_probability) {
                cross(c.crossover, &mut a, &mut b, &self.bounds, &mut rng);
            }
            for child in [a, b] {
                if next.len() < c.population {
                    let mut child = child;
                    mutate(
                        c.mutation,
                        &mut child,
                        c.mutation_probability,
                        &self.bounds,
                        &mut rng,
                    );
                    next.push(child);
                }
            }
        }
        next
    }

    pub(crate) fn converged(&self, history: &[GenerationStats]) -> bool {
        let conv = self.config.convergence;
        if conv.epsilon <= 0.0 || history.len() < conv.window {
            return false;
        }
        let recent = &history[history.len() - conv.window..];
        let hi = recent.iter().map(|s| s.best).fold(f64::MIN, f64::max);
        let lo = recent.iter().map(|s| s.best).fold(f64::MAX, f64::min);
        hi > 0.0 && hi - lo < conv.epsilon
    }
}

impl GenerationStats {
    /// The statistics of a generation whose fitness values are `values`, `evaluations` of
    /// them evaluated (the others known from before) in `seconds`.
    pub(crate) fn of(
        generation: usize,
        values: &[f64],
        best_so_far: f64,
        evaluations: usize,
        seconds: f64,
    ) -> Self {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        GenerationStats {
            generation,
            best: values.iter().copied().fold(f64::MIN, f64::max),
            mean,
            std: var.sqrt(),
            zero: values.iter().filter(|&&v| v <= 0.0).count(),
            best_so_far,
            evaluations,
            seconds,
        }
    }
}

/// Runs `search` to its end with the evaluations on rayon, checkpointing into `checkpoints`
/// after every generation (before the observer sees it).
fn drive<F: Fitness + ?Sized>(
    mut search: Search,
    fitness: &F,
    checkpoints: Option<&Path>,
    observer: &mut dyn FnMut(&Progress<'_>),
) -> Result<Outcome, GaError> {
    while let Some(ask) = search.ask() {
        let values = evaluate_ask(fitness, &ask)?;
        if !search.tell(ask.generation, &values)? {
            // Keep checks of this generation are asked next.
            continue;
        }
        if let (Some(dir), Some(cp)) = (checkpoints, search.checkpoint()) {
            cp.write(dir)?;
        }
        if let Some(p) = search.progress() {
            observer(&p);
        }
    }
    search.outcome().ok_or(GaError::Tell(
        "the search finished before a generation was evaluated".into(),
    ))
}
