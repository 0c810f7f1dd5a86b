//! `judge_passage`: head-on and crossing tracks, each duty checked against a value derived here.

use cgtc_colregs::{judge_passage, Duty, EncounterKind, PassageReport, Role, TrackPoint};
use cgtc_world::{ColregsSettings, Scenario, World};

const SPEED_MPS: f64 = 6.0;

/// A ship 12 km dead ahead on the reciprocal course at 5 m/s (domains 600 + 900 = 1500 m).
const HEAD_ON: &str = r#"(
    name: "head-on",
    own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0,
               domain_radius_m: Some(600.0)),
    destination: (x_east_m: 0.0, y_north_m: 20000.0, arrival_tolerance_m: 300.0),
    ships: [(name: "ferry", x_east_m: 0.0, y_north_m: 12000.0, course_deg: 180.0,
             speed_mps: 5.0, domain_radius_m: 900.0)],
)"#;

/// A ship from the own port side, 7 km west and 7 km north, east at 6 m/s: both reach (0, 7000)
/// at t = 7000 / 6 = 1166.7 s. It sees the own ship on its starboard side: it gives way, the own
/// ship stands on.
const CROSSING_FROM_PORT: &str = r#"(
    name: "crossing from port",
    own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0,
               domain_radius_m: Some(600.0)),
    destination: (x_east_m: 0.0, y_north_m: 20000.0, arrival_tolerance_m: 300.0),
    ships: [(name: "coaster", x_east_m: -7000.0, y_north_m: 7000.0, course_deg: 90.0,
             speed_mps: 6.0, domain_radius_m: 900.0)],
)"#;

/// A track at 6 m/s from the origin heading north: legs of (duration s, heading change deg) at
/// a constant turning rate, integrated in 0.25 s steps at the step's mid heading, sampled every
/// 10 s while turning (rudder 15°) and every 60 s otherwise.
fn sail(legs: &[(f64, f64)]) -> Vec<TrackPoint> {
    let (mut t, mut x, mut y, mut h) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut out = vec![TrackPoint::new(0.0, 0.0, 0.0, 0.0, 0.0)];
    for &(dur, turn) in legs {
        let n = (dur / 0.25).round() as usize;
        let rate = turn / dur;
        let every = if turn != 0.0 { 40 } else { 240 };
        if turn != 0.0 {
            if let Some(last) = out.last_mut() {
                last.rudder_deg = 15.0f64.copysign(turn);
            }
        }
        for k in 1..=n {
            let mid = (h + 0.125 * rate).to_radians();
            x += 0.25 * SPEED_MPS * mid.sin();
            y += 0.25 * SPEED_MPS * mid.cos();
            h += 0.25 * rate;
            t += 0.25;
            if k % every == 0 || k == n {
                let rudder = if turn != 0.0 && k < n {
                    15.0f64.copysign(turn)
                } else {
                    0.0
                };
                out.push(TrackPoint::new(t, x, y, h, rudder));
            }
        }
    }
    out
}

fn judge(scenario: &str, track: &[TrackPoint]) -> PassageReport {
    let s = Scenario::from_ron(scenario, "test").expect("scenario");
    let world = World::new(&s, 600.0, 600.0);
    let mut r = judge_passage(&world, track, SPEED_MPS, &ColregsSettings::default());
    assert_eq!(r.len(), 1);
    r.remove(0)
}

fn duty(r: &PassageReport, d: Duty) -> &cgtc_colregs::DutyCheck {
    r.duties
        .iter()
        .find(|c| c.duty == d)
        .unwrap_or_else(|| panic!("no {d:?} in {r:#?}"))
}

fn close(got: Option<f64>, want: f64, tol: f64) {
    let g = got.expect("a value");
    assert!((g - want).abs() <= tol, "{g} against {want} ± {tol}");
}

#[test]
fn straight_through_a_head_on_ship_is_a_collision_course_and_no_action() {
    let r = judge(HEAD_ON, &sail(&[(2400.0, 0.0)]));
    assert_eq!((r.kind, r.role), (EncounterKind::HeadOn, Role::GiveWay));
    assert!(!r.compliant);
    // Closing at 11 m/s with no miss, the 300 s projection reaches the 1500 m domain sum once
    // the range is 1500 + 11 · 300 = 4800 m: at t = (12000 − 4800) / 11 = 654.545 s.
    let c = duty(&r, Duty::NoCollisionCourse);
    assert!(!c.held);
    close(c.t_s, 7200.0 / 11.0, 1e-6);
    assert!(!duty(&r, Duty::EarlyAction).held, "no action at all");
}

