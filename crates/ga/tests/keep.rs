//! A search that checks what it keeps: selection by the fitness (or by the keep rank), elites
//! and the reported best by the keep score (the lower of the fitness and `Fitness::keep_score`),
//! asked only of the few individuals that could be kept; reproducible as any run is.

use std::sync::atomic::{AtomicUsize, Ordering};

use ga::{Bounds, Fitness, Ga, GaConfig, Outcome, Search, SelectBy};

/// Two peaks: a high one at (0.7, 0.7) that the keep score says does not hold (a gait that
/// falls when pushed), and a lower one at (-0.5, -0.5) that does.
struct TwoPeaks {
    check: bool,
    keep_calls: AtomicUsize,
}

fn high(g: &[f64]) -> f64 {
    3.0 - 10.0 * ((g[0] - 0.7).powi(2) + (g[1] - 0.7).powi(2))
}

fn low(g: &[f64]) -> f64 {
    2.0 - 10.0 * ((g[0] + 0.5).powi(2) + (g[1] + 0.5).powi(2))
}

impl Fitness for TwoPeaks {
    fn evaluate(&self, g: &[f64], _seed: u64) -> Result<f64, String> {
        Ok(high(g).max(low(g)).max(0.0))
    }
    fn depends_on_seed(&self) -> bool {
        false
    }
    fn checks_kept(&self) -> bool {
        self.check
    }
    fn keep_score(&self, g: &[f64], _seed: u64) -> Result<f64, String> {
        self.keep_calls.fetch_add(1, Ordering::Relaxed);
        Ok(if high(g) > low(g) {
            0.0
        } else {
            low(g).max(0.0)
        })
    }
}

fn two_peaks(check: bool) -> TwoPeaks {
    TwoPeaks {
        check,
        keep_calls: AtomicUsize::new(0),
    }
}

fn ga(elites: usize) -> Ga {
    ga_selecting(elites, SelectBy::Fitness)
}

fn ga_selecting(elites: usize, select_by: SelectBy) -> Ga {
    let config = GaConfig {
        population: 40,
        generations: 25,
        elites,
        select_by,
        seed: 11,
        ..GaConfig::default()
    };
    Ga::new(
        config,
        Bounds::new(vec![(-1.0, 1.0); 2]).unwrap(),
        "two peaks",
    )
    .unwrap()
}

/// The result without the wall-clock times, which are not part of it.
fn result(mut o: Outcome) -> Outcome {
    for s in &mut o.history {
        s.seconds = 0.0;
    }
    o
}

#[test]
fn checking_what_it_keeps_the_search_reports_the_best_that_holds() {
    let plain = ga(1).run(&two_peaks(false), None, &mut |_| {}).unwrap();
    assert!(plain.best.kept.is_none());
    assert!(
        high(&plain.best.genes) > 2.5,
        "unchecked, the high peak wins: {:?}",
        plain.best
    );

    let checked = ga(1).run(&two_peaks(true), None, &mut |_| {}).unwrap();
    let best = &checked.best;
    let kept = best.kept.expect("the best was checked");
    assert!(low(&best.genes) > 1.5, "the peak that holds: {best:?}");
    assert_eq!(kept, best.fitness.min(low(&best.genes)));
    assert_eq!(checked.history.last().unwrap().best_so_far, kept);
    // Nothing checked in the last generation holds better than what is reported.
    for i in &checked.population {
        assert!(i.kept.is_none_or(|k| k <= kept), "{i:?} beats {best:?}");
    }
    // The selection still sees the high peak: its genomes keep being bred.
    assert!(checked.history.iter().any(|s| s.best > 2.5));
    // What held is carried over: the kept score never drops, and the best is in the last
    // generation, unchanged.
    for w in checked.history.windows(2) {
        assert!(w[1].best_so_far >= w[0].best_so_far, "{w:?}");
    }
    assert!(checked.population.iter().any(|i| i.genes == best.genes));
}

