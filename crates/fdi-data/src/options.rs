//! How to read test files whatever their format: the channels, the sample interval where the
//! file has none, and the layout of delimited text.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::Columns;

/// How to read the test files of a data set, checked once (see [`ReadOptions::check`]).
///
/// `columns` names the channels in each format's words: column names in delimited text, node
/// and direction (`101+X`) in Universal Files, array names in `.npz` and `.mat`, column
/// numbers (from 1) in `.npy`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ReadOptions {
    /// Which channels are the inputs and the outputs.
    #[serde(flatten)]
    pub columns: Columns,
    /// Sample interval (s) for files without a time column or abscissa (`--dt`, or 1 /
    /// `--sample-rate`); where a file has one, the two must agree.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// The delimiter of text files; `None`: detected from the header line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delimiter: Option<Delimiter>,
    /// Lines of text files skipped before the header (a logger's preamble).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub skip_rows: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// What is wrong with a set of read options.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptionsProblem {
    /// The sample interval is not a positive finite number.
    #[error("the sample interval must be a positive number of seconds, not {dt}")]
    BadInterval {
        /// The interval given (s).
        dt: f64,
    },
}

impl ReadOptions {
    /// Options reading `columns` with everything else detected.
    pub fn with_columns(columns: Columns) -> Self {
        Self {
            columns,
            ..Self::default()
        }
    }

    /// Refuses an interval that is not positive and finite.
    pub fn check(&self) -> Result<(), OptionsProblem> {
        match self.dt {
            Some(dt) if !(dt.is_finite() && dt > 0.0) => Err(OptionsProblem::BadInterval { dt }),
            _ => Ok(()),
        }
    }
}

/// The field delimiter of a text file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Delimiter {
    /// `,`
    Comma,
    /// `;` (the decimal separator may then be a comma, as European loggers write it).
    Semicolon,
    /// A tab.
    Tab,
    /// Runs of spaces or tabs.
    Whitespace,
}

impl Delimiter {
    /// Every delimiter.
    pub const ALL: [Delimiter; 4] = [
        Delimiter::Comma,
        Delimiter::Semicolon,
        Delimiter::Tab,
        Delimiter::Whitespace,
    ];

    /// The byte a delimited file splits on (`Whitespace`: a space, runs collapsed).
    pub fn byte(self) -> u8 {
        match self {
            Delimiter::Comma => b',',
            Delimiter::Semicolon => b';',
            Delimiter::Tab => b'\t',
            Delimiter::Whitespace => b' ',
        }
    }

    /// The delimiter of a header line: of comma, semicolon and tab, the one that splits it into
    /// the most fields (in that order on a tie); whitespace only when none of them splits it,
    /// since names may hold spaces (`force N;acc m/s2`); `None` for a single name.
    pub fn detect(header: &str) -> Option<Delimiter> {
        let mut best: Option<(usize, Delimiter)> = None;
        for d in [Delimiter::Comma, Delimiter::Semicolon, Delimiter::Tab] {
            let fields = header.split(char::from(d.byte())).count();
            if fields > 1 && best.is_none_or(|(most, _)| fields > most) {
                best = Some((fields, d));
            }
        }
        best.map(|(_, d)| d)
            .or_else(|| (header.split_whitespace().count() > 1).then_some(Delimiter::Whitespace))
    }
}

impl fmt::Display for Delimiter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Delimiter::Comma => "comma",
            Delimiter::Semicolon => "semicolon",
            Delimiter::Tab => "tab",
            Delimiter::Whitespace => "whitespace",
        })
    }
}

/// Text that names no delimiter.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("'{text}' is not a delimiter: give comma, semicolon, tab or whitespace (or , ; \\t)")]
pub struct ParseDelimiterError {
    /// The text given.
    pub text: String,
}

impl FromStr for Delimiter {
    type Err = ParseDelimiterError;

    /// `comma`/`,`, `semicolon`/`;`, `tab`/`\t`, `whitespace`/`space`, in either case.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        // A tab or a space is its own name; anything else is read trimmed.
        let text = match s {
            "\t" | " " => s.to_string(),
            _ => s.trim().to_ascii_lowercase(),
        };
        match text.as_str() {
            "comma" | "," => Ok(Delimiter::Comma),
            "semicolon" | ";" => Ok(Delimiter::Semicolon),
            "tab" | "\\t" | "\t" => Ok(Delimiter::Tab),
            "whitespace" | "space" | " " => Ok(Delimiter::Whitespace),
            _ => Err(ParseDelimiterError {
                text: s.to_string(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_delimiter_that_splits_the_header_most_is_chosen() {
        for (header, expected) in [
            ("time,u1,y1,y2", Some(Delimiter::Comma)),
            ("time;u1;y1", Some(Delimiter::Semicolon)),
            ("time\tu1\ty1", Some(Delimiter::Tab)),
            ("time   u1  y1", Some(Delimiter::Whitespace)),
            // Names with spaces inside a semicolon header stay whole.
            ("time s;force N;acc m/s2;acc 2", Some(Delimiter::Semicolon)),
            ("time", None),
        ] {
            assert_eq!(Delimiter::detect(header), expected, "{header}");
        }
    }

    #[test]
    fn delimiters_parse_by_name_or_character() {
        for d in Delimiter::ALL {
            assert_eq!(d.to_string().parse::<Delimiter>(), Ok(d));
            assert_eq!(char::from(d.byte()).to_string().parse::<Delimiter>(), Ok(d));
        }
        assert_eq!("\\t".parse::<Delimiter>(), Ok(Delimiter::Tab));
        assert!("pipe".parse::<Delimiter>().is_err());
    }

    #[test]
    fn intervals_must_be_positive_and_finite() {
        for (dt, ok) in [
            (Some(1e-3), true),
            (None, true),
            (Some(0.0), false),
            (Some(-1.0), false),
            (Some(f64::NAN), false),
            (Some(f64::INFINITY), false),
        ] {
            let options = ReadOptions {
                dt,
                ..ReadOptions::default()
            };
            assert_eq!(options.check().is_ok(), ok, "{dt:?}");
        }
    }
}
