//! The ask/tell search is the run: evaluated anywhere, in any order, resumed from any
//! checkpoint, it ends as `Ga::run` does; genes known from the generation before are not asked
//! again, and fitness that does not fit what was asked is refused.

use std::collections::HashSet;
use std::sync::Mutex;

use ga::{Bounds, Fitness, Ga, GaConfig, GaError, Mutation, Outcome, Search};

fn bowl(g: &[f64]) -> f64 {
    3.0 - g
        .iter()
        .enumerate()
        .map(|(i, x)| (x - 0.05 * i as f64).powi(2))
        .sum::<f64>()
}

/// A fitness of the genes alone that remembers which genes it was asked, per generation.
struct Counting {
    seed_free: bool,
    calls: Mutex<Vec<Vec<u64>>>,
}

impl Fitness for Counting {
    fn evaluate(&self, genes: &[f64], _seed: u64) -> Result<f64, String> {
        self.calls
            .lock()
            .unwrap()
            .push(genes.iter().map(|g| g.to_bits()).collect());
        Ok(bowl(genes))
    }
    fn depends_on_seed(&self) -> bool {
        !self.seed_free
    }
}

fn config() -> GaConfig {
    GaConfig {
        population: 24,
        generations: 10,
        seed: 5,
        // Few mutations, so that many children are copies of a parent.
        mutation_probability: 0.02,
        mutation: Mutation::Uniform,
        ..GaConfig::default()
    }
}

fn ga() -> Ga {
    Ga::new(
        config(),
        Bounds::new(vec![(-1.0, 1.0); 5]).unwrap(),
        "ask/tell",
    )
    .unwrap()
}

/// The result without the wall-clock times and evaluation counts, which are not part of it.
fn result(mut o: Outcome) -> Outcome {
    for s in &mut o.history {
        s.seconds = 0.0;
        s.evaluations = 0;
    }
    o
}

#[test]
fn an_ask_tell_loop_evaluating_in_reverse_order_ends_as_run_does() {
    let fitness = |g: &[f64], seed: u64| Ok(bowl(g) + (seed % 7) as f64 * 1e-3);
    let whole = ga().run(&fitness, None, &mut |_| {}).unwrap();
    let mut search = ga().start(&[]).unwrap();
    let mut asked = 0;
    while let Some(ask) = search.ask() {
        assert_eq!(
            ask.candidates.len(),
            config().population,
            "nothing is reused"
        );
        let mut values = vec![0.0; ask.candidates.len()];
        for (i, c) in ask.candidates.iter().enumerate().rev() {
            values[i] = fitness(&c.genes, c.seed).unwrap();
        }
        search.tell(ask.generation, &values).unwrap();
        asked += 1;
    }
    assert_eq!(asked, whole.history.len());
    assert_eq!(result(search.outcome().unwrap()), result(whole));
}

#[test]
fn reuse_asks_no_genes_twice_in_consecutive_generations_and_changes_nothing() {
    let plain = Counting {
        seed_free: false,
        calls: Mutex::new(Vec::new()),
    };
    let reusing = Counting {
        seed_free: true,
        calls: Mutex::new(Vec::new()),
    };
    let a = ga().run(&plain, None, &mut |_| {}).unwrap();
    let mut per_generation: Vec<HashSet<Vec<u64>>> = Vec::new();
    let b = ga()
        .run(&reusing, None, &mut |p| {
            let calls = std::mem::take(&mut *reusing.calls.lock().unwrap());
            assert_eq!(calls.len(), p.stats.evaluations);
            let set: HashSet<_> = calls.iter().cloned().collect();
            assert_eq!(
                set.len(),
                calls.len(),
                "the same genes twice in one generation"
            );
            if let Some(before) = per_generation.last() {
                assert!(
                    set.is_disjoint(before),
                    "generation {} asked genes of the one before",
                    p.stats.generation
                );
            }
            per_generation.push(set);
        })
        .unwrap();
    let evaluated: usize = b.history.iter().map(|s| s.evaluations).sum();
    let total = config().population * b.history.len();
    assert_eq!(plain.calls.lock().unwrap().len(), total);
    // At least the elite of every generation after the first is reused.
    assert!(
        evaluated <= total - (b.history.len() - 1),
        "{evaluated} of {total}"
    );
    assert_eq!(result(a), result(b));
}

#[test]
fn a_search_rebuilt_from_its_checkpoint_after_any_generation_ends_the_same() {
    let fitness = |g: &[f64], seed: u64| Ok(bowl(g) + (seed % 5) as f64 * 1e-3);
    let whole = result(ga().run(&fitness, None, &mut |_| {}).unwrap());
    for stop_after in [0, 3, 8] {
        let mut search = ga().start(&[]).unwrap();
        for _ in 0..=stop_after {
            let ask = search.ask().unwrap();
            let v = ga::evaluate_ask(&fitness, &ask).unwrap();
            search.tell(ask.generation, &v).unwrap();
        }
        let cp = search.checkpoint().unwrap();
        let mut resumed = Search::from_checkpoint(cp).unwrap();
        assert_eq!(resumed.generation(), stop_after + 1);
        while let Some(ask) = resumed.ask() {
            let v = ga::evaluate_ask(&fitness, &ask).unwrap();
            resumed.tell(ask.generation, &v).unwrap();
        }
        assert_eq!(
            result(resumed.outcome().unwrap()),
            whole,
            "after {stop_after}"
        );
    }
}

#[test]
fn fitness_for_another_generation_or_count_is_refused_and_changes_nothing() {
    let mut search = ga().start(&[]).unwrap();
    assert!(search.checkpoint().is_none() && search.outcome().is_none());
    let ask = search.ask().unwrap();
    let values: Vec<f64> = ask.candidates.iter().map(|c| bowl(&c.genes)).collect();
    let err = search.tell(1, &values).unwrap_err();
    assert!(
        matches!(err, GaError::Tell(ref m) if m.contains("generation 1") && m.contains("at generation 0")),
        "{err}"
    );
    let err = search.tell(0, &values[1..]).unwrap_err();
    assert!(
        matches!(err, GaError::Tell(ref m) if m.contains("23 fitness values for the 24")),
        "{err}"
    );
    assert_eq!(
        search.ask().unwrap(),
        ask,
        "asking again gives the same genomes"
    );
    search.tell(0, &values).unwrap();
    assert_eq!(search.generation(), 1);
    // Run to the end; then nothing is asked and a late answer is refused.
    while let Some(ask) = search.ask() {
        let v: Vec<f64> = ask.candidates.iter().map(|c| bowl(&c.genes)).collect();
        search.tell(ask.generation, &v).unwrap();
    }
    assert!(search.is_finished());
    let err = search.tell(search.generation(), &[]).unwrap_err();
    assert!(
        matches!(err, GaError::Tell(ref m) if m.contains("finished")),
        "{err}"
    );
}

#[test]
fn non_finite_fitness_counts_as_zero() {
    let mut search = ga().start(&[]).unwrap();
    let ask = search.ask().unwrap();
    let mut values = vec![1.0; ask.candidates.len()];
    values[3] = f64::NAN;
    values[4] = f64::INFINITY;
    search.tell(0, &values).unwrap();
    let pop = search.outcome().unwrap().population;
    assert_eq!(
        (pop[3].fitness, pop[4].fitness, pop[5].fitness),
        (0.0, 0.0, 1.0)
    );
}
