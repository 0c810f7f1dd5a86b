//! The shortest way to a goal round polygon keep-outs (`crate::bounds` re-exports it): a
//! visibility graph on the polygons' vertices, distances to the goal by Dijkstra, and the lower
//! bound from any point through the vertices it sees. An infinite bound proves the goal walled
//! off (the lenient tests only add ways), which the scenario's checks use.
//!
//! A shortest path in the plane that keeps out of open polygons is a polyline that bends only at
//! their vertices (a taut string), so the shortest path from p is the least, over the vertices
//! v that p sees (and the goal, if p sees it), of |p v| + d(v), with d the graph's distance.
//!
//! Lower bound, not exact: the polygons are taken as they are, not grown by the clearance (a
//! path that keeps the clearance keeps out of them too, so it is no shorter). "Sees" is exact
//! up to rounding: a segment is blocked when it properly crosses an edge (its ends on strictly
//! opposite sides, and the edge's ends on opposite sides of it), or when a piece of it between
//! two points where it touches the boundary lies strictly inside a polygon; a contact lost to
//! rounding can only let a blocked segment pass, which shortens the graph's paths: the value
//! stays a lower bound, and an infinite value (no way at all) proves the goal walled off.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use nalgebra::Point2;

use super::Land;

/// Most vertices for which the graph is built: n² visibility tests, each against the edges of
/// the polygons whose boxes the segment's box meets (some milliseconds at 300 vertices of a
/// field of islands); a coastline of thousands of vertices is left to the other bounds.
pub const LAND_GRAPH_MAX_VERTICES: usize = 300;

/// A midpoint nearer a polygon's boundary than this (m) is taken as on it, not inside: far
/// below any clearance, far above the rounding of a point on an edge.
const BOUNDARY_TOLERANCE_M: f64 = 1e-6;

