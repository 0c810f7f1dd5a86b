//! Lines of sight among circles, exactly: where a straight run first enters a circle, and the
//! first point of a run from which a target is in clear view. The look-ahead of
//! [`crate::HeadingRule::LookAhead`] is built on these.
//!
//! The view test rests on one fact: the points X from which the segment X → target meets an
//! open disc D (target outside D) form the convex set {target + λ (d − target) : d ∈ D, λ ≥ 1}
//! (a convex combination of two such points is again one), so a straight run meets it in one
//! interval. Its ends are where the run crosses the set's boundary: the two tangent rays from
//! the target's tangent points outward, and the arc of D that faces the target.

use nalgebra::{Point2, Vector2};

/// A circle: centre and radius (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre.
    pub center: Point2<f64>,
    /// Radius (m).
    pub radius_m: f64,
}

/// True when the segment `x` → `target` passes inside `circle` (closer than its radius).
pub fn blocks(circle: &Circle, x: &Point2<f64>, target: &Point2<f64>) -> bool {
    let w = x - target;
    let e = target - circle.center;
    let rho2 = circle.radius_m * circle.radius_m;
    let cc = e.norm_squared() - rho2;
    if cc <= 0.0 {
        return true; // the target itself is inside
    }
    let a = w.norm_squared();
    if a == 0.0 {
        return false;
    }
    let b = 2.0 * e.dot(&w);
    let disc = b * b - 4.0 * a * cc;
    if b >= 0.0 || disc <= 0.0 {
        return false;
    }
    // The nearer crossing of the line target + t w with the circle; the segment is t ∈ [0, 1].
    (-b - disc.sqrt()) / (2.0 * a) < 1.0
}

/// Where the run `start + s u` (s ≥ 0, `u` a unit vector) first enters `circle`: `Some(0)` when
/// `start` is inside, `None` when the run never enters.
pub fn entry(circle: &Circle, start: &Point2<f64>, u: &Vector2<f64>) -> Option<f64> {
    let w = start - circle.center;
    let cc = w.norm_squared() - circle.radius_m * circle.radius_m;
    if cc < 0.0 {
        return Some(0.0);
    }
    let b = u.dot(&w);
    let disc = b * b - cc;
    if disc <= 0.0 {
        return None;
    }
    let s = -b - disc.sqrt();
    (s >= 0.0).then_some(s)
}

/// What one circle hides from a fixed target: the circle and the boundary of the set of points
/// from which it blocks the view (precomputed once per target, used for many runs).
#[derive(Debug, Clone, Copy)]
struct Caster {
    circle: Circle,
    /// The target is inside the circle: every view is blocked.
    engulfs: bool,
    /// Unit vector from the centre toward the target.
    toward: Vector2<f64>,
    /// ρ² / |target − centre|: the arc facing the target is where (p − c)·toward ≥ this.
    facing: f64,
    /// The tangent points and the directions of the tangent rays outward from them.
    rays: [(Point2<f64>, Vector2<f64>); 2],
}

impl Caster {
    fn new(circle: &Circle, target: &Point2<f64>) -> Caster {
        let e = target - circle.center;
        let dist = e.norm();
        let rho = circle.radius_m;
        let engulfs = dist <= rho;
        let toward = if dist > 0.0 {
            e / dist
        } else {
            Vector2::new(0.0, 1.0)
        };
        let gamma = if engulfs { 0.0 } else { (rho / dist).acos() };
        let ray = |sign: f64| {
            let (sg, cg) = (sign * gamma).sin_cos();
            let radial = Vector2::new(toward.x * cg - toward.y * sg, toward.x * sg + toward.y * cg);
            let tp = circle.center + radial * rho;
            let v = tp - target;
            (tp, if v.norm() > 0.0 { v.normalize() } else { v })
        };
        Caster {
            circle: *circle,
            engulfs,
            toward,
            facing: if engulfs { 0.0 } else { rho * rho / dist },
            rays: [ray(-1.0), ray(1.0)],
        }
    }

