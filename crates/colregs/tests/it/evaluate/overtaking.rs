//! Overtaking and being overtaken (rule 13), ambiguous encounters, and no risk.

use super::*;

// ---------------------------------------------------------------------------------------------
// evaluate: being overtaken (rules 13, 17). Target (−150, −3000) course 000 at 10 m/s:
// w = (0, 5), TCPA 3000/5 = 600, DCPA 150; β = 180 + 2.86 ≡ −177.14, α = 2.86 → overtaken.

pub(super) fn overtaker() -> MovingShip {
    ship(-150.0, -3000.0, 0.0, 10.0)
}
#[test]
fn overtaken_holds_then_turns_to_starboard() {
    // At 530 s: own (0, 2650), target (−150, 2300), range |(−150, −350)| = 380.79 < 400.
    // Heading 040: w = (−3.214, 10 − 3.830), |w| = 6.957; |p × w| = 150·6.170 + 350·3.214 =
    // 2050.4 → DCPA 294.73 m; the target comes by on the port side.
    let w = Want {
        kind: EncounterKind::Overtaken,
        cpa0: (150.0, 600.0),
        first: First::At(530.0, 40.0),
        min_distance_m: 294.730,
        passed: Some(Passed::Port),
        violations: &[],
    };
    check(&[overtaker()], &track(&[(530.0, 40.0)], 1000.0), 0, w);
}
#[test]
fn overtaken_holds_then_turns_to_starboard_arc() {
    // As `overtaken_holds_then_turns_to_starboard`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::Overtaken,
        cpa0: (150.0, 600.0),
        first: First::At(530.0, 40.0),
        min_distance_m: 289.695,
        passed: Some(Passed::Port),
        violations: &[],
    };
    check(&[overtaker()], &arc_track(&[(530.0, 40.0)], 1000.0), 0, w);
}
#[test]
fn overtaken_altering_at_long_range_acted_early() {
    // At 100 s: own (0, 500), target (−150, −2000), range 2504.50 > 400 → early. Heading 040:
    // p = (−150, −2500), |p × w| = |(−150)(6.170) − (−2500)(−3.214)| = 8960 → DCPA 1288.0 m.
    let w = Want {
        kind: EncounterKind::Overtaken,
        cpa0: (150.0, 600.0),
        first: First::At(100.0, 40.0),
        min_distance_m: 1288.013,
        passed: Some(Passed::Port),
        violations: &[V::Early(2504.496)],
    };
    check(&[overtaker()], &track(&[(100.0, 40.0)], 1000.0), 0, w);
}
#[test]
fn overtaken_altering_at_long_range_acted_early_arc() {
    // As `overtaken_altering_at_long_range_acted_early`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::Overtaken,
        cpa0: (150.0, 600.0),
        first: First::At(100.0, 40.0),
        min_distance_m: 1282.978,
        passed: Some(Passed::Port),
        violations: &[V::Early(2504.496)],
    };
    check(&[overtaker()], &arc_track(&[(100.0, 40.0)], 1000.0), 0, w);
}

