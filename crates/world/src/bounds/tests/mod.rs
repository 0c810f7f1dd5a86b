use super::*;
use std::f64::consts::TAU;

const RHO: f64 = 500.0;

/// A start pose of the tests: position and heading (clockwise from north).
#[derive(Debug, Clone, Copy)]
struct Pose {
    x_east_m: f64,
    y_north_m: f64,
    heading_deg: f64,
}

impl Pose {
    fn point(&self) -> Point2<f64> {
        Point2::new(self.x_east_m, self.y_north_m)
    }
}

fn pose(x: f64, y: f64, heading_deg: f64) -> Pose {
    Pose {
        x_east_m: x,
        y_north_m: y,
        heading_deg,
    }
}

fn circle(x: f64, y: f64, r: f64) -> Circle {
    Circle {
        center: Point2::new(x, y),
        radius_m: r,
    }
}

fn check_dubins(start: Pose, goal: (f64, f64), expected_m: f64) {
    let got = dubins_to_point(
        &start.point(),
        start.heading_deg,
        &Point2::new(goal.0, goal.1),
        RHO,
    );
    assert!(
        (got - expected_m).abs() < 1e-6,
        "{start:?} → {goal:?}: {got} m, expected {expected_m} m"
    );
}

fn check_path(goal: (f64, f64), circles: &[Circle], expected_m: Option<f64>) {
    let got = shortest_path_among_circles(&Point2::origin(), &Point2::new(goal.0, goal.1), circles);
    match (got, expected_m) {
        (Some(a), Some(b)) => assert!((a - b).abs() < 1e-6, "{goal:?}: {a} m, expected {b} m"),
        (a, b) => assert_eq!(a, b, "{goal:?}"),
    }
}

#[test]
fn dubins_cases() {
    // Straight ahead: no turn, the distance (north-bound start, goal 3 km north).
    check_dubins(pose(0.0, 0.0, 0.0), (0.0, 3000.0), 3000.0);
    // East-bound start, goal 2 km east of a start at (100, 200): 2000 m.
    check_dubins(pose(100.0, 200.0, 90.0), (2100.0, 200.0), 2000.0);
    // A turn to starboard then straight: north-bound, goal at (ρ, ρ + 1000), due north of
    // the starboard turning centre (ρ, 0) at D = ρ + 1000 = 3ρ. The tangent point û satisfies
    // (goal − c)·û = ρ: û at 90° + acos(ρ/D) (mathematical angle; the start is at 180°), so
    // the turn is 90° − acos(ρ/D) = asin(ρ/D), then √(D² − ρ²) straight. (The port senses
    // go round the other way; the only CC pair, at E = 3ρ exactly, turns 270°.)
    let d = RHO + 1000.0;
    check_dubins(
        pose(0.0, 0.0, 0.0),
        (RHO, RHO + 1000.0),
        RHO * (RHO / d).asin() + (d * d - RHO * RHO).sqrt(),
    );
    // A point 3ρ directly behind (outside the reach of any CC pair, which needs the goal
    // within 3ρ of a turning centre: √(9 + 1)ρ > 3ρ). By symmetry either sense; the straight
    // leg is √(D² − ρ²) = 3ρ (D² = (3ρ)² + ρ²) and the tangent point is the start's mirror in
    // the line goal–centre, so the turn is 2π − 2·atan(3ρ/ρ) = π + 2·atan(1/3).
    check_dubins(
        pose(0.0, 0.0, 0.0),
        (0.0, -3.0 * RHO),
        RHO * (PI + 2.0 * (1.0f64 / 3.0).atan()) + 3.0 * RHO,
    );
    // The same for a south-west-bound start (heading 225°), the goal 3ρ behind it (to the
    // north-east): the same length, rotated.
    let s = std::f64::consts::FRAC_1_SQRT_2 * 3.0 * RHO;
    check_dubins(
        pose(0.0, 0.0, 225.0),
        (s, s),
        RHO * (PI + 2.0 * (1.0f64 / 3.0).atan()) + 3.0 * RHO,
    );
    // The centre of the port turning circle (ρ to port of a north-bound start: (−ρ, 0)).
    // CS to port is impossible; CS to starboard: D = 2ρ from the starboard centre, straight
    // √3 ρ after 300° of turn (6.97ρ). The CC pair (starboard, then port): E = 2ρ from the
    // starboard centre, cos γ = (4 + 3)/8 = 7/8; the first turn γ, the second (worked out by
    // hand with sin γ = √15/8) 3π/2 + γ − asin(1/4): in all ρ(2 acos(7/8) + 3π/2 −
    // asin(1/4)) = 5.47ρ, the least.
    check_dubins(
        pose(0.0, 0.0, 0.0),
        (-RHO, 0.0),
        RHO * (2.0 * (7.0f64 / 8.0).acos() + 1.5 * PI - 0.25f64.asin()),
    );
    // The start itself: nothing to sail.
    check_dubins(pose(5.0, 5.0, 10.0), (5.0, 5.0), 0.0);
}

