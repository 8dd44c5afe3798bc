//! The robust fitness: each course scored over perturbed walks, their mean or their worst.

use cpg_core::ControllerConfig;
use nao_walk::spec::Shaping;
use nao_walk::{KeepBy, Robust, WalkConfig, WalkFitness, ensemble, walk};

mod common;

/// The walks these tests score: 4 s, open loop, on the built-in NAO.
fn short_walks() -> (nao_sim::RobotModel, WalkConfig) {
    let config = WalkConfig {
        seconds: 4.0,
        control: ControllerConfig::open_loop(),
        ..WalkConfig::default()
    };
    (nao_sim::nao::model().unwrap(), config)
}

/// The walks of the searches with the gyro: 16 s, the gyro feedback (gain 0.06) alone.
fn gyro_walks() -> WalkConfig {
    use nao_walk::spec::{Feedback, WalkSpec};
    WalkSpec {
        feedback: Feedback {
            gyro: 0.06,
            ..Feedback::OPEN_LOOP
        },
        ..WalkSpec::default()
    }
    .config()
    .unwrap()
}

/// A search's best under the steps rule (gyro 0.06, γ = 20, seed 0).
const SEED_0_BEST: [f32; 11] = [
    0.2403041,
    0.2374181,
    0.40615022,
    0.092341304,
    0.09085391,
    0.013923035,
    0.04188216,
    -0.7288122,
    0.8360447,
    -0.3572232,
    1.905005,
];

/// The metrics of `params` walked with each of the perturbations `runs`, one by one.
fn walked(
    fitness: &WalkFitness,
    params: cpg_core::CpgParams,
    runs: std::ops::RangeInclusive<usize>,
) -> Vec<nao_sim::WalkMetrics> {
    runs.map(|k| {
        let mut c = fitness.config.clone();
        c.pushes = ensemble::perturbation(k);
        walk(&fitness.model, params, &c, &mut |_| {})
            .unwrap()
            .metrics
    })
    .collect()
}

/// The paper's fitness on `config`, keeping by `keep_by` what holds in `keep_pushes` pushed
/// walks.
fn keeping(
    keep_by: KeepBy,
    keep_pushes: usize,
    model: &nao_sim::RobotModel,
    config: &WalkConfig,
) -> WalkFitness {
    WalkFitness {
        shaping: Shaping {
            keep_pushes,
            keep_by,
            ..Shaping::default()
        },
        ..WalkFitness::paper(model.clone(), config.clone())
    }
}

/// Eq. 6 (as `fitness` scores one walk) of `params` walked with each of the perturbations
/// `runs`, walked here one by one.
fn by_hand(
    fitness: &WalkFitness,
    params: cpg_core::CpgParams,
    runs: std::ops::RangeInclusive<usize>,
) -> Vec<f64> {
    walked(fitness, params, runs)
        .iter()
        .map(|m| fitness.score(m))
        .collect()
}

#[test]
fn perturbed_runs_score_the_mean_or_the_worst_of_the_pushed_walks() {
    let (model, config) = short_walks();
    let params = common::walking_gait();
    let fitness = |perturbed_runs, robust| WalkFitness {
        shaping: Shaping {
            fall_credit: 0.5,
            perturbed_runs,
            robust,
            ..Shaping::default()
        },
        ..WalkFitness::paper(model.clone(), config.clone())
    };
    let by_hand = by_hand(&fitness(1, Robust::Mean), params, 0..=2);
    println!("the three walks score {by_hand:?}");
    let mean = fitness(3, Robust::Mean).per_course(params).unwrap()[0];
    let worst = fitness(3, Robust::Worst).per_course(params).unwrap()[0];
    let nominal = fitness(1, Robust::Worst).per_course(params).unwrap()[0];
    assert_eq!(nominal, by_hand[0], "one run is the nominal walk alone");
    assert!((mean - by_hand.iter().sum::<f64>() / 3.0).abs() < 1e-12);
    let min = by_hand.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(worst, min.max(0.0), "the worst, floored at 0");
    assert!(
        by_hand.iter().any(|&s| s != by_hand[0]),
        "the pushes should change the walk"
    );
}

