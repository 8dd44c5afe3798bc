//! A fixed seed gives a bit-identical run at 1, 2 and 4 threads.

use ga::{Bounds, Ga, GaConfig, Outcome};

/// A bumpy 11-gene landscape whose evaluation takes a data-dependent
/// amount of work, so that threads finish out of order.
fn fitness(g: &[f64], seed: u64) -> Result<f64, String> {
    let mut f = 10.0;
    for (i, x) in g.iter().enumerate() {
        let c = 0.1 * i as f64;
        f -= (x - c).powi(2) - 0.1 * (12.0 * x).cos();
    }
    let spin = (g[0].abs() * 1e4) as u64 % 2000;
    let mut acc = seed;
    for _ in 0..spin {
        acc = acc.rotate_left(7) ^ 0x9E37;
    }
    Ok(f + (acc & 1) as f64 * 1e-9)
}

fn run(threads: usize) -> Outcome {
    let config = GaConfig {
        population: 60,
        generations: 15,
        seed: 42,
        ..GaConfig::default()
    };
    let bounds = Bounds::new(vec![(-1.0, 1.0); 11]).unwrap();
    let ga = Ga::new(config, bounds, "determinism").unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| ga.run(&fitness, None, &mut |_| {}))
        .unwrap()
}

#[test]
fn the_same_seed_gives_the_same_bits_at_any_thread_count() {
    let one = run(1);
    for threads in [2, 4] {
        let other = run(threads);
        assert_eq!(one.best, other.best, "{threads} threads");
        assert_eq!(one.population, other.population, "{threads} threads");
        for (a, b) in one.history.iter().zip(&other.history) {
            assert_eq!(
                (a.best.to_bits(), a.mean.to_bits()),
                (b.best.to_bits(), b.mean.to_bits())
            );
        }
    }
    // And the run did something: the best improved on the first generation.
    assert!(one.history.last().unwrap().best_so_far > one.history[0].best + 0.1);
}

#[test]
fn different_seeds_give_different_runs() {
    let config = GaConfig {
        population: 20,
        generations: 3,
        seed: 1,
        ..GaConfig::default()
    };
    let bounds = Bounds::new(vec![(-1.0, 1.0); 11]).unwrap();
    let a = Ga::new(config, bounds.clone(), "p")
        .unwrap()
        .run(&fitness, None, &mut |_| {})
        .unwrap();
    let config = GaConfig { seed: 2, ..config };
    let b = Ga::new(config, bounds, "p")
        .unwrap()
        .run(&fitness, None, &mut |_| {})
        .unwrap();
    assert_ne!(a.population, b.population);
}
