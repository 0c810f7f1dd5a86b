//! Heading rules behind a trait.
//!
//! A [`StepRule`] proposes the rudder angle of the next cell; the per-attempt loop of
//! [`PlanContext::attempt_with`] checks the proposal (the nearest safe rudder angle that leaves an
//! escape, `safety`), lays the cell and moves on. The built-in rules are the paper's tangent
//! rule ([`TangentRule`], Section 4.4 with eqs. 12–20 for moving ships) and the default
//! [`LookAheadRule`], which judges holding the heading and the tangent candidates by a
//! look-ahead of up to three legs around static obstacles and otherwise decides as the tangent
//! rule does; [`crate::HeadingRule`] in a scenario's settings selects one of the two. A
//! downstream crate can plan with a rule of its own through [`PlanContext::attempt_with`].

use cgtc_cells::Pose;
use cgtc_mmg::frame::wrap_180_deg;
use nalgebra::Point2;

use super::moving::{Disc, Owner};
use super::{PlanOptions, SidePolicy};
use crate::context::geometry::{bearing_deg, dir, tangent_span};
use crate::context::{PlanContext, TANGENT_MARGIN_RATIO};
use crate::plan::{Side, StepReason};
use cgtc_world::segment_point_distance;

/// What a rule is asked at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct StepInput {
    /// The own ship's pose at the step's start (a cell end: steady straight running).
    pub pose: Pose,
    /// Time at the step's start (s).
    pub t_s: f64,
    /// The attempt's options (tangent side policy, virtual-disc scale).
    pub options: PlanOptions,
    /// The planning buffer at this step (m): kept beyond the clearance and the domains.
    pub buffer_m: f64,
}

/// The obstacle (or virtual disc) in focus and the side it is passed on.
#[derive(Debug, Clone, Copy)]
struct Focus {
    owner: Owner,
    side: Side,
}

/// What the built-in rules carry from one step to the next: the obstacle in focus (continuous
/// tracking keeps its side) and each moving ship's virtual disc, kept until the ship is past
/// and opening. A rule of one's own may ignore it.
#[derive(Debug, Clone)]
pub struct RuleMemory {
    focus: Option<Focus>,
    virtuals: Vec<Option<Disc>>,
}

impl RuleMemory {
    /// Empty memory for a scenario with `ships` moving ships.
    pub fn new(ships: usize) -> Self {
        RuleMemory {
            focus: None,
            virtuals: vec![None; ships],
        }
    }
}

/// A heading rule: the rudder angle (deg) of the next cell and why.
pub trait StepRule {
    /// The proposal for the step described by `input`, with the rule's `memory` of the steps
    /// before.
    fn choose(
        &self,
        planner: &PlanContext,
        input: &StepInput,
        memory: &mut RuleMemory,
    ) -> (f64, StepReason);
}

/// The paper's rule (Section 4.4): toward the destination by eq. 8 when nothing blocks, else
/// the extreme tangent of the blocking circles on the side closer to the destination bearing,
/// kept while the same obstacle is in focus; conflicting ships as virtual discs (eqs. 12–20).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TangentRule;

/// The default rule: [`TangentRule`], except that around static obstacles (with the automatic
/// side policy) holding the heading and both tangents of every blocking circle are judged by a
/// look-ahead of up to three straight legs to the destination that weighs distance against
/// turns.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LookAheadRule;

/// The tangent rule's view of one step where something blocks the way: every disc, which of
/// them block, and the chosen tangent.
pub(super) struct Tangents {
    pub(super) discs: Vec<Disc>,
    pub(super) blocking: Vec<bool>,
    /// The chosen tangent's bearing relative to the destination bearing (deg).
    rel_to_dest_deg: f64,
    owner: Owner,
    side: Side,
    /// Bearing of the destination (deg).
    direct_deg: f64,
}

/// Nothing blocks (the goal rule's rudder and reason), or the tangents.
enum Analysis {
    Free(f64, StepReason),
    Blocked(Tangents),
}

