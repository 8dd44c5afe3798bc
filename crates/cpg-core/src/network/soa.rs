//! The network's state laid out as one array per variable, and its
//! integration: eqs. 1–2 and the Runge–Kutta (or Euler) update over all
//! oscillators at once, four at a time, which the compiler turns into vector
//! operations (on targets that have them) with the same bits as one
//! oscillator alone, since both run the same lane-generic equations.

use crate::Real;
use crate::oscillator::{
    Integrator, LaneInputs, Lanes, OscillatorParams, OscillatorState, TimeConstants, Update,
    derivative_lanes,
};
use core::array::from_fn;

/// `u1, v1, u2, v2` of `N` oscillators, one array each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NetworkState<const N: usize> {
    pub u1: [Real; N],
    pub v1: [Real; N],
    pub u2: [Real; N],
    pub v2: [Real; N],
}

/// What the derivative of a network needs besides its state, all of it
/// constant over a step: the shared parameters, each node's master and
/// coupling gain `a·w` (see [`Drive::coupling`]), and the feedback.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Drive<'a, const N: usize> {
    pub params: OscillatorParams,
    pub tc: TimeConstants,
    /// Each node's master (itself for a root), clamped to the network
    /// (they are valid anyway) so that the gathers need no bounds checks.
    pub master: [usize; N],
    /// `a·w` for each node, `w` its connection's weight (0 for a root).
    ///
    /// Eq. 1 adds `a·s = a·(w·u_master)`; since `w` is exactly -1, 0 or 1,
    /// `(a·w)·u_master` has the same bits (negation and multiplication by
    /// zero are exact and sign-symmetric), one multiplication fewer.
    pub coupling: &'a [Real; N],
    pub f1: &'a [Real; N],
    pub f2: &'a [Real; N],
}

impl<'a, const N: usize> Drive<'a, N> {
    pub fn new(
        p: &OscillatorParams,
        tc: TimeConstants,
        master: &'a [usize; N],
        coupling: &'a [Real; N],
        [f1, f2]: [&'a [Real; N]; 2],
    ) -> Self {
        Self {
            params: *p,
            tc,
            master: master.map(|j| j.min(N.saturating_sub(1))),
            coupling,
            f1,
            f2,
        }
    }

    /// Eqs. 1–2 ([`derivative_lanes`]) for oscillators `i..i + L` at
    /// `x = [u1, v1, u2, v2]` whose masters have potentials `m = [u1, u2]`.
    #[inline(always)]
    fn rate<const L: usize>(&self, i: usize, x: Lanes<L>, m: [[Real; L]; 2]) -> Lanes<L> {
        let inputs = LaneInputs {
            feedback: [ld(self.f1, i), ld(self.f2, i)],
            gain: ld(self.coupling, i),
            coupled: m,
        };
        derivative_lanes(&self.params, self.tc, x, &inputs)
    }
}

/// Elements `i..i + L` of `a`.
#[inline(always)]
fn ld<const L: usize, const N: usize>(a: &[Real; N], i: usize) -> [Real; L] {
    from_fn(|l| a[i + l])
}

/// `a + k·h`, lane by lane.
#[inline(always)]
fn axpy<const L: usize>(a: &Lanes<L>, k: &Lanes<L>, h: Real) -> Lanes<L> {
    from_fn(|v| from_fn(|l| a[v][l] + k[v][l] * h))
}

/// How many oscillators [`chunked`] takes at a time: 4 where four `f32`
/// lanes are one vector, 1 elsewhere (a Cortex-M4F has no vector unit, and
/// wider chunks would only make its code bigger). The arithmetic, and so
/// every bit of the result, is the same either way.
const LANES: usize = if cfg!(any(target_feature = "sse2", target_feature = "neon")) {
    4
} else {
    1
};

/// Runs `$body` for `$i` in `0..N` in chunks of `$l` = [`LANES`]
/// oscillators, which the compiler turns into vector operations, then one
/// at a time for the rest. `$l` is a constant in each expansion.
macro_rules! chunked {
    ($n:expr, |$i:ident, $l:ident| $body:block) => {{
        let mut $i = 0;
        {
            const $l: usize = LANES;
            while $i + $l <= $n {
                $body
                $i += $l;
            }
        }
        {
            const $l: usize = 1;
            while $i < $n {
                $body
                $i += $l;
            }
        }
    }};
}

impl<const N: usize> NetworkState<N> {
    pub const ZERO: Self = Self {
        u1: [0.0; N],
        v1: [0.0; N],
        u2: [0.0; N],
        v2: [0.0; N],
    };

    pub fn from_states(states: &[OscillatorState; N]) -> Self {
        let mut s = Self::ZERO;
        for (i, x) in states.iter().enumerate() {
            s.set(i, *x);
        }
        s
    }

