//! The manoeuvre's candidates: every (wait, alteration) laid as far as its alteration, with a
//! lower bound of its cost, then tried in the bound's order — held until past and clear, home
//! by the direct return, the dogleg, the lattice from the hold's end, or the quiet return.
//!
//! The alteration is one fan cell, or (the second pass, only where no candidate of the first
//! keeps the monitor's reading quiet) the largest fan cell on a side followed by another on the
//! same side: where a give-way ship must turn to starboard toward a fast crossing ship, a turn
//! of one cell leaves the bow inside the cone around the ship's present position, which the
//! monitor reads as a collision possible; two cells sweep it past the cone early, while the
//! range is still more than the relative speed covers within the monitor's horizon. The third
//! pass, where still none is quiet, tries the one-cell alterations half a cell later (a straight
//! half cell before the waits): a stand-on ship's permission to act, or the moment a ship comes
//! within the monitor's reach, may fall between the whole cells' times.

use super::judge::{Judge, Verdict};
use super::tracks::{clear_in_s, track_of};
use super::*;

/// What the candidates tried so far have given: the cheapest quiet one, the cheapest loud one,
/// the tail searches spent, and the holds whose quiet return waits its turn.
#[derive(Default)]
pub(super) struct Tried {
    pub(super) best: Option<(f64, Vec<Step>)>,
    pub(super) loose: Option<(f64, Vec<Step>)>,
    /// The cheapest loud one on which the monitor would break none of its rules outright
    /// ([`super::monitor::monitor_breach`]).
    pub(super) mild: Option<(f64, Vec<Step>)>,
    pub(super) tails: usize,
}

/// A quiet return is taken only where it costs at most this many times the cheapest candidate
/// in hand that both judges pass (where there is one), and at most this many times the straight
/// way to the arrival disc plus [`MAX_DETOUR_CELLS`] cell radii: a seaman keeps clear of a
/// ship's bow, he does not sail twice the way for it.
const MAX_QUIET_COST_RATIO: f64 = 1.3;
const MAX_QUIET_DETOUR_RATIO: f64 = 2.0;

/// The kinds of candidate, tried in this order while none is quiet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Pass {
    /// One fan cell after 0 to [`MAX_WAIT_CELLS`] cells straight on.
    OneCell,
    /// The side's largest fan cell and another on the same side.
    TwoCells,
    /// One fan cell after half a cell and 0 to [`MAX_WAIT_CELLS`] cells straight on: the
    /// alteration timed between the whole cells' (a stand-on ship's permission to act, or a
    /// ship's reach, may fall in between).
    HalfCellLater,
}

/// The straight cell `w` cut at half its duration (steady straight running throughout, so the
/// next cell starts from the same steady state).
fn half_cell(w: WorldCell) -> WorldCell {
    let t = 0.5 * w.duration_s;
    crate::context::geometry::cut_at_time(w, t)
}

/// A candidate laid as far as its alteration: its cost's lower bound, the candidate, the hold
/// until every risky ship is past and clear (s).
pub(super) type Start = (f64, Laid, f64);

