//! What a search needs, prepared once per plan: the fan cells, the rules' classification of
//! every ship, the grown discs and their tangent graph, the heuristic and the bucket key.

use super::*;
use nalgebra::Point2;

/// What one search needs, prepared once per plan.
pub(super) struct Ctx<'a> {
    /// The start pose.
    pub(super) start: Pose,
    /// The destination and its arrival tolerance (m).
    pub(super) dest: Point2<f64>,
    pub(super) tol_m: f64,
    /// The largest heading change of a cell below the steering threshold (deg).
    pub(super) theta_free_deg: f64,
    /// The heuristic's weight of the first phase.
    pub(super) weight: f64,
    /// True when ships move (time enters the bucket key).
    pub(super) moving: bool,
    /// Bucket sizes: x–y (m), heading (deg), time (s).
    pub(super) xy_m: f64,
    pub(super) heading_bucket_deg: f64,
    pub(super) time_bucket_s: f64,
    pub(super) fan: Vec<FanCell>,
    /// The δ = 0 cell, for the straight runs of the completions.
    pub(super) zero: Cell,
    /// Library cells by |δ|, the arrival's order of preference.
    pub(super) arrival_order: Vec<ArrivalCell>,
    pub(super) rules: Rules,
    pub(super) penalty_m: f64,
    /// The rudder term's weight (`settings.rudder_weight`; 0 in the shortening search).
    pub(super) rudder_weight: f64,
    pub(super) thr_deg: f64,
    pub(super) r_m: f64,
    pub(super) speed_mps: f64,
    pub(super) buffer0_m: f64,
    pub(super) circles: Vec<Circle>,
    /// The shortest ways to the destination among the discs grown by the clearance and the
    /// least buffer, when there are few enough discs ([`GOAL_GRAPH_MAX_DISCS`]).
    pub(super) graph: Option<GoalDistances>,
    /// The shortest ways to the destination round the polygon keep-outs, when they have few
    /// enough vertices ([`cgtc_world::bounds::LAND_GRAPH_MAX_VERTICES`]).
    pub(super) land_graph: Option<cgtc_world::bounds::LandDistances>,
    /// The engine orders the search may use beside the service speed (empty without an
    /// engine-order library or with `settings.search.engine_orders` off).
    pub(super) orders: Vec<SlowOrder<'a>>,
    /// The weight of the delay below the service speed (`settings.search.delay_weight`).
    pub(super) delay_weight: f64,
    pub(super) planner: &'a PlanContext,
}

/// An engine order below the service speed as the search uses it: its index in the
/// engine-order library, its speed and library, and its fan prepared once per plan.
pub(super) struct SlowOrder<'a> {
    pub(super) index: u8,
    pub(super) speed_mps: f64,
    pub(super) library: &'a cgtc_cells::CellLibrary,
    pub(super) fan: Vec<FanCell>,
    /// Its cells by |δ|, the arrival's order of preference.
    pub(super) arrival_order: Vec<ArrivalCell>,
}

/// A library cell as the arrival tries it: its index and a circle holding every sample of its
/// track in the cell's frame (x to starboard, y ahead of the start; m), so that a cell whose
/// track cannot come within the tolerance of the destination is passed over unlaid.
#[derive(Debug, Clone, Copy)]
pub(super) struct ArrivalCell {
    pub(super) index: usize,
    pub(super) centre_x_m: f64,
    pub(super) centre_y_m: f64,
    pub(super) radius_m: f64,
}

impl ArrivalCell {
    fn of(index: usize, cell: &cgtc_cells::Cell) -> ArrivalCell {
        let (xs, ys) = (&cell.track.x_m, &cell.track.y_m);
        let span = |v: &[f64]| {
            v.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &a| {
                    (lo.min(a), hi.max(a))
                })
        };
        let ((x0, x1), (y0, y1)) = (span(xs), span(ys));
        let (cx, cy) = if xs.is_empty() {
            (0.0, 0.0)
        } else {
            (0.5 * (x0 + x1), 0.5 * (y0 + y1))
        };
        let radius_m = xs
            .iter()
            .zip(ys)
            .map(|(x, y)| (x - cx).hypot(y - cy))
            .fold(0.0, f64::max);
        ArrivalCell {
            index,
            centre_x_m: cx,
            centre_y_m: cy,
            radius_m,
        }
    }
}

