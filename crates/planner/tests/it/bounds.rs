//! The lower bound of `bounds.rs` against the planners and the committed static fields: every
//! audited plan is a safe, sailable path, so the bound to its end point can never exceed its
//! length; every static field has a bound (start and destination outside every grown disc).

use cgtc_cells::Pose;
use cgtc_planner::bounds::{full_rudder_turn_radius_m, lower_bound, shortest_path_among_circles};
use cgtc_planner::Circle;
use cgtc_planner::{Obstacle, Scenario, Status, World};
use nalgebra::Point2;

use crate::{free, lib};

fn start_pose(s: &Scenario) -> Pose {
    Pose::new(
        s.own_ship.x_east_m,
        s.own_ship.y_north_m,
        s.own_ship.heading_deg,
    )
}

fn obstacle(x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle {
        name: String::new(),
        x_east_m: x,
        y_north_m: y,
        radius_m: r,
    }
}

#[test]
fn the_turn_radius_is_half_a_steady_turning_diameter() {
    let l = lib();
    let rho = full_rudder_turn_radius_m(&l).expect("turning circle");
    // The second method: the turning-circle test itself, at the library's largest |δ| to
    // starboard, with the propeller rate held; the bound takes the least of four, so at most
    // this, and a ship that turns at all turns within a few of its lengths.
    let v = cgtc_mmg::Vessel::load(l.vessel()).expect("vessel");
    let sim =
        cgtc_mmg::Simulator::constant_rate(cgtc_mmg::Ship::new(v).expect("ship")).expect("sim");
    let t = sim.turning_circle(l.rudder_max_deg()).expect("turn");
    assert!(rho <= 0.5 * t.steady_turning_diameter_m + 1e-9, "{rho} m");
    assert!(
        rho > 0.0 && rho < 5.0 * l.lpp_m(),
        "{rho} m for L = {} m",
        l.lpp_m()
    );
}

#[test]
fn a_start_inside_a_grown_disc_has_no_bound_and_open_water_is_the_dubins_length() {
    let mut s = free(0.0, (0.0, 5000.0));
    // Clearance 50 m: a 100 m disc 120 m east of the start holds it in its grown disc.
    s.obstacles = vec![obstacle(120.0, 0.0, 100.0)];
    let world = World::new(&s, 600.0, 600.0);
    let goal = Point2::new(0.0, 5000.0);
    assert_eq!(
        lower_bound(
            &world,
            &start_pose(&s).point(),
            start_pose(&s).heading_deg,
            &goal,
            300.0
        ),
        None
    );
    // Open water, the goal straight ahead: both bounds are the distance.
    let s = free(0.0, (0.0, 5000.0));
    let world = World::new(&s, 600.0, 600.0);
    let b = lower_bound(
        &world,
        &start_pose(&s).point(),
        start_pose(&s).heading_deg,
        &goal,
        300.0,
    )
    .expect("bound");
    assert!((b.visibility_m - 5000.0).abs() < 1e-9 && (b.curvature_m - 5000.0).abs() < 1e-9);
    // The goal straight astern at 3ρ: the curvature bound decides (ρ(π + 2 atan(1/3)) + 3ρ).
    let s = free(180.0, (0.0, 900.0));
    let world = World::new(&s, 600.0, 600.0);
    let b = lower_bound(
        &world,
        &start_pose(&s).point(),
        start_pose(&s).heading_deg,
        &Point2::new(0.0, 900.0),
        300.0,
    )
    .expect("bound");
    let want = 300.0 * (std::f64::consts::PI + 2.0 * (1.0f64 / 3.0).atan()) + 900.0;
    assert!(
        (b.curvature_m - want).abs() < 1e-6 && b.bound_m == b.curvature_m,
        "{b:?}"
    );
}

#[test]
fn the_clearance_grows_the_discs() {
    // One 950 m disc centred on the way at 5 km, clearance 50 m: the grown radius is 1000 m and
    // the length 2√(5000² − 1000²) + 1000(π − 2 acos(0.2)) (tangents and the arc between).
    let mut s = free(0.0, (0.0, 10_000.0));
    s.obstacles = vec![obstacle(0.0, 5000.0, 950.0)];
    let world = World::new(&s, 600.0, 600.0);
    let b = lower_bound(
        &world,
        &start_pose(&s).point(),
        start_pose(&s).heading_deg,
        &Point2::new(0.0, 10_000.0),
        300.0,
    )
    .expect("bound");
    let want = 2.0 * (25e6f64 - 1e6).sqrt() + 1000.0 * (std::f64::consts::PI - 2.0 * 0.2f64.acos());
    assert!(
        (b.visibility_m - want).abs() < 1e-6,
        "{} vs {want}",
        b.visibility_m
    );
}

