//! The stand-on ship's duties of the passage: the course held unless action is permitted, a
//! permitted action to starboard, and the duties in conflict where another ship's duty called
//! for the departure (rule 2(b)).

use cgtc_world::{ColregsSettings, PassageSettings, World};

use super::duty::{first_action, Duty, DutyCheck, PassageReport};
use crate::classify::{range_and_tcpa, stand_on_action_permitted, stand_on_excused_by};
use crate::report::EncounterKind;
use crate::TrackPoint;

#[allow(clippy::too_many_arguments)]
pub(super) fn stand_on(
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
        .then(|| {
            stand_on_excused_by(
                world,
                kinds,
                j,
                &begin.point(),
                begin.heading_deg,
                own_speed_mps,
                begin.t_s,
                settings,
            )
        })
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
