//! The vendored rapier3d (vendor/rapier3d, see its PATCHES.md) steps the NAO as upstream
//! rapier3d 0.36.1 does: the 16 s open-loop walk of gaits/jump-gait.json
//! (`nao-cpg walk --params gaits/jump-gait.json --open-loop --seconds 16`) gives upstream's
//! metrics with Rapier's own contact (the default then). Upstream's, measured with the
//! unpatched crate: distance 0.8996217846870422 m, 48 swings, no fall; the patched build gives
//! the same figures bit for bit (its mass-matrix assembly does the same floating-point
//! operations, minus those on exact zeros). The tolerance only leaves room for another
//! compiler's or machine's rounding.
//!
//! The mass matrix itself is checked against Σ JᵀMJ in crates/nao-sim/tests/patched_rapier.rs.

mod common;

use cpg_core::ControllerConfig;
use nao_sim::Physics;
use nao_walk::{WalkConfig, walk};

#[test]
fn the_jump_gait_walks_open_loop_as_with_upstream_rapier() {
    let model = nao_sim::nao::model().unwrap();
    let mut config = WalkConfig {
        seconds: 16.0,
        control: ControllerConfig::open_loop(),
        ..WalkConfig::default()
    };
    config.sim.physics = config.sim.physics.with_contact(Physics::RAPIER_CONTACT);
    let out = walk(&model, common::walking_gait(), &config, &mut |_| {}).unwrap();
    let m = &out.metrics;
    println!(
        "distance {:.16} m, swings {}, fell {}",
        m.distance_m, m.swings, m.fell
    );
    assert!(
        (m.distance_m - 0.899_621_784_687_042_2).abs() < 1e-6,
        "distance {} m, upstream 0.8996217846870422 m",
        m.distance_m
    );
    assert_eq!(m.swings, 48);
    assert!(!m.fell);
}
