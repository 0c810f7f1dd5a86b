//! `cgtc`: the command-line front of the workspace. It only parses arguments, calls the library
//! crates and prints; every decision lives in a library.
//!
//! Exit codes: 0 success, 2 bad input (one line on stderr naming file, field and value), 3 a
//! plan that failed, 4 an output (stdout or a file) that could not be written. `clap` gives argument parsing with the same exit code 2 for usage errors;
//! `anyhow` carries library errors up to the one place that prints them.

/// `println!` through [`write::out_line`]: escaped for the terminal, quiet once the reader of a
/// pipe has gone (the command keeps its exit code), exit 4 on any other write error.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::write::out_line(format_args!($($arg)*))
    };
}

mod cells_cmd;
mod demo;
mod evaluate_cmd;
mod evaluate_sim;
mod experiments;
mod figures;
mod judge_cmd;
mod mmg_cmd;
mod plan_cmd;
mod simulate_cmd;
mod write;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Circle Grid Trajectory Cell motion planning for unmanned surface vehicles.
#[derive(Debug, Parser)]
#[command(name = "cgtc", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The ship model: standard manoeuvres and free simulation.
    #[command(subcommand)]
    Mmg(mmg_cmd::MmgCommand),
    /// Trajectory-cell libraries: build, describe, draw their figures.
    #[command(subcommand)]
    Cells(cells_cmd::CellsCommand),
    /// Plan a scenario: exit 0 reached, 3 failed, 2 bad input.
    Plan(plan_cmd::PlanArgs),
    /// Judge a track from any tool by the COLREGs against a scenario's ships: exit 0 compliant,
    /// 3 not, 2 bad input.
    Judge(judge_cmd::JudgeArgs),
    /// Plan many scenarios in parallel: one JSON line each, then a summary.
    Evaluate(evaluate_cmd::EvaluateArgs),
    /// The closed loop: sail the plan through the ship model while other ships alter, replan:
    /// exit 0 reached with no domain entered, 3 otherwise, 2 bad input.
    Simulate(simulate_cmd::SimulateArgs),
    /// The paper's experiments (Section 5) reproduced: report.md, results.json, figures.
    Experiments(experiments::ExperimentsArgs),
    /// The main job: the paper's experiments and a plan of every bundled scenario (step rule and
    /// search), with the embedded library, into a folder.
    Demo(demo::DemoArgs),
}

/// Exit code for bad input.
pub const EXIT_BAD_INPUT: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Mmg(c) => mmg_cmd::run(c),
        Command::Cells(c) => cells_cmd::run(c),
        Command::Plan(a) => plan_cmd::run(a),
        Command::Demo(a) => demo::run(a),
        Command::Judge(a) => judge_cmd::run(a),
        Command::Evaluate(a) => evaluate_cmd::run(a),
        Command::Simulate(a) => simulate_cmd::run(a),
        Command::Experiments(a) => experiments::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            // One line: the chain of causes joined. The libraries' errors keep their source
            // and also say it in their own message (at its end, or followed by a hint), so a
            // cause the line already holds is not repeated.
            let mut msg = String::new();
            for cause in e.chain().map(|c| c.to_string()) {
                if msg.is_empty() {
                    msg = cause;
                } else if !msg.contains(&cause) {
                    msg = format!("{msg}: {cause}");
                }
            }
            write::err_line(&format!("error: {}", write::escape_line(&msg)));
            ExitCode::from(if write::is_output_error(&e) {
                write::EXIT_OUTPUT_FAILED
            } else {
                EXIT_BAD_INPUT
            })
        }
    }
}
