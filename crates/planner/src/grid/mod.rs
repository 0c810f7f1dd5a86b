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

use cgtc_cells::{CellLibrary, TrackPoint};
use cgtc_fit::find_root;
use cgtc_mmg::frame::{deg_to_rad, heading_unit, rad_to_deg};
use cgtc_mmg::{PropellerMode, RudderCommand, RudderSchedule, Ship, ShipState, Simulator, Vessel};
use nalgebra::{Point2, Vector2};

use crate::error::PlanError;

mod astar;
mod search;

pub use search::GridPlanner;

/// Penalty per steering action in the A* cost, as a fraction of the grid spacing.
/// The same value as the circle grid look-ahead's default turn cost, so both weigh a turn alike.
pub(crate) const STEERING_PENALTY_RATIO: f64 = cgtc_world::DEFAULT_TURN_PENALTY_RATIO;
/// Largest number of A* expansions before the search gives up.
pub(crate) const MAX_EXPANSIONS: usize = 400_000;
/// Track samples kept per unit (uniform in time).
pub(crate) const UNIT_SAMPLES: usize = 61;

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
    /// Samples in the unit's frame (start at the origin heading north, so a sample's heading
    /// is the heading change).
    pub track: Vec<TrackPoint>,
}

/// The unit set of one vessel and spacing.
#[derive(Debug, Clone)]
pub struct GridUnits {
    /// The vessel the units were shot for.
    pub vessel: String,
    /// The checking-helm gain of the library the units follow (`None`: the paper's rule 2).
    pub checking_helm_gain_s: Option<f64>,
    /// Grid spacing (m) = the cell radius R.
    pub spacing_m: f64,
    /// Units of both classes.
    pub units: Vec<GridUnit>,
    /// Headings that have no feasible unit, with the reason (reported, not hidden).
    pub missing: Vec<String>,
    /// Penalty per steering action in the A* cost, as a fraction of the spacing.
    pub steering_penalty_ratio: f64,
}

/// `v` turned clockwise by `quarter_turns` × 90°.
fn rotate(v: (f64, f64), quarter_turns: i32) -> (f64, f64) {
    match quarter_turns.rem_euclid(4) {
        0 => v,
        1 => (v.1, -v.0),
        2 => (-v.0, -v.1),
        _ => (-v.1, v.0),
    }
}

/// [`rotate`] on grid steps.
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
        let sim = Simulator::new(
            ship,
            library.settings().step_s,
            PropellerMode::Governor(gov),
        )?;
        let r = library.settings().radius_m;
        let u0 = vessel.service_speed_mps;
        let hold = library.hold_time_s();
        let rate = vessel.steering.rate_degps;
        let limit = vessel.steering.limit_deg;
        let tol = library.settings().tolerances;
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
                                track.push(TrackPoint::new(t, p.x, p.y, 0.0, 0.0));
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
                                track.push(TrackPoint::new(t, p.x, p.y, h, dd));
                            }
                        }
                        if let Some(last) = track.last_mut() {
                            last.x_east_m = node.x;
                            last.y_north_m = node.y;
                            last.heading_deg = target;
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
            vessel: vessel.name.clone(),
            checking_helm_gain_s: library.settings().checking_helm_gain_s,
            spacing_m: r,
            units,
            missing,
            steering_penalty_ratio: STEERING_PENALTY_RATIO,
        })
    }
}
