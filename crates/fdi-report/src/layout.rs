//! How the text reports are laid out: their width, counts with their nouns, and threshold
//! values, in the words every report (terminal and HTML) shares.

/// Columns a line of a text report fits in by default.
pub const COLUMNS: usize = 100;

/// The width of the text reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Width {
    /// Every line within [`COLUMNS`]: long lines are wrapped at spaces, continuation lines
    /// indented, and wide tables laid out in narrower columns.
    #[default]
    Narrow,
    /// Each item on one line however long it is (for wide terminals, `grep` and diffs).
    Wide,
}

impl Width {
    /// `Wide` when `wide` is set (a `--wide` option), else `Narrow`.
    pub fn wide_if(wide: bool) -> Self {
        if wide { Self::Wide } else { Self::Narrow }
    }

    /// `text` as lines that fit this width: the first after `first`, the others after `rest`
    /// (a word longer than a line stands alone on its line). No final newline. `Wide` keeps
    /// `text` on one line after `first`.
    pub fn wrap(self, first: &str, text: &str, rest: &str) -> String {
        if self == Self::Wide {
            return format!("{first}{text}");
        }
        let mut out = String::with_capacity(text.len() + 16);
        let mut line = String::from(first);
        let mut fresh = true;
        for word in text.split(' ').filter(|w| !w.is_empty()) {
            let used = line.chars().count();
            if !fresh && used + 1 + word.chars().count() > COLUMNS {
                out.push_str(&line);
                out.push('\n');
                line = String::from(rest);
                fresh = true;
            }
            if !fresh {
                line.push(' ');
            }
            line.push_str(word);
            fresh = false;
        }
        out.push_str(&line);
        out
    }

    /// [`Width::wrap`] with no prefix on the first line and `rest` on the others, then a
    /// newline.
    pub fn paragraph(self, text: &str, rest: &str) -> String {
        format!("{}\n", self.wrap("", text, rest))
    }
}

/// "1 input", "3 inputs": `n` and `noun`, plural with an `s` unless `n` is 1.
pub fn count(n: usize, noun: &str) -> String {
    count_as(n, noun, &format!("{noun}s"))
}

/// [`count`] of a noun with a plural of its own ("1 degree of freedom", "5 degrees of
/// freedom").
pub fn count_as(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

/// A fraction as a percentage with one decimal: 0.05 is `5.0 %`.
pub(crate) fn percent(v: f64) -> String {
    format!("{:.1} %", 100.0 * v)
}

/// A threshold as every report prints it: three significant digits at most, trailing zeros
/// dropped (10 is `1e1`, 3.2104 is `3.21e0`, 0.01 is `1e-2`).
pub fn limit(v: f64) -> String {
    let text = format!("{v:.2e}");
    match text.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => {
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            format!("{mantissa}e{exponent}")
        }
        _ => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_take_the_plural_except_for_one() {
        assert_eq!(count(1, "input"), "1 input");
        assert_eq!(count(0, "input"), "0 inputs");
        assert_eq!(count(3, "realization"), "3 realizations");
        let dof = |n| count_as(n, "degree of freedom", "degrees of freedom");
        assert_eq!(dof(1), "1 degree of freedom");
        assert_eq!(dof(5), "5 degrees of freedom");
    }

    #[test]
    fn limits_drop_trailing_zeros() {
        assert_eq!(limit(10.0), "1e1");
        assert_eq!(limit(3.2104), "3.21e0");
        assert_eq!(limit(0.01), "1e-2");
        assert_eq!(limit(1.5e-3), "1.5e-3");
    }

    #[test]
    fn narrow_lines_fit_and_keep_every_word() {
        let text = "word ".repeat(60);
        let wrapped = Width::Narrow.wrap("- ", &text, "  ");
        assert!(wrapped.lines().count() > 2);
        assert!(
            wrapped.lines().all(|l| l.chars().count() <= COLUMNS),
            "{wrapped}"
        );
        assert!(wrapped.starts_with("- word"));
        assert!(wrapped.lines().skip(1).all(|l| l.starts_with("  word")));
        assert_eq!(
            wrapped.split_whitespace().filter(|w| *w == "word").count(),
            60
        );
        let wide = Width::Wide.wrap("- ", &text, "  ");
        assert_eq!(wide.lines().count(), 1);
        // A word longer than a line stands alone rather than being cut.
        let long = "x".repeat(120);
        let wrapped = Width::Narrow.wrap("", &format!("a {long} b"), "");
        assert_eq!(wrapped, format!("a\n{long}\nb"));
    }
}
