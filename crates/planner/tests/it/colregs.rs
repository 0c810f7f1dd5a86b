//! The COLREGs evaluator (`cgtc_planner::colregs`) against values worked out by hand from the
//! rules, the sector thresholds and the closest-approach formulas of
//! `shared/reference/encounters-and-planners.md`, never from the implementation.
//!
//! Frame: x east, y north (m), headings clockwise from north (deg). Every encounter is built so
//! the arithmetic stays small: the own ship starts at the origin heading 000 at 5 m/s, the own
//! domain and every target's domain are 100 m, so the domain sum is D = 200 m and, with the
//! default settings, the action distance is 3 D = 600 m, the action-permitted distance
//! 2 D = 400 m and the in-extremis distance 1.25 D = 250 m. Own tracks are straight legs sampled
//! every 5 s; a turn is an instantaneous heading change at a sample, which carries a ±20°
//! rudder marker (+ starboard), so the helm order and the heading change fall on the same time.
//!
//! An action begins at the first sample of the helm order's rising edge (a rudder of at least
//! 0.5°): the sample that carries the marker, or the track's first sample when the marker is
//! already there (the track starts steady). Both track forms are kept: an instantaneous turn
//! ([`track`]) and a one-sample arc ([`arc_track`]).
//!
//! Shorthand in the derivations: p = target − own (m), w = v_target − v_own (m/s),
//! TCPA = −p·w / |w|², DCPA = |p × w| / |w|; s40 = sin 40° = 0.6428, c40 = cos 40° = 0.7660,
//! and so on.

use cgtc_planner::colregs::{
    classify, classify_bearings, cpa, crossing_of_course_line, evaluate, relative_bearings,
};
use cgtc_planner::{
    ColregsSettings, EncounterKind, MovingShip, Passed, Role, TrackPoint, Violation, World,
};
use nalgebra::{Point2, Vector2};

use crate::free;

/// Own domain radius (m).
const OWN_DOMAIN_M: f64 = 100.0;
/// Every target's domain radius (m).
const TARGET_DOMAIN_M: f64 = 100.0;
/// The domain sum D (m).
const D: f64 = OWN_DOMAIN_M + TARGET_DOMAIN_M;
/// Own speed (m/s).
const SPEED: f64 = 5.0;
/// Sample spacing of the hand-made tracks (s).
const DT: f64 = 5.0;
/// Tolerance on distances (m): the world's checks may take the documented 0.05 m along-track
/// allowance (`SAMPLE_ALONG_TRACK_ALLOWANCE_M`) off a measured distance.
const TOL_M: f64 = 0.1;
/// Tolerance on angles (deg) and times (s): the inputs are exact, only rounding remains.
const TOL: f64 = 1e-6;

fn ship(x_east_m: f64, y_north_m: f64, course_deg: f64, speed_mps: f64) -> MovingShip {
    MovingShip {
        name: String::new(),
        x_east_m,
        y_north_m,
        course_deg,
        speed_mps,
        domain_radius_m: TARGET_DOMAIN_M,
    }
}

fn world(ships: &[MovingShip]) -> World {
    let mut s = free(0.0, (0.0, 20_000.0));
    s.own_ship.domain_radius_m = Some(OWN_DOMAIN_M);
    s.ships = ships.to_vec();
    World::new(&s, OWN_DOMAIN_M, 200.0)
}

/// The own track: from the origin heading 000 at [`SPEED`], a sample every [`DT`] up to `end_s`;
/// at each `(t, heading)` of `turns` the heading becomes `heading` at that sample (the leg up to
/// it is sailed on the old heading), and that sample carries a ±20° rudder marker.
fn track(turns: &[(f64, f64)], end_s: f64) -> Vec<TrackPoint> {
    let mut out = vec![TrackPoint::new(0.0, 0.0, 0.0, 0.0, 0.0)];
    let (mut x, mut y, mut h) = (0.0_f64, 0.0_f64, 0.0_f64);
    let n = (end_s / DT).round() as usize;
    for k in 1..=n {
        let t = k as f64 * DT;
        x += SPEED * DT * h.to_radians().sin();
        y += SPEED * DT * h.to_radians().cos();
        let mut rudder = 0.0;
        if let Some(&(_, new)) = turns.iter().find(|(tt, _)| (tt - t).abs() < 1e-9) {
            let change = (new - h + 540.0).rem_euclid(360.0) - 180.0;
            rudder = 20.0_f64.copysign(change);
            h = new;
        }
        out.push(TrackPoint::new(t, x, y, h, rudder));
    }
    out
}

