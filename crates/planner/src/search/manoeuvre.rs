//! The seaman's manoeuvre, tried before the lattice is searched when some ship carries a duty:
//! stand on for a few cells or none, then one alteration of a fan heading change, held straight
//! until every ship that poses a risk is past and clear, then back toward the destination on the
//! search's own completion (the eq. 8 cell and the straight run). Each candidate is judged whole
//! by both of [`cgtc_colregs`]'s judges — the first action ([`colregs::evaluate`]) and the whole
//! passage ([`colregs::judge_passage`]) — against the domains grown by the passage's planning
//! margin, and by the constant-velocity projection over the whole track (no collision course
//! within `soon_s`, also after the ship is past and clear, as TUM's R_G1 reads it). The
//! cheapest candidate that every judge passes is the plan; where none does, the lattice search
//! runs as before.
//!
//! Why a pattern and not only costs: the duties are about the whole passage (an early and large
//! alteration, held until past and clear), which the lattice's per-cell costs see only in part;
//! the pattern is what the rules describe and what a seaman does, and it is checked, not assumed.

use super::*;
use cgtc_cells::Pose;
use colregs::Role;

/// Cells sailed straight on before the alteration, at most (the candidates of a stand-on ship
/// wait for its action to be permitted; a give-way ship's stop once it would be late).
const MAX_WAIT_CELLS: usize = 12;

/// Straight cells after the ships are past and clear before the return, at most (a return that
/// would bring a ship back onto a collision course waits).
const MAX_EXTRA_HOLD_CELLS: usize = 4;

/// Where no direct return passes and no candidate has passed yet, the lattice searched from the
/// hold's end: at most this many times per plan (for the candidates of the lowest bounds), each
/// with this expansion budget.
const MAX_TAIL_SEARCHES: usize = 3;
const TAIL_EXPANSIONS: usize = 400;

/// One candidate's state while it is laid.
#[derive(Clone)]
struct Laid {
    pose: Pose,
    t_s: f64,
    sailed_m: f64,
    cost: f64,
    steps: Vec<Step>,
}

