//! The seaman's manoeuvre, tried before the lattice is searched when some ship carries a duty:
//! stand on for a few cells or none, then one alteration of a fan heading change, held straight
//! until every ship that poses a risk is past and clear, then back toward the destination on the
//! search's own completion (the eq. 8 cell and the straight run). Each candidate is judged whole
//! by both of [`cgtc_colregs`]'s judges — the first action ([`colregs::evaluate`]) and the whole
//! passage ([`colregs::judge_passage`]) — against the domains grown by the passage's planning
//! margin, and by the constant-velocity projection over the whole track (no collision course
//! within `soon_s`, also after the ship is past and clear, as TUM's R_G1 reads it). The
//! cheapest candidate that every judge passes is the plan, preferring one on which TUM's
//! monitor's reading stays quiet ([`monitor`]), else one on which it would break none of its
//! rules outright ([`monitor::monitor_breach`]); where no direct return is quiet, the quiet
//! return ([`quiet`]) and the two-cell alterations ([`candidates`]) are tried; where no
//! candidate passes, the encounter is taken as met late ([`judge::Judge::late`]: an
//! alteration begun at once, the collision course excused while it is under way), and where
//! none passes even so, the lattice search runs as before.
//!
//! Why a pattern and not only costs: the duties are about the whole passage (an early and large
//! alteration, held until past and clear), which the lattice's per-cell costs see only in part;
//! the pattern is what the rules describe and what a seaman does, and it is checked, not assumed.

use super::*;
use colregs::Role;

mod candidates;
mod judge;
mod monitor;
mod quiet;
mod tracks;

use candidates::{Pass, Tried};
use judge::Judge;
use tracks::track_of;

/// Cells sailed straight on before the alteration, at most (the candidates of a stand-on ship
/// wait for its action to be permitted; a give-way ship's stop once it would be late).
const MAX_WAIT_CELLS: usize = 12;

/// Straight cells after the ships are past and clear before the return, at most (a return that
/// would bring a ship back onto a collision course waits).
const MAX_EXTRA_HOLD_CELLS: usize = 4;

/// The extra hold, at most, of a candidate whose return both judges pass but TUM's monitor's
/// reading does not ([`monitor::monitor_quiet`]).
const MAX_EXTRA_QUIET_CELLS: usize = 12;

/// The longest manoeuvre tried: its cost's lower bound at most this many times the straight way
/// to the arrival disc, plus [`MAX_DETOUR_CELLS`] cell radii. Beyond it (a hold alongside a ship
/// of about the own speed, which takes an hour to be past and clear) the lattice plans.
const MAX_DETOUR_RATIO: f64 = 3.0;
const MAX_DETOUR_CELLS: f64 = 4.0;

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

impl Laid {
    /// The lattice's node at the candidate's last state, every duty taken as acted on, its cost
    /// so far `g`.
    fn node(&self, ctx: &Ctx<'_>, g: f64) -> Node {
        Node {
            pose: self.pose,
            t_s: self.t_s,
            g,
            sailed_m: self.sailed_m,
            parent: ROOT,
            rudder_deg: 0.0,
            reason: StepReason::Goal,
            acted: ctx.rules.duty_bits(),
            held_deg: f64::NAN,
            depth: self.steps.len(),
            order: 0,
            change: false,
        }
    }
}