#[test]
fn an_early_substantial_starboard_alteration_held_until_clear_keeps_every_duty() {
    // 15° of rudder from t = 10 s turns 35° by t = 70 s; then 035° held. Worked out in
    // `cgtc judge`'s test (crates/cli/tests/it/judge.rs): from t = 70 s the ferry's relative
    // motion passes 3790.4 m off at t = 1079.5 s, on the own port side.
    let r = judge(HEAD_ON, &sail(&[(10.0, 0.0), (60.0, 35.0), (2330.0, 0.0)]));
    assert!(r.compliant, "{r:#?}");
    // The helm order at t = 10 s, when the ferry is 12000 − 11 · 10 = 11 890 m off, closing at
    // 11 m/s: 1080.9 s to the closest approach, far above 420 s.
    let e = duty(&r, Duty::EarlyAction);
    close(e.t_s, 10.0, 1e-9);
    close(e.measured_value, 11_890.0 / 11.0, 1e-6);
    close(duty(&r, Duty::StarboardAction).measured_value, 35.0, 1e-6);
    // 35° within the 120 s after t = 10 s.
    close(duty(&r, Duty::ReadilyApparent).measured_value, 35.0, 1e-6);
    // Steady again at t = 70 s: the projection from there passes 3790.4 m off.
    let enough = duty(&r, Duty::EnoughByItself);
    close(enough.t_s, 70.0, 1e-9);
    close(enough.measured_value, 3790.4, 1.0);
    close(duty(&r, Duty::CourseHeld).measured_value, 0.0, 1e-9);
    assert!(duty(&r, Duty::PassingSide).held);
    // Past and clear at the closest approach (the range there is above 1500 m).
    close(r.clear_t_s, 1079.5, 1.0);
}

#[test]
fn turning_back_toward_the_ship_before_it_is_clear_breaks_the_held_course() {
    // The same alteration, then back to north over 60 s from t = 600 s: the ferry, then
    // 1930 m west and 6000 m north, is on the own port side; the turn back is to port, toward
    // it. After it the own ship runs north about 2040 m east of the ferry's line, which keeps
    // the 1500 m: the only fault is the held course (35° off the new course).
    let r = judge(
        HEAD_ON,
        &sail(&[
            (10.0, 0.0),
            (60.0, 35.0),
            (530.0, 0.0),
            (60.0, -35.0),
            (1740.0, 0.0),
        ]),
    );
    assert!(!r.compliant);
    let held = duty(&r, Duty::CourseHeld);
    assert!(!held.held);
    close(held.measured_value, 35.0, 1e-6);
    assert!(held.note.contains("toward the ship"), "{}", held.note);
    assert!(duty(&r, Duty::NoCollisionCourse).held, "{r:#?}");
    assert!(duty(&r, Duty::EnoughByItself).held);
}

#[test]
fn a_stand_on_ship_that_holds_on_into_a_collision_course_is_judged_by_r_g1() {
    let r = judge(CROSSING_FROM_PORT, &sail(&[(2400.0, 0.0)]));
    assert_eq!(
        (r.kind, r.role),
        (EncounterKind::CrossingStandOn, Role::StandOn)
    );
    // Course held (17(a)(i)) ...
    assert!(duty(&r, Duty::CourseHeld).held);
    // ... into a collision course: relative speed 6√2 m/s with no miss, so the 300 s
    // projection meets 1500 m at range 1500 + 300 · 6√2 = 4045.6 m, √2 (7000 − 6t) = 4045.6,
    // t = 689.88 s (the brute-force scan: 690.0 s at its 0.5 s moments).
    let c = duty(&r, Duty::NoCollisionCourse);
    assert!(!c.held);
    close(
        c.t_s,
        (7000.0 - (1500.0 + 300.0 * 6.0 * 2f64.sqrt()) / 2f64.sqrt()) / 6.0,
        1e-6,
    );
}

