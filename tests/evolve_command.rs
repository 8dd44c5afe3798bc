//! `nao-cpg evolve` writes its outputs, is reproducible at any thread count,
//! and a run killed with SIGKILL and resumed ends as the uninterrupted run.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{nao_cpg, ok};

const SMALL: [&str; 10] = [
    "--population",
    "16",
    "--generations",
    "12",
    "--seconds",
    "5",
    "--epsilon",
    "0",
    "--seed",
    "11",
];

/// A tiny closed-loop run: enough to write a best gait and a checkpoint.
const TINY_CLOSED_LOOP: [&str; 9] = [
    "--closed-loop",
    "--population",
    "6",
    "--generations",
    "2",
    "--seconds",
    "4",
    "--seed",
    "3",
];

fn evolve(dir: &Path, out: &str, threads: &str) {
    let mut args = vec!["evolve", "--quiet", "--out", out, "--threads", threads];
    args.extend(SMALL);
    ok(dir, &args);
}

/// The result of a run: best.json without timing, the history without seconds.
fn result(dir: &Path) -> (serde_json::Value, Vec<String>) {
    let best: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("best.json")).unwrap()).unwrap();
    let history = std::fs::read_to_string(dir.join("history.csv"))
        .unwrap()
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_owned())
        .collect();
    (best, history)
}

#[test]
fn writes_best_history_plot_and_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    evolve(dir.path(), "run", "2");
    let run = dir.path().join("run");
    for f in [
        "best.json",
        "history.csv",
        "fitness.png",
        "fitness.svg",
        "checkpoint.json",
    ] {
        assert!(run.join(f).is_file(), "{f}");
    }
    let (best, history) = result(&run);
    assert_eq!(history.len(), 13, "a header and 12 generations");
    assert!(best["metrics"]["velocity_mps"].is_number());
    // best.json replays with `walk --params`.
    let walked = ok(
        dir.path(),
        &[
            "walk",
            "--params",
            "run/best.json",
            "--open-loop",
            "--seconds",
            "5",
            "--json",
        ],
    );
    let walked: serde_json::Value = serde_json::from_str(&walked).unwrap();
    assert_eq!(
        walked["fitness"], best["fitness"],
        "the replay scores what the GA scored"
    );
    let png = std::fs::read(run.join("fitness.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn a_closed_loop_run_says_so_and_its_best_replays_closed_loop() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["evolve", "--quiet", "--out", "closed", "--closed-loop"];
    args.extend([
        "--population",
        "10",
        "--generations",
        "3",
        "--seconds",
        "4",
        "--seed",
        "5",
    ]);
    ok(dir.path(), &args);
    let best: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("closed/best.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(best["spec"]["walk"]["feedback"]["phase_reset"], true);
    assert_eq!(best["spec"]["walk"]["feedback"]["pose_control"], true);
    let walked = ok(
        dir.path(),
        &[
            "walk",
            "--params",
            "closed/best.json",
            "--seconds",
            "4",
            "--json",
        ],
    );
    let walked: serde_json::Value = serde_json::from_str(&walked).unwrap();
    assert_eq!(walked["fitness"], best["fitness"]);
    // A resumed run keeps evaluating closed loop.
    let resumed = nao_cpg(
        dir.path(),
        &["evolve", "--resume", "closed", "--closed-loop"],
    );
    assert!(
        !resumed.status.success(),
        "--resume with --closed-loop must be refused"
    );
}

#[test]
fn an_obstacle_course_run_evaluates_on_its_courses_and_records_them() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "evolve",
        "--quiet",
        "--out",
        "course",
        "--obstacles",
        "3",
        "--course-seed",
        "9",
        "--courses",
        "2",
        "--max-height",
        "0.006",
        "--course-length",
        "0.7",
        "--population",
        "8",
        "--generations",
        "2",
        "--seconds",
        "3",
        "--epsilon",
        "0",
    ];
    ok(dir.path(), &args);
    let read = |f: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("course").join(f)).unwrap())
            .unwrap()
    };
    let best = read("best.json");
    let settings = read("evolve.json");
    let recipe = &settings["search"]["courses"];
    assert_eq!(
        (&recipe["course"]["obstacles"], &recipe["count"]),
        (&3.into(), &2.into())
    );
    assert_eq!(best["spec"], settings, "best.json carries the run's spec");
    assert_eq!(best["courses"].as_array().unwrap().len(), 2);
    // Seeds 9 and 10, three obstacles each, none taller than --max-height,
    // their centres from 0.2 m to --course-length.
    assert_eq!(recipe["course"]["length_m"], 0.7);
    let recipe: nao_walk::spec::RandomCourse =
        serde_json::from_value(recipe["course"].clone()).unwrap();
    let courses: Vec<serde_json::Value> = (0..2)
        .map(|i| serde_json::to_value(recipe.course(i).unwrap()).unwrap())
        .collect();
    for course in &courses {
        let obstacles = course["obstacles"].as_array().unwrap();
        assert_eq!(obstacles.len(), 3, "{course}");
        assert!(
            obstacles.iter().all(|o| {
                let x = o["x"].as_f64().unwrap();
                o["height"].as_f64().unwrap() <= 0.006 && (0.2..=0.7).contains(&x)
            }),
            "{course}"
        );
    }
    assert_ne!(courses[0], courses[1]);
    // The fitness is the mean of eq. 6 over the two courses: the best walked
    // again on each (walk --terrain) gives it back.
    let mut sum = 0.0;
    for (i, course) in courses.iter().enumerate() {
        let file = format!("course{i}.json");
        std::fs::write(dir.path().join(&file), course.to_string()).unwrap();
        let walked: serde_json::Value = serde_json::from_str(&ok(
            dir.path(),
            &[
                "walk",
                "--params",
                "course/best.json",
                "--terrain",
                &file,
                "--open-loop",
                "--seconds",
                "3",
                "--json",
            ],
        ))
        .unwrap();
        sum += walked["fitness"].as_f64().unwrap();
    }
    assert_eq!(best["fitness"].as_f64().unwrap(), sum / 2.0);
}

