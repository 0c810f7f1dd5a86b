use super::*;

/// A seeded stream of uniform numbers in [0, 1) (Knuth's 64-bit LCG, `cgtc-testkit`).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut g = cgtc_testkit::Lcg64::new(seed);
    move || g.uniform()
}

#[test]
fn closest_approach_of_a_fast_ship_between_two_samples() {
    // Own ship still at the origin for 10 s; a 40 m/s ship passes 1.7 m east of it, at
    // closest approach at t = 5 s, between the samples t = 0 and t = 10 (at both of which
    // it is 200 m away). Hand solution: distance 1.7 m at t = 5 s.
    let o = Point2::new(0.0, 0.0);
    let (d, t) = closest_approach(
        &o,
        &o,
        0.0,
        10.0,
        &Point2::new(1.7, -200.0),
        &Vector2::new(0.0, 40.0),
    );
    assert!(
        (d - 1.7).abs() < 1e-12 && (t - 5.0).abs() < 1e-12,
        "{d} {t}"
    );
}

#[test]
fn closest_approach_is_clamped_to_the_segment() {
    // Relative motion away from the target all along: the minimum is at the start.
    let (d, t) = closest_approach(
        &Point2::new(10.0, 0.0),
        &Point2::new(20.0, 0.0),
        3.0,
        4.0,
        &Point2::new(0.0, 0.0),
        &Vector2::zeros(),
    );
    assert!((d - 10.0).abs() < 1e-12 && (t - 3.0).abs() < 1e-12);
}

#[test]
fn sagitta_of_a_quarter_circle() {
    // A quarter circle of radius 100 m: chord 100√2, sagitta 100 (1 − cos 45°) = 29.29 m;
    // the allowance is that times (1 + π/2) plus the along-track allowance.
    let chord = 100.0 * 2f64.sqrt();
    let sag = 100.0 * (1.0 - (std::f64::consts::FRAC_PI_4).cos());
    let want = sag * (1.0 + std::f64::consts::FRAC_PI_2) + SAMPLE_ALONG_TRACK_ALLOWANCE_M;
    assert!((chord_allowance_m(chord, 90.0) - want).abs() < 1e-9);
}

#[test]
fn margins_by_branch_and_bound_are_the_minimum_over_every_segment() {
    // The pruned margins must equal the plain minimum over all segments, to the bit, on
    // wandering tracks among many discs and a few ships.
    let mut next = uniform(77);
    for case in 0..5 {
        let text = random_scenario(
            &mut next,
            ((0.0, 0.0), (0.0, 50_000.0)),
            (
                300,
                [(-20_000.0, 40_000.0), (5_000.0, 40_000.0), (50.0, 400.0)],
            ),
            (
                3,
                [(-10_000.0, 20_000.0), (0.0, 10_000.0), (0.0, 15.0)],
                500.0,
            ),
        );
        let sc = Scenario::from_ron(&text, "test").expect("scenario");
        let w = World::new(&sc, 600.0, 600.0);
        let (mut x, mut y, mut h) = (0.0f64, 0.0f64, 0.0f64);
        let mut track = Vec::new();
        for k in 0..2000 {
            h += 8.0 * (next() - 0.5);
            x += 12.0 * deg_to_rad(h).sin();
            y += 12.0 * deg_to_rad(h).cos();
            track.push(TrackPoint::new(2.0 * k as f64, x, y, h, 0.0));
        }
        let m = w.margins(&track);
        let segs = segments(&track, 0.0);
        for (k, d) in w.discs().iter().enumerate() {
            let brute = segs
                .iter()
                .map(|(a, b, _, _, al)| segment_point_distance(a, b, &d.center).0 - d.radius_m - al)
                .fold(f64::INFINITY, f64::min);
            assert_eq!(m.obstacle_distance_m[k], brute, "case {case}, disc {k}");
        }
        for (j, s) in w.ships().iter().enumerate() {
            let brute = segs
                .iter()
                .map(|(a, b, ta, tb, al)| {
                    closest_approach(a, b, *ta, *tb, &s.start, &s.velocity).0 - al
                })
                .fold(f64::INFINITY, f64::min);
            assert_eq!(m.ship_distance_m[j], brute, "case {case}, ship {j}");
        }
    }
}

