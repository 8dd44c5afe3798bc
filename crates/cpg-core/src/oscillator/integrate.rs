//! Fixed-step integration, kept apart from the equations it integrates.

use crate::{CpgError, Real};

/// A validated, positive and finite time step in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "Real"))]
pub struct TimeStep(Real);

impl TryFrom<Real> for TimeStep {
    type Error = CpgError;

    fn try_from(dt: Real) -> Result<Self, CpgError> {
        Self::new(dt)
    }
}

impl TimeStep {
    /// A time step of `dt` seconds; fails unless `dt` is positive and finite.
    pub fn new(dt: Real) -> Result<Self, CpgError> {
        if dt.is_finite() && dt > 0.0 {
            Ok(Self(dt))
        } else {
            Err(CpgError::NonPositiveTimeStep { dt })
        }
    }

    /// The step in seconds.
    #[inline]
    pub fn seconds(self) -> Real {
        self.0
    }
}

/// The fixed-step scheme that advances a state by one [`TimeStep`].
///
/// Inputs (coupling and feedback from outside the integrated state) are held
/// constant over a step, as a controller running at that rate would hold them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Integrator {
    /// Forward Euler: one derivative evaluation, first order. Cheapest; needs
    /// steps well below `τ` (a few ms at `k_f` = 0.2).
    ForwardEuler,
    /// The classical fourth-order Runge–Kutta scheme: four evaluations. The
    /// default: accurate to well under 1% in frequency at 10 ms steps over
    /// the whole `k_f` range.
    #[default]
    RungeKutta4,
}

impl Integrator {
    /// Advances `x` by `dt` under the rate function `f`, which writes the
    /// time derivative of its first argument into its second.
    ///
    /// `S` is any state that can be scaled and added (one oscillator, or a
    /// whole network). No allocation.
    #[inline]
    pub fn step<S, F>(self, x: &mut S, dt: TimeStep, f: F)
    where
        S: Copy + Scaled,
        F: Fn(&S, &mut S),
    {
        let blank = *x;
        self.run(x, dt.seconds(), blank, |at, sum, stage| {
            let mut k = *at;
            f(at, &mut k);
            sum.apply(&k);
            if let Some(stage) = stage {
                stage.apply(&k);
            }
        });
    }

    /// The scheme itself, written once for every kind of state: advances
    /// `x` by `h` seconds as a sequence of passes, each of which evaluates
    /// the derivative `k` at a state and makes one or two [`Update`]s with
    /// it. A network fuses each pass over its arrays; a single state runs
    /// [`Integrator::step`]. `blank` initialises the buffers between passes,
    /// every element of which a pass overwrites.
    #[inline]
    pub(crate) fn run<S, P>(self, x: &mut S, h: Real, blank: S, mut pass: P)
    where
        S: Copy,
        P: FnMut(&S, Update<'_, S>, Option<Update<'_, S>>),
    {
        fn up<'a, S>(from: &'a S, by: Real, into: &'a mut S) -> Update<'a, S> {
            Update { from, by, into }
        }
        match self {
            Integrator::ForwardEuler => {
                // `x + h·k` into a fresh buffer, so that no pass writes what
                // it reads.
                let mut next = blank;
                pass(x, up(x, h, &mut next), None);
                *x = next;
            }
            Integrator::RungeKutta4 => {
                // x + h/6 (k1 + 2 k2 + 2 k3 + k4), accumulated in this fixed
                // order so that every build gives the same bits; sums and
                // stages alternate between two buffers each, so that no pass
                // writes what it reads.
                let (h6, h3, h2) = (h / 6.0, h / 3.0, 0.5 * h);
                let (mut sum_a, mut sum_b) = (blank, blank);
                let (mut stage_a, mut stage_b) = (blank, blank);
                let x0 = &*x;
                pass(x0, up(x0, h6, &mut sum_a), Some(up(x0, h2, &mut stage_a)));
                pass(
                    &stage_a,
                    up(&sum_a, h3, &mut sum_b),
                    Some(up(x0, h2, &mut stage_b)),
                );
                pass(
                    &stage_b,
                    up(&sum_b, h3, &mut sum_a),
                    Some(up(x0, h, &mut stage_a)),
                );
                pass(&stage_a, up(&sum_a, h6, x), None);
            }
        }
    }
}

/// One of the updates a pass of [`Integrator::run`] makes with the
/// derivative `k` it evaluated: `into = from + by·k`.
#[derive(Debug)]
pub(crate) struct Update<'a, S> {
    pub from: &'a S,
    pub by: Real,
    pub into: &'a mut S,
}

impl<S: Copy + Scaled> Update<'_, S> {
    /// Makes the update with the derivative `k`.
    #[inline]
    fn apply(self, k: &S) {
        // Through a local: `into = from` directly would be a `memmove`, as
        // the compiler cannot see that two references in a struct never
        // alias.
        let mut x = *self.from;
        x.add_scaled(k, self.by);
        *self.into = x;
    }
}

/// A state that supports `x += k·d`, all the integrator needs.
pub trait Scaled {
    /// Sets `self` to `self + k * d`.
    fn add_scaled(&mut self, d: &Self, k: Real);
}

impl Scaled for super::OscillatorState {
    #[inline]
    fn add_scaled(&mut self, d: &Self, k: Real) {
        *self = *self + *d * k;
    }
}