impl SearchPlanner<'_> {
    /// The cheapest seaman's manoeuvre every judge passes: (cost, steps); `None` when the rules
    /// are off, no ship carries a duty, or no candidate passes.
    pub(super) fn manoeuvre(&self, ctx: &Ctx<'_>) -> Option<(f64, Vec<Step>)> {
        if !ctx.rules.active() || !self.settings.manoeuvre {
            return None;
        }
        let p = ctx.planner;
        let sc = p.scenario();
        let max_steps = sc.settings.max_steps;
        let pass = &self.colregs.passage;
        let risky: Vec<usize> = (0..self.world.ships().len())
            .filter(|&j| ctx.rules.kinds[j].role() != Role::None)
            .collect();
        // The judges' world: the own domain grown by the planning margin of the largest sum,
        // so that the sailed (re-simulated) track passes where the planned one does.
        let margin_m = pass.planning_margin_ratio
            * risky
                .iter()
                .map(|&j| self.world.domain_sum_m(j))
                .fold(0.0, f64::max);
        let judge_world = World::new(sc, p.domain_m() + margin_m, p.radius_m());
        let min_turn = pass.apparent_deg + ALTERATION_PLANNING_MARGIN_DEG;
        let turns: Vec<&FanCell> = ctx
            .fan
            .iter()
            .filter(|f| f.cell.heading_change_deg.abs() >= min_turn)
            .collect();
        // Every (wait, turn) laid as far as its alteration, with a lower bound of its cost: what
        // it has cost so far, the hold until past and clear, and the straight way from the
        // hold's end to the arrival disc. Tried in the bound's order (ties: the order made).
        let mut starts: Vec<(f64, Laid, f64)> = Vec::new();
        let mut prefix = Laid {
            pose: ctx.start,
            t_s: 0.0,
            sailed_m: 0.0,
            cost: 0.0,
            steps: Vec::new(),
        };
        let dest = self.world.destination();
        let tol = self.world.arrival_tolerance_m();
        for wait in 0..=MAX_WAIT_CELLS.min(max_steps) {
            if wait > 0 {
                if !self.lay(ctx, &mut prefix, &ctx.zero, 0.0, StepReason::Goal) {
                    break;
                }
                // Standing on into a collision course: no later alteration mends it.
                let track: Vec<TrackPoint> = track_of(&prefix.steps);
                if risky.iter().any(|&j| {
                    colregs::projected_approach_m(&track, 0.0, &judge_world.ships()[j], pass.soon_s)
                        < judge_world.domain_sum_m(j)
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
            for fc in turns
                .iter()
                .filter(|f| !starboard_only || f.cell.heading_change_deg > 0.0)
            {
                let mut c = prefix.clone();
                let reason = StepReason::SearchFan {
                    heading_change_deg: fc.cell.heading_change_deg,
                };
                if !self.lay(ctx, &mut c, &fc.cell, fc.rudder_deg, reason) {
                    continue;
                }
                // Held straight until every risky ship is past and clear.
                let hold_s = risky
                    .iter()
                    .map(|&j| clear_in_s(&judge_world, j, &c.pose, c.t_s, ctx.speed_mps))
                    .fold(0.0, f64::max);
                if !hold_s.is_finite() {
                    continue;
                }
                let u = cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(
                    c.pose.heading_deg,
                ));
                let held_end = c.pose.point() + u * (hold_s * ctx.speed_mps);
                let bound =
                    c.cost + hold_s * ctx.speed_mps + ((dest - held_end).norm() - tol).max(0.0);
                starts.push((bound, c, hold_s));
            }
        }
        starts.sort_by(|a, b| a.0.total_cmp(&b.0));
        // The cheapest candidate both judges pass and the monitor's reading finds quiet
        // ([`monitor_quiet`]), and the cheapest both judges pass.
        let mut best: Option<(f64, Vec<Step>)> = None;
        let mut loose: Option<(f64, Vec<Step>)> = None;
        let mut tails = 0usize;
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
            for _ in 0..=MAX_EXTRA_HOLD_CELLS {
                if let Some(done) = self.finish(ctx, &c, max_steps) {
                    if best.as_ref().is_some_and(|b| b.0 <= done.0) {
                        break;
                    }
                    let track = straight_runs_merged(&track_of(&done.1));
                    let quiet = monitor_quiet(&judge_world, &track, pass.hold_deg);
                    // A candidate the monitor would flag, no cheaper than the one in hand that
                    // both judges pass, is not judged.
                    let worth = quiet || loose.as_ref().is_none_or(|b| done.0 < b.0);
                    if worth && self.passes(ctx, &judge_world, &risky, &track) {
                        taken = true;
                        if quiet {
                            best = Some(done);
                            break;
                        }
                        // Both judges pass it; a longer hold may quiet the monitor too.
                        loose = Some(done);
                    }
                }
                if c.steps.len() + 2 >= max_steps
                    || !self.lay(ctx, &mut c, &ctx.zero, 0.0, StepReason::Goal)
                {
                    break;
                }
            }
            // No direct return passes, and no candidate has yet: the lattice from the hold's end
            // (obstacles, another ship in the way home), judged as every candidate is.
            if !taken && tails < MAX_TAIL_SEARCHES && best.is_none() && loose.is_none() {
                tails += 1;
                if let Some(done) = self.tail_search(ctx, &held) {
                    if best.as_ref().is_none_or(|b| done.0 < b.0) {
                        let track = straight_runs_merged(&track_of(&done.1));
                        let quiet = monitor_quiet(&judge_world, &track, pass.hold_deg);
                        let worth = quiet || loose.as_ref().is_none_or(|b| done.0 < b.0);
                        if worth && self.passes(ctx, &judge_world, &risky, &track) {
                            if quiet {
                                best = Some(done);
                            } else {
                                loose = Some(done);
                            }
                        }
                    }
                }
            }
        }
        best.or(loose)
    }

    /// Lays `cell` (rudder `rudder_deg`) at the candidate's pose if its track is clear of every
    /// obstacle and ship with the search's buffer; false when it is not.
    fn lay(
        &self,
        ctx: &Ctx<'_>,
        c: &mut Laid,
        cell: &cgtc_cells::Cell,
        rudder_deg: f64,
        reason: StepReason,
    ) -> bool {
        self.lay_cell(ctx, c, cell.lay_at(&c.pose), rudder_deg, reason)
    }

    /// [`Self::lay`] for a cell already laid at the candidate's pose.
    fn lay_cell(
        &self,
        ctx: &Ctx<'_>,
        c: &mut Laid,
        w: WorldCell,
        rudder_deg: f64,
        reason: StepReason,
    ) -> bool {
        let len = track_length_m(&w.track);
        if !self
            .world
            .track_is_clear(&w.track, c.t_s, self.buffer(ctx, c.sailed_m + len))
        {
            return false;
        }
        c.steps
            .push(ctx.planner.step_from(&w, c.t_s, reason, false));
        c.cost += len + self.steer_cost(ctx, rudder_deg);
        c.sailed_m += len;
        c.t_s += w.duration_s;
        c.pose = w.end;
        true
    }

    /// The candidate completed toward the destination by the search's completion: (cost,
    /// steps).
    fn finish(&self, ctx: &Ctx<'_>, c: &Laid, max_steps: usize) -> Option<(f64, Vec<Step>)> {
        // A destination more than a cell's turn off the bow: the largest cells toward it first
        // (at most two: a half turn).
        let mut c = c.clone();
        for _ in 0..2 {
            let (rudder, reason, _) = ctx.planner.goal_choice(&c.pose);
            if reason == StepReason::Goal || c.steps.len() + 2 >= max_steps {
                break;
            }
            let w = ctx.planner.library().generate(&c.pose, rudder).ok()?;
            if !self.lay_cell(ctx, &mut c, w, rudder, reason) {
                return None;
            }
        }
        let node = Node {
            pose: c.pose,
            t_s: c.t_s,
            g: c.cost,
            sailed_m: c.sailed_m,
            parent: ROOT,
            rudder_deg: 0.0,
            reason: StepReason::Goal,
            acted: ctx.rules.duty_bits(),
            held_deg: f64::NAN,
            depth: c.steps.len(),
        };
        let goal = ctx.planner.goal_choice(&c.pose);
        let mut cut = false;
        let (_, tail, _) = self.complete(
            ctx,
            &node,
            &goal,
            max_steps - c.steps.len().min(max_steps),
            &mut cut,
        )?;
        let cost = c.cost
            + tail
                .iter()
                .map(|s| track_length_m(&s.track) + self.steer_cost(ctx, s.rudder_deg))
                .sum::<f64>();
        let mut steps = c.steps.clone();
        steps.extend(tail);
        Some((cost, steps))
    }

    /// The candidate completed by the lattice searched from its last state (the rules' costs
    /// with every ship acted for; at most [`TAIL_EXPANSIONS`]): (cost, steps).
    fn tail_search(&self, ctx: &Ctx<'_>, c: &Laid) -> Option<(f64, Vec<Step>)> {
        let p = ctx.planner;
        let root = Node {
            pose: c.pose,
            t_s: c.t_s,
            g: 0.0,
            sailed_m: c.sailed_m,
            parent: ROOT,
            rudder_deg: 0.0,
            reason: StepReason::Goal,
            acted: ctx.rules.duty_bits(),
            held_deg: f64::NAN,
            depth: c.steps.len(),
        };
        let r = self.run(
            ctx,
            Instant::now(),
            false,
            ctx.weight,
            TAIL_EXPANSIONS,
            None,
            Some(&root),
        );
        let (_, last, tail) = r.best?;
        let mut steps = c.steps.clone();
        for &n in &chain_to(&r.nodes, last) {
            let node = &r.nodes[n];
            let parent = &r.nodes[node.parent];
            let cell = p.library().generate(&parent.pose, node.rudder_deg).ok()?;
            steps.push(p.step_from(&cell, parent.t_s, node.reason.clone(), false));
        }
        steps.extend(tail);
        let cost = c.cost
            + steps[c.steps.len()..]
                .iter()
                .map(|s| track_length_m(&s.track) + self.steer_cost(ctx, s.rudder_deg))
                .sum::<f64>();
        Some((cost, steps))
    }

    /// True when every judge passes the candidate's whole track.
    fn passes(
        &self,
        ctx: &Ctx<'_>,
        judge_world: &World,
        risky: &[usize],
        track: &[TrackPoint],
    ) -> bool {
        let st = &self.colregs;
        if risky.iter().any(|&j| {
            colregs::projected_approach_m(track, 0.0, &judge_world.ships()[j], st.passage.soon_s)
                < judge_world.domain_sum_m(j)
        }) {
            return false;
        }
        // Against the grown domains (the margins of distance) and the true ones (a stand-on
        // ship's permission to act comes later with smaller domains: no margin there).
        [judge_world, &self.world].iter().all(|w| {
            colregs::evaluate(w, track, ctx.speed_mps, st)
                .iter()
                .all(|e| e.compliant)
                && colregs::judge_passage(w, track, ctx.speed_mps, st)
                    .iter()
                    .all(|r| r.compliant)
        })
    }
}

