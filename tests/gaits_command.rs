//! gaits/: its table is what `nao-cpg gaits` makes of the files, and every file's figures are
//! what its replay walks today.

mod common;

use common::{ok, repo_root};

#[test]
fn the_gaits_table_is_generated_from_the_files() {
    let root = repo_root();
    let printed = ok(&root, &["gaits", "gaits"]);
    let committed = std::fs::read_to_string(root.join("gaits/README.md")).unwrap();
    assert_eq!(
        printed, committed,
        "gaits/README.md is stale: run `nao-cpg gaits gaits --measure --write`"
    );
}

#[test]
fn every_gait_replays_the_figures_its_file_records() {
    let root = repo_root();
    let mut names: Vec<_> = std::fs::read_dir(root.join("gaits"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    names.sort();
    assert!(names.len() >= 9, "{names:?}");
    for path in names {
        let file: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let walked: serde_json::Value = serde_json::from_str(&ok(
            &root,
            &["walk", "--params", path.to_str().unwrap(), "--json"],
        ))
        .unwrap();
        let recorded = &file["metrics"];
        for key in [
            "distance_m",
            "velocity_mps",
            "lateral_deviation_m",
            "fell",
            "swings",
            "forward_slip_m",
            "swing_advance_m",
        ] {
            assert_eq!(walked[key], recorded[key], "{}: {key}", path.display());
        }
        assert!(
            file["provenance"]["command"].is_string(),
            "{}",
            path.display()
        );
        assert!(
            file["replay"]["physics"]["dt"].is_number(),
            "{}",
            path.display()
        );
    }
}

#[test]
fn a_gait_file_is_the_spec_of_its_own_search() {
    // evolve --print-spec of the command the gait records is the spec it carries.
    let root = repo_root();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("gaits/jump-gait.json")).unwrap())
            .unwrap();
    let command = file["provenance"]["command"].as_str().unwrap();
    let mut args: Vec<&str> = command.split_whitespace().skip(1).collect();
    args.push("--print-spec");
    let mut printed: serde_json::Value = serde_json::from_str(&ok(&root, &args)).unwrap();
    // Evolved at the old 15 ms step and with Rapier's own contact, which the spec records.
    let physics = &file["spec"]["walk"]["physics"];
    assert_eq!(
        (
            &physics["contact_frequency_hz"],
            &physics["contact_damping_ratio"]
        ),
        (&serde_json::json!(60.0), &serde_json::json!(10.0))
    );
    for name in [
        "dt",
        "control_period_s",
        "contact_frequency_hz",
        "contact_damping_ratio",
    ] {
        printed["walk"]["physics"][name] = physics[name].clone();
    }
    // A setting added after the file was written, inert without stabilization passes.
    assert_eq!(physics["stabilization_iterations"], 0);
    // One added after it, at its default: the paper's selection by fitness.
    let ga = printed["search"]["ga"].as_object_mut().unwrap();
    assert_eq!(ga.remove("select_by"), Some(serde_json::json!("fitness")));
    assert_eq!(printed, file["spec"]);
}