    pub fn to_states(self) -> [OscillatorState; N] {
        core::array::from_fn(|i| self.get(i))
    }

    #[inline(always)]
    pub fn get(&self, i: usize) -> OscillatorState {
        OscillatorState {
            u1: self.u1[i],
            v1: self.v1[i],
            u2: self.u2[i],
            v2: self.v2[i],
        }
    }

    #[inline(always)]
    pub fn set(&mut self, i: usize, x: OscillatorState) {
        self.u1[i] = x.u1;
        self.v1[i] = x.v1;
        self.u2[i] = x.u2;
        self.v2[i] = x.v2;
    }

    #[inline(always)]
    fn lanes<const L: usize>(&self, i: usize) -> Lanes<L> {
        [
            ld(&self.u1, i),
            ld(&self.v1, i),
            ld(&self.u2, i),
            ld(&self.v2, i),
        ]
    }

    #[inline(always)]
    fn put<const L: usize>(&mut self, i: usize, x: Lanes<L>) {
        let [u1, v1, u2, v2] = x;
        self.u1[i..i + L].copy_from_slice(&u1);
        self.v1[i..i + L].copy_from_slice(&v1);
        self.u2[i..i + L].copy_from_slice(&u2);
        self.v2[i..i + L].copy_from_slice(&v2);
    }

    /// Every node's master's potentials `u1`, `u2` (eq. 3's `u_j`),
    /// gathered first so that the derivative is element-wise and vectorises.
    #[inline(always)]
    fn masters(&self, master: &[usize; N]) -> [[Real; N]; 2] {
        let mut m = [[0.0; N]; 2];
        for (i, &j) in master.iter().enumerate() {
            m[0][i] = self.u1[j];
            m[1][i] = self.u2[j];
        }
        m
    }

    /// Eqs. 1–2 for all oscillators at once, written into `r`.
    #[cfg_attr(not(test), allow(dead_code))]
    pub fn rates(&self, d: &Drive<'_, N>, r: &mut Self) {
        let [m1, m2] = self.masters(&d.master);
        chunked!(N, |i, L| {
            r.put::<L>(i, d.rate(i, self.lanes(i), [ld(&m1, i), ld(&m2, i)]));
        });
    }

    /// One step of `h` seconds by `integrator`'s own scheme (see
    /// `Integrator::run`) with each of its passes fused over the arrays:
    /// every stage's coupling comes from the masters' stage state, and each
    /// stage's derivative goes straight into the running sum and the next
    /// stage.
    #[inline]
    pub fn step(&mut self, integrator: Integrator, d: &Drive<'_, N>, h: Real) {
        // Zeroed buffers rather than copies of `self`: the passes' vector
        // loads of a just-copied state would wait on the copy's stores.
        integrator.run(
            self,
            h,
            Self::ZERO,
            #[inline(always)]
            |at, sum, stage| pass(d, at, sum, stage),
        );
    }

    /// One forward-Euler step, `x + h·f(x)`.
    #[cfg(test)]
    pub fn euler(&mut self, d: &Drive<'_, N>, h: Real) {
        self.step(Integrator::ForwardEuler, d, h);
    }

