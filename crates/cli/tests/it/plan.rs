//! `cgtc plan` and `cgtc demo`.

use crate::{assert_bad_input, cgtc};

fn scenario(name: &str) -> String {
    format!("{}/../../scenarios/{name}.ron", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn plan_writes_the_three_files_and_the_json_contract() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = cgtc(&[
        "plan",
        &scenario("situation-3"),
        "--out",
        dir.path().to_str().expect("utf8"),
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    for key in [
        "status",
        "reason",
        "steps",
        "distance_m",
        "steering_count",
        "steering_cost_deg",
        "min_clearance_m",
        "min_ship_distance_m",
        "plan_time_us",
        "audit",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["rudder_deg", "heading_deg", "x_m", "y_m", "t_s", "reason"] {
        assert!(v["steps"][0].get(key).is_some(), "missing steps[0].{key}");
    }
    for key in ["passed", "min_margin_m", "max_stitch_error_m"] {
        assert!(v["audit"].get(key).is_some(), "missing audit.{key}");
    }
    assert_eq!(v["status"], "reached");
    assert_eq!(v["audit"]["passed"], true);
    for f in ["plan.json", "trajectory.csv", "plot.svg", "replay.html"] {
        let text = std::fs::read_to_string(dir.path().join(f)).expect(f);
        assert!(text.len() > 100, "{f}");
    }
    // The replay: one page holding its data (tested in a browser by
    // crates/python/tests_replay).
    let html = std::fs::read_to_string(dir.path().join("replay.html")).expect("replay");
    assert!(html.starts_with("<!DOCTYPE html>") && html.contains("id=\"replay-data\""));
    let svg = std::fs::read_to_string(dir.path().join("plot.svg")).expect("svg");
    assert!(svg.starts_with("<svg") && svg.contains("polyline"));
}

#[test]
fn plans_are_byte_identical_without_timing() {
    let a = cgtc(&["plan", &scenario("two-ships"), "--json", "--no-timing"]);
    let b = cgtc(&["plan", &scenario("two-ships"), "--json", "--no-timing"]);
    assert!(a.status.success());
    assert_eq!(a.stdout, b.stdout);
}

#[test]
fn a_failed_plan_exits_3() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("s.ron");
    let text = std::fs::read_to_string(scenario("small-obstacle")).expect("read");
    let text = text.replacen(
        "obstacles:",
        "settings: PlannerSettings(max_steps: 13),\n    obstacles:",
        1,
    );
    // A rock of 3 km across the way: the 13 cells that the 8 km route needs at the least (a
    // shorter max_steps is refused on loading) cannot go round it.
    let text = text.replacen("radius_m: 300.0)", "radius_m: 3000.0)", 1);
    std::fs::write(&p, text).expect("write");
    let out = cgtc(&["plan", p.to_str().expect("utf8"), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["status"], "failed");
    assert!(v["reason"].as_str().expect("reason").contains("step limit"));
}

#[test]
fn bad_scenarios_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("s.ron");
    let ps = p.to_str().expect("utf8");
    let base = std::fs::read_to_string(scenario("small-obstacle")).expect("read");
    for (from, to, needles) in [
        (
            "radius_m: 300.0",
            "radius_m: 0.0",
            vec!["obstacles[0].radius_m", "positive"],
        ),
        (
            "radius_m: 300.0",
            "radius_m: -1.0",
            vec!["obstacles[0].radius_m"],
        ),
        (
            "x_east_m: 150.0",
            "x_east_m: NaN",
            vec!["obstacles[0].x_east_m", "finite"],
        ),
        (
            "y_north_m: 8000.0",
            "y_north_m: 4100.0",
            vec!["destination", "inside"],
        ),
        (
            "y_north_m: 4000.0",
            "y_north_m: 100.0",
            vec!["start", "inside"],
        ),
        ("\"paper-usv\"", "\"titanic\"", vec!["unknown vessel"]),
        ("Scenario(", "Scenario(((", vec!["malformed"]),
    ] {
        assert!(base.contains(from), "test set-up: {from}");
        std::fs::write(&p, base.replacen(from, to, 1)).expect("write");
        assert_bad_input(&cgtc(&["plan", ps]), &needles);
    }
    // A library for another vessel (a tweaked copy of paper-usv under its own name).
    let vessel = dir.path().join("tweaked.ron");
    let mut v = cgtc_mmg::Vessel::bundled("paper-usv").expect("vessel");
    v.name = "tweaked-usv".into();
    v.rudder.area_m2 += 0.5;
    std::fs::write(&vessel, v.to_ron()).expect("write");
    let lib = dir.path().join("k.ron");
    crate::build_library(vessel.to_str().expect("utf8"), "5", &lib);
    std::fs::write(&p, &base).expect("write");
    assert_bad_input(
        &cgtc(&["plan", ps, "--library", lib.to_str().expect("utf8")]),
        &["built for tweaked-usv", "paper-usv", "regenerate-cells"],
    );
    assert_bad_input(
        &cgtc(&["plan", "/no/such/scenario.ron"]),
        &["/no/such/scenario.ron"],
    );
}

#[test]
fn demo_plans_every_bundled_scenario() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = cgtc(&["demo", "--out", dir.path().to_str().expect("utf8")]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let index = std::fs::read_to_string(dir.path().join("index.md")).expect("index");
    // Eight with the step rule, eight with the search.
    assert_eq!(index.matches("| reached |").count(), 16, "{index}");
    assert!(dir.path().join("scenarios/situation-3/plot.svg").exists());
    assert!(dir
        .path()
        .join("scenarios/situation-3/search/plot.svg")
        .exists());
    assert!(dir.path().join("report.md").exists() && dir.path().join("results.json").exists());
}

#[test]
fn the_committed_experiments_report_is_fresh() {
    // docs/experiments/ is generated: regenerate into a temporary folder and compare every file.
    let dir = tempfile::tempdir().expect("tempdir");
    let out = cgtc(&["experiments", "--out", dir.path().to_str().expect("utf8")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let docs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/experiments");
    let mut files = vec!["report.md".to_string(), "results.json".to_string()];
    for e in std::fs::read_dir(dir.path().join("figures")).expect("figures") {
        files.push(format!(
            "figures/{}",
            e.expect("entry").file_name().to_string_lossy()
        ));
    }
    for f in files {
        let fresh = std::fs::read_to_string(dir.path().join(&f)).expect("generated");
        let committed = std::fs::read_to_string(docs.join(&f)).unwrap_or_default();
        assert!(
            fresh == committed,
            "docs/experiments/{f} is stale: run `cargo xtask experiments`"
        );
    }
}

#[test]
fn experiments_results_have_the_contract_keys() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = cgtc(&[
        "experiments",
        "--out",
        dir.path().to_str().expect("utf8"),
        "--json",
    ]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["table1"].as_array().expect("table1").len(), 10);
    assert!(
        v["table1"][0].get("initial_heading_deg").is_some()
            && v["table1"][0]["rudder_deg"].as_array().expect("5").len() == 5
    );
    for side in ["grid", "circle"] {
        for key in ["distance_units", "distance_m", "steering_count"] {
            assert!(v["table2"][side].get(key).is_some(), "table2.{side}.{key}");
        }
    }
    let dynamic = v["dynamic"].as_array().expect("dynamic");
    assert_eq!(dynamic.len(), 3);
    for (k, d) in dynamic.iter().enumerate() {
        assert!(
            d["min_distance_m"].as_f64().expect("distance")
                > d["domain_sum_m"].as_f64().expect("sum")
        );
        assert_eq!(
            d["steered"].as_bool(),
            Some(k == 2),
            "only situation 3 steers"
        );
    }
    assert!(v.get("fit").is_some());
    // Table 1 computed the paper's way: δ1 changes sign between 30° and 40° and |δ2| < |δ1|, as
    // in the paper's table, and every first command is within the bar (10 % of the
    // paper's or 0.3°). The later commands do not shrink toward a settled value as the paper's
    // do (the fifth rises as the destination comes near: the report says why).
    let d1 = |k: usize| v["table1"][k]["rudder_deg"][0].as_f64().expect("d1");
    assert!(d1(3) > 0.0 && d1(4) < 0.0);
    assert_eq!(v["table1_shape"]["second_smaller_than_first"], true);
    assert_eq!(v["table1_shape"]["shrinks_toward_settled_value"], false);
    assert_eq!(
        v["table1_step_rule_shape"]["first_command_sign_change_between_deg"],
        serde_json::json!([30.0, 40.0])
    );
    for row in v["table1"].as_array().expect("rows") {
        assert_eq!(row["first_within_10_percent_or_0_3_deg"], true, "{row}");
    }
    // The distance sweep's row at 5 R is the table itself, computed a second time: every figure
    // of the row recomputed here from the table's rows.
    let sweep = v["table1_distance_sweep"].as_array().expect("sweep");
    assert_eq!(sweep.len(), 14);
    let at_5r = sweep
        .iter()
        .find(|row| row["distance_r"] == 5.0)
        .expect("a 5 R row");
    let rows = v["table1"].as_array().expect("rows");
    let count = |key: &str| rows.iter().filter(|row| row[key] == true).count() as u64;
    assert_eq!(
        at_5r["first_within_count"].as_u64(),
        Some(count("first_within_10_percent_or_0_3_deg"))
    );
    assert_eq!(
        at_5r["second_within_count"].as_u64(),
        Some(count("second_within_0_5_deg"))
    );
    let missed: Vec<f64> = rows
        .iter()
        .filter(|row| row["second_within_0_5_deg"] == false)
        .map(|row| row["initial_heading_deg"].as_f64().expect("heading"))
        .collect();
    assert_eq!(at_5r["second_missed_at_deg"], serde_json::json!(missed));
    let command = |row: &serde_json::Value, k: usize| row["rudder_deg"][k].as_f64().expect("δ");
    let paper = |row: &serde_json::Value, k: usize| row["paper_rudder_deg"][k].as_f64().expect("δ");
    let worst = |k: usize| {
        rows.iter()
            .map(|row| (command(row, k) - paper(row, k)).abs())
            .fold(0.0, f64::max)
    };
    assert_eq!(at_5r["worst_first_deg"].as_f64(), Some(worst(0)));
    assert_eq!(at_5r["worst_second_deg"].as_f64(), Some(worst(1)));
    let fifth: Vec<f64> = rows.iter().map(|row| command(row, 4)).collect();
    assert_eq!(
        at_5r["fifth_range_deg"],
        serde_json::json!([
            fifth.iter().copied().fold(f64::INFINITY, f64::min),
            fifth.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        ])
    );
    assert_eq!(
        at_5r["fifth_distance_to_go_m"].as_array().map(Vec::len),
        Some(2)
    );
    assert_eq!(
        v["table1_step_rule"]
            .as_array()
            .expect("step rule rows")
            .len(),
        10
    );
}

#[test]
fn a_closed_stdout_is_not_a_panic() {
    // `cgtc … | head -1`: the reader goes away; the tool must end quietly.
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().expect("tempdir");
    let mut child = Command::new(env!("CARGO_BIN_EXE_cgtc"))
        .args(["plan", &scenario("situation-3"), "--json"])
        .current_dir(dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}

/// `timing` splits `plan_time_us` into planning and audit for every planner, and `--no-timing`
/// zeroes all three.
#[test]
fn timing_splits_plan_and_audit_for_every_planner() {
    for planner in ["step", "search", "grid"] {
        let args = [
            "plan",
            &scenario("small-obstacle"),
            "--json",
            "--planner",
            planner,
        ];
        let out = cgtc(&args);
        assert!(out.status.success(), "{planner}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        let total = v["plan_time_us"].as_u64().expect("plan_time_us");
        let plan_us = v["timing"]["plan_us"].as_u64().expect("timing.plan_us");
        let audit_us = v["timing"]["audit_us"].as_u64().expect("timing.audit_us");
        assert_eq!(plan_us + audit_us, total, "{planner}");
        assert!(
            audit_us > 0,
            "{planner}: an audited plan spent time in its audit"
        );
        let mut quiet = args.to_vec();
        quiet.push("--no-timing");
        let v: serde_json::Value = serde_json::from_slice(&cgtc(&quiet).stdout).expect("json");
        assert_eq!(v["plan_time_us"], 0, "{planner}");
        assert_eq!(
            v["timing"],
            serde_json::json!({"plan_us": 0, "audit_us": 0}),
            "{planner}"
        );
    }
}

#[test]
fn the_plan_table_names_obstacles_and_ships_and_marks_the_partial_cell() {
    let out = cgtc(&["plan", &scenario("small-obstacle"), "--no-timing"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    let header = text.lines().nth(1).expect("header");
    for col in [
        "t (s)",
        "x (m)",
        "y (m)",
        "heading°",
        "rudder°",
        "Δheading°",
        "reason",
    ] {
        assert!(header.contains(col), "{col}: {header}");
    }
    let last_row = text
        .lines()
        .take_while(|l| !l.trim_start().starts_with("distance"))
        .last()
        .expect("a row");
    assert!(last_row.ends_with("arrival (partial cell)"), "{last_row}");
    assert!(
        text.contains("closest to each obstacle's circle: rock "),
        "{text}"
    );
    let ships = cgtc(&["plan", &scenario("three-ships"), "--no-timing"]);
    let text = String::from_utf8_lossy(&ships.stdout);
    assert!(
        text.contains("closest to each ship: from starboard "),
        "{text}"
    );
    assert!(text.contains("ship 0 (from starboard): "), "{text}");
}

/// One default: `plan_scenario` (the library's main entry point) and `cgtc plan` give the same
/// plan.json for the same scenario, byte for byte (times zeroed); the Python package's
/// `cgtc.plan` is checked against the CLI in its own suite (`test_cli_parity.py`).
#[test]
fn plan_scenario_and_cgtc_plan_give_the_same_plan() {
    for name in ["three-ships", "multi-obstacle", "situation-3"] {
        let path = format!("{}/../../scenarios/{name}.ron", env!("CARGO_MANIFEST_DIR"));
        let out = cgtc(&["plan", &path, "--json", "--no-timing"]);
        assert_eq!(out.status.code(), Some(0), "{name}");
        let scenario = cgtc_planner::Scenario::load(std::path::Path::new(&path)).expect("scenario");
        let mut plan =
            cgtc_planner::plan_scenario(scenario.clone(), None, &path).expect("plan_scenario");
        plan.plan_time_us = 0;
        plan.audit_time_us = 0;
        let doc = cgtc_planner::plan_json(&plan, &scenario);
        let text = serde_json::to_string_pretty(&doc).expect("json");
        assert_eq!(
            String::from_utf8_lossy(&out.stdout).trim_end(),
            text.trim_end(),
            "{name}: plan_scenario and `cgtc plan` differ"
        );
        // The search's statistics: the plan is the search's.
        assert!(doc["search"].is_object(), "{name}: {}", doc["search"]);
    }
}