impl StepRule for TangentRule {
    fn choose(
        &self,
        planner: &PlanContext,
        input: &StepInput,
        memory: &mut RuleMemory,
    ) -> (f64, StepReason) {
        match planner.analyse(input, memory) {
            Analysis::Free(rudder, reason) => (rudder, reason),
            Analysis::Blocked(tan) => planner.tangent_decision(&input.pose, &tan),
        }
    }
}

impl StepRule for LookAheadRule {
    fn choose(
        &self,
        planner: &PlanContext,
        input: &StepInput,
        memory: &mut RuleMemory,
    ) -> (f64, StepReason) {
        let tan = match planner.analyse(input, memory) {
            Analysis::Free(rudder, reason) => return (rudder, reason),
            Analysis::Blocked(tan) => tan,
        };
        let pose = &input.pose;
        let static_only = tan
            .discs
            .iter()
            .all(|d| matches!(d.owner, Owner::Obstacle(_)));
        if input.options.side == SidePolicy::Auto && static_only {
            if let Some((rudder, reason)) =
                planner.look_ahead(pose, input.t_s, &tan.discs, &tan.blocking, input.buffer_m)
            {
                // Focus on the same obstacle, on the side the chosen heading passes it, so that
                // a later fall-back to the tangent rule keeps that side.
                let c = pose.point();
                if let (Some(d), StepReason::LookAhead { heading_deg, .. }) =
                    (tan.discs.iter().find(|d| d.owner == tan.owner), &reason)
                {
                    let side = if wrap_180_deg(heading_deg - bearing_deg(&c, &d.center)) >= 0.0 {
                        Side::Starboard
                    } else {
                        Side::Port
                    };
                    memory.focus = Some(Focus {
                        owner: tan.owner,
                        side,
                    });
                }
                return (rudder, reason);
            }
        }
        planner.tangent_decision(pose, &tan)
    }
}

