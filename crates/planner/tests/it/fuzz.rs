//! Fuzzing the scenario front door and every text format with raw bytes, on stable Rust.
//!
//! - **Mutated scenarios**: the bundled scenarios, the geographic example and encounters, with
//!   numbers replaced by special or extreme values, bytes deleted, lines duplicated, fields
//!   dropped. Each must be refused with a typed error, or planned (step rule and search)
//!   without a panic, and every plan that comes back `reached` must be safe by a closed-form
//!   check written here (re-simulation, then exact closest approach per segment).
//! - **Raw bytes**: random byte strings, half of them spliced from RON tokens, fed to the
//!   scenario, vessel, rudder-schedule and cell-library parsers: a typed error or a value, never
//!   a panic.
//! - **The corpus** (`tests/corpus/*.ron`): the inputs of the hostile-input issue, each with the
//!   outcome it must have.
//!
//! Sizes: [`DEFAULT_CASES`] cases per target in a plain `cargo test`; `CGTC_FUZZ_CASES=n` runs n,
//! `CGTC_FUZZ_SEED=s` another sequence (the long pass: docs/validation.md).

use std::panic::{catch_unwind, AssertUnwindSafe};

use cgtc_planner::{plan_with, PlanError, PlannerKind, Scenario, Status};

const DEFAULT_CASES: usize = 60;
/// The sequence of a plain `cargo test` (`CGTC_FUZZ_SEED` chooses another).
const DEFAULT_SEED: u64 = 0x00f0_22ed;

/// SplitMix64 (`cgtc-testkit`): the same cases on every run of a seed.
type Rng = cgtc_testkit::SplitMix64;

const SPECIALS: [&str; 16] = [
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "0.0",
    "-0.0",
    "1e-308",
    "1e9",
    "-1e9",
    "5e-324",
    "40.0",
    "1e14",
    "96636764160.0",
    "0.001",
    "-600.0",
];

fn seeds() -> Vec<String> {
    let mut out: Vec<String> = cgtc_planner::BUNDLED_SCENARIOS
        .iter()
        .map(|(_, t)| (*t).to_string())
        .collect();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    for f in [
        "geo/channel-crossing.ron",
        "encounters/enc-014.ron",
        "encounters/enc-258.ron",
    ] {
        out.push(std::fs::read_to_string(format!("{root}/{f}")).expect("a seed scenario"));
    }
    out
}

/// One mutation: a number replaced, a byte range deleted, a line duplicated or dropped.
fn mutate(rng: &mut Rng, text: &str) -> String {
    let b = text.as_bytes();
    let mut numbers = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b".e-+".contains(&b[j])) {
                j += 1;
            }
            numbers.push((start, j));
            i = j;
        } else {
            i += 1;
        }
    }
    let lines: Vec<&str> = text.lines().collect();
    match rng.below(5) {
        0 | 1 if !numbers.is_empty() => {
            let (s, e) = numbers[rng.below(numbers.len())];
            format!(
                "{}{}{}",
                &text[..s],
                SPECIALS[rng.below(SPECIALS.len())],
                &text[e..]
            )
        }
        2 => {
            let s = rng.below(b.len());
            let e = (s + 1 + rng.below(12)).min(b.len());
            let mut v = b.to_vec();
            v.drain(s..e);
            String::from_utf8_lossy(&v).into_owned()
        }
        3 if !lines.is_empty() => {
            let k = rng.below(lines.len());
            let mut v = lines.clone();
            v.insert(k, lines[k]);
            v.join("\n")
        }
        _ if !lines.is_empty() => {
            let k = rng.below(lines.len());
            let mut v = lines.clone();
            v.remove(k);
            v.join("\n")
        }
        _ => text.to_string(),
    }
}

