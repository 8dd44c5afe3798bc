//! The crate's one error type.

use std::path::PathBuf;

/// What can go wrong configuring or running the GA.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GaError {
    /// Fewer than two individuals: nothing to select or cross.
    #[error("the population must have at least 2 individuals, got {population}")]
    PopulationTooSmall {
        /// The rejected size.
        population: usize,
    },
    /// A probability outside [0, 1] or NaN.
    #[error("{name} must be a probability in [0, 1], got {value}")]
    ProbabilityOutOfRange {
        /// Which probability.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// Another numeric setting out of its range.
    #[error("{name} = {value} is invalid: {requirement}")]
    InvalidSetting {
        /// Which setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A gene's bounds are not finite or not ordered.
    #[error("gene {gene} has invalid bounds [{lower}, {upper}]")]
    InvalidBounds {
        /// The gene's index.
        gene: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// Reading or writing a file failed.
    #[error("cannot {action} {path}: {source}")]
    Io {
        /// What was being done ("write", "read", ...).
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A checkpoint that cannot be parsed or is inconsistent.
    #[error("checkpoint {path} is corrupt: {reason}")]
    CorruptCheckpoint {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A valid checkpoint of a different run (another format, gene count,
    /// bounds or problem).
    #[error("checkpoint {path} belongs to another run: {reason}")]
    ForeignCheckpoint {
        /// The file.
        path: PathBuf,
        /// What differs.
        reason: String,
    },
    /// An individual given to start the run from that does not fit the
    /// bounds (wrong gene count, a gene NaN or out of its bounds), or more
    /// of them than the population holds.
    #[error("initial individual {index} is invalid: {reason}")]
    InvalidInitial {
        /// Its index among those given.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// Fitness told to an ask/tell search that does not fit what it asked (another
    /// generation, another number of candidates).
    #[error("cannot tell the search: {0}")]
    Tell(String),
    /// The fitness function reported an error.
    #[error("fitness evaluation failed: {0}")]
    Fitness(String),
}
