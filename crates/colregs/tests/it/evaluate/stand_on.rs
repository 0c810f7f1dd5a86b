//! Crossing, the own ship standing on (rule 17): held, acted early, port turns, in extremis, excused by another ship's duty.

use super::crossing_give_way::gw;
use super::overtaking::overtaker;
use super::*;

// ---------------------------------------------------------------------------------------------
// evaluate: crossing, own stand-on (rule 17). Target (−3000, 3000) course 090 at 5 m/s:
// collision at (0, 3000) at 600 s; at time t (holding) p = (−a, a) with a = 3000 − 5 t, range
// a√2. Range 400 (2 D) at t = 543.4; range 250 (1.25 D) at t = 564.6.

fn so() -> MovingShip {
    ship(-3000.0, 3000.0, 90.0, 5.0)
}
#[test]
fn crossing_stand_on_holds_then_turns_to_starboard() {
    // Holds to 545 s: a = 275, range 388.91 < 400 → action permitted. Heading 080:
    // w = (5 − 4.924, −0.868) = (0.0760, −0.8682), |w| = 0.8716; p × w = (−275)(−0.8682) −
    // 275·0.0760 = 217.88 → DCPA 249.99 m (> D) at 545 + 342 s. A starboard turn, no breach.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(545.0, 80.0),
        min_distance_m: 249.986,
        passed: None,
        violations: &[],
    };
    check(&[so()], &track(&[(545.0, 80.0)], 1400.0), 0, w);
}
#[test]
fn crossing_stand_on_holds_then_turns_to_starboard_arc() {
    // As `crossing_stand_on_holds_then_turns_to_starboard`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(545.0, 80.0),
        min_distance_m: 241.357,
        passed: None,
        violations: &[],
    };
    check(&[so()], &arc_track(&[(545.0, 80.0)], 1400.0), 0, w);
}
#[test]
fn crossing_stand_on_altering_at_long_range_acted_early() {
    // Starboard 040 at 100 s: range 3535.53 > 400 → early. w = (5 − 3.214, −3.830),
    // |w| = 4.226; p = (−2500, 2500), p × w = 2500·3.830 − 2500·1.786 = 5110 → DCPA 1209.22 m.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 40.0),
        min_distance_m: 1209.224,
        passed: None,
        violations: &[V::Early(3535.534)],
    };
    check(&[so()], &track(&[(100.0, 40.0)], 1400.0), 0, w);
}
#[test]
fn crossing_stand_on_altering_at_long_range_acted_early_arc() {
    // As `crossing_stand_on_altering_at_long_range_acted_early`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 40.0),
        min_distance_m: 1203.887,
        passed: None,
        violations: &[V::Early(3535.534)],
    };
    check(&[so()], &arc_track(&[(100.0, 40.0)], 1400.0), 0, w);
}
#[test]
fn crossing_stand_on_port_turn_for_a_port_ship() {
    // At 550 s: a = 250, range 353.55, between 250 (in extremis) and 400 (permitted). Port to
    // 270: both now on reciprocal courses on y = 2750 and y = 3000 → DCPA 250 m at
    // TCPA = 2500/100 = 25 s. Rule 17(c) broken.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(550.0, -90.0),
        min_distance_m: 250.0,
        passed: None,
        violations: &[V::PortForPort],
    };
    check(&[so()], &track(&[(550.0, 270.0)], 1400.0), 0, w);
}
#[test]
fn crossing_stand_on_port_turn_for_a_port_ship_arc() {
    // As `crossing_stand_on_port_turn_for_a_port_ship`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(550.0, -90.0),
        min_distance_m: 234.085,
        passed: None,
        violations: &[V::PortForPort],
    };
    check(&[so()], &arc_track(&[(550.0, 270.0)], 1400.0), 0, w);
}
#[test]
fn crossing_stand_on_port_turn_in_extremis_is_allowed() {
    // At 565 s: a = 175, range 247.49 < 250 → in extremis (17(b)). Port to 225: w = (5 +
    // 3.536, 3.536), |w| = 9.239; p × w = (−175)(3.536) − 175·8.536 = −2112.4 → DCPA 228.65 m
    // (> D) at 565 + 10.3 s.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(565.0, -135.0),
        min_distance_m: 228.649,
        passed: None,
        violations: &[],
    };
    check(&[so()], &track(&[(565.0, 225.0)], 1400.0), 0, w);
}
#[test]
fn crossing_stand_on_port_turn_in_extremis_is_allowed_arc() {
    // As `crossing_stand_on_port_turn_in_extremis_is_allowed`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(565.0, -135.0),
        min_distance_m: 205.218,
        passed: None,
        violations: &[],
    };
    check(&[so()], &arc_track(&[(565.0, 225.0)], 1400.0), 0, w);
}

