//! Serde adapters for values stored in their text form (`white`, `sensor:1:gain=0.2`): the
//! settings file holds what a user types at the command line, and a typo is refused at load,
//! with the file's line and column, by the type's own parser.
//!
//! ```
//! #[derive(serde::Deserialize)]
//! struct Settings {
//!     #[serde(with = "fdi_vocab::text_form")]
//!     rate: std::net::Ipv4Addr,
//! }
//! let s: Settings = toml::from_str("rate = '10.0.0.1'").unwrap();
//! assert_eq!(s.rate.octets(), [10, 0, 0, 1]);
//! assert!(toml::from_str::<Settings>("rate = 'ten'").is_err());
//! ```

use std::fmt::Display;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serializer};

/// The one of `all` whose `Display` form is `text`: the parser of a set of named choices, so
/// that each name is written once, where it is displayed.
///
/// ```
/// assert_eq!(fdi_vocab::text_form::named(&[false, true], "true"), Some(true));
/// assert_eq!(fdi_vocab::text_form::named(&[false, true], "yes"), None);
/// ```
pub fn named<T: Copy + Display>(all: &[T], text: &str) -> Option<T> {
    all.iter()
        .copied()
        .find(|choice| choice.to_string() == text)
}

/// Writes the value's `Display` form.
pub fn serialize<T: Display, S: Serializer>(value: &T, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.collect_str(value)
}

/// Reads the value with its `FromStr`, the parser's message becoming the error.
pub fn deserialize<'de, T, D>(deserializer: D) -> Result<T, D::Error>
where
    T: FromStr,
    T::Err: Display,
    D: Deserializer<'de>,
{
    let text = String::deserialize(deserializer)?;
    text.parse().map_err(serde::de::Error::custom)
}