/// A path of turns (radius at least ρ) and straight legs, integrated in 0.5 m steps with the
/// heading at each step's midpoint: its end and its length.
fn sail(start: Pose, legs: &[(f64, f64)]) -> (Point2<f64>, f64) {
    let (mut x, mut y, mut h) = (
        start.x_east_m,
        start.y_north_m,
        start.heading_deg.to_radians(),
    );
    let mut length = 0.0;
    for &(len, curvature) in legs {
        let n = (len / 0.5).ceil().max(1.0) as usize;
        let ds = len / n as f64;
        for _ in 0..n {
            let mid = h + 0.5 * ds * curvature;
            x += ds * mid.sin();
            y += ds * mid.cos();
            h += ds * curvature;
        }
        length += len;
    }
    (Point2::new(x, y), length)
}

/// Knuth's 64-bit LCG (`cgtc-testkit`).
use cgtc_testkit::Lcg64 as Lcg;

#[test]
fn dubins_is_at_most_any_curvature_bounded_path_and_at_least_the_distance() {
    let mut g = Lcg::new(3);
    for _ in 0..400 {
        let start = pose(g.range(-1e3, 1e3), g.range(-1e3, 1e3), g.range(0.0, 360.0));
        let legs: Vec<(f64, f64)> = (0..1 + (g.uniform() * 4.0) as usize)
            .map(|_| {
                let k = if g.uniform() < 0.3 {
                    0.0
                } else {
                    g.range(-1.0, 1.0) / RHO
                };
                (g.range(10.0, 3.0 * RHO), k)
            })
            .collect();
        let (end, length) = sail(start, &legs);
        let lb = dubins_to_point(&start.point(), start.heading_deg, &end, RHO);
        assert!(
            lb <= length + 1e-3,
            "{start:?} {legs:?}: bound {lb} > path {length}"
        );
        assert!(lb >= (end - start.point()).norm() - 1e-9);
    }
    // Full-radius CS paths, whose length the bound must equal.
    for _ in 0..200 {
        let start = pose(0.0, 0.0, g.range(0.0, 360.0));
        let side = if g.uniform() < 0.5 { -1.0 } else { 1.0 };
        let turn_m = g.range(0.0, 0.5 * PI * RHO);
        let (end, length) = sail(start, &[(turn_m, side / RHO), (g.range(1.0, 5e3), 0.0)]);
        let lb = dubins_to_point(&start.point(), start.heading_deg, &end, RHO);
        assert!((lb - length).abs() < 1e-2, "{start:?}: {lb} vs {length}");
    }
}

