//! A completed candidate judged (quiet, loud or failed) and kept where it is the cheapest of its
//! kind, and the return in two legs tried where a direct return is loud.

use super::monitor::{monitor_breach, monitor_quiet};
use super::tracks::{straight_runs_merged, track_of};
use super::*;

/// What a candidate is judged against: the grown world, the ships that pose a risk, the
/// passage's `hold_deg`, and whether the encounter was met late ([`Judge::late`]).
pub(super) struct Judge<'a> {
    pub(super) world: &'a World,
    pub(super) risky: &'a [usize],
    pub(super) hold_deg: f64,
    /// The encounter met late, with the number of cells of the alteration tried (1, or 2 for
    /// a side's largest fan cell and another): no candidate keeps every ship off a collision
    /// course from the start (a ship already on one, or one whose projection the first turn
    /// cannot help crossing — a head-on ship fine on the starboard bow, met inside the
    /// look-ahead). A candidate then acts at once (its first steps the alteration) and a
    /// collision course is excused while that alteration is under way, never after it; every
    /// other duty of both judges holds as before. The passage judge still reports the
    /// collision course. `None`: the usual judging.
    pub(super) late: Option<usize>,
}

/// The end (s) of a candidate's alteration of `cells` cells where it begins at once — its
/// first `cells` steps the alteration's fan cells, steering, from the start of the track —
/// or `None` where it does not.
pub(super) fn immediate_alteration_end_s(steps: &[Step], cells: usize) -> Option<f64> {
    let alteration = steps.get(..cells)?;
    let steering = |s: &Step| {
        matches!(s.reason, StepReason::SearchFan { .. })
            && s.rudder_deg.abs() >= crate::NEGLIGIBLE_RUDDER_DEG
    };
    (cells > 0 && alteration.iter().all(steering)).then(|| alteration[cells - 1].end_t_s)
}

/// A judged candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Verdict {
    /// Both judges pass it and the monitor's reading is quiet.
    Quiet,
    /// Both judges pass it; the monitor's reading is not quiet.
    Loud,
    /// Some judge fails it, or it is no cheaper than what is in hand.
    Failed,
}

impl SearchPlanner<'_> {
    /// Judges a completed candidate and keeps it where it is the cheapest of its kind: quiet
    /// (both judges and the monitor's reading), loud (both judges only), or failed.
    pub(super) fn consider(
        &self,
        ctx: &Ctx<'_>,
        judge: &Judge<'_>,
        done: (f64, Vec<Step>),
        best: &mut Option<(f64, Vec<Step>)>,
        loose: &mut Option<(f64, Vec<Step>)>,
        mild: &mut Option<(f64, Vec<Step>)>,
    ) -> Verdict {
        if best.as_ref().is_some_and(|b| b.0 <= done.0) {
            return Verdict::Failed;
        }
        // Met late: a collision course is excused until the end of an alteration begun at once.
        let excused_until_s = match judge.late {
            Some(cells) => match immediate_alteration_end_s(&done.1, cells) {
                Some(t_s) => Some(t_s),
                None => return Verdict::Failed,
            },
            None => None,
        };
        let track = straight_runs_merged(&track_of(&done.1));
        let quiet = monitor_quiet(judge.world, &track, judge.hold_deg);
        let cheaper = |slot: &Option<(f64, Vec<Step>)>| slot.as_ref().is_none_or(|b| done.0 < b.0);
        // Of those it would flag, one that breaks none of its rules outright (only a situation
        // begun after the start, which a plan may meet) is kept aside as `mild` where it is the
        // cheapest such: read only then (the second scan of the track is not needed otherwise).
        let gentle = !quiet
            && cheaper(mild)
            && monitor_breach(judge.world, &track, judge.hold_deg).is_none();
        // A candidate the monitor would flag, no cheaper than the one in hand of its kind that
        // both judges pass, is not judged.
        if !(quiet || cheaper(loose) || gentle) {
            return Verdict::Failed;
        }
        if !self.passes(ctx, judge.world, judge.risky, &track, excused_until_s) {
            return Verdict::Failed;
        }
        if quiet {
            *best = Some(done);
            return Verdict::Quiet;
        }
        if gentle {
            *mild = Some(done.clone());
        }
        // Loud only where it is the cheapest of the loud (what the candidates' search goes on
        // from: the dogleg, the longer holds, the quiet return); a costlier gentle one is kept
        // aside and changes nothing of that search.
        if cheaper(loose) {
            *loose = Some(done);
            Verdict::Loud
        } else {
            Verdict::Failed
        }
    }

    /// The candidate's return in two legs: a fan cell of about half the turn toward the
    /// destination, two cells straight on, then the completion.
    pub(super) fn dogleg(
        &self,
        ctx: &Ctx<'_>,
        c: &Laid,
        max_steps: usize,
    ) -> Option<(f64, Vec<Step>)> {
        let to_dest = rad_to_deg(bearing_rad(&c.pose.point(), &self.world.destination()));
        let half = 0.5 * wrap_180_deg(to_dest - c.pose.heading_deg);
        let fc = ctx
            .fan
            .iter()
            .filter(|f| f.cell.heading_change_deg * half > 0.0)
            .min_by(|a, b| {
                (a.cell.heading_change_deg - half)
                    .abs()
                    .total_cmp(&(b.cell.heading_change_deg - half).abs())
            })?;
        let mut d = c.clone();
        let reason = StepReason::SearchFan {
            heading_change_deg: fc.cell.heading_change_deg,
        };
        if d.steps.len() + 4 >= max_steps || !self.lay(ctx, &mut d, &fc.cell, fc.rudder_deg, reason)
        {
            return None;
        }
        for _ in 0..2 {
            if !self.lay(ctx, &mut d, &ctx.zero, 0.0, StepReason::Goal) {
                return None;
            }
        }
        self.finish(ctx, &d, max_steps)
    }
}
