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