/// Closest approach over t ∈ [0, 1] of a point moving from `a0` to `a1` and one moving from
/// `b0` to `b1` (both straight and uniform): a quadratic in t, minimised in closed form.
fn closest(a0: (f64, f64), a1: (f64, f64), b0: (f64, f64), b1: (f64, f64)) -> f64 {
    let (px, py) = (a0.0 - b0.0, a0.1 - b0.1);
    let (vx, vy) = ((a1.0 - a0.0) - (b1.0 - b0.0), (a1.1 - a0.1) - (b1.1 - b0.1));
    let vv = vx * vx + vy * vy;
    let t = if vv > 0.0 {
        (-(px * vx + py * vy) / vv).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (px + t * vx).hypot(py + t * vy)
}

/// An independent check of a reached plan: the rudder schedule re-simulated with the MMG model,
/// then every segment of that track against every obstacle circle (a fixed point) and every
/// ship (a moving point) in closed form, and the arrival. Returns the first violations.
fn closed_form_violations(s: &Scenario, plan: &cgtc_planner::Plan, domain_m: f64) -> Vec<String> {
    use cgtc_mmg::{Ship, ShipState, Simulator, Vessel};
    let v = Vessel::load(&s.own_ship.vessel).expect("vessel");
    let sim = Simulator::governed(Ship::new(v.clone()).expect("ship")).expect("sim");
    let start = ShipState::straight(
        s.own_ship.x_east_m,
        s.own_ship.y_north_m,
        s.own_ship.heading_deg.to_radians(),
        v.service_speed_mps,
    );
    let schedule = plan.rudder_schedule();
    let Ok(mut track) = sim.run_schedule(start, &schedule) else {
        return vec!["the re-simulation failed".into()];
    };
    // The run ends on the first fixed step at or past the schedule's end: cut it there.
    let end_s = schedule.duration_s;
    if let [.., a, b] = track.as_slice() {
        if b.t_s > end_s && a.t_s < end_s {
            let cut = a.lerp(b, (end_s - a.t_s) / (b.t_s - a.t_s));
            let n = track.len();
            track[n - 1] = cut;
        }
    }
    let ship_at = |j: usize, t: f64| {
        let sh = &s.ships[j];
        let c = sh.course_deg.to_radians();
        (
            sh.x_east_m + sh.speed_mps * t * c.sin(),
            sh.y_north_m + sh.speed_mps * t * c.cos(),
        )
    };
    // The chord of a 0.5 m step of a turn of radius ≥ 60 m departs from the arc by < 1 mm.
    const ARC_TOLERANCE_M: f64 = 1e-3;
    let mut bad = Vec::new();
    for w in track.windows(2) {
        let (a, b) = (
            (w[0].x_east_m, w[0].y_north_m),
            (w[1].x_east_m, w[1].y_north_m),
        );
        for (k, ob) in s.obstacles.iter().enumerate() {
            let c = (ob.x_east_m, ob.y_north_m);
            let d = closest(a, b, c, c);
            if d < ob.radius_m + s.settings.clearance_m - ARC_TOLERANCE_M {
                bad.push(format!("t {:.1}: {d:.2} m from obstacle {k}", w[0].t_s));
            }
        }
        for (j, sh) in s.ships.iter().enumerate() {
            let d = closest(a, b, ship_at(j, w[0].t_s), ship_at(j, w[1].t_s));
            if d < domain_m + sh.domain_radius_m - ARC_TOLERANCE_M {
                bad.push(format!("t {:.1}: {d:.2} m from ship {j}", w[0].t_s));
            }
        }
        if bad.len() >= 3 {
            break;
        }
    }
    if let Some(e) = track.last() {
        let d = (e.x_east_m - s.destination.x_east_m).hypot(e.y_north_m - s.destination.y_north_m);
        if d > s.destination.arrival_tolerance_m + ARC_TOLERANCE_M {
            bad.push(format!("ends {d:.1} m from the destination"));
        }
    }
    bad
}

/// Plans an accepted scenario with `kind`; a reached plan must pass the closed-form check.
fn plan_and_check(s: &Scenario, kind: PlannerKind, what: &str) {
    let lib = std::sync::Arc::new(crate::lib());
    match plan_with(kind, s.clone(), lib.clone(), what) {
        Ok(p) if p.status == Status::Reached => {
            let domain = s
                .own_ship
                .domain_radius_m
                .unwrap_or(lib.settings().radius_m);
            let bad = closed_form_violations(s, &p, domain);
            assert!(bad.is_empty(), "{what} ({kind:?}): false safe: {bad:?}");
        }
        Ok(_) => {}
        // Any refusal is fine here: the fuzz asks for no panic and no false safe.
        Err(_) => {}
    }
}

#[test]
fn mutated_scenarios_are_refused_or_planned_safely() {
    let seeds = seeds();
    let mut rng = Rng::new(cgtc_testkit::fuzz_seed(DEFAULT_SEED));
    let (mut accepted, mut refused) = (0, 0);
    for case in 0..cgtc_testkit::fuzz_cases(DEFAULT_CASES) {
        let base = &seeds[rng.below(seeds.len())];
        let mut text = mutate(&mut rng, base);
        if rng.below(3) == 0 {
            text = mutate(&mut rng, &text);
        }
        let what = format!("case {case}");
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            match Scenario::from_ron(&text, &what) {
                Err(_) => false,
                Ok(s) => {
                    // Keep the bounded pass bounded: long routes and huge fleets are planned in the
                    // long pass only (their cost is the planners' budgets, tested elsewhere).
                    plan_and_check(&s, PlannerKind::Step, &what);
                    if s.ships.len() <= 3 || cgtc_testkit::fuzz_cases(DEFAULT_CASES) > DEFAULT_CASES
                    {
                        plan_and_check(&s, PlannerKind::Search, &what);
                    }
                    true
                }
            }
        }));
        match outcome {
            Ok(true) => accepted += 1,
            Ok(false) => refused += 1,
            Err(p) => {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                panic!("{what}: panicked: {msg}\n--- input ---\n{text}");
            }
        }
    }
    // Both sides must be exercised, or the mutations test nothing.
    assert!(
        accepted > 0 && refused > 0,
        "{accepted} accepted, {refused} refused"
    );
}

