//! The GA's settings, with the paper's defaults (§2.3, §4), and the
//! operators it leaves open, each a documented choice.

use serde::{Deserialize, Serialize};

use crate::GaError;

/// How two parents make two children (applied with
/// [`GaConfig::crossover_probability`]; otherwise the children are copies).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", deny_unknown_fields)]
pub enum Crossover {
    /// Blend crossover BLX-α (Eshelman & Schaffer 1993), the default with
    /// α = 0.5: each child gene is drawn uniformly from the parents' interval
    /// widened by α times its length on both sides, then clipped to the
    /// bounds. Explores around and between the parents, which suits real
    /// genes better than swapping them.
    Blend {
        /// The widening α ≥ 0 (absent: 0.5).
        #[serde(default = "half")]
        alpha: f64,
    },
    /// Whole arithmetic crossover: children `λa + (1-λ)b` and
    /// `(1-λ)a + λb` with one λ uniform in [0, 1].
    Arithmetic,
    /// Uniform crossover: each gene swapped between the children with
    /// probability ½.
    Uniform,
    /// Single-point crossover: the tails after a random cut are swapped.
    SinglePoint,
}

/// How a child's genes are mutated (each gene independently, with
/// [`GaConfig::mutation_probability`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", deny_unknown_fields)]
pub enum Mutation {
    /// Add a normal deviate of standard deviation `sigma` times the gene's
    /// range, then clip to the bounds.
    Gaussian {
        /// Standard deviation as a fraction of the gene's range (absent: 0.1).
        #[serde(default = "tenth")]
        sigma: f64,
    },
    /// Replace the gene with a uniform draw within its bounds. The default:
    /// the walk's fitness is chaotic in the genes, so an elite is often a
    /// lucky point its Gaussian neighbours cannot match, and the search stalls.
    /// Measured on the paper-scale walk search (200 × 50): seed 0 reached
    /// 0.193 m/s with this and stalled at 0.049 m/s with Gaussian σ = 0.1;
    /// seed 1 reached 0.072 and about 0.07 m/s.
    Uniform,
}

/// What roulette selection does with negative fitness, which the paper's
/// f = α·vel − γ·dev can produce (walking backwards, or far off line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NegativeFitness {
    /// Count it as 0, like a fall (the default): such gaits are no better
    /// than falling, and the wheel stays proportional to fitness.
    Clamp,
    /// Subtract the generation's lowest fitness from all, so that every
    /// individual but the worst keeps a chance.
    Shift,
}

/// What roulette selection weighs parents by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SelectBy {
    /// Their fitness (the paper's, and the default).
    #[default]
    Fitness,
    /// Their keep rank ([`Individual::keep_rank`](crate::Individual::keep_rank)): in a search
    /// that checks what it keeps, an individual whose check refused it breeds no more than its
    /// keep score says (a refused one: not at all), instead of by the fitness the check did not
    /// believe. Without checks the same as `Fitness`.
    Kept,
}

/// When the run stops before [`GaConfig::generations`]: the paper stops
/// "when the variation of the fitness function is lower than ε".
///
/// Here that is read as: the best fitness of the last `window` generations
/// spans less than `epsilon` (max − min < ε) and is positive. The
/// positivity guard keeps a run whose individuals all still fall (fitness 0
/// throughout) from stopping for having "converged" on nothing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Convergence {
    /// ε; the paper's 0.01. 0 disables early stopping.
    pub epsilon: f64,
    /// How many generations the best fitness is watched over. Default 25:
    /// with 10, seed 1 of the paper-scale walk search stopped at generation
    /// 12 with 0.067 m/s, stuck since generation 2; seed 2's best was flat
    /// for generations 6–10 and then rose from 15.6 to 20.0 (0.268 m/s).
    pub window: usize,
}

impl Default for Convergence {
    fn default() -> Self {
        Self {
            epsilon: 0.01,
            window: 25,
        }
    }
}

fn half() -> f64 {
    0.5
}

fn tenth() -> f64 {
    0.1
}

