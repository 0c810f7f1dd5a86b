use super::*;

const RHO: f64 = 500.0;

fn pose(x: f64, y: f64, heading_deg: f64) -> Pose {
    Pose::new(x, y, heading_deg)
}

fn circle(x: f64, y: f64, r: f64) -> Circle {
    Circle {
        center: Point2::new(x, y),
        radius_m: r,
    }
}

fn check_dubins(start: Pose, goal: (f64, f64), expected_m: f64) {
    let got = dubins_to_point(&start, &Point2::new(goal.0, goal.1), RHO);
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
        let lb = dubins_to_point(&start, &end, RHO);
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
        let lb = dubins_to_point(&start, &end, RHO);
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
    let approx = polygon_path(Point2::origin(), goal, &circles, 180);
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

/// An independent, approximate shortest path: the vertices of a polygon circumscribed about
/// every circle (its edges touch the circle, so they lie outside it), joined by every
/// segment that enters no disc, and Dijkstra written out as a plain O(V²) scan. Every path
/// of it is safe, so it is at least the exact value and close to it for many vertices.
fn polygon_path(
    start: Point2<f64>,
    goal: Point2<f64>,
    circles: &[Circle],
    m: usize,
) -> Option<f64> {
    let mut pts = vec![start, goal];
    for c in circles {
        let rr = c.radius_m / (PI / m as f64).cos() * (1.0 + 1e-9);
        for k in 0..m {
            let a = TAU * k as f64 / m as f64;
            pts.push(c.center + Vector2::new(a.cos(), a.sin()) * rr);
        }
    }
    let free = |a: &Point2<f64>, b: &Point2<f64>| {
        circles.iter().all(|c| {
            let ab = b - a;
            let f = ((c.center - a).dot(&ab) / ab.norm_squared().max(1e-300)).clamp(0.0, 1.0);
            (a + ab * f - c.center).norm() >= c.radius_m
        })
    };
    let n = pts.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    loop {
        let u = (0..n)
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))?;
        if u == 1 {
            return Some(dist[1]);
        }
        done[u] = true;
        for v in 0..n {
            if !done[v] && free(&pts[u], &pts[v]) {
                dist[v] = dist[v].min(dist[u] + (pts[v] - pts[u]).norm());
            }
        }
    }
}

#[test]
fn agrees_with_circumscribed_polygons_and_is_at_least_the_distance() {
    let mut g = Lcg::new(11);
    let (mut compared, mut bent) = (0, 0);
    for case in 0..60 {
        let n = 1 + case % 6;
        let goal = Point2::new(g.range(-2e3, 2e3), g.range(8e3, 1.2e4));
        let circles: Vec<Circle> = (0..n)
            .map(|_| {
                circle(
                    g.range(-2e3, 2e3),
                    g.range(1.5e3, 8e3),
                    g.range(200.0, 1500.0),
                )
            })
            .collect();
        let inside = |p: &Point2<f64>| circles.iter().any(|c| (p - c.center).norm() < c.radius_m);
        if inside(&Point2::origin()) || inside(&goal) {
            continue;
        }
        let exact = shortest_path_among_circles(&Point2::origin(), &goal, &circles);
        let approx = polygon_path(Point2::origin(), goal, &circles, 72);
        match (exact, approx) {
            (Some(e), Some(a)) => {
                assert!(e >= goal.coords.norm() - 1e-9, "case {case}: {e}");
                // 72 vertices: each edge lies at most r(1/cos(π/72) − 1) ≈ 0.001 r out.
                assert!(e <= a + 1e-6, "case {case}: exact {e} > polygon path {a}");
                assert!(
                    a <= e * 1.005 + 1.0,
                    "case {case}: polygon path {a} ≫ exact {e}"
                );
                compared += 1;
                bent += usize::from(e > goal.coords.norm() + 1.0);
            }
            (None, None) => {}
            (e, a) => panic!("case {case}: exact {e:?}, polygon {a:?}"),
        }
    }
    assert!(
        compared > 40 && bent > 20,
        "{compared} compared, {bent} bent"
    );
}

#[test]
fn goal_distances_bound_the_exact_shortest_path_from_anywhere() {
    // The heuristic must never exceed the exact shortest path (admissibility), must be the
    // straight distance where the goal is in sight, and the next waypoint's way (leg +
    // the graph's rest) must be a real way, so at least the exact shortest path.
    let mut g = Lcg::new(11);
    let mut bent = 0;
    for case in 0..60 {
        let goal = Point2::new(g.range(-500.0, 500.0), g.range(8000.0, 9000.0));
        let circles: Vec<Circle> = (0..g.range(1.0, 12.0) as usize)
            .map(|_| {
                circle(
                    g.range(-2500.0, 2500.0),
                    g.range(1000.0, 7000.0),
                    g.range(100.0, 900.0),
                )
            })
            .collect();
        if circles
            .iter()
            .any(|c| (goal - c.center).norm() < c.radius_m)
        {
            continue;
        }
        let Some(gd) = GoalDistances::new(&goal, &circles) else {
            panic!("case {case}: the goal is outside every circle");
        };
        for _ in 0..10 {
            let p = Point2::new(g.range(-3000.0, 3000.0), g.range(-500.0, 1500.0));
            if circles.iter().any(|c| (p - c.center).norm() <= c.radius_m) {
                continue;
            }
            let Some(exact) = shortest_path_among_circles(&p, &goal, &circles) else {
                continue;
            };
            let lb = gd.lower_bound_m(&p);
            assert!(
                lb <= exact + 1e-6,
                "case {case}: bound {lb} > exact {exact}"
            );
            assert!(
                lb >= (goal - p).norm() - 1e-9,
                "case {case}: bound below the distance"
            );
            match gd.next_waypoint(&p) {
                None => assert!((exact - (goal - p).norm()).abs() < 1e-6, "case {case}"),
                Some((k, t, _)) => {
                    bent += 1;
                    let c = circles[k];
                    assert!(
                        ((t - c.center).norm() - c.radius_m).abs() < 1e-6,
                        "case {case}"
                    );
                    // The way through t: the leg, then the exact way on from t.
                    let on = shortest_path_among_circles(&t, &goal, &circles);
                    if let Some(on) = on {
                        assert!((t - p).norm() + on >= exact - 1e-6, "case {case}");
                    }
                }
            }
        }
    }
    assert!(bent > 50, "{bent} points needed a bend");
}

