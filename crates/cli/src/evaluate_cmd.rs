//! `cgtc evaluate`: plans many scenarios in parallel (rayon, results in input order), writes one
//! JSON line per scenario and prints a summary: reached, false-safe (by a re-check of every
//! returned track written here, in closed form, independent of the planner's and the audit's
//! code), COLREGs compliance, planning-time percentiles. `--shard K/N` takes every N-th
//! scenario from the K-th (1-based), so any batch scheduler can spread a large run over machines.
//! rayon is the one new dependency: ordered parallel collection, deterministic lines.
//!
//! Static fields (no ships) are also measured against the independent lower bound of
//! `cgtc_planner::bounds` (to the plan's own end point, which lies within the arrival tolerance,
//! not on the destination) and priced with the grid baseline's cost (distance plus the turn
//! penalty per steering action); `--compare A.jsonl B.jsonl` sets two batches' costs side by side.

use std::collections::HashMap;
use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use anyhow::{bail, Context, Result};
use cgtc_cells::{CellLibrary, Pose};
use cgtc_mmg::frame::{bearing_rad, rad_to_deg, wrap_180_deg};
use cgtc_planner::bounds::{full_rudder_turn_radius_m, lower_bound};
use cgtc_planner::{Plan, Role, Scenario, Status, TrackPoint, World};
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
    /// Let the search change the engine order in every scenario (`cgtc plan --speeds`), with
    /// the embedded engine-order library.
    #[arg(long)]
    pub speeds: bool,
    /// Compare two earlier outputs (`--jsonl` files) field by field instead of planning: the
    /// share of fields both reached where cost(A) ≤ cost(B), and the largest cost(A)/cost(B).
    #[arg(long, num_args = 2, value_names = ["A", "B"], conflicts_with_all = ["scenarios", "dir", "shard"])]
    pub compare: Option<Vec<PathBuf>>,
    /// Run the closed loop (`cgtc simulate`) instead of planning once: one JSON line per run
    /// (docs/closed-loop.md).
    #[arg(long)]
    pub simulate: bool,
    /// With --simulate: give every ship one unannounced alteration (20–90°, seeded by this).
    #[arg(long, requires = "simulate")]
    pub surprise: Option<u64>,
    /// With --simulate: every ship rule-following (`behaviour: Colregs`).
    #[arg(long, requires = "simulate", conflicts_with = "surprise")]
    pub colregs: bool,
    /// With --simulate: every ship plans for itself (`behaviour: Planner`), bound beyond the own
    /// ship's track on its course.
    #[arg(long, requires = "simulate", conflicts_with_all = ["surprise", "colregs"])]
    pub planners: bool,
    /// With --simulate: runs per scenario, sensing seeds 0..N (default 1).
    #[arg(long, requires = "simulate", default_value_t = 1)]
    pub seeds: u64,
    /// With --simulate: plan once and never replan (for comparison).
    #[arg(long, requires = "simulate")]
    pub once: bool,
    /// With --simulate: a uniform current of this speed (m/s), setting toward a direction
    /// drawn per scenario and seed, known to the planner unless --current-unknown.
    #[arg(long, requires = "simulate", value_name = "MPS")]
    pub current: Option<f64>,
    /// With --current: the planner is not told the current; the loop estimates it from the own
    /// ship's fixes.
    #[arg(long, requires = "current")]
    pub current_unknown: bool,
    /// With --simulate: the own ship's position fixes with Gaussian errors of this standard
    /// deviation per coordinate (m).
    #[arg(long, requires = "simulate", value_name = "M")]
    pub own_noise: Option<f64>,
}

/// The closeness target for fields whose start heading is within
/// [`NEAR_BEARING_DEG`] of the destination's bearing: length at most this × the lower bound.
pub const NEAR_RATIO: f64 = 1.15;
/// The closeness target for every field.
pub const ALL_RATIO: f64 = 1.3;
/// A start heading within this of the destination's bearing (deg) needs no turn round first.
pub const NEAR_BEARING_DEG: f64 = 90.0;

