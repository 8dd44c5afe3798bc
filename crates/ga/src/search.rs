//! The generation loop as ask and tell: [`Search::ask`] hands out the genomes of a generation
//! with their evaluation seeds, [`Search::tell`] takes their fitness back, so the evaluation can
//! run anywhere (threads, processes, a cluster) while the search stays one deterministic
//! sequence. [`crate::Ga::run`] is this loop with the evaluations on rayon.

use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

use crate::GaError;
use crate::checkpoint::{self, Checkpoint};
use crate::engine::{Ga, GenerationStats, Individual, Outcome, Progress, evaluation_seed};

/// One genome to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Its place in the generation.
    pub index: usize,
    /// The genes, within the bounds.
    pub genes: Vec<f64>,
    /// The seed to evaluate it with ([`evaluation_seed`] of the run, generation and index).
    pub seed: u64,
}

/// What [`Search::ask`] hands out: the genomes of one generation still to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct Ask {
    /// The generation, from 0.
    pub generation: usize,
    /// Its genomes whose fitness is not known yet, in population order. With
    /// [`Search::reuse_evaluations`] on, a genome evaluated in the previous generation (an
    /// elite, a child that neither crossover nor mutation changed) or earlier in this one is
    /// not asked again.
    pub candidates: Vec<Candidate>,
}

/// A search in progress: the generation to evaluate, the best so far, the history.
#[derive(Debug, Clone)]
pub struct Search {
    ga: Ga,
    generation: usize,
    /// The generation being evaluated.
    genes: Vec<Vec<f64>>,
    /// For each of its genomes, the fitness known without a walk, or the candidate to ask.
    known: Vec<Known>,
    /// The last evaluated generation.
    population: Vec<Individual>,
    best: Option<Individual>,
    history: Vec<GenerationStats>,
    finished: bool,
    converged: bool,
    reuse: bool,
    /// When the current generation was first asked for: its evaluation time starts then.
    asked_at: Option<Instant>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Known {
    Fitness(f64),
    /// The same genes as the generation's genome at this index.
    SameAs(usize),
    Ask,
}

/// The bit patterns of genes: equal exactly when the genes are.
fn key(genes: &[f64]) -> Vec<u64> {
    genes.iter().map(|g| g.to_bits()).collect()
}

impl Search {
    pub(crate) fn new(
        ga: Ga,
        generation: usize,
        genes: Vec<Vec<f64>>,
        population: Vec<Individual>,
        best: Option<Individual>,
        history: Vec<GenerationStats>,
    ) -> Self {
        let mut search = Self {
            ga,
            generation,
            // Set by `plan`.
            known: Vec::new(),
            genes,
            population,
            best,
            history,
            finished: false,
            converged: false,
            reuse: false,
            asked_at: None,
        };
        search.plan();
        search
    }

    /// Continues the run checkpointed in `dir`, which must be of `problem`; its settings are
    /// the checkpoint's.
    pub fn resume(problem: &str, dir: &Path) -> Result<Self, GaError> {
        let cp = Checkpoint::read(dir)?;
        if cp.problem != problem {
            return Err(GaError::ForeignCheckpoint {
                path: dir.join(checkpoint::FILE_NAME),
                reason: format!("it is for problem {:?}, not {problem:?}", cp.problem),
            });
        }
        Self::from_checkpoint(cp)
    }

    /// The search a checkpoint holds: finished, or about to ask the generation after the
    /// checkpointed one.
    pub fn from_checkpoint(cp: Checkpoint) -> Result<Self, GaError> {
        let ga = Ga::new(cp.config, cp.bounds.clone(), cp.problem)?;
        if cp.finished {
            let converged = cp.generation + 1 < cp.config.generations;
            return Ok(Self {
                ga,
                generation: cp.generation,
                genes: Vec::new(),
                known: Vec::new(),
                population: cp.population,
                best: Some(cp.best),
                history: cp.history,
                finished: true,
                converged,
                reuse: false,
                asked_at: None,
            });
        }
        let next = ga.breed(&cp.population, cp.generation);
        Ok(Self::new(
            ga,
            cp.generation + 1,
            next,
            cp.population,
            Some(cp.best),
            cp.history,
        ))
    }

    /// Whether a genome already evaluated (in the previous generation, or earlier in this
    /// one) takes its known fitness instead of being asked again. Only for a fitness that is a
    /// function of the genes alone: one that uses its seed would get another seed for the
    /// same genes. Off by default.
    pub fn reuse_evaluations(mut self, on: bool) -> Self {
        self.reuse = on;
        self.plan();
        self
    }

    fn plan(&mut self) {
        self.known = vec![Known::Ask; self.genes.len()];
        if !self.reuse {
            return;
        }
        let previous: HashMap<Vec<u64>, f64> = self
            .population
            .iter()
            .map(|i| (key(&i.genes), i.fitness))
            .collect();
        let mut first: HashMap<Vec<u64>, usize> = HashMap::new();
        for (i, genes) in self.genes.iter().enumerate() {
            let k = key(genes);
            self.known[i] = if let Some(&f) = previous.get(&k) {
                Known::Fitness(f)
            } else if let Some(&j) = first.get(&k) {
                Known::SameAs(j)
            } else {
                first.insert(k, i);
                Known::Ask
            };
        }
    }

