//! `nao-cpg walk --record` writes an MCAP file that an independent reader — the Python `mcap`
//! package with `mcap-protobuf-support`, through tests/read_mcap.py — reads back with every CRC
//! checked, finding Foxglove's schemas, all the topics and one transform per link per recorded
//! step. Without a Python that has `mcap` (NAO_CPG_PYTHON, else .venv/bin/python) the reader
//! tests are skipped with the reason printed, unless NAO_CPG_REQUIRE_TOOLS=1.

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{nao_cpg, ok, python_or_skip, repo_root};
use serde_json::Value;

const MODULES: &[&str] = &["mcap", "mcap_protobuf"];

/// Runs tests/read_mcap.py on `file`; returns its exit status success, its JSON, its stderr.
fn read_mcap(python: &Path, file: &Path) -> (bool, Option<Value>, String) {
    let out = Command::new(python)
        .arg(repo_root().join("tests/read_mcap.py"))
        .arg(file)
        .output()
        .expect("the Python interpreter runs");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let json = serde_json::from_slice(&out.stdout).ok();
    (out.status.success(), json, stderr)
}

fn walk_json(dir: &Path, args: &[&str]) -> Value {
    serde_json::from_str(&ok(dir, args)).expect("one JSON object")
}

fn link_names() -> BTreeSet<String> {
    let model = nao_sim::nao::model().expect("the built-in model");
    model.links.iter().map(|l| l.name.clone()).collect()
}

fn u64_of(v: &Value, key: &str) -> u64 {
    v[key]
        .as_u64()
        .unwrap_or_else(|| panic!("no integer {key} in {v}"))
}

/// Genes from a short `evolve` run (population 60, 15 generations, seed 3) whose closed-loop
/// walk resets the pacemaker's phase within its first 3 s, so the reset events are exercised.
const GAIT: &str = r#"{"kf": 0.27385416626930237,
    "GAIN1": 0.1797618269920349, "GAIN2": 0.5269944667816162, "GAIN3": 0.35160282254219055,
    "GAIN4": 0.18038097023963928, "GAIN5": 0.23379601538181305, "GAIN6": 0.6942458748817444,
    "BIAS1": -0.18235443532466888, "BIAS2": 0.7541297674179077,
    "BIAS3": -0.48725035786628723, "BIAS4": 1.3191649913787842}"#;

/// A recorded walk of [`GAIT`] over three obstacles, every second step.
fn recorded_walk(dir: &Path) -> (PathBuf, Value) {
    let file = dir.join("walk.mcap");
    let params = dir.join("gait.json");
    std::fs::write(&params, GAIT).unwrap();
    let v = walk_json(
        dir,
        &[
            "walk",
            "--params",
            params.to_str().unwrap(),
            "--seconds",
            "3",
            "--obstacles",
            "3",
            "--seed",
            "7",
            "--record",
            file.to_str().unwrap(),
            "--record-every",
            "2",
            "--json",
        ],
    );
    (file, v)
}

