//! `joint_targets` draws one panel per non-empty joint group, each with its joint names.

mod common;

use std::f64::consts::PI;

use nao_cpg_plots::{JointTargets, Size, joint_targets};

#[test]
fn joint_targets_renders_png_and_svg() {
    let time = common::time(200);
    let series = |name: &str, phase| (name.to_owned(), common::sine(&time, 0.3, phase));
    let targets = JointTargets {
        legs_sagittal: vec![series("LHipPitch", 0.0), series("RHipPitch", PI)],
        legs_coronal: vec![series("LHipRoll", 1.0)],
        arms: vec![series("LShoulderPitch", PI), series("RShoulderPitch", 0.0)],
        time: time.clone(),
    };
    let dir = tempfile::tempdir().unwrap();
    let size = Size {
        width: 700,
        height: 900,
    };
    joint_targets(&targets, dir.path().join("joints.png"), size).unwrap();
    joint_targets(&targets, dir.path().join("joints.svg"), size).unwrap();
    common::assert_png(&dir.path().join("joints.png"), size);
    let names = [
        "LHipPitch",
        "RHipPitch",
        "LHipRoll",
        "LShoulderPitch",
        "RShoulderPitch",
    ];
    let titles = [
        "Legs, sagittal plane",
        "Legs, coronal plane",
        "Arms",
        "target [rad]",
        "time t [s]",
    ];
    common::assert_svg(
        &dir.path().join("joints.svg"),
        size,
        &[names, titles].concat(),
    );

    // An empty group leaves its panel out.
    let legs_only = JointTargets {
        arms: Vec::new(),
        ..targets
    };
    joint_targets(&legs_only, dir.path().join("legs.svg"), size).unwrap();
    let texts = common::svg_texts(&std::fs::read_to_string(dir.path().join("legs.svg")).unwrap());
    assert!(texts.iter().any(|t| t == "Legs, coronal plane") && !texts.iter().any(|t| t == "Arms"));
}
