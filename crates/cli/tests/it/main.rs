//! End-to-end tests of the `cgtc` binary: the JSON contract, exit codes and error lines.

mod cells;
mod evaluate;
mod hostile;
mod judge;
mod mmg;
mod plan;
mod search;
mod simulate;

use std::process::{Command, Output};

/// Runs the binary with arguments.
pub fn cgtc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cgtc"))
        .args(args)
        .output()
        .expect("the cgtc binary runs")
}

/// The JSON lines of `cgtc evaluate`'s stdout.
pub fn json_lines(stdout: &[u8]) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("json line"))
        .collect()
}

/// Builds a library of `vessel` (a bundled name or a file) at R = 600 m with rudder step
/// `rudder_step` into `out`, and asserts that the build succeeded.
pub fn build_library(vessel: &str, rudder_step: &str, out: &std::path::Path) {
    let b = cgtc(&[
        "cells",
        "build",
        "--vessel",
        vessel,
        "--radius",
        "600",
        "--rudder-step",
        rudder_step,
        "--out",
        out.to_str().expect("utf8"),
    ]);
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
}

/// Asserts exit code 2 and a single error line containing every `needle`.
pub fn assert_bad_input(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}
