//! What several walk tests share.

use cpg_core::CpgParams;

/// The genes of the gait file gaits/`name`.json.
pub fn gait(name: &str) -> CpgParams {
    let path = format!("{}/../../gaits/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    serde_json::from_value(v["params"].clone()).unwrap()
}

/// gaits/jump-gait.json: a gait that steps (48 swings in 16 s) and walks every perturbed run at
/// the default physics and at 1 ms (crates/walk/tests/convergence.rs).
#[allow(dead_code)]
pub fn walking_gait() -> CpgParams {
    gait("jump-gait")
}

/// A 16 s open-loop walk of the CPG's body on flat ground at `physics`.
#[allow(dead_code)]
pub fn open_loop(physics: nao_sim::Physics) -> nao_walk::WalkConfig {
    let mut config = nao_walk::WalkConfig {
        control: cpg_core::ControllerConfig::open_loop(),
        sim: nao_walk::cpg_sim_options(),
        ..nao_walk::WalkConfig::default()
    };
    config.sim.physics = physics;
    config
}
