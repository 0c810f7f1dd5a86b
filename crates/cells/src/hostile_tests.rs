//! Hostile libraries (unit tests, since only the crate can edit a library): the bundled
//! library edited in many ways with its checksum recomputed the way the loader checks it, so only the structural validation stands between the edit and the
//! generator. Every broken invariant must be a typed [`CellError::InvalidLibrary`] naming the
//! field, and no library the parser accepts may panic, on load or in use.
//!
//! The seeded pass runs [`DEFAULT_CASES`] cases; set `CGTC_FUZZ_CASES` for a longer one.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::OnceLock;

use crate::{CellError, CellLibrary, Pose, BUNDLED};

/// Cases of the seeded pass in a plain `cargo test`.
const DEFAULT_CASES: usize = 40;

fn base() -> &'static CellLibrary {
    static LIB: OnceLock<CellLibrary> = OnceLock::new();
    LIB.get_or_init(|| BUNDLED[0].load().expect("the bundled library loads"))
}

/// The file text of `lib` with its checksum recomputed as the loader computes it: FNV-1a 64 of
/// the compact RON of the library with an empty checksum field (the test kit's FNV-1a, not the
/// crate's, so the seal is written independently of the loader).
fn sealed(mut lib: CellLibrary) -> String {
    lib.content_checksum = String::new();
    let compact = ron::to_string(&lib).expect("serialises");
    lib.content_checksum = cgtc_testkit::fnv1a_hex(compact.as_bytes());
    lib.to_file_text()
}

/// Loads `text` and, when it loads, uses it (the on-line generator over the rudder range):
/// panics are caught and reported as `Err(message)`.
fn load_and_use(text: &str) -> Result<Result<CellLibrary, CellError>, String> {
    catch_unwind(AssertUnwindSafe(|| {
        let r = CellLibrary::from_file_text(text, "edited.ron");
        if let Ok(lib) = &r {
            let pose = Pose::new(10.0, -5.0, 30.0);
            for k in 0..=20 {
                let d = lib.rudder_min_deg
                    + (lib.rudder_max_deg - lib.rudder_min_deg) * f64::from(k) / 20.0;
                let _ = lib.generate(&pose, d);
                let _ = lib.angles(d);
                let _ = lib.fits.theta_of_delta.eval(d);
            }
        }
        r
    }))
    .map_err(|p| {
        p.downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default()
    })
}

/// The edit must be refused as an invalid library whose field contains `field`.
fn check(what: &str, edit: impl FnOnce(&mut CellLibrary), field: &str) {
    let mut lib = base().clone();
    edit(&mut lib);
    match load_and_use(&sealed(lib)) {
        Err(panic) => panic!("{what}: panicked: {panic}"),
        Ok(Err(CellError::InvalidLibrary { field: f, .. })) if f.contains(field) => {}
        Ok(other) => panic!(
            "{what}: expected InvalidLibrary on `{field}`, got {:?}",
            other.map(|l| l.cells.len())
        ),
    }
}

#[test]
fn the_unedited_sealed_library_loads() {
    let lib = match load_and_use(&sealed(base().clone())) {
        Ok(Ok(lib)) => lib,
        other => panic!("{:?}", other.map(|r| r.map(|l| l.cells.len()))),
    };
    assert_eq!(&lib, base());
}

#[test]
fn one_track_sample_removed_is_an_error_not_an_index_out_of_bounds() {
    // The regression: this panicked in generator.rs.
    check(
        "x_m shortened",
        |l| {
            l.cells[5].track.x_m.pop();
        },
        "cells[5].track.x_m",
    );
    check(
        "t_s shortened",
        |l| {
            l.cells[0].track.t_s.remove(3);
        },
        "cells[0].track.t_s",
    );
}

#[test]
fn rudder_min_above_max_is_an_error_not_a_clamp_panic() {
    // The regression: this panicked in `f64::clamp`.
    check(
        "min and max swapped",
        |l| std::mem::swap(&mut l.rudder_min_deg, &mut l.rudder_max_deg),
        "rudder_min_deg",
    );
}