/// Reads `dir/file` as JSON.
fn json_file(dir: &Path, file: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap()
}

#[test]
fn a_run_started_from_a_gait_keeps_its_score_under_the_clearance_target() {
    let dir = tempfile::tempdir().unwrap();
    let gait = common::repo_root().join("gaits/jump-gait.json");
    let gait = gait.to_str().unwrap();
    let short = ["--seconds", "4", "--open-loop", "--flat", "--json"];
    let walked: serde_json::Value = serde_json::from_str(&ok(
        dir.path(),
        &[&["walk", "--params", gait][..], &short].concat(),
    ))
    .unwrap();
    // The gait's score under a 10 mm target: eq. 6 times min(1, c/10 mm) min(1, n/4 s).
    let f = |k: &str| walked[k].as_f64().unwrap();
    let expected =
        f("fitness") * (f("swing_clearance_m") / 0.01).min(1.0) * (f("swings") / 4.0).min(1.0);
    assert!(
        expected > 0.0,
        "the gait must score for the check to mean anything: {walked}"
    );
    assert!(
        expected < f("fitness"),
        "the target must cost this gait something (its soles rise less than 10 mm): {walked}"
    );
    let args = [
        "evolve",
        "--quiet",
        "--out",
        "seeded",
        "--init",
        gait,
        "--clearance",
        "0.01",
        "--population",
        "4",
        "--generations",
        "2",
        "--seconds",
        "4",
        "--epsilon",
        "0",
    ];
    ok(dir.path(), &args);
    let run = dir.path().join("seeded");
    assert_eq!(
        json_file(&run, "evolve.json")["search"]["fitness"]["clearance_m"],
        0.01
    );
    let best = json_file(&run, "best.json");
    assert_eq!(best["spec"]["search"]["fitness"]["clearance_m"], 0.01);
    assert!(best["metrics"]["swing_clearance_m"].is_number(), "{best}");
    let history = std::fs::read_to_string(run.join("history.csv")).unwrap();
    let first_best: f64 = history
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (first_best - expected).abs() < 1e-9 || first_best > expected,
        "generation 0 holds the gait given, scored {expected}; its best is {first_best}"
    );
}

