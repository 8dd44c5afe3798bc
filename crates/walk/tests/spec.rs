//! The experiment spec: defaults, round trips, named errors, the checkpoint identity, and
//! that a spec's fitness is the fitness built by hand.

use cpg_core::{ControllerConfig, CpgParams};
use ga::Fitness;
use nao_walk::spec::{
    Courses, Experiment, Feedback, GaitFile, Ground, Preset, RandomCourse, SearchSpec, Shaping,
    WalkSpec,
};
use nao_walk::{WalkConfig, WalkFitness};

fn spec_error(text: &str) -> String {
    Experiment::from_json(text).unwrap_err().to_string()
}

#[test]
fn an_empty_spec_is_the_papers_evaluation() {
    let e = Experiment::from_json(r#"{"version": 1, "search": {}}"#).unwrap();
    let config = e.walk.config().unwrap();
    let paper = WalkConfig {
        control: ControllerConfig::open_loop(),
        ..WalkConfig::default()
    };
    // WalkConfig has no PartialEq (its simulation options hold the body's joint lists).
    assert_eq!(format!("{config:?}"), format!("{paper:?}"));
    let search = e.search.unwrap();
    assert_eq!(search.ga, ga::GaConfig::default());
    assert_eq!(search.courses, None);
}

#[test]
fn a_spec_reads_back_what_it_writes() {
    let e = Experiment::search(
        WalkSpec {
            seconds: 8.0,
            feedback: Feedback {
                gyro: 0.06,
                reset_method: cpg_core::ResetMethod::Jump,
                ..Feedback::PAPER
            },
            ground: Ground::Random(RandomCourse {
                seed: 3,
                obstacles: 4,
                ..RandomCourse::default()
            }),
            pushes: vec![nao_walk::Push::blow(2.0, [1.0, 0.0, 0.0])],
            ..WalkSpec::default()
        },
        SearchSpec {
            courses: Some(Courses {
                count: 3,
                course: RandomCourse::default(),
            }),
            ..SearchSpec::default()
        },
    );
    let back = Experiment::from_json(&e.to_json()).unwrap();
    assert_eq!(back, e);
    assert_eq!(back.canonical(), e.canonical());
    // The ground of a file is the course the recipe draws.
    let drawn = e.walk.ground.course().unwrap();
    assert_eq!(drawn.obstacles.len(), 4);
}

#[test]
fn bad_specs_are_named() {
    assert!(spec_error(r#"{"walk": {}}"#).contains("no \"version\""));
    assert!(spec_error(r#"{"version": 2}"#).contains("version 2"));
    assert!(spec_error(r#"{"version": 1, "walk": {"secnds": 8}}"#).contains("secnds"));
    assert!(spec_error(r#"{"version": 1, "walk": {"seconds": -1}}"#).contains("seconds"));
    assert!(spec_error(r#"{"version": 1, "walk": {"physics": {"dt": 0.5}}}"#).contains("dt"));
    assert!(
        spec_error(r#"{"version": 1, "walk": {"feedback": {"gyro": 7}}}"#).contains("k_g"),
        "{}",
        spec_error(r#"{"version": 1, "walk": {"feedback": {"gyro": 7}}}"#)
    );
    assert!(
        spec_error(r#"{"version": 1, "walk": {"ground": {"kind": "random", "max_height_m": 1}}}"#)
            .contains("max_height_m")
    );
    assert!(spec_error(r#"{"version": 1, "walk": {"ground": {"kind": "lava"}}}"#).contains("lava"));
    assert!(
        spec_error(r#"{"version": 1, "search": {"fitness": {"gamma": 2000}}}"#).contains("gamma")
    );
    assert!(
        spec_error(r#"{"version": 1, "search": {"fitness": {"perturbed_runs": 0}}}"#)
            .contains("perturbed_runs")
    );
    assert!(spec_error(r#"{"version": 1, "search": {"ga": {"population": 0}}}"#).contains("ga"));
    assert!(
        spec_error(
            r#"{"version": 1, "search": {"ga": {"crossover": {"kind": "blend", "alpha": -1}}}}"#
        )
        .contains("ga")
    );
    assert!(spec_error("[1, 2").starts_with("invalid spec"));
}

#[test]
fn the_problem_is_the_evaluation_and_the_body_not_the_ga() {
    let base = Experiment::search(WalkSpec::default(), SearchSpec::default());
    let name = |e: &Experiment| e.problem("<robot/>");
    let mut other_ga = base.clone();
    other_ga.search.as_mut().unwrap().ga.population = 40;
    assert_eq!(
        name(&base),
        name(&other_ga),
        "the GA's settings live in the checkpoint"
    );
    let mut longer = base.clone();
    longer.walk.seconds = 8.0;
    let mut shaped = base.clone();
    shaped.search.as_mut().unwrap().fitness.clearance_m = 0.01;
    let mut coursed = base.clone();
    coursed.search.as_mut().unwrap().courses = Some(Courses::default());
    let mut physics = base.clone();
    physics.walk.physics.dt = 0.001;
    let names = [
        name(&base),
        name(&longer),
        name(&shaped),
        name(&coursed),
        name(&physics),
        base.problem("<robot name=\"other\"/>"),
    ];
    for (i, a) in names.iter().enumerate() {
        for b in &names[i + 1..] {
            assert_ne!(a, b);
        }
    }
    // Pinned: a change of the canonical form (a new field, another default) is a new problem,
    // and must be a deliberate one.
    assert_eq!(
        name(&base),
        Experiment::from_json(r#"{"version": 1, "search": {}}"#)
            .unwrap()
            .problem("<robot/>")
    );
}

#[test]
fn a_specs_fitness_is_the_fitness_built_by_hand() {
    let model = nao_sim::nao::model().unwrap();
    let spec = Experiment::from_json(
        r#"{"version": 1, "walk": {"seconds": 4}, "search": {"fitness": {"gamma": 10}}}"#,
    )
    .unwrap();
    let by_spec = spec.fitness(model.clone()).unwrap();
    let by_hand = WalkFitness {
        shaping: Shaping {
            gamma: 10.0,
            ..Shaping::default()
        },
        ..WalkFitness::paper(
            model,
            WalkConfig {
                seconds: 4.0,
                control: ControllerConfig::open_loop(),
                ..WalkConfig::default()
            },
        )
    };
    let genes: Vec<f64> = CpgParams::TABLE_4.genes().map(f64::from).to_vec();
    assert_eq!(
        by_spec.evaluate(&genes, 0).unwrap().to_bits(),
        by_hand.evaluate(&genes, 0).unwrap().to_bits()
    );
}

#[test]
fn gait_files_replay_their_walk() {
    // Bare genes: the paper's feedback on flat ground.
    let bare = GaitFile::from_json(&serde_json::to_string(&CpgParams::TABLE_4).unwrap()).unwrap();
    assert_eq!(bare.replay_walk().feedback, Feedback::PAPER);
    assert!(!bare.knows_its_walk());
    // A search's best: its walk on its first course.
    let spec = Experiment::search(
        WalkSpec::default(),
        SearchSpec {
            courses: Some(Courses {
                count: 2,
                course: RandomCourse {
                    seed: 9,
                    ..RandomCourse::default()
                },
            }),
            ..SearchSpec::default()
        },
    );
    let best = GaitFile {
        spec: Some(spec),
        ..GaitFile::bare(CpgParams::TABLE_4)
    };
    let back = GaitFile::from_json(&best.to_json()).unwrap();
    assert_eq!(back, best);
    match back.replay_walk().ground {
        Ground::Random(c) => assert_eq!(c.seed, 9),
        other => panic!("replays {other:?}"),
    }
    // The best preset is the default search's seed-3 best, open loop, at the default physics.
    let preset = Preset::Best.gait();
    assert_eq!(preset.replay_walk().feedback, Feedback::default());
    assert_eq!(preset.replay_walk().physics, nao_sim::Physics::default());
    assert!(preset.knows_its_walk());
    assert_eq!(Preset::Table4.gait().params, CpgParams::TABLE_4);
    let bad = GaitFile::from_json(r#"{"params": {"kf": 1}}"#).unwrap_err();
    assert!(bad.to_string().contains("missing field"), "{bad}");
}

#[test]
fn a_misspelt_ga_setting_is_named_not_ignored() {
    for text in [
        r#"{"version": 1, "search": {"ga": {"populaton": 3}}}"#,
        r#"{"version": 1, "search": {"ga": {"convergence": {"windw": 3}}}}"#,
        r#"{"version": 1, "search": {"ga": {"mutation": {"kind": "gaussian", "sgma": 0.2}}}}"#,
    ] {
        let err = spec_error(text);
        assert!(err.contains("unknown field"), "{text}: {err}");
    }
}
