//! The gyro feedback adds K_G · ω (bounded) to both ankle pitch targets and
//! to nothing else; off, the controller is the paper's, step for step.

use cpg_core::feedback::{GYRO_LIMIT_RAD, GyroFeedback};
use cpg_core::{
    ControllerConfig, CpgController, CpgError, CpgParams, Joint, PaperNetwork, Sensors, TimeStep,
};

fn controller(gyro: GyroFeedback) -> CpgController<13> {
    let config = ControllerConfig {
        gyro,
        ..ControllerConfig::default()
    };
    CpgController::new(PaperNetwork::paper(CpgParams::TABLE_4), config).unwrap()
}

#[test]
fn both_ankles_and_only_they_take_k_g_times_the_pitch_rate() {
    let dt = TimeStep::new(0.01).unwrap();
    let mut with = controller(GyroFeedback::new(0.05).unwrap());
    let mut without = controller(GyroFeedback::default());
    let ankles = [Joint::LAnklePitch, Joint::RAnklePitch];
    let mut bounded = 0;
    for i in 0..300 {
        // A rocking rate of up to 6 rad/s, which runs past the bound.
        let rate = 12.0 * ((i % 100) as f32 / 100.0 - 0.5);
        let sensors = Sensors {
            left_foot_n: if (i / 50) % 2 == 0 { 40.0 } else { 5.0 },
            right_foot_n: if (i / 50) % 2 == 0 { 5.0 } else { 40.0 },
            trunk_pitch_rad: 0.01,
            trunk_pitch_rate_rad_s: rate,
        };
        let a = with.step(dt, &sensors);
        let b = without.step(dt, &sensors);
        let expected = (0.05 * rate).clamp(-GYRO_LIMIT_RAD, GYRO_LIMIT_RAD);
        assert_eq!(a.gyro, Some(expected), "step {i}");
        bounded += usize::from(expected.abs() == GYRO_LIMIT_RAD);
        assert_eq!(b.gyro, None);
        for joint in Joint::ALL {
            let (ta, tb) = (a.network.targets[joint], b.network.targets[joint]);
            if ankles.contains(&joint) {
                assert!((ta - (tb + expected)).abs() < 1e-6, "{joint} step {i}");
            } else {
                assert_eq!(ta, tb, "{joint} step {i}");
            }
        }
        // The pattern itself is untouched: the correction is on the targets.
        assert_eq!(a.network.outputs, b.network.outputs, "step {i}");
    }
    assert!(bounded > 10, "{bounded} steps at the bound");
}

#[test]
fn it_is_off_by_default_and_open_loop() {
    assert!(!ControllerConfig::default().gyro.is_on());
    assert!(!ControllerConfig::open_loop().gyro.is_on());
}

#[test]
fn a_bad_gain_is_refused_by_name() {
    let config = ControllerConfig {
        gyro: GyroFeedback { k_g: -0.1 },
        ..ControllerConfig::default()
    };
    assert!(matches!(
        CpgController::new(PaperNetwork::paper(CpgParams::TABLE_4), config),
        Err(CpgError::InvalidControllerParameter { name: "k_g", .. })
    ));
}

#[test]
fn debug_text_names_the_gyro_only_when_it_is_on() {
    // GA checkpoints name their problem by the controller's Debug text.
    let off = format!("{:?}", ControllerConfig::default());
    assert!(!off.contains("gyro"), "{off}");
    let on = format!(
        "{:?}",
        ControllerConfig {
            gyro: GyroFeedback::new(0.05).unwrap(),
            ..ControllerConfig::default()
        }
    );
    assert!(on.contains("gyro: GyroFeedback { k_g: 0.05 }"), "{on}");
}

#[test]
fn settings_written_before_the_gyro_read_as_off() {
    let mut json = serde_json::to_value(ControllerConfig::default()).unwrap();
    json.as_object_mut().unwrap().remove("gyro");
    let read: ControllerConfig = serde_json::from_value(json).unwrap();
    assert_eq!(read, ControllerConfig::default());
}