    /// The interval of s ≥ 0 on the run `start + s u` from which the circle blocks the view
    /// of `target` (an unbounded interval ends at infinity); `None` when it never does.
    fn shadow(
        &self,
        start: &Point2<f64>,
        u: &Vector2<f64>,
        target: &Point2<f64>,
    ) -> Option<(f64, f64)> {
        if self.engulfs {
            return Some((0.0, f64::INFINITY));
        }
        let at = |s: f64| start + u * s;
        let c = &self.circle;
        let rho = c.radius_m;
        // Crossings of the run with the boundary of the blocked set.
        let mut cross = [f64::NAN; 4];
        let mut n = 0;
        for (tp, v) in &self.rays {
            // start + s u = tp + τ v, s ≥ 0, τ ≥ 0.
            let det = u.x * (-v.y) - u.y * (-v.x);
            if det.abs() > 1e-12 {
                let q = tp - start;
                let s = (q.x * (-v.y) - q.y * (-v.x)) / det;
                let tau = (u.x * q.y - u.y * q.x) / det;
                if s >= 0.0 && tau >= 0.0 {
                    cross[n] = s;
                    n += 1;
                }
            }
        }
        let w = start - c.center;
        let b = u.dot(&w);
        let disc = b * b - (w.norm_squared() - rho * rho);
        if disc > 0.0 {
            for s in [-b - disc.sqrt(), -b + disc.sqrt()] {
                // On the arc that faces the target.
                if s >= 0.0 && (at(s) - c.center).dot(&self.toward) >= self.facing {
                    cross[n] = s;
                    n += 1;
                }
            }
        }
        let cross = &mut cross[..n];
        cross.sort_by(|a, b| a.total_cmp(b));
        let interval = match (blocks(c, start, target), &*cross) {
            (true, []) => (0.0, f64::INFINITY),
            (true, [first, ..]) => (0.0, *first),
            (false, []) => return None,
            (false, [only]) => (*only, f64::INFINITY),
            (false, [first, .., last]) => (*first, *last),
        };
        // A grazing run (both crossings at one point) blocks nothing.
        let probe = if interval.1.is_finite() {
            0.5 * (interval.0 + interval.1)
        } else {
            interval.0 + rho.max(1.0)
        };
        blocks(c, &at(probe), target).then_some(interval)
    }
}

/// The views of one target among a set of circles, prepared once for many runs.
#[derive(Debug, Clone)]
pub struct Views {
    target: Point2<f64>,
    casters: Vec<Caster>,
}

impl Views {
    /// Prepares the views of `target` among `circles`.
    pub fn new(circles: &[Circle], target: &Point2<f64>) -> Views {
        Views {
            target: *target,
            casters: circles.iter().map(|c| Caster::new(c, target)).collect(),
        }
    }

    /// The first s in [0, `s_max`] on the run `start + s u` from which no circle blocks the
    /// view of the target; `None` when there is none. (Also the best turn point of the run
    /// toward the target: s + |start + s u − target| never decreases along a run.)
    pub fn first_clear(&self, start: &Point2<f64>, u: &Vector2<f64>, s_max: f64) -> Option<f64> {
        let mut shadows: Vec<(f64, f64)> = self
            .casters
            .iter()
            .filter_map(|c| c.shadow(start, u, &self.target))
            .collect();
        shadows.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let mut s = 0.0;
        for (lo, hi) in shadows {
            if lo > s {
                break;
            }
            s = f64::max(s, hi);
        }
        (s <= s_max).then_some(s)
    }
}

