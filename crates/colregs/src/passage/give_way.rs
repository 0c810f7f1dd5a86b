//! The give-way ship's duties of the passage: early, to starboard, readily apparent, enough by
//! itself, the new course held until the other ship is past and clear.

use cgtc_mmg::frame::wrap_180_deg;
use cgtc_world::{ColregsSettings, World};

use super::duty::{Duty, DutyCheck, PassageReport};
use super::motion::{heading_at, position_at, RelSegment};
use crate::action::first_action;
use crate::classify::{cpa, range_and_tcpa};
use crate::report::EncounterKind;
use crate::speed::{Change, SpeedProfile};
use crate::{
    TrackPoint, ALTERATION_TOLERANCE_DEG, RUDDER_ORDER_DEG, SPEED_REDUCTION_TOLERANCE_RATIO,
};

/// The TCPA of ship `j` when a first action begins at `begin` (on its heading at `begin_mps`,
/// the engine order then in force), and whether it was begun at once in an encounter met
/// inside `early_tcpa_s` (the start on its heading at `own_speed_mps`).
fn timing(
    world: &World,
    track: &[TrackPoint],
    own_speed_mps: f64,
    settings: &ColregsSettings,
    j: usize,
    (begin, begin_mps): (&TrackPoint, f64),
) -> (f64, bool) {
    let tcpa_at =
        |q: &TrackPoint, u: f64| range_and_tcpa(world, j, &q.point(), q.heading_deg, u, q.t_s).1;
    let at_once = tcpa_at(&track[0], own_speed_mps) < settings.passage.early_tcpa_s
        && begin.t_s <= track[0].t_s + settings.immediate_action_s;
    (tcpa_at(begin, begin_mps), at_once)
}

/// 8(d), enough by itself: from sample `end` (at `t_end`), once the action is done (`steady`
/// says how), the projected closest approach on the relative motion there keeps the domain
/// sum `sum_m`.
fn enough_by_itself(
    segs: &[RelSegment],
    end: usize,
    t_end: f64,
    sum_m: f64,
    steady: &str,
) -> DutyCheck {
    let s = &segs[end.min(segs.len() - 1)];
    let r = s.at(t_end - s.t0_s);
    let (dcpa, tcpa) = cpa(&r, &s.w);
    DutyCheck {
        duty: Duty::EnoughByItself,
        rule: "8(d)",
        t_s: Some(t_end),
        measured_value: Some(dcpa),
        required_value: Some(sum_m),
        held: dcpa >= sum_m,
        note: format!(
            "{steady} at {t_end:.0} s: projected closest approach {dcpa:.0} m in {tcpa:.0} s"
        ),
    }
}

/// What the give-way judgement of one ship reads.
struct Passage<'a> {
    world: &'a World,
    track: &'a [TrackPoint],
    own_speed_mps: f64,
    settings: &'a ColregsSettings,
    j: usize,
    kind: EncounterKind,
    segs: &'a [RelSegment],
    until_s: f64,
}