#[test]
fn the_python_mcap_reader_finds_schemas_topics_and_a_transform_per_link_per_step() {
    let Some(python) = python_or_skip("record_command", MODULES) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (file, walk) = recorded_walk(dir.path());
    let rec = &walk["recording"];
    let (steps, messages, bytes) = (
        u64_of(rec, "steps"),
        u64_of(rec, "messages"),
        u64_of(rec, "bytes"),
    );
    let (read_ok, read, stderr) = read_mcap(&python, &file);
    assert!(read_ok, "read_mcap.py rejected the recording: {stderr}");
    let read = read.expect("read_mcap.py prints JSON");

    // The file, its CRCs (each one present and checked) and its compression.
    assert_eq!(bytes, std::fs::metadata(&file).unwrap().len());
    assert_eq!(u64_of(&read, "bytes"), bytes);
    let crc = &read["crc"];
    assert!(u64_of(crc, "chunks_checked") >= 1, "{crc}");
    assert_ne!(u64_of(crc, "data_section_crc"), 0);
    assert_ne!(u64_of(crc, "summary_crc"), 0);
    let compression = read["chunk_compression"].as_object().unwrap();
    assert_eq!(
        compression.keys().collect::<Vec<_>>(),
        ["zstd"],
        "every chunk zstd-compressed: {compression:?}"
    );
    assert_eq!(u64_of(&read["statistics"], "message_count"), messages);

    // Foxglove's well-known schemas, as protobuf, and every documented topic on its schema.
    let schemas: Vec<(String, String)> = read["schemas"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["name"].as_str().unwrap().to_owned(),
                s["encoding"].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    for name in ["foxglove.FrameTransforms", "foxglove.SceneUpdate"] {
        assert!(
            schemas.contains(&(name.to_owned(), "protobuf".to_owned())),
            "no protobuf schema {name} in {schemas:?}"
        );
    }
    let topics = read["topics"].as_object().unwrap();
    assert_eq!(
        topics.keys().map(String::as_str).collect::<BTreeSet<_>>(),
        common::TOPICS.iter().map(|t| t.0).collect::<BTreeSet<_>>()
    );
    for (topic, schema, encoding) in common::TOPICS {
        let t = &topics[topic];
        assert_eq!(t["schema"], schema, "{topic}: {t}");
        assert_eq!(t["message_encoding"], encoding, "{topic}: {t}");
    }

    // One /tf message per recorded control period, each with one transform per link of the
    // model.
    let dt: f64 = read["metadata"]["nao-cpg"]["control_period_s"]
        .as_str()
        .and_then(|s| s.parse().ok())
        .expect("the control period in the file's metadata");
    let simulated = rec["simulated_s"].as_f64().unwrap();
    let simulated_steps = (simulated / dt).round() as u64;
    assert!(simulated_steps > 10, "{simulated} s at {dt} s");
    assert_eq!(steps, simulated_steps.div_ceil(2), "every second period");
    let links = link_names();
    let tf = &read["tf"];
    assert_eq!(u64_of(tf, "messages"), steps);
    assert_eq!(
        tf["transforms_per_message"],
        serde_json::json!({ links.len().to_string(): steps }),
        "{} links",
        links.len()
    );
    let frames: BTreeSet<String> = tf["child_frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_owned())
        .collect();
    assert_eq!(frames, links);
    let parents = tf["parents"].as_object().unwrap();
    let from_world: Vec<_> = parents.iter().filter(|(_, p)| *p == "world").collect();
    assert_eq!(from_world.len(), 1, "one root frame: {parents:?}");
    for (child, parent) in parents {
        let parent = parent.as_str().unwrap();
        assert!(
            parent == "world" || links.contains(parent),
            "{child}'s parent {parent} is neither a link nor world"
        );
    }

    // Each sampled topic once per recorded step, the scene once, the resets as they happened.
    for topic in [
        "/joints/angles",
        "/joints/targets",
        "/cpg/outputs",
        "/fsr",
        "/imu",
    ] {
        assert_eq!(u64_of(&topics[topic], "messages"), steps, "{topic}");
    }
    assert_eq!(u64_of(&topics["/scene"], "messages"), 1);
    let resets = &read["phase_reset_events"];
    if u64_of(&walk, "phase_resets") == 0 {
        eprintln!("note: this walk reset no phase; the reset events are checked only for none");
    }
    assert_eq!(
        resets["started"].as_u64().unwrap_or(0),
        u64_of(&walk, "phase_resets"),
        "a started event per phase reset: {resets}"
    );
    let (started, released) = (
        resets["started"].as_u64().unwrap_or(0),
        resets["released"].as_u64().unwrap_or(0),
    );
    assert!(
        released <= started && released + 1 >= started,
        "each reset released, but perhaps the last: {resets}"
    );
    let total: u64 = topics.values().map(|t| u64_of(t, "messages")).sum();
    assert_eq!(total, messages);

    // The scene: the ground, the three obstacles, and links drawn in their own frames.
    let entities = read["scene"]["entities"].as_array().unwrap();
    let ids: BTreeSet<&str> = entities.iter().map(|e| e["id"].as_str().unwrap()).collect();
    for id in ["ground", "obstacle/0", "obstacle/1", "obstacle/2"] {
        assert!(ids.contains(id), "no scene entity {id} in {ids:?}");
    }
    assert!(!ids.contains("obstacle/3"));
    let drawn_links: Vec<_> = entities
        .iter()
        .filter(|e| e["id"].as_str().unwrap().starts_with("link/"))
        .collect();
    assert!(drawn_links.len() >= 10, "{} links drawn", drawn_links.len());
    for e in drawn_links {
        let link = e["id"].as_str().unwrap().trim_start_matches("link/");
        assert_eq!(e["frame_id"], link, "{e}");
        assert_eq!(e["frame_locked"], true, "{e}");
        assert!(links.contains(link));
    }

    // The size the command reports per simulated second.
    let rate = rec["bytes_per_simulated_s"].as_f64().unwrap();
    assert!(
        (rate - bytes as f64 / simulated).abs() < 1e-6 * rate,
        "{rec}"
    );
}

#[test]
fn the_reader_rejects_a_corrupted_recording() {
    let Some(python) = python_or_skip("record_command", MODULES) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (file, _) = recorded_walk(dir.path());
    let data = std::fs::read(&file).unwrap();
    let read = read_mcap(&python, &file);
    assert!(read.0, "the intact file reads: {}", read.2);
    let summary_start = read.1.unwrap()["crc"]["summary_start"].as_u64().unwrap() as usize;

    // One bit flipped in the summary section, then one in the middle of the data section.
    for (at, what) in [(summary_start + 20, "summary"), (summary_start / 2, "data")] {
        let mut bad = data.clone();
        bad[at] ^= 0x10;
        let path = dir.path().join(format!("bad-{what}.mcap"));
        std::fs::write(&path, &bad).unwrap();
        let (read_ok, _, stderr) = read_mcap(&python, &path);
        assert!(
            !read_ok,
            "a flipped bit in the {what} section went unnoticed"
        );
        assert!(
            stderr.contains("read_mcap.py:") && !stderr.contains("Traceback"),
            "{what}: {stderr}"
        );
        if what == "summary" {
            assert!(stderr.contains("summary CRC"), "{stderr}");
        }
    }
}

#[test]
fn text_output_reports_the_recording_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let out = nao_cpg(
        dir.path(),
        &["walk", "--seconds", "0.6", "--record", "short.mcap"],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stdout.contains("walked"), "{stdout}");
    assert!(
        !stdout.contains("recorded"),
        "the metrics alone on stdout: {stdout}"
    );
    let bytes = std::fs::metadata(dir.path().join("short.mcap"))
        .unwrap()
        .len();
    assert!(
        stderr.contains("recorded short.mcap: 60 steps")
            && stderr.contains(&format!("{bytes} bytes"))
            && stderr.contains("KiB per simulated second"),
        "{stderr}"
    );
}

#[test]
fn bad_recording_arguments_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &str); 4] = [
        (
            &["walk", "--seconds", "0.3", "--record", "no/such/dir/x.mcap"],
            "no/such/dir/x.mcap",
        ),
        (
            &["walk", "--seconds", "0.3", "--record", "."],
            "cannot record",
        ),
        (
            &["walk", "--record", "x.mcap", "--record-every", "0"],
            "--record-every",
        ),
        (&["walk", "--record-every", "2"], "--record"),
    ];
    for (args, needle) in cases {
        assert_eq!(common::fails(dir.path(), args, needle), Some(2), "{args:?}");
    }
    assert!(!dir.path().join("x.mcap").exists());
}
