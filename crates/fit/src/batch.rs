//! A bracketed root finder that evaluates a fixed number of points per iteration, so that the
//! evaluations of one iteration can run at the same time (on rayon with the `parallel`
//! feature) when each costs a simulation.
//!
//! [`find_root`](crate::find_root) needs every evaluation before it can choose the next, so
//! however many threads there are, a root costs its evaluations one after the other. Here each
//! iteration interpolates the root from the points it has (inverse polynomial interpolation
//! through the bracket ends and up to two earlier points beside it) and evaluates
//! [`BATCH_POINTS`] points: the estimate ± its error estimate (the difference from the next
//! lower order of interpolation). When the estimate is as good as its error estimate says, the
//! bracket shrinks to that error in one iteration, from both sides at once, so the width
//! converges about quadratically. An iteration after one that did not halve the bracket
//! evaluates the estimate and the midpoint instead, which halves it whatever the function: the
//! bracket at least halves every two iterations, as with bisection every other step.
//!
//! The points of an iteration depend only on earlier values, never on the thread count or on
//! which evaluation finishes first, and the values are examined in increasing x, so the root,
//! the error and the number of evaluations are the same bits on one thread or many.

use crate::root::ROOT_MAX_ITERATIONS;
use crate::FitError;

/// Points evaluated per iteration: two, which keeps two threads busy and costs one thread no
/// more evaluations in all than [`find_root`](crate::find_root) on smooth functions. A fixed
/// number, not the thread count, so the result does not depend on the machine.
pub const BATCH_POINTS: usize = 2;

/// The smallest error estimate used around an estimate, as a fraction of the tolerance: the
/// two points then lie less than the tolerance apart, so an estimate within it ends the search.
const MIN_HALF_WIDTH_FRACTION: f64 = 0.49;

/// Earlier points beside the bracket used for the interpolation (with the two bracket ends:
/// inverse cubic interpolation).
const EXTRA_INTERPOLATION_POINTS: usize = 2;

/// How the points of one iteration are evaluated. The result is the same either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Evaluation {
    /// One after the other on the calling thread.
    Sequential,
    /// At the same time on the current rayon thread pool.
    #[cfg(feature = "parallel")]
    Parallel,
}

impl Evaluation {
    /// `f` at every point of `xs`, in the order of `xs` (in parallel: rayon's ordered collect,
    /// so the order does not depend on which thread finished first). Every point is evaluated
    /// even when some fail, so a caller that takes the first error in this order gets the same
    /// error on one thread or many.
    pub fn map<T: Send>(self, f: &(impl Fn(f64) -> T + Sync), xs: &[f64]) -> Vec<T> {
        match self {
            Evaluation::Sequential => xs.iter().map(|&x| f(x)).collect(),
            #[cfg(feature = "parallel")]
            Evaluation::Parallel => {
                use rayon::prelude::*;
                xs.par_iter().map(|&x| f(x)).collect()
            }
        }
    }
}

/// Finds x in [lo, hi] with f(x) = 0 to an absolute tolerance `x_tol` in x, evaluating the two
/// ends together and then [`BATCH_POINTS`] points per iteration on the rayon pool.
/// f(lo) and f(hi) must have opposite signs (or one of them be zero).
#[cfg(feature = "parallel")]
pub fn find_root_parallel(
    f: impl Fn(f64) -> f64 + Sync,
    lo: f64,
    hi: f64,
    x_tol: f64,
) -> Result<f64, FitError> {
    let f = |x: f64| Ok::<f64, FitError>(f(x));
    let ends: Vec<f64> = Evaluation::Parallel
        .map(&f, &[lo, hi])
        .into_iter()
        .collect::<Result<_, _>>()?;
    find_root_batched(f, (lo, ends[0]), (hi, ends[1]), x_tol, Evaluation::Parallel)
}

