//! The names of the spec's choices (reset method, crossover, mutation, robust, obstacle shape),
//! read and written through each enum's own serde names, so that the CLI, Python and files
//! share one spelling.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::WalkError;

/// A choice with a fixed list of names.
pub trait Named: Serialize + DeserializeOwned + Sized + 'static {
    /// What the choice is called in errors, e.g. `"reset method"`.
    const WHAT: &'static str;
    /// Its values, the default first.
    fn all() -> &'static [Self];
}

/// The name of `value`: its serde name, or for a variant with settings the `"kind"` its
/// serde form is tagged with.
pub fn name_of<T: Named>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(name)) => name,
        Ok(serde_json::Value::Object(map)) => map
            .get("kind")
            .and_then(|k| k.as_str())
            .unwrap_or_default()
            .to_owned(),
        _ => String::new(),
    }
}

/// The value named `name` (a variant with settings takes its defaults); an unknown name is
/// an error that lists the known ones.
pub fn parse_name<T: Named>(name: &str) -> Result<T, WalkError> {
    T::all()
        .iter()
        .find(|v| name_of(*v) == name)
        .map(|v| {
            serde_json::to_value(v)
                .and_then(serde_json::from_value)
                .expect("a value reads back its own form")
        })
        .ok_or_else(|| WalkError::Spec {
            reason: format!(
                "`{name}` is no {}: one of {}",
                T::WHAT,
                T::all().iter().map(name_of).collect::<Vec<_>>().join(", ")
            ),
        })
}

macro_rules! named {
    ($ty:ty, $what:literal, [$($v:expr),+ $(,)?]) => {
        impl Named for $ty {
            const WHAT: &'static str = $what;
            fn all() -> &'static [Self] {
                &[$($v),+]
            }
        }
    };
}

named!(
    cpg_core::ResetMethod,
    "reset method",
    [cpg_core::ResetMethod::Hold, cpg_core::ResetMethod::Jump,]
);
named!(
    crate::Robust,
    "way to combine perturbed runs",
    [crate::Robust::Mean, crate::Robust::Worst,]
);
named!(
    crate::Credit,
    "distance to credit",
    [crate::Credit::Torso, crate::Credit::Steps,]
);
named!(
    crate::KeepBy,
    "keep check",
    [
        crate::KeepBy::Score,
        crate::KeepBy::Falls,
        crate::KeepBy::Steps,
    ]
);
named!(
    ga::Crossover,
    "crossover",
    [
        ga::Crossover::Blend { alpha: 0.5 },
        ga::Crossover::Arithmetic,
        ga::Crossover::Uniform,
        ga::Crossover::SinglePoint,
    ]
);
named!(
    ga::Mutation,
    "mutation",
    [ga::Mutation::Uniform, ga::Mutation::Gaussian { sigma: 0.1 },]
);
named!(
    ga::NegativeFitness,
    "negative-fitness rule",
    [ga::NegativeFitness::Clamp, ga::NegativeFitness::Shift,]
);
named!(
    ga::SelectBy,
    "selection weight",
    [ga::SelectBy::Fitness, ga::SelectBy::Kept,]
);
named!(
    nao_sim::ObstacleShape,
    "obstacle shape",
    [
        nao_sim::ObstacleShape::Round,
        nao_sim::ObstacleShape::Triangular,
        nao_sim::ObstacleShape::Rectangular,
    ]
);

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip<T: Named + PartialEq + core::fmt::Debug>() {
        for v in T::all() {
            assert_eq!(&parse_name::<T>(&name_of(v)).unwrap(), v);
        }
        let err = parse_name::<T>("nonsense").unwrap_err().to_string();
        assert!(
            err.contains(T::WHAT) && err.contains(&name_of(&T::all()[0])),
            "{err}"
        );
    }

    #[test]
    fn every_choice_reads_back_its_own_name_and_an_unknown_one_lists_them() {
        round_trip::<cpg_core::ResetMethod>();
        round_trip::<crate::Robust>();
        round_trip::<ga::Crossover>();
        round_trip::<ga::Mutation>();
        round_trip::<ga::NegativeFitness>();
        round_trip::<ga::SelectBy>();
        round_trip::<nao_sim::ObstacleShape>();
        assert_eq!(name_of(&ga::Crossover::SinglePoint), "single_point");
        assert_eq!(name_of(&cpg_core::ResetMethod::Jump), "jump");
    }
}