#[test]
fn each_invariant_is_named() {
    let last = base().cells().len() - 1;
    check(
        "NaN rudder",
        |l| l.cells[3].rudder_deg = f64::NAN,
        "cells[3].rudder_deg",
    );
    check(
        "NaN in a track",
        |l| l.cells[7].track.y_m[10] = f64::NAN,
        "cells[7].track.y_m[10]",
    );
    check(
        "inf speed",
        |l| l.cells[2].track.u_mps[1] = f64::INFINITY,
        "cells[2].track.u_mps[1]",
    );
    check(
        "huge x",
        |l| l.cells[2].track.x_m[4] = 1e300,
        "cells[2].track.x_m[4]",
    );
    check("cells shuffled", |l| l.cells.swap(10, 20), "cells[");
    check(
        "cells reversed",
        |l| l.cells.reverse(),
        "cells[0].rudder_deg",
    );
    check(
        "tiny rudder step",
        |l| l.settings.rudder_step_deg = 1e-9,
        "settings.rudder_step_deg",
    );
    check(
        "tiny but valid step",
        |l| l.settings.rudder_step_deg = 1e-3,
        "settings.rudder_step_deg",
    );
    check(
        "more cells than the step implies",
        |l| {
            let extra = l.cells.clone();
            l.cells.extend(extra);
        },
        "cells",
    );
    check("one cell", |l| l.cells.truncate(1), "cells");
    check(
        "step smaller than the gaps",
        |l| l.settings.rudder_step_deg = 0.25,
        "rudder_deg",
    );
    check(
        "first cell off the limit",
        |l| l.rudder_min_deg -= 0.1,
        "cells[0].rudder_deg",
    );
    check(
        "last cell off the cut",
        |l| l.rudder_max_deg += 0.1,
        "rudder_deg",
    );
    check(
        "zero duration",
        |l| l.cells[4].duration_s = 0.0,
        "cells[4].duration_s",
    );
    check(
        "release after the end",
        |l| l.cells[4].release_s = 1e6,
        "cells[4].release_s",
    );
    check(
        "negative release",
        |l| l.cells[4].release_s = -1.0,
        "cells[4].release_s",
    );
    check(
        "time backwards",
        |l| l.cells[9].track.t_s.swap(3, 4),
        "cells[9].track.t_s[",
    );
    check(
        "start off the origin",
        |l| l.cells[9].track.x_m[0] = 5.0,
        "cells[9].track",
    );
    check(
        "end off the circle",
        |l| l.cells[last].end_x_m += 10.0,
        "end_x_m",
    );
    check(
        "wrong sample count",
        |l| l.settings.track_samples = 60,
        "track",
    );
    check(
        "huge sample count",
        |l| l.settings.track_samples = 1_000_000,
        "settings.track_samples",
    );
    check(
        "inverted fit domain",
        |l| {
            let d = &mut l.fits.theta_of_delta.fit.domain;
            *d = (d.1, d.0);
        },
        "fits.theta_of_delta.fit.domain",
    );
    check(
        "NaN fit domain",
        |l| l.fits.alpha_of_theta.fit.domain.0 = f64::NAN,
        "fits.alpha_of_theta",
    );
    check(
        "no coefficients",
        |l| l.fits.delta_of_alpha.fit.polynomial.coefficients.clear(),
        "coefficients",
    );
    check(
        "zero scale",
        |l| l.fits.delta_of_theta.fit.polynomial.scale = 0.0,
        "scale",
    );
    check(
        "zero rudder rate",
        |l| l.rudder_rate_degps = 0.0,
        "rudder_rate_degps",
    );
    check(
        "hold time changed",
        |l| l.hold_time_s = 0.0,
        "cells[0].release_s",
    );
    check(
        "release moved",
        |l| l.cells[8].release_s += 1.0,
        "cells[8].release_s",
    );
    check(
        "negative radius",
        |l| l.settings.radius_m = -600.0,
        "settings.radius_m",
    );
    check(
        "residual beyond rule 1",
        |l| l.cells[1].residuals.sway_ratio = 0.5,
        "residuals.sway_ratio",
    );
}

/// A small deterministic generator (SplitMix64, `cgtc-testkit`): the same cases on every run
/// of a seed.
type Rng = cgtc_testkit::SplitMix64;

/// A value no field should hold: NaN, an infinity, a huge, zero or tiny number.
fn special(rng: &mut Rng) -> f64 {
    [
        f64::NAN,
        f64::INFINITY,
        -f64::INFINITY,
        1e300,
        -1e300,
        0.0,
        -0.0,
        1e-300,
    ][rng.below(8)]
}

