//! The grid-based baseline: the trajectory-unit method the paper compares itself with
//! (Du et al. 2018), rebuilt on our ship model. See `docs/baseline.md`.
//!
//! A square grid whose spacing is the cell radius R, eight headings (multiples of 45°). A
//! *trajectory unit* joins a node and heading to another node and heading with one steering
//! action, simulated with the same MMG model, the same speed governor and the same hold time as
//! the cells: a straight lead-in of t₀ seconds, the rudder to δ, held T_h, back to 0, and on
//! until the track passes through the end node. δ and t₀ are found by shooting: δ by root
//! finding so that the unit turns exactly 45°·k (k = −2 … 2), t₀ in closed form so that the
//! settled straight line after the turn passes through the node (the start is steady, so a
//! lead-in only shifts the track). Of the candidate end nodes (within two spacings) the nearest
//! one that is reached with the end state meeting rule 1 is used. Units are made for a start
//! heading along an axis and along a diagonal and rotated by multiples of 90° (the grid is
//! invariant under those rotations; the ship's port/starboard asymmetry is kept).
//!
//! An A* search over (node, heading) then minimises the track length plus a penalty per
//! steering action ([`STEERING_PENALTY_RATIO`] × R), with the straight-line distance to the goal
//! node as heuristic, checking every unit against obstacles and, on the clock of its path,
//! against moving ships.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

use cgtc_cells::{CellLibrary, Pose};
use cgtc_fit::find_root;
use cgtc_mmg::frame::{deg_to_rad, heading_unit, rad_to_deg};
use cgtc_mmg::{PropellerMode, RudderCommand, RudderSchedule, Ship, ShipState, Simulator, Vessel};
use nalgebra::{Point2, Vector2};

use crate::error::PlanError;
use crate::plan::{Plan, Status, Step, StepReason};
use crate::planner::Planner;

/// Penalty per steering action in the A* cost, as a fraction of the grid spacing.
/// The same value as the circle grid look-ahead's default turn cost, so both weigh a turn alike.
pub const STEERING_PENALTY_RATIO: f64 = crate::scenario::DEFAULT_TURN_PENALTY_RATIO;
/// Largest number of A* expansions before the search gives up.
pub const MAX_EXPANSIONS: usize = 400_000;
/// Track samples kept per unit (uniform in time).
pub const UNIT_SAMPLES: usize = 61;

/// One trajectory unit in its own frame: start at the origin, heading north (axis class) or
/// north-east (diagonal class).
#[derive(Debug, Clone, PartialEq)]
pub struct GridUnit {
    /// 0: start heading along an axis; 1: along a diagonal.
    pub class: usize,
    /// Heading change in multiples of 45° (−2 … 2).
    pub turn: i32,
    /// End node in grid steps (east, north) from the start node.
    pub end_node: (i32, i32),
    /// Rudder angle (deg); 0 for a straight unit.
    pub rudder_deg: f64,
    /// Straight lead-in before the rudder order (s).
    pub lead_in_s: f64,
    /// Release time from the rudder order (s).
    pub release_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Track length (m).
    pub length_m: f64,
    /// Samples: (t s, x east m, y north m, heading change deg, rudder deg).
    pub track: Vec<[f64; 5]>,
}

/// The unit set of one vessel and spacing.
#[derive(Debug, Clone)]
pub struct GridUnits {
    /// Grid spacing (m) = the cell radius R.
    pub spacing_m: f64,
    /// Units of both classes.
    pub units: Vec<GridUnit>,
    /// Headings that have no feasible unit, with the reason (reported, not hidden).
    pub missing: Vec<String>,
    /// Penalty per steering action in the A* cost, as a fraction of the spacing.
    pub steering_penalty_ratio: f64,
}

fn rotate(v: (f64, f64), quarter_turns: i32) -> (f64, f64) {
    match quarter_turns.rem_euclid(4) {
        0 => v,
        1 => (v.1, -v.0),
        2 => (-v.0, -v.1),
        _ => (-v.1, v.0),
    }
}

