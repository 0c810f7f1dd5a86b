//! The CGTC planner (the paper's Sections 4.3–4.5), step by step.
//!
//! Each step starts at the end pose of the last one. The heading is chosen in closed form:
//! toward the destination by solving eq. 8 for the central angle (the largest cell on that side
//! first when more than 90° is needed); along the tangent of an obstacle circle when the way to
//! the destination is blocked — the side closer to the destination bearing, kept while the same
//! obstacle stays in focus (continuous tracking), the extreme tangent over every blocking circle,
//! obstacles dropped once they no longer block; and for a moving ship on a conflicting course
//! (eqs. 12–13 fail, or its closest approach on the current courses would break the domains), a
//! virtual static disc at the crossing point M of minimal radius R_x (eqs. 14–20, solved
//! numerically), passed astern of the ship. Beyond the paper, and the default
//! ([`HeadingRule::LookAhead`]): around static obstacles the tangent candidates, and holding the
//! heading, are judged by a look-ahead of up to three straight legs that weighs distance against
//! turns (lines of sight from [`crate::sight`]). The heading becomes a rudder angle through the
//! relational functions; the cell of that rudder angle is laid at the pose by the on-line
//! generator and checked against every obstacle and ship before it is accepted.

use std::time::Instant;

use cgtc_cells::{AngleTable, CellLibrary, Pose, WorldCell};
use cgtc_fit::find_root;
use cgtc_mmg::frame::{bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg};
use cgtc_mmg::Vessel;
use nalgebra::{Point2, Vector2};

use crate::audit::audit;
use crate::error::PlanError;
use crate::plan::{Plan, Side, Status, Step, StepReason, Summary};
use crate::scenario::{HeadingRule, Relations, Scenario};
use crate::sight::{self, Circle};
use crate::world::{segment_point_distance, track_length_m, World};

/// Extra distance the planner keeps beyond the clearance and the ship domains in its own checks,
/// so that the difference between library cells and the continuous re-simulation cannot turn a
/// safe plan unsafe: the audit's stitching bound, 1 % of R plus 0.2 % of the distance sailed
/// ([`crate::audit::MAX_STITCH_ERROR_RATIO`], [`crate::audit::STITCH_DRIFT_RATIO`]).
pub const PLANNING_BUFFER_RATIO: f64 = crate::audit::MAX_STITCH_ERROR_RATIO;

/// How far outside every obstacle's clearance ring the start must lie for a plan to leave it
/// (m), for cells of radius `radius_m`: the buffer both planners keep along their first cell,
/// [`PLANNING_BUFFER_RATIO`] × R plus the drift allowance over three cell radii
/// ([`crate::audit::STITCH_DRIFT_RATIO`]). [`Planner::new`] refuses a start inside it, so that a
/// scenario it accepts is never stuck at its first step (9.6 m for R = 600 m).
pub fn start_margin_m(radius_m: f64) -> f64 {
    PLANNING_BUFFER_RATIO * radius_m + crate::audit::STITCH_DRIFT_RATIO * 3.0 * radius_m
}

/// Tangents are taken to the obstacle circle grown by the clearance, the buffer and this
/// fraction of R more than the per-cell safety check uses: a cell's track bulges toward the
/// obstacle while it turns onto the tangent, and aiming exactly at the check's circle makes the
/// check override the next cell and the rule correct it back (a needless steering pair).
pub const TANGENT_MARGIN_RATIO: f64 = 0.1;

/// The look-ahead's three-leg ways turn at most this many cells along the first run (a bound on
/// the work per step in crowded water; 20 R = 12 km with the default library).
pub const THREE_LEG_MAX_CELLS: usize = 20;

/// The look-ahead searches three-leg ways from at most this many of its candidates (those whose
/// cell ends nearest the destination), another bound on the work per step.
pub const THREE_LEG_CANDIDATES: usize = 6;

/// The last cell is cut at the destination when its track passes within this fraction of the
/// arrival tolerance (the rest is margin for the re-simulation).
pub const ARRIVAL_FRACTION: f64 = 0.9;

/// Which side tangents take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SidePolicy {
    /// The paper's rule: the side closer to the destination bearing, kept while in focus.
    Auto,
    /// Always pass static obstacles to port.
    Port,
    /// Always pass static obstacles to starboard.
    Starboard,
}

/// One planning alternative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// Tangent side policy.
    pub side: SidePolicy,
    /// Factor on the virtual discs' radii.
    pub virtual_scale: f64,
}

/// The alternatives tried in order until one plan passes its audit.
pub const ALTERNATIVES: [PlanOptions; 5] = [
    PlanOptions {
        side: SidePolicy::Auto,
        virtual_scale: 1.0,
    },
    PlanOptions {
        side: SidePolicy::Auto,
        virtual_scale: 1.25,
    },
    PlanOptions {
        side: SidePolicy::Port,
        virtual_scale: 1.0,
    },
    PlanOptions {
        side: SidePolicy::Starboard,
        virtual_scale: 1.0,
    },
    PlanOptions {
        side: SidePolicy::Auto,
        virtual_scale: 1.6,
    },
];

