//! # cgtc-colregs — the collision regulations as a judge of tracks
//!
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
//!   than the action distance, of at least [`ColregsSettings::min_alteration_deg`] or a readily
//!   apparent reduction of speed (to `1 −` [`ColregsSettings::min_speed_reduction_ratio`] of
//!   the start speed or less: half speed, rules 8(b), 8(e)); the first alteration of course to
//!   starboard for head-on and crossing; head-on passes port to port, and a head-on ship that
//!   only slows breaks rule 14 (slowing leaves the reciprocal lines as they were); a crossing
//!   give-way ship passes astern, never crossing ahead.
//! - stand-on (crossing stand-on, being overtaken): no alteration of course and no change of
//!   speed (by [`ColregsSettings::detect_speed_ratio`]) while the range is above the
//!   action-permitted distance (rule 17(a): "keep her course and speed"), each judged where it
//!   began; in a crossing, never to port for a ship on the own port side (17(c)) unless inside
//!   the in-extremis distance (17(b)). An alteration made while
//!   another ship's duty calls for it — as give-way ship to that ship, or as its stand-on ship
//!   once action is permitted for it (17(a)(ii)) — is not held against the stand-on duty to a
//!   third ship ([`stand_on_excused`]): one manoeuvre serves every ship, and an action one
//!   ship's situation requires or permits is the departure rule 2(b) allows toward the others.
//!
//! A change of speed is read from the track where it is steady, never from a sample in a turn
//! (a ship loses speed in a turn and its governor regains it; that is no change of speed): over
//! 30 s windows of straight running whose halves agree within 1 % of the start speed, through
//! the water, with a current estimated from the track's steady start (the module `speed`;
//! `docs/colregs.md`). The report says what the first action changed
//! ([`EncounterReport::first_action_kind`]: course, speed or both); a track at constant speed
//! reports and serializes as before.
//!
//! Distances are in multiples of the domain sum of the pair, so that they scale from a large
//! ship's nautical miles to a small USV's hundreds of metres (see the settings for the defaults
//! and why).
//!
//! Why a crate of its own: a user who wants to judge the track of a planner of their own — a
//! CSV of positions and headings against a scenario's ships — should not compile a cell library
//! or a planner. The judge takes the own ship's track samples ([`TrackPoint`]) and the other
//! ships' motions (a `cgtc_world::World`), and knows nothing of cells, libraries or planners;
//! `cgtc judge SCENARIO TRACK.csv` is this crate on the command line.
//!
//! ```
//! use cgtc_colregs::{evaluate, EncounterKind, Role, TrackPoint};
//! use cgtc_world::{ColregsSettings, Scenario, World};
//!
//! // A ship 9 km dead ahead on the reciprocal course: head-on.
//! let scenario = Scenario::from_ron(
//!     r#"(
//!         name: "head-on",
//!         own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0),
//!         destination: (x_east_m: 0.0, y_north_m: 12000.0, arrival_tolerance_m: 300.0),
//!         ships: [(name: "ferry", x_east_m: 0.0, y_north_m: 9000.0, course_deg: 180.0,
//!                  speed_mps: 5.0, domain_radius_m: 900.0)],
//!     )"#,
//!     "in code",
//! )?;
//! let world = World::new(&scenario, 600.0, 600.0);
//! // The own ship stands on straight through the other at 6 m/s, never steering.
//! let track: Vec<TrackPoint> = (0..=200)
//!     .map(|k| TrackPoint::new(10.0 * k as f64, 0.0, 60.0 * k as f64, 0.0, 0.0))
//!     .collect();
//! let reports = evaluate(&world, &track, 6.0, &ColregsSettings::default());
//! assert_eq!(reports[0].kind, EncounterKind::HeadOn);
//! assert_eq!(reports[0].role, Role::GiveWay);
//! assert!(!reports[0].compliant, "a head-on ship must alter to starboard");
//! # Ok::<(), cgtc_world::WorldError>(())
//! ```
//!
//! Dependencies: `cgtc-world` (the scenario's ships and the exact closest approach),
//! `cgtc-mmg` (the frame conversions and the track sample), `nalgebra`, `serde`.
#![deny(missing_docs)]

use std::fmt;

use cgtc_mmg::frame::{bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg};
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

pub use cgtc_mmg::TrackPoint;
use cgtc_world::{closest_approach, World};
pub use cgtc_world::{ColregsSettings, PassageSettings};

mod action;
mod classify;
mod evaluate;
mod passage;
mod report;
mod speed;

use classify::range_and_tcpa;

pub use classify::{
    classify, classify_bearings, cpa, relative_bearings, stand_on_action_permitted,
    stand_on_excused, stand_on_excused_by,
};
pub use evaluate::{crossing_of_course_line, evaluate, in_action_window, passing_side};
pub use passage::{
    judge_passage, projected_approach_below, projected_approach_m, Duty, DutyCheck, PassageReport,
};
pub use report::{
    ActionKind, EncounterKind, EncounterReport, Moment, Passed, Role, SpeedChange, Violation,
};

/// A rudder angle at least this is a helm order (deg); below it the helm is amidships.
pub const RUDDER_ORDER_DEG: f64 = 0.5;

/// How far short of [`ColregsSettings::min_alteration_deg`] a measured alteration may fall and
/// still count (deg): a cell ends within 0.05° of the heading it was chosen for (the residual
/// yaw after rule 1's tolerance turns the ship by 0.007–0.047° more), so a cell chosen for 30°
/// measures 29.997°.
pub const ALTERATION_TOLERANCE_DEG: f64 = 0.05;

/// How short of [`ColregsSettings::min_speed_reduction_ratio`] a measured reduction may fall and
/// still count (a fraction of the start speed): the steady-speed test of [`SPEED_STEADY_RATIO`]
/// takes a straight run to an engine order for steady once its speed is within about that of
/// the speed ordered, so a run ordered to half speed can measure 49 % off.
pub const SPEED_REDUCTION_TOLERANCE_RATIO: f64 = 0.01;

/// A speed is measured over straight running of at least this (s): half a minute, a third of
/// a cell of the default library (≈ 97 s), so that the straight end of a turning cell holds
/// one, and long enough that a track's millimetre rounding moves the speed by 0.01 %.
pub const SPEED_WINDOW_S: f64 = 30.0;

/// A window's speed is steady when its two halves agree within this fraction of the start
/// speed: 1 %, a tenth of [`ColregsSettings::detect_speed_ratio`], so that a governor still
/// recovering from a turn (its halves differ by more until it is within about 1 % of the start
/// speed) is never read as a change of speed.
pub const SPEED_STEADY_RATIO: f64 = 0.01;

/// Half-width of the head-on cone (deg) in both β and α.
pub const HEAD_ON_DEG: f64 = 5.0;
/// A bearing farther aft than this is abaft the beam by more than 22.5° (deg).
pub const ABAFT_DEG: f64 = 112.5;
/// The overtaking ship sees the other within this of its bow (deg).
pub const OVERTAKING_BOW_DEG: f64 = 67.5;
