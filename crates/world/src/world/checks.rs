//! The safety checks every planner and the audit share: a track, a circle of track, a
//! straight run, each clear of the world or not.

use super::*;

/// Segments per piece in the ship test of [`World::track_is_clear_with`]: a piece's bounding
/// circle is tried before its segments (a cell of 60 segments makes 8 pieces).
const SHIP_CHUNK: usize = 8;

/// How far inside a keep a point must lie for [`World::point_is_blocked`] (m): far above the
/// rounding of a laid sample or of a closest approach, far below any clearance.
pub const POINT_ROUNDING_M: f64 = 1e-6;

/// How a segment's chord allowance is known: given (a cell's own, or 0 for a point), or to be
/// formed from its chord and this heading change (deg) when needed.
#[derive(Clone, Copy)]
enum Allowance {
    Given(f64),
    Turn(f64),
}

/// One segment of a track under check: its ends, their times, its allowance.
struct Seg {
    a: Point2<f64>,
    b: Point2<f64>,
    ta: f64,
    tb: f64,
    allowance: Allowance,
}

impl Seg {
    fn new(a: Point2<f64>, b: Point2<f64>, ta: f64, tb: f64, allowance: Allowance) -> Seg {
        Seg {
            a,
            b,
            ta,
            tb,
            allowance,
        }
    }

    /// The chord allowance (m): as [`segments`] forms it.
    fn allow(&self) -> f64 {
        match self.allowance {
            Allowance::Given(a) => a,
            Allowance::Turn(turn_deg) => chord_allowance_m((self.b - self.a).norm(), turn_deg),
        }
    }
}

impl World {
    /// True when every segment of `track` (samples `(t from t0, x, y, heading, rudder)`, laid
    /// from absolute time `t0_s`) keeps out of every obstacle by the clearance plus `buffer_m`
    /// and out of every ship's domain sum by `buffer_m`, exactly per segment, with the chord
    /// allowance. A track of one sample is checked as a point.
    pub fn track_is_clear(&self, track: &[TrackPoint], t0_s: f64, buffer_m: f64) -> bool {
        self.track_is_clear_with(track, None, t0_s, buffer_m)
    }

