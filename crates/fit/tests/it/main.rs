//! Tests of the fitter against exact polynomials, hand values and the paper's own data.

use cgtc_fit::{fit, pearson, select_degree, FitError, Polynomial};

/// The paper's Fig. 13 table: rudder δ (deg) and end heading θ (deg) of its ship's cells.
const PAPER_DELTA: [f64; 12] = [
    -35.0, -29.0, -23.0, -17.0, -11.0, -5.0, 1.0, 7.0, 13.0, 19.0, 25.0, 31.0,
];
const PAPER_THETA: [f64; 12] = [
    -89.2433, -80.761, -69.3535, -54.8467, -37.0651, -17.0874, 3.8501, 26.1262, 46.9387, 64.3923,
    78.3661, 89.3798,
];

#[test]
fn paper_fig13_correlation_is_0_9957() {
    let r = pearson(&PAPER_DELTA, &PAPER_THETA).expect("r");
    assert!((r - 0.9957).abs() < 5e-5, "r = {r}");
}

#[test]
fn paper_fig13_levels_off_at_degree_3() {
    let sel = select_degree(&PAPER_DELTA, &PAPER_THETA, 7).expect("fits");
    let stds: Vec<f64> = sel.fits.iter().map(|f| f.residual_std).collect();
    assert_eq!(sel.chosen_fit().degree(), 3, "std by degree: {stds:?}");
}

fn check_exact(coeffs: &[f64], degree: usize) {
    // y = Σ a_k x^k sampled without noise is recovered to rounding.
    let x: Vec<f64> = (0..25).map(|i| -35.0 + 2.8 * i as f64).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|v| {
            coeffs
                .iter()
                .enumerate()
                .map(|(k, a)| a * v.powi(k as i32))
                .sum()
        })
        .collect();
    let f = fit(&x, &y, degree).expect("fit");
    let p = f.polynomial.power_coefficients();
    for (k, a) in coeffs.iter().enumerate() {
        assert!(
            (p[k] - a).abs() < 1e-9 * (1.0 + a.abs()),
            "a{k}: {} vs {a}",
            p[k]
        );
    }
    assert!(f.residual_std < 1e-9, "{}", f.residual_std);
}

#[test]
fn exact_polynomials_are_recovered() {
    check_exact(&[1.0, 2.0], 1);
    check_exact(&[0.3, 2.7, -0.01, 0.0008], 3);
    check_exact(&[0.0, 3.0, 0.0, -0.001, 0.0, 1e-7], 5);
}

#[test]
fn a_line_fit_matches_the_closed_form() {
    // Hand formula: slope = Sxy/Sxx, intercept = ȳ − slope x̄.
    let x = [0.0, 1.0, 2.0, 3.0, 4.0];
    let y = [1.1, 2.9, 5.2, 7.1, 8.8];
    let (mx, my) = (2.0, 5.02);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let slope = sxy / sxx;
    let p = fit(&x, &y, 1).expect("fit").polynomial.power_coefficients();
    assert!((p[1] - slope).abs() < 1e-12 && (p[0] - (my - slope * mx)).abs() < 1e-12);
}

#[test]
fn inversion_and_derivative() {
    let p = Polynomial {
        center: 1.0,
        scale: 2.0,
        coefficients: vec![0.5, 1.0, 0.0, 0.2],
    };
    let x = p.invert(p.eval(1.7), -1.0, 3.0).expect("invert");
    assert!((x - 1.7).abs() < 1e-10);
    let h = 1e-6;
    let num = (p.eval(0.3 + h) - p.eval(0.3 - h)) / (2.0 * h);
    assert!((p.derivative(0.3) - num).abs() < 1e-8);
    assert!(p.is_monotone(-1.0, 3.0));
    let q = Polynomial {
        center: 0.0,
        scale: 1.0,
        coefficients: vec![0.0, 0.0, 1.0],
    };
    assert!(!q.is_monotone(-1.0, 1.0));
}

#[test]
fn bad_input_is_an_error() {
    assert!(matches!(
        fit(&[1.0, 2.0], &[1.0], 1),
        Err(FitError::LengthMismatch { .. })
    ));
    assert!(matches!(
        fit(&[1.0, f64::NAN, 3.0], &[1.0, 2.0, 3.0], 1),
        Err(FitError::NotFinite {
            which: "x",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        fit(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0], 2),
        Err(FitError::TooFewPoints { .. })
    ));
    assert!(matches!(
        fit(&[2.0; 5], &[1.0, 2.0, 3.0, 4.0, 5.0], 1),
        Err(FitError::Degenerate { .. })
    ));
    assert!(matches!(
        pearson(&[1.0, 2.0, 3.0], &[4.0; 3]),
        Err(FitError::Degenerate { which: "y" })
    ));
}

mod lm;
