//! Where in the cell the turn happens: Table 1 the paper's way with cells whose rudder order
//! comes after a straight lead-in.
//!
//! The second commands depend on how far off the line to the destination the first cell ends,
//! i.e. on where in the cell the turn happens; Fig. 13 holds only the heading change, so it
//! cannot say. (Session 10's ship, fitted to Fig. 13 alone, ended its first cell from 0° at
//! α/θ = 0.74 and matched 8 of the 10 second commands; this module showed that a later turn is
//! what the rest need, and the identification now fits Table 1 too.) It measures what a later
//! turn does, with the one
//! change that moves the turn and leaves the ship alone: the rudder order given `lead_in_s`
//! after the cell's start (before it the ship runs straight and steady), everything else as in
//! the library (the same ship, the same hold time, the cell cut where it first crosses its
//! circle). The paper's protocol has no such lead-in (State A goes straight into the posture
//! adjustment), and a cell whose turn comes later has less of the circle left to settle in:
//! each row states the largest end yaw rate of its cells beside rule 1's tolerance.
//!
//! The cells are simulated from the pose they start at (a cell continues from the end state of
//! the one before it, which is what carried cells approximate), not taken from the library: at
//! a lead-in of 0 the commands equal the library-based procedure's to the library's
//! interpolation (tested). The same simulated procedure without a lead-in is what the
//! identification fits Table 1 with ([`table1_differences_deg`]).

use std::fmt::Write as _;

use cgtc_cells::{
    crossing_on_chord, CellLibrary, CellSettings, CellSimulator, Pose, MAX_CELL_TIME_FACTOR,
};
use cgtc_mmg::frame::{bearing_rad, deg_to_rad, rad_to_deg, wrap_180_deg};
use cgtc_mmg::{Ship, ShipState, Vessel};
use serde_json::{json, Value};

use crate::paper::PAPER_FIG13;
use crate::table1::{run_with, PaperProcedure, ProcedureSummary, Sail, FREE_WATER_DESTINATION_R};
use crate::{ExperimentError, Result};

/// The lead-ins of the report's table (s).
pub const LEAD_IN_S: [f64; 6] = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0];

/// Table 1 the paper's way with one lead-in.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LeadInRow {
    /// Time from the cell's start to the rudder order (s).
    pub lead_in_s: f64,
    /// The distance sailed straight in it (m).
    pub lead_in_m: f64,
    /// The run's figures against the paper's table.
    pub summary: ProcedureSummary,
    /// The five commands from each initial heading 0°, 10°, …, 90° (deg).
    pub commands_deg: Vec<Vec<f64>>,
    /// The first cell's central angle over its heading change, from initial heading 0°.
    pub first_alpha_over_theta: f64,
    /// RMS of θ − θ paper over the twelve Fig. 13 cells (deg).
    pub fig13_rms_deg: f64,
    /// The largest |θ − θ paper| of them (deg).
    pub fig13_worst_deg: f64,
    /// The largest end yaw rate |r| L/U of the twelve Fig. 13 cells (sailed from steady
    /// straight running): rule 1's measure.
    pub max_end_yaw_nd: f64,
}

/// The cells with a lead-in, simulated.
struct LeadInSail<'a> {
    cs: &'a CellSimulator,
    range_deg: (f64, f64),
    hold_s: f64,
    lead_in_s: f64,
    radius_m: f64,
    speed_mps: f64,
    /// L/U (s).
    time_unit_s: f64,
    /// The end state of the last cell sailed (a cell from its end pose continues from it).
    last: Option<ShipState>,
    /// The largest end |r| L/U of the cells from steady straight running.
    max_end_yaw_nd: f64,
}