/// As [`track`], but each turn is a circular arc over one sample: the sample at `t` still has
/// the old heading and carries the ±20° rudder marker (the helm order), the leg to `t + DT` is
/// the arc's chord, `SPEED·DT·sin(Δ/2)/(Δ/2)` long on the mean heading, and the sample at
/// `t + DT` has the new heading. The position at the helm order is the one of [`track`], so
/// every range at an action is the same; the later legs are shifted by the difference of the
/// chord and the corner, which moves each distance by a few metres (recomputed with the same
/// closed-form DCPA on the shifted leg).
fn arc_track(turns: &[(f64, f64)], end_s: f64) -> Vec<TrackPoint> {
    let turn_at = |t: f64| {
        turns
            .iter()
            .find(|(tt, _)| (tt - t).abs() < 1e-9)
            .map(|&(_, h)| h)
    };
    let wrap = |d: f64| (d + 540.0).rem_euclid(360.0) - 180.0;
    let mut out = vec![TrackPoint::new(0.0, 0.0, 0.0, 0.0, 0.0)];
    let (mut x, mut y, mut h) = (0.0_f64, 0.0_f64, 0.0_f64);
    let n = (end_s / DT).round() as usize;
    for k in 1..=n {
        let t = k as f64 * DT;
        if let Some(new) = turn_at(t - DT) {
            let change = wrap(new - h);
            let mean = (h + change / 2.0).to_radians();
            let half = change.abs().to_radians() / 2.0;
            let chord = SPEED * DT * if half > 0.0 { half.sin() / half } else { 1.0 };
            x += chord * mean.sin();
            y += chord * mean.cos();
            h = new;
        } else {
            x += SPEED * DT * h.to_radians().sin();
            y += SPEED * DT * h.to_radians().cos();
        }
        let rudder = turn_at(t).map_or(0.0, |new| 20.0_f64.copysign(wrap(new - h)));
        out.push(TrackPoint::new(t, x, y, h, rudder));
    }
    out
}

