//! The paper's fitness (eq. 6), and the GA's fitness function for walks.

use cpg_core::{CpgParams, GENE_COUNT, Gene};
use nao_sim::{ObstacleCourse, RobotModel, WalkMetrics};

use crate::memo::{WalkKey, WalkMemo};
use crate::spec::Shaping;
use crate::{WalkConfig, walk};

/// α of eq. 6, weighting the velocity (the paper's 80).
pub const ALPHA: f64 = 80.0;
/// γ of eq. 6, weighting the lateral deviation (the paper's 100).
pub const GAMMA: f64 = 100.0;

/// Eq. 6: `f = α·vel − γ·dev`, and 0 if the robot fell or strongly
/// oscillates (paper §2.3). `vel` is the average straight-line velocity
/// and `dev` the lateral deviation at the end, as [`WalkMetrics`] defines
/// them.
pub fn fitness(m: &WalkMetrics) -> f64 {
    if m.fell || m.strongly_oscillates {
        0.0
    } else {
        ALPHA * m.velocity_mps - GAMMA * m.lateral_deviation_m
    }
}

/// The search space of Table 3, as the GA's bounds.
pub fn gene_bounds() -> Vec<(f64, f64)> {
    Gene::ALL
        .iter()
        .map(|g| {
            let (lo, hi) = g.bounds();
            (f64::from(lo), f64::from(hi))
        })
        .collect()
}

/// Genes from the GA (f64) as CPG parameters (f32).
pub fn params_from_genes(genes: &[f64]) -> Result<CpgParams, String> {
    let genes: [f64; GENE_COUNT] = genes
        .try_into()
        .map_err(|_| format!("{} genes given, the CPG has {GENE_COUNT}", genes.len()))?;
    CpgParams::new(genes.map(|g| g as f32)).map_err(|e| e.to_string())
}

/// The GA's fitness: a walk with the individual's genes, scored by eq. 6 as its
/// [`Shaping`] has it.
#[derive(Debug, Clone)]
pub struct WalkFitness {
    /// The body.
    pub model: RobotModel,
    /// How each individual walks (by default the paper's: 16 s on flat
    /// ground, stopping at a fall).
    pub config: WalkConfig,
    /// Courses to walk instead of the config's terrain: each individual
    /// walks every one, and its fitness is the mean of eq. 6 over them (a
    /// fall scores 0 on its course, as eq. 6 has it). Empty: the config's
    /// terrain alone, the paper's single walk.
    ///
    /// Why several: on a single course the search finds gaits that stop
    /// short of its first obstacle (measured: 0.24 m in 16 s) — a small
    /// velocity beats a fall; over several courses with obstacles at
    /// different places only a gait that steps over them scores well.
    pub courses: Vec<ObstacleCourse>,
    /// How each walk's metrics become a score (the paper's eq. 6 by default).
    pub shaping: Shaping,
    /// The walks made lately (by the threads that evaluate this fitness): the keep check walks
    /// no walk twice, and [`Self::walked`] gives them to a second engine's check. It does not
    /// know the other fields: set them before the first walk.
    pub memo: WalkMemo,
}

/// How [`Shaping::perturbed_runs`] combine into a course's score.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Robust {
    /// Their mean.
    #[default]
    Mean,
    /// The worst of them, and 0 if that is below 0: a gait scores what it does when the push
    /// hurts most. Floored at 0 as roulette selection counts it by default, so that the first
    /// walk scoring nothing settles the course and the other pushes are not walked.
    Worst,
}

impl Robust {
    /// Whether the scores so far already fix the combination, whatever the rest would be.
    fn settled(self, scores: &[f64]) -> bool {
        self == Robust::Worst && scores.last().is_some_and(|&s| s <= 0.0)
    }

    fn combine(self, scores: &[f64]) -> f64 {
        match self {
            Robust::Mean => scores.iter().sum::<f64>() / scores.len().max(1) as f64,
            Robust::Worst => scores
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
                .max(0.0),
        }
    }
}

