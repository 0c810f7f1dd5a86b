//! The relative motion of the own track and one other ship, exactly between track samples: the
//! own ship moves linearly in time from sample to sample, the other on its constant velocity, so
//! on each segment their relative position is linear in time. What the passage judge asks of
//! it: the constant-velocity projection from any moment, when the ship is past and clear, and
//! the heading at a time.

use cgtc_mmg::frame::wrap_180_deg;
use cgtc_mmg::TrackPoint;
use cgtc_world::Target;
use nalgebra::{Point2, Vector2};

/// One segment of the own track seen from the other ship: relative position (other − own) at
/// the segment's start, relative velocity (other − own), start time, duration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RelSegment {
    pub(crate) r0: Vector2<f64>,
    pub(crate) w: Vector2<f64>,
    pub(crate) t0_s: f64,
    pub(crate) dt_s: f64,
}

impl RelSegment {
    /// The segments of `track` against `ship`.
    pub(crate) fn all(track: &[TrackPoint], ship: &Target) -> Vec<RelSegment> {
        track
            .windows(2)
            .map(|p| {
                let dt_s = p[1].t_s - p[0].t_s;
                let v_own = (p[1].point() - p[0].point()) / dt_s;
                RelSegment {
                    r0: ship.position_at(p[0].t_s) - p[0].point(),
                    w: ship.velocity - v_own,
                    t0_s: p[0].t_s,
                    dt_s,
                }
            })
            .collect()
    }

    /// The segment between the samples `p[0]` and `p[1]` of a track whose times count from
    /// `origin_s`; `None` where the second is not later than the first.
    fn of(p: &[TrackPoint], origin_s: f64, ship: &Target) -> Option<RelSegment> {
        let dt_s = p[1].t_s - p[0].t_s;
        if dt_s <= 0.0 {
            return None;
        }
        let t0_s = origin_s + p[0].t_s;
        Some(RelSegment {
            r0: ship.position_at(t0_s) - p[0].point(),
            w: ship.velocity - (p[1].point() - p[0].point()) / dt_s,
            t0_s,
            dt_s,
        })
    }

    /// The relative position `tau_s` into the segment.
    pub(crate) fn at(&self, tau_s: f64) -> Vector2<f64> {
        self.r0 + self.w * tau_s
    }

    /// The time from the segment's start to the closest approach of the relative line
    /// (unbounded; negative when the range is opening at the start; `-inf` for no relative
    /// motion).
    fn tcpa_from_start_s(&self) -> f64 {
        let w2 = self.w.norm_squared();
        if w2 > 0.0 {
            -self.r0.dot(&self.w) / w2
        } else {
            f64::NEG_INFINITY
        }
    }

    /// The smallest distance of the constant-velocity projection within `soon_s` from any
    /// moment of the segment, with the moment (s into the segment) where it is smallest and the
    /// time from that moment to the projected closest approach.
    ///
    /// From a moment τ the projection is r(τ) + w s, s ∈ [0, `soon_s`]; its time to the closest
    /// approach is t_c − τ (t_c from the segment's start). Where t_c − τ > `soon_s` the
    /// projection's least distance is |r(τ + `soon_s`)|, which falls as τ grows; where
    /// 0 ≤ t_c − τ ≤ `soon_s` it is the miss distance of the relative line, a constant; where
    /// t_c − τ < 0 it is the range |r(τ)|, which grows with τ. So the least over the segment is at
    /// its start, its end, or anywhere in the middle piece: three candidates, exact.
    pub(crate) fn projected_min(&self, soon_s: f64) -> (f64, f64, f64) {
        let tc = self.tcpa_from_start_s();
        let proj = |tau: f64| -> (f64, f64) {
            let left = tc - tau;
            if left > soon_s {
                (self.at(tau + soon_s).norm(), soon_s)
            } else if left >= 0.0 {
                (self.at(tc).norm(), left)
            } else {
                (self.at(tau).norm(), 0.0)
            }
        };
        let mut best = {
            let (d, to) = proj(0.0);
            (d, 0.0, to)
        };
        let mut consider = |tau: f64| {
            let (d, to) = proj(tau);
            if d < best.0 {
                best = (d, tau, to);
            }
        };
        // The middle piece, where the projection reaches the relative line's closest point
        // (its first moment, so that the earliest of equal distances is reported), then the end.
        let lo = (tc - soon_s).max(0.0);
        if tc.is_finite() && lo <= self.dt_s && tc >= 0.0 {
            consider(lo);
        }
        consider(self.dt_s);
        best
    }