/// True when the segment a–b keeps out of every open disc (the projection, written out).
fn segment_clear(a: &Point2<f64>, b: &Point2<f64>, circles: &[Circle]) -> bool {
    circles.iter().all(|c| {
        let ab = b - a;
        let f = ((c.center - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
        (a + ab * f - c.center).norm() >= c.radius_m
    })
}

/// The shortest path over a lattice of 200 m with sixteen moves per node (the eight neighbours
/// and the eight knight's moves), every move checked against the discs: a safe polyline by a
/// second method, a few per cent longer than the shortest path for its few directions.
fn lattice_path(start: Point2<f64>, goal: Point2<f64>, circles: &[Circle]) -> Option<f64> {
    let step = 200.0;
    let (lo, hi) = (
        Point2::new(-11_000.0, -2_000.0),
        Point2::new(11_000.0, 22_000.0),
    );
    let (nx, ny) = (
        ((hi.x - lo.x) / step) as i64 + 1,
        ((hi.y - lo.y) / step) as i64 + 1,
    );
    let at = |i: i64, j: i64| Point2::new(lo.x + i as f64 * step, lo.y + j as f64 * step);
    let node = |p: &Point2<f64>| {
        (
            ((p.x - lo.x) / step).round() as i64,
            ((p.y - lo.y) / step).round() as i64,
        )
    };
    let (s, t) = (node(&start), node(&goal));
    assert!(
        at(s.0, s.1) == start && at(t.0, t.1) == goal,
        "ends on the lattice"
    );
    let moves: Vec<(i64, i64)> = (-2i64..=2)
        .flat_map(|a| (-2i64..=2).map(move |b| (a, b)))
        .filter(|&(a, b)| (a, b) != (0, 0) && (a.abs().max(b.abs()) == 1 || a.abs() + b.abs() == 3))
        .collect();
    let idx = |i: i64, j: i64| (i * ny + j) as usize;
    let mut dist = vec![f64::INFINITY; (nx * ny) as usize];
    let mut heap = std::collections::BinaryHeap::new();
    dist[idx(s.0, s.1)] = 0.0;
    heap.push((std::cmp::Reverse(0u64), s));
    while let Some((std::cmp::Reverse(_), (i, j))) = heap.pop() {
        let d = dist[idx(i, j)];
        if (i, j) == t {
            return Some(d);
        }
        for &(a, b) in &moves {
            let (ni, nj) = (i + a, j + b);
            if ni < 0 || nj < 0 || ni >= nx || nj >= ny {
                continue;
            }
            let nd = d + step * ((a * a + b * b) as f64).sqrt();
            if nd < dist[idx(ni, nj)] && segment_clear(&at(i, j), &at(ni, nj), circles) {
                dist[idx(ni, nj)] = nd;
                // Millimetres as the key: a total order without a float wrapper.
                heap.push((std::cmp::Reverse((nd * 1000.0) as u64), (ni, nj)));
            }
        }
    }
    None
}

#[test]
fn three_hundred_circles_bound_below_safe_polylines_and_close_to_a_lattice_path() {
    // 300 circles in a 20 km square. Safe polylines: the way round the square's corners and the
    // lattice path. The bound is at most each, at least the straight line, and within the
    // lattice's few per cent of its path.
    let mut g = cgtc_testkit::SplitMix64::new(5);
    let circles: Vec<Circle> = (0..300)
        .map(|_| Circle {
            center: Point2::new(g.range(-1e4, 1e4), g.range(0.0, 2e4)),
            radius_m: g.range(50.0, 400.0),
        })
        .collect();
    let free_point = |p: &Point2<f64>| circles.iter().all(|c| (p - c.center).norm() > c.radius_m);
    let (start, goal) = (Point2::new(0.0, -1000.0), Point2::new(0.0, 21_000.0));
    assert!(free_point(&start) && free_point(&goal));
    let lb = shortest_path_among_circles(&start, &goal, &circles).expect("a path");
    assert!(lb >= (goal - start).norm());
    let round = [
        start,
        Point2::new(10_500.0, -1000.0),
        Point2::new(10_500.0, 21_000.0),
        goal,
    ];
    assert!(round
        .windows(2)
        .all(|w| segment_clear(&w[0], &w[1], &circles)));
    let round_m: f64 = round.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    assert!(lb <= round_m);
    let lattice_m = lattice_path(start, goal, &circles).expect("a lattice path");
    assert!(
        lb <= lattice_m + 1e-6,
        "bound {lb} m above the lattice path's {lattice_m} m"
    );
    assert!(
        lattice_m <= 1.05 * lb,
        "lattice path {lattice_m} m ≫ bound {lb} m"
    );
}

#[test]
fn planned_paths_are_never_shorter_than_the_bound_to_their_end() {
    let l = lib();
    let rho = full_rudder_turn_radius_m(&l).expect("turn radius");
    for name in ["small-obstacle", "large-obstacle", "multi-obstacle"] {
        let s = cgtc_planner::bundled_scenario(name).expect("bundled");
        let plan = crate::plan_step(s.clone(), Some(l.clone()), name).expect("plan");
        assert_eq!(plan.status, Status::Reached, "{name}");
        let end = plan
            .steps
            .last()
            .and_then(|st| st.track.last())
            .map(|p| p.point())
            .expect("a track");
        let world = World::new(&s, 600.0, 600.0);
        let b = lower_bound(
            &world,
            &start_pose(&s).point(),
            start_pose(&s).heading_deg,
            &end,
            rho,
        )
        .expect("bound");
        let d = plan.summary.distance_m;
        assert!(b.bound_m <= d, "{name}: bound {b:?} above the plan's {d} m");
        // The bound must mean something: within the 1.5 the issue allows.
        assert!(d <= 1.5 * b.bound_m, "{name}: {d} m against {b:?}");
    }
}

#[test]
fn every_static_field_starts_and_ends_in_open_water_and_has_a_bound() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/static");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).expect("scenarios/static") {
        let path = e.expect("entry").path();
        let s = Scenario::load(&path).expect("a valid scenario");
        let start = Point2::new(s.own_ship.x_east_m, s.own_ship.y_north_m);
        let goal = Point2::new(s.destination.x_east_m, s.destination.y_north_m);
        for o in &s.obstacles {
            let grown = o.radius_m + s.settings.clearance_m;
            let c = Point2::new(o.x_east_m, o.y_north_m);
            assert!(
                (start - c).norm() > grown && (goal - c).norm() > grown,
                "{path:?}"
            );
        }
        let dist = (goal - start).norm();
        assert!((4000.0..=10_000.0).contains(&dist), "{path:?}: {dist} m");
        let world = World::new(&s, 600.0, 600.0);
        let b = lower_bound(
            &world,
            &start_pose(&s).point(),
            start_pose(&s).heading_deg,
            &goal,
            300.0,
        )
        .expect("a bound");
        assert!(b.visibility_m >= dist - 1e-9, "{path:?}");
        n += 1;
    }
    assert!(n >= 1000, "{n} fields");
}

