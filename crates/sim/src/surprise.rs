//! Surprises: every other ship given one unannounced alteration, seeded, for studies of the
//! loop (`cgtc evaluate --simulate --surprise SEED`).

use cgtc_mmg::frame::{deg_to_rad, heading_unit, wrap_360_deg};
use cgtc_world::{Behaviour, CourseChange, Scenario};
use nalgebra::Point2;

use crate::sense::Rng;

/// The earliest time of a surprise (s): the first plan is made and under way.
pub const EARLIEST_S: f64 = 60.0;

/// `scenario` with each ship's behaviour replaced by one alteration: at a time uniform between
/// [`EARLIEST_S`] and the time of the closest approach of the start's straight lines (the own
/// ship at `own_speed_mps` on its start heading; 600 s where that comes sooner or never), by
/// 20–90° (uniform) to port or starboard (even odds), the speed kept. The same seed gives the
/// same alterations; ship `j` draws from its own stream, so adding a ship changes no other's.
pub fn with_surprises(scenario: &Scenario, own_speed_mps: f64, seed: u64) -> Scenario {
    let mut s = scenario.clone();
    let own0 = Point2::new(s.own_ship.x_east_m, s.own_ship.y_north_m);
    let own_v = heading_unit(deg_to_rad(s.own_ship.heading_deg)) * own_speed_mps;
    for (j, sh) in s.ships.iter_mut().enumerate() {
        let mut rng = Rng::new(seed ^ (j as u64 + 1).wrapping_mul(0xA076_1D64_78BD_642F));
        rng.next_u64();
        let v = heading_unit(deg_to_rad(sh.course_deg)) * sh.speed_mps;
        let r0 = Point2::new(sh.x_east_m, sh.y_north_m) - own0;
        let w = v - own_v;
        let tcpa = if w.norm_squared() > 0.0 {
            -r0.dot(&w) / w.norm_squared()
        } else {
            0.0
        };
        let latest = if tcpa > EARLIEST_S + 60.0 {
            tcpa
        } else {
            600.0
        };
        let t_s = EARLIEST_S + (latest - EARLIEST_S) * rng.uniform();
        let size = 20.0 + 70.0 * rng.uniform();
        let side = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
        sh.behaviour = Behaviour::Course {
            changes: vec![CourseChange {
                t_s: t_s.round(),
                course_deg: wrap_360_deg(sh.course_deg + side * size).round(),
                speed_mps: sh.speed_mps,
            }],
        };
    }
    s
}

