//! The paper's fitness (eq. 6), and the GA's fitness function for walks.

use cpg_core::{CpgParams, GENE_COUNT, Gene};
use nao_sim::{ObstacleCourse, RobotModel, WalkMetrics};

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

/// The GA's fitness: a walk with the individual's genes, scored by eq. 6.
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
    /// What a fall keeps of eq. 6, from 0 (the paper's: a fall scores 0) to
    /// 1: a fallen walk scores `fall_credit · (α·d/T − γ·dev)`, `d` the
    /// distance it made before falling and `T` the walk's whole duration,
    /// never below 0. Why: on obstacle courses every random gait falls at
    /// the first obstacle, and eq. 6 then gives the search nothing to climb;
    /// this credits getting further before the fall.
    pub fall_credit: f64,
    /// The swing-foot clearance a gait must reach to keep its whole score,
    /// m (0: no requirement, the paper's). With a target `c*`, a walk's
    /// score is multiplied by `min(1, c/c*) · min(1, n/T)`: `c` its mean
    /// swing clearance and `n` its swings (see
    /// [`WalkMetrics::swing_clearance_m`]), `T` the walk's duration in s, so
    /// a gait must both lift its feet and step about once a second.
    ///
    /// Why: on flat ground the search finds gaits that slide their feet
    /// (measured: the seed-2 gait walks 0.27 m/s and lifts a foot clear of
    /// the ground once in 16 s, 5 mm up), and a 5 mm bar trips every one;
    /// obstacles alone reward nothing until a gait already steps over one.
    pub clearance_m: f64,
    /// γ of eq. 6 in this search, per m of lateral deviation ([`GAMMA`],
    /// the paper's 100, by default). Why another: on obstacle courses the
    /// obstacles turn the robot, and at γ = 100 a 0.1 m deviation costs
    /// what 0.125 m/s earns. (Measured, though, the obstacle runs at γ = 10
    /// found gaits of 0.04–0.07 m/s, little faster than at 100: 0.04.)
    pub gamma: f64,
    /// Added to a course's score when the walk traverses it: no fall, and
    /// the torso past the far edge of the last obstacle, as
    /// [`crate::robustness`] counts it (0, the paper's: nothing). Why: on
    /// short courses up to 10 mm eq. 6 ranks a slow gait that survives
    /// (0.045 m/s, 10–17% falls, but 26–41% traversed in 16 s) above a
    /// faster one that trips more; the bonus pays for getting across.
    pub traverse_bonus: f64,
    /// How many perturbed walks score each course: run 0 nominal, the
    /// others each with one small push of [`crate::ensemble::perturbation`]
    /// (1, the paper's: the nominal walk alone). Why: the search finds the
    /// corners where a simulation is wrong (a shuffle only one trajectory
    /// survives), and a gait whose score survives a push of 2 mm/s is one
    /// that walks.
    pub perturbed_runs: usize,
    /// How the perturbed walks' scores of a course combine.
    pub robust: Robust,
}

/// How [`WalkFitness::perturbed_runs`] combine into a course's score.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Robust {
    /// Their mean.
    #[default]
    Mean,
    /// The worst of them: a gait scores what it does when the push hurts most.
    Worst,
}

impl Robust {
    fn combine(self, scores: &[f64]) -> f64 {
        match self {
            Robust::Mean => scores.iter().sum::<f64>() / scores.len().max(1) as f64,
            Robust::Worst => scores.iter().copied().fold(f64::INFINITY, f64::min),
        }
    }
}

/// The factor by which [`WalkFitness::clearance_m`] scales a walk's score.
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
            fall_credit: 0.0,
            clearance_m: 0.0,
            gamma: GAMMA,
            traverse_bonus: 0.0,
            perturbed_runs: 1,
            robust: Robust::Mean,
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
    /// [`fall_credit`](Self::fall_credit) for a fall and
    /// [`traverse_bonus`](Self::traverse_bonus) for a traversal, combined
    /// over the [`perturbed_runs`](Self::perturbed_runs).
    pub fn per_course(&self, params: CpgParams) -> Result<Vec<f64>, crate::WalkError> {
        let mut config = self.config.clone();
        let runs = self.perturbed_runs.max(1);
        self.terrains()
            .iter()
            .map(|course| {
                config.sim.terrain = course.clone();
                let mut scores = Vec::with_capacity(runs);
                for k in 0..runs {
                    let mut c = config.clone();
                    c.pushes.extend(crate::ensemble::perturbation(k));
                    let out = walk(&self.model, params, &c, &mut |_| {})?;
                    scores.push(self.score(&out.metrics) + self.bonus(&out.metrics, course));
                }
                Ok(self.robust.combine(&scores))
            })
            .collect()
    }

    /// Eq. 6 of one walk (with this search's γ), or its fall credit, times
    /// the clearance factor.
    pub fn score(&self, m: &WalkMetrics) -> f64 {
        let seconds = self.config.seconds;
        let score = if !m.fell {
            if m.strongly_oscillates {
                0.0
            } else {
                ALPHA * m.velocity_mps - self.gamma * m.lateral_deviation_m
            }
        } else if self.fall_credit == 0.0 {
            0.0
        } else {
            let vel = m.distance_m / seconds;
            (self.fall_credit * (ALPHA * vel - self.gamma * m.lateral_deviation_m)).max(0.0)
        };
        score * clearance_factor(m, self.clearance_m, seconds)
    }

    /// [`traverse_bonus`](Self::traverse_bonus) if the walk `m` traversed
    /// `course`, else 0.
    pub fn bonus(&self, m: &WalkMetrics, course: &ObstacleCourse) -> f64 {
        if crate::robustness::traversed(m, course) {
            self.traverse_bonus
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
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(clearance_m: f64, swings: usize) -> WalkMetrics {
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
            torso_path: Vec::new(),
        }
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
        let search = |gamma, fall_credit| WalkFitness {
            fall_credit,
            gamma,
            ..WalkFitness::paper(nao_sim::nao::model().unwrap(), WalkConfig::default())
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
    fn a_traversal_earns_the_bonus_and_nothing_else_does() {
        let search = WalkFitness {
            traverse_bonus: 3.0,
            ..WalkFitness::paper(nao_sim::nao::model().unwrap(), WalkConfig::default())
        };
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
    fn perturbed_runs_combine_by_mean_or_worst() {
        assert_eq!(Robust::Mean.combine(&[1.0, 0.0, 2.0]), 1.0);
        assert_eq!(Robust::Worst.combine(&[1.0, 0.0, 2.0]), 0.0);
    }
}
