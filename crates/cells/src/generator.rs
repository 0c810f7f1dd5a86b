//! The on-line trajectory generator (paper Fig. 12): the cell for any rudder angle, laid at any
//! pose.
//!
//! Two modes. [`CellLibrary::generate`] interpolates between the two library cells that bracket
//! δ (linear in δ at equal fractions of the cell's duration; the end point is put on the circle at
//! the interpolated central angle), which costs microseconds. [`exact_cell`] simulates the cell
//! with the MMG model, which costs a simulation. The interpolation error against the exact mode is
//! measured by a test and reported in `docs/cgtc-model.md`.

use cgtc_mmg::frame::{deg_to_rad, heading_unit};
use cgtc_mmg::Ship;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::carry::Carry;
use crate::cell::{Cell, CellSimulator, CellTrack};
use crate::error::CellError;
use crate::library::CellLibrary;
use crate::pose::Pose;
use cgtc_mmg::TrackPoint;

/// A cell laid in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldCell {
    /// Rudder angle δ₀ (deg).
    pub rudder_deg: f64,
    /// Heading change θ (deg).
    pub heading_change_deg: f64,
    /// Central angle α (deg, relative to the start heading).
    pub central_angle_deg: f64,
    /// Start pose.
    pub start: Pose,
    /// End pose.
    pub end: Pose,
    /// Duration (s).
    pub duration_s: f64,
    /// Time of the order back to zero, from the start of the cell (s).
    pub release_s: f64,
    /// Track samples in the world frame, their times from the cell's start.
    pub track: Vec<TrackPoint>,
}

/// The correction of a cell laid at a pose that carries `carry`: the end's shift in the cell
/// frame (x m, y m, heading deg) and the end state. Between start and end the shift grows with
/// the fraction of the duration (the response to the start state builds up along the cell; the
/// samples move by at most the end's shift, which the planners' buffers and the audit's
/// re-simulation cover).
struct Correction {
    d: [f64; 3],
    carry: Carry,
}

impl Correction {
    fn of(cell: &Cell, start: &Pose) -> Correction {
        let (d, carry) = cell.carried(&start.carry);
        Correction { d, carry }
    }

    fn interpolated(a: &Cell, b: &Cell, w: f64, start: &Pose) -> Correction {
        let (d, carry) = crate::carry::carry_through(
            &a.sensitivity.lerp(&b.sensitivity, w),
            &a.end_carry.lerp(&b.end_carry, w),
            &start.carry,
        );
        Correction { d, carry }
    }
}

/// Lays cell-frame samples `[t, x, y, heading change, rudder]` at `start` with `corr`.
///
/// Written over an iterator of samples (the columns zipped, no indexing) because the
/// search lays thousands of cells per plan; the arithmetic per sample is the same whatever
/// the source.
fn lay_samples(
    samples: impl Iterator<Item = [f64; 5]>,
    start: &Pose,
    corr: &Correction,
    duration_s: f64,
) -> Vec<TrackPoint> {
    let fwd = heading_unit(deg_to_rad(start.heading_deg));
    let stbd = Vector2::new(fwd.y, -fwd.x);
    let origin = start.point();
    let still = start.is_still();
    samples
        .map(|[t, x, y, h, rudder]| {
            // [t, x, y, heading change, rudder] in the cell frame.
            let f = if duration_s > 0.0 {
                (t / duration_s).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let mut p = origin + fwd * (y + f * corr.d[1]) + stbd * (x + f * corr.d[0]);
            if !still {
                p += start.drift_m(t);
            }
            TrackPoint::new(t, p.x, p.y, start.heading_deg + h + f * corr.d[2], rudder)
        })
        .collect()
}

/// The five laid columns of a cell track as samples, zipped.
fn columns(tr: &CellTrack) -> impl Iterator<Item = [f64; 5]> + '_ {
    tr.t_s
        .iter()
        .zip(&tr.x_m)
        .zip(&tr.y_m)
        .zip(&tr.heading_deg)
        .zip(&tr.rudder_deg)
        .map(|((((&t, &x), &y), &h), &r)| [t, x, y, h, r])
}

