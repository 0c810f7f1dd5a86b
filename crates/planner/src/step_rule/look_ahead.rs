//! The look-ahead of [`super::LookAheadRule`]: holding the heading or turning onto a tangent,
//! judged by up to three straight legs to the destination.

use cgtc_cells::{Pose, WorldCell};
use cgtc_mmg::frame::wrap_180_deg;
use nalgebra::{Point2, Vector2};

use super::moving::Disc;
use super::{THREE_LEG_CANDIDATES, THREE_LEG_MAX_CELLS};
use crate::context::geometry::{bearing_deg, dir, tangent_span};
use crate::context::{PlanContext, TANGENT_MARGIN_RATIO};
use crate::plan::StepReason;
use cgtc_world::sight::{self, Circle};

impl PlanContext {
    /// The look-ahead of [`HeadingRule::LookAhead`]. Candidates: holding the present heading
    /// (the δ = 0 cell), and both tangents of every blocking disc (the tangent rule's set, with
    /// its closure) — each tangent taken from the end of
    /// the cell that turns onto it (two fixed-point passes), so that the straight run starts on
    /// the tangent line and not inside it by the cell's bulge. A candidate's cell must be within
    /// one cell's turn and safe. From its end the ship is imagined to run straight and then
    /// reach the destination in at most two more legs:
    /// - two legs: straight on to the first point from which the destination is in clear view
    ///   (the best turn point of the run), then to the destination;
    /// - three legs (from the [`THREE_LEG_CANDIDATES`] candidates whose cells end nearest the
    ///   destination): straight on for k cells (k = 0, 1, …, [`THREE_LEG_MAX_CELLS`], where the
    ///   ship can turn), along either extreme tangent of the discs that hide the destination
    ///   from there (a turn of at most 90°) to its first point of clear view, then to the
    ///   destination.
    ///
    /// Cost: the distance of the legs plus the turn penalty for every turn (the candidate's own,
    /// if it steers, and each turn between legs). A new heading's run must keep three quarters
    /// of the tangent margin from every disc, a held one half (hysteresis, so that the buffer
    /// growing with the distance sailed does not force a correction); the view of the
    /// destination must clear the full disc, as the goal rule's own test does. Returns the
    /// cheapest (rudder, reason), ties to the earlier candidate; `None` when no candidate
    /// reaches the destination in three legs.
    pub(super) fn look_ahead(
        &self,
        pose: &Pose,
        t0: f64,
        discs: &[Disc],
        blocking: &[bool],
        buffer: f64,
    ) -> Option<(f64, StepReason)> {
        let lib = &self.library;
        let dest = self.destination();
        let r = self.radius_m;
        // Hysteresis on the tangent margin: a new heading's run must keep three quarters of it
        // from every disc, a held heading's run half, so that a heading just chosen stays
        // holdable while the buffer grows with the distance sailed (a quarter of the margin
        // is 7.5 km of drift allowance).
        let margin = TANGENT_MARGIN_RATIO * r;
        let (new_slack, hold_slack) = (0.25 * margin, 0.5 * margin);
        let penalty = self.scenario.settings.turn_penalty_ratio * r;
        let (lo, hi) = lib.heading_range_deg();
        let full: Vec<Circle> = discs
            .iter()
            .map(|d| Circle {
                center: d.center,
                radius_m: d.radius_m,
            })
            .collect();
        let shrink = |slack: f64| -> Vec<Circle> {
            full.iter()
                .map(|c| Circle {
                    radius_m: c.radius_m - slack,
                    ..*c
                })
                .collect()
        };
        let (new_run, hold_run) = (shrink(new_slack), shrink(hold_slack));
        let views = sight::Views::new(&full, &dest);
        // No straight run longer than three times the present distance is considered.
        let run_max = 3.0 * (dest - pose.point()).norm() + r;
        // How far a run may go before it enters a (shrunk) disc; `None` if it starts inside.
        let run_of = |p: &Point2<f64>, u: &Vector2<f64>, keep: &[Circle]| -> Option<f64> {
            let mut run = run_max;
            for c in keep {
                match sight::entry(c, p, u) {
                    Some(s) if s <= 0.0 => return None,
                    Some(s) => run = run.min(s),
                    None => {}
                }
            }
            Some(run)
        };
        // The straight run from `p` along `u` and then the destination: (distance, turn point).
        let two_leg =
            |p: &Point2<f64>, u: &Vector2<f64>, keep: &[Circle]| -> Option<(f64, Point2<f64>)> {
                let run = run_of(p, u, keep)?;
                let s = views.first_clear(p, u, run)?;
                let turn = p + u * s;
                Some((s + (dest - turn).norm(), turn))
            };
        // The tangent of disc `c` on side `sign` (+1 starboard, −1 port) from point `p`.
        let tangent = |c: &Circle, sign: f64, p: &Point2<f64>| -> Option<f64> {
            let (port, stbd) = tangent_span(p, &c.center, c.radius_m, 0.0);
            ((c.center - p).norm() > c.radius_m).then_some(if sign > 0.0 { stbd } else { port })
        };
        // The cell that turns onto world heading `h`, if one cell can.
        let cell_for = |h: f64| -> Option<(f64, WorldCell)> {
            let rel = wrap_180_deg(h - pose.heading_deg);
            if rel.abs() < 1e-9 || rel <= lo || rel >= hi {
                return None;
            }
            let rudder = self.rudder_for_heading_at(pose, rel).0;
            lib.generate(pose, rudder).ok().map(|c| (rudder, c))
        };
        let mut cells: Vec<(bool, f64, WorldCell)> = Vec::new();
        if let Ok(c) = lib.generate(pose, 0.0) {
            cells.push((true, 0.0, c));
        }
        for (c, _) in full.iter().zip(blocking).filter(|(_, b)| **b) {
            for sign in [-1.0, 1.0] {
                let Some(mut h) = tangent(c, sign, &pose.point()) else {
                    continue;
                };
                let mut found = cell_for(h);
                for _ in 0..2 {
                    let Some(end) = found.as_ref().map(|f| f.1.end.point()) else {
                        break;
                    };
                    let Some(h2) = tangent(c, sign, &end) else {
                        break;
                    };
                    h = h2;
                    found = cell_for(h).or(found);
                }
                if let Some((rudder, cell)) = found {
                    cells.push((false, rudder, cell));
                }
            }
        }
        // Two legs for every candidate first: their cheapest bounds the three-leg search.
        struct Cand {
            hold: bool,
            rudder: f64,
            heading: f64,
            start: Point2<f64>,
            run: f64,
            own: f64,
            cost: f64,
            turn: Point2<f64>,
        }
        let mut cands: Vec<Cand> = Vec::new();
        for (hold, rudder, cell) in cells {
            if !self.safe(&cell.track, t0, buffer) {
                continue;
            }
            let start = cell.end.point();
            let heading = cell.end.heading_deg;
            let u = dir(heading);
            let keep = if hold { &hold_run } else { &new_run };
            let Some(run) = run_of(&start, &u, keep) else {
                continue;
            };
            let own = if hold { 0.0 } else { penalty };
            let (cost, turn) = two_leg(&start, &u, keep)
                .map_or((f64::INFINITY, start), |(d, turn)| {
                    (own + d + penalty, turn)
                });
            cands.push(Cand {
                hold,
                rudder,
                heading,
                start,
                run,
                own,
                cost,
                turn,
            });
        }
        let mut bound = cands.iter().map(|c| c.cost).fold(f64::INFINITY, f64::min);
        // Three legs, turning at a cell end of the run, for the candidates whose end is nearest
        // the destination (with their own turn's cost): a bound on the work in crowded water.
        let mut order: Vec<usize> = (0..cands.len()).collect();
        order.sort_by(|&a, &b| {
            let key = |c: &Cand| c.own + (dest - c.start).norm();
            key(&cands[a]).total_cmp(&key(&cands[b])).then(a.cmp(&b))
        });
        for &i in order.iter().take(THREE_LEG_CANDIDATES) {
            let cand = &mut cands[i];
            let u = dir(cand.heading);
            let mut k = 0usize;
            loop {
                let s = k as f64 * r;
                if s >= cand.run || k > THREE_LEG_MAX_CELLS {
                    break;
                }
                let p = cand.start + u * s;
                // A lower bound of any way through p; it never decreases along the run.
                let lower = cand.own + s + (dest - p).norm() + 2.0 * penalty;
                if lower >= bound.min(cand.cost) {
                    break;
                }
                // The second leg goes round the circles that hide the destination from p, along
                // their extreme tangents (the paper's rule for several circles).
                let direct = bearing_deg(&p, &dest);
                let (mut lo_rel, mut hi_rel) = (f64::INFINITY, f64::NEG_INFINITY);
                for c in full.iter().filter(|c| sight::blocks(c, &p, &dest)) {
                    let (lo, hi) = tangent_span(&p, &c.center, c.radius_m, direct);
                    lo_rel = lo_rel.min(lo);
                    hi_rel = hi_rel.max(hi);
                }
                for rel in [lo_rel, hi_rel].into_iter().filter(|x| x.is_finite()) {
                    let h2 = direct + rel;
                    let turn = wrap_180_deg(h2 - cand.heading).abs();
                    if !(1e-6..=90.0).contains(&turn) {
                        continue;
                    }
                    if let Some((d2, _)) = two_leg(&p, &dir(h2), &new_run) {
                        let total = cand.own + s + penalty + d2 + penalty;
                        if total < cand.cost {
                            cand.cost = total;
                            cand.turn = p;
                        }
                    }
                }
                k += 1;
            }
            bound = bound.min(cand.cost);
        }
        let mut best: Option<(f64, f64, StepReason)> = None;
        for cand in cands {
            if cand.cost.is_finite() && best.as_ref().is_none_or(|b| cand.cost < b.0) {
                let reason = StepReason::LookAhead {
                    heading_deg: cand.heading,
                    turn_x_east_m: cand.turn.x,
                    turn_y_north_m: cand.turn.y,
                    hold: cand.hold,
                };
                best = Some((cand.cost, cand.rudder, reason));
            }
        }
        best.map(|(_, rudder, reason)| (rudder, reason))
    }
}