#[test]
fn shortest_paths_among_circles_by_hand() {
    // Open water: the straight line.
    check_path((3000.0, 4000.0), &[], Some(5000.0));
    // A circle off the line does not matter.
    check_path(
        (0.0, 10_000.0),
        &[circle(2000.0, 5000.0, 1000.0)],
        Some(10_000.0),
    );
    // A circle of radius r centred on the line at distance d from both ends: two tangents of
    // √(d² − r²) and the arc between the tangent points, of angle π − 2·acos(r/d).
    let (d, r) = (5000.0f64, 1000.0f64);
    let one = 2.0 * (d * d - r * r).sqrt() + r * (PI - 2.0 * (r / d).acos());
    check_path((0.0, 2.0 * d), &[circle(0.0, d, r)], Some(one));
    // Two equal circles side by side across the line, touching it on either side of a gap:
    // the line passes between them untouched.
    check_path(
        (0.0, 10_000.0),
        &[circle(-600.0, 5000.0, 500.0), circle(600.0, 5000.0, 500.0)],
        Some(10_000.0),
    );
    // Two equal circles on the line, at 1/3 and 2/3 of it, radius r: the path leaves along a
    // tangent to the first, runs along it, follows the outer common tangent (parallel to the
    // line, length = the centres' distance), and mirrors it down to the goal. By symmetry
    // each end is the one-circle case cut at the top: √(a² − r²) + r(π/2 − acos(r/a)).
    let (a, r) = (3000.0f64, 800.0f64);
    let end = (a * a - r * r).sqrt() + r * (0.5 * PI - (r / a).acos());
    check_path(
        (0.0, 3.0 * a),
        &[circle(0.0, a, r), circle(0.0, 2.0 * a, r)],
        Some(2.0 * end + a),
    );
    // A circle that contains the goal: none.
    check_path((0.0, 5000.0), &[circle(0.0, 5100.0, 500.0)], None);
    // A ring of overlapping circles round the goal walls it off: none.
    let ring: Vec<Circle> = (0..12)
        .map(|k| {
            let a = f64::from(k) * TAU / 12.0;
            circle(2000.0 * a.cos(), 8000.0 + 2000.0 * a.sin(), 700.0)
        })
        .collect();
    check_path((0.0, 8000.0), &ring, None);
}

#[test]
fn overlapping_circles_are_passed_round_their_union() {
    // Two circles of radius r whose centres are r apart on a line across the path (x = ±r/2,
    // y = d): their union's outline seen from afar is the two outer arcs. The start at the
    // origin, the goal at (0, 2d). The path goes round one side of the union, say x > 0:
    // round the circle at x = +r/2 alone (the other one lies inside it on that side's
    // tangents), which is the one-circle case shifted by r/2 across: tangent lengths
    // √(q² − r²) with q = |(r/2, d)|, and the arc between the tangent points.
    let (d, r) = (5000.0f64, 1000.0f64);
    let c = Point2::new(0.5 * r, d);
    let q = (c - Point2::origin()).norm();
    let t = (q * q - r * r).sqrt();
    // Angles at the centre: the start is at angle β below, the goal β above the centre's
    // west direction, β = atan(d / (r/2)); the tangent points are acos(r/q) further round.
    let beta = (d / (0.5 * r)).atan();
    let arc = 2.0 * PI - 2.0 * beta - 2.0 * (r / q).acos();
    let expected = 2.0 * t + r * arc;
    check_path(
        (0.0, 2.0 * d),
        &[circle(-0.5 * r, d, r), circle(0.5 * r, d, r)],
        Some(expected),
    );
}

#[test]
fn a_circle_bulging_out_of_another_is_passed_round() {
    // A big circle (R = 2000 m) on the line at d = 6000 m from both ends, and on each side a
    // small one (r = 300 m) centred 100 m outside its edge, so it bulges 400 m out of it
    // between the tangent points from the ends (at ±19.5° from the side, far from the
    // bulge's ±9°). The arcs of the big circle inside the small ones are no way past: the
    // path must be longer than round the big circle alone (2√(d² − R²) + R(π − 2
    // acos(R/d)), the one-circle case), and it must agree with the circumscribed polygons.
    let (d, big, small) = (6000.0f64, 2000.0f64, 300.0f64);
    let circles = [
        circle(0.0, d, big),
        circle(big + 100.0, d, small),
        circle(-big - 100.0, d, small),
    ];
    let goal = Point2::new(0.0, 2.0 * d);
    let alone = 2.0 * (d * d - big * big).sqrt() + big * (PI - 2.0 * (big / d).acos());
    let exact = shortest_path_among_circles(&Point2::origin(), &goal, &circles);
    let approx = graph::polygon_path(Point2::origin(), goal, &circles, 180);
    match (exact, approx) {
        (Some(e), Some(a)) => {
            assert!(
                e > alone + 50.0,
                "{e} m: not round the bulges ({alone} m alone)"
            );
            assert!(
                e <= a + 1e-6 && a <= e * 1.001,
                "exact {e} m, polygon path {a} m"
            );
        }
        other => panic!("{other:?}"),
    }
}

mod graph;
mod walls;
