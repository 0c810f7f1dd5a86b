//! Plane geometry of the step rule: bearings, the tangents of a circle, the root of a heading
//! residual, and the last cell cut at the destination.

use cgtc_cells::{Pose, TrackPoint, WorldCell};
use cgtc_fit::find_root;
use cgtc_mmg::frame::{bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg};
use nalgebra::{Point2, Vector2};

use cgtc_world::segment_point_distance;

/// Bearing (deg, clockwise from north) from `from` to `to`.
pub(crate) fn bearing_deg(from: &Point2<f64>, to: &Point2<f64>) -> f64 {
    rad_to_deg(bearing_rad(from, to))
}

/// Unit vector of a heading (deg).
pub(crate) fn dir(heading_deg: f64) -> Vector2<f64> {
    heading_unit(deg_to_rad(heading_deg))
}

/// The bearings (deg, relative to `direct_deg`) of the port and starboard tangents from `from` to
/// the circle (`center`, `radius_m`); ±90° about the centre's bearing when `from` is inside.
pub(crate) fn tangent_span(
    from: &Point2<f64>,
    center: &Point2<f64>,
    radius_m: f64,
    direct_deg: f64,
) -> (f64, f64) {
    let dist = (center - from).norm();
    let half = if dist <= radius_m {
        90.0
    } else {
        rad_to_deg((radius_m / dist).asin())
    };
    let b = wrap_180_deg(bearing_deg(from, center) - direct_deg);
    (b - half, b + half)
}

/// The closest approach of a track's polyline to `target`: (distance, segment index, fraction
/// along it). `None` for a track of fewer than two samples.
pub(crate) fn closest_approach_on_track(
    track: &[TrackPoint],
    target: &Point2<f64>,
) -> Option<(f64, usize, f64)> {
    let mut best: Option<(f64, usize, f64)> = None;
    for (i, w) in track.windows(2).enumerate() {
        let a = w[0].point();
        let b = w[1].point();
        let (d, f) = segment_point_distance(&a, &b, target);
        if best.is_none_or(|(bd, _, _)| d < bd) {
            best = Some((d, i, f));
        }
    }
    best
}

/// `cell` cut at its closest approach to `target` (the final, partial cell of a plan), if that
/// approach is within `tol_m`: the track ends at the interpolated closest sample, the end pose
/// and duration with it.
pub(crate) fn cut_at_closest_approach(
    cell: WorldCell,
    target: &Point2<f64>,
    tol_m: f64,
) -> Option<WorldCell> {
    let (d, at, frac) = closest_approach_on_track(&cell.track, target)?;
    if d > tol_m {
        return None;
    }
    Some(cut_cell(cell, at, frac))
}

/// `cell` cut at `t_s` from its start (within its duration): the track ends at the sample
/// interpolated there, the end pose and duration with it.
pub(crate) fn cut_at_time(cell: WorldCell, t_s: f64) -> WorldCell {
    let tr = &cell.track;
    let k = tr
        .iter()
        .position(|p| p.t_s >= t_s)
        .unwrap_or(tr.len() - 1)
        .max(1);
    let (a, b) = (tr[k - 1], tr[k]);
    let frac = if b.t_s > a.t_s {
        (t_s - a.t_s) / (b.t_s - a.t_s)
    } else {
        0.0
    };
    cut_cell(cell, k - 1, frac)
}

/// `cell` ending `frac` of the way along its track's segment `at`.
fn cut_cell(mut cell: WorldCell, at: usize, frac: f64) -> WorldCell {
    let (a, b) = (cell.track[at], cell.track[at + 1]);
    let lerp = |a: f64, b: f64| a + (b - a) * frac;
    let cut = TrackPoint::new(
        lerp(a.t_s, b.t_s),
        lerp(a.x_east_m, b.x_east_m),
        lerp(a.y_north_m, b.y_north_m),
        lerp(a.heading_deg, b.heading_deg),
        lerp(a.rudder_deg, b.rudder_deg),
    );
    cell.track.truncate(at + 1);
    cell.track.push(cut);
    cell.duration_s = cut.t_s;
    cell.end =
        Pose::new(cut.x_east_m, cut.y_north_m, cut.heading_deg).in_current(cell.end.current_mps);
    cell
}

