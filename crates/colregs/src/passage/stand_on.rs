//! The stand-on ship's duties of the passage: the course held unless action is permitted, a
//! permitted action to starboard, and the duties in conflict where another ship's duty called
//! for the departure (rule 2(b)).

use cgtc_mmg::frame::{deg_to_rad, heading_unit};
use cgtc_world::{ColregsSettings, PassageSettings, World};

use super::duty::{Duty, DutyCheck, PassageReport};
use super::motion::RelSegment;
use crate::action::first_action;
use crate::classify::{range_and_tcpa, stand_on_action_permitted, stand_on_excused_by};
use crate::report::EncounterKind;
use crate::speed::SpeedProfile;
use crate::TrackPoint;

/// How a stand-on ship's departure (an alteration of course or a change of speed) begun at
/// `begin` stands: its range, in extremis, permitted (17(a)(ii): within the permitted distance
/// or TCPA, or once the give-way ship has not acted when it had to), and where it is not, the
/// ship whose duty calls for it (rule 2(b)).
struct Departure {
    range: f64,
    extremis: bool,
    permitted: bool,
    conflict: Option<usize>,
}

fn departure(
    world: &World,
    own_speed_mps: f64,
    settings: &ColregsSettings,
    kinds: &[(EncounterKind, f64, f64)],
    j: usize,
    begin: &TrackPoint,
) -> Departure {
    let (here, h, t) = (begin.point(), begin.heading_deg, begin.t_s);
    let (range, _) = range_and_tcpa(world, j, &here, h, own_speed_mps, t);
    let extremis = range <= settings.in_extremis_ratio * world.domain_sum_m(j);
    let permitted =
        extremis || stand_on_action_permitted(world, j, &here, h, own_speed_mps, t, settings);
    let conflict = (!permitted)
        .then(|| stand_on_excused_by(world, kinds, j, &here, h, own_speed_mps, t, settings))
        .flatten();
    Departure {
        range,
        extremis,
        permitted,
        conflict,
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn stand_on(
    world: &World,
    track: &[TrackPoint],
    own_speed_mps: f64,
    settings: &ColregsSettings,
    kinds: &[(EncounterKind, f64, f64)],
    j: usize,
    segs: &[RelSegment],
    until_s: f64,
    report: &mut PassageReport,
) {
    let p: &PassageSettings = &settings.passage;
    let sum = world.domain_sum_m(j);
    // The situation stands from the first moment the projection within `early_tcpa_s` meets
    // the domains (the give-way ship's action is due; TUM's situation horizon): before it
    // either ship may manoeuvre freely, and the stand-on duty holds from then on.
    let stands = segs
        .iter()
        .take_while(|s| s.t0_s <= until_s)
        .find_map(|s| {
            let least = s.projected_min(p.early_tcpa_s).0;
            s.first_below(p.early_tcpa_s, sum, least)
                .map(|tau| s.t0_s + tau)
        })
        .filter(|t| *t < until_s);
    let Some(t_stands) = stands else {
        report.duties.push(DutyCheck {
            duty: Duty::CourseHeld,
            rule: "17(a)(i)",
            t_s: None,
            measured_value: None,
            required_value: Some(p.hold_deg),
            held: true,
            note: "the situation never stood before the ship was past and clear".into(),
        });
        return;
    };
    let k0 = track
        .partition_point(|q| q.t_s < t_stands)
        .min(track.len() - 1);
    let psi = track[k0].heading_deg;
    // A change of speed (17(a): "keep her course and speed") begun once the situation stood
    // is a departure as an alteration of course is; whichever begins first is judged.
    let speeds = SpeedProfile::new(track, own_speed_mps, p.steady_rate_deg_s);
    let change = speeds
        .first_change(track, until_s, settings.detect_speed_ratio, false)
        .filter(|c| c.begin >= k0);
    let course = first_action(&track[k0..], psi, until_s, p.hold_deg);
    let speed_first = match (&course, change) {
        (Some(a), Some(c)) => c.begin < k0 + a.begin,
        (None, Some(_)) => true,
        _ => false,
    };
    if let (true, Some(c)) = (speed_first, change) {
        let begin = &track[c.begin];
        let Departure {
            range,
            permitted,
            conflict,
            ..
        } = departure(world, own_speed_mps, settings, kinds, j, begin);
        report.conflict_with = conflict;
        let what = format!(
            "changed speed from {own_speed_mps:.2} to {:.2} m/s at {:.0} s, {range:.0} m off",
            c.to_mps, begin.t_s
        );
        report.duties.push(DutyCheck {
            duty: Duty::CourseHeld,
            rule: "17(a)(i)",
            t_s: Some(begin.t_s),
            measured_value: Some((c.to_mps - own_speed_mps).abs() / own_speed_mps),
            required_value: Some(settings.detect_speed_ratio),
            held: permitted,
            note: match (permitted, conflict) {
                (true, _) => format!("{what}, where action is permitted"),
                (false, Some(k)) => format!("{what}, before action is permitted: duties in conflict, held to the duty to ships[{k}] (rule 2(b))"),
                (false, None) => format!("{what}, before action is permitted"),
            },
        });
        return;
    }
    let Some(action) = course else {
        report.duties.push(DutyCheck {
            duty: Duty::CourseHeld,
            rule: "17(a)(i)",
            t_s: Some(t_stands),
            measured_value: None,
            required_value: Some(p.hold_deg),
            held: true,
            note: format!(
                "{psi:.1}° held from {t_stands:.0} s, when the situation stood, until past and clear"
            ),
        });
        return;
    };
    let begin = &track[k0 + action.begin];
    // Timed at the engine order then in force (an alteration after a change of speed that
    // 17(a) allowed: begun before the situation stood).
    let begin_mps = speeds.speed_at(k0 + action.begin, settings.detect_speed_ratio);
    let Departure {
        range,
        extremis,
        permitted,
        conflict,
    } = departure(world, begin_mps, settings, kinds, j, begin);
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
        // 17(c) forbids a turn to port for a ship on the own port side; the crossing give-way
        // ship always is, an overtaking ship may come up on either side: a port turn away
        // from one on the own starboard side is not forbidden.
        let rel = world.ships()[j].position_at(begin.t_s) - begin.point();
        let u = heading_unit(deg_to_rad(begin.heading_deg));
        let on_starboard = u.x * rel.y - u.y * rel.x < 0.0;
        let port_allowed = kinds[j].0 == EncounterKind::Overtaken && on_starboard;
        report.duties.push(DutyCheck {
            duty: Duty::StandOnStarboard,
            rule: "17(a)(ii), 17(c)",
            t_s: Some(begin.t_s),
            measured_value: Some(action.size_deg),
            required_value: Some(0.0),
            held: action.size_deg > 0.0 || port_allowed,
            note: if port_allowed && action.size_deg < 0.0 {
                format!(
                    "permitted action {:+.1}°, away from the overtaking ship on the own starboard side",
                    action.size_deg
                )
            } else {
                format!("permitted action {:+.1}°", action.size_deg)
            },
        });
    }
}
