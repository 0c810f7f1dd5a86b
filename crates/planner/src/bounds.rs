//! Independent lower bounds of a path's length, to judge how close a planner's paths come to
//! the shortest possible: no planner code is used, only the obstacle circles, the start pose, the
//! goal point and the ship's tightest turning radius.
//!
//! Two bounds, each a true lower bound on the length of any path the ship can sail, so their
//! maximum is one too:
//!
//! - [`shortest_path_among_circles`]: the shortest path in the plane that keeps out of every open
//!   disc (the obstacle circles grown by the clearance), ignoring the ship's turning. A shortest
//!   path among discs is taut: it is made of straight segments tangent to the circles (from the
//!   start, between two circles, to the goal) and arcs along circles between tangent points; it
//!   bends only round a convex part of the obstacles' union, so it never passes through a point
//!   where two circles cross. The tangent graph holds every such segment that no open disc
//!   blocks and every arc between neighbouring tangent points; Dijkstra finds the exact shortest
//!   path in it. Arcs are split at the points where two circles cross and a piece inside another
//!   disc is left out (a midpoint test is exact on such a piece), so every path of the graph is a
//!   real safe path and the value is the exact shortest length, not only a bound.
//! - [`dubins_to_point`]: the shortest path with curvature at most 1/ρ from the start pose to the
//!   goal point with a free final heading, ignoring obstacles. By the synthesis of Bui, Souères,
//!   Boissonnat and Laumond (1994, "Shortest path synthesis for Dubins non-holonomic robot") it is
//!   of the form CS (a turn at the full radius, then straight) or CC (two turns of opposite
//!   senses at the full radius); the module derives the length of every candidate of both forms
//!   in closed form and takes the least. Each candidate is a path the ship could sail, so the
//!   least of them is at least the true shortest; with both forms in the set it is the shortest.
//!
//! Numerics: a segment or arc that grazes a circle within [`GRAZE_TOLERANCE_RELATIVE`] of the
//! field's size is taken as clear and a point that close to a circle as outside. A lenient test
//! only adds paths, so the value can only fall, by far less than a millimetre: it stays a lower
//! bound.
//!
//! Cost: n circles give up to 4 n(n−1)/2 common tangents and 4n tangents from the two end
//! points, each tested against the n circles (an axis-aligned box rejects most tests at once):
//! O(n³) tests, about 10⁸ at n = 300 (some tenths of a second); Dijkstra on the O(n²) tangent
//! points is O(n² log n).

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::{PI, TAU};

use cgtc_cells::{CellLibrary, Pose};
use cgtc_mmg::frame::{deg_to_rad, heading_unit};
use cgtc_mmg::{Ship, Simulator, Vessel};
use nalgebra::{Point2, Vector2};

use crate::error::PlanError;
use crate::sight::Circle;
use crate::world::{segment_point_distance, World};

/// Relative tolerance of the grazing tests (of the largest coordinate plus radius in the
/// problem): the tangent construction rounds at about 1e-15 of that, so 1e-9 holds with a wide
/// margin while moving the bound by less than a millimetre on a field of 10⁵ m.
pub const GRAZE_TOLERANCE_RELATIVE: f64 = 1e-9;

/// An angle within this of a full turn (rad) counts as no turn: rounding of `atan2` can turn a
/// zero arc into 2π; counting the turn as zero can only lower the value (the other sense's
/// candidate is then the near-zero one anyway).
const FULL_TURN_SNAP_RAD: f64 = 1e-9;

/// The lower bound of a path's length from a start pose to a goal point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowerBound {
    /// Shortest path among the clearance-grown obstacle circles (m).
    pub visibility_m: f64,
    /// Shortest curvature-bounded path in open water, final heading free (m).
    pub curvature_m: f64,
    /// The larger of the two (m).
    pub bound_m: f64,
}

