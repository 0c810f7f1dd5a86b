//! The world a plan is made in, built from a [`Scenario`] with no I/O: keep-out discs, the moving
//! ships as straight lines in time, the destination, the own domain and the clearance, and the
//! exact safety checks every planner and the audit share.
//!
//! Exactness: a track is a polyline in time (samples `(t, x, y, heading, rudder)`). Between two
//! samples the own ship is taken to move linearly in time; a moving ship moves linearly too, so
//! their distance on each segment is the square root of a quadratic in t whose minimum is found
//! in closed form ([`closest_approach`]). Obstacles are measured by the point-to-segment distance
//! ([`segment_point_distance`]). No verdict rests on a sampled minimum. The real track bulges
//! off its chord between two samples by at most the sagitta of the arc through them, which
//! [`chord_allowance_m`] computes from the heading change and adds to every required distance,
//! so a "clear" answer holds for the curved track too.
//!
//! A uniform grid over the obstacle discs (bucket = the cell radius R) keeps crowded water cheap:
//! a piece of track is measured only against the discs whose buckets its bounding box touches.
//! A uniform grid rather than an R-tree (`rstar`): the discs of one scenario are of one scale and
//! a query box is about one bucket, so a grid answers in O(1) with no dependency.

use cgtc_mmg::frame::{deg_to_rad, heading_unit};
use nalgebra::{Point2, Vector2};

use crate::scenario::Scenario;

/// Position error of linear-in-time interpolation between two track samples along the track (m):
/// the ship's speed changes by at most ≈ 0.05 m/s² in a turn, and `a·Δt²/8` for the 2 s sample
/// spacing of a 61-sample cell is 0.025 m; twice that, so the bound holds with room.
pub const SAMPLE_ALONG_TRACK_ALLOWANCE_M: f64 = 0.05;

/// Length of a track's polyline (m).
pub fn track_length_m(track: &[[f64; 5]]) -> f64 {
    track
        .windows(2)
        .map(|w| ((w[1][1] - w[0][1]).powi(2) + (w[1][2] - w[0][2]).powi(2)).sqrt())
        .sum()
}

/// A piece of track between two samples: start, end, their absolute times (s), chord allowance (m).
type Segment = (Point2<f64>, Point2<f64>, f64, f64, f64);

/// The segments of a track laid from `t0_s`, each with its chord allowance; a track of one
/// sample is one point (no allowance: nothing is interpolated).
fn segments(track: &[[f64; 5]], t0_s: f64) -> Vec<Segment> {
    match track {
        [] => Vec::new(),
        [p] => {
            let q = Point2::new(p[1], p[2]);
            vec![(q, q, t0_s + p[0], t0_s + p[0], 0.0)]
        }
        _ => track
            .windows(2)
            .map(|w| {
                let (a, b) = (Point2::new(w[0][1], w[0][2]), Point2::new(w[1][1], w[1][2]));
                let allow = chord_allowance_m((b - a).norm(), w[1][3] - w[0][3]);
                (a, b, t0_s + w[0][0], t0_s + w[1][0], allow)
            })
            .collect(),
    }
}

/// A keep-out disc (a static obstacle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Centre (m, east/north).
    pub center: Point2<f64>,
    /// Radius of the obstacle itself (m); the clearance is added by the checks.
    pub radius_m: f64,
}

/// A moving ship on a constant course and speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Position at t = 0 (m).
    pub start: Point2<f64>,
    /// Velocity (m/s, east/north).
    pub velocity: Vector2<f64>,
    /// Course (deg, clockwise from north).
    pub course_deg: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Its domain radius (m).
    pub domain_radius_m: f64,
}

impl From<&crate::scenario::MovingShip> for Target {
    fn from(s: &crate::scenario::MovingShip) -> Target {
        Target {
            start: Point2::new(s.x_east_m, s.y_north_m),
            velocity: heading_unit(deg_to_rad(s.course_deg)) * s.speed_mps,
            course_deg: s.course_deg,
            speed_mps: s.speed_mps,
            domain_radius_m: s.domain_radius_m,
        }
    }
}

