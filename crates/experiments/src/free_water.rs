//! Table 1 and Fig. 23: free water toward a destination at the paper's bearing "37°" (the grid
//! node (3 R, 4 R), bearing 36.87°; see [`crate::table1`]). Table 1's five rudder commands from
//! ten initial headings are computed twice: the paper's way ([`crate::table1`], the table
//! compared with the paper's), and by our planner's step rule with the fitted relational
//! functions (eq. 8 solved at the cell's end). Fig. 23 draws the paths with the cells
//! themselves beside the grid baseline's from the three headings it can start on.
//!
//! Public, as every experiment's module is: its `run` and result types are named through it
//! (`free_water::run`, `free_water::Table1Row`).

use std::fmt::Write as _;

use cgtc_planner::Scenario;
use cgtc_planner::{
    Destination, GridPlanner, OwnShip, Plan, PlanContext, PlannerSettings, Relations,
};
use cgtc_plot::{padded_extent, Figure, Style};
use serde_json::{json, Value};

use crate::common::{status_name, track_points};
use crate::lead_in::{lead_in_sweep, LeadInRow, LEAD_IN_S};
use crate::paper::{paper_theta, PAPER_TABLE1};
use crate::table1::{
    free_water_bearing_deg, CommandShape, DistanceRow, PaperProcedure, FREE_WATER_DESTINATION_R,
    SWEEP_DISTANCES_R,
};
use crate::{Context, Result};
/// Arrival tolerance of the free-water destination (m).
const ARRIVAL_TOLERANCE_M: f64 = 300.0;
/// The initial headings the grid baseline can start on (deg).
const GRID_HEADINGS_DEG: [f64; 3] = [0.0, 45.0, 90.0];
/// Tolerance of the root θ(α₀) = 0 (deg).
const ALPHA0_TOLERANCE_DEG: f64 = 1e-9;

/// Free water from `heading_deg` toward [`FREE_WATER_DESTINATION_R`] × `radius_m`, with the
/// heading-to-rudder `relations` given.
pub fn free_water_scenario(heading_deg: f64, radius_m: f64, relations: Relations) -> Scenario {
    let mut settings = PlannerSettings::default();
    settings.relations = relations;
    Scenario {
        name: format!("free water from {heading_deg}°"),
        description: String::new(),
        origin: None,
        own_ship: OwnShip {
            vessel: crate::VESSEL.into(),
            x_east_m: 0.0,
            y_north_m: 0.0,
            heading_deg,
            speed_mps: None,
            domain_radius_m: Some(radius_m),
        },
        destination: Destination {
            x_east_m: FREE_WATER_DESTINATION_R.0 * radius_m,
            y_north_m: FREE_WATER_DESTINATION_R.1 * radius_m,
            arrival_tolerance_m: ARRIVAL_TOLERANCE_M,
        },
        obstacles: Vec::new(),
        polygons: Vec::new(),
        ships: Vec::new(),
        settings,
    }
}

/// One plan from one initial heading.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct HeadingPlan {
    /// The initial heading (deg).
    pub initial_heading_deg: f64,
    /// The plan.
    pub plan: Plan,
}

/// One row of Table 1.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Table1Row {
    /// The initial heading (deg).
    pub initial_heading_deg: f64,
    /// Our first (up to) five command rudder angles (deg).
    pub rudder_deg: Vec<f64>,
    /// The paper's five (deg).
    pub paper_rudder_deg: [f64; 5],
    /// The plan (fitted relations) the commands come from.
    pub plan: Plan,
}