/// The lower bound from `start` to `goal` in `world` (the obstacle discs grown by the world's
/// clearance) for a ship whose tightest turning radius is `turn_radius_m`. `None` when the start
/// or the goal lies inside a grown disc, or the discs wall the goal off.
pub fn lower_bound(
    world: &World,
    start: &Pose,
    goal: &Point2<f64>,
    turn_radius_m: f64,
) -> Option<LowerBound> {
    let circles: Vec<Circle> = world
        .discs()
        .iter()
        .map(|d| Circle {
            center: d.center,
            radius_m: d.radius_m + world.clearance_m(),
        })
        .collect();
    let visibility_m = shortest_path_among_circles(&start.point(), goal, &circles)?;
    let curvature_m = dubins_to_point(start, goal, turn_radius_m);
    Some(LowerBound {
        visibility_m,
        curvature_m,
        bound_m: visibility_m.max(curvature_m),
    })
}

/// The ship's tightest turning radius for the bound (m): half the smallest steady turning
/// diameter of the MMG turning-circle test at the library's largest |δ|, to either side, with the
/// propeller rate held (the sea-trial convention) and with the speed governor the cells are
/// built with; the smaller of the four, so the bound holds for either.
///
/// The assumption behind the bound: the track's curvature never exceeds the steady turn's; in
/// the transient of a turn the yaw rate builds up from zero, so the track is straighter, not
/// tighter. A measured path shorter than the bound would expose a violation.
pub fn full_rudder_turn_radius_m(library: &CellLibrary) -> Result<f64, PlanError> {
    let vessel = Vessel::load(&library.vessel)?;
    let delta_deg = library
        .rudder_min_deg
        .abs()
        .max(library.rudder_max_deg.abs())
        .min(vessel.steering.limit_deg);
    let mut radius_m = f64::INFINITY;
    for governed in [false, true] {
        let ship = Ship::new(vessel.clone())?;
        let sim = if governed {
            Simulator::governed(ship)?
        } else {
            Simulator::constant_rate(ship)?
        };
        for side in [-1.0, 1.0] {
            let t = sim.turning_circle(side * delta_deg)?;
            radius_m = radius_m.min(0.5 * t.steady_turning_diameter_m);
        }
    }
    Ok(radius_m)
}

