//! The search planner: a best-first search over the circle grid in space and time, with the
//! collision regulations as soft costs and safety as a hard constraint.
//!
//! Why it can be searched: by rule 1 every cell ends in the same steady straight-running state,
//! so a cell-end pose (x, y, ψ) and its time t describe the ship completely; any library cell can
//! be laid at any such pose and the track stays one the ship can sail. A node is such a state,
//! an edge one library cell laid there, timed exactly by its duration.
//!
//! Actions at each expansion: a fan of heading changes (`settings.search.fan_deg`, turned into
//! rudder angles once per plan through the library's own cells), plus the paper's candidates as
//! focused actions: the eq. 8 heading toward the destination, the tangents of the circles that
//! block the way (the nearest one and the extreme ones), and the headings whose relative motion
//! just clears each risky ship's domain sum (the velocity-obstacle boundary).
//!
//! Duplicate detection as in Hybrid A*: states fall into buckets of (x, y) in fractions of R,
//! heading, and (when ships move) time, plus which ships the own ship has acted for; a bucket
//! keeps the first state that closes it, with its exact continuous values.
//!
//! Cost: distance sailed + `turn_penalty_ratio` × R per steering action (|δ| at least the
//! steering threshold; the grid baseline's cost) + `rudder_weight` × R per degree of rudder +
//! the COLREGs penalties of [`crate::colregs`] (each weighted in R). Heuristic: the straight
//! distance to the destination less the arrival tolerance, admissible because every cost term is
//! non-negative and the ship can sail no shorter than the straight line.
//!
//! Analytic expansion: from every expanded state the eq. 8 cell and the straight run from its
//! end to the destination are tried (checked exactly, against obstacles and ships in time); the
//! cheapest completion found is kept, and the search stops when it is within the factor
//! `1 + suboptimality` of the lowest f in the open list (or proves it optimal).
//!
//! Bounds: an expansion budget and a wall-clock budget; "no plan within the budget" is told apart
//! from "the open list ran empty" (the lattice holds no safe way).

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};
use std::time::Instant;

use cgtc_cells::{Cell, Pose, WorldCell};
use cgtc_mmg::frame::{bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg};
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::audit::audit;
use crate::bounds::GoalDistances;
use crate::colregs::{self, ColregsSettings, EncounterKind, Passed, Role};
use crate::error::PlanError;
use crate::plan::{Plan, Side, Status, Step, StepReason};
use crate::planner::{
    cut_at_closest_approach, tangent_span, Planner, ARRIVAL_FRACTION, PLANNING_BUFFER_RATIO,
    TANGENT_MARGIN_RATIO,
};
use crate::sight::{self, Circle};
use crate::world::{chord_allowance_m, closest_approach, track_length_m, World};

/// The search settings of a scenario (`settings.search`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct SearchSettings {
    /// Heading changes tried at every expansion (deg, relative to the present heading; each
    /// within one cell's turn, ±90°).
    pub fan_deg: Vec<f64>,
    /// Largest number of expansions.
    pub max_expansions: usize,
    /// Wall-clock budget (ms). A safety net: the expansion budget normally binds, and only it
    /// keeps plans deterministic.
    pub max_time_ms: u64,
    /// Bucket size in x and y, as a fraction of R.
    pub xy_bucket_ratio: f64,
    /// Bucket size in heading (deg).
    pub heading_bucket_deg: f64,
    /// Bucket size in time when ships move (s).
    pub time_bucket_s: f64,
    /// Cost per degree of rudder, in R.
    pub rudder_weight: f64,
    /// Stop when the best plan costs at most (1 + this) × the lowest f in the open list plus
    /// the arrival tolerance.
    pub suboptimality: f64,
    /// Weight on the heuristic (1 = A*; above 1 = weighted A*: fewer expansions, a plan within
    /// that factor of the lattice's best). `None`: [`DEFAULT_STATIC_WEIGHT`] (1.1) in static
    /// water, [`DEFAULT_MOVING_WEIGHT`] (2) with moving ships, where the time dimension
    /// multiplies the states an admissible search must close.
    pub heuristic_weight: Option<f64>,
    /// Share of `max_expansions` given first to a search that admits no rule-breaking edge
    /// (when some ship carries a COLREGs duty); if it finds no plan, the rest goes to the
    /// search with the rules as weighted costs, so a plan exists wherever a safe one does.
    /// 0 turns the compliant-first search off.
    pub compliant_first_share: f64,
    /// Heuristic weight of the second half of each kind of search (compliant-first, then
    /// weighted rules), run when the settings' weight found no plan in the first half (at
    /// most that weight: one run per kind).
    pub fallback_weight: f64,
    /// Use the tangent graph of the grown discs (when at most [`GOAL_GRAPH_MAX_DISCS`]): its
    /// shortest way to the destination as the heuristic and its first tangent as an action;
    /// false: the straight-line heuristic alone.
    pub visibility_graph: bool,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            fan_deg: vec![
                0.0, -5.0, 5.0, -10.0, 10.0, -20.0, 20.0, -30.0, 30.0, -45.0, 45.0, -60.0, 60.0,
                -90.0, 90.0,
            ],
            max_expansions: 20_000,
            max_time_ms: 10_000,
            xy_bucket_ratio: 0.5,
            heading_bucket_deg: 10.0,
            time_bucket_s: 60.0,
            rudder_weight: 0.002,
            suboptimality: 0.02,
            heuristic_weight: None,
            compliant_first_share: 0.5,
            fallback_weight: DEFAULT_FALLBACK_WEIGHT,
            visibility_graph: true,
        }
    }
}