impl<'a> SearchPlanner<'a> {
    /// The context of one plan; `None` when the library has no δ = 0 cell.
    pub(super) fn context(&self) -> Option<Ctx<'a>> {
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
                    lib.rudder_min_deg()
                } else {
                    lib.rudder_max_deg()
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
        let start = Pose::new(o.x_east_m, o.y_north_m, o.heading_deg).in_current(p.current_mps());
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
        let inside_at_start = (0..self.world.ships().len())
            .map(|j| {
                colregs::in_action_window(
                    &self.world,
                    j,
                    &start.point(),
                    start.heading_deg,
                    p.speed_mps(),
                    0.0,
                    &self.colregs,
                )
            })
            .collect();
        let margin =
            sc.settings.clearance_m + PLANNING_BUFFER_RATIO * r_m + TANGENT_MARGIN_RATIO * r_m;
        let Ok(zero) = lib.interpolate(0.0) else {
            return None;
        };
        let arrival_order = by_rudder_size(lib);
        // Heuristic: the straight distance less the tolerance, plus one turn penalty where the
        // destination cannot be reached without a steering action: the cells below the
        // steering threshold turn by at most `theta_free` each, one per R of the way.
        let moving = !self.world.ships().is_empty();
        let thr = sc.settings.steering_threshold_deg;
        let theta_free = [-thr, thr]
            .iter()
            .filter_map(|d| {
                lib.angles(d.clamp(lib.rudder_min_deg(), lib.rudder_max_deg()))
                    .ok()
            })
            .map(|(t, _)| t.abs())
            .fold(0.0f64, f64::max);
        let weight = self.settings.heuristic_weight.unwrap_or(if moving {
            DEFAULT_MOVING_WEIGHT
        } else {
            DEFAULT_STATIC_WEIGHT
        });
        let ctx = Ctx {
            start,
            dest: self.world.destination(),
            tol_m: self.world.arrival_tolerance_m(),
            theta_free_deg: theta_free,
            weight,
            moving,
            xy_m: self.settings.xy_bucket_ratio * r_m,
            heading_bucket_deg: self.settings.heading_bucket_deg,
            time_bucket_s: self.settings.time_bucket_s,
            fan,
            zero,
            arrival_order,
            rules: Rules {
                enabled: self.colregs.enabled,
                kinds,
                classes,
                inside_at_start,
                start: start.point(),
                destination: self.world.destination(),
                psi0_deg: start.heading_deg,
                // The speed the plan starts at: the judges read a change of speed against it.
                speed_mps: p
                    .speeds()
                    .map_or(p.speed_mps(), |l| l.orders()[p.start_order()].speed_mps),
                settings: self.colregs.clone(),
                r_m,
            },
            penalty_m: sc.settings.turn_penalty_ratio * r_m,
            rudder_weight: self.settings.rudder_weight,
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
            land_graph: None,
            orders: self.slow_orders(),
            delay_weight: self.settings.delay_weight,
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
        // As for the discs: the tolerance is subtracted only when no land reaches into it.
        let land = self.world.land();
        if self.settings.visibility_graph
            && !land.is_empty()
            && land.all_edges_near(&dest, &dest, tol, |e| {
                cgtc_world::segment_point_distance(&e.a, &e.b, &dest).0 >= tol
            })
            && land.inside(&dest).is_none()
        {
            ctx.land_graph = cgtc_world::bounds::LandDistances::new(land, &dest);
        }
        Some(ctx)
    }
}

/// The library's cell indices by |δ|: the arrival's order of preference.
fn by_rudder_size(lib: &cgtc_cells::CellLibrary) -> Vec<ArrivalCell> {
    let mut order: Vec<usize> = (0..lib.cells().len()).collect();
    order.sort_by(|&a, &b| {
        lib.cells()[a]
            .rudder_deg
            .abs()
            .total_cmp(&lib.cells()[b].rudder_deg.abs())
    });
    order
        .into_iter()
        .map(|k| ArrivalCell::of(k, &lib.cells()[k]))
        .collect()
}

impl<'a> SearchPlanner<'a> {
    /// The slower engine orders the search may use: with an engine-order library, engine
    /// orders switched on and some ship to give way to (in static water slowing down never
    /// shortens a way), each order whose speed through the water is more than twice the
    /// current's (as the service speed must be to plan at all), with the fan's heading changes
    /// turned into its own rudder angles through its own cells.
    fn slow_orders(&self) -> Vec<SlowOrder<'a>> {
        let p = self.planner;
        let Some(speeds) = p.speeds().filter(|_| self.settings.engine_orders) else {
            return Vec::new();
        };
        if self.world.ships().is_empty() && p.start_order() == 0 {
            return Vec::new();
        }
        let current = p.scenario().settings.current.speed_mps();
        let mut out = Vec::new();
        for (k, o) in speeds.orders().iter().enumerate().skip(1) {
            if o.speed_mps <= 2.0 * current && k != p.start_order() {
                continue;
            }
            let lib = &o.library;
            let (lo, hi) = lib.heading_range_deg();
            let table = lib.angle_table();
            let mut fan: Vec<FanCell> = Vec::new();
            for &d in &self.settings.fan_deg {
                let rudder = if d == 0.0 {
                    0.0
                } else if d <= lo {
                    lib.rudder_min_deg()
                } else if d >= hi {
                    lib.rudder_max_deg()
                } else {
                    table
                        .rudder_for_heading_change(d)
                        .unwrap_or_else(|| lib.fits().delta_of_theta.eval(d))
                        .clamp(lib.rudder_min_deg(), lib.rudder_max_deg())
                };
                if fan.iter().any(|f| (f.rudder_deg - rudder).abs() < 1e-9) {
                    continue;
                }
                if let Ok(c) = lib.interpolate(rudder) {
                    fan.push(FanCell::new(rudder, c));
                }
            }
            let arrival_order = by_rudder_size(lib);
            out.push(SlowOrder {
                index: k as u8,
                speed_mps: o.speed_mps,
                library: lib,
                fan,
                arrival_order,
            });
        }
        out
    }
}