/// Angle of a vector, counter-clockwise from east (rad): the mathematical angle the tangent
/// construction works in (headings, clockwise from north, only enter through `heading_unit`).
fn angle(v: &Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

/// The unit vector at mathematical angle `a`.
fn unit(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

/// A turn angle in [0, 2π), with a rounding-level full turn counted as none.
fn turn(a: f64) -> f64 {
    let t = a.rem_euclid(TAU);
    if t > TAU - FULL_TURN_SNAP_RAD {
        0.0
    } else {
        t
    }
}

/// The shortest path with curvature at most 1/`turn_radius_m` from `start` to `goal`, final
/// heading free, in open water (m). A radius that is not positive and finite means no bound on
/// the curvature: the straight distance.
///
/// Derivation (mathematical angles, counter-clockwise from east). Let p be the start, ĥ its
/// heading's unit vector, n̂ = ĥ turned 90° to port, ρ the radius. A turn of sense σ (+1 port,
/// counter-clockwise; −1 starboard) runs on the circle of centre c = p + σρn̂, starting at the
/// angle θ₀ of p − c; after turning φ the ship is at c + ρ û(θ₀ + σφ) heading û(θ₀ + σφ + σπ/2).
///
/// - CS_σ, for |goal − c| = D ≥ ρ: the ship leaves the circle at the point T whose tangent runs
///   through the goal forward: (goal − c)·û = ρ, so û is at angle(goal − c) − σ·acos(ρ/D) (the
///   other root leads away from the goal). Length ρφ + √(D² − ρ²), φ = σ(θ_T − θ₀) mod 2π.
/// - C_σ C_−σ, for ρ ≤ E = |goal − c| ≤ 3ρ: after the first turn (φ = u, at Q) the circle of the
///   opposite sense has its centre at c₂ = c + 2(Q − c) (its centre lies opposite c across Q).
///   The goal is on it when |goal − c₂| = ρ, i.e. (goal − c)·ĝ = (E² + 3ρ²)/(4ρ) with
///   ĝ = (Q − c)/ρ: ĝ at angle(goal − c) ± acos((E² + 3ρ²)/(4ρE)), two candidates. Then
///   u = σ(angle ĝ − θ₀) mod 2π and the second turn v = −σ(angle(goal − c₂) − angle(−ĝ))
///   mod 2π; length ρ(u + v).
///
/// CS_σ is impossible when the goal lies inside that turning circle; the C_−σ C_σ candidates
/// reach it there. The least candidate of both senses is returned.
pub fn dubins_to_point(start: &Pose, goal: &Point2<f64>, turn_radius_m: f64) -> f64 {
    let p = start.point();
    let straight = (goal - p).norm();
    let rho = turn_radius_m;
    if !(rho.is_finite() && rho > 0.0) || straight == 0.0 {
        return straight;
    }
    let h = heading_unit(deg_to_rad(start.heading_deg));
    let port = Vector2::new(-h.y, h.x);
    let mut best = f64::INFINITY;
    for sigma in [1.0, -1.0] {
        let c = p + port * (sigma * rho);
        let theta0 = angle(&(p - c));
        let w = goal - c;
        let d = w.norm();
        if d >= rho {
            let theta_t = angle(&w) - sigma * (rho / d).min(1.0).acos();
            let phi = turn(sigma * (theta_t - theta0));
            best = best.min(rho * phi + (d * d - rho * rho).max(0.0).sqrt());
        }
        if (rho..=3.0 * rho).contains(&d) {
            let gamma = ((d * d + 3.0 * rho * rho) / (4.0 * rho * d))
                .clamp(-1.0, 1.0)
                .acos();
            for g_angle in [angle(&w) + gamma, angle(&w) - gamma] {
                let u = turn(sigma * (g_angle - theta0));
                let c2 = c + unit(g_angle) * (2.0 * rho);
                let v = turn(-sigma * (angle(&(goal - c2)) - (g_angle + PI)));
                best = best.min(rho * (u + v));
            }
        }
    }
    // Every candidate is at least the straight distance; `max` guards rounding only.
    best.max(straight)
}

/// True when the segment a–b enters no live open disc (radius less `tol_m`) except the two
/// skipped (the circles it is tangent to).
fn segment_clear(
    circles: &[Circle],
    live: &[bool],
    tol_m: f64,
    a: &Point2<f64>,
    b: &Point2<f64>,
    skip: (usize, usize),
) -> bool {
    let (lo_x, hi_x) = (a.x.min(b.x), a.x.max(b.x));
    let (lo_y, hi_y) = (a.y.min(b.y), a.y.max(b.y));
    circles.iter().enumerate().all(|(k, c)| {
        if k == skip.0 || k == skip.1 || !live[k] {
            return true;
        }
        let r = c.radius_m - tol_m;
        if c.center.x + r <= lo_x
            || c.center.x - r >= hi_x
            || c.center.y + r <= lo_y
            || c.center.y - r >= hi_y
        {
            return true;
        }
        segment_point_distance(a, b, &c.center).0 >= r
    })
}

/// A node of the tangent graph on a circle: its angle on the circle and its index.
type OnCircle = (f64, usize);

/// The tangent graph under construction.
struct Graph<'a> {
    circles: &'a [Circle],
    /// Circles that can touch a path (not inside another closed disc, radius positive).
    live: Vec<bool>,
    tol_m: f64,
    points: Vec<Point2<f64>>,
    /// The circle each node lies on (`usize::MAX` for an end point).
    owner: Vec<usize>,
    edges: Vec<Vec<(usize, f64)>>,
    on_circle: Vec<Vec<OnCircle>>,
}

impl Graph<'_> {
    fn node(&mut self, p: Point2<f64>) -> usize {
        self.points.push(p);
        self.owner.push(usize::MAX);
        self.edges.push(Vec::new());
        self.points.len() - 1
    }

    fn node_on(&mut self, k: usize, a: f64) -> usize {
        let c = &self.circles[k];
        let i = self.node(c.center + unit(a) * c.radius_m);
        self.owner[i] = k;
        self.on_circle[k].push((a.rem_euclid(TAU), i));
        i
    }

    fn edge(&mut self, a: usize, b: usize, length_m: f64) {
        self.edges[a].push((b, length_m));
        self.edges[b].push((a, length_m));
    }

    /// True when the point lies inside a live open disc other than `skip` (beyond the tolerance).
    fn inside(&self, p: &Point2<f64>, skip: usize) -> bool {
        self.circles.iter().enumerate().any(|(k, c)| {
            k != skip && self.live[k] && (p - c.center).norm() < c.radius_m - self.tol_m
        })
    }

    /// True when the segment a–b enters no live open disc except possibly `skip_a` and `skip_b`
    /// (the circles it is tangent to).
    fn clear(&self, a: &Point2<f64>, b: &Point2<f64>, skip_a: usize, skip_b: usize) -> bool {
        segment_clear(self.circles, &self.live, self.tol_m, a, b, (skip_a, skip_b))
    }

    /// Joins an end point to the two tangent points of every live circle it sees.
    fn tangents_from(&mut self, s: usize) {
        let p = self.points[s];
        for k in 0..self.circles.len() {
            if !self.live[k] {
                continue;
            }
            let c = self.circles[k];
            let w = p - c.center;
            let d = w.norm();
            let spread = (c.radius_m / d).min(1.0).acos();
            for a in [angle(&w) + spread, angle(&w) - spread] {
                let t = c.center + unit(a) * c.radius_m;
                if self.clear(&p, &t, k, usize::MAX) && !self.inside(&t, k) {
                    let i = self.node_on(k, a);
                    self.edge(s, i, (t - p).norm());
                }
            }
        }
    }

    /// The common tangents of circles i and j that no open disc blocks (two outer, and two
    /// inner when the circles are apart), and the points where the two circles cross.
    fn pair(&mut self, i: usize, j: usize) {
        let (ci, cj) = (self.circles[i], self.circles[j]);
        let v = cj.center - ci.center;
        let d = v.norm();
        let base = angle(&v);
        // Outer: the normal n̂ with n̂·v = rᵢ − rⱼ, both points on the same side. Inner:
        // n̂·v = rᵢ + rⱼ, the points on opposite sides.
        let mut kinds = Vec::with_capacity(2);
        if d > (ci.radius_m - cj.radius_m).abs() {
            kinds.push(1.0);
        }
        if d >= ci.radius_m + cj.radius_m {
            kinds.push(-1.0);
        }
        for side_j in kinds {
            let cos_phi = ((ci.radius_m - side_j * cj.radius_m) / d).clamp(-1.0, 1.0);
            let phi = cos_phi.acos();
            for a in [base + phi, base - phi] {
                let n = unit(a);
                let pi = ci.center + n * ci.radius_m;
                let pj = cj.center + n * (side_j * cj.radius_m);
                if self.clear(&pi, &pj, i, j) && !self.inside(&pi, i) && !self.inside(&pj, j) {
                    let a_j = if side_j > 0.0 { a } else { a + PI };
                    let ni = self.node_on(i, a);
                    let nj = self.node_on(j, a_j);
                    self.edge(ni, nj, (pj - pi).norm());
                }
            }
        }
        // Crossing points: arc pieces end there, so each piece lies wholly in or out of the
        // other disc.
        if d < ci.radius_m + cj.radius_m && d > (ci.radius_m - cj.radius_m).abs() {
            let half = |r_here: f64, r_there: f64| {
                ((d * d + r_here * r_here - r_there * r_there) / (2.0 * d * r_here))
                    .clamp(-1.0, 1.0)
                    .acos()
            };
            let (hi, hj) = (
                half(ci.radius_m, cj.radius_m),
                half(cj.radius_m, ci.radius_m),
            );
            for s in [1.0, -1.0] {
                self.node_on(i, base + s * hi);
                self.node_on(j, base + PI + s * hj);
            }
        }
    }

    /// The arcs between neighbouring nodes of every circle that stay out of the other discs.
    fn arcs(&mut self) {
        for k in 0..self.circles.len() {
            let mut list = std::mem::take(&mut self.on_circle[k]);
            if list.len() < 2 {
                continue;
            }
            list.sort_by(|a, b| a.0.total_cmp(&b.0));
            let c = self.circles[k];
            for m in 0..list.len() {
                let (a0, n0) = list[m];
                let (a1, n1) = if m + 1 < list.len() {
                    list[m + 1]
                } else {
                    (list[0].0 + TAU, list[0].1)
                };
                let mid = c.center + unit(0.5 * (a0 + a1)) * c.radius_m;
                if !self.inside(&mid, k) {
                    self.edge(n0, n1, c.radius_m * (a1 - a0));
                }
            }
        }
    }
}

