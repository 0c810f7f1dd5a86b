//! Table 1 as the paper's numbers show it was computed.
//!
//! The paper's first commands are the least-squares cubic δ(θ) through its twelve Fig. 13
//! points, evaluated at θ = atan2(3, 4) − ψ₀ (36.87° − ψ₀, the paper's "37°"): at every one of
//! the ten initial headings ψ₀ that cubic gives the printed δ1 to within the table's rounding
//! (5·10⁻⁵°; the largest difference is 1.6·10⁻⁵°, tested in this module). Two readings follow from that match, and this module computes Table 1 with
//! both:
//!
//! - the heading change asked of a cell is the bearing of the destination *from the cell's
//!   start* less the ship's heading (not eq. 8's bearing from the cell's end, which would add
//!   about 3° to the first turn at any distance the paper's five commands fit in), turned into
//!   a rudder angle by that cubic;
//! - the destination lies on the bearing atan2(3, 4) exactly: a grid node (3, 4) in grid units,
//!   here (3 R, 4 R), 5 R = 3000 m away (the paper gives no distance; 5 R is the nearest node
//!   on that bearing, chosen before comparing, and the later commands depend on it — the
//!   report shows the effect).
//!
//! Our run does the same with our ship: the cubic δ(θ) is fitted to our library's twelve cells
//! at the Fig. 13 rudder angles (the paper's library), and each command's cell is the library's
//! cell for that rudder angle laid at the previous cell's end (which carries its end state), so
//! the ship's own response — not the cubic — decides where each step ends, as in the paper.

use cgtc_cells::{CellLibrary, Pose};
use cgtc_fit::Polynomial;
use cgtc_mmg::frame::{bearing_rad, rad_to_deg, wrap_180_deg};
use nalgebra::Point2;

use crate::free_water::CommandShape;
use crate::paper::{PAPER_FIG13, PAPER_TABLE1};
use crate::Result;

/// The destination of the free-water experiments in units of R (east, north): the grid node
/// on the paper's bearing atan2(3, 4) = 36.87°.
pub const FREE_WATER_DESTINATION_R: (f64, f64) = (3.0, 4.0);
/// Degree of the paper's relational functions (eq. 3).
pub const PAPER_DEGREE: usize = 3;
/// Commands per initial heading in Table 1.
pub const COMMANDS: usize = 5;
/// The bar on the first command: within this fraction of the paper's …
pub const FIRST_COMMAND_FRACTION: f64 = 0.10;
/// … or within this many degrees, whichever is larger.
pub const FIRST_COMMAND_FLOOR_DEG: f64 = 0.3;
/// The bar on the second command (deg).
pub const SECOND_COMMAND_DEG: f64 = 0.5;

/// The bearing (deg, clockwise from north) of the free-water destination from the origin.
pub fn free_water_bearing_deg() -> f64 {
    let (e, n) = FREE_WATER_DESTINATION_R;
    rad_to_deg(bearing_rad(&Point2::origin(), &Point2::new(e, n)))
}

/// The least-squares cubic δ(θ) through (θ, δ) pairs.
fn cubic_delta_of_theta(points: &[(f64, f64)]) -> Result<Polynomial> {
    let (theta, delta): (Vec<f64>, Vec<f64>) = points.iter().map(|(d, t)| (*t, *d)).unzip();
    Ok(cgtc_fit::fit(&theta, &delta, PAPER_DEGREE)?.polynomial)
}

/// The paper's own relation: the cubic δ(θ) through its Fig. 13 points.
pub fn paper_delta_of_theta() -> Result<Polynomial> {
    cubic_delta_of_theta(&PAPER_FIG13)
}

/// One row of Table 1 computed the paper's way.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct ProcedureRow {
    /// The initial heading (deg).
    pub initial_heading_deg: f64,
    /// Our five commands (deg).
    pub rudder_deg: Vec<f64>,
    /// The paper's five (deg).
    pub paper_rudder_deg: [f64; 5],
    /// The heading change each command was asked for (deg): destination bearing from the
    /// cell's start less the heading.
    pub asked_deg: Vec<f64>,
    /// The paper's cubic at the first asked heading change, less the paper's printed δ1 (deg).
    pub paper_first_check_deg: f64,
    /// The heading change and the central angle of the first command's cell (deg).
    pub first_cell_deg: (f64, f64),
    /// Distance from the start of each command's cell to the destination (m).
    pub distance_to_go_m: Vec<f64>,
}

impl ProcedureRow {
    /// The first command within the bar (10 % of the paper's, or 0.3°).
    pub fn first_within(&self) -> bool {
        let p = self.paper_rudder_deg[0];
        (self.rudder_deg[0] - p).abs()
            <= (FIRST_COMMAND_FRACTION * p.abs()).max(FIRST_COMMAND_FLOOR_DEG)
    }