#[test]
fn a_stand_on_ship_may_alter_before_the_situation_stands() {
    // 40° to starboard at t = 60 s: the coaster is then (−6640, 6640) m off, 9390.3 m; the
    // projection within 420 s keeps 9390 − 420 · 8.49 = 5826 m, so the situation does not
    // stand yet (the first of the four stages: either ship free to manoeuvre). On 040° from
    // about t = 100 s (own ship near (80, 584) m, the coaster at (−6400, 7000) m) the relative
    // velocity (6, 0) − 6 (sin 40°, cos 40°) = (2.143, −4.596) m/s passes |r × w| / |w| ≈
    // 3160 m off: the projection never meets the 1500 m, and the situation never stands.
    let r = judge(
        CROSSING_FROM_PORT,
        &sail(&[(60.0, 0.0), (40.0, 40.0), (2300.0, 0.0)]),
    );
    let held = duty(&r, Duty::CourseHeld);
    assert!(held.held, "{r:#?}");
    assert!(held.note.contains("never stood"), "{}", held.note);
    assert!(r.compliant, "{r:#?}");
}

#[test]
fn where_give_way_ships_are_taken_to_act_an_alteration_while_the_situation_stands_breaks_17a() {
    // Straight on, the 420 s projection meets the 1500 m once the range is 1500 + 420 · 6√2 =
    // 5063.8 m: √2 (7000 − 6t) = 5063.8, t = 569.9 s. At t = 600 s the coaster is
    // (−3400, 3400) m off, 4808 m (above 2 × 1500 m) with 566.7 s to the closest approach
    // (above 300 s): with `give_way_ships_act` the stand-on ship may not act yet.
    let s = Scenario::from_ron(CROSSING_FROM_PORT, "test").expect("scenario");
    let world = World::new(&s, 600.0, 600.0);
    let mut settings = ColregsSettings::default();
    settings.passage.give_way_ships_act = true;
    let track = sail(&[(600.0, 0.0), (40.0, 40.0), (1760.0, 0.0)]);
    let r = judge_passage(&world, &track, SPEED_MPS, &settings).remove(0);
    let held = duty(&r, Duty::CourseHeld);
    assert!(!held.held, "{r:#?}");
    assert_eq!(held.rule, "17(a)(i)");
    close(held.t_s, 600.0, 1e-9);
    assert!(held.note.contains("4808 m off"), "{}", held.note);
    // By default the give-way ship that has not acted permits it (the test below).
    assert!(judge(CROSSING_FROM_PORT, &track).compliant);
}

#[test]
fn a_stand_on_ship_acts_to_starboard_once_the_give_way_ship_has_not() {
    // At t = 600 s the coaster is (−3400, 3400) m off, closing at (6, −6) m/s: closest
    // approach (0 m) after 566.7 s, so the 420 s projection still meets the domains,
    // |(−3400, 3400) + 420 (6, −6)| = |(−880, 880)| = 1244.5 m < 1500 m: the give-way ship has
    // not acted when it had to, and the own ship may act. 40° to starboard keeps every duty
    // (the brute-force scan: never on a collision course; closest 1593 m).
    let r = judge(
        CROSSING_FROM_PORT,
        &sail(&[(600.0, 0.0), (40.0, 40.0), (1760.0, 0.0)]),
    );
    assert!(r.compliant, "{r:#?}");
    close(duty(&r, Duty::StandOnStarboard).measured_value, 40.0, 1e-6);
    // The same at t = 600 s to port: for a ship on the own port side, 17(c).
    let r = judge(
        CROSSING_FROM_PORT,
        &sail(&[(600.0, 0.0), (40.0, -40.0), (1760.0, 0.0)]),
    );
    let s = duty(&r, Duty::StandOnStarboard);
    assert!(!s.held);
    close(s.measured_value, -40.0, 1e-6);
}

#[test]
fn a_sample_repeated_where_two_steps_join_changes_nothing() {
    // A plan's steps share their joining sample; the judge reads one sample per instant.
    let track = sail(&[(10.0, 0.0), (60.0, 35.0), (2330.0, 0.0)]);
    let mut doubled = Vec::new();
    for p in &track {
        doubled.push(*p);
        doubled.push(*p);
    }
    assert_eq!(judge(HEAD_ON, &doubled), judge(HEAD_ON, &track));
    assert!(judge(HEAD_ON, &doubled).compliant);
}

