//! `cgtc plan --planner search` and `cgtc evaluate`: the encounters in plan.json, byte-identical
//! plans across two processes, the batch's lines and shards, bad settings.

use crate::{assert_bad_input, build_library, cgtc, json_lines};

fn scenario(name: &str) -> String {
    format!("{}/../../scenarios/{name}.ron", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn search_plan_json_has_encounters_and_is_the_same_in_two_processes() {
    let args = [
        "plan",
        &scenario("situation-3"),
        "--planner",
        "search",
        "--json",
        "--no-timing",
    ];
    let a = cgtc(&args);
    let b = cgtc(&args);
    assert_eq!(
        a.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&a.stderr)
    );
    assert_eq!(a.stdout, b.stdout, "two processes, two different plans");
    let v: serde_json::Value = serde_json::from_slice(&a.stdout).expect("json");
    let e = &v["encounters"][0];
    // Situation 3: the crosser comes from the own starboard side on a collision course.
    assert_eq!(e["type"], "crossing_give_way");
    assert_eq!(e["role"], "give_way");
    for key in [
        "first_action_t_s",
        "first_action_deg",
        "passed",
        "compliant",
        "violations",
    ] {
        assert!(e.get(key).is_some(), "missing {key}");
    }
    // Planned by the seaman's manoeuvre (no lattice expansion), which plan.json names.
    assert_eq!(v["search"]["phase"], "manoeuvre", "{}", v["search"]);
    assert_eq!(v["search"]["expansions"].as_u64(), Some(0));
}

#[test]
fn evaluate_writes_one_line_per_scenario_and_shards_split_the_set() {
    let files = [
        scenario("situation-1"),
        scenario("situation-3"),
        scenario("small-obstacle"),
    ];
    let mut args = vec!["evaluate", "--no-timing"];
    args.extend(files.iter().map(String::as_str));
    let all = cgtc(&args);
    assert_eq!(
        all.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&all.stderr)
    );
    let lines = json_lines(&all.stdout);
    assert_eq!(lines.len(), 3);
    assert!(lines
        .iter()
        .all(|l| l["status"] == "reached" && l["false_safe"] == false));
    // Shards 1/2 and 2/2 together are the whole set, in the same order.
    let mut joined = Vec::new();
    for sh in ["1/2", "2/2"] {
        let mut a = args.clone();
        a.extend(["--shard", sh]);
        let out = cgtc(&a);
        joined.extend(
            String::from_utf8_lossy(&out.stdout)
                .lines()
                .map(str::to_string),
        );
    }
    let mut whole: Vec<String> = String::from_utf8_lossy(&all.stdout)
        .lines()
        .map(str::to_string)
        .collect();
    whole.sort();
    joined.sort();
    assert_eq!(whole, joined);
}

#[test]
fn evaluate_plans_every_good_scenario_and_exits_2_when_one_is_bad_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.ron");
    std::fs::write(&bad, "Scenario(name: \"x\",").expect("write");
    let good = scenario("situation-1");
    let out = cgtc(&[
        "evaluate",
        "--no-timing",
        &good,
        bad.to_str().expect("utf8"),
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(&out.stdout);
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["status"], "reached");
    assert_eq!(lines[1]["status"], "error");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("1 bad input"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn evaluate_plans_with_the_library_a_scenario_names() {
    let dir = tempfile::tempdir().expect("tempdir");
    let lib = dir.path().join("coarse.ron");
    build_library("paper-usv", "5", &lib);
    let base = std::fs::read_to_string(scenario("small-obstacle")).expect("scenario");
    let with = |library: &str| {
        base.replacen(
            "\n)",
            &format!("\n    settings: PlannerSettings(library: Some({library:?})),\n)"),
            1,
        )
    };
    let good = dir.path().join("good.ron");
    std::fs::write(&good, with(lib.to_str().expect("utf8"))).expect("write");
    let missing = dir.path().join("missing.ron");
    std::fs::write(&missing, with("/no/such/library.ron")).expect("write");
    let out = cgtc(&[
        "evaluate",
        "--no-timing",
        good.to_str().expect("utf8"),
        missing.to_str().expect("utf8"),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let lines = json_lines(&out.stdout);
    assert_eq!(lines[0]["status"], "reached", "{}", lines[0]);
    assert_eq!(lines[1]["status"], "error");
    let reason = lines[1]["reason"].as_str().expect("reason");
    assert!(
        reason.contains("settings.library") && reason.contains("/no/such/library.ron"),
        "{reason}"
    );
    // The coarse library's plan is not the default library's.
    let default = cgtc(&["evaluate", "--no-timing", &scenario("small-obstacle")]);
    let d: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&default.stdout).trim()).expect("json");
    assert_ne!(d["distance_m"], lines[0]["distance_m"]);
}

#[test]
fn bad_shard_and_bad_search_settings_exit_2() {
    assert_bad_input(
        &cgtc(&["evaluate", "--shard", "3/2", &scenario("situation-1")]),
        &["--shard"],
    );
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(scenario("situation-1"))
        .expect("scenario")
        .replacen(
            "\n)",
            "\n    settings: PlannerSettings(search: SearchSettings(max_expansions: 0)),\n)",
            1,
        );
    let p = dir.path().join("bad.ron");
    std::fs::write(&p, text).expect("write");
    assert_bad_input(
        &cgtc(&["plan", p.to_str().expect("utf8"), "--planner", "search"]),
        &["settings.search.max_expansions"],
    );
}

#[test]
fn the_library_and_every_planners_files_are_the_same_bytes_in_two_processes() {
    // Determinism across processes (not two runs in one process): a cell library built twice,
    // and plan.json, trajectory.csv, plot.svg and plan.geojson of each planner.
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let lib = |name: &str| d.join(name).display().to_string();
    for out in ["a.ron", "b.ron"] {
        let r = cgtc(&[
            "cells",
            "build",
            "--vessel",
            "paper-usv",
            "--radius",
            "600",
            "--out",
            &lib(out),
        ]);
        assert_eq!(
            r.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&r.stderr)
        );
    }
    let a = std::fs::read(d.join("a.ron")).expect("a");
    assert_eq!(a, std::fs::read(d.join("b.ron")).expect("b"));
    // And the embedded default is that same library.
    let committed = format!(
        "{}/../cells/libraries/paper-usv-r600.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    assert_eq!(a, std::fs::read(committed).expect("committed"));
    for planner in ["search", "step", "grid"] {
        let run = |k: &str| {
            let out = d.join(format!("{planner}-{k}"));
            let r = cgtc(&[
                "plan",
                &scenario("multi-obstacle"),
                "--planner",
                planner,
                "--no-timing",
                "--out",
                &out.display().to_string(),
            ]);
            assert_eq!(
                r.status.code(),
                Some(0),
                "{planner}: {}",
                String::from_utf8_lossy(&r.stderr)
            );
            out
        };
        let (x, y) = (run("x"), run("y"));
        for f in ["plan.json", "trajectory.csv", "plot.svg", "plan.geojson"] {
            assert_eq!(
                std::fs::read(x.join(f)).expect("x"),
                std::fs::read(y.join(f)).expect("y"),
                "{planner}: {f} differs between two processes"
            );
        }
    }
}