/// Finds x between `lo.0` and `hi.0` with f(x) = 0 to an absolute tolerance `x_tol` in x,
/// starting from the values `lo.1` = f(lo.0) and `hi.1` = f(hi.0) that the caller already has
/// (typically from the search that found the bracket), evaluating [`BATCH_POINTS`] points per
/// iteration as `evaluation` says.
///
/// Errors: an error of `f` is returned as it is (that of the smallest x of an iteration when
/// several fail); [`FitError::NotFiniteValue`] for a NaN or infinite value;
/// [`FitError::NoBracket`] when the end values have the same sign. A zero value at an end or at
/// an evaluated point is returned at once.
pub fn find_root_batched<E: From<FitError> + Send>(
    f: impl Fn(f64) -> Result<f64, E> + Sync,
    lo: (f64, f64),
    hi: (f64, f64),
    x_tol: f64,
    evaluation: Evaluation,
) -> Result<f64, E> {
    let ((mut a, mut fa), (mut b, mut fb)) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
    if let Some(root) = crate::root::check_bracket((a, fa), (b, fb))? {
        return Ok(root);
    }
    // Every point evaluated so far but the bracket ends: all lie outside the bracket, since
    // each new bracket lies between two neighbouring evaluated points.
    let mut outside: Vec<(f64, f64)> = Vec::new();
    // An iteration after one that did not halve the bracket halves it for sure (so does the
    // first, which has no error estimate to go by).
    let mut must_halve = true;
    for _ in 0..ROOT_MAX_ITERATIONS {
        let width = b - a;
        if width <= x_tol {
            break;
        }
        let (estimate, error) = interpolate(a, fa, b, fb, &outside);
        let min_step = MIN_HALF_WIDTH_FRACTION * x_tol;
        let points = if must_halve {
            None
        } else {
            error.and_then(|e| tight_points(a, b, estimate, e.max(min_step)))
        };
        let Some(points) = points.or_else(|| halving_points(a, b, estimate, min_step)) else {
            break; // a and b are neighbouring floats: nothing lies between them
        };
        let values: Vec<f64> = evaluation
            .map(&f, &points)
            .into_iter()
            .collect::<Result<_, E>>()?;
        for (&x, &v) in points.iter().zip(&values) {
            if !v.is_finite() {
                return Err(FitError::NotFiniteValue { x }.into());
            }
            if v == 0.0 {
                return Ok(x);
            }
        }
        // The new bracket: the first neighbouring pair of a < p₀ < p₁ < b with a sign change.
        let sorted = [
            (a, fa),
            (points[0], values[0]),
            (points[1], values[1]),
            (b, fb),
        ];
        let k = (0..3)
            .find(|&k| sorted[k].1.signum() != sorted[k + 1].1.signum())
            .unwrap_or(2);
        outside.extend(
            sorted
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k && *i != k + 1)
                .map(|(_, p)| *p),
        );
        ((a, fa), (b, fb)) = (sorted[k], sorted[k + 1]);
        must_halve = b - a > 0.5 * width;
    }
    Ok(if fa.abs() < fb.abs() { a } else { b })
}

/// The root estimate by inverse polynomial interpolation through the bracket ends and the
/// evaluated points nearest to it, and an error estimate: its distance from the estimate of
/// one order less (`None` for the secant, which has nothing to compare with). Points are used
/// only while the values are strictly monotone in x (else the inverse is not a function); an
/// estimate outside the bracket falls back to the order below. The secant through two values
/// of opposite sign always lies in the bracket.
fn interpolate(a: f64, fa: f64, b: f64, fb: f64, outside: &[(f64, f64)]) -> (f64, Option<f64>) {
    let distance = |x: f64| (a - x).max(x - b);
    let mut near: Vec<(f64, f64)> = outside.to_vec();
    near.sort_by(|p, q| distance(p.0).total_cmp(&distance(q.0)));
    near.truncate(EXTRA_INTERPOLATION_POINTS);
    let mut points = vec![(a, fa), (b, fb)];
    points.extend(near);
    let secant = ((a * fb - b * fa) / (fb - fa)).clamp(a, b);
    while points.len() > 2 {
        let n = points.len();
        if monotone(&points) {
            let high = inverse_interpolation(&points);
            let low = inverse_interpolation(&points[..n - 1]);
            if high > a && high < b && low.is_finite() {
                return (high, Some((high - low).abs()));
            }
        }
        points.pop();
    }
    (secant, None)
}

/// Whether the values of `points` are strictly increasing or strictly decreasing in x.
fn monotone(points: &[(f64, f64)]) -> bool {
    let mut sorted = points.to_vec();
    sorted.sort_by(|p, q| p.0.total_cmp(&q.0));
    let up = sorted.windows(2).all(|w| w[1].1 > w[0].1);
    let down = sorted.windows(2).all(|w| w[1].1 < w[0].1);
    up || down
}

/// x at y = 0 of the polynomial x(y) through `points` (x, y), by Neville's scheme.
fn inverse_interpolation(points: &[(f64, f64)]) -> f64 {
    let mut p: Vec<f64> = points.iter().map(|q| q.0).collect();
    let n = points.len();
    for m in 1..n {
        for i in 0..n - m {
            let (yi, yim) = (points[i].1, points[i + m].1);
            p[i] = (yi * p[i + 1] - yim * p[i]) / (yi - yim);
        }
    }
    p[0]
}