#[test]
fn the_keep_score_is_the_worst_of_the_pushed_walks_and_only_asked_with_keep_pushes() {
    use ga::Fitness;
    let (model, config) = short_walks();
    let params = common::walking_gait();
    let genes: Vec<f64> = params.genes().map(f64::from).to_vec();
    let fitness = |keep_pushes| WalkFitness {
        shaping: Shaping {
            keep_pushes,
            ..Shaping::default()
        },
        ..WalkFitness::paper(model.clone(), config.clone())
    };
    assert!(
        !fitness(0).checks_kept(),
        "the paper's search checks nothing"
    );
    assert!(fitness(3).checks_kept());
    let pushed = by_hand(&fitness(0), params, 1..=3);
    println!("pushed runs 1-3 score {pushed:?}");
    let worst = pushed
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(0.0);
    assert_eq!(fitness(3).keep_score(&genes, 0).unwrap(), worst);
    // The nominal walk is not among them: its score is the fitness itself.
    assert_eq!(
        fitness(3).evaluate(&genes, 0).unwrap(),
        fitness(0).evaluate(&genes, 0).unwrap()
    );
}

#[test]
fn kept_by_falls_a_genome_is_kept_at_its_nominal_score_unless_a_pushed_walk_falls() {
    use ga::Fitness;
    let (model, config) = short_walks();
    let fitness = |keep_by| keeping(keep_by, 3, &model, &config);
    // A gait that stands the pushes, and one that falls (closed-loop-gait falls at 1.5 s open
    // loop).
    let stands = common::walking_gait();
    let falls = common::gait("closed-loop-gait");
    for (params, fell) in [(stands, false), (falls, true)] {
        let pushed = walked(&fitness(KeepBy::Falls), params, 1..=3);
        assert_eq!(pushed.iter().any(|m| m.fell), fell, "{pushed:?}");
        let genes: Vec<f64> = params.genes().map(f64::from).to_vec();
        let by_falls = fitness(KeepBy::Falls).keep_score(&genes, 0).unwrap();
        let by_score = fitness(KeepBy::Score).keep_score(&genes, 0).unwrap();
        if fell {
            assert_eq!((by_falls, by_score), (0.0, 0.0));
        } else {
            // No bound from the pushes: the kept score is the nominal one, where by score
            // it is the worst pushed walk's.
            assert_eq!(by_falls, f64::MAX);
            assert!(by_score < f64::MAX && by_score > 0.0, "{by_score}");
        }
    }
}

#[test]
fn kept_by_steps_a_slide_that_stands_the_pushes_is_not_kept() {
    use ga::Fitness;
    let (model, config) = short_walks();
    let fitness = |keep_by| keeping(keep_by, 3, &model, &config);
    // jump-gait steps; slide-gait stands the pushes without lifting a foot.
    for (name, stepping) in [("jump-gait", true), ("slide-gait", false)] {
        let params = common::gait(name);
        let runs = walked(&fitness(KeepBy::Steps), params, 0..=3);
        assert!(runs.iter().all(|m| !m.fell), "{name} falls: {runs:?}");
        assert_eq!(
            nao_walk::steps(&runs[0], config.seconds),
            stepping,
            "{name}: {} swings, slip {} of {} m",
            runs[0].swings,
            runs[0].forward_slip_m,
            runs[0].distance_m
        );
        let genes: Vec<f64> = params.genes().map(f64::from).to_vec();
        assert_eq!(
            fitness(KeepBy::Falls).keep_score(&genes, 0).unwrap(),
            f64::MAX,
            "{name}"
        );
        let by_steps = fitness(KeepBy::Steps).keep_score(&genes, 0).unwrap();
        assert_eq!(by_steps, if stepping { f64::MAX } else { 0.0 }, "{name}");
    }
}

#[test]
fn kept_by_steps_a_gait_that_stands_still_after_a_push_is_not_kept() {
    use ga::Fitness;
    // A search's best kept by falls (gyro 0.06 s, seed 0): 42 swings unpushed, 0 after a push.
    let params = cpg_core::CpgParams::new([
        0.282_945_07,
        0.238_697_71,
        0.114_260_3,
        0.049_067_635,
        0.338_870_05,
        0.123_036_06,
        0.080_632_19,
        -0.830_198_4,
        0.628_879_96,
        -0.329_586_8,
        1.976_831_3,
    ])
    .unwrap();
    let config = gyro_walks();
    let model = nao_sim::nao::model().unwrap();
    let fitness = |keep_by| keeping(keep_by, 1, &model, &config);
    let runs = walked(&fitness(KeepBy::Steps), params, 0..=1);
    let swings: Vec<usize> = runs.iter().map(|m| m.swings).collect();
    assert!(runs.iter().all(|m| !m.fell), "{runs:?}");
    assert!(swings[0] >= 8 && swings[1] < 8, "swings {swings:?}");
    let genes: Vec<f64> = params.genes().map(f64::from).to_vec();
    assert_eq!(
        fitness(KeepBy::Falls).keep_score(&genes, 0).unwrap(),
        f64::MAX
    );
    assert_eq!(fitness(KeepBy::Steps).keep_score(&genes, 0).unwrap(), 0.0);
}

