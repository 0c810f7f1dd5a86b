//! The tangent graph of a set of circles and the exact shortest path through it
//! ([`crate::bounds`] explains why the path it finds is the exact shortest one). Below the
//! scenario: a scenario's check that the obstacles do not wall the destination off
//! ([`crate::walls`]) asks it too.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::f64::consts::{PI, TAU};

use nalgebra::{Point2, Vector2};

use crate::geometry::segment_point_distance;
use crate::sight::Circle;

/// Relative tolerance of the grazing tests (of the largest coordinate plus radius in the
/// problem): the tangent construction rounds at about 1e-15 of that, so 1e-9 holds with a wide
/// margin while moving the bound by less than a millimetre on a field of 10⁵ m.
pub const GRAZE_TOLERANCE_RELATIVE: f64 = 1e-9;

/// An angle within this of a full turn (rad) counts as no turn: rounding of `atan2` can turn a
/// zero arc into 2π; counting the turn as zero can only lower the value (the other sense's
/// candidate is then the near-zero one anyway).
const FULL_TURN_SNAP_RAD: f64 = 1e-9;

/// Angle of a vector, counter-clockwise from east (rad): the mathematical angle the tangent
/// construction works in (headings, clockwise from north, only enter through `heading_unit`).
pub(crate) fn angle(v: &Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

/// The unit vector at mathematical angle `a`.
pub(crate) fn unit(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

/// A turn angle in [0, 2π), with a rounding-level full turn counted as none.
pub(crate) fn turn(a: f64) -> f64 {
    let t = a.rem_euclid(TAU);
    if t > TAU - FULL_TURN_SNAP_RAD {
        0.0
    } else {
        t
    }
}

/// True when the segment a–b enters no live open disc (radius less `tol_m`) except the two
/// skipped (the circles it is tangent to).
pub(crate) fn segment_clear(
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

/// A test of segments against obstacles other than the discs: true when a–b surely enters one.
pub type SegmentBlocked<'a> = &'a dyn Fn(&Point2<f64>, &Point2<f64>) -> bool;

/// A node of the tangent graph on a circle: its angle on the circle and its index.
type OnCircle = (f64, usize);

/// The tangent graph under construction.
pub(crate) struct Graph<'a> {
    pub(crate) circles: &'a [Circle],
    /// Circles that can touch a path (not inside another closed disc, radius positive).
    pub(crate) live: Vec<bool>,
    pub(crate) tol_m: f64,
    pub(crate) points: Vec<Point2<f64>>,
    /// The circle each node lies on (`usize::MAX` for an end point).
    pub(crate) owner: Vec<usize>,
    pub(crate) edges: Vec<Vec<(usize, f64)>>,
    pub(crate) on_circle: Vec<Vec<OnCircle>>,
    /// Segments blocked besides the discs (polygons), if any: a lenient test, true only for a
    /// segment that surely enters a blocker.
    pub(crate) blocked: Option<SegmentBlocked<'a>>,
}

impl Graph<'_> {
    pub(crate) fn node(&mut self, p: Point2<f64>) -> usize {
        self.points.push(p);
        self.owner.push(usize::MAX);
        self.edges.push(Vec::new());
        self.points.len() - 1
    }

    pub(crate) fn node_on(&mut self, k: usize, a: f64) -> usize {
        let c = &self.circles[k];
        let i = self.node(c.center + unit(a) * c.radius_m);
        self.owner[i] = k;
        self.on_circle[k].push((a.rem_euclid(TAU), i));
        i
    }

    pub(crate) fn edge(&mut self, a: usize, b: usize, length_m: f64) {
        self.edges[a].push((b, length_m));
        self.edges[b].push((a, length_m));
    }

    /// True when the point lies inside a live open disc other than `skip` (beyond the tolerance).
    pub(crate) fn inside(&self, p: &Point2<f64>, skip: usize) -> bool {
        self.circles.iter().enumerate().any(|(k, c)| {
            k != skip && self.live[k] && (p - c.center).norm() < c.radius_m - self.tol_m
        })
    }

    /// True when the segment a–b enters no live open disc except possibly `skip_a` and `skip_b`
    /// (the circles it is tangent to).
    pub(crate) fn clear(
        &self,
        a: &Point2<f64>,
        b: &Point2<f64>,
        skip_a: usize,
        skip_b: usize,
    ) -> bool {
        segment_clear(self.circles, &self.live, self.tol_m, a, b, (skip_a, skip_b))
            && !self.blocked.is_some_and(|f| f(a, b))
    }

    /// Joins an end point to the two tangent points of every live circle it sees.
    pub(crate) fn tangents_from(&mut self, s: usize) {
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
    pub(crate) fn pair(&mut self, i: usize, j: usize) {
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
    pub(crate) fn arcs(&mut self) {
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
    shortest_path_among_circles_blocked(start, goal, circles, None)
}

/// [`shortest_path_among_circles`] with segments also refused where `blocked` says so (a
/// lenient test of other obstacles, true only for a segment that surely enters one: then the
/// value stays a lower bound of a path that keeps out of them as well).
pub fn shortest_path_among_circles_blocked(
    start: &Point2<f64>,
    goal: &Point2<f64>,
    circles: &[Circle],
    blocked: Option<SegmentBlocked<'_>>,
) -> Option<f64> {
    let mut g = Graph::new(circles, &[*start, *goal]);
    g.blocked = blocked;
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
    pub(crate) fn new(circles: &'a [Circle], points: &[Point2<f64>]) -> Graph<'a> {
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
            blocked: None,
        }
    }

    /// The common tangents of every pair of live circles, then the arcs between them.
    pub(crate) fn pairs_and_arcs(&mut self) {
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
    pub(crate) fn dijkstra(&self, s: usize, stop: Option<usize>) -> Vec<f64> {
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
