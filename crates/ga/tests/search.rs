//! With the paper's settings the GA climbs: on an 11-gene landscape with
//! many local optima it ends near the global optimum, its best fitness
//! never decreases (elitism), and a flat landscape stops it early.
//!
//! The default mutation (a uniform redraw) explores; Gaussian mutation
//! refines. On this smooth landscape the Gaussian run lands within 0.1 of
//! the optimum in every gene, the uniform run close in fitness only.

use ga::{Bounds, Ga, GaConfig, Mutation};

#[test]
fn finds_the_optimum_of_a_rastrigin_like_landscape() {
    for (mutation, fine) in [
        (Mutation::Gaussian { sigma: 0.1 }, true),
        (Mutation::Uniform, false),
    ] {
        climb(mutation, fine);
    }
}

fn climb(mutation: Mutation, fine: bool) {
    let target: Vec<f64> = (0..11).map(|i| -0.5 + 0.1 * i as f64).collect();
    let t = target.clone();
    let fitness = move |g: &[f64], _s: u64| {
        let r: f64 = g
            .iter()
            .zip(&t)
            .map(|(x, c)| (x - c).powi(2) + 0.02 * (1.0 - (20.0 * (x - c)).cos()))
            .sum();
        // Zero far from the optimum, as when a gait falls.
        Ok((2.0 - r).max(0.0))
    };
    let config = GaConfig {
        generations: 60,
        seed: 3,
        mutation,
        ..GaConfig::default()
    };
    let out = Ga::new(config, Bounds::new(vec![(-1.0, 1.0); 11]).unwrap(), "r")
        .unwrap()
        .run(&fitness, None, &mut |_| {})
        .unwrap();
    let worst = out
        .best
        .genes
        .iter()
        .zip(&target)
        .map(|(x, c)| (x - c).abs())
        .fold(0.0, f64::max);
    let first = out.history[0].best;
    println!(
        "{mutation:?}: best fitness {first:.3} -> {:.3} of 2, worst gene off by {worst:.3}",
        out.best.fitness
    );
    assert!(out.best.fitness > 1.8, "{mutation:?}: {}", out.best.fitness);
    assert!(
        !fine || worst < 0.1,
        "best genes {:?} after {} generations",
        out.best.genes,
        out.history.len()
    );
    for w in out.history.windows(2) {
        assert!(w[1].best >= w[0].best, "elitism keeps the best");
    }
}

#[test]
fn a_flat_landscape_converges_early() {
    let fitness = |_: &[f64], _s: u64| Ok(1.0);
    let config = GaConfig {
        population: 10,
        generations: 50,
        ..GaConfig::default()
    };
    let out = Ga::new(config, Bounds::new(vec![(0.0, 1.0)]).unwrap(), "flat")
        .unwrap()
        .run(&fitness, None, &mut |_| {})
        .unwrap();
    assert!(out.converged);
    assert_eq!(
        out.history.len(),
        GaConfig::default().convergence.window,
        "stops after one window"
    );
    // All zero (every individual falls) is not convergence.
    let zero = |_: &[f64], _s: u64| Ok(0.0);
    let config = GaConfig {
        population: 10,
        generations: 15,
        ..GaConfig::default()
    };
    let out = Ga::new(config, Bounds::new(vec![(0.0, 1.0)]).unwrap(), "zero")
        .unwrap()
        .run(&zero, None, &mut |_| {})
        .unwrap();
    assert!(!out.converged && out.history.len() == 15);
}
