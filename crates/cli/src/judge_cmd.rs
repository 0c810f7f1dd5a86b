//! `cgtc judge SCENARIO TRACK.csv [--json]`: the COLREGs verdicts of a track made by any tool
//! against a scenario's ships, by `cgtc-colregs` alone (no cell library, no planner).
//!
//! The track is a CSV with a header naming its columns: `t_s`, `x_east_m`, `y_north_m` and
//! `heading_deg` are needed, `rudder_deg` is read when present (0 otherwise: the first action
//! then begins where the heading leaves the start heading), any other column (`step`, …) is
//! ignored — so `trajectory.csv` of `cgtc plan --out` is read as it is. Times are absolute (s
//! from the scenario's t = 0) and must not go back (a repeated instant, where two steps of a plan
//! join, is read as one).
//!
//! Two judges of `cgtc-colregs` read the track: the first action and the passing side of each
//! encounter (`evaluate`, plan.json's `encounters`) and the whole passage, duty by duty
//! (`judge_passage`: never on a collision course once near, the new course held until past and
//! clear, …). Exit 0 when both find every encounter compliant, 3 when one does not, 2 on bad
//! input.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use cgtc_planner::{colregs, Scenario, TrackPoint, World};
use clap::Args;

/// Largest track file read (bytes): 64 MiB, about a million samples.
const MAX_TRACK_BYTES: u64 = 64 << 20;

#[derive(Debug, Args)]
pub struct JudgeArgs {
    /// Scenario file (RON): the other ships, their domains, the COLREGs settings.
    pub scenario: PathBuf,
    /// The own ship's track (CSV with a header: t_s, x_east_m, y_north_m, heading_deg, and
    /// optionally rudder_deg).
    pub track: PathBuf,
    /// The own ship's domain radius (m). Default: the scenario's `own_ship.domain_radius_m`,
    /// else the embedded library's circle radius R (600 m), as the planners take it.
    #[arg(long)]
    pub domain_m: Option<f64>,
    /// The own ship's speed at the start (m/s), for the classification at t = 0. Default: the
    /// track's own, over its first segment.
    #[arg(long)]
    pub speed_mps: Option<f64>,
    /// Print the verdicts as JSON (the `encounters` of plan.json) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Exit code for a track that breaks a rule.
pub const EXIT_NOT_COMPLIANT: u8 = 3;

/// Reads a track CSV: the named columns, every value finite, times increasing.
pub fn read_track(path: &Path) -> Result<Vec<TrackPoint>> {
    let text = cgtc_mmg::read_text_file(path, MAX_TRACK_BYTES)
        .map_err(cgtc_mmg::MmgError::from)
        .with_context(|| format!("{}: cannot read the track", path.display()))?;
    parse_track(&text, &path.display().to_string())
}

/// [`read_track`] on text; `origin` names it in errors.
pub fn parse_track(text: &str, origin: &str) -> Result<Vec<TrackPoint>> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        bail!("{origin}: empty track file: a header line (t_s,x_east_m,y_north_m,heading_deg[,rudder_deg]) and samples expected");
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |name: &str| names.iter().position(|n| *n == name);
    let mut need = Vec::new();
    for name in ["t_s", "x_east_m", "y_north_m", "heading_deg"] {
        match col(name) {
            Some(i) => need.push(i),
            None => bail!(
                "{origin}: line 1: no `{name}` column (the header has: {}); a track needs t_s, x_east_m, y_north_m, heading_deg, and may have rudder_deg",
                names.join(", ")
            ),
        }
    }
    let rudder = col("rudder_deg");
    let mut track: Vec<TrackPoint> = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            bail!(
                "{origin}: line {}: {} values, the header names {}",
                i + 1,
                cells.len(),
                names.len()
            );
        }
        let value = |k: usize| -> Result<f64> {
            let v: f64 = cells[k].parse().map_err(|_| {
                anyhow::anyhow!(
                    "{origin}: line {}: column `{}` = {:?} is not a number",
                    i + 1,
                    names[k],
                    cells[k]
                )
            })?;
            if !v.is_finite() {
                bail!(
                    "{origin}: line {}: column `{}` = {v}: must be a finite number",
                    i + 1,
                    names[k]
                );
            }
            Ok(v)
        };
        let p = TrackPoint::new(
            value(need[0])?,
            value(need[1])?,
            value(need[2])?,
            value(need[3])?,
            rudder.map(value).transpose()?.unwrap_or(0.0),
        );
        if let Some(last) = track.last() {
            // A repeated instant (where two steps of a plan join) is allowed; going back is not.
            if p.t_s < last.t_s {
                bail!(
                    "{origin}: line {}: t_s = {} goes back in time (the sample before is at {} s)",
                    i + 1,
                    p.t_s,
                    last.t_s
                );
            }
        }
        track.push(p);
    }
    if track.len() < 2 {
        bail!(
            "{origin}: {} sample(s): a track needs at least two",
            track.len()
        );
    }
    Ok(track)
}