impl SearchSettings {
    /// Range checks; `Err((field, value, requirement))`.
    pub fn check(&self) -> Result<(), (String, f64, String)> {
        let bad = |f: &str, v: f64, r: &str| Err((format!("settings.search.{f}"), v, r.into()));
        if self.fan_deg.is_empty() || self.fan_deg.len() > 64 {
            return bad(
                "fan_deg",
                self.fan_deg.len() as f64,
                "must hold 1 to 64 heading changes",
            );
        }
        for (i, d) in self.fan_deg.iter().enumerate() {
            if !d.is_finite() || d.abs() > 90.0 {
                return Err((
                    format!("settings.search.fan_deg[{i}]"),
                    *d,
                    "must be a finite heading change within ±90° (one cell's turn)".into(),
                ));
            }
        }
        if self.max_expansions == 0 || self.max_expansions > 10_000_000 {
            return bad(
                "max_expansions",
                self.max_expansions as f64,
                "must be between 1 and 10000000",
            );
        }
        if self.max_time_ms == 0 || self.max_time_ms > 3_600_000 {
            return bad(
                "max_time_ms",
                self.max_time_ms as f64,
                "must be between 1 and 3600000 (one hour)",
            );
        }
        let pos = [
            ("xy_bucket_ratio", self.xy_bucket_ratio, 0.01, 10.0),
            ("heading_bucket_deg", self.heading_bucket_deg, 0.1, 90.0),
            ("time_bucket_s", self.time_bucket_s, 0.1, 3600.0),
        ];
        for (f, v, lo, hi) in pos {
            if !v.is_finite() || v < lo || v > hi {
                return bad(f, v, &format!("must be between {lo} and {hi}"));
            }
        }
        if let Some(w) = self.heuristic_weight {
            if !w.is_finite() || !(1.0..=10.0).contains(&w) {
                return bad("heuristic_weight", w, "must be from 1 to 10");
            }
        }
        if !(1.0..=10.0).contains(&self.fallback_weight) {
            return bad(
                "fallback_weight",
                self.fallback_weight,
                "must be from 1 to 10",
            );
        }
        if !(0.0..=1.0).contains(&self.compliant_first_share) {
            return bad(
                "compliant_first_share",
                self.compliant_first_share,
                "must be a share from 0 to 1",
            );
        }
        for (f, v) in [
            ("rudder_weight", self.rudder_weight),
            ("suboptimality", self.suboptimality),
        ] {
            if !v.is_finite() || !(0.0..=10.0).contains(&v) {
                return bad(f, v, "must be a finite number from 0 to 10");
            }
        }
        Ok(())
    }
}

/// How a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SearchOutcome {
    /// A plan was found.
    Found,
    /// The expansion or time budget ran out first.
    BudgetExceeded,
    /// The open list ran empty: no safe way on this lattice.
    Exhausted,
}

/// What the search did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchStats {
    /// States expanded.
    pub expansions: usize,
    /// Cells laid and checked.
    pub cells_checked: usize,
    /// How it ended.
    pub outcome: SearchOutcome,
    /// Cost of the plan found (m-equivalent), if any.
    pub cost: Option<f64>,
    /// The phase that ended the search.
    pub phase: SearchPhase,
}

/// The phases of a search (see [`SearchSettings::compliant_first_share`] and
/// [`SearchSettings::fallback_weight`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SearchPhase {
    /// No edge may break a rule.
    CompliantFirst,
    /// The rules as weighted costs, the heuristic weight of the settings.
    Weighted,
    /// The rules as weighted costs, the fallback weight.
    Fallback,
}

#[derive(Debug, Clone)]
struct Node {
    pose: Pose,
    t_s: f64,
    g: f64,
    sailed_m: f64,
    parent: usize,
    rudder_deg: f64,
    reason: StepReason,
    acted: u8,
    /// Cells from the start.
    depth: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    g: f64,
    id: usize,
}
impl Eq for Open {}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        // Min-heap on f, then larger g (deeper first), then the older node: total, deterministic.
        o.f.total_cmp(&self.f)
            .then_with(|| self.g.total_cmp(&o.g))
            .then_with(|| o.id.cmp(&self.id))
    }
}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

const ROOT: usize = usize::MAX;

/// What one search run left: its nodes, the best completion (cost, node, tail), its counts.
struct Run {
    nodes: Vec<Node>,
    best: Option<(f64, usize, Vec<Step>)>,
    expansions: usize,
    checked: usize,
    outcome: SearchOutcome,
    timed_out: bool,
    /// Some state was not expanded because the plan would exceed `settings.max_steps`.
    depth_limited: bool,
}

/// A bucket key: x, y, heading and time buckets, and the acted-bits.
type Key = (i64, i64, i64, i64, u8);

/// A multiply-rotate hasher for the integer bucket keys (the FxHash scheme): the keys are
/// ours, not an attacker's, so the standard SipHash's protection buys nothing and costs a
/// fifth of an expansion; fixed, so runs hash alike.
#[derive(Debug, Default, Clone, Copy)]
struct KeyHasher(u64);

impl KeyHasher {
    const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;
    fn add(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(Self::SEED);
    }
}

