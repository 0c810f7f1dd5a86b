//! The other ships as they move: each on its [`Behaviour`], advanced step by step.
//!
//! A scripted alteration ([`Behaviour::Course`]) is sailed kinematically: the course turns the
//! shorter way at `other_turn_rate_dps` and the speed changes at `other_acceleration_mps2`, the
//! position advanced by the step's mean velocity.
//!
//! A rule-following ship ([`Behaviour::Colregs`]) reads the own ship every step as a seaman
//! would from its bridge, on the two ships' present velocities: it is the give-way ship where
//! the own ship bears 5°–112.5° on its starboard bow and beam (a crossing, rule 15), within 6°
//! of its bow on a reciprocal course within 10° (head-on, rule 14), or where it is faster with
//! the own ship within 22.5° of its bow on a course within 67.5° of its own (overtaking, rule
//! 13, read more narrowly than the rule's sector abaft the beam). Given way when the closest approach is below the domain sum and comes
//! in 0–600 s ([`ACT_TCPA_S`]): 30° ([`ALTERATION_DEG`]) to starboard, held until the own ship
//! is past and clear (the range opening and at least the domain sum), then back to the course
//! it had. Otherwise it stands on. The values are the example (30° at 10 minutes). Not an MMG model of the other ship (a
//! scenario gives another ship a speed and a domain, no hull); what the own ship's planner
//! must cope with is the alteration itself, unannounced.

use cgtc_mmg::frame::{
    bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg, wrap_360_deg,
};
use cgtc_world::{Behaviour, MovingShip, SimulationSettings};
use nalgebra::{Point2, Vector2};

/// A rule-following ship gives way once the closest approach comes within this (s).
pub const ACT_TCPA_S: f64 = 600.0;
/// Its alteration to starboard (deg).
pub const ALTERATION_DEG: f64 = 30.0;

/// One other ship's state.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipNow {
    /// Position (m, east/north).
    pub position: Point2<f64>,
    /// Course, clockwise from north (deg, in [0, 360)).
    pub course_deg: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// In the scene: false once a planning ship ([`Behaviour::Planner`]) has arrived and left.
    pub present: bool,
}

impl ShipNow {
    /// Velocity (m/s, east/north).
    pub fn velocity(&self) -> Vector2<f64> {
        heading_unit(deg_to_rad(self.course_deg)) * self.speed_mps
    }
}

/// Every other ship, moving.
#[derive(Debug, Clone)]
pub struct Traffic {
    ships: Vec<Moving>,
    turn_rate_dps: f64,
    acceleration_mps2: f64,
}

#[derive(Debug, Clone)]
struct Moving {
    now: ShipNow,
    behaviour: Behaviour,
    /// Index of the next scripted change not yet begun.
    next: usize,
    target_course_deg: f64,
    target_speed_mps: f64,
    /// A rule-following ship giving way: the course it resumes once clear.
    giving_way_from_deg: Option<f64>,
    /// The domain sum with the own ship (m).
    sum_m: f64,
}

impl Traffic {
    /// The ships of a scenario at t = 0; `own_domain_m` for the domain sums a rule-following
    /// ship keeps.
    pub fn new(ships: &[MovingShip], settings: &SimulationSettings, own_domain_m: f64) -> Traffic {
        Traffic {
            ships: ships
                .iter()
                .map(|s| Moving {
                    now: ShipNow {
                        position: Point2::new(s.x_east_m, s.y_north_m),
                        course_deg: wrap_360_deg(s.course_deg),
                        speed_mps: s.speed_mps,
                        present: true,
                    },
                    behaviour: s.behaviour.clone(),
                    next: 0,
                    target_course_deg: wrap_360_deg(s.course_deg),
                    target_speed_mps: s.speed_mps,
                    giving_way_from_deg: None,
                    sum_m: s.domain_radius_m + own_domain_m,
                })
                .collect(),
            turn_rate_dps: settings.other_turn_rate_dps,
            acceleration_mps2: settings.other_acceleration_mps2,
        }
    }

