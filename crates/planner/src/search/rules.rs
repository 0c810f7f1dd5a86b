//! The COLREGs duties of one plan as edge costs, each cell judged as [`cgtc_colregs::evaluate`]
//! judges a whole track.

use cgtc_cells::TrackPoint;
use cgtc_mmg::frame::{deg_to_rad, heading_unit, wrap_180_deg};
use nalgebra::{Point2, Vector2};

use super::*;
use cgtc_colregs::{self as colregs, ColregsSettings, EncounterKind, Passed, Role};
use cgtc_world::{closest_approach, track_length_m, World};

/// How far an engine order's steady speed may lie above its nominal speed (a fraction): a speed
/// change settles within rule 1's 1e-3 of the new order, from above when it slows.
const SPEED_ORDER_TOLERANCE: f64 = 1e-3;

/// What laying one piece costs by the rules, and the state it leaves.
#[derive(Debug, Clone, Copy)]
pub(super) struct RuleCost {
    /// Every rule's cost (R-weighted, m-equivalent), the passage's included.
    pub(super) cost: f64,
    /// The whole passage's share of it (`settings.colregs.passage.weight`): always a cost, never
    /// a reason for the compliant-first phase to refuse the piece — that phase holds to the
    /// first-action duties, and the passage's duties rank its plans.
    pub(super) passage: f64,
    /// The acted-bits after the piece.
    pub(super) acted: u8,
    /// The held course after the piece (deg; NaN before any give-way action).
    pub(super) held_deg: f64,
}

/// The COLREGs duties of one plan, as edge costs.
pub(super) struct Rules {
    pub(super) enabled: bool,
    pub(super) kinds: Vec<EncounterKind>,
    /// The classification at t = 0: (kind, DCPA, TCPA) per ship.
    pub(super) classes: Vec<(EncounterKind, f64, f64)>,
    /// Per ship: the plan begins inside its action window ([`colregs::in_action_window`]).
    pub(super) inside_at_start: Vec<bool>,
    pub(super) start: Point2<f64>,
    /// Where the plan goes: a ship is past and clear only once heading there opens the range
    /// too.
    pub(super) destination: Point2<f64>,
    pub(super) psi0_deg: f64,
    pub(super) speed_mps: f64,
    pub(super) settings: ColregsSettings,
    pub(super) r_m: f64,
}

impl Rules {
    /// True when some ship carries a duty, so that edges can have a rule cost.
    pub(super) fn active(&self) -> bool {
        self.enabled && self.kinds.iter().any(|k| k.role() != Role::None)
    }

    /// Every acted-bit [`Self::cost`] can set: one per ship with a duty (ships from the eighth
    /// on share the last bit); none when the rules are off.
    pub(super) fn duty_bits(&self) -> u8 {
        if !self.enabled {
            return 0;
        }
        self.kinds
            .iter()
            .enumerate()
            .filter(|(_, k)| k.role() != Role::None)
            .fold(0u8, |b, (j, _)| b | 1u8 << j.min(7))
    }

