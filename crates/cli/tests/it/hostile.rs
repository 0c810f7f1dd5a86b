//! Hostile input and output conditions for the binary (issue 13): files that are not files,
//! values that imply unbounded work, names that carry escape sequences, outputs that cannot be
//! written. Each test is built from the defect's description.

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::{assert_bad_input, cgtc};

fn scenario(name: &str) -> String {
    format!("{}/../../scenarios/{name}.ron", env!("CARGO_MANIFEST_DIR"))
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("utf8 path")
}

/// A failing copy of small-obstacle (two steps only): exit 3.
fn failing_scenario(dir: &Path) -> PathBuf {
    let p = dir.join("failing.ron");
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
    p
}

/// Runs the binary and kills it after `limit` (a hang is a failure, not a stuck test).
fn cgtc_within(args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cgtc"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            return child.wait_with_output().expect("output");
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("cgtc {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn schedule_file(dir: &Path, text: &str) -> String {
    let p = dir.join("schedule.ron");
    std::fs::write(&p, text).expect("write");
    path_str(&p).to_string()
}

/// `cgtc mmg simulate` of `paper-usv` on the schedule `text`, written into `dir` (track to
/// `dir/t.csv`).
fn simulate(dir: &Path, text: &str) -> std::process::Output {
    let s = schedule_file(dir, text);
    cgtc(&[
        "mmg",
        "simulate",
        "--vessel",
        "paper-usv",
        "--rudder-schedule",
        &s,
        "--out",
        path_str(&dir.join("t.csv")),
    ])
}

#[test]
fn simulate_with_a_huge_duration_is_refused_naming_the_field() {
    // Was: a memory abort (exit 134) with duration_s: 1e12.
    let dir = tempfile::tempdir().expect("tempdir");
    let s = schedule_file(
        dir.path(),
        "RudderSchedule(commands: [(t_s: 0.0, rudder_deg: 10.0)], duration_s: 1e12)",
    );
    let csv = dir.path().join("t.csv");
    let out = cgtc_within(
        &[
            "mmg",
            "simulate",
            "--vessel",
            "paper-usv",
            "--rudder-schedule",
            &s,
            "--out",
            path_str(&csv),
        ],
        Duration::from_secs(30),
    );
    assert_bad_input(&out, &["duration_s", "1e12", "MAX_SIMULATION_STEPS"]);
    assert!(!csv.exists());
}

#[test]
fn simulate_with_a_rudder_beyond_the_limit_is_refused_naming_the_command() {
    // Was: silently clamped to the steering limit.
    let dir = tempfile::tempdir().expect("tempdir");
    let out = simulate(dir.path(), "RudderSchedule(commands: [(t_s: 0.0, rudder_deg: 10.0), (t_s: 5.0, rudder_deg: 1e9)], duration_s: 20.0)");
    assert_bad_input(&out, &["commands[1].rudder_deg", "1e9", "steering limit"]);
}

#[test]
fn huge_numbers_in_messages_are_compact() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = simulate(
        dir.path(),
        "RudderSchedule(commands: [(t_s: 0.0, rudder_deg: 1e300)], duration_s: 20.0)",
    );
    assert_bad_input(&out, &["1e300"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.len() < 400 && !err.contains("0000000000"), "{err}");
}

#[test]
fn zigzag_accepts_a_negative_angle() {
    // Was: "unexpected argument '-1'" (refused as an unknown flag).
    let out = cgtc(&[
        "mmg",
        "zigzag",
        "--vessel",
        "paper-usv",
        "--angle",
        "-10",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["angle_deg"], 10.0);
    // A negative checking-helm gain reaches validation instead of clap's flag parser.
    let out = cgtc(&[
        "cells",
        "build",
        "--vessel",
        "paper-usv",
        "--radius",
        "600",
        "--checking-helm",
        "-1",
        "--out",
        "/nonexistent/x.ron",
    ]);
    assert_bad_input(&out, &["checking_helm_gain_s"]);
}

#[test]
fn cells_build_with_a_tiny_rudder_step_is_refused_before_building() {
    // Was: a memory abort (exit 134).
    let out = cgtc_within(
        &[
            "cells",
            "build",
            "--vessel",
            "paper-usv",
            "--radius",
            "600",
            "--rudder-step",
            "1e-9",
            "--out",
            "/nonexistent/x.ron",
        ],
        Duration::from_secs(30),
    );
    assert_bad_input(
        &out,
        &["rudder_step_deg", "1e-9", "cells", "MAX_LIBRARY_CELLS"],
    );
}

/// A library file's fields as the file format writes them (the fields of the cells crate's
/// `CellLibrary`, in their order: the checksum is over this RON), written out here so that
/// the test can edit a library file the crate's own type would not let it edit, and reseal it
/// without the crate's code.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(rename = "CellLibrary", deny_unknown_fields)]
struct LibraryFile {
    format_version: u32,
    vessel: String,
    vessel_fingerprint: String,
    fingerprint: String,
    settings: cgtc_cells::CellSettings,
    speed_mps: f64,
    lpp_m: f64,
    rudder_rate_degps: f64,
    hold_time_s: f64,
    propeller_mode: cgtc_cells::GovernorRecord,
    rudder_min_deg: f64,
    rudder_max_deg: f64,
    cells: Vec<cgtc_cells::Cell>,
    fits: cgtc_cells::RelationalFunctions,
    content_checksum: String,
}

type Edit = fn(&mut LibraryFile);

/// The bundled library edited and re-sealed with a correct checksum: FNV-1a 64 of the compact
/// RON of the library with an empty checksum field, as the loader computes it.
fn edited_library(dir: &Path, edit: impl FnOnce(&mut LibraryFile)) -> String {
    let mut lib: LibraryFile =
        ron::from_str(cgtc_cells::BUNDLED[0].text).expect("the bundled library reads");
    edit(&mut lib);
    lib.content_checksum = String::new();
    let compact = ron::to_string(&lib).expect("ron");
    lib.content_checksum = cgtc_testkit::fnv1a_hex(compact.as_bytes());
    let p = dir.join("edited.ron");
    std::fs::write(&p, ron::to_string(&lib).expect("ron")).expect("write");
    path_str(&p).to_string()
}

#[test]
fn edited_libraries_are_refused_naming_cell_and_field() {
    // Was: index out of bounds, a clamp panic, a memory abort.
    let dir = tempfile::tempdir().expect("tempdir");
    let cases: [(Edit, &[&str]); 3] = [
        (
            |l| {
                l.cells[5].track.x_m.pop();
            },
            &["cells[5].track.x_m", "60 samples"],
        ),
        (
            |l| std::mem::swap(&mut l.rudder_min_deg, &mut l.rudder_max_deg),
            &["rudder_min_deg"],
        ),
        (
            |l| l.settings.rudder_step_deg = 1e-9,
            &["settings.rudder_step_deg", "1e-9"],
        ),
    ];
    for (edit, needles) in cases {
        let lib = edited_library(dir.path(), edit);
        assert_bad_input(&cgtc(&["cells", "info", "--library", &lib]), needles);
        assert_bad_input(
            &cgtc(&["plan", &scenario("small-obstacle"), "--library", &lib]),
            needles,
        );
    }
}

#[test]
fn devices_fifos_directories_and_huge_files_are_refused_quickly() {
    // Was: /dev/zero read 2.1 GB before failing; a FIFO hung forever.
    let dir = tempfile::tempdir().expect("tempdir");
    let limit = Duration::from_secs(20);
    let zero = "/dev/zero";
    if Path::new(zero).exists() {
        assert_bad_input(
            &cgtc_within(&["plan", zero], limit),
            &["/dev/zero", "character device"],
        );
        assert_bad_input(
            &cgtc_within(&["cells", "info", "--library", zero], limit),
            &["/dev/zero", "character device"],
        );
        assert_bad_input(
            &cgtc_within(&["mmg", "turn", "--vessel", zero, "--rudder", "35"], limit),
            &["/dev/zero", "character device"],
        );
    }
    let fifo = dir.path().join("pipe.ron");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .map(|s| s.success());
    if made.unwrap_or(false) {
        assert_bad_input(
            &cgtc_within(&["plan", path_str(&fifo)], limit),
            &["pipe.ron", "FIFO"],
        );
    }
    let sub = dir.path().join("folder.ron");
    std::fs::create_dir(&sub).expect("mkdir");
    assert_bad_input(
        &cgtc_within(
            &["mmg", "turn", "--vessel", path_str(&sub), "--rudder", "35"],
            limit,
        ),
        &["folder.ron", "a directory"],
    );
    // A sparse file larger than the limit is refused without being read.
    let big = dir.path().join("big.ron");
    let f = std::fs::File::create(&big).expect("create");
    f.set_len(cgtc_mmg::MAX_INPUT_FILE_BYTES + 1)
        .expect("set_len");
    assert_bad_input(
        &cgtc_within(&["plan", path_str(&big)], limit),
        &["big.ron", "larger than the limit"],
    );
}

#[test]
fn a_leading_byte_order_mark_is_accepted() {
    // Was: refused as malformed RON without saying why.
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("bom.ron");
    let text = std::fs::read_to_string(scenario("small-obstacle")).expect("read");
    std::fs::write(&p, format!("\u{feff}{text}")).expect("write");
    let out = cgtc(&["plan", path_str(&p), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn control_characters_in_names_are_escaped_on_the_terminal_and_in_svg() {
    // Was: an escape sequence in a name cleared the screen and made plot.svg invalid XML.
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("esc.ron");
    let text = std::fs::read_to_string(scenario("two-ships")).expect("read");
    // Raw control characters in the RON strings (as a hostile file would carry them).
    let text = text
        .replacen("name: \"two-ships\"", "name: \"two\u{1b}[2J\u{7}ships\"", 1)
        .replacen(
            "name: \"from port\"",
            "name: \"\u{1b}]0;pwned\u{7}\u{9b}port\"",
            1,
        );
    std::fs::write(&p, &text).expect("write");
    let out_dir = dir.path().join("out");
    let out = cgtc(&["plan", path_str(&p), "--out", path_str(&out_dir)]);
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        !stdout.contains('\u{1b}') && !stdout.contains('\u{7}'),
        "{stdout:?}"
    );
    assert!(stdout.contains("\\u{1b}[2J"), "{stdout}");
    let svg = std::fs::read_to_string(out_dir.join("plot.svg")).expect("svg");
    assert!(
        !svg.chars().any(|c| c.is_control() && c != '\n'),
        "control characters in the SVG"
    );
    // plan.json keeps the name exactly (JSON escapes it itself).
    let json = std::fs::read_to_string(out_dir.join("plan.json")).expect("json");
    let v: serde_json::Value = serde_json::from_str(&json).expect("valid json");
    assert_eq!(v["scenario"], "two\u{1b}[2J\u{7}ships");
}

#[test]
fn error_messages_stay_on_one_escaped_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let name = dir.path().join("bad\u{1b}[2Jname\nsecond.ron");
    let out = cgtc(&["mmg", "turn", "--vessel", path_str(&name), "--rudder", "35"]);
    assert_bad_input(&out, &["\\u{1b}[2J", "\\u{a}second"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains('\u{1b}'));
}

/// Runs with stdout a pipe whose reader is closed before the output is written.
fn with_closed_stdout(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cgtc"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    drop(child.stdout.take());
    let mut err = Vec::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_end(&mut err);
    }
    let status = child.wait().expect("wait");
    Output {
        status,
        stdout: Vec::new(),
        stderr: err,
    }
}

#[test]
fn a_failed_plan_piped_into_a_closed_reader_still_exits_3() {
    // Was: exit 0 when stdout was piped to `head` (the broken pipe swallowed the failure).
    let dir = tempfile::tempdir().expect("tempdir");
    let p = failing_scenario(dir.path());
    let out = with_closed_stdout(&["plan", path_str(&p)]);
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = with_closed_stdout(&["plan", &scenario("small-obstacle")]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_failed_write_to_stdout_exits_4() {
    // Was: exit 1, undocumented.
    let full = Path::new("/dev/full");
    if !full.exists() {
        return;
    }
    let out = Command::new(env!("CARGO_BIN_EXE_cgtc"))
        .args(["cells", "info"])
        .stdout(
            std::fs::OpenOptions::new()
                .write(true)
                .open(full)
                .expect("/dev/full"),
        )
        .output()
        .expect("run");
    assert_eq!(
        out.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write to stdout"));
    // An error line that cannot reach stderr: still exit 2, not a panic (exit 101).
    let status = Command::new(env!("CARGO_BIN_EXE_cgtc"))
        .args([
            "mmg",
            "turn",
            "--vessel",
            "/no/such/vessel.ron",
            "--rudder",
            "35",
        ])
        .stderr(
            std::fs::OpenOptions::new()
                .write(true)
                .open(full)
                .expect("/dev/full"),
        )
        .status()
        .expect("run");
    assert_eq!(status.code(), Some(2));
}

#[test]
fn a_file_that_cannot_be_renamed_into_place_exits_4_and_leaves_no_temporary() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out_dir = dir.path().join("out");
    // plot.svg is a non-empty directory: the rename into place fails.
    std::fs::create_dir_all(out_dir.join("plot.svg").join("keep")).expect("mkdir");
    let out = cgtc(&[
        "plan",
        &scenario("small-obstacle"),
        "--out",
        path_str(&out_dir),
    ]);
    assert_eq!(
        out.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot write") && err.contains("plot.svg"),
        "{err}"
    );
    assert!(out_dir.join("plot.svg").join("keep").is_dir());
    let stray: Vec<_> = std::fs::read_dir(&out_dir)
        .expect("read_dir")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
}

#[test]
fn a_write_killed_mid_way_leaves_the_previous_file_whole() {
    // The file-size limit (`ulimit -f`) kills the process with SIGXFSZ while it writes the new
    // plan.json: the previous plan.json must be untouched, byte for byte.
    if !Path::new("/bin/sh").exists() {
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let out_dir = dir.path().join("out");
    let first = cgtc(&[
        "plan",
        &scenario("small-obstacle"),
        "--out",
        path_str(&out_dir),
        "--no-timing",
    ]);
    assert_eq!(first.status.code(), Some(0));
    let before = std::fs::read(out_dir.join("plan.json")).expect("plan.json");
    assert!(
        before.len() > 4096,
        "the test needs a plan.json above the limit"
    );
    let status = Command::new("/bin/sh")
        .arg("-c")
        .arg("ulimit -f 4 && exec \"$0\" plan \"$1\" --out \"$2\" --no-timing")
        .arg(env!("CARGO_BIN_EXE_cgtc"))
        .arg(scenario("two-ships"))
        .arg(&out_dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("sh");
    assert!(!status.success(), "the limited run must fail: {status:?}");
    let after = std::fs::read(out_dir.join("plan.json")).expect("plan.json still there");
    assert_eq!(before, after, "the previous plan.json was damaged");
}

#[test]
fn libraries_that_pass_validation_never_make_the_planner_panic() {
    // Edits that keep every checked invariant but make the library odd: the planner may fail
    // or refuse, never panic.
    let dir = tempfile::tempdir().expect("tempdir");
    let edits: [Edit; 6] = [
        |l| {
            let (a, b) = (
                l.cells[10].heading_change_deg,
                l.cells[100].heading_change_deg,
            );
            l.cells[10].heading_change_deg = b;
            l.cells[100].heading_change_deg = a;
        },
        |l| l.cells.iter_mut().for_each(|c| c.heading_change_deg = 0.0),
        |l| l.cells.iter_mut().for_each(|c| c.central_angle_deg = 0.0),
        |l| {
            for r in [
                &mut l.fits.theta_of_delta,
                &mut l.fits.delta_of_theta,
                &mut l.fits.delta_of_alpha,
                &mut l.fits.theta_of_alpha,
            ] {
                r.fit.polynomial.coefficients = vec![0.0];
            }
        },
        |l| {
            for r in [&mut l.fits.alpha_of_delta, &mut l.fits.alpha_of_theta] {
                r.fit.domain = (-1.0, 1.0);
            }
        },
        |l| {
            l.cells
                .iter_mut()
                .for_each(|c| c.track.rudder_deg.iter_mut().for_each(|d| *d = 0.0))
        },
    ];
    for (k, edit) in edits.into_iter().enumerate() {
        let lib = edited_library(dir.path(), edit);
        for s in ["small-obstacle", "two-ships", "multi-obstacle"] {
            for planner in ["cgtc", "grid"] {
                let out = cgtc_within(
                    &[
                        "plan",
                        &scenario(s),
                        "--library",
                        &lib,
                        "--planner",
                        planner,
                    ],
                    Duration::from_secs(120),
                );
                let err = String::from_utf8_lossy(&out.stderr);
                assert!(
                    matches!(out.status.code(), Some(0 | 2 | 3)) && !err.contains("panicked"),
                    "edit {k}, {s}, {planner}: {:?} {err}",
                    out.status
                );
            }
        }
    }
}

#[test]
fn every_corpus_input_exits_with_its_documented_code() {
    // The hostile-input corpus (crates/planner/tests/corpus, each file's first line says what it
    // must give) through the binary: refused or infeasible → 2, reached → 0, safe → 0 or 3;
    // never a panic (101) or an abort.
    let dir = format!("{}/../planner/tests/corpus", env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for e in std::fs::read_dir(&dir).expect("corpus") {
        let p = e.expect("entry").path();
        if p.extension().is_none_or(|x| x != "ron") {
            continue;
        }
        let text = std::fs::read_to_string(&p).expect("read");
        let expect = text
            .lines()
            .next()
            .unwrap_or_default()
            .replace("// expect: ", "");
        let out = cgtc_within(
            &["plan", path_str(&p), "--no-timing"],
            Duration::from_secs(120),
        );
        let code = out.status.code();
        let ok = match expect.split(' ').next() {
            Some("refused" | "infeasible") => code == Some(2),
            Some("reached") => code == Some(0),
            Some("safe") => matches!(code, Some(0 | 3)),
            _ => false,
        };
        assert!(
            ok,
            "{}: expected {expect}, exit {code:?}: {}",
            p.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        n += 1;
    }
    assert!(n >= 15, "{n} corpus files");
}