/// The smallest distances of a plan's track to every obstacle circle and every ship, from the
/// steps' own samples, per straight segment in closed form: for a ship the relative position is
/// linear in time on a segment, so the squared distance is a quadratic in t minimised exactly.
fn recheck(plan: &Plan, scenario: &Scenario, own_domain_m: f64) -> Vec<String> {
    let mut bad = Vec::new();
    let pts: Vec<TrackPoint> = plan
        .steps
        .iter()
        .flat_map(|s| s.track.iter().copied())
        .collect();
    for w in pts.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let (dx, dy) = (b.x_east_m - a.x_east_m, b.y_north_m - a.y_north_m);
        for (k, o) in scenario.obstacles.iter().enumerate() {
            let l2 = dx * dx + dy * dy;
            let f = if l2 > 0.0 {
                (((o.x_east_m - a.x_east_m) * dx + (o.y_north_m - a.y_north_m) * dy) / l2)
                    .clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = ((a.x_east_m + f * dx - o.x_east_m).powi(2)
                + (a.y_north_m + f * dy - o.y_north_m).powi(2))
            .sqrt();
            if d < o.radius_m + scenario.settings.clearance_m {
                bad.push(format!("obstacle {k}: {d:.1} m from its centre"));
            }
        }
        for (j, s) in scenario.ships.iter().enumerate() {
            let c = s.course_deg.to_radians();
            let (vx, vy) = (s.speed_mps * c.sin(), s.speed_mps * c.cos());
            let dt = b.t_s - a.t_s;
            let (rx, ry) = (
                a.x_east_m - (s.x_east_m + vx * a.t_s),
                a.y_north_m - (s.y_north_m + vy * a.t_s),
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
                bad.push(format!("ship {j}: {d:.1} m at t = {:.0} s", a.t_s + tau));
            }
        }
    }
    bad.extend(recheck_polygons(&pts, scenario));
    bad.sort();
    bad.dedup_by(|a, b| a.split(':').next() == b.split(':').next());
    bad
}

