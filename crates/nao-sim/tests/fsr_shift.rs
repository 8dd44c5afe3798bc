//! The FSRs see where the weight is: leaning the robot forward or back with the ankles moves
//! each foot's centre of pressure by more than a centimetre, and the front sensors' share of the
//! load follows it.
mod common;

/// Centre-of-pressure x and front-sensor share of each foot after 2 s with both ankle pitch
/// targets moved by `delta` rad from the stand pose over the first second (a jump of the
/// targets would throw the robot, whose servos are as quick as the NAO's).
fn lean(delta: f32) -> [(f32, f32); 2] {
    let mut sim = common::nao_sim(common::walk_options());
    let ankles = sim.joint_ids(&["LAnklePitch", "RAnklePitch"]).unwrap();
    let metrics = nao_sim::walk::walk(&mut sim, &ankles, 2.0, |t, _, targets| {
        targets.fill(-0.4 + delta * t.min(1.0) as f32);
    });
    assert!(!metrics.fell, "leaning by {delta} rad toppled the robot");
    let s = sim.sensors();
    [0, 1].map(|side| {
        let [x, _, _] = s.centre_of_pressure[side].expect("loaded foot");
        let f = s.fsr[side];
        (x, (f[0] + f[1]) / s.foot_total[side])
    })
}

#[test]
fn leaning_moves_the_centre_of_pressure_and_the_front_sensor_share() {
    let back = lean(-0.08);
    let front = lean(0.08);
    for side in 0..2 {
        println!(
            "foot {side}: CoP x {:.4} -> {:.4} m, front share {:.3} -> {:.3}",
            back[side].0, front[side].0, back[side].1, front[side].1
        );
        let (lo, hi) = if back[side].0 < front[side].0 {
            (back[side], front[side])
        } else {
            (front[side], back[side])
        };
        assert!(hi.0 - lo.0 > 0.01, "the CoP moved only {} m", hi.0 - lo.0);
        assert!(hi.1 > lo.1, "front share did not follow the CoP");
    }
}
