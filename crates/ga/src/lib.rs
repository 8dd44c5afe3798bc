//! `ga`: the genetic algorithm of Cristiano et al. (ROBOT 2013, §2.3), over
//! any bounded real genes behind the [`Fitness`] trait — it knows nothing
//! of robots.
//!
//! Defaults are the paper's: a random initial population of 200, the best
//! individual carried over unchanged, the rest by roulette-wheel selection
//! (probability proportional to fitness), crossover probability 0.8,
//! mutation probability 0.1, stopping at a maximum number of generations or
//! when the fitness varies by less than ε = 0.01. What the paper leaves open
//! — the operators, the meaning of "varies", negative fitness under the
//! roulette — is chosen and documented in [`config`], each an option.
//!
//! The generation loop is also exposed as ask and tell ([`Search`]): the genomes of a
//! generation with their evaluation seeds out, their fitness in, so that the evaluation can
//! run in other processes or on a cluster; [`Ga::run`] is that loop on rayon's threads. A
//! fitness of the genes alone ([`Fitness::depends_on_seed`] false) is never evaluated twice
//! for the same genes in consecutive generations.
//!
//! A fitness may also offer a stricter score for what the search keeps
//! ([`Fitness::keep_score`]: a gait's walks under pushes, say): the search then still selects
//! by the fitness, but carries over as elites, and reports as its best, only individuals
//! ranked by the lower of the two, asked of the few that could be kept.
//!
//! A seed fixes the whole run: the same seed gives the same bits at any
//! thread count, and a run resumed from its checkpoint ends as an
//! uninterrupted one ([`checkpoint`] says why).
//!
//! # Features
//! - `parallel` (default): evaluates each generation on rayon's global
//!   thread pool (run inside `ThreadPool::install` to choose the threads).
//!
//! # Example
//! ```
//! use ga::{Bounds, Ga, GaConfig};
//!
//! // Maximise -(x - 0.3)² - (y + 0.5)² over the unit square and a bit.
//! let fitness = |g: &[f64], _seed: u64| Ok(2.0 - (g[0] - 0.3).powi(2) - (g[1] + 0.5).powi(2));
//! let config = GaConfig { population: 40, generations: 30, seed: 7, ..GaConfig::default() };
//! let bounds = Bounds::new(vec![(-1.0, 1.0), (-1.0, 1.0)])?;
//! let outcome = Ga::new(config, bounds, "doc example")?.run(&fitness, None, &mut |_| {})?;
//! assert!((outcome.best.genes[0] - 0.3).abs() < 0.05);
//! assert!((outcome.best.genes[1] + 0.5).abs() < 0.05);
//! # Ok::<(), ga::GaError>(())
//! ```
#![warn(missing_docs)]

pub mod checkpoint;
pub mod config;
mod engine;
mod error;
mod operators;
mod search;

pub use checkpoint::Checkpoint;
pub use config::{Bounds, Convergence, Crossover, GaConfig, Mutation, NegativeFitness, SelectBy};
pub use engine::{
    Fitness, Ga, GenerationStats, Individual, Outcome, Progress, evaluate_ask, evaluate_population,
    evaluation_seed,
};
pub use error::GaError;
pub use operators::Roulette;
pub use search::{Ask, Candidate, Search};