/// A ship overtaking at twice the own speed from 1600 m dead astern, the domains summing to
/// 1500 m: it closes at about 6.2 m/s and is inside the sum within 20 s on the straight course;
/// turning away takes the own ship across at most a few hundred metres first (the full-rudder
/// turn reaches 90° of course in about 60 s). The plan fails, and its reason says that no
/// plan could pass, naming the ship (`cgtc_world::bounds::reach`, whose own tests sail random
/// rudder programmes against the bound). The same ship 8 km astern: the plan is not called
/// unavoidable (it reaches, or fails for a reason of its own).
#[test]
fn a_plan_that_no_track_could_make_says_so() {
    use cgtc_planner::{plan_with, FailureReason, MovingShip, PlannerKind};
    let overtaken = |astern_m: f64| {
        let mut s = free(0.0, (0.0, 12_000.0));
        s.own_ship.domain_radius_m = Some(600.0);
        s.ships.push(MovingShip {
            name: "fast overtaker".into(),
            x_east_m: 0.0,
            y_north_m: -astern_m,
            course_deg: 0.0,
            speed_mps: 12.35,
            domain_radius_m: 900.0,
            behaviour: Default::default(),
        });
        s
    };
    let plan = plan_with(PlannerKind::Search, overtaken(1600.0), lib(), "test").expect("plan");
    assert_eq!(plan.status, Status::Failed);
    match plan.failure() {
        Some(FailureReason::Unavoidable { proof, .. }) => {
            assert_eq!(proof.circles, vec![0]);
            assert!(proof.depth_m > 0.0);
        }
        other => panic!("not shown unavoidable: {other:?}"),
    }
    assert!(
        plan.reason.contains(
            "no track the ship can sail keeps out of the domain of ships[0] (fast overtaker)"
        ),
        "{}",
        plan.reason
    );
    let far = plan_with(PlannerKind::Search, overtaken(8000.0), lib(), "test").expect("plan");
    assert!(
        !matches!(far.failure(), Some(FailureReason::Unavoidable { .. })),
        "{}",
        far.reason
    );
}