#[test]
fn a_closed_loop_run_keeps_its_feedback_settings_and_its_best_replays_with_them() {
    let dir = tempfile::tempdir().unwrap();
    let feedback = [
        "--no-pose-control",
        "--k1",
        "2",
        "--ki",
        "1",
        "--pose-reference",
        "1",
        "--reset-method",
        "jump",
        "--gyro",
        "0.25",
    ];
    let mut args = vec!["evolve", "--quiet", "--out", "fb"];
    args.extend(TINY_CLOSED_LOOP);
    args.extend(feedback);
    ok(dir.path(), &args);
    let run = dir.path().join("fb");
    let settings = json_file(&run, "evolve.json");
    assert_eq!(
        settings["walk"]["feedback"],
        serde_json::json!({"phase_reset": true, "pose_control": false, "k1": 2.0, "ki": 1.0, "gyro": 0.25, "pose_reference_s": 1.0, "pitch_filter_s": 0.5, "reset_method": "jump"})
    );
    let best = json_file(&run, "best.json");
    assert_eq!(
        best["spec"]["walk"]["feedback"],
        settings["walk"]["feedback"]
    );
    let mut walk = vec![
        "walk",
        "--params",
        "fb/best.json",
        "--seconds",
        "4",
        "--json",
    ];
    walk.extend(feedback);
    let walked: serde_json::Value = serde_json::from_str(&ok(dir.path(), &walk)).unwrap();
    assert_eq!(walked["fitness"], best["fitness"]);
}

#[test]
fn a_spec_with_defaults_left_out_resumes_as_the_same_run() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["evolve", "--quiet", "--out", "old", "--no-pose-control"];
    args.extend(TINY_CLOSED_LOOP);
    ok(dir.path(), &args);
    let run = dir.path().join("old");
    // The checkpoint names the canonical form, every default written out: a spec that leaves
    // some out is the same problem.
    let mut settings = json_file(&run, "evolve.json");
    assert_eq!(settings["walk"]["feedback"]["reset_method"], "hold");
    assert_eq!(settings["walk"]["feedback"]["ki"], 0.0);
    assert_eq!(settings["walk"]["feedback"]["gyro"], 0.0);
    let feedback = settings["walk"]["feedback"].as_object_mut().unwrap();
    feedback.remove("reset_method");
    feedback.remove("ki");
    feedback.remove("gyro");
    std::fs::write(run.join("evolve.json"), settings.to_string()).unwrap();
    let best = json_file(&run, "best.json");
    // The method is the run's: a flag cannot change it on resume.
    let changed = nao_cpg(
        dir.path(),
        &["evolve", "--resume", "old", "--reset-method", "jump"],
    );
    assert!(
        !changed.status.success(),
        "--resume with --reset-method must be refused"
    );
    // So is the GA's: the checkpoint holds its settings.
    for flag in [
        ["--elites", "2"],
        ["--mutation", "gaussian"],
        ["--window", "5"],
        ["--keep-pushes", "6"],
        ["--keep-by", "falls"],
        ["--select-by", "kept"],
        ["--keep-fine-dt", "0.001"],
    ] {
        let mut args = vec!["evolve", "--resume", "old"];
        args.extend(flag);
        let changed = nao_cpg(dir.path(), &args);
        assert!(
            !changed.status.success(),
            "--resume with {flag:?} must be refused"
        );
        let stderr = String::from_utf8_lossy(&changed.stderr);
        assert!(stderr.contains(flag[0]), "{stderr}");
    }
    // Resuming matches the checkpoint's problem (or it would be refused)
    // and evaluates as before.
    ok(dir.path(), &["evolve", "--quiet", "--resume", "old"]);
    let resumed = json_file(&run, "best.json");
    assert_eq!(resumed["fitness"], best["fitness"]);
    assert_eq!(resumed["spec"]["walk"]["feedback"]["reset_method"], "hold");
}

#[test]
fn one_and_two_threads_give_the_same_run() {
    let dir = tempfile::tempdir().unwrap();
    evolve(dir.path(), "one", "1");
    evolve(dir.path(), "two", "2");
    assert_eq!(
        result(&dir.path().join("one")),
        result(&dir.path().join("two"))
    );
}

#[test]
fn a_run_killed_with_sigkill_and_resumed_ends_as_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    evolve(dir.path(), "whole", "2");

    let mut args = vec!["evolve", "--quiet", "--out", "killed", "--threads", "2"];
    args.extend(SMALL);
    let mut child = Command::new(env!("CARGO_BIN_EXE_nao-cpg"))
        .args(common::paper_unless_named(&args))
        .current_dir(dir.path())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let checkpoint = dir.path().join("killed/checkpoint.json");
    let started = Instant::now();
    let killed_at = loop {
        let generation = std::fs::read_to_string(&checkpoint)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v["generation"].as_u64());
        if let Some(g) = generation.filter(|&g| g >= 2) {
            child.kill().unwrap(); // SIGKILL
            break g;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be killed"
        );
        assert!(started.elapsed() < Duration::from_secs(300));
        std::thread::sleep(Duration::from_millis(2));
    };
    child.wait().unwrap();
    assert!(
        killed_at < 11,
        "killed mid-run, after generation {killed_at}"
    );
    ok(
        dir.path(),
        &["evolve", "--quiet", "--resume", "killed", "--threads", "2"],
    );
    assert_eq!(
        result(&dir.path().join("killed")),
        result(&dir.path().join("whole"))
    );
}

