//! Sine and cosine of small angles, inlined for the integrator's hot loop.
//!
//! Why not the library function: a call costs tens of nanoseconds of which much is the call
//! itself — every floating-point register is caller-saved, so the values live in a force
//! evaluation are stored and reloaded around it, and the out-of-order core cannot overlap it
//! with the surrounding arithmetic. Inlined, the series is a short chain of multiplications the
//! compiler interleaves with the rest of the step. It agrees with the library to a few units
//! in the last place (tests below), so results change only at the rounding level. (Inlined
//! arctangent and exponential were tried for the drift angle and the wake and measured no
//! faster than the library's: docs/performance.md.)
//!
//! The rudder angle never exceeds the steering limit (35° = 0.61 rad on every bundled ship) and
//! the heading moves by well under 0.1 rad within one RK4 stage, so the integrator only ever
//! needs the sine and cosine of angles below [`SMALL_ANGLE_RAD`]. There the Taylor series,
//! evaluated in the square of the angle, is as accurate as the library function (the first
//! omitted terms, x¹⁷/17! and x¹⁸/18! at 0.75 rad, are 3e-17 and 1e-18 of the value: below
//! half an ulp) and, inlined, costs a few multiplications instead of a call that the
//! out-of-order core cannot look past. Larger angles go to the library function.
//!
//! The series' coefficients are 1/k! with alternating signs: nothing is fitted.
//!
/// Largest |angle| (rad) evaluated by the series; beyond it [`f64::sin_cos`] is called.
pub const SMALL_ANGLE_RAD: f64 = 0.75;

/// (−1)ᵏ/(2k+1)!, k = 0…7: sin x = x Σ sₖ x²ᵏ.
const SIN: [f64; 8] = [
    1.0,
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
];

/// (−1)ᵏ/(2k)!, k = 0…8: cos x = Σ cₖ x²ᵏ.
const COS: [f64; 9] = [
    1.0,
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// (sin x, cos x), by the series for |x| ≤ [`SMALL_ANGLE_RAD`] and by [`f64::sin_cos`] beyond.
///
/// Agrees with the library function to a few units in the last place (tested below over the
/// whole small range).
#[inline]
pub fn sin_cos_small(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > SMALL_ANGLE_RAD {
        return x.sin_cos();
    }
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    // Estrin's scheme: pairs, then pairs of pairs, so the chain is short.
    let s = (SIN[0] + SIN[1] * x2 + (SIN[2] + SIN[3] * x2) * x4)
        + (SIN[4] + SIN[5] * x2 + (SIN[6] + SIN[7] * x2) * x4) * x8;
    let c = (COS[0] + COS[1] * x2 + (COS[2] + COS[3] * x2) * x4)
        + (COS[4] + COS[5] * x2 + (COS[6] + COS[7] * x2) * x4) * x8
        + COS[8] * (x8 * x8);
    (x * s, c)
}

/// (sin(a + d), cos(a + d)) from (sin a, cos a) and a small increment `d` (rad): the angle
/// addition formulas, with the increment's sine and cosine from [`sin_cos_small`].
#[inline]
pub fn rotate(sin_a: f64, cos_a: f64, d: f64) -> (f64, f64) {
    let (sd, cd) = sin_cos_small(d);
    (sin_a * cd + cos_a * sd, cos_a * cd - sin_a * sd)
}

/// Largest difference from the step's first evaluation that [`Memo`] forms by a series (the
/// reduced argument of the arctangent, the exponent's difference): 1/64.
pub const MEMO_DIFFERENCE: f64 = 1.0 / 64.0;

/// The arctangent (of the drift angle's tangent) and the exponential (of the wake) at the first
/// force evaluation of one RK4 step, from which the step's later evaluations — the same ship a
/// fraction of a second later — form theirs by the difference formulas:
///
/// - atan z = atan z₁ + atan w with w = (z − z₁)/(1 + z z₁) (valid for 1 + z z₁ > 0), atan w by
///   its series to w⁹ (the next term, w¹¹/11, is below 1e-18 of w at |w| ≤ 1/64);
/// - eᵃ = eᵃ¹ · e^(a − a₁), the second factor by its series to the 7th power (the next term is
///   below 1e-19 at |a − a₁| ≤ 1/64).
///
/// Both identities are exact; the series are evaluated in Estrin's pairs. A difference beyond
/// [`MEMO_DIFFERENCE`] goes to the library. A fresh (`default`) memo records the first call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Memo {
    atan: Option<(f64, f64)>,
    exp: Option<(f64, f64)>,
}

impl Memo {
    /// atan(n/d) for d > 0 (the first call by the library, and recorded as z₁ = n/d).
    ///
    /// The later calls form w = (z − z₁)/(1 + z z₁) as (n − z₁ d)/(d + z₁ n) — the same
    /// quotient with both sides multiplied by d — so that they divide once instead of twice
    /// (n/d, then the difference quotient); d + z₁ n > 0 is 1 + z z₁ > 0.
    #[inline(always)]
    pub fn atan_ratio(&mut self, n: f64, d: f64) -> f64 {
        match self.atan {
            Some((z1, a1)) => {
                let den = d + z1 * n;
                let w = (n - z1 * d) / den;
                if den > 0.0 && w.abs() <= MEMO_DIFFERENCE {
                    // atan w = w + w³ q(w²): a₁ + w is formed beside the series.
                    let w2 = w * w;
                    let w4 = w2 * w2;
                    let q = (w2 * (1.0 / 5.0) - 1.0 / 3.0) + (w2 * (1.0 / 9.0) - 1.0 / 7.0) * w4;
                    (a1 + w) + (w * w2) * q
                } else {
                    (n / d).atan()
                }
            }
            None => {
                let z = n / d;
                let a = z.atan();
                self.atan = Some((z, a));
                a
            }
        }
    }