// ---------------------------------------------------------------------------------------------
// evaluate: overtaking (rule 13). Target 2 km ahead, 50 m off, course 000 at 2 m/s:
// w = (0, −3), TCPA 2000/3 = 666.67 s, DCPA 50; β = ±1.43, |α| = 178.57 → overtaking. At 100 s
// p = (±50, 1700), range 1700.74 > 600. Either side is allowed.
#[test]
fn overtaking_starboard_40_passes_clear() {
    // Target at x = −50. Heading 040: w = (−3.214, 2 − 3.830), |w| = 3.698; |p × w| =
    // |(−50)(−1.830) − 1700·(−3.214)| = 5555 → DCPA 1502.0 m, the target on the port side.
    let w = Want {
        kind: EncounterKind::Overtaking,
        cpa0: (50.0, 666.667),
        first: First::At(100.0, 40.0),
        min_distance_m: 1502.004,
        passed: Some(Passed::Port),
        violations: &[],
    };
    check(
        &[ship(-50.0, 2000.0, 0.0, 2.0)],
        &track(&[(100.0, 40.0)], 1200.0),
        0,
        w,
    );
}
#[test]
fn overtaking_starboard_40_passes_clear_arc() {
    // As `overtaking_starboard_40_passes_clear`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::Overtaking,
        cpa0: (50.0, 666.667),
        first: First::At(100.0, 40.0),
        min_distance_m: 1494.838,
        passed: Some(Passed::Port),
        violations: &[],
    };
    check(
        &[ship(-50.0, 2000.0, 0.0, 2.0)],
        &arc_track(&[(100.0, 40.0)], 1200.0),
        0,
        w,
    );
}
#[test]
fn overtaking_port_40_passes_clear() {
    // Mirror image (target at x = +50, turn to 320): a port turn is allowed when overtaking.
    let w = Want {
        kind: EncounterKind::Overtaking,
        cpa0: (50.0, 666.667),
        first: First::At(100.0, -40.0),
        min_distance_m: 1502.004,
        passed: Some(Passed::Starboard),
        violations: &[],
    };
    check(
        &[ship(50.0, 2000.0, 0.0, 2.0)],
        &track(&[(100.0, 320.0)], 1200.0),
        0,
        w,
    );
}
#[test]
fn overtaking_port_40_passes_clear_arc() {
    // As `overtaking_port_40_passes_clear`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::Overtaking,
        cpa0: (50.0, 666.667),
        first: First::At(100.0, -40.0),
        min_distance_m: 1494.838,
        passed: Some(Passed::Starboard),
        violations: &[],
    };
    check(
        &[ship(50.0, 2000.0, 0.0, 2.0)],
        &arc_track(&[(100.0, 320.0)], 1200.0),
        0,
        w,
    );
}
#[test]
fn overtaking_10_degrees_is_not_substantial() {
    // Target at x = −50. Heading 010: w = (−0.868, 2 − 4.924), |w| = 3.050; |p × w| =
    // |(−50)(−2.924) − 1700·(−0.868)| = 1622 → DCPA 531.8 m, port side; 10 < 30.
    let w = Want {
        kind: EncounterKind::Overtaking,
        cpa0: (50.0, 666.667),
        first: First::At(100.0, 10.0),
        min_distance_m: 531.834,
        passed: Some(Passed::Port),
        violations: &[V::Small(10.0)],
    };
    check(
        &[ship(-50.0, 2000.0, 0.0, 2.0)],
        &track(&[(100.0, 10.0)], 1200.0),
        0,
        w,
    );
}
#[test]
fn overtaking_10_degrees_is_not_substantial_arc() {
    // As `overtaking_10_degrees_is_not_substantial`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::Overtaking,
        cpa0: (50.0, 666.667),
        first: First::At(100.0, 10.0),
        min_distance_m: 529.687,
        passed: Some(Passed::Port),
        violations: &[V::Small(10.0)],
    };
    check(
        &[ship(-50.0, 2000.0, 0.0, 2.0)],
        &arc_track(&[(100.0, 10.0)], 1200.0),
        0,
        w,
    );
}

#[test]
fn overtaking_without_action() {
    // Holding course: passes 50 m off, the target to port; no action, 50 < D.
    let w = Want {
        kind: EncounterKind::Overtaking,
        cpa0: (50.0, 666.667),
        first: First::Never,
        min_distance_m: 50.0,
        passed: Some(Passed::Port),
        violations: &[V::NoAction, V::Domain(50.0)],
    };
    check(&[ship(-50.0, 2000.0, 0.0, 2.0)], &track(&[], 1200.0), 0, w);
}

// ---------------------------------------------------------------------------------------------
// evaluate: ambiguous. Target (−150, 1500) course 180 at 5 m/s: β = atan2(−150, 1500) =
// −5.71, α = 174.29 − 180 = −5.71: just outside the head-on cone, both negative → no
// crossing sector. w = (0, −10): TCPA 150 s, DCPA 150 < D. At 20 s own (0, 100), target
// (−150, 1400), p = (−150, 1300), range 1308.63 > 600. Either side is allowed.

