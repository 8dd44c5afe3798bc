//! What a search is: the courses each individual walks, how its walks are scored, and the GA.

use ga::GaConfig;
use nao_sim::RobotModel;
use serde::{Deserialize, Serialize};

use super::{RandomCourse, WalkSpec, invalid};
use crate::{GAMMA, Robust, WalkError, WalkFitness};

/// A search over the CPG's genes. `{}` is the paper's: each individual scored by eq. 6 on the
/// walk's own ground, the GA's defaults.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SearchSpec {
    /// Courses every individual walks instead of the walk's ground (none: the walk's ground).
    pub courses: Option<Courses>,
    /// How a walk's metrics become a score.
    pub fitness: Shaping,
    /// The genetic algorithm's settings.
    pub ga: GaConfig,
}

/// `count` random courses, course `i` of seed `course.seed + i`, the same for every individual.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Courses {
    /// How many.
    pub count: usize,
    /// The first course's recipe.
    pub course: RandomCourse,
}

impl Default for Courses {
    fn default() -> Self {
        Self {
            count: 1,
            course: RandomCourse::default(),
        }
    }
}

impl Courses {
    /// The most courses a search may walk.
    pub const MOST: usize = 100_000;
}

/// How each individual's walks are scored: eq. 6 and what this project adds to it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Shaping {
    /// What a fall keeps of eq. 6, 0 to 1 (0, the paper's).
    pub fall_credit: f64,
    /// The swing clearance a gait must reach for its whole score, m (0: none).
    pub clearance_m: f64,
    /// Eq. 6's γ, per m of lateral deviation (the paper's 100).
    pub gamma: f64,
    /// Added to a course's score when it is traversed, 0 to 100.
    pub traverse_bonus: f64,
    /// Walks per course: the nominal one and pushed ones, 1 to 50.
    pub perturbed_runs: usize,
    /// How the perturbed walks' scores combine.
    pub robust: Robust,
}

impl Default for Shaping {
    fn default() -> Self {
        Self {
            fall_credit: 0.0,
            clearance_m: 0.0,
            gamma: GAMMA,
            traverse_bonus: 0.0,
            perturbed_runs: 1,
            robust: Robust::Mean,
        }
    }
}

impl Shaping {
    fn validate(&self) -> Result<(), WalkError> {
        let in_range = |name, v: f64, lo, hi, requirement| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                invalid(name, v, requirement)
            }
        };
        in_range(
            "fall_credit",
            self.fall_credit,
            0.0,
            1.0,
            "must be from 0 to 1",
        )?;
        in_range(
            "clearance_m",
            self.clearance_m,
            0.0,
            0.1,
            "must be from 0 to 0.1 m",
        )?;
        in_range("gamma", self.gamma, 0.0, 1000.0, "must be from 0 to 1000")?;
        in_range(
            "traverse_bonus",
            self.traverse_bonus,
            0.0,
            100.0,
            "must be from 0 to 100",
        )?;
        if !(1..=50).contains(&self.perturbed_runs) {
            return invalid(
                "perturbed_runs",
                self.perturbed_runs as f64,
                "must be from 1 to 50",
            );
        }
        Ok(())
    }
}

impl SearchSpec {
    /// Checks the search's own settings (the walk checks its own).
    pub fn validate(&self) -> Result<(), WalkError> {
        self.fitness.validate()?;
        if let Some(c) = &self.courses {
            if !(1..=Courses::MOST).contains(&c.count) {
                return invalid("courses count", c.count as f64, "must be from 1 to 100000");
            }
            c.course.ranges()?;
        }
        self.ga.validate().map_err(|e| WalkError::Spec {
            reason: format!("ga: {e}"),
        })
    }

    /// What each individual's fitness is when it walks `walk` on `model`.
    pub fn fitness(&self, walk: &WalkSpec, model: RobotModel) -> Result<WalkFitness, WalkError> {
        self.validate()?;
        let config = walk.config()?;
        let courses = match &self.courses {
            None => Vec::new(),
            Some(c) => (0..c.count as u64)
                .map(|i| c.course.course(i))
                .collect::<Result<_, _>>()?,
        };
        let s = self.fitness;
        Ok(WalkFitness {
            model,
            config,
            courses,
            fall_credit: s.fall_credit,
            clearance_m: s.clearance_m,
            gamma: s.gamma,
            traverse_bonus: s.traverse_bonus,
            perturbed_runs: s.perturbed_runs,
            robust: s.robust,
        })
    }
}