#[test]
fn bad_evolve_input_is_named_and_keeps_finished_work() {
    let dir = tempfile::tempdir().unwrap();
    for (args, needle) in [
        (
            vec!["evolve", "--population", "1", "--out", "p1"],
            "at least 2",
        ),
        (
            vec!["evolve", "--mutation-probability", "1.5", "--out", "p2"],
            "mutation probability",
        ),
        (
            vec!["evolve", "--crossover-probability", "-0.2", "--out", "p3"],
            "crossover probability",
        ),
        (
            vec!["evolve", "--out", "/proc/nao-cpg-cannot-write"],
            "/proc/nao-cpg-cannot-write",
        ),
        (vec!["evolve", "--resume", "nothing-here"], "nothing-here"),
        (
            vec!["evolve", "--perturbed-runs", "0", "--out", "k0"],
            "--perturbed-runs",
        ),
        (
            vec!["evolve", "--robust", "median", "--out", "k1"],
            "--robust",
        ),
        (
            vec!["evolve", "--keep-pushes", "51", "--out", "k2"],
            "--keep-pushes",
        ),
        (
            vec!["evolve", "--keep-by", "falls", "--out", "k3"],
            "--keep-by",
        ),
        (
            vec!["evolve", "--select-by", "kept", "--out", "k4"],
            "--select-by",
        ),
        (
            vec!["evolve", "--keep-fine-dt", "0.001", "--out", "k5"],
            "--keep-fine-dt",
        ),
        (
            vec![
                "evolve",
                "--keep-pushes",
                "2",
                "--keep-by",
                "steps",
                "--keep-fine-dt",
                "0.003",
                "--out",
                "k6",
            ],
            "not finer than the walk's step",
        ),
        (
            vec![
                "evolve",
                "--population",
                "6",
                "--elites",
                "6",
                "--out",
                "e6",
            ],
            "invalid --elites",
        ),
        (
            vec![
                "evolve",
                "--obstacles",
                "2",
                "--courses",
                "0",
                "--out",
                "c0",
            ],
            "--courses",
        ),
        (
            vec![
                "evolve",
                "--obstacles",
                "2",
                "--max-height",
                "NaN",
                "--out",
                "h1",
            ],
            "--max-height",
        ),
        (
            vec![
                "evolve",
                "--obstacles",
                "2",
                "--max-height",
                "0.001",
                "--out",
                "h2",
            ],
            "--max-height",
        ),
        (
            vec!["evolve", "--courses", "3", "--out", "c1"],
            "--obstacles",
        ),
        (
            vec!["evolve", "--clearance", "NaN", "--out", "k1"],
            "--clearance",
        ),
        (vec!["evolve", "--gamma", "NaN", "--out", "g1"], "--gamma"),
        (
            vec![
                "evolve",
                "--obstacles",
                "2",
                "--course-length",
                "0.1",
                "--out",
                "l1",
            ],
            "--course-length",
        ),
        (vec!["evolve", "--gamma", "-1", "--out", "g2"], "--gamma"),
        (
            vec!["evolve", "--friction-spread", "0.9", "--out", "f1"],
            "--friction-spread",
        ),
        (
            vec!["evolve", "--friction-spread", "NaN", "--out", "f2"],
            "--friction-spread",
        ),
        (
            vec!["evolve", "--slip-penalty", "1.5", "--out", "s1"],
            "--slip-penalty",
        ),
        (
            vec!["evolve", "--credit", "feet", "--out", "c1"],
            "--credit",
        ),
        (
            vec!["evolve", "--clearance", "-0.01", "--out", "k2"],
            "--clearance",
        ),
        (
            vec!["evolve", "--init", "no-such-gait.json", "--out", "i1"],
            "no-such-gait.json",
        ),
        (
            vec!["evolve", "--closed-loop", "--k1", "NaN", "--out", "i2"],
            "--k1",
        ),
        (
            vec!["evolve", "--closed-loop", "--ki", "inf", "--out", "i3"],
            "--ki",
        ),
        (
            vec!["evolve", "--closed-loop", "--gyro", "NaN", "--out", "i4"],
            "--gyro",
        ),
        (
            vec![
                "evolve",
                "--obstacles",
                "2",
                "--traverse-bonus",
                "-1",
                "--out",
                "t1",
            ],
            "--traverse-bonus",
        ),
    ] {
        common::fails(dir.path(), &args, needle);
    }
    // A corrupt checkpoint is refused, and the files beside it are left alone.
    evolve(dir.path(), "done", "2");
    let done = dir.path().join("done");
    let best = std::fs::read_to_string(done.join("best.json")).unwrap();
    let cp = std::fs::read_to_string(done.join("checkpoint.json")).unwrap();
    std::fs::write(done.join("checkpoint.json"), &cp[..cp.len() / 3]).unwrap();
    let out = nao_cpg(dir.path(), &["evolve", "--resume", "done"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("corrupt"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(done.join("best.json")).unwrap(),
        best
    );
    // A checkpoint of another problem (another body) is refused.
    std::fs::write(done.join("checkpoint.json"), &cp).unwrap();
    let other = ok(dir.path(), &["urdf"]).replacen("effort=\"", "effort=\"1", 1);
    std::fs::write(dir.path().join("other.urdf"), other).unwrap();
    let out = nao_cpg(
        dir.path(),
        &["evolve", "--resume", "done", "--urdf", "other.urdf"],
    );
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("another run"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `nao-cpg evolve ARGS` with the interpreter `python` (NAO_CPG_PYTHON) in `dir`.
fn evolve_with_python(dir: &Path, python: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_nao-cpg"))
        .arg("evolve")
        .args(args)
        .current_dir(dir)
        .env("NAO_CPG_PYTHON", python)
        .output()
        .expect("the nao-cpg binary runs")
}

#[test]
fn a_search_checked_in_mujoco_is_handed_to_the_python_search_as_typed() {
    // A stand-in interpreter: answers the probe with $FAKE_VERSION, and records what it was
    // asked to run in `asked`, exiting 3.
    let dir = tempfile::tempdir().unwrap();
    let python = dir.path().join("python");
    std::fs::write(
        &python,
        "#!/bin/sh\nif [ \"$1\" = -c ]; then printf %s \"$FAKE_VERSION\"; exit 0; fi\n\
         printf '%s\\n' \"$@\" > asked; exit 3\n",
    )
    .unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&python, std::fs::Permissions::from_mode(0o755)).unwrap();
    let version = env!("CARGO_PKG_VERSION");
    // The options it was handed, after the command exited as the stand-in did.
    let handed = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_nao-cpg"))
            .arg("evolve")
            .args(args)
            .current_dir(dir.path())
            .env("NAO_CPG_PYTHON", &python)
            .env("FAKE_VERSION", version)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(3), "{args:?}: {out:?}");
        let asked = std::fs::read_to_string(dir.path().join("asked")).unwrap();
        asked.lines().map(str::to_owned).collect::<Vec<_>>()
    };
    let module = ["-m", "nao_cpg.evolve"];
    // Python's exit status is the command's; the options go over unchanged: the check's, a
    // preset that checks in MuJoCo (named, or the default), which the module expands alike.
    for typed in [
        &[
            "--transfer-kept",
            "--transfer-runs",
            "7",
            "--keep-pushes",
            "6",
            "--seed",
            "4",
            "--out",
            "run",
        ][..],
        &["--preset", "walks", "--seed", "4", "--out", "run"],
        &["--seed", "4", "--out", "run"],
    ] {
        let expected: Vec<&str> = module.iter().chain(typed).copied().collect();
        assert_eq!(handed(typed), expected);
        assert!(
            !dir.path().join("run").exists(),
            "the command wrote the run itself"
        );
    }

    // A run begun with the check resumes with it.
    let cp = r#"{"generation": 3}"#;
    let done = dir.path().join("done");
    std::fs::create_dir(&done).unwrap();
    std::fs::write(done.join("checkpoint.json"), cp).unwrap();
    std::fs::write(done.join("transfer.json"), r#"{"best": 0, "kept": true}"#).unwrap();
    assert_eq!(
        handed(&["--resume", "done", "--threads", "2"]),
        ["-m", "nao_cpg.evolve", "--resume", "done", "--threads", "2"]
    );
    assert_eq!(
        std::fs::read_to_string(done.join("checkpoint.json")).unwrap(),
        cp
    );

    // What cannot run it is named: a package of another version, no interpreter, --live.
    std::fs::remove_file(dir.path().join("asked")).unwrap();
    let typed = ["--transfer-kept", "--keep-pushes", "6", "--out", "run"];
    let out = evolve_with_python(dir.path(), &python, &typed);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("its nao_cpg is , this command {version}")),
        "{stderr}"
    );
    let out = evolve_with_python(dir.path(), &dir.path().join("missing"), &typed);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("missing: cannot run it") && stderr.contains("NAO_CPG_PYTHON"),
        "{stderr}"
    );
    for live in [
        &["--resume", "done", "--live"][..],
        &["--transfer-kept", "--live"],
    ] {
        let out = evolve_with_python(dir.path(), &python, live);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("cannot stream --live"), "{stderr}");
    }
    // A spec is printed here, and says that the check is not part of it.
    let out = evolve_with_python(dir.path(), &python, &["--transfer-kept", "--print-spec"]);
    assert!(out.status.success(), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("its MuJoCo check is not part"));
    assert!(!dir.path().join("asked").exists(), "Python was run");
}

