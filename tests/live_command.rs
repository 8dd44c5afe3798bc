//! `nao-cpg walk --live` and `evolve --live` against a real WebSocket client: tests/live_client.py
//! (the Python `websockets` package) subscribes, decodes every message with the schema its
//! channel advertised, and reports what it got. Without a Python that has `websockets`,
//! `google.protobuf` and `mcap` (NAO_CPG_PYTHON, else .venv/bin/python) those tests are skipped
//! with the reason printed, unless NAO_CPG_REQUIRE_TOOLS=1. Timings are compared as ratios
//! between runs of this machine, with loose bounds: the pace's floor is the one exact figure.

mod common;

use std::collections::BTreeSet;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Duration;

use common::{fails, python_or_skip, repo_root};
use serde_json::Value;

const MODULES: &[&str] = &["websockets", "google.protobuf", "mcap"];

/// A `nao-cpg` run serving live; its URL read from the line it prints on stderr.
struct Served {
    child: Child,
    url: String,
    stderr: JoinHandle<String>,
}

impl Served {
    fn start(dir: &Path, args: &[&str]) -> Served {
        let mut child = Command::new(env!("CARGO_BIN_EXE_nao-cpg"))
            .args(common::paper_unless_named(args))
            .current_dir(dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the nao-cpg binary runs");
        let (tx, rx) = mpsc::channel();
        let stderr = child.stderr.take().expect("piped stderr");
        let stderr = std::thread::spawn(move || {
            let mut all = String::new();
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(rest) = line.strip_prefix("serving live on ") {
                    let url = rest.split_whitespace().next().unwrap_or_default();
                    let _ = tx.send(url.to_owned());
                }
                all += &line;
                all.push('\n');
            }
            all
        });
        let Ok(url) = rx.recv_timeout(Duration::from_secs(60)) else {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "nao-cpg {args:?} never said where it serves:\n{}",
                stderr.join().unwrap_or_default()
            );
        };
        Served { child, url, stderr }
    }

    /// Waits for the run to succeed; returns its stdout.
    fn finish(mut self) -> String {
        let mut stdout = String::new();
        if let Some(mut out) = self.child.stdout.take() {
            out.read_to_string(&mut stdout).expect("stdout reads");
        }
        let status = self.child.wait().expect("nao-cpg ends");
        let stderr = self.stderr.join().unwrap_or_default();
        assert!(status.success(), "nao-cpg failed ({status}):\n{stderr}");
        stdout
    }
}

/// Starts tests/live_client.py on `url` with `args`.
fn client(python: &Path, url: &str, args: &[&str]) -> Child {
    Command::new(python)
        .arg(repo_root().join("tests/live_client.py"))
        .arg(url)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the Python interpreter runs")
}

/// What the client found; panics with its stderr if it failed.
fn found(child: Child) -> Value {
    let out = child.wait_with_output().expect("the client ends");
    assert!(
        out.status.success(),
        "live_client.py failed ({}): {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the client prints one JSON object")
}

fn count(found: &Value, topic: &str) -> u64 {
    found["counts"][topic].as_u64().unwrap_or(0)
}

fn link_names() -> BTreeSet<String> {
    let model = nao_sim::nao::model().expect("the built-in model");
    model.links.iter().map(|l| l.name.clone()).collect()
}

fn frames(found: &Value) -> BTreeSet<String> {
    found["tf_frames"]
        .as_array()
        .unwrap_or_else(|| panic!("no /tf decoded: {found}"))
        .iter()
        .map(|f| f.as_str().expect("a frame name").to_owned())
        .collect()
}

/// The wall-clock time of a `walk --live --json` run, s, from its "live" object.
fn wall_s(walk: &Value) -> f64 {
    walk["live"]["wall_s"]
        .as_f64()
        .unwrap_or_else(|| panic!("no live.wall_s in {walk}"))
}

fn walk_json(stdout: &str) -> Value {
    serde_json::from_str(stdout).expect("one JSON object")
}

