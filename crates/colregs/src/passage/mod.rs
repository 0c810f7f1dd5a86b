//! The judge of the whole passage: per ship that poses a risk, every duty the rules lay on the
//! own ship from the start until the ship is past and clear, each with its rule, the time it was
//! measured and the value measured — not only the first action and the passing side
//! ([`crate::evaluate`]), but whether the ships were ever on a collision course once near,
//! whether the new course was held, whether the own ship turned back toward the other before it
//! was clear.
//!
//! The duties and their numbers (the settings are [`PassageSettings`]; the readings are the
//! COLREGs text's, the numbers TUM's formalisation for its CommonOcean monitor where it has one):
//!
//! - every risky ship — *no collision course once near* (rules 7, 8(d); TUM R_G1): until the
//!   ship is past and clear, the closest approach projected from both ships' present velocities
//!   never comes below the domain sum within `soon_s`;
//! - give-way (head-on, crossing, overtaking, ambiguous) — *early* (8(a), 16): the first action
//!   begins while the time to the closest approach on the present courses is at least
//!   `early_tcpa_s` (or at once where the encounter began inside it); *to starboard* (14, 15, for
//!   head-on and crossing); *readily apparent* (8(b)): at least `apparent_deg` within
//!   `apparent_within_s`; *enough by itself* (8(d)): once the heading is steady again, the
//!   projected closest approach is at least the domain sum; *held* (8(d), 16): the new course
//!   kept within `hold_deg` until past and clear, a turn toward the ship named as such; *passing
//!   side*: head-on port to port (14), crossing astern (15);
//! - stand-on (crossing stand-on, overtaken) — *held* (17(a)(i)): the course kept within
//!   `hold_deg` until past and clear, unless action is permitted (17(a)(ii), and only where the
//!   give-way ships are not taken to act, `give_way_ships_act`: once the projection within
//!   `early_tcpa_s` still meets the domains — the give-way ship has not acted when it had to,
//!   and the stand-on ship has `early_tcpa_s − soon_s` before the collision course of `soon_s`
//!   holds against it — or within the action-permitted distance or TCPA) or the ships are in
//!   extremis (17(b)); an action so permitted is to starboard (17(c): never to port for a ship
//!   on the own port side);
//! - several ships — a stand-on departure that another ship's give-way duty (or permitted
//!   stand-on action) called for is reported as *duties in conflict*, naming the duty the own
//!   ship held to (rule 2(b)); it does not pass silently.
//!
//! "Past and clear": at or after the closest approach on the track, the range opening and at
//! least the domain sum. Everything is exact between track samples (the own ship moves linearly
//! from sample to sample; see `motion`).

use cgtc_mmg::frame::wrap_180_deg;
use cgtc_world::{ColregsSettings, PassageSettings, World};
use serde::Serialize;

use crate::classify::{classify, cpa, range_and_tcpa, stand_on_action_permitted};
use crate::evaluate::passing_side;
use crate::report::{EncounterKind, Passed, Role};
use crate::{TrackPoint, ALTERATION_TOLERANCE_DEG, RUDDER_ORDER_DEG};

mod motion;

pub use motion::projected_approach_m;
use motion::{heading_at, position_at, RelSegment};

/// A duty of the passage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Duty {
    /// No collision course once near: measured the least projected closest approach (m) within
    /// `soon_s`, required the domain sum.
    NoCollisionCourse,
    /// The give-way ship's first action early: measured the TCPA when it began (s), required
    /// `early_tcpa_s`.
    EarlyAction,
    /// The first action to starboard: measured its size (deg, + starboard), required > 0.
    StarboardAction,
    /// The first action readily apparent: measured the heading change within
    /// `apparent_within_s` of its beginning (deg), required `apparent_deg`.
    ReadilyApparent,
    /// The alteration enough by itself: measured the projected closest approach once the
    /// heading is steady again (m), required the domain sum.
    EnoughByItself,
    /// The new course (give-way) or the course (stand-on) held until past and clear: measured
    /// the largest departure (deg), required at most `hold_deg`.
    CourseHeld,
    /// Head-on port to port, crossing astern: measured nothing (the side is in the note).
    PassingSide,
    /// A stand-on ship's permitted action to starboard: measured its size (deg), required > 0.
    StandOnStarboard,
}