impl Hasher for KeyHasher {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.add(u64::from(b));
        }
    }
    fn write_u8(&mut self, v: u8) {
        self.add(u64::from(v));
    }
    fn write_i64(&mut self, v: i64) {
        self.add(v as u64);
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

type KeyBuild = BuildHasherDefault<KeyHasher>;

/// The heuristic weight with moving ships when the settings name none (see
/// [`SearchSettings::heuristic_weight`]). Measured on the bundled three-ship scenario (all
/// three encounters compliant at every weight): 1.5 needs 2560 expansions, 2 needs 356 for a
/// path 1.4 % longer, 3 needs 141 for 2.7 % longer; on the 500 encounters, 2 against 1.5: the
/// same share reached and compliant, median path +0.08 %, p90 +3.2 % (`docs/validation.md`).
pub const DEFAULT_MOVING_WEIGHT: f64 = 2.0;

/// How far beyond [`ColregsSettings::min_alteration_deg`] a give-way ship's first alteration is
/// planned (deg): the audit's re-simulation of the spliced cells ends up to ~0.1° off the
/// planned headings (measured on the encounter suite), so a plan aimed exactly at the threshold
/// may be judged short of it on the track the ship sails.
pub const ALTERATION_PLANNING_MARGIN_DEG: f64 = 0.5;

/// The heuristic weight in static water when the settings name none: measured on the 20
/// seeded fields and the three bundled obstacle scenarios (`docs/validation.md`), 1.1 needs
/// 2–30× fewer expansions than 1.0 (multi-obstacle: 24 against 747) for paths within 2.2 % of
/// its length, a few of them shorter (the buckets make neither run exact).
pub const DEFAULT_STATIC_WEIGHT: f64 = 1.1;

/// Most discs for which the search builds the tangent graph to the destination (its heuristic
/// and its next-tangent action): the graph costs O(n³) visibility tests, about 1 ms at 60 discs;
/// above this the straight-line heuristic alone is used (crowded fields of small discs, where
/// it is close anyway: the 250-disc benchmark needs 102 expansions).
pub const GOAL_GRAPH_MAX_DISCS: usize = 80;

/// Most blocking circles whose two tangents are tried as focused actions at one expansion (the
/// nearest ones; the extreme tangents of all blocking circles are tried besides).
pub const FOCUSED_BLOCKING_CIRCLES: usize = 8;

/// The default [`SearchSettings::fallback_weight`].
pub const DEFAULT_FALLBACK_WEIGHT: f64 = 4.0;

/// The COLREGs duties of one plan, as edge costs.
struct Rules {
    enabled: bool,
    kinds: Vec<EncounterKind>,
    /// The classification at t = 0: (kind, DCPA, TCPA) per ship.
    classes: Vec<(EncounterKind, f64, f64)>,
    start: Point2<f64>,
    psi0_deg: f64,
    speed_mps: f64,
    settings: ColregsSettings,
    r_m: f64,
}

impl Rules {
    /// True when some ship carries a duty, so that edges can have a rule cost.
    fn active(&self) -> bool {
        self.enabled && self.kinds.iter().any(|k| k.role() != Role::None)
    }

    /// The cost of laying `track` (times from `origin_s`) from a state whose acted-bits are
    /// `acted` and heading `h0_deg`, ending on `h1_deg`; the new acted-bits. Each duty is
    /// judged as [`colregs::evaluate`] judges it on a whole track: the first alteration (its
    /// size, its range and TCPA when begun, a stand-on duty excused by another ship's), the
    /// first crossing of a give-way ship's course line, the side a head-on ship is on at the
    /// closest approach.
    fn cost(
        &self,
        world: &World,
        acted: u8,
        track: &[[f64; 5]],
        origin_s: f64,
        h0_deg: f64,
        h1_deg: f64,
    ) -> (f64, u8) {
        if !self.active() || track.is_empty() {
            return (0.0, acted);
        }
        let st = &self.settings;
        let t0 = origin_s + track[0][0];
        let a0 = Point2::new(track[0][1], track[0][2]);
        // An action as the evaluator detects it: some sample off the start heading by at least
        // `detect_deg`; its size the end heading's deviation, which must clear the substantial
        // threshold by [`ALTERATION_PLANNING_MARGIN_DEG`] for the sailed (re-simulated) track
        // to clear it too.
        let dev = wrap_180_deg(h1_deg - self.psi0_deg);
        // The headings of one piece are continuous (unwrapped): one wrap for its first sample.
        let base = wrap_180_deg(track[0][3] - self.psi0_deg) - track[0][3];
        let reach = track
            .iter()
            .map(|p| {
                let d = base + p[3];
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
        let maybe_acts = reach >= st.detect_deg - ALTERATION_PLANNING_MARGIN_DEG;
        let surely_acts = reach >= st.detect_deg + ALTERATION_PLANNING_MARGIN_DEG;
        let mut cost = 0.0;
        let mut bits = acted;
        for (j, kind) in self.kinds.iter().enumerate() {
            if kind.role() == Role::None {
                continue;
            }
            let s = &world.ships()[j];
            let past = self.past(world, j, &a0, h0_deg, t0);
            let bit = 1u8 << j.min(7);
            if !past && maybe_acts && bits & bit == 0 {
                if surely_acts {
                    bits |= bit;
                }
                let sum = world.domain_sum_m(j);
                let q = s.position_at(t0) - a0;
                let range = q.norm();
                let own_v = heading_unit(deg_to_rad(h0_deg)) * self.speed_mps;
                let tcpa = colregs::cpa(&q, &(s.velocity - own_v)).1;
                match kind.role() {
                    Role::GiveWay => {
                        if range < st.action_distance_ratio * sum && tcpa < st.action_tcpa_s {
                            cost += st.late_or_small_weight * self.r_m;
                        }
                        if dev.abs() < st.min_alteration_deg + ALTERATION_PLANNING_MARGIN_DEG {
                            cost += st.late_or_small_weight * self.r_m;
                        }
                        if kind.starboard_required() && dev < 0.0 {
                            cost += st.port_turn_weight * self.r_m;
                        }
                    }
                    Role::StandOn => {
                        let excused = colregs::stand_on_excused(
                            world,
                            &self.classes,
                            j,
                            &a0,
                            h0_deg,
                            self.speed_mps,
                            t0,
                            st,
                        );
                        if range > st.action_permitted_ratio * sum
                            && tcpa > st.permitted_tcpa_s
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
                    let rate = |p: &[f64; 5]| {
                        let t = origin_s + p[0];
                        let r = Point2::new(p[1], p[2]) - s.position_at(t);
                        r.dot(&(heading_unit(deg_to_rad(p[3])) * self.speed_mps - s.velocity))
                    };
                    let at = track
                        .windows(2)
                        .find(|w| rate(&w[0]) <= 0.0 && rate(&w[1]) > 0.0);
                    if let Some(w) = at {
                        let (pa, pb) =
                            (Point2::new(w[0][1], w[0][2]), Point2::new(w[1][1], w[1][2]));
                        let (ta, tb) = (origin_s + w[0][0], origin_s + w[1][0]);
                        let (_, tc) = closest_approach(&pa, &pb, ta, tb, &s.start, &s.velocity);
                        let f = if tb > ta { (tc - ta) / (tb - ta) } else { 0.0 };
                        let own = pa + (pb - pa) * f;
                        let u = heading_unit(deg_to_rad(w[0][3]));
                        let q = s.position_at(tc) - own;
                        if q.dot(&Vector2::new(u.y, -u.x)) > 0.0 {
                            cost += st.wrong_side_weight * self.r_m;
                        }
                    }
                }
                _ => {}
            }
        }
        (cost, bits)
    }

    /// True when ship `j` is past the own ship (at `p`, heading `h_deg`) at `t` and opening.
    fn past(&self, world: &World, j: usize, p: &Point2<f64>, h_deg: f64, t: f64) -> bool {
        let s = &world.ships()[j];
        let q = s.position_at(t) - p;
        let w = s.velocity - heading_unit(deg_to_rad(h_deg)) * self.speed_mps;
        q.dot(&w) >= 0.0
    }
}

/// The search planner of one scenario, over a [`Planner`]'s library and vessel.
#[derive(Debug)]
pub struct SearchPlanner<'a> {
    planner: &'a Planner,
    world: World,
    settings: SearchSettings,
    colregs: ColregsSettings,
}

/// A fan cell prepared once per plan: the cell in its own frame, its segments' chord
/// allowances, length, and a circle (own frame) holding all of it, allowance included.
struct FanCell {
    rudder_deg: f64,
    cell: Cell,
    allow: Vec<f64>,
    length_m: f64,
    center_x_m: f64,
    center_y_m: f64,
    radius_m: f64,
}

impl FanCell {
    fn new(rudder_deg: f64, cell: Cell) -> FanCell {
        let tr = &cell.track;
        let n = tr.len();
        let allow: Vec<f64> = (1..n)
            .map(|i| {
                let chord = (tr.x_m[i] - tr.x_m[i - 1]).hypot(tr.y_m[i] - tr.y_m[i - 1]);
                chord_allowance_m(chord, tr.heading_deg[i] - tr.heading_deg[i - 1])
            })
            .collect();
        let length_m = (1..n)
            .map(|i| (tr.x_m[i] - tr.x_m[i - 1]).hypot(tr.y_m[i] - tr.y_m[i - 1]))
            .sum();
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for i in 0..n {
            lo = (lo.0.min(tr.x_m[i]), lo.1.min(tr.y_m[i]));
            hi = (hi.0.max(tr.x_m[i]), hi.1.max(tr.y_m[i]));
        }
        let (cx, cy) = (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1));
        let reach = (0..n)
            .map(|i| (tr.x_m[i] - cx).hypot(tr.y_m[i] - cy))
            .fold(0.0, f64::max);
        let worst = allow.iter().copied().fold(0.0, f64::max);
        FanCell {
            rudder_deg,
            cell,
            allow,
            length_m,
            center_x_m: cx,
            center_y_m: cy,
            // Samples within `reach` of the centre, the segments between them too (a disc is
            // convex), and the curved track within `worst` of its chords; 1 mm for rounding
            // in the world-frame transform.
            radius_m: reach + worst + 1e-3,
        }
    }
}

struct Ctx<'a> {
    fan: Vec<FanCell>,
    /// The δ = 0 cell, for the straight runs of the completions.
    zero: Cell,
    /// Library cell indices by |δ|, the arrival's order of preference.
    arrival_order: Vec<usize>,
    rules: Rules,
    penalty_m: f64,
    thr_deg: f64,
    r_m: f64,
    speed_mps: f64,
    buffer0_m: f64,
    circles: Vec<Circle>,
    /// The shortest ways to the destination among the discs grown by the clearance and the
    /// least buffer, when there are few enough discs ([`GOAL_GRAPH_MAX_DISCS`]).
    graph: Option<GoalDistances>,
    planner: &'a Planner,
}

impl<'a> SearchPlanner<'a> {
    /// A search planner for `planner`'s scenario with the scenario's search and COLREGs settings.
    pub fn new(planner: &'a Planner) -> SearchPlanner<'a> {
        let s = planner.scenario();
        let world = World::new(s, planner.domain_m(), planner.radius_m());
        SearchPlanner {
            planner,
            world,
            settings: s.settings.search.clone(),
            colregs: s.settings.colregs.clone(),
        }
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    fn buffer(&self, ctx: &Ctx<'_>, sailed_m: f64) -> f64 {
        ctx.buffer0_m + crate::audit::STITCH_DRIFT_RATIO * (sailed_m + 2.0 * ctx.r_m)
    }

    /// Searches (no audit): the plan and what the search did.
    pub fn attempt(&self) -> (Plan, SearchStats) {
        let started = Instant::now();
        let p = self.planner;
        let lib = p.library();
        let sc = p.scenario();
        let r_m = p.radius_m();
        let (lo, hi) = lib.heading_range_deg();
        let mut fan: Vec<FanCell> = Vec::new();
        for &d in &self.settings.fan_deg {
            let rudder = if d == 0.0 {
                0.0
            } else if d <= lo || d >= hi {
                if d < 0.0 {
                    lib.rudder_min_deg
                } else {
                    lib.rudder_max_deg
                }
            } else {
                p.rudder_for_heading(d).0
            };
            if fan.iter().any(|f| (f.rudder_deg - rudder).abs() < 1e-9) {
                continue;
            }
            if let Ok(c) = lib.interpolate(rudder) {
                fan.push(FanCell::new(rudder, c));
            }
        }
        let o = &sc.own_ship;
        let start = Pose {
            x_east_m: o.x_east_m,
            y_north_m: o.y_north_m,
            heading_deg: o.heading_deg,
        };
        let classes: Vec<(EncounterKind, f64, f64)> = (0..self.world.ships().len())
            .map(|j| {
                colregs::classify(
                    &self.world,
                    j,
                    &start.point(),
                    start.heading_deg,
                    p.speed_mps(),
                    &self.colregs,
                )
            })
            .collect();
        let kinds = classes.iter().map(|c| c.0).collect();
        let margin =
            sc.settings.clearance_m + PLANNING_BUFFER_RATIO * r_m + TANGENT_MARGIN_RATIO * r_m;
        let Ok(zero) = lib.interpolate(0.0) else {
            return (
                p.finish_plan(
                    Vec::new(),
                    Status::Failed,
                    "the cell library has no δ = 0 cell".into(),
                ),
                SearchStats {
                    expansions: 0,
                    cells_checked: 0,
                    outcome: SearchOutcome::Exhausted,
                    cost: None,
                    phase: SearchPhase::Weighted,
                },
            );
        };
        let mut arrival_order: Vec<usize> = (0..lib.cells.len()).collect();
        arrival_order.sort_by(|&a, &b| {
            lib.cells[a]
                .rudder_deg
                .abs()
                .total_cmp(&lib.cells[b].rudder_deg.abs())
        });
        let ctx = Ctx {
            fan,
            zero,
            arrival_order,
            rules: Rules {
                enabled: self.colregs.enabled,
                kinds,
                classes,
                start: start.point(),
                psi0_deg: start.heading_deg,
                speed_mps: p.speed_mps(),
                settings: self.colregs.clone(),
                r_m,
            },
            penalty_m: sc.settings.turn_penalty_ratio * r_m,
            thr_deg: sc.settings.steering_threshold_deg,
            r_m,
            speed_mps: p.speed_mps(),
            buffer0_m: PLANNING_BUFFER_RATIO * r_m,
            circles: self
                .world
                .discs()
                .iter()
                .map(|d| Circle {
                    center: d.center,
                    radius_m: d.radius_m + margin,
                })
                .collect(),
            graph: None,
            planner: p,
        };
        let dest = self.world.destination();
        let tol = self.world.arrival_tolerance_m();
        let mut ctx = ctx;
        let grown: Vec<Circle> = self
            .world
            .discs()
            .iter()
            .map(|d| Circle {
                center: d.center,
                radius_m: d.radius_m + sc.settings.clearance_m + ctx.buffer0_m,
            })
            .collect();
        // Subtracting the tolerance from a distance to the destination bounds the way to the
        // tolerance disc only when no grown disc reaches into it.
        let tolerance_clear = grown
            .iter()
            .all(|c| (c.center - dest).norm() >= c.radius_m + tol);
        if self.settings.visibility_graph
            && !grown.is_empty()
            && grown.len() <= GOAL_GRAPH_MAX_DISCS
            && tolerance_clear
        {
            ctx.graph = GoalDistances::new(&dest, &grown);
        }
        let ctx = ctx;
        // Heuristic: the straight distance less the tolerance, plus one turn penalty where the
        // destination cannot be reached without a steering action: the cells below the
        // steering threshold turn by at most `theta_free` each, one per R of the way.
        let moving = !self.world.ships().is_empty();
        let thr = sc.settings.steering_threshold_deg;
        let ctx_penalty = sc.settings.turn_penalty_ratio * r_m;
        let theta_free = [-thr, thr]
            .iter()
            .filter_map(|d| {
                lib.angles(d.clamp(lib.rudder_min_deg, lib.rudder_max_deg))
                    .ok()
            })
            .map(|(t, _)| t.abs())
            .fold(0.0f64, f64::max);
        let weight = self.settings.heuristic_weight.unwrap_or(if moving {
            DEFAULT_MOVING_WEIGHT
        } else {
            DEFAULT_STATIC_WEIGHT
        });
        let h = |pose: &Pose| {
            let q = pose.point();
            let dist = (dest - q).norm();
            if dist <= tol {
                return 0.0;
            }
            let rel = wrap_180_deg(rad_to_deg(bearing_rad(&q, &dest)) - pose.heading_deg).abs();
            let cells = (dist / r_m).ceil() + 1.0;
            let free = cells * theta_free + rad_to_deg((tol / dist).min(1.0).asin());
            let turn = if rel > free { ctx_penalty } else { 0.0 };
            let around = ctx
                .graph
                .as_ref()
                .map_or(0.0, |g| g.lower_bound_m(&q) - tol);
            (dist - tol + turn).max(around)
        };
        let xy = self.settings.xy_bucket_ratio * r_m;
        let key = |n: &Node| {
            let hd = cgtc_mmg::frame::wrap_360_deg(n.pose.heading_deg);
            (
                (n.pose.x_east_m / xy).floor() as i64,
                (n.pose.y_north_m / xy).floor() as i64,
                (hd / self.settings.heading_bucket_deg).floor() as i64,
                if moving {
                    (n.t_s / self.settings.time_bucket_s).floor() as i64
                } else {
                    0
                },
                n.acted,
            )
        };
        let max_steps = sc.settings.max_steps;
        // One search; `strict` prunes every edge and completion that breaks a rule.
        let run = |strict: bool, weight: f64, budget: usize| -> Run {
            let mut nodes: Vec<Node> = vec![Node {
                pose: start,
                t_s: 0.0,
                g: 0.0,
                sailed_m: 0.0,
                parent: ROOT,
                rudder_deg: 0.0,
                reason: StepReason::Goal,
                acted: 0,
                depth: 0,
            }];
            let mut closed: HashSet<Key, KeyBuild> = HashSet::default();
            let mut best_g: HashMap<Key, f64, KeyBuild> = HashMap::default();
            let mut open = BinaryHeap::new();
            open.push(Open {
                f: weight * h(&start),
                g: 0.0,
                id: 0,
            });
            let mut best: Option<(f64, usize, Vec<Step>)> = None;
            let (mut expansions, mut checked) = (0usize, 0usize);
            let mut outcome = SearchOutcome::Exhausted;
            let mut timed_out = false;
            let mut depth_limited = false;
            while let Some(Open { f, id, .. }) = open.pop() {
                if let Some((c, _, _)) = &best {
                    if *c <= (1.0 + self.settings.suboptimality) * f + tol {
                        outcome = SearchOutcome::Found;
                        break;
                    }
                }
                let k = key(&nodes[id]);
                if !closed.insert(k) {
                    continue;
                }
                let out_of_time =
                    started.elapsed().as_millis() > u128::from(self.settings.max_time_ms);
                if expansions >= budget || out_of_time {
                    outcome = SearchOutcome::BudgetExceeded;
                    timed_out = out_of_time;
                    break;
                }
                expansions += 1;
                let node = nodes[id].clone();
                // Analytic expansion.
                let goal = p.goal_choice(&node.pose);
                if let Some((cost, steps, _)) = self
                    .complete(&ctx, &node, &goal, max_steps - node.depth.min(max_steps))
                    .filter(|c| !strict || !c.2)
                {
                    checked += 1;
                    let total = node.g + cost;
                    if best.as_ref().is_none_or(|b| total < b.0) {
                        best = Some((total, id, steps));
                    }
                }
                if node.depth + 1 >= max_steps {
                    depth_limited = true;
                    continue;
                }
                let buffer = self.buffer(&ctx, node.sailed_m + r_m);
                let mut tries: Vec<(f64, Option<WorldCell>, Pose, f64, f64, StepReason)> =
                    Vec::new();
                for fc in &ctx.fan {
                    checked += 1;
                    let c = node.pose.to_world(fc.center_x_m, fc.center_y_m);
                    let t1 = node.t_s + fc.cell.duration_s;
                    // The coarse test first: a fan cell whose circle is clear needs no laying
                    // unless the rules must see its track.
                    let coarse = self
                        .world
                        .circle_is_clear(&c, fc.radius_m, node.t_s, t1, buffer);
                    let laid = (!coarse || ctx.rules.active()).then(|| fc.cell.lay_at(&node.pose));
                    if let Some(w) = laid.as_ref().filter(|_| !coarse) {
                        if !self.world.track_is_clear_with(
                            &w.track,
                            Some(&fc.allow),
                            node.t_s,
                            buffer,
                        ) {
                            continue;
                        }
                    }
                    let end = node.pose.to_world(fc.cell.end_x_m, fc.cell.end_y_m);
                    let end = Pose {
                        x_east_m: end.x,
                        y_north_m: end.y,
                        heading_deg: node.pose.heading_deg + fc.cell.heading_change_deg,
                    };
                    let reason = StepReason::SearchFan {
                        heading_change_deg: fc.cell.heading_change_deg,
                    };
                    tries.push((
                        fc.rudder_deg,
                        laid,
                        end,
                        fc.length_m,
                        fc.cell.duration_s,
                        reason,
                    ));
                }
                for (rudder, cell, reason) in self.actions(&ctx, &node, &goal) {
                    checked += 1;
                    if !self.world.track_is_clear(&cell.track, node.t_s, buffer) {
                        continue;
                    }
                    let len = track_length_m(&cell.track);
                    let (end, dur) = (cell.end, cell.duration_s);
                    tries.push((rudder, Some(cell), end, len, dur, reason));
                }
                for (rudder, cell, end, len, duration_s, reason) in tries {
                    let (rule_cost, acted) = if let Some(cell) = cell.filter(|_| ctx.rules.active())
                    {
                        ctx.rules.cost(
                            &self.world,
                            node.acted,
                            &cell.track,
                            node.t_s,
                            node.pose.heading_deg,
                            end.heading_deg,
                        )
                    } else {
                        (0.0, node.acted)
                    };
                    if strict && rule_cost > 0.0 {
                        continue;
                    }
                    let g = node.g + len + self.steer_cost(&ctx, rudder) + rule_cost;
                    let child = Node {
                        pose: end,
                        t_s: node.t_s + duration_s,
                        g,
                        sailed_m: node.sailed_m + len,
                        parent: id,
                        rudder_deg: rudder,
                        reason,
                        acted,
                        depth: node.depth + 1,
                    };
                    let ck = key(&child);
                    if closed.contains(&ck) || best_g.get(&ck).is_some_and(|b| *b <= g) {
                        continue;
                    }
                    best_g.insert(ck, g);
                    let f = g + weight * h(&child.pose);
                    nodes.push(child);
                    open.push(Open {
                        f,
                        g,
                        id: nodes.len() - 1,
                    });
                }
            }
            Run {
                nodes,
                best,
                expansions,
                checked,
                outcome,
                timed_out,
                depth_limited,
            }
        };
        // The phases, each a fresh search on what is left of the expansion budget: compliant
        // first (when some ship carries a duty), then the rules as weighted costs, then the
        // same with the fallback weight, which finds some safe plan where the first weight
        // would need more expansions than are left.
        let total = self.settings.max_expansions;
        let strict_budget = if ctx.rules.active() {
            (self.settings.compliant_first_share * total as f64).round() as usize
        } else {
            0
        };
        let rest = total.saturating_sub(strict_budget);
        let mut phases: Vec<(SearchPhase, bool, f64, usize)> = Vec::new();
        let fallback = self.settings.fallback_weight.max(weight);
        // Each kind of search first with the settings' weight, then with the fallback weight
        // on the other half of its share.
        for (strict, share) in [(true, strict_budget), (false, rest)] {
            if share == 0 {
                continue;
            }
            let phase = if strict {
                SearchPhase::CompliantFirst
            } else {
                SearchPhase::Weighted
            };
            if fallback > weight && share >= 2 {
                phases.push((phase, strict, weight, share / 2));
                let last = if strict { phase } else { SearchPhase::Fallback };
                phases.push((last, strict, fallback, share - share / 2));
            } else {
                phases.push((phase, strict, weight, share));
            }
        }
        if phases.is_empty() {
            phases.push((SearchPhase::Weighted, false, weight, 1));
        }
        let (mut expansions, mut checked) = (0usize, 0usize);
        let mut result = None;
        let mut skip_strict = false;
        let mut spare = 0usize;
        for (phase, strict, w, budget) in phases {
            if strict && skip_strict {
                spare += budget;
                continue;
            }
            // What earlier phases left unused (a lattice closed early) goes to this one.
            let budget = budget + spare;
            let r = run(strict, w, budget);
            spare = budget.saturating_sub(r.expansions);
            expansions += r.expansions;
            checked += r.checked;
            let done = r.best.is_some() || (!strict && r.outcome == SearchOutcome::Exhausted);
            // A compliant-first run that closed its whole lattice proves there is no compliant
            // plan on it; another weight would close the same lattice.
            let proven = strict && r.outcome == SearchOutcome::Exhausted;
            result = Some((phase, r));
            if done {
                break;
            }
            if proven {
                skip_strict = true;
            }
        }
        // `phases` is never empty and its first entry always runs; kept total, not assumed.
        let (phase, result) = result.unwrap_or_else(|| {
            (
                SearchPhase::Weighted,
                Run {
                    nodes: Vec::new(),
                    best: None,
                    expansions: 0,
                    checked: 0,
                    outcome: SearchOutcome::Exhausted,
                    timed_out: false,
                    depth_limited: false,
                },
            )
        });
        let Run {
            nodes,
            best,
            mut outcome,
            timed_out,
            depth_limited,
            ..
        } = result;
        if best.is_some() && outcome == SearchOutcome::Exhausted {
            outcome = SearchOutcome::Found;
        }
        if outcome == SearchOutcome::BudgetExceeded && best.is_some() {
            // The budget ran out with a plan in hand: return it (not proven near-optimal).
            outcome = SearchOutcome::Found;
        }
        let stats = |outcome, cost| SearchStats {
            expansions,
            cells_checked: checked,
            outcome,
            cost,
            phase,
        };
        let Some((cost, last, tail)) = best else {
            let reason = match outcome {
                // The reason names the budget, never a measured time: the same inputs give the
                // same plan text (only the time budget itself depends on the machine).
                SearchOutcome::BudgetExceeded if timed_out => format!(
                    "budget exceeded: no plan within the time budget of {} ms (settings.search.max_time_ms), {expansions} expansions",
                    self.settings.max_time_ms
                ),
                SearchOutcome::BudgetExceeded => format!(
                    "budget exceeded: no plan within {expansions} expansions (settings.search.max_expansions)"
                ),
                _ if depth_limited => format!(
                    "no safe plan within the step limit of {max_steps} cells (settings.max_steps): the open list ran empty after {expansions} expansions"
                ),
                _ => format!(
                    "the search lattice holds no safe way: the open list ran empty after {expansions} expansions"
                ),
            };
            return (
                p.finish_plan(Vec::new(), Status::Failed, reason),
                stats(outcome, None),
            );
        };
        let mut chain = Vec::new();
        let mut cur = last;
        while cur != ROOT && nodes[cur].parent != ROOT {
            chain.push(cur);
            cur = nodes[cur].parent;
        }
        chain.reverse();
        let mut steps: Vec<Step> = Vec::new();
        for &n in &chain {
            let node = &nodes[n];
            let parent = &nodes[node.parent];
            let Ok(cell) = lib.generate(&parent.pose, node.rudder_deg) else {
                continue;
            };
            steps.push(p.step_from(&cell, parent.t_s, node.reason.clone(), false));
        }
        steps.extend(tail);
        let plan = p.finish_plan(
            steps,
            Status::Reached,
            format!("arrived (search: {expansions} expansions, cost {cost:.0})"),
        );
        (plan, stats(SearchOutcome::Found, Some(cost)))
    }

    fn steer_cost(&self, ctx: &Ctx<'_>, rudder: f64) -> f64 {
        let turn = if rudder.abs() >= ctx.thr_deg {
            ctx.penalty_m
        } else {
            0.0
        };
        turn + self.settings.rudder_weight * ctx.r_m * rudder.abs()
    }

    /// The focused cells tried from `node` (the fan is tried apart), deduplicated by rudder
    /// against each other and the fan.
    fn actions(
        &self,
        ctx: &Ctx<'_>,
        node: &Node,
        goal: &(f64, StepReason, f64),
    ) -> Vec<(f64, WorldCell, StepReason)> {
        let lib = ctx.planner.library();
        let (lo, hi) = lib.heading_range_deg();
        let mut out: Vec<(f64, WorldCell, StepReason)> = Vec::new();
        let here = node.pose.point();
        let mut focused: Vec<(f64, StepReason)> = Vec::new();
        focused.push((goal.0, goal.1.clone()));
        let dest = self.world.destination();
        let blocking: Vec<(usize, &Circle)> = ctx
            .circles
            .iter()
            .enumerate()
            .filter(|(_, c)| sight::blocks(c, &here, &dest))
            .collect();
        if !blocking.is_empty() {
            let direct = rad_to_deg(bearing_rad(&here, &dest));
            let mut port: Option<(f64, usize)> = None;
            let mut stbd: Option<(f64, usize)> = None;
            // Both tangents of the nearest blocking circles (in crowded water the way often
            // lies between two of them, not round the nearest; measured on the 1000 static
            // fields: 94.9 % against 93.9 % of the paths within 1.15 × the bound), at most
            // FOCUSED_BLOCKING_CIRCLES of them, so that a long route through thousands of
            // circles does not try hundreds of tangents at every expansion.
            let mut near: Vec<(f64, usize)> = blocking
                .iter()
                .map(|(k, c)| ((c.center - here).norm() - c.radius_m, *k))
                .collect();
            near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            near.truncate(FOCUSED_BLOCKING_CIRCLES);
            for (k, c) in &blocking {
                let (l, r) = tangent_span(&here, &c.center, c.radius_m, direct);
                if port.is_none_or(|p| l < p.0) {
                    port = Some((l, *k));
                }
                if stbd.is_none_or(|s| r > s.0) {
                    stbd = Some((r, *k));
                }
                if near.iter().any(|n| n.1 == *k) {
                    focused.push(self.heading_action(ctx, node, direct + l, *k, Side::Port));
                    focused.push(self.heading_action(ctx, node, direct + r, *k, Side::Starboard));
                }
            }
            if let Some((l, k)) = port {
                focused.push(self.heading_action(ctx, node, direct + l, k, Side::Port));
            }
            if let Some((r, k)) = stbd {
                focused.push(self.heading_action(ctx, node, direct + r, k, Side::Starboard));
            }
        }
        // The first tangent of the shortest way round the discs.
        if let Some((k, t, starboard)) = ctx.graph.as_ref().and_then(|g| g.next_waypoint(&here)) {
            let side = if starboard {
                Side::Port
            } else {
                Side::Starboard
            };
            let heading = rad_to_deg(bearing_rad(&here, &t));
            focused.push(self.heading_action(ctx, node, heading, k, side));
        }
        // Headings whose relative motion just clears each ship's domain sum.
        for (j, s) in self.world.ships().iter().enumerate() {
            let q = s.position_at(node.t_s) - here;
            let dist = q.norm();
            let need = self.world.domain_sum_m(j)
                + self.buffer(ctx, node.sailed_m + ctx.r_m)
                + 0.1 * ctx.r_m;
            if dist <= need || dist > 6.0 * need + 20.0 * ctx.r_m {
                continue;
            }
            let gamma = (need / dist).asin();
            let base = (-q).normalize();
            for sign in [-1.0, 1.0] {
                // Relative velocity along −q turned by ±γ, then solve |v_t − k ŵ| = V, k > 0.
                let (c, sn) = ((sign * gamma).cos(), (sign * gamma).sin());
                let wh = Vector2::new(base.x * c - base.y * sn, base.x * sn + base.y * c);
                let vt = s.velocity;
                let b = vt.dot(&wh);
                let disc = b * b - vt.norm_squared() + ctx.speed_mps * ctx.speed_mps;
                if disc < 0.0 {
                    continue;
                }
                for k in [b + disc.sqrt(), b - disc.sqrt()] {
                    if k <= 0.0 {
                        continue;
                    }
                    let vo = vt - wh * k;
                    let heading = rad_to_deg(vo.x.atan2(vo.y));
                    let rel = wrap_180_deg(heading - node.pose.heading_deg);
                    if rel > lo && rel < hi && rel.abs() > 1e-9 {
                        let side = Side::of(rel);
                        focused.push((
                            ctx.planner.rudder_for_heading(rel).0,
                            StepReason::SearchClearShip { ship: j, side },
                        ));
                    }
                }
            }
        }
        for (rudder, reason) in focused {
            if !rudder.is_finite()
                || ctx.fan.iter().any(|f| (f.rudder_deg - rudder).abs() < 0.05)
                || out.iter().any(|(r, _, _)| (r - rudder).abs() < 0.05)
            {
                continue;
            }
            if let Ok(w) = lib.generate(&node.pose, rudder) {
                out.push((rudder, w, reason));
            }
        }
        out
    }

    /// The rudder that turns onto world heading `heading_deg` (as a tangent of obstacle `k`),
    /// taken once more from the end of the first cell so that the run starts on the tangent.
    fn heading_action(
        &self,
        ctx: &Ctx<'_>,
        node: &Node,
        heading_deg: f64,
        k: usize,
        side: Side,
    ) -> (f64, StepReason) {
        let p = ctx.planner;
        let rel = wrap_180_deg(heading_deg - node.pose.heading_deg);
        let (mut rudder, _) = p.rudder_for_heading(rel);
        if let Ok(c) = p.library().generate(&node.pose, rudder) {
            let end = c.end.point();
            let circle = &ctx.circles[k];
            if (circle.center - end).norm() > circle.radius_m {
                let direct = rad_to_deg(bearing_rad(&end, &self.world.destination()));
                let (l, r) = tangent_span(&end, &circle.center, circle.radius_m, direct);
                let h2 = direct + if side == Side::Port { l } else { r };
                rudder = p
                    .rudder_for_heading(wrap_180_deg(h2 - node.pose.heading_deg))
                    .0;
            }
        }
        (rudder, StepReason::Tangent { obstacle: k, side })
    }

    /// The completion from `node`: within reach, the arrival cell; else the eq. 8 cell, the
    /// straight run to the destination (δ = 0 cells) and the arrival. (cost, steps) if safe.
    fn complete(
        &self,
        ctx: &Ctx<'_>,
        node: &Node,
        goal: &(f64, StepReason, f64),
        steps_left: usize,
    ) -> Option<(f64, Vec<Step>, bool)> {
        let p = ctx.planner;
        let lib = p.library();
        let dest = self.world.destination();
        let mut broke = false;
        let tol = ARRIVAL_FRACTION * self.world.arrival_tolerance_m();
        let mut pose = node.pose;
        let mut t = node.t_s;
        let mut sailed = node.sailed_m;
        let mut cost = 0.0;
        let mut steps = Vec::new();
        if (dest - pose.point()).norm() > ctx.r_m + tol {
            let (rudder, reason) = (goal.0, goal.1.clone());
            if reason != StepReason::Goal {
                return None;
            }
            let cell = lib.generate(&pose, rudder).ok()?;
            let len = track_length_m(&cell.track);
            if !self
                .world
                .track_is_clear(&cell.track, t, self.buffer(ctx, sailed + len))
            {
                return None;
            }
            // The straight run from the cell's end to the destination, checked as one piece.
            let e = cell.end.point();
            let u = heading_unit(deg_to_rad(cell.end.heading_deg));
            let run = (dest - e).dot(&u);
            let miss = (e + u * run - dest).norm();
            if run < 0.0 || miss > 0.5 * tol {
                return None;
            }
            let t_e = t + cell.duration_s;
            let t_d = t_e + run / ctx.speed_mps;
            let end_buffer = self.buffer(ctx, sailed + len + run);
            if !self.world.run_is_clear(
                &e,
                &(e + u * run),
                t_e,
                t_d,
                cell.end.heading_deg,
                end_buffer,
            ) {
                return None;
            }
            // The run sampled every cell length, so that the rules see where ships pass abeam.
            let pieces = (run / ctx.r_m).ceil().max(1.0) as usize;
            let rel: Vec<[f64; 5]> = cell
                .track
                .iter()
                .copied()
                .chain((1..=pieces).map(|i| {
                    let f = i as f64 / pieces as f64;
                    let q = e + u * (run * f);
                    [
                        (t_e - t) + (t_d - t_e) * f,
                        q.x,
                        q.y,
                        cell.end.heading_deg,
                        0.0,
                    ]
                }))
                .collect();
            let (rc, _) = ctx.rules.cost(
                &self.world,
                node.acted,
                &rel,
                t,
                pose.heading_deg,
                cell.end.heading_deg,
            );
            broke = rc > 0.0;
            cost += len + self.steer_cost(ctx, rudder) + rc;
            steps.push(p.step_from(&cell, t, reason, false));
            sailed += len;
            t = t_e;
            pose = cell.end;
            // δ = 0 cells until the destination is within one cell.
            while (dest - pose.point()).norm() > ctx.r_m + tol {
                if steps.len() >= steps_left {
                    return None;
                }
                let c = ctx.zero.lay_at(&pose);
                let l = track_length_m(&c.track);
                cost += l;
                sailed += l;
                steps.push(p.step_from(&c, t, StepReason::Goal, false));
                t += c.duration_s;
                pose = c.end;
            }
        }
        let (step, len) = self.arrival(ctx, &pose, t, sailed)?;
        cost += len + self.steer_cost(ctx, step.rudder_deg);
        steps.push(step);
        Some((cost, steps, broke))
    }

    /// A final partial cell through the destination: of the library cells whose track passes
    /// within the arrival tolerance (× [`ARRIVAL_FRACTION`]), the smallest rudder, cut at the
    /// closest approach and checked.
    fn arrival(&self, ctx: &Ctx<'_>, pose: &Pose, t0: f64, sailed: f64) -> Option<(Step, f64)> {
        let p = ctx.planner;
        let lib = p.library();
        let dest = self.world.destination();
        let tol = ARRIVAL_FRACTION * self.world.arrival_tolerance_m();
        for &k in &ctx.arrival_order {
            let Some(w) = cut_at_closest_approach(lib.cells[k].lay_at(pose), &dest, tol) else {
                continue;
            };
            let len = track_length_m(&w.track);
            if !self
                .world
                .track_is_clear(&w.track, t0, self.buffer(ctx, sailed + len))
            {
                continue;
            }
            return Some((p.step_from(&w, t0, StepReason::Arrival, true), len));
        }
        None
    }
}

/// Plans `planner`'s scenario with the search and audits the plan; the encounters are judged on
/// the planned track (`plan.encounters`) and again on the audit's re-simulated one.
pub fn plan_search(planner: &Planner) -> Result<Plan, PlanError> {
    let started = Instant::now();
    let sp = SearchPlanner::new(planner);
    let (mut plan, stats) = sp.attempt();
    if !plan.steps.is_empty() {
        let report = audit(
            planner.scenario(),
            planner.vessel(),
            &plan,
            planner.domain_m(),
            planner.radius_m(),
        )?;
        if plan.status == Status::Reached && !report.passed {
            plan.status = Status::Failed;
            plan.reason = format!("the audit failed: {}", report.failures.join("; "));
        }
        plan.audit = Some(report);
    }
    let mut attempts = vec![format!(
        "search: {:?}, {} expansions, {} cells checked: {:?} ({})",
        stats.outcome, stats.expansions, stats.cells_checked, plan.status, plan.reason
    )];
    if plan.status != Status::Reached {
        // The step rule's choices are among the search's actions, but a budget can run out
        // before the search finds them: its audited plan, when it reaches, is the answer then,
        // and the plan says so.
        let step = planner.plan()?;
        attempts.extend(step.attempts.iter().map(|a| format!("step rule: {a}")));
        if step.status == Status::Reached {
            let search_reason = std::mem::take(&mut plan.reason);
            plan = step;
            plan.reason = format!(
                "{} (the step rule's plan: the search found none: {search_reason})",
                plan.reason
            );
        }
    }
    let track: Vec<[f64; 5]> = plan
        .steps
        .iter()
        .flat_map(|s| s.track.iter().copied())
        .collect();
    let settings = &planner.scenario().settings.colregs;
    plan.encounters = colregs::evaluate(sp.world(), &track, planner.speed_mps(), settings);
    plan.attempts = attempts;
    plan.search = Some(stats);
    plan.plan_time_us = started.elapsed().as_micros();
    Ok(plan)
}
