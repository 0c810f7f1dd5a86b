//! Sectors, roles, relative bearings, the closest point of approach, classification and the
//! crossing of a course line, each by hand.

use super::*;

// ---------------------------------------------------------------------------------------------
// classify_bearings: the sectors and their boundaries.

#[test]
fn sectors_and_their_boundaries() {
    use EncounterKind::*;
    // (β, α, kind). Order of the tests (module doc): overtaken (|β| > 112.5, |α| ≤ 67.5),
    // overtaking (|α| > 112.5, |β| ≤ 67.5), head-on (|β| ≤ 5, |α| ≤ 5), crossing give-way
    // (0 < β < 112.5, −112.5 < α ≤ 5), crossing stand-on (0 < α < 112.5, −112.5 < β ≤ 5),
    // otherwise ambiguous.
    let cases: &[(f64, f64, EncounterKind)] = &[
        // Overtaken: dead astern, same course.
        (180.0, 0.0, Overtaken),
        // |β| just above 112.5 on either side.
        (112.6, 0.0, Overtaken),
        (-112.6, 10.0, Overtaken),
        // Just forward of 112.5: β = 112.4, α = 0 fits crossing give-way (0 < β < 112.5,
        // α = 0 ≤ 5); β = −112.4, α = 10 fits crossing stand-on (0 < α < 112.5).
        (112.4, 0.0, CrossingGiveWay),
        (-112.4, 10.0, CrossingStandOn),
        // α edge of overtaken: 67.4 in, 67.6 out; at β = 180 no crossing sector fits
        // (β not in (0, 112.5) nor (−112.5, 5]) → ambiguous.
        (180.0, 67.4, Overtaken),
        (180.0, -67.4, Overtaken),
        (180.0, 67.6, Ambiguous),
        (180.0, -67.6, Ambiguous),
        // Overtaking: dead ahead on the same course (α = 180), and |α| just above 112.5.
        (0.0, 180.0, Overtaking),
        (0.0, 112.6, Overtaking),
        (10.0, -112.6, Overtaking),
        // |α| just below 112.5: (0, 112.4) is crossing stand-on (0 < α < 112.5, β = 0 ≤ 5);
        // (10, −112.4) is crossing give-way (β = 10, −112.5 < α ≤ 5).
        (0.0, 112.4, CrossingStandOn),
        (10.0, -112.4, CrossingGiveWay),
        // β edge of overtaking: 67.4 in; 67.6 out, and with α = 180 no crossing fits.
        (67.4, 180.0, Overtaking),
        (-67.4, 180.0, Overtaking),
        (67.6, 180.0, Ambiguous),
        (-67.6, 180.0, Ambiguous),
        // Head-on: the cone is closed (≤ 5).
        (0.0, 0.0, HeadOn),
        (4.9, 4.9, HeadOn),
        (-4.9, -4.9, HeadOn),
        (5.0, 5.0, HeadOn),
        (-5.0, -5.0, HeadOn),
        // Just outside the cone: β = 5.1 > 0 with α ≤ 5 is give-way; α = 5.1 > 0 with β ≤ 5 is
        // stand-on; both negative fits neither crossing sector → ambiguous.
        (5.1, 0.0, CrossingGiveWay),
        (5.1, -5.1, CrossingGiveWay),
        (4.9, -5.1, CrossingGiveWay),
        (0.0, 5.1, CrossingStandOn),
        (-5.1, 5.1, CrossingStandOn),
        (-5.1, 0.0, Ambiguous),
        (-5.1, -5.1, Ambiguous),
        (-4.9, -5.1, Ambiguous),
        // Crossing give-way, inside and across each edge.
        (45.0, -45.0, CrossingGiveWay),
        (90.0, 0.0, CrossingGiveWay),
        (45.0, 5.0, CrossingGiveWay),
        (45.0, 5.1, Ambiguous), // α > 5 and β > 5: neither crossing sector.
        (45.0, -112.4, CrossingGiveWay),
        (45.0, -112.6, Overtaking), // |α| > 112.5 with |β| ≤ 67.5.
        (0.1, -45.0, CrossingGiveWay),
        (0.0, -45.0, Ambiguous), // β > 0 is strict; α < 0 rules out stand-on.
        (-0.1, -45.0, Ambiguous),
        // Crossing stand-on, inside and across each edge.
        (-45.0, 45.0, CrossingStandOn),
        (0.0, 90.0, CrossingStandOn),
        (5.0, 45.0, CrossingStandOn), // β ≤ 5 closed; α = 45 > 5 rules out give-way.
        (5.1, 45.0, Ambiguous),
        (-112.4, 45.0, CrossingStandOn),
        (-112.6, 45.0, Overtaken), // |β| > 112.5 with |α| ≤ 67.5.
        (-45.0, 112.4, CrossingStandOn),
        (-45.0, 112.6, Overtaking), // |α| > 112.5 with |β| ≤ 67.5.
        (-45.0, 0.1, CrossingStandOn),
        (-45.0, 0.0, Ambiguous), // α > 0 is strict; β < 0 rules out give-way.
        // Far aft and far off the other's bow: no sector.
        (-150.0, 150.0, Ambiguous),
    ];
    let bad: Vec<String> = cases
        .iter()
        .filter_map(|&(b, a, want)| {
            let got = classify_bearings(b, a);
            (got != want).then(|| format!("β {b} α {a}: {got:?}, want {want:?}"))
        })
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn roles_and_starboard_requirement() {
    use EncounterKind::*;
    // Roles from the rules (see `duty`); the first action must be to starboard for head-on
    // (rule 14) and crossing give-way (rule 15) only; overtaking and ambiguous may pass on
    // either side, stand-on and no-risk have no first action to make.
    for (kind, starboard) in [
        (NoRisk, false),
        (HeadOn, true),
        (CrossingGiveWay, true),
        (Overtaking, false),
        (Overtaken, false),
        (Ambiguous, false),
    ] {
        assert_eq!(kind.role(), duty(kind), "{kind:?}");
        assert_eq!(kind.starboard_required(), starboard, "{kind:?}");
    }
    assert_eq!(CrossingStandOn.role(), Role::StandOn);
}

// ---------------------------------------------------------------------------------------------
// relative_bearings and cpa on hand-solved geometry.

fn check_bearings(
    own: (f64, f64),
    heading: f64,
    target: (f64, f64),
    course: f64,
    want: (f64, f64),
) {
    let (b, a) = relative_bearings(
        &Point2::new(own.0, own.1),
        heading,
        &Point2::new(target.0, target.1),
        course,
    );
    assert!(
        close(b, want.0, 1e-3) && close(a, want.1, 1e-3),
        "own {own:?} {heading}°, target {target:?} {course}°: ({b}, {a}), want {want:?}"
    );
}

#[test]
fn relative_bearings_by_hand() {
    // Target NE: bearing 045 − heading 000 → β = 45; own seen from it at 225 − course 270 → −45.
    check_bearings((0.0, 0.0), 0.0, (1000.0, 1000.0), 270.0, (45.0, -45.0));
    // Heading east, target due north: β = 000 − 090 = −90; own bears 180 − course 180 → 0.
    check_bearings((0.0, 0.0), 90.0, (0.0, 1000.0), 180.0, (-90.0, 0.0));
    // Offset own position: target 1000 m due north, β = 0 − 30 = −30; α = 180 − 210 = −30.
    check_bearings((100.0, 200.0), 30.0, (100.0, 1200.0), 210.0, (-30.0, -30.0));
    // Wrapping: target due east, β = 90 − 350 = −260 ≡ 100; α = 270 − 10 = 260 ≡ −100.
    check_bearings((0.0, 0.0), 350.0, (1000.0, 0.0), 10.0, (100.0, -100.0));
    // Dead astern: β = 180 − 0 = 180 (the interval (−180, 180] keeps +180); α = 0 − 0 = 0.
    check_bearings((0.0, 0.0), 0.0, (0.0, -1000.0), 0.0, (180.0, 0.0));
    // 3-4-5: bearing atan2(300, 400) = 36.8699; own from target at 216.8699 − 0 ≡ −143.1301.
    check_bearings((0.0, 0.0), 0.0, (300.0, 400.0), 0.0, (36.8699, -143.1301));
}

fn check_cpa(p: (f64, f64), w: (f64, f64), want: (f64, f64)) {
    let (d, t) = cpa(&Vector2::new(p.0, p.1), &Vector2::new(w.0, w.1));
    assert!(
        close(d, want.0, 1e-6) && close(t, want.1, 1e-6),
        "p {p:?} w {w:?}: (DCPA, TCPA) = ({d}, {t}), want {want:?}"
    );
}

#[test]
fn cpa_by_hand() {
    // Straight at each other: TCPA = 1000·10/100 = 100, DCPA 0.
    check_cpa((0.0, 1000.0), (0.0, -10.0), (0.0, 100.0));
    // Crossing ahead: TCPA = −(−10 000)/100 = 100; p + 100 w = (0, 1000) → 1000.
    check_cpa((1000.0, 1000.0), (-10.0, 0.0), (1000.0, 100.0));
    // p·w = −1800 − 3200 = −5000, |w|² = 25 → 200 s; p + 200 w = (0, 0).
    check_cpa((-600.0, 800.0), (3.0, -4.0), (0.0, 200.0));
    // p·w = −3000 → 120 s; p + 120 w = (1000 − 360, 480) = (640, 480) → 800.
    check_cpa((1000.0, 0.0), (-3.0, 4.0), (800.0, 120.0));
    // No relative motion: TCPA 0, DCPA |p| = 500 (3-4-5).
    check_cpa((300.0, 400.0), (0.0, 0.0), (500.0, 0.0));
    // Opening: p·w = +5000 > 0, TCPA 0 and DCPA |p| = 1000.
    check_cpa((0.0, 1000.0), (0.0, 5.0), (1000.0, 0.0));
    // Moving across, p ⟂ w: the distance only opens, TCPA 0, DCPA 500.
    check_cpa((0.0, 500.0), (5.0, 0.0), (500.0, 0.0));
}

// ---------------------------------------------------------------------------------------------
// classify: risk (domain sum, horizon) and the sector.

fn check_classify(target: MovingShip, want: (EncounterKind, f64, f64)) {
    let w = world(&[target]);
    let (k, d, t) = classify(
        &w,
        0,
        &Point2::new(0.0, 0.0),
        0.0,
        SPEED,
        &ColregsSettings::default(),
    );
    assert!(
        k == want.0 && close(d, want.1, 1e-6) && close(t, want.2, 1e-6),
        "got ({k:?}, {d}, {t}), want {want:?}"
    );
}

#[test]
fn classify_by_hand() {
    // Reciprocal 199 m abeam: w = (0, −10), TCPA = 6000/10 = 600, DCPA 199 < D = 200 → risk;
    // β = atan(199/6000) = 1.90°, α = 1.90° → head-on.
    check_classify(
        ship(199.0, 6000.0, 180.0, 5.0),
        (EncounterKind::HeadOn, 199.0, 600.0),
    );
    // 201 m abeam: DCPA 201 > D → no risk.
    check_classify(
        ship(201.0, 6000.0, 180.0, 5.0),
        (EncounterKind::NoRisk, 201.0, 600.0),
    );
    // Head-on 23.9 km: TCPA 2390 s ≤ 2400 s (risk horizon) and DCPA 0 → risk.
    check_classify(
        ship(0.0, 23_900.0, 180.0, 5.0),
        (EncounterKind::HeadOn, 0.0, 2390.0),
    );
    // Head-on 25 km: TCPA 2500 s; at 2400 s still 1000 m apart → no risk on either reading
    // of "within the horizon".
    check_classify(
        ship(0.0, 25_000.0, 180.0, 5.0),
        (EncounterKind::NoRisk, 0.0, 2500.0),
    );
    // Crossing from starboard on a collision course: (3000, 3000) course 270; p·w = −30 000,
    // |w|² = 50 → 600 s, DCPA 0; β = 45, α = 225 − 270 = −45 → crossing give-way.
    check_classify(
        ship(3000.0, 3000.0, 270.0, 5.0),
        (EncounterKind::CrossingGiveWay, 0.0, 600.0),
    );
    // Mirror from port, course 090: β = −45, α = 135 − 90 = 45 → crossing stand-on.
    check_classify(
        ship(-3000.0, 3000.0, 90.0, 5.0),
        (EncounterKind::CrossingStandOn, 0.0, 600.0),
    );
}

// ---------------------------------------------------------------------------------------------
// crossing_of_course_line.

fn check_crossing(target: (f64, f64), v: (f64, f64), want: Option<Passed>) {
    // Own ship due north from the origin at 5 m/s for 400 s (to y = 2000).
    let t = track(&[], 400.0);
    let got = crossing_of_course_line(&t, Point2::new(target.0, target.1), Vector2::new(v.0, v.1));
    assert_eq!(got, want, "target {target:?} v {v:?}");
}

#[test]
fn crossing_of_course_line_by_hand() {
    // Course line y = 1000, own crosses it at t = 200 at x = 0. Eastbound from −500: at 200 s
    // the target is at x = +500, so x = 0 lies behind it → astern.
    check_crossing((-500.0, 1000.0), (5.0, 0.0), Some(Passed::Astern));
    // Eastbound from −1500: at 200 s at x = −500, x = 0 lies before it → ahead.
    check_crossing((-1500.0, 1000.0), (5.0, 0.0), Some(Passed::Ahead));
    // Westbound from 1500: at 200 s at x = 500, moving west, x = 0 is before it → ahead.
    check_crossing((1500.0, 1000.0), (-5.0, 0.0), Some(Passed::Ahead));
    // Westbound from 500: at 200 s at x = −500, x = 0 is behind it → astern.
    check_crossing((500.0, 1000.0), (-5.0, 0.0), Some(Passed::Astern));
    // Course line y = 2500 lies beyond the track's end (y = 2000) → never crossed.
    check_crossing((-500.0, 2500.0), (5.0, 0.0), None);
}