#[derive(Debug, Clone, Copy, PartialEq)]
enum Owner {
    Obstacle(usize),
    Ship(usize),
}

#[derive(Debug, Clone, Copy)]
struct Disc {
    center: Point2<f64>,
    radius_m: f64,
    owner: Owner,
    forced: Option<Side>,
    /// R_x for a virtual disc (the radius of the paper; `radius_m` is the equivalent radius of
    /// the heading eq. 17 gives).
    rx_m: f64,
}

/// A planner bound to one scenario and one library.
#[derive(Debug, Clone)]
pub struct Planner {
    scenario: Scenario,
    /// Shared, never copied: one library serves every plan of a batch or a thread pool.
    library: std::sync::Arc<CellLibrary>,
    vessel: Vessel,
    domain_m: f64,
    radius_m: f64,
    speed_mps: f64,
    buffer_m: f64,
    /// The library's δ → (θ, α), evaluated thousands of times per plan.
    angles: AngleTable,
    /// The scenario's world: the exact per-segment safety checks.
    world: World,
}

fn bearing_deg(from: &Point2<f64>, to: &Point2<f64>) -> f64 {
    rad_to_deg(bearing_rad(from, to))
}

fn dir(heading_deg: f64) -> Vector2<f64> {
    heading_unit(deg_to_rad(heading_deg))
}

/// The bearings (deg, relative to `direct_deg`) of the port and starboard tangents from `from` to
/// the circle (`center`, `radius_m`); ±90° about the centre's bearing when `from` is inside.
pub(crate) fn tangent_span(
    from: &Point2<f64>,
    center: &Point2<f64>,
    radius_m: f64,
    direct_deg: f64,
) -> (f64, f64) {
    let dist = (center - from).norm();
    let half = if dist <= radius_m {
        90.0
    } else {
        rad_to_deg((radius_m / dist).asin())
    };
    let b = wrap_180_deg(bearing_deg(from, center) - direct_deg);
    (b - half, b + half)
}

/// The closest approach of a track's polyline to `target`: (distance, segment index, fraction
/// along it). `None` for a track of fewer than two samples.
pub(crate) fn closest_approach_on_track(
    track: &[[f64; 5]],
    target: &Point2<f64>,
) -> Option<(f64, usize, f64)> {
    let mut best: Option<(f64, usize, f64)> = None;
    for (i, w) in track.windows(2).enumerate() {
        let a = Point2::new(w[0][1], w[0][2]);
        let b = Point2::new(w[1][1], w[1][2]);
        let (d, f) = segment_point_distance(&a, &b, target);
        if best.is_none_or(|(bd, _, _)| d < bd) {
            best = Some((d, i, f));
        }
    }
    best
}

/// `cell` cut at its closest approach to `target` (the final, partial cell of a plan), if that
/// approach is within `tol_m`: the track ends at the interpolated closest sample, the end pose
/// and duration with it.
pub(crate) fn cut_at_closest_approach(
    mut cell: WorldCell,
    target: &Point2<f64>,
    tol_m: f64,
) -> Option<WorldCell> {
    let (d, at, frac) = closest_approach_on_track(&cell.track, target)?;
    if d > tol_m {
        return None;
    }
    let (a, b) = (cell.track[at], cell.track[at + 1]);
    let mut cut = a;
    for k in 0..5 {
        cut[k] = a[k] + (b[k] - a[k]) * frac;
    }
    cell.track.truncate(at + 1);
    cell.track.push(cut);
    cell.duration_s = cut[0];
    cell.end = Pose {
        x_east_m: cut[1],
        y_north_m: cut[2],
        heading_deg: cut[3],
    };
    Some(cell)
}

/// The first root of a heading residual `g` (deg) on [lo, hi]: scanned in 36 pieces, a sign
/// change across the ±180° wrap (a jump) is not taken for a root, and a root must leave less
/// than 1° of residual.
fn heading_root(g: impl Fn(f64) -> f64, lo: f64, hi: f64) -> Option<f64> {
    const PIECES: usize = 36;
    let mut prev = (lo, g(lo));
    for i in 1..=PIECES {
        let x = lo + (hi - lo) * i as f64 / PIECES as f64;
        let gx = g(x);
        if prev.1.signum() != gx.signum() && (prev.1 - gx).abs() < 180.0 {
            if let Ok(root) = find_root(&g, prev.0, x, 1e-9) {
                if g(root).abs() < 1.0 {
                    return Some(root);
                }
            }
        }
        prev = (x, gx);
    }
    None
}

