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

use std::fmt;

use cgtc_mmg::frame::{bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg};
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::world::{closest_approach, World};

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

/// The kind of an encounter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum EncounterKind {
    /// No risk of collision on the courses at t = 0.
    NoRisk,
    /// Reciprocal courses (rule 14).
    HeadOn,
    /// The other ship on the own starboard side (rule 15): the own ship gives way.
    CrossingGiveWay,
    /// The other ship on the own port side (rule 15, 17): the own ship stands on.
    CrossingStandOn,
    /// The own ship overtakes (rule 13): it gives way.
    Overtaking,
    /// The own ship is being overtaken (rule 13, 17): it stands on.
    Overtaken,
    /// A risk that none of the sectors fits: the own ship keeps out of the way on either side.
    Ambiguous,
}

/// The own ship's duty.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Role {
    /// No duty.
    None,
    /// Keep out of the way.
    GiveWay,
    /// Keep course and speed.
    StandOn,
}

impl EncounterKind {
    /// The own ship's role in this kind.
    pub fn role(self) -> Role {
        match self {
            EncounterKind::NoRisk => Role::None,
            EncounterKind::HeadOn
            | EncounterKind::CrossingGiveWay
            | EncounterKind::Overtaking
            | EncounterKind::Ambiguous => Role::GiveWay,
            EncounterKind::CrossingStandOn | EncounterKind::Overtaken => Role::StandOn,
        }
    }
    /// True when the first action must be to starboard.
    pub fn starboard_required(self) -> bool {
        matches!(self, EncounterKind::HeadOn | EncounterKind::CrossingGiveWay)
    }
}

/// How the own ship passed the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Passed {
    /// The other ship passed on the own port side.
    Port,
    /// The other ship passed on the own starboard side.
    Starboard,
    /// The own ship crossed the other's course line ahead of it.
    Ahead,
    /// The own ship crossed the other's course line astern of it.
    Astern,
}

/// A rule the track broke.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "rule")]
#[non_exhaustive]
pub enum Violation {
    /// The distance fell below the domain sum (rule 8(d), and safety).
    DomainEntered {
        /// Smallest distance (m).
        distance_m: f64,
        /// Domain sum (m).
        required_m: f64,
    },
    /// A give-way ship that never acted.
    NoAction,
    /// The first action began inside the action distance and the action TCPA (rules 8, 16).
    LateAction {
        /// Range when it began (m).
        range_m: f64,
        /// The action distance (m).
        action_distance_m: f64,
    },
    /// The first alteration was smaller than readily apparent (rule 8(b)).
    NotSubstantial {
        /// Its size (deg).
        alteration_deg: f64,
    },
    /// A first alteration to port where starboard is required (rules 14, 15).
    PortTurn {
        /// Its size (deg, negative).
        alteration_deg: f64,
    },
    /// A crossing give-way ship crossed ahead of the other (rule 15).
    CrossedAhead,
    /// Head-on ships passed starboard to starboard (rule 14).
    StarboardToStarboard,
    /// The stand-on ship altered before action was permitted (rule 17(a)).
    StandOnActedEarly {
        /// Range when it altered (m).
        range_m: f64,
        /// The action-permitted distance (m).
        permitted_m: f64,
    },
    /// The stand-on ship altered to port for a ship on its port side (rule 17(c)).
    PortTurnForPortShip,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::DomainEntered {
                distance_m,
                required_m,
            } => write!(
                f,
                "rule 8(d): came within {distance_m:.0} m, the domains need {required_m:.0} m"
            ),
            Violation::NoAction => write!(f, "rule 16: the give-way ship took no action"),
            Violation::LateAction {
                range_m,
                action_distance_m,
            } => write!(
                f,
                "rules 8/16: first action at {range_m:.0} m, inside the action distance {action_distance_m:.0} m and the action TCPA"
            ),
            Violation::NotSubstantial { alteration_deg } => write!(
                f,
                "rule 8(b): first alteration {alteration_deg:+.1}° is not readily apparent"
            ),
            Violation::PortTurn { alteration_deg } => write!(
                f,
                "rules 14/15: first alteration {alteration_deg:+.1}° to port, starboard required"
            ),
            Violation::CrossedAhead => write!(f, "rule 15: crossed ahead of the give-way target"),
            Violation::StarboardToStarboard => {
                write!(f, "rule 14: passed starboard to starboard")
            }
            Violation::StandOnActedEarly {
                range_m,
                permitted_m,
            } => write!(
                f,
                "rule 17(a): the stand-on ship altered at {range_m:.0} m, before action is permitted ({permitted_m:.0} m or the permitted TCPA)"
            ),
            Violation::PortTurnForPortShip => write!(
                f,
                "rule 17(c): altered to port for a ship on the own port side"
            ),
        }
    }
}