/// How the track met one duty.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct DutyCheck {
    /// The duty.
    pub duty: Duty,
    /// The rules it reads (COLREGs numbers, and TUM's rule where it has one).
    pub rule: &'static str,
    /// When it was measured or broken (s), where a time says it.
    pub t_s: Option<f64>,
    /// The value measured (in the duty's unit, see [`Duty`]).
    pub measured_value: Option<f64>,
    /// The value required.
    pub required_value: Option<f64>,
    /// Met.
    pub held: bool,
    /// What happened, in words.
    pub note: String,
}

/// The passage past one ship.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct PassageReport {
    /// Index into the scenario's ships.
    pub ship: usize,
    /// The encounter at the track's start.
    #[serde(rename = "type")]
    pub kind: EncounterKind,
    /// The own ship's role.
    pub role: Role,
    /// When the ship was past and clear (s); `None` if not within the track.
    pub clear_t_s: Option<f64>,
    /// The duties, in the order above.
    pub duties: Vec<DutyCheck>,
    /// Another ship whose duty the own ship held to where the duties conflict (rule 2(b)).
    pub conflict_with: Option<usize>,
    /// Every duty held.
    pub compliant: bool,
}

/// The first action of a track: the sample where the heading first leaves the start heading by
/// `detect_deg`, the helm order that began it, and its size on that side.
struct Action {
    /// Index of the sample where the heading left the start heading.
    at: usize,
    /// Index of the sample where it began (the helm order's rising edge).
    begin: usize,
    /// Its largest departure on its side before `until_s` (deg, + starboard).
    size_deg: f64,
}

fn first_action(
    track: &[TrackPoint],
    psi0: f64,
    until_s: f64,
    threshold_deg: f64,
) -> Option<Action> {
    let dev = |p: &TrackPoint| wrap_180_deg(p.heading_deg - psi0);
    let at = track
        .iter()
        .position(|p| p.t_s <= until_s && dev(p).abs() >= threshold_deg)?;
    let sign = dev(&track[at]).signum();
    let size_deg = track[at..]
        .iter()
        .take_while(|p| p.t_s <= until_s)
        .map(dev)
        .filter(|d| d.signum() == sign)
        .fold(0.0f64, |m, d| if d.abs() > m.abs() { d } else { m });
    let begin = (0..=at)
        .rev()
        .find(|&k| {
            track[k].rudder_deg.abs() >= RUDDER_ORDER_DEG
                && (k == 0 || track[k - 1].rudder_deg.abs() < RUDDER_ORDER_DEG)
        })
        .unwrap_or(at);
    Some(Action {
        at,
        begin,
        size_deg,
    })
}

/// Judges the whole passage of `track` (absolute times, starting steady at `own_speed_mps`)
/// past every ship of `world`. A sample at the time of the one before it (where a plan's steps
/// join) is passed over.
pub fn judge_passage(
    world: &World,
    track: &[TrackPoint],
    own_speed_mps: f64,
    settings: &ColregsSettings,
) -> Vec<PassageReport> {
    // A plan's steps share their joining sample (one step's last is the next one's first): one
    // sample per instant, so that every segment has a duration and a velocity.
    let mut samples: Vec<TrackPoint> = Vec::with_capacity(track.len());
    for p in track {
        match samples.last() {
            Some(last) if p.t_s <= last.t_s => {}
            _ => samples.push(*p),
        }
    }
    let track = &samples[..];
    let Some(first) = track.first() else {
        return Vec::new();
    };
    let kinds: Vec<(EncounterKind, f64, f64)> = (0..world.ships().len())
        .map(|j| {
            classify(
                world,
                j,
                &first.point(),
                first.heading_deg,
                own_speed_mps,
                settings,
            )
        })
        .collect();
    (0..world.ships().len())
        .map(|j| judge_one(world, track, own_speed_mps, settings, &kinds, j))
        .collect()
}

