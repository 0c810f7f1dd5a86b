//! The reading of TUM's CommonOcean monitor that the manoeuvre prefers to keep quiet.

use cgtc_cells::TrackPoint;
use cgtc_mmg::frame::wrap_180_deg;
use cgtc_world::World;

/// True when TUM's CommonOcean monitor (`commonocean-rules` 1.0.3) would see no situation arise
/// along `track`, as its predicates compute it: for every ship, `collision_possible_soon`
/// (R_G1) never holds, `collision_possible` (the situations of R_G3–R_G6) never begins after
/// the start, and while it holds from the start the heading stays within `hold_deg` of the
/// first (R_G6's `no_turning`). The monitor builds its velocity obstacle toward the other
/// ship's present position and discards the shift by the other's velocity
/// (`VO.translate_rotate` returns a new polygon that `collision_possible` does not keep), so a
/// collision is "possible" there when the own velocity itself points into the cone of the
/// domain sum around the other ship's present position and the relative speed would cover the
/// range within the horizon (300 s soon, 420 s for the situations). Checked at every track
/// sample against `world`'s domain sums (grown by the planning margin there). A preference of
/// the manoeuvre, not a judge: a plan that points its bow at a near ship reads as standing
/// into danger to that ship too.
pub(super) fn monitor_quiet(world: &World, track: &[TrackPoint], hold_deg: f64) -> bool {
    const SOON_S: f64 = 300.0;
    const SITUATION_S: f64 = 420.0;
    let ships = world.ships();
    // Per ship: the heading at which a situation began and still holds.
    let mut began: Vec<Option<f64>> = vec![None; ships.len()];
    for (i, p) in track.iter().enumerate() {
        let q = track.get(i + 1).unwrap_or(p);
        let prev = if i > 0 { &track[i - 1] } else { p };
        let (a, b) = if q.t_s > p.t_s { (p, q) } else { (prev, p) };
        let sog = if b.t_s > a.t_s {
            (b.point() - a.point()).norm() / (b.t_s - a.t_s)
        } else {
            0.0
        };
        let mut v_own: Option<nalgebra::Vector2<f64>> = None;
        for (j, ship) in ships.iter().enumerate() {
            let los = ship.position_at(p.t_s) - p.point();
            let d = los.norm();
            // No relative speed can cover the range within the horizon: nothing possible.
            if d > (ship.speed_mps + sog) * SITUATION_S {
                began[j] = None;
                continue;
            }
            let sum = world.domain_sum_m(j);
            let v = *v_own.get_or_insert_with(|| {
                cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(p.heading_deg)) * sog
            });
            let in_cone = d <= sum || {
                let n = v.norm();
                n > 0.0 && v.dot(&los) / (n * d) > (1.0 - (sum / d).powi(2)).max(0.0).sqrt()
            };
            let rel = (ship.velocity - v).norm();
            let possible = |horizon_s: f64| in_cone && rel * horizon_s >= d;
            if possible(SOON_S) {
                return false;
            }
            match (possible(SITUATION_S), began[j]) {
                (true, None) if i > 0 => return false,
                (true, None) => began[j] = Some(p.heading_deg),
                (true, Some(h0)) if wrap_180_deg(p.heading_deg - h0).abs() > hold_deg => {
                    return false
                }
                (false, Some(_)) => began[j] = None,
                _ => {}
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgtc_world::Scenario;

    /// The own ship north at 6 m/s from the origin, sampled every 5 s for `until_s`.
    fn north(until_s: f64) -> Vec<TrackPoint> {
        (0..=(until_s / 5.0) as usize)
            .map(|k| {
                let t = 5.0 * k as f64;
                TrackPoint::new(t, 0.0, 6.0 * t, 0.0, 0.0)
            })
            .collect()
    }

    fn world(ship: &str) -> World {
        let s = Scenario::from_ron(
            &format!(
                r#"(name: "monitor", own_ship: (vessel: "paper-usv", x_east_m: 0.0,
                y_north_m: 0.0, heading_deg: 0.0, domain_radius_m: Some(600.0)),
                destination: (x_east_m: 0.0, y_north_m: 20000.0, arrival_tolerance_m: 300.0),
                ships: [{ship}])"#
            ),
            "test",
        )
        .expect("scenario");
        World::new(&s, 600.0, 600.0)
    }

    #[test]
    fn a_bow_on_the_present_position_of_a_near_ship_is_a_collision_possible_soon() {
        // A ship 3000 m dead ahead, east at 5 m/s (domains 600 + 900 m). The true relative
        // motion, (5, −6) m/s from (0, 3000) m, passes |(1475, 1230)| = 1920 m off at 295 s:
        // no collision course. The monitor's reading: at t = 125 s the ship is at (625, 3000),
        // the own ship at (0, 750): range √(625² + 2250²) = 2335 m, 15.5° off the bow, inside
        // the cone of asin(1500 / 2335) = 40°, and 300 s of the relative speed √61 = 7.81 m/s
        // cover 2343 m ≥ 2335 m: "possible soon" (it was not at 120 s: 2358 m > 2343 m).
        let w = world(
            r#"(name: "crosser", x_east_m: 0.0, y_north_m: 3000.0, course_deg: 90.0,
               speed_mps: 5.0, domain_radius_m: 900.0)"#,
        );
        assert!(monitor_quiet(&w, &north(120.0), 10.0));
        assert!(!monitor_quiet(&w, &north(125.0), 10.0));
    }

    #[test]
    fn a_ship_never_ahead_leaves_the_monitor_quiet_and_a_situation_beginning_does_not() {
        // 5000 m abeam to starboard on a parallel course: never in the cone of the own bow.
        let abeam = world(
            r#"(name: "abeam", x_east_m: 5000.0, y_north_m: 0.0, course_deg: 0.0,
               speed_mps: 5.0, domain_radius_m: 900.0)"#,
        );
        assert!(monitor_quiet(&abeam, &north(600.0), 10.0));
        // Dead ahead 9000 m, stopped: the relative speed 6 m/s covers the range within 420 s
        // once it is 2520 m, at t = (9000 − 2520) / 6 = 1080 s — a situation begins after the
        // start, which the monitor's R_G3–R_G6 take as one needing action.
        let ahead = world(
            r#"(name: "stopped", x_east_m: 0.0, y_north_m: 9000.0, course_deg: 0.0,
               speed_mps: 0.0, domain_radius_m: 900.0)"#,
        );
        assert!(monitor_quiet(&ahead, &north(1075.0), 10.0));
        assert!(!monitor_quiet(&ahead, &north(1085.0), 10.0));
    }
}
