//! Project chores, in Rust rather than shell scripts: `cargo xtask <task>`.
//!
//! - `regenerate-cells [--check]`: rebuild every committed cell library
//!   (`crates/cells/libraries/*.ron`); with `--check`, fail if a committed file differs from what
//!   the generator writes (a plain test in `cgtc-cells` runs the same check).
//! - `generate-fields`: write the 20 seeded multi-obstacle fields of `scenarios/fields/` (the
//!   Table 2 comparison of the experiments; generated once, before looking at any result).
//! - `experiments [--check]`: write the paper's experiments into `docs/experiments/` with
//!   `cgtc experiments`; with `--check`, fail if the committed copy differs (a test in the `cgtc`
//!   crate runs the same check).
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

/// Writes a committed file through a temporary file beside it and a rename, so an interrupted
/// chore never leaves half a library or half a field behind.
fn write_whole(path: &std::path::Path, text: &str) -> Result<()> {
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
        .with_context(|| format!("cannot write {}", path.display()))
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
                write_whole(&path, &text)?;
                eprintln!("{}: regenerated", b.file);
            }
        }
    }
    Ok(())
}

/// SplitMix64: a tiny, fully specified generator, so the fields do not depend on a crate's
/// version.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Seed of the fields; fixed before any was planned.
const FIELDS_SEED: u64 = 20_261_211;
/// Grid spacing R of the default library (m).
const SPACING_M: f64 = 600.0;

fn generate_fields() -> Result<()> {
    let dir = root().join("scenarios/fields");
    std::fs::create_dir_all(&dir)?;
    let mut rng = SplitMix(FIELDS_SEED);
    for k in 1..=20 {
        // Destination on a grid node 25–40 spacings away at a bearing of 15°–75°; start heading
        // 45° (a heading both planners can start on).
        let dist = rng.range(25.0, 40.0);
        let bearing = rng.range(15.0, 75.0).to_radians();
        let (gi, gj) = (
            (dist * bearing.sin()).round(),
            (dist * bearing.cos()).round(),
        );
        let (dx, dy) = (gi * SPACING_M, gj * SPACING_M);
        let n = 4 + (rng.next() * 5.0) as usize; // 4–8 obstacles
        let mut obstacles = Vec::new();
        let mut tries = 0;
        while obstacles.len() < n && tries < 1000 {
            tries += 1;
            let along = rng.range(0.12, 0.88);
            let across = rng.range(-0.12, 0.12);
            let r = rng.range(300.0, 1200.0);
            let len = (dx * dx + dy * dy).sqrt();
            let (ux, uy) = (dx / len, dy / len);
            let x = along * dx + across * len * uy;
            let y = along * dy - across * len * ux;
            // Keep the start and the destination well outside (radius + 2 spacings).
            let clear = |px: f64, py: f64| {
                ((x - px).powi(2) + (y - py).powi(2)).sqrt() > r + 2.0 * SPACING_M
            };
            if clear(0.0, 0.0) && clear(dx, dy) {
                obstacles.push((x, y, r));
            }
        }
        let mut text = format!(
            "// generated by `cargo xtask generate-fields` (seed {FIELDS_SEED}), do not edit\n// Field {k:02}: {n} obstacles, destination {dist:.1} spacings away at bearing {:.1}°.\nScenario(\n    name: \"field-{k:02}\",\n    description: \"Seeded multi-obstacle field {k:02} for the grid vs circle grid comparison\",\n    own_ship: OwnShip(vessel: \"paper-usv\", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 45.0, domain_radius_m: Some(600.0)),\n    destination: Destination(x_east_m: {dx:.1}, y_north_m: {dy:.1}, arrival_tolerance_m: 300.0),\n    obstacles: [\n",
            bearing.to_degrees()
        );
        for (i, (x, y, r)) in obstacles.iter().enumerate() {
            text.push_str(&format!(
                "        Obstacle(name: \"o{i}\", x_east_m: {x:.1}, y_north_m: {y:.1}, radius_m: {r:.1}),\n"
            ));
        }
        text.push_str("    ],\n)\n");
        write_whole(&dir.join(format!("field-{k:02}.ron")), &text)?;
    }
    eprintln!("wrote 20 fields to {}", dir.display());
    Ok(())
}

fn experiments(check: bool) -> Result<()> {
    let target = root().join("docs/experiments");
    let tmp = std::env::temp_dir().join(format!("cgtc-experiments-{}", std::process::id()));
    let out = if check { tmp.clone() } else { target.clone() };
    let out_s = out.display().to_string();
    cargo(
        &[
            "run",
            "--quiet",
            "--release",
            "-p",
            "cgtc",
            "--",
            "experiments",
            "--out",
            &out_s,
        ],
        &[],
    )?;
    if check {
        let mut files = vec![PathBuf::from("report.md"), PathBuf::from("results.json")];
        for e in std::fs::read_dir(tmp.join("figures"))? {
            files.push(PathBuf::from("figures").join(e?.file_name()));
        }
        for f in files {
            let fresh = std::fs::read_to_string(tmp.join(&f))?;
            let committed = std::fs::read_to_string(target.join(&f)).unwrap_or_default();
            if fresh != committed {
                bail!(
                    "docs/experiments/{} is stale: run `cargo xtask experiments`",
                    f.display()
                );
            }
        }
        let _ = std::fs::remove_dir_all(&tmp);
        eprintln!("docs/experiments: up to date");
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
    experiments(true)?;
    cargo(&["test", "--workspace"], &[("INSTA_UPDATE", "no")])
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    match args.first().map(String::as_str) {
        Some("regenerate-cells") => regenerate_cells(flag("--check")),
        Some("generate-fields") => generate_fields(),
        Some("experiments") => experiments(flag("--check")),
        Some("ci") => ci(),
        other => {
            bail!("unknown task {other:?}; tasks: regenerate-cells [--check], experiments [--check], generate-fields, ci")
        }
    }
}