impl SearchPlanner<'_> {
    /// Every (wait, alteration) laid as far as its alteration, with a lower bound of its cost:
    /// what it has cost so far, the hold until past and clear, and the straight way from the
    /// hold's end to the arrival disc; sorted by the bound (ties: the order made). With
    /// `kind`: the alterations of one cell, or of two on one side, or of one cell after waits
    /// half a cell later (the module's doc).
    pub(super) fn starts(&self, ctx: &Ctx<'_>, judge: &Judge<'_>, kind: Pass) -> Vec<Start> {
        let two_cells = kind == Pass::TwoCells;
        let p = ctx.planner;
        let max_steps = p.scenario().settings.max_steps;
        let pass = &self.colregs.passage;
        let judge_world = judge.world;
        let risky = judge.risky;
        let min_turn = pass.apparent_deg + ALTERATION_PLANNING_MARGIN_DEG;
        let turns: Vec<&FanCell> = ctx
            .fan
            .iter()
            .filter(|f| f.cell.heading_change_deg.abs() >= min_turn)
            .collect();
        // The alterations: one cell each, or the side's largest and another of that side.
        let largest = |side: f64| {
            turns
                .iter()
                .filter(|f| f.cell.heading_change_deg * side > 0.0)
                .max_by(|a, b| {
                    a.cell
                        .heading_change_deg
                        .abs()
                        .total_cmp(&b.cell.heading_change_deg.abs())
                })
                .copied()
        };
        let alterations: Vec<Vec<&FanCell>> = if two_cells {
            [1.0, -1.0]
                .iter()
                .filter_map(|&side| largest(side).map(|l| (side, l)))
                .flat_map(|(side, l)| {
                    turns
                        .iter()
                        .filter(move |f| f.cell.heading_change_deg * side > 0.0)
                        .map(move |f| vec![l, *f])
                })
                .collect()
        } else {
            turns.iter().map(|f| vec![*f]).collect()
        };
        let mut starts: Vec<Start> = Vec::new();
        let mut prefix = Laid {
            pose: ctx.start,
            t_s: 0.0,
            sailed_m: 0.0,
            cost: 0.0,
            steps: Vec::new(),
        };
        let dest = self.world.destination();
        let tol = self.world.arrival_tolerance_m();
        let max_bound = MAX_DETOUR_RATIO * ((dest - ctx.start.point()).norm() - tol).max(0.0)
            + MAX_DETOUR_CELLS * p.radius_m();
        if kind == Pass::HalfCellLater {
            let w = half_cell(ctx.zero.lay_at(&prefix.pose));
            if !self.lay_cell(ctx, &mut prefix, w, 0.0, StepReason::Goal) {
                return Vec::new();
            }
        }
        for wait in 0..=MAX_WAIT_CELLS.min(max_steps) {
            // An encounter met late: the alteration begun at once only.
            if judge.late.is_some() && (wait > 0 || kind == Pass::HalfCellLater) {
                break;
            }
            if wait > 0 || kind == Pass::HalfCellLater {
                if !self.lay(ctx, &mut prefix, &ctx.zero, 0.0, StepReason::Goal) {
                    break;
                }
                // Standing on into a collision course: no later alteration mends it.
                let track: Vec<TrackPoint> = track_of(&prefix.steps);
                if risky.iter().any(|&j| {
                    colregs::projected_approach_below(
                        &track,
                        0.0,
                        &judge_world.ships()[j],
                        pass.soon_s,
                        judge_world.domain_sum_m(j),
                    )
                }) {
                    break;
                }
            }
            // A give-way ship of a head-on or crossing encounter, not yet past and clear, takes
            // the first action to starboard (rules 14, 15): a port turn fails both judges.
            let starboard_only = risky.iter().any(|&j| {
                ctx.rules.kinds[j].starboard_required()
                    && clear_in_s(&self.world, j, &prefix.pose, prefix.t_s, ctx.speed_mps) > 0.0
            });
            'alteration: for cells in alterations
                .iter()
                .filter(|a| !starboard_only || a[0].cell.heading_change_deg > 0.0)
            {
                let mut c = prefix.clone();
                for fc in cells {
                    let reason = StepReason::SearchFan {
                        heading_change_deg: fc.cell.heading_change_deg,
                    };
                    if !self.lay(ctx, &mut c, &fc.cell, fc.rudder_deg, reason) {
                        continue 'alteration;
                    }
                }
                // Held straight until every risky ship is past and clear.
                let hold_s = risky
                    .iter()
                    .map(|&j| clear_in_s(judge_world, j, &c.pose, c.t_s, ctx.speed_mps))
                    .fold(0.0, f64::max);
                if !hold_s.is_finite() {
                    continue;
                }
                let u =
                    cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(c.pose.heading_deg));
                let held_end = c.pose.point() + u * (hold_s * ctx.speed_mps);
                let bound =
                    c.cost + hold_s * ctx.speed_mps + ((dest - held_end).norm() - tol).max(0.0);
                if bound <= max_bound {
                    starts.push((bound, c, hold_s));
                }
            }
        }
        starts.sort_by(|a, b| a.0.total_cmp(&b.0));
        starts
    }

    /// Tries `starts` in order, keeping in `tried` the cheapest candidate both judges pass and
    /// the monitor's reading finds quiet ([`super::monitor::monitor_quiet`]), and the cheapest
    /// both judges pass; where none is quiet, the quiet returns ([`super::quiet`]) of the holds
    /// whose direct return was loud or could not be laid, in the bound's order, until one is.
    pub(super) fn try_starts(
        &self,
        ctx: &Ctx<'_>,
        judge: &Judge<'_>,
        starts: Vec<Start>,
        tried: &mut Tried,
    ) {
        let max_steps = ctx.planner.scenario().settings.max_steps;
        let Tried {
            best,
            loose,
            mild,
            tails,
        } = tried;
        let mut pending: Vec<Laid> = Vec::new();
        for (bound, mut c, hold_s) in starts {
            if best.as_ref().is_some_and(|b| b.0 <= bound) {
                break;
            }
            let until = c.t_s + hold_s;
            let mut ok = true;
            while c.t_s < until {
                if c.steps.len() + 2 >= max_steps
                    || !self.lay(ctx, &mut c, &ctx.zero, 0.0, StepReason::Goal)
                {
                    ok = false;
                    break;
                }
            }
            if !ok {
                continue;
            }
            let held = c.clone();
            let mut taken = false;
            // The quiet return is kept for once per start, at the first hold whose direct
            // return is loud or cannot be laid.
            let mut piloted = false;
            for extra in 0..=MAX_EXTRA_QUIET_CELLS {
                // Past the usual extra hold only while the judges pass a return the monitor
                // would flag: a longer hold may bring the ships out of its reach.
                if extra > MAX_EXTRA_HOLD_CELLS && !taken {
                    break;
                }
                let direct = self.finish(ctx, &c, max_steps);
                let laid = direct.is_some();
                if let Some(done) = direct {
                    if best.as_ref().is_some_and(|b| b.0 <= done.0) {
                        break;
                    }
                    match self.consider(ctx, judge, done, best, loose, mild) {
                        Verdict::Quiet => break,
                        Verdict::Loud => {
                            taken = true;
                            // A return in two legs may keep the bow off the ships.
                            let quiet = self.dogleg(ctx, &c, max_steps).is_some_and(|d| {
                                self.consider(ctx, judge, d, best, loose, mild) == Verdict::Quiet
                            });
                            if quiet {
                                break;
                            }
                        }
                        Verdict::Failed => {}
                    }
                }
                if !piloted && (taken || !laid) {
                    piloted = true;
                    pending.push(c.clone());
                }
                if c.steps.len() + 2 >= max_steps
                    || !self.lay(ctx, &mut c, &ctx.zero, 0.0, StepReason::Goal)
                {
                    break;
                }
            }
            // No direct return passes, and no candidate has yet: the lattice from the hold's end
            // (obstacles, another ship in the way home), judged as every candidate is.
            if !taken && *tails < MAX_TAIL_SEARCHES && best.is_none() && loose.is_none() {
                *tails += 1;
                if let Some(done) = self.tail_search(ctx, &held) {
                    self.consider(ctx, judge, done, best, loose, mild);
                }
            }
        }
        let dest = self.world.destination();
        let quiet_bound = MAX_QUIET_DETOUR_RATIO
            * ((dest - ctx.start.point()).norm() - self.world.arrival_tolerance_m()).max(0.0)
            + MAX_DETOUR_CELLS * ctx.planner.radius_m();
        for c in pending {
            if best.is_some() {
                break;
            }
            if let Some(d) = self.quiet_return(ctx, judge.world, judge.hold_deg, &c, max_steps) {
                // A quiet return far longer than the plan in hand, or than the way, is not
                // worth its length.
                if loose
                    .as_ref()
                    .is_some_and(|l| d.0 > MAX_QUIET_COST_RATIO * l.0)
                    || d.0 > quiet_bound
                {
                    continue;
                }
                self.consider(ctx, judge, d, best, loose, mild);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_a_straight_cell_ends_halfway_in_the_same_steady_state() {
        // North at 6 m/s for 97 s, sampled every 10 s and at the end: cut at 48.5 s, the end
        // 291 m north (between the samples at 40 and 50 s), heading and helm unchanged.
        let mut track: Vec<TrackPoint> = (0..=9)
            .map(|k| TrackPoint::new(10.0 * k as f64, 0.0, 60.0 * k as f64, 0.0, 0.0))
            .collect();
        track.push(TrackPoint::new(97.0, 0.0, 582.0, 0.0, 0.0));
        let w = WorldCell {
            rudder_deg: 0.0,
            heading_change_deg: 0.0,
            central_angle_deg: 0.0,
            start: Pose::new(0.0, 0.0, 0.0),
            end: Pose::new(0.0, 582.0, 0.0),
            duration_s: 97.0,
            release_s: 0.0,
            track,
        };
        let h = half_cell(w);
        assert_eq!(h.duration_s, 48.5);
        let last = h.track.last().expect("a sample");
        assert_eq!(
            (last.t_s, last.x_east_m, last.heading_deg),
            (48.5, 0.0, 0.0)
        );
        assert!((last.y_north_m - 291.0).abs() < 1e-9);
        assert_eq!(h.track.len(), 6); // 0, 10, 20, 30, 40 s and the cut
        assert!((h.end.y_north_m - 291.0).abs() < 1e-9 && h.end.heading_deg == 0.0);
    }
}
