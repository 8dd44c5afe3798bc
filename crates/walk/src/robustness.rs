//! Open loop against closed loop on seeded obstacle courses (paper §4).
//!
//! Each course is drawn from the run's seed and its index, so a course can
//! be replayed alone (`nao-cpg walk --obstacles N --seed S` with the seed
//! [`course_seed`] gives), and both controllers walk exactly the same
//! course with the same gait.

use cpg_core::{ControllerConfig, CpgParams};
use nao_sim::{CourseSpec, ObstacleCourse, RobotModel, WalkMetrics};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::{Controller, Push, WalkConfig, WalkError, walk_with};

/// What to run.
#[derive(Debug, Clone)]
pub struct RobustnessConfig {
    /// How many courses. Default 100.
    pub courses: usize,
    /// Obstacles per course. Default 8.
    pub obstacles: usize,
    /// The ranges courses are drawn from.
    pub spec: CourseSpec,
    /// The seed all courses derive from.
    pub seed: u64,
    /// The feedback of the closed-loop runs. Default: phase resetting and
    /// pose control, [`ControllerConfig::default`].
    pub closed_loop: ControllerConfig,
    /// The walk (its `control` and terrain are set per run).
    pub walk: WalkConfig,
    /// Pushes, the second kind of perturbation: `Some(J)` gives every
    /// course one horizontal push of `J` N s on the torso (see [`course_push`]),
    /// the same for both controllers. Default none.
    pub push_n_s: Option<f32>,
    /// How long each push lasts, s ([`Push::duration_s`]): 0 (the default) a
    /// blow, longer a steady force of `J / push_duration_s` N.
    pub push_duration_s: f64,
    /// Who computes the joint targets. Default this process.
    pub controller: Controller,
}

impl Default for RobustnessConfig {
    fn default() -> Self {
        Self {
            courses: 100,
            obstacles: 8,
            spec: CourseSpec::default(),
            seed: 0,
            closed_loop: ControllerConfig::default(),
            walk: WalkConfig::default(),
            push_n_s: None,
            push_duration_s: 0.0,
            controller: Controller::Host,
        }
    }
}

/// The push of a course: `impulse` N s in a horizontal direction drawn
/// uniformly, starting at a time drawn uniformly from the middle half of the
/// walk (after the start-up, before the end), from a ChaCha8 generator
/// seeded with the course's seed, and lasting `duration_s`.
pub fn course_push(course_seed: u64, impulse: f32, duration_s: f64, seconds: f64) -> Push {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(course_seed ^ 0x5055_5348);
    let at_s = rng.random_range(0.25 * seconds..0.75 * seconds);
    let angle: f32 = rng.random_range(0.0..std::f32::consts::TAU);
    Push {
        duration_s,
        ..Push::blow(at_s, [impulse * angle.cos(), impulse * angle.sin(), 0.0])
    }
}

/// The seed of course `index` of a run seeded `seed`.
pub fn course_seed(seed: u64, index: usize) -> u64 {
    seed.wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(index as u64)
}

/// One walk on one course.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CourseRun {
    /// The course's seed.
    pub course_seed: u64,
    /// Whether the robot fell.
    pub fell: bool,
    /// Whether it traversed the course: did not fall, and its torso ended
    /// past the far edge of the last obstacle.
    pub traversed: bool,
    /// Forward distance, m.
    pub distance_m: f64,
    /// Lateral deviation at the end, m.
    pub lateral_deviation_m: f64,
    /// Phase resets started.
    pub phase_resets: u32,
    /// The push, if the run had one.
    pub push: Option<Push>,
}

/// A mean with its 95% confidence interval.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Estimate {
    /// The point estimate.
    pub value: f64,
    /// The interval's lower end.
    pub low: f64,
    /// The interval's upper end.
    pub high: f64,
}

/// The summary of one controller over all courses.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Courses walked.
    pub courses: usize,
    /// Courses on which the robot fell.
    pub falls: usize,
    /// The fraction that fell, with Wilson's 95% score interval.
    pub fall_rate: Estimate,
    /// Courses traversed (see [`CourseRun::traversed`]).
    pub traversals: usize,
    /// The fraction traversed, with Wilson's 95% score interval.
    pub traversal_rate: Estimate,
    /// Mean forward distance, m, with a normal-approximation 95% interval.
    pub distance_m: Estimate,
    /// Mean lateral deviation, m, likewise.
    pub lateral_deviation_m: Estimate,
    /// Mean phase resets per course, likewise.
    pub phase_resets: Estimate,
}

