//! The collision regulations (COLREGs rules 8 and 13–17) in the form a planner and an auditor
//! need: each ship that poses a risk is classified once, from the start, by relative bearing and
//! aspect; its role fixes what the own ship must do; and a finished track is judged against those
//! duties ([`evaluate`]), independently of how the track was made.
//!
//! Classification (thresholds from the public traffic generator summarised in
//! `shared/reference/encounters-and-planners.md`): β is the target's bearing relative to the own
//! heading, α the own ship's bearing relative to the target's course, both in (−180°, 180°].
//! Tested in this order: being overtaken (|β| > 112.5°, |α| ≤ 67.5°), overtaking (|α| > 112.5°,
//! |β| ≤ 67.5°), head-on (|β| ≤ 5°, |α| ≤ 5°), crossing give-way (0 < β < 112.5°, −112.5° < α ≤
//! 5°), crossing stand-on (0 < α < 112.5°, −112.5° < β ≤ 5°). A risky ship none of these fits
//! (nearly reciprocal courses just outside the head-on cone) is `Ambiguous`: the own ship keeps
//! out of its way, on either side, as rule 2's ordinary practice of seamen asks.
//!
//! A ship poses a risk when, on the courses at t = 0, its closest approach is below the sum of
//! the domains within [`ColregsSettings::risk_horizon_s`].
//!
//! Duties judged (the reading most evaluation schemes use):
//! - give-way (head-on, crossing give-way, overtaking, ambiguous): a first action, begun farther
//!   than the action distance, of at least [`ColregsSettings::min_alteration_deg`]; to starboard
//!   for head-on and crossing; head-on passes port to port; a crossing give-way ship passes astern,
//!   never crossing ahead.
//! - stand-on (crossing stand-on, being overtaken): no alteration while the range is above the
//!   action-permitted distance (rule 17(a)); in a crossing, never to port for a ship on the own
//!   port side (17(c)) unless inside the in-extremis distance (17(b)). An alteration made while
//!   another ship's duty calls for it — as give-way ship to that ship, or as its stand-on ship
//!   once action is permitted for it (17(a)(ii)) — is not held against the stand-on duty to a
//!   third ship ([`stand_on_excused`]): one manoeuvre serves every ship, and an action one
//!   ship's situation requires or permits is the departure rule 2(b) allows toward the others.
//!
//! Distances are in multiples of the domain sum of the pair, so that they scale from a large
//! ship's nautical miles to a small USV's hundreds of metres (see the settings for the defaults
//! and why).
//!
//! A public module, not flattened into the crate root: the classifier and the evaluator are a
//! toolkit a user reaches into (classify one pair, judge the track of a planner of their own),
//! and `classify`, `evaluate`, `cpa` or `HEAD_ON_DEG` read as the rules' terms only under
//! `colregs::`. The report types every plan carries ([`EncounterReport`], [`EncounterKind`],
//! [`Role`], [`Passed`], [`Violation`]) and [`ColregsSettings`] are re-exported at the root too.

use std::fmt;

use cgtc_mmg::frame::{bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg};
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::world::{closest_approach, World};

mod classify;
mod evaluate;
mod report;

use classify::range_and_tcpa;

pub use classify::{
    classify, classify_bearings, cpa, relative_bearings, stand_on_action_permitted,
    stand_on_excused,
};
pub use evaluate::{crossing_of_course_line, evaluate, in_action_window};
pub use report::{EncounterKind, EncounterReport, Passed, Role, Violation};

/// A rudder angle at least this is a helm order (deg); below it the helm is amidships.
pub const RUDDER_ORDER_DEG: f64 = 0.5;

/// How far short of [`ColregsSettings::min_alteration_deg`] a measured alteration may fall and
/// still count (deg): a cell ends within 0.05° of the heading it was chosen for (the residual
/// yaw after rule 1's tolerance turns the ship by 0.007–0.047° more), so a cell chosen for 30°
/// measures 29.997°.
pub const ALTERATION_TOLERANCE_DEG: f64 = 0.05;

/// Half-width of the head-on cone (deg) in both β and α.
pub const HEAD_ON_DEG: f64 = 5.0;
/// A bearing farther aft than this is abaft the beam by more than 22.5° (deg).
pub const ABAFT_DEG: f64 = 112.5;
/// The overtaking ship sees the other within this of its bow (deg).
pub const OVERTAKING_BOW_DEG: f64 = 67.5;