/// A violation as expected, with its hand-computed number. The fixed second numbers (domain
/// sum, action distance, action-permitted distance) are checked against D, 3 D and 2 D.
#[derive(Debug, Clone, Copy)]
enum V {
    /// `DomainEntered { distance_m, required_m: D }`.
    Domain(f64),
    NoAction,
    /// `LateAction { range_m, action_distance_m: 3 D }`.
    Late(f64),
    /// `NotSubstantial { alteration_deg }`.
    Small(f64),
    /// `PortTurn { alteration_deg }`.
    Port(f64),
    CrossedAhead,
    StbdToStbd,
    /// `StandOnActedEarly { range_m, permitted_m: 2 D }`.
    Early(f64),
    PortForPort,
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn matches(got: &Violation, want: V) -> bool {
    match (got, want) {
        (
            Violation::DomainEntered {
                distance_m,
                required_m,
            },
            V::Domain(d),
        ) => close(*distance_m, d, TOL_M) && close(*required_m, D, TOL),
        (Violation::NoAction, V::NoAction) => true,
        (
            Violation::LateAction {
                range_m,
                action_distance_m,
            },
            V::Late(r),
        ) => close(*range_m, r, TOL_M) && close(*action_distance_m, 3.0 * D, TOL),
        (Violation::NotSubstantial { alteration_deg }, V::Small(a)) => {
            close(*alteration_deg, a, TOL)
        }
        (Violation::PortTurn { alteration_deg }, V::Port(a)) => close(*alteration_deg, a, TOL),
        (Violation::CrossedAhead, V::CrossedAhead) => true,
        (Violation::StarboardToStarboard, V::StbdToStbd) => true,
        (
            Violation::StandOnActedEarly {
                range_m,
                permitted_m,
            },
            V::Early(r),
        ) => close(*range_m, r, TOL_M) && close(*permitted_m, 2.0 * D, TOL),
        (Violation::PortTurnForPortShip, V::PortForPort) => true,
        _ => false,
    }
}

/// The own ship's duty for each kind, from the rules: the give-way kinds keep out of the way,
/// the stand-on kinds keep course and speed.
fn duty(kind: EncounterKind) -> Role {
    match kind {
        EncounterKind::HeadOn
        | EncounterKind::CrossingGiveWay
        | EncounterKind::Overtaking
        | EncounterKind::Ambiguous => Role::GiveWay,
        EncounterKind::CrossingStandOn | EncounterKind::Overtaken => Role::StandOn,
        _ => Role::None,
    }
}

/// The first action as expected.
#[derive(Debug, Clone, Copy)]
enum First {
    /// `first_action_t_s` and `first_action_deg` both `None`.
    Never,
    /// Began at this time (s), of this size (deg, + starboard).
    At(f64, f64),
    /// Not checked (no duty, so the docs do not fix it).
    Unchecked,
}

/// What one encounter report must say.
struct Want {
    kind: EncounterKind,
    /// Initial (DCPA m, TCPA s) on the courses at t = 0.
    cpa0: (f64, f64),
    first: First,
    min_distance_m: f64,
    /// `None`: not checked (the docs fix the vocabulary of `passed` only for head-on,
    /// overtaking and crossing give-way encounters).
    passed: Option<Passed>,
    violations: &'static [V],
}

/// Evaluates `track` against `ships` with the default settings and checks the report on ship
/// `j` against `want`; all mismatches are listed at once.
fn check(ships: &[MovingShip], track: &[TrackPoint], j: usize, want: Want) {
    let w = world(ships);
    let reports = evaluate(&w, track, SPEED, &ColregsSettings::default());
    let r = reports
        .iter()
        .find(|r| r.ship == j)
        .unwrap_or_else(|| panic!("no report on ship {j}: {reports:?}"));
    let mut bad = Vec::new();
    if r.kind != want.kind {
        bad.push(format!("kind {:?}, want {:?}", r.kind, want.kind));
    }
    if r.role != duty(want.kind) {
        bad.push(format!("role {:?}, want {:?}", r.role, duty(want.kind)));
    }
    if !close(r.initial_dcpa_m, want.cpa0.0, TOL_M) || !close(r.initial_tcpa_s, want.cpa0.1, 1e-3) {
        bad.push(format!(
            "initial cpa ({}, {}), want {:?}",
            r.initial_dcpa_m, r.initial_tcpa_s, want.cpa0
        ));
    }
    let first_ok = match want.first {
        First::Never => r.first_action_t_s.is_none() && r.first_action_deg.is_none(),
        First::At(t, deg) => {
            r.first_action_t_s.is_some_and(|x| close(x, t, TOL))
                && r.first_action_deg.is_some_and(|x| close(x, deg, TOL))
        }
        First::Unchecked => true,
    };
    if !first_ok {
        bad.push(format!(
            "first action ({:?} s, {:?}°), want {:?}",
            r.first_action_t_s, r.first_action_deg, want.first
        ));
    }
    if !close(r.min_distance_m, want.min_distance_m, TOL_M) {
        bad.push(format!(
            "min distance {}, want {}",
            r.min_distance_m, want.min_distance_m
        ));
    }
    if want.passed.is_some() && r.passed != want.passed {
        bad.push(format!("passed {:?}, want {:?}", r.passed, want.passed));
    }
    let all_found = want
        .violations
        .iter()
        .all(|&v| r.violations.iter().filter(|g| matches(g, v)).count() == 1);
    if !all_found || r.violations.len() != want.violations.len() {
        bad.push(format!(
            "violations {:?}, want {:?}",
            r.violations, want.violations
        ));
    }
    if r.compliant != want.violations.is_empty() {
        bad.push(format!(
            "compliant {}, want {}",
            r.compliant,
            want.violations.is_empty()
        ));
    }
    assert!(bad.is_empty(), "ship {j}: {}", bad.join("; "));
}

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

// ---------------------------------------------------------------------------------------------
// evaluate: crossing, own give-way (rules 15, 16). Target (3000, 3000) course 270 at 5 m/s:
// collision at (0, 3000) at 600 s; range(t) = 4242.64 − 7.0711 t while both hold; at 100 s
// own (0, 500), target (2500, 3000), p = (2500, 2500), range 3535.53.

const GIVE_WAY: [f64; 4] = [3000.0, 3000.0, 270.0, 5.0];

fn gw() -> MovingShip {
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

// ---------------------------------------------------------------------------------------------
// evaluate: being overtaken (rules 13, 17). Target (−150, −3000) course 000 at 10 m/s:
// w = (0, 5), TCPA 3000/5 = 600, DCPA 150; β = 180 + 2.86 ≡ −177.14, α = 2.86 → overtaken.

fn overtaker() -> MovingShip {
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