/// Table 1 and Fig. 23.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct FreeWater {
    /// The cell radius R (m) of the library planned with.
    pub radius_m: f64,
    /// The destination's distance (m): |[`FREE_WATER_DESTINATION_R`]| × R.
    pub distance_m: f64,
    /// Table 1 computed the paper's way (the table compared with the paper's).
    pub procedure: PaperProcedure,
    /// The paper's way toward destinations at the distances [`SWEEP_DISTANCES_R`] on the same
    /// bearing (the paper gives no distance).
    pub distance_sweep: Vec<DistanceRow>,
    /// The paper's way with cells whose rudder order comes after a straight lead-in
    /// ([`LEAD_IN_S`]): where in the cell the turn happens, which Fig. 13 does not hold.
    pub lead_in: Vec<LeadInRow>,
    /// The library's hold time (s) and rule 1's end yaw-rate tolerance |r| L/U, for the
    /// lead-in table.
    pub hold_and_yaw_tolerance: (f64, f64),
    /// Table 1 by our planner's step rule with the fitted relations (eq. 8), one row per
    /// initial heading 0°, 10°, …, 90°.
    pub table1: Vec<Table1Row>,
    /// How the step rule's commands behave.
    pub shape: CommandShape,
    /// The fitted δ(θ = 0) (deg).
    pub neutral_rudder_deg: f64,
    /// δ(α₀) of the fitted δ(α), where the fitted θ(α₀) = 0 (deg): eq. 8's neutral rudder.
    pub neutral_rudder_eq8_deg: f64,
    /// Residual std (deg) of the fitted θ(α).
    pub theta_of_alpha_residual_std_deg: f64,
    /// Residual std (deg) of the fitted δ(α).
    pub delta_of_alpha_residual_std_deg: f64,
    /// Our cells' heading change at δ = 7° (deg), beside the paper's Fig. 13.
    pub theta_at_7_deg: f64,
    /// Fig. 23 (c): the circle grid with the cells themselves (default relations), from every
    /// Table 1 heading.
    pub cell_plans: Vec<HeadingPlan>,
    /// The largest |δ| after the first command over [`FreeWater::cell_plans`] (deg).
    pub later_max_rudder_deg: f64,
    /// Fig. 23 (b): the grid baseline from 0°, 45° and 90°.
    pub grid_plans: Vec<HeadingPlan>,
    /// The circle grid from the grid's three headings (the Fig. 23 table).
    pub circle_at_grid_headings: Vec<HeadingPlan>,
    /// Fig. 23 (a): the shortest 8-connected grid-node path, diagonal first (x east, y north, m).
    pub no_dynamics_path: Vec<(f64, f64)>,
    /// The destination (x east, y north, m).
    pub destination_m: (f64, f64),
    /// Its arrival tolerance (m).
    pub arrival_tolerance_m: f64,
    /// Distance from the destination to the grid node the grid planner must reach (m).
    pub node_offset_m: f64,
}