const TOKENS: [&str; 24] = [
    "Scenario(",
    "OwnShip(",
    "Destination(",
    "Obstacle(",
    "MovingShip(",
    ")",
    "(",
    "[",
    "]",
    ",",
    ":",
    "name",
    "x_east_m",
    "y_north_m",
    "lat_deg",
    "origin",
    "Some(",
    "None",
    "\"",
    "1e308",
    "NaN",
    "-0.0",
    "cells",
    "\u{feff}",
];

fn raw_bytes(rng: &mut Rng) -> Vec<u8> {
    let n = rng.below(400);
    if rng.below(2) == 0 {
        (0..n).map(|_| (rng.next_u64() & 0xff) as u8).collect()
    } else {
        let mut v = Vec::new();
        while v.len() < n {
            if rng.below(4) == 0 {
                v.push((rng.next_u64() & 0xff) as u8);
            } else {
                v.extend_from_slice(TOKENS[rng.below(TOKENS.len())].as_bytes());
            }
        }
        v
    }
}

#[test]
fn raw_bytes_never_panic_any_parser() {
    let mut rng = Rng::new(cgtc_testkit::fuzz_seed(DEFAULT_SEED) ^ 0x00ba_d0b5);
    for case in 0..cgtc_testkit::fuzz_cases(DEFAULT_CASES) * 20 {
        let bytes = raw_bytes(&mut rng);
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let r = catch_unwind(AssertUnwindSafe(|| {
            let _ = Scenario::from_ron(&text, "raw");
            let _ = Scenario::from_json(&text, "raw");
            let _ = cgtc_mmg::Vessel::from_ron(&text, "raw");
            if let Ok(s) = ron::from_str::<cgtc_mmg::RudderSchedule>(&text) {
                let _ = s.validate();
            }
            let _ = cgtc_cells::CellLibrary::from_file_text(&text, "raw");
        }));
        assert!(r.is_ok(), "case {case}: a parser panicked on {bytes:?}");
    }
}