/// The track of `steps`, one sample per instant (a step's first sample is the one before's
/// last).
fn track_of(steps: &[Step]) -> Vec<TrackPoint> {
    let mut track: Vec<TrackPoint> = Vec::new();
    for p in steps.iter().flat_map(|s| s.track.iter()) {
        if track.last().is_none_or(|l| p.t_s > l.t_s) {
            track.push(*p);
        }
    }
    track
}

/// `track` without the samples inside its straight runs: a sample whose neighbours share its
/// heading, with the helm amidships and the same velocity (m/s, to 1e-9) on both sides, lies
/// on the line between them at its time, so the judges — exact between samples, the own ship
/// moving linearly from one to the next — read the same track from fewer samples. A sample is
/// kept at least every `MONITOR_STEP_S`, where [`monitor_quiet`] reads the track (TUM's
/// monitor samples it every 10 s).
fn straight_runs_merged(track: &[TrackPoint]) -> Vec<TrackPoint> {
    const EPS: f64 = 1e-9;
    const MONITOR_STEP_S: f64 = 5.0;
    let mut out: Vec<TrackPoint> = Vec::with_capacity(track.len());
    for (i, p) in track.iter().enumerate() {
        if i == 0 || i + 1 == track.len() {
            out.push(*p);
            continue;
        }
        let (a, b) = (&track[i - 1], &track[i + 1]);
        let v_in = (p.point() - a.point()) / (p.t_s - a.t_s);
        let v_out = (b.point() - p.point()) / (b.t_s - p.t_s);
        let straight = p.rudder_deg == 0.0
            && a.rudder_deg == 0.0
            && (p.heading_deg - a.heading_deg).abs() < EPS
            && (b.heading_deg - p.heading_deg).abs() < EPS
            && (v_in - v_out).norm() < EPS;
        let due = out.last().is_some_and(|l| p.t_s - l.t_s >= MONITOR_STEP_S);
        if !straight || due {
            out.push(*p);
        }
    }
    out
}