/// Plans Table 1 and Fig. 23.
pub fn run(ctx: &Context) -> Result<FreeWater> {
    let lib = &ctx.library;
    let radius = ctx.radius_m();
    let plan = |h: f64, relations: Relations, origin: &str| -> Result<Plan> {
        let s = free_water_scenario(h, radius, relations);
        Ok(PlanContext::new(s, lib.clone(), origin)?
            .step_rule()
            .plan()?)
    };
    let neutral_rudder_deg = lib.fits().delta_of_theta.eval(0.0);
    // The neutral rudder of eq. 8 with the fitted θ(α), δ(α): δ(α₀) where θ(α₀) = 0.
    let (a_lo, a_hi) = lib.fits().theta_of_alpha.fit.domain;
    let alpha0 = cgtc_fit::find_root(
        |a| lib.fits().theta_of_alpha.eval(a),
        a_lo,
        a_hi,
        ALPHA0_TOLERANCE_DEG,
    )
    .unwrap_or(f64::NAN);
    let mut table1 = Vec::new();
    for (h, paper) in PAPER_TABLE1 {
        let plan = plan(h, Relations::Fitted, "table 1")?;
        table1.push(Table1Row {
            initial_heading_deg: h,
            rudder_deg: plan.steps.iter().take(5).map(|s| s.rudder_deg).collect(),
            paper_rudder_deg: paper,
            plan,
        });
    }
    let headings: Vec<f64> = table1.iter().map(|r| r.initial_heading_deg).collect();
    let commands: Vec<Vec<f64>> = table1.iter().map(|r| r.rudder_deg.clone()).collect();
    let mut cell_plans = Vec::new();
    for (h, _) in PAPER_TABLE1 {
        cell_plans.push(HeadingPlan {
            initial_heading_deg: h,
            plan: plan(h, Relations::Cells, "fig 23")?,
        });
    }
    let later_max_rudder_deg = cell_plans
        .iter()
        .flat_map(|p| p.plan.steps.iter().skip(1).map(|s| s.rudder_deg.abs()))
        .fold(0.0, f64::max);

    // Fig. 23: (a) without dynamics, (b) grid (0, 45, 90), (c) circle grid (0…90).
    let s0 = free_water_scenario(0.0, radius, Relations::Cells);
    let dest = (s0.destination.x_east_m, s0.destination.y_north_m);
    let gi = (dest.0 / radius).round() as i32;
    let gj = (dest.1 / radius).round() as i32;
    let diag = gi.min(gj);
    let no_dynamics_path = vec![
        (0.0, 0.0),
        (f64::from(diag) * radius, f64::from(diag) * radius),
        (f64::from(gi) * radius, f64::from(gj) * radius),
    ];
    let mut grid_plans = Vec::new();
    let mut circle_at_grid_headings = Vec::new();
    for h in GRID_HEADINGS_DEG {
        let s = free_water_scenario(h, radius, Relations::Cells);
        let p = PlanContext::new(s, lib.clone(), "fig 23")?;
        grid_plans.push(HeadingPlan {
            initial_heading_deg: h,
            plan: GridPlanner::new(p.scenario(), p.vessel(), &ctx.units, "fig 23")?.plan()?,
        });
        circle_at_grid_headings.push(HeadingPlan {
            initial_heading_deg: h,
            plan: plan(h, Relations::Cells, "fig 23")?,
        });
    }
    Ok(FreeWater {
        radius_m: radius,
        distance_m: FREE_WATER_DESTINATION_R.0.hypot(FREE_WATER_DESTINATION_R.1) * radius,
        procedure: crate::table1::run(lib, radius)?,
        distance_sweep: crate::table1::distance_sweep(lib, radius, &SWEEP_DISTANCES_R)?,
        lead_in: lead_in_sweep(
            lib,
            &ctx.vessel,
            (
                FREE_WATER_DESTINATION_R.0 * radius,
                FREE_WATER_DESTINATION_R.1 * radius,
            ),
            &LEAD_IN_S,
        )?,
        hold_and_yaw_tolerance: (lib.hold_time_s(), lib.settings().tolerances.yaw_rate_nd),
        shape: CommandShape::of(&headings, &commands),
        table1,
        neutral_rudder_deg,
        neutral_rudder_eq8_deg: lib.fits().delta_of_alpha.eval(alpha0),
        theta_of_alpha_residual_std_deg: lib.fits().theta_of_alpha.fit.residual_std,
        delta_of_alpha_residual_std_deg: lib.fits().delta_of_alpha.fit.residual_std,
        theta_at_7_deg: lib
            .interpolate(7.0)
            .map_or(f64::NAN, |c| c.heading_change_deg),
        cell_plans,
        later_max_rudder_deg,
        grid_plans,
        circle_at_grid_headings,
        no_dynamics_path,
        destination_m: dest,
        arrival_tolerance_m: s0.destination.arrival_tolerance_m,
        node_offset_m: ((f64::from(gi) * radius - dest.0).powi(2)
            + (f64::from(gj) * radius - dest.1).powi(2))
        .sqrt(),
    })
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

impl FreeWater {
    /// The report's sections "Table 1" and "Fig. 23".
    pub fn report(&self) -> String {
        self.table1_report() + &self.fig23_report()
    }

    /// The report's section "Table 1".
    pub fn table1_report(&self) -> String {
        let mut r = String::new();
        let p = &self.procedure;
        let bearing = free_water_bearing_deg();
        // How far off the printed first commands the paper's cubic is at the printed 37°.
        let off_at_37 = PAPER_TABLE1
            .iter()
            .map(|(h, d)| (p.paper_delta_of_theta.eval(37.0 - h) - d[0]).abs())
            .fold(f64::INFINITY, f64::min);
        let _ = writeln!(r, "## Table 1: command rudder angles toward a destination at bearing 37°\n\nComputed as the paper's numbers show it computed them (`cgtc_experiments::table1`): each cell is asked to turn by the destination's bearing from its start less the heading, and a least-squares cubic δ(θ) through the library's twelve cells at the Fig. 13 rudder angles (the paper's library) turns that into the command; the cell for the command is then laid at the ship's pose, so the ship's own response decides where the next step starts. The destination is the grid node (3 R, 4 R) = ({:.0} m, {:.0} m), bearing atan2(3, 4) = {bearing:.2}° (the paper's \"37°\"), {:.0} m away: with the paper's own cubic through its Fig. 13, the bearing from the start reproduces every printed first command to {:.1e}° (at 37.00° they would be off by {off_at_37:.3}° or more), so the paper aimed each cell from its start, on that bearing. The paper gives no distance; 5 R is the nearest grid node on the bearing, fixed before comparing. Ours, with the paper's in brackets; *first* marks a first command within 10 % of the paper's (or 0.3°), *second* a second within 0.5°:\n\n| initial heading | δ1 | δ2 | δ3 | δ4 | δ5 | first | second |\n|---|---|---|---|---|---|---|---|", p.destination_m.0, p.destination_m.1, self.distance_m, p.paper_first_check_deg());
        for row in &p.rows {
            let cells: Vec<String> = (0..5)
                .map(|k| {
                    format!(
                        "{:.4} ({:.4})",
                        row.rudder_deg[k] + 0.0,
                        row.paper_rudder_deg[k]
                    )
                })
                .collect();
            let _ = writeln!(
                r,
                "| {}° | {} | {} | {} |",
                row.initial_heading_deg,
                cells.join(" | "),
                yes(row.first_within()),
                yes(row.second_within())
            );
        }
        let sum = p.summary();
        let (first, second) = (sum.first_within_count, sum.second_within_count);
        // Where 10 % of the paper's command is more than the 0.3° floor.
        let floor_ratio =
            crate::table1::FIRST_COMMAND_FLOOR_DEG / crate::table1::FIRST_COMMAND_FRACTION;
        let worst_first_ratio = p
            .rows
            .iter()
            .filter(|r| r.paper_rudder_deg[0].abs() >= floor_ratio)
            .map(|r| (r.rudder_deg[0] / r.paper_rudder_deg[0] - 1.0).abs())
            .fold(0.0, f64::max);
        let row0 = &p.rows[0];
        // Where the fifth commands are issued: the distances to go, smallest and largest.
        let (fifth_lo, fifth_hi) = sum.fifth_distance_to_go_m;
        let paper_second_asked = p
            .paper_delta_of_theta
            .invert(row0.paper_rudder_deg[1], -90.0, 90.0)
            .unwrap_or(f64::NAN);
        let paper_first_turn = crate::paper::paper_theta_linear(row0.paper_rudder_deg[0]);
        // Where the paper's first cell from 0° must end for its second command: the central
        // angle that puts the destination that far off its end heading.
        let paper_alpha = crate::table1::central_angle_for_asked_deg(
            row0.initial_heading_deg,
            paper_first_turn,
            paper_second_asked,
            p.destination_m,
            self.radius_m,
        )
        .unwrap_or(f64::NAN);
        let (ours, paper) = (&p.shape, CommandShape::paper());
        let between = |c: Option<(f64, f64)>| {
            c.map_or("— (no sign change)".to_string(), |(a, b)| {
                format!("{a}° and {b}°")
            })
        };
        let _ = writeln!(r, "\nThe identified ship was fitted to the first and second commands of this table together with Fig. 13 (`docs/vessels.md`), so their agreement is the fit's; the third to fifth commands are not fitted and are the model's own. First command within the bar at {first} of 10 initial headings (largest relative difference where the paper\'s command exceeds {floor_ratio:.0}°: {:.1} %; largest absolute difference {:.3}°); second within 0.5° at {second} of 10 (largest difference {:.3}°). The second command corrects what the first cell left: from 0° our first cell turns {:.2}° of the {:.2}° asked (the cubic's error there; its central angle is {:.2}°), and from its end the second cell is asked {:.2}°, the miss plus the destination's bearing change seen from the cell's end. The paper's second command from 0° asks its cubic for {:.2}°, though its Fig. 13 read linearly gives its ship {:.2}° for its first command: for that, its first cell must end at a central angle of {paper_alpha:.2}° (α/θ = {:.3}; ours {:.3}), farther off the line to the destination than ours, i.e. its cells turn later within the cell — which Fig. 13, holding θ only, cannot tell (the paper's α relation, Fig. 16, is not printed). Shape: δ1 changes sign between initial headings {} (the paper: between {}); |δ2| < |δ1| from every initial heading: {}; the distance to the settled value shrinking at every step until it is inside the settled band, from every heading: {} (the paper's: {}); the fifth commands lie between {:+.3}° and {:+.3}° where the paper's lie between {:+.3}° and {:+.3}°. Our later commands do not settle: the heading change asked rises again from the third command on (from 0°: {:.2}°, {:.2}°, {:.2}°), because the first turn left the ship to the side of the line to the destination and the bearing of a destination {:.0}–{:.0} m ahead (where the fifth commands are issued) swings faster as it comes near. Our ship goes straight at δ = 0 exactly (the MMG model has no propeller side force), so nothing holds our commands below zero, where the paper's stay (its cubic δ(θ) through Fig. 13 gives {:+.3}° at θ = 0).\n", 100.0 * worst_first_ratio, sum.worst_first_deg, sum.worst_second_deg, row0.first_cell_deg.0, row0.asked_deg[0], row0.first_cell_deg.1, row0.asked_deg[1], paper_second_asked, paper_first_turn, paper_alpha / paper_first_turn, row0.first_cell_deg.1 / row0.first_cell_deg.0, between(ours.first_command_sign_change_between_deg), between(paper.first_command_sign_change_between_deg), yes(ours.second_smaller_than_first), yes(ours.shrinks_toward_settled_value), yes(paper.shrinks_toward_settled_value), ours.fifth_command_min_deg, ours.fifth_command_max_deg, paper.fifth_command_min_deg, paper.fifth_command_max_deg, row0.asked_deg[2], row0.asked_deg[3], row0.asked_deg[4], fifth_lo, fifth_hi, p.paper_delta_of_theta.eval(0.0));
        r += &self.distance_report();
        r += &self.lead_in_report();
        let _ = writeln!(r, "### The same by our planner's step rule (eq. 8, fitted relations)\n\nThe planner solves eq. 8 for the cell that ends looking at the destination (its bearing from the cell's *end*), with the library's fitted relations of selected degree, from the same start and toward the same destination. Ours, with the paper's in brackets:\n\n| initial heading | δ1 | δ2 | δ3 | δ4 | δ5 |\n|---|---|---|---|---|---|");
        for row in &self.table1 {
            let cells: Vec<String> = (0..5)
                .map(|k| match row.rudder_deg.get(k) {
                    Some(x) => format!("{:.4} ({:.4})", x + 0.0, row.paper_rudder_deg[k]),
                    None => format!("— ({:.4})", row.paper_rudder_deg[k]),
                })
                .collect();
            let _ = writeln!(
                r,
                "| {}° | {} |",
                row.initial_heading_deg,
                cells.join(" | ")
            );
        }
        let (ours, paper) = (&self.shape, CommandShape::paper());
        let between = |c: Option<(f64, f64)>| {
            c.map_or("— (no sign change)".to_string(), |(a, b)| {
                format!("{a}° and {b}°")
            })
        };
        let (neutral, neutral_eq8) = (self.neutral_rudder_deg, self.neutral_rudder_eq8_deg);
        let later_max = self.later_max_rudder_deg;
        let d1 = self
            .table1
            .first()
            .and_then(|row| row.rudder_deg.first())
            .copied()
            .unwrap_or(0.0);
        let paper_d1 = PAPER_TABLE1[0].1[0];
        let arrivals = self
            .table1
            .iter()
            .filter(|row| {
                row.plan
                    .steps
                    .get(4)
                    .is_some_and(|st| st.reason == cgtc_planner::StepReason::Arrival)
            })
            .count();
        let _ = writeln!(r, "\nShape of the step rule's commands: δ1 changes sign between initial headings {} (the paper: between {}); |δ2| < |δ1| from every initial heading: {}. The fifth step is the planner's arrival from {arrivals} of the 10 headings: once the destination is within R plus the arrival tolerance, the planner takes the library cell of smallest |δ| whose track passes the destination within the tolerance (δ = 0 here), so the fifth commands say nothing of a settled value. The fitted relations' own neutral rudder, for reference: δ(θ = 0) = {neutral:.3}° and δ(α₀) = {neutral_eq8:.3}° where θ(α₀) = 0 (residual std of the fitted θ(α) and δ(α): {:.2}° and {:.2}°); our cells go straight at δ = 0 exactly. With the planner's default `relations: Cells` it inverts the cells themselves, and the largest command after the first, over all ten initial headings, is {later_max:.4}°. From 0° the step rule's first command is {:.2}° against the paper's {:.2}° (the paper's way, above: {:.2}°): eq. 8 aims the cell from its end, which lies to the left of the line to the destination, so it asks for more turn than the bearing from the start (Fig. 13: at 7° the paper's cells turn {:.1}°, ours {:.1}°).\n", between(ours.first_command_sign_change_between_deg), between(paper.first_command_sign_change_between_deg), yes(ours.second_smaller_than_first), self.theta_of_alpha_residual_std_deg, self.delta_of_alpha_residual_std_deg, d1, paper_d1, self.procedure.rows[0].rudder_deg[0], paper_theta(7.0), self.theta_at_7_deg);
        r
    }

    /// The report's subsection on the destination's distance.
    fn distance_report(&self) -> String {
        let mut r = String::new();
        let paper_fifth = CommandShape::paper().fifth_max_abs_deg();
        let tol = self.arrival_tolerance_m;
        let _ = writeln!(r, "### The destination's distance, which the paper does not give\n\nThe same procedure toward destinations on the same bearing at other distances (`cgtc_experiments::table1::distance_sweep`; distances in R; the fifth commands and the distances to go where they are issued, over the ten initial headings; *inside* marks a fifth command issued within the free-water arrival tolerance of {tol:.0} m, where a planner would already have arrived):\n\n| distance (R) | first within the bar | second within 0.5° | second missed at | largest second difference (°) | fifth commands (°) | fifth issued at (m to go) |\n|---|---|---|---|---|---|---|");
        let inside = |row: &DistanceRow| row.summary.fifth_distance_to_go_m.0 < tol;
        for row in &self.distance_sweep {
            let s = &row.summary;
            let missed: Vec<String> = s
                .second_missed_at_deg
                .iter()
                .map(|h| format!("{h}°"))
                .collect();
            let missed = if missed.is_empty() {
                "—".to_string()
            } else {
                missed.join(", ")
            };
            let _ = writeln!(
                r,
                "| {:.1} | {} / 10 | {} / 10 | {missed} | {:.3} | {:+.3} … {:+.3} | {:.0} … {:.0}{} |",
                row.distance_r,
                s.first_within_count,
                s.second_within_count,
                s.worst_second_deg,
                s.fifth_range_deg.0,
                s.fifth_range_deg.1,
                s.fifth_distance_to_go_m.0,
                s.fifth_distance_to_go_m.1,
                if inside(row) { " (inside)" } else { "" }
            );
        }
        // The distances are in increasing order (`SWEEP_DISTANCES_R`, tested); the crossings
        // are reported as the interval between two neighbouring rows.
        let rows = &self.distance_sweep;
        let all_second = |row: &DistanceRow| row.summary.second_within_count == 10;
        let small_fifth = |row: &DistanceRow| row.summary.fifth_max_abs_deg() <= paper_fifth;
        let mut text = String::new();
        // The farthest row with every second command within the bar, and the row after it.
        if let Some(k) = rows.iter().rposition(all_second) {
            let row = &rows[k];
            text += &format!(
                "All ten second commands are within 0.5° up to {:.1} R",
                row.distance_r
            );
            if let Some(next) = rows.get(k + 1) {
                text += &format!(" (not at {:.1} R)", next.distance_r);
            }
            text += &format!(", where the fifth commands are {:+.3}° to {:+.3}°, issued {:.0}–{:.0} m from the destination{}.", row.summary.fifth_range_deg.0, row.summary.fifth_range_deg.1, row.summary.fifth_distance_to_go_m.0, row.summary.fifth_distance_to_go_m.1, if inside(row) { ", inside the arrival tolerance" } else { "" });
        } else {
            text += "No distance of the sweep brings all ten second commands within 0.5°.";
        }
        text += &format!(" The paper's fifth commands are all within {paper_fifth:.3}° of zero.");
        match rows.iter().position(small_fifth) {
            Some(k) => {
                let row = &rows[k];
                text += &format!(" Ours are that small from {:.1} R on", row.distance_r);
                if k > 0 {
                    text += &format!(" (not at {:.1} R)", rows[k - 1].distance_r);
                }
                text += &format!(
                    ", where {} of the ten second commands are within 0.5°.",
                    row.summary.second_within_count
                );
            }
            None => text += " No distance of the sweep makes all ours that small.",
        }
        let both = rows.iter().any(|row| all_second(row) && small_fifth(row));
        text += if both {
            " Some distance of the sweep gives both."
        } else {
            " No distance of the sweep gives both."
        };
        // The trend, stated only where the rows show it: outside the arrival tolerance, the
        // largest second difference never falls and the largest |fifth| never rises with the
        // distance.
        let outside: Vec<&DistanceRow> = rows.iter().filter(|row| !inside(row)).collect();
        let seconds_grow = outside
            .windows(2)
            .all(|w| w[1].summary.worst_second_deg >= w[0].summary.worst_second_deg);
        let fifths_shrink = outside
            .windows(2)
            .all(|w| w[1].summary.fifth_max_abs_deg() <= w[0].summary.fifth_max_abs_deg());
        if seconds_grow && fifths_shrink && outside.len() > 1 {
            text += &format!(" Beyond the arrival tolerance ({:.1} R on), the farther the destination, the larger the largest second difference and the smaller the fifth commands, row by row.", outside[0].distance_r);
        }
        let _ = writeln!(r, "\n{text}\n");
        r
    }

    /// The report's subsection on where in the cell the turn happens.
    fn lead_in_report(&self) -> String {
        let (hold, tol) = self.hold_and_yaw_tolerance;
        crate::lead_in::report(&self.lead_in, &self.procedure, hold, tol)
    }

    /// `results.json`'s `table1_lead_in`: the paper's way with a lead-in before the rudder order.
    pub fn lead_in_json(&self) -> Value {
        crate::lead_in::json(&self.lead_in)
    }

    /// The report's section "Fig. 23".
    pub fn fig23_report(&self) -> String {
        let mut r = String::new();
        let _ = writeln!(r, "## Fig. 23: paths in free water\n\n![Fig. 23](figures/fig23-paths.svg)\n\n| initial heading | grid: distance (m) / steering | circle grid: distance (m) / steering |\n|---|---|---|");
        for (g, c) in self.grid_plans.iter().zip(&self.circle_at_grid_headings) {
            let (g, h, c) = (&g.plan.summary, g.initial_heading_deg, &c.plan.summary);
            let cs = format!("{:.0} / {}", c.distance_m, c.steering_count);
            let _ = writeln!(
                r,
                "| {h}° | {:.0} / {} | {cs} |",
                g.distance_m, g.steering_count
            );
        }
        let _ = writeln!(r, "\nThe grid planner can start only on 0°, 45° and 90° and must reach a grid node (here {:.0} m from the destination); the circle grid starts on any heading and aims at the destination itself.\n", self.node_offset_m);
        r
    }

    /// Fig. 23: the three kinds of path in free water.
    pub fn figures(&self) -> Vec<(String, String)> {
        let (dest, tol) = (self.destination_m, self.arrival_tolerance_m);
        let (mut xs, mut ys): (Vec<f64>, Vec<f64>) = self.no_dynamics_path.iter().copied().unzip();
        xs.extend([dest.0 - tol, dest.0 + tol]);
        ys.extend([dest.1 - tol, dest.1 + tol]);
        for p in self.grid_plans.iter().chain(&self.cell_plans) {
            for (x, y) in track_points(&p.plan) {
                xs.push(x);
                ys.push(y);
            }
        }
        let (x_range, y_range) = padded_extent(&xs, &ys, self.radius_m);
        let mut f = Figure::new(760.0, 680.0, x_range, y_range, true);
        f.labels(
            "Fig. 23: (a) without dynamics, (b) grid based, (c) circle grid",
            "east (m)",
            "north (m)",
        );
        f.polyline(&self.no_dynamics_path, Style::dashed("#000", 1.5));
        f.legend(
            "#000",
            "(a) without dynamics: grid nodes joined by straight lines",
        );
        for g in &self.grid_plans {
            f.polyline(&track_points(&g.plan), Style::line("#ff7f0e", 1.5));
        }
        f.legend("#ff7f0e", "(b) grid based, initial heading 0°, 45°, 90°");
        for p in &self.cell_plans {
            f.polyline(&track_points(&p.plan), Style::line("#1f77b4", 1.2));
        }
        f.legend(
            "#1f77b4",
            "(c) circle grid, initial heading 0°, 10°, …, 90°",
        );
        f.circle(dest.0, dest.1, tol, Style::line("#2ca02c", 1.2));
        vec![("fig23-paths.svg".into(), f.to_svg())]
    }

    /// `results.json`'s `table1`: Table 1 computed the paper's way.
    pub fn table1_json(&self) -> Value {
        Value::Array(
            self.procedure
                .rows
                .iter()
                .map(|row| json!({"initial_heading_deg": row.initial_heading_deg, "rudder_deg": row.rudder_deg, "paper_rudder_deg": row.paper_rudder_deg, "asked_heading_change_deg": row.asked_deg, "first_within_10_percent_or_0_3_deg": row.first_within(), "second_within_0_5_deg": row.second_within()}))
                .collect(),
        )
    }

    /// `results.json`'s `table1_distance_sweep`: the paper's way at other destination distances.
    pub fn distance_sweep_json(&self) -> Value {
        Value::Array(
            self.distance_sweep
                .iter()
                .map(|row| {
                    let s = &row.summary;
                    json!({"distance_r": row.distance_r, "first_within_count": s.first_within_count, "second_within_count": s.second_within_count, "second_missed_at_deg": s.second_missed_at_deg, "worst_first_deg": s.worst_first_deg, "worst_second_deg": s.worst_second_deg, "fifth_range_deg": [s.fifth_range_deg.0, s.fifth_range_deg.1], "fifth_distance_to_go_m": [s.fifth_distance_to_go_m.0, s.fifth_distance_to_go_m.1]})
                })
                .collect(),
        )
    }

    /// `results.json`'s `table1_step_rule`: Table 1 by the planner's step rule (eq. 8).
    pub fn table1_step_rule_json(&self) -> Value {
        Value::Array(
            self.table1
                .iter()
                .map(|row| json!({"initial_heading_deg": row.initial_heading_deg, "rudder_deg": row.rudder_deg, "paper_rudder_deg": row.paper_rudder_deg, "status": status_name(&row.plan)}))
                .collect(),
        )
    }

    /// `results.json`'s `table1_shape` (the paper's way) and `table1_step_rule_shape`.
    pub fn shape_json(&self) -> (Value, Value) {
        let one = |s: &CommandShape| json!({"first_command_sign_change_between_deg": s.first_command_sign_change_between_deg.map(|(a, b)| vec![a, b]), "second_smaller_than_first": s.second_smaller_than_first, "shrinks_toward_settled_value": s.shrinks_toward_settled_value, "settled_rudder_deg": s.settled_rudder_deg, "settled_spread_deg": s.settled_spread_deg});
        (one(&self.procedure.shape), one(&self.shape))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(commands: &[&[f64]], sign_change: Option<(f64, f64)>, shrinking: bool, toward: bool) {
        let headings: Vec<f64> = (0..commands.len()).map(|k| 10.0 * k as f64).collect();
        let commands: Vec<Vec<f64>> = commands.iter().map(|c| c.to_vec()).collect();
        let s = CommandShape::of(&headings, &commands);
        assert_eq!(
            (
                s.first_command_sign_change_between_deg,
                s.magnitude_shrinking,
                s.shrinks_toward_settled_value
            ),
            (sign_change, shrinking, toward),
            "{commands:?}"
        );
    }

    #[test]
    fn command_shapes() {
        check(&[&[2.0, 1.0, 0.5, 0.2, 0.1]], None, true, true);
        check(
            &[&[2.0, 1.0, 0.0, 0.0, 0.0], &[-2.0, -1.0, 0.0, 0.0, 0.0]],
            Some((0.0, 10.0)),
            true,
            true,
        );
        // Past the settled value and back: |δ| grows, the distance to the settled value does not.
        check(&[&[1.0, 0.1, -0.1, -0.2, -0.2]], None, false, true);
        check(&[&[1.0, 0.1, 0.5, 0.0, 0.0]], None, false, false);
    }

    #[test]
    fn the_papers_table_1_is_read_as_the_report_says() {
        let p = CommandShape::paper();
        assert_eq!(p.first_command_sign_change_between_deg, Some((30.0, 40.0)));
        assert!(!p.magnitude_shrinking && p.shrinks_toward_settled_value);
        assert_eq!(
            (p.fifth_command_max_deg, p.fifth_command_min_deg),
            (-0.146, -0.251)
        );
    }
}
