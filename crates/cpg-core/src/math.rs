//! The little transcendental arithmetic the controllers need, written out
//! because `core` has no `exp` and the firmware links no libm.

use crate::Real;

/// `e^x` for `x <= 0`: relative error below 1e-5 for `x` in [-4, 0] (the
/// controllers use `x` = -dt/τ, well inside), below 1e-4 down to -20, and
/// 0 below that.
///
/// Halves the argument until it is small, takes a 6-term Taylor series, and
/// squares back up: only multiplications and additions, so every target
/// computes the same bits.
pub fn exp_neg(x: Real) -> Real {
    if x.is_nan() || x > 0.0 {
        return 1.0;
    }
    if x < -20.0 {
        return 0.0;
    }
    let mut r = x;
    let mut halvings = 0;
    while r < -0.0625 {
        r *= 0.5;
        halvings += 1;
    }
    let mut e =
        1.0 + r * (1.0 + r * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0)))));
    for _ in 0..halvings {
        e *= e;
    }
    e
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    #[test]
    fn matches_std_exp() {
        for i in 0..=400 {
            let x = -(i as f32) * 0.05;
            let rel = (exp_neg(x) - x.exp()).abs() / x.exp();
            let bound = if x >= -4.0 { 1e-5 } else { 1e-4 };
            assert!(rel < bound, "x = {x}: {} vs {}", exp_neg(x), x.exp());
        }
    }
}