/// One encounter as judged on a track.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EncounterReport {
    /// Index into the scenario's ships.
    pub ship: usize,
    /// Kind at t = 0.
    #[serde(rename = "type")]
    pub kind: EncounterKind,
    /// The own ship's role.
    pub role: Role,
    /// Closest approach on the courses at t = 0 (m) and its time (s).
    pub initial_dcpa_m: f64,
    /// Time of that closest approach (s).
    pub initial_tcpa_s: f64,
    /// When the own ship's first action began (s); `None` if it did not act before the
    /// closest approach.
    pub first_action_t_s: Option<f64>,
    /// Its size: the largest heading deviation from the start heading on the same side before
    /// the closest approach (deg, + starboard).
    pub first_action_deg: Option<f64>,
    /// Smallest distance between the ships on the track (m).
    pub min_distance_m: f64,
    /// How the ships passed.
    pub passed: Option<Passed>,
    /// No violation.
    pub compliant: bool,
    /// The rules broken.
    pub violations: Vec<Violation>,
}

/// Relative bearings (β of the target from the own ship, α of the own ship from the target), deg.
pub fn relative_bearings(
    own: &Point2<f64>,
    own_heading_deg: f64,
    target: &Point2<f64>,
    target_course_deg: f64,
) -> (f64, f64) {
    let beta = wrap_180_deg(rad_to_deg(bearing_rad(own, target)) - own_heading_deg);
    let alpha = wrap_180_deg(rad_to_deg(bearing_rad(target, own)) - target_course_deg);
    (beta, alpha)
}

/// The sector rules of the module docs, for a ship known to pose a risk.
pub fn classify_bearings(beta_deg: f64, alpha_deg: f64) -> EncounterKind {
    let (b, a) = (beta_deg, alpha_deg);
    if b.abs() > ABAFT_DEG && a.abs() <= OVERTAKING_BOW_DEG {
        EncounterKind::Overtaken
    } else if a.abs() > ABAFT_DEG && b.abs() <= OVERTAKING_BOW_DEG {
        EncounterKind::Overtaking
    } else if b.abs() <= HEAD_ON_DEG && a.abs() <= HEAD_ON_DEG {
        EncounterKind::HeadOn
    } else if b > 0.0 && b < ABAFT_DEG && a > -ABAFT_DEG && a <= HEAD_ON_DEG {
        EncounterKind::CrossingGiveWay
    } else if a > 0.0 && a < ABAFT_DEG && b > -ABAFT_DEG && b <= HEAD_ON_DEG {
        EncounterKind::CrossingStandOn
    } else {
        EncounterKind::Ambiguous
    }
}

/// Closest approach of two constant velocities from relative position `p` (target − own) and
/// relative velocity `w` (target − own): (DCPA m, TCPA s; 0 when the distance only opens).
pub fn cpa(p: &Vector2<f64>, w: &Vector2<f64>) -> (f64, f64) {
    let w2 = w.norm_squared();
    let tcpa = if w2 > 0.0 {
        (-p.dot(w) / w2).max(0.0)
    } else {
        0.0
    };
    ((p + w * tcpa).norm(), tcpa)
}

/// Rule 17(a)(ii): whether the own ship (at `here` on `heading_deg` at `own_speed_mps`, at
/// `t_s`) may act as the stand-on ship of ship `j`: within the action-permitted distance
/// (`action_permitted_ratio` × the domain sum) or the permitted TCPA.
pub fn stand_on_action_permitted(
    world: &World,
    j: usize,
    here: &Point2<f64>,
    heading_deg: f64,
    own_speed_mps: f64,
    t_s: f64,
    settings: &ColregsSettings,
) -> bool {
    let s = &world.ships()[j];
    let q = s.position_at(t_s) - here;
    let w = s.velocity - heading_unit(deg_to_rad(heading_deg)) * own_speed_mps;
    q.norm() <= settings.action_permitted_ratio * world.domain_sum_m(j)
        || cpa(&q, &w).1 <= settings.permitted_tcpa_s
}

/// Whether an alteration begun at `t_s` (at `here`, on `heading_deg`) is excused toward the
/// stand-on ship `j` by a duty to another ship `k` whose closest approach (on the courses at
/// t = 0, `kinds[k].2`) is still ahead: `k` is a ship the own ship gives way to, or one it
/// stands on for and may already act for (rule 17(a)(ii)). One manoeuvre serves every ship;
/// an action one ship's situation requires or permits is no breach of the stand-on duty to
/// another (rule 2(b)). The search and the evaluator both judge by this.
#[allow(clippy::too_many_arguments)]
pub fn stand_on_excused(
    world: &World,
    kinds: &[(EncounterKind, f64, f64)],
    j: usize,
    here: &Point2<f64>,
    heading_deg: f64,
    own_speed_mps: f64,
    t_s: f64,
    settings: &ColregsSettings,
) -> bool {
    kinds.iter().enumerate().any(|(k, (other, _, tcpa0))| {
        k != j
            && *tcpa0 >= t_s
            && match other.role() {
                Role::GiveWay => true,
                Role::StandOn => stand_on_action_permitted(
                    world,
                    k,
                    here,
                    heading_deg,
                    own_speed_mps,
                    t_s,
                    settings,
                ),
                Role::None => false,
            }
    })
}

