//! The physics defaults are chosen by this study: every gait shipped in gaits/ (the known
//! artifacts among them) and Table 4, walked open loop 7 times each (nominal and six small
//! pushes), at the default settings and at 1 ms.
//!
//! Agreement: falls within ±1 of 7 and median distance within ±10%. Three 1 ms references (4
//! and 8 PGS iterations, and 2 substeps) show how far 1 ms agrees with itself: a gait on the
//! edge of falling falls a different number of times at 1 ms with 4 or 8 iterations or 2
//! substeps, and no coarser setting can be held to more than that. So the falls of every gait
//! on which the references agree must agree with one of theirs; and the distance of every gait
//! that walks at 1 ms (at most 1 fall of 7), and whose distance the 4- and 8-iteration
//! references agree on, must agree with one of those two. A gait that falls in every run has
//! the distance of its fall, which the references themselves scatter. A 10 ms step must fail
//! the same check, or the check would not tell settings apart.

use cpg_core::{ControllerConfig, CpgParams};
use nao_sim::{Physics, SimOptions};
use nao_walk::ensemble::{EnsembleSummary, walk_perturbed};
use nao_walk::{WalkConfig, cpg_sim_options};

const RUNS: usize = 7;

fn gaits() -> Vec<(String, CpgParams)> {
    let docs = concat!(env!("CARGO_MANIFEST_DIR"), "/../../gaits");
    let mut files: Vec<_> = std::fs::read_dir(docs)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut gaits: Vec<(String, CpgParams)> = files
        .iter()
        .map(|p| {
            let v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, serde_json::from_value(v["params"].clone()).unwrap())
        })
        .collect();
    gaits.push(("Table 4".to_owned(), CpgParams::TABLE_4));
    gaits
}

fn ensemble(params: CpgParams, sim: SimOptions) -> EnsembleSummary {
    let model = nao_sim::nao::model().unwrap();
    let config = WalkConfig {
        control: ControllerConfig::open_loop(),
        sim,
        ..WalkConfig::default()
    };
    EnsembleSummary::of(&walk_perturbed(&model, params, &config, RUNS).unwrap())
}

fn at(dt: f32, substeps: usize, pgs_iterations: usize) -> SimOptions {
    SimOptions {
        physics: Physics {
            dt,
            substeps,
            pgs_iterations,
            ..Physics::default()
        },
        ..cpg_sim_options()
    }
}

fn falls_agree(a: &EnsembleSummary, b: &EnsembleSummary) -> bool {
    a.falls.abs_diff(b.falls) <= 1
}

fn distances_agree(a: &EnsembleSummary, b: &EnsembleSummary) -> bool {
    (a.median_distance_m - b.median_distance_m).abs() <= 0.1 * b.median_distance_m.abs()
}

/// The 1 ms references of one gait.
type References = [EnsembleSummary; 3];

/// Whether the references agree with each other on a gait's falls: it is not on the edge of
/// falling at 1 ms.
fn compares_falls(refs: &References) -> bool {
    refs.iter().all(|a| refs.iter().all(|b| falls_agree(a, b)))
}

/// Whether a gait's distance is held to the references': it walks at 1 ms and 1 ms agrees
/// with itself on it. The distance is that of 4 and 8 PGS iterations: 2 substeps move the
/// distances more (seed-3-gait: 1.383 m against 1.66 m), and a band that wide holds even a
/// 10 ms step.
fn compares_distance(refs: &References) -> bool {
    refs.iter().all(|r| r.falls <= 1) && compares_falls(refs) && distances_agree(&refs[1], &refs[0])
}

/// What the study found for one setting: the gaits whose falls or distance disagree with 1 ms.
fn disagreements(rows: &[(String, References)], setting: &[EnsembleSummary]) -> Vec<String> {
    rows.iter()
        .zip(setting)
        .filter_map(|((name, refs), s)| {
            let falls = !compares_falls(refs) || refs.iter().any(|r| falls_agree(s, r));
            let distance =
                !compares_distance(refs) || refs[..2].iter().any(|r| distances_agree(s, r));
            (!(falls && distance)).then(|| name.clone())
        })
        .collect()
}

#[test]
fn the_default_physics_agrees_with_1_ms_on_the_shipped_gaits() {
    let gaits = gaits();
    let mut rows = Vec::new();
    let (mut default, mut coarse) = (Vec::new(), Vec::new());
    for (name, params) in &gaits {
        let refs = [
            ensemble(*params, at(0.001, 1, 4)),
            ensemble(*params, at(0.001, 1, 8)),
            ensemble(*params, at(0.001, 2, 4)),
        ];
        let d = ensemble(*params, cpg_sim_options());
        let c = ensemble(
            *params,
            SimOptions {
                physics: Physics {
                    dt: 0.01,
                    ..Physics::default()
                },
                ..cpg_sim_options()
            },
        );
        let summary =
            |e: &EnsembleSummary| format!("{}/{RUNS} {:.3} m", e.falls, e.median_distance_m);
        println!(
            "{name:26} 1 ms (4 PGS, 8 PGS, 2 substeps): {} | default {} | 10 ms {}",
            refs.iter().map(summary).collect::<Vec<_>>().join(", "),
            summary(&d),
            summary(&c)
        );
        rows.push((name.clone(), refs));
        default.push(d);
        coarse.push(c);
    }
    let falls = rows.iter().filter(|(_, r)| compares_falls(r)).count();
    let distances = rows.iter().filter(|(_, r)| compares_distance(r)).count();
    println!(
        "1 ms agrees with itself on the falls of {falls} and the distance of {distances} of {} gaits",
        rows.len()
    );
    assert!(falls >= 8, "too few gaits to compare falls on");
    assert!(distances >= 4, "too few gaits to compare distances on");
    let off = disagreements(&rows, &default);
    assert!(off.is_empty(), "the default disagrees with 1 ms on {off:?}");
    let off = disagreements(&rows, &coarse);
    assert!(!off.is_empty(), "10 ms should disagree with 1 ms somewhere");
}
