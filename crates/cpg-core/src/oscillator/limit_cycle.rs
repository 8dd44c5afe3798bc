//! The isolated oscillator's limit cycle, found once by integration.
//!
//! An isolated oscillator's equations scale uniformly in time with `k_f`
//! (both time constants are multiplied by it, eq. 5), so its cycle passes
//! through the same states at any `k_f` and its period is exactly
//! proportional to `k_f`. One integration at `k_f` = 1 therefore gives the
//! period for every `k_f` and the state at zero phase.

use super::{
    Coupling, Feedback, Integrator, OscillatorParams, OscillatorState, TimeStep, derivative, output,
};
use crate::{CpgError, Real};

/// The period and zero-phase state of an isolated oscillator's limit cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCycle {
    /// The period at `k_f` = 1, seconds.
    pub period_at_unit_kf: Real,
    /// The state where the output crosses from negative to positive (zero
    /// phase), the same at every `k_f`.
    pub zero_phase_state: OscillatorState,
}

impl LimitCycle {
    /// Integrates the oscillator at `k_f` = 1 for 40 s (about 18 cycles with
    /// Table 1's values) and measures the last cycle.
    ///
    /// Fails with [`CpgError::NoOscillation`] when the parameters give no
    /// sustained oscillation.
    pub fn of(params: &OscillatorParams) -> Result<Self, CpgError> {
        params.validate()?;
        let tc = params.time_constants(1.0)?;
        let dt = TimeStep::new(0.002)?;
        let mut x = OscillatorState::START;
        let mut prev = output(params, &x);
        let mut t: Real = 0.0;
        let mut crossings: [Option<(Real, OscillatorState)>; 2] = [None, None];
        // Peak-to-peak output of the last complete cycle, to tell a real
        // oscillation from rounding noise around a stable equilibrium.
        let (mut lo, mut hi, mut swing): (Real, Real, Real) = (0.0, 0.0, 0.0);
        for _ in 0..20_000 {
            let mut next = x;
            Integrator::RungeKutta4.step(&mut next, dt, |s, rate| {
                *rate = derivative(params, tc, s, Coupling::NONE, Feedback::NONE);
            });
            let o = output(params, &next);
            if prev < 0.0 && o >= 0.0 {
                // Linear interpolation between the two samples.
                let frac = -prev / (o - prev);
                let at = t + frac * dt.seconds();
                let state = x + (next + x * -1.0) * frac;
                crossings = [crossings[1], Some((at, state))];
                swing = hi - lo;
                (lo, hi) = (o, o);
            }
            lo = lo.min(o);
            hi = hi.max(o);
            x = next;
            prev = o;
            t += dt.seconds();
        }
        match crossings {
            [Some((t0, _)), Some((t1, state))]
                if t1 - t0 > 10.0 * dt.seconds()
                    && t - t1 < 2.0 * (t1 - t0)
                    && swing > 0.01 * params.ue.abs()
                    && x.is_finite() =>
            {
                Ok(Self {
                    period_at_unit_kf: t1 - t0,
                    zero_phase_state: state,
                })
            }
            _ => Err(CpgError::NoOscillation),
        }
    }

    /// The period at a given `k_f`, seconds.
    #[inline]
    pub fn period(&self, kf: Real) -> Real {
        self.period_at_unit_kf * kf
    }
}
