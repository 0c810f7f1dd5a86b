//! The COLREGs settings of a scenario (`settings.colregs`), with their defaults and range
//! checks: read by the judge (`cgtc-colregs`) and by a planner that plans to the rules. They live
//! here, with every other setting a scenario holds, so that a scenario reads without the judge.

use serde::{Deserialize, Serialize};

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
