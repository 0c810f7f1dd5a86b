//! What a run writes: `tracks.csv` (every ship at every step), `events.jsonl` (one event a
//! line) and `summary.json`.

use serde_json::{json, Value};

use crate::events::Event;
use crate::run::Run;

/// `ship,t_s,x_east_m,y_north_m,heading_deg,rudder_deg`: `own`, then each other ship by name
/// (its index where it has none), every loop step.
pub fn tracks_csv(run: &Run) -> String {
    let mut out = String::from("ship,t_s,x_east_m,y_north_m,heading_deg,rudder_deg\n");
    let mut rows = |name: &str, track: &[cgtc_mmg::TrackPoint]| {
        for p in track {
            out.push_str(&format!(
                "{},{:.3},{:.3},{:.3},{:.4},{:.4}\n",
                name, p.t_s, p.x_east_m, p.y_north_m, p.heading_deg, p.rudder_deg
            ));
        }
    };
    rows("own", &run.own);
    for (j, track) in run.ships.iter().enumerate() {
        let name = match run.ship_names.get(j) {
            Some(n) if !n.is_empty() => csv_field(n),
            _ => format!("ships[{j}]"),
        };
        rows(&name, track);
    }
    out
}

/// A CSV field: quoted where it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One JSON object per line, per event: the own ship's, then each planning ship's with its
/// name under `ship`.
pub fn events_jsonl(run: &Run) -> String {
    let mut out: String = run
        .events
        .iter()
        .map(|e| serde_json::to_string(e).unwrap_or_default() + "\n")
        .collect();
    for p in &run.planners {
        for e in &p.events {
            let mut v = serde_json::to_value(e).unwrap_or(Value::Null);
            if let Value::Object(m) = &mut v {
                m.insert("ship".into(), json!(p.name));
            }
            out.push_str(&(v.to_string() + "\n"));
        }
    }
    out
}

/// The quantile `q` of the sorted `xs` (nearest rank).
fn quantile(xs: &[u128], q: f64) -> u128 {
    if xs.is_empty() {
        return 0;
    }
    let k = ((q * xs.len() as f64).ceil() as usize).clamp(1, xs.len());
    xs[k - 1]
}

/// `summary.json`: the outcome, the least distances, the replans and their times, and the
/// COLREGs verdicts of the executed track where the judges apply (`colregs`, `null` when some
/// ship manoeuvres).
pub fn summary_json(run: &Run, colregs: Option<Value>) -> Value {
    let mut times = run.plan_times_us.clone();
    times.sort_unstable();
    let replans = run
        .events
        .iter()
        .filter(|e| matches!(e, Event::Replan { .. }))
        .count();
    let failed = run
        .events
        .iter()
        .filter(|e| matches!(e, Event::ReplanFailedKept { .. }))
        .count();
    let emergencies = run
        .events
        .iter()
        .filter(|e| matches!(e, Event::Emergency { .. }))
        .count();
    let reactions: Vec<f64> = run
        .events
        .iter()
        .filter_map(|e| match e {
            Event::Replan { reaction_s, .. } => *reaction_s,
            _ => None,
        })
        .collect();
    json!({
        "scenario": run.scenario,
        "reached": run.reached,
        "reason": run.reason,
        "end_t_s": run.end_t_s,
        "min_distance_per_ship_m": run.min_distance_per_ship_m,
        "domain_sum_per_ship_m": run.domain_sum_per_ship_m,
        "domain_violations": run.domain_violations,
        "min_clearance_per_obstacle_m": run.min_clearance_per_obstacle_m,
        "clearance_m": run.clearance_m,
        "clearance_violations": run.clearance_violations,
        "min_clearance_per_polygon_m": run.min_clearance_per_polygon_m,
        "polygon_clearance_violations": run.polygon_clearance_violations,
        "max_off_plan_m": run.max_off_plan_m,
        "current_mps": run.current_mps,
        "current_estimate_mps": run.current_estimate_mps,
        "replans": replans,
        "replans_failed_kept": failed,
        "emergencies": emergencies,
        "reaction_s_max": reactions.iter().copied().fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r)))),
        "plans": times.len(),
        "plan_time_us": {
            "median": quantile(&times, 0.5),
            "p99": quantile(&times, 0.99),
            "max": times.last().copied().unwrap_or(0),
        },
        "planners": run.planners.iter().map(|p| {
            let mut times = p.plan_times_us.clone();
            times.sort_unstable();
            json!({
                "ship": p.ship, "name": p.name, "reached": p.reached, "end_t_s": p.end_t_s,
                "min_distance_m": p.min_distance_m, "domain_sum_m": p.domain_sum_m,
                "domain_violations": p.domain_violations,
                "started_within": p.started_within,
                "replans": p.events.iter().filter(|e| matches!(e, Event::Replan { .. })).count(),
                "emergencies": p.events.iter().filter(|e| matches!(e, Event::Emergency { .. })).count(),
                "plan_time_us": {"median": quantile(&times, 0.5), "p99": quantile(&times, 0.99),
                                 "max": times.last().copied().unwrap_or(0)},
            })
        }).collect::<Vec<_>>(),
        "colregs": colregs,
    })
}

/// `summary.json`'s `colregs`: the project's judges on the executed track where they apply (every
/// ship kept its course; `None` otherwise): compliance by both, each encounter, each failed duty.
pub fn colregs_json(scenario: &cgtc_world::Scenario, run: &Run) -> Option<Value> {
    let (enc, passage) = crate::run::judge_executed(scenario, run)?;
    Some(json!({
        "compliant": enc.iter().all(|e| e.compliant),
        "passage_compliant": passage.iter().all(|p| p.compliant),
        "encounters": enc.iter().map(|e| json!({
            "ship": e.ship, "type": e.kind, "role": e.role, "compliant": e.compliant,
            "violations": e.violations.iter().map(|v| v.to_string()).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "passage_failed": passage.iter().flat_map(|p| p.duties.iter().filter(|d| !d.held)
            .map(move |d| format!("ships[{}] {:?} ({}): {}", p.ship, d.duty, d.rule, d.note)))
            .collect::<Vec<_>>(),
    }))
}