impl LeadInSail<'_> {
    /// The cell for `rudder_deg` from `start` until it crosses its circle (interpolated on the
    /// last chord, as the library cuts its cells), within the library's time limit
    /// ([`MAX_CELL_TIME_FACTOR`] R/u₀ after the release) counted from the rudder order.
    fn cell_end(&self, start: ShipState, rudder_deg: f64) -> Result<ShipState> {
        let t0 = start.t_s;
        let end_t = t0
            + self.lead_in_s
            + self.cs.release_s(rudder_deg, self.hold_s)
            + MAX_CELL_TIME_FACTOR * self.radius_m / self.speed_mps;
        let sched = self
            .cs
            .schedule(rudder_deg, self.hold_s, t0 + self.lead_in_s, end_t);
        let (x0, y0, r2) = (start.x_east_m, start.y_north_m, self.radius_m.powi(2));
        let out2 = |s: &ShipState| (s.x_east_m - x0).powi(2) + (s.y_north_m - y0).powi(2);
        let track = self
            .cs
            .simulator()
            .run_schedule_aligned_until(start, &sched, end_t, |s| out2(s) >= r2)?;
        let n = track.len();
        if n < 2 || out2(&track[n - 1]) < r2 {
            return Err(ExperimentError::LeadIn(format!(
                "a cell of rudder {rudder_deg}° with a lead-in of {} s never reached its circle",
                self.lead_in_s
            )));
        }
        Ok(crossing_on_chord(
            &track[n - 2],
            &track[n - 1],
            (x0, y0),
            self.radius_m,
        ))
    }

    fn steady(&self, pose: &Pose) -> ShipState {
        ShipState::straight(
            pose.x_east_m,
            pose.y_north_m,
            deg_to_rad(pose.heading_deg),
            self.speed_mps,
        )
    }
}

fn pose_of(s: &ShipState) -> Pose {
    Pose::new(s.x_east_m, s.y_north_m, rad_to_deg(s.heading_rad))
}

impl Sail for LeadInSail<'_> {
    fn rudder_range_deg(&self) -> (f64, f64) {
        self.range_deg
    }

    fn cell_theta_deg(&mut self, rudder_deg: f64) -> Result<f64> {
        let start = self.steady(&Pose::new(0.0, 0.0, 0.0));
        let end = self.cell_end(start, rudder_deg)?;
        self.max_end_yaw_nd = self
            .max_end_yaw_nd
            .max((end.r_radps * self.time_unit_s).abs());
        Ok(rad_to_deg(end.heading_rad - start.heading_rad))
    }

    fn sail(&mut self, from: &Pose, rudder_deg: f64) -> Result<(Pose, (f64, f64))> {
        let start = match self.last {
            Some(s)
                if s.x_east_m == from.x_east_m
                    && s.y_north_m == from.y_north_m
                    && rad_to_deg(s.heading_rad) == from.heading_deg =>
            {
                s
            }
            _ => self.steady(from),
        };
        let end = self.cell_end(start, rudder_deg)?;
        self.last = Some(end);
        let theta = rad_to_deg(end.heading_rad - start.heading_rad);
        let bearing = rad_to_deg(bearing_rad(
            &pose_of(&start).point(),
            &pose_of(&end).point(),
        ));
        let alpha = wrap_180_deg(bearing - rad_to_deg(start.heading_rad));
        Ok((pose_of(&end), (theta, alpha)))
    }
}

/// Table 1 the paper's way toward `dest` with cells of `lib`'s settings (its radius, its hold
/// time, its rudder range) for `vessel`, whose rudder order comes `lead_in_s` after the cell's
/// start; with the largest end |r| L/U of the twelve Fig. 13 cells.
pub fn procedure_with_lead_in(
    lib: &CellLibrary,
    vessel: &Vessel,
    dest: (f64, f64),
    lead_in_s: f64,
) -> Result<(PaperProcedure, f64)> {
    procedure_for(
        vessel,
        lib.settings(),
        lib.hold_time_s(),
        (lib.rudder_min_deg(), lib.rudder_max_deg()),
        dest,
        lead_in_s,
    )
}

/// [`procedure_with_lead_in`] without a library: the cell settings, the hold time (s) and the
/// rudder range (deg) given (an identification evaluates candidate ships this way).
pub fn procedure_for(
    vessel: &Vessel,
    settings: &CellSettings,
    hold_s: f64,
    rudder_range_deg: (f64, f64),
    dest: (f64, f64),
    lead_in_s: f64,
) -> Result<(PaperProcedure, f64)> {
    if !(lead_in_s.is_finite() && lead_in_s >= 0.0) {
        return Err(ExperimentError::LeadIn(format!(
            "lead_in_s must be finite and non-negative, not {lead_in_s}"
        )));
    }
    let cs = CellSimulator::new(Ship::new(vessel.clone())?, settings)?;
    let mut sail = LeadInSail {
        cs: &cs,
        range_deg: rudder_range_deg,
        hold_s,
        lead_in_s,
        radius_m: settings.radius_m,
        speed_mps: vessel.service_speed_mps,
        time_unit_s: vessel.particulars.lpp_m / vessel.service_speed_mps,
        last: None,
        max_end_yaw_nd: 0.0,
    };
    let p = run_with(&mut sail, dest)?;
    Ok((p, sail.max_end_yaw_nd))
}