/// Whether a run's domain entries could have been avoided by any manoeuvre after the ship's
/// alteration: for each ship in [`Run::domain_violations`] with a scripted alteration
/// ([`Behaviour::Course`]) before its closest approach, the outer bound of every track
/// the own ship could sail from where it was at the alteration (`cgtc_world::bounds::reach`,
/// the envelope from a state mid-manoeuvre: the full rate of turn at once, the speed falling
/// from the one it had no faster than the model's fastest loss of speed) against the domain
/// sum of every ship that does not steer by the own ship (straight or scripted) about its
/// executed track (hindsight: the alteration known exactly) and every obstacle grown by the
/// clearance, over the seconds before any track could have arrived. `(ship, the alteration's
/// time, the proof)`, the proof kept only where it names this ship's domain alone; a `None`
/// proof is "not shown", not "avoidable". Nothing is tried in a current (the envelope bounds
/// the track through the water).
pub fn unavoidable_entries(
    run: &crate::Run,
    scenario: &Scenario,
) -> Vec<(usize, f64, Option<cgtc_world::bounds::reach::Unavoidable>)> {
    use cgtc_world::bounds::reach::{first_unavoidable, KeepOutCircle, ReachEnvelope};
    // The envelope bounds the track through the water: in a current nothing is tried.
    if run.domain_violations.is_empty() || run.current_mps != [0.0, 0.0] {
        return Vec::new();
    }
    let Ok(vessel) = cgtc_mmg::Vessel::load(&scenario.own_ship.vessel) else {
        return Vec::new();
    };
    let Ok(steady) = ReachEnvelope::shared(&vessel, run.own_speed_mps) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for &j in &run.domain_violations {
        let closest_t = run
            .min_distance_t_s
            .get(j)
            .copied()
            .unwrap_or(f64::INFINITY);
        // The alteration: a scripted one's last change before the closest approach. Ships
        // that steer by the own ship (rule-following, planning) are not tried: had the own ship
        // done otherwise, their tracks would differ, so their executed tracks prove nothing.
        let t_alt = match scenario.ships.get(j).map(|s| &s.behaviour) {
            Some(Behaviour::Course { changes }) => {
                changes.iter().map(|c| c.t_s).rfind(|&t| t < closest_t)
            }
            _ => None,
        };
        let Some(t_alt) = t_alt else {
            continue;
        };
        // The own ship's last sample before the alteration.
        let k = run.own.partition_point(|p| p.t_s < t_alt).saturating_sub(1);
        if k + 1 >= run.own.len() {
            out.push((j, t_alt, None));
            continue;
        }
        let (a, b) = (&run.own[k], &run.own[k + 1]);
        let course_deg = (b.x_east_m - a.x_east_m)
            .atan2(b.y_north_m - a.y_north_m)
            .to_degrees();
        // The course and speed over ground from the chord of one loop step (at most 1 s): the
        // chord's direction is the course at some instant of the step, so at most the largest
        // course rate times the step off the course at its start — the course change is widened
        // by that; the chord's speed is the mean over the step, so the speed at its start is at
        // least that less the envelope's largest change of speed over the step.
        let step_s = (b.t_s - a.t_s).max(1e-9);
        let chord_mps = (b.x_east_m - a.x_east_m).hypot(b.y_north_m - a.y_north_m) / step_s;
        let low_mps = (chord_mps - steady.max_speed_change_mps2 * step_s).max(0.0);
        let mut env = ReachEnvelope::from_state(&steady, low_mps);
        let chord_off_rad = steady.max_course_rate_radps * step_s;
        for c in &mut env.course_change_rad {
            *c = (*c + chord_off_rad).min(std::f64::consts::PI);
        }
        let start = Point2::new(a.x_east_m, a.y_north_m);
        let t0 = a.t_s;
        let mut circles: Vec<KeepOutCircle<'_>> = Vec::new();
        // The ship each circle is (`None`: an obstacle).
        let mut ship_of: Vec<Option<usize>> = Vec::new();
        for (i, track) in run.ships.iter().enumerate() {
            let scripted = matches!(
                scenario.ships.get(i).map(|s| &s.behaviour),
                Some(Behaviour::Straight | Behaviour::Course { .. })
            );
            if !scripted {
                continue;
            }
            let name = run.ship_names.get(i).cloned().unwrap_or_default();
            ship_of.push(Some(i));
            circles.push(KeepOutCircle {
                name: format!("the domain of ships[{i}] ({name})"),
                radius_m: run.domain_sum_per_ship_m.get(i).copied().unwrap_or(0.0),
                center_at: Box::new(move |t| position_on(track, t0 + t)),
            });
        }
        for (i, o) in scenario.obstacles.iter().enumerate() {
            let c = Point2::new(o.x_east_m, o.y_north_m);
            ship_of.push(None);
            circles.push(KeepOutCircle {
                name: format!("obstacles[{i}] ({}) grown by the clearance", o.name),
                radius_m: o.radius_m + run.clearance_m,
                center_at: Box::new(move |_| c),
            });
        }
        // Only the seconds before any track could have arrived, and before the run ended.
        let d = &scenario.destination;
        let horizon = env
            .seconds_before_arrival(
                &start,
                &Point2::new(d.x_east_m, d.y_north_m),
                d.arrival_tolerance_m,
            )
            .min((run.end_t_s - t0).max(0.0) as usize);
        // Shown for this entry only where the proof names this ship's domain alone.
        let proof = first_unavoidable(&env, &start, course_deg, horizon, &circles)
            .filter(|p| p.circles.len() == 1 && ship_of.get(p.circles[0]) == Some(&Some(j)));
        out.push((j, t_alt, proof));
    }
    out
}

/// A ship's position on its executed track at `t_s` (linear between samples; the last sample
/// held after the end, the first before the start).
fn position_on(track: &[cgtc_mmg::TrackPoint], t_s: f64) -> Point2<f64> {
    let k = track.partition_point(|p| p.t_s < t_s);
    match (k.checked_sub(1).and_then(|i| track.get(i)), track.get(k)) {
        (Some(a), Some(b)) if b.t_s > a.t_s => {
            let f = (t_s - a.t_s) / (b.t_s - a.t_s);
            Point2::new(
                a.x_east_m + f * (b.x_east_m - a.x_east_m),
                a.y_north_m + f * (b.y_north_m - a.y_north_m),
            )
        }
        (_, Some(p)) | (Some(p), None) => Point2::new(p.x_east_m, p.y_north_m),
        (None, None) => Point2::origin(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surprises_are_seeded_and_within_their_ranges() {
        let s = cgtc_world::Scenario::from_ron(
            r#"(name: "s", own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0,
            heading_deg: 0.0), destination: (x_east_m: 0.0, y_north_m: 20000.0,
            arrival_tolerance_m: 300.0), ships: [
              (x_east_m: 0.0, y_north_m: 12000.0, course_deg: 180.0, speed_mps: 5.0, domain_radius_m: 900.0),
              (x_east_m: 5000.0, y_north_m: 5000.0, course_deg: 270.0, speed_mps: 5.0, domain_radius_m: 900.0)])"#,
            "t",
        )
        .expect("scenario");
        let a = with_surprises(&s, 6.0, 3);
        assert_eq!(a, with_surprises(&s, 6.0, 3));
        assert_ne!(a, with_surprises(&s, 6.0, 4));
        // Head-on: closest approach at 12000 / 11 = 1091 s, so the alteration comes within
        // [60, 1091] s; by 20–90° off 180°.
        for (j, sh) in a.ships.iter().enumerate() {
            let Behaviour::Course { changes } = &sh.behaviour else {
                panic!("ship {j} not altered");
            };
            let c = changes[0];
            assert!(c.t_s >= 60.0 && c.t_s <= 1092.0, "{c:?}");
            let d = cgtc_mmg::frame::wrap_180_deg(c.course_deg - s.ships[j].course_deg).abs();
            assert!((19.5..=90.5).contains(&d), "{c:?}");
            assert_eq!(c.speed_mps, 5.0);
        }
        a.validate("t").expect("valid");
    }
}
