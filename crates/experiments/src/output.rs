//! [`Outputs`]: the rendered experiments (`report.md`, `results.json`, `figures/`), the files they
//! make, and [`write_outputs`], which writes them whole or not at all.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::{ExperimentError, Result};

/// Everything the experiments produce.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Outputs {
    /// `results.json`.
    pub results: Value,
    /// `report.md`.
    pub report: String,
    /// `figures/<name>`: (name, SVG text).
    pub figures: Vec<(String, String)>,
}

impl Outputs {
    /// Outputs from their three parts (for rendering or testing outputs made another way;
    /// [`crate::Section5::outputs`] makes the experiments' own).
    pub fn new(report: String, results: Value, figures: Vec<(String, String)>) -> Outputs {
        Outputs {
            results,
            report,
            figures,
        }
    }

    /// Every file, as (path relative to the output folder, text): `report.md`, `results.json`
    /// (pretty-printed, with a final newline) and `figures/<name>`. The one definition of the
    /// folder's layout, for [`write_outputs`] and for anyone comparing or writing it another way.
    pub fn files(&self) -> Result<Vec<(PathBuf, String)>> {
        let mut files = vec![
            (PathBuf::from("report.md"), self.report.clone()),
            (
                PathBuf::from("results.json"),
                serde_json::to_string_pretty(&self.results)? + "\n",
            ),
        ];
        for (name, svg) in &self.figures {
            files.push((Path::new("figures").join(name), svg.clone()));
        }
        Ok(files)
    }
}

/// Writes the outputs into `dir` (report.md, results.json, figures/), creating the folders.
/// Each file goes through a temporary file beside it and a rename, so a failed run leaves the
/// previous file whole.
pub fn write_outputs(o: &Outputs, dir: &Path) -> Result<()> {
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures).map_err(|source| ExperimentError::Write {
        path: figures.display().to_string(),
        what: "cannot create the folder",
        source,
    })?;
    for (name, text) in o.files()? {
        write_whole(&dir.join(name), &text)?;
    }
    Ok(())
}

/// `text` into `path` through `.<name>.tmp-<pid>` beside it and a rename.
fn write_whole(path: &Path, text: &str) -> Result<()> {
    let err = |what: &'static str, source: std::io::Error| ExperimentError::Write {
        path: path.display().to_string(),
        what,
        source,
    };
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(text.as_bytes()).and_then(|()| f.sync_all()))
        .map_err(|e| err("cannot write a temporary file beside it", e))
        .and_then(|()| {
            std::fs::rename(&tmp, path).map_err(|e| err("cannot rename it into place", e))
        });
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}