struct Focus {
    owner: Owner,
    side: Side,
}

impl Planner {
    /// Checks the scenario against the library and the vessel (the scenario's
    /// `own_ship.vessel`, a bundled name or a vessel file).
    pub fn new(
        scenario: Scenario,
        library: impl Into<std::sync::Arc<CellLibrary>>,
        origin: &str,
    ) -> Result<Planner, PlanError> {
        scenario.validate(origin)?;
        let vessel = Vessel::load(&scenario.own_ship.vessel)?;
        Planner::with_vessel(scenario, library, vessel, origin)
    }

    /// [`Planner::new`] with the vessel given (in memory, no file read); the library must be
    /// built for it. `own_ship.vessel` is then only the scenario's label.
    ///
    /// ```
    /// use cgtc_planner::{plan_search, Planner, Status};
    /// let scenario = cgtc_planner::bundled_scenario("situation-3")?;
    /// let vessel = cgtc_mmg::Vessel::bundled("paper-usv")?;
    /// let library = cgtc_cells::default_library()?;
    /// let planner = Planner::with_vessel(scenario, library, vessel, "situation 3")?;
    /// let plan = plan_search(&planner)?;
    /// assert_eq!(plan.status, Status::Reached);
    /// assert!(plan.audit.as_ref().is_some_and(|a| a.passed));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_vessel(
        scenario: Scenario,
        library: impl Into<std::sync::Arc<CellLibrary>>,
        vessel: Vessel,
        origin: &str,
    ) -> Result<Planner, PlanError> {
        let library: std::sync::Arc<CellLibrary> = library.into();
        scenario.validate(origin)?;
        library.check_vessel(&vessel)?;
        let radius_m = library.settings.radius_m;
        let speed_mps = library.speed_mps;
        let infeasible = |message: String| PlanError::Infeasible {
            origin: origin.to_string(),
            message,
        };
        if let Some(v) = scenario.own_ship.speed_mps {
            if (v - speed_mps).abs() > 1e-6 * speed_mps {
                return Err(PlanError::InvalidField {
                    origin: origin.to_string(),
                    field: "own_ship.speed_mps".into(),
                    value: v,
                    requirement: format!(
                        "the cell library is built for {speed_mps} m/s (the vessel's service speed): omit the field or build a library for this speed"
                    ),
                });
            }
        }
        // Every cell ends on its circle of radius R, so no plan has fewer cells than
        // (distance − tolerance) / R: a route longer than max_steps allows is refused here,
        // not searched until a budget runs out.
        let (o, d) = (&scenario.own_ship, &scenario.destination);
        let to_go_m = (d.x_east_m - o.x_east_m).hypot(d.y_north_m - o.y_north_m);
        let fewest = ((to_go_m - d.arrival_tolerance_m) / radius_m)
            .ceil()
            .max(1.0);
        if fewest > scenario.settings.max_steps as f64 {
            return Err(PlanError::InvalidField {
                origin: origin.to_string(),
                field: "settings.max_steps".into(),
                value: scenario.settings.max_steps as f64,
                requirement: format!(
                    "the destination is {to_go_m:.0} m away: at least {fewest:.0} cells of R = {radius_m} m are needed; raise settings.max_steps"
                ),
            });
        }
        let domain_m = scenario.own_ship.domain_radius_m.unwrap_or(radius_m);
        let o = &scenario.own_ship;
        // The planners' first cell keeps the clearance plus the planning buffer from every
        // obstacle, from its very first sample: a start that validation accepts but that lies
        // inside that margin could never leave (one check for both, `start_margin_m`).
        let margin = start_margin_m(radius_m);
        for (i, ob) in scenario.obstacles.iter().enumerate() {
            let d =
                ((o.x_east_m - ob.x_east_m).powi(2) + (o.y_north_m - ob.y_north_m).powi(2)).sqrt();
            let ring = ob.radius_m + scenario.settings.clearance_m;
            if d < ring + margin {
                let name = if ob.name.is_empty() {
                    format!("obstacles[{i}]")
                } else {
                    format!("obstacles[{i}] `{}`", ob.name)
                };
                return Err(infeasible(format!(
                    "the start lies {:.1} m outside the clearance ring of {name}; the planners need {margin:.1} m there (the planning buffer for the re-simulation's drift, {} % + {} % of R = {radius_m} m): move the start away or lower settings.clearance_m",
                    d - ring,
                    100.0 * PLANNING_BUFFER_RATIO,
                    100.0 * 3.0 * crate::audit::STITCH_DRIFT_RATIO
                )));
            }
        }
        for (j, sh) in scenario.ships.iter().enumerate() {
            let d =
                ((o.x_east_m - sh.x_east_m).powi(2) + (o.y_north_m - sh.y_north_m).powi(2)).sqrt();
            let need = domain_m + sh.domain_radius_m;
            if d < need {
                return Err(infeasible(format!(
                    "the own ship's domain ({domain_m} m) overlaps the domain of ships[{j}] ({} m) at the start: distance {d:.1} m < {need} m",
                    sh.domain_radius_m
                )));
            }
        }
        Ok(Planner {
            world: World::new(&scenario, domain_m, radius_m),
            buffer_m: PLANNING_BUFFER_RATIO * radius_m,
            angles: library.angle_table(),
            scenario,
            library,
            vessel,
            domain_m,
            radius_m,
            speed_mps,
        })
    }

    /// The scenario's world (obstacle index, ships, exact safety checks).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The cell library.
    pub fn library(&self) -> &CellLibrary {
        &self.library
    }

    /// The cells' circle radius R (m).
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// The own ship's speed (m/s), the library's.
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The own ship's domain radius (m).
    pub fn domain_m(&self) -> f64 {
        self.domain_m
    }

    fn destination(&self) -> Point2<f64> {
        Point2::new(
            self.scenario.destination.x_east_m,
            self.scenario.destination.y_north_m,
        )
    }

    fn ship_at(&self, j: usize, t_s: f64) -> (Point2<f64>, Vector2<f64>) {
        let sh = &self.scenario.ships[j];
        let v = dir(sh.course_deg) * sh.speed_mps;
        (Point2::new(sh.x_east_m, sh.y_north_m) + v * t_s, v)
    }

    /// Plans with the alternatives in turn; returns the first plan whose audit passes, or the
    /// first attempt's failure. `plan_time_us` is the whole time, `audit_time_us` its audits.
    pub fn plan(&self) -> Result<Plan, PlanError> {
        let (plan, audit_us) = crate::audit::measure_audits(|| self.plan_unmeasured());
        plan.map(|mut p| {
            p.audit_time_us = audit_us;
            p
        })
    }

    fn plan_unmeasured(&self) -> Result<Plan, PlanError> {
        let started = Instant::now();
        let mut attempts = Vec::new();
        let mut first: Option<Plan> = None;
        for opts in ALTERNATIVES {
            let mut plan = self.attempt_within(opts, started);
            let label = format!(
                "side {:?}, virtual disc × {}",
                opts.side, opts.virtual_scale
            );
            if !plan.steps.is_empty() {
                let report = audit(
                    &self.scenario,
                    &self.vessel,
                    &plan,
                    self.domain_m,
                    self.radius_m,
                )?;
                if plan.status == Status::Reached && !report.passed {
                    plan.status = Status::Failed;
                    plan.reason = format!("the audit failed: {}", report.failures.join("; "));
                }
                plan.audit = Some(report);
            }
            attempts.push(format!("{label}: {:?} ({})", plan.status, plan.reason));
            if plan.status == Status::Reached {
                plan.attempts = attempts;
                plan.plan_time_us = started.elapsed().as_micros();
                return Ok(plan);
            }
            // A plan that could not even start is the same for every alternative.
            let stop = plan.steps.is_empty();
            first.get_or_insert(plan);
            if stop {
                break;
            }
        }
        let mut plan = first.unwrap_or_else(|| {
            self.finish_plan(
                Vec::new(),
                Status::Failed,
                "no alternative was tried".into(),
            )
        });
        plan.attempts = attempts;
        plan.plan_time_us = started.elapsed().as_micros();
        Ok(plan)
    }

    /// A plan of these steps (summary filled in, no audit yet).
    pub(crate) fn finish_plan(&self, steps: Vec<Step>, status: Status, reason: String) -> Plan {
        Plan {
            scenario: self.scenario.name.clone(),
            vessel: self.vessel.name.clone(),
            status,
            reason,
            summary: self.summary(&steps),
            steps,
            audit: None,
            plan_time_us: 0,
            audit_time_us: 0,
            attempts: Vec::new(),
            checking_helm_gain_s: self.library.settings.checking_helm_gain_s,
            encounters: Vec::new(),
            search: None,
        }
    }

    /// The own vessel.
    pub fn vessel(&self) -> &Vessel {
        &self.vessel
    }

    /// The planning buffer for a whole route to the destination (fixed part plus drift over
    /// 1.5 times the straight distance).
    pub(crate) fn planning_buffer_m(&self) -> f64 {
        let o = &self.scenario.own_ship;
        let d = ((self.scenario.destination.x_east_m - o.x_east_m).powi(2)
            + (self.scenario.destination.y_north_m - o.y_north_m).powi(2))
        .sqrt();
        self.buffer_m + crate::audit::STITCH_DRIFT_RATIO * 1.5 * d
    }

    /// One planning run with fixed options (no audit).
    pub fn attempt(&self, opts: PlanOptions) -> Plan {
        self.attempt_within(opts, Instant::now())
    }

    /// [`Planner::attempt`] within `settings.max_plan_time_ms` counted from `started`.
    fn attempt_within(&self, opts: PlanOptions, started: Instant) -> Plan {
        let budget_ms = u128::from(self.scenario.settings.max_plan_time_ms);
        let o = &self.scenario.own_ship;
        let mut pose = Pose {
            x_east_m: o.x_east_m,
            y_north_m: o.y_north_m,
            heading_deg: o.heading_deg,
        };
        let mut t = 0.0;
        let mut steps: Vec<Step> = Vec::new();
        let mut focus: Option<Focus> = None;
        let mut virtuals: Vec<Option<Disc>> = vec![None; self.scenario.ships.len()];
        let mut sailed = 0.0;
        let dest = self.destination();
        let tol = self.scenario.destination.arrival_tolerance_m;
        let finish = |steps: Vec<Step>, status: Status, reason: String| {
            self.finish_plan(steps, status, reason)
        };
        for _ in 0..self.scenario.settings.max_steps {
            if started.elapsed().as_millis() > budget_ms {
                return finish(
                    steps,
                    Status::Failed,
                    format!(
                        "budget exceeded: no plan within the time budget of {budget_ms} ms (settings.max_plan_time_ms)"
                    ),
                );
            }
            let here = pose.point();
            if (dest - here).norm() <= ARRIVAL_FRACTION * tol {
                return finish(steps, Status::Reached, "at the destination".into());
            }
            let buffer =
                self.buffer_m + crate::audit::STITCH_DRIFT_RATIO * (sailed + 2.0 * self.radius_m);
            if let Some(step) = self.try_arrival(&pose, t, buffer) {
                steps.push(step);
                return finish(steps, Status::Reached, "arrived".into());
            }
            let (rudder, reason) = self.decide(&pose, t, opts, &mut focus, &mut virtuals, buffer);
            let Some((cell, reason)) = self.choose_safe(&pose, t, rudder, reason, buffer) else {
                return finish(
                    steps,
                    Status::Failed,
                    format!(
                        "no safe cell from ({:.0}, {:.0}) heading {:.1}° at t = {t:.0} s: every rudder angle enters an obstacle or a ship domain",
                        pose.x_east_m, pose.y_north_m, pose.heading_deg
                    ),
                );
            };
            let step = self.step_from(&cell, t, reason, false);
            sailed += track_length_m(&step.track);
            pose = cell.end;
            t = step.end_t_s;
            steps.push(step);
        }
        finish(
            steps,
            Status::Failed,
            format!(
                "not at the destination after the step limit of {} cells",
                self.scenario.settings.max_steps
            ),
        )
    }

    pub(crate) fn step_from(
        &self,
        cell: &WorldCell,
        t0: f64,
        reason: StepReason,
        partial: bool,
    ) -> Step {
        Step {
            rudder_deg: cell.rudder_deg,
            heading_change_deg: cell.end.heading_deg - cell.start.heading_deg,
            central_angle_deg: cell.central_angle_deg,
            start: cell.start,
            end: cell.end,
            start_t_s: t0,
            command_t_s: t0,
            end_t_s: t0 + cell.duration_s,
            release_t_s: t0 + cell.release_s,
            partial,
            reason,
            track: cell
                .track
                .iter()
                .map(|p| [t0 + p[0], p[1], p[2], p[3], p[4]])
                .collect(),
        }
    }

    /// Rudder angle for a relative heading change, through δ(θ); beyond the library's range the
    /// largest cell on that side.
    pub(crate) fn rudder_for_heading(&self, rel_deg: f64) -> (f64, Option<Side>) {
        let lib = &self.library;
        let (lo, hi) = lib.heading_range_deg();
        if rel_deg >= hi {
            (lib.rudder_max_deg, Some(Side::Starboard))
        } else if rel_deg <= lo {
            (lib.rudder_min_deg, Some(Side::Port))
        } else {
            let d = match self.scenario.settings.relations {
                Relations::Fitted => lib.fits.delta_of_theta.eval(rel_deg),
                Relations::Cells => match self.angles.rudder_for_heading_change(rel_deg) {
                    Some(d) => d,
                    None => find_root(
                        |d| self.angles.angles(d).map_or(f64::NAN, |(t, _)| t - rel_deg),
                        lib.rudder_min_deg,
                        lib.rudder_max_deg,
                        1e-9,
                    )
                    .unwrap_or_else(|_| lib.fits.delta_of_theta.eval(rel_deg)),
                },
            };
            (d.clamp(lib.rudder_min_deg, lib.rudder_max_deg), None)
        }
    }

    /// Eq. 8 solved on the cells themselves: the rudder angle δ whose cell ends at T(α(δ))
    /// looking at the destination with its end heading θ(δ); returns (δ, θ).
    fn goal_rudder_exact(&self, pose: &Pose) -> Option<(f64, f64)> {
        let lib = &self.library;
        let dest = self.destination();
        let r = self.radius_m;
        let g = |d: f64| {
            let Some((theta, a)) = self.angles.angles(d) else {
                return f64::NAN;
            };
            let t = pose.to_world(r * deg_to_rad(a).sin(), r * deg_to_rad(a).cos());
            theta - wrap_180_deg(bearing_deg(&t, &dest) - pose.heading_deg)
        };
        let root = heading_root(g, lib.rudder_min_deg, lib.rudder_max_deg)?;
        Some((root, self.angles.angles(root).map_or(f64::NAN, |x| x.0)))
    }

    /// Eq. 8: the central angle α whose end point T(α) looks at the destination with the heading
    /// θ(α) the cell arrives with. `None` when no α in the library's range does.
    fn goal_alpha(&self, pose: &Pose) -> Option<f64> {
        let lib = &self.library;
        let f = &lib.fits.theta_of_alpha;
        let (a_lo, a_hi) = f.fit.domain;
        let dest = self.destination();
        let r = self.radius_m;
        let g = |a: f64| {
            let t = pose.to_world(r * deg_to_rad(a).sin(), r * deg_to_rad(a).cos());
            let want = wrap_180_deg(bearing_deg(&t, &dest) - pose.heading_deg);
            f.eval(a) - want
        };
        heading_root(g, a_lo, a_hi)
    }

    /// The free-water choice: (rudder, reason, heading the ship will have, world deg).
    pub(crate) fn goal_choice(&self, pose: &Pose) -> (f64, StepReason, f64) {
        let lib = &self.library;
        if self.scenario.settings.relations == Relations::Cells {
            if let Some((d, theta)) = self.goal_rudder_exact(pose) {
                return (d, StepReason::Goal, pose.heading_deg + theta);
            }
        } else if let Some(alpha) = self.goal_alpha(pose) {
            let d = lib
                .fits
                .delta_of_alpha
                .eval(alpha)
                .clamp(lib.rudder_min_deg, lib.rudder_max_deg);
            let theta = lib.fits.theta_of_alpha.eval(alpha);
            return (d, StepReason::Goal, pose.heading_deg + theta);
        }
        // The destination needs more than a cell's 90°: the largest cell on its side first.
        let rel = wrap_180_deg(bearing_deg(&pose.point(), &self.destination()) - pose.heading_deg);
        let (d, side) = if rel >= 0.0 {
            (lib.rudder_max_deg, Side::Starboard)
        } else {
            (lib.rudder_min_deg, Side::Port)
        };
        let theta = if rel >= 0.0 {
            lib.heading_range_deg().1
        } else {
            lib.heading_range_deg().0
        };
        (d, StepReason::MaxTurn { side }, pose.heading_deg + theta)
    }

    /// True when ship `j` is behind the closest point of approach and the distance is opening.
    fn past_and_opening(&self, j: usize, pose: &Pose, t: f64) -> bool {
        let (o, vo) = self.ship_at(j, t);
        let w = vo - dir(pose.heading_deg) * self.speed_mps;
        (o - pose.point()).dot(&w) >= 0.0
    }

    /// Eqs. 12–20 for ship `j`: `None` when the own ship may keep the heading `heading_deg`.
    fn virtual_disc(
        &self,
        j: usize,
        pose: &Pose,
        t: f64,
        heading_deg: f64,
        scale: f64,
    ) -> Option<Disc> {
        let sh = &self.scenario.ships[j];
        let c = pose.point();
        let u = dir(heading_deg);
        let vs = self.speed_mps;
        let (o, vo) = self.ship_at(j, t);
        let v_o = sh.speed_mps;
        let p = o - c;
        let w = vo - u * vs;
        if p.dot(&w) >= 0.0 {
            return None; // past and opening
        }
        let rsum = self.domain_m + sh.domain_radius_m;
        let tcpa = -p.dot(&w) / w.norm_squared().max(1e-12);
        let dcpa = (p + w * tcpa).norm();
        // Crossing point M of the own heading line and the ship's course line, both ahead.
        let m = {
            let oh = if v_o > 0.0 {
                vo / v_o
            } else {
                Vector2::zeros()
            };
            let det = -u.x * oh.y + oh.x * u.y;
            let crossing = if det.abs() > 1e-9 {
                let s = (-(p.x) * oh.y + oh.x * p.y) / det;
                let q = (u.x * p.y - u.y * p.x) / det;
                (s > 0.0 && q > 0.0).then(|| c + u * s)
            } else {
                None
            };
            match crossing {
                Some(m) => m,
                // Parallel or diverging lines: the own position at the closest approach.
                None if dcpa < rsum => c + u * (vs * tcpa),
                None => return None,
            }
        };
        let l_cm = (m - c).norm();
        let l_om = (m - o).norm();
        let keep12 = v_o <= (l_om - rsum) / l_cm * vs;
        let keep13 = l_cm > rsum && v_o >= l_om / (l_cm - rsum) * vs;
        if (keep12 || keep13) && dcpa >= rsum {
            return None;
        }
        // Pass astern: turn toward the side the ship comes from.
        let stbd = Vector2::new(u.y, -u.x);
        let across = vo.dot(&stbd);
        let side = if across > 1e-9 {
            Side::Port
        } else {
            Side::Starboard
        };
        let r = self.domain_m;
        let beta_cm = bearing_deg(&c, &m);
        let heading_for = |rx: f64| -> (f64, f64) {
            let ls = (l_cm * l_cm - rx * rx + r * r).max(0.0).sqrt();
            let ang =
                rad_to_deg((rx / l_cm).clamp(-1.0, 1.0).asin() + (r / ls).clamp(-1.0, 1.0).asin());
            (ls, ang)
        };
        let h = |rx: f64| -> f64 {
            let (ls, ang) = heading_for(rx);
            let cx = c + dir(beta_cm + side.sign() * ang) * ls;
            let ox = o + vo * (ls / vs);
            (ox - cx).norm() - rsum
        };
        let top = 0.999 * l_cm;
        const SCAN: usize = 400;
        let mut rx = top;
        let mut prev = (0.0, h(0.0));
        if prev.1 >= 0.0 {
            rx = 0.0;
        } else {
            for i in 1..=SCAN {
                let x = top * i as f64 / SCAN as f64;
                let hx = h(x);
                if hx >= 0.0 {
                    rx = find_root(h, prev.0, x, 1e-6).unwrap_or(x);
                    break;
                }
                prev = (x, hx);
            }
        }
        let rx = (rx * scale).min(top);
        let (_, ang) = heading_for(rx);
        Some(Disc {
            center: m,
            radius_m: l_cm * deg_to_rad(ang.min(89.9)).sin(),
            owner: Owner::Ship(j),
            forced: Some(side),
            rx_m: rx,
        })
    }

    /// The heading rule of one step.
    fn decide(
        &self,
        pose: &Pose,
        t: f64,
        opts: PlanOptions,
        focus: &mut Option<Focus>,
        virtuals: &mut [Option<Disc>],
        buffer: f64,
    ) -> (f64, StepReason) {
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
            return (goal_rudder, goal_reason);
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
        let heading = direct + rel_to_dest;
        let static_only = discs.iter().all(|d| matches!(d.owner, Owner::Obstacle(_)));
        if self.scenario.settings.heading_rule == HeadingRule::LookAhead
            && opts.side == SidePolicy::Auto
            && static_only
        {
            if let Some((rudder, reason)) = self.look_ahead(pose, t, &discs, &blocking, buffer) {
                // Focus on the same obstacle, on the side the chosen heading passes it, so that
                // a later fall-back to the tangent rule keeps that side.
                if let (Some(d), StepReason::LookAhead { heading_deg, .. }) =
                    (discs.iter().find(|d| d.owner == owner), &reason)
                {
                    let side = if wrap_180_deg(heading_deg - bearing_deg(&c, &d.center)) >= 0.0 {
                        Side::Starboard
                    } else {
                        Side::Port
                    };
                    *focus = Some(Focus { owner, side });
                }
                return (rudder, reason);
            }
        }
        let (rudder, limited) = self.rudder_for_heading(wrap_180_deg(heading - pose.heading_deg));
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
    fn look_ahead(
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
            let rudder = self.rudder_for_heading(rel).0;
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

    /// True when the cell (laid from time `t0`) keeps out of every obstacle by the clearance
    /// plus the buffer, and out of every ship domain by the buffer: exactly, per segment of its
    /// track (closest approach in time to each ship, segment to circle for each obstacle, with
    /// the chord allowance), through the same [`World`] checks as the search and the audit.
    pub(crate) fn safe(&self, track: &[[f64; 5]], t0: f64, buffer: f64) -> bool {
        self.world.track_is_clear(track, t0, buffer)
    }

    /// True when, from the end of `cell`, at least one escape cell (the largest turn to each
    /// side, or straight on) is safe too: a one-step look-ahead that keeps the planner out of
    /// corners where every next cell would break a clearance or a domain.
    fn has_escape(&self, cell: &WorldCell, t0: f64, buffer: f64) -> bool {
        let lib = &self.library;
        let t1 = t0 + cell.duration_s;
        [0.0, lib.rudder_max_deg, lib.rudder_min_deg]
            .iter()
            .any(|d| {
                lib.generate(&cell.end, *d)
                    .is_ok_and(|c| self.safe(&c.track, t1, buffer))
            })
    }

    /// The wanted cell if it is safe and leaves an escape; else the nearest rudder angle that
    /// is; else the nearest that is at least safe itself.
    fn choose_safe(
        &self,
        pose: &Pose,
        t0: f64,
        rudder: f64,
        reason: StepReason,
        buffer: f64,
    ) -> Option<(WorldCell, StepReason)> {
        let lib = &self.library;
        let step = lib.settings.rudder_step_deg;
        let span = lib.rudder_max_deg - lib.rudder_min_deg;
        let n = (span / step).ceil() as usize + 1;
        let mut candidates = vec![rudder];
        for k in 1..=n {
            for sign in [1.0, -1.0] {
                let d = rudder + sign * step * k as f64;
                if d >= lib.rudder_min_deg - 1e-9 && d <= lib.rudder_max_deg + 1e-9 {
                    candidates.push(d.clamp(lib.rudder_min_deg, lib.rudder_max_deg));
                }
            }
        }
        let mut fallback: Option<WorldCell> = None;
        for (i, d) in candidates.iter().enumerate() {
            let Ok(c) = lib.generate(pose, *d) else {
                continue;
            };
            if !self.safe(&c.track, t0, buffer) {
                continue;
            }
            if self.has_escape(&c, t0, buffer) {
                let reason = if i == 0 {
                    reason
                } else {
                    StepReason::SafetyOverride {
                        wanted: Box::new(reason),
                    }
                };
                return Some((c, reason));
            }
            fallback.get_or_insert(c);
        }
        fallback.map(|c| {
            let same = (c.rudder_deg - rudder).abs() < 1e-12;
            let reason = if same {
                reason
            } else {
                StepReason::SafetyOverride {
                    wanted: Box::new(reason),
                }
            };
            (c, reason)
        })
    }

    /// A final partial cell whose track passes the destination, if one exists from this pose:
    /// among the cells that pass within the arrival tolerance (× [`ARRIVAL_FRACTION`]) the one
    /// with the smallest rudder angle, cut at its closest approach.
    fn try_arrival(&self, pose: &Pose, t0: f64, buffer: f64) -> Option<Step> {
        let dest = self.destination();
        let tol = ARRIVAL_FRACTION * self.scenario.destination.arrival_tolerance_m;
        if (dest - pose.point()).norm() > self.radius_m + tol {
            return None;
        }
        let lib = &self.library;
        let mut best: Option<(f64, WorldCell)> = None;
        for cell in &lib.cells {
            let Ok(w) = lib.generate(pose, cell.rudder_deg) else {
                continue;
            };
            let Some(dmin) = closest_approach_on_track(&w.track, &dest).map(|c| c.0) else {
                continue;
            };
            if dmin > tol {
                continue;
            }
            let better = match &best {
                None => true,
                Some((bd, ..)) => cell.rudder_deg.abs() < bd.abs(),
            };
            if better {
                best = Some((cell.rudder_deg, w));
            }
        }
        let (_, w) = best?;
        let w = cut_at_closest_approach(w, &dest, tol)?;
        if !self.safe(&w.track, t0, buffer) {
            return None;
        }
        Some(self.step_from(&w, t0, StepReason::Arrival, true))
    }

    /// Plan-wide figures of a list of steps.
    pub fn summary(&self, steps: &[Step]) -> Summary {
        let thr = self.scenario.settings.steering_threshold_deg;
        let mut distance = 0.0;
        let mut clear = vec![f64::INFINITY; self.scenario.obstacles.len()];
        let mut dist = vec![f64::INFINITY; self.scenario.ships.len()];
        for s in steps {
            distance += track_length_m(&s.track);
            for p in &s.track {
                let here = Point2::new(p[1], p[2]);
                for (k, ob) in self.scenario.obstacles.iter().enumerate() {
                    clear[k] = clear[k]
                        .min((here - Point2::new(ob.x_east_m, ob.y_north_m)).norm() - ob.radius_m);
                }
                for (j, d) in dist.iter_mut().enumerate() {
                    *d = d.min((here - self.ship_at(j, p[0]).0).norm());
                }
            }
        }
        let end = steps.last().map_or(
            Point2::new(
                self.scenario.own_ship.x_east_m,
                self.scenario.own_ship.y_north_m,
            ),
            |s| s.end.point(),
        );
        Summary {
            distance_m: distance,
            time_s: steps.last().map_or(0.0, |s| s.end_t_s),
            steering_count: steps.iter().filter(|s| s.rudder_deg.abs() >= thr).count(),
            // `+ 0.0` turns the empty sum's −0 into 0.
            steering_cost_deg: steps.iter().map(|s| s.rudder_deg.abs()).sum::<f64>() + 0.0,
            total_heading_change_deg: steps
                .iter()
                .map(|s| s.heading_change_deg.abs())
                .sum::<f64>()
                + 0.0,
            min_clearance_per_obstacle_m: clear,
            min_distance_per_ship_m: dist,
            final_distance_m: (self.destination() - end).norm(),
        }
    }
}
