//! Every reader of outside input, fuzzed: valid documents (the built-in URDF, a terrain, a GA
//! checkpoint, a gait file, `evolve`'s settings, a controller frame) mutated at random — bytes
//! flipped, cut, inserted, numbers replaced by NaN, infinities, huge or negative values — must
//! give either a valid value or an error that says something, and never a panic or a hang.
//!
//! Bounded: a fixed number of cases per reader (`PROPTEST_CASES` raises it for a longer hunt).

mod common;

use std::path::Path;

use cpg_core::CpgParams;
use nao_sim::{ObstacleCourse, RobotModel, Simulation};
use proptest::prelude::*;

/// What a mutation may write in place of a number.
const NUMBERS: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "-0",
    "1e308",
    "-1e308",
    "1e400",
    "1e-320",
    "18446744073709551616",
    "4294967296",
    "99999999999",
    "\"7\"",
    "null",
    "true",
    "[]",
];
/// What a mutation may insert anywhere.
const SNIPPETS: &[&str] = &[
    "<",
    ">",
    "\"",
    "'",
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "-",
    "0",
    "\0",
    "é",
    "<link/>",
    "<joint name=\"j\" type=\"revolute\"/>",
    "<inertia/>",
    "\"x\": 1,",
    "{}",
    "&amp;",
    "<!--",
];

#[derive(Debug, Clone)]
enum Edit {
    Flip { at: usize, bits: u8 },
    Delete { at: usize, len: usize },
    Insert { at: usize, snippet: usize },
    Truncate { at: usize },
    Number { nth: usize, with: usize },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1..=255u8).prop_map(|(at, bits)| Edit::Flip { at, bits }),
        (any::<usize>(), 1..64usize).prop_map(|(at, len)| Edit::Delete { at, len }),
        (any::<usize>(), 0..SNIPPETS.len()).prop_map(|(at, snippet)| Edit::Insert { at, snippet }),
        any::<usize>().prop_map(|at| Edit::Truncate { at }),
        (any::<usize>(), 0..NUMBERS.len()).prop_map(|(nth, with)| Edit::Number { nth, with }),
        (any::<usize>(), 0..NUMBERS.len()).prop_map(|(nth, with)| Edit::Number { nth, with }),
    ]
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    prop::collection::vec(edit(), 1..5)
}