/// Which of a walk's distances eq. 6 credits ([`Shaping::credit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Credit {
    /// The torso's displacement (the paper's).
    #[default]
    Torso,
    /// The torso's, but no more than the feet's [swing advance]: what a walk makes by sliding
    /// its feet or by contact chatter earns nothing.
    ///
    /// [swing advance]: nao_sim::WalkMetrics::swing_advance_m
    Steps,
}

/// What a pushed walk of [`Shaping::keep_pushes`] must do for its genome to be kept
/// ([`Shaping::keep_by`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KeepBy {
    /// Score: the kept score is the worst eq. 6 of the nominal and the pushed walks.
    #[default]
    Score,
    /// Not fall: the kept score is the nominal walk's if no pushed walk falls, else 0. A push
    /// turns a stepping gait, and eq. 6's γ·dev charges the new heading as if it were drift.
    Falls,
    /// Step: as [`KeepBy::Falls`], and the nominal walk and every pushed walk must also
    /// [`steps`]. Kept by falls alone, the search reports gaits that slide their feet in
    /// Rapier, or that step unpushed and stand still, feet down, after a push.
    Steps,
}

/// Swings per second, both feet together, that a walk must make to step rather than slide
/// (8 in the paper's 16 s).
pub const MIN_SWING_RATE_HZ: f64 = 0.5;
/// The largest share of a walk's distance that may be forward slip for it to step.
pub const MAX_SLIP_SHARE: f64 = 0.5;

/// The least share of the nominal walk's distance that each walk of the keep check at the
/// finer step ([`Shaping::keep_fine_dt`]) must go: the cross-check's bar for a second opinion.
pub const MIN_FINE_SHARE: f64 = 0.6;

/// Whether the walk `m` of `seconds` steps: it does not fall, swings at least
/// [`MIN_SWING_RATE_HZ`] and slips forward no more than [`MAX_SLIP_SHARE`] of its distance.
pub fn steps(m: &WalkMetrics, seconds: f64) -> bool {
    !m.fell
        && m.swings as f64 >= MIN_SWING_RATE_HZ * seconds
        && m.forward_slip_m <= MAX_SLIP_SHARE * m.distance_m.max(0.0)
}

/// The factor by which [`Shaping::clearance_m`] scales a walk's score.
pub fn clearance_factor(m: &WalkMetrics, target_m: f64, seconds: f64) -> f64 {
    if target_m <= 0.0 {
        return 1.0;
    }
    let lift = (m.swing_clearance_m / target_m).clamp(0.0, 1.0);
    let stepping = (m.swings as f64 / seconds).clamp(0.0, 1.0);
    lift * stepping
}

impl WalkFitness {
    /// The paper's fitness: eq. 6 of the nominal walk on the config's terrain, γ = 100, a fall
    /// scoring 0, no clearance target or bonus.
    pub fn paper(model: RobotModel, config: WalkConfig) -> Self {
        Self {
            model,
            config,
            courses: Vec::new(),
            shaping: Shaping::default(),
            memo: WalkMemo::default(),
        }
    }

    /// The grounds each individual walks: the courses, or the config's
    /// terrain if there are none.
    pub fn terrains(&self) -> &[ObstacleCourse] {
        if self.courses.is_empty() {
            core::slice::from_ref(&self.config.sim.terrain)
        } else {
            &self.courses
        }
    }

    /// The score of the genes on every course (on the config's terrain if
    /// there are none), in course order: eq. 6, with
    /// [`fall_credit`](Shaping::fall_credit) for a fall and
    /// [`traverse_bonus`](Shaping::traverse_bonus) for a traversal, combined
    /// over the [`perturbed_runs`](Shaping::perturbed_runs) and the
    /// [`friction_spread`](Shaping::friction_spread)'s walks.
    pub fn per_course(&self, params: CpgParams) -> Result<Vec<f64>, crate::WalkError> {
        let mut config = self.config.clone();
        let runs = self.shaping.perturbed_runs.max(1);
        self.terrains()
            .iter()
            .enumerate()
            .map(|(i, course)| {
                config.sim.terrain = course.clone();
                let mut scores = Vec::new();
                for (k, c) in self.variants(&config).enumerate() {
                    // The friction variants come after the perturbed runs and are not kept.
                    let key = (k < runs).then(|| WalkKey::new(params, i, k, None));
                    let metrics = self.walk_once(params, &c, key)?;
                    scores.push(self.score(&metrics) + self.bonus(&metrics, course));
                    if self.shaping.robust.settled(&scores) {
                        break;
                    }
                }
                Ok(self.shaping.robust.combine(&scores))
            })
            .collect()
    }