fn rotate_i(v: (i32, i32), quarter_turns: i32) -> (i32, i32) {
    match quarter_turns.rem_euclid(4) {
        0 => v,
        1 => (v.1, -v.0),
        2 => (-v.0, -v.1),
        _ => (-v.1, v.0),
    }
}

impl GridUnits {
    /// Shoots the units of `vessel` with the governor, step and hold time of `library`.
    pub fn build(vessel: &Vessel, library: &CellLibrary) -> Result<GridUnits, PlanError> {
        library.check_vessel(vessel)?;
        let ship = Ship::new(vessel.clone())?;
        let gov = ship.speed_governor(vessel.service_speed_mps)?;
        let sim = Simulator::new(ship, library.settings.step_s, PropellerMode::Governor(gov))?;
        let r = library.settings.radius_m;
        let u0 = vessel.service_speed_mps;
        let hold = library.hold_time_s;
        let rate = vessel.steering.rate_degps;
        let limit = vessel.steering.limit_deg;
        let tol = library.settings.tolerances;
        let l = vessel.particulars.lpp_m;
        let long_s = 6.0 * r / u0 + 2.0 * limit / rate + hold;
        // Track of a unit with no lead-in, heading north from the origin.
        let run = |d: f64| -> Result<Vec<ShipState>, PlanError> {
            let sched = RudderSchedule {
                commands: vec![
                    RudderCommand {
                        t_s: 0.0,
                        rudder_deg: d,
                    },
                    RudderCommand {
                        t_s: d.abs() / rate + hold,
                        rudder_deg: 0.0,
                    },
                ],
                duration_s: long_s,
            };
            Ok(sim.run_schedule(ShipState::straight(0.0, 0.0, 0.0, u0), &sched)?)
        };
        let mut units = Vec::new();
        let mut missing = Vec::new();
        for turn in -2i32..=2 {
            let target = 45.0 * f64::from(turn);
            let rudder = if turn == 0 {
                0.0
            } else {
                let mut err = None;
                let d = find_root(
                    |d| match run(d) {
                        Ok(t) => rad_to_deg(t[t.len() - 1].heading_rad) - target,
                        Err(e) => {
                            err.get_or_insert(e);
                            f64::NAN
                        }
                    },
                    if turn < 0 { -limit } else { 0.0 },
                    if turn < 0 { 0.0 } else { limit },
                    1e-9,
                );
                if let Some(e) = err {
                    return Err(e);
                }
                match d {
                    Ok(d) => d,
                    Err(e) => {
                        missing.push(format!("no rudder angle turns {target}° ({e})"));
                        continue;
                    }
                }
            };
            let base = run(rudder)?;
            for class in 0..2usize {
                let h0 = 45.0 * class as f64;
                let e0 = heading_unit(deg_to_rad(h0));
                let e1 = heading_unit(deg_to_rad(h0 + target));
                // The base track rotated to start heading h0.
                let rot = |s: &ShipState| -> Point2<f64> {
                    let (c, sn) = (deg_to_rad(h0).cos(), deg_to_rad(h0).sin());
                    Point2::new(
                        c * s.x_east_m + sn * s.y_north_m,
                        -sn * s.x_east_m + c * s.y_north_m,
                    )
                };
                let pend = rot(&base[base.len() - 1]);
                let mut best: Option<GridUnit> = None;
                for i in -2i32..=2 {
                    for j in -2i32..=2 {
                        let node = Point2::new(f64::from(i) * r, f64::from(j) * r);
                        if (i, j) == (0, 0) || node.coords.dot(&e1) <= 0.0 {
                            continue;
                        }
                        // Lead-in t₀ so that the final line through pend + t₀ u₀ e0 meets the node.
                        let cross = |a: &Vector2<f64>, b: &Vector2<f64>| a.x * b.y - a.y * b.x;
                        let lead = if turn == 0 {
                            // Straight: the node must lie on the initial line.
                            if cross(&e0, &node.coords).abs() > 1e-6 * r {
                                continue;
                            }
                            0.0
                        } else {
                            let c0 = cross(&e1, &(node - pend));
                            let k = cross(&e1, &e0) * u0;
                            c0 / k
                        };
                        if !(lead >= 0.0 && lead.is_finite()) {
                            continue;
                        }
                        let shift = e0 * (u0 * lead);
                        // Where along the (shifted) track the node is passed.
                        let pts: Vec<Point2<f64>> = base.iter().map(|s| rot(s) + shift).collect();
                        let (k_best, d_best) = pts
                            .iter()
                            .enumerate()
                            .map(|(k, p)| (k, (p - node).norm()))
                            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
                        if d_best > 0.02 * r || k_best + 1 >= pts.len() {
                            continue;
                        }
                        let s_end = &base[k_best];
                        let release = rudder.abs() / rate + hold;
                        // Rule 1 at the node, and the rudder back at zero.
                        if s_end.t_s < release
                            || ((s_end.u_mps - u0) / u0).abs() > tol.speed_error_ratio
                            || (s_end.v_mps / u0).abs() > tol.sway_ratio
                            || (s_end.r_radps * l / s_end.speed_mps()).abs() > tol.yaw_rate_nd
                        {
                            continue;
                        }
                        let duration = lead + s_end.t_s;
                        let length = u0 * lead
                            + pts[..=k_best]
                                .windows(2)
                                .map(|w| (w[1] - w[0]).norm())
                                .sum::<f64>();
                        if best.as_ref().is_some_and(|b| b.length_m <= length) {
                            continue;
                        }
                        // Samples: lead-in, then the resampled turn.
                        let mut track = Vec::with_capacity(UNIT_SAMPLES);
                        for q in 0..UNIT_SAMPLES {
                            let t = duration * q as f64 / (UNIT_SAMPLES - 1) as f64;
                            if t <= lead {
                                let p = e0 * (u0 * t);
                                track.push([t, p.x, p.y, 0.0, 0.0]);
                            } else {
                                let tt = t - lead;
                                let m = base.partition_point(|s| s.t_s < tt).clamp(1, k_best);
                                let (a, b) = (&base[m - 1], &base[m]);
                                let f = ((tt - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0);
                                let pa = rot(a) + shift;
                                let pb = rot(b) + shift;
                                let p = pa + (pb - pa) * f;
                                let h =
                                    rad_to_deg(a.heading_rad + (b.heading_rad - a.heading_rad) * f);
                                let dd =
                                    rad_to_deg(a.rudder_rad + (b.rudder_rad - a.rudder_rad) * f);
                                track.push([t, p.x, p.y, h, dd]);
                            }
                        }
                        if let Some(last) = track.last_mut() {
                            last[1] = node.x;
                            last[2] = node.y;
                            last[3] = target;
                        }
                        best = Some(GridUnit {
                            class,
                            turn,
                            end_node: (i, j),
                            rudder_deg: rudder,
                            lead_in_s: lead,
                            release_s: release,
                            duration_s: duration,
                            length_m: length,
                            track,
                        });
                    }
                }
                match best {
                    Some(u) => units.push(u),
                    None => missing.push(format!(
                        "no unit turns {target}° from a {} heading within two grid spacings",
                        if class == 0 { "axis" } else { "diagonal" }
                    )),
                }
            }
        }
        Ok(GridUnits {
            spacing_m: r,
            units,
            missing,
            steering_penalty_ratio: STEERING_PENALTY_RATIO,
        })
    }
}

/// A search state: node east, node north, heading index (0–7, × 45°).
type State = (i32, i32, i32);

#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    g: f64,
    state: State,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on f, then g, then the state, all total: the search is deterministic.
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.g.total_cmp(&self.g))
            .then_with(|| other.state.cmp(&self.state))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A unit laid in the world from a grid state.