/// The estimate ± `half_width`, in increasing order and strictly inside (a, b): where one side
/// falls outside, the bracket end already bounds that side and the estimate itself is the
/// other point. `None` when both sides fall outside (the error estimate is no tighter than the
/// bracket).
fn tight_points(a: f64, b: f64, x: f64, half_width: f64) -> Option<[f64; BATCH_POINTS]> {
    let (lo, hi) = (x - half_width, x + half_width);
    let points = match (lo > a, hi < b) {
        (true, true) => [lo, hi],
        (false, true) => [x, hi],
        (true, false) => [lo, x],
        (false, false) => return None,
    };
    (points[0] > a && points[0] < points[1] && points[1] < b).then_some(points)
}

/// The midpoint and the estimate, in increasing order: whichever pair brackets the root, the
/// bracket at least halves. An estimate closer than `min_step` to an end is moved to
/// `min_step` from it, so that a root at (or within the tolerance of) an end is caught at once;
/// one that nearly coincides with the midpoint is replaced by the quarter point on its far side.
/// `None` when no float lies strictly between a and b.
fn halving_points(a: f64, b: f64, x: f64, min_step: f64) -> Option<[f64; BATCH_POINTS]> {
    let width = b - a;
    let mid = a + 0.5 * width;
    let x = x.clamp(a + min_step, b - min_step);
    let other = if (x - mid).abs() > NEAR_MIDPOINT_FRACTION * width {
        x
    } else if x <= mid {
        a + 0.75 * width
    } else {
        a + 0.25 * width
    };
    let points = if other < mid {
        [other, mid]
    } else {
        [mid, other]
    };
    (points[0] > a && points[0] < points[1] && points[1] < b).then_some(points)
}