    /// One classical Runge–Kutta step.
    #[cfg(test)]
    pub fn rk4(&mut self, d: &Drive<'_, N>, h: Real) {
        self.step(Integrator::RungeKutta4, d, h);
    }
}

/// One evaluation of the derivative `k` at `at` and the updates that use
/// it (see `Integrator::run`), chunk by chunk.
// Inlined where four `f32` lanes are one vector (see `LANES`), so that each
// pass is specialised to its arguments; elsewhere the four passes share one
// copy, which keeps the firmware small.
#[cfg_attr(any(target_feature = "sse2", target_feature = "neon"), inline(always))]
#[cfg_attr(
    not(any(target_feature = "sse2", target_feature = "neon")),
    inline(never)
)]
fn pass<const N: usize>(
    d: &Drive<'_, N>,
    at: &NetworkState<N>,
    sum: Update<'_, NetworkState<N>>,
    mut stage: Option<Update<'_, NetworkState<N>>>,
) {
    let [m1, m2] = at.masters(&d.master);
    chunked!(N, |i, L| {
        let k = d.rate(i, at.lanes::<L>(i), [ld(&m1, i), ld(&m2, i)]);
        sum.into.put(i, axpy(&sum.from.lanes(i), &k, sum.by));
        if let Some(stage) = &mut stage {
            stage.into.put(i, axpy(&stage.from.lanes(i), &k, stage.by));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oscillator::{Coupling, Feedback, Integrator, Scaled, TimeStep, derivative};

    const P: OscillatorParams = OscillatorParams::TABLE_1;

    /// Five oscillators in a chain and a fork (0 → 1 → 2, 0 → 3, 1 → 4),
    /// with weights of both signs, every rate term non-zero, and `a` ≠ 1 so
    /// that the folded coupling gain `a·w` is tested too.
    fn setup() -> (
        OscillatorParams,
        [OscillatorState; 5],
        [usize; 5],
        [Real; 5],
        [Feedback; 5],
    ) {
        let p = OscillatorParams { a: 0.7, ..P };
        let states = core::array::from_fn(|i| {
            let k = i as Real;
            OscillatorState {
                u1: 0.3 - 0.17 * k,
                v1: 0.05 * k,
                u2: -0.2 + 0.11 * k,
                v2: 0.4 - 0.07 * k,
            }
        });
        let master = [0, 0, 1, 0, 1];
        let weight = [0.0, 1.0, -1.0, -1.0, 1.0];
        let f1 = [0.0, -1.0, 0.5, 0.0, 2.0];
        let f2 = [1.0, 0.0, -0.5, 0.3, 0.0];
        let feedback = core::array::from_fn(|i| Feedback {
            f1: f1[i],
            f2: f2[i],
        });
        (p, states, master, weight, feedback)
    }

    /// The per-oscillator reference: eqs. 1–2 through [`derivative`] with
    /// [`Coupling::from_master`] (a root is its own master with weight 0).
    fn reference_rates(
        p: &OscillatorParams,
        tc: TimeConstants,
        x: &[OscillatorState; 5],
        master: &[usize; 5],
        weight: &[Real; 5],
        feedback: &[Feedback; 5],
    ) -> [OscillatorState; 5] {
        core::array::from_fn(|i| {
            let coupling = Coupling::from_master(weight[i], &x[master[i]]);
            derivative(p, tc, &x[i], coupling, feedback[i])
        })
    }

    #[test]
    fn rates_are_bit_identical_to_the_oscillator_derivative() {
        let (p, states, master, weight, feedback) = setup();
        let tc = p.time_constants(0.3).unwrap();
        let coupling = weight.map(|w| p.a * w);
        let f1 = feedback.map(|f| f.f1);
        let f2 = feedback.map(|f| f.f2);
        let d = Drive::new(&p, tc, &master, &coupling, [&f1, &f2]);
        let mut r = NetworkState::ZERO;
        NetworkState::from_states(&states).rates(&d, &mut r);
        let expected = reference_rates(&p, tc, &states, &master, &weight, &feedback);
        for (i, e) in expected.iter().enumerate() {
            assert_eq!(r.get(i).u1.to_bits(), e.u1.to_bits(), "u1 of {i}");
            assert_eq!(r.get(i).v1.to_bits(), e.v1.to_bits(), "v1 of {i}");
            assert_eq!(r.get(i).u2.to_bits(), e.u2.to_bits(), "u2 of {i}");
            assert_eq!(r.get(i).v2.to_bits(), e.v2.to_bits(), "v2 of {i}");
        }
    }

    /// The fused steps against the generic [`Integrator`] over whole
    /// networks of [`OscillatorState`]s with the reference derivative, for
    /// many steps (so that the states visit both signs of every variable).
    #[test]
    fn fused_steps_are_bit_identical_to_the_generic_integrator() {
        #[derive(Clone, Copy)]
        struct Net([OscillatorState; 5]);
        impl Scaled for Net {
            fn add_scaled(&mut self, d: &Self, k: Real) {
                for (x, dx) in self.0.iter_mut().zip(&d.0) {
                    x.add_scaled(dx, k);
                }
            }
        }
        let (p, states, master, weight, feedback) = setup();
        let tc = p.time_constants(0.3).unwrap();
        let coupling = weight.map(|w| p.a * w);
        let f1 = feedback.map(|f| f.f1);
        let f2 = feedback.map(|f| f.f2);
        let d = Drive::new(&p, tc, &master, &coupling, [&f1, &f2]);
        let dt = TimeStep::new(0.01).unwrap();
        for integrator in [Integrator::RungeKutta4, Integrator::ForwardEuler] {
            let mut reference = Net(states);
            let mut fused = NetworkState::from_states(&states);
            for step in 0..300 {
                integrator.step(&mut reference, dt, |x, r| {
                    r.0 = reference_rates(&p, tc, &x.0, &master, &weight, &feedback);
                });
                match integrator {
                    Integrator::RungeKutta4 => fused.rk4(&d, dt.seconds()),
                    Integrator::ForwardEuler => fused.euler(&d, dt.seconds()),
                }
                for (i, e) in reference.0.iter().enumerate() {
                    let g = fused.get(i);
                    let bits = |s: &OscillatorState| [s.u1, s.v1, s.u2, s.v2].map(Real::to_bits);
                    assert_eq!(
                        bits(&g),
                        bits(e),
                        "{integrator:?}, step {step}, oscillator {i}"
                    );
                }
            }
        }
    }
}