impl Ctx<'_> {
    /// The order of index `order` among the slower ones.
    pub(super) fn slow(&self, order: u8) -> Option<&SlowOrder<'_>> {
        self.orders.iter().find(|o| o.index == order)
    }

    /// The steady speed of engine order `order` (m/s): the service speed for 0.
    pub(super) fn order_speed(&self, order: u8) -> f64 {
        self.slow(order).map_or(self.speed_mps, |o| o.speed_mps)
    }

    /// The delay cost of a piece of `len_m` sailed in `duration_s` below the service speed.
    pub(super) fn delay_cost(&self, len_m: f64, duration_s: f64) -> f64 {
        self.delay_weight * (self.speed_mps * duration_s - len_m).max(0.0)
    }

    /// The heuristic at `pose` (m), unweighted: the larger of the straight distance (plus one
    /// turn penalty where a turn is unavoidable) and the tangent graph's bound, less the
    /// arrival tolerance.
    pub(super) fn heuristic(&self, pose: &Pose) -> f64 {
        let (dest, tol, r_m) = (self.dest, self.tol_m, self.r_m);
        let q = pose.point();
        let dist = (dest - q).norm();
        if dist <= tol {
            return 0.0;
        }
        let rel = wrap_180_deg(rad_to_deg(bearing_rad(&q, &dest)) - pose.heading_deg).abs();
        let cells = (dist / r_m).ceil() + 1.0;
        let free = cells * self.theta_free_deg + rad_to_deg((tol / dist).min(1.0).asin());
        let turn = if rel > free { self.penalty_m } else { 0.0 };
        let around = self
            .graph
            .as_ref()
            .map_or(0.0, |g| g.lower_bound_m(&q) - tol);
        // Round the land; a point that sees no way (walled off, or inside) keeps the others.
        let ashore = self
            .land_graph
            .as_ref()
            .map_or(0.0, |g| g.lower_bound_m(&q) - tol);
        let ashore = if ashore.is_finite() { ashore } else { 0.0 };
        (dist - tol + turn).max(around).max(ashore)
    }

    /// The duplicate-detection bucket of a node.
    pub(super) fn key(&self, n: &Node) -> Key {
        self.key_of(&n.pose, n.t_s, n.acted, n.order)
    }

    /// The bucket of a state at `pose`, time `t_s`, with acted-bits `acted`, at engine order
    /// `order`.
    pub(super) fn key_of(&self, pose: &Pose, t_s: f64, acted: u8, order: u8) -> Key {
        let hd = cgtc_mmg::frame::wrap_360_deg(pose.heading_deg);
        (
            (pose.x_east_m / self.xy_m).floor() as i64,
            (pose.y_north_m / self.xy_m).floor() as i64,
            (hd / self.heading_bucket_deg).floor() as i64,
            if self.moving {
                (t_s / self.time_bucket_s).floor() as i64
            } else {
                0
            },
            acted,
            order,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_arrival_circle_holds_its_cells_track_and_is_no_larger_than_it_must_be() {
        // The embedded library: every sample of every cell within its circle (the arrival
        // passes a cell over on it), and the circle touched by some sample (the smallest about
        // the box's centre), in the order of |δ|.
        let lib = cgtc_cells::default_library().expect("library");
        let order = by_rudder_size(&lib);
        assert_eq!(order.len(), lib.cells().len());
        for w in order.windows(2) {
            let (a, b) = (&lib.cells()[w[0].index], &lib.cells()[w[1].index]);
            assert!(a.rudder_deg.abs() <= b.rudder_deg.abs());
        }
        for a in &order {
            let c = &lib.cells()[a.index];
            let far = c
                .track
                .x_m
                .iter()
                .zip(&c.track.y_m)
                .map(|(x, y)| (x - a.centre_x_m).hypot(y - a.centre_y_m))
                .fold(0.0, f64::max);
            assert!(far <= a.radius_m, "{far} > {}", a.radius_m);
            assert!(far >= a.radius_m - 1e-9, "{far} < {}", a.radius_m);
        }
    }
}
