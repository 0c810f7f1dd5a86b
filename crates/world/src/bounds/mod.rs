//! Independent lower bounds of a path's length, to judge how close a planner's paths come to
//! the shortest possible: no planner code is used, only the obstacle circles, the start pose, the
//! goal point and the ship's tightest turning radius. And, in [`reach`], an outer bound of
//! where the ship can be at each time, to show that no plan exists (every track it can sail
//! enters some keep-out circle).
//!
//! Two bounds, each a true lower bound on the length of any path the ship can sail, so their
//! maximum is one too:
//!
//! - [`shortest_path_among_circles`]: the shortest path in the plane that keeps out of every open
//!   disc (the obstacle circles grown by the clearance), ignoring the ship's turning. A shortest
//!   path among discs is taut: it is made of straight segments tangent to the circles (from the
//!   start, between two circles, to the goal) and arcs along circles between tangent points; it
//!   bends only round a convex part of the obstacles' union, so it never passes through a point
//!   where two circles cross. The tangent graph holds every such segment that no open disc
//!   blocks and every arc between neighbouring tangent points; Dijkstra finds the exact shortest
//!   path in it. Arcs are split at the points where two circles cross and a piece inside another
//!   disc is left out (a midpoint test is exact on such a piece), so every path of the graph is a
//!   real safe path and the value is the exact shortest length, not only a bound.
//! - [`dubins_to_point`]: the shortest path with curvature at most 1/ρ from the start pose to the
//!   goal point with a free final heading, ignoring obstacles. By the synthesis of Bui, Souères,
//!   Boissonnat and Laumond (1994, "Shortest path synthesis for Dubins non-holonomic robot") it is
//!   of the form CS (a turn at the full radius, then straight) or CC (two turns of opposite
//!   senses at the full radius); the module derives the length of every candidate of both forms
//!   in closed form and takes the least. Each candidate is a path the ship could sail, so the
//!   least of them is at least the true shortest; with both forms in the set it is the shortest.
//!
//! Numerics: a segment or arc that grazes a circle within [`GRAZE_TOLERANCE_RELATIVE`] of the
//! field's size is taken as clear and a point that close to a circle as outside. A lenient test
//! only adds paths, so the value can only fall, by far less than a millimetre: it stays a lower
//! bound.
//!
//! Cost: n circles give up to 4 n(n−1)/2 common tangents and 4n tangents from the two end
//! points, each tested against the n circles (an axis-aligned box rejects most tests at once):
//! O(n³) tests, about 10⁸ at n = 300 (some tenths of a second); Dijkstra on the O(n²) tangent
//! points is O(n² log n).
//!
//! A public module, not flattened into the crate root: the bounds judge any planner's paths
//! (`cgtc evaluate` uses them) and take no part in planning, so at the root `lower_bound` or
//! `dubins_to_point` would read as the planner's own steps. (The search uses
//! [`GoalDistances`] as its heuristic, by the same code.)

use std::f64::consts::PI;

use cgtc_mmg::frame::{deg_to_rad, heading_unit};
use cgtc_mmg::{MmgError, Ship, Simulator, Vessel};
use nalgebra::{Point2, Vector2};

use crate::sight::Circle;
use crate::tangents::{angle, segment_clear, turn, unit, Graph};
use crate::world::World;

mod dubins;
mod goal;
mod land;
pub mod reach;

pub use crate::tangents::{shortest_path_among_circles, GRAZE_TOLERANCE_RELATIVE};
pub use crate::walls::{walling_group, WALL_CHECK_MAX_DISCS};
pub use dubins::dubins_to_point;
pub use goal::GoalDistances;
pub use land::{grown_shortest_path, sees, LandDistances, LAND_GRAPH_MAX_VERTICES};

/// The lower bound of a path's length from a start pose to a goal point.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct LowerBound {
    /// Shortest path among the clearance-grown obstacle circles (m).
    pub visibility_m: f64,
    /// Shortest curvature-bounded path in open water, final heading free (m).
    pub curvature_m: f64,
    /// The larger of the two (m).
    pub bound_m: f64,
}

/// The lower bound from `start` (heading `start_heading_deg`) to `goal` in `world` (the
/// obstacle discs grown by the world's clearance) for a ship whose tightest turning radius is
/// `turn_radius_m`. `None` when the start or the goal lies inside a grown disc, or the discs
/// (or the polygons) wall the goal off. Polygon keep-outs enter through
/// [`grown_shortest_path`] (the polygons grown by the clearance, with the discs) when they have
/// at most [`LAND_GRAPH_MAX_VERTICES`] convex vertices, else through [`LandDistances`] (the
/// polygons as they are, a weaker bound).
pub fn lower_bound(
    world: &World,
    start: &Point2<f64>,
    start_heading_deg: f64,
    goal: &Point2<f64>,
    turn_radius_m: f64,
) -> Option<LowerBound> {
    let circles: Vec<Circle> = world
        .discs()
        .iter()
        .map(|d| Circle {
            center: d.center,
            radius_m: d.radius_m + world.clearance_m(),
        })
        .collect();
    let mut visibility_m = shortest_path_among_circles(start, goal, &circles)?;
    if !world.land().is_empty() {
        // Round the polygons grown by the clearance with the discs; where they have too many
        // vertices for that, round the polygons as they are (a path keeping their clearance
        // keeps out of them too).
        let grown = grown_shortest_path(world.land(), world.clearance_m(), &circles, start, goal);
        match grown {
            Some(v) => visibility_m = visibility_m.max(v),
            None => {
                if let Some(g) = LandDistances::new(world.land(), goal) {
                    let v = g.lower_bound_m(start);
                    if !v.is_finite() {
                        return None;
                    }
                    visibility_m = visibility_m.max(v);
                }
            }
        }
    }
    let curvature_m = dubins_to_point(start, start_heading_deg, goal, turn_radius_m);
    Some(LowerBound {
        visibility_m,
        curvature_m,
        bound_m: visibility_m.max(curvature_m),
    })
}

/// The ship's tightest turning radius for the bound (m): half the smallest steady turning
/// diameter of the MMG turning-circle test at `rudder_deg` (its magnitude, at most the
/// steering gear's limit; a cell library's largest |δ|), to either side, with the propeller
/// rate held (the sea-trial convention) and with the speed governor cells are built with; the
/// smaller of the four, so the bound holds for either.
///
/// The assumption behind the bound: the track's curvature never exceeds the steady turn's; in
/// the transient of a turn the yaw rate builds up from zero, so the track is straighter, not
/// tighter. A measured path shorter than the bound would expose a violation.
pub fn full_rudder_turn_radius_of(vessel: &Vessel, rudder_deg: f64) -> Result<f64, MmgError> {
    let delta_deg = rudder_deg.abs().min(vessel.steering.limit_deg);
    let mut radius_m = f64::INFINITY;
    for governed in [false, true] {
        let ship = Ship::new(vessel.clone())?;
        let sim = if governed {
            Simulator::governed(ship)?
        } else {
            Simulator::constant_rate(ship)?
        };
        for side in [-1.0, 1.0] {
            let t = sim.turning_circle(side * delta_deg)?;
            radius_m = radius_m.min(0.5 * t.steady_turning_diameter_m);
        }
    }
    Ok(radius_m)
}

#[cfg(test)]
mod tests;