fn judge_one(
    world: &World,
    track: &[TrackPoint],
    own_speed_mps: f64,
    settings: &ColregsSettings,
    kinds: &[(EncounterKind, f64, f64)],
    j: usize,
) -> PassageReport {
    let p = &settings.passage;
    let kind = kinds[j].0;
    let mut report = PassageReport {
        ship: j,
        kind,
        role: kind.role(),
        clear_t_s: None,
        duties: Vec::new(),
        conflict_with: None,
        compliant: true,
    };
    if kind == EncounterKind::NoRisk || track.len() < 2 {
        return report;
    }
    let ship = &world.ships()[j];
    let sum = world.domain_sum_m(j);
    let segs = RelSegment::all(track, ship);
    // The closest approach on the track, and past and clear after it.
    let (mut dmin, mut t_cpa, mut seg_cpa) = (f64::INFINITY, track[0].t_s, 0);
    for i in 0..segs.len() {
        let (d, t) = cgtc_world::closest_approach(
            &track[i].point(),
            &track[i + 1].point(),
            track[i].t_s,
            track[i + 1].t_s,
            &ship.start,
            &ship.velocity,
        );
        if d < dmin {
            (dmin, t_cpa, seg_cpa) = (d, t, i);
        }
    }
    let clear = segs.iter().find_map(|s| {
        (s.t0_s + s.dt_s >= t_cpa)
            .then(|| s.clear_after(t_cpa - s.t0_s, sum).map(|tau| s.t0_s + tau))
            .flatten()
    });
    report.clear_t_s = clear;
    let until = clear.unwrap_or(track[track.len() - 1].t_s);
    report
        .duties
        .push(no_collision_course(&segs, until, sum, p.soon_s));
    let psi0 = track[0].heading_deg;
    match kind.role() {
        Role::GiveWay => give_way(
            world,
            track,
            own_speed_mps,
            settings,
            j,
            kind,
            &segs,
            until,
            t_cpa,
            &mut report,
        ),
        Role::StandOn => stand_on(
            world,
            track,
            own_speed_mps,
            settings,
            kinds,
            j,
            until,
            psi0,
            &mut report,
        ),
        Role::None => {}
    }
    if report.role == Role::GiveWay {
        let passed = passing_side(track, ship.start, ship.velocity, seg_cpa, t_cpa, kind);
        let (want, rule) = match kind {
            EncounterKind::HeadOn => (Some(Passed::Port), "14: port to port"),
            EncounterKind::CrossingGiveWay => (Some(Passed::Astern), "15: astern of the other"),
            _ => (None, "none required"),
        };
        if let Some(want) = want {
            report.duties.push(DutyCheck {
                duty: Duty::PassingSide,
                rule,
                t_s: Some(t_cpa),
                measured_value: None,
                required_value: None,
                held: passed == want,
                note: format!("passed {passed:?}, {want:?} required"),
            });
        }
    }
    report.compliant = report.duties.iter().all(|d| d.held);
    report
}

fn no_collision_course(segs: &[RelSegment], until_s: f64, sum_m: f64, soon_s: f64) -> DutyCheck {
    let mut worst = (f64::INFINITY, segs[0].t0_s, 0.0);
    let mut first_bad: Option<(f64, f64, f64)> = None;
    for s in segs.iter().take_while(|s| s.t0_s <= until_s) {
        let part = RelSegment {
            dt_s: s.dt_s.min(until_s - s.t0_s).max(0.0),
            ..*s
        };
        let (d, tau, to) = part.projected_min(soon_s);
        if d < worst.0 {
            worst = (d, s.t0_s + tau, to);
        }
        if first_bad.is_none() {
            if let Some(at) = part.first_below(soon_s, sum_m) {
                first_bad = Some((d, s.t0_s + at, to));
            }
        }
    }
    let (d, t, _) = first_bad.unwrap_or(worst);
    DutyCheck {
        duty: Duty::NoCollisionCourse,
        rule: "7, 8(d); TUM R_G1",
        t_s: Some(t),
        measured_value: Some(d),
        required_value: Some(sum_m),
        held: first_bad.is_none(),
        note: if first_bad.is_some() {
            format!("on a collision course from {t:.0} s: projected closest approach down to {d:.0} m within {soon_s:.0} s (the domains need {sum_m:.0} m)")
        } else {
            format!("projected closest approach never below {d:.0} m within {soon_s:.0} s")
        },
    }
}