/// The COLREGs settings of a scenario (`settings.colregs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct ColregsSettings {
    /// Judge and plan by the rules (true) or by safety alone (false).
    pub enabled: bool,
    /// A ship poses a risk when its closest approach on the courses at t = 0 falls below the
    /// domain sum within this time (s). 40 min: the encounters people test have TCPA 10–30 min.
    pub risk_horizon_s: f64,
    /// The give-way ship's first action must begin while the range is above this many domain
    /// sums (rules 8, 16: "early"). 3 × (600 + 900) m = 4.5 km ≈ 2.4 nmi, the open-sea figure of
    /// the evaluation schemes, and for a 6 m/s ship about 12 min before a head-on collision.
    pub action_distance_ratio: f64,
    /// ... or, where ships close slowly (overtaking), while the time to the closest approach on
    /// the courses of that moment is still above this (s): 8 min, the time a 6 m/s ship needs
    /// to close 4.5 km head-on at 9.4 m/s. Either makes an action early.
    pub action_tcpa_s: f64,
    /// Where the encounter already begins inside the action distance and the action TCPA (a
    /// ship met late, or a plan made late), acting early is no longer possible and the duty is
    /// to act at once: a first action whose helm order comes within this time of the track's
    /// start (s) is not late. 30 s: a watch officer's reaction time, and a quarter of the time
    /// one cell of the default library takes.
    pub immediate_action_s: f64,
    /// The stand-on ship may act alone once the range is below this many domain sums (rule
    /// 17(a)(ii)); 2 × 1.5 km = 3 km.
    pub action_permitted_ratio: f64,
    /// ... or once the time to the closest approach on the present courses is below this (s):
    /// 5 min, so that a fast ship closing from astern, which covers 3 km in little time, leaves
    /// the stand-on ship room to act.
    pub permitted_tcpa_s: f64,
    /// Inside this many domain sums any action that avoids collision is allowed (rule 17(b)).
    pub in_extremis_ratio: f64,
    /// Smallest first alteration that is "readily apparent" (deg, rule 8(b)).
    pub min_alteration_deg: f64,
    /// A heading off the start heading by this much counts as an action (deg).
    pub detect_deg: f64,
    /// Cost of a port turn where starboard is required (in cell radii R).
    pub port_turn_weight: f64,
    /// Cost of crossing ahead of a crossing give-way ship's target, or passing head-on
    /// starboard to starboard (R).
    pub wrong_side_weight: f64,
    /// Cost of a late or too small first action (R).
    pub late_or_small_weight: f64,
    /// Cost of a stand-on ship's alteration before action is permitted, or of a port turn for
    /// a ship on its port side (R, each).
    pub stand_on_weight: f64,
}

impl Default for ColregsSettings {
    fn default() -> Self {
        ColregsSettings {
            enabled: true,
            risk_horizon_s: 2400.0,
            action_distance_ratio: 3.0,
            action_tcpa_s: 480.0,
            immediate_action_s: 30.0,
            action_permitted_ratio: 2.0,
            permitted_tcpa_s: 300.0,
            in_extremis_ratio: 1.25,
            min_alteration_deg: 30.0,
            detect_deg: 5.0,
            port_turn_weight: 50.0,
            wrong_side_weight: 50.0,
            late_or_small_weight: 20.0,
            stand_on_weight: 30.0,
        }
    }
}

impl ColregsSettings {
    /// Range checks; `Err((field, value, requirement))`.
    pub fn check(&self) -> Result<(), (String, f64, String)> {
        let bad = |f: &str, v: f64, r: &str| Err((format!("settings.colregs.{f}"), v, r.into()));
        let fields = [
            ("risk_horizon_s", self.risk_horizon_s),
            ("action_distance_ratio", self.action_distance_ratio),
            ("action_permitted_ratio", self.action_permitted_ratio),
            ("action_tcpa_s", self.action_tcpa_s),
            ("immediate_action_s", self.immediate_action_s),
            ("permitted_tcpa_s", self.permitted_tcpa_s),
            ("in_extremis_ratio", self.in_extremis_ratio),
            ("min_alteration_deg", self.min_alteration_deg),
            ("detect_deg", self.detect_deg),
        ];
        let weights = [
            ("port_turn_weight", self.port_turn_weight),
            ("wrong_side_weight", self.wrong_side_weight),
            ("late_or_small_weight", self.late_or_small_weight),
            ("stand_on_weight", self.stand_on_weight),
        ];
        for (f, v) in fields.into_iter().chain(weights) {
            if !v.is_finite() || v < 0.0 {
                return bad(f, v, "must be a finite number, not negative");
            }
        }
        if self.risk_horizon_s <= 0.0 || self.risk_horizon_s > 86_400.0 {
            return bad(
                "risk_horizon_s",
                self.risk_horizon_s,
                "must be above 0 and at most 86400 s (one day)",
            );
        }
        if self.immediate_action_s > 600.0 {
            return bad(
                "immediate_action_s",
                self.immediate_action_s,
                "must be at most 600 s (ten minutes is not at once)",
            );
        }
        if self.in_extremis_ratio < 1.0 {
            return bad(
                "in_extremis_ratio",
                self.in_extremis_ratio,
                "must be at least 1 (the domain sum itself)",
            );
        }
        if self.action_permitted_ratio < self.in_extremis_ratio {
            return bad(
                "action_permitted_ratio",
                self.action_permitted_ratio,
                "must be at least in_extremis_ratio",
            );
        }
        if self.action_distance_ratio < self.action_permitted_ratio {
            return bad(
                "action_distance_ratio",
                self.action_distance_ratio,
                "must be at least action_permitted_ratio",
            );
        }
        if self.min_alteration_deg > 90.0 {
            return bad(
                "min_alteration_deg",
                self.min_alteration_deg,
                "must be at most 90 (one cell's turn)",
            );
        }
        if self.detect_deg > 45.0 {
            return bad("detect_deg", self.detect_deg, "must be at most 45");
        }
        for (f, v) in weights {
            if v > 1000.0 {
                return bad(f, v, "a weight must be at most 1000 (cell radii)");
            }
        }
        Ok(())
    }
}
