//! Crossing, the own ship giving way (rule 15): astern, ahead, too small, late, at once, too close, no action.

use super::*;

// ---------------------------------------------------------------------------------------------
// evaluate: crossing, own give-way (rules 15, 16). Target (3000, 3000) course 270 at 5 m/s:
// collision at (0, 3000) at 600 s; range(t) = 4242.64 − 7.0711 t while both hold; at 100 s
// own (0, 500), target (2500, 3000), p = (2500, 2500), range 3535.53.

const GIVE_WAY: [f64; 4] = [3000.0, 3000.0, 270.0, 5.0];

pub(super) fn gw() -> MovingShip {
    ship(GIVE_WAY[0], GIVE_WAY[1], GIVE_WAY[2], GIVE_WAY[3])
}
#[test]
fn crossing_give_way_starboard_45_passes_astern() {
    // Heading 045 at 100 s: w = (−5 − 3.536, −3.536), |w| = 9.239; p × w = 2500·(8.536 −
    // 3.536) = 12 500 → DCPA 1352.99 m. Own reaches y = 3000 after 2500/3.536 = 707 s
    // (t = 807) at x = 2500; the target is then at x = 3000 − 4036 = −1036, moving west, so
    // x = 2500 is behind it → astern.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 45.0),
        min_distance_m: 1352.990,
        passed: Some(Passed::Astern),
        violations: &[],
    };
    check(&[gw()], &track(&[(100.0, 45.0)], 1200.0), 0, w);
}
#[test]
fn crossing_give_way_starboard_45_passes_astern_arc() {
    // As `crossing_give_way_starboard_45_passes_astern`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 45.0),
        min_distance_m: 1345.331,
        passed: Some(Passed::Astern),
        violations: &[],
    };
    check(&[gw()], &arc_track(&[(100.0, 45.0)], 1200.0), 0, w);
}
#[test]
fn crossing_give_way_port_40_crosses_ahead() {
    // Heading 320 at 100 s: w = (−5 + 3.214, −3.830), |w| = 4.226; |p × w| = 2500·(3.830 −
    // 1.786) = 5110 → DCPA 1209.22 m. Own reaches y = 3000 after 2500/3.830 = 652.7 s
    // (t = 752.7) at x = −2098; the target is at x = −763, moving west → the own ship is
    // before it: ahead. A port turn where starboard is required, and crossing ahead.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, -40.0),
        min_distance_m: 1209.224,
        passed: Some(Passed::Ahead),
        violations: &[V::Port(-40.0), V::CrossedAhead],
    };
    check(&[gw()], &track(&[(100.0, 320.0)], 1200.0), 0, w);
}
#[test]
fn crossing_give_way_port_40_crosses_ahead_arc() {
    // As `crossing_give_way_port_40_crosses_ahead`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, -40.0),
        min_distance_m: 1203.887,
        passed: Some(Passed::Ahead),
        violations: &[V::Port(-40.0), V::CrossedAhead],
    };
    check(&[gw()], &arc_track(&[(100.0, 320.0)], 1200.0), 0, w);
}
#[test]
fn crossing_give_way_starboard_then_port_crosses_ahead() {
    // Starboard 040 at 100 s (the first action, +40), then 330 at 200 s from (500 s40,
    // 500 + 500 c40) = (321.39, 883.02); the target is at (2000, 3000), p = (1678.61, 2116.98).
    // On 330: w = (−5 + 2.5, −4.330), |w| = 5; p × w = 1678.61·(−4.330) + 2116.98·2.5 =
    // −1975.9 → DCPA 395.2 m at (4196.5 + 9166.5)/25 = 534.5 s after 200 (t = 734.5). Own
    // reaches y = 3000 after 2116.98/4.330 = 488.9 s (t = 688.9) at x = 321.39 − 2.5·488.9 =
    // −900.9; the target is at x = 3000 − 3444.5 = −444.5, moving west → ahead of it.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 40.0),
        min_distance_m: 395.227,
        passed: Some(Passed::Ahead),
        violations: &[V::CrossedAhead],
    };
    check(
        &[gw()],
        &track(&[(100.0, 40.0), (200.0, 330.0)], 1200.0),
        0,
        w,
    );
}
#[test]
fn crossing_give_way_starboard_then_port_crosses_ahead_arc() {
    // As `crossing_give_way_starboard_then_port_crosses_ahead`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 40.0),
        min_distance_m: 392.091,
        passed: Some(Passed::Ahead),
        violations: &[V::CrossedAhead],
    };
    check(
        &[gw()],
        &arc_track(&[(100.0, 40.0), (200.0, 330.0)], 1200.0),
        0,
        w,
    );
}
#[test]
fn crossing_give_way_10_degrees_is_not_substantial() {
    // Heading 010 at 100 s: w = (−5 − 0.868, −4.924), |w| = 7.660; p × w = 2500·(5.868 −
    // 4.924) = 2360 → DCPA 308.14 m (> D). Own reaches y = 3000 at t = 100 + 507.7 at
    // x = 440.8; the target is at x = −38.6 → astern. 10 < 30 → not substantial.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 10.0),
        min_distance_m: 308.142,
        passed: Some(Passed::Astern),
        violations: &[V::Small(10.0)],
    };
    check(&[gw()], &track(&[(100.0, 10.0)], 1200.0), 0, w);
}
#[test]
fn crossing_give_way_10_degrees_is_not_substantial_arc() {
    // As `crossing_give_way_10_degrees_is_not_substantial`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(100.0, 10.0),
        min_distance_m: 306.557,
        passed: Some(Passed::Astern),
        violations: &[V::Small(10.0)],
    };
    check(&[gw()], &arc_track(&[(100.0, 10.0)], 1200.0), 0, w);
}
#[test]
fn crossing_give_way_action_inside_the_action_distance_is_late() {
    // At 520 s: own (0, 2600), target (400, 3000), range 400√2 = 565.69 < 3 D = 600 → late.
    // Heading 060: w = (−5 − 4.330, −2.5), |w| = 9.659; p × w = 400·(9.330 − 2.5) = 2732 →
    // DCPA 282.84 m (> D). Own reaches y = 3000 after 160 s at x = 692.8; the target is at
    // x = −400 → astern.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(520.0, 60.0),
        min_distance_m: 282.843,
        passed: Some(Passed::Astern),
        violations: &[V::Late(565.685)],
    };
    check(&[gw()], &track(&[(520.0, 60.0)], 1200.0), 0, w);
}
#[test]
fn crossing_give_way_action_inside_the_action_distance_is_late_arc() {
    // As `crossing_give_way_action_inside_the_action_distance_is_late`,
    // each turn a one-sample arc (`arc_track`): the same ranges at the helm orders,
    // distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(520.0, 60.0),
        min_distance_m: 272.432,
        passed: Some(Passed::Astern),
        violations: &[V::Late(565.685)],
    };
    check(&[gw()], &arc_track(&[(520.0, 60.0)], 1200.0), 0, w);
}
// An encounter that begins inside the action window: target at (400, 400) on 270 at 5 m/s;
// collision at (0, 400) at 80 s. At t = 0: p = (400, 400), range 565.69 < 3 D = 600, w = (−5, −5),
// TCPA = 4000/50 = 80 s < 480: acting early is impossible, acting at once (helm order within
// `immediate_action_s` = 30 s of the start) is not late. β = +45°, α = −45°: crossing give-way.

