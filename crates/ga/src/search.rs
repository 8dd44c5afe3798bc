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
    /// Whether their [`Fitness::keep_score`](crate::Fitness::keep_score) is asked, not their
    /// fitness: in a search that [checks what it keeps](Search::check_kept), after the
    /// generation's fitness, for the best few that could be kept.
    pub keep: bool,
}

/// How many keep checks are asked at a time: after each batch the bar an individual must beat
/// to be kept rises, so fewer are asked than if all candidates were. Fixed, so that which
/// genomes are checked does not depend on the thread count.
const KEEP_BATCH: usize = 4;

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
    /// Whether elites and the best are ranked by their keep score ([`Self::check_kept`]).
    check_kept: bool,
    /// The generation evaluated, while its keep checks are asked: its individuals, how many
    /// of them were evaluated, and the checks outstanding.
    checking: Option<Checking>,
    /// When the current generation was first asked for: its evaluation time starts then.
    asked_at: Option<Instant>,
}

#[derive(Debug, Clone)]
struct Checking {
    population: Vec<Individual>,
    evaluated: usize,
    asked: Vec<usize>,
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
            check_kept: false,
            checking: None,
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
                check_kept: false,
                checking: None,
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

    /// Whether the search keeps (as elites, and as its best) by the keep score, the lower of
    /// an individual's fitness and its [`Fitness::keep_score`](crate::Fitness::keep_score):
    /// after each generation's fitness it asks the keep scores of the individuals that could
    /// be kept, best fitness first, until no unchecked one could beat the last of the elites.
    /// Off by default (the paper's GA).
    pub fn check_kept(mut self, on: bool) -> Self {
        self.check_kept = on;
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

    /// Whether [`Self::ask`] hands out keep checks now, not the generation's genomes.
    pub fn asks_keep(&self) -> bool {
        self.checking.is_some()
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
        if let Some(checking) = &self.checking {
            let candidates = checking
                .asked
                .iter()
                .map(|&index| Candidate {
                    index,
                    genes: checking.population[index].genes.clone(),
                    seed: evaluation_seed(seed, self.generation, index),
                })
                .collect();
            return Some(Ask {
                generation: self.generation,
                candidates,
                keep: true,
            });
        }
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
            keep: false,
        })
    }

    /// The fitness of the candidates of [`Self::ask`] for `generation`, in their order (a
    /// non-finite value counts as 0), or their keep scores if the ask was for those. Returns
    /// whether that completed the generation (its statistics, the best so far, whether the
    /// run has finished, the next generation to ask for); if not, its keep checks are asked
    /// next.
    pub fn tell(&mut self, generation: usize, fitness: &[f64]) -> Result<bool, GaError> {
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
        if let Some(mut checking) = self.checking.take() {
            if fitness.len() != checking.asked.len() {
                let n = checking.asked.len();
                self.checking = Some(checking);
                return Err(GaError::Tell(format!(
                    "{} keep scores for the {n} keep checks of generation {generation}",
                    fitness.len()
                )));
            }
            for (&i, &k) in checking.asked.iter().zip(fitness) {
                let k = if k.is_nan() { 0.0 } else { k };
                let kept = checking.population[i].fitness.min(k);
                let key_i = key(&checking.population[i].genes);
                for ind in &mut checking.population {
                    if ind.kept.is_none() && key(&ind.genes) == key_i {
                        ind.kept = Some(kept);
                    }
                }
            }
            checking.asked = self.keep_checks(&checking.population);
            if !checking.asked.is_empty() {
                self.checking = Some(checking);
                return Ok(false);
            }
            self.complete(checking.population, checking.evaluated);
            return Ok(true);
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
        let mut population: Vec<Individual> = genes
            .into_iter()
            .zip(&values)
            .map(|(genes, &fitness)| Individual {
                genes,
                fitness,
                generation,
                kept: None,
            })
            .collect();
        if self.check_kept {
            // Genomes checked in the generation before keep their keep score, as they keep
            // their fitness.
            let previous: HashMap<Vec<u64>, f64> = self
                .population
                .iter()
                .filter_map(|i| Some((key(&i.genes), i.kept?)))
                .collect();
            for ind in &mut population {
                ind.kept = previous.get(&key(&ind.genes)).copied();
            }
            let checks = self.keep_checks(&population);
            if !checks.is_empty() {
                self.checking = Some(Checking {
                    population,
                    evaluated: asked,
                    asked: checks,
                });
                return Ok(false);
            }
        }
        self.complete(population, asked);
        Ok(true)
    }

    /// The next keep checks a search that checks what it keeps asks of `population`: the
    /// unchecked individuals (one per genome), best fitness first, whose fitness exceeds both
    /// 0 and the keep score of the last elite so far, at most [`KEEP_BATCH`].
    fn keep_checks(&self, population: &[Individual]) -> Vec<usize> {
        let elites = self.ga.config().elites;
        let mut kept: Vec<f64> = population
            .iter()
            .filter_map(|i| i.kept)
            .filter(|&k| k > 0.0)
            .collect();
        kept.sort_by(|a, b| b.total_cmp(a));
        let bar = if elites > 0 && kept.len() >= elites {
            kept[elites - 1].max(0.0)
        } else {
            0.0
        };
        let mut order: Vec<usize> = (0..population.len()).collect();
        order.sort_by(|&a, &b| population[b].fitness.total_cmp(&population[a].fitness));
        let mut asked: Vec<usize> = Vec::new();
        for i in order {
            let ind = &population[i];
            if ind.fitness <= bar || asked.len() == KEEP_BATCH {
                break;
            }
            let k = key(&ind.genes);
            if ind.kept.is_none() && !asked.iter().any(|&j| key(&population[j].genes) == k) {
                asked.push(i);
            }
        }
        asked
    }

    /// Completes the generation `population`, `evaluated` of whose genomes were evaluated.
    fn complete(&mut self, population: Vec<Individual>, evaluated: usize) {
        let generation = self.generation;
        let values: Vec<f64> = population.iter().map(|i| i.fitness).collect();
        // The first of equals wins, so ties resolve the same way always.
        let gen_best = population
            .iter()
            .fold(&population[0], |b, i| if i.keeps_over(b) { i } else { b });
        if self.best.as_ref().is_none_or(|b| gen_best.keeps_over(b)) {
            self.best = Some(gen_best.clone());
        }
        let best_so_far = self
            .best
            .as_ref()
            .map_or(gen_best.keep_rank(), Individual::keep_rank);
        self.history.push(GenerationStats::of(
            generation,
            &values,
            best_so_far,
            evaluated,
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
