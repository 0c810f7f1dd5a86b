//! Hostile vessel files and rudder schedules: the bundled texts with numbers replaced by special
//! or extreme values, bytes deleted and lines duplicated. Whatever the parser accepts must be
//! refused with a typed error or simulated without a panic.
//!
//! [`DEFAULT_CASES`] seeded cases per format; set `CGTC_FUZZ_CASES` for a longer pass.

use std::panic::{catch_unwind, AssertUnwindSafe};

use cgtc_mmg::{RudderSchedule, Ship, ShipState, Simulator, Vessel};

/// Cases per format in a plain `cargo test`.
const DEFAULT_CASES: usize = 150;

/// SplitMix64 (`cgtc-testkit`): the same cases on every run.
type Rng = cgtc_testkit::SplitMix64;

const SPECIALS: [&str; 12] = [
    "NaN", "inf", "-inf", "1e308", "-1e308", "0.0", "-0.0", "1e-308", "1e9", "-1e9", "5e-324",
    "36.0",
];

/// One mutation of `text`: a number replaced, a byte range deleted, or a line duplicated.
fn mutate(rng: &mut Rng, text: &str) -> String {
    let numbers: Vec<(usize, usize)> = {
        let b = text.as_bytes();
        let mut out = Vec::new();
        let mut i = 0;
        while i < b.len() {
            if b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric()) {
                let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
                let mut j = i;
                while j < b.len() && (b[j].is_ascii_digit() || b".e-+".contains(&b[j])) {
                    j += 1;
                }
                out.push((start, j));
                i = j;
            } else {
                i += 1;
            }
        }
        out
    };
    match rng.below(3) {
        0 if !numbers.is_empty() => {
            let (a, b) = numbers[rng.below(numbers.len())];
            let v = SPECIALS[rng.below(SPECIALS.len())];
            format!("{}{v}{}", &text[..a], &text[b..])
        }
        1 => {
            let mut a = rng.below(text.len());
            while !text.is_char_boundary(a) {
                a -= 1;
            }
            let mut b = (a + 1 + rng.below(40)).min(text.len());
            while !text.is_char_boundary(b) {
                b -= 1;
            }
            format!("{}{}", &text[..a], &text[b..])
        }
        _ => {
            let lines: Vec<&str> = text.lines().collect();
            let k = rng.below(lines.len());
            let mut out: Vec<&str> = lines.clone();
            out.insert(k, lines[k]);
            out.join("\n")
        }
    }
}

fn no_panic(what: &str, f: impl FnOnce()) {
    if let Err(p) = catch_unwind(AssertUnwindSafe(f)) {
        let msg = p
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        panic!("{what}: panicked: {msg}");
    }
}

#[test]
fn mutated_vessel_files_never_panic() {
    let mut rng = Rng::new(13 ^ cgtc_testkit::fuzz_seed(0));
    let base = Vessel::bundled("paper-usv").expect("bundled").to_ron();
    let mut simulated = 0;
    for case in 0..cgtc_testkit::fuzz_cases(DEFAULT_CASES) {
        let text = mutate(&mut rng, &base);
        no_panic(&format!("vessel case {case}"), || {
            let Ok(v) = Vessel::from_ron(&text, "mutated.ron") else {
                return;
            };
            let Ok(ship) = Ship::new(v) else { return };
            let Ok(sim) = Simulator::governed(ship) else {
                return;
            };
            let u0 = sim.ship().vessel().service_speed_mps;
            simulated += 1;
            let _ = sim.run(
                ShipState::straight(0.0, 0.0, 0.0, u0),
                |_| cgtc_mmg::Helm::Hold(0.3),
                |_| false,
                20.0,
            );
        });
    }
    // Some mutations keep a valid vessel (the test is not only about the parser).
    assert!(simulated > 0, "no mutated vessel was simulated");
}

#[test]
fn mutated_rudder_schedules_never_panic() {
    let mut rng = Rng::new(31 ^ cgtc_testkit::fuzz_seed(0));
    let base = "RudderSchedule(commands: [(t_s: 0.0, rudder_deg: 20.0), (t_s: 12.5, rudder_deg: -20.0), (t_s: 30.0, rudder_deg: 0.0)], duration_s: 60.0)";
    let ship = Ship::new(Vessel::bundled("paper-usv").expect("bundled")).expect("ship");
    let sim = Simulator::constant_rate(ship).expect("sim");
    let mut simulated = 0;
    for case in 0..cgtc_testkit::fuzz_cases(DEFAULT_CASES) {
        let text = mutate(&mut rng, base);
        no_panic(&format!("schedule case {case}: {text}"), || {
            let Ok(s) = ron::from_str::<RudderSchedule>(&text) else {
                return;
            };
            if sim.check_schedule(&s).is_ok() {
                simulated += 1;
                let u0 = sim.ship().vessel().service_speed_mps;
                let _ = sim.run_schedule(ShipState::straight(0.0, 0.0, 0.0, u0), &s);
            }
        });
    }
    assert!(simulated > 0, "no mutated schedule was simulated");
}
