//! The shortest way to a goal round polygon keep-outs: a visibility graph on the polygons'
//! vertices, distances to the goal by Dijkstra, and the lower bound from any point through the
//! vertices it sees.
//!
//! A shortest path in the plane that keeps out of open polygons is a polyline that bends only at
//! their vertices (a taut string), so the shortest path from p is the least, over the vertices
//! v that p sees (and the goal, if p sees it), of |p v| + d(v), with d the graph's distance.
//!
//! Lower bound, not exact: the polygons are taken as they are, not grown by the clearance (a
//! path that keeps the clearance keeps out of them too, so it is no shorter), and "sees" is
//! lenient: a segment is blocked only when it properly crosses an edge (its ends on strictly
//! opposite sides, and the edge's ends on opposite sides of it) or its midpoint lies inside a
//! polygon, off its boundary — both prove it enters the polygon's interior; a segment along an
//! edge is clear. A segment called clear that is not can only
//! shorten the graph's paths, so the value stays a lower bound.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use nalgebra::Point2;

use crate::land::Land;

/// Most vertices for which the graph is built: n² visibility tests, each against the edges of
/// the polygons whose boxes the segment's box meets (some milliseconds at 300 vertices of a
/// field of islands); a coastline of thousands of vertices is left to the other bounds.
pub const LAND_GRAPH_MAX_VERTICES: usize = 300;

/// A midpoint nearer a polygon's boundary than this (m) is taken as on it, not inside: far
/// below any clearance, far above the rounding of a point on an edge.
const BOUNDARY_TOLERANCE_M: f64 = 1e-6;

fn cross(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> f64 {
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

/// Whether the segment a–b is clear of `land`'s interiors, leniently: blocked only when it
/// properly crosses an edge or its midpoint lies strictly inside a polygon (see the module).
pub fn sees(land: &Land, a: &Point2<f64>, b: &Point2<f64>) -> bool {
    let lo = Point2::new(a.x.min(b.x), a.y.min(b.y));
    let hi = Point2::new(a.x.max(b.x), a.y.max(b.y));
    for k in 0..land.len() {
        let (plo, phi) = land.bounding_box(k);
        if phi.x < lo.x || phi.y < lo.y || plo.x > hi.x || plo.y > hi.y {
            continue;
        }
        for ring in land.rings(k) {
            for (i, c) in ring.iter().enumerate() {
                let d = &ring[(i + 1) % ring.len()];
                if crosses_properly(a, b, c, d) {
                    return false;
                }
            }
        }
        // Strictly inside: a midpoint on the boundary (a segment along an edge) is not.
        let m = nalgebra::center(a, b);
        if land.inside_polygon(k, &m) && land.boundary_distance(k, &m) > BOUNDARY_TOLERANCE_M {
            return false;
        }
    }
    true
}

/// The shortest way from `start` to `goal` that keeps out of the `discs` and keeps `clearance_m`
/// from the land, bounded from below (m): the exact tangent graph of the discs and of a circle of
/// radius `clearance_m` round every convex vertex of the land (every point within the clearance
/// of a vertex is forbidden, as every disc is), its segments refused where they enter a polygon
/// (leniently, [`sees`]). A taut path round the polygons grown by the clearance bends only on
/// those circles, so the graph holds it or one shorter: a lower bound, as tight as the discs'
/// alone where there is no land. `None` when the start or the goal lies inside a circle, the way
/// is walled off, or the land has more than [`LAND_GRAPH_MAX_VERTICES`] convex vertices (the
/// graph is O(n³)).
pub fn grown_shortest_path(
    land: &Land,
    clearance_m: f64,
    discs: &[crate::sight::Circle],
    start: &Point2<f64>,
    goal: &Point2<f64>,
) -> Option<f64> {
    let mut circles = discs.to_vec();
    if clearance_m > 0.0 {
        for k in 0..land.len() {
            for (r, ring) in land.rings(k).iter().enumerate() {
                // The ring's orientation (twice its signed area): a convex corner of the land
                // turns with the outer ring and against a hole.
                let area2: f64 = (0..ring.len())
                    .map(|i| {
                        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                        a.x * b.y - b.x * a.y
                    })
                    .sum();
                let sense = if r == 0 {
                    area2.signum()
                } else {
                    -area2.signum()
                };
                for i in 0..ring.len() {
                    let prev = ring[(i + ring.len() - 1) % ring.len()];
                    let next = ring[(i + 1) % ring.len()];
                    if cross(&prev, &ring[i], &next) * sense > 0.0 {
                        circles.push(crate::sight::Circle {
                            center: ring[i],
                            radius_m: clearance_m,
                        });
                    }
                }
            }
        }
    }
    if circles.len() - discs.len() > LAND_GRAPH_MAX_VERTICES {
        return None;
    }
    let blocked = |a: &Point2<f64>, b: &Point2<f64>| !sees(land, a, b);
    crate::tangents::shortest_path_among_circles_blocked(start, goal, &circles, Some(&blocked))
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

    fn land(rings: Vec<Vec<(f64, f64)>>) -> Land {
        let rings: Vec<Vec<Point2<f64>>> = rings
            .into_iter()
            .map(|r| r.into_iter().map(|(x, y)| Point2::new(x, y)).collect())
            .collect();
        Land::new(&[rings], 100.0)
    }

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
    fn grown_round_a_square_by_hand() {
        // The same square grown by 100 m, the way round its east side: from the start a
        // tangent to the circle round (1000, 1000) (centre √2·1000 m away, tangent length
        // √(d² − c²)) heading 45° + asin(c/d) east of north, an arc on that circle turning left
        // onto north (the same angle), 2000 m up the side 100 m off it, and the mirror image
        // to the goal.
        let l = land(vec![vec![
            (-1000.0, 1000.0),
            (1000.0, 1000.0),
            (1000.0, 3000.0),
            (-1000.0, 3000.0),
        ]]);
        let c = 100.0;
        let start = Point2::new(0.0, 0.0);
        let goal = Point2::new(0.0, 4000.0);
        let got = grown_shortest_path(&l, c, &[], &start, &goal).expect("a way");
        let d = 2f64.sqrt() * 1000.0;
        let tangent = (d * d - c * c).sqrt();
        let turn = std::f64::consts::FRAC_PI_4 + (c / d).asin();
        let want = 2.0 * (tangent + c * turn) + 2000.0;
        assert!((got - want).abs() < 1e-6, "{got} ≠ {want}");
        // Longer than the way round the square as it is.
        let plain = LandDistances::new(&l, &goal)
            .expect("graph")
            .lower_bound_m(&start);
        assert!(got > plain);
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
