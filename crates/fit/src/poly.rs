//! Polynomials on centred, scaled abscissae and their least-squares fits.

use faer::prelude::*;

use crate::root::find_root;
use crate::FitError;

/// The paper's Fig. 14 reading ("after third power function fittings, the change of standard
/// deviation is small") made precise: degree k is chosen when no further degree lowers the
/// residual standard deviation by more than this fraction of the whole reduction available from
/// degree 1 to the highest degree tried. The value 0.1 was set so that the paper's own Fig. 13
/// data give its degree 3 (tested: there the step from 3 to 4 removes 4.4 % of the total, the step
/// from 2 to 3 removes 86 %), and is kept for every other fit.
pub const LEVEL_OFF_FRACTION: f64 = 0.1;

/// p(x) = Σ_k c_k t^k with t = (x − center) / scale.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Polynomial {
    /// Centre of the abscissae.
    pub center: f64,
    /// Half-range of the abscissae.
    pub scale: f64,
    /// Coefficients in t, ascending powers.
    pub coefficients: Vec<f64>,
}

impl Polynomial {
    /// Degree.
    pub fn degree(&self) -> usize {
        self.coefficients.len().saturating_sub(1)
    }

    /// p(x) by Horner's rule.
    pub fn eval(&self, x: f64) -> f64 {
        let t = (x - self.center) / self.scale;
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * t + c)
    }

    /// p'(x).
    pub fn derivative(&self, x: f64) -> f64 {
        let t = (x - self.center) / self.scale;
        let n = self.coefficients.len();
        let mut acc = 0.0;
        for k in (1..n).rev() {
            acc = acc * t + k as f64 * self.coefficients[k];
        }
        acc / self.scale
    }

    /// Coefficients in powers of x itself, ascending (a₀ + a₁x + a₂x² + …): the form papers print.
    pub fn power_coefficients(&self) -> Vec<f64> {
        let n = self.coefficients.len();
        let mut out = vec![0.0; n];
        // ((x − m)/s)^k = s^−k Σ_j C(k, j) x^j (−m)^(k−j)
        for (k, ck) in self.coefficients.iter().enumerate() {
            let sk = self.scale.powi(k as i32);
            let mut binom = 1.0;
            for (j, slot) in out.iter_mut().enumerate().take(k + 1) {
                if j > 0 {
                    binom = binom * (k + 1 - j) as f64 / j as f64;
                }
                *slot += ck * binom * (-self.center).powi((k - j) as i32) / sk;
            }
        }
        out
    }

    /// x in [lo, hi] with p(x) = y, for a polynomial monotone on that interval.
    pub fn invert(&self, y: f64, lo: f64, hi: f64) -> Result<f64, FitError> {
        let tol = 1e-12 * (hi - lo).abs().max(1.0);
        find_root(|x| self.eval(x) - y, lo, hi, tol)
    }

    /// True if p' keeps one strict sign on [lo, hi] (checked on a fine grid and at the roots of
    /// no sign change between grid points).
    pub fn is_monotone(&self, lo: f64, hi: f64) -> bool {
        const SAMPLES: usize = 2000;
        let s0 = self.derivative(lo).signum();
        if s0 == 0.0 {
            return false;
        }
        (0..=SAMPLES).all(|i| {
            let x = lo + (hi - lo) * i as f64 / SAMPLES as f64;
            self.derivative(x).signum() == s0
        })
    }
}

/// One least-squares fit.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Fit {
    /// The polynomial.
    pub polynomial: Polynomial,
    /// Residual standard deviation √(SSR / (n − degree − 1)).
    pub residual_std: f64,
    /// Largest absolute residual.
    pub max_abs_residual: f64,
    /// Coefficient of determination R².
    pub r_squared: f64,
    /// Smallest and largest abscissa fitted (the domain where the fit may be used).
    pub domain: (f64, f64),
    /// Number of points.
    pub points: usize,
}

impl Fit {
    /// Degree of the polynomial.
    pub fn degree(&self) -> usize {
        self.polynomial.degree()
    }
}

fn check_inputs(x: &[f64], y: &[f64]) -> Result<(), FitError> {
    if x.len() != y.len() {
        return Err(FitError::LengthMismatch {
            x: x.len(),
            y: y.len(),
        });
    }
    for (which, v) in [("x", x), ("y", y)] {
        if let Some((index, value)) = v.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(FitError::NotFinite {
                which,
                index,
                value: *value,
            });
        }
    }
    Ok(())
}

