//! `cgtc experiments`: the paper's Section 5 reproduced (the `cgtc-experiments` library) into a
//! folder: `report.md`, `results.json` and the SVG figures. Everything is deterministic (no
//! timings), so the committed copy in `docs/experiments/` can be checked for staleness.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use cgtc_experiments::Outputs;
use clap::Args;

#[derive(Debug, Args)]
pub struct ExperimentsArgs {
    /// Output folder.
    #[arg(long, default_value = "cgtc-experiments")]
    pub out: PathBuf,
    /// Print results.json to stdout as well (the folder is written all the same).
    #[arg(long)]
    pub json: bool,
}

/// Writes the outputs into `dir` through [`crate::write`] (each file whole or not at all; a
/// failure exits 4), in the layout of [`Outputs::files`].
pub fn write_outputs(o: &Outputs, dir: &Path) -> Result<()> {
    crate::write::create_dir(&dir.join("figures"))?;
    for (name, text) in o.files()? {
        crate::write::write_file(&dir.join(name), text)?;
    }
    Ok(())
}

pub fn run(args: ExperimentsArgs) -> Result<ExitCode> {
    let lib = cgtc_cells::default_library()?;
    let o = cgtc_experiments::run_all(&lib)?;
    write_outputs(&o, &args.out)?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&o.results)?);
    } else {
        outln!(
            "wrote {}/report.md, {}/results.json and {} figures in {}/figures",
            args.out.display(),
            args.out.display(),
            o.figures.len(),
            args.out.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}
