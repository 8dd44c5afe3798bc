//! Serde for `[Real; N]` of any `N` (serde's own impls stop at 32 and are not const-generic):
//! a tuple of `N` numbers, so compact formats carry no length.

use core::fmt;

use serde::de::{Error, SeqAccess, Visitor};
use serde::ser::SerializeTuple;
use serde::{Deserializer, Serializer};

use crate::Real;

pub fn serialize<S: Serializer, const N: usize>(
    values: &[Real; N],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    let mut tuple = serializer.serialize_tuple(N)?;
    for v in values {
        tuple.serialize_element(v)?;
    }
    tuple.end()
}

pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(
    deserializer: D,
) -> Result<[Real; N], D::Error> {
    struct Numbers<const N: usize>;

    impl<'de, const N: usize> Visitor<'de> for Numbers<N> {
        type Value = [Real; N];

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "{N} numbers")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[Real; N], A::Error> {
            let mut values = [0.0; N];
            for (i, v) in values.iter_mut().enumerate() {
                *v = seq
                    .next_element()?
                    .ok_or_else(|| A::Error::invalid_length(i, &self))?;
            }
            Ok(values)
        }
    }

    deserializer.deserialize_tuple(N, Numbers::<N>)
}
