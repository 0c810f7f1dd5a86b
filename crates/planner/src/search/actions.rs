//! The focused actions tried at an expansion, and the analytic completion to the destination
//! (the eq. 8 cell, the straight run, the arrival).

use cgtc_cells::{Pose, TrackPoint};
use cgtc_mmg::frame::{bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg};
use nalgebra::{Point2, Vector2};

use super::context::ArrivalCell;
use super::*;
use crate::context::{cut_at_closest_approach, tangent_span, ARRIVAL_FRACTION};
use crate::plan::{Side, Step, StepReason};
use cgtc_world::sight::{self, Circle};
use cgtc_world::track_length_m;

/// The band round the way to the destination in which vertices of the land are aimed past, in
/// cell radii R.
const LAND_BAND_RATIO: f64 = 5.0;

impl<'a> SearchPlanner<'a> {
    /// The rudders of the focused cells tried from `node` (the fan is tried apart), each within
    /// the library's range, deduplicated by rudder against each other and the fan.
    pub(super) fn actions(
        &self,
        ctx: &Ctx<'_>,
        node: &Node,
        goal: &(f64, StepReason, f64),
    ) -> Vec<(f64, StepReason)> {
        let lib = ctx.planner.library();
        let (lo, hi) = lib.heading_range_deg();
        let mut out: Vec<(f64, StepReason)> = Vec::new();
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
        // Past the land between here and the destination.
        self.land_actions(ctx, node, &mut focused);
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
        let current = Vector2::from(ctx.planner.current_mps());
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
                // Through the water: the ship's velocity less the current (the own ship's
                // ground velocity is its velocity through the water plus the current).
                let vt = s.velocity - current;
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
                            ctx.planner.rudder_for_heading_at(&node.pose, rel).0,
                            StepReason::SearchClearShip { ship: j, side },
                        ));
                    }
                }
            }
        }
        for (rudder, reason) in focused {
            if !rudder.is_finite()
                || ctx.fan.iter().any(|f| (f.rudder_deg - rudder).abs() < 0.05)
                || out.iter().any(|(r, _)| (r - rudder).abs() < 0.05)
            {
                continue;
            }
            if lib.angles(rudder).is_ok() {
                out.push((rudder, reason));
            }
        }
        out
    }

    /// The aims past polygon keep-outs that block the straight line from `node` to the
    /// destination (within the clearance and the search's buffer): for each blocking polygon
    /// (the nearest [`FOCUSED_BLOCKING_CIRCLES`]), its vertices near the line seen at the
    /// extreme bearings on each side, and the two ends of the first edge the line meets, each
    /// aimed past at the clearance (the tangent of a circle of the clearance and the buffer round
    /// the vertex), turned onto once more from the end of the first cell as a circle's tangent is.
    fn land_actions(&self, ctx: &Ctx<'_>, node: &Node, focused: &mut Vec<(f64, StepReason)>) {
        let land = self.world.land();
        if land.is_empty() {
            return;
        }
        let here = node.pose.point();
        let dest = self.world.destination();
        let keep = self.world.clearance_m() + self.buffer(ctx, node.sailed_m + ctx.r_m);
        let lo = Point2::new(here.x.min(dest.x), here.y.min(dest.y));
        let hi = Point2::new(here.x.max(dest.x), here.y.max(dest.y));
        // The edges the line comes within `keep` of: the nearest along it per polygon.
        let mut blocking: Vec<(f64, usize, usize)> = Vec::new(); // (along, polygon, edge)
        land.all_edge_ids_near(&lo, &hi, keep, |k| {
            let e = &land.edges()[k];
            if cgtc_world::land::segment_segment_distance(&here, &dest, &e.a, &e.b) < keep {
                let along = (cgtc_world::segment_point_distance(&here, &dest, &e.a).1)
                    .min(cgtc_world::segment_point_distance(&here, &dest, &e.b).1);
                blocking.push((along, e.polygon, k));
            }
            true
        });
        if blocking.is_empty() {
            return;
        }
        blocking.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
        let mut polygons: Vec<usize> = Vec::new();
        for &(_, k, _) in &blocking {
            if !polygons.contains(&k) {
                polygons.push(k);
            }
        }
        polygons.truncate(FOCUSED_BLOCKING_CIRCLES);
        // The vertices near the way: those of edges within a band round the line as wide as
        // the way is long, at most LAND_BAND_RATIO cell radii (a coastline's far vertices are
        // not the way past its near part, and a band of the whole way would scan a long coast
        // at every expansion).
        let band = (dest - here)
            .norm()
            .clamp(ctx.r_m, LAND_BAND_RATIO * ctx.r_m);
        let ring_index = |k: usize, edge: usize| -> usize {
            // Edges are laid polygon by polygon, ring by ring, one per vertex: the vertex's
            // index within its polygon is the edge's offset from the polygon's first edge.
            let first = land.edges().partition_point(|e| e.polygon < k);
            edge - first
        };
        let radius = keep + 0.1 * ctx.r_m;
        let u = (dest - here) / (dest - here).norm().max(1e-9);
        for &k in &polygons {
            let mut port: Option<(f64, usize)> = None;
            let mut stbd: Option<(f64, usize)> = None;
            land.all_edge_ids_near(&lo, &hi, band, |id| {
                let e = &land.edges()[id];
                if e.polygon != k {
                    return true;
                }
                // The vertex's bearing from the way, as a pseudo-angle (monotone in the angle,
                // no trigonometry: a long coast has many vertices), within 150° of the way.
                let v = e.a - here;
                let (c, d) = (u.x * v.y - u.y * v.x, u.dot(&v));
                if d > -0.866 * v.norm() && v.norm() > 0.0 {
                    let t = c / (c.abs() + d.abs());
                    // Clockwise from the way (starboard) positive, as bearings are.
                    let rel = -if d >= 0.0 { t } else { c.signum() * 2.0 - t };
                    if port.is_none_or(|p| rel < p.0) {
                        port = Some((rel, id));
                    }
                    if stbd.is_none_or(|s| rel > s.0) {
                        stbd = Some((rel, id));
                    }
                }
                true
            });
            let first_edge = blocking.iter().find(|b| b.1 == k).map(|b| b.2);
            let mut aims: Vec<(usize, Side)> = Vec::new();
            if let Some((_, id)) = port {
                aims.push((id, Side::Port));
            }
            if let Some((_, id)) = stbd {
                aims.push((id, Side::Starboard));
            }
            if let Some(id) = first_edge {
                // Both ends of the first edge met, each on both sides.
                let next = land
                    .edges()
                    .get(id + 1)
                    .filter(|n| n.polygon == k && n.a == land.edges()[id].b)
                    .map(|_| id + 1);
                for v in std::iter::once(id).chain(next) {
                    aims.push((v, Side::Port));
                    aims.push((v, Side::Starboard));
                }
            }
            for (id, side) in aims {
                let vertex = land.edges()[id].a;
                focused.push(self.vertex_action(
                    ctx,
                    node,
                    &vertex,
                    radius,
                    side,
                    StepReason::PastVertex {
                        polygon: k,
                        vertex: ring_index(k, id),
                        side,
                    },
                ));
            }
        }
    }

    /// The rudder that turns past `vertex` at `radius_m` on `side` (the tangent of that circle
    /// round it), taken once more from the end of the first cell.
    fn vertex_action(
        &self,
        ctx: &Ctx<'_>,
        node: &Node,
        vertex: &Point2<f64>,
        radius_m: f64,
        side: Side,
        reason: StepReason,
    ) -> (f64, StepReason) {
        let p = ctx.planner;
        let aim = |from: &Point2<f64>| -> Option<f64> {
            if (vertex - from).norm() <= radius_m {
                return None;
            }
            let direct = rad_to_deg(bearing_rad(from, vertex));
            let (l, r) = tangent_span(from, vertex, radius_m, direct);
            Some(p.heading_making_good(direct + if side == Side::Port { l } else { r }))
        };
        let Some(h) = aim(&node.pose.point()) else {
            return (f64::NAN, reason);
        };
        let (mut rudder, _) =
            p.rudder_for_heading_at(&node.pose, wrap_180_deg(h - node.pose.heading_deg));
        if let Ok(c) = p.library().generate(&node.pose, rudder) {
            if let Some(h2) = aim(&c.end.point()) {
                rudder = p
                    .rudder_for_heading_at(&node.pose, wrap_180_deg(h2 - node.pose.heading_deg))
                    .0;
            }
        }
        (rudder, reason)
    }

    /// The rudder that turns onto world heading `heading_deg` (as a tangent of obstacle `k`),
    /// taken once more from the end of the first cell so that the run starts on the tangent.
    pub(super) fn heading_action(
        &self,
        ctx: &Ctx<'_>,
        node: &Node,
        heading_deg: f64,
        k: usize,
        side: Side,
    ) -> (f64, StepReason) {
        let p = ctx.planner;
        // The tangent is a course over ground: the heading that makes it good (the course
        // itself in still water).
        let heading_deg = p.heading_making_good(heading_deg);
        let rel = wrap_180_deg(heading_deg - node.pose.heading_deg);
        let (mut rudder, _) = p.rudder_for_heading_at(&node.pose, rel);
        if let Ok(c) = p.library().generate(&node.pose, rudder) {
            let end = c.end.point();
            let circle = &ctx.circles[k];
            if (circle.center - end).norm() > circle.radius_m {
                let direct = rad_to_deg(bearing_rad(&end, &self.world.destination()));
                let (l, r) = tangent_span(&end, &circle.center, circle.radius_m, direct);
                let h2 = p.heading_making_good(direct + if side == Side::Port { l } else { r });
                rudder = p
                    .rudder_for_heading_at(&node.pose, wrap_180_deg(h2 - node.pose.heading_deg))
                    .0;
            }
        }
        (rudder, StepReason::Tangent { obstacle: k, side })
    }

    /// The completion from `node`: within reach, the arrival cell; else the eq. 8 cell, the
    /// straight run to the destination (δ = 0 cells) and the arrival. (cost, steps) if safe.
    /// `step_cut` is set when the completion was given up because it needed more than
    /// `steps_left` cells (so that a failed search can name the step limit).
    pub(super) fn complete(
        &self,
        ctx: &Ctx<'_>,
        node: &Node,
        goal: &(f64, StepReason, f64),
        steps_left: usize,
        step_cut: &mut bool,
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
            // The straight run from the cell's end to the destination, checked as one piece:
            // along the ship's velocity over ground (its heading's in still water).
            let e = cell.end.point();
            let (u, ground_mps) = {
                let u = heading_unit(deg_to_rad(cell.end.heading_deg));
                if cell.end.is_still() {
                    (u, ctx.speed_mps)
                } else {
                    let v = u * ctx.speed_mps + Vector2::from(cell.end.current_mps);
                    (v / v.norm(), v.norm())
                }
            };
            let run = (dest - e).dot(&u);
            let miss = (e + u * run - dest).norm();
            if run < 0.0 || miss > 0.5 * tol {
                return None;
            }
            let t_e = t + cell.duration_s;
            let t_d = t_e + run / ground_mps;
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
            let rel: Vec<TrackPoint> = cell
                .track
                .iter()
                .copied()
                .chain((1..=pieces).map(|i| {
                    let f = i as f64 / pieces as f64;
                    let q = e + u * (run * f);
                    TrackPoint::new(
                        (t_e - t) + (t_d - t_e) * f,
                        q.x,
                        q.y,
                        cell.end.heading_deg,
                        0.0,
                    )
                }))
                .collect();
            let rule = ctx.rules.cost(
                &self.world,
                node.acted,
                node.held_deg,
                &rel,
                t,
                (pose.heading_deg, cell.end.heading_deg),
                (ctx.speed_mps, ctx.speed_mps),
            );
            broke = rule.cost - rule.passage > 0.0;
            cost += len + self.steer_cost(ctx, rudder) + rule.cost;
            steps.push(p.step_from(&cell, t, reason, false));
            sailed += len;
            t = t_e;
            pose = cell.end;
            // δ = 0 cells until the destination is within one cell, leaving room for the
            // arrival cell (which counts against the step limit like any other).
            while (dest - pose.point()).norm() > ctx.r_m + tol {
                if steps.len() + 1 >= steps_left {
                    *step_cut = true;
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
        if steps.len() >= steps_left {
            *step_cut = true;
            return None;
        }
        let (step, len) = self.arrival(ctx, &pose, t, sailed)?;
        cost += len + self.steer_cost(ctx, step.rudder_deg);
        steps.push(step);
        Some((cost, steps, broke))
    }

    /// A final partial cell through the destination: of the library cells whose track passes
    /// within the arrival tolerance (× [`ARRIVAL_FRACTION`]), the smallest rudder, cut at the
    /// closest approach and checked.
    pub(super) fn arrival(
        &self,
        ctx: &Ctx<'_>,
        pose: &Pose,
        t0: f64,
        sailed: f64,
    ) -> Option<(Step, f64)> {
        self.arrival_with(
            ctx,
            ctx.planner.library(),
            &ctx.arrival_order,
            pose,
            t0,
            sailed,
        )
    }

    /// [`Self::arrival`] with the cells of `lib` (a slower engine order's), tried in `order`.
    pub(super) fn arrival_with(
        &self,
        ctx: &Ctx<'_>,
        lib: &cgtc_cells::CellLibrary,
        order: &[ArrivalCell],
        pose: &Pose,
        t0: f64,
        sailed: f64,
    ) -> Option<(Step, f64)> {
        let p = ctx.planner;
        let dest = self.world.destination();
        let tol = ARRIVAL_FRACTION * self.world.arrival_tolerance_m();
        // The destination in the cells' frame at `pose` (as a cell is laid: x to starboard, y
        // ahead): in still water a laid sample is the frame's sample moved by at most the
        // carried state's shift, so a cell whose circle of samples stays farther than the
        // tolerance and that shift cannot arrive (its closest approach is measured on the laid
        // track all the same).
        let local = pose.is_still().then(|| {
            let fwd = heading_unit(deg_to_rad(pose.heading_deg));
            let d = dest - pose.point();
            (d.x * fwd.y - d.y * fwd.x, d.dot(&fwd))
        });
        for a in order {
            let cell = &lib.cells()[a.index];
            if let Some((x, y)) = local {
                let room = tol + cell.carry_shift_m(pose) + 1e-6;
                if (x - a.centre_x_m).hypot(y - a.centre_y_m) - a.radius_m > room {
                    continue;
                }
            }
            let Some(w) = cut_at_closest_approach(cell.lay_at(pose), &dest, tol) else {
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
