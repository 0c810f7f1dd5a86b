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
use cgtc_mmg::frame::{bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg};
use nalgebra::Point2;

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

/// Runs the paper's procedure with `lib` (cells of radius `radius_m`) toward the destination
/// [`FREE_WATER_DESTINATION_R`].
pub fn run(lib: &CellLibrary, radius_m: f64) -> Result<PaperProcedure> {
    run_toward(
        lib,
        (
            FREE_WATER_DESTINATION_R.0 * radius_m,
            FREE_WATER_DESTINATION_R.1 * radius_m,
        ),
    )
}

/// How the procedure gets its cells: the heading change of the cell for a rudder angle (from
/// steady straight running), and the cell for a rudder angle sailed from a pose.
pub(crate) trait Sail {
    /// The rudder range the commands are clamped to (deg).
    fn rudder_range_deg(&self) -> (f64, f64);
    /// The heading change (deg) of the cell for `rudder_deg` from steady straight running.
    fn cell_theta_deg(&mut self, rudder_deg: f64) -> Result<f64>;
    /// The cell for `rudder_deg` sailed from `from`: its end pose, and its heading change and
    /// central angle (deg).
    fn sail(&mut self, from: &Pose, rudder_deg: f64) -> Result<(Pose, (f64, f64))>;
}

/// The library's cells, laid as the planner lays them.
impl Sail for &CellLibrary {
    fn rudder_range_deg(&self) -> (f64, f64) {
        (self.rudder_min_deg(), self.rudder_max_deg())
    }

    fn cell_theta_deg(&mut self, rudder_deg: f64) -> Result<f64> {
        Ok(self.angles(rudder_deg)?.0)
    }

    fn sail(&mut self, from: &Pose, rudder_deg: f64) -> Result<(Pose, (f64, f64))> {
        Ok((
            self.generate_end(from, rudder_deg)?.0,
            self.angles(rudder_deg)?,
        ))
    }
}

/// Runs the paper's procedure with `lib` toward `dest` (x east, y north, m).
pub fn run_toward(lib: &CellLibrary, dest: (f64, f64)) -> Result<PaperProcedure> {
    let mut cells = lib;
    run_with(&mut cells, dest)
}

/// The paper's procedure with the cells of `cells` toward `dest`.
pub(crate) fn run_with(cells: &mut impl Sail, dest: (f64, f64)) -> Result<PaperProcedure> {
    let mut ours = Vec::with_capacity(PAPER_FIG13.len());
    for (d, _) in PAPER_FIG13 {
        ours.push((d, cells.cell_theta_deg(d)?));
    }
    let delta_of_theta = cubic_delta_of_theta(&ours)?;
    let paper = paper_delta_of_theta()?;
    let (lo, hi) = cells.rudder_range_deg();
    let mut rows = Vec::with_capacity(PAPER_TABLE1.len());
    for (h, paper_rudder_deg) in PAPER_TABLE1 {
        let mut pose = Pose::new(0.0, 0.0, h);
        let (mut rudder_deg, mut asked_deg, mut distance_to_go_m) = (vec![], vec![], vec![]);
        let mut first_cell_deg = (f64::NAN, f64::NAN);
        let target = Point2::new(dest.0, dest.1);
        for k in 0..COMMANDS {
            let bearing = rad_to_deg(bearing_rad(&pose.point(), &target));
            let asked = wrap_180_deg(bearing - pose.heading_deg);
            let d = delta_of_theta.eval(asked).clamp(lo, hi);
            distance_to_go_m.push((target - pose.point()).norm());
            let (end, angles) = cells.sail(&pose, d)?;
            if k == 0 {
                first_cell_deg = angles;
            }
            pose = end;
            rudder_deg.push(d);
            asked_deg.push(asked);
        }
        rows.push(ProcedureRow {
            initial_heading_deg: h,
            first_cell_deg,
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

/// The destination distances (in R, on the bearing atan2(3, 4)) of [`distance_sweep`]: from
/// where the fifth command is issued past the destination to beyond the grid node 5 R.
pub const SWEEP_DISTANCES_R: [f64; 14] = [
    3.6, 3.8, 4.0, 4.1, 4.2, 4.3, 4.4, 4.5, 4.6, 4.8, 5.0, 5.2, 5.5, 6.0,
];

/// How one run of the procedure compares with the paper's table, in figures (the report's text
/// and the distance sweep both read them from here).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ProcedureSummary {
    /// Initial headings whose first command is within the bar.
    pub first_within_count: usize,
    /// Initial headings whose second command is within 0.5° of the paper's.
    pub second_within_count: usize,
    /// The initial headings whose second command misses the bar (deg).
    pub second_missed_at_deg: Vec<f64>,
    /// The largest |δ1 − δ1 paper| (deg).
    pub worst_first_deg: f64,
    /// The largest |δ2 − δ2 paper| (deg).
    pub worst_second_deg: f64,
    /// The smallest and largest fifth command over the ten headings (deg).
    pub fifth_range_deg: (f64, f64),
    /// The smallest and largest distance to go where the fifth commands are issued (m).
    pub fifth_distance_to_go_m: (f64, f64),
}

impl ProcedureSummary {
    /// The largest |fifth command| (deg).
    pub fn fifth_max_abs_deg(&self) -> f64 {
        self.fifth_range_deg
            .0
            .abs()
            .max(self.fifth_range_deg.1.abs())
    }
}

impl PaperProcedure {
    /// The run's figures against the paper's table.
    pub fn summary(&self) -> ProcedureSummary {
        let rows = &self.rows;
        let range = |f: &dyn Fn(&ProcedureRow) -> f64| {
            rows.iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                })
        };
        let worst = |k: usize| {
            rows.iter()
                .map(|r| (r.rudder_deg[k] - r.paper_rudder_deg[k]).abs())
                .fold(0.0, f64::max)
        };
        ProcedureSummary {
            first_within_count: rows.iter().filter(|r| r.first_within()).count(),
            second_within_count: rows.iter().filter(|r| r.second_within()).count(),
            second_missed_at_deg: rows
                .iter()
                .filter(|r| !r.second_within())
                .map(|r| r.initial_heading_deg)
                .collect(),
            worst_first_deg: worst(0),
            worst_second_deg: worst(1),
            fifth_range_deg: range(&|r| r.rudder_deg[COMMANDS - 1]),
            fifth_distance_to_go_m: range(&|r| r.distance_to_go_m[COMMANDS - 1]),
        }
    }
}

/// Table 1 the paper's way toward a destination at one distance (the paper gives none).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DistanceRow {
    /// The destination's distance from the start, in R.
    pub distance_r: f64,
    /// The run's figures.
    pub summary: ProcedureSummary,
}

