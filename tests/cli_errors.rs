//! Bad input to the command line is an error on stderr with a non-zero exit
//! status that names the problem, never a panic.

mod common;

fn fails_with(args: &[&str], files: &[(&str, &str)], needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    common::fails(dir.path(), args, needle);
}

#[test]
fn invalid_numbers_are_named() {
    fails_with(&["oscillator", "--kf", "-1", "--csv", "-"], &[], "kf");
    fails_with(&["oscillator", "--kf", "NaN", "--csv", "-"], &[], "kf");
    fails_with(&["oscillator", "--dt", "0", "--csv", "-"], &[], "time step");
    fails_with(
        &["network", "--seconds", "-3", "--csv", "-"],
        &[],
        "--seconds",
    );
    fails_with(&["walk", "--k1", "NaN", "--seconds", "1"], &[], "--k1");
    fails_with(&["walk", "--ki", "NaN", "--seconds", "1"], &[], "--ki");
    fails_with(&["walk", "--gyro", "-0.5", "--seconds", "1"], &[], "--gyro");
    fails_with(
        &["robustness", "--gyro", "2", "--courses", "1"],
        &[],
        "--gyro",
    );
    fails_with(
        &[
            "robustness",
            "--push",
            "1",
            "--push-duration",
            "-2",
            "--courses",
            "1",
        ],
        &[],
        "--push-duration",
    );
    fails_with(
        &[
            "robustness",
            "--k1",
            "inf",
            "--courses",
            "1",
            "--seconds",
            "1",
        ],
        &[],
        "--k1",
    );
    fails_with(
        &["robustness", "--max-height", "0.5", "--courses", "1"],
        &[],
        "--max-height",
    );
    for length in ["NaN", "0.2", "25"] {
        fails_with(
            &["robustness", "--course-length", length, "--courses", "1"],
            &[],
            "--course-length",
        );
    }
    for command in ["walk", "robustness", "evolve"] {
        fails_with(&[command, "--reset-method", "snap"], &[], "--reset-method");
    }
}

/// Counts that would exhaust memory or the machine's threads are refused at once, not tried.
#[test]
fn counts_beyond_a_machine_are_named() {
    let huge = "99999999999";
    for (args, needle) in [
        (&["walk", "--obstacles", huge][..], "invalid --obstacles"),
        (
            &["robustness", "--courses", huge],
            "--courses must be from 1 to 100000",
        ),
        (&["robustness", "--obstacles", huge], "invalid --obstacles"),
        (
            &["robustness", "--courses", "1", "--threads", huge],
            "--threads must be from 1 to 1024",
        ),
        (
            &["evolve", "--population", huge, "--out", "o"],
            "population",
        ),
        (
            &["evolve", "--obstacles", huge, "--out", "o"],
            "invalid --obstacles",
        ),
        (
            &["evolve", "--threads", huge, "--out", "o"],
            "--threads must be from 1",
        ),
    ] {
        fails_with(args, &[], needle);
    }
}

#[test]
fn bad_parameter_files_are_named() {
    fails_with(
        &["network", "--params", "missing.json", "--csv", "-"],
        &[],
        "missing.json",
    );
    fails_with(
        &["network", "--params", "p.json", "--csv", "-"],
        &[("p.json", "{not json")],
        "p.json is not a valid gait file",
    );
    let out_of_bounds = r#"{"kf": 0.9, "GAIN1": 0.5, "GAIN2": 0.2, "GAIN3": 0.1, "GAIN4": 0.1,
        "GAIN5": 0.1, "GAIN6": 0.5, "BIAS1": -0.3, "BIAS2": 0.8, "BIAS3": -0.4, "BIAS4": 1.2}"#;
    fails_with(
        &["network", "--params", "p.json", "--csv", "-"],
        &[("p.json", out_of_bounds)],
        "kf",
    );
}

#[test]
fn an_unwritable_output_is_named() {
    fails_with(
        &["oscillator", "--csv", "no/such/dir/x.csv"],
        &[],
        "no/such/dir/x.csv",
    );
}