/// How many of Table 1's commands from each initial heading an identification fits: the
/// first and the second. The later ones are not fitted: the paper's settle a little below zero,
/// like a ship with a neutral rudder below zero (a propeller side force, which this MMG model
/// does not have), and ours do not settle at all (the destination's bearing swings as it comes
/// near); no parameter of the identification gives a neutral rudder.
pub const FITTED_COMMANDS: usize = 2;

/// Table 1 the paper's way for a candidate ship, its cells simulated (no lead-in): ours less
/// the paper's, for the first [`FITTED_COMMANDS`] commands from each initial heading, heading by
/// heading (deg of rudder). The destination is [`FREE_WATER_DESTINATION_R`] in units of the
/// settings' radius, as in the report.
pub fn table1_differences_deg(
    vessel: &Vessel,
    settings: &CellSettings,
    hold_s: f64,
    rudder_range_deg: (f64, f64),
) -> Result<Vec<f64>> {
    let r = settings.radius_m;
    let dest = (
        FREE_WATER_DESTINATION_R.0 * r,
        FREE_WATER_DESTINATION_R.1 * r,
    );
    let (p, _) = procedure_for(vessel, settings, hold_s, rudder_range_deg, dest, 0.0)?;
    Ok(p.rows
        .iter()
        .flat_map(|row| {
            (0..FITTED_COMMANDS).map(move |k| row.rudder_deg[k] - row.paper_rudder_deg[k])
        })
        .collect())
}

/// Table 1 the paper's way toward `dest` at each lead-in of `lead_ins_s`.
pub fn lead_in_sweep(
    lib: &CellLibrary,
    vessel: &Vessel,
    dest: (f64, f64),
    lead_ins_s: &[f64],
) -> Result<Vec<LeadInRow>> {
    lead_ins_s
        .iter()
        .map(|&lead| {
            let (p, max_end_yaw_nd) = procedure_with_lead_in(lib, vessel, dest, lead)?;
            let errors: Vec<f64> = p
                .cell_theta_deg
                .iter()
                .zip(PAPER_FIG13)
                .map(|(ours, (_, paper))| ours - paper)
                .collect();
            let row0 = &p.rows[0];
            Ok(LeadInRow {
                lead_in_s: lead,
                lead_in_m: lead * vessel.service_speed_mps,
                summary: p.summary(),
                commands_deg: p.rows.iter().map(|r| r.rudder_deg.clone()).collect(),
                first_alpha_over_theta: row0.first_cell_deg.1 / row0.first_cell_deg.0,
                fig13_rms_deg: (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64)
                    .sqrt(),
                fig13_worst_deg: errors.iter().map(|e| e.abs()).fold(0.0, f64::max),
                max_end_yaw_nd,
            })
        })
        .collect()
}