    /// Run `run` (0: the nominal walk) of `params` on course `course` (an index of
    /// [`Self::terrains`]), if this fitness walked it lately (without its torso path).
    pub fn walked(&self, params: CpgParams, course: usize, run: usize) -> Option<WalkMetrics> {
        self.memo.get(&WalkKey::new(params, course, run, None))
    }

    /// The walk `config` of `params`, without its torso path (no score reads it): the memo's if
    /// it holds `key`, else walked (and kept under `key`).
    fn walk_once(
        &self,
        params: CpgParams,
        config: &WalkConfig,
        key: Option<WalkKey>,
    ) -> Result<WalkMetrics, crate::WalkError> {
        if let Some(m) = key.and_then(|k| self.memo.get(&k)) {
            return Ok(m);
        }
        let mut metrics = walk(&self.model, params, config, &mut |_| {})?.metrics;
        metrics.torso_path = Vec::new();
        if let Some(k) = key {
            self.memo.insert(k, metrics.clone());
        }
        Ok(metrics)
    }

    /// The walks that score one course: the perturbed runs, then (with a
    /// [`friction_spread`](Shaping::friction_spread)) the nominal walk at the lower and the
    /// higher friction.
    fn variants<'a>(&'a self, config: &'a WalkConfig) -> impl Iterator<Item = WalkConfig> + 'a {
        let pushed = (0..self.shaping.perturbed_runs.max(1)).map(move |k| {
            let mut c = config.clone();
            c.pushes.extend(crate::ensemble::perturbation(k));
            c
        });
        let s = self.shaping.friction_spread;
        let grips = if s > 0.0 {
            vec![1.0 - s, 1.0 + s]
        } else {
            Vec::new()
        };
        let grips = grips.into_iter().map(move |scale| {
            let mut c = config.clone();
            c.sim.physics.friction = (f64::from(c.sim.physics.friction) * scale) as f32;
            c
        });
        pushed.chain(grips)
    }

    /// Eq. 6 of one walk (with this search's γ), or its fall credit, times
    /// the clearance factor.
    pub fn score(&self, m: &WalkMetrics) -> f64 {
        let seconds = self.config.seconds;
        let Shaping {
            fall_credit,
            gamma,
            slip_penalty,
            credit,
            ..
        } = self.shaping;
        let mut credited = m.distance_m - slip_penalty * m.forward_slip_m.max(0.0);
        if credit == Credit::Steps {
            credited = credited.min(m.swing_advance_m);
        }
        let score = if !m.fell {
            if m.strongly_oscillates {
                0.0
            } else {
                // The paper's eq. 6 bit for bit when nothing is taken off.
                let vel = if credited != m.distance_m && m.duration_s > 0.0 {
                    credited / m.duration_s
                } else {
                    m.velocity_mps
                };
                ALPHA * vel - gamma * m.lateral_deviation_m
            }
        } else if fall_credit == 0.0 {
            0.0
        } else {
            let vel = credited / seconds;
            (fall_credit * (ALPHA * vel - gamma * m.lateral_deviation_m)).max(0.0)
        };
        score * clearance_factor(m, self.shaping.clearance_m, seconds)
    }

    /// [`traverse_bonus`](Shaping::traverse_bonus) if the walk `m` traversed
    /// `course`, else 0.
    pub fn bonus(&self, m: &WalkMetrics, course: &ObstacleCourse) -> f64 {
        if crate::robustness::traversed(m, course) {
            self.shaping.traverse_bonus
        } else {
            0.0
        }
    }
}

impl ga::Fitness for WalkFitness {
    fn evaluate(&self, genes: &[f64], _seed: u64) -> Result<f64, String> {
        let params = params_from_genes(genes)?;
        let scores = self.per_course(params).map_err(|e| e.to_string())?;
        Ok(scores.iter().sum::<f64>() / scores.len() as f64)
    }

