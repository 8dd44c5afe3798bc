//! Support-leg changes from the feet's force sensors (paper §3.1).

use crate::{CpgError, Real};

/// A leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Leg {
    /// The left leg.
    Left,
    /// The right leg.
    Right,
}

impl Leg {
    /// The other leg.
    pub const fn other(self) -> Self {
        match self {
            Leg::Left => Leg::Right,
            Leg::Right => Leg::Left,
        }
    }

    /// 0 for the left leg, 1 for the right.
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Finds the support leg from the total normal force under each foot.
///
/// The support leg is the more loaded foot. To ignore chatter in double
/// support, it changes only when the other foot carries `switch_margin_n`
/// more than the current one and at least `min_load_n`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SupportDetector {
    /// The least force, N, for a foot to count as a support. Default 5 N
    /// (about a tenth of the NAO's weight).
    pub min_load_n: Real,
    /// How much more, N, the other foot must carry to take over. Default 5 N.
    pub switch_margin_n: Real,
    #[cfg_attr(feature = "serde", serde(skip))]
    support: Option<Leg>,
}

impl Default for SupportDetector {
    fn default() -> Self {
        Self {
            min_load_n: 5.0,
            switch_margin_n: 5.0,
            support: None,
        }
    }
}

impl SupportDetector {
    /// A detector with the given thresholds in newtons.
    pub fn new(min_load_n: Real, switch_margin_n: Real) -> Result<Self, CpgError> {
        for (name, value) in [
            ("min_load_n", min_load_n),
            ("switch_margin_n", switch_margin_n),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(CpgError::InvalidControllerParameter {
                    name,
                    value,
                    requirement: "must be >= 0 N and finite",
                });
            }
        }
        Ok(Self {
            min_load_n,
            switch_margin_n,
            support: None,
        })
    }

    /// The current support leg, once one foot has been loaded.
    pub fn support(&self) -> Option<Leg> {
        self.support
    }

    /// Takes the feet's forces (N); returns the new support leg when it
    /// changed from the other leg (the first support seen is not a change).
    pub fn update(&mut self, left_n: Real, right_n: Real) -> Option<Leg> {
        let force = |leg: Leg| match leg {
            Leg::Left => left_n,
            Leg::Right => right_n,
        };
        match self.support {
            None => {
                let leg = if left_n >= right_n {
                    Leg::Left
                } else {
                    Leg::Right
                };
                if force(leg) >= self.min_load_n {
                    self.support = Some(leg);
                }
                None
            }
            Some(current) => {
                let other = current.other();
                let takes_over = force(other) >= self.min_load_n
                    && force(other) > force(current) + self.switch_margin_n;
                if takes_over {
                    self.support = Some(other);
                    Some(other)
                } else {
                    None
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_each_change_once() {
        let mut d = SupportDetector::default();
        assert_eq!(d.update(20.0, 10.0), None);
        assert_eq!(d.support(), Some(Leg::Left));
        assert_eq!(d.update(14.0, 18.0), None, "within the margin");
        assert_eq!(d.update(10.0, 30.0), Some(Leg::Right));
        assert_eq!(d.update(10.0, 30.0), None);
        assert_eq!(d.update(40.0, 0.0), Some(Leg::Left));
    }
}