/// A Dijkstra queue entry: smallest distance first.
#[derive(PartialEq)]
struct Queued(f64, usize);

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The exact length of the shortest path from `start` to `goal` that keeps out of every open
/// disc of `circles` (m), through the tangent graph (see the module's documentation). `None`
/// when the start or the goal lies inside a disc or the discs wall the goal off.
pub fn shortest_path_among_circles(
    start: &Point2<f64>,
    goal: &Point2<f64>,
    circles: &[Circle],
) -> Option<f64> {
    let mut g = Graph::new(circles, &[*start, *goal]);
    if g.inside(start, usize::MAX) || g.inside(goal, usize::MAX) {
        return None;
    }
    let s = g.node(*start);
    let t = g.node(*goal);
    if g.clear(start, goal, usize::MAX, usize::MAX) {
        return Some((goal - start).norm());
    }
    g.tangents_from(s);
    g.tangents_from(t);
    g.pairs_and_arcs();
    let d = g.dijkstra(s, Some(t))[t];
    d.is_finite().then_some(d)
}

impl<'a> Graph<'a> {
    /// An empty graph over `circles` (no nodes yet), its tolerance scaled to the circles and
    /// `points`.
    fn new(circles: &'a [Circle], points: &[Point2<f64>]) -> Graph<'a> {
        let scale = circles
            .iter()
            .map(|c| c.center.x.abs().max(c.center.y.abs()) + c.radius_m.abs())
            .chain(points.iter().map(|p| p.x.abs().max(p.y.abs())))
            .fold(1.0, f64::max);
        let tol_m = GRAZE_TOLERANCE_RELATIVE * scale;
        // A circle inside another closed disc (or of no size) cannot bend a path: leave it out.
        // Of two equal circles the first is kept.
        let live: Vec<bool> = circles
            .iter()
            .enumerate()
            .map(|(i, ci)| {
                ci.radius_m > 0.0
                    && !circles.iter().enumerate().any(|(j, cj)| {
                        let d = (ci.center - cj.center).norm();
                        let within = d + ci.radius_m <= cj.radius_m;
                        let equal = d == 0.0 && ci.radius_m == cj.radius_m;
                        j != i && within && (!equal || j < i)
                    })
            })
            .collect();
        Graph {
            circles,
            live,
            tol_m,
            points: Vec::new(),
            owner: Vec::new(),
            edges: Vec::new(),
            on_circle: vec![Vec::new(); circles.len()],
        }
    }

    /// The common tangents of every pair of live circles, then the arcs between them.
    fn pairs_and_arcs(&mut self) {
        for i in 0..self.circles.len() {
            for j in i + 1..self.circles.len() {
                if self.live[i] && self.live[j] {
                    self.pair(i, j);
                }
            }
        }
        self.arcs();
    }

    /// Dijkstra from `s`: the distance of every node (stopping early at `stop`).
    fn dijkstra(&self, s: usize, stop: Option<usize>) -> Vec<f64> {
        let mut dist = vec![f64::INFINITY; self.points.len()];
        let mut heap = BinaryHeap::new();
        dist[s] = 0.0;
        heap.push(Queued(0.0, s));
        while let Some(Queued(d, n)) = heap.pop() {
            if Some(n) == stop {
                break;
            }
            if d > dist[n] {
                continue;
            }
            for &(m, l) in &self.edges[n] {
                let nd = d + l;
                if nd < dist[m] {
                    dist[m] = nd;
                    heap.push(Queued(nd, m));
                }
            }
        }
        dist
    }
}

/// The shortest way to one goal among circles, from anywhere, computed once: the tangent
/// graph's distance to the goal of every tangent point (one Dijkstra from the goal). A search
/// uses it twice:
///
/// - [`GoalDistances::lower_bound_m`]: a lower bound of the shortest path from a point. A path
///   from p that is not the straight line to the goal bends round some circle c first: it
///   touches c at q, runs along c and leaves it at a tangent point v toward the next circle or
///   the goal (a node of the graph), so its length is |p − q| + arc(q, v) + D(v) ≥ |p − v| +
///   D(v) (an arc is no shorter than its chord). The least of |p − v| + D(v) over all nodes,
///   and the straight distance, bound the path.
/// - [`GoalDistances::next_waypoint`]: the first tangent point of (nearly) the shortest way from
///   a point: of the tangent points from p to each circle that p sees, the one with the least
///   |p − t| + the arc to a graph node of that circle + the node's distance (the arc is not
///   checked against other discs: a candidate heading, not a bound).
#[derive(Debug, Clone)]
pub struct GoalDistances {
    circles: Vec<Circle>,
    live: Vec<bool>,
    tol_m: f64,
    goal: Point2<f64>,
    /// Per circle: its graph nodes (angle rad, distance to the goal m).
    nodes: Vec<Vec<(f64, f64)>>,
    /// Per circle: its graph nodes' positions, in the order of `nodes`.
    node_points: Vec<Vec<Point2<f64>>>,
    /// Per circle: the least distance of its nodes.
    least_m: Vec<f64>,
}

impl GoalDistances {
    /// The distances to `goal` among `circles`; `None` when the goal lies inside one.
    pub fn new(goal: &Point2<f64>, circles: &[Circle]) -> Option<GoalDistances> {
        let mut g = Graph::new(circles, &[*goal]);
        if g.inside(goal, usize::MAX) {
            return None;
        }
        let t = g.node(*goal);
        g.tangents_from(t);
        g.pairs_and_arcs();
        let dist = g.dijkstra(t, None);
        let mut nodes = vec![Vec::new(); circles.len()];
        let mut node_points = vec![Vec::new(); circles.len()];
        let mut least_m = vec![f64::INFINITY; circles.len()];
        for (i, (&k, p)) in g.owner.iter().zip(&g.points).enumerate() {
            if k < circles.len() && dist[i].is_finite() {
                nodes[k].push((angle(&(p - circles[k].center)), dist[i]));
                node_points[k].push(*p);
                least_m[k] = least_m[k].min(dist[i]);
            }
        }
        Some(GoalDistances {
            circles: circles.to_vec(),
            live: g.live.clone(),
            tol_m: g.tol_m,
            goal: *goal,
            nodes,
            node_points,
            least_m,
        })
    }