fn inside() -> MovingShip {
    ship(400.0, 400.0, 270.0, 5.0)
}
#[test]
fn crossing_give_way_begun_inside_the_window_acting_at_once_is_not_late() {
    // Heading 090 at 5 s (own (0, 25)): own (5(t − 5), 25), target (400 − 5t, 400); p = (425 −
    // 10t, 375), least at t = 42.5 s: 375 m (before the turn the range is at least 530 m). Own
    // stays on y = 25 and never crosses the target's course line y = 400.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 80.0),
        first: First::At(5.0, 90.0),
        min_distance_m: 375.0,
        passed: None,
        violations: &[],
    };
    check(&[inside()], &track(&[(5.0, 90.0)], 600.0), 0, w);
}
#[test]
fn crossing_give_way_begun_inside_the_window_acting_after_35_s_is_late() {
    // Heading 090 at 35 s: own (0, 175), target (225, 400), range 225√2 = 318.20 < 600, and on
    // the old course w = (−5, −5), TCPA = 2250/50 = 45 s < 480: late (35 s > 30 s after the
    // start). Then own (5(t − 35), 175), p = (575 − 10t, 225): least 225 m at t = 57.5 s.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 80.0),
        first: First::At(35.0, 90.0),
        min_distance_m: 225.0,
        passed: None,
        violations: &[V::Late(318.198)],
    };
    check(&[inside()], &track(&[(35.0, 90.0)], 600.0), 0, w);
}
#[test]
fn a_helm_order_in_the_first_sample_begins_the_action_at_the_start() {
    // As the at-once case, with the rudder marker already on the sample at t = 0 (the order
    // given at the start, the heading changing by the next sample): the action begins at 0 s.
    let mut t = track(&[(5.0, 90.0)], 600.0);
    t[0].rudder_deg = 20.0;
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 80.0),
        first: First::At(0.0, 90.0),
        min_distance_m: 375.0,
        passed: None,
        violations: &[],
    };
    check(&[inside()], &t, 0, w);
}
#[test]
fn crossing_give_way_too_close_enters_the_domain() {
    // At 510 s: own (0, 2550), target (450, 3000), range 636.40 > 600 → in time. Heading 035
    // (≥ 30, substantial): w = (−5 − 2.868, −4.096), |w| = 8.870; p × w = 450·(7.868 −
    // 4.096) = 1697.4 → DCPA 191.37 m < D. Own reaches y = 3000 after 450/4.096 = 109.9 s at
    // x = 315.1; the target is at x = 3000 − 3099.3 = −99.3 → astern. Only the domain is broken.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(510.0, 35.0),
        min_distance_m: 191.368,
        passed: Some(Passed::Astern),
        violations: &[V::Domain(191.368)],
    };
    check(&[gw()], &track(&[(510.0, 35.0)], 1200.0), 0, w);
}
#[test]
fn crossing_give_way_too_close_enters_the_domain_arc() {
    // As `crossing_give_way_too_close_enters_the_domain`, each turn a one-sample arc
    // (`arc_track`): the same ranges at the helm orders, distances on the shifted legs.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (0.0, 600.0),
        first: First::At(510.0, 35.0),
        min_distance_m: 185.508,
        passed: Some(Passed::Astern),
        violations: &[V::Domain(185.508)],
    };
    check(&[gw()], &arc_track(&[(510.0, 35.0)], 1200.0), 0, w);
}

#[test]
fn crossing_give_way_without_action() {
    // Target (3000, 3100) course 270: p·w = −(15 000 + 15 500) → TCPA 610 s; |p × w| =
    // |3000·(−5) − 3100·(−5)| = 500, |w| = 7.071 → DCPA 70.71 m. β = atan(3000/3100) = 44.06,
    // α = 224.06 − 270 = −45.94 → give-way. Own reaches y = 3100 at 620 s at x = 0; the target
    // is at x = −100 → astern.
    let w = Want {
        kind: EncounterKind::CrossingGiveWay,
        cpa0: (70.711, 610.0),
        first: First::Never,
        min_distance_m: 70.711,
        passed: Some(Passed::Astern),
        violations: &[V::NoAction, V::Domain(70.711)],
    };
    check(
        &[ship(3000.0, 3100.0, 270.0, 5.0)],
        &track(&[], 1200.0),
        0,
        w,
    );
}