pub(crate) fn cross(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// True when a–b and c–d cross properly: each segment's ends strictly on opposite sides of the
/// other's line.
fn crosses_properly(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>, d: &Point2<f64>) -> bool {
    let (d1, d2) = (cross(c, d, a), cross(c, d, b));
    let (d3, d4) = (cross(a, b, c), cross(a, b, d));
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

/// The distances to a goal through a land's vertices.
#[derive(Debug, Clone)]
pub struct LandDistances {
    land: Land,
    goal: Point2<f64>,
    vertices: Vec<Point2<f64>>,
    /// Each vertex's shortest distance to the goal (m; +∞ where the graph has no way).
    to_goal_m: Vec<f64>,
}

impl LandDistances {
    /// The graph of `land`'s vertices and `goal`; `None` without polygons or with more than
    /// [`LAND_GRAPH_MAX_VERTICES`] vertices.
    pub fn new(land: &Land, goal: &Point2<f64>) -> Option<LandDistances> {
        if land.is_empty() {
            return None;
        }
        let vertices: Vec<Point2<f64>> = (0..land.len())
            .flat_map(|k| land.rings(k).iter().flatten().copied())
            .collect();
        if vertices.len() > LAND_GRAPH_MAX_VERTICES {
            return None;
        }
        let mut g = LandDistances {
            land: land.clone(),
            goal: *goal,
            vertices,
            to_goal_m: Vec::new(),
        };
        // Dijkstra from the goal over the complete visibility graph (dense: O(n²) with a heap).
        let n = g.vertices.len();
        let mut dist = vec![f64::INFINITY; n];
        let mut heap = BinaryHeap::new();
        for (i, v) in g.vertices.iter().enumerate() {
            if g.sees(v, goal) {
                dist[i] = (goal - v).norm();
                heap.push(Entry(dist[i], i));
            }
        }
        let mut done = vec![false; n];
        while let Some(Entry(d, i)) = heap.pop() {
            if done[i] || d > dist[i] {
                continue;
            }
            done[i] = true;
            for j in 0..n {
                if done[j] {
                    continue;
                }
                let nd = d + (g.vertices[j] - g.vertices[i]).norm();
                if nd < dist[j] && g.sees(&g.vertices[i], &g.vertices[j]) {
                    dist[j] = nd;
                    heap.push(Entry(nd, j));
                }
            }
        }
        g.to_goal_m = dist;
        Some(g)
    }

    /// Whether the segment a–b is clear of the land's interiors (leniently: see the module).
    pub fn sees(&self, a: &Point2<f64>, b: &Point2<f64>) -> bool {
        sees(&self.land, a, b)
    }

    /// A lower bound of the length of any path from `p` to the goal that keeps out of the land
    /// (m): the straight distance where `p` sees the goal, else the least way through a vertex
    /// it sees; +∞ where it sees none that leads to the goal.
    pub fn lower_bound_m(&self, p: &Point2<f64>) -> f64 {
        if self.sees(p, &self.goal) {
            return (self.goal - p).norm();
        }
        let mut best = f64::INFINITY;
        for (v, d) in self.vertices.iter().zip(&self.to_goal_m) {
            let total = (v - p).norm() + d;
            if total < best && self.sees(p, v) {
                best = total;
            }
        }
        best
    }
}

/// Whether the segment a–b is clear of `land`'s interiors: blocked when it properly crosses an
/// edge, or when a piece of it between two points where it touches the boundary (a vertex on
/// it, an edge along it) lies strictly inside a polygon — the middle of each piece tells, since
/// a piece meets the boundary only at its ends (see the module).
pub fn sees(land: &Land, a: &Point2<f64>, b: &Point2<f64>) -> bool {
    let lo = Point2::new(a.x.min(b.x), a.y.min(b.y));
    let hi = Point2::new(a.x.max(b.x), a.y.max(b.y));
    let ab = b - a;
    let len2 = ab.norm_squared();
    for k in 0..land.len() {
        let (plo, phi) = land.bounding_box(k);
        if phi.x < lo.x || phi.y < lo.y || plo.x > hi.x || plo.y > hi.y {
            continue;
        }
        // Where the segment touches the polygon's boundary without crossing it (at a vertex,
        // along an edge), as fractions along it: between two such points it lies wholly inside
        // or wholly outside, so the middle of each piece tells.
        let mut cuts = vec![0.0, 1.0];
        for ring in land.rings(k) {
            for (i, c) in ring.iter().enumerate() {
                let d = &ring[(i + 1) % ring.len()];
                if crosses_properly(a, b, c, d) {
                    return false;
                }
                if len2 > 0.0 {
                    for v in [c, d] {
                        if cross(a, b, v) == 0.0 {
                            let t = (v - a).dot(&ab) / len2;
                            if t > 0.0 && t < 1.0 {
                                cuts.push(t);
                            }
                        }
                    }
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        for w in cuts.windows(2) {
            // Strictly inside: a point on the boundary (a piece along an edge) is not.
            let m = a + ab * (0.5 * (w[0] + w[1]));
            if land.inside_polygon(k, &m) && land.boundary_distance(k, &m) > BOUNDARY_TOLERANCE_M {
                return false;
            }
        }
    }
    true
}

/// A heap entry: the distance and the vertex, least distance first.
#[derive(PartialEq)]
struct Entry(f64, usize);

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::land::tests_support::land;

    #[test]
    fn round_a_square_by_hand() {
        // A 2000 m square from (−1000, 1000) to (1000, 3000), the goal behind it at (0, 4000),
        // from (0, 0): the way round a corner is |(0,0)→(±1000, 1000)| + 2000 (along the side)
        // + |(±1000, 3000)→(0, 4000)| = 2·√2·1000 + 2000.
        let l = land(vec![vec![
            (-1000.0, 1000.0),
            (1000.0, 1000.0),
            (1000.0, 3000.0),
            (-1000.0, 3000.0),
        ]]);
        let g = LandDistances::new(&l, &Point2::new(0.0, 4000.0)).expect("graph");
        let want = 2.0 * 2f64.sqrt() * 1000.0 + 2000.0;
        let got = g.lower_bound_m(&Point2::new(0.0, 0.0));
        assert!((got - want).abs() < 1e-9, "{got} ≠ {want}");
        // North-west of the square the goal is seen: the straight distance.
        let p = Point2::new(-3000.0, 5000.0);
        assert!((g.lower_bound_m(&p) - (Point2::new(0.0, 4000.0) - p).norm()).abs() < 1e-9);
    }

    #[test]
    fn a_diagonal_through_a_polygon_is_blocked_though_it_crosses_no_edge() {
        let l = land(vec![vec![
            (0.0, 0.0),
            (100.0, 0.0),
            (100.0, 100.0),
            (0.0, 100.0),
        ]]);
        let g = LandDistances::new(&l, &Point2::new(500.0, 500.0)).expect("graph");
        assert!(!g.sees(&Point2::new(0.0, 0.0), &Point2::new(100.0, 100.0)));
        assert!(g.sees(&Point2::new(0.0, 0.0), &Point2::new(100.0, 0.0)));
    }
}