fn lay(
    u: &GridUnit,
    origin: &Point2<f64>,
    node: (i32, i32),
    heading_index: i32,
    spacing: f64,
) -> (Vec<[f64; 5]>, (i32, i32), i32) {
    let q = heading_index.div_euclid(2);
    let start = origin + Vector2::new(f64::from(node.0) * spacing, f64::from(node.1) * spacing);
    let h0 = 45.0 * f64::from(heading_index);
    let track = u
        .track
        .iter()
        .map(|p| {
            let (x, y) = rotate((p[1], p[2]), q);
            [p[0], start.x + x, start.y + y, h0 + p[3], p[4]]
        })
        .collect();
    let (di, dj) = rotate_i(u.end_node, q);
    (
        track,
        (node.0 + di, node.1 + dj),
        (heading_index + u.turn).rem_euclid(8),
    )
}

impl Planner {
    /// Plans with the grid-based baseline and audits the result (`audit_time_us` is the
    /// audit's share of `plan_time_us`).
    pub fn plan_grid(&self, units: &GridUnits) -> Result<Plan, PlanError> {
        let (plan, audit_us) = crate::audit::measure_audits(|| self.plan_grid_unmeasured(units));
        plan.map(|mut p| {
            p.audit_time_us = audit_us;
            p
        })
    }