// ---------------------------------------------------------------------------------------------
// Speed in the passage (issue 27). A ship from starboard at (3000, 3600), west at 5 m/s, the
// own ship north at 6 m/s: both at (0, 3600) at 600 s (domains 600 + 900 = 1500 m).

/// From starboard, on a collision course: the own ship gives way.
const CROSSING_FROM_STARBOARD: &str = r#"(
    name: "crossing from starboard",
    own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0,
               domain_radius_m: Some(600.0)),
    destination: (x_east_m: 0.0, y_north_m: 20000.0, arrival_tolerance_m: 300.0),
    ships: [(name: "ferry", x_east_m: 3000.0, y_north_m: 3600.0, course_deg: 270.0,
             speed_mps: 5.0, domain_radius_m: 900.0)],
)"#;

/// Straight north from the origin, a sample every 5 s, at `speed(t)` over the leg from t.
fn sail_speeds(end_s: f64, speed: impl Fn(f64) -> f64) -> Vec<TrackPoint> {
    let mut y = 0.0;
    (0..=(end_s / 5.0) as usize)
        .map(|k| {
            let t = 5.0 * k as f64;
            let p = TrackPoint::new(t, 0.0, y, 0.0, 0.0);
            y += 5.0 * speed(t);
            p
        })
        .collect()
}

#[test]
fn a_give_way_ship_that_slows_early_and_enough_keeps_every_duty() {
    // Slowing from 6 to 2 m/s at 100 s. Early: at 100 s the own ship is at (0, 600), the ship at
    // (2500, 3600); at 6 m/s the relative motion is (−5, −6): TCPA (2500·5 + 3000·6)/61 = 500 s
    // ≥ 420. Apparent: 2/6 = 0.333 of the start speed ≤ 0.51. Enough by itself: from 100 s at
    // 2 m/s, p(t) = (3000 − 5t, 3200 − 2t), w = (−5, −2): DCPA |3000·(−2) − 3200·(−5)|/√29 =
    // 10 000/√29 = 1856.95 m ≥ 1500. Held: neither course nor speed changes again. Astern: the
    // own ship reaches y = 3600 at 100 + 3000/2 = 1600 s, long after the ship crossed x = 0.
    let r = judge(
        CROSSING_FROM_STARBOARD,
        &sail_speeds(2400.0, |t| if t < 100.0 { 6.0 } else { 2.0 }),
    );
    assert_eq!(r.kind, EncounterKind::CrossingGiveWay);
    let early = duty(&r, Duty::EarlyAction);
    assert!(early.held, "{early:?}");
    assert_eq!(early.t_s, Some(100.0));
    close(early.measured_value, 500.0, 1e-6);
    let apparent = duty(&r, Duty::ReadilyApparent);
    assert!(apparent.held);
    close(apparent.measured_value, 2.0 / 6.0, 1e-9);
    let enough = duty(&r, Duty::EnoughByItself);
    assert!(enough.held, "{enough:?}");
    close(enough.measured_value, 10_000.0 / 29f64.sqrt(), 1e-6);
    assert!(duty(&r, Duty::CourseHeld).held);
    assert!(duty(&r, Duty::StarboardAction).held);
    assert!(r.compliant, "{r:#?}");
}

#[test]
fn a_give_way_ship_that_takes_up_speed_again_before_the_ship_is_clear_breaks_the_hold() {
    // As above, but back to 6 m/s at 500 s. At 2 m/s the range would stop closing at
    // t* = (3000·5 + 3200·2)/29 = 737.9 s, so at 500 s the ship is not yet past and clear: the
    // first steady window at 6 m/s begins at 500 s and the hold is broken there.
    let r = judge(
        CROSSING_FROM_STARBOARD,
        &sail_speeds(2400.0, |t| {
            if (100.0..500.0).contains(&t) {
                2.0
            } else {
                6.0
            }
        }),
    );
    let held = duty(&r, Duty::CourseHeld);
    assert!(!held.held, "{held:?}");
    assert_eq!(held.t_s, Some(500.0));
    assert!(
        held.note.contains("took up 6.00 m/s again"),
        "{}",
        held.note
    );
    assert!(!r.compliant);
}