/// What a corpus file must give, from its first line: `// expect: reached`,
/// `// expect: refused <field>`, `// expect: infeasible` or `// expect: safe` (reached or
/// failed, but a reached plan passes the closed-form check).
#[test]
fn the_corpus_of_hostile_inputs_gives_the_documented_outcomes() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/corpus");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("corpus")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "{} corpus files", files.len());
    let lib = std::sync::Arc::new(crate::lib());
    for f in files {
        let text = std::fs::read_to_string(&f).expect("read");
        let name = f.display().to_string();
        let expect = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("// expect: "))
            .unwrap_or_else(|| panic!("{name}: no `// expect:` line"))
            .to_string();
        let parsed = Scenario::from_ron(&text, &name);
        match (expect.split_once(' '), expect.as_str(), parsed) {
            (
                Some(("refused", field)),
                _,
                Err(cgtc_planner::WorldError::InvalidField { field: got, .. }),
            ) => {
                assert_eq!(got, field, "{name}");
            }
            // Bounds that need the library (R) are checked when the planner is made.
            (Some(("refused", field)), _, Ok(s)) => {
                match plan_with(PlannerKind::Search, s, lib.clone(), &name) {
                    Err(PlanError::World(cgtc_planner::WorldError::InvalidField {
                        field: got,
                        ..
                    })) => {
                        assert_eq!(got, field, "{name}")
                    }
                    other => panic!("{name}: expected refused {field}, got {other:?}"),
                }
            }
            (_, "infeasible", Ok(s)) => {
                let r = plan_with(PlannerKind::Search, s, lib.clone(), &name);
                assert!(
                    matches!(
                        r,
                        Err(PlanError::World(
                            cgtc_planner::WorldError::Infeasible { .. }
                        ))
                    ),
                    "{name}: {r:?}"
                );
            }
            (_, "infeasible", Err(e)) => {
                assert!(
                    matches!(e, cgtc_planner::WorldError::Infeasible { .. }),
                    "{name}: {e}"
                );
            }
            (_, "reached", Ok(s)) => {
                for kind in [PlannerKind::Search, PlannerKind::Step] {
                    let p = plan_with(kind, s.clone(), lib.clone(), &name).expect("plans");
                    assert_eq!(p.status, Status::Reached, "{name} ({kind:?}): {}", p.reason);
                    let domain = s
                        .own_ship
                        .domain_radius_m
                        .unwrap_or(lib.settings().radius_m);
                    assert_eq!(closed_form_violations(&s, &p, domain), Vec::<String>::new());
                }
            }
            (_, "safe", Ok(s)) => {
                plan_and_check(&s, PlannerKind::Search, &name);
                plan_and_check(&s, PlannerKind::Step, &name);
            }
            (_, _, other) => panic!("{name}: expected {expect}, got {other:?}"),
        }
    }
}

#[test]
fn the_closed_form_check_sees_what_it_must() {
    // A reached plan passes; the same plan judged against a scenario with a rock on its track,
    // or with a ship that crosses between two samples at 40 m/s, does not.
    let s = cgtc_planner::bundled_scenario("small-obstacle").expect("bundled");
    let lib = std::sync::Arc::new(crate::lib());
    let p = plan_with(PlannerKind::Step, s.clone(), lib.clone(), "t").expect("plans");
    assert_eq!(p.status, Status::Reached);
    assert!(closed_form_violations(&s, &p, 600.0).is_empty());
    let mut rock = s.clone();
    rock.obstacles.push(cgtc_planner::Obstacle {
        name: "on the track".into(),
        x_east_m: p.steps[1].start.x_east_m,
        y_north_m: p.steps[1].start.y_north_m,
        radius_m: 10.0,
    });
    assert!(!closed_form_violations(&rock, &p, 600.0).is_empty());
    // The crossing ship: 1 m domains, 40 m/s, through the own ship's position at the start of
    // step 1, at that time, on a course square to the track.
    let at = p.steps[1].start;
    let mut fast = s.clone();
    fast.ships.push(cgtc_planner::MovingShip {
        name: "fast".into(),
        x_east_m: at.x_east_m + 40.0 * p.steps[1].start_t_s,
        y_north_m: at.y_north_m,
        course_deg: 270.0,
        speed_mps: 40.0,
        domain_radius_m: 1.0,
        behaviour: Default::default(),
    });
    assert!(!closed_form_violations(&fast, &p, 1.0).is_empty());
}