/// The encounter with ship `j` at t = 0 for an own ship at `own` with heading and speed.
pub fn classify(
    world: &World,
    j: usize,
    own: &Point2<f64>,
    own_heading_deg: f64,
    own_speed_mps: f64,
    settings: &ColregsSettings,
) -> (EncounterKind, f64, f64) {
    let s = &world.ships()[j];
    let p = s.start - own;
    let w = s.velocity - heading_unit(deg_to_rad(own_heading_deg)) * own_speed_mps;
    let (dcpa, tcpa) = cpa(&p, &w);
    if dcpa >= world.domain_sum_m(j) || tcpa > settings.risk_horizon_s {
        return (EncounterKind::NoRisk, dcpa, tcpa);
    }
    let (beta, alpha) = relative_bearings(own, own_heading_deg, &s.start, s.course_deg);
    (classify_bearings(beta, alpha), dcpa, tcpa)
}

/// Judges a track (samples `(t s absolute, x m, y m, heading deg, rudder deg)`, starting at
/// t = 0 on a steady course at `own_speed_mps`) against the duties toward every ship.
pub fn evaluate(
    world: &World,
    track: &[[f64; 5]],
    own_speed_mps: f64,
    settings: &ColregsSettings,
) -> Vec<EncounterReport> {
    let Some(first) = track.first() else {
        return Vec::new();
    };
    let start = Point2::new(first[1], first[2]);
    let psi0 = first[3];
    let kinds: Vec<(EncounterKind, f64, f64)> = (0..world.ships().len())
        .map(|j| classify(world, j, &start, psi0, own_speed_mps, settings))
        .collect();
    let mut out = Vec::new();
    for (j, &(kind, dcpa0, tcpa0)) in kinds.iter().enumerate() {
        let s = &world.ships()[j];
        let sum = world.domain_sum_m(j);
        // Exact closest approach on the track.
        let (mut dmin, mut t_cpa, mut seg_cpa) = (f64::INFINITY, first[0], 0usize);
        for (i, w) in track.windows(2).enumerate() {
            let (d, t) = closest_approach(
                &Point2::new(w[0][1], w[0][2]),
                &Point2::new(w[1][1], w[1][2]),
                w[0][0],
                w[1][0],
                &s.start,
                &s.velocity,
            );
            if d < dmin {
                (dmin, t_cpa, seg_cpa) = (d, t, i);
            }
        }
        if track.len() == 1 {
            dmin = (start - s.start).norm();
        }
        let mut violations = Vec::new();
        if dmin < sum {
            violations.push(Violation::DomainEntered {
                distance_m: dmin,
                required_m: sum,
            });
        }
        // The first action before the closest approach, and its size.
        let dev = |p: &[f64; 5]| wrap_180_deg(p[3] - psi0);
        let before: Vec<&[f64; 5]> = track.iter().filter(|p| p[0] <= t_cpa).collect();
        let first_i = before
            .iter()
            .position(|p| dev(p).abs() >= settings.detect_deg);
        let (first_t, first_deg, first_range, first_tcpa, excused) = match first_i {
            Some(i) => {
                let sign = dev(before[i]).signum();
                let size = before[i..]
                    .iter()
                    .map(|p| dev(p))
                    .filter(|d| d.signum() == sign)
                    .fold(0.0f64, |m, d| if d.abs() > m.abs() { d } else { m });
                // The action began with the helm order: the first sample of the last rudder
                // rising edge at or before sample i (a rudder of at least RUDDER_ORDER_DEG),
                // or sample i itself when the rudder never rose.
                let begin = (1..=i)
                    .rev()
                    .find(|&k| {
                        before[k][4].abs() >= RUDDER_ORDER_DEG
                            && before[k - 1][4].abs() < RUDDER_ORDER_DEG
                    })
                    .map_or(before[i], |k| before[k]);
                let t_begin = begin[0];
                let here = Point2::new(begin[1], begin[2]);
                let q = s.position_at(t_begin) - here;
                let w = s.velocity - heading_unit(deg_to_rad(begin[3])) * own_speed_mps;
                let excused = stand_on_excused(
                    world,
                    &kinds,
                    j,
                    &here,
                    begin[3],
                    own_speed_mps,
                    t_begin,
                    settings,
                );
                (Some(t_begin), Some(size), q.norm(), cpa(&q, &w).1, excused)
            }
            None => (None, None, f64::INFINITY, f64::INFINITY, false),
        };
        // How the ships passed.
        let passed = {
            let seg = &track[seg_cpa.min(track.len() - 1)];
            let u = heading_unit(deg_to_rad(seg[3]));
            let own_at = {
                // Own position at the closest approach, on its segment.
                let a = &track[seg_cpa.min(track.len() - 1)];
                let b = &track[(seg_cpa + 1).min(track.len() - 1)];
                let f = if b[0] > a[0] {
                    ((t_cpa - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                Point2::new(a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f)
            };
            let q = s.position_at(t_cpa) - own_at;
            let stbd = Vector2::new(u.y, -u.x);
            let side = if q.dot(&stbd) > 0.0 {
                Passed::Starboard
            } else {
                Passed::Port
            };
            match kind {
                EncounterKind::CrossingGiveWay | EncounterKind::CrossingStandOn => {
                    crossing_of_course_line(track, s.start, s.velocity).unwrap_or(side)
                }
                _ => side,
            }
        };
        let action_distance = settings.action_distance_ratio * sum;
        let permitted = settings.action_permitted_ratio * sum;
        let extremis = settings.in_extremis_ratio * sum;
        match kind.role() {
            Role::GiveWay => match (first_t, first_deg) {
                (None, _) | (_, None) => {
                    if dmin < settings.action_distance_ratio * sum {
                        violations.push(Violation::NoAction);
                    }
                }
                (Some(_), Some(size)) => {
                    if first_range < action_distance && first_tcpa < settings.action_tcpa_s {
                        violations.push(Violation::LateAction {
                            range_m: first_range,
                            action_distance_m: action_distance,
                        });
                    }
                    if size.abs() < settings.min_alteration_deg - ALTERATION_TOLERANCE_DEG {
                        violations.push(Violation::NotSubstantial {
                            alteration_deg: size,
                        });
                    }
                    if kind.starboard_required() && size < 0.0 {
                        violations.push(Violation::PortTurn {
                            alteration_deg: size,
                        });
                    }
                }
            },
            Role::StandOn => {
                if let (Some(_), Some(size)) = (first_t, first_deg) {
                    // A duty to another ship at that time excuses the alteration.
                    if first_range > permitted && first_tcpa > settings.permitted_tcpa_s && !excused
                    {
                        violations.push(Violation::StandOnActedEarly {
                            range_m: first_range,
                            permitted_m: permitted,
                        });
                    }
                    if kind == EncounterKind::CrossingStandOn
                        && size < 0.0
                        && first_range > extremis
                        && !excused
                    {
                        violations.push(Violation::PortTurnForPortShip);
                    }
                }
            }
            Role::None => {}
        }
        match (kind, passed) {
            (EncounterKind::CrossingGiveWay, Passed::Ahead) => {
                violations.push(Violation::CrossedAhead)
            }
            (EncounterKind::HeadOn, Passed::Starboard) => {
                violations.push(Violation::StarboardToStarboard)
            }
            _ => {}
        }
        out.push(EncounterReport {
            ship: j,
            kind,
            role: kind.role(),
            initial_dcpa_m: dcpa0,
            initial_tcpa_s: tcpa0,
            first_action_t_s: first_t,
            first_action_deg: first_deg,
            min_distance_m: dmin,
            passed: Some(passed),
            compliant: violations.is_empty(),
            violations,
        });
    }
    out
}

/// Where the own track first crosses the course line of a ship (`start`, `velocity`): ahead of
/// it or astern. `None` if it never does.
pub fn crossing_of_course_line(
    track: &[[f64; 5]],
    start: Point2<f64>,
    velocity: Vector2<f64>,
) -> Option<Passed> {
    let speed = velocity.norm();
    if speed <= 0.0 {
        return None;
    }
    let v = velocity / speed;
    let rel = |p: &[f64; 5]| Point2::new(p[1], p[2]) - (start + velocity * p[0]);
    let cross = |r: &Vector2<f64>| v.x * r.y - v.y * r.x;
    for w in track.windows(2) {
        let (r0, r1) = (rel(&w[0]), rel(&w[1]));
        let (c0, c1) = (cross(&r0), cross(&r1));
        if c0 == 0.0 || c0.signum() != c1.signum() {
            let f = if c0 == c1 { 0.0 } else { c0 / (c0 - c1) };
            let along = (r0 + (r1 - r0) * f).dot(&v);
            return Some(if along > 0.0 {
                Passed::Ahead
            } else {
                Passed::Astern
            });
        }
    }
    None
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