impl Target {
    /// Where the ship is at `t_s`.
    pub fn position_at(&self, t_s: f64) -> Point2<f64> {
        self.start + self.velocity * t_s
    }
}

/// The world of one scenario.
#[derive(Debug, Clone)]
pub struct World {
    discs: Vec<Disc>,
    ships: Vec<Target>,
    destination: Point2<f64>,
    arrival_tolerance_m: f64,
    own_domain_m: f64,
    clearance_m: f64,
    index: DiscIndex,
}

/// Segments per piece in the ship test of [`World::track_is_clear_with`]: a piece's bounding
/// circle is tried before its segments (a cell of 60 segments makes 8 pieces).
const SHIP_CHUNK: usize = 8;

/// Most buckets the dense obstacle grid may have; a field spread wider gets larger buckets.
const MAX_INDEX_BUCKETS: usize = 1 << 20;

/// A dense uniform grid over the clearance-grown discs: each bucket lists the discs that may
/// reach it (compressed rows: `starts[b]..starts[b + 1]` in `items`).
#[derive(Debug, Clone)]
struct DiscIndex {
    origin: Point2<f64>,
    bucket_m: f64,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl DiscIndex {
    fn new(discs: &[Disc], clearance_m: f64, bucket_m: f64) -> DiscIndex {
        let grown = |d: &Disc| d.radius_m + clearance_m;
        let (mut lo, mut hi) = (
            Point2::new(f64::INFINITY, f64::INFINITY),
            Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for d in discs {
            let r = grown(d);
            lo = Point2::new(lo.x.min(d.center.x - r), lo.y.min(d.center.y - r));
            hi = Point2::new(hi.x.max(d.center.x + r), hi.y.max(d.center.y + r));
        }
        if discs.is_empty() {
            return DiscIndex {
                origin: Point2::origin(),
                bucket_m,
                nx: 0,
                ny: 0,
                starts: vec![0],
                items: Vec::new(),
            };
        }
        let mut bucket_m = bucket_m;
        // Coordinates are bounded by validation (±1e7 m), so the counts are finite.
        let dims = |b: f64| {
            (
                ((hi.x - lo.x) / b).floor() as usize + 1,
                ((hi.y - lo.y) / b).floor() as usize + 1,
            )
        };
        while dims(bucket_m).0.saturating_mul(dims(bucket_m).1) > MAX_INDEX_BUCKETS {
            bucket_m *= 2.0;
        }
        let (nx, ny) = dims(bucket_m);
        let mut index = DiscIndex {
            origin: lo,
            bucket_m,
            nx,
            ny,
            starts: Vec::new(),
            items: Vec::new(),
        };
        let ranges: Vec<_> = discs
            .iter()
            .map(|d| {
                let r = Vector2::new(grown(d), grown(d));
                index.range(&(d.center - r), &(d.center + r))
            })
            .collect();
        let mut counts = vec![0u32; nx * ny + 1];
        for &(i0, i1, j0, j1) in &ranges {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    counts[j * nx + i + 1] += 1;
                }
            }
        }
        for b in 1..counts.len() {
            counts[b] += counts[b - 1];
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; counts[nx * ny] as usize];
        for (k, &(i0, i1, j0, j1)) in ranges.iter().enumerate() {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let b = j * nx + i;
                    items[fill[b] as usize] = k as u32;
                    fill[b] += 1;
                }
            }
        }
        index.starts = counts;
        index.items = items;
        index
    }

    /// The buckets (i0, i1, j0, j1) a box touches, clamped to the grid.
    fn range(&self, lo: &Point2<f64>, hi: &Point2<f64>) -> (usize, usize, usize, usize) {
        let c = |v: f64, n: usize| (v / self.bucket_m).floor().clamp(0.0, (n - 1) as f64) as usize;
        (
            c(lo.x - self.origin.x, self.nx),
            c(hi.x - self.origin.x, self.nx),
            c(lo.y - self.origin.y, self.ny),
            c(hi.y - self.origin.y, self.ny),
        )
    }

    /// Calls `f` on every disc that may reach the box `lo`–`hi` grown by `pad_m` (a disc may
    /// come more than once) until `f` returns false; false then, true otherwise.
    fn all_near(
        &self,
        lo: &Point2<f64>,
        hi: &Point2<f64>,
        pad_m: f64,
        mut f: impl FnMut(usize) -> bool,
    ) -> bool {
        if self.nx == 0 {
            return true;
        }
        let pad = Vector2::new(pad_m, pad_m);
        let (lo, hi) = (lo - pad, hi + pad);
        let ext = Point2::new(
            self.origin.x + self.nx as f64 * self.bucket_m,
            self.origin.y + self.ny as f64 * self.bucket_m,
        );
        if hi.x < self.origin.x || hi.y < self.origin.y || lo.x > ext.x || lo.y > ext.y {
            return true;
        }
        let (i0, i1, j0, j1) = self.range(&lo, &hi);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let b = j * self.nx + i;
                for &k in &self.items[self.starts[b] as usize..self.starts[b + 1] as usize] {
                    if !f(k as usize) {
                        return false;
                    }
                }
            }
        }
        true
    }
}

