//! Signal analysis shared by the tests: upward zero crossings, and the phase
//! lag between two periodic signals at their fundamental frequency.
#![allow(dead_code)]

use std::f64::consts::TAU;

/// Times of upward zero crossings of `x` sampled every `dt`, interpolated.
pub fn upward_crossings(x: &[f32], dt: f64) -> Vec<f64> {
    x.windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
        .map(|(i, w)| {
            let frac = f64::from(-w[0]) / f64::from(w[1] - w[0]);
            (i as f64 + frac) * dt
        })
        .collect()
}

/// The mean period between the crossings.
pub fn mean_period(crossings: &[f64]) -> f64 {
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

/// The phase of `x` at frequency `1/period`, radians, over a whole number of
/// periods at the end of the record.
fn fundamental_phase(x: &[f32], dt: f64, period: f64) -> f64 {
    let per = (period / dt).round() as usize;
    let cycles = x.len() / per - 1;
    let n = cycles * per;
    let start = x.len() - n;
    let mean = x[start..].iter().map(|&v| f64::from(v)).sum::<f64>() / n as f64;
    let (mut c, mut s) = (0.0, 0.0);
    for (k, &v) in x[start..].iter().enumerate() {
        let w = TAU * (start + k) as f64 * dt / period;
        c += (f64::from(v) - mean) * w.cos();
        s += (f64::from(v) - mean) * w.sin();
    }
    s.atan2(c)
}

/// How far `b` lags `a`, degrees in `[0, 360)`.
pub fn lag_degrees(a: &[f32], b: &[f32], dt: f64, period: f64) -> f64 {
    let d = (fundamental_phase(a, dt, period) - fundamental_phase(b, dt, period)).to_degrees();
    d.rem_euclid(360.0)
}

/// The distance between two angles in degrees, in `[0, 180]`.
pub fn angle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}