    /// [`World::track_is_clear`] with the chord allowance of every segment given (`allow[i]`
    /// for the segment from sample i to i + 1, at least `chord_allowance_m` of its chord and
    /// heading change; the allowances are those of the cell in its own frame, since a rigid
    /// motion keeps chords and heading changes), or computed when `None`.
    pub fn track_is_clear_with(
        &self,
        track: &[TrackPoint],
        allow: Option<&[f64]>,
        t0_s: f64,
        buffer_m: f64,
    ) -> bool {
        let allow = allow.filter(|a| a.len() + 1 == track.len());
        let Some(first) = track.first() else {
            return true;
        };
        let (mut lo, mut hi) = (first.point(), first.point());
        for p in track {
            lo.x = lo.x.min(p.x_east_m);
            lo.y = lo.y.min(p.y_north_m);
            hi.x = hi.x.max(p.x_east_m);
            hi.y = hi.y.max(p.y_north_m);
        }
        // A bound on every segment's chord allowance for the coarse tests (the allowance grows
        // with the chord and the heading change, and every operation of it rounds
        // monotonically): one tangent per track instead of one per segment. The segments
        // themselves are built only when some disc or ship is near, and a segment's own
        // allowance is formed only when the bound does not already clear it.
        let worst_allow = match allow {
            Some(a) => a.iter().copied().fold(0.0, f64::max),
            None if track.len() > 1 => {
                let (mut chord2, mut turn) = (0.0f64, 0.0f64);
                for w in track.windows(2) {
                    chord2 = chord2.max(
                        (w[1].x_east_m - w[0].x_east_m).powi(2)
                            + (w[1].y_north_m - w[0].y_north_m).powi(2),
                    );
                    turn = turn.max((w[1].heading_deg - w[0].heading_deg).abs());
                }
                chord_allowance_m(chord2.sqrt(), turn)
            }
            None => 0.0,
        };
        // The segments are formed on the fly from the samples (no vector): segment i joins
        // samples i and i + 1; a track of one sample is one point.
        let n_seg = track.len().saturating_sub(1).max(1);
        let seg = |i: usize| -> Seg {
            let (p, q) = (&track[i], &track[(i + 1).min(track.len() - 1)]);
            let (pa, pb) = (p.point(), q.point());
            let allowance = match allow {
                _ if track.len() == 1 => Allowance::Given(0.0),
                Some(a) => Allowance::Given(a[i]),
                None => Allowance::Turn(q.heading_deg - p.heading_deg),
            };
            Seg::new(pa, pb, t0_s + p.t_s, t0_s + q.t_s, allowance)
        };
        // `d` keeps `keep` plus the segment's allowance: surely so when it keeps `keep` plus
        // the bound on every allowance, else the segment's own is formed (once per segment,
        // whatever the number of discs and ships near it) and compared.
        let mut formed: Vec<f64> = Vec::new();
        let mut keeps = |d: f64, keep: f64, i: usize, sg: &Seg| {
            if d >= keep + worst_allow {
                return true;
            }
            let allow = match sg.allowance {
                Allowance::Given(a) => a,
                Allowance::Turn(_) => {
                    if formed.is_empty() {
                        formed.resize(n_seg, f64::NAN);
                    }
                    if formed[i].is_nan() {
                        formed[i] = sg.allow();
                    }
                    formed[i]
                }
            };
            d >= keep + allow
        };
        let clear_of_discs = self.index.all_near(&lo, &hi, buffer_m + worst_allow, |k| {
            let d = &self.discs[k];
            let keep = d.radius_m + self.clearance_m + buffer_m;
            // The box first: a disc farther from it than keep + allowance cannot be entered.
            let dx = (lo.x - d.center.x).max(d.center.x - hi.x).max(0.0);
            let dy = (lo.y - d.center.y).max(d.center.y - hi.y).max(0.0);
            if dx * dx + dy * dy >= (keep + worst_allow).powi(2) {
                return true;
            }
            (0..n_seg).all(|i| {
                let sg = seg(i);
                keeps(
                    segment_point_distance(&sg.a, &sg.b, &d.center).0,
                    keep,
                    i,
                    &sg,
                )
            })
        });
        if !clear_of_discs {
            return false;
        }
        if !self.land.is_empty() {
            // Outside at the start, and no segment within the clearance of an edge (one that
            // entered would cross an edge: distance 0).
            let keep = self.clearance_m + buffer_m;
            let mut near = false;
            self.land
                .all_edge_ids_near(&lo, &hi, keep + worst_allow, |_| {
                    near = true;
                    false
                });
            if self.land.inside(&first.point()).is_some() {
                return false;
            }
            if near {
                for i in 0..n_seg {
                    let sg = seg(i);
                    let slo = Point2::new(sg.a.x.min(sg.b.x), sg.a.y.min(sg.b.y));
                    let shi = Point2::new(sg.a.x.max(sg.b.x), sg.a.y.max(sg.b.y));
                    let mut ok = true;
                    self.land
                        .all_edges_near(&slo, &shi, keep + worst_allow, |e| {
                            let d = crate::land::segment_segment_distance(&sg.a, &sg.b, &e.a, &e.b);
                            ok = d > 0.0 && keeps(d, keep, i, &sg);
                            ok
                        });
                    if !ok {
                        return false;
                    }
                }
            }
        }
        let t_end = t0_s + track.last().map_or(0.0, |p| p.t_s);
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
            // Pieces of SHIP_CHUNK segments (their samples first..=last), each tried with the
            // same bound first.
            for first in (0..n_seg).step_by(SHIP_CHUNK) {
                let last = (first + SHIP_CHUNK).min(n_seg);
                let samples = &track[first..=last.min(track.len() - 1)];
                let (mut clo, mut chi) = (samples[0].point(), samples[0].point());
                for p in samples {
                    clo = Point2::new(clo.x.min(p.x_east_m), clo.y.min(p.y_north_m));
                    chi = Point2::new(chi.x.max(p.x_east_m), chi.y.max(p.y_north_m));
                }
                let (ta, tb) = (seg(first).ta, seg(last - 1).tb);
                let cc = Point2::new(0.5 * (clo.x + chi.x), 0.5 * (clo.y + chi.y));
                let reach = 0.5 * (chi - clo).norm() + s.speed_mps * 0.5 * (tb - ta);
                if (s.position_at(0.5 * (ta + tb)) - cc).norm() > reach + need + worst_allow {
                    continue;
                }
                for i in first..last {
                    let sg = seg(i);
                    let d = closest_approach(&sg.a, &sg.b, sg.ta, sg.tb, &s.start, &s.velocity).0;
                    if !keeps(d, need, i, &sg) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// True when the point `p` at absolute time `t_s` lies inside some obstacle's keep
    /// (radius, clearance and `buffer_m`) or some ship's domain sum plus `buffer_m`, by more
    /// than [`POINT_ROUNDING_M`]: a track with a sample there at that time fails
    /// [`World::track_is_clear`] (a segment comes no farther from a point than its end does,
    /// and its allowance is never negative). A cheap test of a cell whose end is known before
    /// its track is laid; false says nothing.
    pub fn point_is_blocked(&self, p: &Point2<f64>, t_s: f64, buffer_m: f64) -> bool {
        let clear_of_discs = self.index.all_near(p, p, buffer_m, |k| {
            let d = &self.discs[k];
            (d.center - p).norm() >= d.radius_m + self.clearance_m + buffer_m - POINT_ROUNDING_M
        });
        let keep = self.clearance_m + buffer_m - POINT_ROUNDING_M;
        let on_land = !self.land.is_empty()
            && (self.land.inside(p).is_some()
                || !self.land.all_edges_near(p, p, keep.max(0.0), |e| {
                    segment_point_distance(&e.a, &e.b, p).0 >= keep
                }));
        !clear_of_discs
            || on_land
            || self.ships.iter().enumerate().any(|(j, s)| {
                (s.position_at(t_s) - p).norm() < self.domain_sum_m(j) + buffer_m - POINT_ROUNDING_M
            })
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
        if !self.land.is_empty() {
            // No edge within reach of the circle, and its centre outside: then all of it is.
            let keep = radius_m + self.clearance_m + buffer_m;
            let clear_of_edges = self.land.all_edges_near(center, center, keep, |e| {
                segment_point_distance(&e.a, &e.b, center).0 >= keep
            });
            if !clear_of_edges || self.land.inside(center).is_some() {
                return false;
            }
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
            TrackPoint::new(0.0, a.x, a.y, heading_deg, 0.0),
            TrackPoint::new(t_b - t_a, b.x, b.y, heading_deg, 0.0),
        ];
        self.track_is_clear(&track, t_a, buffer_m)
    }
}