    /// The settings, bounds and problem.
    pub fn ga(&self) -> &Ga {
        &self.ga
    }

    /// The generation to evaluate next (after the run finished: the last one evaluated).
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// Whether the run has ended (its last generation, or converged).
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// The genomes of the current generation still to evaluate; `None` once the run has
    /// finished. Asking again gives the same genomes.
    pub fn ask(&mut self) -> Option<Ask> {
        if self.finished {
            return None;
        }
        self.asked_at.get_or_insert_with(Instant::now);
        let seed = self.ga.config().seed;
        let candidates = self
            .genes
            .iter()
            .zip(&self.known)
            .enumerate()
            .filter(|(_, (_, k))| **k == Known::Ask)
            .map(|(index, (genes, _))| Candidate {
                index,
                genes: genes.clone(),
                seed: evaluation_seed(seed, self.generation, index),
            })
            .collect();
        Some(Ask {
            generation: self.generation,
            candidates,
        })
    }

    /// The fitness of the candidates of [`Self::ask`] for `generation`, in their order (a
    /// non-finite value counts as 0). Completes the generation: its statistics, the best so
    /// far, whether the run has finished, and the next generation to ask for.
    pub fn tell(&mut self, generation: usize, fitness: &[f64]) -> Result<(), GaError> {
        if self.finished || generation != self.generation {
            return Err(GaError::Tell(format!(
                "fitness for generation {generation}, but the search {}",
                if self.finished {
                    format!("finished at generation {}", self.generation)
                } else {
                    format!("is at generation {}", self.generation)
                }
            )));
        }
        let asked = self.known.iter().filter(|k| **k == Known::Ask).count();
        if fitness.len() != asked {
            return Err(GaError::Tell(format!(
                "{} fitness values for the {asked} candidates of generation {generation}",
                fitness.len()
            )));
        }
        let mut told = fitness.iter().map(|&f| if f.is_finite() { f } else { 0.0 });
        let mut values = Vec::with_capacity(self.genes.len());
        for i in 0..self.genes.len() {
            let f = match self.known[i] {
                Known::Fitness(f) => f,
                Known::SameAs(j) => values[j],
                Known::Ask => told.next().unwrap_or(0.0),
            };
            values.push(f);
        }
        let genes = std::mem::take(&mut self.genes);
        let population: Vec<Individual> = genes
            .into_iter()
            .zip(&values)
            .map(|(genes, &fitness)| Individual {
                genes,
                fitness,
                generation,
            })
            .collect();
        // The first of equals wins, so ties resolve the same way always.
        let gen_best =
            population.iter().fold(
                &population[0],
                |b, i| {
                    if i.fitness > b.fitness { i } else { b }
                },
            );
        if self
            .best
            .as_ref()
            .is_none_or(|b| gen_best.fitness > b.fitness)
        {
            self.best = Some(gen_best.clone());
        }
        let best_so_far = self.best.as_ref().map_or(gen_best.fitness, |b| b.fitness);
        self.history.push(GenerationStats::of(
            generation,
            &values,
            best_so_far,
            asked,
            self.asked_at.map_or(0.0, |t| t.elapsed().as_secs_f64()),
        ));
        self.population = population;
        self.converged = self.ga.converged(&self.history);
        self.finished = self.converged || generation + 1 >= self.ga.config().generations;
        if !self.finished {
            self.genes = self.ga.breed(&self.population, generation);
            self.generation += 1;
            self.plan();
        }
        self.asked_at = None;
        Ok(())
    }

    /// The state after the last [`Self::tell`], to write with [`Checkpoint::write`]; `None`
    /// before the first generation is told.
    pub fn checkpoint(&self) -> Option<Checkpoint> {
        let best = self.best.clone()?;
        let c = self.ga.config();
        Some(Checkpoint {
            format: checkpoint::FORMAT.into(),
            version: checkpoint::VERSION,
            problem: self.ga.problem().to_string(),
            config: *c,
            bounds: self.ga.bounds().clone(),
            generation: self.history.last().map_or(0, |s| s.generation),
            population: self.population.clone(),
            best,
            history: self.history.clone(),
            finished: self.finished,
        })
    }

    /// What the observer of a run sees after a generation; `None` before the first.
    pub fn progress(&self) -> Option<Progress<'_>> {
        Some(Progress {
            stats: self.history.last()?,
            best: self.best.as_ref()?,
            generations: self.ga.config().generations,
            population: self.ga.config().population,
        })
    }

    /// The run's result so far: the best individual, the history, the last evaluated
    /// population; `None` before the first generation is told.
    pub fn outcome(&self) -> Option<Outcome> {
        Some(Outcome {
            best: self.best.clone()?,
            history: self.history.clone(),
            population: self.population.clone(),
            converged: self.converged,
        })
    }
}