fn lay(cell_like: &Cell, start: &Pose) -> WorldCell {
    let tr: &CellTrack = &cell_like.track;
    let corr = Correction::of(cell_like, start);
    let track = lay_samples(columns(tr), start, &corr, cell_like.duration_s);
    finish_cell(cell_like, start, &corr, track)
}

/// [`finish`] for a cell of the library (or interpolated) laid whole.
fn finish_cell(cell: &Cell, start: &Pose, corr: &Correction, track: Vec<TrackPoint>) -> WorldCell {
    finish(
        cell.rudder_deg,
        (cell.heading_change_deg, cell.central_angle_deg),
        (cell.end_x_m, cell.end_y_m),
        cell.duration_s,
        cell.release_s,
        start,
        corr,
        track,
    )
}

/// The laid cell from its nominal end (cell frame) and the correction.
#[allow(clippy::too_many_arguments)]
fn finish(
    rudder_deg: f64,
    (theta_deg, alpha_deg): (f64, f64),
    (ex, ey): (f64, f64),
    duration_s: f64,
    release_s: f64,
    start: &Pose,
    corr: &Correction,
    track: Vec<TrackPoint>,
) -> WorldCell {
    let (x, y) = (ex + corr.d[0], ey + corr.d[1]);
    WorldCell {
        rudder_deg,
        heading_change_deg: theta_deg + corr.d[2],
        // From a steady start the nominal angle itself (bit for bit), else the shifted end's.
        central_angle_deg: if corr.d == [0.0; 3] {
            alpha_deg
        } else {
            cgtc_mmg::frame::rad_to_deg(x.atan2(y))
        },
        start: *start,
        end: end_pose(theta_deg, (ex, ey), duration_s, start, corr),
        duration_s,
        release_s,
        track,
    }
}

/// The end pose of [`finish`]'s cell alone (what the ends-only callers need: no central angle).
/// In a current ([`Pose::current_mps`]) the end drifts by the current times the duration.
fn end_pose(
    theta_deg: f64,
    (ex, ey): (f64, f64),
    duration_s: f64,
    start: &Pose,
    corr: &Correction,
) -> Pose {
    let mut end = start.to_world(ex + corr.d[0], ey + corr.d[1]);
    if !start.is_still() {
        end += start.drift_m(duration_s);
    }
    Pose {
        x_east_m: end.x,
        y_north_m: end.y,
        heading_deg: start.heading_deg + (theta_deg + corr.d[2]),
        carry: corr.carry,
        current_mps: start.current_mps,
    }
}

impl Cell {
    /// This cell (in its own frame) laid at `start` in the world, from the state `start`
    /// carries: what [`CellLibrary::generate`] does after interpolating, for a caller that lays
    /// the same cell at many poses.
    pub fn lay_at(&self, start: &Pose) -> WorldCell {
        lay(self, start)
    }

    /// The end pose (with its carried state) of this cell laid at `start`, without the track;
    /// the same numbers as `self.lay_at(start).end`.
    pub fn end_at(&self, start: &Pose) -> Pose {
        let corr = Correction::of(self, start);
        end_pose(
            self.heading_change_deg,
            (self.end_x_m, self.end_y_m),
            self.duration_s,
            start,
            &corr,
        )
    }

    /// Largest shift of any sample of this cell laid at `start` against the same cell laid
    /// from steady running (m): bounded by the end's shift.
    pub fn carry_shift_m(&self, start: &Pose) -> f64 {
        let (d, _) = self.carried(&start.carry);
        d[0].hypot(d[1])
    }
}

fn mix(a: &[f64], b: &[f64], w: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + (y - x) * w).collect()
}

impl CellLibrary {
    /// Checks that `rudder_deg` is in the library's range (an error otherwise).
    pub fn check_rudder(&self, rudder_deg: f64) -> Result<(), CellError> {
        if rudder_deg.is_finite()
            && rudder_deg >= self.rudder_min_deg() - 1e-12
            && rudder_deg <= self.rudder_max_deg() + 1e-12
        {
            Ok(())
        } else {
            Err(CellError::OutOfRange {
                rudder_deg,
                min_deg: self.rudder_min_deg(),
                max_deg: self.rudder_max_deg(),
            })
        }
    }