/// Distance from `p` to the segment a–b and the fraction along it of the closest point.
pub fn segment_point_distance(a: &Point2<f64>, b: &Point2<f64>, p: &Point2<f64>) -> (f64, f64) {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let f = if l2 > 0.0 {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((a + ab * f - p).norm(), f)
}

/// Closest approach on `[t0, t1]` of an own ship moving linearly from `a0` (at `t0`) to `a1` (at
/// `t1`) and a target at `b(t) = b_start + vb·t`: (minimum distance, time of it). The relative
/// position is linear in t, so its squared length is a quadratic whose minimum is solved exactly.
pub fn closest_approach(
    a0: &Point2<f64>,
    a1: &Point2<f64>,
    t0: f64,
    t1: f64,
    b_start: &Point2<f64>,
    vb: &Vector2<f64>,
) -> (f64, f64) {
    let dt = t1 - t0;
    let r0 = a0 - (b_start + vb * t0);
    let w = if dt > 0.0 {
        (a1 - a0) / dt - vb
    } else {
        Vector2::zeros()
    };
    let w2 = w.norm_squared();
    let tau = if w2 > 0.0 {
        (-r0.dot(&w) / w2).clamp(0.0, dt.max(0.0))
    } else {
        0.0
    };
    ((r0 + w * tau).norm(), t0 + tau)
}

/// How far the curved track between two samples can lie off the straight segment joining them
/// (m): the sagitta `c/2 · tan(Δψ/4)` of a circular arc of chord `c` and heading change `Δψ`,
/// grown by the factor `1 + |Δψ|` for the difference between the arc's and the chord's uniform
/// parametrisations in time, plus [`SAMPLE_ALONG_TRACK_ALLOWANCE_M`].
pub fn chord_allowance_m(chord_m: f64, heading_change_deg: f64) -> f64 {
    let d = deg_to_rad(heading_change_deg.abs()).min(std::f64::consts::PI);
    0.5 * chord_m * (d / 4.0).tan() * (1.0 + d) + SAMPLE_ALONG_TRACK_ALLOWANCE_M
}

/// The smallest margins of a track against a world: per obstacle (distance to its circle minus
/// the clearance) and per ship (distance minus the sum of domains), exact per segment, with the
/// chord allowance already taken off.
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// Per obstacle: smallest distance to the circle (m), chord allowance subtracted.
    pub obstacle_distance_m: Vec<f64>,
    /// Per ship: smallest distance between the ships (m), chord allowance subtracted.
    pub ship_distance_m: Vec<f64>,
}