/// The report's subsection on where in the cell the turn happens: `rows` beside the library's
/// own run of the procedure `library_run`, with the library's hold time and rule 1's end
/// yaw-rate tolerance.
pub(crate) fn report(
    rows: &[LeadInRow],
    library_run: &PaperProcedure,
    hold: f64,
    tol: f64,
) -> String {
    let mut r = String::new();
    let _ = writeln!(r, "### Where in the cell the turn happens, which Fig. 13 does not hold\n\nThe second commands depend on how far off the line to the destination the first cell ends, i.e. on where in the cell the turn happens, which Fig. 13 does not hold. The same procedure with cells whose rudder order comes a *lead-in* after the cell's start, the ship running straight and steady until then: the same ship, hold time ({hold:.2} s), rudder range and circle, the cells simulated from where they start (`cgtc_experiments::lead_in`). The paper's protocol has no lead-in (State A goes straight into the posture adjustment): this measures what a later turn would do, it is not our library. *End yaw rate*: the largest |r| L/U of the twelve Fig. 13 cells where they cross their circle, beside rule 1's tolerance of {tol:.0e}:\n\n| lead-in (s) | lead-in (m) | first within the bar | second within 0.5° | largest second difference (°) | fifth commands (°) | α/θ of the first cell from 0° | Fig. 13 RMS / worst (°) | end yaw rate | within rule 1 |\n|---|---|---|---|---|---|---|---|---|---|");
    for row in rows {
        let s = &row.summary;
        let _ = writeln!(
                r,
                "| {:.0} | {:.0} | {} / 10 | {} / 10 | {:.3} | {:+.3} … {:+.3} | {:.3} | {:.2} / {:.2} | {:.2e} | {} |",
                row.lead_in_s,
                row.lead_in_m,
                s.first_within_count,
                s.second_within_count,
                s.worst_second_deg,
                s.fifth_range_deg.0,
                s.fifth_range_deg.1,
                row.first_alpha_over_theta,
                row.fig13_rms_deg,
                row.fig13_worst_deg,
                row.max_end_yaw_nd,
                if row.max_end_yaw_nd <= tol { "yes" } else { "no" }
            );
    }
    let mut text = String::new();
    if let Some(zero) = rows.iter().find(|row| row.lead_in_s == 0.0) {
        let diff = zero
            .commands_deg
            .iter()
            .zip(&library_run.rows)
            .flat_map(|(a, row)| a.iter().zip(&row.rudder_deg).map(|(x, y)| (x - y).abs()))
            .fold(0.0, f64::max);
        text += &format!("At a lead-in of 0 the commands are those of the table above to {diff:.1e}° (simulated cells against the library's interpolated ones). ");
    }
    let ok = |row: &&LeadInRow| row.max_end_yaw_nd <= tol;
    let zero_matches = rows
        .iter()
        .any(|row| row.lead_in_s == 0.0 && row.summary.second_within_count == 10 && ok(&row));
    if zero_matches {
        text += "Without a lead-in (the paper's protocol, our library) all ten second commands are within 0.5° already.";
        // Stated only where the rows show it.
        let monotone = rows.windows(2).all(|w| {
            w[1].lead_in_s > w[0].lead_in_s
                && w[1].first_alpha_over_theta < w[0].first_alpha_over_theta
                && w[1].max_end_yaw_nd > w[0].max_end_yaw_nd
        });
        if monotone {
            text +=
                " A later turn lowers the first cell's α/θ and raises the end yaw rate row by row.";
        }
        if let Some(row) = rows.iter().find(|row| !ok(row)) {
            text += &format!(" From a lead-in of {:.0} s the cells cross their circle still turning beyond rule 1's tolerance.", row.lead_in_s);
        }
    } else {
        match rows
            .iter()
            .find(|row| row.summary.second_within_count == 10)
        {
            Some(row) => {
                text += &format!("The smallest lead-in of the table with all ten second commands within 0.5° is {:.0} s ({:.0} m sailed straight), where the first cell's α/θ is {:.3} and θ(δ) still fits Fig. 13 (RMS {:.2}°); its cells end turning at |r| L/U up to {:.2e}, {:.1} × rule 1's tolerance{}.", row.lead_in_s, row.lead_in_m, row.first_alpha_over_theta, row.fig13_rms_deg, row.max_end_yaw_nd, row.max_end_yaw_nd / tol, if ok(&row) { "" } else { ", so the library would refuse them" });
            }
            None => text += "No lead-in of the table brings all ten second commands within 0.5°.",
        }
        match rows.iter().rfind(ok) {
            Some(row) if row.lead_in_s == 0.0 => {
                text += " Of the table's lead-ins only 0 keeps the cells within rule 1.";
            }
            Some(row) => {
                text += &format!(" The longest lead-in within rule 1 is {:.0} s, with {} of 10 second commands within 0.5°.", row.lead_in_s, row.summary.second_within_count);
            }
            None => text += " No lead-in of the table keeps the cells within rule 1.",
        }
    }
    let _ = writeln!(r, "\n{text}\n");
    r
}

