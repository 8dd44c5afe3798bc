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
}

impl WalkFitness {
    /// A name for this problem in GA checkpoints: the fitness definition,
    /// the walk settings, the courses and the body, so a checkpoint is
    /// never resumed against another.
    pub fn problem(&self) -> String {
        // (The courses only when there are any, so that the single-walk
        // problem keeps the name its checkpoints were written with.)
        let mut description = format!("{:?}|{:?}", self.config, self.model);
        if !self.courses.is_empty() {
            description += &format!("|{:?}", self.courses);
        }
        if self.fall_credit != 0.0 {
            description += &format!("|fall credit {}", self.fall_credit);
        }
        // FNV-1a over the description.
        let hash = description.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
        });
        let courses = match self.courses.len() {
            0 => String::new(),
            n => format!(", mean over {n} courses"),
        };
        format!(
            "nao-cpg walk, f = {ALPHA} vel - {GAMMA} dev{courses}, {} s, config {hash:016x}",
            self.config.seconds
        )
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
    /// [`fall_credit`](Self::fall_credit) for a fall.
    pub fn per_course(&self, params: CpgParams) -> Result<Vec<f64>, crate::WalkError> {
        let mut config = self.config.clone();
        self.terrains()
            .iter()
            .map(|course| {
                config.sim.terrain = course.clone();
                let out = walk(&self.model, params, &config, &mut |_| {})?;
                Ok(self.score(&out.metrics))
            })
            .collect()
    }

    /// Eq. 6 of one walk, or its fall credit.
    fn score(&self, m: &WalkMetrics) -> f64 {
        if !m.fell || self.fall_credit == 0.0 {
            return fitness(m);
        }
        let vel = m.distance_m / self.config.seconds;
        (self.fall_credit * (ALPHA * vel - GAMMA * m.lateral_deviation_m)).max(0.0)
    }
}

impl ga::Fitness for WalkFitness {
    fn evaluate(&self, genes: &[f64], _seed: u64) -> Result<f64, String> {
        let params = params_from_genes(genes)?;
        let scores = self.per_course(params).map_err(|e| e.to_string())?;
        Ok(scores.iter().sum::<f64>() / scores.len() as f64)
    }
}
