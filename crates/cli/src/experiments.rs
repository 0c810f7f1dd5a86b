//! `cgtc experiments`: the paper's Section 5 reproduced with our ship model, beside the paper's
//! numbers — Fig. 13/14 (fits), Table 1 (rudder commands), Fig. 23 (paths), Fig. 24 (one
//! obstacle), Fig. 25 / Table 2 (multi-obstacle fields, grid against circle grid) and
//! Figs. 26–31 (the three moving-ship situations). Writes `report.md`, `results.json` and SVG
//! figures. Everything here is deterministic (no timings), so the committed copy in
//! `docs/experiments/` can be checked for staleness.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use cgtc_cells::CellLibrary;
use cgtc_planner::{GridPlanner, GridUnits, HeadingRule, Plan, Planner, Scenario, Status};
use cgtc_plot::{padded_extent, Figure, Style};
use clap::Args;
use serde_json::{json, Value};

use crate::plan_cmd::plot_svg;

/// The paper's Fig. 13 table: rudder δ (deg) → heading θ (deg).
pub const PAPER_FIG13: [(f64, f64); 12] = [
    (-35.0, -89.2433),
    (-29.0, -80.761),
    (-23.0, -69.3535),
    (-17.0, -54.8467),
    (-11.0, -37.0651),
    (-5.0, -17.0874),
    (1.0, 3.8501),
    (7.0, 26.1262),
    (13.0, 46.9387),
    (19.0, 64.3923),
    (25.0, 78.3661),
    (31.0, 89.3798),
];

/// The paper's Table 1: initial heading → five command rudder angles (deg).
pub const PAPER_TABLE1: [(f64, [f64; 5]); 10] = [
    (0.0, [9.7347, 1.2782, 0.1592, -0.0594, -0.1460]),
    (10.0, [6.8898, 0.9384, 0.0912, -0.0798, -0.1602]),
    (20.0, [4.2221, 0.5614, 0.0126, -0.1045, -0.1776]),
    (30.0, [1.6495, 0.1592, -0.0732, -0.1321, -0.1966]),
    (40.0, [-0.9101, -0.2532, -0.1619, -0.1607, -0.2153]),
    (50.0, [-3.5389, -0.6599, -0.2484, -0.1880, -0.2311]),
    (60.0, [-6.3190, -1.0462, -0.3283, -0.2120, -0.2425]),
    (70.0, [-9.3325, -1.4000, -0.3984, -0.2316, -0.2490]),
    (80.0, [-12.6616, -1.7136, -0.4570, -0.2463, -0.2510]),
    (90.0, [-16.3884, -1.9839, -0.5042, -0.2565, -0.2497]),
];

/// The paper's Table 2: (grid, circle grid), each (distance in grid units, steering count).
pub const PAPER_TABLE2: [(f64, usize); 2] = [(40.0, 6), (37.0, 3)];

/// The paper's θ (deg) at rudder `d` (deg) from its Fig. 13 table (NaN if not tabulated).
fn paper_theta(d: f64) -> f64 {
    PAPER_FIG13
        .iter()
        .find(|p| p.0 == d)
        .map_or(f64::NAN, |p| p.1)
}

/// The paper's moving-ship situations: minimum distances (m).
pub const PAPER_DYNAMIC: [(&str, f64); 3] = [
    ("situation-1", 1808.0),
    ("situation-2", 1937.0),
    ("situation-3", 1777.0),
];

/// Destination distance of the free-water experiments (Table 1, Fig. 23), in R.
pub const FREE_WATER_DISTANCE_R: f64 = 8.0;
/// Destination bearing of the free-water experiments (deg), the paper's.
pub const FREE_WATER_BEARING_DEG: f64 = 37.0;

macro_rules! fields {
    ($($n:literal),*) => { &[$( (concat!("field-", $n), include_str!(concat!("../../../scenarios/fields/field-", $n, ".ron"))) ),*] };
}

const FIELD_FILES: &[(&str, &str)] = fields!(
    "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16",
    "17", "18", "19", "20"
);

#[derive(Debug, Args)]
pub struct ExperimentsArgs {
    /// Output folder.
    #[arg(long, default_value = "cgtc-experiments")]
    pub out: PathBuf,
    /// Print results.json to stdout.
    #[arg(long)]
    pub json: bool,
}

/// Everything the experiments produce.
#[derive(Debug)]
pub struct Outputs {
    /// `results.json`.
    pub results: Value,
    /// `report.md`.
    pub report: String,
    /// `figures/<name>`.
    pub figures: Vec<(String, String)>,
}

fn scenario(name: &str) -> Result<Scenario> {
    if let Some((_, text)) = FIELD_FILES.iter().find(|(n, _)| *n == name) {
        return Ok(Scenario::from_ron(
            text,
            &format!("bundled scenario {name}"),
        )?);
    }
    Ok(cgtc_planner::bundled_scenario(name)?)
}

fn free_water(heading_deg: f64, radius: f64) -> Scenario {
    free_water_with(heading_deg, radius, cgtc_planner::Relations::Cells)
}

fn free_water_with(heading_deg: f64, radius: f64, relations: cgtc_planner::Relations) -> Scenario {
    let b = FREE_WATER_BEARING_DEG.to_radians();
    let d = FREE_WATER_DISTANCE_R * radius;
    Scenario {
        name: format!("free water from {heading_deg}°"),
        description: String::new(),
        origin: None,
        own_ship: cgtc_planner::OwnShip {
            vessel: "paper-usv".into(),
            x_east_m: 0.0,
            y_north_m: 0.0,
            heading_deg,
            speed_mps: None,
            domain_radius_m: Some(radius),
        },
        destination: cgtc_planner::Destination {
            x_east_m: d * b.sin(),
            y_north_m: d * b.cos(),
            arrival_tolerance_m: 300.0,
        },
        obstacles: Vec::new(),
        ships: Vec::new(),
        settings: cgtc_planner::PlannerSettings {
            relations,
            ..Default::default()
        },
    }
}

struct Both {
    circle: Plan,
    grid: Plan,
}

fn plan_both(s: &Scenario, lib: &CellLibrary, units: &GridUnits) -> Result<Both> {
    let p = Planner::new(s.clone(), lib.clone(), &s.name)?;
    let mut circle = p.plan()?;
    let mut grid = GridPlanner::new(p.scenario(), p.vessel(), units, &s.name)?.plan()?;
    circle.plan_time_us = 0;
    grid.plan_time_us = 0;
    Ok(Both { circle, grid })
}

/// Thresholds from which the report also counts steering actions (deg).
const STEERING_THRESHOLDS_DEG: [f64; 4] = [0.1, 0.5, 1.0, 2.0];

