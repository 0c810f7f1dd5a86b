//! `cgtc cells`.

use crate::{assert_bad_input, cgtc};

#[test]
fn info_json_has_the_contract_keys() {
    let out = cgtc(&["cells", "info", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    for key in [
        "vessel",
        "radius_m",
        "speed_mps",
        "count",
        "hold_time_s",
        "rudder_min_deg",
        "rudder_max_deg",
        "heading_min_deg",
        "heading_max_deg",
        "max_end_speed_error_ratio",
        "max_end_sway_ratio",
        "max_end_yaw_rate_nondim",
        "fit",
        "fingerprint",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for rel in [
        "theta_of_delta",
        "alpha_of_delta",
        "delta_of_theta",
        "delta_of_alpha",
        "theta_of_alpha",
        "alpha_of_theta",
    ] {
        for key in ["degree", "coefficients", "std_deg", "correlation"] {
            assert!(v["fit"][rel].get(key).is_some(), "missing fit.{rel}.{key}");
        }
    }
    assert_eq!(v["vessel"], "paper-usv");
    assert_eq!(v["radius_m"], 600.0);
}

#[test]
fn build_then_info_round_trip() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("lib.ron");
    let p = out.to_str().expect("utf8");
    let b = cgtc(&[
        "cells",
        "build",
        "--vessel",
        "paper-usv",
        "--radius",
        "800",
        "--rudder-step",
        "5",
        "--out",
        p,
    ]);
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    let i = cgtc(&["cells", "info", "--library", p, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&i.stdout).expect("json");
    assert_eq!(v["radius_m"], 800.0);
    assert!(v["count"].as_u64().expect("count") >= 14);
}

#[test]
fn bad_libraries_and_vessels_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    let f = dir.path().join("x.ron");
    let p = f.to_str().expect("utf8");
    assert_bad_input(
        &cgtc(&["cells", "info", "--library", "/no/such.ron"]),
        &["/no/such.ron"],
    );
    let text = cgtc_cells::BUNDLED[0].text;
    std::fs::write(&f, &text[..text.len() / 2]).expect("write");
    assert_bad_input(
        &cgtc(&["cells", "info", "--library", p]),
        &["x.ron", "truncated"],
    );
    // Two values edited in the text (the hold time as the file writes it, and the first cell's
    // heading change), the checksum left as it was.
    let hold = cgtc_cells::default_library()
        .expect("default library")
        .hold_time_s();
    let edited = text
        .replacen(
            &format!("hold_time_s: {hold:?},"),
            &format!("hold_time_s: {:?},", hold + 1.0),
            1,
        )
        .replacen(
            "heading_change_deg: -89.99",
            "heading_change_deg: -89.98",
            1,
        );
    assert_eq!(
        edited
            .lines()
            .zip(text.lines())
            .filter(|(a, b)| a != b)
            .count(),
        2,
        "both edits apply"
    );
    std::fs::write(&f, edited).expect("write");
    assert_bad_input(&cgtc(&["cells", "info", "--library", p]), &["checksum"]);
    // A course-unstable hull cannot make rule-1 cells.
    assert_bad_input(
        &cgtc(&[
            "cells",
            "build",
            "--vessel",
            "kvlcc2-l7",
            "--radius",
            "70",
            "--out",
            p,
        ]),
        &["rule 1", "kvlcc2-l7"],
    );
    assert_bad_input(
        &cgtc(&[
            "cells",
            "build",
            "--vessel",
            "paper-usv",
            "--radius",
            "-5",
            "--out",
            p,
        ]),
        &["radius_m", "-5"],
    );
}

#[test]
fn committed_figures_are_fresh() {
    // docs/figures/*.svg are generated; regenerate into a temporary folder and compare.
    let dir = tempfile::tempdir().expect("tempdir");
    let out = cgtc(&[
        "cells",
        "figures",
        "--out",
        dir.path().to_str().expect("utf8"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let docs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/figures");
    for name in ["cell-fan.svg", "theta-of-delta.svg", "std-vs-degree.svg"] {
        let fresh = std::fs::read_to_string(dir.path().join(name)).expect("generated");
        let committed = std::fs::read_to_string(docs.join(name)).unwrap_or_default();
        assert!(fresh == committed, "docs/figures/{name} is stale: run `cargo run -p cgtc -- cells figures --out docs/figures`");
    }
}