    fn plan_grid_unmeasured(&self, units: &GridUnits) -> Result<Plan, PlanError> {
        let started = std::time::Instant::now();
        let mut plan = self.attempt_grid(units);
        if !plan.steps.is_empty() {
            let report = crate::audit::audit(
                self.scenario(),
                self.vessel(),
                &plan,
                self.domain_m(),
                units.spacing_m,
            )?;
            if plan.status == Status::Reached && !report.passed {
                plan.status = Status::Failed;
                plan.reason = format!("the audit failed: {}", report.failures.join("; "));
            }
            plan.audit = Some(report);
        }
        plan.attempts = vec![format!(
            "grid A*, steering penalty {} R: {:?} ({})",
            units.steering_penalty_ratio, plan.status, plan.reason
        )];
        plan.plan_time_us = started.elapsed().as_micros();
        Ok(plan)
    }

    /// One grid search without the audit (for benchmarks and comparisons).
    pub fn attempt_grid(&self, units: &GridUnits) -> Plan {
        let s = self.scenario();
        let spacing = units.spacing_m;
        let origin = Point2::new(s.own_ship.x_east_m, s.own_ship.y_north_m);
        let dest = Point2::new(s.destination.x_east_m, s.destination.y_north_m);
        let fail = |reason: String| self.finish_plan(Vec::new(), Status::Failed, reason);
        let h = s.own_ship.heading_deg / 45.0;
        if (h - h.round()).abs() > 1e-9 {
            return fail(format!(
                "the grid planner starts only on one of its eight headings (multiples of 45°), not {}°",
                s.own_ship.heading_deg
            ));
        }
        let h_start = (h.round() as i32).rem_euclid(8);
        let goal = (
            ((dest.x - origin.x) / spacing).round() as i32,
            ((dest.y - origin.y) / spacing).round() as i32,
        );
        let goal_p =
            origin + Vector2::new(f64::from(goal.0) * spacing, f64::from(goal.1) * spacing);
        let off = (goal_p - dest).norm();
        if off > s.destination.arrival_tolerance_m {
            return fail(format!(
                "the destination is {off:.0} m from the nearest grid node (arrival tolerance {} m): the grid cannot reach it",
                s.destination.arrival_tolerance_m
            ));
        }
        let penalty = units.steering_penalty_ratio * spacing;
        let heur = |n: (i32, i32)| {
            (Vector2::new(f64::from(goal.0 - n.0), f64::from(goal.1 - n.1)) * spacing).norm()
        };
        let span = ((dest - origin).norm() / spacing).ceil() as i32 + 10;
        let start = (0, 0, h_start);
        let mut open = BinaryHeap::new();
        let mut best_g: HashMap<State, f64> = HashMap::new();
        // Came-from: state → (previous state, unit index, time at the unit's start).
        let mut came: HashMap<State, (State, usize, f64)> = HashMap::new();
        let mut time_at: HashMap<State, f64> = HashMap::new();
        best_g.insert(start, 0.0);
        time_at.insert(start, 0.0);
        open.push(Open {
            f: heur((0, 0)),
            g: 0.0,
            state: start,
        });
        let buffer = self.planning_buffer_m();
        let mut expansions = 0usize;
        let mut reached: Option<State> = None;
        while let Some(Open { g, state, .. }) = open.pop() {
            if g > best_g.get(&state).copied().unwrap_or(f64::INFINITY) {
                continue;
            }
            if (state.0, state.1) == goal {
                reached = Some(state);
                break;
            }
            expansions += 1;
            if expansions > MAX_EXPANSIONS {
                break;
            }
            let t0 = time_at.get(&state).copied().unwrap_or(0.0);
            for (ui, u) in units.units.iter().enumerate() {
                if u.class != (state.2 % 2) as usize {
                    continue;
                }
                let (track, node, hd) = lay(u, &origin, (state.0, state.1), state.2, spacing);
                if node.0.abs() > span + goal.0.abs() || node.1.abs() > span + goal.1.abs() {
                    continue;
                }
                if !self.safe(&track, t0, buffer) {
                    continue;
                }
                let ng = g + u.length_m + if u.rudder_deg != 0.0 { penalty } else { 0.0 };
                let next = (node.0, node.1, hd);
                if ng < best_g.get(&next).copied().unwrap_or(f64::INFINITY) {
                    best_g.insert(next, ng);
                    came.insert(next, (state, ui, t0));
                    time_at.insert(next, t0 + u.duration_s);
                    open.push(Open {
                        f: ng + heur(node),
                        g: ng,
                        state: next,
                    });
                }
            }
        }
        let Some(end) = reached else {
            return fail(format!(
                "the A* search found no safe unit sequence to the grid node nearest the destination ({expansions} expansions)"
            ));
        };
        // Walk back.
        let mut chain = Vec::new();
        let mut cur = end;
        while let Some(&(prev, ui, t0)) = came.get(&cur) {
            chain.push((prev, ui, t0));
            cur = prev;
        }
        chain.reverse();
        let steps: Vec<Step> = chain
            .iter()
            .map(|&(prev, ui, t0)| {
                let u = &units.units[ui];
                let (track, _, _) = lay(u, &origin, (prev.0, prev.1), prev.2, spacing);
                let first = track[0];
                let last = track[track.len() - 1];
                Step {
                    rudder_deg: u.rudder_deg,
                    heading_change_deg: 45.0 * f64::from(u.turn),
                    central_angle_deg: rad_to_deg((last[1] - first[1]).atan2(last[2] - first[2]))
                        - first[3],
                    start: Pose {
                        x_east_m: first[1],
                        y_north_m: first[2],
                        heading_deg: first[3],
                    },
                    end: Pose {
                        x_east_m: last[1],
                        y_north_m: last[2],
                        heading_deg: last[3],
                    },
                    start_t_s: t0,
                    command_t_s: t0 + u.lead_in_s,
                    end_t_s: t0 + u.duration_s,
                    release_t_s: t0 + u.lead_in_s + u.release_s,
                    partial: false,
                    reason: StepReason::GridUnit {
                        turn_deg: 45.0 * f64::from(u.turn),
                    },
                    track: track
                        .iter()
                        .map(|p| [t0 + p[0], p[1], p[2], p[3], p[4]])
                        .collect(),
                }
            })
            .collect();
        self.finish_plan(
            steps,
            Status::Reached,
            format!("arrived at the grid node nearest the destination ({off:.0} m from it)"),
        )
    }
}
