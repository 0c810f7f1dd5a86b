//! The shortest way among circles against a second method, and the goal distances.

use super::*;

/// An independent, approximate shortest path: the vertices of a polygon circumscribed about
/// every circle (its edges touch the circle, so they lie outside it), joined by every
/// segment that enters no disc, and Dijkstra written out as a plain O(V²) scan. Every path
/// of it is safe, so it is at least the exact value and close to it for many vertices.
pub(super) fn polygon_path(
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
