//! `cgtc evaluate --simulate`: the closed loop over many scenarios, one JSON line per run.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use cgtc_planner::Scenario;
use rayon::prelude::*;
use serde_json::{json, Value};

/// What to run: each file `seeds` times (sensing seeds 0..seeds), with every ship given one
/// seeded unannounced alteration when `surprise` is set, planned once (no replan) when `once`.
pub struct Batch {
    pub files: Vec<PathBuf>,
    pub seeds: u64,
    pub surprise: Option<u64>,
    pub colregs: bool,
    pub planners: bool,
    pub once: bool,
    pub current: Option<f64>,
    pub current_unknown: bool,
    pub own_noise_m: Option<f64>,
    pub no_timing: bool,
    pub jsonl: Option<PathBuf>,
}

fn one(file: &Path, seed: u64, b: &Batch) -> Value {
    let name = file.display().to_string();
    let fail = |e: String| json!({"file": name, "seed": seed, "status": "bad_input", "error": e});
    let mut scenario = match Scenario::load(file) {
        Ok(s) => s,
        Err(e) => return fail(e.to_string()),
    };
    if b.colregs {
        for sh in &mut scenario.ships {
            sh.behaviour = cgtc_world::Behaviour::Colregs;
        }
    }
    if b.planners {
        let speed = match cgtc_mmg::Vessel::load(&scenario.own_ship.vessel) {
            Ok(v) => scenario.own_ship.speed_mps.unwrap_or(v.service_speed_mps),
            Err(e) => return fail(e.to_string()),
        };
        scenario = cgtc_sim::with_planners(&scenario, speed);
    }
    if let Some(k) = b.surprise {
        let speed = match cgtc_mmg::Vessel::load(&scenario.own_ship.vessel) {
            Ok(v) => scenario.own_ship.speed_mps.unwrap_or(v.service_speed_mps),
            Err(e) => return fail(e.to_string()),
        };
        scenario = cgtc_sim::with_surprises(&scenario, speed, k);
    }
    if b.once {
        scenario.settings.simulation.replan = false;
    }
    let mut toward_deg = None;
    if b.current.is_some() || b.own_noise_m.is_some() {
        let sigma = b
            .own_noise_m
            .unwrap_or(scenario.settings.simulation.sensing.own_position_sigma_m);
        let (s, d) = cgtc_sim::with_current(
            &scenario,
            b.current.unwrap_or(0.0),
            !b.current_unknown,
            sigma,
            seed,
        );
        scenario = s;
        toward_deg = b.current.map(|_| d);
    }
    match cgtc_sim::simulate(&scenario, None, seed, !b.no_timing, &name) {
        Err(e) => fail(e.to_string()),
        Ok(run) => {
            let s = cgtc_sim::summary_json(&run, None);
            let unavoidable: Vec<Value> = cgtc_sim::surprise::unavoidable_entries(&run, &scenario)
                .into_iter()
                .map(|(ship, t_s, proof)| {
                    json!({"ship": ship, "altered_t_s": t_s, "shown": proof.is_some(),
                        "proof": proof.map(|p| p.to_string())})
                })
                .collect();
            json!({
                "file": name, "seed": seed, "status": if run.reached { "reached" } else { "not_reached" },
                "reason": run.reason, "end_t_s": run.end_t_s,
                "min_distance_per_ship_m": run.min_distance_per_ship_m,
                "domain_sum_per_ship_m": run.domain_sum_per_ship_m,
                "domain_violations": run.domain_violations,
                "unavoidable": unavoidable,
                "replans": s["replans"], "replans_failed_kept": s["replans_failed_kept"],
                "emergencies": s["emergencies"], "reaction_s_max": s["reaction_s_max"],
                "plan_time_us": s["plan_time_us"],
                "min_distance_t_s": run.min_distance_t_s,
                "clearance_m": run.clearance_m,
                "min_clearance_m": run.min_clearance_per_obstacle_m.iter().copied().fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.min(d)))),
                "clearance_violations": run.clearance_violations,
                "max_off_plan_m": run.max_off_plan_m,
                "current_mps": run.current_mps,
                "current_toward_deg": toward_deg,
                "current_estimate_mps": run.current_estimate_mps,
                "planners": s["planners"],
                "alterations": scenario.ships.iter().enumerate().map(|(j, sh)| match &sh.behaviour {
                    cgtc_world::Behaviour::Course { changes } => {
                        // The range when the first alteration began, from the executed tracks.
                        let t0 = changes.first().map_or(0.0, |c| c.t_s);
                        let k = run.own.partition_point(|p| p.t_s < t0).min(run.own.len().saturating_sub(1));
                        let range = run.ships.get(j).and_then(|tr| tr.get(k)).map(|q| {
                            (q.x_east_m - run.own[k].x_east_m).hypot(q.y_north_m - run.own[k].y_north_m)
                        });
                        json!({"changes": changes, "range_at_first_m": range})
                    }
                    _ => Value::Null,
                }).collect::<Vec<_>>(),
            })
        }
    }
}

