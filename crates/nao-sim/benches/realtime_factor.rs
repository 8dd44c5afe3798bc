//! The real-time factor of a 16 s open-loop walk of the built-in NAO at the default physics,
//! reduced to the 13 bodies the walks simulate (cpg-core's held joints locked), on one core:
//! simulated seconds per wall-clock second. Also times the unreduced model
//! ([`SimOptions::default`]) and the reduced model at the convergence study's reference step
//! (1 ms) and at 10 ms.
//!
//! `cargo bench -p nao-sim --bench realtime_factor`

use std::time::Instant;

use nao_sim::gait::OpenLoopGait;
use nao_sim::{Physics, SimOptions, Simulation, WalkRecorder, nao};

/// The walks' model: the stand-in gait's joints driven, the paper's held ones locked.
fn reduced() -> SimOptions {
    let held: Vec<(&str, f32)> = cpg_core::PAPER_HELD_JOINTS
        .iter()
        .map(|&(joint, angle)| (joint.name(), angle))
        .collect();
    OpenLoopGait::sim_options(&held)
}

fn walk(options: SimOptions, seconds: f64) -> (f64, f64, usize) {
    let model = nao::model().expect("built-in model");
    let mut sim = Simulation::new(&model, options).expect("simulation");
    let ids = sim
        .joint_ids(&OpenLoopGait::JOINTS)
        .expect("walking joints");
    let gait = OpenLoopGait::default();
    let mut recorder = WalkRecorder::new();
    let start = Instant::now();
    while sim.time() < seconds {
        let targets = gait.targets(sim.time() as f32);
        for (&id, &q) in ids.iter().zip(&targets) {
            sim.set_target_clamped(id, q);
        }
        sim.step_control();
        let sensors = sim.sensors();
        recorder.record(&sim, &sensors);
    }
    let wall = start.elapsed().as_secs_f64();
    (
        sim.time() / wall,
        recorder.metrics().distance_m,
        sim.body_count(),
    )
}

fn main() {
    // `cargo test --benches` passes `--bench`-less flags; run a short walk then.
    let full = std::env::args().any(|a| a == "--bench");
    let seconds = if full { 16.0 } else { 1.0 };
    let repeats = if full { 5 } else { 1 };
    let at = |dt: f32| SimOptions {
        physics: Physics {
            dt,
            ..Physics::default()
        },
        ..reduced()
    };
    let cases: [(&str, SimOptions); 4] = [
        (
            "default physics, reduced as the walks are (dt 2 ms, 1 substep, 4 PGS iterations, 10 ms control)",
            reduced(),
        ),
        (
            "reduced, dt 1 ms (the convergence study's reference)",
            at(0.001),
        ),
        ("reduced, dt 10 ms (fails the convergence study)", at(0.01)),
        (
            "unreduced (SimOptions::default(), all 24 revolute joints)",
            SimOptions::default(),
        ),
    ];
    for (name, options) in cases {
        let mut best = 0.0f64;
        let mut distance = 0.0;
        let mut bodies = 0;
        for _ in 0..repeats {
            let (rtf, d, b) = walk(options.clone(), seconds);
            best = best.max(rtf);
            (distance, bodies) = (d, b);
        }
        println!(
            "{name}: {bodies} bodies, {seconds} s walk, {distance:.3} m walked, best of {repeats}: {best:.0}x real time"
        );
    }
}
