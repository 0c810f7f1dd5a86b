//! Project chores, in Rust rather than shell scripts: `cargo xtask <task>`.
//!
//! - `regenerate-cells [--check]`: rebuild every committed cell library
//!   (`crates/cells/libraries/*.ron`); with `--check`, fail if a committed file differs from what
//!   the generator writes (a plain test in `cgtc-cells` runs the same check).
//! - `ci`: format check, clippy with warnings as errors, the library check, and the tests with
//!   insta in check mode.

use std::path::PathBuf;
use std::process::Command;

use anyhow::{bail, Context, Result};
use cgtc_cells::{first_difference, regenerate_bundled_text, BuildOptions, BUNDLED};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(PathBuf::from)
        .unwrap_or_default()
}

fn cargo(args: &[&str], envs: &[(&str, &str)]) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("== cargo {}", args.join(" "));
    let status = Command::new(cargo)
        .args(args)
        .envs(envs.iter().copied())
        .status()
        .with_context(|| format!("cannot run cargo {}", args.join(" ")))?;
    if !status.success() {
        bail!("cargo {} failed ({status})", args.join(" "));
    }
    Ok(())
}

fn regenerate_cells(check: bool) -> Result<()> {
    let options = BuildOptions {
        parallel: true,
        progress: true,
    };
    for b in BUNDLED {
        let path = root().join("crates/cells/libraries").join(b.file);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        let text = regenerate_bundled_text(b, options)?;
        match first_difference(&committed, &text) {
            None => eprintln!("{}: up to date", b.file),
            Some((line, old, new)) if check => bail!(
                "{} is stale or edited: line {line} is `{old}`, the generator writes `{new}`: run `cargo xtask regenerate-cells`",
                path.display()
            ),
            Some(_) => {
                std::fs::write(&path, text)
                    .with_context(|| format!("cannot write {}", path.display()))?;
                eprintln!("{}: regenerated", b.file);
            }
        }
    }
    Ok(())
}

fn ci() -> Result<()> {
    cargo(&["fmt", "--all", "--", "--check"], &[])?;
    cargo(
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ],
        &[],
    )?;
    regenerate_cells(true)?;
    cargo(&["test", "--workspace"], &[("INSTA_UPDATE", "no")])
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    match args.first().map(String::as_str) {
        Some("regenerate-cells") => regenerate_cells(flag("--check")),
        Some("ci") => ci(),
        other => bail!("unknown task {other:?}; tasks: regenerate-cells [--check], ci"),
    }
}