impl SearchPlanner<'_> {
    /// The plan of [`Self::manoeuvre`], unaudited, with what the search did (no expansion), and
    /// where it is of an encounter met late whether TUM's monitor, as the search reads it, would
    /// flag it (`Some(loud)`; the lattice's plan may then do better:
    /// [`Self::lattice_does_better`]).
    pub(super) fn manoeuvre_plan(
        &self,
        ctx: &Ctx<'_>,
    ) -> Option<(Plan, SearchStats, Option<bool>)> {
        let (cost, steps, loud, late) = self.manoeuvre(ctx)?;
        let late_and_loud = late.map(|_| loud.is_some());
        let mut note = late.map_or(String::new(), |t_s| {
            format!(
                "; the encounter met late (a collision course from the start or in the first \
                 turn): an alteration begun at once, its first cell done at {t_s:.0} s"
            )
        });
        if let Some(l) = loud {
            note.push_str(&format!(
                "; TUM's monitor, as the search reads it, would see {}",
                l.describe()
            ));
        }
        let plan = ctx.planner.finish_plan(
            steps,
            Ok(format!(
                "arrived (search: the seaman's manoeuvre, cost {cost:.0}{note})"
            )),
        );
        let stats = SearchStats {
            expansions: 0,
            cells_checked: 0,
            outcome: SearchOutcome::Found,
            cost: Some(cost),
            phase: SearchPhase::Manoeuvre,
        };
        Some((plan, stats, late_and_loud))
    }

    /// In an encounter met late, whether the lattice's plan (`steps`) is to be taken over the
    /// manoeuvre (which the monitor would flag where `manoeuvre_loud`): where it keeps every
    /// duty of both judges — the lattice, with engine orders, may slow down where no alteration
    /// begun at once can keep the collision-course duty — or, against a loud manoeuvre, every
    /// duty but the collision course with the monitor quiet on it (a stand-on ship holding on).
    pub(super) fn lattice_does_better(
        &self,
        ctx: &Ctx<'_>,
        steps: &[Step],
        manoeuvre_loud: bool,
    ) -> bool {
        let (judge_world, risky) = self.judge_world(ctx);
        let track = tracks::straight_runs_merged(&track_of(steps));
        self.passes(ctx, &judge_world, &risky, &track, None)
            || (manoeuvre_loud
                && monitor::monitor_quiet(&judge_world, &track, self.colregs.passage.hold_deg)
                && self.passes(ctx, &judge_world, &risky, &track, Some(f64::INFINITY)))
    }

    /// The judges' world — the own domain grown by the planning margin of the largest sum, so
    /// that the sailed (re-simulated) track passes where the planned one does — and the ships
    /// that pose a risk.
    fn judge_world(&self, ctx: &Ctx<'_>) -> (World, Vec<usize>) {
        let p = ctx.planner;
        let risky: Vec<usize> = (0..self.world.ships().len())
            .filter(|&j| ctx.rules.kinds[j].role() != Role::None)
            .collect();
        let margin_m = self.colregs.passage.planning_margin_ratio
            * risky
                .iter()
                .map(|&j| self.world.domain_sum_m(j))
                .fold(0.0, f64::max);
        let judge_world = World::new(p.scenario(), p.domain_m() + margin_m, p.radius_m());
        (judge_world, risky)
    }

    /// The cheapest seaman's manoeuvre every judge passes: (cost, steps, where no candidate
    /// keeps the monitor's reading quiet the first thing it reads, and where the encounter was
    /// met late the end of the alteration that ends its collision course); `None` when the
    /// rules are off, no ship carries a duty, or no candidate passes.
    #[allow(clippy::type_complexity)]
    fn manoeuvre(
        &self,
        ctx: &Ctx<'_>,
    ) -> Option<(f64, Vec<Step>, Option<monitor::Loud>, Option<f64>)> {
        if !ctx.rules.active() || !self.settings.manoeuvre {
            return None;
        }
        let pass = &self.colregs.passage;
        let (judge_world, risky) = self.judge_world(ctx);
        let mut judge = Judge {
            world: &judge_world,
            risky: &risky,
            hold_deg: pass.hold_deg,
            late: None,
        };
        let mut tried = Tried::default();
        // One alteration of a fan cell; where no candidate is quiet, an alteration of the
        // largest fan cell and another on the same side (a bow swept past a near ship's cone
        // at once, [`candidates`]). Where none passes at all, the encounter is taken as met
        // late ([`Judge::late`]): the alterations begun at once, of one cell and of two.
        let passes = [
            (None, Pass::OneCell),
            (None, Pass::TwoCells),
            (None, Pass::HalfCellLater),
            (Some(1), Pass::OneCell),
            (Some(2), Pass::TwoCells),
        ];
        for (late, pass) in passes {
            if late.is_some() && judge.late.is_none() {
                // Into the late tier only where nothing passed at all; its own budget of
                // tail searches.
                if tried.best.is_some() || tried.loose.is_some() {
                    break;
                }
                tried.tails = 0;
            }
            judge.late = late;
            let starts = self.starts(ctx, &judge, pass);
            self.try_starts(ctx, &judge, starts, &mut tried);
            if tried.best.is_some() {
                break;
            }
        }
        let Tried {
            best, loose, mild, ..
        } = tried;
        // Quiet, else loud breaking none of the monitor's rules outright, else the cheapest
        // loud one. No cap on what the gentler one may cost beyond the candidates' own detour
        // bound: capped at 1.3 × (the quiet return's ratio) it lost 7 plans TUM's monitor
        // passes on held-out seed 7 and 1 of the suite, and gained none.
        let (cost, steps, quiet) = match (best, mild.or(loose)) {
            (Some((cost, steps)), _) => (cost, steps, true),
            (None, Some((cost, steps))) => (cost, steps, false),
            (None, None) => return None,
        };
        // Met late: where the alteration's first cell, begun at once, ends.
        let late = judge
            .late
            .and_then(|_| judge::immediate_alteration_end_s(&steps, 1));
        let loud = if quiet {
            None
        } else {
            let track = tracks::straight_runs_merged(&track_of(&steps));
            monitor::monitor_reading(&judge_world, &track, pass.hold_deg)
        };
        Some((cost, steps, loud, late))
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
        let node = c.node(ctx, c.cost);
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
        let root = c.node(ctx, 0.0);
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
            steps.push(self.step_of(ctx, node, parent)?);
        }
        steps.extend(tail);
        let cost = c.cost
            + steps[c.steps.len()..]
                .iter()
                .map(|s| track_length_m(&s.track) + self.steer_cost(ctx, s.rudder_deg))
                .sum::<f64>();
        Some((cost, steps))
    }

    /// True when every judge passes the candidate's whole track; with `excused_until_s` (an
    /// encounter met late, [`Judge::late`]) a collision course before that time is excused —
    /// the projection is checked from it on, and the passage judge's collision-course duty may
    /// fail only where its first breach comes before it.
    fn passes(
        &self,
        ctx: &Ctx<'_>,
        judge_world: &World,
        risky: &[usize],
        track: &[TrackPoint],
        excused_until_s: Option<f64>,
    ) -> bool {
        let st = &self.colregs;
        let from = excused_until_s.map_or(0, |t_s| track.partition_point(|p| p.t_s < t_s));
        let checked = &track[from.min(track.len())..];
        if risky.iter().any(|&j| {
            colregs::projected_approach_below(
                checked,
                0.0,
                &judge_world.ships()[j],
                st.passage.soon_s,
                judge_world.domain_sum_m(j),
            )
        }) {
            return false;
        }
        let excused = |d: &colregs::DutyCheck| {
            d.held
                || (d.duty == colregs::Duty::NoCollisionCourse
                    && excused_until_s.is_some_and(|until| d.t_s.is_some_and(|t| t <= until)))
        };
        // Against the grown domains (the margins of distance) and the true ones (a stand-on
        // ship's permission to act comes later with smaller domains: no margin there).
        [judge_world, &self.world].iter().all(|w| {
            colregs::evaluate(w, track, ctx.speed_mps, st)
                .iter()
                .all(|e| e.compliant)
                && colregs::judge_passage(w, track, ctx.speed_mps, st)
                    .iter()
                    // Excused only toward the ships the projection is checked for after the
                    // alteration (a ship the grown domains alone make a risk is not).
                    .all(|r| {
                        r.compliant || (risky.contains(&r.ship) && r.duties.iter().all(excused))
                    })
        })
    }
}
