//! The built-in NAO URDF has NAOqi's 24 revolute body joints (no hands or fingers), the
//! documented total mass of 5.305 kg and limits, and reduces to 13 bodies with 12 actuated
//! joints, standing with its soles on the ground.
mod common;

use nao_sim::gait::OpenLoopGait;
use nao_sim::{JointKind, nao};

#[test]
fn the_model_has_the_naoqi_joints_and_the_nao_mass() {
    let model = nao::model().unwrap();
    assert!(
        (model.total_mass() - 5.30535).abs() < 1e-4,
        "{}",
        model.total_mass()
    );
    let revolute: Vec<&str> = model
        .joints
        .iter()
        .filter(|j| j.kind == JointKind::Revolute)
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(revolute.len(), 24);
    for name in OpenLoopGait::JOINTS
        .iter()
        .chain(common::held().iter().map(|(n, _)| n))
    {
        assert!(revolute.contains(name), "{name} missing");
    }
    assert!(
        !revolute
            .iter()
            .any(|n| n.contains("Hand") || n.contains("Finger") || n.contains("Thumb"))
    );
    let knee = model.joint("LKneePitch").unwrap();
    assert_eq!(
        (knee.limits.lower, knee.limits.upper, knee.limits.effort),
        (-0.0923279, 2.11255, 3.023)
    );
    let mimic = model.joint("RHipYawPitch").unwrap().mimic.as_ref().unwrap();
    assert_eq!(mimic.joint, "LHipYawPitch");
    assert_eq!(model.links[model.root].name, "torso");
}

#[test]
fn the_gaits_reduction_gives_thirteen_bodies_and_twelve_driven_joints() {
    let sim = common::nao_sim(common::walk_options());
    assert_eq!(sim.body_count(), 13);
    let mut names: Vec<&str> = sim.joint_names().collect();
    names.sort_unstable();
    let mut walking = OpenLoopGait::JOINTS.to_vec();
    walking.sort_unstable();
    assert_eq!(names, walking);
    assert!(
        (sim.total_mass() - 5.30535).abs() < 1e-3,
        "{}",
        sim.total_mass()
    );
    // Stand pose: the sole planes at z = 0, the torso about 0.317 m up.
    for foot in sim.foot_poses() {
        assert!(
            (foot.translation.z - nao::FOOT_HEIGHT).abs() < 1e-4,
            "{foot:?}"
        );
    }
    assert!((sim.torso_pose().translation.z - 0.317).abs() < 0.002);
    let angles = sim.joint_angles();
    for (name, q) in sim.joint_names().zip(&angles) {
        let (_, stand) = nao::STAND_POSE.iter().find(|(n, _)| n == &name).unwrap();
        assert!((q - stand).abs() < 1e-5, "{name}: {q} vs {stand}");
    }
}
