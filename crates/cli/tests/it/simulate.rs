//! `cgtc simulate`: its files, its exit codes.

use crate::cgtc;

fn path(rel: &str) -> String {
    format!("{}/../../{rel}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn a_closed_loop_run_writes_its_files_and_exits_0_when_it_arrives_clear() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = cgtc(&[
        "simulate",
        &path("scenarios/closed-loop/surprise-turn.ron"),
        "--out",
        dir.path().to_str().expect("utf8"),
        "--no-timing",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tracks = std::fs::read_to_string(dir.path().join("tracks.csv")).expect("tracks");
    assert!(tracks.starts_with("ship,t_s,x_east_m,y_north_m,heading_deg,rudder_deg\nown,0.000,"));
    assert!(tracks.contains("\nturner,"));
    let events = std::fs::read_to_string(dir.path().join("events.jsonl")).expect("events");
    let first: serde_json::Value =
        serde_json::from_str(events.lines().next().expect("an event")).expect("json");
    assert_eq!(first["event"], "replan");
    assert_eq!(first["trigger"], "prediction_off");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("summary.json")).expect("summary"),
    )
    .expect("json");
    assert_eq!(summary["reached"], true);
    assert_eq!(summary["domain_violations"], serde_json::json!([]));
    // A ship alters: the judges, which take ships on straight lines, do not apply.
    assert!(summary["colregs"].is_null());
    assert_eq!(summary["plan_time_us"]["max"], 0);
    assert_eq!(summary["clearance_violations"], serde_json::json!([]));
    // The executed tracks drawn and as GeoJSON.
    let svg = std::fs::read_to_string(dir.path().join("plot.svg")).expect("plot");
    assert!(svg.contains("(closed loop)"));
    let html = std::fs::read_to_string(dir.path().join("replay.html")).expect("replay");
    assert!(html.contains("<title>surprise-turn (closed loop) — replay</title>"));
    let geo: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("plan.geojson")).expect("geojson"),
    )
    .expect("json");
    assert_eq!(geo["type"], "FeatureCollection");
    assert_eq!(geo["features"][0]["properties"]["kind"], "executed_track");
}

#[test]
fn a_run_into_a_domain_exits_3_and_bad_input_exits_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text =
        std::fs::read_to_string(path("scenarios/closed-loop/surprise-turn.ron")).expect("read");
    // Planned once: no replan.
    let once = text.replacen(
        "ships: [",
        "settings: (simulation: (replan: false)),\n    ships: [",
        1,
    );
    let p = dir.path().join("once.ron");
    std::fs::write(&p, once).expect("write");
    let out = cgtc(&["simulate", p.to_str().expect("utf8"), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["domain_violations"], serde_json::json!([0]));
    let bad = text.replacen("t_s: 300.0", "t_s: -5.0", 1);
    let p = dir.path().join("bad.ron");
    std::fs::write(&p, bad).expect("write");
    let out = cgtc(&["simulate", p.to_str().expect("utf8")]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("ships[0].behaviour.changes[0].t_s"), "{err}");
}
