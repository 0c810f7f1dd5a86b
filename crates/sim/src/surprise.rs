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
