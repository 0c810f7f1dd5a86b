//! What a plan is written as: plan.json and trajectory.csv, one definition for the CLI, the
//! Python package and any other front end (so that their outputs are the same bytes), and the
//! choice of planner by name.

use std::fmt::Write as _;

use cgtc_cells::CellLibrary;
use serde_json::{json, Value};

use cgtc_colregs::EncounterReport;
use cgtc_world::Scenario;

use crate::context::PlanContext;
use crate::error::PlanError;
use crate::failure::FailureReason;
use crate::grid::{GridPlanner, GridUnits};
use crate::method::{Planner, PlannerKind};
use crate::plan::{Plan, Status};
use crate::search::SearchPlanner;
use crate::step_rule::StepRulePlanner;

/// Plans `scenario` with the chosen planner.
///
/// `library` is shared: pass an `Arc<CellLibrary>` to plan many scenarios with one library
/// without copying it (a `CellLibrary` by value works too).
pub fn plan_with(
    kind: PlannerKind,
    scenario: Scenario,
    library: impl Into<std::sync::Arc<CellLibrary>>,
    origin: &str,
) -> Result<Plan, PlanError> {
    let mut ctx = PlanContext::new(scenario, library, origin)?;
    if ctx.scenario().settings.search.engine_orders {
        let speeds = embedded_speeds_for(ctx.library())?;
        ctx = ctx.with_speeds(speeds)?;
    }
    plan_in(kind, &ctx, origin)
}

/// The embedded engine-order library (`cgtc_cells::default_speed_library`, parsed once per
/// process) for a scenario that asks for engine orders with `library`: only the embedded
/// library has one here; any other needs its own ([`PlanContext::with_speeds`]).
pub fn embedded_speeds_for(
    library: &CellLibrary,
) -> Result<std::sync::Arc<cgtc_cells::SpeedLibrary>, PlanError> {
    static EMBEDDED: std::sync::OnceLock<std::sync::Arc<cgtc_cells::SpeedLibrary>> =
        std::sync::OnceLock::new();
    let speeds = match EMBEDDED.get() {
        Some(s) => s.clone(),
        None => {
            let s = std::sync::Arc::new(cgtc_cells::default_speed_library()?);
            EMBEDDED.get_or_init(|| s).clone()
        }
    };
    if speeds.service().content_checksum() != library.content_checksum() {
        return Err(PlanError::Unsupported(
            "settings.search.engine_orders: the cell library is not the embedded one, so give its engine-order library (PlanContext::with_speeds, `cgtc plan --speed-library FILE`, built by `cgtc cells build --speeds` with the same vessel and settings)".into(),
        ));
    }
    Ok(speeds)
}

/// [`plan_with`] on a context already bound ([`PlanContext::with_speeds`] for a search that
/// may change the engine order).
pub fn plan_in(kind: PlannerKind, ctx: &PlanContext, origin: &str) -> Result<Plan, PlanError> {
    let units = match kind {
        PlannerKind::Grid => Some(GridUnits::build(ctx.vessel(), ctx.library())?),
        _ => None,
    };
    // Every planner's audits are measured the same way (the search's fallback to the step
    // rule included), so `timing.audit_us` means one thing for all of them.
    let (plan, audit_us) = crate::audit::measure_audits(|| {
        let planner: Box<dyn Planner + '_> = match (kind, &units) {
            (PlannerKind::Grid, Some(units)) => Box::new(GridPlanner::new(
                ctx.scenario(),
                ctx.vessel(),
                units,
                origin,
            )?),
            (PlannerKind::Search, _) => Box::new(SearchPlanner::new(ctx)),
            _ => Box::new(StepRulePlanner::new(ctx)),
        };
        planner.plan()
    });
    let mut plan = plan?;
    plan.audit_time_us = audit_us;
    if let Some(failure) = plan.failure().cloned() {
        // Whether any plan could have passed (the reason says so where none could).
        if let Some(proof) = crate::unavoidable::unavoidable(ctx) {
            plan.fail(FailureReason::Unavoidable {
                planner: Box::new(failure),
                proof,
            });
        }
    }
    Ok(plan)
}

