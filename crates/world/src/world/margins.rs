//! The exact smallest margins of a track to every obstacle and ship, by branch and bound.

use super::*;

/// The smallest margins of a track against a world: per obstacle (distance to its circle minus
/// the clearance) and per ship (distance minus the sum of domains), exact per segment, with the
/// chord allowance already taken off.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Margins {
    /// Per obstacle: smallest distance to the circle (m), chord allowance subtracted.
    pub obstacle_distance_m: Vec<f64>,
    /// Per ship: smallest distance between the ships (m), chord allowance subtracted.
    pub ship_distance_m: Vec<f64>,
    /// Per polygon: smallest distance to its boundary (m), chord allowance subtracted;
    /// negative when the track enters it (minus a depth it reaches inside,
    /// [`crate::land::Land::signed_distance`]).
    pub polygon_distance_m: Vec<f64>,
}

impl World {
    /// The exact smallest distances of a track (samples with absolute times) to every obstacle's
    /// circle and every ship, per segment, chord allowance subtracted.
    ///
    /// Branch and bound, exact: the segments are grouped in pieces of 64 (`MARGIN_PIECE`) with their
    /// bounding box, time span and largest allowance; a piece whose lower bound (the box's
    /// distance, less the ship's travel over the span and the allowance) is not below the best
    /// distance found so far cannot hold a smaller one and is skipped. The result is the
    /// minimum over every segment, the same numbers as measuring each one.
    pub fn margins(&self, track: &[TrackPoint]) -> Margins {
        let segs = segments(track, 0.0);
        let pieces: Vec<Piece> = segs
            .chunks(MARGIN_PIECE)
            .map(|c| {
                let (mut lo, mut hi) = (c[0].0, c[0].0);
                let mut allow = 0.0f64;
                for (a, b, _, _, al) in c {
                    lo = Point2::new(lo.x.min(a.x).min(b.x), lo.y.min(a.y).min(b.y));
                    hi = Point2::new(hi.x.max(a.x).max(b.x), hi.y.max(a.y).max(b.y));
                    allow = allow.max(*al);
                }
                Piece {
                    lo,
                    hi,
                    t0: c[0].2,
                    t1: c[c.len() - 1].3,
                    allow,
                }
            })
            .collect();
        // The least exact value over the pieces, skipping those whose bound cannot beat it;
        // the piece of the least bound first, so that the bound prunes from the start.
        let least = |bound: &dyn Fn(&Piece) -> f64, exact: &dyn Fn(&Segment) -> f64| {
            let first = (0..pieces.len())
                .min_by(|&i, &j| bound(&pieces[i]).total_cmp(&bound(&pieces[j])))
                .unwrap_or(0);
            let mut best = f64::INFINITY;
            let scan = |i: usize, best: &mut f64| {
                if bound(&pieces[i]) < *best {
                    let lo = i * MARGIN_PIECE;
                    let hi = (lo + MARGIN_PIECE).min(segs.len());
                    for seg in &segs[lo..hi] {
                        *best = best.min(exact(seg));
                    }
                }
            };
            if !pieces.is_empty() {
                scan(first, &mut best);
                for i in 0..pieces.len() {
                    if i != first {
                        scan(i, &mut best);
                    }
                }
            }
            best
        };
        let ob = self
            .discs
            .iter()
            .map(|d| {
                least(
                    &|p: &Piece| p.box_distance(&d.center) - d.radius_m - p.allow,
                    &|(pa, pb, _, _, allow): &Segment| {
                        segment_point_distance(pa, pb, &d.center).0 - d.radius_m - allow
                    },
                )
            })
            .collect();
        let sh = self
            .ships
            .iter()
            .map(|s| {
                least(
                    &|p: &Piece| {
                        let mid = s.position_at(0.5 * (p.t0 + p.t1));
                        p.box_distance(&mid) - s.speed_mps * 0.5 * (p.t1 - p.t0) - p.allow
                    },
                    &|(pa, pb, ta, tb, allow): &Segment| {
                        closest_approach(pa, pb, *ta, *tb, &s.start, &s.velocity).0 - allow
                    },
                )
            })
            .collect();
        let pg = (0..self.land.len())
            .map(|k| self.polygon_margin(k, track, &segs))
            .collect();
        Margins {
            obstacle_distance_m: ob,
            ship_distance_m: sh,
            polygon_distance_m: pg,
        }
    }
}

impl World {
    /// Polygon `k`'s margin of [`World::margins`]: the least distance to its edges less each
    /// segment's allowance, found through the edge grid with the reach shrinking to the best
    /// so far (from the first point's distance on); where the track enters it, the signed
    /// distance (negative).
    fn polygon_margin(&self, k: usize, track: &[TrackPoint], segs: &[Segment]) -> f64 {
        let points: Vec<Point2<f64>> = track.iter().map(TrackPoint::point).collect();
        let allow: Vec<f64> = segs.iter().map(|s| s.4).collect();
        self.land.polyline_margin(k, &points, &allow)
    }
}

/// Segments per piece in [`World::margins`]' branch and bound.
const MARGIN_PIECE: usize = 64;

/// A run of segments: its bounding box, time span and largest chord allowance.
struct Piece {
    lo: Point2<f64>,
    hi: Point2<f64>,
    t0: f64,
    t1: f64,
    allow: f64,
}

impl Piece {
    /// Distance from `p` to the box (0 inside): no segment of the piece is nearer.
    fn box_distance(&self, p: &Point2<f64>) -> f64 {
        let dx = (self.lo.x - p.x).max(p.x - self.hi.x).max(0.0);
        let dy = (self.lo.y - p.y).max(p.y - self.hi.y).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }
}
