//! `cgtc simulate SCENARIO`: the closed loop (`cgtc-sim`): the plan sailed through the MMG
//! model while the other ships keep or alter their courses, replanned when the world is not
//! as predicted.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use cgtc_cells::CellLibrary;
use cgtc_planner::Scenario;
use clap::Args;

use crate::plan_cmd::EXIT_PLAN_FAILED;

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario file (RON; ships may carry a `behaviour`, the loop's settings are
    /// `settings.simulation`, docs/closed-loop.md).
    pub scenario: PathBuf,
    /// A cell library file (default: the scenario's, else the embedded default).
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// Write tracks.csv, events.jsonl, summary.json, plot.svg, plan.geojson (the executed
    /// tracks) and replay.html (the run played back in time) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print summary.json to stdout instead of a line.
    #[arg(long)]
    pub json: bool,
    /// The seed of the sensing errors (`settings.simulation.sensing`).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write 0 for every planning time, for byte-identical outputs.
    #[arg(long)]
    pub no_timing: bool,
    /// Every ship plans for itself (`behaviour: Planner`), bound beyond the own ship's track on
    /// its course (`cgtc_sim::with_planners`).
    #[arg(long)]
    pub planners: bool,
}

pub fn run(args: SimulateArgs) -> Result<ExitCode> {
    let mut scenario = Scenario::load(&args.scenario)?;
    if args.planners {
        let speed = match scenario.own_ship.speed_mps {
            Some(v) => v,
            None => cgtc_mmg::Vessel::load(&scenario.own_ship.vessel)?.service_speed_mps,
        };
        scenario = cgtc_sim::with_planners(&scenario, speed);
    }
    let library = match &args.library {
        Some(p) => Some(CellLibrary::load(p)?),
        None => None,
    };
    let origin = args.scenario.display().to_string();
    let run = cgtc_sim::simulate(&scenario, library, args.seed, !args.no_timing, &origin)?;
    let colregs = cgtc_sim::colregs_json(&scenario, &run);
    let summary = cgtc_sim::summary_json(&run, colregs);
    let text = serde_json::to_string_pretty(&summary)?;
    if let Some(dir) = &args.out {
        crate::write::create_dir(dir)?;
        crate::write::write_file(&dir.join("tracks.csv"), cgtc_sim::tracks_csv(&run))?;
        crate::write::write_file(&dir.join("events.jsonl"), cgtc_sim::events_jsonl(&run))?;
        crate::write::write_file(&dir.join("summary.json"), &text)?;
        crate::write::write_file(&dir.join("plot.svg"), cgtc_sim::run_svg(&scenario, &run))?;
        crate::write::write_file(
            &dir.join("replay.html"),
            cgtc_sim::run_replay_html(&scenario, &run),
        )?;
        let geojson = cgtc_sim::run_geojson(&scenario, &run)?;
        crate::write::write_file(&dir.join("plan.geojson"), serde_json::to_string(&geojson)?)?;
    }
    if args.json {
        outln!("{text}");
    } else {
        outln!(
            "{}: {} ({}); replans {}, domain violations {:?}, least distance per ship {:?} m, clearance not kept at obstacles {:?}",
            run.scenario,
            if run.reached {
                "reached"
            } else {
                "not reached"
            },
            run.reason,
            summary["replans"],
            run.domain_violations,
            run.min_distance_per_ship_m
                .iter()
                .map(|d| d.round())
                .collect::<Vec<_>>(),
            run.clearance_violations
        );
        if !run.min_clearance_per_polygon_m.is_empty() {
            outln!(
                "  least distance to each polygon {:?} m, clearance not kept at polygons {:?}",
                run.min_clearance_per_polygon_m
                    .iter()
                    .map(|d| d.round())
                    .collect::<Vec<_>>(),
                run.polygon_clearance_violations
            );
        }
    }
    Ok(
        if run.reached
            && run.domain_violations.is_empty()
            && run.clearance_violations.is_empty()
            && run.polygon_clearance_violations.is_empty()
        {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(EXIT_PLAN_FAILED)
        },
    )
}
