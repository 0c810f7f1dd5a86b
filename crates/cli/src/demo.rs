//! `cgtc demo`: the main job on the embedded defaults. Runs the paper's experiments
//! (`cgtc experiments`) and plans every bundled scenario with the embedded cell library, writing
//! the report, the figures, each plan's files and an index into one folder.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use cgtc_planner::Status;
use clap::Args;

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Output folder.
    #[arg(long, default_value = "cgtc-demo")]
    pub out: PathBuf,
}

pub fn run(args: DemoArgs) -> Result<ExitCode> {
    let lib = std::sync::Arc::new(cgtc_cells::default_library()?);
    let exp = cgtc_experiments::run_all(&lib)?;
    crate::experiments::write_outputs(&exp, &args.out)?;
    let radius = lib.settings().radius_m;
    crate::write::create_dir(&args.out)?;
    let mut index = String::from("# cgtc demo\n\nEvery bundled scenario planned with the embedded `paper-usv` library (R = 600 m) and audited by an independent MMG re-simulation.\n\n| scenario | status | cells | distance (m) | steering | min clearance (m) | min ship distance (m) | audit | plot |\n|---|---|---|---|---|---|---|---|---|\n");
    let mut all_reached = true;
    outln!("the paper's step rule (`--planner step`):");
    outln!(
        "{:16} {:8} {:>5} {:>10} {:>8} {:>10} {:>10} {:>7}",
        "scenario",
        "status",
        "cells",
        "dist (m)",
        "steering",
        "clear (m)",
        "ship (m)",
        "audit"
    );
    for (name, _) in cgtc_planner::BUNDLED_SCENARIOS {
        let scenario = cgtc_planner::bundled_scenario(name)?;
        let plan = cgtc_planner::plan_scenario(scenario.clone(), Some((*lib).clone()), name)?;
        let dir = args.out.join("scenarios").join(name);
        crate::write::create_dir(&dir)?;
        let domain = scenario.own_ship.domain_radius_m.unwrap_or(radius);
        let doc = crate::plan_cmd::plan_json(&plan, &scenario);
        crate::write::write_file(&dir.join("plan.json"), serde_json::to_string_pretty(&doc)?)?;
        crate::write::write_file(
            &dir.join("trajectory.csv"),
            crate::plan_cmd::trajectory_csv(&plan),
        )?;
        crate::write::write_file(
            &dir.join("plot.svg"),
            crate::plan_cmd::plot_svg(&plan, &scenario, radius, domain),
        )?;
        let fmt = |v: &serde_json::Value| v.as_f64().map_or("-".to_string(), |x| format!("{x:.0}"));
        let status = if plan.status == Status::Reached {
            "reached"
        } else {
            "failed"
        };
        all_reached &= plan.status == Status::Reached;
        let audit = plan
            .audit
            .as_ref()
            .map_or("none", |a| if a.passed { "passed" } else { "FAILED" });
        let (cells, distance, steering) = (
            plan.steps.len(),
            format!("{:.0}", plan.summary.distance_m),
            plan.summary.steering_count,
        );
        let (clear, ships) = (
            fmt(&doc["min_clearance_m"]),
            fmt(&doc["min_ship_distance_m"]),
        );
        outln!(
            "{name:16} {status:8} {cells:>5} {distance:>10} {steering:>8} {clear:>10} {ships:>10} {audit:>7}"
        );
        let _ = writeln!(
            index,
            "| {name} | {status} | {cells} | {distance} | {steering} | {clear} | {ships} | {audit} | [plot](scenarios/{name}/plot.svg) |"
        );
    }
    // The same scenarios with the search planner (`cgtc plan`'s default), its COLREGs verdicts
    // judged on the audit's re-simulated track.
    let _ = writeln!(
        index,
        "\nThe same scenarios with the search planner (`cgtc plan`'s default; the table above is the paper's step rule):\n\n| scenario | status | cells | distance (m) | steering | expansions | COLREGs (audited track) | plot |\n|---|---|---|---|---|---|---|---|"
    );
    outln!("\nthe search planner (the default of `cgtc plan`):");
    outln!(
        "{:16} {:8} {:>5} {:>10} {:>8} {:>10} COLREGs (audited track)",
        "scenario",
        "status",
        "cells",
        "dist (m)",
        "steering",
        "expansions"
    );
    for (name, _) in cgtc_planner::BUNDLED_SCENARIOS {
        let scenario = cgtc_planner::bundled_scenario(name)?;
        let plan = crate::plan_cmd::plan_with(
            crate::plan_cmd::PlannerKind::Search,
            scenario.clone(),
            &lib,
            name,
        )?;
        let dir = args.out.join("scenarios").join(name).join("search");
        crate::write::create_dir(&dir)?;
        let domain = scenario.own_ship.domain_radius_m.unwrap_or(radius);
        let doc = crate::plan_cmd::plan_json(&plan, &scenario);
        crate::write::write_file(&dir.join("plan.json"), serde_json::to_string_pretty(&doc)?)?;
        crate::write::write_file(
            &dir.join("plot.svg"),
            crate::plan_cmd::plot_svg(&plan, &scenario, radius, domain),
        )?;
        let reached = plan.status == Status::Reached;
        all_reached &= reached;
        let encounters = plan
            .audit
            .as_ref()
            .map_or(&plan.encounters, |a| &a.encounters);
        let colregs = if encounters.is_empty() {
            "no risky ship".to_string()
        } else {
            let ok = encounters.iter().filter(|e| e.compliant).count();
            format!("{ok}/{} compliant", encounters.len())
        };
        let expansions = plan.search.as_ref().map_or(0, |s| s.expansions);
        let status = if reached { "reached" } else { "failed" };
        outln!(
            "{name:16} {status:8} {:>5} {:>10.0} {:>8} {expansions:>10} {colregs}",
            plan.steps.len(),
            plan.summary.distance_m,
            plan.summary.steering_count
        );
        let _ = writeln!(
            index,
            "| {name} | {status} | {} | {:.0} | {} | {expansions} | {colregs} | [plot](scenarios/{name}/search/plot.svg) |",
            plan.steps.len(),
            plan.summary.distance_m,
            plan.summary.steering_count
        );
    }
    index.push_str("\nThe paper's experiments reproduced: [report.md](report.md) (figures in `figures/`, numbers in `results.json`).\n");
    crate::write::write_file(&args.out.join("index.md"), index)?;
    outln!(
        "\nthe paper's experiments: {0}/report.md ({1} figures in {0}/figures, numbers in {0}/results.json)\nthe {2} bundled scenarios: {0}/index.md (plans and plots in {0}/scenarios/)",
        args.out.display(),
        exp.figures.len(),
        cgtc_planner::BUNDLED_SCENARIOS.len()
    );
    Ok(if all_reached {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(crate::plan_cmd::EXIT_PLAN_FAILED)
    })
}
