//! `cgtc evaluate`: plans many scenarios in parallel (rayon, results in input order), writes one
//! JSON line per scenario and prints a summary: reached, false-safe (by a re-check of every
//! returned track written here, in closed form, independent of the planner's and the audit's
//! code), COLREGs compliance, planning-time percentiles. `--shard K/N` takes every N-th
//! scenario from the K-th (1-based), so any batch scheduler can spread a large run over machines.
//! rayon is the one new dependency: ordered parallel collection, deterministic lines.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{bail, Context, Result};
use cgtc_cells::CellLibrary;
use cgtc_planner::{Plan, Role, Scenario, Status};
use clap::Args;
use rayon::prelude::*;
use serde_json::{json, Value};

use crate::plan_cmd::{plan_with, PlannerKind};

#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// Scenario files (RON).
    pub scenarios: Vec<PathBuf>,
    /// Every `*.ron` file of this folder (sorted by name), after the files named.
    #[arg(long)]
    pub dir: Option<PathBuf>,
    /// `search` (default), `step` or `grid`.
    #[arg(long, value_enum, default_value_t = PlannerKind::Search)]
    pub planner: PlannerKind,
    /// Write the JSON lines to this file (default: stdout).
    #[arg(long)]
    pub jsonl: Option<PathBuf>,
    /// `K/N`: plan only the scenarios whose index i (0-based) has i mod N = K − 1.
    #[arg(long)]
    pub shard: Option<String>,
    /// Write 0 for the times (for byte-identical lines).
    #[arg(long)]
    pub no_timing: bool,
}

