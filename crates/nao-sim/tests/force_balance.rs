//! In double support at rest the eight FSRs carry the robot's weight m·g (within 5%), each
//! foot's four sensors sum to its total, and each foot's centre of pressure lies inside its sole.
mod common;

use nao_sim::nao;

#[test]
fn the_fsrs_weigh_the_robot_and_the_centres_of_pressure_lie_in_the_soles() {
    let mut sim = common::nao_sim(common::walk_options());
    common::run(&mut sim, None, 2.0);
    let weight = sim.total_mass() * 9.81;
    assert!((sim.total_mass() - 5.305).abs() < 0.001);
    // Average over 0.5 s to read the steady state, not one solver iterate.
    let (mut fsr_sum, mut n) = (0.0, 0);
    let mut last = sim.sensors();
    while sim.time() < 2.5 {
        sim.step();
        last = sim.sensors();
        fsr_sum += last.fsr.iter().flatten().sum::<f32>();
        n += 1;
    }
    let mean = fsr_sum / n as f32;
    println!(
        "weight {weight:.3} N, mean FSR total {mean:.3} N, last {:?}",
        last.fsr
    );
    assert!(
        (mean - weight).abs() < 0.05 * weight,
        "FSRs read {mean} N for a weight of {weight} N"
    );
    for side in 0..2 {
        let per_sensor: f32 = last.fsr[side].iter().sum();
        assert!((per_sensor - last.foot_total[side]).abs() < 1e-3 * weight);
        assert!(last.fsr[side].iter().all(|&f| f >= 0.0));
        assert!(
            last.foot_total[side] > 0.25 * weight,
            "foot {side} carries {} N",
            last.foot_total[side]
        );
        let [x, y, _] = last.centre_of_pressure[side].expect("the foot is loaded");
        let [x0, x1, y0, y1] = nao::SOLE_OUTLINE[side];
        println!("foot {side}: CoP ({x:.4}, {y:.4}) in [{x0}, {x1}] x [{y0}, {y1}]");
        assert!(
            x > x0 && x < x1 && y > y0 && y < y1,
            "CoP ({x}, {y}) outside the sole"
        );
    }
}