#[test]
fn a_traversed_course_adds_the_traverse_bonus() {
    // Courses without obstacles end at x = 0: a walk that stands traverses
    // them, so the jump gait, put into the first generation, scores eq. 6
    // plus the bonus on each of the two.
    let dir = tempfile::tempdir().unwrap();
    let walked = common::json_with_gait(
        dir.path(),
        "walk",
        "gaits/jump-gait.json",
        &["--open-loop", "--seconds", "3", "--flat"],
    );
    assert_eq!(walked["fell"], false);
    let gait = common::repo_root().join("gaits/jump-gait.json");
    let gait = gait.to_str().unwrap();
    let eq_6 = walked["fitness"].as_f64().unwrap();
    let args = [
        "evolve",
        "--quiet",
        "--out",
        "bonus",
        "--init",
        gait,
        "--obstacles",
        "0",
        "--courses",
        "2",
        "--traverse-bonus",
        "5",
        "--population",
        "4",
        "--generations",
        "1",
        "--seconds",
        "3",
        "--epsilon",
        "0",
    ];
    ok(dir.path(), &args);
    let run = dir.path().join("bonus");
    assert_eq!(
        json_file(&run, "evolve.json")["search"]["fitness"]["traverse_bonus"],
        5.0
    );
    let best = json_file(&run, "best.json");
    assert_eq!(best["spec"]["search"]["fitness"]["traverse_bonus"], 5.0);
    let best_fitness = best["fitness"].as_f64().unwrap();
    assert!(
        (best_fitness - (eq_6 + 5.0)).abs() < 1e-9 || best_fitness > eq_6 + 5.0,
        "{best_fitness} against eq. 6 {eq_6} + 5"
    );
}