#[test]
fn track_checks_agree_with_every_segment_tried() {
    // The clear-or-not verdict, with its coarse boxes, lazy allowances and pieces, must be the
    // plain test of every segment against every disc and ship (eager allowances from
    // `segments`, or the given ones), on short wandering tracks laid among discs and ships
    // close enough that both verdicts occur often; and a track whose end `point_is_blocked`
    // is never clear.
    let mut next = uniform(2027);
    let (mut clear, mut blocked, mut ends_blocked) = (0usize, 0usize, 0usize);
    for case in 0..4 {
        let text = random_scenario(
            &mut next,
            ((-9_000.0, -9_000.0), (9_000.0, 9_000.0)),
            (
                40,
                [(-4_000.0, 8_000.0), (-4_000.0, 8_000.0), (30.0, 200.0)],
            ),
            (
                3,
                [(-3_000.0, 6_000.0), (-3_000.0, 6_000.0), (0.0, 12.0)],
                300.0,
            ),
        );
        let sc = Scenario::from_ron(&text, "test").expect("scenario");
        let w = World::new(&sc, 200.0, 600.0);
        for k in 0..400 {
            let (mut x, mut y, mut h) = (
                -4_000.0 + 8_000.0 * next(),
                -4_000.0 + 8_000.0 * next(),
                360.0 * next(),
            );
            let n = 1 + (next() * 61.0) as usize;
            let turn = 6.0 * (next() - 0.5);
            let mut track = Vec::new();
            for i in 0..n {
                track.push(TrackPoint::new(5.0 * i as f64, x, y, h, 0.0));
                h += turn;
                x += 10.0 * deg_to_rad(h).sin();
                y += 10.0 * deg_to_rad(h).cos();
            }
            let (t0, buffer) = (300.0 * next(), 60.0 * next());
            let segs = segments(&track, t0);
            // Given allowances (as the search's fan cells carry): the eager ones, some grown.
            let given: Vec<f64> = segs.iter().map(|s| s.4 * (1.0 + next())).collect();
            for allow in [None, Some(&given[..])] {
                let al = |i: usize, s: &Segment| allow.filter(|_| n > 1).map_or(s.4, |a| a[i]);
                let brute = segs.iter().enumerate().all(|(i, s)| {
                    w.discs().iter().all(|d| {
                        segment_point_distance(&s.0, &s.1, &d.center).0
                            >= d.radius_m + w.clearance_m() + buffer + al(i, s)
                    }) && w.ships().iter().enumerate().all(|(j, sh)| {
                        closest_approach(&s.0, &s.1, s.2, s.3, &sh.start, &sh.velocity).0
                            >= w.domain_sum_m(j) + buffer + al(i, s)
                    })
                });
                let got = w.track_is_clear_with(&track, allow.filter(|_| n > 1), t0, buffer);
                assert_eq!(got, brute, "case {case}, track {k}, {n} samples, {allow:?}");
                // A track whose end is blocked is never clear.
                let last = track[n - 1];
                if w.point_is_blocked(&last.point(), t0 + last.t_s, buffer) {
                    assert!(!brute, "case {case}, track {k}: blocked end, clear track");
                    ends_blocked += 1;
                }
                if got {
                    clear += 1;
                } else {
                    blocked += 1;
                }
            }
        }
    }
    assert!(
        clear > 400 && blocked > 400,
        "{clear} clear, {blocked} blocked"
    );
    assert!(ends_blocked > 100, "{ends_blocked} blocked ends");
}

/// A scenario's RON text (start heading north, 300 m arrival tolerance) with `discs.0`
/// obstacles drawn as (x, y, radius) = lo + span × `next()` from `discs.1`, and `ships.0`
/// ships drawn as (x, y, speed) the same way, a uniform course, and domain `ships.2` (m).
#[allow(clippy::type_complexity)]
fn random_scenario(
    next: &mut impl FnMut() -> f64,
    ((sx, sy), (dx, dy)): ((f64, f64), (f64, f64)),
    discs: (usize, [(f64, f64); 3]),
    ships: (usize, [(f64, f64); 3], f64),
) -> String {
    let mut text = format!("Scenario(name: \"random\", own_ship: OwnShip(vessel: \"paper-usv\", x_east_m: {sx:?}, y_north_m: {sy:?}, heading_deg: 0.0), destination: Destination(x_east_m: {dx:?}, y_north_m: {dy:?}, arrival_tolerance_m: 300.0), obstacles: [");
    let mut draw = |(lo, span): (f64, f64)| lo + span * next();
    for i in 0..discs.0 {
        let [rx, ry, rr] = discs.1;
        let (x, y, r) = (draw(rx), draw(ry), draw(rr));
        text.push_str(&format!(
            "Obstacle(name: \"o{i}\", x_east_m: {x}, y_north_m: {y}, radius_m: {r}),"
        ));
    }
    text.push_str("], ships: [");
    for i in 0..ships.0 {
        let [rx, ry, rv] = ships.1;
        let (x, y, c, v) = (draw(rx), draw(ry), draw((0.0, 360.0)), draw(rv));
        let domain = ships.2;
        text.push_str(&format!("MovingShip(name: \"s{i}\", x_east_m: {x}, y_north_m: {y}, course_deg: {c}, speed_mps: {v}, domain_radius_m: {domain}),"));
    }
    text.push_str("])");
    text
}