/// All settings of a run; a setting left out takes its default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaConfig {
    /// Individuals per generation; the paper's 200.
    pub population: usize,
    /// The most generations to evaluate. Default 50.
    pub generations: usize,
    /// Probability that a pair of parents is crossed; the paper's 0.8.
    pub crossover_probability: f64,
    /// Probability that each gene of a child mutates; the paper's 0.1.
    pub mutation_probability: f64,
    /// Best individuals carried over unchanged; the paper's 1.
    pub elites: usize,
    /// The crossover operator.
    pub crossover: Crossover,
    /// The mutation operator.
    pub mutation: Mutation,
    /// Negative fitness under roulette selection.
    pub negative_fitness: NegativeFitness,
    /// What roulette selection weighs parents by.
    pub select_by: SelectBy,
    /// Early stopping.
    pub convergence: Convergence,
    /// The seed that fixes the whole run.
    pub seed: u64,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population: 200,
            generations: 50,
            crossover_probability: 0.8,
            mutation_probability: 0.1,
            elites: 1,
            crossover: Crossover::Blend { alpha: 0.5 },
            mutation: Mutation::Uniform,
            negative_fitness: NegativeFitness::Clamp,
            select_by: SelectBy::Fitness,
            convergence: Convergence::default(),
            seed: 0,
        }
    }
}

impl GaConfig {
    /// The largest population accepted.
    pub const MAX_POPULATION: usize = 1_000_000;

    /// Checks every setting; the first problem is named.
    pub fn validate(&self) -> Result<(), GaError> {
        if self.population < 2 {
            return Err(GaError::PopulationTooSmall {
                population: self.population,
            });
        }
        for (name, value) in [
            ("crossover probability", self.crossover_probability),
            ("mutation probability", self.mutation_probability),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(GaError::ProbabilityOutOfRange { name, value });
            }
        }
        let invalid = |name, value, requirement| GaError::InvalidSetting {
            name,
            value,
            requirement,
        };
        // Beyond this a typo would ask for more memory than a machine has, not a search.
        if self.population > Self::MAX_POPULATION {
            return Err(invalid(
                "population",
                self.population as f64,
                "must be at most 1000000",
            ));
        }
        if self.generations == 0 {
            return Err(invalid("generations", 0.0, "must be at least 1"));
        }
        if self.elites >= self.population {
            return Err(invalid(
                "elites",
                self.elites as f64,
                "must be fewer than the population",
            ));
        }
        if let Crossover::Blend { alpha } = self.crossover
            && !(alpha.is_finite() && alpha >= 0.0)
        {
            return Err(invalid("blend alpha", alpha, "must be >= 0 and finite"));
        }
        if let Mutation::Gaussian { sigma } = self.mutation
            && !(sigma.is_finite() && sigma > 0.0)
        {
            return Err(invalid("mutation sigma", sigma, "must be > 0 and finite"));
        }
        let c = self.convergence;
        if !(c.epsilon.is_finite() && c.epsilon >= 0.0) {
            return Err(invalid(
                "convergence epsilon",
                c.epsilon,
                "must be >= 0 and finite",
            ));
        }
        if c.window < 2 {
            return Err(invalid(
                "convergence window",
                c.window as f64,
                "must be at least 2",
            ));
        }
        Ok(())
    }
}

/// The search space: inclusive `(lower, upper)` bounds per gene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bounds(Vec<(f64, f64)>);

impl Bounds {
    /// Checks that every bound is finite and `lower <= upper`.
    pub fn new(bounds: Vec<(f64, f64)>) -> Result<Self, GaError> {
        if bounds.is_empty() {
            return Err(GaError::InvalidSetting {
                name: "gene count",
                value: 0.0,
                requirement: "must be at least 1",
            });
        }
        for (gene, &(lower, upper)) in bounds.iter().enumerate() {
            if !(lower.is_finite() && upper.is_finite() && lower <= upper) {
                return Err(GaError::InvalidBounds { gene, lower, upper });
            }
        }
        Ok(Self(bounds))
    }

    /// The bounds, one pair per gene.
    pub fn as_slice(&self) -> &[(f64, f64)] {
        &self.0
    }

    /// How many genes.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Never true: a search space has at least one gene.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}
