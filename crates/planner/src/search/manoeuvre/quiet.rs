//! The return that keeps TUM's monitor's reading quiet: where the direct return toward the
//! destination points the bow into a near ship's cone ([`super::monitor`]), the own ship comes
//! home cell by cell, each cell the fan's one whose heading lies nearest the destination's
//! bearing among those that keep the bow out of every cone (the cone of the domain sum around
//! each near ship's present position, widened by [`PILOT_CONE_RATIO`]: the tangents of a disc,
//! as in the paper's step rule) for the cell and 100 s straight on after it, and from whose end
//! no ship's constant-velocity projection comes within that widened sum for [`PROJECTION_S`].
//! After every cell the search's completion is tried, as in the direct return, and taken once
//! the monitor's reading of the whole track stays quiet. Where the result is taken, and the cap
//! on its cost: [`super::candidates`].
//!
//! Why: after an overtaking ship has drawn clear abeam, or a crossing ship has passed ahead, the
//! direct return converges on the ship again while it is still within reach — the monitor then
//! sees a situation begin after the start (R_G3–R_G5) or a collision possible soon (R_G1), though
//! the true motion passes clear. A return that keeps outside the cone's tangent comes home as a
//! seaman does: round the ship's stern or clear ahead of it, the bow never on it.

use super::monitor::{monitor_quiet, read_ship, OwnAt};
use super::*;

/// Cells laid by the quiet return, at most, before the completion.
const MAX_QUIET_CELLS: usize = 48;

/// The pilot's cones are those of the domain sums times this: a return along the tangent of the
/// sum itself would close on a ship it overtakes until it lies alongside at the sum, where every
/// heading reads as inside the cone.
const PILOT_CONE_RATIO: f64 = 1.2;

/// The constant-velocity projection from a cell's end looked at this far ahead, s.
const PROJECTION_S: f64 = 600.0;

/// Samples of the straight look-ahead after a cell (s between them, and how many).
const LOOK_AHEAD_STEP_S: f64 = 10.0;
const LOOK_AHEAD_SAMPLES: usize = 10;

impl SearchPlanner<'_> {
    /// The candidate `c` brought home by the quiet return and completed: (cost, steps); `None`
    /// where a cell cannot be laid, no cell keeps the bow out of the cones, or no completion
    /// within [`MAX_QUIET_CELLS`] keeps the monitor's reading quiet. The result is a candidate
    /// like any other: judged whole by both judges before it is taken.
    pub(super) fn quiet_return(
        &self,
        ctx: &Ctx<'_>,
        world: &World,
        hold_deg: f64,
        c: &Laid,
        max_steps: usize,
    ) -> Option<(f64, Vec<Step>)> {
        let mut d = c.clone();
        let dest = self.world.destination();
        for _ in 0..MAX_QUIET_CELLS {
            if d.steps.len() + 2 >= max_steps {
                return None;
            }
            // Home from here once the direct return keeps the reading quiet.
            if d.steps.len() > c.steps.len() {
                if let Some(done) = self.finish(ctx, &d, max_steps) {
                    let track = tracks::straight_runs_merged(&tracks::track_of(&done.1));
                    if monitor_quiet(world, &track, hold_deg) {
                        return Some(done);
                    }
                }
            }
            // While a ship overtakes the own ship the course is kept (R_G6's second `keep`).
            let overtaken = reads(
                world,
                &d.pose.point(),
                d.pose.heading_deg,
                d.t_s,
                ctx.speed_mps,
                |r| r.overtaking,
            );
            let to_dest = rad_to_deg(bearing_rad(&d.pose.point(), &dest));
            let mut options: Vec<(f64, usize)> = ctx
                .fan
                .iter()
                .enumerate()
                .filter(|(_, f)| !overtaken || f.rudder_deg == 0.0)
                .map(|(i, f)| {
                    let end = d.pose.heading_deg + f.cell.heading_change_deg;
                    (wrap_180_deg(to_dest - end).abs(), i)
                })
                .collect();
            options.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut laid = false;
            for &(_, i) in &options {
                let f = &ctx.fan[i];
                let w = f.cell.lay_at(&d.pose);
                if !cell_is_quiet(world, &w, d.t_s, ctx.speed_mps) {
                    continue;
                }
                let reason = StepReason::SearchFan {
                    heading_change_deg: f.cell.heading_change_deg,
                };
                if self.lay_cell(ctx, &mut d, w, f.rudder_deg, reason) {
                    laid = true;
                    break;
                }
            }
            if !laid {
                return None;
            }
        }
        None
    }
}

/// True when some ship's reading satisfies `pred` with the own ship at `point`, heading
/// `heading_deg`, making `speed_mps` at `t_s`.
fn reads(
    world: &World,
    point: &nalgebra::Point2<f64>,
    heading_deg: f64,
    t_s: f64,
    speed_mps: f64,
    pred: impl Fn(&monitor::Reading) -> bool,
) -> bool {
    let own = OwnAt {
        point: *point,
        heading_deg,
        sog_mps: speed_mps,
        t_s,
    };
    let mut unit = None;
    (0..world.ships().len())
        .any(|j| read_ship(world, j, &own, &mut unit, PILOT_CONE_RATIO).is_some_and(|r| pred(&r)))
}

