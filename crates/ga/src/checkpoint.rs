//! Checkpoints: everything a run needs to continue, written atomically
//! after every generation.
//!
//! A run is a pure function of its configuration, its bounds and the
//! evaluated population of the last generation: the random numbers that
//! breed generation `g + 1` come from a generator seeded by `(seed, g)`,
//! not from one carried through the run. So a checkpoint holds no random
//! state, and a run resumed from one ends exactly as an uninterrupted run. A checkpoint is
//! also the whole state of an ask/tell [`crate::Search`] between generations.

use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::{Bounds, GaConfig, GaError, GenerationStats, Individual};

/// Identifies the file format.
pub const FORMAT: &str = "nao-cpg/ga-checkpoint";
/// The format's version.
pub const VERSION: u32 = 1;

/// The file a run keeps its checkpoint in, inside its folder.
pub const FILE_NAME: &str = "checkpoint.json";

/// The state of a run after an evaluated generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`].
    pub version: u32,
    /// The caller's name for the fitness problem (what is being optimised
    /// and how); a checkpoint only resumes the same problem.
    pub problem: String,
    /// The run's settings.
    pub config: GaConfig,
    /// The search space.
    pub bounds: Bounds,
    /// The evaluated generation, from 0.
    pub generation: usize,
    /// Its individuals, with their fitness.
    pub population: Vec<Individual>,
    /// The best individual seen so far, and the generation it was found in.
    pub best: Individual,
    /// Statistics of every generation so far.
    pub history: Vec<GenerationStats>,
    /// Whether the run has finished (the last generation, or converged).
    pub finished: bool,
}

impl Checkpoint {
    /// Writes to `dir/checkpoint.json` atomically: to a temporary file in
    /// the same folder, synced, then renamed over the old one, so a crash
    /// leaves either the previous checkpoint or this one, never a torn file.
    pub fn write(&self, dir: &Path) -> Result<PathBuf, GaError> {
        let path = dir.join(FILE_NAME);
        let tmp = dir.join(format!(".{FILE_NAME}.tmp"));
        fn io<'p>(
            action: &'static str,
            path: &'p Path,
        ) -> impl FnOnce(std::io::Error) -> GaError + 'p {
            move |source| GaError::Io {
                action,
                path: path.to_path_buf(),
                source,
            }
        }
        let text = serde_json::to_vec_pretty(self).map_err(|e| GaError::CorruptCheckpoint {
            path: path.clone(),
            reason: e.to_string(),
        })?;
        let mut file = File::create(&tmp).map_err(io("create", &tmp))?;
        file.write_all(&text).map_err(io("write", &tmp))?;
        file.sync_all().map_err(io("sync", &tmp))?;
        drop(file);
        fs::rename(&tmp, &path).map_err(io("replace", &path))?;
        // Make the rename itself durable.
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(path)
    }

    /// Reads `dir/checkpoint.json` and checks that it is whole and
    /// consistent.
    pub fn read(dir: &Path) -> Result<Self, GaError> {
        let path = dir.join(FILE_NAME);
        let text = fs::read(&path).map_err(|source| GaError::Io {
            action: "read",
            path: path.clone(),
            source,
        })?;
        let value: serde_json::Value =
            serde_json::from_slice(&text).map_err(|e| GaError::CorruptCheckpoint {
                path: path.clone(),
                reason: e.to_string(),
            })?;
        if value.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
            return Err(GaError::ForeignCheckpoint {
                path,
                reason: format!("it is not a {FORMAT} file"),
            });
        }
        if value.get("version").and_then(|v| v.as_u64()) != Some(u64::from(VERSION)) {
            return Err(GaError::ForeignCheckpoint {
                path,
                reason: format!(
                    "format version {:?}, this build reads {VERSION}",
                    value.get("version")
                ),
            });
        }
        let cp: Checkpoint =
            serde_json::from_value(value).map_err(|e| GaError::CorruptCheckpoint {
                path: path.clone(),
                reason: e.to_string(),
            })?;
        cp.check(&path)?;
        Ok(cp)
    }

    fn check(&self, path: &Path) -> Result<(), GaError> {
        let corrupt = |reason: String| GaError::CorruptCheckpoint {
            path: path.to_path_buf(),
            reason,
        };
        self.config
            .validate()
            .map_err(|e| corrupt(format!("its configuration is invalid: {e}")))?;
        Bounds::new(self.bounds.as_slice().to_vec())
            .map_err(|e| corrupt(format!("its bounds are invalid: {e}")))?;
        if self.population.len() != self.config.population {
            return Err(corrupt(format!(
                "{} individuals for a population of {}",
                self.population.len(),
                self.config.population
            )));
        }
        if self.history.len() != self.generation + 1 {
            return Err(corrupt(format!(
                "{} history rows for generation {}",
                self.history.len(),
                self.generation
            )));
        }
        for ind in self.population.iter().chain(std::iter::once(&self.best)) {
            if ind.genes.len() != self.bounds.len() {
                return Err(corrupt(format!(
                    "an individual has {} genes, not {}",
                    ind.genes.len(),
                    self.bounds.len()
                )));
            }
            let inside = ind
                .genes
                .iter()
                .zip(self.bounds.as_slice())
                .all(|(g, &(lo, hi))| (lo..=hi).contains(g));
            if !inside || !ind.fitness.is_finite() {
                return Err(corrupt(
                    "an individual lies outside the bounds or has a non-finite fitness".into(),
                ));
            }
        }
        Ok(())
    }
}