#[test]
fn a_live_walk_streams_the_recordings_own_messages() {
    let Some(python) = python_or_skip("a_live_walk_streams_the_recordings_own_messages", MODULES)
    else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mcap: PathBuf = dir.path().join("walk.mcap");
    let served = Served::start(
        dir.path(),
        &[
            "walk",
            "--no-stop-on-fall",
            "--seconds",
            "4",
            "--speed",
            "2",
            "--live",
            "127.0.0.1:0",
            "--record",
            mcap.to_str().unwrap(),
            "--json",
        ],
    );
    let c = client(
        &python,
        &served.url,
        &[
            "--topic",
            "/tf",
            "--topic",
            "/cpg/outputs",
            "--topic",
            "/scene",
            "--mcap",
            mcap.to_str().unwrap(),
        ],
    );
    let got = found(c);
    let walk = walk_json(&served.finish());

    for (topic, schema, encoding) in common::TOPICS {
        let ad = &got["advertised"][topic];
        assert_eq!(ad["schemaName"], schema, "{topic}: {ad}");
        assert_eq!(ad["encoding"], encoding, "{topic}: {ad}");
    }
    assert_eq!(
        got["advertised"].as_object().unwrap().len(),
        common::TOPICS.len()
    );
    assert!(count(&got, "/tf") > 10, "{got}");
    assert!(count(&got, "/cpg/outputs") > 10, "{got}");
    // Sent at the start, before this client came, and again when it subscribed.
    assert_eq!(count(&got, "/scene"), 1, "{got}");
    assert!(got["scene_entities"].as_u64().unwrap() > 10, "{got}");
    assert_eq!(frames(&got), link_names());
    let cpg = &got["last"]["/cpg/outputs"];
    assert_eq!(cpg["outputs"].as_array().unwrap().len(), 13, "{cpg}");
    assert_eq!(cpg["names"][0], "pacemaker", "{cpg}");
    // Every message received is the recording's, byte for byte.
    let received: u64 = ["/tf", "/cpg/outputs", "/scene"]
        .iter()
        .map(|t| count(&got, t))
        .sum();
    assert_eq!(got["mcap_matched"].as_u64(), Some(received), "{got}");
    assert_eq!(
        got["closed_by_server"], true,
        "the walk's end closes the connection"
    );
    // Nothing to any topic nobody subscribed to; the walk counts what it handed over.
    assert!(
        walk["live"]["messages"].as_u64().unwrap() >= received,
        "{walk}"
    );
    assert_eq!(walk["recording"]["steps"], 400, "{walk}");
}

#[test]
fn clients_that_come_go_or_stall_do_not_slow_the_walk() {
    let Some(python) = python_or_skip(
        "clients_that_come_go_or_stall_do_not_slow_the_walk",
        MODULES,
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // 8 simulated seconds at twice real time: 4 s of wall clock when the pace holds.
    let args = [
        "walk",
        "--no-stop-on-fall",
        "--seconds",
        "8",
        "--speed",
        "2",
        "--live",
        "127.0.0.1:0",
        "--json",
    ];
    let alone = wall_s(&walk_json(&Served::start(dir.path(), &args).finish()));

    let served = Served::start(dir.path(), &args);
    let reader = client(&python, &served.url, &[]);
    let leaver = client(&python, &served.url, &["--leave-after", "0.5"]);
    let staller = client(&python, &served.url, &["--stall", "--leave-after", "6"]);
    let watched = wall_s(&walk_json(&served.finish()));
    let read = found(reader);
    let left = found(leaver);
    let stalled = found(staller);

    assert!(
        alone >= 4.0 && watched >= 4.0,
        "faster than the pace: {alone} s, {watched} s"
    );
    assert!(
        watched / alone < 1.25,
        "three clients slowed the walk from {alone:.2} s to {watched:.2} s"
    );
    // The reader kept getting messages to the end, whatever the others did.
    assert_eq!(read["closed_by_server"], true, "{read}");
    let last_tf = read["last_ns"]["/tf"].as_u64().unwrap_or(0);
    assert!(
        last_tf >= 7_500_000_000,
        "the reader's last /tf at {last_tf} ns of 8 s"
    );
    assert_eq!(frames(&read), link_names());
    assert_eq!(left["closed_by_server"], false, "{left}");
    assert_eq!(
        stalled["subscribed"].as_array().unwrap().len(),
        common::TOPICS.len()
    );
}

#[test]
fn real_time_is_the_default_pace() {
    let dir = tempfile::tempdir().unwrap();
    let walk = walk_json(
        &Served::start(
            dir.path(),
            &[
                "walk",
                "--no-stop-on-fall",
                "--seconds",
                "1.5",
                "--live",
                "127.0.0.1:0",
                "--json",
            ],
        )
        .finish(),
    );
    let wall = wall_s(&walk);
    assert!(
        (1.5..3.0).contains(&wall),
        "1.5 simulated s in {wall} s of wall clock"
    );
    assert_eq!(walk["live"]["speed"], 1.0);
}

#[test]
fn a_port_in_use_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap().to_string();
    for command in [
        &["walk", "--seconds", "1", "--live", &addr][..],
        &[
            "evolve",
            "--population",
            "4",
            "--generations",
            "1",
            "--seconds",
            "0.5",
            "--quiet",
            "--out",
            dir.path().join("out").to_str().unwrap(),
            "--live",
            &addr,
        ][..],
    ] {
        let code = fails(dir.path(), command, &addr);
        assert_eq!(code, Some(2), "{command:?}");
        let out = common::nao_cpg(dir.path(), command);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("in use"), "{command:?}: {stderr}");
    }
}

