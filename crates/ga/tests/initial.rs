//! A run started from given individuals: they are generation 0's first
//! members, the rest is the random population `run` would draw, and bad
//! ones are named errors.

use ga::{Bounds, Ga, GaConfig, GaError};

fn fitness(g: &[f64], _seed: u64) -> Result<f64, String> {
    Ok(-g.iter().map(|x| (x - 0.3).powi(2)).sum::<f64>())
}

fn ga() -> Ga {
    let config = GaConfig {
        population: 20,
        generations: 3,
        seed: 4,
        ..GaConfig::default()
    };
    Ga::new(config, Bounds::new(vec![(-1.0, 1.0); 4]).unwrap(), "p").unwrap()
}

#[test]
fn the_given_individuals_start_the_run_and_the_best_is_kept() {
    let optimum = vec![0.3; 4];
    let mut first = Vec::new();
    let outcome = ga()
        .run_from(&fitness, std::slice::from_ref(&optimum), None, &mut |p| {
            if p.stats.generation == 0 {
                first.push(p.best.clone());
            }
        })
        .unwrap();
    assert_eq!(
        first[0].genes, optimum,
        "generation 0's best is the optimum given"
    );
    assert_eq!(first[0].fitness, 0.0);
    assert_eq!(outcome.best.genes, optimum, "elitism keeps it to the end");
}

#[test]
fn no_given_individual_is_the_random_run() {
    let a = ga().run(&fitness, None, &mut |_| {}).unwrap();
    let b = ga().run_from(&fitness, &[], None, &mut |_| {}).unwrap();
    assert_eq!(a.best.genes, b.best.genes);
    assert_eq!(a.history.len(), b.history.len());
    for (x, y) in a.history.iter().zip(&b.history) {
        assert_eq!(x.mean.to_bits(), y.mean.to_bits());
    }
}

#[test]
fn bad_initial_individuals_are_named() {
    let err = |initial: Vec<Vec<f64>>| match ga().run_from(&fitness, &initial, None, &mut |_| {}) {
        Err(e @ GaError::InvalidInitial { .. }) => e.to_string(),
        other => panic!("expected InvalidInitial, got {other:?}"),
    };
    assert!(err(vec![vec![0.0; 3]]).contains("3 genes, the bounds have 4"));
    let e = err(vec![vec![0.0; 4], vec![0.0, f64::NAN, 0.0, 0.0]]);
    assert!(
        e.contains("individual 1") && e.contains("gene 1 = NaN"),
        "{e}"
    );
    assert!(err(vec![vec![0.0, 0.0, 1.5, 0.0]]).contains("gene 2 = 1.5 is outside [-1, 1]"));
    assert!(err(vec![vec![0.0; 4]; 21]).contains("21 given, more than the population of 20"));
}