fn finite(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// The plan.json document.
pub fn plan_json(plan: &Plan, scenario: &Scenario) -> Value {
    let steps: Vec<Value> = plan
        .steps
        .iter()
        .map(|s| {
            let mut step = json!({
                "rudder_deg": s.rudder_deg,
                "heading_deg": s.start.heading_deg,
                "x_m": s.start.x_east_m,
                "y_m": s.start.y_north_m,
                "t_s": s.start_t_s,
                "reason": s.reason.label(),
                "reason_detail": s.reason,
                "heading_change_deg": s.heading_change_deg,
                "central_angle_deg": s.central_angle_deg,
                "release_t_s": s.release_t_s,
                "end_x_m": s.end.x_east_m,
                "end_y_m": s.end.y_north_m,
                "end_heading_deg": s.end.heading_deg,
                "end_t_s": s.end_t_s,
                "partial": s.partial,
            });
            // Only in a plan with engine orders, so one-speed plans write the bytes they did.
            if let Some(service) = plan.service_speed_mps {
                step["order_speed_mps"] = json!(s.speed_mps.unwrap_or(service));
            }
            step
        })
        .collect();
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let audit = plan.audit.as_ref().map(|a| {
        let mut v = json!({
            "passed": a.passed,
            "min_margin_m": a.min_margin_m,
            "max_stitch_error_m": a.max_stitch_error_m,
            "max_stitch_heading_error_deg": a.max_stitch_heading_error_deg,
            "clearance_per_obstacle_m": a.clearance_per_obstacle_m.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
            "distance_per_ship_m": a.distance_per_ship_m.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
            "final_distance_m": a.final_distance_m,
            "failures": a.failures,
        });
        // Only with polygons, so a scenario without any writes the bytes it always did.
        if !a.clearance_per_polygon_m.is_empty() {
            v["clearance_per_polygon_m"] = json!(a
                .clearance_per_polygon_m
                .iter()
                .map(|v| finite(*v))
                .collect::<Vec<_>>());
        }
        v
    });
    let s = &plan.summary;
    let mut doc = json!({
        "scenario": plan.scenario,
        "vessel": plan.vessel,
        "status": match plan.status { Status::Reached => "reached", Status::Failed => "failed" },
        "reason": plan.reason,
        "steps": steps,
        "distance_m": s.distance_m,
        "time_s": s.time_s,
        "steering_count": s.steering_count,
        "steering_threshold_deg": scenario.settings.steering_threshold_deg,
        "steering_cost_deg": s.steering_cost_deg,
        "total_heading_change_deg": s.total_heading_change_deg,
        "min_clearance_m": finite(min(&s.min_clearance_per_obstacle_m)),
        "min_clearance_per_obstacle_m": s.min_clearance_per_obstacle_m.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
        "min_ship_distance_m": finite(min(&s.min_distance_per_ship_m)),
        "min_distance_per_ship_m": s.min_distance_per_ship_m.iter().map(|v| finite(*v)).collect::<Vec<_>>(),
        "final_distance_m": s.final_distance_m,
        "plan_time_us": plan.plan_time_us,
        "timing": {
            "plan_us": plan.plan_time_us.saturating_sub(plan.audit_time_us),
            "audit_us": plan.audit_time_us,
        },
        "audit": audit,
        "attempts": plan.attempts,
        "encounters": encounters_json(&plan.encounters),
        "audit_encounters": plan.audit.as_ref().map(|a| encounters_json(&a.encounters)),
        "search": plan.search,
    });
    if let Some(u) = plan.service_speed_mps {
        doc["service_speed_mps"] = json!(u);
    }
    doc
}

/// The encounters as plan.json writes them (violations as their rule text).
/// The COLREGs verdicts as plan.json writes them (`encounters`; `cgtc judge --json` too).
pub fn encounters_json(list: &[EncounterReport]) -> Value {
    Value::Array(
        list.iter()
            .map(|e| {
                json!({
                    "ship": e.ship,
                    "type": e.kind,
                    "role": e.role,
                    "initial_dcpa_m": e.initial_dcpa_m,
                    "initial_tcpa_s": e.initial_tcpa_s,
                    "first_action_t_s": e.first_action_t_s,
                    "first_action_deg": e.first_action_deg,
                    "min_distance_m": e.min_distance_m,
                    "passed": e.passed,
                    "compliant": e.compliant,
                    "violations": e.violations.iter().map(|v| v.to_string()).collect::<Vec<_>>(),
                })
            })
            .collect(),
    )
}

/// trajectory.csv: every track sample of every step (and, in a plan with engine orders, the
/// steady speed of the order in force: column `order_speed_mps`).
pub fn trajectory_csv(plan: &Plan) -> String {
    let mut csv = String::from("step,t_s,x_east_m,y_north_m,heading_deg,rudder_deg");
    // A plan with engine orders has one more column: the order's steady speed over each step.
    if plan.service_speed_mps.is_some() {
        csv.push_str(",order_speed_mps");
    }
    csv.push('\n');
    for (k, s) in plan.steps.iter().enumerate() {
        let order = plan
            .service_speed_mps
            .map(|u| format!(",{:.4}", s.speed_mps.unwrap_or(u)))
            .unwrap_or_default();
        for p in &s.track {
            let _ = writeln!(
                csv,
                "{k},{:.3},{:.3},{:.3},{:.4},{:.4}{order}",
                p.t_s, p.x_east_m, p.y_north_m, p.heading_deg, p.rudder_deg
            );
        }
    }
    csv
}