#[test]
fn kept_at_a_finer_step_a_gait_that_loses_its_distance_there_is_not_kept() {
    use ga::Fitness;
    // Two searches' bests under the steps rule (gyro 0.06, γ = 20): seed 0's, which rigid
    // MuJoCo walks 86% as far, and seed 4's, which it walks 58% as far.
    let believed = SEED_0_BEST;
    let dropped = [
        0.35982603,
        0.48230153,
        0.4183886,
        0.057670057,
        0.47455823,
        0.12912798,
        0.45140466,
        -0.5332866,
        0.9165108,
        -0.4840111,
        1.2559878,
    ];
    let config = gyro_walks();
    let model = nao_sim::nao::model().unwrap();
    let fitness = |keep_fine_dt| {
        let mut f = keeping(KeepBy::Steps, 6, &model, &config);
        f.shaping.keep_fine_dt = keep_fine_dt;
        f
    };
    let genes = |g: [f32; 11]| g.map(f64::from).to_vec();
    // At the search's step both step through the six pushes.
    assert_eq!(
        fitness(0.0).keep_score(&genes(dropped), 0).unwrap(),
        f64::MAX
    );
    // At 1 ms the first push costs the dropped one over 40% of its distance.
    let mut fine = config.clone();
    fine.sim.physics.dt = 0.001;
    fine.pushes = ensemble::perturbation(1);
    let params = cpg_core::CpgParams::new(dropped).unwrap();
    let pushed = walk(&model, params, &fine, &mut |_| {}).unwrap().metrics;
    let nominal = walked(&fitness(0.0), params, 0..=0)[0].distance_m;
    assert!(
        pushed.distance_m < nao_walk::MIN_FINE_SHARE * nominal,
        "{} of {nominal} m at 1 ms",
        pushed.distance_m
    );
    assert_eq!(fitness(0.001).keep_score(&genes(dropped), 0).unwrap(), 0.0);
    assert_eq!(
        fitness(0.001).keep_score(&genes(believed), 0).unwrap(),
        f64::MAX
    );
}

#[test]
fn the_keep_check_reuses_the_walks_the_fitness_made_and_gives_them_out_bit_for_bit() {
    use ga::Fitness;
    // It steps through its pushes.
    let params = cpg_core::CpgParams::new(SEED_0_BEST).unwrap();
    let (model, config) = (nao_sim::nao::model().unwrap(), gyro_walks());
    let genes: Vec<f64> = params.genes().map(f64::from).to_vec();
    let fitness = || keeping(KeepBy::Steps, 2, &model, &config);
    let fresh = fitness();
    let (score, kept) = (
        fresh.evaluate(&genes, 0).unwrap(),
        fresh.keep_score(&genes, 0).unwrap(),
    );
    // The same figures when the nominal walk comes from the memo: the fitness walked it first.
    let used = fitness();
    assert!(used.walked(params, 0, 0).is_none());
    assert_eq!(used.evaluate(&genes, 0).unwrap().to_bits(), score.to_bits());
    let nominal = used.walked(params, 0, 0).expect("the nominal walk is kept");
    assert_eq!(
        used.keep_score(&genes, 0).unwrap().to_bits(),
        kept.to_bits()
    );
    // What it gives out is each walk made by hand, but its torso path.
    let by_hand = walked(&used, params, 0..=2);
    assert_eq!(
        nao_sim::WalkMetrics {
            torso_path: Vec::new(),
            ..by_hand[0].clone()
        },
        nominal
    );
    assert_eq!(kept, f64::MAX, "it steps through both pushes");
    for (k, m) in by_hand.iter().enumerate() {
        let w = used
            .walked(params, 0, k)
            .expect("each run the check walked is kept");
        assert_eq!(w.distance_m.to_bits(), m.distance_m.to_bits(), "run {k}");
    }
    assert!(used.walked(params, 1, 0).is_none() && used.walked(params, 0, 3).is_none());
}