#[test]
fn one_circle_on_the_line_by_hand() {
    // Circle of radius r at distance d on the line to the goal, the goal as far beyond: from
    // the start the exact way is 2√(d² − r²) + r(π − 2 acos(r/d)) = 10 200.6 m (as above).
    // The graph's nodes on the circle are the tangent points from the goal, at
    // (±r sin α, d + r cos α) with cos α = r/d, each √(d² − r²) from the goal; from the
    // start they are √(r² + d² + 2 d r cos α) = √(d² + 3 r²) away, so the bound is
    // √(d² + 3 r²) + √(d² − r²) = 10 190.5 m; the next waypoint is a tangent point from the
    // start, √(d² − r²) away.
    let (d, r) = (5000.0f64, 1000.0f64);
    let circles = [circle(0.0, d, r)];
    let goal = Point2::new(0.0, 2.0 * d);
    let gd = GoalDistances::new(&goal, &circles).expect("goal outside");
    let t = (d * d - r * r).sqrt();
    let lb = gd.lower_bound_m(&Point2::origin());
    let exact = 2.0 * t + r * (PI - 2.0 * (r / d).acos());
    assert!(
        (lb - ((d * d + 3.0 * r * r).sqrt() + t)).abs() < 1e-6,
        "{lb}"
    );
    assert!(lb < exact);
    let (k, p, _) = gd
        .next_waypoint(&Point2::origin())
        .expect("the circle blocks");
    assert_eq!(k, 0);
    assert!((p.coords.norm() - t).abs() < 1e-6, "{p:?}");
    // In sight of the goal: the straight distance, no waypoint.
    let side = Point2::new(3000.0, 9000.0);
    assert!((gd.lower_bound_m(&side) - (goal - side).norm()).abs() < 1e-9);
    assert!(gd.next_waypoint(&side).is_none());
}

// walling_group: the ring of `shortest_path_among_circles`'s test (12 circles of radius 700 m on
// a circle of radius 2000 m about (0, 8000)): neighbouring centres are 2 · 2000 · sin 15° =
// 1035.3 m apart, less than 2 · 700, so the ring is closed; its inner edge keeps 2000 − 700 =
// 1300 m from the centre.
fn ring(skip: Option<usize>) -> Vec<Circle> {
    (0..12)
        .filter(|&k| Some(k) != skip)
        .map(|k| {
            let a = f64::from(k as u32) * TAU / 12.0;
            circle(2000.0 * a.cos(), 8000.0 + 2000.0 * a.sin(), 700.0)
        })
        .collect()
}

#[test]
fn a_closed_ring_walls_its_centre_off_from_outside_and_outside_from_its_centre() {
    let (out, centre) = (Point2::origin(), Point2::new(0.0, 8000.0));
    let all: Vec<usize> = (0..12).collect();
    assert_eq!(
        walling_group(&out, &centre, 300.0, &ring(None)),
        Some(all.clone())
    );
    // Started inside, bound for the outside: walled off the same.
    assert_eq!(walling_group(&centre, &out, 300.0, &ring(None)), Some(all));
    // Both inside the ring: one region.
    let inner = Point2::new(500.0, 8200.0);
    assert_eq!(walling_group(&inner, &centre, 300.0, &ring(None)), None);
}

#[test]
fn a_ring_with_a_gap_or_an_arrival_disc_reaching_it_walls_nothing_off() {
    let (out, centre) = (Point2::origin(), Point2::new(0.0, 8000.0));
    // One circle left out: its neighbours' centres are 2 · 2000 · sin 30° = 2000 m apart, a gap
    // of 2000 − 1400 = 600 m.
    assert_eq!(walling_group(&out, &centre, 300.0, &ring(Some(3))), None);
    // An arrival tolerance of 1300 m or more reaches the ring's inner edge: no verdict.
    assert_eq!(walling_group(&out, &centre, 1300.0, &ring(None)), None);
    assert!(walling_group(&out, &centre, 1299.0, &ring(None)).is_some());
    // Two overlapping circles across the way enclose nothing.
    let two = [circle(-300.0, 4000.0, 500.0), circle(300.0, 4000.0, 500.0)];
    assert_eq!(walling_group(&out, &centre, 300.0, &two), None);
}