    fn clear(&self, a: &Point2<f64>, b: &Point2<f64>, skip: usize) -> bool {
        segment_clear(
            &self.circles,
            &self.live,
            self.tol_m,
            a,
            b,
            (skip, usize::MAX),
        )
    }

    /// A lower bound of the shortest path from `p` to the goal that keeps out of every open
    /// disc (m); see the type's documentation.
    pub fn lower_bound_m(&self, p: &Point2<f64>) -> f64 {
        let straight = (self.goal - p).norm();
        if self.clear(p, &self.goal, usize::MAX) {
            return straight;
        }
        // A circle's exact term (the least |p − v| + D(v) over its nodes) is at least its cheap
        // bound dist(p, c) + its least node distance, so a circle whose bound does not beat the
        // best term found is skipped; the circle of the least bound goes first, so that the
        // bound prunes from the start. No allocation: this runs for every child of a search.
        let bound = |k: usize| {
            let c = &self.circles[k];
            ((p - c.center).norm() - c.radius_m).max(0.0) + self.least_m[k]
        };
        let exact = |k: usize| {
            self.node_points[k]
                .iter()
                .zip(&self.nodes[k])
                .map(|(q, &(_, dist))| (q - p).norm() + dist)
                .fold(f64::INFINITY, f64::min)
        };
        let first = (0..self.circles.len())
            .filter(|&k| self.least_m[k].is_finite())
            .min_by(|&a, &b| bound(a).total_cmp(&bound(b)));
        let mut best = first.map_or(f64::INFINITY, exact);
        for k in 0..self.circles.len() {
            if Some(k) != first && self.least_m[k].is_finite() && bound(k) < best {
                best = best.min(exact(k));
            }
        }
        straight.max(if best.is_finite() { best } else { straight })
    }