/// The smallest distances of a plan's track to every obstacle circle and every ship, from the
/// steps' own samples, per straight segment in closed form: for a ship the relative position is
/// linear in time on a segment, so the squared distance is a quadratic in t minimised exactly.
fn recheck(plan: &Plan, scenario: &Scenario, own_domain_m: f64) -> Vec<String> {
    let mut bad = Vec::new();
    let pts: Vec<[f64; 5]> = plan
        .steps
        .iter()
        .flat_map(|s| s.track.iter().copied())
        .collect();
    for w in pts.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let (dx, dy) = (b[1] - a[1], b[2] - a[2]);
        for (k, o) in scenario.obstacles.iter().enumerate() {
            let l2 = dx * dx + dy * dy;
            let f = if l2 > 0.0 {
                (((o.x_east_m - a[1]) * dx + (o.y_north_m - a[2]) * dy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = ((a[1] + f * dx - o.x_east_m).powi(2) + (a[2] + f * dy - o.y_north_m).powi(2))
                .sqrt();
            if d < o.radius_m + scenario.settings.clearance_m {
                bad.push(format!("obstacle {k}: {d:.1} m from its centre"));
            }
        }
        for (j, s) in scenario.ships.iter().enumerate() {
            let c = s.course_deg.to_radians();
            let (vx, vy) = (s.speed_mps * c.sin(), s.speed_mps * c.cos());
            let dt = b[0] - a[0];
            let (rx, ry) = (
                a[1] - (s.x_east_m + vx * a[0]),
                a[2] - (s.y_north_m + vy * a[0]),
            );
            let (wx, wy) = if dt > 0.0 {
                (dx / dt - vx, dy / dt - vy)
            } else {
                (0.0, 0.0)
            };
            let w2 = wx * wx + wy * wy;
            let tau = if w2 > 0.0 {
                (-(rx * wx + ry * wy) / w2).clamp(0.0, dt.max(0.0))
            } else {
                0.0
            };
            let d = ((rx + wx * tau).powi(2) + (ry + wy * tau).powi(2)).sqrt();
            if d < own_domain_m + s.domain_radius_m {
                bad.push(format!("ship {j}: {d:.1} m at t = {:.0} s", a[0] + tau));
            }
        }
    }
    bad.sort();
    bad.dedup_by(|a, b| a.split(':').next() == b.split(':').next());
    bad
}

fn percentile(sorted: &[u128], p: f64) -> u128 {
    if sorted.is_empty() {
        return 0;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

pub fn run(args: EvaluateArgs) -> Result<ExitCode> {
    let mut files = args.scenarios.clone();
    if let Some(dir) = &args.dir {
        let mut more: Vec<PathBuf> = std::fs::read_dir(dir)
            .with_context(|| format!("cannot read the folder {}", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "ron"))
            .collect();
        more.sort();
        files.extend(more);
    }
    if files.is_empty() {
        bail!("no scenarios: name files or --dir DIR");
    }
    if let Some(sh) = &args.shard {
        let (k, n) = sh
            .split_once('/')
            .and_then(|(k, n)| Some((k.parse::<usize>().ok()?, n.parse::<usize>().ok()?)))
            .filter(|(k, n)| *n >= 1 && *k >= 1 && k <= n)
            .with_context(|| format!("--shard {sh:?}: must be K/N with 1 ≤ K ≤ N"))?;
        files = files
            .into_iter()
            .enumerate()
            .filter(|(i, _)| i % n == k - 1)
            .map(|(_, f)| f)
            .collect();
    }
    let library = cgtc_cells::default_library()?;
    let done = AtomicUsize::new(0);
    let total = files.len();
    let tty = std::io::stderr().is_terminal();
    let lines: Vec<Value> = files
        .par_iter()
        .map(|f| {
            let line = evaluate_one(f, args.planner, &library, args.no_timing);
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if tty && (n % 10 == 0 || n == total) {
                use std::io::Write as _;
                let _ = write!(std::io::stderr().lock(), "\r  {n}/{total} planned");
            }
            line
        })
        .collect();
    if tty {
        crate::write::err_line("");
    }
    let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
    match &args.jsonl {
        Some(p) => crate::write::write_file(p, &text)?,
        None => {
            for l in &lines {
                outln!("{l}");
            }
        }
    }
    // Summary.
    let count = |f: &dyn Fn(&Value) -> bool| lines.iter().filter(|l| f(l)).count();
    let errors = count(&|l| l["status"] == "error");
    let reached = count(&|l| l["status"] == "reached");
    let false_safe = count(&|l| l["false_safe"] == true);
    let with_duty = count(&|l| l["status"] == "reached" && l["has_duty"] == true);
    let compliant =
        count(&|l| l["status"] == "reached" && l["has_duty"] == true && l["compliant"] == true);
    let mut times: Vec<u128> = lines
        .iter()
        .filter_map(|l| l["plan_us"].as_u64().map(u128::from))
        .collect();
    times.sort_unstable();
    let pct = |a: usize, b: usize| {
        if b == 0 {
            100.0
        } else {
            100.0 * a as f64 / b as f64
        }
    };
    crate::write::err_line(&format!(
        "{total} scenarios: {reached} reached ({:.1} %), {} failed, {errors} bad input; false-safe {false_safe}; COLREGs compliant {compliant}/{with_duty} ({:.1} %) of the reached with a duty; plan time p50 {} µs, p90 {} µs, p99 {} µs, max {} µs",
        pct(reached, total),
        total - reached - errors,
        pct(compliant, with_duty),
        percentile(&times, 0.5),
        percentile(&times, 0.9),
        percentile(&times, 0.99),
        times.last().copied().unwrap_or(0),
    ));
    Ok(if false_safe > 0 {
        ExitCode::from(crate::plan_cmd::EXIT_PLAN_FAILED)
    } else {
        ExitCode::SUCCESS
    })
}

fn evaluate_one(path: &Path, kind: PlannerKind, library: &CellLibrary, no_timing: bool) -> Value {
    let file = path.display().to_string();
    let scenario = match Scenario::load(path) {
        Ok(s) => s,
        Err(e) => return json!({"file": file, "status": "error", "reason": e.to_string()}),
    };
    let plan = match plan_with(kind, scenario.clone(), library.clone(), &file) {
        Ok(p) => p,
        Err(e) => {
            return json!({"file": file, "scenario": scenario.name, "status": "error", "reason": format!("{e:#}")})
        }
    };
    let domain = scenario
        .own_ship
        .domain_radius_m
        .unwrap_or(library.settings.radius_m);
    let reached = plan.status == Status::Reached;
    let bad = if reached {
        recheck(&plan, &scenario, domain)
    } else {
        Vec::new()
    };
    // The audit's judgement on the re-simulated track, for every planner (no steps, no audit,
    // nothing judged).
    let enc = plan.audit.as_ref().map_or(&[][..], |a| &a.encounters[..]);
    let has_duty = enc.iter().any(|e| e.role != Role::None);
    let s = &plan.summary;
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let fin = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
    json!({
        "file": file,
        "scenario": plan.scenario,
        "status": if reached { "reached" } else { "failed" },
        "reason": plan.reason,
        "distance_m": s.distance_m,
        "steering_count": s.steering_count,
        "min_clearance_m": fin(min(&s.min_clearance_per_obstacle_m)),
        "min_ship_distance_m": fin(min(&s.min_distance_per_ship_m)),
        "audit_min_margin_m": plan.audit.as_ref().and_then(|a| a.min_margin_m),
        "has_duty": has_duty,
        "compliant": enc.iter().all(|e| e.compliant),
        "encounters": enc.iter().map(|e| json!({
            "ship": e.ship, "type": e.kind, "role": e.role,
            "first_action_t_s": e.first_action_t_s, "first_action_deg": e.first_action_deg,
            "passed": e.passed, "compliant": e.compliant,
            "violations": e.violations.iter().map(|v| v.to_string()).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "false_safe": !bad.is_empty(),
        "recheck": bad,
        "expansions": plan.search.as_ref().map(|x| x.expansions),
        "plan_us": if no_timing { 0 } else { plan.plan_time_us },
    })
}