    /// The ships now.
    pub fn now(&self) -> impl Iterator<Item = &ShipNow> + '_ {
        self.ships.iter().map(|m| &m.now)
    }

    /// Ship `j` now.
    pub fn ship(&self, j: usize) -> &ShipNow {
        &self.ships[j].now
    }

    /// Sets ship `j`'s state: a planning ship's, which the loop sails by its own model.
    pub(crate) fn set(&mut self, j: usize, now: ShipNow) {
        self.ships[j].now = now;
    }

    /// Advances every ship from `t_s` by `dt_s`, the own ship at `own` moving at `own_v`.
    pub fn advance(&mut self, t_s: f64, dt_s: f64, own: &Point2<f64>, own_v: &Vector2<f64>) {
        for m in &mut self.ships {
            match &m.behaviour {
                Behaviour::Course { changes } => {
                    while let Some(c) = changes.get(m.next).filter(|c| c.t_s <= t_s) {
                        m.target_course_deg = wrap_360_deg(c.course_deg);
                        m.target_speed_mps = c.speed_mps;
                        m.next += 1;
                    }
                }
                Behaviour::Colregs => rule_following(m, own, own_v),
                // Sailed by its own model in the loop.
                Behaviour::Planner { .. } => continue,
                _ => {}
            }
            let v0 = m.now.velocity();
            let turn = wrap_180_deg(m.target_course_deg - m.now.course_deg);
            let max_turn = self.turn_rate_dps * dt_s;
            m.now.course_deg = wrap_360_deg(m.now.course_deg + turn.clamp(-max_turn, max_turn));
            let dv = m.target_speed_mps - m.now.speed_mps;
            let max_dv = self.acceleration_mps2 * dt_s;
            m.now.speed_mps += dv.clamp(-max_dv, max_dv);
            let v1 = m.now.velocity();
            m.now.position += (v0 + v1) * (0.5 * dt_s);
        }
    }
}