    /// The two library cells around `rudder_deg` and the interpolation weight of the second.
    fn neighbours(&self, rudder_deg: f64) -> Result<(&Cell, &Cell, f64), CellError> {
        self.check_rudder(rudder_deg)?;
        let n = self.cells().len();
        let i = self
            .cells()
            .partition_point(|c| c.rudder_deg <= rudder_deg)
            .clamp(1, n - 1);
        let (a, b) = (&self.cells()[i - 1], &self.cells()[i]);
        let w = ((rudder_deg - a.rudder_deg) / (b.rudder_deg - a.rudder_deg)).clamp(0.0, 1.0);
        Ok((a, b, w))
    }

    /// The cell for `rudder_deg` in the cell frame, interpolated between its two neighbours.
    pub fn interpolate(&self, rudder_deg: f64) -> Result<Cell, CellError> {
        let (a, b, w) = self.neighbours(rudder_deg)?;
        let alpha = a.central_angle_deg + (b.central_angle_deg - a.central_angle_deg) * w;
        let r = self.settings().radius_m;
        let (ta, tb) = (&a.track, &b.track);
        let mut track = CellTrack {
            t_s: mix(&ta.t_s, &tb.t_s, w),
            x_m: mix(&ta.x_m, &tb.x_m, w),
            y_m: mix(&ta.y_m, &tb.y_m, w),
            heading_deg: mix(&ta.heading_deg, &tb.heading_deg, w),
            u_mps: mix(&ta.u_mps, &tb.u_mps, w),
            v_mps: mix(&ta.v_mps, &tb.v_mps, w),
            r_degps: mix(&ta.r_degps, &tb.r_degps, w),
            rudder_deg: mix(&ta.rudder_deg, &tb.rudder_deg, w),
        };
        let (ex, ey) = (r * deg_to_rad(alpha).sin(), r * deg_to_rad(alpha).cos());
        if let (Some(x), Some(y)) = (track.x_m.last_mut(), track.y_m.last_mut()) {
            *x = ex;
            *y = ey;
        }
        let lerp = |x: f64, y: f64| x + (y - x) * w;
        Ok(Cell {
            rudder_deg,
            heading_change_deg: lerp(a.heading_change_deg, b.heading_change_deg),
            central_angle_deg: alpha,
            end_x_m: ex,
            end_y_m: ey,
            duration_s: lerp(a.duration_s, b.duration_s),
            release_s: rudder_deg.abs() / self.rudder_rate_degps() + self.hold_time_s(),
            residuals: crate::cell::Residuals {
                speed_error_ratio: lerp(
                    a.residuals.speed_error_ratio,
                    b.residuals.speed_error_ratio,
                ),
                sway_ratio: lerp(a.residuals.sway_ratio, b.residuals.sway_ratio),
                yaw_rate_nd: lerp(a.residuals.yaw_rate_nd, b.residuals.yaw_rate_nd),
                rudder_deg: 0.0,
            },
            end_carry: a.end_carry.lerp(&b.end_carry, w),
            sensitivity: a.sensitivity.lerp(&b.sensitivity, w),
            track,
        })
    }

    /// What laying the cell of `rudder_deg` from the state `carry` adds to its heading change θ
    /// (deg): the heading row of its interpolated [`crate::Sensitivity`] applied to `carry`.
    pub fn carried_heading_change_deg(
        &self,
        rudder_deg: f64,
        carry: &Carry,
    ) -> Result<f64, CellError> {
        let (a, b, w) = self.neighbours(rudder_deg)?;
        Ok(a.sensitivity.lerp(&b.sensitivity, w).apply(carry).0[2])
    }

    /// Heading change θ and central angle α (deg) of the cell for `rudder_deg`, interpolated
    /// between its two neighbours exactly as [`Self::interpolate`] does, without building the
    /// track: the exact relation behind the fitted relational functions.
    pub fn angles(&self, rudder_deg: f64) -> Result<(f64, f64), CellError> {
        let (a, b, w) = self.neighbours(rudder_deg)?;
        Ok((
            a.heading_change_deg + (b.heading_change_deg - a.heading_change_deg) * w,
            a.central_angle_deg + (b.central_angle_deg - a.central_angle_deg) * w,
        ))
    }