/// The verdicts of `track` against `scenario`'s ships by both judges: the first action and the
/// passing side, and the whole passage.
pub fn judge(
    scenario: &Scenario,
    track: &[TrackPoint],
    domain_m: f64,
    speed_mps: f64,
) -> (Vec<colregs::EncounterReport>, Vec<colregs::PassageReport>) {
    let world = World::new(scenario, domain_m, domain_m);
    let settings = &scenario.settings.colregs;
    (
        colregs::evaluate(&world, track, speed_mps, settings),
        colregs::judge_passage(&world, track, speed_mps, settings),
    )
}

pub fn run(args: JudgeArgs) -> Result<ExitCode> {
    let scenario = Scenario::load(&args.scenario).map_err(cgtc_planner::PlanError::from)?;
    let track = read_track(&args.track)?;
    let domain_m = match args.domain_m.or(scenario.own_ship.domain_radius_m) {
        Some(d) if d.is_finite() && d > 0.0 => d,
        Some(d) => bail!("--domain-m {d}: must be a positive number of metres"),
        None => cgtc_cells::default_library()?.settings().radius_m,
    };
    let speed_mps = match args.speed_mps {
        Some(v) if v.is_finite() && v > 0.0 => v,
        Some(v) => bail!("--speed-mps {v}: must be a positive speed"),
        None => {
            let a = &track[0];
            let b = track.iter().find(|p| p.t_s > a.t_s).unwrap_or(a);
            let v = a.distance_m(b) / (b.t_s - a.t_s);
            if !(v.is_finite() && v > 0.0) {
                bail!(
                    "{}: the first two samples are at the same place, so the start speed is unknown: give --speed-mps",
                    args.track.display()
                );
            }
            v
        }
    };
    let (reports, passage) = judge(&scenario, &track, domain_m, speed_mps);
    let compliant = reports.iter().all(|e| e.compliant) && passage.iter().all(|p| p.compliant);
    if args.json {
        let doc = serde_json::json!({
            "scenario": scenario.name,
            "track": args.track.display().to_string(),
            "own_domain_m": domain_m,
            "own_speed_mps": speed_mps,
            "compliant": compliant,
            "encounters": cgtc_planner::encounters_json(&reports),
            "passage": serde_json::to_value(&passage)?,
        });
        outln!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        outln!(
            "{}: {} samples, {:.0} s; own domain {domain_m} m, start speed {speed_mps:.2} m/s",
            args.track.display(),
            track.len(),
            track[track.len() - 1].t_s - track[0].t_s
        );
        if reports.is_empty() {
            outln!("no ships in the scenario: nothing to judge");
        }
        for e in &reports {
            let name = scenario
                .ships
                .get(e.ship)
                .map(|s| s.name.as_str())
                .filter(|n| !n.is_empty())
                .map_or(format!("ships[{}]", e.ship), |n| format!("`{n}`"));
            outln!(
                "{name}: {:?}, own ship {:?}; closest {:.0} m; passed {}; {}",
                e.kind,
                e.role,
                e.min_distance_m,
                e.passed.map_or("-".to_string(), |p| format!("{p:?}")),
                if e.compliant {
                    "compliant".to_string()
                } else {
                    e.violations
                        .iter()
                        .map(|v| v.to_string())
                        .collect::<Vec<_>>()
                        .join("; ")
                }
            );
        }
        for p in &passage {
            for d in p.duties.iter().filter(|d| !d.held) {
                outln!(
                    "  ships[{}] passage, {:?} (rule {}): {}",
                    p.ship,
                    d.duty,
                    d.rule,
                    d.note
                );
            }
        }
        outln!(
            "{}",
            if compliant {
                "compliant"
            } else {
                "not compliant"
            }
        );
    }
    Ok(if compliant {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_NOT_COMPLIANT)
    })
}
