//! `Outputs::files` and `write_outputs`: the folder's layout, and a write that cannot happen.

use cgtc_experiments::{write_outputs, ExperimentError, Outputs};

fn outputs() -> Outputs {
    Outputs::new(
        "# report\n".into(),
        serde_json::json!({"b": 1, "a": [1.5]}),
        vec![("one.svg".into(), "<svg/>".into())],
    )
}

fn check(dir: &std::path::Path, file: &str, expected: &str) {
    let text = std::fs::read_to_string(dir.join(file)).expect("written");
    assert_eq!(text, expected, "{file}");
}

#[test]
fn the_outputs_are_written_in_their_layout() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("nested/out");
    write_outputs(&outputs(), &out).expect("written");
    check(&out, "report.md", "# report\n");
    check(
        &out,
        "results.json",
        "{\n  \"a\": [\n    1.5\n  ],\n  \"b\": 1\n}\n",
    );
    check(&out, "figures/one.svg", "<svg/>");
    let names: Vec<String> = std::fs::read_dir(&out)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 3, "no temporary file left: {names:?}");
}

#[test]
fn a_folder_that_cannot_be_made_is_an_error_naming_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("a-file");
    std::fs::write(&file, "").expect("file");
    let e = write_outputs(&outputs(), &file).expect_err("not a folder");
    assert!(matches!(e, ExperimentError::Write { .. }), "{e}");
    assert!(e.to_string().contains("a-file"), "{e}");
    // The operating system's error is kept as the source, and the message still says it.
    let source = std::error::Error::source(&e)
        .expect("the io error")
        .to_string();
    assert!(e.to_string().contains(&source), "{e}");
}
