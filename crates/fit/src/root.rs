//! A bracketed root finder: Illinois-modified regula falsi, which keeps the bracket (so it cannot
//! leave the domain or diverge) yet converges superlinearly on smooth functions.

use crate::FitError;

/// Iteration cap; with halving fall-back the bracket shrinks at least by 2 every other step, so
/// 200 iterations reach the resolution of f64 on any finite bracket.
pub const ROOT_MAX_ITERATIONS: usize = 200;

/// The checks both root finders make of a bracket's ends (a ≤ b): each value finite, an end that
/// is a root returned as `Some`, and a sign change between them; `None` for a good bracket.
pub(crate) fn check_bracket(
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
) -> Result<Option<f64>, FitError> {
    for (x, v) in [(a, fa), (b, fb)] {
        if !v.is_finite() {
            return Err(FitError::NotFiniteValue { x });
        }
    }
    if fa == 0.0 {
        return Ok(Some(a));
    }
    if fb == 0.0 {
        return Ok(Some(b));
    }
    if fa.signum() == fb.signum() {
        return Err(FitError::NoBracket {
            lo: a,
            hi: b,
            f_lo: fa,
            f_hi: fb,
        });
    }
    Ok(None)
}

/// Finds x in [lo, hi] with f(x) = 0, to an absolute tolerance `x_tol` in x. f(lo) and f(hi)
/// must have opposite signs (or one of them be zero).
///
/// ```
/// // The cube root of 2, bracketed by 1 and 2.
/// let x = cgtc_fit::find_root(|x| x * x * x - 2.0, 1.0, 2.0, 1e-12)?;
/// assert!((x - 2f64.cbrt()).abs() < 1e-12);
/// // No sign change in the bracket is an error, not a guess.
/// assert!(matches!(
///     cgtc_fit::find_root(|x| x * x + 1.0, -1.0, 1.0, 1e-12),
///     Err(cgtc_fit::FitError::NoBracket { .. })
/// ));
/// # Ok::<(), cgtc_fit::FitError>(())
/// ```
pub fn find_root(
    mut f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    x_tol: f64,
) -> Result<f64, FitError> {
    let (mut a, mut b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let mut fa = f(a);
    let mut fb = f(b);
    if let Some(root) = check_bracket((a, fa), (b, fb))? {
        return Ok(root);
    }
    let mut side = 0i8;
    for i in 0..ROOT_MAX_ITERATIONS {
        if (b - a).abs() <= x_tol {
            break;
        }
        // Every third step bisect, so the bracket always shrinks geometrically.
        let c = if i % 3 == 2 {
            0.5 * (a + b)
        } else {
            let c = (a * fb - b * fa) / (fb - fa);
            if c > a && c < b {
                c
            } else {
                0.5 * (a + b)
            }
        };
        let fc = f(c);
        if !fc.is_finite() {
            return Err(FitError::NotFiniteValue { x: c });
        }
        if fc == 0.0 {
            return Ok(c);
        }
        if fc.signum() == fb.signum() {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Ok(if fa.abs() < fb.abs() { a } else { b })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(f: fn(f64) -> f64, lo: f64, hi: f64, root: f64) {
        let x = find_root(f, lo, hi, 1e-12).expect("root");
        assert!((x - root).abs() < 1e-10, "{x} vs {root}");
    }

    #[test]
    fn roots() {
        check(|x| x * x - 2.0, 0.0, 2.0, std::f64::consts::SQRT_2);
        check(|x| x.cos() - x, 0.0, 1.0, 0.739_085_133_215_160_6);
        check(|x| (x - 0.3).powi(3), -1.0, 1.0, 0.3);
        check(|x| x.exp() - 10.0, 5.0, 0.0, 10f64.ln());
        check(|x| if x < 0.25 { -1.0 } else { 1.0 }, 0.0, 1.0, 0.25);
    }

    #[test]
    fn errors() {
        assert!(matches!(
            find_root(|x| x * x + 1.0, -1.0, 1.0, 1e-9),
            Err(FitError::NoBracket { .. })
        ));
        assert!(matches!(
            find_root(|x| if x > 0.9 { f64::NAN } else { x - 0.5 }, 0.0, 1.0, 1e-9),
            Err(FitError::NotFiniteValue { .. })
        ));
    }
}