#[test]
fn a_perturbed_run_keeps_its_runs_and_their_combination() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "evolve",
        "--quiet",
        "--out",
        "robust",
        "--perturbed-runs",
        "3",
        "--robust",
        "worst",
        "--friction-spread",
        "0.2",
        "--slip-penalty",
        "0.5",
        "--credit",
        "steps",
        "--population",
        "4",
        "--generations",
        "1",
        "--seconds",
        "2",
        "--epsilon",
        "0",
    ];
    ok(dir.path(), &args);
    let run = dir.path().join("robust");
    let settings = json_file(&run, "evolve.json");
    assert_eq!(settings["search"]["fitness"]["perturbed_runs"], 3);
    assert_eq!(settings["search"]["fitness"]["robust"], "worst");
    assert_eq!(settings["search"]["fitness"]["friction_spread"], 0.2);
    assert_eq!(settings["search"]["fitness"]["slip_penalty"], 0.5);
    assert_eq!(settings["search"]["fitness"]["credit"], "steps");
    let best = json_file(&run, "best.json");
    assert_eq!(best["spec"], settings);
    assert!(best["fitness"].as_f64().unwrap() >= 0.0);
}

/// The line `evolve` ends with replays the gait as it was evaluated: the metrics it printed,
/// digit for digit, and best.json's exactly; open loop on flat ground as the paper's search,
/// and closed loop with gyro feedback on an obstacle course.
#[test]
fn the_replay_line_gives_back_what_evolve_printed() {
    let dir = tempfile::tempdir().unwrap();
    let searches: [&[&str]; 2] = [
        &[
            "--population",
            "6",
            "--generations",
            "2",
            "--seconds",
            "3",
            "--seed",
            "2",
        ],
        &[
            "--population",
            "6",
            "--generations",
            "2",
            "--seconds",
            "3",
            "--seed",
            "4",
            "--closed-loop",
            "--gyro",
            "0.06",
            "--no-pose-control",
            "--obstacles",
            "2",
        ],
    ];
    for (i, search) in searches.iter().enumerate() {
        let out = format!("replay{i}");
        let mut args = vec!["evolve", "--quiet", "--out", &out];
        args.extend_from_slice(search);
        let printed = ok(dir.path(), &args);
        let replay = printed
            .lines()
            .find_map(|l| l.strip_prefix("replay: "))
            .unwrap_or_else(|| panic!("no replay line in {printed}"));
        let words: Vec<&str> = replay.split_whitespace().collect();
        assert_eq!(words[..2], ["nao-cpg", "walk"], "{replay}");
        let walked = ok(dir.path(), &words[1..]);
        // evolve: "best fitness F (generation g): V m/s, lateral deviation D m, ..."
        let summary = printed
            .lines()
            .find(|l| l.starts_with("best fitness"))
            .unwrap();
        let (fitness, rest) = summary["best fitness ".len()..].split_once(' ').unwrap();
        let velocity = rest.split(": ").nth(1).unwrap().split(' ').next().unwrap();
        let deviation = rest
            .split("lateral deviation ")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap();
        assert!(
            walked.contains(&format!(
                ": {velocity} m/s, lateral deviation {deviation} m"
            )),
            "{summary}\n{walked}"
        );
        assert!(
            walked.contains(&format!("fitness {fitness} (")),
            "{summary}\n{walked}"
        );

        let mut json = words[1..].to_vec();
        json.push("--json");
        let walked: serde_json::Value = serde_json::from_str(&ok(dir.path(), &json)).unwrap();
        let best = json_file(&dir.path().join(&out), "best.json");
        for key in [
            "distance_m",
            "velocity_mps",
            "lateral_deviation_m",
            "fell",
            "swings",
        ] {
            assert_eq!(walked[key], best["metrics"][key], "{key}, search {i}");
        }
        assert_eq!(walked["fitness"], best["fitness"], "search {i}");
        assert_eq!(walked["closed_loop"], i == 1);
        assert_eq!(walked["obstacles"], if i == 1 { 2 } else { 0 });
    }
}

