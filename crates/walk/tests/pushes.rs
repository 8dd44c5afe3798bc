//! Pushes and eq. 7's reference in a walk: a push is delivered at its time and moves the
//! robot; with `pose_reference_s` the pose controller sees no error until the gait's own mean
//! pitch is known, and corrects against that mean afterwards.

mod common;

use cpg_core::CpgParams;
use nao_walk::{Push, WalkConfig, walk};

/// A gait the GA found closed loop (seed 0 of a 60 × 12 run), which walks 30 s on flat ground.
const GAIT: [f32; 11] = [
    0.3506, 0.1388, 0.6589, 0.1391, 0.4544, 0.1205, 0.3571, 0.0, 0.6248, -0.6744, 1.9870,
];

fn torso_x_at(config: &WalkConfig, t: f64) -> f32 {
    let model = nao_sim::nao::model().unwrap();
    let mut x = f32::NAN;
    walk(&model, CpgParams::new(GAIT).unwrap(), config, &mut |v| {
        if (v.time_s - t).abs() < 1e-6 {
            x = v.sim.torso_pose().translation.x;
        }
    })
    .unwrap();
    x
}

#[test]
fn a_push_moves_the_robot_at_its_time_and_not_before() {
    let plain = WalkConfig {
        seconds: 2.4,
        ..WalkConfig::default()
    };
    let pushed = WalkConfig {
        pushes: vec![Push {
            at_s: 2.0,
            impulse_n_s: [0.5, 0.0, 0.0],
        }],
        ..plain.clone()
    };
    let before = (torso_x_at(&plain, 1.995), torso_x_at(&pushed, 1.995));
    assert_eq!(before.0, before.1, "the push acted before its time");
    let after = (torso_x_at(&plain, 2.4), torso_x_at(&pushed, 2.4));
    println!(
        "torso x at 2.4 s: {:.4} m unpushed, {:.4} m pushed",
        after.0, after.1
    );
    assert!(after.1 > after.0 + 0.005, "{after:?}");
}

#[test]
fn a_non_finite_push_is_refused() {
    let model = nao_sim::nao::model().unwrap();
    let config = WalkConfig {
        pushes: vec![Push {
            at_s: 1.0,
            impulse_n_s: [f32::NAN, 0.0, 0.0],
        }],
        ..WalkConfig::default()
    };
    let err = walk(&model, CpgParams::TABLE_4, &config, &mut |_| {}).unwrap_err();
    assert!(err.to_string().contains("push"), "{err}");
}

#[test]
fn pose_control_waits_for_the_gaits_own_reference() {
    let model = nao_sim::nao::model().unwrap();
    let config = WalkConfig {
        seconds: 4.0,
        pose_reference_s: 1.5,
        stop_on_fall: false,
        ..WalkConfig::default()
    };
    // Ramp 1 s + window 1.5 s: no correction before 2.5 s, corrections after.
    let (mut early, mut late) = (0.0_f32, 0.0_f32);
    walk(&model, CpgParams::new(GAIT).unwrap(), &config, &mut |v| {
        let c = v.control.pose.map_or(0.0, |p| p.correction.abs());
        if v.time_s < 2.49 {
            early = early.max(c);
        } else if v.time_s > 2.6 {
            late = late.max(c);
        }
    })
    .unwrap();
    println!("largest correction: {early} rad before 2.5 s, {late} rad after");
    assert_eq!(early, 0.0);
    assert!(late > 1e-3, "{late}");
}

#[test]
fn pose_control_starts_from_the_gaits_mean_even_through_a_slow_filter() {
    // With a 5 s pitch filter that had run from the stand pose, the stand
    // pose's pitch would still weigh e^(-2.5/5) = 0.6 in it when pose
    // control starts at 2.5 s, and read as an error; the filter starts over
    // from the gait's mean instead.
    let model = nao_sim::nao::model().unwrap();
    let config = WalkConfig {
        seconds: 3.0,
        pose_reference_s: 1.5,
        pitch_filter_s: 5.0,
        control: cpg_core::ControllerConfig {
            // K1 = 0: the error is still computed and reported, and the
            // gait walks as without pose control.
            pose: cpg_core::feedback::PoseController::new(0.0, 0.0).unwrap(),
            ..cpg_core::ControllerConfig::default()
        },
        ..WalkConfig::default()
    };
    let mut largest = 0.0_f32;
    let (mut stand, mut window) = (None, Vec::new());
    let out = walk(&model, common::seed_2_gait(), &config, &mut |v| {
        stand.get_or_insert(v.sensors.trunk_pitch);
        if (1.0..2.5).contains(&v.time_s) {
            window.push(v.sensors.trunk_pitch);
        }
        if let Some(p) = v.control.pose {
            largest = largest.max(p.error.abs());
        }
    })
    .unwrap();
    assert!(!out.metrics.fell);
    let mean = window.iter().sum::<f32>() / window.len() as f32;
    let offset = (stand.unwrap() - mean).abs();
    println!("largest error {largest} rad; stand pose {offset} rad off the gait's mean");
    // What a filter that kept the stand pose would have read at the start.
    assert!(0.6 * offset > 0.01, "{offset}: the test would not tell");
    assert!(largest < 0.1 * 0.6 * offset, "{largest}");
}
