//! Another biped with the NAO's joint names (a small synthetic URDF of boxes) loads into the
//! same simulation, stands on its own, and its feet carry its weight.
mod common;

use nao_sim::{RobotModel, Simulation};

/// A link: a box of mass `m` and size `x y z` centred at `c` (inertia of a solid box).
fn link(name: &str, m: f64, size: [f64; 3], c: [f64; 3], collide: bool) -> String {
    let [x, y, z] = size;
    let (ixx, iyy, izz) = (
        m / 12.0 * (y * y + z * z),
        m / 12.0 * (x * x + z * z),
        m / 12.0 * (x * x + y * y),
    );
    let origin = format!(r#"<origin xyz="{} {} {}"/>"#, c[0], c[1], c[2]);
    let collision = if collide {
        format!(r#"<collision>{origin}<geometry><box size="{x} {y} {z}"/></geometry></collision>"#)
    } else {
        String::new()
    };
    format!(
        r#"<link name="{name}"><inertial>{origin}<mass value="{m}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>{collision}</link>"#
    )
}

fn joint(name: &str, parent: &str, child: &str, xyz: [f64; 3], axis: &str) -> String {
    format!(
        r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="{} {} {}"/><axis xyz="{axis}"/><limit lower="-2" upper="2" effort="8" velocity="6"/></joint>"#,
        xyz[0], xyz[1], xyz[2]
    )
}

fn biped() -> String {
    let mut parts = vec![link(
        "torso",
        2.0,
        [0.1, 0.14, 0.16],
        [0.0, 0.0, 0.06],
        true,
    )];
    for (s, side, y) in [("L", "l", 0.05), ("R", "r", -0.05)] {
        parts.push(link(
            &format!("{s}hip"),
            0.1,
            [0.03, 0.03, 0.03],
            [0.0; 3],
            false,
        ));
        parts.push(link(
            &format!("{s}thigh"),
            0.4,
            [0.04, 0.04, 0.1],
            [0.0, 0.0, -0.05],
            false,
        ));
        parts.push(link(
            &format!("{s}shin"),
            0.3,
            [0.04, 0.04, 0.1],
            [0.0, 0.0, -0.05],
            false,
        ));
        parts.push(link(
            &format!("{s}ankle"),
            0.1,
            [0.03, 0.03, 0.03],
            [0.0; 3],
            false,
        ));
        parts.push(link(
            &format!("{side}_ankle"),
            0.2,
            [0.16, 0.09, 0.02],
            [0.03, 0.0, -0.035],
            true,
        ));
        parts.push(link(
            &format!("{s}arm"),
            0.2,
            [0.04, 0.04, 0.18],
            [0.0, 0.0, -0.09],
            false,
        ));
        parts.push(joint(
            &format!("{s}HipRoll"),
            "torso",
            &format!("{s}hip"),
            [0.0, y, -0.05],
            "1 0 0",
        ));
        parts.push(joint(
            &format!("{s}HipPitch"),
            &format!("{s}hip"),
            &format!("{s}thigh"),
            [0.0; 3],
            "0 1 0",
        ));
        parts.push(joint(
            &format!("{s}KneePitch"),
            &format!("{s}thigh"),
            &format!("{s}shin"),
            [0.0, 0.0, -0.1],
            "0 1 0",
        ));
        parts.push(joint(
            &format!("{s}AnklePitch"),
            &format!("{s}shin"),
            &format!("{s}ankle"),
            [0.0, 0.0, -0.1],
            "0 1 0",
        ));
        parts.push(joint(
            &format!("{s}AnkleRoll"),
            &format!("{s}ankle"),
            &format!("{side}_ankle"),
            [0.0; 3],
            "1 0 0",
        ));
        parts.push(joint(
            &format!("{s}ShoulderPitch"),
            "torso",
            &format!("{s}arm"),
            [0.0, 2.0 * y, 0.12],
            "0 1 0",
        ));
    }
    format!(
        r#"<?xml version="1.0"?><robot name="box_biped">{}</robot>"#,
        parts.join("\n")
    )
}

#[test]
fn a_synthetic_biped_with_naoqi_joint_names_loads_and_stands() {
    let model = RobotModel::from_str(&biped()).unwrap();
    assert!((model.total_mass() - 4.6).abs() < 1e-4);
    // Its arms hang down: shoulder pitch 0 rather than the NAO's 1.45.
    let mut options = common::walk_options();
    options
        .initial_pose
        .retain(|(n, _)| !n.contains("Shoulder"));
    let mut sim = Simulation::new(&model, options).unwrap();
    assert_eq!(sim.body_count(), 13);
    let z0 = sim.torso_pose().translation.z;
    let metrics = common::run(&mut sim, None, 3.0);
    assert!(!metrics.fell);
    let z = sim.torso_pose().translation.z;
    assert!((z - z0).abs() < 0.01, "{z0} -> {z}");
    let s = sim.sensors();
    let weight = 4.6 * 9.81;
    let load = s.foot_total[0] + s.foot_total[1];
    println!("torso {z0:.4} -> {z:.4} m, feet carry {load:.2} N of {weight:.2} N");
    assert!((load - weight).abs() < 0.05 * weight);
}