    /// The circle and the tangent point from `p` that begin (nearly) the shortest way to the
    /// goal, and whether the circle lies to starboard of the way (see the type's
    /// documentation); `None` when `p` sees the goal or no tangent point.
    pub fn next_waypoint(&self, p: &Point2<f64>) -> Option<(usize, Point2<f64>, bool)> {
        if self.clear(p, &self.goal, usize::MAX) {
            return None;
        }
        let mut best: Option<(f64, usize, Point2<f64>, bool)> = None;
        for (k, c) in self.circles.iter().enumerate() {
            if self.nodes[k].is_empty() {
                continue;
            }
            let w = p - c.center;
            let d = w.norm();
            if d <= c.radius_m {
                continue;
            }
            let near = d - c.radius_m;
            if best.is_some_and(|b| near + self.least_m[k] >= b.0) {
                continue;
            }
            let spread = (c.radius_m / d).acos();
            for (a, sense) in [(angle(&w) + spread, 1.0), (angle(&w) - spread, -1.0)] {
                let t = c.center + unit(a) * c.radius_m;
                let leg = (t - p).norm();
                // Going round counter-clockwise (sense +1) keeps the circle to port of the way.
                let rest = self.nodes[k]
                    .iter()
                    .map(|&(b, dist)| c.radius_m * turn(sense * (b - a)) + dist)
                    .fold(f64::INFINITY, f64::min);
                let total = leg + rest;
                if best.is_none_or(|b| total < b.0) && self.clear(p, &t, k) {
                    best = Some((total, k, t, sense < 0.0));
                }
            }
        }
        best.map(|(_, k, t, starboard)| (k, t, starboard))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO: f64 = 500.0;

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
        let got = dubins_to_point(&start, &Point2::new(goal.0, goal.1), RHO);
        assert!(
            (got - expected_m).abs() < 1e-6,
            "{start:?} → {goal:?}: {got} m, expected {expected_m} m"
        );
    }

    fn check_path(goal: (f64, f64), circles: &[Circle], expected_m: Option<f64>) {
        let got =
            shortest_path_among_circles(&Point2::origin(), &Point2::new(goal.0, goal.1), circles);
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

    /// A small deterministic generator (no dependency for a unit test).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
    }

    #[test]
    fn dubins_is_at_most_any_curvature_bounded_path_and_at_least_the_distance() {
        let mut g = Lcg(3);
        for _ in 0..400 {
            let start = pose(g.range(-1e3, 1e3), g.range(-1e3, 1e3), g.range(0.0, 360.0));
            let legs: Vec<(f64, f64)> = (0..1 + (g.next() * 4.0) as usize)
                .map(|_| {
                    let k = if g.next() < 0.3 {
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
            let side = if g.next() < 0.5 { -1.0 } else { 1.0 };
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
        let mut g = Lcg(11);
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
            let inside =
                |p: &Point2<f64>| circles.iter().any(|c| (p - c.center).norm() < c.radius_m);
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
        let mut g = Lcg(11);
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
}
