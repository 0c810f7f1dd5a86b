//! Polygon keep-outs ("land": islands, coastlines, harbour walls, shoals) and their exact
//! distances: every ring's edges in a uniform grid, the distance of a segment to the nearest
//! edge, whether a point lies inside.
//!
//! A polygon is an outer ring and any number of holes; a point is inside when a ray from it
//! crosses the polygon's rings an odd number of times (the even-odd rule, so a hole is water
//! whatever the rings' orientation). A track keeps clear of a polygon by `keep` when its first
//! point is outside and every segment keeps `keep` from every edge: a segment that crossed into
//! the polygon would cross an edge (distance 0), and one that stays off every edge stays on the
//! side where it began.
//!
//! The edges sit in the crate's dense uniform grid (`crate::grid`), as the discs do: a coastline of
//! tens of thousands of short edges, each in the buckets its box touches, and a query touches
//! the buckets of its own box only. A grid rather than an R-tree (`rstar`): the queries are
//! pieces of track of about one bucket, the edges of a chart are short beside it, and the grid
//! answers the point-inside question too, by walking one row of buckets (each crossing counted
//! in the one bucket that holds its crossing point, so an edge in several buckets counts once).

use nalgebra::Point2;

use crate::geometry::segment_point_distance;
use crate::grid::BoxGrid;

pub(crate) mod graph;

/// What the land's tests and the bounds' share.
#[cfg(test)]
pub(crate) mod tests_support {
    use super::Land;
    use nalgebra::Point2;

    /// One polygon of `rings` ((x, y) pairs, the outer first) in buckets of 100 m.
    pub(crate) fn land(rings: Vec<Vec<(f64, f64)>>) -> Land {
        let rings: Vec<Vec<Point2<f64>>> = rings
            .into_iter()
            .map(|r| r.into_iter().map(|(x, y)| Point2::new(x, y)).collect())
            .collect();
        Land::new(&[rings], 100.0)
    }
}
pub use graph::{sees, LandDistances, LAND_GRAPH_MAX_VERTICES};

/// Most buckets the edge grid may have; a chart spread wider gets larger buckets.
const MAX_LAND_BUCKETS: usize = 1 << 20;

/// A bucket is at most this many median edge lengths wide.
const EDGES_PER_BUCKET: f64 = 8.0;

/// Nor narrower than this (m): a chart of metre-long edges does not need centimetre buckets.
const MIN_BUCKET_M: f64 = 20.0;

