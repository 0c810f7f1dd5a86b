//! The other ships as they move: each on its [`Behaviour`], advanced step by step.
//!
//! A scripted alteration ([`Behaviour::Course`]) is sailed kinematically: the course turns the
//! shorter way at `other_turn_rate_dps` and the speed changes at `other_acceleration_mps2`, the
//! position advanced by the step's mean velocity. Not an MMG model of the other ship (a
//! scenario gives another ship a speed and a domain, no hull); what the own ship's planner
//! must cope with is the alteration itself, unannounced.

use cgtc_mmg::frame::{deg_to_rad, heading_unit, wrap_180_deg, wrap_360_deg};
use cgtc_world::{Behaviour, MovingShip, SimulationSettings};
use nalgebra::{Point2, Vector2};

/// One other ship's state.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipNow {
    /// Position (m, east/north).
    pub position: Point2<f64>,
    /// Course, clockwise from north (deg, in [0, 360)).
    pub course_deg: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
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
}

impl Traffic {
    /// The ships of a scenario at t = 0.
    pub fn new(ships: &[MovingShip], settings: &SimulationSettings) -> Traffic {
        Traffic {
            ships: ships
                .iter()
                .map(|s| Moving {
                    now: ShipNow {
                        position: Point2::new(s.x_east_m, s.y_north_m),
                        course_deg: wrap_360_deg(s.course_deg),
                        speed_mps: s.speed_mps,
                    },
                    behaviour: s.behaviour.clone(),
                    next: 0,
                    target_course_deg: wrap_360_deg(s.course_deg),
                    target_speed_mps: s.speed_mps,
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

    /// Advances every ship from `t_s` by `dt_s`.
    pub fn advance(&mut self, t_s: f64, dt_s: f64) {
        for m in &mut self.ships {
            if let Behaviour::Course { changes } = &m.behaviour {
                while let Some(c) = changes.get(m.next).filter(|c| c.t_s <= t_s) {
                    m.target_course_deg = wrap_360_deg(c.course_deg);
                    m.target_speed_mps = c.speed_mps;
                    m.next += 1;
                }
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
        let mut t = Traffic::new(&[ship(Behaviour::Straight)], &settings);
        for k in 0..100 {
            t.advance(k as f64, 1.0);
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
        let mut t = Traffic::new(&[ship(course)], &settings);
        for k in 0..60 {
            t.advance(k as f64, 1.0);
        }
        // From 10 s the course turns 1°/s: 50° at 60 s.
        assert!((t.ship(0).course_deg - 50.0).abs() < 1e-9);
        for k in 60..200 {
            t.advance(k as f64, 1.0);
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
        let mut t = Traffic::new(&[s], &settings);
        t.advance(0.0, 1.0);
        assert!((t.ship(0).course_deg - 89.0).abs() < 1e-9);
        // And slowing at 0.05 m/s²: 4.95 m/s after the first second.
        assert!((t.ship(0).speed_mps - 4.95).abs() < 1e-12);
    }
}