/// [`Views::first_clear`] for one run (the tests' form).
#[cfg(test)]
fn first_clear(
    circles: &[Circle],
    start: &Point2<f64>,
    u: &Vector2<f64>,
    s_max: f64,
    target: &Point2<f64>,
) -> Option<f64> {
    Views::new(circles, target).first_clear(start, u, s_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Knuth's 64-bit LCG (`cgtc-testkit`).
    use cgtc_testkit::Lcg64 as Lcg;

    /// The segment's distance to the centre by projection — a second method for `blocks`.
    fn blocks_by_distance(c: &Circle, x: &Point2<f64>, t: &Point2<f64>) -> bool {
        let ab = t - x;
        let f = ((c.center - x).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
        (x + ab * f - c.center).norm() < c.radius_m
    }

    #[test]
    fn blocks_agrees_with_the_segment_distance() {
        let mut g = Lcg::new(1);
        let mut hits = 0;
        for _ in 0..20_000 {
            let c = Circle {
                center: Point2::new(g.range(-5e3, 5e3), g.range(-5e3, 5e3)),
                radius_m: g.range(100.0, 2000.0),
            };
            let x = Point2::new(g.range(-1e4, 1e4), g.range(-1e4, 1e4));
            let t = Point2::new(g.range(-1e4, 1e4), g.range(-1e4, 1e4));
            if (t - c.center).norm() <= c.radius_m {
                continue;
            }
            let want = blocks_by_distance(&c, &x, &t);
            // Within a metre of grazing either answer is right.
            let ab = t - x;
            let f = ((c.center - x).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            let d = (x + ab * f - c.center).norm();
            if (d - c.radius_m).abs() > 1.0 {
                assert_eq!(blocks(&c, &x, &t), want, "{c:?} {x} {t}");
            }
            hits += usize::from(want);
        }
        assert!(hits > 1000, "the cases must include blocked views: {hits}");
    }

    #[test]
    fn first_clear_agrees_with_a_fine_scan() {
        let mut g = Lcg::new(7);
        let (mut found, mut none) = (0, 0);
        for case in 0..3000 {
            let n = 1 + case % 6;
            let circles: Vec<Circle> = (0..n)
                .map(|_| Circle {
                    center: Point2::new(g.range(-6e3, 6e3), g.range(0.0, 1.2e4)),
                    radius_m: g.range(200.0, 1500.0),
                })
                .collect();
            let target = Point2::new(g.range(-8e3, 8e3), g.range(1.2e4, 2e4));
            if circles
                .iter()
                .any(|c| (target - c.center).norm() <= c.radius_m)
            {
                continue;
            }
            let start = Point2::new(g.range(-3e3, 3e3), g.range(-3e3, 0.0));
            let a = g.range(-1.5, 1.5);
            let u = Vector2::new(a.sin(), a.cos());
            let s_max = g.range(0.0, 1.5e4);
            let got = first_clear(&circles, &start, &u, s_max, &target);
            // The second method: a 1 m scan of the run.
            let clear = |s: f64| {
                circles
                    .iter()
                    .all(|c| !blocks_by_distance(c, &(start + u * s), &target))
            };
            let mut scan = None;
            let mut s = 0.0;
            while s <= s_max {
                if clear(s) {
                    scan = Some(s);
                    break;
                }
                s += 1.0;
            }
            match (got, scan) {
                (Some(a), Some(b)) => {
                    assert!((a - b).abs() <= 1.0, "case {case}: {a} vs scan {b}");
                    found += 1;
                }
                (None, None) => none += 1,
                (a, b) => panic!("case {case}: {a:?} vs scan {b:?}"),
            }
        }
        assert!(found > 500 && none > 50, "{found} found, {none} none");
    }

    #[test]
    fn entry_is_where_the_run_meets_the_circle() {
        let c = Circle {
            center: Point2::new(0.0, 1000.0),
            radius_m: 300.0,
        };
        let up = Vector2::new(0.0, 1.0);
        assert_eq!(entry(&c, &Point2::origin(), &up), Some(700.0));
        assert_eq!(entry(&c, &Point2::new(400.0, 0.0), &up), None);
        assert_eq!(entry(&c, &Point2::new(0.0, 1000.0), &up), Some(0.0));
        assert_eq!(entry(&c, &Point2::new(0.0, 2000.0), &up), None);
    }
}
