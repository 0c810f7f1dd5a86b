//! `cgtc mmg`.

use crate::{assert_bad_input, cgtc};

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn turn_json_has_the_contract_keys() {
    let v = json(&cgtc(&[
        "mmg",
        "turn",
        "--vessel",
        "kvlcc2-l7",
        "--rudder",
        "35",
        "--json",
    ]));
    for key in [
        "vessel",
        "rudder_deg",
        "approach_speed_mps",
        "propeller_rps",
        "advance_m",
        "transfer_m",
        "tactical_diameter_m",
        "steady_turning_diameter_m",
        "advance_over_l",
        "transfer_over_l",
        "tactical_diameter_over_l",
        "steady_speed_ratio",
        "imo_pass",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["vessel"], "kvlcc2-l7");
    assert_eq!(v["imo_pass"], true);
    // Negative rudder angles parse.
    let p = json(&cgtc(&[
        "mmg",
        "turn",
        "--vessel",
        "paper-usv",
        "--rudder",
        "-35",
        "--json",
    ]));
    assert_eq!(p["rudder_deg"], -35.0);
}

#[test]
fn zigzag_json_has_the_contract_keys() {
    let v = json(&cgtc(&[
        "mmg",
        "zigzag",
        "--vessel",
        "paper-usv",
        "--angle",
        "10",
        "--json",
    ]));
    for key in ["first_overshoot_deg", "second_overshoot_deg", "imo_pass"] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
}

#[test]
fn tables_without_json() {
    let out = cgtc(&["mmg", "turn", "--vessel", "paper-usv", "--rudder", "20"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("tactical diameter"),
        "{text}"
    );
}

#[test]
fn simulate_writes_a_track() {
    let dir = tempfile::tempdir().expect("tempdir");
    let sched = dir.path().join("s.ron");
    std::fs::write(
        &sched,
        "RudderSchedule(commands: [(t_s: 0.0, rudder_deg: 20.0), (t_s: 30.0, rudder_deg: 0.0)], duration_s: 60.0)",
    )
    .expect("write");
    let csv = dir.path().join("track.csv");
    let out = cgtc(&[
        "mmg",
        "simulate",
        "--vessel",
        "paper-usv",
        "--rudder-schedule",
        sched.to_str().expect("utf8"),
        "--out",
        csv.to_str().expect("utf8"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,x_east_m,y_north_m,heading_deg,u_mps,v_mps,r_degps,rudder_deg,propeller_rps")
    );
    let last: Vec<f64> = text
        .lines()
        .last()
        .expect("rows")
        .split(',')
        .map(|x| x.parse().expect("number"))
        .collect();
    assert!((last[0] - 60.0).abs() < 0.1, "ends at the duration");
    assert!(last[3] > 10.0, "turned to starboard");
}

#[test]
fn bad_input_exits_2_with_one_line() {
    assert_bad_input(
        &cgtc(&["mmg", "turn", "--vessel", "titanic", "--rudder", "10"]),
        &["titanic", "paper-usv"],
    );
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.ron");
    std::fs::write(&bad, "Vessel(name: \"x\",").expect("write");
    let p = bad.to_str().expect("utf8");
    assert_bad_input(
        &cgtc(&["mmg", "turn", "--vessel", p, "--rudder", "10"]),
        &["bad.ron", "malformed"],
    );
    let good = cgtc_mmg::Vessel::bundled("kvlcc2-l7")
        .expect("bundled")
        .to_ron();
    std::fs::write(&bad, good.replacen("area_m2: 0.0539", "area_m2: NaN", 1)).expect("write");
    assert_bad_input(
        &cgtc(&["mmg", "turn", "--vessel", p, "--rudder", "10"]),
        &["bad.ron", "rudder.area_m2", "NaN"],
    );
    std::fs::write(&bad, good.replacen("y_v: -0.315", "y_v: 0.315", 1)).expect("write");
    assert_bad_input(
        &cgtc(&["mmg", "zigzag", "--vessel", p, "--angle", "10"]),
        &["hull.y_v", "negative"],
    );
    assert_bad_input(
        &cgtc(&["mmg", "turn", "--vessel", "paper-usv", "--rudder", "50"]),
        &["rudder_deg", "50"],
    );
    assert_bad_input(
        &cgtc(&["mmg", "turn", "--vessel", "paper-usv", "--rudder", "NaN"]),
        &["rudder_deg"],
    );
    std::fs::write(&bad, "RudderSchedule(commands: [(t_s: 5.0, rudder_deg: 1.0), (t_s: 2.0, rudder_deg: 0.0)], duration_s: 9.0)").expect("write");
    let csv = dir.path().join("t.csv");
    assert_bad_input(
        &cgtc(&[
            "mmg",
            "simulate",
            "--vessel",
            "paper-usv",
            "--rudder-schedule",
            p,
            "--out",
            csv.to_str().expect("utf8"),
        ]),
        &["commands[1].t_s", "increase"],
    );
    // Usage errors also exit 2 (clap).
    assert_eq!(
        cgtc(&["mmg", "turn", "--vessel", "paper-usv"])
            .status
            .code(),
        Some(2)
    );
}
