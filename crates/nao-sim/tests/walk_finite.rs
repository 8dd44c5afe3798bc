//! A 16 s walk driven by the open-loop sinusoidal gait stays finite, and its metrics are
//! reported (whether or not this body walks well with it).
mod common;

use nao_sim::gait::OpenLoopGait;

#[test]
fn a_sixteen_second_open_loop_walk_stays_finite_and_is_measured() {
    let mut sim = common::nao_sim(common::walk_options());
    let metrics = common::run(&mut sim, Some(&OpenLoopGait::default()), 16.0);
    println!(
        "distance {:.3} m, velocity {:.4} m/s, lateral {:.3} m, fell {} at {:?}, oscillates {} (rate {:.3}, tilt {:.3})",
        metrics.distance_m,
        metrics.velocity_mps,
        metrics.lateral_deviation_m,
        metrics.fell,
        metrics.fall_time_s,
        metrics.strongly_oscillates,
        metrics.rms_trunk_rate,
        metrics.rms_trunk_tilt
    );
    assert!(metrics.torso_path.iter().flatten().all(|v| v.is_finite()));
    let s = sim.sensors();
    assert!(
        s.fsr
            .iter()
            .flatten()
            .chain(&s.joint_angles)
            .chain(&s.gyro)
            .all(|v| v.is_finite())
    );
    assert!(metrics.distance_m.is_finite() && metrics.velocity_mps.is_finite());
    assert!(metrics.lateral_deviation_m.is_finite() && metrics.lateral_deviation_m >= 0.0);
    if !metrics.fell {
        assert!((metrics.duration_s - 16.0).abs() < 0.02);
        assert!((metrics.velocity_mps - metrics.distance_m / metrics.duration_s).abs() < 1e-9);
    }
    // This gait does walk this body forward.
    assert!(!metrics.fell && metrics.distance_m > 0.3, "{metrics:?}");
}