/// Table 1 the paper's way toward destinations on the bearing atan2(3, 4) at each distance of
/// `distances_r` (in R): the destination's distance is what the paper leaves open, and the
/// report shows how the second and fifth commands depend on it.
pub fn distance_sweep(
    lib: &CellLibrary,
    radius_m: f64,
    distances_r: &[f64],
) -> Result<Vec<DistanceRow>> {
    let (e, n) = FREE_WATER_DESTINATION_R;
    let unit = e.hypot(n);
    distances_r
        .iter()
        .map(|&k| {
            let scale = k * radius_m / unit;
            Ok(DistanceRow {
                distance_r: k,
                summary: run_toward(lib, (e * scale, n * scale))?.summary(),
            })
        })
        .collect()
}

/// The central angle (deg) at which a first cell from heading `initial_heading_deg` that turns
/// `turn_deg` must end, on the circle of radius `radius_m` round the start, for the destination
/// `dest` (x east, y north, m) to lie `asked_deg` off its end heading: how far off the line the
/// paper's first cells must end for its second commands. Found by bisection on
/// [0, `turn_deg`] (the end's bearing from the destination moves one way as α grows); `None`
/// when no angle in that range gives it.
pub fn central_angle_for_asked_deg(
    initial_heading_deg: f64,
    turn_deg: f64,
    asked_deg: f64,
    dest: (f64, f64),
    radius_m: f64,
) -> Option<f64> {
    let target = Point2::new(dest.0, dest.1);
    let off = |alpha_deg: f64| {
        let end =
            Point2::origin() + heading_unit(deg_to_rad(initial_heading_deg + alpha_deg)) * radius_m;
        let bearing = rad_to_deg(bearing_rad(&end, &target));
        wrap_180_deg(bearing - initial_heading_deg - turn_deg) - asked_deg
    };
    let (mut a, mut b) = (turn_deg.min(0.0), turn_deg.max(0.0));
    let (fa, fb) = (off(a), off(b));
    if !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() {
        return None;
    }
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if off(m).signum() == fa.signum() {
            a = m;
        } else {
            b = m;
        }
    }
    Some(0.5 * (a + b))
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
    fn the_sweep_distances_increase() {
        // The report reads its crossings between neighbouring rows.
        assert!(SWEEP_DISTANCES_R.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn the_central_angle_is_found_where_the_geometry_was_built() {
        // A first cell from 0° that ends at α = 20° on the 600 m circle, heading 35°; the
        // destination placed 2400 m from that end on the bearing 35° + asked.
        let (r, alpha, turn) = (600.0, 20.0f64, 35.0f64);
        let end = (r * alpha.to_radians().sin(), r * alpha.to_radians().cos());
        for asked in [0.0f64, 5.0, -3.0] {
            let b = (turn + asked).to_radians();
            let dest = (end.0 + 2400.0 * b.sin(), end.1 + 2400.0 * b.cos());
            let got = central_angle_for_asked_deg(0.0, turn, asked, dest, r).expect("found");
            assert!((got - alpha).abs() < 1e-9, "asked {asked}: {got}");
        }
        // From another initial heading the same geometry turned with it.
        let (h, b) = (40.0f64, (40.0f64 + turn + 5.0).to_radians());
        let e = (
            r * (h + alpha).to_radians().sin(),
            r * (h + alpha).to_radians().cos(),
        );
        let dest = (e.0 + 2400.0 * b.sin(), e.1 + 2400.0 * b.cos());
        let got = central_angle_for_asked_deg(h, turn, 5.0, dest, r).expect("found");
        assert!((got - alpha).abs() < 1e-9, "{got}");
        // An asked turn no end on [0, θ] can give.
        assert!(central_angle_for_asked_deg(0.0, turn, 60.0, (1800.0, 2400.0), r).is_none());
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

/// How a table of command sequences behaves (ours and the paper's are read the same way).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CommandShape {
    /// The two neighbouring initial headings (deg) between which the first command changes sign.
    pub first_command_sign_change_between_deg: Option<(f64, f64)>,
    /// |δ2| < |δ1| from every initial heading.
    pub second_smaller_than_first: bool,
    /// |δ| itself does not grow at any step, from every heading.
    pub magnitude_shrinking: bool,
    /// The distance to the settled value shrinks at every step until it is inside the settled
    /// band (the spread of the fifth commands), from every heading.
    pub shrinks_toward_settled_value: bool,
    /// The mean fifth command (deg): where the commands settle (NaN if none has five).
    pub settled_rudder_deg: f64,
    /// The largest distance of a fifth command from [`CommandShape::settled_rudder_deg`] (deg).
    pub settled_spread_deg: f64,
    /// The largest fifth command (deg).
    pub fifth_command_max_deg: f64,
    /// The smallest fifth command (deg).
    pub fifth_command_min_deg: f64,
}

impl CommandShape {
    /// The largest |fifth command| (deg).
    pub fn fifth_max_abs_deg(&self) -> f64 {
        self.fifth_command_min_deg
            .abs()
            .max(self.fifth_command_max_deg.abs())
    }

    /// The shape of `commands[k]`, the commands from initial heading `headings_deg[k]`.
    pub fn of(headings_deg: &[f64], commands: &[Vec<f64>]) -> CommandShape {
        let d1: Vec<f64> = commands
            .iter()
            .map(|d| d.first().copied().unwrap_or(0.0))
            .collect();
        let first_command_sign_change_between_deg = d1
            .windows(2)
            .position(|w| w[0].signum() != w[1].signum())
            .map(|k| (headings_deg[k], headings_deg[k + 1]));
        let magnitude_shrinking = commands
            .iter()
            .all(|d| d.windows(2).all(|w| w[1].abs() <= w[0].abs()));
        let second_smaller_than_first = commands
            .iter()
            .all(|d| d.len() >= 2 && d[1].abs() < d[0].abs());
        let last: Vec<f64> = commands.iter().filter_map(|d| d.get(4).copied()).collect();
        let settled = if last.is_empty() {
            f64::NAN
        } else {
            last.iter().sum::<f64>() / last.len() as f64
        };
        let spread = last.iter().map(|d| (d - settled).abs()).fold(0.0, f64::max);
        // "Shrinks step by step" read as the paper's own table behaves: the distance to the
        // settled value shrinks at every step (read literally, |δ| does not shrink in the
        // paper's table either: from 0° it goes 0.159, 0.059, 0.146). Once inside the settled
        // band (the spread of the fifth commands) a command may wander within it.
        let shrinks_toward_settled_value = commands.iter().all(|d| {
            d.windows(2)
                .all(|w| (w[1] - settled).abs() <= (w[0] - settled).abs().max(spread))
        });
        CommandShape {
            first_command_sign_change_between_deg,
            second_smaller_than_first,
            magnitude_shrinking,
            shrinks_toward_settled_value,
            settled_rudder_deg: settled,
            settled_spread_deg: spread,
            fifth_command_max_deg: last.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            fifth_command_min_deg: last.iter().copied().fold(f64::INFINITY, f64::min),
        }
    }

    /// The shape of the paper's Table 1.
    pub fn paper() -> CommandShape {
        let headings: Vec<f64> = PAPER_TABLE1.iter().map(|(h, _)| *h).collect();
        let commands: Vec<Vec<f64>> = PAPER_TABLE1.iter().map(|(_, d)| d.to_vec()).collect();
        CommandShape::of(&headings, &commands)
    }
}