pub fn run(b: Batch) -> Result<ExitCode> {
    let jobs: Vec<(PathBuf, u64)> = b
        .files
        .iter()
        .flat_map(|f| (0..b.seeds).map(move |k| (f.clone(), k)))
        .collect();
    let lines: Vec<Value> = jobs.par_iter().map(|(f, k)| one(f, *k, &b)).collect();
    let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
    match &b.jsonl {
        Some(p) => crate::write::write_file(p, &text)?,
        None => {
            for l in &lines {
                outln!("{l}");
            }
        }
    }
    let n = lines.len();
    let count = |f: &dyn Fn(&Value) -> bool| lines.iter().filter(|l| f(l)).count();
    let bad = count(&|l| l["status"] == "bad_input");
    let reached = count(&|l| l["status"] == "reached");
    let violated = count(&|l| {
        l["domain_violations"]
            .as_array()
            .is_some_and(|a| !a.is_empty())
    });
    let too_close = count(&|l| {
        l["clearance_violations"]
            .as_array()
            .is_some_and(|a| !a.is_empty())
    });
    // Runs whose every domain entry is shown unavoidable from the ship's alteration on.
    let shown = count(&|l| {
        let entered = l["domain_violations"].as_array().map_or(0, |a| a.len());
        let proven = l["unavoidable"]
            .as_array()
            .map_or(0, |a| a.iter().filter(|u| u["shown"] == true).count());
        entered > 0 && proven == entered
    });
    let off_plan = lines
        .iter()
        .filter_map(|l| l["max_off_plan_m"].as_f64())
        .fold(0.0f64, f64::max);
    let planner_ships: Vec<&Value> = lines
        .iter()
        .filter_map(|l| l["planners"].as_array())
        .flatten()
        .collect();
    let planners_reached = planner_ships
        .iter()
        .filter(|p| p["reached"] == true)
        .count();
    let planners_entered = planner_ships
        .iter()
        .filter(|p| {
            p["domain_violations"]
                .as_array()
                .is_some_and(|a| !a.is_empty())
        })
        .count();
    // Those whose every entry is into the sum of a ship they started within.
    let planners_started_within = planner_ships
        .iter()
        .filter(|p| {
            let entered = p["domain_violations"].as_array().map_or(0, |a| a.len());
            let within = p["started_within"].as_array().map_or(0, |a| a.len());
            entered > 0 && within == entered
        })
        .count();
    let replans: u64 = lines.iter().filter_map(|l| l["replans"].as_u64()).sum();
    let emergencies: u64 = lines.iter().filter_map(|l| l["emergencies"].as_u64()).sum();
    let ships: usize = lines
        .iter()
        .filter_map(|l| l["min_distance_per_ship_m"].as_array().map(|a| a.len()))
        .sum();
    let ship_violations: usize = lines
        .iter()
        .filter_map(|l| l["domain_violations"].as_array().map(|a| a.len()))
        .sum();
    crate::write::err_line(&format!(
        "{n} closed-loop runs: {reached} reached ({:.1} %), {bad} bad input; runs with a domain entered {violated} ({ship_violations} of {ships} ships; {shown} of those runs shown unavoidable after the alteration), with an obstacle's clearance not kept {too_close}; replans {replans}, emergencies {emergencies}; the own ship at most {off_plan:.1} m from its plan in force",
        100.0 * reached as f64 / n.max(1) as f64
    ));
    if !planner_ships.is_empty() {
        crate::write::err_line(&format!(
            "planning ships: {} of {} reached ({:.1} %), {} came within a domain sum of another ({} of them only within the sums of ships they started within)",
            planners_reached,
            planner_ships.len(),
            100.0 * planners_reached as f64 / planner_ships.len() as f64,
            planners_entered,
            planners_started_within
        ));
    }
    Ok(if bad > 0 {
        ExitCode::from(crate::EXIT_BAD_INPUT)
    } else if reached < n
        || violated > 0
        || too_close > 0
        || planners_reached < planner_ships.len()
        || planners_entered > 0
    {
        ExitCode::from(crate::plan_cmd::EXIT_PLAN_FAILED)
    } else {
        ExitCode::SUCCESS
    })
}
