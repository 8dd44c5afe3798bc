//! Helpers shared by the integration tests.
#![allow(dead_code)]

use nao_sim::gait::OpenLoopGait;
use nao_sim::{SimOptions, Simulation, WalkMetrics, nao};

/// The joints the paper's CPG holds still, at Table 2's angles (cpg-core's list).
pub fn held() -> Vec<(&'static str, f32)> {
    cpg_core::PAPER_HELD_JOINTS
        .iter()
        .map(|&(joint, angle)| (joint.name(), angle))
        .collect()
}

/// The simulation the walks run, driven by the stand-in gait: its joints required, the
/// paper's held ones locked (13 bodies).
pub fn walk_options() -> SimOptions {
    OpenLoopGait::sim_options(&held())
}

/// The built-in NAO with `options`.
pub fn nao_sim(options: SimOptions) -> Simulation {
    let model = nao::model().expect("built-in model");
    Simulation::new(&model, options).expect("simulation")
}

/// Runs `sim` for `seconds` with the servos held (no gait) or driven by `gait`, recording the
/// walk; stops at a fall.
pub fn run(sim: &mut Simulation, gait: Option<&OpenLoopGait>, seconds: f64) -> WalkMetrics {
    let ids = sim
        .joint_ids(&OpenLoopGait::JOINTS)
        .expect("walking joints");
    nao_sim::walk::walk(sim, &ids, seconds, |t, _, targets| {
        if let Some(g) = gait {
            targets.copy_from_slice(&g.targets(t as f32));
        }
    })
}
