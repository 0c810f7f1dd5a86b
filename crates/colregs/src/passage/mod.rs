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
//! - every risky ship — *no collision course once near* (rules 7, 8(d); TUM R_G1): over the
//!   whole track (until the ship is past and clear, and after it, where a turn back would make a
//!   new risk; TUM's rule holds globally), the closest approach projected from both ships'
//!   present velocities never comes below the domain sum within `soon_s`;
//! - give-way (head-on, crossing, overtaking, ambiguous) — *early* (8(a), 16): the first action
//!   begins while the time to the closest approach on the present courses is at least
//!   `early_tcpa_s` (or at once where the encounter began inside it); *to starboard* (14, 15, for
//!   head-on and crossing); *readily apparent* (8(b)): at least `apparent_deg` within
//!   `apparent_within_s`; *enough by itself* (8(d)): once the heading is steady again, the
//!   projected closest approach is at least the domain sum; *held* (8(d), 16): the new course
//!   kept within `hold_deg` until past and clear, a turn toward the ship named as such; *passing
//!   side*: head-on port to port (14), crossing astern (15);
//! - stand-on (crossing stand-on, overtaken) — *held* (17(a)(i)): while the situation stands
//!   — from the first moment the projection within `early_tcpa_s` meets the domains (when the
//!   give-way ship's action is due; TUM's situation horizon, and the first stage's end in the
//!   seaman's four stages of an encounter: before it, either ship may manoeuvre freely) until
//!   past and clear — the course kept within `hold_deg` of the heading then, unless action is permitted (17(a)(ii), and only where the
//!   give-way ships are not taken to act, `give_way_ships_act`: once the projection within
//!   `early_tcpa_s` still meets the domains — the give-way ship has not acted when it had to,
//!   and the stand-on ship has `early_tcpa_s − soon_s` before the collision course of `soon_s`
//!   holds against it — or within the action-permitted distance or TCPA) or the ships are in
//!   extremis (17(b)); an action so permitted is to starboard (17(c): never to port for a ship
//!   on the own port side; a port turn away from an overtaking ship on the own starboard side
//!   is not forbidden, and passes);
//! - several ships — a stand-on departure that another ship's give-way duty (or permitted
//!   stand-on action) called for is reported as *duties in conflict*, naming the duty the own
//!   ship held to (rule 2(b)); it does not pass silently.
//!
//! "Past and clear": the first moment the range is at least the domain sum and opening (so the
//! constant-velocity projection from there never comes nearer) — the reading of the seaman's
//! "past and clear", and not "after the track's closest approach": a track that returns toward
//! its destination after passing may come nearer again without the ship being any less past
//! (the collision-course duty, which holds over the whole track, sees whether it is safe). Everything is exact between track samples (the own ship moves linearly
//! from sample to sample; see `motion`).

use cgtc_world::{ColregsSettings, World};

use crate::classify::classify;
use crate::evaluate::passing_side;
use crate::report::{EncounterKind, Passed, Role};
use crate::TrackPoint;

mod duty;
mod give_way;
mod motion;
mod stand_on;

pub use duty::{Duty, DutyCheck, PassageReport};
use give_way::give_way;
use motion::RelSegment;
pub use motion::{projected_approach_below, projected_approach_m};
use stand_on::stand_on;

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
    // Past and clear: the first moment the range is at least the domain sum and opening, so
    // that the projection from there on both ships' velocities never comes nearer.
    let clear = segs
        .iter()
        .find_map(|s| s.clear_after(0.0, sum).map(|tau| s.t0_s + tau));
    report.clear_t_s = clear;
    let end_s = track[track.len() - 1].t_s;
    let until = clear.unwrap_or(end_s);
    // The closest approach of the passage (up to past and clear): where the passing side is
    // read and before which the give-way ship's first action must come.
    let (mut dmin, mut t_cpa, mut seg_cpa) = (f64::INFINITY, track[0].t_s, 0);
    for i in (0..segs.len()).take_while(|&i| track[i].t_s <= until) {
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
    // No collision course over the whole track: a turn back after the ship is clear that
    // puts the ships on one again is a new risk, and TUM's R_G1 (G, globally) counts it too.
    report
        .duties
        .push(no_collision_course(&segs, end_s, sum, p.soon_s));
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
            &segs,
            until,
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
            if let Some(at) = part.first_below(soon_s, sum_m, d) {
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