/// The time (s from `t_s`) until ship `j` is past and clear of the own ship sailing straight on
/// from `pose` at `speed_mps`: at or after the closest approach, the range opening and at least
/// the domain sum; infinite where it never is (no relative motion inside the sum).
fn clear_in_s(world: &World, j: usize, pose: &Pose, t_s: f64, speed_mps: f64) -> f64 {
    let s = &world.ships()[j];
    let sum = world.domain_sum_m(j);
    let r0 = s.position_at(t_s) - pose.point();
    let v =
        cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(pose.heading_deg)) * speed_mps;
    let w = s.velocity - v;
    let w2 = w.norm_squared();
    if w2 == 0.0 {
        return if r0.norm() >= sum { 0.0 } else { f64::INFINITY };
    }
    let tc = (-r0.dot(&w) / w2).max(0.0);
    if (r0 + w * tc).norm() >= sum {
        return tc;
    }
    let miss2 = (r0 + w * (-r0.dot(&w) / w2)).norm_squared();
    -r0.dot(&w) / w2 + ((sum * sum - miss2).max(0.0) / w2).sqrt()
}

/// True when TUM's CommonOcean monitor (`commonocean-rules` 1.0.3) would see no situation arise
/// along `track`, as its predicates compute it: for every ship, `collision_possible_soon`
/// (R_G1) never holds, `collision_possible` (the situations of R_G3–R_G6) never begins after
/// the start, and while it holds from the start the heading stays within `hold_deg` of the
/// first (R_G6's `no_turning`). The monitor builds its velocity obstacle toward the other
/// ship's present position and discards the shift by the other's velocity
/// (`VO.translate_rotate` returns a new polygon that `collision_possible` does not keep), so a
/// collision is "possible" there when the own velocity itself points into the cone of the
/// domain sum around the other ship's present position and the relative speed would cover the
/// range within the horizon (300 s soon, 420 s for the situations). Checked at every track
/// sample against `world`'s domain sums (grown by the planning margin there). A preference of
/// the manoeuvre, not a judge: a plan that points its bow at a near ship reads as standing
/// into danger to that ship too.
fn monitor_quiet(world: &World, track: &[TrackPoint], hold_deg: f64) -> bool {
    const SOON_S: f64 = 300.0;
    const SITUATION_S: f64 = 420.0;
    let ships = world.ships();
    // Per ship: the heading at which a situation began and still holds.
    let mut began: Vec<Option<f64>> = vec![None; ships.len()];
    for (i, p) in track.iter().enumerate() {
        let q = track.get(i + 1).unwrap_or(p);
        let prev = if i > 0 { &track[i - 1] } else { p };
        let (a, b) = if q.t_s > p.t_s { (p, q) } else { (prev, p) };
        let sog = if b.t_s > a.t_s {
            (b.point() - a.point()).norm() / (b.t_s - a.t_s)
        } else {
            0.0
        };
        let mut v_own: Option<nalgebra::Vector2<f64>> = None;
        for (j, ship) in ships.iter().enumerate() {
            let los = ship.position_at(p.t_s) - p.point();
            let d = los.norm();
            // No relative speed can cover the range within the horizon: nothing possible.
            if d > (ship.speed_mps + sog) * SITUATION_S {
                began[j] = None;
                continue;
            }
            let sum = world.domain_sum_m(j);
            let v = *v_own.get_or_insert_with(|| {
                cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(p.heading_deg)) * sog
            });
            let in_cone = d <= sum || {
                let n = v.norm();
                n > 0.0 && v.dot(&los) / (n * d) > (1.0 - (sum / d).powi(2)).max(0.0).sqrt()
            };
            let rel = (ship.velocity - v).norm();
            let possible = |horizon_s: f64| in_cone && rel * horizon_s >= d;
            if possible(SOON_S) {
                return false;
            }
            match (possible(SITUATION_S), began[j]) {
                (true, None) if i > 0 => return false,
                (true, None) => began[j] = Some(p.heading_deg),
                (true, Some(h0)) if wrap_180_deg(p.heading_deg - h0).abs() > hold_deg => {
                    return false
                }
                (false, Some(_)) => began[j] = None,
                _ => {}
            }
        }
    }
    true
}
