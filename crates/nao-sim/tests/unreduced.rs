//! Without the model reduction every revolute joint is simulated and actuated, the coupled
//! HipYawPitch pair moves as one (RHipYawPitch = LHipYawPitch), and the robot still stands.
mod common;

use nao_sim::SimOptions;

#[test]
fn the_unreduced_nao_couples_hip_yaw_pitch_and_stands() {
    let mut sim = common::nao_sim(SimOptions::default());
    assert_eq!(sim.body_count(), 25);
    assert_eq!(sim.joint_names().count(), 24);
    let z0 = sim.torso_pose().translation.z;
    let metrics = common::run(&mut sim, None, 2.0);
    assert!(!metrics.fell);
    assert!((sim.torso_pose().translation.z - z0).abs() < 0.01);

    let l = sim.joint_index("LHipYawPitch").unwrap();
    let r = sim.joint_index("RHipYawPitch").unwrap();
    sim.set_target(l, -0.2).unwrap();
    while sim.time() < 4.0 {
        sim.step();
        let q = sim.joint_angles();
        assert!(
            (q[l.0] - q[r.0]).abs() < 0.01,
            "t {}: L {} R {}",
            sim.time(),
            q[l.0],
            q[r.0]
        );
    }
    let q = sim.joint_angles();
    println!("LHipYawPitch {} RHipYawPitch {}", q[l.0], q[r.0]);
    assert!(
        (q[l.0] + 0.2).abs() < 0.05,
        "the coupled pair reached {}",
        q[l.0]
    );
    // The head, moved through its own servo, follows its target too.
    let head = sim.joint_index("HeadYaw").unwrap();
    sim.set_target(head, 0.5).unwrap();
    while sim.time() < 5.0 {
        sim.step();
    }
    assert!((sim.joint_angles()[head.0] - 0.5).abs() < 0.02);
}