/// Open and closed loop on the same courses.
#[derive(Debug, Clone, Serialize)]
pub struct Robustness {
    /// Without feedback.
    pub open_loop: Summary,
    /// With phase resetting and pose control.
    pub closed_loop: Summary,
    /// The falls of the two on the same courses, compared.
    pub paired: PairedFalls,
    /// Every course's two runs, open then closed.
    pub runs: Vec<(CourseRun, CourseRun)>,
}

/// The falls of open and closed loop course by course, and McNemar's exact
/// test of whether they differ: the test for two controllers walking the
/// same courses (the two fall rates' intervals treat them as independent
/// samples, which they are not).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PairedFalls {
    /// Courses on which both fell.
    pub both: usize,
    /// Courses on which only the open loop fell.
    pub only_open: usize,
    /// Courses on which only the closed loop fell.
    pub only_closed: usize,
    /// The two-sided exact McNemar p-value: the probability, if both
    /// controllers fell equally often, of discordant courses at least this
    /// lopsided (binomial with p = 1/2 over the discordant courses).
    pub p_value: f64,
}

impl PairedFalls {
    /// Compares the paired runs `(open, closed)`.
    pub fn of(runs: &[(CourseRun, CourseRun)]) -> Self {
        let count = |f: fn(&(CourseRun, CourseRun)) -> bool| runs.iter().filter(|r| f(r)).count();
        let (only_open, only_closed) = (
            count(|(o, c)| o.fell && !c.fell),
            count(|(o, c)| c.fell && !o.fell),
        );
        Self {
            both: count(|(o, c)| o.fell && c.fell),
            only_open,
            only_closed,
            p_value: mcnemar_exact(only_open, only_closed),
        }
    }
}