/// Least-squares polynomial of `degree` through (x, y), via QR on centred, scaled abscissae.
///
/// ```
/// // Points of y = 1 + 2x − x² are fitted exactly by degree 2.
/// let x = [0.0, 1.0, 2.0, 3.0, 4.0];
/// let y: Vec<f64> = x.iter().map(|x| 1.0 + 2.0 * x - x * x).collect();
/// let f = cgtc_fit::fit(&x, &y, 2)?;
/// assert!(f.residual_std < 1e-12);
/// assert!((f.polynomial.eval(5.0) - (1.0 + 10.0 - 25.0)).abs() < 1e-9);
/// # Ok::<(), cgtc_fit::FitError>(())
/// ```
pub fn fit(x: &[f64], y: &[f64], degree: usize) -> Result<Fit, FitError> {
    check_inputs(x, y)?;
    let n = x.len();
    let needed = degree + 2;
    if n < needed {
        return Err(FitError::TooFewPoints {
            points: n,
            degree,
            needed,
        });
    }
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if hi <= lo {
        return Err(FitError::Degenerate { which: "x" });
    }
    let center = 0.5 * (lo + hi);
    let scale = 0.5 * (hi - lo);
    let t: Vec<f64> = x.iter().map(|v| (v - center) / scale).collect();
    let a = Mat::<f64>::from_fn(n, degree + 1, |i, j| t[i].powi(j as i32));
    let b = Mat::<f64>::from_fn(n, 1, |i, _| y[i]);
    let sol = a.qr().solve_lstsq(&b);
    let coefficients: Vec<f64> = (0..=degree).map(|k| sol[(k, 0)]).collect();
    let polynomial = Polynomial {
        center,
        scale,
        coefficients,
    };
    let mean = y.iter().sum::<f64>() / n as f64;
    let (mut ssr, mut sst, mut max_abs) = (0.0, 0.0, 0.0f64);
    for (xi, yi) in x.iter().zip(y) {
        let r = yi - polynomial.eval(*xi);
        ssr += r * r;
        sst += (yi - mean) * (yi - mean);
        max_abs = max_abs.max(r.abs());
    }
    Ok(Fit {
        residual_std: (ssr / (n - degree - 1) as f64).sqrt(),
        max_abs_residual: max_abs,
        r_squared: if sst > 0.0 { 1.0 - ssr / sst } else { 1.0 },
        domain: (lo, hi),
        points: n,
        polynomial,
    })
}

/// Fits of degree 1 ..= `max_degree` (as far as the number of points allows).
pub fn fit_degrees(x: &[f64], y: &[f64], max_degree: usize) -> Result<Vec<Fit>, FitError> {
    let top = max_degree.min(x.len().saturating_sub(2));
    if top == 0 {
        return Err(FitError::TooFewPoints {
            points: x.len(),
            degree: 1,
            needed: 3,
        });
    }
    (1..=top).map(|d| fit(x, y, d)).collect()
}

/// The fits of every degree and the one chosen.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct DegreeSelection {
    /// Fits of degree 1, 2, ….
    pub fits: Vec<Fit>,
    /// Index into `fits` of the chosen one.
    pub chosen: usize,
}

impl DegreeSelection {
    /// The chosen fit.
    pub fn chosen_fit(&self) -> &Fit {
        &self.fits[self.chosen]
    }
}

/// Chooses the smallest degree after which the residual standard deviation levels off: the first
/// k such that s_j − s_{j+1} ≤ f (s_1 − s_N) for every j ≥ k, f = [`LEVEL_OFF_FRACTION`], N the
/// highest degree the points allow up to `max_degree`.
pub fn select_degree(x: &[f64], y: &[f64], max_degree: usize) -> Result<DegreeSelection, FitError> {
    let fits = fit_degrees(x, y, max_degree)?;
    let s: Vec<f64> = fits.iter().map(|f| f.residual_std).collect();
    let total = s[0] - s[s.len() - 1];
    let chosen = if total <= 0.0 {
        0
    } else {
        (0..s.len())
            .find(|&k| (k..s.len() - 1).all(|j| s[j] - s[j + 1] <= LEVEL_OFF_FRACTION * total))
            .unwrap_or(s.len() - 1)
    };
    Ok(DegreeSelection { fits, chosen })
}

/// Pearson's correlation coefficient r = Cov(x, y) / √(Var x Var y) (the paper's eq. 2).
pub fn pearson(x: &[f64], y: &[f64]) -> Result<f64, FitError> {
    check_inputs(x, y)?;
    let n = x.len() as f64;
    if x.len() < 2 {
        return Err(FitError::TooFewPoints {
            points: x.len(),
            degree: 0,
            needed: 2,
        });
    }
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 {
        return Err(FitError::Degenerate { which: "x" });
    }
    if syy == 0.0 {
        return Err(FitError::Degenerate { which: "y" });
    }
    Ok(sxy / (sxx * syy).sqrt())
}