/// The plan's samples against every polygon by brute force, written here apart from
/// `cgtc-world`'s edge grid: the first sample outside every polygon (a ray cast over all edges),
/// no segment meeting an edge (orientation tests), and every segment at least the clearance from
/// every edge (the least of the four end-to-segment distances of two disjoint segments).
fn recheck_polygons(pts: &[TrackPoint], scenario: &Scenario) -> Vec<String> {
    let mut bad = Vec::new();
    let clearance = scenario.settings.clearance_m;
    let orient = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        let v = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let point_seg = |p: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let l2 = dx * dx + dy * dy;
        let f = if l2 > 0.0 {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (a.0 + f * dx - p.0).hypot(a.1 + f * dy - p.1)
    };
    for (k, pg) in scenario.polygons.iter().enumerate() {
        let rings: Vec<&Vec<(f64, f64)>> = std::iter::once(&pg.points).chain(&pg.holes).collect();
        if let Some(first) = pts.first() {
            let p = (first.x_east_m, first.y_north_m);
            let mut odd = false;
            for ring in &rings {
                for i in 0..ring.len() {
                    let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                    if (a.1 > p.1) != (b.1 > p.1)
                        && a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1) > p.0
                    {
                        odd = !odd;
                    }
                }
            }
            if odd {
                bad.push(format!("polygon {k}: the track starts inside it"));
            }
        }
        for w in pts.windows(2) {
            let (a, b) = (
                (w[0].x_east_m, w[0].y_north_m),
                (w[1].x_east_m, w[1].y_north_m),
            );
            for ring in &rings {
                for i in 0..ring.len() {
                    let (c, d) = (ring[i], ring[(i + 1) % ring.len()]);
                    let meets = orient(a, b, c) * orient(a, b, d) <= 0
                        && orient(c, d, a) * orient(c, d, b) <= 0
                        && (orient(a, b, c) != 0
                            || orient(a, b, d) != 0
                            || (a.0.max(b.0) >= c.0.min(d.0)
                                && c.0.max(d.0) >= a.0.min(b.0)
                                && a.1.max(b.1) >= c.1.min(d.1)
                                && c.1.max(d.1) >= a.1.min(b.1)));
                    let dist = if meets {
                        0.0
                    } else {
                        point_seg(a, c, d)
                            .min(point_seg(b, c, d))
                            .min(point_seg(c, a, b))
                            .min(point_seg(d, a, b))
                    };
                    if dist < clearance || meets {
                        bad.push(format!(
                            "polygon {k}: {dist:.1} m from its edge {i} at t = {:.0} s",
                            w[0].t_s
                        ));
                    }
                }
            }
        }
    }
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
    if let Some(pair) = &args.compare {
        return compare(pair);
    }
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
    if args.simulate {
        return crate::evaluate_sim::run(crate::evaluate_sim::Batch {
            files,
            seeds: args.seeds.max(1),
            surprise: args.surprise,
            colregs: args.colregs,
            planners: args.planners,
            once: args.once,
            current: args.current,
            current_unknown: args.current_unknown,
            own_noise_m: args.own_noise,
            no_timing: args.no_timing,
            jsonl: args.jsonl.clone(),
        });
    }
    let library = Arc::new(cgtc_cells::default_library()?);
    let turn_radius_m = full_rudder_turn_radius_m(&library)?;
    let libraries = Libraries {
        default: (library, turn_radius_m),
        named: Mutex::new(HashMap::new()),
        all_speeds: args.speeds,
    };
    let done = AtomicUsize::new(0);
    let total = files.len();
    let tty = std::io::stderr().is_terminal();
    let lines: Vec<Value> = files
        .par_iter()
        .map(|f| {
            let line = evaluate_one(f, args.planner, &libraries, args.no_timing);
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
    let unavoidable = count(&|l| l["unavoidable"] == true);
    let with_duty = count(&|l| l["status"] == "reached" && l["has_duty"] == true);
    let compliant =
        count(&|l| l["status"] == "reached" && l["has_duty"] == true && l["compliant"] == true);
    let passage_ok = count(&|l| {
        l["status"] == "reached" && l["has_duty"] == true && l["passage_compliant"] == true
    });
    let mut times: Vec<u128> = lines
        .iter()
        .filter_map(|l| l["plan_us"].as_u64().map(u128::from))
        .collect();
    times.sort_unstable();
    crate::write::err_line(&format!(
        "{total} scenarios: {reached} reached ({:.1} %), {} failed ({unavoidable} of them shown unavoidable: {reached} of {} reached, {:.1} %), {errors} bad input; false-safe {false_safe}; COLREGs compliant {compliant}/{with_duty} ({:.1} %) of the reached with a duty; plan time p50 {} µs, p90 {} µs, p99 {} µs, max {} µs",
        pct(reached, total),
        total - reached - errors,
        total - errors - unavoidable,
        pct(reached, total - errors - unavoidable),
        pct(compliant, with_duty),
        percentile(&times, 0.5),
        percentile(&times, 0.9),
        percentile(&times, 0.99),
        times.last().copied().unwrap_or(0),
    ));
    if with_duty > 0 {
        let mut by_duty: std::collections::BTreeMap<String, usize> = Default::default();
        for l in lines.iter().filter(|l| l["status"] == "reached") {
            for d in l["passage_failed_duties"].as_array().into_iter().flatten() {
                if let Some(d) = d.as_str() {
                    *by_duty.entry(d.to_string()).or_default() += 1;
                }
            }
        }
        let at_start = count(&|l| {
            l["status"] == "reached"
                && l["has_duty"] == true
                && l["passage_compliant"] == false
                && l["collision_course_at_start"] == true
        });
        crate::write::err_line(&format!(
            "whole passage (cgtc_colregs::judge_passage, planned track): compliant {passage_ok}/{with_duty} ({:.1} %); {at_start} of the others on a collision course at the start, which no plan can mend ({:.1} % of the rest compliant); plans failing each duty: {}",
            pct(passage_ok, with_duty),
            pct(passage_ok, with_duty - at_start),
            by_duty
                .iter()
                .map(|(d, n)| format!("{d} {n}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if let Some(line) = ratio_summary(&lines, turn_radius_m) {
        crate::write::err_line(&line);
    }
    // Every line is written first; then the worst outcome decides the code: a false-safe plan
    // (3) over a scenario that was bad input (2).
    Ok(if false_safe > 0 {
        ExitCode::from(crate::plan_cmd::EXIT_PLAN_FAILED)
    } else if errors > 0 {
        ExitCode::from(crate::EXIT_BAD_INPUT)
    } else {
        ExitCode::SUCCESS
    })
}

/// The lower-bound figures of a reached plan in a field with no ships: the bound to the plan's
/// end point (the last track sample) and to the destination, the length ratio, how far the start
/// heading is off the destination's bearing, and the baseline's cost. Nulls where a figure does
/// not exist (a start inside a grown disc, a failed plan).
fn static_figures(
    plan: &Plan,
    scenario: &Scenario,
    library: &CellLibrary,
    domain_m: f64,
    turn_radius_m: f64,
) -> Value {
    let r_m = library.settings().radius_m;
    let world = World::new(scenario, domain_m, r_m);
    let own = &scenario.own_ship;
    let start = Pose::new(own.x_east_m, own.y_north_m, own.heading_deg);
    let dest = world.destination();
    let bearing_deg = rad_to_deg(bearing_rad(&start.point(), &dest));
    let off_deg = wrap_180_deg(own.heading_deg - bearing_deg).abs();
    let to_dest = lower_bound(
        &world,
        &start.point(),
        start.heading_deg,
        &dest,
        turn_radius_m,
    );
    let end = plan
        .steps
        .last()
        .and_then(|s| s.track.last())
        .map(|p| p.point());
    let reached = plan.status == Status::Reached;
    let to_end = end
        .filter(|_| reached)
        .and_then(|e| lower_bound(&world, &start.point(), start.heading_deg, &e, turn_radius_m));
    let s = &plan.summary;
    let cost = s.distance_m + scenario.settings.turn_penalty_ratio * r_m * s.steering_count as f64;
    json!({
        "lower_bound_m": to_end.map(|b| b.bound_m),
        "lower_bound_visibility_m": to_end.map(|b| b.visibility_m),
        "lower_bound_curvature_m": to_end.map(|b| b.curvature_m),
        "lower_bound_destination_m": to_dest.map(|b| b.bound_m),
        "length_ratio": to_end.filter(|b| b.bound_m > 0.0).map(|b| s.distance_m / b.bound_m),
        "start_off_bearing_deg": off_deg,
        "cost": reached.then_some(cost),
    })
}

/// Share `a` of `b` in per cent (100 for nothing to count).
fn pct(a: usize, b: usize) -> f64 {
    if b == 0 {
        100.0
    } else {
        100.0 * a as f64 / b as f64
    }
}

/// The summary line of the length ratios, or `None` when no line has one.
fn ratio_summary(lines: &[Value], turn_radius_m: f64) -> Option<String> {
    let rated: Vec<(f64, f64, &str)> = lines
        .iter()
        .filter_map(|l| {
            Some((
                l["length_ratio"].as_f64()?,
                l["start_off_bearing_deg"].as_f64()?,
                l["file"].as_str().unwrap_or(""),
            ))
        })
        .collect();
    let &(worst, _, worst_file) = rated.iter().max_by(|a, b| a.0.total_cmp(&b.0))?;
    let near: Vec<f64> = rated
        .iter()
        .filter(|(_, off, _)| *off <= NEAR_BEARING_DEG)
        .map(|(r, _, _)| *r)
        .collect();
    let near_ok = near.iter().filter(|r| **r <= NEAR_RATIO).count();
    let all_ok = rated.iter().filter(|(r, _, _)| *r <= ALL_RATIO).count();
    Some(format!(
        "lower bound (turn radius {turn_radius_m:.1} m): {} reached fields with no ships; start within {NEAR_BEARING_DEG}° of the bearing: {near_ok}/{} ({:.1} %) at most {NEAR_RATIO} × LB; all: {all_ok}/{} ({:.1} %) at most {ALL_RATIO} × LB; max ratio {worst:.4} ({worst_file})",
        rated.len(),
        near.len(),
        pct(near_ok, near.len()),
        rated.len(),
        pct(all_ok, rated.len()),
    ))
}

/// Largest evaluate output `--compare` reads (bytes): a line is about 1 kB, so a million
/// scenarios with room.
const MAX_JSONL_BYTES: u64 = 1 << 30;

/// Reads an evaluate output: one JSON object per line, keyed by `file`.
fn read_lines(path: &Path) -> Result<Vec<Value>> {
    let text = cgtc_mmg::read_text_file(path, MAX_JSONL_BYTES)
        .with_context(|| format!("cannot read {}", path.display()))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let v: Value = serde_json::from_str(l).with_context(|| {
                format!(
                    "{} line {}: not a JSON line of `cgtc evaluate`",
                    path.display(),
                    i + 1
                )
            })?;
            if v["file"].as_str().is_none() {
                bail!(
                    "{} line {}: no `file` key: not a line of `cgtc evaluate`",
                    path.display(),
                    i + 1
                );
            }
            Ok(v)
        })
        .collect()
}

/// `cgtc evaluate --compare A B`: one JSON line per field both reached with a cost (in A's
/// order), then a summary: the share where cost(A) ≤ cost(B) and the largest cost(A)/cost(B).
fn compare(pair: &[PathBuf]) -> Result<ExitCode> {
    let [a_path, b_path] = pair else {
        bail!("--compare takes two files, A and B");
    };
    let (a, b) = (read_lines(a_path)?, read_lines(b_path)?);
    let b_by_file: std::collections::HashMap<&str, &Value> = b
        .iter()
        .filter_map(|l| Some((l["file"].as_str()?, l)))
        .collect();
    let mut rows = Vec::new();
    for la in &a {
        let Some(file) = la["file"].as_str() else {
            continue;
        };
        let Some(lb) = b_by_file.get(file) else {
            continue;
        };
        let both = la["status"] == "reached" && lb["status"] == "reached";
        if let (true, Some(ca), Some(cb)) = (both, la["cost"].as_f64(), lb["cost"].as_f64()) {
            rows.push((file, ca, cb));
        }
    }
    for (file, ca, cb) in &rows {
        outln!(
            "{}",
            json!({"file": file, "cost_a": ca, "cost_b": cb, "cost_ratio": ca / cb})
        );
    }
    let not_above = rows.iter().filter(|(_, ca, cb)| ca <= cb).count();
    let worst = rows
        .iter()
        .map(|(f, ca, cb)| (ca / cb, *f))
        .max_by(|x, y| x.0.total_cmp(&y.0));
    let reached = |v: &[Value]| v.iter().filter(|l| l["status"] == "reached").count();
    crate::write::err_line(&format!(
        "{} fields both reached with a cost (A {} reached of {}, B {} of {}): cost(A) ≤ cost(B) on {not_above} ({:.1} %); max cost(A)/cost(B) {}",
        rows.len(),
        reached(&a),
        a.len(),
        reached(&b),
        b.len(),
        pct(not_above, rows.len()),
        worst.map_or("n/a".to_string(), |(r, f)| format!("{r:.4} ({f})")),
    ));
    Ok(ExitCode::SUCCESS)
}

/// A library and its full-rudder turning radius (m).
type Measured = (Arc<CellLibrary>, f64);

/// The libraries of one run with their full-rudder turning radii: the embedded default, and
/// each library a scenario names (`settings.library`), loaded and measured once per path
/// whatever number of scenarios name it.
struct Libraries {
    default: Measured,
    named: Mutex<HashMap<String, Result<Measured, String>>>,
    /// `--speeds`: every scenario may change the engine order.
    all_speeds: bool,
}

impl Libraries {
    /// The library for `named` (the default when `None`) and its turning radius; the error
    /// text of a library that cannot be read or measured.
    fn get(&self, named: Option<&str>) -> Result<Measured, String> {
        let Some(path) = named else {
            return Ok(self.default.clone());
        };
        // A poisoned lock only means another scenario's thread panicked; the map is intact.
        let mut named = self.named.lock().unwrap_or_else(|e| e.into_inner());
        named
            .entry(path.to_string())
            .or_insert_with(|| {
                CellLibrary::load(Path::new(path))
                    .map_err(anyhow::Error::from)
                    .and_then(|l| {
                        let r = full_rudder_turn_radius_m(&l)?;
                        Ok((Arc::new(l), r))
                    })
                    .map_err(|e| format!("{e:#}"))
            })
            .clone()
    }
}

/// FNV-1a (64 bit) of a plan's rudder orders and track samples, bit for bit: two runs planned the
/// same when their digests are equal (a cheap check of determinism across builds and machines).
fn track_digest(plan: &Plan) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |v: f64| {
        for b in v.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for s in &plan.steps {
        eat(s.rudder_deg);
        for p in &s.track {
            for v in [p.t_s, p.x_east_m, p.y_north_m, p.heading_deg, p.rudder_deg] {
                eat(v);
            }
        }
    }
    format!("{h:016x}")
}

fn evaluate_one(path: &Path, kind: PlannerKind, libraries: &Libraries, no_timing: bool) -> Value {
    let file = path.display().to_string();
    let mut scenario = match Scenario::load(path) {
        Ok(s) => s,
        Err(e) => return json!({"file": file, "status": "error", "reason": e.to_string()}),
    };
    if libraries.all_speeds {
        scenario.settings.search.engine_orders = true;
    }
    // A scenario that names its own library (`settings.library`) is planned with it, as
    // `cgtc plan` plans it; its lower bound uses that library's turning radius.
    let (library, turn_radius_m) = match libraries.get(scenario.settings.library.as_deref()) {
        Ok(l) => l,
        Err(e) => {
            return json!({"file": file, "scenario": scenario.name, "status": "error", "reason": format!("settings.library: {e}")})
        }
    };
    let library = &library;
    let plan = match plan_with(kind, scenario.clone(), library, &file) {
        Ok(p) => p,
        Err(e) => {
            return json!({"file": file, "scenario": scenario.name, "status": "error", "reason": format!("{e:#}")})
        }
    };
    let domain = scenario
        .own_ship
        .domain_radius_m
        .unwrap_or(library.settings().radius_m);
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
    // The whole passage, judged on the planned track (the audit keeps its own track to itself).
    let passage = if reached {
        let track: Vec<TrackPoint> = plan
            .steps
            .iter()
            .flat_map(|s| s.track.iter().copied())
            .collect();
        let world = World::new(&scenario, domain, library.settings().radius_m);
        cgtc_planner::colregs::judge_passage(
            &world,
            &track,
            library.speed_mps(),
            &scenario.settings.colregs,
        )
    } else {
        Vec::new()
    };
    let s = &plan.summary;
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let fin = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
    let mut line = json!({
        "file": file,
        "scenario": plan.scenario,
        "status": if reached { "reached" } else { "failed" },
        "reason": plan.reason,
        // A failure no plan could have avoided (cgtc_world::bounds::reach).
        "unavoidable": matches!(plan.failure(), Some(cgtc_planner::FailureReason::Unavoidable { .. })),
        "distance_m": s.distance_m,
        "steering_count": s.steering_count,
        "min_clearance_m": fin(min(&s.min_clearance_per_obstacle_m)),
        "min_ship_distance_m": fin(min(&s.min_distance_per_ship_m)),
        "audit_min_margin_m": plan.audit.as_ref().and_then(|a| a.min_margin_m),
        "has_duty": has_duty,
        "compliant": enc.iter().all(|e| e.compliant),
        "passage_compliant": passage.iter().all(|p| p.compliant),
        "passage_failed": passage.iter().flat_map(|p| p.duties.iter().filter(|d| !d.held).map(move |d| format!("ships[{}] {:?} ({}): {}", p.ship, d.duty, d.rule, d.note))).collect::<Vec<_>>(),
        "passage_failed_duties": passage.iter().flat_map(|p| p.duties.iter().filter(|d| !d.held).map(|d| format!("{:?}", d.duty))).collect::<std::collections::BTreeSet<_>>(),
        // Some ship is on a collision course at the first instant: no plan can keep that duty.
        "collision_course_at_start": passage.iter().any(|p| p.duties.iter().any(|d| {
            d.duty == cgtc_planner::colregs::Duty::NoCollisionCourse
                && !d.held
                && d.t_s.is_some_and(|t| t <= plan.steps.first().map_or(0.0, |s| s.start_t_s))
        })),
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
        "track_fnv64": track_digest(&plan),
    });
    if scenario.ships.is_empty() {
        if let (Some(obj), Value::Object(more)) = (
            line.as_object_mut(),
            static_figures(&plan, &scenario, library, domain, turn_radius_m),
        ) {
            obj.extend(more);
        }
    }
    line
}