/// Two-sided exact McNemar p-value for `b` and `c` discordant pairs:
/// `min(1, 2·P[X ≤ min(b, c)])`, X ~ Binomial(b + c, 1/2).
pub fn mcnemar_exact(b: usize, c: usize) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    // P[X = k] summed in logs, so that n in the thousands does not overflow.
    let ln_half_n = -(n as f64) * std::f64::consts::LN_2;
    let mut ln_choose = 0.0; // ln C(n, 0)
    let mut tail = 0.0;
    for k in 0..=b.min(c) {
        if k > 0 {
            ln_choose += ((n - k + 1) as f64).ln() - (k as f64).ln();
        }
        tail += (ln_choose + ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

/// Where a course ends: the far edge of its last obstacle, m (0 for flat
/// ground).
pub fn course_end_m(course: &ObstacleCourse) -> f64 {
    course
        .obstacles
        .iter()
        .map(|o| o.x + 0.5 * o.effective_width())
        .fold(0.0, f64::max)
}

/// Whether the walk `m` traversed `course`: it did not fall, and its torso
/// ended past [`course_end_m`].
pub fn traversed(m: &WalkMetrics, course: &ObstacleCourse) -> bool {
    !m.fell && m.distance_m >= course_end_m(course)
}

/// z for a two-sided 95% interval.
const Z95: f64 = 1.959_963_984_540_054;

/// Wilson's score interval for `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> Estimate {
    if n == 0 {
        return Estimate {
            value: f64::NAN,
            low: 0.0,
            high: 1.0,
        };
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    // The interval always contains p; clamping to it only mends rounding
    // (at k = 0 the lower end computes as about 1e-17).
    Estimate {
        value: p,
        low: (centre - half).clamp(0.0, p),
        high: (centre + half).clamp(p, 1.0),
    }
}

/// The mean of `x` with a normal-approximation 95% interval.
pub fn mean_interval(x: &[f64]) -> Estimate {
    let n = x.len() as f64;
    if x.is_empty() {
        return Estimate {
            value: f64::NAN,
            low: f64::NAN,
            high: f64::NAN,
        };
    }
    let mean = x.iter().sum::<f64>() / n;
    let var = if x.len() > 1 {
        x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    let half = Z95 * (var / n).sqrt();
    Estimate {
        value: mean,
        low: mean - half,
        high: mean + half,
    }
}

fn summarise(runs: &[CourseRun]) -> Summary {
    let falls = runs.iter().filter(|r| r.fell).count();
    let traversals = runs.iter().filter(|r| r.traversed).count();
    let pick = |f: fn(&CourseRun) -> f64| runs.iter().map(f).collect::<Vec<_>>();
    Summary {
        courses: runs.len(),
        falls,
        fall_rate: wilson(falls, runs.len()),
        traversals,
        traversal_rate: wilson(traversals, runs.len()),
        distance_m: mean_interval(&pick(|r| r.distance_m)),
        lateral_deviation_m: mean_interval(&pick(|r| r.lateral_deviation_m)),
        phase_resets: mean_interval(&pick(|r| f64::from(r.phase_resets))),
    }
}

/// Walks every course open and closed loop with `params`, in parallel
/// over courses on rayon's pool.
pub fn robustness(
    model: &RobotModel,
    params: CpgParams,
    config: &RobustnessConfig,
) -> Result<Robustness, WalkError> {
    let runs = (0..config.courses)
        .into_par_iter()
        .map(|i| course_pair(model, params, config, i))
        .collect::<Result<Vec<_>, WalkError>>()?;
    Ok(Robustness::of(runs))
}

/// Course `index` of `config` walked open loop, then closed loop, with `params`: a pure
/// function of its arguments, so the courses can be walked anywhere and in any order.
pub fn course_pair(
    model: &RobotModel,
    params: CpgParams,
    config: &RobustnessConfig,
    index: usize,
) -> Result<(CourseRun, CourseRun), WalkError> {
    config.walk.validate()?;
    if let Some(j) = config.push_n_s
        && !(j.is_finite() && j >= 0.0)
    {
        return Err(WalkError::InvalidSetting {
            name: "push_n_s",
            value: f64::from(j),
            requirement: "must be a finite impulse >= 0 N s",
        });
    }
    let seed = course_seed(config.seed, index);
    let course = ObstacleCourse::random(seed, config.obstacles, &config.spec);
    let run = |control: ControllerConfig| -> Result<CourseRun, WalkError> {
        let mut walk_config = config.walk.clone();
        walk_config.control = control;
        walk_config.sim.terrain = course.clone();
        let push = config
            .push_n_s
            .map(|j| course_push(seed, j, config.push_duration_s, walk_config.seconds));
        walk_config.pushes.extend(push);
        let out = walk_with(model, params, &walk_config, &config.controller, &mut |_| {})?;
        Ok(CourseRun {
            course_seed: seed,
            fell: out.metrics.fell,
            traversed: traversed(&out.metrics, &course),
            distance_m: out.metrics.distance_m,
            lateral_deviation_m: out.metrics.lateral_deviation_m,
            phase_resets: out.phase_resets,
            push,
        })
    };
    Ok((
        run(ControllerConfig::open_loop())?,
        run(config.closed_loop)?,
    ))
}

impl Robustness {
    /// The summary of every course's (open loop, closed loop) pair, in course order.
    pub fn of(runs: Vec<(CourseRun, CourseRun)>) -> Self {
        let (open, closed): (Vec<_>, Vec<_>) = runs.iter().cloned().unzip();
        Robustness {
            open_loop: summarise(&open),
            closed_loop: summarise(&closed),
            paired: PairedFalls::of(&runs),
            runs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_a_worked_example() {
        // 10 of 100: the 95% Wilson interval is [0.0552, 0.1744].
        let e = wilson(10, 100);
        assert!(
            (e.low - 0.0552).abs() < 1e-3 && (e.high - 0.1744).abs() < 1e-3,
            "{e:?}"
        );
        let none = wilson(0, 50);
        assert_eq!(none.low, 0.0);
        assert!(none.high > 0.05 && none.high < 0.08, "{none:?}");
    }

    #[test]
    fn mcnemar_matches_the_binomial_tail() {
        // 10 discordant pairs split 8:2: 2·P[X ≤ 2] = 2·(1 + 10 + 45)/1024.
        let p = mcnemar_exact(8, 2);
        assert!((p - 112.0 / 1024.0).abs() < 1e-12, "{p}");
        assert_eq!(mcnemar_exact(2, 8), p);
        assert_eq!(mcnemar_exact(5, 5), 1.0);
        assert_eq!(mcnemar_exact(0, 0), 1.0);
        // 20:0 is very unlikely under equal rates: 2·2^-20.
        assert!((mcnemar_exact(20, 0) - 2.0 / 1_048_576.0).abs() < 1e-15);
        // Large counts stay finite.
        let big = mcnemar_exact(3000, 2900);
        assert!(big > 0.0 && big < 1.0, "{big}");
    }

    #[test]
    fn a_course_ends_at_the_far_edge_of_its_last_obstacle() {
        let course = ObstacleCourse::from_json(
            r#"{ "obstacles": [
                { "shape": "round", "x": 0.9, "height": 0.01 },
                { "shape": "rectangular", "x": 0.3, "height": 0.005, "width": 0.02 }
            ] }"#,
        )
        .unwrap();
        assert!((course_end_m(&course) - 0.905).abs() < 1e-12);
        assert_eq!(course_end_m(&ObstacleCourse::flat()), 0.0);
    }

    #[test]
    fn mean_interval_of_a_known_sample() {
        let e = mean_interval(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(e.value, 2.5);
        // s = 1.29099, s/√n = 0.645497, × 1.96 = 1.26517.
        assert!((e.high - 2.5 - 1.265_17).abs() < 1e-4);
    }
}
