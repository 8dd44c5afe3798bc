//! A run interrupted after any generation and resumed from its checkpoint
//! ends exactly as the uninterrupted run; a finished generation is never
//! lost when an evaluation fails.

use std::sync::atomic::{AtomicBool, Ordering};

use ga::{Bounds, Checkpoint, Ga, GaConfig, GaError, evaluation_seed};

fn fitness(g: &[f64], _seed: u64) -> Result<f64, String> {
    Ok(3.0
        - g.iter()
            .enumerate()
            .map(|(i, x)| (x - 0.05 * i as f64).powi(2))
            .sum::<f64>())
}

fn config() -> GaConfig {
    GaConfig {
        population: 30,
        generations: 12,
        seed: 9,
        ..GaConfig::default()
    }
}

fn bounds() -> Bounds {
    Bounds::new(vec![(-1.0, 1.0); 6]).unwrap()
}

#[test]
fn resuming_after_a_failure_at_any_generation_ends_like_an_uninterrupted_run() {
    let whole = Ga::new(config(), bounds(), "resume")
        .unwrap()
        .run(&fitness, None, &mut |_| {})
        .unwrap();
    for fail_at in [1, 5, 11] {
        let dir = tempfile::tempdir().unwrap();
        // Fails on the 8th individual of generation `fail_at`.
        let poison = evaluation_seed(config().seed, fail_at, 7);
        let failing = |g: &[f64], seed: u64| {
            if seed == poison {
                Err("boom".to_string())
            } else {
                fitness(g, seed)
            }
        };
        let err = Ga::new(config(), bounds(), "resume")
            .unwrap()
            .run(&failing, Some(dir.path()), &mut |_| {})
            .unwrap_err();
        assert!(
            matches!(err, GaError::Fitness(ref m) if m == "boom"),
            "{err}"
        );
        let cp = Checkpoint::read(dir.path()).unwrap();
        assert_eq!(
            cp.generation,
            fail_at - 1,
            "the last complete generation is kept"
        );
        let resumed = Ga::resume("resume", &fitness, dir.path(), &mut |_| {}).unwrap();
        assert_eq!(resumed.best, whole.best, "failure at {fail_at}");
        assert_eq!(resumed.population, whole.population, "failure at {fail_at}");
        let bests = |o: &ga::Outcome| {
            o.history
                .iter()
                .map(|s| s.best.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bests(&resumed), bests(&whole));
    }
}

#[test]
fn resuming_a_finished_run_returns_its_result() {
    let dir = tempfile::tempdir().unwrap();
    let done = Ga::new(config(), bounds(), "resume")
        .unwrap()
        .run(&fitness, Some(dir.path()), &mut |_| {})
        .unwrap();
    let called = AtomicBool::new(false);
    let spy = |g: &[f64], s: u64| {
        called.store(true, Ordering::Relaxed);
        fitness(g, s)
    };
    let again = Ga::resume("resume", &spy, dir.path(), &mut |_| {}).unwrap();
    assert_eq!(again.best, done.best);
    assert!(!called.load(Ordering::Relaxed), "nothing is re-evaluated");
}