/// One random edit of a random place; says what it did.
fn random_edit(rng: &mut Rng, lib: &mut CellLibrary) -> String {
    let n = lib.cells.len();
    let i = rng.below(n);
    let c = &mut lib.cells[i];
    let arrays = [
        &mut c.track.t_s,
        &mut c.track.x_m,
        &mut c.track.y_m,
        &mut c.track.heading_deg,
        &mut c.track.u_mps,
        &mut c.track.v_mps,
        &mut c.track.r_degps,
        &mut c.track.rudder_deg,
    ];
    match rng.below(10) {
        0 => {
            let a = rng.below(8);
            let k = rng.below(arrays[a].len());
            if let Some(arr) = arrays.into_iter().nth(a) {
                arr.remove(k);
            }
            format!("cells[{i}] array {a} sample {k} removed")
        }
        1 => {
            let a = rng.below(8);
            let k = rng.below(arrays[a].len());
            let v = special(rng);
            if let Some(arr) = arrays.into_iter().nth(a) {
                arr[k] = v;
            }
            format!("cells[{i}] array {a} sample {k} = {v}")
        }
        2 => {
            let v = special(rng);
            match rng.below(5) {
                0 => c.rudder_deg = v,
                1 => c.duration_s = v,
                2 => c.release_s = v,
                3 => c.end_y_m = v,
                _ => c.heading_change_deg = v,
            }
            format!("cells[{i}] scalar = {v}")
        }
        3 => {
            let j = rng.below(n);
            lib.cells.swap(i, j);
            format!("cells {i} and {j} swapped")
        }
        4 => {
            lib.cells.remove(i);
            format!("cells[{i}] removed")
        }
        5 => {
            let dup = lib.cells[i].clone();
            lib.cells.insert(i, dup);
            format!("cells[{i}] duplicated")
        }
        6 => {
            let v = special(rng);
            match rng.below(4) {
                0 => lib.rudder_min_deg = v,
                1 => lib.rudder_max_deg = v,
                2 => lib.settings.rudder_step_deg = v.abs(),
                _ => lib.hold_time_s = v,
            }
            format!("library scalar = {v}")
        }
        7 => {
            let v = special(rng);
            let r = &mut lib.fits.theta_of_alpha.fit;
            match rng.below(3) {
                0 => r.domain.1 = v,
                1 => r.polynomial.center = v,
                _ => r.polynomial.coefficients[0] = v,
            }
            format!("fit value = {v}")
        }
        8 => {
            let len = rng.below(3);
            for arr in arrays {
                arr.truncate(len);
            }
            format!("cells[{i}] tracks truncated to {len}")
        }
        _ => {
            lib.settings.track_samples = rng.below(20_000);
            format!("track_samples = {}", lib.settings.track_samples)
        }
    }
}

#[test]
fn seeded_edits_are_refused_with_a_typed_error_and_never_panic() {
    let cases = cgtc_testkit::fuzz_cases(DEFAULT_CASES);
    let mut rng = Rng::new(0x005e_ed13 ^ cgtc_testkit::fuzz_seed(0));
    let mut accepted = 0;
    for case in 0..cases {
        let mut lib = base().clone();
        let what = random_edit(&mut rng, &mut lib);
        match load_and_use(&sealed(lib)) {
            Err(p) => panic!("case {case} ({what}): panicked: {p}"),
            Ok(Ok(_)) => {
                // Accepted: only edits that keep every invariant (e.g. -0.0 for 0.0, or a
                // special value written where it is allowed) may load, and they were used
                // above without a panic.
                accepted += 1;
            }
            Ok(Err(CellError::InvalidLibrary { .. })) => {}
            Ok(Err(e)) => panic!("case {case} ({what}): not an InvalidLibrary error: {e}"),
        }
    }
    // Nearly every edit breaks an invariant; a loader that accepted many would check too little.
    assert!(
        accepted * 5 <= cases,
        "{accepted} of {cases} edits accepted"
    );
}

#[test]
fn truncated_and_garbled_text_is_a_parse_error_without_a_panic() {
    let text = BUNDLED[0].text;
    let mut rng = Rng::new(7);
    for _ in 0..8 {
        let mut cut = rng.below(text.len());
        while !text.is_char_boundary(cut) {
            cut -= 1;
        }
        let garbled = format!("{}]]{}", &text[..cut], &text[cut..]);
        for t in [&text[..cut], garbled.as_str()] {
            match load_and_use(t) {
                Err(p) => panic!("cut at {cut}: panicked: {p}"),
                Ok(Ok(_)) => panic!("cut at {cut}: accepted"),
                Ok(Err(_)) => {}
            }
        }
    }
}
