//! Selection, crossover and mutation.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::config::{Bounds, Crossover, Mutation, NegativeFitness};

/// Roulette-wheel selection: an individual's chance is proportional to
/// its (adjusted) fitness. Built once per generation.
#[derive(Debug, Clone)]
pub struct Roulette {
    /// Cumulative weights; the last is the total.
    cumulative: Vec<f64>,
}

impl Roulette {
    /// The wheel for a generation's fitnesses.
    pub fn new(fitness: &[f64], negative: NegativeFitness) -> Self {
        let lowest = fitness.iter().copied().fold(f64::INFINITY, f64::min);
        let mut total = 0.0;
        let cumulative = fitness
            .iter()
            .map(|&f| {
                total += match negative {
                    NegativeFitness::Clamp => f.max(0.0),
                    NegativeFitness::Shift => f - lowest.min(0.0),
                };
                total
            })
            .collect();
        Self { cumulative }
    }

    /// Spins the wheel; if every weight is zero (all fell), every
    /// individual is equally likely.
    pub fn spin(&self, rng: &mut ChaCha8Rng) -> usize {
        let n = self.cumulative.len();
        let total = self.cumulative[n - 1];
        if total <= 0.0 {
            return rng.random_range(0..n);
        }
        let r = rng.random::<f64>() * total;
        self.cumulative.partition_point(|&c| c <= r).min(n - 1)
    }
}

/// Crosses two parents into two children, in place.
pub fn cross(op: Crossover, a: &mut [f64], b: &mut [f64], bounds: &Bounds, rng: &mut ChaCha8Rng) {
    match op {
        Crossover::Blend { alpha } => {
            for (i, &(lo, hi)) in bounds.as_slice().iter().enumerate() {
                let (min, max) = (a[i].min(b[i]), a[i].max(b[i]));
                let d = alpha * (max - min);
                let (from, to) = (min - d, max + d);
                a[i] = (from + rng.random::<f64>() * (to - from)).clamp(lo, hi);
                b[i] = (from + rng.random::<f64>() * (to - from)).clamp(lo, hi);
            }
        }
        Crossover::Arithmetic => {
            let l = rng.random::<f64>();
            for i in 0..a.len() {
                let (x, y) = (a[i], b[i]);
                a[i] = l * x + (1.0 - l) * y;
                b[i] = (1.0 - l) * x + l * y;
            }
        }
        Crossover::Uniform => {
            for i in 0..a.len() {
                if rng.random_bool(0.5) {
                    std::mem::swap(&mut a[i], &mut b[i]);
                }
            }
        }
        Crossover::SinglePoint => {
            if a.len() > 1 {
                let cut = rng.random_range(1..a.len());
                a[cut..].swap_with_slice(&mut b[cut..]);
            }
        }
    }
}

/// Mutates each gene with probability `p`, in place.
pub fn mutate(op: Mutation, genes: &mut [f64], p: f64, bounds: &Bounds, rng: &mut ChaCha8Rng) {
    for (g, &(lo, hi)) in genes.iter_mut().zip(bounds.as_slice()) {
        if !rng.random_bool(p) {
            continue;
        }
        *g = match op {
            Mutation::Gaussian { sigma } => (*g + sigma * (hi - lo) * normal(rng)).clamp(lo, hi),
            Mutation::Uniform => lo + rng.random::<f64>() * (hi - lo),
        };
    }
}

/// A standard normal deviate (Box–Muller), from two uniform draws.
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = 1.0 - rng.random::<f64>(); // in (0, 1]
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn roulette_is_proportional_to_fitness() {
        let wheel = Roulette::new(&[1.0, 0.0, 3.0, -2.0], NegativeFitness::Clamp);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut counts = [0usize; 4];
        for _ in 0..40_000 {
            counts[wheel.spin(&mut rng)] += 1;
        }
        assert_eq!((counts[1], counts[3]), (0, 0));
        let ratio = counts[2] as f64 / counts[0] as f64;
        assert!((ratio - 3.0).abs() < 0.15, "{counts:?}");
    }

    #[test]
    fn an_all_zero_wheel_is_uniform() {
        let wheel = Roulette::new(&[0.0; 5], NegativeFitness::Clamp);
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut counts = [0usize; 5];
        for _ in 0..50_000 {
            counts[wheel.spin(&mut rng)] += 1;
        }
        assert!(
            counts.iter().all(|&c| (9_000..11_000).contains(&c)),
            "{counts:?}"
        );
    }

    #[test]
    fn operators_respect_the_bounds() {
        let bounds = Bounds::new(vec![(0.0, 1.0), (-5.0, -4.0), (2.0, 2.0)]).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for op in [
            Crossover::Blend { alpha: 2.0 },
            Crossover::Arithmetic,
            Crossover::Uniform,
            Crossover::SinglePoint,
        ] {
            for _ in 0..1000 {
                let (mut a, mut b) = (vec![0.0, -5.0, 2.0], vec![1.0, -4.0, 2.0]);
                cross(op, &mut a, &mut b, &bounds, &mut rng);
                mutate(
                    Mutation::Gaussian { sigma: 3.0 },
                    &mut a,
                    1.0,
                    &bounds,
                    &mut rng,
                );
                mutate(Mutation::Uniform, &mut b, 1.0, &bounds, &mut rng);
                for (g, &(lo, hi)) in a.iter().chain(&b).zip(bounds.as_slice().iter().cycle()) {
                    assert!((lo..=hi).contains(g), "{op:?}: {g} outside [{lo}, {hi}]");
                }
            }
        }
    }
}