/// An estimate closer to the midpoint than this fraction of the bracket is replaced by a
/// quarter point in a halving iteration (two nearly equal points would waste one evaluation).
const NEAR_MIDPOINT_FRACTION: f64 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::find_root;
    use std::sync::atomic::{AtomicUsize, Ordering};

    const TOL: f64 = 1e-12;

    /// A test case: (f, lo, hi, root).
    type Case = (fn(f64) -> f64, f64, f64, f64);

    /// Smooth functions with a simple root.
    const SMOOTH: &[Case] = &[
        (|x| x * x * x - 2.0, 0.0, 2.0, 1.259_921_049_894_873_2), // 2^(1/3)
        (|x| x.cos() - x, 0.0, 1.0, 0.739_085_133_215_160_6),
        (|x| x * x - 2.0, 0.0, 2.0, std::f64::consts::SQRT_2),
        (|x| x.exp() - 10.0, 5.0, 0.0, std::f64::consts::LN_10), // ends given high to low
        (|x| (50.0 * (x - 0.3)).tanh(), -1.0, 1.0, 0.3),         // steep, then flat
    ];

    /// Functions that defeat interpolation: multiple roots, a jump, a root 1e-14 from an end.
    const HARD: &[Case] = &[
        (|x| (x - 0.3).powi(3), -1.0, 1.0, 0.3),
        (|x| (x - 0.3).powi(9), -1.0, 1.0, 0.3), // flat: |f| < 1e-9 within 0.1 of the root
        (|x| if x < 0.25 { -1.0 } else { 1.0 }, 0.0, 1.0, 0.25),
        (|x| 1e-8 * (x - 0.3).atan(), -1.0, 1.0, 0.3), // tiny values
        (|x| x - 1.0 + 1e-14 * x, 0.0, 1.0, 1.0 - 1e-14),
    ];

    /// The batched root of `f` on [lo, hi] and its number of iterations (evaluations less the
    /// two ends, over [`BATCH_POINTS`]).
    fn batched(f: fn(f64) -> f64, lo: f64, hi: f64, evaluation: Evaluation) -> (f64, usize) {
        let n = AtomicUsize::new(0);
        let g = |x: f64| {
            n.fetch_add(1, Ordering::Relaxed);
            Ok::<f64, FitError>(f(x))
        };
        let ends = [g(lo).expect("finite"), g(hi).expect("finite")];
        let x = find_root_batched(g, (lo, ends[0]), (hi, ends[1]), TOL, evaluation).expect("root");
        (x, (n.load(Ordering::Relaxed) - 2) / BATCH_POINTS)
    }

    /// Evaluations of the sequential solver, ends not counted.
    fn sequential_evaluations(f: fn(f64) -> f64, lo: f64, hi: f64) -> usize {
        let mut n = 0;
        find_root(
            |x| {
                n += 1;
                f(x)
            },
            lo,
            hi,
            TOL,
        )
        .expect("root");
        n - 2
    }

    /// The root within the tolerance, in no more iterations than halving every other one needs.
    fn check(f: fn(f64) -> f64, lo: f64, hi: f64, root: f64) -> usize {
        let (x, iterations) = batched(f, lo, hi, Evaluation::Sequential);
        assert!((x - root).abs() <= TOL, "{x} vs {root}");
        let halvings = ((hi - lo).abs() / TOL).log2().ceil() as usize;
        assert!(
            iterations <= 2 * halvings,
            "{iterations} iterations for root {root}"
        );
        iterations
    }

    #[test]
    fn roots() {
        for &(f, lo, hi, root) in SMOOTH.iter().chain(HARD) {
            check(f, lo, hi, root);
        }
    }

    #[test]
    fn a_smooth_root_takes_at_most_half_the_rounds_of_the_sequential_solver() {
        // A round is one iteration here (its two evaluations side by side), one evaluation
        // there: so two threads find these roots in half the time or less, and one thread
        // evaluates no more often than the sequential solver does.
        for &(f, lo, hi, root) in SMOOTH {
            let iterations = check(f, lo, hi, root);
            let sequential = sequential_evaluations(f, lo, hi);
            assert!(
                2 * iterations <= sequential,
                "root {root}: {iterations} iterations, the sequential solver {sequential} evaluations"
            );
        }
    }

    #[test]
    fn a_root_at_an_end_or_at_an_evaluated_point_is_returned_exactly() {
        let ends = |f: fn(f64) -> f64, lo: f64, hi: f64| {
            let g = |x: f64| Ok::<f64, FitError>(f(x));
            find_root_batched(g, (lo, f(lo)), (hi, f(hi)), TOL, Evaluation::Sequential)
                .expect("root")
        };
        assert_eq!(ends(|x| x - 1.0, 0.0, 1.0), 1.0);
        assert_eq!(ends(|x| x, 0.0, 1.0), 0.0);
        // The secant and the midpoint both land on 0.5, where the value is exactly zero.
        assert_eq!(ends(|x| x - 0.5, 0.0, 1.0), 0.5);
    }

    /// An evaluation that fails, naming where.
    #[derive(Debug, PartialEq)]
    enum Failure {
        Simulation { x: f64 },
        Fit(FitError),
    }

    impl From<FitError> for Failure {
        fn from(e: FitError) -> Self {
            Failure::Fit(e)
        }
    }

    fn failing(x: f64) -> Result<f64, Failure> {
        if x > 0.4 {
            Err(Failure::Simulation { x })
        } else {
            Ok(x - 0.7)
        }
    }

    #[test]
    fn errors() {
        let run = |f: fn(f64) -> Result<f64, Failure>, lo: f64, hi: f64, f_hi: f64| {
            find_root_batched(f, (lo, -1.0), (hi, f_hi), 1e-9, Evaluation::Sequential)
        };
        assert!(matches!(
            run(|x| Ok(x * x + 1.0), -1.0, 1.0, -2.0),
            Err(Failure::Fit(FitError::NoBracket { .. }))
        ));
        assert_eq!(
            run(Ok, 0.0, 1.0, f64::INFINITY),
            Err(Failure::Fit(FitError::NotFiniteValue { x: 1.0 }))
        );
        assert!(matches!(
            run(|x| Ok(if x > 0.4 { f64::NAN } else { x - 0.7 }), 0.0, 1.0, 1.0),
            Err(Failure::Fit(FitError::NotFiniteValue { x })) if x > 0.4
        ));
        // Both points of the first iteration fail (0.5 and ≈ 0.59): the smaller one is named.
        let first = run(failing, 0.0, 1.0, 0.7);
        assert_eq!(first, Err(Failure::Simulation { x: 0.5 }));
    }

    #[cfg(feature = "parallel")]
    fn on_threads<T: Send>(threads: usize, job: impl FnOnce() -> T + Send) -> T {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool")
            .install(job)
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn one_thread_two_threads_and_sequential_give_the_same_bits() {
        for &(f, lo, hi, _) in SMOOTH.iter().chain(HARD) {
            let sequential = batched(f, lo, hi, Evaluation::Sequential);
            let one = on_threads(1, || batched(f, lo, hi, Evaluation::Parallel));
            let two = on_threads(2, || batched(f, lo, hi, Evaluation::Parallel));
            let convenience = on_threads(2, || find_root_parallel(f, lo, hi, TOL).expect("root"));
            assert_eq!(sequential.0.to_bits(), one.0.to_bits());
            assert_eq!(sequential.0.to_bits(), two.0.to_bits());
            assert_eq!(sequential.0.to_bits(), convenience.to_bits());
            assert_eq!((sequential.1, one.1), (two.1, two.1));
        }
    }

    #[cfg(feature = "parallel")]
    #[test]
    fn in_parallel_the_error_of_the_smallest_failing_point_is_returned() {
        let run =
            || find_root_batched(failing, (0.0, -0.7), (1.0, 0.3), 1e-9, Evaluation::Parallel);
        for threads in [1, 2] {
            assert_eq!(
                on_threads(threads, run),
                Err(Failure::Simulation { x: 0.5 })
            );
        }
    }
}
