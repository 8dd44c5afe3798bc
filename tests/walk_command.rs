//! `nao-cpg walk` simulates a walk and reports its metrics, as text or as
//! one JSON object with the documented fields; `nao-cpg urdf` prints the
//! model it walks.

mod common;

use common::{nao_cpg, ok};

fn json(dir: &std::path::Path, args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok(dir, args)).expect("one JSON object")
}

#[test]
fn reports_the_documented_metrics_as_json() {
    let dir = tempfile::tempdir().unwrap();
    let v = json(dir.path(), &["walk", "--seconds", "4", "--json"]);
    for key in [
        "distance_m",
        "velocity_mps",
        "lateral_deviation_m",
        "fell",
        "fall_time_s",
        "fitness",
        "phase_resets",
        "swing_clearance_m",
        "swings",
    ] {
        assert!(v.get(key).is_some(), "no {key} in {v}");
    }
    let duration = v["duration_s"].as_f64().unwrap();
    let fell = v["fell"].as_bool().unwrap();
    assert!(fell || (duration - 4.0).abs() < 0.05, "{v}");
    assert_eq!(v["fall_time_s"].is_null(), !fell);
    let (d, vel) = (
        v["distance_m"].as_f64().unwrap(),
        v["velocity_mps"].as_f64().unwrap(),
    );
    assert!(
        (vel - d / duration).abs() < 1e-9,
        "velocity is distance over duration: {v}"
    );
    if fell {
        assert_eq!(v["fitness"].as_f64().unwrap(), 0.0);
    }
}

#[test]
fn open_loop_and_obstacles_change_the_walk() {
    let dir = tempfile::tempdir().unwrap();
    let closed = json(
        dir.path(),
        &[
            "walk",
            "--seconds",
            "3",
            "--json",
            "--closed-loop",
            "--no-stop-on-fall",
        ],
    );
    let open = json(
        dir.path(),
        &[
            "walk",
            "--seconds",
            "3",
            "--json",
            "--open-loop",
            "--no-stop-on-fall",
        ],
    );
    assert_eq!(closed["closed_loop"], true);
    assert_eq!(open["closed_loop"], false);
    assert_eq!(open["phase_resets"], 0);
    let course = json(
        dir.path(),
        &[
            "walk",
            "--seconds",
            "3",
            "--json",
            "--obstacles",
            "4",
            "--seed",
            "2",
        ],
    );
    assert_eq!(course["obstacles"], 4);
    // The same inputs give the same walk.
    let again = json(
        dir.path(),
        &[
            "walk",
            "--seconds",
            "3",
            "--json",
            "--obstacles",
            "4",
            "--seed",
            "2",
        ],
    );
    assert_eq!(course, again);
}

#[test]
fn prints_its_urdf_and_walks_a_urdf_file() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = ok(dir.path(), &["urdf"]);
    assert!(
        urdf.contains("<robot") && urdf.contains("LHipYawPitch") && urdf.contains("RAnkleRoll")
    );
    std::fs::write(dir.path().join("nao.urdf"), &urdf).unwrap();
    let from_file = json(
        dir.path(),
        &["walk", "--seconds", "2", "--json", "--urdf", "nao.urdf"],
    );
    let built_in = json(dir.path(), &["walk", "--seconds", "2", "--json"]);
    assert_eq!(from_file, built_in);
}

#[test]
fn a_stepping_gait_reports_its_swings_and_their_clearance() {
    // Measured over 16 s open loop on flat ground at the default physics: the jump gait swings
    // 48 times, its soles about 9 mm up. (The sliding case is metrics.rs's unit test: the
    // shuffling gaits the 15 ms physics allowed fall within 2 s now.)
    let dir = tempfile::tempdir().unwrap();
    let m = common::json_with_gait(
        dir.path(),
        "walk",
        "gaits/jump-gait.json",
        &["--open-loop", "--flat"],
    );
    println!("{m}");
    assert_eq!(m["fell"], false, "{m}");
    let (clearance, swings) = (
        m["swing_clearance_m"].as_f64().unwrap(),
        m["swings"].as_u64().unwrap(),
    );
    assert!(
        swings >= 32 && (0.006..0.02).contains(&clearance),
        "{swings} swings, {clearance} m"
    );
}

#[test]
fn each_feedback_can_be_switched_off() {
    let dir = tempfile::tempdir().unwrap();
    let walk = |extra: &[&str]| {
        let mut args = vec![
            "walk",
            "--preset",
            "table4",
            "--seconds",
            "3",
            "--no-stop-on-fall",
            "--json",
        ];
        args.extend(extra);
        let mut v = json(dir.path(), &args);
        v.as_object_mut().unwrap().remove("closed_loop");
        v
    };
    let open = walk(&["--open-loop"]);
    let neither = walk(&["--no-phase-reset", "--no-pose-control"]);
    assert_eq!(
        neither, open,
        "closed loop without both feedbacks is open loop"
    );
    let reset_only = walk(&["--no-pose-control"]);
    let pose_only = walk(&["--no-phase-reset"]);
    let both = walk(&[]);
    // Pose control acts on Table 4's walk from the start: with it the walk differs.
    assert_ne!(pose_only, open);
    assert_eq!(pose_only["phase_resets"], 0);
    assert_ne!(both, reset_only);
    // Against the gait's own mean pitch, pose control waits for its window.
    assert_ne!(walk(&["--pose-reference", "1"]), both);
}

