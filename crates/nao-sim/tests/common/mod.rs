//! Helpers shared by the integration tests.
#![allow(dead_code)]

use nao_sim::gait::OpenLoopGait;
use nao_sim::{SimOptions, Simulation, WalkMetrics, WalkRecorder, nao};

/// The built-in NAO with `options`.
pub fn nao_sim(options: SimOptions) -> Simulation {
    let model = nao::model().expect("built-in model");
    Simulation::new(&model, options).expect("simulation")
}

/// Runs `sim` for `seconds` with the servos held (no gait) or driven by `gait`, recording the
/// walk; stops at a fall.
pub fn run(sim: &mut Simulation, gait: Option<&OpenLoopGait>, seconds: f64) -> WalkMetrics {
    let ids = sim.joint_ids(&nao::WALKING_JOINTS).expect("walking joints");
    let mut recorder = WalkRecorder::new();
    recorder.record(sim, &sim.sensors());
    while sim.time() < seconds - 1e-9 {
        if let Some(g) = gait {
            let targets = g.targets(sim.time() as f32);
            for (&id, &q) in ids.iter().zip(&targets) {
                sim.set_target_clamped(id, q);
            }
        }
        sim.step();
        if recorder.record(sim, &sim.sensors()) {
            break;
        }
    }
    recorder.metrics()
}
