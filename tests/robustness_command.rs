//! `nao-cpg robustness` walks one gait open and closed loop over the same
//! seeded courses and reports falls with Wilson intervals and means with
//! 95% intervals, consistent with the individual runs.

mod common;

use common::ok;

#[test]
fn reports_consistent_summaries_for_both_controllers() {
    let dir = tempfile::tempdir().unwrap();
    let text = ok(
        dir.path(),
        &[
            "robustness",
            "--courses",
            "6",
            "--seconds",
            "3",
            "--seed",
            "4",
            "--json",
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 6);
    for (k, side) in [(0, "open_loop"), (1, "closed_loop")] {
        let s = &v[side];
        let falls = runs
            .iter()
            .filter(|r| r[k]["fell"].as_bool().unwrap())
            .count();
        assert_eq!(s["falls"].as_u64().unwrap() as usize, falls, "{side}");
        let rate = &s["fall_rate"];
        let (p, lo, hi) = (
            rate["value"].as_f64().unwrap(),
            rate["low"].as_f64().unwrap(),
            rate["high"].as_f64().unwrap(),
        );
        assert!(
            (p - falls as f64 / 6.0).abs() < 1e-12 && lo <= p && p <= hi,
            "{rate}"
        );
        let mean = runs
            .iter()
            .map(|r| r[k]["distance_m"].as_f64().unwrap())
            .sum::<f64>()
            / 6.0;
        assert!((s["distance_m"]["value"].as_f64().unwrap() - mean).abs() < 1e-9);
        let traversed = runs
            .iter()
            .filter(|r| r[k]["traversed"].as_bool().unwrap())
            .count();
        assert_eq!(s["traversals"].as_u64().unwrap() as usize, traversed);
        // A traversal is a walk that did not fall.
        assert!(
            runs.iter()
                .all(|r| !(r[k]["traversed"].as_bool().unwrap() && r[k]["fell"].as_bool().unwrap()))
        );
    }
    // The paired comparison counts the same runs.
    let fell = |r: &serde_json::Value, k: usize| r[k]["fell"].as_bool().unwrap();
    let paired = &v["paired"];
    let count =
        |f: &dyn Fn(&serde_json::Value) -> bool| runs.iter().filter(|r| f(r)).count() as u64;
    assert_eq!(paired["both"], count(&|r| fell(r, 0) && fell(r, 1)));
    assert_eq!(paired["only_open"], count(&|r| fell(r, 0) && !fell(r, 1)));
    assert_eq!(paired["only_closed"], count(&|r| !fell(r, 0) && fell(r, 1)));
    let p = paired["p_value"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&p), "{paired}");
    // Open loop never resets; both controllers walked the same courses.
    assert!(
        runs.iter()
            .all(|r| r[0]["phase_resets"] == 0 && r[0]["course_seed"] == r[1]["course_seed"])
    );
    // With pushes: each run records its push, the same for both controllers,
    // horizontal, of the asked size, in the middle half of the walk.
    let pushed = ok(
        dir.path(),
        &[
            "robustness",
            "--courses",
            "3",
            "--seconds",
            "3",
            "--push",
            "0.4",
            "--json",
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&pushed).unwrap();
    for r in v["runs"].as_array().unwrap() {
        assert_eq!(r[0]["push"], r[1]["push"]);
        let p = &r[0]["push"];
        let at = p["at_s"].as_f64().unwrap();
        let j: Vec<f64> = (0..3)
            .map(|i| p["impulse_n_s"][i].as_f64().unwrap())
            .collect();
        assert!((0.75..=2.25).contains(&at), "{p}");
        assert!(
            ((j[0].hypot(j[1])) - 0.4).abs() < 1e-5 && j[2] == 0.0,
            "{p}"
        );
    }
    // A steady push: the same impulse, spread over its duration.
    let steady = ok(
        dir.path(),
        &[
            "robustness",
            "--courses",
            "2",
            "--seconds",
            "3",
            "--push",
            "0.4",
            "--push-duration",
            "0.5",
            "--json",
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&steady).unwrap();
    for r in v["runs"].as_array().unwrap() {
        assert_eq!(r[0]["push"]["duration_s"], 0.5, "{r}");
    }
    let table = ok(
        dir.path(),
        &["robustness", "--courses", "2", "--seconds", "2"],
    );
    for needle in ["open loop", "closed loop", "falls", "traversed", "McNemar"] {
        assert!(table.contains(needle), "{needle}: {table}");
    }
}

#[test]
fn on_flat_ground_every_walk_that_stands_traverses() {
    // No obstacle: the course ends at x = 0, so a walk traverses exactly
    // when it does not fall.
    let dir = tempfile::tempdir().unwrap();
    let v = common::json_with_gait(
        dir.path(),
        "robustness",
        "gaits/jump-gait.json",
        &["--courses", "2", "--obstacles", "0", "--seconds", "3"],
    );
    let mut standing = 0;
    for r in v["runs"].as_array().unwrap() {
        for run in r.as_array().unwrap() {
            let fell = run["fell"].as_bool().unwrap();
            assert_eq!(run["traversed"].as_bool().unwrap(), !fell, "{run}");
            standing += usize::from(!fell);
        }
    }
    assert!(standing > 0, "every walk fell: the check saw no traversal");
}

/// `robustness --json` of `gait` on 40 short courses (3 obstacles up to
/// `max_height_m` between 0.2 and 0.8 m, seed 1), without pose control and
/// with the further flags `extra`.
fn short_courses(gait: &str, max_height_m: &str, extra: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![
        "--courses",
        "40",
        "--seed",
        "1",
        "--max-height",
        max_height_m,
        "--obstacles",
        "3",
        "--course-length",
        "0.8",
        "--no-pose-control",
    ];
    args.extend_from_slice(extra);
    let v = common::json_with_gait(dir.path(), "robustness", gait, &args);
    println!(
        "{gait}: open {}, closed {}",
        v["open_loop"], v["closed_loop"]
    );
    v
}

#[test]
fn walk_replays_a_robustness_course_by_its_seed() {
    // The course a robustness run reports by `course_seed` is the one
    // `walk --obstacles N --seed S` builds with the same ranges.
    let dir = tempfile::tempdir().unwrap();
    let course = [
        "--obstacles",
        "3",
        "--course-length",
        "0.8",
        "--max-height",
        "0.01",
        "--seconds",
        "6",
        "--no-pose-control",
        "--reset-method",
        "hold",
    ];
    let gait = "gaits/jump-gait.json";
    let mut args = vec!["--courses", "2"];
    args.extend(course);
    let v = common::json_with_gait(dir.path(), "robustness", gait, &args);
    for run in v["runs"].as_array().unwrap() {
        let closed = &run[1];
        let seed = closed["course_seed"].as_u64().unwrap().to_string();
        // The gait file replays open loop; robustness's closed loop is the paper's feedback.
        let mut args = vec!["--seed", seed.as_str(), "--closed-loop"];
        args.extend(course);
        let walked = common::json_with_gait(dir.path(), "walk", gait, &args);
        assert_eq!(walked["distance_m"], closed["distance_m"], "{walked}");
        assert_eq!(walked["fell"], closed["fell"]);
        assert_eq!(walked["phase_resets"], closed["phase_resets"]);
    }
    common::fails(
        dir.path(),
        &["walk", "--obstacles", "2", "--max-height", "1"],
        "--max-height",
    );
}

#[test]
fn with_gyro_feedback_a_stepping_gait_falls_far_less_than_open_loop() {
    // gaits/step-credit-gait.json, evolved open loop on flat ground; closed loop here is the
    // gyro feedback alone at K_G = 0.06 s, with which it also walks in MuJoCo. Measured on
    // these 40 courses up to 10 mm at the default physics: it falls on 2 against 29 open loop
    // (p < 1e-7); it gets across none of them (0.17 m on average: it stands at an obstacle).
    let gyro = ["--no-phase-reset", "--gyro", "0.06"];
    let v = short_courses("gaits/step-credit-gait.json", "0.01", &gyro);
    let (open, closed) = (&v["open_loop"]["fall_rate"], &v["closed_loop"]["fall_rate"]);
    assert!(
        closed["high"].as_f64().unwrap() < open["low"].as_f64().unwrap(),
        "the fall-rate intervals overlap: open {open}, closed {closed}"
    );
    assert!(
        v["paired"]["p_value"].as_f64().unwrap() < 1e-3,
        "{}",
        v["paired"]
    );
}
