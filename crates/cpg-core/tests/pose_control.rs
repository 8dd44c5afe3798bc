//! Eq. 7 moves BIAS1 exactly as written, BIAS1_new = BIAS1 + K1 (θ − θ̂),
//! and the closed loop applies it to both hip pitch targets.

use cpg_core::feedback::PoseController;
use cpg_core::{
    ControllerConfig, CpgController, CpgParams, Gene, Joint, PaperNetwork, Sensors, TimeStep,
};

#[test]
fn eq_7_as_written() {
    let pose = PoseController::default();
    assert_eq!(pose.k1, 10.0, "the paper's K1");
    for (bias1, theta, theta_ref) in [
        (-0.60598f32, 0.05f32, 0.0f32),
        (-0.3, -0.02, 0.01),
        (-0.9, 0.0, 0.0),
        (0.0, 0.2, -0.1),
    ] {
        let p = PoseController::new(10.0, theta_ref).unwrap();
        let c = p.correct(bias1, theta);
        assert_eq!(c.error, theta - theta_ref);
        assert_eq!(c.correction, 10.0 * (theta - theta_ref));
        assert_eq!(c.bias1, bias1 + 10.0 * (theta - theta_ref));
    }
    assert!(PoseController::new(f32::NAN, 0.0).is_err());
    assert!(PoseController::new(10.0, f32::INFINITY).is_err());
}

#[test]
fn the_controller_moves_both_hip_pitch_targets_by_the_correction() {
    let params = CpgParams::TABLE_4;
    let dt = TimeStep::new(0.01).unwrap();
    let mut open =
        CpgController::new(PaperNetwork::paper(params), ControllerConfig::open_loop()).unwrap();
    let config = ControllerConfig {
        phase_reset: false,
        ..ControllerConfig::default()
    };
    let mut closed = CpgController::new(PaperNetwork::paper(params), config).unwrap();
    for i in 0..300 {
        let pitch = 0.03 * ((i % 50) as f32 / 50.0 - 0.5);
        let sensors = Sensors {
            trunk_pitch_rad: pitch,
            trunk_pitch_rate_rad_s: 0.0,
            ..Sensors::default()
        };
        let a = open.step(dt, &sensors);
        let b = closed.step(dt, &sensors);
        let pose = b.pose.unwrap();
        assert_eq!(pose.bias1, params.get(Gene::Bias1) + 10.0 * pitch);
        for hip in [Joint::LHipPitch, Joint::RHipPitch] {
            let moved = b.network.targets[hip] - a.network.targets[hip];
            assert!(
                (moved - pose.correction).abs() < 1e-6,
                "{hip}: {moved} vs {}",
                pose.correction
            );
        }
        // Nothing else moves.
        for j in [
            Joint::LKneePitch,
            Joint::RAnklePitch,
            Joint::LShoulderPitch,
            Joint::RHipRoll,
        ] {
            assert_eq!(a.network.targets[j], b.network.targets[j]);
        }
    }
}

#[test]
fn the_integral_term_accumulates_the_error_and_stops_at_its_bound() {
    use cpg_core::feedback::INTEGRAL_LIMIT_RAD;
    let p = PoseController::with_integral(0.5, 0.01, 2.0).unwrap();
    // 0.03 rad above the reference for 1 s in 10 ms steps: ∫ = 0.03 rad·s.
    let mut acc = 0.0;
    for _ in 0..100 {
        acc = p.integrate(acc, 0.04, 0.01);
    }
    assert!((acc - 0.03).abs() < 1e-6, "{acc}");
    let c = p.correct_with(-0.6, 0.04, acc);
    assert_eq!(c.integral, 2.0 * acc);
    assert_eq!(c.correction, 0.5 * (0.04f32 - 0.01) + 2.0 * acc);
    assert_eq!(c.bias1, -0.6 + c.correction);
    // A lasting error winds the term up to its bound, either way, and no further.
    for theta in [1.0, -1.0] {
        let mut acc = 0.0;
        for _ in 0..10_000 {
            acc = p.integrate(acc, theta, 0.01);
        }
        let term = p.correct_with(0.0, 0.01, acc).integral;
        assert!((term.abs() - INTEGRAL_LIMIT_RAD).abs() < 1e-6, "{term}");
        assert_eq!(term.signum(), theta.signum());
    }
    // Eq. 7 as published accumulates nothing.
    let paper = PoseController::new(10.0, 0.0).unwrap();
    assert_eq!(paper.ki, 0.0);
    assert_eq!(paper.integrate(0.0, 0.5, 1.0), 0.0);
    assert_eq!(
        paper.correct(-0.6, 0.05),
        paper.correct_with(-0.6, 0.05, 0.0)
    );
    assert!(PoseController::with_integral(1.0, 0.0, f32::NAN).is_err());
}

#[test]
fn the_controller_integrates_the_pitch_error_over_its_steps() {
    // K1 = 0: BIAS1 moves by the integral term alone, K_I e t after t s.
    let params = CpgParams::TABLE_4;
    let dt = TimeStep::new(0.01).unwrap();
    let config = ControllerConfig {
        phase_reset: false,
        pose: PoseController::with_integral(0.0, 0.0, 2.0).unwrap(),
        ..ControllerConfig::default()
    };
    let mut ctl = CpgController::new(PaperNetwork::paper(params), config).unwrap();
    let sensors = Sensors {
        trunk_pitch_rad: 0.02,
        ..Sensors::default()
    };
    for i in 1..=50 {
        let pose = ctl.step(dt, &sensors).pose.unwrap();
        let expected = 2.0 * 0.02 * 0.01 * i as f32;
        assert!((pose.integral - expected).abs() < 1e-6, "step {i}");
        assert!((pose.bias1 - (params.get(Gene::Bias1) + expected)).abs() < 1e-6);
    }
}

#[test]
fn debug_text_names_ki_only_when_it_is_not_the_papers() {
    // GA checkpoints name their problem by the controller's Debug text.
    let paper = format!("{:?}", PoseController::new(10.0, 0.0).unwrap());
    assert_eq!(paper, "PoseController { k1: 10.0, theta_ref: 0.0 }");
    let pi = format!(
        "{:?}",
        PoseController::with_integral(0.5, 0.0, 2.0).unwrap()
    );
    assert!(pi.contains("ki: 2.0"), "{pi}");
    // And settings written before `ki` read as eq. 7 alone.
    let old: PoseController = serde_json::from_str(r#"{"k1": 10.0, "theta_ref": 0.0}"#).unwrap();
    assert_eq!(old, PoseController::default());
}
