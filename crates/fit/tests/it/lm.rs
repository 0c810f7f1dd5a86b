//! The Levenberg–Marquardt solver on problems whose minimum and covariance are known in closed
//! form.

use cgtc_fit::{levenberg_marquardt, LmError, LmOptions, LmProblem, LmStop};

fn problem(start: &[f64], lower: &[f64], upper: &[f64], step: f64) -> LmProblem {
    LmProblem {
        start: start.to_vec(),
        lower: lower.to_vec(),
        upper: upper.to_vec(),
        difference_step: vec![step; start.len()],
    }
}

const FREE: f64 = f64::INFINITY;

#[test]
fn rosenbrock_reaches_its_analytic_minimum() {
    // r = (10 (y − x²), 1 − x): Σr² is Rosenbrock's function, minimum 0 at (1, 1).
    let p = problem(&[-1.2, 1.0], &[-FREE, -FREE], &[FREE, FREE], 1e-6);
    let sol = levenberg_marquardt(
        |x: &[f64]| Ok::<_, String>(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]),
        &p,
        &LmOptions::default(),
    )
    .expect("solves");
    assert!((sol.params[0] - 1.0).abs() < 1e-6, "{:?}", sol.params);
    assert!((sol.params[1] - 1.0).abs() < 1e-6, "{:?}", sol.params);
    assert!(sol.ssr < 1e-12, "ssr {}", sol.ssr);
    assert_eq!(sol.at_bound, vec![false, false]);
}

#[test]
fn a_straight_line_fit_gives_the_closed_form_estimate_and_covariance() {
    // y = a + b x with noise-like offsets: the least-squares estimate and s² (XᵀX)⁻¹ are known
    // in closed form (derived here from the sums, independently of the solver).
    let xs = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let ys = [1.1, 2.9, 5.2, 6.8, 9.1, 11.0];
    let n = xs.len() as f64;
    let (sx, sy) = (xs.iter().sum::<f64>(), ys.iter().sum::<f64>());
    let sxx: f64 = xs.iter().map(|x| x * x).sum();
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| x * y).sum();
    let det = n * sxx - sx * sx;
    let b = (n * sxy - sx * sy) / det;
    let a = (sy - b * sx) / n;
    let ssr: f64 = xs
        .iter()
        .zip(&ys)
        .map(|(x, y)| (a + b * x - y).powi(2))
        .sum();
    let s2 = ssr / (n - 2.0);
    let (var_a, var_b, cov_ab) = (s2 * sxx / det, s2 * n / det, -s2 * sx / det);

    let p = problem(&[0.0, 0.0], &[-FREE, -FREE], &[FREE, FREE], 1e-4);
    let sol = levenberg_marquardt(
        |q: &[f64]| {
            Ok::<_, String>(
                xs.iter()
                    .zip(&ys)
                    .map(|(x, y)| q[0] + q[1] * x - y)
                    .collect(),
            )
        },
        &p,
        &LmOptions::default(),
    )
    .expect("solves");
    assert!(
        (sol.params[0] - a).abs() < 1e-9,
        "a {} vs {a}",
        sol.params[0]
    );
    assert!(
        (sol.params[1] - b).abs() < 1e-9,
        "b {} vs {b}",
        sol.params[1]
    );
    assert!((sol.ssr - ssr).abs() < 1e-12);
    assert!((sol.residual_variance - s2).abs() < 1e-12);
    let c = sol.covariance.expect("covariance");
    assert!((c[0][0] - var_a).abs() < 1e-9 * var_a);
    assert!((c[1][1] - var_b).abs() < 1e-9 * var_b);
    assert!((c[0][1] - cov_ab).abs() < 1e-9 * cov_ab.abs());
    let se = sol.std_errors.expect("std errors");
    assert!((se[1] - var_b.sqrt()).abs() < 1e-9);
}

#[test]
fn a_bound_holds_and_is_reported() {
    // (x − 3)² with x ≤ 2: the constrained minimum is x = 2, on the bound.
    let p = problem(&[0.0], &[-1.0], &[2.0], 1e-6);
    let sol = levenberg_marquardt(
        |x: &[f64]| Ok::<_, String>(vec![x[0] - 3.0]),
        &p,
        &LmOptions::default(),
    )
    .expect("solves");
    assert_eq!(sol.params, vec![2.0]);
    assert_eq!(sol.at_bound, vec![true]);
    assert!(matches!(sol.stop, LmStop::Damping | LmStop::Step));
}

#[test]
fn a_failing_residual_is_returned_not_hidden() {
    let p = problem(&[0.0], &[-1.0], &[1.0], 1e-3);
    let err = levenberg_marquardt(
        |x: &[f64]| {
            if x[0] > 0.0 {
                Err("simulation diverged".to_string())
            } else {
                Ok(vec![x[0] - 0.5])
            }
        },
        &p,
        &LmOptions::default(),
    )
    .expect_err("fails");
    assert!(
        matches!(&err, LmError::Residual { error, .. } if error == "simulation diverged"),
        "{err}"
    );
    let nan = levenberg_marquardt(
        |_: &[f64]| Ok::<_, String>(vec![f64::NAN]),
        &p,
        &LmOptions::default(),
    )
    .expect_err("NaN refused");
    assert!(matches!(nan, LmError::NotFinite { index: 0, .. }));
}

#[test]
fn malformed_problems_are_refused_with_a_reason() {
    let f = |x: &[f64]| Ok::<_, String>(vec![x[0]]);
    let o = LmOptions::default();
    for p in [
        problem(&[5.0], &[0.0], &[1.0], 1e-3),
        problem(&[0.5], &[1.0], &[0.0], 1e-3),
        problem(&[0.5], &[0.0], &[1.0], 0.0),
        problem(&[f64::NAN], &[0.0], &[1.0], 1e-3),
        LmProblem {
            start: vec![0.5],
            lower: vec![],
            upper: vec![1.0],
            difference_step: vec![1e-3],
        },
    ] {
        let e = levenberg_marquardt(f, &p, &o).expect_err("refused");
        assert!(matches!(e, LmError::Invalid(_)), "{e}");
    }
}

#[test]
fn the_same_problem_gives_the_same_bits() {
    let p = problem(&[-1.2, 1.0], &[-FREE, -FREE], &[FREE, FREE], 1e-6);
    let f = |x: &[f64]| Ok::<_, String>(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]);
    let a = levenberg_marquardt(f, &p, &LmOptions::default()).expect("a");
    let b = levenberg_marquardt(f, &p, &LmOptions::default()).expect("b");
    // Debug text, so that the NaN residual variance of a square problem compares equal.
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
}