/// True when no ship's situation (R_G1, R_G3–R_G6) is possible at any sample of the laid
/// cell `w` laid at `t0_s` (its samples' times are from its start), nor on the straight run
/// after it, and straight on from its end no ship's projection comes within the sum (times
/// [`PILOT_CONE_RATIO`]) within [`PROJECTION_S`].
fn cell_is_quiet(world: &World, w: &WorldCell, t0_s: f64, speed_mps: f64) -> bool {
    let tr = &w.track;
    let sample_quiet = |k: usize| {
        let p = &tr[k];
        let (a, b) = if k + 1 < tr.len() {
            (p, &tr[k + 1])
        } else {
            (&tr[k.saturating_sub(1)], p)
        };
        let sog = if b.t_s > a.t_s {
            (b.point() - a.point()).norm() / (b.t_s - a.t_s)
        } else {
            speed_mps
        };
        !reads(world, &p.point(), p.heading_deg, t0_s + p.t_s, sog, |r| {
            r.situation
        })
    };
    if !(0..tr.len()).all(sample_quiet) {
        return false;
    }
    let u = cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(w.end.heading_deg));
    let t_end = t0_s + w.duration_s;
    // Straight on from the cell's end, no ship comes within its domain sum (times the pilot's
    // ratio) within the look-ahead of the projection.
    let ahead = w.end.point() + u * (speed_mps * PROJECTION_S);
    let clear = world.ships().iter().enumerate().all(|(j, ship)| {
        let (d, _) = cgtc_world::closest_approach(
            &w.end.point(),
            &ahead,
            t_end,
            t_end + PROJECTION_S,
            &ship.position_at(0.0),
            &ship.velocity,
        );
        d >= PILOT_CONE_RATIO * world.domain_sum_m(j)
    });
    if !clear {
        return false;
    }
    (1..=LOOK_AHEAD_SAMPLES).all(|k| {
        let dt = LOOK_AHEAD_STEP_S * k as f64;
        let point = w.end.point() + u * (speed_mps * dt);
        !reads(
            world,
            &point,
            w.end.heading_deg,
            t_end + dt,
            speed_mps,
            |r| r.situation,
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A world with one stopped ship at (`x_m`, `y_m`) (domain 900 m; the own 600 m: sum
    /// 1500 m, the pilot's cone 1800 m): the monitor's tests' world.
    fn world(x_m: f64, y_m: f64) -> World {
        super::super::monitor::tests::world(&format!(
            r#"(name: "buoy-like", x_east_m: {x_m}, y_north_m: {y_m}, course_deg: 0.0,
               speed_mps: 0.0, domain_radius_m: 900.0)"#
        ))
    }

    /// A straight cell north from the origin at 6 m/s for 100 s, sampled every 10 s.
    fn north_cell() -> WorldCell {
        let track: Vec<TrackPoint> = (0..=10)
            .map(|k| {
                let t = 10.0 * k as f64;
                TrackPoint::new(t, 0.0, 6.0 * t, 0.0, 0.0)
            })
            .collect();
        WorldCell {
            rudder_deg: 0.0,
            heading_change_deg: 0.0,
            central_angle_deg: 0.0,
            start: Pose::new(0.0, 0.0, 0.0),
            end: Pose::new(0.0, 600.0, 0.0),
            duration_s: 100.0,
            release_s: 0.0,
            track,
        }
    }

    #[test]
    fn a_cell_is_refused_where_straight_on_it_would_close_within_the_pilots_cone() {
        // The ship stopped at (1700, 4000) m. From the cell's end (0, 600) at t = 100 s the own
        // ship north at 6 m/s passes it abeam 3400 / 6 = 567 s later, 1700 m off: within the
        // 600 s projection, and below the pilot's 1.2 × 1500 = 1800 m, so refused. The
        // monitor's cone sees nothing: the relative speed 6 m/s covers 2520 m within 420 s and
        // the range is at least √(1700² + 2800²) = 3276 m up to the look-ahead's end (200 s).
        let w = world(1700.0, 4000.0);
        assert!(!cell_is_quiet(&w, &north_cell(), 0.0, 6.0));
        // 1900 m abeam: clear of 1800 m; the range at 200 s √(1900² + 2800²) = 3384 m > 2520 m.
        let w = world(1900.0, 4000.0);
        assert!(cell_is_quiet(&w, &north_cell(), 0.0, 6.0));
    }

    #[test]
    fn a_cell_is_refused_where_its_bow_points_into_a_near_ships_cone() {
        // The ship stopped 2400 m dead ahead of the cell's start, laid at t = 0: the range is
        // within the 2520 m that 6 m/s covers in 420 s, and the bow points straight at it — a
        // situation the monitor reads as begun.
        let w = world(0.0, 2400.0);
        assert!(!cell_is_quiet(&w, &north_cell(), 0.0, 6.0));
        // Laid 9000 m short of the ship (the ship at (0, 9600) m as seen from the cell's end):
        // the range at the look-ahead's end is 9600 − 1200 = 8400 m, nothing within reach, and
        // the ship lies dead ahead, so the projection from the cell's end meets it (0 m) only
        // after 9000 / 6 = 1500 s, beyond the 600 s looked at (5400 m off at their end): quiet.
        let w = world(0.0, 9600.0);
        assert!(cell_is_quiet(&w, &north_cell(), 0.0, 6.0));
    }
}
