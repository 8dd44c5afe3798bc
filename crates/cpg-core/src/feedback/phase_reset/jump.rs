//! [`ResetMethod::Jump`](super::ResetMethod::Jump): the whole network
//! advanced, open loop, to the asked phase within one control step.

use crate::Real;
use crate::network::{Network, NetworkInputs, NetworkOutput};
use crate::oscillator::TimeStep;
use crate::phase::PhaseTracker;

/// `⌊x⌋` for the phase arithmetic (`core` has no `floor` for `f32`).
fn floor(x: Real) -> Real {
    let t = (x as i32) as Real;
    if t > x { t - 1.0 } else { t }
}

/// The jump, in periods in `[0, 1)`, from the phase `now` to the phase that
/// puts the next zero phase `lead_s` from now at the period `period_s`.
pub fn jump_shift(now: Real, lead_s: Real, period_s: Real) -> Real {
    // The lead puts the next zero phase `lead` from now: the phase asked
    // for now is 1 - lead / T (mod 1).
    let asked = 1.0 - lead_s / period_s;
    let shift = asked - now;
    shift - floor(shift)
}

/// Advances `network` open loop by `seconds` (rounded to whole steps of
/// `dt`), with `bias1` for BIAS1 as in [`NetworkInputs::bias1`], and
/// `tracker` on its pacemaker with it, so that the tracker keeps counting
/// in the pattern's own time. Returns the last step's output, or the
/// current one for no step.
pub fn jump<const N: usize>(
    network: &mut Network<N>,
    tracker: &mut PhaseTracker,
    dt: TimeStep,
    seconds: Real,
    bias1: Option<Real>,
) -> NetworkOutput<N> {
    let pacemaker = network.topology().pacemaker();
    let steps = (seconds / dt.seconds() + 0.5) as u32;
    let mut inputs = NetworkInputs::<N>::OPEN_LOOP;
    inputs.bias1 = bias1;
    let mut out = network.current(bias1);
    for _ in 0..steps {
        out = network.step(dt, &inputs);
        tracker.update(dt, out.output(pacemaker));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shift_puts_the_next_zero_phase_at_the_lead() {
        // At phase 0.25 of a 1 s period, a zero phase 0.5 s away is phase
        // 0.5: a quarter period ahead; 0.9 s away is phase 0.1, 0.85 ahead.
        for (now, lead, shift) in [(0.25, 0.5, 0.25), (0.25, 0.9, 0.85), (0.5, 0.5, 0.0)] {
            let s = jump_shift(now, lead, 1.0);
            assert!((s - shift).abs() < 1e-6, "{now}, {lead}: {s}");
            assert!((0.0..1.0).contains(&s));
        }
        assert_eq!(floor(-0.5), -1.0);
        assert_eq!(floor(1.0), 1.0);
    }
}