    /// A walk is deterministic and takes no random numbers: the genes alone fix its score.
    fn depends_on_seed(&self) -> bool {
        false
    }

    fn checks_kept(&self) -> bool {
        self.shaping.keep_pushes > 0
    }

    /// Per course, the worst score of pushed runs 1 to [`Shaping::keep_pushes`] (stopping at
    /// the first that scores nothing), then their mean over the courses. With
    /// [`KeepBy::Falls`]: 0 if one of them falls on any course (the first fall ends the
    /// check), else `f64::MAX`, which leaves the nominal score as the kept one; with
    /// [`KeepBy::Steps`] 0 unless the nominal walk and each of those [`steps`] (the nominal
    /// walked again first, since a slide is the likelier reason to refuse). With
    /// [`Shaping::keep_fine_dt`], after those hold, the nominal and pushed walks again at the
    /// finer step, each held to the same rule and to [`MIN_FINE_SHARE`] of the nominal distance.
    fn keep_score(&self, genes: &[f64], _seed: u64) -> Result<f64, String> {
        let params = params_from_genes(genes)?;
        let terrains = self.terrains();
        let keep_by = self.shaping.keep_by;
        if keep_by != KeepBy::Score {
            let seconds = self.config.seconds;
            let holds = |m: &WalkMetrics| match keep_by {
                KeepBy::Steps => steps(m, seconds),
                _ => !m.fell,
            };
            let fine_dt = self.shaping.keep_fine_dt;
            // The nominal walk is walked when it is judged, or when the finer step needs its
            // distance.
            let first = if keep_by == KeepBy::Steps || fine_dt > 0.0 {
                0
            } else {
                1
            };
            for (i, course) in terrains.iter().enumerate() {
                let mut nominal_m = 0.0;
                for k in first..=self.shaping.keep_pushes {
                    let m = self.keep_walk(params, i, course, k, None)?;
                    if !holds(&m) {
                        return Ok(0.0);
                    }
                    if k == 0 {
                        nominal_m = m.distance_m;
                    }
                }
                if fine_dt > 0.0 {
                    for k in 0..=self.shaping.keep_pushes {
                        let m = self.keep_walk(params, i, course, k, Some(fine_dt as f32))?;
                        if !holds(&m) || m.distance_m < MIN_FINE_SHARE * nominal_m {
                            return Ok(0.0);
                        }
                    }
                }
            }
            return Ok(f64::MAX);
        }
        let mut total = 0.0;
        for (i, course) in terrains.iter().enumerate() {
            let mut worst = f64::INFINITY;
            for metrics in
                (1..=self.shaping.keep_pushes).map(|k| self.keep_walk(params, i, course, k, None))
            {
                let m = metrics?;
                worst = worst.min(self.score(&m) + self.bonus(&m, course));
                if worst <= 0.0 {
                    break;
                }
            }
            total += worst.max(0.0);
        }
        Ok(total / terrains.len() as f64)
    }
}