#[test]
fn bad_live_arguments_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    for speed in ["0", "-1", "nan", "inf", "fast"] {
        let code = fails(
            dir.path(),
            &[
                "walk",
                "--seconds",
                "1",
                "--live",
                "127.0.0.1:0",
                "--speed",
                speed,
            ],
            "is not a pace",
        );
        assert_eq!(code, Some(2), "--speed {speed}");
    }
    fails(dir.path(), &["walk", "--speed", "2"], "--live");
    fails(
        dir.path(),
        &["walk", "--live", "somewhere"],
        "is not an address IP:PORT",
    );
}

/// history.csv as (generation, best, mean, best_so_far) rows.
fn history(dir: &Path) -> Vec<[f64; 4]> {
    let csv = common::Csv::read(&dir.join("history.csv"));
    let col = |name| csv.column(name);
    let (g, b, m, s) = (
        col("generation"),
        col("best"),
        col("mean"),
        col("best_so_far"),
    );
    (0..g.len()).map(|i| [g[i], b[i], m[i], s[i]]).collect()
}

#[test]
fn evolve_live_streams_the_fitness_and_the_best_gait_walking() {
    let Some(python) = python_or_skip(
        "evolve_live_streams_the_fitness_and_the_best_gait_walking",
        MODULES,
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let served = Served::start(
        dir.path(),
        &[
            "evolve",
            "--population",
            "10",
            "--generations",
            "8",
            "--seconds",
            "3",
            "--threads",
            "1",
            "--epsilon",
            "0",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
            "--live",
            "127.0.0.1:0",
            "--speed",
            "2",
        ],
    );
    let c = client(
        &python,
        &served.url,
        &[
            "--topic",
            "/evolve/fitness",
            "--topic",
            "/evolve/replay",
            "--topic",
            "/tf",
        ],
    );
    let got = found(c);
    served.finish();

    let rows = history(&out);
    assert_eq!(rows.len(), 8);
    // The last generation's message holds the whole history, as history.csv has it.
    let fit = &got["last"]["/evolve/fitness"];
    assert_eq!(fit["generation"], 7, "{fit}");
    let h = &fit["history"];
    for (i, row) in rows.iter().enumerate() {
        for (k, key) in ["generation", "best", "mean", "best_so_far"]
            .iter()
            .enumerate()
        {
            assert_eq!(h[key][i].as_f64(), Some(row[k]), "{key}[{i}]: {h}");
        }
    }
    // The replay shows the best so far of its generation, walking.
    let replay = &got["last"]["/evolve/replay"];
    let g = replay["generation"]
        .as_u64()
        .expect("a replayed generation") as usize;
    assert_eq!(replay["fitness"].as_f64(), Some(rows[g][3]), "{replay}");
    assert!(replay["params"]["kf"].is_number(), "{replay}");
    assert!(count(&got, "/tf") > 10, "{got}");
    assert_eq!(frames(&got), link_names());
    assert_eq!(
        got["closed_by_server"], true,
        "the search's end closes the connection"
    );
}