/// The spans of the numbers in `text`.
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            || (text[i] == b'-' && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !text[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            i += 1;
            while i < text.len() && (text[i].is_ascii_digit() || b".eE+-".contains(&text[i])) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

fn apply(seed: &str, edits: &[Edit]) -> Vec<u8> {
    let mut text = seed.as_bytes().to_vec();
    for e in edits {
        let n = text.len().max(1);
        match *e {
            Edit::Flip { at, bits } => {
                if !text.is_empty() {
                    text[at % n] ^= bits;
                }
            }
            Edit::Delete { at, len } => {
                let at = at % n;
                let end = (at + len).min(text.len());
                text.drain(at.min(end)..end);
            }
            Edit::Insert { at, snippet } => {
                let at = at % (text.len() + 1);
                text.splice(at..at, SNIPPETS[snippet].bytes());
            }
            Edit::Truncate { at } => text.truncate(at % n),
            Edit::Number { nth, with } => {
                let spans = numbers(&text);
                if !spans.is_empty() {
                    let (a, b) = spans[nth % spans.len()];
                    text.splice(a..b, NUMBERS[with].bytes());
                }
            }
        }
    }
    text
}

fn cases(n: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(n);
    ProptestConfig {
        cases: n,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// An error worth reporting: it says something.
fn named(e: &dyn std::fmt::Display) -> Result<(), TestCaseError> {
    let msg = e.to_string();
    prop_assert!(msg.trim().len() >= 8, "an error that says nothing: {msg:?}");
    Ok(())
}

fn terrain_json() -> String {
    let spec = nao_sim::CourseSpec::default();
    ObstacleCourse::random(3, 4, &spec).to_json()
}

/// A real checkpoint of a small search, as text.
fn checkpoint_text() -> String {
    let dir = tempfile::tempdir().unwrap();
    let config = ga::GaConfig {
        population: 8,
        generations: 3,
        seed: 1,
        ..ga::GaConfig::default()
    };
    let bounds = ga::Bounds::new(vec![(-1.0, 1.0); 3]).unwrap();
    let ga = ga::Ga::new(config, bounds, "fuzz").unwrap();
    let fitness = |g: &[f64]| 1.0 - g.iter().map(|x| x * x).sum::<f64>();
    let mut search = ga.start(&[]).unwrap();
    let ask = search.ask().unwrap();
    let f: Vec<f64> = ask.candidates.iter().map(|c| fitness(&c.genes)).collect();
    search.tell(ask.generation, &f).unwrap();
    search.checkpoint().unwrap().write(dir.path()).unwrap();
    std::fs::read_to_string(dir.path().join(ga::checkpoint::FILE_NAME)).unwrap()
}

fn gait_json() -> String {
    serde_json::json!({ "fitness": 1.5, "params": CpgParams::TABLE_4 }).to_string()
}

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn urdf(e in edits()) {
        let text = apply(nao_sim::nao::urdf_string(), &e);
        match RobotModel::from_str(&String::from_utf8_lossy(&text)) {
            Err(err) => named(&err)?,
            // Whatever the reader accepts, the walks' simulation builds or refuses by name.
            Ok(model) => match Simulation::new(&model, nao_walk::cpg_sim_options()) {
                Err(err) => named(&err)?,
                Ok(mut sim) => {
                    for _ in 0..5 {
                        sim.step();
                    }
                }
            },
        }
    }
}

proptest! {
    #![proptest_config(cases(512))]

    #[test]
    fn terrain(e in edits()) {
        let text = apply(&terrain_json(), &e);
        match ObstacleCourse::from_json(&String::from_utf8_lossy(&text)) {
            Err(err) => named(&err)?,
            Ok(course) => {
                prop_assert!(course.validate().is_ok(), "accepted but invalid: {course:?}");
            }
        }
    }

    #[test]
    fn checkpoint(e in edits()) {
        let text = apply(&checkpoint_text(), &e);
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(ga::checkpoint::FILE_NAME), &text).unwrap();
        match ga::Search::resume("fuzz", dir.path()) {
            Err(err) => named(&err)?,
            // An accepted checkpoint goes on: its next generation is asked.
            Ok(mut search) => {
                if let Some(ask) = search.ask() {
                    prop_assert!(ask.candidates.len() <= 8);
                    let f = vec![0.5; ask.candidates.len()];
                    if let Err(err) = search.tell(ask.generation, &f) {
                        named(&err)?;
                    }
                }
            }
        }
    }

    #[test]
    fn gait_genes(e in edits()) {
        let text = apply(&gait_json(), &e);
        let parsed = serde_json::from_slice::<serde_json::Value>(&text)
            .map_err(|e| e.to_string())
            .and_then(|v| {
                serde_json::from_value::<CpgParams>(v.get("params").cloned().unwrap_or(v))
                    .map_err(|e| e.to_string())
            });
        match parsed {
            Err(msg) => named(&msg)?,
            // Deserialised genes are validated: within Table 3's bounds.
            Ok(p) => prop_assert!(CpgParams::new(p.genes()).is_ok()),
        }
    }

    /// A run's spec (evolve.json), as a resumed run or a Ray worker reads it.
    #[test]
    fn experiment_spec(e in edits()) {
        let seed = include_str!("readers_fuzz/evolve.json");
        let text = apply(seed, &e);
        let model = nao_sim::nao::model().unwrap();
        if let Err(err) = nao_cpg_cli::commands::evolve::fitness_of_settings(
            &String::from_utf8_lossy(&text),
            model,
        ) {
            named(&format!("{err:#}"))?;
        }
    }

    /// A gait file with its spec, replay and provenance, as `walk --params` reads it.
    #[test]
    fn gait_file(e in edits()) {
        let text = apply(include_str!("../gaits/gyro-gait.json"), &e);
        match nao_walk::spec::GaitFile::from_json(&String::from_utf8_lossy(&text)) {
            Err(err) => named(&err)?,
            // An accepted file replays a walk whose settings check, or are refused by name.
            Ok(gait) => {
                if let Err(err) = gait.replay_walk().config() {
                    named(&err)?;
                }
            }
        }
    }

    #[test]
    fn controller_frames(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let mut frame = bytes;
        if let Err(err) = cpg_link::decode::<cpg_link::Request>(&mut frame) {
            named(&err)?;
        }
        let mut acc = cpg_link::Accumulator::new();
        for b in frame {
            if let Some(Ok(f)) = acc.push(b) {
                let _ = cpg_link::decode::<cpg_link::Reply>(f);
            }
        }
    }
}

proptest! {
    #![proptest_config(cases(24))]

    /// The command reads a gait file as a user gives it: a damaged one exits with its name on
    /// stderr, never with a panic.
    #[test]
    fn gait_file_on_the_command_line(e in edits()) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("gait.json");
        std::fs::write(&path, apply(&gait_json(), &e)).unwrap();
        let out = common::nao_cpg(
            Path::new("."),
            &["network", "--params", path.to_str().unwrap(), "--seconds", "0.05", "--csv", "-"],
        );
        prop_assert_ne!(out.status.code(), Some(101), "panicked: {}", String::from_utf8_lossy(&out.stderr));
        if !out.status.success() {
            let stderr = String::from_utf8_lossy(&out.stderr);
            prop_assert!(stderr.contains("gait.json"), "the file is not named: {stderr}");
        }
    }
}
