//! Head-on encounters (rule 14): starboard and port alterations, turning back, no action.

use super::*;

// ---------------------------------------------------------------------------------------------
// evaluate: head-on (rule 14). Target 6 km north, course 180 at 5 m/s: w = (0, −10), TCPA 600 s;
// a lateral offset x₀ gives DCPA |x₀| and β = α = atan(x₀/6000) (within the 5° cone).
#[test]
fn head_on_starboard_40_early_passes_port_to_port() {
    // At 200 s: own (0, 1000), target (−20, 5000), range 4000.05 > 600 → early. Heading 040:
    // w = (−5 s40, −5 − 5 c40) = (−3.214, −8.830), |w| = 9.397; p = (−20, 4000);
    // p × w = 20·8.830 + 4000·3.214 = 13 032 → DCPA 1386.87 m at 200 + 399.3 s. The target
    // is then west of the own ship heading 040 → on the port side: port to port.
    let w = Want {
        kind: EncounterKind::HeadOn,
        cpa0: (20.0, 600.0),
        first: First::At(200.0, 40.0),
        min_distance_m: 1386.874,
        passed: Some(Passed::Port),
        violations: &[],
    };
    check(
        &[ship(-20.0, 6000.0, 180.0, 5.0)],
        &track(&[(200.0, 40.0)], 1000.0),
        0,
        w,
    );
}
#[test]
fn head_on_starboard_40_early_passes_port_to_port_arc() {
    // As `head_on_starboard_40_early_passes_port_to_port`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::HeadOn,
        cpa0: (20.0, 600.0),
        first: First::At(200.0, 40.0),
        min_distance_m: 1378.324,
        passed: Some(Passed::Port),
        violations: &[],
    };
    check(
        &[ship(-20.0, 6000.0, 180.0, 5.0)],
        &arc_track(&[(200.0, 40.0)], 1000.0),
        0,
        w,
    );
}
#[test]
fn head_on_port_40_is_a_port_turn_passing_starboard_to_starboard() {
    // The mirror image of the case above (target at x = +20, turn to 320): same distances,
    // the target passes on the starboard side; first alteration −40.
    let w = Want {
        kind: EncounterKind::HeadOn,
        cpa0: (20.0, 600.0),
        first: First::At(200.0, -40.0),
        min_distance_m: 1386.874,
        passed: Some(Passed::Starboard),
        violations: &[V::Port(-40.0), V::StbdToStbd],
    };
    check(
        &[ship(20.0, 6000.0, 180.0, 5.0)],
        &track(&[(200.0, 320.0)], 1000.0),
        0,
        w,
    );
}
#[test]
fn head_on_port_40_is_a_port_turn_passing_starboard_to_starboard_arc() {
    // As `head_on_port_40_is_a_port_turn_passing_starboard_to_starboard`,
    // each turn a one-sample arc (`arc_track`): the same ranges at the helm orders,
    // distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::HeadOn,
        cpa0: (20.0, 600.0),
        first: First::At(200.0, -40.0),
        min_distance_m: 1378.324,
        passed: Some(Passed::Starboard),
        violations: &[V::Port(-40.0), V::StbdToStbd],
    };
    check(
        &[ship(20.0, 6000.0, 180.0, 5.0)],
        &arc_track(&[(200.0, 320.0)], 1000.0),
        0,
        w,
    );
}
#[test]
fn head_on_starboard_then_back_to_port_passes_starboard_to_starboard() {
    // Target at x = +150 (DCPA 150 < D). Starboard 040 at 100 s (range |(150, 5000)| =
    // 5002.2 > 600), then 320 at 130 s: the first action is +40 (the later −40 is the other
    // side). At 130 s own (30·5 s40, 500 + 30·5 c40) = (96.42, 614.91), target (150, 5350);
    // heading 320: w = (3.214, −8.830), p = (53.58, 4735.09), |p × w| = 53.58·8.830 +
    // 4735.09·3.214 = 15 692 → DCPA 1669.85 m; the own ship, heading north-west and west of
    // x = 150, has the target on its starboard side: starboard to starboard.
    let w = Want {
        kind: EncounterKind::HeadOn,
        cpa0: (150.0, 600.0),
        first: First::At(100.0, 40.0),
        min_distance_m: 1669.848,
        passed: Some(Passed::Starboard),
        violations: &[V::StbdToStbd],
    };
    let t = track(&[(100.0, 40.0), (130.0, 320.0)], 1000.0);
    check(&[ship(150.0, 6000.0, 180.0, 5.0)], &t, 0, w);
}
#[test]
fn head_on_starboard_then_back_to_port_passes_starboard_to_starboard_arc() {
    // As `head_on_starboard_then_back_to_port_passes_starboard_to_starboard`,
    // each turn a one-sample arc (`arc_track`): the same ranges at the helm orders,
    // distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::HeadOn,
        cpa0: (150.0, 600.0),
        first: First::At(100.0, 40.0),
        min_distance_m: 1659.330,
        passed: Some(Passed::Starboard),
        violations: &[V::StbdToStbd],
    };
    let t = arc_track(&[(100.0, 40.0), (130.0, 320.0)], 1000.0);
    check(&[ship(150.0, 6000.0, 180.0, 5.0)], &t, 0, w);
}

#[test]
fn head_on_without_action_starboard_side() {
    // Holding course: passes 150 m off with the target to starboard (x = +150): no action,
    // starboard to starboard, and 150 < D.
    let w = Want {
        kind: EncounterKind::HeadOn,
        cpa0: (150.0, 600.0),
        first: First::Never,
        min_distance_m: 150.0,
        passed: Some(Passed::Starboard),
        violations: &[V::NoAction, V::StbdToStbd, V::Domain(150.0)],
    };
    check(
        &[ship(150.0, 6000.0, 180.0, 5.0)],
        &track(&[], 1000.0),
        0,
        w,
    );
}

#[test]
fn head_on_without_action_port_side() {
    // Holding course: passes 20 m off to port: no action and 20 < D, but port to port.
    let w = Want {
        kind: EncounterKind::HeadOn,
        cpa0: (20.0, 600.0),
        first: First::Never,
        min_distance_m: 20.0,
        passed: Some(Passed::Port),
        violations: &[V::NoAction, V::Domain(20.0)],
    };
    check(
        &[ship(-20.0, 6000.0, 180.0, 5.0)],
        &track(&[], 1000.0),
        0,
        w,
    );
}
