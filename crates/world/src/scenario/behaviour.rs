//! What another ship does in the closed loop (`cgtc-sim`): its [`Behaviour`].

use serde::{Deserialize, Serialize};

use super::check::Check;
use crate::error::WorldError;

/// What another ship does in the closed loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub enum Behaviour {
    /// Course and speed kept (what the planners predict).
    #[default]
    Straight,
    /// Scripted alterations: at each change's time the ship begins to turn onto its course
    /// (the shorter way, at `settings.simulation.other_turn_rate_dps`) and to change to its
    /// speed (at `other_acceleration_mps2`); unannounced to the own ship.
    Course {
        /// The alterations, their times increasing.
        changes: Vec<CourseChange>,
    },
    /// A rule-following ship toward the own ship: where it is the give-way ship (the own ship
    /// crossing from its starboard, head-on, or being overtaken by it) and the two are on a
    /// collision course, it alters once the time to the closest approach is 10 minutes — to
    /// starboard (away from the own ship when it overtakes), at least 30° and as much more (to
    /// 90°) as passing well clear takes — holds until the own ship is past and clear, then
    /// resumes its course; otherwise (the own ship overtaking it included) it stands on
    /// (`cgtc-sim`'s `traffic` says the model and its values).
    Colregs,
    /// The ship runs cgtc itself: it sails by the MMG model (the own ship's vessel at this
    /// ship's speed, its cells built for that speed), plans for `destination` with the search
    /// planner as the own ship does, sees the own ship and every other ship, and replans as
    /// the own ship does (`cgtc-sim`'s `agents` says the model). Its `course_deg` is its start
    /// heading; once arrived it leaves the scene. In a geographic scenario the destination is in
    /// the plane's metres from the origin.
    Planner {
        /// Where the ship is bound.
        destination: super::Destination,
    },
}

impl Behaviour {
    /// True for [`Behaviour::Straight`].
    pub fn is_straight(&self) -> bool {
        matches!(self, Behaviour::Straight)
    }

    /// Checks ship `i`'s behaviour: times finite, not negative and increasing, courses finite
    /// within ten turns, speeds not negative and at most `max_speed_mps`.
    pub(super) fn check(&self, c: &Check, i: usize, max_speed_mps: f64) -> Result<(), WorldError> {
        if let Behaviour::Planner { destination: d } = self {
            let f = |name: &str| format!("ships[{i}].behaviour.destination.{name}");
            c.coordinate(f("x_east_m"), d.x_east_m)?;
            c.coordinate(f("y_north_m"), d.y_north_m)?;
            c.positive(f("arrival_tolerance_m"), d.arrival_tolerance_m)?;
            return Ok(());
        }
        let Behaviour::Course { changes } = self else {
            return Ok(());
        };
        let mut last = f64::NEG_INFINITY;
        for (k, ch) in changes.iter().enumerate() {
            let f = |name: &str| format!("ships[{i}].behaviour.changes[{k}].{name}");
            c.non_negative(f("t_s"), ch.t_s)?;
            c.coordinate(f("t_s"), ch.t_s)?;
            if ch.t_s <= last {
                return Err(c.err(f("t_s"), ch.t_s, "times must increase"));
            }
            last = ch.t_s;
            c.finite(f("course_deg"), ch.course_deg)?;
            if ch.course_deg.abs() > 3600.0 {
                return Err(c.err(
                    f("course_deg"),
                    ch.course_deg,
                    "must be within ±3600° (ten turns)",
                ));
            }
            c.non_negative(f("speed_mps"), ch.speed_mps)?;
            if ch.speed_mps > max_speed_mps {
                return Err(c.err(
                    f("speed_mps"),
                    ch.speed_mps,
                    "must be at most settings.max_ship_speed_mps",
                ));
            }
        }
        Ok(())
    }
}

/// One scripted alteration of [`Behaviour::Course`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CourseChange {
    /// When the alteration begins (s from the scenario's start).
    pub t_s: f64,
    /// The new course, clockwise from north (deg).
    pub course_deg: f64,
    /// The new speed (m/s).
    pub speed_mps: f64,
}