#[test]
fn crossing_stand_on_holding_course_breaks_only_the_domain() {
    // Holding course and speed is the stand-on duty; the give-way ship's failure shows as the
    // collision at (0, 3000) at 600 s: distance 0.
    let w = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::Never,
        min_distance_m: 0.0,
        passed: None,
        violations: &[V::Domain(0.0)],
    };
    check(&[so()], &track(&[], 1200.0), 0, w);
}
#[test]
fn stand_on_alteration_as_give_way_ship_to_another_is_not_held_against_it() {
    // Ship 0 from port (stand-on), ship 1 from starboard (give-way), both on collision courses
    // for 600 s. Starboard 045 at 100 s, range 3535.53 to each: early for the stand-on duty but
    // made as the give-way ship (module doc). Ship 1: as `crossing_give_way_starboard_45_...`.
    // Ship 0: w = (5 − 3.536, −3.536), |w| = 3.8268; p = (−2500, 2500), p × w = 2500·3.536 −
    // 2500·1.464 = 5177.7 → DCPA 1352.99 m.
    let ships = [so(), gw()];
    let t = track(&[(100.0, 45.0)], 1200.0);
    let stand_on = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 45.0),
        min_distance_m: 1352.990,
        passed: None,
        violations: &[],
    };
    let give_way = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 45.0),
        min_distance_m: 1352.990,
        passed: Some(Passed::Astern),
        violations: &[],
    };
    check(&ships, &t, 0, stand_on);
    check(&ships, &t, 1, give_way);
}
#[test]
fn stand_on_alteration_as_give_way_ship_to_another_is_not_held_against_it_arc() {
    // As `stand_on_alteration_as_give_way_ship_to_another_is_not_held_against_it`,
    // each turn a one-sample arc (`arc_track`): the same ranges at the helm orders,
    // distances on the shifted legs.
    let ships = [so(), gw()];
    let t = arc_track(&[(100.0, 45.0)], 1200.0);
    let stand_on = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 45.0),
        min_distance_m: 1347.120,
        passed: None,
        violations: &[],
    };
    let give_way = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 45.0),
        min_distance_m: 1345.331,
        passed: Some(Passed::Astern),
        violations: &[],
    };
    check(&ships, &t, 0, stand_on);
    check(&ships, &t, 1, give_way);
}

/// A second stand-on ship from port, far off: (−6000, 6000) course 090 at 5 m/s, on collision
/// with the own ship at (0, 6000) at 1200 s. p = (−6000, 6000), w = (5, −5): TCPA
/// 60000/50 = 1200 s, DCPA 0; relative bearing −45° → crossing, own ship stand-on.
fn far_port_ship() -> MovingShip {
    ship(-6000.0, 6000.0, 90.0, 5.0)
}

/// Starboard to 045 at 530 s. Against the overtaker (−150, −3000) 000 at 10 m/s: at 530 s
/// p = (−150, −350), range 380.79 < 2 D = 400 (action permitted); after the turn
/// w = (−3.5355, 6.4645), τ* = 1732.3/54.289 = 31.91 s, DCPA |p × w|/|w| = 299.548 m. Against
/// the far ship: at 530 s p = (−3350, 3350), range 4737.615 > 400 and TCPA 33500/50 = 670 s >
/// 300 s (not permitted on its own); after the turn w = (1.4645, −3.5355), τ* = 1143.76 s,
/// DCPA 6937.8/3.8268 = 1813.007 m.
fn turn_at_530() -> Vec<TrackPoint> {
    track(&[(530.0, 45.0)], 2400.0)
}

#[test]
fn stand_on_alteration_permitted_by_another_stand_on_ship_is_excused() {
    // One manoeuvre serves both ships: action is permitted for the overtaker (rule 17(a)(ii)),
    // so it is no breach of the stand-on duty to the far ship (rule 2(b); module doc).
    let ships = [overtaker(), far_port_ship()];
    let t = turn_at_530();
    let near = Want {
        kind: EncounterKind::Overtaken,
        cpa0: (150.0, 600.0),
        first: First::At(530.0, 45.0),
        min_distance_m: 299.548,
        passed: None,
        violations: &[],
    };
    let far = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 1200.0),
        first: First::At(530.0, 45.0),
        min_distance_m: 1813.007,
        passed: None,
        violations: &[],
    };
    check(&ships, &t, 0, near);
    check(&ships, &t, 1, far);
}
#[test]
fn the_same_alteration_without_the_near_ship_is_early() {
    // The far ship alone: the alteration at 4737.615 m is early (rule 17(a)).
    let far = Want {
        kind: EncounterKind::CrossingStandOn,
        cpa0: (0.0, 1200.0),
        first: First::At(530.0, 45.0),
        min_distance_m: 1813.007,
        passed: None,
        violations: &[V::Early(4737.615)],
    };
    check(&[far_port_ship()], &turn_at_530(), 0, far);
}
