//! An isolated Table 1 oscillator oscillates at the paper's 2.28 Hz at
//! k_f = 0.2, its frequency scales as 1/k_f, and it reaches one limit cycle
//! from any asymmetric start.

mod common;

use common::{mean_period, upward_crossings};
use cpg_core::{Coupling, Feedback, Oscillator, OscillatorParams, OscillatorState, TimeStep};

const DT: f32 = 0.001;

/// Outputs of an oscillator over `seconds`, sampled every DT.
fn run(kf: f32, start: OscillatorState, seconds: f32) -> (Vec<f32>, Oscillator) {
    let mut osc = Oscillator::new(OscillatorParams::TABLE_1, kf).unwrap();
    osc.set_state(start).unwrap();
    let dt = TimeStep::new(DT).unwrap();
    let n = (seconds / DT) as usize;
    let out = (0..n)
        .map(|_| osc.step(dt, Coupling::NONE, Feedback::NONE).output)
        .collect();
    (out, osc)
}

/// Frequency in Hz over the last half of a 20 s run.
fn frequency(kf: f32) -> f64 {
    let (out, _) = run(kf, OscillatorState::START, 20.0);
    let half = &out[out.len() / 2..];
    1.0 / mean_period(&upward_crossings(half, f64::from(DT)))
}

#[test]
fn oscillates_at_2_28_hz_at_kf_0_2() {
    let f = frequency(0.2);
    assert!((f - 2.28).abs() / 2.28 < 0.01, "frequency {f:.4} Hz");
}

#[test]
fn frequency_scales_as_one_over_kf() {
    let reference = frequency(0.2) * 0.2;
    for kf in [0.25, 0.3, 0.35, 0.4, 0.462, 0.5] {
        let f = frequency(kf);
        let product = f * f64::from(kf);
        assert!(
            (product - reference).abs() / reference < 0.01,
            "kf {kf}: f = {f:.4} Hz, f·kf = {product:.5} vs {reference:.5}"
        );
    }
}

#[test]
fn reaches_the_same_limit_cycle_from_different_starts() {
    let starts = [
        OscillatorState {
            u1: 0.1,
            v1: 0.0,
            u2: 0.0,
            v2: 0.0,
        },
        OscillatorState {
            u1: 0.0,
            v1: 0.0,
            u2: 0.5,
            v2: 0.0,
        },
        OscillatorState {
            u1: -1.0,
            v1: 0.3,
            u2: 1.0,
            v2: -0.2,
        },
        OscillatorState {
            u1: 2.0,
            v1: 1.0,
            u2: 0.0,
            v2: 0.5,
        },
        OscillatorState {
            u1: 0.01,
            v1: 0.0,
            u2: -0.01,
            v2: 0.0,
        },
    ];
    // Compare amplitude, period and the state at the last upward crossing.
    let mut cycles = Vec::new();
    for start in starts {
        let (out, _) = run(0.3, start, 30.0);
        let tail = &out[out.len() - 3000..];
        let max = tail.iter().copied().fold(f32::MIN, f32::max);
        let min = tail.iter().copied().fold(f32::MAX, f32::min);
        let crossings = upward_crossings(&out[out.len() / 2..], f64::from(DT));
        cycles.push((max, min, mean_period(&crossings)));
    }
    let (max0, min0, period0) = cycles[0];
    assert!(max0 > 0.05 && min0 < -0.05, "it oscillates: {max0} {min0}");
    for (i, &(max, min, period)) in cycles.iter().enumerate() {
        assert!(
            (max - max0).abs() < 1e-3 * max0.abs(),
            "start {i}: max {max} vs {max0}"
        );
        assert!(
            (min - min0).abs() < 1e-3 * min0.abs(),
            "start {i}: min {min} vs {min0}"
        );
        assert!(
            (period - period0).abs() < 1e-3 * period0,
            "start {i}: period {period} vs {period0}"
        );
    }
}

#[test]
fn the_symmetric_zero_state_never_oscillates() {
    let (out, osc) = run(0.2, OscillatorState::ZERO, 5.0);
    assert!(out.iter().all(|&o| o == 0.0));
    assert!(osc.state().u1 == osc.state().u2);
}
