//! Bad input is refused with an error naming the problem, never a panic.

use cgtc_mmg::{MmgError, Ship, Simulator, Vessel};

fn l7_text() -> String {
    Vessel::bundled("kvlcc2-l7").expect("bundled").to_ron()
}

fn check_field(edit: (&str, &str), field: &str) {
    let text = l7_text();
    assert!(
        text.contains(edit.0),
        "test set-up: `{}` not in the RON",
        edit.0
    );
    let err = Vessel::from_ron(&text.replacen(edit.0, edit.1, 1), "test.ron").expect_err("refused");
    match &err {
        MmgError::InvalidField {
            field: f, origin, ..
        } => {
            assert_eq!(f, field);
            assert_eq!(origin, "test.ron");
        }
        other => panic!("expected InvalidField for {field}, got {other:?}"),
    }
    assert!(err.to_string().contains(field), "{err}");
}

#[test]
fn nan_and_wrong_signs_name_the_field() {
    check_field(("lpp_m: 7.0", "lpp_m: NaN"), "particulars.lpp_m");
    check_field(("area_m2: 0.0539", "area_m2: -0.0539"), "rudder.area_m2");
    check_field(("y_v: -0.315", "y_v: 0.315"), "hull.y_v");
    check_field(("n_r: -0.049", "n_r: inf"), "hull.n_r");
    check_field(
        ("diameter_m: 0.216", "diameter_m: 0.0"),
        "propeller.diameter_m",
    );
    check_field(
        ("rate_degps: 15.8", "rate_degps: -1.0"),
        "steering.rate_degps",
    );
    check_field(("t_p: 0.22", "t_p: 1.5"), "propeller.t_p");
    check_field(
        ("service_speed_mps: 1.179", "service_speed_mps: 0.0"),
        "service_speed_mps",
    );
}

#[test]
fn malformed_ron_is_a_parse_error_with_a_position() {
    let text = l7_text();
    for broken in [
        &text[..text.len() / 2],
        "Vessel(name: 3)",
        "",
        "not ron at all",
    ] {
        let e = Vessel::from_ron(broken, "broken.ron").expect_err("malformed");
        match &e {
            MmgError::Parse { origin, source } => {
                assert_eq!(origin, "broken.ron");
                assert!(!source.to_string().is_empty());
                // The parser's error is kept as the source, and the message still says it.
                let cause = std::error::Error::source(&e).expect("a source");
                assert!(e.to_string().ends_with(&cause.to_string()), "{e}");
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }
    let unknown = text.replacen("lpp_m:", "lpp_metres:", 1);
    assert!(matches!(
        Vessel::from_ron(&unknown, "x"),
        Err(MmgError::Parse { .. })
    ));
}

#[test]
fn unknown_vessel_lists_the_bundled_ones() {
    let err = Vessel::load("titanic").expect_err("unknown");
    let text = err.to_string();
    assert!(
        text.contains("titanic") && text.contains("paper-usv"),
        "{text}"
    );
    let err = Vessel::load("/no/such/file.ron").expect_err("missing file");
    assert!(
        matches!(err, MmgError::Read(cgtc_mmg::ReadError::Io { .. })),
        "{err:?}"
    );
    // The operating system's error is the source (through the transparent `Read`), the message
    // still ends with it, and the same failure twice gives equal errors.
    let source = std::error::Error::source(&err).expect("the io error");
    let io = source
        .downcast_ref::<std::io::Error>()
        .expect("an io::Error");
    assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
    assert!(err.to_string().ends_with(&io.to_string()), "{err}");
    assert_eq!(Vessel::load("/no/such/file.ron").expect_err("again"), err);
}

#[test]
fn bad_manoeuvre_arguments_are_refused() {
    let ship = Ship::new(Vessel::bundled("kvlcc2-l7").expect("bundled")).expect("valid");
    let s = Simulator::constant_rate(ship.clone()).expect("sim");
    for bad in [f64::NAN, 0.0, 36.0, -90.0] {
        assert!(s.turning_circle(bad).is_err(), "turning {bad}");
        assert!(s.zigzag(bad).is_err(), "zigzag {bad}");
    }
    assert!(s.with_step(0.0).is_err());
    assert!(s.with_step(f64::NAN).is_err());
}

#[test]
fn user_schedules_are_checked_against_the_limit_and_the_step_bound() {
    use cgtc_mmg::{RudderCommand, RudderSchedule};
    let ship = Ship::new(Vessel::bundled("paper-usv").expect("bundled")).expect("valid");
    let s = Simulator::constant_rate(ship).expect("sim");
    let check = |rudder_deg: f64, duration_s: f64, needles: &[&str]| {
        let schedule = RudderSchedule {
            commands: vec![RudderCommand {
                t_s: 0.0,
                rudder_deg,
            }],
            duration_s,
        };
        match s.check_schedule(&schedule) {
            Ok(()) => assert!(needles.is_empty(), "accepted {rudder_deg} {duration_s}"),
            Err(e) => {
                let text = e.to_string();
                assert!(!needles.is_empty(), "refused: {text}");
                for n in needles {
                    assert!(text.contains(n), "`{n}` missing from {text}");
                }
            }
        }
    };
    check(35.0, 300.0, &[]);
    check(-35.0, 300.0, &[]);
    check(
        1e9,
        300.0,
        &["commands[0].rudder_deg", "1e9", "steering limit"],
    );
    check(-35.5, 300.0, &["commands[0].rudder_deg", "-35.5"]);
    check(10.0, 1e12, &["duration_s", "1e12", "MAX_SIMULATION_STEPS"]);
    check(10.0, 1e300, &["duration_s", "1e300"]);
}

#[test]
fn schedule_lookup_is_a_binary_search_with_the_same_result() {
    use cgtc_mmg::{RudderCommand, RudderSchedule};
    let commands: Vec<RudderCommand> = (0..1000)
        .map(|k| RudderCommand {
            t_s: f64::from(k) * 0.5,
            rudder_deg: f64::from(k % 7) - 3.0,
        })
        .collect();
    let s = RudderSchedule {
        commands: commands.clone(),
        duration_s: 600.0,
    };
    let linear = |t: f64| {
        commands
            .iter()
            .rev()
            .find(|c| c.t_s <= t)
            .map_or(0.0, |c| cgtc_mmg::frame::deg_to_rad(c.rudder_deg))
    };
    for k in 0..2100 {
        let t = f64::from(k) * 0.2437 - 1.0;
        assert_eq!(s.command_rad(t).to_bits(), linear(t).to_bits(), "t = {t}");
    }
}

#[test]
fn a_schedule_with_too_many_commands_is_refused() {
    use cgtc_mmg::MAX_SCHEDULE_COMMANDS;
    use cgtc_mmg::{RudderCommand, RudderSchedule};
    let schedule = RudderSchedule {
        commands: (0..=MAX_SCHEDULE_COMMANDS)
            .map(|k| RudderCommand {
                t_s: k as f64,
                rudder_deg: 1.0,
            })
            .collect(),
        duration_s: 10.0,
    };
    let text = schedule.validate().expect_err("too many").to_string();
    assert!(
        text.contains("commands") && text.contains("MAX_SCHEDULE_COMMANDS"),
        "{text}"
    );
}