    /// The on-line generator, interpolated mode: the cell for (δ, x, y, ψ) in the world frame.
    ///
    /// The same numbers as laying [`Self::interpolate`]'s cell (the same operations in the same
    /// order), without building the cell's eight sample columns first.
    pub fn generate(&self, start: &Pose, rudder_deg: f64) -> Result<WorldCell, CellError> {
        let g = self.interpolated(start, rudder_deg)?;
        let (a, b, w) = (g.a, g.b, g.w);
        let lerp = |x: f64, y: f64| x + (y - x) * w;
        let (ta, tb) = (&a.track, &b.track);
        let n = ta.len().min(tb.len());
        // The last sample is the interpolated end on the circle, not the mix of the two ends.
        let samples = columns(ta)
            .zip(columns(tb))
            .enumerate()
            .map(|(i, (pa, pb))| {
                let (x, y) = if i + 1 == n {
                    g.end_xy
                } else {
                    (lerp(pa[1], pb[1]), lerp(pa[2], pb[2]))
                };
                [
                    lerp(pa[0], pb[0]),
                    x,
                    y,
                    lerp(pa[3], pb[3]),
                    lerp(pa[4], pb[4]),
                ]
            });
        let track = lay_samples(samples, start, &g.corr, g.duration_s);
        Ok(g.finish(rudder_deg, start, track))
    }

    /// The end pose (with its carried state) and the duration (s) of the cell for `rudder_deg`
    /// laid at `start`, without its track: the same numbers as [`Self::generate`]'s `end` and
    /// `duration_s`, for a caller that must know where a cell ends before it pays for the track.
    pub fn generate_end(&self, start: &Pose, rudder_deg: f64) -> Result<(Pose, f64), CellError> {
        let g = self.interpolated(start, rudder_deg)?;
        Ok((
            end_pose(g.theta_deg(), g.end_xy, g.duration_s, start, &g.corr),
            g.duration_s,
        ))
    }

    /// What [`Self::generate`] and [`Self::generate_end`] share: the neighbours, the
    /// interpolated end and duration, the correction for the start's carried state.
    fn interpolated(&self, start: &Pose, rudder_deg: f64) -> Result<Interpolated<'_>, CellError> {
        let (a, b, w) = self.neighbours(rudder_deg)?;
        let alpha = a.central_angle_deg + (b.central_angle_deg - a.central_angle_deg) * w;
        let r = self.settings().radius_m;
        Ok(Interpolated {
            a,
            b,
            w,
            alpha_deg: alpha,
            end_xy: (r * deg_to_rad(alpha).sin(), r * deg_to_rad(alpha).cos()),
            corr: Correction::interpolated(a, b, w, start),
            duration_s: a.duration_s + (b.duration_s - a.duration_s) * w,
            release_s: rudder_deg.abs() / self.rudder_rate_degps() + self.hold_time_s(),
        })
    }
}

/// A cell interpolated between two library neighbours, before its track is laid.
struct Interpolated<'a> {
    a: &'a Cell,
    b: &'a Cell,
    w: f64,
    alpha_deg: f64,
    end_xy: (f64, f64),
    corr: Correction,
    duration_s: f64,
    release_s: f64,
}

impl Interpolated<'_> {
    fn theta_deg(&self) -> f64 {
        self.a.heading_change_deg + (self.b.heading_change_deg - self.a.heading_change_deg) * self.w
    }

    fn finish(&self, rudder_deg: f64, start: &Pose, track: Vec<TrackPoint>) -> WorldCell {
        finish(
            rudder_deg,
            (self.theta_deg(), self.alpha_deg),
            self.end_xy,
            self.duration_s,
            self.release_s,
            start,
            &self.corr,
            track,
        )
    }
}

/// The library's relation δ → (θ, α) in three contiguous columns, for callers that evaluate
/// it thousands of times per plan: [`AngleTable::angles`] gives the very numbers of
/// [`CellLibrary::angles`] (same bracketing, same arithmetic), and
/// [`AngleTable::rudder_for_heading_change`] inverts θ(δ) exactly, piece by piece, where the
/// library's θ rises strictly with δ.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleTable {
    rudder_deg: Vec<f64>,
    heading_change_deg: Vec<f64>,
    central_angle_deg: Vec<f64>,
    rudder_min_deg: f64,
    rudder_max_deg: f64,
    increasing: bool,
}

