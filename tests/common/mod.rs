//! Running the `nao-cpg` binary and reading what it writes.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// `args` as the tests mean them: an `evolve` that names no preset, and runs no settings of
/// its own (--spec, --resume), is the paper's search, Rapier's alone; the command's default
/// search, checked in MuJoCo by the Python package, is tested where it is named or meant.
pub fn paper_unless_named<'a>(args: &[&'a str]) -> Vec<&'a str> {
    let typed = |flag: &str| {
        args.iter()
            .any(|a| *a == flag || a.starts_with(&format!("{flag}=")))
    };
    let mut all = args.to_vec();
    if args.first() == Some(&"evolve") && !["--preset", "--spec", "--resume"].into_iter().any(typed)
    {
        all.splice(1..1, ["--preset", "paper"]);
    }
    all
}

/// Runs `nao-cpg` with `args` (an `evolve` of the paper's search unless said) in `dir`.
pub fn nao_cpg(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nao-cpg"))
        .args(paper_unless_named(args))
        .current_dir(dir)
        .output()
        .expect("the nao-cpg binary runs")
}

/// Runs `nao-cpg` and insists that it succeeds; returns its stdout.
pub fn ok(dir: &Path, args: &[&str]) -> String {
    let out = nao_cpg(dir, args);
    assert!(
        out.status.success(),
        "nao-cpg {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// Runs `nao-cpg` and insists that it fails without panicking and names `needle` on stderr;
/// returns its exit code.
pub fn fails(dir: &Path, args: &[&str], needle: &str) -> Option<i32> {
    let out = nao_cpg(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert_ne!(out.status.code(), Some(101), "{args:?} panicked: {stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: stderr lacks {needle:?}:\n{stderr}"
    );
    out.status.code()
}

/// A CSV file as its header and its rows of numbers.
pub struct Csv {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Csv {
    pub fn parse(text: &str) -> Csv {
        let mut lines = text.lines();
        let header = lines
            .next()
            .expect("a header")
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
            .collect();
        Csv { header, rows }
    }

    pub fn read(path: &Path) -> Csv {
        Csv::parse(&std::fs::read_to_string(path).expect("the CSV exists"))
    }

    pub fn column(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[i]).collect()
    }
}

/// Times of upward zero crossings of `x` against time `t`.
pub fn upward_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&i| x[i - 1] < 0.0 && x[i] >= 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1] / (x[i] - x[i - 1])))
        .collect()
}

/// Pearson correlation of two series.
pub fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// The repository's root folder.
pub fn repo_root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the repository root exists")
}

/// Runs `nao-cpg <command> --params <gait> <args> --json` in `dir`, `gait` a path from the
/// repository root (e.g. `gaits/evolved-seed-2.json`), and parses the JSON it prints.
pub fn json_with_gait(dir: &Path, command: &str, gait: &str, args: &[&str]) -> serde_json::Value {
    let gait = repo_root().join(gait);
    let mut all = vec![command, "--params", gait.to_str().expect("a UTF-8 path")];
    all.extend(args);
    all.push("--json");
    serde_json::from_str(&ok(dir, &all)).expect("one JSON object")
}

/// Whether missing tools fail the tests instead of skipping them (`NAO_CPG_REQUIRE_TOOLS=1`,
/// as `scripts/test` sets it).
pub fn tools_required() -> bool {
    std::env::var("NAO_CPG_REQUIRE_TOOLS").is_ok_and(|v| v == "1")
}

/// A Python interpreter that can import all of `modules`: `$NAO_CPG_PYTHON` if set, else the
/// project's `.venv/bin/python` (which `scripts/setup` creates). `Err` says why there is none.
pub fn python_with(modules: &[&str]) -> Result<std::path::PathBuf, String> {
    let python = match std::env::var_os("NAO_CPG_PYTHON") {
        Some(p) => std::path::PathBuf::from(p),
        None => repo_root().join(".venv/bin/python"),
    };
    let code = format!("import {}", modules.join(", "));
    match Command::new(&python).args(["-c", &code]).output() {
        Ok(out) if out.status.success() => Ok(python),
        Ok(out) => Err(format!(
            "{} cannot `{code}`: {} (run scripts/setup, or set NAO_CPG_PYTHON)",
            python.display(),
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .rfind(|l| !l.trim().is_empty())
                .unwrap_or("no error message")
                .trim()
        )),
        Err(e) => Err(format!(
            "cannot run {}: {e} (run scripts/setup, or set NAO_CPG_PYTHON)",
            python.display()
        )),
    }
}

/// [`python_with`], or `None` after printing why the calling test is skipped; panics instead
/// when [`tools_required`].
pub fn python_or_skip(test: &str, modules: &[&str]) -> Option<std::path::PathBuf> {
    match python_with(modules) {
        Ok(p) => Some(p),
        Err(reason) if tools_required() => {
            panic!("{test}: NAO_CPG_REQUIRE_TOOLS=1 but {reason}")
        }
        Err(reason) => {
            eprintln!("skipping {test}: {reason}");
            None
        }
    }
}

/// The topics a walk's recording (and its live stream) has, with their schemas and encodings.
pub const TOPICS: [(&str, &str, &str); 9] = [
    ("/tf", "foxglove.FrameTransforms", "protobuf"),
    ("/scene", "foxglove.SceneUpdate", "protobuf"),
    ("/joints/angles", "nao_cpg.JointState", "json"),
    ("/joints/targets", "nao_cpg.JointState", "json"),
    ("/cpg/outputs", "nao_cpg.CpgOutputs", "json"),
    ("/fsr", "nao_cpg.FootForces", "json"),
    ("/imu", "nao_cpg.Imu", "json"),
    ("/cpg/phase_reset", "nao_cpg.PhaseResetEvent", "json"),
    ("/cpg/pose", "nao_cpg.PoseCorrection", "json"),
];
