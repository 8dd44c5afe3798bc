//! Pushes and eq. 7's reference in a walk: a push (a blow, or a steady force) is delivered at
//! its time and moves the robot; with `pose_reference_s` the pose controller sees no error
//! until the gait's own mean pitch is known, and corrects against that mean afterwards; under
//! a steady push the integral term brings the trunk pitch back.

mod common;

use cpg_core::CpgParams;
use nao_walk::{Push, WalkConfig, walk};

/// A gait the GA found closed loop (seed 0 of a 60 × 12 run), which walks 30 s on flat ground.
const GAIT: [f32; 11] = [
    0.3506, 0.1388, 0.6589, 0.1391, 0.4544, 0.1205, 0.3571, 0.0, 0.6248, -0.6744, 1.9870,
];

/// The torso's x after the last step that ends by `t` s.
fn torso_x_at(config: &WalkConfig, t: f64) -> f32 {
    let model = nao_sim::nao::model().unwrap();
    let mut x = f32::NAN;
    walk(&model, CpgParams::new(GAIT).unwrap(), config, &mut |v| {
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
        ..WalkConfig::default()
    };
    let pushed = WalkConfig {
        pushes: vec![Push::blow(2.0, [0.5, 0.0, 0.0])],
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

/// The largest departure of the 1 s mean trunk pitch from its mean over the
/// 3 s before a steady push of `force_n` N along x from 8 s to 13 s, over the
/// push's last 3 s, with eq. 7 at K1 = 0.5 and the integral term `ki` (None:
/// no pose control).
fn steady_push_departure(force_n: f32, pose: Option<f32>) -> f32 {
    let model = nao_sim::nao::model().unwrap();
    let config = WalkConfig {
        seconds: 13.0,
        pose_reference_s: 3.0,
        control: cpg_core::ControllerConfig {
            pose_control: pose.is_some(),
            pose: cpg_core::feedback::PoseController::with_integral(0.5, 0.0, pose.unwrap_or(0.0))
                .unwrap(),
            ..cpg_core::ControllerConfig::default()
        },
        pushes: vec![Push::steady(8.0, [force_n, 0.0, 0.0], 5.0)],
        ..WalkConfig::default()
    };
    let mut pitch = Vec::new();
    let out = walk(&model, common::seed_2_gait(), &config, &mut |v| {
        pitch.push((v.time_s, v.sensors.trunk_pitch));
    })
    .unwrap();
    assert!(!out.metrics.fell, "{force_n} N, pose {pose:?}: fell");
    let window = (1.0 / f64::from(config.sim.dt)).round() as usize;
    let means: Vec<(f64, f32)> = pitch
        .windows(window)
        .map(|w| {
            (
                w[window - 1].0,
                w.iter().map(|p| p.1).sum::<f32>() / window as f32,
            )
        })
        .collect();
    let over = |from: f64, to: f64| {
        means
            .iter()
            .filter(move |m| (from..=to).contains(&m.0))
            .map(|m| m.1)
    };
    let before: Vec<f32> = over(5.0, 8.0).collect();
    let base = before.iter().sum::<f32>() / before.len() as f32;
    over(10.0, 13.0)
        .map(|m| (m - base).abs())
        .fold(0.0, f32::max)
}

#[test]
fn under_a_steady_push_the_integral_term_brings_the_trunk_pitch_back() {
    // Seed 2's gait, pushed with ±1 N for 5 s. Without pose control the
    // trunk settles about 0.024 rad off its mean (0.02 rad per N); eq. 7 at
    // K1 = 0.5 only shrinks that, while with K_I = 2 /s the 1 s mean is back
    // within 0.01 rad 2 s after the push began (0.007-0.008 rad, measured).
    for force in [1.0, -1.0] {
        let open = steady_push_departure(force, None);
        let proportional = steady_push_departure(force, Some(0.0));
        let integral = steady_push_departure(force, Some(2.0));
        println!(
            "{force:+} N: departure {open:.4} rad without pose control, {proportional:.4} with \
             K1 = 0.5, {integral:.4} with K_I = 2 too"
        );
        assert!(open > 0.02, "{open}: the push did not move the trunk");
        assert!(integral < 0.012, "{integral}");
        assert!(
            integral < 0.5 * open && integral < proportional,
            "{integral} {proportional} {open}"
        );
    }
}

#[test]
fn a_steady_push_delivers_its_impulse_over_its_duration() {
    // 1 N along x for 0.5 s from 2 s: the same 0.5 N s as a blow, spread out.
    let plain = WalkConfig {
        seconds: 2.7,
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
    // Part way through, the torso has moved less than it does by the end.
    let (mid, end) = (
        x(&steady, 2.2) - x(&plain, 2.2),
        x(&steady, 2.8) - x(&plain, 2.8),
    );
    println!("steady push: torso {mid:.4} m ahead at 2.2 s, {end:.4} m at 2.7 s");
    assert!(end > 0.005 && mid < end, "{mid} {end}");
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
