//! Rapier's stabilization pass, with Rapier's own contact (60 Hz, damping ratio 10), where it was
//! studied: without it (the default) the velocity a contact gets from correcting its penetration
//! stays in the bodies, and the steadiest shipped gait, which walks at the default 2 ms step,
//! falls at 0.25 ms; with one pass, and friction solved in the biased pass too, it walks at both
//! steps and about as far. (With the default 160 Hz contact the stabilized walks are not
//! converged in the step: docs/experiments/fidelity.md.)

mod common;

use nao_sim::{Physics, WalkMetrics};
use nao_walk::ensemble::walk_perturbed;

/// The jump gait's nominal open-loop walk at `physics`, with Rapier's own contact.
fn nominal(physics: Physics) -> WalkMetrics {
    let physics = physics.with_contact(Physics::RAPIER_CONTACT);
    let model = nao_sim::nao::model().unwrap();
    let config = common::open_loop(physics);
    let mut out = walk_perturbed(&model, common::walking_gait(), &config, 1).unwrap();
    out.remove(0).metrics
}

#[test]
fn a_stabilization_pass_keeps_the_steadiest_gait_walking_as_the_step_shrinks() {
    let fine = |stabilization_iterations| Physics {
        dt: 0.00025,
        stabilization_iterations,
        ..Physics::default()
    };
    let unstabilized = nominal(fine(0));
    assert!(unstabilized.fell, "{unstabilized:?}");
    let coarse = nominal(Physics {
        stabilization_iterations: 1,
        ..Physics::default()
    });
    let stabilized = nominal(fine(1));
    println!(
        "jump-gait, one stabilization pass: {:.3} m at 2 ms, {:.3} m at 0.25 ms (none: fell at {:?} s)",
        coarse.distance_m, stabilized.distance_m, unstabilized.fall_time_s
    );
    assert!(!coarse.fell && !stabilized.fell);
    assert!(
        (stabilized.distance_m - coarse.distance_m).abs() < 0.15 * coarse.distance_m,
        "{} m against {} m",
        stabilized.distance_m,
        coarse.distance_m
    );
}
