//! Standing in the stand pose for 10 s on flat ground, the NAO does not fall: its torso stays
//! within 1 cm of its starting height and drifts less than 1 cm horizontally, and its feet do
//! not slip.
mod common;

#[test]
fn the_nao_stands_for_ten_seconds_without_sinking_or_drifting() {
    let mut sim = common::nao_sim(common::walk_options());
    let start = sim.torso_pose().translation;
    let metrics = common::run(&mut sim, None, 10.0);
    let end = sim.torso_pose().translation;
    assert!(!metrics.fell, "fell at {:?}", metrics.fall_time_s);
    let max_dz = metrics
        .torso_path
        .iter()
        .map(|p| (p[3] - f64::from(start.z)).abs())
        .fold(0.0, f64::max);
    let max_dxy = metrics
        .torso_path
        .iter()
        .map(|p| (p[1] - f64::from(start.x)).hypot(p[2] - f64::from(start.y)))
        .fold(0.0, f64::max);
    println!("start {start:?} end {end:?} max |dz| {max_dz:.5} m, max drift {max_dxy:.5} m");
    assert!(max_dz < 0.01, "torso height moved {max_dz} m");
    assert!(max_dxy < 0.01, "torso drifted {max_dxy} m");
    assert!(
        metrics.forward_slip_m.abs() < 1e-3,
        "the standing feet slipped {} m",
        metrics.forward_slip_m
    );
    assert!(sim.time() >= 10.0);
}
