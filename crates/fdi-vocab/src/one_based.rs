//! Serde for 0-based indices that users read and write 1-based (`Option<usize>`).

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serializer};

/// Writes `Some(i)` as `i + 1`, `None` as null.
pub fn serialize<S: Serializer>(index: &Option<usize>, s: S) -> Result<S::Ok, S::Error> {
    match index {
        Some(i) => s.serialize_some(&(i + 1)),
        None => s.serialize_none(),
    }
}

/// Reads a 1-based number (or null) into a 0-based index.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
    match Option::<usize>::deserialize(d)? {
        Some(0) => Err(D::Error::custom("indices start at 1")),
        Some(i) => Ok(Some(i - 1)),
        None => Ok(None),
    }
}