fn ambiguous() -> MovingShip {
    ship(-150.0, 1500.0, 180.0, 5.0)
}
#[test]
fn ambiguous_port_40_is_allowed() {
    // Heading 320: w = (3.214, −8.830), |w| = 9.397; |p × w| = |(−150)(−8.830) − 1300·3.214|
    // = 2853.7 → DCPA 303.67 m.
    let w = Want {
        kind: EncounterKind::Ambiguous,
        cpa0: (150.0, 150.0),
        first: First::At(20.0, -40.0),
        min_distance_m: 303.672,
        passed: None,
        violations: &[],
    };
    check(&[ambiguous()], &track(&[(20.0, 320.0)], 600.0), 0, w);
}
#[test]
fn ambiguous_port_40_is_allowed_arc() {
    // As `ambiguous_port_40_is_allowed`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::Ambiguous,
        cpa0: (150.0, 150.0),
        first: First::At(20.0, -40.0),
        min_distance_m: 295.122,
        passed: None,
        violations: &[],
    };
    check(&[ambiguous()], &arc_track(&[(20.0, 320.0)], 600.0), 0, w);
}
#[test]
fn ambiguous_starboard_40_is_allowed() {
    // Heading 040: w = (−3.214, −8.830); |p × w| = 150·8.830 + 1300·3.214 = 5503 → 585.58 m.
    let w = Want {
        kind: EncounterKind::Ambiguous,
        cpa0: (150.0, 150.0),
        first: First::At(20.0, 40.0),
        min_distance_m: 585.580,
        passed: None,
        violations: &[],
    };
    check(&[ambiguous()], &track(&[(20.0, 40.0)], 600.0), 0, w);
}
#[test]
fn ambiguous_starboard_40_is_allowed_arc() {
    // As `ambiguous_starboard_40_is_allowed`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::Ambiguous,
        cpa0: (150.0, 150.0),
        first: First::At(20.0, 40.0),
        min_distance_m: 577.030,
        passed: None,
        violations: &[],
    };
    check(&[ambiguous()], &arc_track(&[(20.0, 40.0)], 600.0), 0, w);
}

#[test]
fn ambiguous_without_action() {
    // Holding course: a give-way duty with no action, and 150 < D.
    let w = Want {
        kind: EncounterKind::Ambiguous,
        cpa0: (150.0, 150.0),
        first: First::Never,
        min_distance_m: 150.0,
        passed: None,
        violations: &[V::NoAction, V::Domain(150.0)],
    };
    check(&[ambiguous()], &track(&[], 600.0), 0, w);
}

// ---------------------------------------------------------------------------------------------
// evaluate: no risk.

#[test]
fn no_risk_parallel_abeam() {
    // 1000 m abeam on the same course and speed: w = 0 → TCPA 0, DCPA 1000 > D.
    let w = Want {
        kind: EncounterKind::NoRisk,
        cpa0: (1000.0, 0.0),
        first: First::Never,
        min_distance_m: 1000.0,
        passed: None,
        violations: &[],
    };
    check(&[ship(1000.0, 0.0, 0.0, 5.0)], &track(&[], 600.0), 0, w);
}

#[test]
fn no_risk_beyond_the_horizon() {
    // Head-on 25 km: TCPA 2500 s > 2400 s, at 2400 s still 1000 m apart. Track to 600 s:
    // the distance closes to 25 000 − 10·600 = 19 000 m.
    let w = Want {
        kind: EncounterKind::NoRisk,
        cpa0: (0.0, 2500.0),
        first: First::Never,
        min_distance_m: 19_000.0,
        passed: None,
        violations: &[],
    };
    check(&[ship(0.0, 25_000.0, 180.0, 5.0)], &track(&[], 600.0), 0, w);
}

#[test]
fn no_risk_any_turn_is_compliant() {
    // 1000 m abeam; starboard 040 at 100 s from (0, 500), target (1000, 500): w = (−3.214,
    // 5 − 3.830), |w| = 3.420; p × w = 1000·1.170 = 1170 → 342.02 m (> D). No duty, no breach.
    let w = Want {
        kind: EncounterKind::NoRisk,
        cpa0: (1000.0, 0.0),
        first: First::Unchecked,
        min_distance_m: 342.020,
        passed: None,
        violations: &[],
    };
    check(
        &[ship(1000.0, 0.0, 0.0, 5.0)],
        &track(&[(100.0, 40.0)], 1000.0),
        0,
        w,
    );
}
