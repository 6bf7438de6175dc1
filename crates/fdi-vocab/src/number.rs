//! Numbers in messages: as written when ordinary, in exponent form when huge or tiny, so that a
//! user's 1e300 is not echoed as a 301-digit decimal.

use std::fmt;

/// `value` for a message: `0.05`, `25000`, `1e6`, `1e300`, `2.5e-9`, `NaN` (exponent form
/// from 1e6 up and below 1e-4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let magnitude = v.abs();
        if !v.is_finite() || v == 0.0 || (1e-4..1e6).contains(&magnitude) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Number;

    #[test]
    fn ordinary_numbers_read_as_written_and_extreme_ones_in_exponent_form() {
        let shown = |v: f64| Number(v).to_string();
        assert_eq!(shown(0.05), "0.05");
        assert_eq!(shown(-12.5), "-12.5");
        assert_eq!(shown(1e-4), "0.0001");
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(1e300), "1e300");
        assert_eq!(shown(-2.5e-9), "-2.5e-9");
        assert_eq!(shown(1e6), "1e6");
        assert_eq!(shown(999999.0), "999999");
        assert_eq!(shown(2.5e4), "25000");
        assert_eq!(shown(f64::NAN), "NaN");
        assert_eq!(shown(f64::INFINITY), "inf");
    }
}