#[test]
fn a_spec_file_runs_the_search_its_flags_describe() {
    let dir = tempfile::tempdir().unwrap();
    let flags = [
        "--population",
        "6",
        "--generations",
        "2",
        "--seconds",
        "3",
        "--seed",
        "8",
        "--closed-loop",
        "--no-pose-control",
        "--gyro",
        "0.06",
        "--mutation",
        "gaussian",
        "--elites",
        "2",
        "--keep-pushes",
        "2",
        "--keep-by",
        "falls",
        "--select-by",
        "kept",
    ];
    let mut print = vec!["evolve"];
    print.extend(flags);
    print.push("--print-spec");
    std::fs::write(dir.path().join("spec.json"), ok(dir.path(), &print)).unwrap();
    let mut by_flags = vec!["evolve", "--quiet", "--out", "flags"];
    by_flags.extend(flags);
    ok(dir.path(), &by_flags);
    ok(
        dir.path(),
        &["evolve", "--quiet", "--out", "spec", "--spec", "spec.json"],
    );
    let (a, b) = (
        json_file(&dir.path().join("flags"), "best.json"),
        json_file(&dir.path().join("spec"), "best.json"),
    );
    assert_eq!(a["params"], b["params"]);
    assert_eq!(a["fitness"], b["fitness"]);
    assert_eq!(a["spec"], b["spec"]);
    assert_eq!(a["spec"]["search"]["ga"]["mutation"]["kind"], "gaussian");
    assert_eq!(a["spec"]["search"]["ga"]["elites"], 2);
    assert_eq!(a["spec"]["search"]["fitness"]["keep_pushes"], 2);
    assert_eq!(a["spec"]["search"]["fitness"]["keep_by"], "falls");
    assert_eq!(a["spec"]["search"]["ga"]["select_by"], "kept");
    // A gait file is a spec too: its search again, to the same bits.
    ok(
        dir.path(),
        &[
            "evolve",
            "--quiet",
            "--out",
            "again",
            "--spec",
            "spec/best.json",
        ],
    );
    assert_eq!(
        json_file(&dir.path().join("again"), "best.json")["params"],
        a["params"]
    );
    // The spec replaces the flags that set the search: both is refused, a bad spec named.
    common::fails(
        dir.path(),
        &["evolve", "--spec", "spec.json", "--seed", "1"],
        "--seed",
    );
    std::fs::write(
        dir.path().join("bad.json"),
        r#"{"version": 1, "search": {"ga": {"populaton": 3}}}"#,
    )
    .unwrap();
    common::fails(dir.path(), &["evolve", "--spec", "bad.json"], "populaton");
}