/// `results.json`'s `table1_lead_in`.
pub(crate) fn json(rows: &[LeadInRow]) -> Value {
    Value::Array(
            rows
                .iter()
                .map(|row| {
                    let s = &row.summary;
                    json!({"lead_in_s": row.lead_in_s, "lead_in_m": row.lead_in_m, "first_within_count": s.first_within_count, "second_within_count": s.second_within_count, "second_missed_at_deg": s.second_missed_at_deg, "worst_second_deg": s.worst_second_deg, "first_alpha_over_theta": row.first_alpha_over_theta, "fig13_rms_deg": row.fig13_rms_deg, "fig13_worst_deg": row.fig13_worst_deg, "max_end_yaw_rate_nd": row.max_end_yaw_nd, "fifth_range_deg": [s.fifth_range_deg.0, s.fifth_range_deg.1], "second_commands_deg": row.commands_deg.iter().map(|c| c[1]).collect::<Vec<f64>>()})
                })
                .collect(),
        )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table1::run_toward;

    fn setup() -> (CellLibrary, Vessel) {
        let lib = cgtc_cells::default_library().expect("library");
        let vessel = Vessel::bundled(lib.vessel()).expect("vessel");
        (lib, vessel)
    }

    #[test]
    fn without_a_lead_in_the_simulated_cells_give_the_librarys_table() {
        // A second method for the same numbers: cells simulated from where they start against
        // the library's interpolated cells laid with their carried end states. They differ by
        // the library's interpolation between its cells (commands measured 1.2e-3° apart at most).
        let (lib, vessel) = setup();
        let dest = (1800.0, 2400.0);
        let (sim, _) = procedure_with_lead_in(&lib, &vessel, dest, 0.0).expect("simulated");
        let table = run_toward(&lib, dest).expect("library");
        for (a, b) in sim.rows.iter().zip(&table.rows) {
            for (x, y) in a.rudder_deg.iter().zip(&b.rudder_deg) {
                assert!(
                    (x - y).abs() < 2e-3,
                    "{}°: {x} vs {y}",
                    a.initial_heading_deg
                );
            }
            // The first cell's angles: interpolated between library cells (measured 1.4e-3°
            // for θ and 4.5e-4° for α at most).
            assert!((a.first_cell_deg.0 - b.first_cell_deg.0).abs() < 5e-3);
            assert!((a.first_cell_deg.1 - b.first_cell_deg.1).abs() < 5e-3);
        }
        // The Fig. 13 rudder angles are library grid points: the same cells, simulated the same
        // way (measured equal to the bit).
        for (x, y) in sim.cell_theta_deg.iter().zip(&table.cell_theta_deg) {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
    }

    #[test]
    fn a_lead_in_moves_the_turn_later_and_leaves_less_of_the_circle_to_settle_in() {
        // Physics, not fitted numbers: the later the turn, the nearer the cell's end lies to
        // the start's line (α/θ falls), and the less time the yaw has to die out before the
        // circle (the end yaw rate rises). The heading change barely moves (the turn still
        // ends before the circle).
        let (lib, vessel) = setup();
        let rows =
            lead_in_sweep(&lib, &vessel, (1800.0, 2400.0), &[0.0, 10.0, 20.0]).expect("sweep");
        for w in rows.windows(2) {
            assert!(w[1].first_alpha_over_theta < w[0].first_alpha_over_theta - 0.02);
            assert!(w[1].max_end_yaw_nd > w[0].max_end_yaw_nd);
            assert!((w[1].fig13_rms_deg - w[0].fig13_rms_deg).abs() < 0.2);
        }
        assert!((rows[1].lead_in_m - 10.0 * vessel.service_speed_mps).abs() < 1e-12);
        // Without a lead-in the cells are the library's, within rule 1.
        assert!(rows[0].max_end_yaw_nd <= lib.settings().tolerances.yaw_rate_nd);
    }

    #[test]
    fn the_identifications_table1_rows_are_the_reports_differences() {
        // What the identification fits (`table1_differences_deg`, cells simulated, from the
        // Fig. 13 calibration's hold time and cut) against the report's Table 1 (the library's
        // cells): the first and second commands less the paper's, heading by heading, agree to
        // the library's interpolation.
        let (lib, vessel) = setup();
        let d = table1_differences_deg(
            &vessel,
            lib.settings(),
            lib.hold_time_s(),
            (lib.rudder_min_deg(), lib.rudder_max_deg()),
        )
        .expect("differences");
        let table = run_toward(&lib, (1800.0, 2400.0)).expect("library");
        assert_eq!(d.len(), 10 * FITTED_COMMANDS);
        for (k, row) in table.rows.iter().enumerate() {
            for c in 0..FITTED_COMMANDS {
                let want = row.rudder_deg[c] - row.paper_rudder_deg[c];
                let got = d[k * FITTED_COMMANDS + c];
                assert!(
                    (got - want).abs() < 2e-3,
                    "{}° δ{}: {got} vs {want}",
                    row.initial_heading_deg,
                    c + 1
                );
            }
        }
    }

    #[test]
    fn a_lead_in_that_is_not_a_time_is_refused_by_name() {
        let (lib, vessel) = setup();
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let err =
                procedure_with_lead_in(&lib, &vessel, (1800.0, 2400.0), bad).expect_err("refused");
            assert!(err.to_string().contains("lead_in_s"), "{err}");
        }
    }
}