/// Twice the signed area of the triangle a, b, c (> 0 when counter-clockwise).
fn cross(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// True when the closed segments a–b and c–d share a point (exact orientation tests; touching
/// and collinear overlap count).
pub fn segments_intersect(
    a: &Point2<f64>,
    b: &Point2<f64>,
    c: &Point2<f64>,
    d: &Point2<f64>,
) -> bool {
    let (d1, d2) = (cross(c, d, a), cross(c, d, b));
    let (d3, d4) = (cross(a, b, c), cross(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: &Point2<f64>, q: &Point2<f64>, r: &Point2<f64>, o: f64| {
        o == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4)
}

/// The distance between the closed segments a–b and c–d (m): 0 when they meet, else the least
/// of the four end-to-segment distances (the nearest points of two disjoint segments include an
/// end of one).
pub fn segment_segment_distance(
    a: &Point2<f64>,
    b: &Point2<f64>,
    c: &Point2<f64>,
    d: &Point2<f64>,
) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    segment_point_distance(a, b, c)
        .0
        .min(segment_point_distance(a, b, d).0)
        .min(segment_point_distance(c, d, a).0)
        .min(segment_point_distance(c, d, b).0)
}

/// One edge of a ring: its ends and the polygon it bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// One end (m).
    pub a: Point2<f64>,
    /// The other end (m).
    pub b: Point2<f64>,
    /// The index of its polygon.
    pub polygon: usize,
}

/// The polygons of a world with their edges indexed.
#[derive(Debug, Clone, Default)]
pub struct Land {
    /// Every edge of every ring.
    edges: Vec<Edge>,
    /// Each polygon's rings (outer first), closed implicitly (last vertex to first).
    rings: Vec<Vec<Vec<Point2<f64>>>>,
    /// Each polygon's bounding box.
    boxes: Vec<(Point2<f64>, Point2<f64>)>,
    /// The edges' boxes in the crate's uniform grid.
    grid: BoxGrid,
}

impl Land {
    /// The land of `polygons`, each a list of rings (the outer ring first, then holes; each at
    /// least three vertices, not repeating the first at the end), indexed in buckets of about
    /// `bucket_m`.
    pub fn new(polygons: &[Vec<Vec<Point2<f64>>>], bucket_m: f64) -> Land {
        let mut edges = Vec::new();
        let mut boxes = Vec::with_capacity(polygons.len());
        for (k, rings) in polygons.iter().enumerate() {
            let (mut lo, mut hi) = (
                Point2::new(f64::INFINITY, f64::INFINITY),
                Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
            );
            for ring in rings {
                for (i, a) in ring.iter().enumerate() {
                    let b = ring[(i + 1) % ring.len()];
                    edges.push(Edge {
                        a: *a,
                        b,
                        polygon: k,
                    });
                    lo = Point2::new(lo.x.min(a.x), lo.y.min(a.y));
                    hi = Point2::new(hi.x.max(a.x), hi.y.max(a.y));
                }
            }
            boxes.push((lo, hi));
        }
        // Buckets of at most `bucket_m`, and no larger than EDGES_PER_BUCKET edges of the
        // median length side by side: a coastline of short edges gets small buckets, so a
        // piece of track meets a handful of edges, not hundreds.
        let mut lengths: Vec<f64> = edges.iter().map(|e| (e.b - e.a).norm()).collect();
        let median = if lengths.is_empty() {
            f64::INFINITY
        } else {
            let mid = lengths.len() / 2;
            *lengths.select_nth_unstable_by(mid, f64::total_cmp).1
        };
        let requested = if bucket_m.is_finite() && bucket_m > 0.0 {
            bucket_m
        } else {
            1000.0
        };
        let edge_boxes: Vec<_> = edges
            .iter()
            .map(|e| {
                (
                    Point2::new(e.a.x.min(e.b.x), e.a.y.min(e.b.y)),
                    Point2::new(e.a.x.max(e.b.x), e.a.y.max(e.b.y)),
                )
            })
            .collect();
        let bucket = requested.min((EDGES_PER_BUCKET * median).max(MIN_BUCKET_M));
        Land {
            grid: BoxGrid::new(&edge_boxes, bucket, MAX_LAND_BUCKETS),
            edges,
            rings: polygons.to_vec(),
            boxes,
        }
    }

    /// No polygon.
    pub fn is_empty(&self) -> bool {
        self.rings.is_empty()
    }

    /// The number of polygons.
    pub fn len(&self) -> usize {
        self.rings.len()
    }

    /// Every edge.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Polygon `k`'s rings (outer first).
    pub fn rings(&self, k: usize) -> &[Vec<Point2<f64>>] {
        &self.rings[k]
    }

    /// Polygon `k`'s bounding box.
    pub fn bounding_box(&self, k: usize) -> (Point2<f64>, Point2<f64>) {
        self.boxes[k]
    }

    /// Calls `f` on every edge that may come within `pad_m` of the box `lo`–`hi` (an edge may
    /// come more than once) until `f` returns false; false then, true otherwise.
    pub fn all_edges_near(
        &self,
        lo: &Point2<f64>,
        hi: &Point2<f64>,
        pad_m: f64,
        mut f: impl FnMut(&Edge) -> bool,
    ) -> bool {
        self.all_edge_ids_near(lo, hi, pad_m, |k| f(&self.edges[k]))
    }

    /// [`Land::all_edges_near`] by the edges' indices in [`Land::edges`].
    pub fn all_edge_ids_near(
        &self,
        lo: &Point2<f64>,
        hi: &Point2<f64>,
        pad_m: f64,
        f: impl FnMut(usize) -> bool,
    ) -> bool {
        self.grid.all_near(lo, hi, pad_m, f)
    }

    /// The polygon `p` lies inside (strictly or on its boundary's crossing rule; the first by
    /// index), if any: the crossings of the ray from `p` to the east with every ring, counted per
    /// polygon, odd inside.
    pub fn inside(&self, p: &Point2<f64>) -> Option<usize> {
        if self.grid.is_empty() {
            return None;
        }
        let candidates: Vec<usize> = (0..self.rings.len())
            .filter(|&k| {
                let (lo, hi) = self.boxes[k];
                p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y
            })
            .collect();
        if candidates.is_empty() {
            return None;
        }
        let mut parity = vec![false; self.rings.len()];
        let j = self.grid.row(p.y);
        for i in self.grid.column(p.x)..self.grid.columns() {
            for &k in self.grid.bucket(i, j) {
                let e = &self.edges[k as usize];
                // Half-open in y, so a ray through a vertex counts one of its two edges.
                if (e.a.y > p.y) == (e.b.y > p.y) {
                    continue;
                }
                // Clamped to the edge's own span, so rounding cannot put the crossing in a
                // bucket the edge is not listed in.
                let x = (e.a.x + (p.y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y))
                    .clamp(e.a.x.min(e.b.x), e.a.x.max(e.b.x));
                // Counted in the one bucket that holds the crossing point.
                if x > p.x && self.grid.column(x) == i {
                    parity[e.polygon] ^= true;
                }
            }
        }
        candidates.into_iter().find(|&k| parity[k])
    }

    /// The distance from `p` to polygon `k`'s boundary (m), over all its edges.
    pub fn boundary_distance(&self, k: usize, p: &Point2<f64>) -> f64 {
        self.edges
            .iter()
            .filter(|e| e.polygon == k)
            .map(|e| segment_point_distance(&e.a, &e.b, p).0)
            .fold(f64::INFINITY, f64::min)
    }

    /// The least distance from the segment a–b to the edges within `reach_m` of it (m; +∞ when
    /// none is), with the polygon of the nearest, and whether some edge crosses or touches it.
    pub fn segment_distance(
        &self,
        a: &Point2<f64>,
        b: &Point2<f64>,
        reach_m: f64,
    ) -> (f64, Option<usize>) {
        let lo = Point2::new(a.x.min(b.x), a.y.min(b.y));
        let hi = Point2::new(a.x.max(b.x), a.y.max(b.y));
        let mut best = (f64::INFINITY, None);
        self.all_edges_near(&lo, &hi, reach_m, |e| {
            let d = segment_segment_distance(a, b, &e.a, &e.b);
            if d < best.0 {
                best = (d, Some(e.polygon));
            }
            true
        });
        best
    }

    /// The signed least distance of the polyline `points` from polygon `k` (m): the least
    /// distance to its edges when the polyline stays outside it, else minus a depth the polyline
    /// reaches inside it (the deepest of its inside vertices and of the midpoints of its inside
    /// stretches between two crossings: a lower bound on the true depth, never 0 for a
    /// polyline that truly enters).
    pub fn signed_distance(&self, k: usize, points: &[Point2<f64>]) -> f64 {
        let edges: Vec<&Edge> = self.edges.iter().filter(|e| e.polygon == k).collect();
        let mut least = f64::INFINITY;
        let mut entered = false;
        let mut depth = 0.0f64;
        let inside_k = |p: &Point2<f64>| self.inside_polygon(k, p);
        for (i, p) in points.iter().enumerate() {
            if inside_k(p) {
                entered = true;
                depth = depth.max(self.boundary_distance(k, p));
            }
            let Some(q) = points.get(i + 1) else {
                if points.len() == 1 {
                    least = edges
                        .iter()
                        .map(|e| segment_point_distance(&e.a, &e.b, p).0)
                        .fold(least, f64::min);
                }
                break;
            };
            // The crossings of this segment with the polygon's edges, as fractions along it.
            let mut cuts = Vec::new();
            for e in &edges {
                least = least.min(segment_segment_distance(p, q, &e.a, &e.b));
                let (d1, d2) = (cross(&e.a, &e.b, p), cross(&e.a, &e.b, q));
                if segments_intersect(p, q, &e.a, &e.b) && d1 != d2 {
                    cuts.push(d1 / (d1 - d2));
                }
            }
            if !cuts.is_empty() {
                entered = true;
                cuts.push(0.0);
                cuts.push(1.0);
                cuts.sort_by(f64::total_cmp);
                for w in cuts.windows(2) {
                    let m = p + (q - p) * (0.5 * (w[0] + w[1]));
                    if inside_k(&m) {
                        depth = depth.max(self.boundary_distance(k, &m));
                    }
                }
            }
        }
        if entered {
            -depth
        } else {
            least
        }
    }

    /// The least distance of the polyline `points` from polygon `k`'s edges (m), less each
    /// segment's allowance `allow[i]` (missing ones 0), exact per segment: the reach of the edge
    /// grid shrinks to the best found so far, starting from the first point's distance; where
    /// the polyline enters the polygon (its first point inside, or a segment meeting an edge)
    /// the signed distance ([`Land::signed_distance`], negative). +∞ for no points.
    pub fn polyline_margin(&self, k: usize, points: &[Point2<f64>], allow: &[f64]) -> f64 {
        let Some(first) = points.first() else {
            return f64::INFINITY;
        };
        let bbox = |a: &Point2<f64>, b: &Point2<f64>| {
            (
                Point2::new(a.x.min(b.x), a.y.min(b.y)),
                Point2::new(a.x.max(b.x), a.y.max(b.y)),
            )
        };
        let mut entered = self.inside_polygon(k, first);
        for w in points.windows(2) {
            if entered {
                break;
            }
            let (lo, hi) = bbox(&w[0], &w[1]);
            self.all_edges_near(&lo, &hi, 0.0, |e| {
                entered = e.polygon == k && segments_intersect(&w[0], &w[1], &e.a, &e.b);
                !entered
            });
        }
        if entered {
            return self.signed_distance(k, points);
        }
        let mut best = self.boundary_distance(k, first);
        for (i, w) in points.windows(2).enumerate() {
            let al = allow.get(i).copied().unwrap_or(0.0);
            let (lo, hi) = bbox(&w[0], &w[1]);
            self.all_edges_near(&lo, &hi, best + al, |e| {
                if e.polygon == k {
                    best = best.min(segment_segment_distance(&w[0], &w[1], &e.a, &e.b) - al);
                }
                true
            });
        }
        best
    }

    /// Whether `p` lies inside polygon `k` (even-odd over its rings, all its edges: for
    /// measurements, not the checks).
    pub fn inside_polygon(&self, k: usize, p: &Point2<f64>) -> bool {
        let mut odd = false;
        for ring in &self.rings[k] {
            for (i, a) in ring.iter().enumerate() {
                let b = &ring[(i + 1) % ring.len()];
                if (a.y > p.y) != (b.y > p.y) {
                    let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                    if x > p.x {
                        odd = !odd;
                    }
                }
            }
        }
        odd
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64) -> Point2<f64> {
        Point2::new(x, y)
    }

    fn square(x0: f64, y0: f64, side: f64) -> Vec<Point2<f64>> {
        vec![
            pt(x0, y0),
            pt(x0 + side, y0),
            pt(x0 + side, y0 + side),
            pt(x0, y0 + side),
        ]
    }

    #[test]
    fn segment_distances_by_hand() {
        let check = |a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64), want: f64| {
            let got = segment_segment_distance(
                &pt(a.0, a.1),
                &pt(b.0, b.1),
                &pt(c.0, c.1),
                &pt(d.0, d.1),
            );
            assert!(
                (got - want).abs() < 1e-12,
                "{a:?}-{b:?} to {c:?}-{d:?}: {got} ≠ {want}"
            );
        };
        // Crossing, touching at an end, T-junction: 0.
        check((0.0, 0.0), (2.0, 2.0), (0.0, 2.0), (2.0, 0.0), 0.0);
        check((0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (1.0, 5.0), 0.0);
        check((0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 5.0), 0.0);
        // Parallel, 3 apart: 3. Collinear, a gap of 2: 2.
        check((0.0, 0.0), (4.0, 0.0), (1.0, 3.0), (3.0, 3.0), 3.0);
        check((0.0, 0.0), (1.0, 0.0), (3.0, 0.0), (5.0, 0.0), 2.0);
        // Skew: the end (3, 4) is 5 from the origin, the nearest point of the other.
        check((-1.0, 0.0), (0.0, 0.0), (3.0, 4.0), (3.0, 10.0), 5.0);
        // An end over the other's middle: 1.
        check((0.0, 1.0), (0.0, 5.0), (-3.0, 0.0), (3.0, 0.0), 1.0);
    }

    #[test]
    fn inside_follows_the_even_odd_rule_with_holes_and_many_buckets() {
        // A 1000 m square with a 400 m hole, and a small square beside, in 37 m buckets.
        let island = vec![square(0.0, 0.0, 1000.0), square(300.0, 300.0, 400.0)];
        let rock = vec![square(2000.0, 0.0, 50.0)];
        let land = Land::new(&[island, rock], 37.0);
        let check = |x: f64, y: f64, want: Option<usize>| {
            assert_eq!(land.inside(&pt(x, y)), want, "({x}, {y})");
        };
        check(100.0, 100.0, Some(0));
        check(500.0, 500.0, None); // in the hole
        check(850.0, 500.0, Some(0));
        check(-1.0, 500.0, None);
        check(1500.0, 20.0, None);
        check(2025.0, 25.0, Some(1));
        // On a bucket border and level with vertices: the half-open rule counts once.
        check(100.0, 300.0, Some(0));
        check(111.0, 37.0 * 5.0, Some(0));
    }

    #[test]
    fn segment_distance_finds_the_nearest_edge_through_the_grid() {
        let land = Land::new(&[vec![square(0.0, 0.0, 1000.0)]], 50.0);
        let (d, k) = land.segment_distance(&pt(-300.0, 500.0), &pt(-100.0, 500.0), 150.0);
        assert!((d - 100.0).abs() < 1e-12 && k == Some(0));
        // Beyond the reach: none.
        let (d, k) = land.segment_distance(&pt(-300.0, 500.0), &pt(-200.0, 500.0), 150.0);
        assert!(d.is_infinite() && k.is_none());
        // Through the island: 0.
        let (d, _) = land.segment_distance(&pt(-10.0, 500.0), &pt(1010.0, 500.0), 1.0);
        assert_eq!(d, 0.0);
    }

    #[test]
    fn signed_distance_is_negative_exactly_when_the_track_enters() {
        let land = Land::new(&[vec![square(0.0, 0.0, 1000.0)]], 100.0);
        // Past the west side 20 m off: +20.
        let d = land.signed_distance(0, &[pt(-20.0, -500.0), pt(-20.0, 1500.0)]);
        assert!((d - 20.0).abs() < 1e-12, "{d}");
        // Straight through, both ends outside: the middle of the inside stretch, 500 m deep.
        let d = land.signed_distance(0, &[pt(-100.0, 500.0), pt(1100.0, 500.0)]);
        assert!((d + 500.0).abs() < 1e-9, "{d}");
        // A corner clipped: inside by the depth of the stretch's middle.
        let d = land.signed_distance(0, &[pt(-10.0, 20.0), pt(20.0, -10.0)]);
        assert!(d < 0.0, "{d}");
    }
}