    /// The second command within 0.5° of the paper's.
    pub fn second_within(&self) -> bool {
        (self.rudder_deg[1] - self.paper_rudder_deg[1]).abs() <= SECOND_COMMAND_DEG
    }
}

/// Table 1 computed the paper's way with our library.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct PaperProcedure {
    /// The destination (x east, y north, m).
    pub destination_m: (f64, f64),
    /// Our library's heading change at each Fig. 13 rudder angle (deg).
    pub cell_theta_deg: Vec<f64>,
    /// Our cubic δ(θ) through them.
    pub delta_of_theta: Polynomial,
    /// The paper's cubic δ(θ) through its Fig. 13.
    pub paper_delta_of_theta: Polynomial,
    /// One row per initial heading 0°, 10°, …, 90°.
    pub rows: Vec<ProcedureRow>,
    /// How our commands behave.
    pub shape: CommandShape,
}

impl PaperProcedure {
    /// The largest |paper cubic at the first asked heading − the paper's δ1| (deg): how well
    /// the reading reproduces the paper's own first commands.
    pub fn paper_first_check_deg(&self) -> f64 {
        self.rows
            .iter()
            .map(|r| r.paper_first_check_deg.abs())
            .fold(0.0, f64::max)
    }
}

/// Runs the paper's procedure with `lib` (cells of radius `radius_m`).
pub fn run(lib: &CellLibrary, radius_m: f64) -> Result<PaperProcedure> {
    let dest = (
        FREE_WATER_DESTINATION_R.0 * radius_m,
        FREE_WATER_DESTINATION_R.1 * radius_m,
    );
    let mut ours = Vec::with_capacity(PAPER_FIG13.len());
    for (d, _) in PAPER_FIG13 {
        ours.push((d, lib.angles(d)?.0));
    }
    let delta_of_theta = cubic_delta_of_theta(&ours)?;
    let paper = paper_delta_of_theta()?;
    let (lo, hi) = (lib.rudder_min_deg(), lib.rudder_max_deg());
    let mut rows = Vec::with_capacity(PAPER_TABLE1.len());
    for (h, paper_rudder_deg) in PAPER_TABLE1 {
        let mut pose = Pose::new(0.0, 0.0, h);
        let (mut rudder_deg, mut asked_deg, mut distance_to_go_m) = (vec![], vec![], vec![]);
        let target = Point2::new(dest.0, dest.1);
        for _ in 0..COMMANDS {
            let bearing = rad_to_deg(bearing_rad(&pose.point(), &target));
            let asked = wrap_180_deg(bearing - pose.heading_deg);
            let d = delta_of_theta.eval(asked).clamp(lo, hi);
            distance_to_go_m.push((target - pose.point()).norm());
            pose = lib.generate_end(&pose, d)?.0;
            rudder_deg.push(d);
            asked_deg.push(asked);
        }
        rows.push(ProcedureRow {
            initial_heading_deg: h,
            first_cell_deg: lib.angles(rudder_deg[0])?,
            distance_to_go_m,
            paper_first_check_deg: paper.eval(asked_deg[0]) - paper_rudder_deg[0],
            rudder_deg,
            paper_rudder_deg,
            asked_deg,
        });
    }
    let headings: Vec<f64> = rows.iter().map(|r| r.initial_heading_deg).collect();
    let commands: Vec<Vec<f64>> = rows.iter().map(|r| r.rudder_deg.clone()).collect();
    Ok(PaperProcedure {
        destination_m: dest,
        cell_theta_deg: ours.iter().map(|p| p.1).collect(),
        delta_of_theta,
        paper_delta_of_theta: paper,
        shape: CommandShape::of(&headings, &commands),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_first_commands_are_its_cubic_at_the_bearing_from_the_start() {
        // The reading this module rests on, checked on the paper's numbers alone: the cubic
        // through Fig. 13, at atan2(3, 4) − ψ₀, against Table 1's printed δ1 (4 decimals).
        let f = paper_delta_of_theta().expect("fit");
        let b = free_water_bearing_deg();
        assert!((b - 36.869_897_645_844_02).abs() < 1e-12, "{b}");
        for (h, d) in PAPER_TABLE1 {
            let got = f.eval(b - h);
            // Within the rounding of the table's four decimals.
            assert!((got - d[0]).abs() <= 5e-5, "{h}°: {got} vs {}", d[0]);
            // At the printed bearing 37° the match is lost by about 0.03° (10 times the
            // rounding of the table).
            assert!((f.eval(37.0 - h) - d[0]).abs() > 0.02, "{h}°");
        }
    }

    #[test]
    fn the_papers_table_is_read_linearly_between_its_points() {
        use crate::paper::paper_theta_linear;
        assert_eq!(paper_theta_linear(7.0), 26.1262);
        // Half way from 7° (26.1262°) to 13° (46.9387°).
        assert!((paper_theta_linear(10.0) - 36.532_45).abs() < 1e-12);
        assert!(paper_theta_linear(31.5).is_nan());
    }
}
