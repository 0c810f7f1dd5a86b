//! `cgtc judge`: tracks written by hand, as another tool would write them, judged against a
//! head-on ship. Every expected value is worked out in the comments from the scenario alone.

use super::{assert_bad_input, cgtc};

/// The own ship starts at the origin heading north at 6 m/s; the ferry 12 km dead ahead on the
/// reciprocal course at 5 m/s: head-on (β = 0°, α = 0°), the own ship gives way. Domains
/// 600 + 900 = 1500 m.
const HEAD_ON: &str = r#"(
    name: "head-on by hand",
    own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0,
               domain_radius_m: Some(600.0)),
    destination: (x_east_m: 8000.0, y_north_m: 12000.0, arrival_tolerance_m: 300.0),
    ships: [(name: "ferry", x_east_m: 0.0, y_north_m: 12000.0, course_deg: 180.0,
             speed_mps: 5.0, domain_radius_m: 900.0)],
)"#;

/// Straight on at 6 m/s: the ships close at 11 m/s and meet at t = 12000 / 11 = 1090.9 s, at
/// (0, 6545.5). Samples every 120 s (the judge is exact between samples).
const STRAIGHT: &str = "step,t_s,x_east_m,y_north_m,heading_deg,rudder_deg
0,0,0,0,0,0
0,120,0,720,0,0
0,240,0,1440,0,0
0,480,0,2880,0,0
0,720,0,4320,0,0
0,960,0,5760,0,0
0,1200,0,7200,0,0
0,1440,0,8640,0,0
0,2400,0,14400,0,0
";

/// 15° of starboard rudder from t = 10 s turns the ship steadily to 35° by t = 70 s (positions
/// integrated at 6 m/s along the turn); then it holds 35°. From t = 70 s the ferry's motion
/// relative to the own ship is w = (0, −5) − 6 (sin 35°, cos 35°) = (−3.4415, −9.9149) m/s from
/// r = (0, 11650) − (106.58, 398.03) = (−106.58, 11251.97) m; the closest approach comes after
/// τ = −r·w / |w|² = 111 195 / 110.149 = 1009.5 s, at t = 1079.5 s, at |r + τ w| =
/// |(−3580.8, 1242.9)| = 3790.4 m, the ferry then bearing 289° (west-north-west), 106° to port of
/// the 35° heading: port to port, well outside the 1500 m.
const STARBOARD: &str = "t_s,x_east_m,y_north_m,heading_deg,rudder_deg
0.0,0.00,0.00,0.000,0.0
10.0,0.00,60.00,0.000,15.0
20.0,3.05,119.90,5.833,15.0
30.0,12.18,179.17,11.667,15.0
40.0,27.28,237.21,17.500,15.0
50.0,48.20,293.42,23.333,15.0
60.0,74.72,347.21,29.167,15.0
70.0,106.58,398.03,35.000,0.0
120.0,278.65,643.77,35.000,0.0
480.0,1517.58,2413.14,35.000,0.0
960.0,3169.48,4772.30,35.000,0.0
1440.0,4821.38,7131.45,35.000,0.0
1920.0,6473.28,9490.61,35.000,0.0
2400.0,8125.18,11849.77,35.000,0.0
";

fn judge_json(track: &str) -> (Option<i32>, serde_json::Value) {
    let dir = tempfile::tempdir().expect("tempdir");
    let (s, t) = (dir.path().join("s.ron"), dir.path().join("track.csv"));
    std::fs::write(&s, HEAD_ON).expect("write");
    std::fs::write(&t, track).expect("write");
    let out = cgtc(&[
        "judge",
        s.to_str().expect("utf8"),
        t.to_str().expect("utf8"),
        "--json",
    ]);
    let doc = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!("{e}: {}", String::from_utf8_lossy(&out.stderr));
    });
    (out.status.code(), doc)
}

