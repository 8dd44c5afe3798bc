//! The robust fitness: each course scored over perturbed walks, their mean or their worst.

use cpg_core::ControllerConfig;
use nao_walk::spec::Shaping;
use nao_walk::{Robust, WalkConfig, WalkFitness, ensemble, walk};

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

/// Eq. 6 (as `fitness` scores one walk) of `params` walked with each of the perturbations
/// `runs`, walked here one by one.
fn by_hand(
    fitness: &WalkFitness,
    params: cpg_core::CpgParams,
    runs: std::ops::RangeInclusive<usize>,
) -> Vec<f64> {
    runs.map(|k| {
        let mut c = fitness.config.clone();
        c.pushes = ensemble::perturbation(k);
        let out = walk(&fitness.model, params, &c, &mut |_| {}).unwrap();
        fitness.score(&out.metrics)
    })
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