#[allow(clippy::too_many_arguments)]
fn give_way(
    world: &World,
    track: &[TrackPoint],
    own_speed_mps: f64,
    settings: &ColregsSettings,
    j: usize,
    kind: EncounterKind,
    segs: &[RelSegment],
    until_s: f64,
    t_cpa: f64,
    report: &mut PassageReport,
) {
    let p = &settings.passage;
    let sum = world.domain_sum_m(j);
    let psi0 = track[0].heading_deg;
    let Some(action) = first_action(track, psi0, t_cpa, settings.detect_deg) else {
        report.duties.push(DutyCheck {
            duty: Duty::EarlyAction,
            rule: "8(a), 16",
            t_s: None,
            measured_value: None,
            required_value: Some(p.early_tcpa_s),
            held: false,
            note: "the give-way ship took no action before the closest approach".into(),
        });
        return;
    };
    let begin = &track[action.begin];
    let (_, tcpa_begin) = range_and_tcpa(
        world,
        j,
        &begin.point(),
        begin.heading_deg,
        own_speed_mps,
        begin.t_s,
    );
    let (_, tcpa_start) = range_and_tcpa(
        world,
        j,
        &track[0].point(),
        psi0,
        own_speed_mps,
        track[0].t_s,
    );
    let at_once =
        tcpa_start < p.early_tcpa_s && begin.t_s <= track[0].t_s + settings.immediate_action_s;
    report.duties.push(DutyCheck {
        duty: Duty::EarlyAction,
        rule: "8(a), 16",
        t_s: Some(begin.t_s),
        measured_value: Some(tcpa_begin),
        required_value: Some(p.early_tcpa_s),
        held: tcpa_begin >= p.early_tcpa_s || at_once,
        note: if at_once && tcpa_begin < p.early_tcpa_s {
            format!(
                "begun at once ({:.0} s) in an encounter met inside {:.0} s",
                begin.t_s, p.early_tcpa_s
            )
        } else {
            format!(
                "begun at {:.0} s, {tcpa_begin:.0} s before the closest approach",
                begin.t_s
            )
        },
    });
    if kind.starboard_required() {
        report.duties.push(DutyCheck {
            duty: Duty::StarboardAction,
            rule: "14, 15",
            t_s: Some(begin.t_s),
            measured_value: Some(action.size_deg),
            required_value: Some(0.0),
            held: action.size_deg > 0.0,
            note: format!("first alteration {:+.1}°", action.size_deg),
        });
    }
    // Readily apparent: the heading change on the action's side within the window.
    let window_end = begin.t_s + p.apparent_within_s;
    let dev = |h: f64| wrap_180_deg(h - psi0) * action.size_deg.signum();
    let apparent = track
        .iter()
        .filter(|q| q.t_s >= begin.t_s && q.t_s <= window_end)
        .map(|q| dev(q.heading_deg))
        .chain([dev(heading_at(track, window_end))])
        .fold(0.0f64, f64::max);
    report.duties.push(DutyCheck {
        duty: Duty::ReadilyApparent,
        rule: "8(b)",
        t_s: Some(begin.t_s),
        measured_value: Some(apparent),
        required_value: Some(p.apparent_deg),
        held: apparent >= p.apparent_deg - ALTERATION_TOLERANCE_DEG,
        note: format!("{apparent:.1}° within {:.0} s", p.apparent_within_s),
    });
    // The alteration ends where the heading is steady again with the helm amidships.
    let end = (action.at..track.len() - 1)
        .find(|&k| {
            let rate = wrap_180_deg(track[k + 1].heading_deg - track[k].heading_deg).abs()
                / (track[k + 1].t_s - track[k].t_s);
            rate <= p.steady_rate_deg_s && track[k].rudder_deg.abs() < RUDDER_ORDER_DEG
        })
        .unwrap_or(track.len() - 1);
    let t_end = track[end].t_s;
    if t_end < until_s {
        let s = &segs[end.min(segs.len() - 1)];
        let r = s.at(t_end - s.t0_s);
        let (dcpa, tcpa) = cpa(&r, &s.w);
        report.duties.push(DutyCheck {
            duty: Duty::EnoughByItself,
            rule: "8(d)",
            t_s: Some(t_end),
            measured_value: Some(dcpa),
            required_value: Some(sum),
            held: dcpa >= sum,
            note: format!("steady on {:.1}° at {t_end:.0} s: projected closest approach {dcpa:.0} m in {tcpa:.0} s", track[end].heading_deg),
        });
    }
    // Held until past and clear; a departure toward the ship named as such.
    let h_end = track[end].heading_deg;
    let departure = track
        .iter()
        .skip(end)
        .take_while(|q| q.t_s <= until_s)
        .map(|q| (q, wrap_180_deg(q.heading_deg - h_end)))
        .fold(None::<(&TrackPoint, f64)>, |m, (q, d)| match m {
            Some((_, md)) if md.abs() >= d.abs() => m,
            _ => Some((q, d)),
        });
    if let Some((q, d)) = departure {
        let ship = &world.ships()[j];
        let rel = ship.position_at(q.t_s) - position_at(track, q.t_s);
        let u = cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(h_end));
        // The other ship to starboard of the new course when the cross product is negative.
        let ship_to_starboard = u.x * rel.y - u.y * rel.x < 0.0;
        let toward = (d > 0.0) == ship_to_starboard;
        let held = d.abs() <= p.hold_deg;
        report.duties.push(DutyCheck {
            duty: Duty::CourseHeld,
            rule: "8(d), 16",
            t_s: Some(q.t_s),
            measured_value: Some(d.abs()),
            required_value: Some(p.hold_deg),
            held,
            note: if held {
                format!("{h_end:.1}° held within {:.1}° until past and clear", d.abs())
            } else {
                format!(
                    "left the new course {h_end:.1}° by {d:+.1}° at {:.0} s, {} the ship, before it was past and clear",
                    q.t_s,
                    if toward { "toward" } else { "away from" }
                )
            },
        });
    }
}

