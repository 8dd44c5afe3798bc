//! The command line's options as the experiment spec that every command runs.

use std::path::Path;

use anyhow::{Context, Result};
use ga::{Convergence, GaConfig};
use nao_walk::spec::{
    Courses, Experiment, Feedback, GaitFile, Ground, Named, RandomCourse, SearchSpec, Shaping,
    WalkSpec, parse_name,
};

use crate::args::{EvolveArgs, FeedbackArgs};

/// The spec's names of the settings that options set, and those options.
const OPTIONS: [(&str, &str); 23] = [
    ("seconds", "--seconds"),
    ("k1", "--k1"),
    ("ki", "--ki"),
    ("k_g", "--gyro"),
    ("gyro", "--gyro"),
    ("pose_reference_s", "--pose-reference"),
    ("obstacles", "--obstacles"),
    ("max_height_m", "--max-height"),
    ("length_m", "--course-length"),
    ("count", "--courses"),
    ("fall_credit", "--fall-credit"),
    ("clearance_m", "--clearance"),
    ("gamma", "--gamma"),
    ("traverse_bonus", "--traverse-bonus"),
    ("perturbed_runs", "--perturbed-runs"),
    ("friction_spread", "--friction-spread"),
    ("slip_penalty", "--slip-penalty"),
    ("keep_pushes", "--keep-pushes"),
    ("keep_by", "--keep-by"),
    ("keep_fine_dt", "--keep-fine-dt"),
    ("select_by", "--select-by"),
    ("population", "--population"),
    ("elites", "--elites"),
];

/// `err`, a spec's error, with the option that set the bad setting named first: the spec
/// names its fields, a command-line user typed options.
pub fn name_option(err: anyhow::Error) -> anyhow::Error {
    let text = format!("{err:#}");
    let mut words = text.split(|c: char| !(c.is_alphanumeric() || c == '_'));
    match words.find_map(|w| OPTIONS.iter().find(|(field, _)| *field == w)) {
        Some((_, option)) => err.context(format!("invalid {option}")),
        None => err,
    }
}

/// A clap value parser for one of the spec's named choices.
pub fn named<T: Named + Clone + Send + Sync>(text: &str) -> Result<T, String> {
    parse_name(text).map_err(|e| e.to_string())
}

impl FeedbackArgs {
    /// The closed-loop feedback these flags ask for.
    pub fn feedback(&self) -> Feedback {
        Feedback {
            phase_reset: !self.no_phase_reset,
            reset_method: self.reset_method,
            pose_control: !self.no_pose_control,
            k1: self.k1,
            ki: self.ki,
            pose_reference_s: self.pose_reference,
            gyro: self.gyro,
            ..Feedback::PAPER
        }
    }
}

/// A random course of the command line's `--obstacles`, `--max-height`, `--course-length`.
pub fn random_course(
    seed: u64,
    obstacles: usize,
    max_height_m: f64,
    length_m: f64,
) -> RandomCourse {
    RandomCourse {
        seed,
        obstacles,
        max_height_m,
        length_m,
    }
}

/// Reads a spec file, or the spec a gait file was evolved under.
pub fn read(path: &Path) -> Result<Experiment> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the spec {}", path.display()))?;
    let invalid = || format!("{} is not a valid spec", path.display());
    let is_gait = serde_json::from_str::<serde_json::Value>(&text)
        .with_context(invalid)?
        .get("params")
        .is_some();
    if is_gait {
        return GaitFile::from_json(&text)
            .with_context(invalid)?
            .spec
            .with_context(|| format!("the gait file {} records no spec", path.display()));
    }
    Experiment::from_json(&text).with_context(invalid)
}

impl EvolveArgs {
    /// The search a fresh run's command line asks for: `--spec`'s, or the flags'.
    pub fn experiment(&self) -> Result<Experiment> {
        if let Some(path) = &self.spec {
            let spec = read(path)?;
            spec.search
                .as_ref()
                .with_context(|| format!("{} has no \"search\"", path.display()))?;
            return Ok(spec);
        }
        // The paper evaluates open loop, on flat ground (§2.3, §4); --closed-loop
        // evolves the gait with its feedback, --obstacles on seeded courses.
        let walk = WalkSpec {
            seconds: self.seconds,
            feedback: if self.closed_loop {
                self.feedback.feedback()
            } else {
                Feedback::OPEN_LOOP
            },
            ground: Ground::Flat,
            ..WalkSpec::default()
        };
        let courses = (self.obstacles > 0).then(|| Courses {
            count: self.courses,
            course: random_course(
                self.course_seed,
                self.obstacles,
                self.max_height,
                self.course_length,
            ),
        });
        let search = SearchSpec {
            courses,
            fitness: Shaping {
                fall_credit: self.fall_credit,
                clearance_m: self.clearance,
                gamma: self.gamma,
                traverse_bonus: self.traverse_bonus,
                perturbed_runs: self.perturbed_runs,
                robust: self.robust,
                friction_spread: self.friction_spread,
                slip_penalty: self.slip_penalty,
                credit: self.credit,
                keep_pushes: self.keep_pushes,
                keep_by: self.keep_by,
                keep_fine_dt: self.keep_fine_dt,
            },
            ga: GaConfig {
                population: self.population,
                generations: self.generations,
                crossover_probability: self.crossover_probability,
                mutation_probability: self.mutation_probability,
                elites: self.elites,
                crossover: self.crossover,
                mutation: self.mutation,
                negative_fitness: self.negative_fitness,
                select_by: self.select_by,
                convergence: Convergence {
                    epsilon: self.epsilon,
                    window: self.window,
                },
                seed: self.seed,
            },
        };
        let spec = Experiment::search(walk, search);
        spec.validate()
            .context("invalid search settings")
            .map_err(name_option)?;
        Ok(spec)
    }
}
