//! A 16 s walk with the paper's Table 4 genes stays finite and is measured,
//! whether or not this body can walk with them; the fitness follows eq. 6.

use cpg_core::CpgParams;
use nao_walk::{WalkConfig, fitness, walk};

#[test]
fn a_table_4_walk_is_finite_and_measured() {
    let model = nao_sim::nao::model().unwrap();
    let config = WalkConfig {
        stop_on_fall: false,
        ..WalkConfig::default()
    };
    let mut steps = 0;
    let mut resets_seen = 0;
    let out = walk(&model, CpgParams::TABLE_4, &config, &mut |v| {
        steps += 1;
        resets_seen += usize::from(v.control.reset_started);
        assert!(v.targets.iter().all(|t| t.is_finite()));
        assert!(
            v.sensors
                .foot_total
                .iter()
                .all(|f| f.is_finite() && *f >= 0.0)
        );
    })
    .unwrap();
    let expected = (16.0 / f64::from(config.sim.physics.control_period_s)).round() as usize;
    assert_eq!(
        steps, expected,
        "16 s of {} s control periods",
        config.sim.physics.control_period_s
    );
    let m = &out.metrics;
    for v in [
        m.distance_m,
        m.velocity_mps,
        m.lateral_deviation_m,
        m.duration_s,
    ] {
        assert!(v.is_finite());
    }
    assert!(m.torso_path.iter().flatten().all(|v| v.is_finite()));
    assert_eq!(out.phase_resets as usize, resets_seen);
    assert_eq!(out.fitness, fitness(m));
    println!(
        "Table 4: distance {:.3} m, {:.3} m/s, deviation {:.3} m, fell {} at {:?}, oscillates {}, resets {}, fitness {:.3}",
        m.distance_m,
        m.velocity_mps,
        m.lateral_deviation_m,
        m.fell,
        m.fall_time_s,
        m.strongly_oscillates,
        out.phase_resets,
        out.fitness
    );
}

#[test]
fn the_fitness_is_eq_6_and_zero_for_a_fall() {
    let model = nao_sim::nao::model().unwrap();
    let config = WalkConfig {
        seconds: 2.0,
        ..WalkConfig::default()
    };
    let out = walk(&model, CpgParams::TABLE_4, &config, &mut |_| {}).unwrap();
    let mut m = out.metrics.clone();
    m.fell = false;
    m.strongly_oscillates = false;
    m.velocity_mps = 0.2;
    m.lateral_deviation_m = 0.03;
    assert!((fitness(&m) - (80.0 * 0.2 - 100.0 * 0.03)).abs() < 1e-12);
    m.fell = true;
    assert_eq!(fitness(&m), 0.0);
    m.fell = false;
    m.strongly_oscillates = true;
    assert_eq!(fitness(&m), 0.0);
}