#[test]
fn a_straight_run_through_a_head_on_ship_is_judged_not_compliant() {
    let (code, doc) = judge_json(STRAIGHT);
    assert_eq!(code, Some(3), "{doc}");
    let e = &doc["encounters"][0];
    assert_eq!(e["type"], "head_on");
    assert_eq!(e["role"], "give_way");
    assert_eq!(e["compliant"], false);
    // The straight run meets the ferry: closest approach 0 m at t = 1090.9 s.
    assert!(e["min_distance_m"].as_f64().expect("number") < 1e-6, "{e}");
    let v: Vec<&str> = e["violations"]
        .as_array()
        .expect("array")
        .iter()
        .filter_map(|v| v.as_str())
        .collect();
    assert!(v.iter().any(|v| v.starts_with("rule 16")), "{v:?}");
    assert!(v.iter().any(|v| v.starts_with("rule 8(d)")), "{v:?}");
    // The start speed is the track's own: 720 m in 120 s.
    assert!((doc["own_speed_mps"].as_f64().expect("number") - 6.0).abs() < 1e-12);
}

#[test]
fn a_starboard_alteration_passing_port_to_port_is_judged_compliant() {
    let (code, doc) = judge_json(STARBOARD);
    assert_eq!(code, Some(0), "{doc}");
    let e = &doc["encounters"][0];
    assert_eq!(e["type"], "head_on");
    assert_eq!(e["compliant"], true, "{e}");
    // The ferry passed on the own port side: port to port.
    assert_eq!(e["passed"], "port");
    // The helm order at t = 10 s begins the action; 35° to starboard.
    assert_eq!(e["first_action_t_s"], 10.0);
    assert!((e["first_action_deg"].as_f64().expect("number") - 35.0).abs() < 1e-9);
    // 3790.4 m, worked out above (the samples are rounded to 1 cm).
    assert!(
        (e["min_distance_m"].as_f64().expect("number") - 3790.4).abs() < 0.5,
        "{e}"
    );
}

#[test]
fn the_trajectory_csv_of_cgtc_plan_is_judged_as_it_is() {
    // `cgtc plan --out` writes each step's samples, the joining sample twice: the judge reads
    // it as it is and gives a verdict (0 or 3), never a refusal (2).
    let dir = tempfile::tempdir().expect("tempdir");
    let scenario = format!(
        "{}/../../scenarios/three-ships.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = cgtc(&[
        "plan",
        &scenario,
        "--out",
        dir.path().to_str().expect("utf8"),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let track = dir.path().join("trajectory.csv");
    let j = cgtc(&["judge", &scenario, track.to_str().expect("utf8"), "--json"]);
    let doc: serde_json::Value = serde_json::from_slice(&j.stdout).expect("json");
    assert!(matches!(j.status.code(), Some(0 | 3)), "{doc}");
    assert_eq!(doc["encounters"].as_array().map(Vec::len), Some(3));
    assert_eq!(doc["passage"].as_array().map(Vec::len), Some(3));
}

#[test]
fn a_track_the_judge_cannot_read_is_bad_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let s = dir.path().join("s.ron");
    std::fs::write(&s, HEAD_ON).expect("write");
    for (name, text, needle) in [
        (
            "no-heading.csv",
            "t_s,x_east_m,y_north_m\n0,0,0\n1,0,6\n",
            "no `heading_deg` column",
        ),
        (
            "nan.csv",
            "t_s,x_east_m,y_north_m,heading_deg\n0,0,0,0\n1,NaN,6,0\n",
            "must be a finite number",
        ),
        (
            "back.csv",
            "t_s,x_east_m,y_north_m,heading_deg\n0,0,0,0\n5,0,30,0\n4,0,36,0\n",
            "goes back in time",
        ),
        (
            "short.csv",
            "t_s,x_east_m,y_north_m,heading_deg\n0,0,0,0\n",
            "at least two",
        ),
        (
            "ragged.csv",
            "t_s,x_east_m,y_north_m,heading_deg\n0,0,0,0\n1,0,6\n",
            "line 3",
        ),
    ] {
        let t = dir.path().join(name);
        std::fs::write(&t, text).expect("write");
        let out = cgtc(&[
            "judge",
            s.to_str().expect("utf8"),
            t.to_str().expect("utf8"),
        ]);
        assert_bad_input(&out, &[name, needle]);
    }
}