#[test]
fn the_default_search_is_the_walks_preset_and_typed_options_override_a_preset() {
    let dir = tempfile::tempdir().unwrap();
    // As typed, without the tests' own --preset paper.
    let spec = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_nao-cpg"))
            .args(["evolve", "--print-spec"])
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
        let note = String::from_utf8_lossy(&out.stderr).contains("its MuJoCo check is not part");
        let spec: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (spec, note)
    };
    let (walks, noted) = spec(&[]);
    assert!(
        noted,
        "the spec of a MuJoCo-checked search was printed without saying so"
    );
    assert_eq!(spec(&["--preset", "walks"]), (walks.clone(), true));
    assert_eq!(walks["search"]["ga"]["generations"], 60);
    assert_eq!(walks["search"]["ga"]["elites"], 10);
    assert_eq!(walks["search"]["fitness"]["keep_pushes"], 6);
    assert_eq!(walks["search"]["fitness"]["keep_by"], "steps");
    assert_eq!(walks["search"]["fitness"]["gamma"], 20.0);
    assert_eq!(walks["walk"]["feedback"]["gyro"], 0.06);
    assert_eq!(walks["walk"]["feedback"]["phase_reset"], false);
    assert_eq!(walks["walk"]["feedback"]["pose_control"], false);
    // The paper's: open loop, f = 80·vel − 100·dev, 200 × 50, one elite, no keep check.
    let (paper, noted) = spec(&["--preset", "paper"]);
    assert!(!noted);
    assert_eq!(paper["search"]["ga"]["generations"], 50);
    assert_eq!(paper["search"]["ga"]["population"], 200);
    assert_eq!(paper["search"]["ga"]["elites"], 1);
    // No keep check: left out of the spec as its default.
    let pushes = &paper["search"]["fitness"]["keep_pushes"];
    assert!(pushes.is_null() || *pushes == 0, "{pushes}");
    assert_eq!(paper["search"]["fitness"]["gamma"], 100.0);
    assert_eq!(paper["walk"]["feedback"]["phase_reset"], false);
    assert_eq!(paper["walk"]["feedback"]["gyro"], 0.0);
    // Typed options override the preset's, before it or after it.
    let (mine, _) = spec(&["--gyro", "0.1", "--preset", "walks", "--generations", "7"]);
    assert_eq!(mine["walk"]["feedback"]["gyro"], 0.1);
    assert_eq!(mine["search"]["ga"]["generations"], 7);
    assert_eq!(mine["search"]["ga"]["elites"], 10);
    let (mine, _) = spec(&["--seed", "2", "--preset=paper", "--generations", "7"]);
    assert_eq!(mine["search"]["ga"]["generations"], 7);
    assert_eq!(mine["search"]["ga"]["seed"], 2);
    assert_eq!(mine["search"]["ga"]["elites"], 1);
    for (args, named) in [
        (
            &["evolve", "--preset", "fast"][..],
            "the presets are paper, walks",
        ),
        (
            &["evolve", "--preset", "walks", "--live"],
            "cannot stream --live",
        ),
        (
            &["evolve", "--preset", "paper", "--resume", "x"],
            "--resume runs its own",
        ),
    ] {
        assert_eq!(common::fails(dir.path(), args, named), Some(2));
    }
    // The default search cannot stream either, and says what can.
    let out = Command::new(env!("CARGO_BIN_EXE_nao-cpg"))
        .args(["evolve", "--live", "127.0.0.1:0"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("add --preset paper"), "{stderr}");
}
