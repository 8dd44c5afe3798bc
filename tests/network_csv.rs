//! `nao-cpg network` writes the pacemaker and the 12 joint targets, columns
//! named by NAOqi joint, and honours a parameter file.

mod common;

use common::{Csv, correlation, ok};

const JOINTS: [&str; 12] = [
    "LHipPitch",
    "RHipPitch",
    "LKneePitch",
    "RKneePitch",
    "LAnklePitch",
    "RAnklePitch",
    "LHipRoll",
    "RHipRoll",
    "LAnkleRoll",
    "RAnkleRoll",
    "LShoulderPitch",
    "RShoulderPitch",
];

#[test]
fn writes_every_joint_target_by_name() {
    let dir = tempfile::tempdir().unwrap();
    ok(
        dir.path(),
        &[
            "network",
            "--seconds",
            "12",
            "--dt",
            "0.005",
            "--csv",
            "net.csv",
        ],
    );
    let csv = Csv::read(&dir.path().join("net.csv"));
    let mut expected = vec!["t", "pacemaker"];
    expected.extend(JOINTS);
    assert_eq!(csv.header, expected);
    // Table 4's offsets are the joints' mean angles; the legs and arms move
    // in anti-phase (a strongly negative correlation after the transient).
    let tail = |name: &str| csv.column(name)[800..].to_vec();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!((mean(&tail("LHipPitch")) - -0.60598).abs() < 0.05);
    assert!((mean(&tail("RShoulderPitch")) - 1.4797).abs() < 0.05);
    assert!(correlation(&tail("LHipPitch"), &tail("RHipPitch")) < -0.9);
    assert!(correlation(&tail("LShoulderPitch"), &tail("RShoulderPitch")) < -0.9);
    assert!(correlation(&tail("RShoulderPitch"), &tail("LHipPitch")) > 0.9);
}

#[test]
fn reads_the_genes_from_a_parameter_file() {
    let dir = tempfile::tempdir().unwrap();
    let params = r#"{"params": {"kf": 0.3, "GAIN1": 0.5, "GAIN2": 0.2, "GAIN3": 0.1, "GAIN4": 0.1,
        "GAIN5": 0.1, "GAIN6": 0.5, "BIAS1": -0.3, "BIAS2": 0.8, "BIAS3": -0.4, "BIAS4": 1.2}, "fitness": 3.0}"#;
    std::fs::write(dir.path().join("best.json"), params).unwrap();
    ok(
        dir.path(),
        &[
            "network",
            "--params",
            "best.json",
            "--seconds",
            "8",
            "--dt",
            "0.01",
            "--csv",
            "net.csv",
        ],
    );
    let csv = Csv::read(&dir.path().join("net.csv"));
    let knee = csv.column("LKneePitch")[300..].to_vec();
    let mean = knee.iter().sum::<f64>() / knee.len() as f64;
    assert!((mean - 0.8).abs() < 0.05, "BIAS2 from the file: {mean}");
}
