//! The same model, options and targets give a bit-identical trajectory.
mod common;

use nao_sim::gait::OpenLoopGait;
use nao_sim::{ObstacleCourse, SimOptions};

#[test]
fn two_runs_with_the_same_inputs_are_bit_identical() {
    let options = SimOptions {
        terrain: ObstacleCourse::random(7, 4, &Default::default()),
        ..common::walk_options()
    };
    let runs = [0, 1].map(|_| {
        let mut sim = common::nao_sim(options.clone());
        let m = common::run(&mut sim, Some(&OpenLoopGait::default()), 4.0);
        (m.torso_path, sim.sensors())
    });
    assert!(runs[0].0.len() > 200);
    let bits = |path: &Vec<[f64; 4]>| {
        path.iter()
            .flatten()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&runs[0].0), bits(&runs[1].0));
    assert_eq!(runs[0].1, runs[1].1);
}

#[test]
fn a_simulation_can_move_to_another_thread_and_gives_the_same_result_there() {
    fn assert_send<T: Send + 'static>(_: &T) {}
    let sim = common::nao_sim(common::walk_options());
    assert_send(&sim);
    let here = {
        let mut sim = common::nao_sim(common::walk_options());
        common::run(&mut sim, Some(&OpenLoopGait::default()), 1.0).torso_path
    };
    let there = std::thread::spawn(move || {
        let mut sim = sim;
        common::run(&mut sim, Some(&OpenLoopGait::default()), 1.0).torso_path
    })
    .join()
    .unwrap();
    assert_eq!(here, there);
}
