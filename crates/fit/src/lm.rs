//! Non-linear least squares: a box-constrained Levenberg–Marquardt solver with a central-
//! difference Jacobian, and the covariance of the estimate from the Jacobian at the optimum.
//!
//! Written here (on faer's Cholesky) rather than taken from an optimisation crate because the
//! problems it serves are small (a handful of parameters, tens of residuals), each residual
//! evaluation is a set of ship simulations that may fail (an error must stop the solver and be
//! returned as it is, not become a NaN), and the result must be bit-for-bit reproducible: the
//! iteration is sequential, every sum runs in a fixed order, and nothing depends on a thread
//! count.
//!
//! The step solves (JᵀJ + λ diag(JᵀJ)) Δ = −Jᵀr (Marquardt's scaling, so the damping is
//! invariant to the units of each parameter); a step that lowers the cost is taken and λ shrinks
//! tenfold, otherwise λ grows tenfold. Bounds are kept by projecting each trial point onto the
//! box; a trial point whose residuals fail is rejected as a worse one (only a failure at the
//! current point or in the Jacobian stops the solver, with the error). A parameter that ends on a bound is reported as such and has no meaningful standard
//! error (its covariance row is that of the other parameters' conditional fit).

use faer::prelude::*;
use faer::Side;

/// Settings of [`levenberg_marquardt`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct LmOptions {
    /// Most outer iterations (Jacobian evaluations).
    pub max_iterations: usize,
    /// Starting damping λ.
    pub initial_lambda: f64,
    /// Largest damping before the solver gives up improving (the point is then a minimum to
    /// the resolution of the residuals).
    pub max_lambda: f64,
    /// Converged when the cost falls by less than this fraction in an accepted step.
    pub cost_tolerance: f64,
    /// Converged when every step component is below this fraction of its difference step.
    pub step_tolerance: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 100,
            initial_lambda: 1e-3,
            max_lambda: 1e10,
            cost_tolerance: 1e-10,
            step_tolerance: 1e-3,
        }
    }
}

/// One least-squares problem: the start, the box and the difference step of each parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct LmProblem {
    /// Starting point.
    pub start: Vec<f64>,
    /// Lower bounds (use `f64::NEG_INFINITY` for none).
    pub lower: Vec<f64>,
    /// Upper bounds (use `f64::INFINITY` for none).
    pub upper: Vec<f64>,
    /// Central-difference step of each parameter (absolute, in its unit).
    pub difference_step: Vec<f64>,
}

/// Why the solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum LmStop {
    /// The cost stopped falling (relative change below the tolerance).
    Cost,
    /// The step became negligible.
    Step,
    /// The damping grew past its limit without finding a lower cost.
    Damping,
    /// The iteration limit was reached.
    Iterations,
}

/// The solution and what is known about its uncertainty.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LmSolution {
    /// The parameters at the optimum.
    pub params: Vec<f64>,
    /// The residuals there.
    pub residuals: Vec<f64>,
    /// Sum of squared residuals.
    pub ssr: f64,
    /// Residual variance s² = SSR / (m − n) (m residuals, n parameters; NaN when m ≤ n).
    pub residual_variance: f64,
    /// Jacobian at the optimum, row-major (m rows of n).
    pub jacobian: Vec<Vec<f64>>,
    /// Covariance s² (JᵀJ)⁻¹, row-major; `None` when JᵀJ is singular.
    pub covariance: Option<Vec<Vec<f64>>>,
    /// Standard errors √diag(covariance); `None` when the covariance is.
    pub std_errors: Option<Vec<f64>>,
    /// Which parameters ended on a bound.
    pub at_bound: Vec<bool>,
    /// Outer iterations made.
    pub iterations: usize,
    /// Residual evaluations made (the Jacobian's included).
    pub evaluations: usize,
    /// Why it stopped.
    pub stop: LmStop,
}