impl WalkFitness {
    /// Run `k` of [`crate::ensemble::perturbation`] (0: the nominal walk) of `params` on
    /// `course` (index `i` of the terrains), at the physics step `dt` if given, walked one at a
    /// time so that a check that has decided walks no more, and only if not walked lately.
    fn keep_walk(
        &self,
        params: CpgParams,
        i: usize,
        course: &ObstacleCourse,
        k: usize,
        dt: Option<f32>,
    ) -> Result<WalkMetrics, String> {
        let mut config = self.config.clone();
        config.sim.terrain = course.clone();
        if let Some(dt) = dt {
            config.sim.physics.dt = dt;
        }
        config.pushes.extend(crate::ensemble::perturbation(k));
        self.walk_once(params, &config, Some(WalkKey::new(params, i, k, dt)))
            .map_err(|e| e.to_string())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The paper's search with `shaping` instead of eq. 6 alone.
    fn shaped(shaping: Shaping) -> WalkFitness {
        WalkFitness {
            shaping,
            ..WalkFitness::paper(nao_sim::nao::model().unwrap(), WalkConfig::default())
        }
    }

    pub(crate) fn metrics(clearance_m: f64, swings: usize) -> WalkMetrics {
        WalkMetrics {
            distance_m: 1.6,
            velocity_mps: 0.1,
            lateral_deviation_m: 0.0,
            max_lateral_deviation_m: 0.0,
            duration_s: 16.0,
            fell: false,
            fall_time_s: None,
            strongly_oscillates: false,
            rms_trunk_rate: 0.0,
            rms_trunk_tilt: 0.0,
            swing_clearance_m: clearance_m,
            swings,
            forward_slip_m: 0.0,
            swing_advance_m: 1.6,
            torso_path: Vec::new(),
        }
    }

    #[test]
    fn a_walk_steps_with_enough_swings_and_little_slip() {
        let walk = |fell, swings, slip| WalkMetrics {
            fell,
            forward_slip_m: slip,
            ..metrics(0.0, swings)
        };
        // 8 swings in 16 s, half the distance slip: still a step.
        assert!(steps(&walk(false, 8, 0.8), 16.0));
        assert!(!steps(&walk(false, 7, 0.0), 16.0), "too few swings");
        assert!(!steps(&walk(false, 40, 0.81), 16.0), "mostly slip");
        assert!(!steps(&walk(true, 40, 0.0), 16.0), "a fall");
        assert!(steps(&walk(false, 2, 0.0), 4.0), "the rate, not the count");
    }

    #[test]
    fn the_clearance_factor_scales_by_lift_and_stepping_up_to_one() {
        // No target: the paper's fitness untouched.
        assert_eq!(clearance_factor(&metrics(0.0, 0), 0.0, 16.0), 1.0);
        // Half the lift, a quarter of the swings.
        assert_eq!(clearance_factor(&metrics(0.005, 4), 0.01, 16.0), 0.5 * 0.25);
        // Beyond the target and beyond one swing a second: 1, not more.
        assert_eq!(clearance_factor(&metrics(0.03, 40), 0.01, 16.0), 1.0);
        // A gait that slides its feet scores nothing.
        assert_eq!(clearance_factor(&metrics(0.0, 0), 0.01, 16.0), 0.0);
    }

    #[test]
    fn the_score_is_eq_6_with_the_searchs_gamma_and_the_paper_s_by_default() {
        let search = |gamma, fall_credit| {
            shaped(Shaping {
                fall_credit,
                gamma,
                ..Shaping::default()
            })
        };
        let mut m = metrics(0.02, 30);
        m.lateral_deviation_m = 0.05;
        assert_eq!(search(GAMMA, 0.0).score(&m), fitness(&m));
        assert_eq!(search(10.0, 0.0).score(&m), ALPHA * 0.1 - 10.0 * 0.05);
        m.fell = true;
        assert_eq!(search(10.0, 0.0).score(&m), 0.0);
        // A fall keeps its credit of the distance over the whole walk's 16 s.
        let credited = 0.5 * (ALPHA * 1.6 / 16.0 - 10.0 * 0.05);
        assert!((search(10.0, 0.5).score(&m) - credited).abs() < 1e-12);
    }

    #[test]
    fn the_slip_penalty_takes_the_feet_s_forward_slip_off_the_distance() {
        let search = |slip_penalty, fall_credit| {
            shaped(Shaping {
                slip_penalty,
                fall_credit,
                ..Shaping::default()
            })
        };
        let mut m = metrics(0.0, 0); // 1.6 m in 16 s
        m.forward_slip_m = 0.8;
        assert_eq!(search(0.0, 0.0).score(&m), fitness(&m), "the paper's: none");
        assert!((search(1.0, 0.0).score(&m) - ALPHA * 0.8 / 16.0).abs() < 1e-12);
        assert!((search(0.5, 0.0).score(&m) - ALPHA * 1.2 / 16.0).abs() < 1e-12);
        // Feet slipping back are not credited as steps.
        m.forward_slip_m = -0.4;
        assert_eq!(search(1.0, 0.0).score(&m), fitness(&m));
        // A fall keeps its credit of the distance it stepped.
        m.forward_slip_m = 0.8;
        m.fell = true;
        let credited = 0.5 * ALPHA * 0.8 / 16.0;
        assert!((search(1.0, 0.5).score(&m) - credited).abs() < 1e-12);
    }

    #[test]
    fn crediting_steps_caps_the_distance_at_the_feet_s_swing_advance() {
        let search = |credit, slip_penalty| {
            shaped(Shaping {
                credit,
                slip_penalty,
                ..Shaping::default()
            })
        };
        let mut m = metrics(0.02, 30); // 1.6 m in 16 s, all of it in swings
        let paper = search(Credit::Torso, 0.0).score(&m);
        assert_eq!(
            search(Credit::Steps, 0.0).score(&m),
            paper,
            "a stepper keeps eq. 6"
        );
        m.swing_advance_m = 0.4; // the rest made by chatter or sliding
        assert_eq!(search(Credit::Torso, 0.0).score(&m), paper);
        let steps = search(Credit::Steps, 0.0).score(&m);
        assert!((steps - ALPHA * 0.4 / 16.0).abs() < 1e-12, "{steps}");
        m.swing_advance_m = 2.0; // feet carried further than the torso went: no bonus
        assert_eq!(search(Credit::Steps, 0.0).score(&m), paper);
        m.forward_slip_m = 0.5; // with the slip penalty, the smaller of the two
        let both = search(Credit::Steps, 1.0).score(&m);
        assert!((both - ALPHA * 1.1 / 16.0).abs() < 1e-12, "{both}");
        m.fell = true;
        m.swing_advance_m = -0.2;
        assert_eq!(search(Credit::Steps, 0.0).score(&m), 0.0, "a fall scores 0");
    }

    #[test]
    fn a_traversal_earns_the_bonus_and_nothing_else_does() {
        let search = shaped(Shaping {
            traverse_bonus: 3.0,
            ..Shaping::default()
        });
        // One obstacle centred at 1 m, 40 mm wide: traversed past 1.02 m.
        let course: ObstacleCourse = serde_json::from_str(
            r#"{"obstacles": [{"shape": "rectangular", "x": 1.0, "height": 0.01, "width": 0.04}]}"#,
        )
        .unwrap();
        let mut m = metrics(0.02, 30); // 1.6 m, standing
        assert_eq!(search.bonus(&m, &course), 3.0);
        m.distance_m = 1.0;
        assert_eq!(search.bonus(&m, &course), 0.0, "short of the far edge");
        m.distance_m = 1.6;
        m.fell = true;
        assert_eq!(search.bonus(&m, &course), 0.0, "a fall is no traversal");
    }

    #[test]
    fn a_friction_spread_adds_an_unpushed_walk_at_each_end_of_the_grip() {
        let fitness = |perturbed_runs, friction_spread| {
            shaped(Shaping {
                perturbed_runs,
                friction_spread,
                ..Shaping::default()
            })
        };
        let grip = |f: &WalkFitness| -> Vec<(f32, usize)> {
            f.variants(&f.config)
                .map(|c| (c.sim.physics.friction, c.pushes.len()))
                .collect()
        };
        assert_eq!(
            grip(&fitness(1, 0.0)),
            [(1.0, 0)],
            "the paper's: the nominal walk"
        );
        assert_eq!(grip(&fitness(2, 0.0)), [(1.0, 0), (1.0, 1)]);
        assert_eq!(
            grip(&fitness(2, 0.25)),
            [(1.0, 0), (1.0, 1), (0.75, 0), (1.25, 0)]
        );
    }

    #[test]
    fn perturbed_runs_combine_by_mean_or_worst() {
        assert_eq!(Robust::Mean.combine(&[1.0, 0.0, 2.0]), 1.0);
        assert_eq!(Robust::Worst.combine(&[1.0, 0.0, 2.0]), 0.0);
        assert_eq!(
            Robust::Worst.combine(&[1.0, -0.5, 2.0]),
            0.0,
            "floored at 0"
        );
        assert!(Robust::Worst.settled(&[1.0, -0.5]) && !Robust::Worst.settled(&[1.0, 0.5]));
        assert!(!Robust::Mean.settled(&[-1.0]), "a mean needs every walk");
    }
}
