//! Compact display of numbers in messages: a value such as 1e300 printed with `{}` has 301
//! digits, which buries the message around it. [`Compact`] prints such values in scientific
//! notation and every other value exactly as `{}` would (shortest round-trip form).

/// Magnitudes from this one up are printed in scientific notation: no physical input here is
/// that large, and a value of 1e9 or more is almost always a mistake best shown as such.
pub const COMPACT_LARGE: f64 = 1e9;
/// Non-zero magnitudes below this one are printed in scientific notation.
pub const COMPACT_SMALL: f64 = 1e-6;

/// A number displayed compactly: `{}` for ordinary magnitudes, `{:e}` for huge and tiny ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compact(pub f64);

impl std::fmt::Display for Compact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        let a = v.abs();
        if !v.is_finite() || a == 0.0 || (COMPACT_SMALL..COMPACT_LARGE).contains(&a) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Compact;

    fn check(v: f64, expected: &str) {
        assert_eq!(Compact(v).to_string(), expected);
    }

    #[test]
    fn compact_numbers() {
        check(0.0, "0");
        check(-35.5, "-35.5");
        check(999_999_999.5, "999999999.5");
        check(1e9, "1e9");
        check(1e12, "1e12");
        check(1e300, "1e300");
        check(-1.25e-300, "-1.25e-300");
        check(1e-6, "0.000001");
        check(f64::NAN, "NaN");
        check(f64::NEG_INFINITY, "-inf");
        check(f64::MAX, "1.7976931348623157e308");
    }
}