#[test]
fn a_stand_on_ship_that_slows_once_the_situation_stands_breaks_17a() {
    // The ship from port (both at (0, 7000) at 1166.7 s, relative motion (6, −6)): straight on,
    // the 420 s projection first meets the 1500 m at √2 (7000 − 6t) = 1500 + 420 · 6√2, t =
    // 569.9 s (the test above). Slowing to 3 m/s at 600 s, the coaster (−3400, 3400) m off,
    // 4808 m (above 2 × 1500 m) with 566.7 s to the closest approach (above 300 s): with
    // `give_way_ships_act` action is not permitted yet, so 17(a)(i) is broken, and named as a
    // change of speed. By default the give-way ship that has not acted permits it; and the same
    // slowing at 100 s, before the situation stood, is no departure at all.
    let s = Scenario::from_ron(CROSSING_FROM_PORT, "test").expect("scenario");
    let world = World::new(&s, 600.0, 600.0);
    let mut settings = ColregsSettings::default();
    settings.passage.give_way_ships_act = true;
    let track = sail_speeds(2400.0, |t| if t < 600.0 { 6.0 } else { 3.0 });
    let r = judge_passage(&world, &track, SPEED_MPS, &settings).remove(0);
    assert_eq!(r.role, Role::StandOn);
    let held = duty(&r, Duty::CourseHeld);
    assert!(!held.held, "{held:?}");
    assert_eq!(held.t_s, Some(600.0));
    assert!(
        held.note.contains("changed speed from 6.00 to 3.00 m/s"),
        "{}",
        held.note
    );
    assert!(held.note.contains("4808 m off"), "{}", held.note);
    assert!(duty(&judge(CROSSING_FROM_PORT, &track), Duty::CourseHeld).held);
    let before = sail_speeds(2400.0, |t| if t < 100.0 { 6.0 } else { 3.0 });
    let r = judge_passage(&world, &before, SPEED_MPS, &settings).remove(0);
    assert!(duty(&r, Duty::CourseHeld).held, "{r:#?}");
}

#[test]
fn a_course_alteration_after_a_slowing_is_timed_at_the_slower_speed() {
    // Slowing from 6 to 4.8 m/s at 100 s (20 %: a change of speed, not readily apparent — 0.8 of
    // the start speed > 0.51 — so not the first action), then the helm to starboard at 220 s:
    // the alteration is the first action, and its TCPA is taken on the present course and
    // speed. At 220 s the own ship is at (0, 600 + 4.8·120) = (0, 1176), the ship at (3000 −
    // 5·220, 3600) = (1900, 3600): q = (1900, 2424), and at 4.8 m/s north w = (−5, −4.8), TCPA
    // (1900·5 + 2424·4.8)/(25 + 23.04) = 21 135.2/48.04 = 439.95 s ≥ 420: early. At the start
    // speed it would read (9500 + 2424·6)/61 = 394.16 s: late.
    let mut y = 0.0f64;
    let mut x = 0.0f64;
    let mut track = Vec::new();
    let mut h = 0.0f64;
    for k in 0..=200 {
        let t = 10.0 * k as f64;
        // 15° a sample from 220 s to 250 s, the helm over from 220 s until 250 s.
        let turning = (220.0..250.0).contains(&t);
        track.push(TrackPoint::new(
            t,
            x,
            y,
            h,
            if turning { 15.0 } else { 0.0 },
        ));
        let u = if t < 100.0 { 6.0 } else { 4.8 };
        let next_h = if turning { h + 15.0 } else { h };
        let mid = (0.5 * (h + next_h)).to_radians();
        x += 10.0 * u * mid.sin();
        y += 10.0 * u * mid.cos();
        h = next_h;
    }
    let r = judge(CROSSING_FROM_STARBOARD, &track);
    assert_eq!(r.kind, EncounterKind::CrossingGiveWay);
    let early = duty(&r, Duty::EarlyAction);
    assert_eq!(early.t_s, Some(220.0), "{early:?}");
    close(early.measured_value, 21_135.2 / 48.04, 1e-6);
    assert!(early.held, "{early:?}");
}
