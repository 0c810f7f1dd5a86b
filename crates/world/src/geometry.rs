//! The exact distance computations: point to segment, the closest approach of two linear
//! motions, the chord allowance of a sampled arc, and a track's segments.

use cgtc_mmg::frame::deg_to_rad;
use cgtc_mmg::TrackPoint;
use nalgebra::{Point2, Vector2};

/// Position error of linear-in-time interpolation between two track samples along the track (m):
/// the ship's speed changes by at most ≈ 0.05 m/s² in a turn, and `a·Δt²/8` for the 2 s sample
/// spacing of a 61-sample cell is 0.025 m; twice that, so the bound holds with room.
pub const SAMPLE_ALONG_TRACK_ALLOWANCE_M: f64 = 0.05;

/// A piece of track between two samples: start, end, their absolute times (s), chord allowance (m).
pub(crate) type Segment = (Point2<f64>, Point2<f64>, f64, f64, f64);

/// The segments of a track laid from `t0_s`, each with its chord allowance; a track of one
/// sample is one point (no allowance: nothing is interpolated).
pub(crate) fn segments(track: &[TrackPoint], t0_s: f64) -> Vec<Segment> {
    match track {
        [] => Vec::new(),
        [p] => {
            let q = p.point();
            vec![(q, q, t0_s + p.t_s, t0_s + p.t_s, 0.0)]
        }
        _ => track
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0].point(), w[1].point());
                let allow = chord_allowance_m((b - a).norm(), w[1].heading_deg - w[0].heading_deg);
                (a, b, t0_s + w[0].t_s, t0_s + w[1].t_s, allow)
            })
            .collect(),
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