impl PlanContext {
    /// The tangent rule's analysis of one step: the goal rule's choice when nothing blocks,
    /// else the discs, the blocking set (with its closure) and the chosen tangent; updates the
    /// focus and the virtual discs in `memory`.
    fn analyse(&self, input: &StepInput, memory: &mut RuleMemory) -> Analysis {
        let (pose, t, opts, buffer) = (&input.pose, input.t_s, input.options, input.buffer_m);
        let focus = &mut memory.focus;
        let virtuals = &mut memory.virtuals;
        let (goal_rudder, goal_reason, goal_heading) = self.goal_choice(pose);
        let c = pose.point();
        let dest = self.destination();
        let margin =
            self.scenario.settings.clearance_m + buffer + TANGENT_MARGIN_RATIO * self.radius_m;
        let mut discs: Vec<Disc> = self
            .scenario
            .obstacles
            .iter()
            .enumerate()
            .map(|(k, ob)| Disc {
                center: Point2::new(ob.x_east_m, ob.y_north_m),
                radius_m: ob.radius_m + margin,
                owner: Owner::Obstacle(k),
                forced: None,
                rx_m: 0.0,
            })
            .collect();
        let direct = bearing_deg(&c, &dest);
        // A moving ship in conflict becomes a virtual static disc, kept (and avoided like a
        // static obstacle, with continuous tracking) until the ship is past and opening.
        for (j, v) in virtuals.iter_mut().enumerate() {
            if v.is_some() && self.past_and_opening(j, pose, t) {
                *v = None;
            }
            if v.is_none() {
                *v = self.virtual_disc(j, pose, t, goal_heading, opts.virtual_scale);
            }
            if let Some(d) = v {
                discs.push(*d);
            }
        }
        // Blocking set: discs on the way to the destination, and (closure) discs on the chosen
        // tangent.
        let mut blocking: Vec<bool> = discs
            .iter()
            .map(|d| {
                matches!(d.owner, Owner::Ship(_))
                    || segment_point_distance(&c, &dest, &d.center).0 < d.radius_m
            })
            .collect();
        if !blocking.iter().any(|b| *b) {
            *focus = None;
            return Analysis::Free(goal_rudder, goal_reason);
        }
        let reach = (dest - c).norm();
        let mut chosen: (f64, Owner, Side) = (0.0, Owner::Obstacle(0), Side::Starboard);
        for _ in 0..=discs.len() {
            // Extreme tangents relative to the destination bearing.
            let mut port: Option<(f64, Owner)> = None;
            let mut stbd: Option<(f64, Owner)> = None;
            let mut forced: Option<Side> = None;
            for (d, _) in discs.iter().zip(&blocking).filter(|(_, b)| **b) {
                let (lo, hi) = tangent_span(&c, &d.center, d.radius_m, direct);
                if port.is_none_or(|p| lo < p.0) {
                    port = Some((lo, d.owner));
                }
                if stbd.is_none_or(|s| hi > s.0) {
                    stbd = Some((hi, d.owner));
                }
                forced = forced.or(d.forced);
            }
            let (Some(p), Some(s)) = (port, stbd) else {
                break;
            };
            let side = if let Some(f) = forced {
                f
            } else {
                match opts.side {
                    SidePolicy::Port => Side::Port,
                    SidePolicy::Starboard => Side::Starboard,
                    SidePolicy::Auto => {
                        // Continuous tracking: while the obstacle in focus still blocks, keep
                        // passing on the same side (switching sides mid-pass is what makes
                        // paths flip), unless that side needs more than one cell's turn and the
                        // other does not. Otherwise the paper's rule: the tangent closer to the
                        // destination bearing.
                        let (lo, hi) = self.library.heading_range_deg();
                        let fits = |rel: f64| {
                            let need = wrap_180_deg(direct + rel - pose.heading_deg);
                            need >= lo && need <= hi
                        };
                        let in_focus = focus.as_ref().filter(|f| {
                            discs
                                .iter()
                                .zip(&blocking)
                                .any(|(d, b)| *b && d.owner == f.owner)
                        });
                        match in_focus {
                            Some(f) => match f.side {
                                Side::Port if !fits(p.0) && fits(s.0) => Side::Starboard,
                                Side::Starboard if !fits(s.0) && fits(p.0) => Side::Port,
                                side => side,
                            },
                            None => {
                                if p.0.abs() < s.0.abs() {
                                    Side::Port
                                } else {
                                    Side::Starboard
                                }
                            }
                        }
                    }
                }
            };
            chosen = match side {
                Side::Port => (p.0, p.1, side),
                Side::Starboard => (s.0, s.1, side),
            };
            // Closure: a disc on the chosen tangent line joins the blocking set.
            let far = c + dir(direct + chosen.0) * reach;
            let mut grew = false;
            for (d, b) in discs.iter().zip(blocking.iter_mut()) {
                if !*b && segment_point_distance(&c, &far, &d.center).0 < d.radius_m {
                    *b = true;
                    grew = true;
                }
            }
            if !grew {
                break;
            }
        }
        let (rel_to_dest, owner, side) = chosen;
        *focus = Some(Focus { owner, side });
        Analysis::Blocked(Tangents {
            discs,
            blocking,
            rel_to_dest_deg: rel_to_dest,
            owner,
            side,
            direct_deg: direct,
        })
    }

    /// The tangent rule's rudder angle and reason for the chosen tangent.
    fn tangent_decision(&self, pose: &Pose, tan: &Tangents) -> (f64, StepReason) {
        let c: Point2<f64> = pose.point();
        let (owner, side, discs) = (tan.owner, tan.side, &tan.discs);
        let heading = tan.direct_deg + tan.rel_to_dest_deg;
        let (rudder, limited) =
            self.rudder_for_heading_at(pose, wrap_180_deg(heading - pose.heading_deg));
        let reason = match (limited, owner) {
            (Some(s), _) => StepReason::MaxTurn { side: s },
            (None, Owner::Obstacle(k)) => StepReason::Tangent { obstacle: k, side },
            (None, Owner::Ship(j)) => {
                let d = discs
                    .iter()
                    .find(|d| d.owner == Owner::Ship(j))
                    .copied()
                    .unwrap_or(Disc {
                        center: c,
                        radius_m: 0.0,
                        owner,
                        forced: None,
                        rx_m: 0.0,
                    });
                StepReason::VirtualObstacle {
                    ship: j,
                    side,
                    x_east_m: d.center.x,
                    y_north_m: d.center.y,
                    radius_m: d.rx_m,
                }
            }
        };
        (rudder, reason)
    }
}