    /// s eᵃ (eᵃ by the library at the first call, and recorded). The factor `s` is taken so
    /// that the later calls form (s eᵃ¹) e^(a − a₁): the product s eᵃ¹ is ready before the
    /// series, and the result waits on the series for one multiplication.
    #[inline(always)]
    pub fn exp_times(&mut self, a: f64, s: f64) -> f64 {
        match self.exp {
            Some((a1, e1)) if (a - a1).abs() <= MEMO_DIFFERENCE => {
                let d = a - a1;
                let d2 = d * d;
                let d4 = d2 * d2;
                let p = ((1.0 + d) + (0.5 + d * (1.0 / 6.0)) * d2)
                    + ((1.0 / 24.0 + d * (1.0 / 120.0)) + (1.0 / 720.0 + d * (1.0 / 5040.0)) * d2)
                        * d4;
                (s * e1) * p
            }
            Some(_) => s * a.exp(),
            None => {
                let e = a.exp();
                self.exp = Some((a, e));
                s * e
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Units in the last place between `a` and the reference `b` (relative to |b|, and to 1e-300
    /// near zero).
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (b.abs().max(1e-300) * f64::EPSILON)
    }

    #[test]
    fn series_matches_the_library_over_the_small_range() {
        // 200 001 angles across ±0.75 rad, including 0 and both ends.
        let (mut worst_sin, mut worst_cos) = (0.0f64, 0.0f64);
        for i in -100_000..=100_000 {
            let x = SMALL_ANGLE_RAD * f64::from(i) / 100_000.0;
            let (s, c) = sin_cos_small(x);
            let (s_ref, c_ref) = x.sin_cos();
            if x != 0.0 {
                worst_sin = worst_sin.max(ulps(s, s_ref));
            } else {
                assert_eq!(s, 0.0);
            }
            worst_cos = worst_cos.max(ulps(c, c_ref));
        }
        // The library is within 1 ulp of the truth; the series' rounding adds about two more.
        assert!(worst_sin <= 4.0, "sin: {worst_sin} ulp");
        assert!(worst_cos <= 4.0, "cos: {worst_cos} ulp");
    }

    #[test]
    fn memo_differences_match_the_library() {
        // From references across the drift angles and wake exponents a ship meets, to values
        // up to the largest difference either side (and beyond, where the library answers).
        // The error is measured in ulps of the larger of the two terms summed (a₁ and the
        // result): where the sum cancels to near zero its relative error grows, its absolute
        // error does not, and an absolute 1e-19 rad of drift angle is what the model sees.
        let (mut worst_atan, mut worst_exp) = (0.0f64, 0.0f64);
        // The arctangent's argument is the ratio −v/u of sway and surge speeds: denominators
        // from a slow model to a fast full-scale ship, the reference the library at the
        // rounded ratio.
        for d in [0.05, 1.179, 7.97, 15.5] {
            for z1 in [-0.6, -0.2, -1e-3, 0.0, 1e-4, 0.05, 0.3, 0.7] {
                let mut m = Memo::default();
                let a1 = m.atan_ratio(z1 * d, d);
                assert_eq!(a1, f64::atan(z1 * d / d));
                for i in -2_000..=2_000 {
                    let z = z1 + 0.03 * f64::from(i) / 2_000.0;
                    // The sway speed a ratio z implies, and the same speed a step later.
                    for dd in [d, d * (1.0 + 1e-3)] {
                        let n = z * dd;
                        let (got, want) = (m.atan_ratio(n, dd), (n / dd).atan());
                        let scale = a1.abs().max(want.abs()).max(1e-300);
                        worst_atan = worst_atan.max((got - want).abs() / (scale * f64::EPSILON));
                    }
                }
            }
        }
        // The factor is the inflow's u B: of either sign, from a model's to a ship's speed.
        for s in [1.0, -0.3, 0.05, 7.2] {
            for a1 in [-2.0, -0.7, -0.01, 0.0] {
                let mut m = Memo::default();
                assert_eq!(m.exp_times(a1, s), s * f64::exp(a1));
                for i in -2_000..=2_000 {
                    let a = a1 + 0.03 * f64::from(i) / 2_000.0;
                    worst_exp = worst_exp.max(ulps(m.exp_times(a, s), s * a.exp()));
                }
            }
        }
        assert!(worst_atan <= 4.0, "atan: {worst_atan} ulp");
        assert!(worst_exp <= 4.0, "exp: {worst_exp} ulp");
    }

    #[test]
    fn large_and_non_finite_angles_go_to_the_library() {
        for x in [0.76, -2.0, 10.0, 1e6] {
            assert_eq!(sin_cos_small(x), x.sin_cos());
        }
        let (s, c) = sin_cos_small(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }

    #[test]
    fn rotation_is_the_angle_sum() {
        // sin/cos of a + d against the library at a + d, for headings of several turns.
        for a in [0.0, 1.0, -2.5, 40.0, 1234.5] {
            let (sa, ca) = f64::sin_cos(a);
            for d in [-0.1, -1e-3, 0.0, 2e-4, 0.05, 0.3] {
                let (s, c) = rotate(sa, ca, d);
                let (s_ref, c_ref) = (a + d).sin_cos();
                // Absolute: the library's sin(a + d) carries the rounding of a + d itself
                // (|a| ulp), which the rotation does not.
                let tol = 8.0 * f64::EPSILON * (1.0 + a.abs());
                assert!((s - s_ref).abs() <= tol, "sin({a} + {d}): {s} vs {s_ref}");
                assert!((c - c_ref).abs() <= tol, "cos({a} + {d}): {c} vs {c_ref}");
            }
        }
    }
}