    /// The cost of laying `track` (times from `origin_s`) from a state whose acted-bits are
    /// `acted` and heading `h0_deg`, ending on `h1_deg`; the new acted-bits. Each duty is
    /// judged as [`colregs::evaluate`] judges it on a whole track: the first alteration (its
    /// size, its range and TCPA when begun, a stand-on duty excused by another ship's), the
    /// first crossing of a give-way ship's course line, the side a head-on ship is on at the
    /// closest approach. `speeds_mps`: the engine order's steady speed at the piece's start and
    /// at its end (the service speed twice for a one-speed plan); a piece that changes it is a
    /// change of speed, judged as the evaluator judges one (`settings.detect_speed_ratio`,
    /// `settings.min_speed_reduction_ratio`) against the plan's start speed.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn cost(
        &self,
        world: &World,
        acted: u8,
        held_deg: f64,
        track: &[TrackPoint],
        origin_s: f64,
        (h0_deg, h1_deg): (f64, f64),
        (u0_mps, u1_mps): (f64, f64),
    ) -> RuleCost {
        if !self.active() || track.is_empty() {
            return RuleCost {
                cost: 0.0,
                passage: 0.0,
                acted,
                held_deg,
            };
        }
        // The held course's largest departure on this piece (its samples and its end), formed
        // only where a give-way ship's held course is checked.
        let course = if held_deg.is_nan() { h0_deg } else { held_deg };
        let departure = || {
            track
                .iter()
                .map(|p| wrap_180_deg(p.heading_deg - course).abs())
                .fold(wrap_180_deg(h1_deg - course).abs(), f64::max)
        };
        let st = &self.settings;
        let t0 = origin_s + track[0].t_s;
        let a0 = track[0].point();
        // An action as the evaluator detects it: some sample off the start heading by at least
        // `detect_deg`; its size the end heading's deviation, which must clear the substantial
        // threshold by [`ALTERATION_PLANNING_MARGIN_DEG`] for the sailed (re-simulated) track
        // to clear it too.
        let dev = wrap_180_deg(h1_deg - self.psi0_deg);
        // The headings of one piece are continuous (unwrapped): one wrap for its first sample.
        let base = wrap_180_deg(track[0].heading_deg - self.psi0_deg) - track[0].heading_deg;
        let reach = track
            .iter()
            .map(|p| {
                let d = base + p.heading_deg;
                if d.abs() > 180.0 {
                    wrap_180_deg(d).abs()
                } else {
                    d.abs()
                }
            })
            .fold(0.0, f64::max);
        // A piece within the margin of the detection threshold may be judged the first action
        // on the sailed track or not: it is checked as one, and marks the ship as acted for
        // only when it clears the threshold surely, so the next piece is checked too.
        // A change of the engine order to a speed off the start speed by the detection ratio
        // is an action too (the steady speed of an order is its own to rule 1's 1e-3); a
        // reduction to the readily apparent ratio or below is one large enough by itself.
        let u_ref = self.speed_mps;
        let speed_acts =
            u1_mps != u0_mps && (u1_mps - u_ref).abs() >= st.detect_speed_ratio * u_ref;
        let apparent_slowing = speed_acts
            && u1_mps
                <= (1.0 - st.min_speed_reduction_ratio) * u_ref * (1.0 + SPEED_ORDER_TOLERANCE);
        let maybe_acts = reach >= st.detect_deg - ALTERATION_PLANNING_MARGIN_DEG || speed_acts;
        let surely_acts = reach >= st.detect_deg + ALTERATION_PLANNING_MARGIN_DEG || speed_acts;
        let mut cost = 0.0;
        let mut passage = 0.0;
        let mut bits = acted;
        let pass = &st.passage;
        for (j, kind) in self.kinds.iter().enumerate() {
            if kind.role() == Role::None {
                continue;
            }
            let s = &world.ships()[j];
            let past = self.past(world, j, &a0, h0_deg, t0, u0_mps);
            let bit = 1u8 << j.min(7);
            // The whole passage (`cgtc_colregs::judge_passage`) until the ship is past and
            // clear: no collision course once near, and a give-way ship's new course held.
            let sum = world.domain_sum_m(j);
            let margin = pass.planning_margin_ratio * sum;
            // Past and clear as the passage judge reads it (after the closest approach, the range
            // opening and at least the domain sum), known before the rest of the track is: the
            // range opens on the present heading and would open on the way to the destination,
            // so no later turn for the destination brings the ship nearer again.
            let clear = past && (s.position_at(t0) - a0).norm() >= sum && {
                let to_dest = self.destination - a0;
                let d = to_dest.norm();
                d <= 1.0 || {
                    let q = s.position_at(t0) - a0;
                    q.dot(&(s.velocity - to_dest / d * self.speed_mps)) >= 0.0
                }
            };
            if pass.weight > 0.0 && !clear {
                if colregs::projected_approach_below(track, origin_s, s, pass.soon_s, sum + margin)
                {
                    passage += pass.weight * self.r_m;
                }
                if kind.role() == Role::GiveWay && bits & bit != 0 && departure() > pass.hold_deg {
                    passage += pass.weight * self.r_m;
                }
                // A give-way ship that slowed holds the reduced speed too until past and clear
                // (the passage judge's course held, read for speed).
                if kind.role() == Role::GiveWay
                    && bits & bit != 0
                    && u1_mps > u0_mps + st.detect_speed_ratio * u_ref
                {
                    passage += pass.weight * self.r_m;
                }
            }
            if !past && maybe_acts && bits & bit == 0 {
                if surely_acts {
                    bits |= bit;
                }
                // Where the evaluator dates the action: the piece's first sample with a helm
                // order (the rudder ramps up from the cell's start), on that sample's heading.
                let begin = track
                    .iter()
                    .find(|p| p.rudder_deg.abs() >= colregs::RUDDER_ORDER_DEG)
                    .unwrap_or(&track[0]);
                let (tb, ab) = (origin_s + begin.t_s, begin.point());
                let q = s.position_at(tb) - ab;
                let range = q.norm();
                let own_v = heading_unit(deg_to_rad(begin.heading_deg)) * u0_mps;
                let tcpa = colregs::cpa(&q, &(s.velocity - own_v)).1;
                match kind.role() {
                    Role::GiveWay => {
                        // Begun at once where the encounter began inside the window: not late.
                        let at_once = tb <= st.immediate_action_s && self.inside_at_start[j];
                        if range < st.action_distance_ratio * sum
                            && tcpa < st.action_tcpa_s
                            && !at_once
                        {
                            cost += st.late_or_small_weight * self.r_m;
                        }
                        if dev.abs() < st.min_alteration_deg + ALTERATION_PLANNING_MARGIN_DEG
                            && !apparent_slowing
                        {
                            cost += st.late_or_small_weight * self.r_m;
                        }
                        if kind.starboard_required() && dev < 0.0 {
                            cost += st.port_turn_weight * self.r_m;
                        }
                        // Head-on, the ships pass port to port: slowing alone is not the
                        // alteration to starboard rule 14 asks of both.
                        if *kind == EncounterKind::HeadOn
                            && speed_acts
                            && reach < st.detect_deg - ALTERATION_PLANNING_MARGIN_DEG
                        {
                            cost += st.port_turn_weight * self.r_m;
                        }
                        if pass.weight > 0.0 {
                            // Early by the passage's reading too: TCPA at least early_tcpa_s.
                            if tcpa < pass.early_tcpa_s && !at_once {
                                passage += pass.weight * self.r_m;
                            }
                            // Enough by itself: from the piece's end on its end heading, the
                            // projected closest approach keeps the domain sum.
                            if let Some(end) = track.last() {
                                let te = origin_s + end.t_s;
                                let qe = s.position_at(te) - end.point();
                                let ve = heading_unit(deg_to_rad(h1_deg)) * u1_mps;
                                if colregs::cpa(&qe, &(s.velocity - ve)).0 < sum + margin {
                                    passage += pass.weight * self.r_m;
                                }
                            }
                        }
                    }
                    Role::StandOn => {
                        let excused = colregs::stand_on_excused(
                            world,
                            &self.classes,
                            j,
                            &ab,
                            begin.heading_deg,
                            u0_mps,
                            tb,
                            st,
                        );
                        let permitted = colregs::stand_on_action_permitted(
                            world,
                            j,
                            &ab,
                            begin.heading_deg,
                            u0_mps,
                            tb,
                            st,
                        );
                        if !permitted && !excused {
                            cost += st.stand_on_weight * self.r_m;
                        }
                        // The passage judge's 17(c): no port turn for an overtaking ship on
                        // the own port side (one on the starboard side may be turned from).
                        let u = heading_unit(deg_to_rad(begin.heading_deg));
                        let on_port = u.x * q.y - u.y * q.x > 0.0;
                        if pass.weight > 0.0
                            && *kind == EncounterKind::Overtaken
                            && dev < 0.0
                            && on_port
                            && range > st.in_extremis_ratio * sum
                            && !excused
                        {
                            cost += st.stand_on_weight * self.r_m;
                        }
                        if *kind == EncounterKind::CrossingStandOn
                            && dev < 0.0
                            && range > st.in_extremis_ratio * sum
                            && !excused
                        {
                            cost += st.stand_on_weight * self.r_m;
                        }
                    }
                    Role::None => {}
                }
            }
            match kind {
                EncounterKind::CrossingGiveWay => {
                    // Only the first crossing counts: none yet while the own ship is still on
                    // the side of the ship's course line it started on.
                    let side = |p: &Point2<f64>, t: f64| {
                        let r = p - s.position_at(t);
                        (s.velocity.x * r.y - s.velocity.y * r.x).signum()
                    };
                    // A piece cannot reach a course line farther from its start than its
                    // own length.
                    let off = {
                        let r = a0 - s.position_at(t0);
                        (s.velocity.x * r.y - s.velocity.y * r.x).abs() / s.speed_mps.max(1e-9)
                    };
                    if side(&a0, t0) == side(&self.start, 0.0)
                        && off <= track_length_m(track) + 1.0
                        && colregs::crossing_of_course_line(
                            track,
                            s.position_at(origin_s),
                            s.velocity,
                        ) == Some(Passed::Ahead)
                    {
                        cost += st.wrong_side_weight * self.r_m;
                    }
                }
                EncounterKind::HeadOn if !past => {
                    // The closest approach in this piece: the first sample pair across which
                    // the range stops closing; the other ship's side there, on the own heading
                    // of the pair's first sample.
                    let rate = |p: &TrackPoint| {
                        let t = origin_s + p.t_s;
                        let r = p.point() - s.position_at(t);
                        r.dot(&(heading_unit(deg_to_rad(p.heading_deg)) * u0_mps - s.velocity))
                    };
                    let at = track
                        .windows(2)
                        .find(|w| rate(&w[0]) <= 0.0 && rate(&w[1]) > 0.0);
                    if let Some(w) = at {
                        let (pa, pb) = (w[0].point(), w[1].point());
                        let (ta, tb) = (origin_s + w[0].t_s, origin_s + w[1].t_s);
                        let (_, tc) = closest_approach(&pa, &pb, ta, tb, &s.start, &s.velocity);
                        let f = if tb > ta { (tc - ta) / (tb - ta) } else { 0.0 };
                        let own = pa + (pb - pa) * f;
                        let u = heading_unit(deg_to_rad(w[0].heading_deg));
                        let q = s.position_at(tc) - own;
                        if q.dot(&Vector2::new(u.y, -u.x)) > 0.0 {
                            cost += st.wrong_side_weight * self.r_m;
                        }
                    }
                }
                _ => {}
            }
        }
        // A give-way action set on this piece sets the course to hold.
        let new_give_way =
            self.kinds.iter().enumerate().any(|(j, k)| {
                k.role() == Role::GiveWay && (bits & !acted) & (1u8 << j.min(7)) != 0
            });
        RuleCost {
            cost: cost + passage,
            passage,
            acted: bits,
            held_deg: if new_give_way { h1_deg } else { held_deg },
        }
    }

    /// True when ship `j` is past the own ship (at `p`, heading `h_deg`, speed `u_mps`) at `t`
    /// and opening.
    pub(super) fn past(
        &self,
        world: &World,
        j: usize,
        p: &Point2<f64>,
        h_deg: f64,
        t: f64,
        u_mps: f64,
    ) -> bool {
        let s = &world.ships()[j];
        let q = s.position_at(t) - p;
        let w = s.velocity - heading_unit(deg_to_rad(h_deg)) * u_mps;
        q.dot(&w) >= 0.0
    }
}