impl Passage<'_> {
    /// The give-way duties when the first action is the reduction of speed `c`: early (its
    /// begin's TCPA), not to port (head-on: slowing alone is not rule 14's alteration to
    /// starboard), readily apparent (the steady speed reached before the closest approach at
    /// or below the readily apparent reduction), enough by itself (at the first steady window
    /// at the new speed, the projected closest approach on the relative motion there), and
    /// held — course and the reduced speed — until the other ship is past and clear.
    fn slowing(&self, speeds: &SpeedProfile, c: Change, report: &mut PassageReport) {
        let (track, st) = (self.track, self.settings);
        let p = &st.passage;
        let u0 = self.own_speed_mps;
        let sum = self.world.domain_sum_m(self.j);
        let begin = &track[c.begin];
        let (tcpa_begin, at_once) = timing(self.world, track, u0, st, self.j, (begin, u0));
        report.duties.push(DutyCheck {
            duty: Duty::EarlyAction,
            rule: "8(a), 8(e), 16",
            t_s: Some(begin.t_s),
            measured_value: Some(tcpa_begin),
            required_value: Some(p.early_tcpa_s),
            held: tcpa_begin >= p.early_tcpa_s || at_once,
            note: format!(
                "slowing begun at {:.0} s, {tcpa_begin:.0} s before the closest approach",
                begin.t_s
            ),
        });
        if self.kind.starboard_required() {
            let head_on = self.kind == EncounterKind::HeadOn;
            report.duties.push(DutyCheck {
                duty: Duty::StarboardAction,
                rule: "14, 15",
                t_s: Some(begin.t_s),
                measured_value: Some(0.0),
                required_value: Some(0.0),
                held: !head_on,
                note: if head_on {
                    "slowing alone: rule 14 asks both ships to alter to starboard".into()
                } else {
                    "a reduction of speed, no alteration to port".into()
                },
            });
        }
        let apparent = 1.0 - (st.min_speed_reduction_ratio - SPEED_REDUCTION_TOLERANCE_RATIO);
        report.duties.push(DutyCheck {
            duty: Duty::ReadilyApparent,
            rule: "8(b)",
            t_s: Some(begin.t_s),
            measured_value: Some(c.to_mps / u0),
            required_value: Some(apparent),
            held: c.to_mps <= apparent * u0,
            note: format!(
                "slowed from {u0:.2} to {:.2} m/s ({:.0} % of the start speed)",
                c.to_mps,
                100.0 * c.to_mps / u0
            ),
        });
        let end = c.detected.min(track.len() - 1);
        let t_end = track[end].t_s;
        if t_end < self.until_s {
            let steady = format!("steady at {:.2} m/s", c.to_mps);
            report
                .duties
                .push(enough_by_itself(self.segs, end, t_end, sum, &steady));
        }
        // Held: the course within `hold_deg`, and the speed not taken up again (by the
        // detection ratio) before the ship is past and clear.
        let h_end = track[end].heading_deg;
        let departure = track
            .iter()
            .skip(end)
            .take_while(|q| q.t_s <= self.until_s)
            .map(|q| wrap_180_deg(q.heading_deg - h_end).abs())
            .fold(0.0f64, f64::max);
        let resumed = speeds.steady_at_least(
            track,
            end,
            self.until_s,
            c.to_mps + st.detect_speed_ratio * u0,
        );
        let held = departure <= p.hold_deg && resumed.is_none();
        report.duties.push(DutyCheck {
            duty: Duty::CourseHeld,
            rule: "8(d), 16",
            t_s: Some(resumed.map_or(t_end, |(k, _)| track[k].t_s)),
            measured_value: Some(departure),
            required_value: Some(p.hold_deg),
            held,
            note: match resumed {
                Some((k, v)) => format!(
                    "took up {v:.2} m/s again at {:.0} s, before the ship was past and clear",
                    track[k].t_s
                ),
                None if departure > p.hold_deg => format!(
                    "left the course {h_end:.1}° by {departure:.1}° before the ship was past and clear"
                ),
                None => format!(
                    "{h_end:.1}° and {:.2} m/s held until past and clear",
                    c.to_mps
                ),
            },
        });
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn give_way(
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
    let course = first_action(track, psi0, t_cpa, settings.detect_deg);
    // A readily apparent reduction of speed begun before any alteration of course is the first
    // action (rules 8(b), 8(e)), read as `evaluate` reads it.
    let speeds = SpeedProfile::new(track, own_speed_mps, p.steady_rate_deg_s);
    let apparent = 1.0 - (settings.min_speed_reduction_ratio - SPEED_REDUCTION_TOLERANCE_RATIO);
    // Begun before the closest approach, shown by a steady window at the new speed whenever it
    // comes (a ship that slows to fall in behind another is past and clear as the range opens,
    // which is within the change).
    let end_s = track[track.len() - 1].t_s;
    let slowing = speeds
        .first_change(track, end_s, settings.detect_speed_ratio, true)
        .filter(|c| track[c.begin].t_s < t_cpa)
        .filter(|c| c.to_mps <= apparent * own_speed_mps)
        .filter(|c| course.as_ref().is_none_or(|a| c.begin < a.begin));
    if let Some(c) = slowing {
        let fields = Passage {
            world,
            track,
            own_speed_mps,
            settings,
            j,
            kind,
            segs,
            until_s,
        };
        fields.slowing(&speeds, c, report);
        return;
    }
    let Some(action) = course else {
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
    let begin_mps = speeds.speed_at(action.begin, settings.detect_speed_ratio);
    let (tcpa_begin, at_once) =
        timing(world, track, own_speed_mps, settings, j, (begin, begin_mps));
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
        let steady = format!("steady on {:.1}°", track[end].heading_deg);
        report
            .duties
            .push(enough_by_itself(segs, end, t_end, sum, &steady));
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
