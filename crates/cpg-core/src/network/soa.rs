//! The network's state laid out as one array per variable, so that the
//! integrator's `x + k·d` over all oscillators is a few vector operations.

use crate::Real;
use crate::oscillator::{OscillatorParams, OscillatorState, Scaled, TimeConstants, firing};

/// `u1, v1, u2, v2` of `N` oscillators, one array each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NetworkState<const N: usize> {
    pub u1: [Real; N],
    pub v1: [Real; N],
    pub u2: [Real; N],
    pub v2: [Real; N],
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
}

impl<const N: usize> NetworkState<N> {
    /// Eqs. 1–2 for all oscillators at once, given each one's coupling
    /// `[s1, s2]` and feedback `[f1, f2]`.
    ///
    /// Element by element this is exactly [`crate::oscillator::derivative`],
    /// term for term in the same order, so it gives the same bits (a test
    /// below holds it to that); it exists because the per-oscillator form
    /// does not vectorise.
    #[inline(always)]
    pub fn rates(
        &self,
        p: &OscillatorParams,
        tc: TimeConstants,
        [s1, s2]: [&[Real; N]; 2],
        [f1, f2]: [&[Real; N]; 2],
        r: &mut Self,
    ) {
        let (w0, beta, ue, a) = (p.w0, p.beta, p.ue, p.a);
        let (inv_tau, inv_tau_adapt) = (tc.inv_tau, tc.inv_tau_adapt);
        // One pass per pair of equations keeps each loop simple enough for
        // the compiler to vectorise.
        let y1: [Real; N] = core::array::from_fn(|i| firing(self.u1[i]));
        let y2: [Real; N] = core::array::from_fn(|i| firing(self.u2[i]));
        for i in 0..N {
            r.u1[i] =
                (-self.u1[i] - w0 * y2[i] - beta * self.v1[i] + ue + f1[i] + a * s1[i]) * inv_tau;
        }
        for i in 0..N {
            r.u2[i] =
                (-self.u2[i] - w0 * y1[i] - beta * self.v2[i] + ue + f2[i] + a * s2[i]) * inv_tau;
        }
        for i in 0..N {
            r.v1[i] = (-self.v1[i] + y1[i]) * inv_tau_adapt;
            r.v2[i] = (-self.v2[i] + y2[i]) * inv_tau_adapt;
        }
    }
}

impl<const N: usize> Scaled for NetworkState<N> {
    #[inline(always)]
    fn add_scaled(&mut self, d: &Self, k: Real) {
        for (a, b) in [
            (&mut self.u1, &d.u1),
            (&mut self.v1, &d.v1),
            (&mut self.u2, &d.u2),
            (&mut self.v2, &d.v2),
        ] {
            for (x, dx) in a.iter_mut().zip(b) {
                *x += dx * k;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oscillator::{Coupling, Feedback, derivative};

    #[test]
    fn rates_are_bit_identical_to_the_oscillator_derivative() {
        let p = OscillatorParams::TABLE_1;
        let tc = p.time_constants(0.3).unwrap();
        let states: [OscillatorState; 5] = core::array::from_fn(|i| {
            let k = i as Real;
            OscillatorState {
                u1: 0.3 - 0.17 * k,
                v1: 0.05 * k,
                u2: -0.2 + 0.11 * k,
                v2: 0.4 - 0.07 * k,
            }
        });
        let s1 = [0.0, 0.1, -0.3, 0.25, -0.05];
        let s2 = [0.0, -0.2, 0.15, 0.05, 0.3];
        let f1 = [0.0, -1.0, 0.5, 0.0, 2.0];
        let f2 = [1.0, 0.0, -0.5, 0.3, 0.0];
        let mut r = NetworkState::ZERO;
        NetworkState::from_states(&states).rates(&p, tc, [&s1, &s2], [&f1, &f2], &mut r);
        for i in 0..5 {
            let d = derivative(
                &p,
                tc,
                &states[i],
                Coupling {
                    s1: s1[i],
                    s2: s2[i],
                },
                Feedback {
                    f1: f1[i],
                    f2: f2[i],
                },
            );
            assert_eq!(r.get(i), d, "oscillator {i}");
        }
    }
}
