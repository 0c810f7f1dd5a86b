//! The safety checks every planner and the audit share: a track, a circle of track, a
//! straight run, each clear of the world or not.

use super::*;

/// Segments per piece in the ship test of [`World::track_is_clear_with`]: a piece's bounding
/// circle is tried before its segments (a cell of 60 segments makes 8 pieces).
const SHIP_CHUNK: usize = 8;

impl World {
    /// True when every segment of `track` (samples `(t from t0, x, y, heading, rudder)`, laid
    /// from absolute time `t0_s`) keeps out of every obstacle by the clearance plus `buffer_m`
    /// and out of every ship's domain sum by `buffer_m`, exactly per segment, with the chord
    /// allowance. A track of one sample is checked as a point.
    pub fn track_is_clear(&self, track: &[[f64; 5]], t0_s: f64, buffer_m: f64) -> bool {
        self.track_is_clear_with(track, None, t0_s, buffer_m)
    }

    /// [`World::track_is_clear`] with the chord allowance of every segment given (`allow[i]`
    /// for the segment from sample i to i + 1, at least `chord_allowance_m` of its chord and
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
}
