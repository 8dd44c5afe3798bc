//! The default time step is physically converged: halving it changes the 5 s standing height by
//! less than 5% and the distance covered by the fixed open-loop gait in 6 s by less than 10%
//! (the tolerance of the ensemble study in nao-walk's tests/convergence.rs, which checks the
//! defaults against 1 ms over the shipped gaits and their perturbed runs).
mod common;

use nao_sim::gait::OpenLoopGait;
use nao_sim::{Physics, SimOptions};

fn options(dt: f32) -> SimOptions {
    SimOptions {
        physics: Physics {
            dt,
            ..Physics::default()
        },
        ..common::walk_options()
    }
}

#[test]
fn halving_the_time_step_changes_the_standing_height_by_less_than_five_percent() {
    let dt = Physics::default().dt;
    let heights = [dt, dt / 2.0].map(|dt| {
        let mut sim = common::nao_sim(options(dt));
        common::run(&mut sim, None, 5.0);
        f64::from(sim.torso_pose().translation.z)
    });
    println!("standing height at dt and dt/2: {heights:?}");
    assert!((heights[0] - heights[1]).abs() < 0.05 * heights[1]);
}

#[test]
fn halving_the_time_step_changes_the_distance_walked_by_less_than_ten_percent() {
    let dt = Physics::default().dt;
    let gait = OpenLoopGait::default();
    let distances = [dt, dt / 2.0].map(|dt| {
        let mut sim = common::nao_sim(options(dt));
        let m = common::run(&mut sim, Some(&gait), 6.0);
        assert!(!m.fell);
        m.distance_m
    });
    println!("distance walked in 6 s at dt and dt/2: {distances:?}");
    assert!(
        distances[1] > 0.1,
        "the gait must walk for the comparison to mean something"
    );
    assert!((distances[0] - distances[1]).abs() < 0.10 * distances[1]);
}
