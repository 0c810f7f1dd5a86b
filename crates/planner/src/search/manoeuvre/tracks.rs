//! The manoeuvre's tracks: one sample per instant, the straight runs merged for the judges, and
//! when a ship is past and clear of a straight run.

use cgtc_cells::Pose;
use cgtc_world::World;

use crate::plan::Step;
use cgtc_cells::TrackPoint;

/// The track of `steps`, one sample per instant (a step's first sample is the one before's
/// last).
pub(super) fn track_of(steps: &[Step]) -> Vec<TrackPoint> {
    let mut track: Vec<TrackPoint> = Vec::new();
    for p in steps.iter().flat_map(|s| s.track.iter()) {
        if track.last().is_none_or(|l| p.t_s > l.t_s) {
            track.push(*p);
        }
    }
    track
}

/// `track` without the samples inside its straight runs: a sample whose neighbours share its
/// heading, with the helm amidships and the same velocity (m/s, to 1e-9) on both sides, lies
/// on the line between them at its time, so the judges — exact between samples, the own ship
/// moving linearly from one to the next — read the same track from fewer samples. A sample is
/// kept at least every `MONITOR_STEP_S`, where [`monitor_quiet`] reads the track (TUM's
/// monitor samples it every 10 s).
pub(super) fn straight_runs_merged(track: &[TrackPoint]) -> Vec<TrackPoint> {
    const EPS: f64 = 1e-9;
    const MONITOR_STEP_S: f64 = 5.0;
    let mut out: Vec<TrackPoint> = Vec::with_capacity(track.len());
    for (i, p) in track.iter().enumerate() {
        if i == 0 || i + 1 == track.len() {
            out.push(*p);
            continue;
        }
        let (a, b) = (&track[i - 1], &track[i + 1]);
        let v_in = (p.point() - a.point()) / (p.t_s - a.t_s);
        let v_out = (b.point() - p.point()) / (b.t_s - p.t_s);
        let straight = p.rudder_deg == 0.0
            && a.rudder_deg == 0.0
            && (p.heading_deg - a.heading_deg).abs() < EPS
            && (b.heading_deg - p.heading_deg).abs() < EPS
            && (v_in - v_out).norm() < EPS;
        let due = out.last().is_some_and(|l| p.t_s - l.t_s >= MONITOR_STEP_S);
        if !straight || due {
            out.push(*p);
        }
    }
    out
}

/// The time (s from `t_s`) until ship `j` is past and clear of the own ship sailing straight on
/// from `pose` at `speed_mps`: at or after the closest approach, the range opening and at least
/// the domain sum; infinite where it never is (no relative motion inside the sum).
pub(super) fn clear_in_s(world: &World, j: usize, pose: &Pose, t_s: f64, speed_mps: f64) -> f64 {
    let s = &world.ships()[j];
    let sum = world.domain_sum_m(j);
    let r0 = s.position_at(t_s) - pose.point();
    let v =
        cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(pose.heading_deg)) * speed_mps;
    let w = s.velocity - v;
    let w2 = w.norm_squared();
    if w2 == 0.0 {
        return if r0.norm() >= sum { 0.0 } else { f64::INFINITY };
    }
    let tc = (-r0.dot(&w) / w2).max(0.0);
    if (r0 + w * tc).norm() >= sum {
        return tc;
    }
    let miss2 = (r0 + w * (-r0.dot(&w) / w2)).norm_squared();
    -r0.dot(&w) / w2 + ((sum * sum - miss2).max(0.0) / w2).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgtc_world::{ColregsSettings, Scenario};

    #[test]
    fn merging_the_straight_runs_changes_no_verdict_of_the_judges() {
        // North at 6 m/s for 300 s, a 35° turn to starboard over 60 s, then 035° for 1800 s,
        // every second; a head-on ship 12 km ahead.
        let mut track = Vec::new();
        let (mut x, mut y, mut h) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..=2160 {
            let t = k as f64;
            let turning = (300.0..360.0).contains(&t);
            track.push(TrackPoint::new(
                t,
                x,
                y,
                h,
                if turning { 15.0 } else { 0.0 },
            ));
            if turning {
                h += 35.0 / 60.0;
            }
            x += 6.0 * h.to_radians().sin();
            y += 6.0 * h.to_radians().cos();
        }
        let merged = straight_runs_merged(&track);
        assert!(
            merged.len() < track.len() / 3,
            "{} of {}",
            merged.len(),
            track.len()
        );
        // At least every 5 s, the first and last kept.
        assert!(merged.windows(2).all(|w| w[1].t_s - w[0].t_s <= 5.0 + 1e-9));
        assert_eq!(
            (merged[0], merged[merged.len() - 1]),
            (track[0], track[2160])
        );
        let s = Scenario::from_ron(
            r#"(name: "head-on", own_ship: (vessel: "paper-usv", x_east_m: 0.0,
            y_north_m: 0.0, heading_deg: 0.0, domain_radius_m: Some(600.0)),
            destination: (x_east_m: 0.0, y_north_m: 20000.0, arrival_tolerance_m: 300.0),
            ships: [(name: "ferry", x_east_m: 0.0, y_north_m: 12000.0, course_deg: 180.0,
                     speed_mps: 5.0, domain_radius_m: 900.0)])"#,
            "test",
        )
        .expect("scenario");
        let world = World::new(&s, 600.0, 600.0);
        let st = ColregsSettings::default();
        let full = cgtc_colregs::judge_passage(&world, &track, 6.0, &st);
        let less = cgtc_colregs::judge_passage(&world, &merged, 6.0, &st);
        assert_eq!(full.len(), less.len());
        for (a, b) in full.iter().zip(&less) {
            assert_eq!(a.compliant, b.compliant);
            assert_eq!(a.duties.len(), b.duties.len());
            for (da, db) in a.duties.iter().zip(&b.duties) {
                assert_eq!((da.duty, da.held), (db.duty, db.held));
                for (va, vb) in [(da.t_s, db.t_s), (da.measured_value, db.measured_value)] {
                    match (va, vb) {
                        (Some(va), Some(vb)) => assert!((va - vb).abs() < 1e-6, "{da:?} {db:?}"),
                        (va, vb) => assert_eq!(va.is_some(), vb.is_some()),
                    }
                }
            }
        }
        let e_full = cgtc_colregs::evaluate(&world, &track, 6.0, &st);
        let e_less = cgtc_colregs::evaluate(&world, &merged, 6.0, &st);
        assert_eq!(
            e_full.iter().map(|e| e.compliant).collect::<Vec<_>>(),
            e_less.iter().map(|e| e.compliant).collect::<Vec<_>>()
        );
    }
}