#[test]
fn bad_walk_input_is_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.urdf"),
        "<robot name='x'><link name='a'/><joint",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("course.json"),
        r#"{"obstacles": [{"shape": "hexagon", "x": 1.0, "height": 0.01}]}"#,
    )
    .unwrap();
    for (args, needle) in [
        (vec!["walk", "--urdf", "bad.urdf"], "bad.urdf"),
        (vec!["walk", "--terrain", "course.json"], "course.json"),
        (vec!["walk", "--terrain", "missing.json"], "missing.json"),
        (vec!["walk", "--seconds", "-1"], "seconds"),
        (vec!["walk", "--pose-reference", "-1"], "pose_reference_s"),
    ] {
        common::fails(dir.path(), &args, needle);
    }
}

#[test]
fn walk_with_no_options_is_the_best_gait_walking_and_table_4_says_what_it_does() {
    let dir = tempfile::tempdir().unwrap();
    let out = nao_cpg(dir.path(), &["walk"]);
    assert!(out.status.success());
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(
        stderr.contains("preset best") && stderr.contains("seed-3-gait"),
        "{stderr}"
    );
    assert!(
        stdout.contains("did not fall") && stdout.contains("in 16.00 s"),
        "{stdout}"
    );
    // The preset is the gait file with its replay: the same walk as --params.
    let preset = json(dir.path(), &["walk", "--json"]);
    let file = json(
        dir.path(),
        &[
            "walk",
            "--params",
            common::repo_root()
                .join("gaits/seed-3-gait.json")
                .to_str()
                .unwrap(),
            "--json",
        ],
    );
    assert_eq!(preset, file);
    assert!(preset["distance_m"].as_f64().unwrap() > 1.6, "{preset}");
    // Table 4 with the paper's feedback falls here, when its description says.
    let out = nao_cpg(dir.path(), &["walk", "--preset", "table4", "--json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let fall = v["fall_time_s"].as_f64().unwrap();
    assert!(
        stderr.contains(&format!("it falls at {fall:.1} s")),
        "{stderr} / {v}"
    );
    assert_eq!(v["closed_loop"], true);
}

#[test]
fn print_spec_shows_the_walk_and_the_options_override_it() {
    let dir = tempfile::tempdir().unwrap();
    let best = json(dir.path(), &["walk", "--print-spec"]);
    assert_eq!(best["version"], 1);
    let fb = &best["walk"]["feedback"];
    assert_eq!(
        (&fb["phase_reset"], &fb["pose_control"], &fb["gyro"]),
        (&false.into(), &false.into(), &0.0.into())
    );
    // The default contact is rigid MuJoCo's: 160 Hz, critically damped.
    let physics = &best["walk"]["physics"];
    assert_eq!(
        (
            &physics["contact_frequency_hz"],
            &physics["contact_damping_ratio"]
        ),
        (&160.0.into(), &1.0.into())
    );
    // A gait that replays with gyro feedback.
    let gyro_gait = common::repo_root().join("gaits/gyro-gait.json");
    let gyro_gait = gyro_gait.to_str().unwrap();
    let spec = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["walk", "--params", gyro_gait, "--print-spec"];
        args.extend(extra);
        json(dir.path(), &args)
    };
    assert!(spec(&[])["walk"]["feedback"]["gyro"].as_f64().unwrap() > 0.05);
    let changed = spec(&[
        "--seconds",
        "4",
        "--gyro",
        "0",
        "--obstacles",
        "3",
        "--seed",
        "7",
    ]);
    assert_eq!(changed["walk"]["seconds"], 4.0);
    assert_eq!(changed["walk"]["feedback"]["gyro"], 0.0);
    assert_eq!(changed["walk"]["ground"]["kind"], "random");
    assert_eq!(changed["walk"]["ground"]["seed"], 7);
    assert_eq!(spec(&["--open-loop"])["walk"]["feedback"]["gyro"], 0.0);
    // --closed-loop adds the paper's feedback to the gait's own (its gyro kept).
    let closed = spec(&["--closed-loop", "--no-pose-control"]);
    let fb = &closed["walk"]["feedback"];
    assert_eq!(
        (&fb["phase_reset"], &fb["pose_control"]),
        (&true.into(), &false.into())
    );
    assert!(fb["gyro"].as_f64().unwrap() > 0.05);
}