    /// The first moment of the segment (s into it) from which the projection within `soon_s`
    /// comes below `sum_m`, if any: on the first piece of [`Self::projected_min`] the
    /// projection's distance falls, so the moment is where |r(τ + `soon_s`)| = `sum_m` (the
    /// entering root of a quadratic); on the middle piece it is constant, so its first moment.
    /// `least_m` is [`Self::projected_min`]'s distance, which the caller has in hand.
    pub(crate) fn first_below(&self, soon_s: f64, sum_m: f64, least_m: f64) -> Option<f64> {
        if least_m >= sum_m {
            return None;
        }
        let tc = self.tcpa_from_start_s();
        let first_piece_end = (tc - soon_s).min(self.dt_s);
        if first_piece_end > 0.0 {
            // |r0 + w s|² = sum², the entering root s₁; τ = s₁ − soon.
            let (a, b, c) = (
                self.w.norm_squared(),
                2.0 * self.r0.dot(&self.w),
                self.r0.norm_squared() - sum_m * sum_m,
            );
            let disc = b * b - 4.0 * a * c;
            if a > 0.0 && disc >= 0.0 {
                let tau = (-b - disc.sqrt()) / (2.0 * a) - soon_s;
                if tau <= first_piece_end {
                    return Some(tau.max(0.0));
                }
            }
        }
        Some(first_piece_end.max(0.0).min(self.dt_s))
    }

    /// The first time into the segment, at or after `from_s`, when the range is at least
    /// `sum_m` and opening; `None` if there is none on the segment.
    pub(crate) fn clear_after(&self, from_s: f64, sum_m: f64) -> Option<f64> {
        let from = from_s.clamp(0.0, self.dt_s);
        let w2 = self.w.norm_squared();
        if w2 == 0.0 {
            return None; // no relative motion: never opening
        }
        let tc = self.tcpa_from_start_s();
        // Opening from max(from, tc); the range grows from there.
        let start = from.max(tc);
        if start > self.dt_s {
            return None;
        }
        if self.at(start).norm() >= sum_m {
            return Some(start);
        }
        // |r0 + w τ|² = sum² on the opening side: τ = tc + √((sum² − d⊥²) / |w|²).
        let miss2 = self.at(tc).norm_squared();
        let tau = tc + ((sum_m * sum_m - miss2).max(0.0) / w2).sqrt();
        (tau <= self.dt_s).then_some(tau.max(start))
    }
}

/// The least closest approach (m) to `ship` projected within `soon_s` from both ships' present
/// velocities, over every moment of a piece of track whose sample times count from `origin_s`
/// (exact between samples; samples at the time of the one before are passed over). What the
/// passage judge's "no collision course once near" measures, for a planner to check a piece
/// before it lays it.
pub fn projected_approach_m(
    track: &[TrackPoint],
    origin_s: f64,
    ship: &Target,
    soon_s: f64,
) -> f64 {
    track
        .windows(2)
        .filter_map(|p| RelSegment::of(p, origin_s, ship))
        .map(|seg| seg.projected_min(soon_s).0)
        .fold(f64::INFINITY, f64::min)
}

/// Whether [`projected_approach_m`] of the same arguments is below `below_m`, found without
/// measuring every segment: a segment (or the whole piece) whose range less the most the
/// relative motion can close over it and the look-ahead is still at least `below_m` cannot
/// bring the projection below it (the triangle inequality: the own ship moves at most its
/// fastest segment's speed, the other at its speed), so it is passed over; the first segment
/// measured below answers. The same answer as comparing [`projected_approach_m`] (a margin of
/// 1e-9 relative keeps the bounds clear of rounding), for a planner that needs only the answer.
pub fn projected_approach_below(
    track: &[TrackPoint],
    origin_s: f64,
    ship: &Target,
    soon_s: f64,
    below_m: f64,
) -> bool {
    let (Some(first), Some(last)) = (track.first(), track.last()) else {
        return false;
    };
    let slack = 1e-9 * (1.0 + below_m.abs());
    let v_ship = ship.velocity.norm();
    let mut v2_own: f64 = 0.0;
    for p in track.windows(2) {
        let dt_s = p[1].t_s - p[0].t_s;
        if dt_s > 0.0 {
            v2_own = v2_own.max((p[1].point() - p[0].point()).norm_squared() / (dt_s * dt_s));
        }
    }
    let w_most = v_ship + v2_own.sqrt();
    let r_first = (ship.position_at(origin_s + first.t_s) - first.point()).norm();
    if r_first - w_most * (last.t_s - first.t_s + soon_s) >= below_m + slack {
        return false;
    }
    // Segments ending by `skip_until_s` (track time) are passed over: from a segment measured
    // at range d at its start t, no moment τ with τ − t ≤ (d − below)/w_most − soon can bring
    // the projection below.
    let mut skip_until_s = f64::NEG_INFINITY;
    for p in track.windows(2) {
        if p[1].t_s <= skip_until_s {
            continue;
        }
        let Some(seg) = RelSegment::of(p, origin_s, ship) else {
            continue;
        };
        let dt_s = seg.dt_s;
        let room_m = seg.r0.norm() - below_m - slack;
        if room_m >= w_most * (dt_s + soon_s) {
            if w_most <= 0.0 {
                return false;
            }
            skip_until_s = p[0].t_s + room_m / w_most - soon_s;
            continue;
        }
        if seg.projected_min(soon_s).0 < below_m {
            return true;
        }
    }
    false
}