#[test]
fn selecting_by_the_keep_rank_the_search_stops_breeding_what_its_checks_refused() {
    let on_high = |o: &Outcome| {
        o.population
            .iter()
            .filter(|i| high(&i.genes) > low(&i.genes) && i.fitness > 0.0)
            .count()
    };
    let by_fitness = ga(4).run(&two_peaks(true), None, &mut |_| {}).unwrap();
    let by_kept = ga_selecting(4, SelectBy::Kept)
        .run(&two_peaks(true), None, &mut |_| {})
        .unwrap();
    let (f, k) = (on_high(&by_fitness), on_high(&by_kept));
    // By fitness the refused peak is still bred; by the keep rank it is not.
    assert!(
        f > 20 && k < f / 2,
        "on the refused peak: {f} by fitness, {k} by rank"
    );
    assert!(low(&by_kept.best.genes) > 1.5, "{:?}", by_kept.best);
    // Without checks the keep rank is the fitness: the same run.
    let plain = |s| ga_selecting(4, s).run(&two_peaks(false), None, &mut |_| {});
    let plain = |s| result(plain(s).unwrap());
    assert_eq!(plain(SelectBy::Kept), plain(SelectBy::Fitness));
}

#[test]
fn keep_checks_are_asked_of_the_few_that_could_be_kept_in_batches() {
    for elites in [1, 4] {
        let fitness = two_peaks(true);
        let mut search = ga(elites)
            .start(&[])
            .unwrap()
            .reuse_evaluations(true)
            .check_kept(true);
        let mut checked_per_generation = Vec::new();
        let mut checks = 0;
        let mut positive = 0;
        while let Some(ask) = search.ask() {
            let values = ga::evaluate_ask(&fitness, &ask).unwrap();
            if ask.keep {
                assert!(!ask.candidates.is_empty() && ask.candidates.len() <= 4);
                checks += ask.candidates.len();
            } else {
                positive += values.iter().filter(|&&v| v > 0.0).count();
            }
            if search.tell(ask.generation, &values).unwrap() {
                checked_per_generation.push(std::mem::take(&mut checks));
                let population = &search.outcome().unwrap().population;
                // The generation's individuals that could be kept were all checked.
                let mut kept: Vec<f64> = population.iter().filter_map(|i| i.kept).collect();
                kept.sort_by(|a, b| b.total_cmp(a));
                let bar = kept.get(elites - 1).copied().unwrap_or(0.0).max(0.0);
                for i in population {
                    assert!(
                        i.kept.is_some() || i.fitness <= bar,
                        "{i:?} could beat the last elite ({bar}) unchecked"
                    );
                }
            }
        }
        // Fewer checks than genomes that scored: those below the bar were never checked.
        let total: usize = checked_per_generation.iter().sum();
        assert!(
            total < positive,
            "{elites} elites: {total} checks, {positive} genomes scored: {checked_per_generation:?}"
        );
        assert_eq!(fitness.keep_calls.load(Ordering::Relaxed), total);
    }
}

#[test]
fn a_checking_search_resumed_or_on_two_threads_ends_as_one_run_does() {
    let whole = result(ga(4).run(&two_peaks(true), None, &mut |_| {}).unwrap());
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| ga(4).run(&two_peaks(true), None, &mut |_| {}).unwrap());
    assert_eq!(result(two), whole);
    let fitness = two_peaks(true);
    for stop_after in [0, 5] {
        let mut search = ga(4)
            .start(&[])
            .unwrap()
            .reuse_evaluations(true)
            .check_kept(true);
        let mut completed = 0;
        while completed <= stop_after {
            let ask = search.ask().unwrap();
            let v = ga::evaluate_ask(&fitness, &ask).unwrap();
            if search.tell(ask.generation, &v).unwrap() {
                completed += 1;
            } else {
                // A checkpoint taken while the keep checks are out is the generation before's.
                let cp = search.checkpoint();
                assert!(cp.is_none_or(|c| c.generation + 1 == ask.generation));
            }
        }
        let cp = search.checkpoint().unwrap();
        let mut resumed = Search::from_checkpoint(cp)
            .unwrap()
            .reuse_evaluations(true)
            .check_kept(true);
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
fn keep_scores_of_another_count_are_refused() {
    let fitness = two_peaks(true);
    let mut search = ga(1).start(&[]).unwrap().check_kept(true);
    let ask = search.ask().unwrap();
    let v = ga::evaluate_ask(&fitness, &ask).unwrap();
    assert!(!search.tell(0, &v).unwrap(), "keep checks follow");
    let keep = search.ask().unwrap();
    assert!(keep.keep);
    let err = search.tell(0, &[]).unwrap_err();
    assert!(err.to_string().contains("keep scores"), "{err}");
    assert_eq!(search.ask().unwrap(), keep, "still asked");
}
