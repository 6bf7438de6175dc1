//! Where a settings file is wrong, in the words every `fdi` settings reader uses.

use std::fmt;

/// A TOML reader's error, located: "line L, column C: what". The reader's own text spans
/// several lines with a source excerpt, which a one-line error message cannot carry.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TomlError {
    /// 1-based line of the offending text (`None` when the reader gives no place).
    pub line: Option<usize>,
    /// 1-based column on that line.
    pub column: Option<usize>,
    /// The reader's words, on one line.
    pub message: String,
}

impl TomlError {
    /// Locates `error`, raised while reading `text`.
    pub fn new(text: &str, error: &toml::de::Error) -> Self {
        let message = error.message().trim_end().replace('\n', " ");
        match error.span() {
            Some(span) => {
                // The reader's spans fall on character boundaries; were one not to, the place
                // would be counted to the end rather than panic.
                let before = text.get(..span.start).unwrap_or(text);
                let line = before.matches('\n').count() + 1;
                let column = before[before.rfind('\n').map_or(0, |i| i + 1)..]
                    .chars()
                    .count()
                    + 1;
                Self {
                    line: Some(line),
                    column: Some(column),
                    message,
                }
            }
            None => Self {
                line: None,
                column: None,
                message,
            },
        }
    }
}

impl fmt::Display for TomlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (Some(line), Some(column)) => {
                write!(f, "line {line}, column {column}: {}", self.message)
            }
            _ => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for TomlError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Settings {
        limit: f64,
    }

    fn locate(text: &str) -> TomlError {
        let error = toml::from_str::<Settings>(text).unwrap_err();
        TomlError::new(text, &error)
    }

    #[test]
    fn the_place_is_the_offending_key() {
        let e = locate("limit = 1.0\n\n  lmit = 2.0\n");
        assert_eq!((e.line, e.column), (Some(3), Some(3)), "{e}");
        assert!(e.to_string().starts_with("line 3, column 3: "), "{e}");
        assert!(!e.message.contains('\n'));
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        // "é" is two bytes; the key after it is the 4th character.
        let e = locate("é = 1\n");
        assert_eq!(e.line, Some(1), "{e}");
        assert_eq!(e.column, Some(1), "{e}");
        let e = locate("limit = \"é\"\n");
        assert_eq!(e.line, Some(1), "{e}");
        assert_eq!(e.column, Some(9), "{e}");
    }
}