/// The first root of a heading residual `g` (deg) on [lo, hi]: scanned in 36 pieces, a sign
/// change across the ±180° wrap (a jump) is not taken for a root, and a root must leave less
/// than 1° of residual.
pub(crate) fn heading_root(g: impl Fn(f64) -> f64, lo: f64, hi: f64) -> Option<f64> {
    const PIECES: usize = 36;
    let mut prev = (lo, g(lo));
    for i in 1..=PIECES {
        let x = lo + (hi - lo) * i as f64 / PIECES as f64;
        let gx = g(x);
        if prev.1.signum() != gx.signum() && (prev.1 - gx).abs() < 180.0 {
            if let Ok(root) = find_root(&g, prev.0, x, 1e-9) {
                if g(root).abs() < 1.0 {
                    return Some(root);
                }
            }
        }
        prev = (x, gx);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangents_of_a_circle_ahead() {
        // From the origin to a circle of radius 500 m centred 1000 m north: the tangents make
        // asin(500/1000) = 30° with the centre's bearing (0°).
        let (lo, hi) = tangent_span(&Point2::origin(), &Point2::new(0.0, 1000.0), 500.0, 0.0);
        assert!(
            (lo + 30.0).abs() < 1e-12 && (hi - 30.0).abs() < 1e-12,
            "{lo} {hi}"
        );
        // The same circle seen relative to a destination bearing of 45°: both shift by −45°.
        let (lo, hi) = tangent_span(&Point2::origin(), &Point2::new(0.0, 1000.0), 500.0, 45.0);
        assert!(
            (lo + 75.0).abs() < 1e-12 && (hi + 15.0).abs() < 1e-12,
            "{lo} {hi}"
        );
        // A circle due east, 2000 m away, radius 1000 m·√2/2: tangents at 90° ± 45°.
        let r = 2000.0 * std::f64::consts::FRAC_1_SQRT_2;
        let (lo, hi) = tangent_span(&Point2::origin(), &Point2::new(2000.0, 0.0), r, 0.0);
        assert!(
            (lo - 45.0).abs() < 1e-9 && (hi - 135.0).abs() < 1e-9,
            "{lo} {hi}"
        );
        // From inside: ±90° about the centre's bearing.
        let (lo, hi) = tangent_span(&Point2::origin(), &Point2::new(0.0, 100.0), 500.0, 0.0);
        assert_eq!((lo, hi), (-90.0, 90.0));
    }

    #[test]
    fn heading_root_finds_the_first_true_root_and_skips_the_wrap() {
        // A residual with its root at 12.5.
        let r = heading_root(|x| x - 12.5, -40.0, 40.0).expect("root");
        assert!((r - 12.5).abs() < 1e-9);
        // A wrapped residual: wrap(x + 170) jumps from +180 to −180 at x = 10 without a root
        // there; its only root is x = −170 (outside) — so none on [0, 30].
        assert!(heading_root(|x| wrap_180_deg(x + 170.0), 0.0, 30.0).is_none());
        // Two roots (x = −20 and x = 20): the first from `lo`.
        let r = heading_root(|x| x * x - 400.0, -35.0, 35.0).expect("root");
        assert!((r + 20.0).abs() < 1e-9, "{r}");
        // No sign change: none.
        assert!(heading_root(|x| x * x + 1.0, -35.0, 35.0).is_none());
    }

    #[test]
    fn the_last_cell_is_cut_at_its_closest_approach() {
        // A straight track north along x = 0 from y = 0 to y = 600 in six 100 m samples of
        // 10 s each; the destination at (30, 250) is passed at y = 250, 30 m abeam.
        let track: Vec<TrackPoint> = (0..=6)
            .map(|k| TrackPoint::new(10.0 * k as f64, 0.0, 100.0 * k as f64, 0.0, 0.0))
            .collect();
        let (d, seg, frac) =
            closest_approach_on_track(&track, &Point2::new(30.0, 250.0)).expect("approach");
        assert!((d - 30.0).abs() < 1e-12 && seg == 2 && (frac - 0.5).abs() < 1e-12);
        let cell = WorldCell {
            rudder_deg: 0.0,
            start: Pose::new(0.0, 0.0, 0.0),
            end: Pose::new(0.0, 600.0, 0.0),
            duration_s: 60.0,
            release_s: 0.0,
            central_angle_deg: 0.0,
            heading_change_deg: 0.0,
            track,
        };
        let cut = cut_at_closest_approach(cell.clone(), &Point2::new(30.0, 250.0), 50.0)
            .expect("within the tolerance");
        assert_eq!(cut.track.len(), 4);
        assert!((cut.end.y_north_m - 250.0).abs() < 1e-12 && (cut.duration_s - 25.0).abs() < 1e-12);
        // Beyond the tolerance: no cut.
        assert!(cut_at_closest_approach(cell, &Point2::new(30.0, 250.0), 20.0).is_none());
    }
}