/// A rule-following ship's decision for this step (the model of [`Behaviour::Colregs`]).
fn rule_following(m: &mut Moving, own: &Point2<f64>, own_v: &Vector2<f64>) {
    let r = own - m.now.position;
    let range = r.norm();
    let w = own_v - m.now.velocity();
    let opening = r.dot(&w) > 0.0;
    if let Some(course) = m.giving_way_from_deg {
        if opening && range >= m.sum_m {
            m.target_course_deg = course;
            m.giving_way_from_deg = None;
        }
        return;
    }
    let tcpa = if w.norm_squared() > 0.0 {
        -r.dot(&w) / w.norm_squared()
    } else {
        f64::INFINITY
    };
    let dcpa = (r + w * tcpa.max(0.0)).norm();
    if !(tcpa > 0.0 && tcpa <= ACT_TCPA_S && dcpa < m.sum_m) {
        return;
    }
    let course = m.now.course_deg;
    let bearing = wrap_180_deg(rad_to_deg(bearing_rad(&m.now.position, own)) - course);
    let own_course = rad_to_deg(own_v.x.atan2(own_v.y));
    let apart = wrap_180_deg(own_course - course);
    let crossing = (5.0..=112.5).contains(&bearing);
    let head_on = bearing.abs() <= 6.0 && (apart.abs() - 180.0).abs() <= 10.0;
    let overtaking = bearing.abs() <= 22.5 && apart.abs() <= 67.5 && m.now.speed_mps > own_v.norm();
    if crossing || head_on || overtaking {
        m.giving_way_from_deg = Some(m.target_course_deg);
        m.target_course_deg = wrap_360_deg(course + ALTERATION_DEG);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgtc_world::CourseChange;

    fn ship(behaviour: Behaviour) -> MovingShip {
        MovingShip {
            name: "t".into(),
            x_east_m: 0.0,
            y_north_m: 0.0,
            course_deg: 0.0,
            speed_mps: 5.0,
            domain_radius_m: 500.0,
            behaviour,
        }
    }

    #[test]
    fn a_straight_ship_moves_on_its_course_and_a_scripted_one_turns_at_the_rate() {
        let settings = SimulationSettings::default();
        let (far, still) = (Point2::new(1.0e6, 0.0), Vector2::zeros());
        let mut t = Traffic::new(&[ship(Behaviour::Straight)], &settings, 600.0);
        for k in 0..100 {
            t.advance(k as f64, 1.0, &far, &still);
        }
        // 100 s north at 5 m/s.
        assert!((t.ship(0).position - Point2::new(0.0, 500.0)).norm() < 1e-9);
        let course = Behaviour::Course {
            changes: vec![CourseChange {
                t_s: 10.0,
                course_deg: 90.0,
                speed_mps: 5.0,
            }],
        };
        let mut t = Traffic::new(&[ship(course)], &settings, 600.0);
        for k in 0..60 {
            t.advance(k as f64, 1.0, &far, &still);
        }
        // From 10 s the course turns 1°/s: 50° at 60 s.
        assert!((t.ship(0).course_deg - 50.0).abs() < 1e-9);
        for k in 60..200 {
            t.advance(k as f64, 1.0, &far, &still);
        }
        assert!((t.ship(0).course_deg - 90.0).abs() < 1e-9);
        // Turning the shorter way: from 90° to 350° is 100° to port.
        let back = Behaviour::Course {
            changes: vec![CourseChange {
                t_s: 0.0,
                course_deg: 350.0,
                speed_mps: 2.0,
            }],
        };
        let mut s = ship(back);
        s.course_deg = 90.0;
        let mut t = Traffic::new(&[s], &settings, 600.0);
        t.advance(0.0, 1.0, &far, &still);
        assert!((t.ship(0).course_deg - 89.0).abs() < 1e-9);
        // And slowing at 0.05 m/s²: 4.95 m/s after the first second.
        assert!((t.ship(0).speed_mps - 4.95).abs() < 1e-12);
    }

    #[test]
    fn a_rule_following_ship_head_on_gives_way_at_ten_minutes_and_resumes_when_clear() {
        // Head-on: the other 12 000 m ahead, south at 5 m/s; the own ship north at 6 m/s, the
        // domains 900 + 600 m. Closing at 11 m/s the closest approach (0 m) comes 600 s ahead
        // once the range is 6600 m: at t = (12 000 − 6600) / 11 = 490.9 s. The first step at
        // or after it (t = 491 s) sets 210° and turns 1° that second.
        let settings = SimulationSettings::default();
        let mut s = ship(Behaviour::Colregs);
        s.y_north_m = 12_000.0;
        s.course_deg = 180.0;
        s.domain_radius_m = 900.0;
        let mut t = Traffic::new(&[s], &settings, 600.0);
        let own_v = Vector2::new(0.0, 6.0);
        for k in 0..=491 {
            let own = Point2::new(0.0, 6.0 * k as f64);
            if k == 491 {
                assert_eq!(t.ship(0).course_deg, 180.0, "no alteration before 490.9 s");
            }
            t.advance(k as f64, 1.0, &own, &own_v);
        }
        assert!(
            (t.ship(0).course_deg - 181.0).abs() < 1e-9,
            "{}",
            t.ship(0).course_deg
        );
        // Held at 210° until the own ship is past and clear, then back to 180°.
        let mut k = 492;
        while t.ships[0].giving_way_from_deg.is_some() && k < 5000 {
            let own = Point2::new(0.0, 6.0 * k as f64);
            t.advance(k as f64, 1.0, &own, &own_v);
            k += 1;
        }
        assert!(k < 5000, "never resumed");
        let own = Point2::new(0.0, 6.0 * k as f64);
        let r = own - t.ship(0).position;
        assert!(r.norm() >= 1500.0 && r.dot(&(own_v - t.ship(0).velocity())) > 0.0);
        assert_eq!(t.ships[0].target_course_deg, 180.0);
    }
}