/// Turn penalties (fractions of R) of the sensitivity table.
const TURN_PENALTIES_R: [f64; 4] = [0.0, 0.25, 0.5, 1.0];

/// Steps of a plan whose rudder command is at least `threshold_deg`.
fn count_from(p: &Plan, threshold_deg: f64) -> usize {
    p.steps
        .iter()
        .filter(|s| s.rudder_deg.abs() >= threshold_deg)
        .count()
}

/// The scenario with another heading rule and, if given, another turn penalty (fraction of R).
fn with_rule(s: &Scenario, rule: HeadingRule, penalty_r: Option<f64>) -> Scenario {
    let mut s = s.clone();
    s.settings.heading_rule = rule;
    if let Some(p) = penalty_r {
        s.settings.turn_penalty_ratio = p;
    }
    s
}

/// How close the start heading, held to the destination's distance, passes the nearest obstacle
/// edge, as a sentence (explains why a plan must steer at once).
fn start_pass(s: &Scenario) -> String {
    let o = &s.own_ship;
    let h = o.heading_deg.to_radians();
    let (ux, uy) = (h.sin(), h.cos());
    let reach = ((s.destination.x_east_m - o.x_east_m).powi(2)
        + (s.destination.y_north_m - o.y_north_m).powi(2))
    .sqrt();
    let nearest = s
        .obstacles
        .iter()
        .map(|ob| {
            let (px, py) = (ob.x_east_m - o.x_east_m, ob.y_north_m - o.y_north_m);
            let along = (px * ux + py * uy).clamp(0.0, reach);
            let d = ((px - along * ux).powi(2) + (py - along * uy).powi(2)).sqrt();
            (d - ob.radius_m, ob.name.clone())
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    match nearest {
        Some((edge, name)) if edge < s.settings.clearance_m => format!(
            "(Held, the start heading passes obstacle {name} {edge:.0} m from its edge, inside the {} m clearance, so every plan must steer a little at once.)",
            s.settings.clearance_m
        ),
        _ => String::new(),
    }
}

/// The circle grid's plan of a scenario (timing zeroed).
fn plan_circle(s: &Scenario, lib: &CellLibrary) -> Result<Plan> {
    let mut p = Planner::new(s.clone(), lib.clone(), &s.name)?.plan()?;
    p.plan_time_us = 0;
    Ok(p)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn track_points(plan: &Plan) -> Vec<(f64, f64)> {
    plan.steps
        .iter()
        .flat_map(|s| s.track.iter().map(|p| (p[1], p[2])))
        .collect()
}

fn overlay(title: &str, s: &Scenario, plans: &[(&Plan, &str, &str)], radius: f64) -> String {
    let mut xs = vec![s.own_ship.x_east_m, s.destination.x_east_m];
    let mut ys = vec![s.own_ship.y_north_m, s.destination.y_north_m];
    for (p, _, _) in plans {
        for (x, y) in track_points(p) {
            xs.push(x);
            ys.push(y);
        }
    }
    for o in &s.obstacles {
        xs.extend([o.x_east_m - o.radius_m, o.x_east_m + o.radius_m]);
        ys.extend([o.y_north_m - o.radius_m, o.y_north_m + o.radius_m]);
    }
    let (x_range, y_range) = padded_extent(&xs, &ys, 0.5 * radius);
    let mut f = Figure::new(760.0, 680.0, x_range, y_range, true);
    f.labels(title, "east (m)", "north (m)");
    crate::plan_cmd::draw_obstacles(&mut f, s);
    for (p, color, label) in plans {
        f.polyline(&track_points(p), Style::line(color, 1.8));
        for st in &p.steps {
            if st.rudder_deg.abs() >= s.settings.steering_threshold_deg {
                f.dot(st.start.x_east_m, st.start.y_north_m, 3.0, color);
            }
        }
        f.legend(color, label);
    }
    f.circle(
        s.destination.x_east_m,
        s.destination.y_north_m,
        s.destination.arrival_tolerance_m,
        Style::line("#2ca02c", 1.2),
    );
    f.to_svg()
}

/// Runs every experiment.
pub fn run_all(lib: &CellLibrary) -> Result<Outputs> {
    let radius = lib.settings.radius_m;
    let vessel = cgtc_mmg::Vessel::bundled("paper-usv")?;
    let units = GridUnits::build(&vessel, lib)?;
    let mut figures: Vec<(String, String)> = Vec::new();
    let mut r = String::new();
    let _ = writeln!(r, "# The paper's experiments, reproduced\n\nGenerated by `cgtc experiments` (also `cgtc demo`) with the embedded `paper-usv` cell library (R = {radius} m, {} cells, hold time {:.3} s). The paper is Zhu et al., *A Circle Grid-based Approach for Obstacle Avoidance Motion Planning of Unmanned Surface Vehicles*; its numbers are from `shared/reference/paper-results.md`. Our ship is an estimate of the paper's (no tank data exist; `docs/vessels.md`), so numbers that depend on the hull differ; each difference is explained. The grid-based baseline is described in `docs/baseline.md`.\n", lib.cells.len(), lib.hold_time_s);

    // ---- Fig. 13 / 14: fits.
    let pd: Vec<f64> = PAPER_FIG13.iter().map(|p| p.0).collect();
    let pt: Vec<f64> = PAPER_FIG13.iter().map(|p| p.1).collect();
    let paper_sel = cgtc_fit::select_degree(&pd, &pt, 7)?;
    let paper_r = cgtc_fit::pearson(&pd, &pt)?;
    let ours = &lib.fits.theta_of_delta;
    let ours_at: Vec<(f64, Option<f64>)> = PAPER_FIG13
        .iter()
        .map(|(d, _)| (*d, lib.interpolate(*d).ok().map(|c| c.heading_change_deg)))
        .collect();
    let _ = writeln!(r, "## Fig. 13 / 14: rudder angle and heading, fits by degree\n\n| δ (°) | paper θ (°) | ours θ (°) | difference |\n|---|---|---|---|");
    for ((d, p), (_, o)) in PAPER_FIG13.iter().zip(&ours_at) {
        match o {
            Some(o) => {
                let _ = writeln!(r, "| {d} | {p:.2} | {o:.2} | {:+.2} |", o - p);
            }
            None => {
                let _ = writeln!(
                    r,
                    "| {d} | {p:.2} | — (beyond our starboard cut at {:.2}°) | |",
                    lib.rudder_max_deg
                );
            }
        }
    }
    let std_row = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let paper_std: Vec<f64> = paper_sel.fits.iter().map(|f| f.residual_std).collect();
    let _ = writeln!(r, "\n| | correlation r | chosen degree | residual std by degree 1… (°) |\n|---|---|---|---|\n| paper's table (fitted by cgtc-fit) | {paper_r:.4} (paper: 0.9957) | {} (paper: 3) | {} |\n| our library ({} cells) | {:.4} | {} | {} |\n", paper_sel.chosen_fit().degree(), std_row(&paper_std), lib.cells.len(), ours.correlation, ours.degree(), std_row(&ours.std_by_degree_deg));
    let ours_m5 = lib.angles(-5.0).map_or(f64::NAN, |a| a.0);
    let _ = writeln!(r, "Our ship turns less than the paper's at small and middle rudder angles (θ(δ) is S-shaped around zero: at −5° our cells turn {ours_m5:.1}° where the paper's turn {:.1}°) and reaches +90° at {:+.2}° instead of +31°. The paper's ship data are not public; ours is a regression estimate calibrated only at the ends of the rudder range and at 180 rpm (docs/vessels.md). Our {} noise-free points keep improving to degree {} by the same level-off rule that gives the paper's degree {} on its 12 points.\n", paper_theta(-5.0), lib.rudder_max_deg, lib.cells.len(), ours.degree(), paper_sel.chosen_fit().degree());
    {
        let mut f = Figure::new(640.0, 440.0, (-38.0, 34.0), (-100.0, 100.0), false);
        f.labels(
            "Fig. 13: heading change against rudder angle",
            "rudder δ (deg)",
            "heading change θ (deg)",
        );
        let pts: Vec<(f64, f64)> = lib
            .cells
            .iter()
            .map(|c| (c.rudder_deg, c.heading_change_deg))
            .collect();
        f.polyline(&pts, Style::line("#1f77b4", 1.8));
        for (d, t) in PAPER_FIG13 {
            f.dot(d, t, 3.5, "#d62728");
        }
        f.legend("#1f77b4", "our cells");
        f.legend("#d62728", "the paper's Fig. 13 table");
        figures.push(("fig13-theta-of-delta.svg".into(), f.to_svg()));
        let ymax = paper_std
            .iter()
            .chain(&ours.std_by_degree_deg)
            .copied()
            .fold(0.0, f64::max);
        let mut g = Figure::new(640.0, 440.0, (0.5, 7.5), (0.0, 1.05 * ymax), false);
        g.labels(
            "Fig. 14: residual standard deviation by degree",
            "degree",
            "residual std (deg)",
        );
        let s1: Vec<(f64, f64)> = paper_std
            .iter()
            .enumerate()
            .map(|(k, v)| ((k + 1) as f64, *v))
            .collect();
        let s2: Vec<(f64, f64)> = ours
            .std_by_degree_deg
            .iter()
            .enumerate()
            .map(|(k, v)| ((k + 1) as f64, *v))
            .collect();
        g.polyline(&s1, Style::line("#d62728", 1.8));
        g.polyline(&s2, Style::line("#1f77b4", 1.8));
        g.legend("#d62728", "paper's data");
        g.legend("#1f77b4", "our library");
        figures.push(("fig14-std-vs-degree.svg".into(), g.to_svg()));
    }

    // ---- Table 1 and Fig. 23 (c): free water toward bearing 37°. Table 1 uses the fitted
    // relational functions, as the paper does (its small last commands come from them).
    let neutral = lib.fits.delta_of_theta.eval(0.0);
    // The neutral rudder of eq. 8 with the fitted θ(α), δ(α): δ(α₀) where θ(α₀) = 0.
    let (a_lo, a_hi) = lib.fits.theta_of_alpha.fit.domain;
    let alpha0 = cgtc_fit::find_root(|a| lib.fits.theta_of_alpha.eval(a), a_lo, a_hi, 1e-9)
        .unwrap_or(f64::NAN);
    let neutral_eq8 = lib.fits.delta_of_alpha.eval(alpha0);
    let mut table1 = Vec::new();
    let mut circle_paths = Vec::new();
    let _ = writeln!(r, "## Table 1: command rudder angles toward a destination at bearing 37°\n\nDestination {FREE_WATER_DISTANCE_R} R = {:.0} m away (the paper does not give the distance); headings become rudder angles through the fitted relational functions, as in the paper. Ours, with the paper's in brackets:\n\n| initial heading | δ1 | δ2 | δ3 | δ4 | δ5 |\n|---|---|---|---|---|---|", FREE_WATER_DISTANCE_R * radius);
    for (h, paper) in PAPER_TABLE1 {
        let s = free_water_with(h, radius, cgtc_planner::Relations::Fitted);
        let plan = Planner::new(s.clone(), lib.clone(), "table 1")?.plan()?;
        let d: Vec<f64> = plan.steps.iter().take(5).map(|s| s.rudder_deg).collect();
        let cells: Vec<String> = (0..5)
            .map(|k| match d.get(k) {
                Some(x) => format!("{:.4} ({:.4})", x + 0.0, paper[k]),
                None => format!("— ({:.4})", paper[k]),
            })
            .collect();
        let _ = writeln!(r, "| {h}° | {} |", cells.join(" | "));
        table1.push(json!({"initial_heading_deg": h, "rudder_deg": d, "paper_rudder_deg": paper, "status": if plan.status == Status::Reached { "reached" } else { "failed" }}));
        circle_paths.push((h, plan));
    }
    // The same with the default relations (the cells themselves): the paths of Fig. 23 (c).
    let mut cell_paths = Vec::new();
    for (h, _) in PAPER_TABLE1 {
        let plan = Planner::new(free_water(h, radius), lib.clone(), "fig 23")?.plan()?;
        cell_paths.push((h, plan));
    }
    let later_max = cell_paths
        .iter()
        .flat_map(|(_, p)| p.steps.iter().skip(1).map(|s| s.rudder_deg.abs()))
        .fold(0.0, f64::max);
    let d1: Vec<f64> = circle_paths
        .iter()
        .map(|(_, p)| p.steps.first().map_or(0.0, |s| s.rudder_deg))
        .collect();
    let sign_change = (0..d1.len() - 1)
        .find(|&k| d1[k].signum() != d1[k + 1].signum())
        .map(|k| (PAPER_TABLE1[k].0, PAPER_TABLE1[k + 1].0));
    let shrinking = circle_paths.iter().all(|(_, p)| {
        let a: Vec<f64> = p.steps.iter().take(5).map(|s| s.rudder_deg.abs()).collect();
        a.windows(2).all(|w| w[1] <= w[0])
    });
    let first_drop = circle_paths.iter().all(|(_, p)| {
        p.steps.len() >= 2 && p.steps[1].rudder_deg.abs() < p.steps[0].rudder_deg.abs()
    });
    let last: Vec<f64> = circle_paths
        .iter()
        .filter_map(|(_, p)| p.steps.get(4).map(|s| s.rudder_deg))
        .collect();
    let settled = if last.is_empty() {
        f64::NAN
    } else {
        last.iter().sum::<f64>() / last.len() as f64
    };
    let spread = last.iter().map(|d| (d - settled).abs()).fold(0.0, f64::max);
    // "Shrinks step by step" read as the paper's own table behaves: the distance to the settled
    // value shrinks at every step (read literally, |δ| does not shrink in the paper's table
    // either: from 0° it goes 0.159, 0.059, 0.146).
    // Once inside the settled band (the spread of the fifth commands) a command may wander
    // within it.
    let toward = |seq: &[f64], settle: f64, band: f64| {
        seq.windows(2)
            .all(|w| (w[1] - settle).abs() <= (w[0] - settle).abs().max(band))
    };
    let ours_toward = circle_paths.iter().all(|(_, p)| {
        let d: Vec<f64> = p.steps.iter().take(5).map(|s| s.rudder_deg).collect();
        toward(&d, settled, spread)
    });
    let paper_d1: Vec<f64> = PAPER_TABLE1.iter().map(|(_, d)| d[0]).collect();
    let paper_sign_change = (0..paper_d1.len() - 1)
        .find(|&k| paper_d1[k].signum() != paper_d1[k + 1].signum())
        .map(|k| (PAPER_TABLE1[k].0, PAPER_TABLE1[k + 1].0));
    // (largest, smallest) of the paper's fifth commands, as its text quotes them.
    let paper_last = (
        PAPER_TABLE1
            .iter()
            .map(|(_, d)| d[4])
            .fold(f64::NEG_INFINITY, f64::max),
        PAPER_TABLE1
            .iter()
            .map(|(_, d)| d[4])
            .fold(f64::INFINITY, f64::min),
    );
    let paper_settled =
        PAPER_TABLE1.iter().map(|(_, d)| d[4]).sum::<f64>() / PAPER_TABLE1.len() as f64;
    let paper_literal = PAPER_TABLE1
        .iter()
        .all(|(_, d)| d.windows(2).all(|w| w[1].abs() <= w[0].abs()));
    let paper_spread = PAPER_TABLE1
        .iter()
        .map(|(_, d)| (d[4] - paper_settled).abs())
        .fold(0.0, f64::max);
    let paper_toward = PAPER_TABLE1
        .iter()
        .all(|(_, d)| toward(d, paper_settled, paper_spread));
    let _ = writeln!(r, "\nShape: δ1 changes sign between initial headings {} (the paper: between {}); |δ2| < |δ1| from every initial heading: {}; |δ| itself shrinking at every step from every heading: {} (the paper's own table: {}); the distance to the settled value shrinking at every step until it is inside the settled band, from every heading: {} (the paper's: {}); the fifth commands settle at {settled:+.3}° ± {spread:.3}° where the paper's settle at {:.2}° to {:.2}°. That settled value is our *neutral rudder angle of the fitted relations*: the fixed point where the residuals of the fitted θ(α) and δ(α) (std {:.2}° and {:.2}°) balance the small bearing change as the ship closes the destination. It is a property of the fits, not of the ship, whose cells go straight at δ = 0 exactly; for reference, the fitted δ(θ = 0) is {neutral:.3}° and δ(α₀) with θ(α₀) = 0 is {neutral_eq8:.3}°. With the planner's default `relations: Cells` it inverts the cells themselves, and the largest command after the first, over all ten initial headings, is {later_max:.4}°. From 0° our first command is {:.2}° against the paper's {:.2}°: the first cell must turn about 30° toward the destination, and our ship needs {} rudder than the paper's for that (Fig. 13: at 7° the paper's cells turn {:.0}°, ours {:.0}°).\n", sign_change.map_or("— (no sign change)".to_string(), |(a, b)| format!("{a}° and {b}°")), paper_sign_change.map_or("— (no sign change)".to_string(), |(a, b)| format!("{a}° and {b}°")), if first_drop { "yes" } else { "no" }, if shrinking { "yes" } else { "no" }, if paper_literal { "yes" } else { "no" }, if ours_toward { "yes" } else { "no" }, if paper_toward { "yes" } else { "no" }, paper_last.0, paper_last.1, lib.fits.theta_of_alpha.fit.residual_std, lib.fits.delta_of_alpha.fit.residual_std, d1[0], PAPER_TABLE1[0].1[0], if d1[0].abs() > PAPER_TABLE1[0].1[0].abs() { "more" } else { "less" }, paper_theta(7.0), lib.interpolate(7.0).map_or(f64::NAN, |c| c.heading_change_deg));

    // Fig. 23: (a) without dynamics, (b) grid (0, 45, 90), (c) circle grid (0…90).
    {
        let s0 = free_water(0.0, radius);
        let dest = (s0.destination.x_east_m, s0.destination.y_north_m);
        let gi = (dest.0 / radius).round() as i32;
        let gj = (dest.1 / radius).round() as i32;
        // (a): the shortest 8-connected node path, diagonal first.
        let diag = gi.min(gj);
        let a = vec![
            (0.0, 0.0),
            (f64::from(diag) * radius, f64::from(diag) * radius),
            (f64::from(gi) * radius, f64::from(gj) * radius),
        ];
        let mut grid_rows = Vec::new();
        for h in [0.0, 45.0, 90.0] {
            let s = free_water(h, radius);
            grid_rows.push((h, {
                let p = Planner::new(s, lib.clone(), "fig 23")?;
                GridPlanner::new(p.scenario(), p.vessel(), &units, "fig 23")?.plan()?
            }));
        }
        let tol = s0.destination.arrival_tolerance_m;
        let (mut xs, mut ys): (Vec<f64>, Vec<f64>) = a.iter().copied().unzip();
        xs.extend([dest.0 - tol, dest.0 + tol]);
        ys.extend([dest.1 - tol, dest.1 + tol]);
        for p in grid_rows
            .iter()
            .map(|(_, g)| g)
            .chain(cell_paths.iter().map(|(_, p)| p))
        {
            for (x, y) in track_points(p) {
                xs.push(x);
                ys.push(y);
            }
        }
        let (x_range, y_range) = padded_extent(&xs, &ys, radius);
        let mut f = Figure::new(760.0, 680.0, x_range, y_range, true);
        f.labels(
            "Fig. 23: (a) without dynamics, (b) grid based, (c) circle grid",
            "east (m)",
            "north (m)",
        );
        f.polyline(&a, Style::dashed("#000", 1.5));
        f.legend(
            "#000",
            "(a) without dynamics: grid nodes joined by straight lines",
        );
        for (_, g) in &grid_rows {
            f.polyline(&track_points(g), Style::line("#ff7f0e", 1.5));
        }
        f.legend("#ff7f0e", "(b) grid based, initial heading 0°, 45°, 90°");
        for (_, p) in &cell_paths {
            f.polyline(&track_points(p), Style::line("#1f77b4", 1.2));
        }
        f.legend(
            "#1f77b4",
            "(c) circle grid, initial heading 0°, 10°, …, 90°",
        );
        f.circle(dest.0, dest.1, tol, Style::line("#2ca02c", 1.2));
        figures.push(("fig23-paths.svg".into(), f.to_svg()));
        let _ = writeln!(r, "## Fig. 23: paths in free water\n\n![Fig. 23](figures/fig23-paths.svg)\n\n| initial heading | grid: distance (m) / steering | circle grid: distance (m) / steering |\n|---|---|---|");
        for (h, g) in &grid_rows {
            let c = Planner::new(free_water(*h, radius), lib.clone(), "fig 23")?.plan()?;
            let cs = format!("{:.0} / {}", c.summary.distance_m, c.summary.steering_count);
            let _ = writeln!(
                r,
                "| {h}° | {:.0} / {} | {cs} |",
                g.summary.distance_m, g.summary.steering_count
            );
        }
        let _ = writeln!(r, "\nThe grid planner can start only on 0°, 45° and 90° and must reach a grid node (here {:.0} m from the destination); the circle grid starts on any heading and aims at the destination itself.\n", ((f64::from(gi) * radius - dest.0).powi(2) + (f64::from(gj) * radius - dest.1).powi(2)).sqrt());
    }

    // ---- Fig. 24: one obstacle.
    let _ = writeln!(r, "## Fig. 24: one small and one large obstacle\n\nThe circle grid is run twice: with our default heading rule (the paper's tangent candidates plus holding the heading, judged by a look-ahead of up to three legs; `docs/scenario-format.md`, `settings.heading_rule`) and with the paper's tangent rule alone.\n\n| scenario | grid: distance (m) / steering / Σ\\|δ\\| | circle grid, look-ahead | circle grid, paper's tangent rule |\n|---|---|---|---|");
    let cell3 = |p: &Plan| {
        format!(
            "{:.0} / {} / {:.1}°",
            p.summary.distance_m, p.summary.steering_count, p.summary.steering_cost_deg
        )
    };
    let mut one: Vec<[usize; 3]> = Vec::new();
    for name in ["small-obstacle", "large-obstacle"] {
        let s = scenario(name)?;
        let b = plan_both(&s, lib, &units)?;
        let t = plan_circle(&with_rule(&s, HeadingRule::Tangent, None), lib)?;
        one.push([
            b.grid.summary.steering_count,
            b.circle.summary.steering_count,
            t.summary.steering_count,
        ]);
        let _ = writeln!(
            r,
            "| {name} | {} | {} | {} |",
            cell3(&b.grid),
            cell3(&b.circle),
            cell3(&t)
        );
        figures.push((
            format!("fig24-{name}.svg"),
            overlay(
                &format!("Fig. 24: {name}"),
                &s,
                &[
                    (&b.grid, "#ff7f0e", "grid based"),
                    (&t, "#2ca02c", "circle grid, paper's tangent rule"),
                    (&b.circle, "#1f77b4", "circle grid, look-ahead (default)"),
                ],
                radius,
            ),
        ));
    }
    let _ = writeln!(r, "\n![small](figures/fig24-small-obstacle.svg) ![large](figures/fig24-large-obstacle.svg)\n\nThe paper: the circle grid steers once where the grid steers three times (small obstacle) and follows the large obstacle's curve where the grid makes two large early turns. Small obstacle: the grid steers {} times, the circle grid {} (look-ahead) and {} (tangent rule). Both obstacles lie across the straight line from the start, which is also the start heading, so a plan must turn off that line and turn back toward the destination: two steering actions at least, where the paper counts one. Large obstacle: grid {}, look-ahead {}, tangent rule {}; the tangent rule follows the obstacle's curve with continuous small corrections (the paper's \"same curve trend\"), the look-ahead holds the tangent heading until the destination is in clear view and turns once. A grid unit always turns by 45° with a large rudder angle; a cell turns by what the rule needs, so Σ|δ| is the fairer measure of steering effort beside the count.\n", one[0][0], one[0][1], one[0][2], one[1][0], one[1][1], one[1][2]);

    // ---- Fig. 25 / Table 2: multi-obstacle fields.
    let s = scenario("multi-obstacle")?;
    let b = plan_both(&s, lib, &units)?;
    let tangent = plan_circle(&with_rule(&s, HeadingRule::Tangent, None), lib)?;
    let row = |p: &Plan| json!({"distance_units": p.summary.distance_m / radius, "distance_m": p.summary.distance_m, "steering_count": p.summary.steering_count, "steering_count_by_threshold": STEERING_THRESHOLDS_DEG.iter().map(|t| json!({"threshold_deg": t, "count": count_from(p, *t)})).collect::<Vec<_>>(), "steering_cost_deg": p.summary.steering_cost_deg, "status": if p.status == Status::Reached { "reached" } else { "failed" }});
    let table2 = json!({"grid": row(&b.grid), "circle": row(&b.circle), "circle_tangent_rule": row(&tangent), "paper": {"grid": {"distance_units": PAPER_TABLE2[0].0, "steering_count": PAPER_TABLE2[0].1}, "circle": {"distance_units": PAPER_TABLE2[1].0, "steering_count": PAPER_TABLE2[1].1}}});
    figures.push((
        "fig25-multi-obstacle.svg".into(),
        overlay(
            "Fig. 25: the paper-like multi-obstacle field",
            &s,
            &[
                (&b.grid, "#ff7f0e", "grid based"),
                (&tangent, "#2ca02c", "circle grid, paper's tangent rule"),
                (&b.circle, "#1f77b4", "circle grid, look-ahead (default)"),
            ],
            radius,
        ),
    ));
    let ratio = |c: f64, g: f64| if g > 0.0 { c / g } else { f64::NAN };
    let (g, c, t) = (&b.grid.summary, &b.circle.summary, &tangent.summary);
    let _ = writeln!(r, "## Fig. 25 / Table 2: multiple obstacles\n\n![Fig. 25](figures/fig25-multi-obstacle.svg)\n\n| | grid based | circle grid, look-ahead (default) | circle grid, paper's tangent rule | look-ahead / grid | tangent rule / grid | paper: grid | paper: circle |\n|---|---|---|---|---|---|---|---|\n| distance (grid units of R) | {:.1} | {:.1} | {:.1} | {:.3} | {:.3} | {} | {} |\n| steering (times, \\|δ\\| ≥ 1°) | {} | {} | {} | {:.2} | {:.2} | {} | {} |\n| Σ\\|δ\\| (°) | {:.1} | {:.1} | {:.1} | {:.2} | {:.2} | — | — |\n",
        g.distance_m / radius, c.distance_m / radius, t.distance_m / radius, ratio(c.distance_m, g.distance_m), ratio(t.distance_m, g.distance_m), PAPER_TABLE2[0].0, PAPER_TABLE2[1].0,
        g.steering_count, c.steering_count, t.steering_count, ratio(c.steering_count as f64, g.steering_count as f64), ratio(t.steering_count as f64, g.steering_count as f64), PAPER_TABLE2[0].1, PAPER_TABLE2[1].1,
        g.steering_cost_deg, c.steering_cost_deg, t.steering_cost_deg, ratio(c.steering_cost_deg, g.steering_cost_deg), ratio(t.steering_cost_deg, g.steering_cost_deg));
    let holds = |circle: usize, grid: usize| (circle as f64) <= 0.5 * grid as f64;
    let verdict = |circle: &Plan| {
        let shorter = circle.summary.distance_m < g.distance_m;
        let half = holds(circle.summary.steering_count, g.steering_count);
        format!(
            "distance {} and steering {} against {} ({}): the claim {}",
            if shorter { "shorter" } else { "not shorter" },
            circle.summary.steering_count,
            g.steering_count,
            if half {
                "at most half"
            } else {
                "more than half"
            },
            if shorter && half {
                "holds"
            } else {
                "does not hold"
            }
        )
    };
    let _ = writeln!(r, "The paper's claim is that the circle grid steers half as often as the grid and sails a shorter path. On our paper-like field, counting a steering action from |δ| ≥ 1° (the project's count, fixed before any comparison): with the look-ahead, {}; with the paper's tangent rule, {}.\n", verdict(&b.circle), verdict(&tangent));
    // How the count depends on its threshold.
    let _ = writeln!(r, "The count depends on where a steering action starts. The same three plans counted from other thresholds:\n\n| steering counted from \\|δ\\| ≥ | grid | look-ahead | tangent rule | look-ahead / grid | within half |\n|---|---|---|---|---|---|");
    for thr in STEERING_THRESHOLDS_DEG {
        let (ng, nc, nt) = (
            count_from(&b.grid, thr),
            count_from(&b.circle, thr),
            count_from(&tangent, thr),
        );
        let _ = writeln!(
            r,
            "| {thr}° | {ng} | {nc} | {nt} | {:.2} | {} |",
            ratio(nc as f64, ng as f64),
            if holds(nc, ng) { "yes" } else { "no" }
        );
    }
    let top = STEERING_THRESHOLDS_DEG[STEERING_THRESHOLDS_DEG.len() - 1];
    let small: Vec<String> = b
        .circle
        .steps
        .iter()
        .filter(|st| st.rudder_deg.abs() >= 1e-6 && st.rudder_deg.abs() < top)
        .map(|st| format!("{:+.3}°", st.rudder_deg))
        .collect();
    let (yes, no): (Vec<f64>, Vec<f64>) = STEERING_THRESHOLDS_DEG
        .iter()
        .partition(|t| holds(count_from(&b.circle, **t), count_from(&b.grid, **t)));
    let list = |v: &[f64]| {
        v.iter()
            .map(|t| format!("{t}°"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(r, "\nThe look-ahead's commands smaller than {top}° on this field: {}. {} {} We keep the count fixed before the comparison (1°) and report this rather than choose a threshold.\n",
        if small.is_empty() { "none".to_string() } else { small.join(", ") },
        match (yes.is_empty(), no.is_empty()) {
            (false, true) => "The claim holds from every threshold.".to_string(),
            (true, false) => "The claim holds from none of the thresholds.".to_string(),
            _ => format!("The claim holds when counting from {} and not from {}: on this one field the verdict hangs on where a small command starts to count.", list(&yes), list(&no)),
        },
        start_pass(&s));

    let mut fields = Vec::new();
    let _ = writeln!(r, "### 20 seeded fields (`scenarios/fields/`, generated by `cargo xtask generate-fields` before any comparison)\n\n| field | grid: units / steering | look-ahead: units / steering | tangent rule: units / steering | steering look-ahead/grid | distance look-ahead/grid | Σ\\|δ\\| look-ahead/grid | steering tangent rule/grid |\n|---|---|---|---|---|---|---|---|");
    let (mut sr, mut dr, mut cr) = (Vec::new(), Vec::new(), Vec::new());
    let (mut tsr, mut tdr, mut tcr) = (Vec::new(), Vec::new(), Vec::new());
    let mut circle_by_field: std::collections::BTreeMap<&str, (Plan, Plan)> =
        std::collections::BTreeMap::new();
    let show = |p: &Plan| {
        if p.status == Status::Reached {
            format!(
                "{:.1} / {}",
                p.summary.distance_m / radius,
                p.summary.steering_count
            )
        } else {
            format!("failed ({})", p.reason.chars().take(40).collect::<String>())
        }
    };
    for (name, _) in FIELD_FILES {
        let s = scenario(name)?;
        let b = plan_both(&s, lib, &units)?;
        let t = plan_circle(&with_rule(&s, HeadingRule::Tangent, None), lib)?;
        let reached = |p: &Plan| p.status == Status::Reached;
        let both = reached(&b.grid) && reached(&b.circle);
        let st = ratio(
            b.circle.summary.steering_count as f64,
            b.grid.summary.steering_count as f64,
        );
        let di = ratio(b.circle.summary.distance_m, b.grid.summary.distance_m);
        let co = ratio(
            b.circle.summary.steering_cost_deg,
            b.grid.summary.steering_cost_deg,
        );
        let tst = ratio(
            t.summary.steering_count as f64,
            b.grid.summary.steering_count as f64,
        );
        let shown = |ok: bool, v: f64, digits: usize| {
            if ok {
                format!("{v:.digits$}")
            } else {
                "—".into()
            }
        };
        let tboth = reached(&b.grid) && reached(&t);
        let _ = writeln!(
            r,
            "| {name} | {} | {} | {} | {} | {} | {} | {} |",
            show(&b.grid),
            show(&b.circle),
            show(&t),
            shown(both, st, 2),
            shown(both, di, 3),
            shown(both, co, 2),
            shown(tboth, tst, 2),
        );
        if both {
            if st.is_finite() {
                sr.push(st);
            }
            dr.push(di);
            if co.is_finite() {
                cr.push(co);
            }
        }
        if tboth {
            if tst.is_finite() {
                tsr.push(tst);
            }
            tdr.push(ratio(t.summary.distance_m, b.grid.summary.distance_m));
            let tco = ratio(
                t.summary.steering_cost_deg,
                b.grid.summary.steering_cost_deg,
            );
            if tco.is_finite() {
                tcr.push(tco);
            }
        }
        fields.push(json!({"field": name, "grid": row(&b.grid), "circle": row(&b.circle), "circle_tangent_rule": row(&t)}));
        circle_by_field.insert(*name, (b.circle, t));
    }
    let (ms, md, mc) = (median(sr.clone()), median(dr.clone()), median(cr.clone()));
    let (tms, tmd, tmc) = (
        median(tsr.clone()),
        median(tdr.clone()),
        median(tcr.clone()),
    );
    let total = |k: &str| -> u64 {
        fields
            .iter()
            .map(|f| f[k]["steering_count"].as_u64().unwrap_or(0))
            .sum()
    };
    let _ = writeln!(r, "\nMedians over the {} fields both planners reached ({} with a finite steering ratio): with the look-ahead, steering count circle/grid **{ms:.2}**, distance circle/grid **{md:.3}**, total rudder Σ|δ| circle/grid **{mc:.2}**; with the paper's tangent rule ({} fields), steering **{tms:.2}**, distance **{tmd:.3}**, Σ|δ| **{tmc:.2}**. Reported whatever they are: they are the honest test of Table 2's claim on fields we did not choose. Steering actions summed over the 20 fields: grid {}, look-ahead {}, tangent rule {}.\n", dr.len(), sr.len(), tdr.len(), total("grid"), total("circle"), total("circle_tangent_rule"));

    // Sensitivity to the one free choice both planners share: the cost of a turn. The grid's
    // A* and the look-ahead are given the same penalty; the tangent rule has none.
    let _ = writeln!(r, "### How the comparison depends on the cost of a turn\n\nThe baseline minimises distance plus a penalty per steering action, and the look-ahead weighs a turn the same way; the penalty is our choice ({} R above, for both, fixed before the comparison). Both planners re-run with the same penalty; medians over the fields both reached, and the paper-like field:\n\n| turn penalty | median steering look-ahead/grid | median distance look-ahead/grid | median steering tangent rule/grid | paper-like field: grid steering / units | look-ahead steering / units |\n|---|---|---|---|---|---|", cgtc_planner::DEFAULT_TURN_PENALTY_RATIO);
    let mut sensitivity = Vec::new();
    for ratio_r in TURN_PENALTIES_R {
        let mut u = units.clone();
        u.steering_penalty_ratio = ratio_r;
        let (mut st_r, mut di_r, mut ts_r) = (Vec::new(), Vec::new(), Vec::new());
        for (name, _) in FIELD_FILES {
            let s = scenario(name)?;
            let p = Planner::new(s.clone(), lib.clone(), name)?;
            let ga = GridPlanner::new(p.scenario(), p.vessel(), &u, name)?.attempt();
            let (arrived, gp) = (ga.arrived(), ga.summary());
            let c = plan_circle(&with_rule(&s, HeadingRule::LookAhead, Some(ratio_r)), lib)?;
            let t = &circle_by_field[*name].1;
            if arrived && gp.steering_count > 0 {
                if c.status == Status::Reached {
                    st_r.push(c.summary.steering_count as f64 / gp.steering_count as f64);
                    di_r.push(c.summary.distance_m / gp.distance_m);
                }
                if t.status == Status::Reached {
                    ts_r.push(t.summary.steering_count as f64 / gp.steering_count as f64);
                }
            }
        }
        let pl_s = scenario("multi-obstacle")?;
        let p = Planner::new(pl_s.clone(), lib.clone(), "multi-obstacle")?;
        let pl_attempt =
            GridPlanner::new(p.scenario(), p.vessel(), &u, "multi-obstacle")?.attempt();
        let pl = pl_attempt.summary();
        let pc = plan_circle(
            &with_rule(&pl_s, HeadingRule::LookAhead, Some(ratio_r)),
            lib,
        )?;
        let (a, b2, tt) = (median(st_r), median(di_r), median(ts_r));
        let _ = writeln!(
            r,
            "| {ratio_r} R | {a:.2} | {b2:.3} | {tt:.2} | {} / {:.1} | {} / {:.1} |",
            pl.steering_count,
            pl.distance_m / radius,
            pc.summary.steering_count,
            pc.summary.distance_m / radius
        );
        sensitivity.push(json!({"penalty_r": ratio_r, "median_steering_ratio": a, "median_distance_ratio": b2, "median_steering_ratio_tangent_rule": tt, "paper_like_grid_steering": pl.steering_count, "paper_like_grid_units": pl.distance_m / radius, "paper_like_circle_steering": pc.summary.steering_count, "paper_like_circle_units": pc.summary.distance_m / radius}));
    }
    let num = |v: &Value, k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    let zero = &sensitivity[0];
    let _ = writeln!(r, "\nA grid search that minimises distance alone (penalty 0) steers {} times over {:.1} units on the paper-like field — close to the paper's grid ({} steerings, {} units). The more a turn costs, the fewer turns the grid makes for a little more distance, and the harder the paper's \"half\" becomes: the grid, a global search, can trade distance for turns anywhere on its path, while the circle grid decides one step at a time. The tangent rule alone tracks each obstacle's tangent continuously and turns again at every switch from one obstacle to the next: at the default penalty its median steering ratio is {tms:.2} ({}), the look-ahead's {ms:.2} ({}); total rudder Σ|δ| against the grid's: median {mc:.2} (look-ahead) and {tmc:.2} (tangent rule). Paired the other way — our default circle grid (look-ahead at {} R) against the distance-only grid, the one close to the paper's — the paper-like field's count is {} against {} ({:.2}).\n",
        zero["paper_like_grid_steering"], num(zero, "paper_like_grid_units"), PAPER_TABLE2[0].1, PAPER_TABLE2[0].0,
        if tms > 1.0 { "it steers more often than the grid" } else if tms > 0.5 { "fewer turns than the grid but not half" } else { "half or fewer" },
        if ms > 1.0 { "more often than the grid" } else if ms > 0.5 { "no more often than the grid, but not half" } else { "half or fewer" },
        cgtc_planner::DEFAULT_TURN_PENALTY_RATIO, c.steering_count, zero["paper_like_grid_steering"], c.steering_count as f64 / num(zero, "paper_like_grid_steering"));

    // ---- Figs. 26–31: moving ships.
    let _ = writeln!(r, "## Figs. 26–31: the three moving-ship situations\n\nOwn domain 600 m, other ship 900 m: the domains touch at 1500 m. The paper gives no initial positions or speeds; ours are in `scenarios/situation-*.ron`.\n\n| situation | min distance (m), re-simulated | paper | domains (m) | steered | paper |\n|---|---|---|---|---|---|");
    let mut dynamic = Vec::new();
    for (k, (name, paper_min)) in PAPER_DYNAMIC.iter().enumerate() {
        let s = scenario(name)?;
        let mut plan = Planner::new(s.clone(), lib.clone(), name)?.plan()?;
        plan.plan_time_us = 0;
        let domain = s.own_ship.domain_radius_m.unwrap_or(radius);
        let sum = domain + s.ships[0].domain_radius_m;
        let min = plan
            .audit
            .as_ref()
            .map_or(f64::NAN, |a| a.distance_per_ship_m[0]);
        let steered = plan.summary.steering_count > 0;
        let _ = writeln!(
            r,
            "| {} | {min:.0} | {paper_min:.0} | {sum:.0} | {} | {} |",
            k + 1,
            if steered { "yes" } else { "no" },
            if k == 2 { "yes" } else { "no" }
        );
        dynamic.push(json!({"situation": k + 1, "name": name, "min_distance_m": min, "domain_sum_m": sum, "steered": steered, "paper_min_distance_m": paper_min}));
        figures.push((
            format!("fig{}-{name}-snapshot.svg", [26, 28, 30][k]),
            plot_svg(&plan, &s, radius, domain),
        ));
        // Distance against time.
        let sh = &s.ships[0];
        let c = sh.course_deg.to_radians();
        let series: Vec<(f64, f64)> = plan
            .steps
            .iter()
            .flat_map(|st| st.track.iter())
            .map(|p| {
                let (x, y) = (
                    sh.x_east_m + sh.speed_mps * p[0] * c.sin(),
                    sh.y_north_m + sh.speed_mps * p[0] * c.cos(),
                );
                (p[0], ((p[1] - x).powi(2) + (p[2] - y).powi(2)).sqrt())
            })
            .collect();
        let tmax = series.last().map_or(1.0, |p| p.0);
        let dmax = series.iter().map(|p| p.1).fold(0.0, f64::max);
        let mut f = Figure::new(640.0, 400.0, (0.0, tmax), (0.0, 1.05 * dmax), false);
        f.labels(
            &format!(
                "Fig. {}: distance between the ships, situation {}",
                [27, 29, 31][k],
                k + 1
            ),
            "time (s)",
            "distance (m)",
        );
        f.polyline(&series, Style::line("#1f77b4", 1.8));
        f.polyline(&[(0.0, sum), (tmax, sum)], Style::dashed("#d62728", 1.2));
        f.legend("#1f77b4", "planned distance");
        f.legend("#d62728", "sum of the domain radii");
        figures.push((
            format!("fig{}-{name}-distance.svg", [27, 29, 31][k]),
            f.to_svg(),
        ));
    }
    let _ = writeln!(r, "\n![s3](figures/fig30-situation-3-snapshot.svg)\n![s3 distance](figures/fig31-situation-3-distance.svg)\n\nAll three stay above the sum of the domains: {}; only situation 3 steers: {} (the paper: yes and yes). Our distances differ because the encounter geometry is ours. In situation 3 the disc of minimal radius R_x (eqs. 14–20) makes the own ship pass astern close to the limit (the paper: 1777 m); the per-cell check, not the disc, keeps the last metres.\n", if dynamic.iter().all(|d| d["min_distance_m"].as_f64().unwrap_or(0.0) > d["domain_sum_m"].as_f64().unwrap_or(f64::INFINITY)) { "yes" } else { "no" }, if dynamic.iter().enumerate().all(|(k, d)| d["steered"].as_bool() == Some(k == 2)) { "yes" } else { "no" });

    let fit = json!({
        "paper": {"correlation": paper_r, "chosen_degree": paper_sel.chosen_fit().degree(), "std_by_degree_deg": paper_std},
        "ours": {"correlation": ours.correlation, "chosen_degree": ours.degree(), "std_by_degree_deg": ours.std_by_degree_deg, "coefficients": ours.fit.polynomial.power_coefficients(), "neutral_rudder_deg": neutral, "neutral_rudder_eq8_deg": neutral_eq8, "table1_settled_rudder_deg": settled},
        "ours_at_paper_rudders": ours_at.iter().map(|(d, t)| json!([d, t])).collect::<Vec<_>>(),
    });
    let results = json!({
        "table1": table1,
        "table1_shape": {"first_command_sign_change_between_deg": sign_change.map(|(a, b)| vec![a, b]), "second_smaller_than_first": first_drop, "shrinks_toward_settled_value": ours_toward, "settled_rudder_deg": settled, "settled_spread_deg": spread},
        "table2": table2,
        "fields": fields,
        "turn_penalty_sensitivity": sensitivity,
        "fields_median": {"steering_ratio": ms, "distance_ratio": md, "steering_cost_ratio": mc, "count": dr.len()},
        "fields_median_tangent_rule": {"steering_ratio": tms, "distance_ratio": tmd, "steering_cost_ratio": tmc, "count": tdr.len()},
        "dynamic": dynamic,
        "fit": fit,
        "grid_units": units.units.len(),
        "grid_units_missing": units.missing,
    });
    Ok(Outputs {
        results,
        report: r,
        figures,
    })
}

/// Writes the outputs into `dir` (report.md, results.json, figures/).
pub fn write_outputs(o: &Outputs, dir: &Path) -> Result<()> {
    let figs = dir.join("figures");
    crate::write::create_dir(&figs)?;
    crate::write::write_file(&dir.join("report.md"), &o.report)?;
    crate::write::write_file(
        &dir.join("results.json"),
        serde_json::to_string_pretty(&o.results)? + "\n",
    )?;
    for (name, svg) in &o.figures {
        crate::write::write_file(&figs.join(name), svg)?;
    }
    Ok(())
}

pub fn run(args: ExperimentsArgs) -> Result<ExitCode> {
    let lib = cgtc_cells::default_library()?;
    let o = run_all(&lib)?;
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
