//! The paper's fitness (eq. 6), and the GA's fitness function for walks.

use cpg_core::{CpgParams, GENE_COUNT, Gene};
use nao_sim::{RobotModel, WalkMetrics};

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
}

impl WalkFitness {
    /// A name for this problem in GA checkpoints: the fitness definition,
    /// the walk settings and the body, so a checkpoint is never resumed
    /// against another.
    pub fn problem(&self) -> String {
        let description = format!("{:?}|{:?}", self.config, self.model);
        // FNV-1a over the description.
        let hash = description.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
        });
        format!(
            "nao-cpg walk, f = {ALPHA} vel - {GAMMA} dev, {} s, config {hash:016x}",
            self.config.seconds
        )
    }
}

impl ga::Fitness for WalkFitness {
    fn evaluate(&self, genes: &[f64], _seed: u64) -> Result<f64, String> {
        let params = params_from_genes(genes)?;
        walk(&self.model, params, &self.config, &mut |_| {})
            .map(|o| o.fitness)
            .map_err(|e| e.to_string())
    }
}