impl World {
    /// The world of `scenario`, with the own domain radius and the index bucket size (m; the
    /// cell radius R is a good one).
    pub fn new(scenario: &Scenario, own_domain_m: f64, bucket_m: f64) -> World {
        let discs: Vec<Disc> = scenario
            .obstacles
            .iter()
            .map(|o| Disc {
                center: Point2::new(o.x_east_m, o.y_north_m),
                radius_m: o.radius_m,
            })
            .collect();
        let ships = scenario.ships.iter().map(Target::from).collect();
        let clearance_m = scenario.settings.clearance_m;
        let bucket_m = if bucket_m.is_finite() && bucket_m > 0.0 {
            bucket_m
        } else {
            1000.0
        };
        let index = DiscIndex::new(&discs, clearance_m, bucket_m);
        World {
            discs,
            ships,
            destination: Point2::new(
                scenario.destination.x_east_m,
                scenario.destination.y_north_m,
            ),
            arrival_tolerance_m: scenario.destination.arrival_tolerance_m,
            own_domain_m,
            clearance_m,
            index,
        }
    }

    /// The obstacles whose clearance-grown discs may reach the box `lo`–`hi` grown by `pad_m`,
    /// in ascending index order.
    pub fn obstacles_near(&self, lo: &Point2<f64>, hi: &Point2<f64>, pad_m: f64) -> Vec<usize> {
        let mut out = Vec::new();
        self.index.all_near(lo, hi, pad_m, |k| {
            out.push(k);
            true
        });
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The obstacle discs.
    pub fn discs(&self) -> &[Disc] {
        &self.discs
    }

    /// The moving ships.
    pub fn ships(&self) -> &[Target] {
        &self.ships
    }

    /// The destination.
    pub fn destination(&self) -> Point2<f64> {
        self.destination
    }

    /// The arrival tolerance (m).
    pub fn arrival_tolerance_m(&self) -> f64 {
        self.arrival_tolerance_m
    }

    /// The own ship's domain radius (m).
    pub fn own_domain_m(&self) -> f64 {
        self.own_domain_m
    }

    /// The clearance kept outside every obstacle circle (m).
    pub fn clearance_m(&self) -> f64 {
        self.clearance_m
    }

    /// The distance the own ship must keep from ship `j` (m): the sum of the two domains.
    pub fn domain_sum_m(&self, j: usize) -> f64 {
        self.own_domain_m + self.ships.get(j).map_or(0.0, |s| s.domain_radius_m)
    }

    /// True when every segment of `track` (samples `(t from t0, x, y, heading, rudder)`, laid
    /// from absolute time `t0_s`) keeps out of every obstacle by the clearance plus `buffer_m`
    /// and out of every ship's domain sum by `buffer_m`, exactly per segment, with the chord
    /// allowance. A track of one sample is checked as a point.
    pub fn track_is_clear(&self, track: &[[f64; 5]], t0_s: f64, buffer_m: f64) -> bool {
        self.track_is_clear_with(track, None, t0_s, buffer_m)
    }

    /// [`World::track_is_clear`] with the chord allowance of every segment given (`allow[i]`
    /// for the segment from sample i to i + 1, at least [`chord_allowance_m`] of its chord and
    /// heading change; the allowances are those of the cell in its own frame, since a rigid
    /// motion keeps chords and heading changes), or computed when `None`.
    pub fn track_is_clear_with(
        &self,
        track: &[[f64; 5]],
        allow: Option<&[f64]>,
        t0_s: f64,
        buffer_m: f64,
    ) -> bool {
        let allow = allow.filter(|a| a.len() + 1 == track.len());
        let Some(first) = track.first() else {
            return true;
        };
        let (mut lo, mut hi) = (
            Point2::new(first[1], first[2]),
            Point2::new(first[1], first[2]),
        );
        for p in track {
            lo.x = lo.x.min(p[1]);
            lo.y = lo.y.min(p[2]);
            hi.x = hi.x.max(p[1]);
            hi.y = hi.y.max(p[2]);
        }
        // A bound on every segment's chord allowance for the coarse tests (the allowance grows
        // with the chord and the heading change): one tangent per track instead of one per
        // segment. The segments themselves are built only when some disc or ship is near.
        let (mut chord2, mut turn) = (0.0f64, 0.0f64);
        for w in track.windows(2) {
            chord2 = chord2.max((w[1][1] - w[0][1]).powi(2) + (w[1][2] - w[0][2]).powi(2));
            turn = turn.max((w[1][3] - w[0][3]).abs());
        }
        let worst_allow = match allow {
            Some(a) => a.iter().copied().fold(0.0, f64::max),
            None if track.len() > 1 => chord_allowance_m(chord2.sqrt(), turn),
            None => 0.0,
        };
        let build = || match allow {
            Some(a) => track
                .windows(2)
                .zip(a)
                .map(|(w, &al)| {
                    let (pa, pb) = (Point2::new(w[0][1], w[0][2]), Point2::new(w[1][1], w[1][2]));
                    (pa, pb, t0_s + w[0][0], t0_s + w[1][0], al)
                })
                .collect(),
            None => segments(track, t0_s),
        };
        let mut segs: Option<Vec<Segment>> = None;
        let clear_of_discs = self.index.all_near(&lo, &hi, buffer_m + worst_allow, |k| {
            let d = &self.discs[k];
            let keep = d.radius_m + self.clearance_m + buffer_m;
            // The box first: a disc farther from it than keep + allowance cannot be entered.
            let dx = (lo.x - d.center.x).max(d.center.x - hi.x).max(0.0);
            let dy = (lo.y - d.center.y).max(d.center.y - hi.y).max(0.0);
            if dx * dx + dy * dy >= (keep + worst_allow).powi(2) {
                return true;
            }
            segs.get_or_insert_with(build)
                .iter()
                .all(|(a, b, _, _, allow)| {
                    segment_point_distance(a, b, &d.center).0 >= keep + allow
                })
        });
        if !clear_of_discs {
            return false;
        }
        let t_end = t0_s + track.last().map_or(0.0, |p| p[0]);
        let c = Point2::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
        let half = 0.5 * (hi - lo).norm();
        let mid_t = 0.5 * (t0_s + t_end);
        for (j, s) in self.ships.iter().enumerate() {
            let need = self.domain_sum_m(j) + buffer_m;
            // A quick bound: the ship cannot come near the track's box in the track's time.
            let reach = half + s.speed_mps * 0.5 * (t_end - t0_s) + need + worst_allow;
            if (s.position_at(mid_t) - c).norm() > reach {
                continue;
            }
            let segs = segs.get_or_insert_with(build);
            // Pieces of SHIP_CHUNK segments, each tried with the same bound first.
            for chunk in segs.chunks(SHIP_CHUNK) {
                let (mut clo, mut chi) = (chunk[0].0, chunk[0].0);
                for (a, b, ..) in chunk {
                    clo = Point2::new(clo.x.min(a.x).min(b.x), clo.y.min(a.y).min(b.y));
                    chi = Point2::new(chi.x.max(a.x).max(b.x), chi.y.max(a.y).max(b.y));
                }
                let (ta, tb) = (chunk[0].2, chunk[chunk.len() - 1].3);
                let cc = Point2::new(0.5 * (clo.x + chi.x), 0.5 * (clo.y + chi.y));
                let reach = 0.5 * (chi - clo).norm() + s.speed_mps * 0.5 * (tb - ta);
                if (s.position_at(0.5 * (ta + tb)) - cc).norm() > reach + need + worst_allow {
                    continue;
                }
                for (a, b, ta, tb, allow) in chunk {
                    if closest_approach(a, b, *ta, *tb, &s.start, &s.velocity).0 < need + allow {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// True when a piece of track known to lie inside the circle (`center`, `radius_m`) — every
    /// point of it, chord allowance included — over the times `t0_s`..`t1_s` keeps clear as
    /// [`World::track_is_clear`] asks: a coarse test that needs no track, conservative (false
    /// says nothing). A moving ship is within `speed · (t1 − t0) / 2` of its mid-time position.
    pub fn circle_is_clear(
        &self,
        center: &Point2<f64>,
        radius_m: f64,
        t0_s: f64,
        t1_s: f64,
        buffer_m: f64,
    ) -> bool {
        let r = Vector2::new(radius_m, radius_m);
        let clear_of_discs = self
            .index
            .all_near(&(center - r), &(center + r), buffer_m, |k| {
                let d = &self.discs[k];
                (d.center - center).norm() >= radius_m + d.radius_m + self.clearance_m + buffer_m
            });
        if !clear_of_discs {
            return false;
        }
        let mid = 0.5 * (t0_s + t1_s);
        self.ships.iter().enumerate().all(|(j, s)| {
            let reach = radius_m + s.speed_mps * 0.5 * (t1_s - t0_s);
            (s.position_at(mid) - center).norm() >= reach + self.domain_sum_m(j) + buffer_m
        })
    }

    /// True when the straight run from `a` (at `t_a`) to `b` (at `t_b`) keeps clear as
    /// [`World::track_is_clear`] asks, exactly (a straight run has no chord allowance beyond the
    /// along-track one).
    pub fn run_is_clear(
        &self,
        a: &Point2<f64>,
        b: &Point2<f64>,
        t_a: f64,
        t_b: f64,
        heading_deg: f64,
        buffer_m: f64,
    ) -> bool {
        let track = [
            [0.0, a.x, a.y, heading_deg, 0.0],
            [t_b - t_a, b.x, b.y, heading_deg, 0.0],
        ];
        self.track_is_clear(&track, t_a, buffer_m)
    }

    /// The exact smallest distances of a track (samples with absolute times) to every obstacle's
    /// circle and every ship, per segment, chord allowance subtracted.
    ///
    /// Branch and bound, exact: the segments are grouped in pieces of 64 (`MARGIN_PIECE`) with their
    /// bounding box, time span and largest allowance; a piece whose lower bound (the box's
    /// distance, less the ship's travel over the span and the allowance) is not below the best
    /// distance found so far cannot hold a smaller one and is skipped. The result is the
    /// minimum over every segment, the same numbers as measuring each one.
    pub fn margins(&self, track: &[[f64; 5]]) -> Margins {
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
        Margins {
            obstacle_distance_m: ob,
            ship_distance_m: sh,
        }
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

#[cfg(test)]
mod tests {
    use super::*;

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
        let mut seed: u64 = 77;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..5 {
            let mut text = String::from("Scenario(name: \"m\", own_ship: OwnShip(vessel: \"paper-usv\", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0), destination: Destination(x_east_m: 0.0, y_north_m: 50000.0, arrival_tolerance_m: 300.0), obstacles: [");
            for i in 0..300 {
                let (x, y, r) = (
                    -20_000.0 + 40_000.0 * next(),
                    5_000.0 + 40_000.0 * next(),
                    50.0 + 400.0 * next(),
                );
                text.push_str(&format!(
                    "Obstacle(name: \"o{i}\", x_east_m: {x}, y_north_m: {y}, radius_m: {r}),"
                ));
            }
            text.push_str("], ships: [");
            for i in 0..3 {
                let (x, y, c, v) = (
                    -10_000.0 + 20_000.0 * next(),
                    10_000.0 * next(),
                    360.0 * next(),
                    15.0 * next(),
                );
                text.push_str(&format!("MovingShip(name: \"s{i}\", x_east_m: {x}, y_north_m: {y}, course_deg: {c}, speed_mps: {v}, domain_radius_m: 500.0),"));
            }
            text.push_str("])");
            let sc = Scenario::from_ron(&text, "test").expect("scenario");
            let w = World::new(&sc, 600.0, 600.0);
            let (mut x, mut y, mut h) = (0.0f64, 0.0f64, 0.0f64);
            let mut track = Vec::new();
            for k in 0..2000 {
                h += 8.0 * (next() - 0.5);
                x += 12.0 * deg_to_rad(h).sin();
                y += 12.0 * deg_to_rad(h).cos();
                track.push([2.0 * k as f64, x, y, h, 0.0]);
            }
            let m = w.margins(&track);
            let segs = segments(&track, 0.0);
            for (k, d) in w.discs().iter().enumerate() {
                let brute = segs
                    .iter()
                    .map(|(a, b, _, _, al)| {
                        segment_point_distance(a, b, &d.center).0 - d.radius_m - al
                    })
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
}