impl AngleTable {
    /// (θ, α) of the cell for `rudder_deg`, as [`CellLibrary::angles`]; None out of range.
    pub fn angles(&self, rudder_deg: f64) -> Option<(f64, f64)> {
        let n = self.rudder_deg.len();
        if n < 2
            || !rudder_deg.is_finite()
            || rudder_deg < self.rudder_min_deg - 1e-12
            || rudder_deg > self.rudder_max_deg + 1e-12
        {
            return None;
        }
        let i = self
            .rudder_deg
            .partition_point(|d| *d <= rudder_deg)
            .clamp(1, n - 1);
        let (da, db) = (self.rudder_deg[i - 1], self.rudder_deg[i]);
        let w = ((rudder_deg - da) / (db - da)).clamp(0.0, 1.0);
        let (ta, tb) = (self.heading_change_deg[i - 1], self.heading_change_deg[i]);
        let (aa, ab) = (self.central_angle_deg[i - 1], self.central_angle_deg[i]);
        Some((ta + (tb - ta) * w, aa + (ab - aa) * w))
    }

    /// The rudder whose interpolated cell turns by `theta_deg`: the exact root of the
    /// piecewise-linear θ(δ) of [`Self::angles`]. None when θ(δ) does not rise strictly with δ
    /// in this library (the caller then searches for a root) or `theta_deg` is out of range.
    pub fn rudder_for_heading_change(&self, theta_deg: f64) -> Option<f64> {
        let n = self.rudder_deg.len();
        if !self.increasing || n < 2 || !theta_deg.is_finite() {
            return None;
        }
        let (lo, hi) = (self.heading_change_deg[0], self.heading_change_deg[n - 1]);
        if theta_deg < lo || theta_deg > hi {
            return None;
        }
        let i = self
            .heading_change_deg
            .partition_point(|t| *t <= theta_deg)
            .clamp(1, n - 1);
        let (ta, tb) = (self.heading_change_deg[i - 1], self.heading_change_deg[i]);
        let (da, db) = (self.rudder_deg[i - 1], self.rudder_deg[i]);
        Some((da + (db - da) * (theta_deg - ta) / (tb - ta)).clamp(da, db))
    }
}

impl CellLibrary {
    /// The relation δ → (θ, α) as an [`AngleTable`].
    pub fn angle_table(&self) -> AngleTable {
        let col = |f: fn(&Cell) -> f64| self.cells().iter().map(f).collect::<Vec<f64>>();
        let rudder_deg = col(|c| c.rudder_deg);
        let heading_change_deg = col(|c| c.heading_change_deg);
        let increasing = rudder_deg.windows(2).all(|w| w[1] > w[0])
            && heading_change_deg.windows(2).all(|w| w[1] > w[0]);
        AngleTable {
            rudder_deg,
            heading_change_deg,
            central_angle_deg: col(|c| c.central_angle_deg),
            rudder_min_deg: self.rudder_min_deg(),
            rudder_max_deg: self.rudder_max_deg(),
            increasing,
        }
    }
}

/// The on-line generator, exact mode: simulates the cell of `rudder_deg` with the MMG model of
/// `ship` (which must be the library's vessel) and lays it at `start`.
pub fn exact_cell(
    library: &CellLibrary,
    ship: &Ship,
    start: &Pose,
    rudder_deg: f64,
) -> Result<WorldCell, CellError> {
    library.check_vessel(ship.vessel())?;
    library.check_rudder(rudder_deg)?;
    let cs = CellSimulator::new(ship.clone(), library.settings())?;
    Ok(lay(&cs.cell(rudder_deg, library.hold_time_s())?, start))
}

/// Position error (m) between two world cells at their common samples (same fractions of
/// their durations) and at the end.
pub fn track_distance_m(a: &WorldCell, b: &WorldCell) -> f64 {
    let d = a
        .track
        .iter()
        .zip(&b.track)
        .map(|(p, q)| p.distance_m(q))
        .fold(0.0, f64::max);
    let e = ((a.end.x_east_m - b.end.x_east_m).powi(2)
        + (a.end.y_north_m - b.end.y_north_m).powi(2))
    .sqrt();
    d.max(e)
}
