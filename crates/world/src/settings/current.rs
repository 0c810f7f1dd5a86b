//! The water's current (`settings.current`): uniform and steady, over the whole scenario.
//!
//! A uniform steady current leaves a ship's dynamics through the water unchanged (the water's
//! frame moves at a constant velocity, so it is inertial, and the MMG forces depend only on the
//! velocity through the water): the track over ground is the track through the water plus the
//! current times the time. The planners that know it ([`Current::known`]) lay every cell so; the
//! closed loop (`cgtc-sim`) sets every hull of the own ship with it. The other ships' courses
//! and speeds in a scenario are over ground (what a radar or AIS reports), so the current moves
//! them not at all; the static obstacles are fixed to the ground.

use serde::{Deserialize, Serialize};

/// A uniform steady current: the velocity of the water over ground (m/s, east and north; the
/// direction the water flows *to*, as a chart's set and drift).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct Current {
    /// East component of the water's velocity (m/s). Default 0.
    pub east_mps: f64,
    /// North component of the water's velocity (m/s). Default 0.
    pub north_mps: f64,
    /// The planner knows the current (`true`, default): it lays its cells over ground. `false`:
    /// the planner plans in still water and the closed loop, which sails in this current,
    /// estimates it from the own ship's position fixes and plans with the estimate.
    pub known: bool,
}

impl Default for Current {
    fn default() -> Self {
        Current {
            east_mps: 0.0,
            north_mps: 0.0,
            known: true,
        }
    }
}

/// The strongest current a scenario may give (m/s): 10 m/s (19 kn), above the strongest tidal
/// streams charted (the Saltstraumen's ≈ 20 kn maelstrom aside, rarely above 5 m/s). A current
/// at least the own ship's speed through the water is refused where the ship is known.
pub const MAX_CURRENT_MPS: f64 = 10.0;

impl Current {
    /// A current of these components, known to the planner.
    pub fn known(east_mps: f64, north_mps: f64) -> Current {
        Current {
            east_mps,
            north_mps,
            known: true,
        }
    }

    /// The same current, unknown to the planner.
    pub fn unknown(self) -> Current {
        Current {
            known: false,
            ..self
        }
    }

    /// The current's speed (m/s).
    pub fn speed_mps(&self) -> f64 {
        self.east_mps.hypot(self.north_mps)
    }

    /// Still water (both components zero).
    pub fn is_still(&self) -> bool {
        self.east_mps == 0.0 && self.north_mps == 0.0
    }

    /// The default: still water, known. (Not written when so.)
    pub fn is_default(&self) -> bool {
        *self == Current::default()
    }

    /// What the planner lays its cells with (m/s, east and north): the current where known,
    /// still water otherwise.
    pub fn planned_mps(&self) -> [f64; 2] {
        if self.known {
            [self.east_mps, self.north_mps]
        } else {
            [0.0, 0.0]
        }
    }

    /// Checks every value: `Err((field, value, requirement))` for the first out of range.
    pub fn check(&self) -> Result<(), (String, f64, String)> {
        for (f, v) in [("east_mps", self.east_mps), ("north_mps", self.north_mps)] {
            if !v.is_finite() {
                return Err((
                    format!("settings.current.{f}"),
                    v,
                    "must be a finite number of m/s".into(),
                ));
            }
        }
        let s = self.speed_mps();
        if s > MAX_CURRENT_MPS {
            return Err((
                "settings.current".into(),
                s,
                format!("is a current's speed, must be at most {MAX_CURRENT_MPS} m/s"),
            ));
        }
        Ok(())
    }
}
