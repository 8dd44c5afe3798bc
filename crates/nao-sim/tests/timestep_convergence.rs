//! The default time step is physically converged: halving it changes the 5 s standing height by
//! less than 5%, and the distance covered by the fixed open-loop gait in 6 s is within 10% of
//! what half the step gives with 4 or 8 PGS iterations (the tolerance, and the band of 1 ms's
//! agreement with itself, of the ensemble study in nao-walk's tests/convergence.rs, which checks
//! the defaults against 1 ms over the shipped gaits and their perturbed runs).
mod common;

use nao_sim::gait::OpenLoopGait;
use nao_sim::{Physics, SimOptions};

fn options(dt: f32, pgs_iterations: usize) -> SimOptions {
    SimOptions {
        physics: Physics {
            dt,
            pgs_iterations,
            ..Physics::default()
        },
        ..common::walk_options()
    }
}

#[test]
fn halving_the_time_step_changes_the_standing_height_by_less_than_five_percent() {
    let dt = Physics::default().dt;
    let heights = [dt, dt / 2.0].map(|dt| {
        let mut sim = common::nao_sim(options(dt, 4));
        common::run(&mut sim, None, 5.0);
        f64::from(sim.torso_pose().translation.z)
    });
    println!("standing height at dt and dt/2: {heights:?}");
    assert!((heights[0] - heights[1]).abs() < 0.05 * heights[1]);
}

#[test]
fn the_distance_walked_at_the_default_step_is_within_ten_percent_of_half_the_step() {
    let physics = Physics::default();
    let gait = OpenLoopGait::default();
    let settings = [
        (physics.dt, physics.pgs_iterations),
        (physics.dt / 2.0, 4),
        (physics.dt / 2.0, 8),
    ];
    let distances = settings.map(|(dt, pgs)| {
        let mut sim = common::nao_sim(options(dt, pgs));
        let m = common::run(&mut sim, Some(&gait), 6.0);
        assert!(!m.fell);
        m.distance_m
    });
    println!("distance walked in 6 s at dt, dt/2 with 4 and 8 PGS iterations: {distances:?}");
    assert!(
        distances[1..].iter().all(|&d| d > 0.1),
        "the gait must walk for the comparison to mean something"
    );
    assert!(
        distances[1..]
            .iter()
            .any(|&d| (distances[0] - d).abs() < 0.10 * d),
        "{distances:?}"
    );
}
