//! Distances to one goal among circles from anywhere: the search's admissible heuristic and
//! its waypoints.

use super::*;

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