/// What can go wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LmError<E> {
    /// The problem is malformed (lengths, bounds, steps, start outside the box).
    #[error("invalid least-squares problem: {0}")]
    Invalid(String),
    /// The residual function failed at a point.
    #[error("the residual function failed at {at:?}: {error}")]
    Residual {
        /// The parameter vector at which it failed.
        at: Vec<f64>,
        /// The residual function's own error.
        error: E,
    },
    /// The residual function gave a NaN or infinite value.
    #[error("residual {index} is not finite at {at:?}")]
    NotFinite {
        /// The parameter vector at which it was evaluated.
        at: Vec<f64>,
        /// The index (0-based) of the first residual that is not finite.
        index: usize,
    },
}

/// The residual function as the solver calls it (counting, checking finiteness).
type Evaluator<'a, E> = dyn FnMut(&[f64]) -> Result<Vec<f64>, LmError<E>> + 'a;

fn project(x: &mut [f64], lo: &[f64], hi: &[f64]) {
    for ((v, l), h) in x.iter_mut().zip(lo).zip(hi) {
        *v = v.clamp(*l, *h);
    }
}

fn sum_sq(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Minimises Σ rᵢ(x)² over the box of `problem` with Levenberg–Marquardt.
pub fn levenberg_marquardt<E: std::fmt::Display>(
    mut residuals: impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
    problem: &LmProblem,
    options: &LmOptions,
) -> Result<LmSolution, LmError<E>> {
    let n = problem.start.len();
    let LmProblem {
        start,
        lower,
        upper,
        difference_step,
    } = problem;
    if n == 0 || lower.len() != n || upper.len() != n || difference_step.len() != n {
        return Err(LmError::Invalid(format!(
            "{n} parameters but {} lower bounds, {} upper bounds and {} difference steps",
            lower.len(),
            upper.len(),
            difference_step.len()
        )));
    }
    for j in 0..n {
        if !(start[j].is_finite() && difference_step[j].is_finite() && difference_step[j] > 0.0)
            || lower[j].is_nan()
            || upper[j].is_nan()
            || lower[j] >= upper[j]
            || start[j] < lower[j]
            || start[j] > upper[j]
        {
            return Err(LmError::Invalid(format!(
                "parameter {j}: start {} must be finite and within [{}, {}] (lower < upper), difference step {} positive",
                start[j], lower[j], upper[j], difference_step[j]
            )));
        }
    }
    let mut evaluations = 0usize;
    let mut eval = |x: &[f64]| -> Result<Vec<f64>, LmError<E>> {
        evaluations += 1;
        let r = residuals(x).map_err(|error| LmError::Residual {
            at: x.to_vec(),
            error,
        })?;
        if let Some(index) = r.iter().position(|v| !v.is_finite()) {
            return Err(LmError::NotFinite {
                at: x.to_vec(),
                index,
            });
        }
        Ok(r)
    };
    // Central differences, one-sided at a bound.
    let jacobian =
        |x: &[f64], eval: &mut Evaluator<'_, E>, m: usize| -> Result<Vec<Vec<f64>>, LmError<E>> {
            let mut jac = vec![vec![0.0; n]; m];
            for j in 0..n {
                let h = difference_step[j];
                let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
                xp[j] = (x[j] + h).min(upper[j]);
                xm[j] = (x[j] - h).max(lower[j]);
                let (rp, rm) = (eval(&xp)?, eval(&xm)?);
                let dx = xp[j] - xm[j];
                for i in 0..m {
                    jac[i][j] = (rp[i] - rm[i]) / dx;
                }
            }
            Ok(jac)
        };

    let mut x = start.clone();
    let mut r = eval(&x)?;
    let m = r.len();
    let mut cost = sum_sq(&r);
    let mut lambda = options.initial_lambda;
    let mut iterations = 0;
    let stop = loop {
        if iterations >= options.max_iterations {
            break LmStop::Iterations;
        }
        iterations += 1;
        let jac = jacobian(&x, &mut eval, m)?;
        let jtj = Mat::<f64>::from_fn(n, n, |a, b| (0..m).map(|i| jac[i][a] * jac[i][b]).sum());
        let jtr: Vec<f64> = (0..n)
            .map(|a| (0..m).map(|i| jac[i][a] * r[i]).sum())
            .collect();
        // Active set: a parameter on a bound that the descent direction −Jᵀr pushes outwards
        // is held there for this iteration (its step is zero), so the others are not dragged
        // by a step that the projection would cut anyway.
        let held: Vec<bool> = (0..n)
            .map(|p| (x[p] >= upper[p] && jtr[p] < 0.0) || (x[p] <= lower[p] && jtr[p] > 0.0))
            .collect();
        let mut accepted = None;
        while lambda <= options.max_lambda {
            let a = Mat::<f64>::from_fn(n, n, |p, q| {
                if held[p] || held[q] {
                    return if p == q { 1.0 } else { 0.0 };
                }
                let d = if p == q {
                    lambda * jtj[(p, p)].max(1e-300)
                } else {
                    0.0
                };
                jtj[(p, q)] + d
            });
            let b = Mat::<f64>::from_fn(n, 1, |p, _| if held[p] { 0.0 } else { -jtr[p] });
            let Ok(llt) = a.llt(Side::Lower) else {
                lambda *= 10.0;
                continue;
            };
            let step = llt.solve(&b);
            let mut trial: Vec<f64> = (0..n).map(|p| x[p] + step[(p, 0)]).collect();
            project(&mut trial, lower, upper);
            // A trial point where the residuals cannot be computed (a simulation that fails,
            // a NaN) is rejected like one of higher cost: the damping grows and the step
            // shrinks back towards the last good point.
            let Ok(rt) = eval(&trial) else {
                lambda *= 10.0;
                continue;
            };
            let ct = sum_sq(&rt);
            if ct < cost {
                accepted = Some((trial, rt, ct));
                lambda = (lambda / 10.0).max(1e-12);
                break;
            }
            lambda *= 10.0;
        }
        let Some((trial, rt, ct)) = accepted else {
            break LmStop::Damping;
        };
        let small_step =
            (0..n).all(|p| (trial[p] - x[p]).abs() < options.step_tolerance * difference_step[p]);
        let small_fall = cost - ct <= options.cost_tolerance * cost;
        x = trial;
        r = rt;
        cost = ct;
        if small_step {
            break LmStop::Step;
        }
        if small_fall {
            break LmStop::Cost;
        }
    };

    let jac = jacobian(&x, &mut eval, m)?;
    let residual_variance = if m > n {
        cost / (m - n) as f64
    } else {
        f64::NAN
    };
    let covariance = covariance(&jac, residual_variance);
    let std_errors = covariance
        .as_ref()
        .map(|c| (0..n).map(|j| c[j][j].max(0.0).sqrt()).collect());
    let at_bound = (0..n)
        .map(|j| x[j] <= lower[j] || x[j] >= upper[j])
        .collect();
    Ok(LmSolution {
        params: x,
        residuals: r,
        ssr: cost,
        residual_variance,
        jacobian: jac,
        covariance,
        std_errors,
        at_bound,
        iterations,
        evaluations,
        stop,
    })
}

/// The covariance s² (JᵀJ)⁻¹ of a least-squares estimate from the rows of its Jacobian
/// (row-major, each row one residual) and the residual variance s²; `None` when JᵀJ is not
/// positive definite (a parameter the residuals do not determine).
pub fn covariance(jacobian: &[Vec<f64>], residual_variance: f64) -> Option<Vec<Vec<f64>>> {
    let n = jacobian.first().map_or(0, Vec::len);
    if n == 0 || jacobian.iter().any(|row| row.len() != n) {
        return None;
    }
    let jtj = Mat::<f64>::from_fn(n, n, |a, b| {
        jacobian.iter().map(|row| row[a] * row[b]).sum()
    });
    let llt = jtj.llt(Side::Lower).ok()?;
    let inv = llt.solve(Mat::<f64>::identity(n, n));
    Some(
        (0..n)
            .map(|a| (0..n).map(|b| residual_variance * inv[(a, b)]).collect())
            .collect(),
    )
}
