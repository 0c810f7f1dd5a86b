//! Storage: determinism, freshness of the committed file, and refusal of bad files.

use cgtc_cells::{BuildOptions, BundledLibrary, CellError, CellLibrary, BUNDLED};

/// Regenerates a bundled library and compares it with `committed` line by line: `Err` names
/// the first line that differs (what `cargo xtask regenerate-cells --check` checks too).
fn check_bundled(b: &BundledLibrary, committed: &str) -> Result<(), String> {
    let vessel = cgtc_mmg::Vessel::bundled(b.vessel).map_err(|e| e.to_string())?;
    let settings = b.settings().map_err(|e| e.to_string())?;
    let text = CellLibrary::build(&vessel, &settings, BuildOptions::default())
        .map_err(|e| e.to_string())?
        .to_file_text();
    let (mut old, mut new) = (committed.lines(), text.lines());
    let mut line = 0;
    loop {
        line += 1;
        match (old.next(), new.next()) {
            (None, None) => return Ok(()),
            (x, y) if x != y => {
                return Err(format!(
                    "{} is stale or edited: line {line} is `{}`, the generator writes `{}`: run `cargo xtask regenerate-cells`",
                    b.file,
                    x.unwrap_or("<end of file>"),
                    y.unwrap_or("<end of file>"),
                ))
            }
            _ => {}
        }
    }
}

#[test]
fn the_committed_library_is_what_the_generator_writes() {
    // Sequential here; the xtask builds in parallel: the bytes must be the same either way.
    let b = &BUNDLED[0];
    if let Err(msg) = check_bundled(b, b.text) {
        panic!("{msg}");
    }
}

#[test]
fn parallel_and_sequential_builds_are_byte_identical() {
    let b = &BUNDLED[0];
    let v = cgtc_mmg::Vessel::bundled(b.vessel).expect("vessel");
    let mut s = b.settings().expect("settings");
    s.rudder_step_deg = 5.0; // a small library is enough to show determinism
    let build = |parallel| {
        CellLibrary::build(&v, &s, BuildOptions::default().with_parallel(parallel))
            .expect("build")
            .to_file_text()
    };
    let (par, seq, again) = (build(true), build(false), build(true));
    assert_eq!(par, seq);
    assert_eq!(par, again);
}

fn edited(text: &str) -> String {
    // Change one digit of the first stored heading change.
    let key = "heading_change_deg: -89.99";
    assert!(text.contains(key), "test set-up");
    text.replacen(key, "heading_change_deg: -89.98", 1)
}

#[test]
fn an_edited_copy_fails_the_check_and_is_refused_on_load() {
    let b = &BUNDLED[0];
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join(b.file);
    std::fs::write(&path, edited(b.text)).expect("write");
    let copy = std::fs::read_to_string(&path).expect("read");
    let msg = check_bundled(b, &copy).expect_err("stale");
    assert!(
        msg.contains("stale or edited") && msg.contains("regenerate-cells"),
        "{msg}"
    );
    match CellLibrary::load(&path) {
        Err(CellError::Corrupted { .. }) => {}
        other => panic!("expected Corrupted, got {other:?}"),
    }
}

#[test]
fn a_truncated_file_is_a_parse_error() {
    let text = BUNDLED[0].text;
    for cut in [text.len() / 3, text.len() - 10, 100] {
        match CellLibrary::from_file_text(&text[..cut], "cut.ron") {
            Err(e @ CellError::Parse { .. }) => {
                // The parser's error is the source, and the message still ends with it.
                let source = std::error::Error::source(&e)
                    .expect("the ron error")
                    .to_string();
                assert!(e.to_string().starts_with("cut.ron: "), "{e}");
                assert!(e.to_string().ends_with(&source), "{e}");
            }
            other => panic!(
                "expected a parse error, got {:?}",
                other.map(|l| l.vessel().to_string())
            ),
        }
    }
}

#[test]
fn a_library_for_another_vessel_is_refused() {
    let lib = crate::default_lib();
    let other = cgtc_mmg::Vessel::bundled("kvlcc2").expect("vessel");
    let err = lib.check_vessel(&other).expect_err("mismatch");
    let text = err.to_string();
    assert!(
        text.contains("built for paper-usv")
            && text.contains("kvlcc2")
            && text.contains("regenerate-cells"),
        "{text}"
    );
    // The same name with one coefficient changed is another vessel too.
    let mut tweaked = cgtc_mmg::Vessel::bundled("paper-usv").expect("vessel");
    tweaked.rudder.area_m2 *= 1.01;
    assert!(matches!(
        lib.check_vessel(&tweaked),
        Err(CellError::Mismatch { .. })
    ));
    lib.check_vessel(&cgtc_mmg::Vessel::bundled("paper-usv").expect("vessel"))
        .expect("same vessel");
}

/// The RON of a 5°-step library built on a rayon pool of `threads` threads.
fn build_on_threads(threads: usize, parallel: bool) -> String {
    let b = &BUNDLED[0];
    let v = cgtc_mmg::Vessel::bundled(b.vessel).expect("vessel");
    let mut s = b.settings().expect("settings");
    s.rudder_step_deg = 5.0;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(|| {
            CellLibrary::build(&v, &s, BuildOptions::default().with_parallel(parallel))
                .expect("build")
                .to_file_text()
        })
}

#[test]
fn one_thread_and_two_threads_build_the_same_bytes() {
    // The calibration's root finding evaluates a fixed number of points per iteration and the
    // port-side cells are generated while the starboard cut is searched for: neither may make
    // the result depend on the thread count.
    let sequential = build_on_threads(1, false);
    assert_eq!(build_on_threads(1, true), sequential);
    assert_eq!(build_on_threads(2, true), sequential);
}

#[test]
fn deserialising_checks_the_library_as_loading_does() {
    // Plain serde is no way around the checks: the bundled text deserialises to the library
    // `from_file_text` gives, and the same text with one value changed (the checksum now
    // stale) is refused with the checksum's error, as the loader refuses it.
    let b = &BUNDLED[0];
    let loaded = CellLibrary::from_file_text(b.text, "bundled").expect("loads");
    let read: CellLibrary = ron::from_str(b.text).expect("deserialises");
    assert_eq!(read, loaded);
    // The hold time's value as the file writes it, nudged by a tenth of a second.
    let hold = format!("hold_time_s: {:?},", loaded.hold_time_s());
    let nudged = format!("hold_time_s: {:?},", loaded.hold_time_s() + 0.1);
    let edited = b.text.replacen(&hold, &nudged, 1);
    assert_ne!(edited, b.text, "the edit applies");
    let err = ron::from_str::<CellLibrary>(&edited).expect_err("a stale checksum is refused");
    let loader = CellLibrary::from_file_text(&edited, "deserialised library").expect_err("refused");
    assert!(matches!(loader, CellError::Corrupted { .. }), "{loader}");
    assert!(
        err.to_string().contains(&loader.to_string()),
        "{err} / {loader}"
    );
}
