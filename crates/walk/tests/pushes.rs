//! Pushes and eq. 7's reference in a walk: a push (a blow, or a steady force) is delivered at
//! its time and moves the robot; with `pose_reference_s` the pose controller sees no error
//! until the gait's own mean pitch is known, and corrects against that mean afterwards.

mod common;

use cpg_core::CpgParams;
use nao_walk::{Push, WalkConfig, walk};

/// The torso's x after the last control period that ends by `t` s, the walking gait open loop.
fn torso_x_at(config: &WalkConfig, t: f64) -> f32 {
    let model = nao_sim::nao::model().unwrap();
    let mut x = f32::NAN;
    walk(&model, common::walking_gait(), config, &mut |v| {
        if v.time_s <= t + 1e-4 {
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
        control: cpg_core::ControllerConfig::open_loop(),
        ..WalkConfig::default()
    };
    let pushed = WalkConfig {
        pushes: vec![Push::blow(2.0, [0.5, 0.0, 0.0])],
        ..plain.clone()
    };
    let before = (torso_x_at(&plain, 1.995), torso_x_at(&pushed, 1.995));
    assert_eq!(before.0, before.1, "the push acted before its time");
    // Right after the blow: later the feet's friction and the servos take the momentum back.
    let after = (torso_x_at(&plain, 2.05), torso_x_at(&pushed, 2.05));
    println!(
        "torso x at 2.05 s: {:.4} m unpushed, {:.4} m pushed",
        after.0, after.1
    );
    assert!(after.1 > after.0 + 0.002, "{after:?}");
}

#[test]
fn a_non_finite_push_is_refused() {
    let model = nao_sim::nao::model().unwrap();
    let config = WalkConfig {
        pushes: vec![Push::blow(1.0, [f32::NAN, 0.0, 0.0])],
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
    walk(&model, common::walking_gait(), &config, &mut |v| {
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
    let out = walk(&model, common::walking_gait(), &config, &mut |v| {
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

#[test]
fn a_steady_push_delivers_its_impulse_over_its_duration() {
    // 1 N along x for 0.5 s from 2 s: the same 0.5 N s as a blow, spread out.
    let plain = WalkConfig {
        seconds: 2.9,
        control: cpg_core::ControllerConfig::open_loop(),
        ..WalkConfig::default()
    };
    let steady = WalkConfig {
        pushes: vec![Push::steady(2.0, [1.0, 0.0, 0.0], 0.5)],
        ..plain.clone()
    };
    assert_eq!(steady.pushes[0].impulse_n_s, [0.5, 0.0, 0.0]);
    let x = |c: &WalkConfig, t| torso_x_at(c, t);
    assert_eq!(
        x(&plain, 1.995),
        x(&steady, 1.995),
        "pushed before its start"
    );
    // A tenth of the way through, the steady push has moved the torso, by far less than the
    // same impulse as a blow has.
    let blow = WalkConfig {
        pushes: vec![Push::blow(2.0, [0.5, 0.0, 0.0])],
        ..plain.clone()
    };
    let (steady_moved, blow_moved) = (
        x(&steady, 2.05) - x(&plain, 2.05),
        x(&blow, 2.05) - x(&plain, 2.05),
    );
    println!("at 2.05 s the torso is {steady_moved:.4} m ahead, {blow_moved:.4} m after a blow");
    assert!(
        steady_moved > 0.0 && steady_moved < 0.3 * blow_moved,
        "{steady_moved} {blow_moved}"
    );
    let bad = WalkConfig {
        pushes: vec![Push {
            duration_s: f64::NAN,
            ..Push::blow(1.0, [1.0, 0.0, 0.0])
        }],
        ..WalkConfig::default()
    };
    let model = nao_sim::nao::model().unwrap();
    let err = walk(&model, CpgParams::TABLE_4, &bad, &mut |_| {}).unwrap_err();
    assert!(err.to_string().contains("duration_s"), "{err}");
}