/// The heading at `t_s` on the track, interpolated along the shorter way round between the two
/// samples about it (the first or last sample's outside the track).
pub(crate) fn heading_at(track: &[TrackPoint], t_s: f64) -> f64 {
    let k = track.partition_point(|p| p.t_s <= t_s);
    if k == 0 {
        return track[0].heading_deg;
    }
    if k >= track.len() {
        return track[track.len() - 1].heading_deg;
    }
    let (a, b) = (&track[k - 1], &track[k]);
    let f = (t_s - a.t_s) / (b.t_s - a.t_s);
    a.heading_deg + f * wrap_180_deg(b.heading_deg - a.heading_deg)
}

/// The own position at `t_s` on the track (linear between samples, held outside).
pub(crate) fn position_at(track: &[TrackPoint], t_s: f64) -> Point2<f64> {
    let k = track.partition_point(|p| p.t_s <= t_s);
    if k == 0 {
        return track[0].point();
    }
    if k >= track.len() {
        return track[track.len() - 1].point();
    }
    let (a, b) = (&track[k - 1], &track[k]);
    let f = (t_s - a.t_s) / (b.t_s - a.t_s);
    a.point() + (b.point() - a.point()) * f
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(r0: (f64, f64), w: (f64, f64), dt: f64) -> RelSegment {
        RelSegment {
            r0: Vector2::new(r0.0, r0.1),
            w: Vector2::new(w.0, w.1),
            t0_s: 0.0,
            dt_s: dt,
        }
    }

    /// `check(segment, soon, expected (distance, moment, time to it))`.
    fn check(s: RelSegment, soon: f64, expected: (f64, f64, f64)) {
        let got = s.projected_min(soon);
        for (g, e) in [
            (got.0, expected.0),
            (got.1, expected.1),
            (got.2, expected.2),
        ] {
            assert!((g - e).abs() < 1e-9, "{got:?} against {expected:?}");
        }
    }

    #[test]
    fn the_projection_of_a_closing_ship() {
        // A ship 5000 m ahead closing head-on at 10 m/s with a 400 m miss: the closest point is
        // 500 s away at the start, so 300 s of projection from τ = 0 reaches 2000 m ahead
        // (√(400² + 2000²) = 2039.6 m); within the 60 s segment it is never nearer than that
        // at the segment's end: 300 + 60 = 360 s of closing leaves 1400 m, √(400² + 1400²).
        check(
            seg((400.0, 5000.0), (0.0, -10.0), 60.0),
            300.0,
            ((400.0f64.powi(2) + 1400.0f64.powi(2)).sqrt(), 60.0, 300.0),
        );
        // A 300 s segment from the same start: the closest point comes within 300 s after
        // τ = 200 s, and from then on the projection reaches the 400 m miss.
        check(
            seg((400.0, 5000.0), (0.0, -10.0), 300.0),
            300.0,
            (400.0, 200.0, 300.0),
        );
        // Opening from the start (the ship astern moving away): the range itself, at τ = 0.
        check(
            seg((0.0, -2000.0), (0.0, -3.0), 100.0),
            300.0,
            (2000.0, 0.0, 0.0),
        );
    }

    #[test]
    fn the_first_moment_on_a_collision_course() {
        let first = |s: RelSegment| s.first_below(300.0, 1500.0, s.projected_min(300.0).0);
        // Straight at a head-on ship 6720 m ahead, closing at 11 m/s: the projection of 300 s
        // reaches 1500 m once the range is 1500 + 11 · 300 = 4800 m, after 1920 / 11 s.
        let t = first(seg((0.0, 6720.0), (0.0, -11.0), 240.0)).expect("on a collision course");
        assert!((t - 1920.0 / 11.0).abs() < 1e-9, "{t}");
        // A miss of 2000 m: never below 1500 m.
        assert_eq!(first(seg((2000.0, 6720.0), (0.0, -11.0), 900.0)), None);
        // Already inside the projection at the start: at once.
        assert_eq!(first(seg((0.0, 3000.0), (0.0, -11.0), 60.0)), Some(0.0));
    }

    #[test]
    fn clear_after_the_closest_approach() {
        // Miss 400 m, closest at τ = 500 s, 10 m/s: the range reaches 1500 m again when
        // 10 (τ − 500) = √(1500² − 400²) = 1445.7 m, τ = 644.57 s.
        let s = seg((400.0, 5000.0), (0.0, -10.0), 1000.0);
        let want = 500.0 + (1500.0f64.powi(2) - 400.0f64.powi(2)).sqrt() / 10.0;
        let got = s.clear_after(0.0, 1500.0).expect("clear on the segment");
        assert!((got - want).abs() < 1e-9, "{got} against {want}");
        // A miss of 2000 m: clear as soon as the range opens, at the closest approach.
        let s = seg((2000.0, 5000.0), (0.0, -10.0), 1000.0);
        assert_eq!(s.clear_after(0.0, 1500.0), Some(500.0));
        // Not before the segment's end.
        assert_eq!(
            seg((400.0, 5000.0), (0.0, -10.0), 600.0).clear_after(0.0, 1500.0),
            None
        );
    }

    #[test]
    fn headings_interpolate_the_short_way_round() {
        let track = [
            TrackPoint::new(0.0, 0.0, 0.0, 350.0, 0.0),
            TrackPoint::new(10.0, 0.0, 60.0, 10.0, 0.0),
        ];
        assert!((heading_at(&track, 5.0) - 360.0).abs() < 1e-12);
        assert_eq!(heading_at(&track, -1.0), 350.0);
        assert_eq!(heading_at(&track, 11.0), 10.0);
        assert_eq!(position_at(&track, 5.0), Point2::new(0.0, 30.0));
    }

    #[test]
    fn the_quick_answer_is_the_measured_one() {
        // Random tracks (a turn of random rate, 5–60 samples, some repeated in time) against
        // ships anywhere within 12 km at 0–12 m/s, each with thresholds about the measured
        // projection (just below, at, just above it) and far from it: the answer of
        // `projected_approach_below` is `projected_approach_m < threshold` every time; the
        // piece is passed over whole in many cases and measured segment by segment in many.
        let mut rng = cgtc_testkit::SplitMix64::new(25);
        let (mut whole, mut measured) = (0, 0);
        for _ in 0..4000 {
            let n = 5 + rng.below(56);
            let (mut x, mut y, mut h) = (
                rng.range(-500.0, 500.0),
                rng.range(-500.0, 500.0),
                rng.range(0.0, 360.0),
            );
            let rate = rng.range(-1.0, 1.0);
            let mut t = 0.0;
            let mut track = Vec::with_capacity(n);
            for _ in 0..n {
                track.push(TrackPoint::new(t, x, y, h, 0.0));
                let dt = if rng.uniform() < 0.05 {
                    0.0
                } else {
                    rng.range(1.0, 20.0)
                };
                h += rate * dt;
                x += 6.0 * dt * h.to_radians().sin();
                y += 6.0 * dt * h.to_radians().cos();
                t += dt;
            }
            let speed = rng.range(0.0, 12.0);
            let course = rng.range(0.0, 360.0);
            let ship = Target {
                start: Point2::new(
                    rng.range(-12_000.0, 12_000.0),
                    rng.range(-12_000.0, 12_000.0),
                ),
                velocity: Vector2::new(course.to_radians().sin(), course.to_radians().cos())
                    * speed,
                course_deg: course,
                speed_mps: speed,
                domain_radius_m: 900.0,
            };
            let origin = rng.range(0.0, 600.0);
            let soon = [0.0, 120.0, 300.0][rng.below(3)];
            let least = projected_approach_m(&track, origin, &ship, soon);
            for below in [
                least - 1e-6,
                least,
                least + 1e-6,
                least * 0.5,
                least * 2.0 + 1.0,
                1500.0,
            ] {
                assert_eq!(
                    projected_approach_below(&track, origin, &ship, soon, below),
                    least < below,
                    "least {least} m, threshold {below} m"
                );
            }
            // Which way a 1500 m question goes (for the count): passed over whole where the
            // range less the most the two can close (the ship's speed and the track's fastest
            // segment) over the piece and the look-ahead is still at 1500 m.
            let own_most = track
                .windows(2)
                .filter(|p| p[1].t_s > p[0].t_s)
                .map(|p| (p[1].point() - p[0].point()).norm() / (p[1].t_s - p[0].t_s))
                .fold(0.0, f64::max);
            let w_most = speed + own_most;
            let r = (ship.position_at(origin) - track[0].point()).norm();
            if r - w_most * (track[n - 1].t_s + soon) >= 1500.0 {
                whole += 1;
            } else {
                measured += 1;
            }
        }
        assert!(
            whole > 100 && measured > 100,
            "{whole} passed over whole, {measured} measured"
        );
    }
}