#[allow(clippy::too_many_arguments)]
fn stand_on(
    world: &World,
    track: &[TrackPoint],
    own_speed_mps: f64,
    settings: &ColregsSettings,
    kinds: &[(EncounterKind, f64, f64)],
    j: usize,
    until_s: f64,
    psi0: f64,
    report: &mut PassageReport,
) {
    let p: &PassageSettings = &settings.passage;
    let sum = world.domain_sum_m(j);
    let Some(action) = first_action(track, psi0, until_s, p.hold_deg) else {
        report.duties.push(DutyCheck {
            duty: Duty::CourseHeld,
            rule: "17(a)(i)",
            t_s: None,
            measured_value: None,
            required_value: Some(p.hold_deg),
            held: true,
            note: "course held until past and clear".into(),
        });
        return;
    };
    let begin = &track[action.begin];
    let (range, _) = range_and_tcpa(
        world,
        j,
        &begin.point(),
        begin.heading_deg,
        own_speed_mps,
        begin.t_s,
    );
    let extremis = range <= settings.in_extremis_ratio * sum;
    // 17(a)(ii): within the permitted distance or TCPA, or once the give-way ship has not
    // acted when it had to (`stand_on_action_permitted`), unless it is taken to act.
    let permitted = extremis
        || stand_on_action_permitted(
            world,
            j,
            &begin.point(),
            begin.heading_deg,
            own_speed_mps,
            begin.t_s,
            settings,
        );
    let conflict = (!permitted)
        .then(|| excused_by(world, kinds, j, begin, own_speed_mps, settings))
        .flatten();
    report.conflict_with = conflict;
    report.duties.push(DutyCheck {
        duty: Duty::CourseHeld,
        rule: "17(a)(i)",
        t_s: Some(begin.t_s),
        measured_value: Some(action.size_deg.abs()),
        required_value: Some(p.hold_deg),
        held: permitted,
        note: match (permitted, conflict) {
            (true, _) => format!("altered {:+.1}° at {:.0} s, {range:.0} m off, where action is permitted", action.size_deg, begin.t_s),
            (false, Some(k)) => format!("altered {:+.1}° at {:.0} s, {range:.0} m off, before action is permitted: duties in conflict, held to the duty to ships[{k}] (rule 2(b))", action.size_deg, begin.t_s),
            (false, None) => format!("altered {:+.1}° at {:.0} s, {range:.0} m off, before action is permitted", action.size_deg, begin.t_s),
        },
    });
    if permitted && !extremis {
        report.duties.push(DutyCheck {
            duty: Duty::StandOnStarboard,
            rule: "17(a)(ii), 17(c)",
            t_s: Some(begin.t_s),
            measured_value: Some(action.size_deg),
            required_value: Some(0.0),
            held: action.size_deg > 0.0,
            note: format!("permitted action {:+.1}°", action.size_deg),
        });
    }
}

/// The other ship whose duty called for a departure begun at `at` (see
/// [`crate::stand_on_excused`]), if any: a ship the own ship gives way to, or one it stands on
/// for and may already act for, whose closest approach is still ahead.
fn excused_by(
    world: &World,
    kinds: &[(EncounterKind, f64, f64)],
    j: usize,
    at: &TrackPoint,
    own_speed_mps: f64,
    settings: &ColregsSettings,
) -> Option<usize> {
    kinds.iter().enumerate().position(|(k, (other, _, tcpa0))| {
        k != j
            && *tcpa0 >= at.t_s
            && match other.role() {
                Role::GiveWay => true,
                Role::StandOn => stand_on_action_permitted(
                    world,
                    k,
                    &at.point(),
                    at.heading_deg,
                    own_speed_mps,
                    at.t_s,
                    settings,
                ),
                Role::None => false,
            }
    })
}
