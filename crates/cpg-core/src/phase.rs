//! The pacemaker's phase, measured from its output.
//!
//! Zero phase is the instant the output crosses from negative to positive
//! (paper §3.1). The tracker finds these crossings between samples by linear
//! interpolation and measures the period between consecutive ones. It keeps
//! only durations since the last crossing, never an absolute time, so its
//! precision does not decay over long runs in `f32`.

use crate::Real;
use crate::oscillator::TimeStep;

/// Tracks zero crossings of a signal sampled at a fixed or varying step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PhaseTracker {
    previous: Option<Real>,
    since_zero: Option<Real>,
    period: Option<Real>,
}

/// What one sample told the tracker.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PhaseSample {
    /// If the signal crossed zero upwards since the last sample: how long
    /// before this sample it did, in seconds (`0 <= ago < dt`).
    pub crossed_ago: Option<Real>,
    /// The period between the last two crossings, seconds, once known.
    pub period: Option<Real>,
    /// The phase in `[0, 1)`: time since the last crossing over the period,
    /// once a period is known.
    pub phase: Option<Real>,
}

impl PhaseTracker {
    /// A tracker that has seen nothing.
    pub const fn new() -> Self {
        Self {
            previous: None,
            since_zero: None,
            period: None,
        }
    }

    /// Takes the next sample, `dt` after the previous one.
    pub fn update(&mut self, dt: TimeStep, value: Real) -> PhaseSample {
        let h = dt.seconds();
        let mut crossed_ago = None;
        if let Some(prev) = self.previous {
            if prev < 0.0 && value >= 0.0 {
                let frac = -prev / (value - prev);
                let ago = (1.0 - frac) * h;
                if let Some(since) = self.since_zero {
                    self.period = Some(since + frac * h);
                }
                self.since_zero = Some(ago);
                crossed_ago = Some(ago);
            } else if let Some(since) = self.since_zero.as_mut() {
                *since += h;
            }
        }
        self.previous = Some(value);
        PhaseSample {
            crossed_ago,
            period: self.period,
            phase: self.phase(),
        }
    }

    /// The phase in `[0, 1)`, once a period is known.
    pub fn phase(&self) -> Option<Real> {
        self.phase_with(self.period?)
    }

    /// The phase in `[0, 1)` reckoned with a given period (for instance the
    /// nominal one while none is measured), once a crossing was seen.
    pub fn phase_with(&self, period: Real) -> Option<Real> {
        let p = self.since_zero? / period;
        Some(p - (p as i32) as Real)
    }

    /// Seconds since the last upward zero crossing, once one was seen.
    pub fn since_zero(&self) -> Option<Real> {
        self.since_zero
    }

    /// The last measured period, seconds.
    pub fn period(&self) -> Option<Real> {
        self.period
    }

    /// Forgets the last crossing and the measured period (a reset makes the
    /// cycle it falls in abnormal); the period is measured again from the
    /// next two crossings.
    pub fn restart(&mut self) {
        self.since_zero = None;
        self.period = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measures_the_period_of_a_triangle_wave() {
        // A triangle wave of period 0.8 s sampled at 7 ms: crossings fall
        // between samples and must be interpolated.
        let dt = TimeStep::new(0.007).unwrap();
        let wave = |t: f32| {
            let p = (t / 0.8).fract();
            if p < 0.5 {
                4.0 * p - 1.0
            } else {
                3.0 - 4.0 * p
            }
        };
        let mut tr = PhaseTracker::new();
        let mut last = None;
        for i in 0..1000 {
            last = Some(tr.update(dt, wave(i as f32 * 0.007)));
        }
        let period = last.unwrap().period.unwrap();
        assert!((period - 0.8).abs() < 1e-3, "{period}");
    }
}
