//! `cgtc mmg …`: turning circle, zig-zag and free simulation of a rudder schedule.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use cgtc_mmg::frame::rad_to_deg;
use cgtc_mmg::{RudderSchedule, Ship, ShipState, Simulator, Vessel};
use clap::Subcommand;

#[derive(Debug, Subcommand)]
pub enum MmgCommand {
    /// Turning-circle test at the self-propulsion point.
    Turn {
        /// Bundled vessel name (kvlcc2-l7, kvlcc2, paper-usv, paper-usv-empirical) or a vessel .ron file.
        #[arg(long)]
        vessel: String,
        /// Rudder angle in degrees (positive = starboard).
        #[arg(long, allow_hyphen_values = true)]
        rudder: f64,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Zig-zag test (first to starboard).
    Zigzag {
        /// Bundled vessel name or a vessel .ron file.
        #[arg(long)]
        vessel: String,
        /// Rudder and switching-heading angle in degrees (10 and 20 carry IMO verdicts).
        #[arg(long, allow_hyphen_values = true)]
        angle: f64,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Simulate a rudder schedule (RON, see docs/cli.md) and write the track as CSV.
    Simulate {
        /// Bundled vessel name or a vessel .ron file.
        #[arg(long)]
        vessel: String,
        /// The rudder schedule file.
        #[arg(long)]
        rudder_schedule: PathBuf,
        /// Output CSV file.
        #[arg(long)]
        out: PathBuf,
        /// Hold the service speed with the speed governor instead of a constant propeller rate.
        #[arg(long)]
        governor: bool,
    },
}

fn simulator(vessel: &str) -> Result<Simulator> {
    let v = Vessel::load(vessel)?;
    Ok(Simulator::constant_rate(Ship::new(v)?)?)
}

pub fn run(cmd: MmgCommand) -> Result<ExitCode> {
    match cmd {
        MmgCommand::Turn {
            vessel,
            rudder,
            json,
        } => {
            let t = simulator(&vessel)?.turning_circle(rudder)?;
            if json {
                outln!("{}", serde_json::to_string_pretty(&t)?);
            } else {
                let l = t.advance_m / t.advance_over_l;
                let imo =
                    t.imo_pass
                        .map_or("n/a (not full rudder)", |p| if p { "pass" } else { "FAIL" });
                outln!(
                    "turning circle: {} with {:+.1}° rudder at {:.3} m/s, {:.3} rps",
                    t.vessel,
                    t.rudder_deg,
                    t.approach_speed_mps,
                    t.propeller_rps
                );
                outln!(
                    "  advance             {:9.2} m  {:6.3} L",
                    t.advance_m,
                    t.advance_over_l
                );
                outln!(
                    "  transfer            {:9.2} m  {:6.3} L",
                    t.transfer_m,
                    t.transfer_over_l
                );
                outln!(
                    "  tactical diameter   {:9.2} m  {:6.3} L",
                    t.tactical_diameter_m,
                    t.tactical_diameter_over_l
                );
                outln!(
                    "  steady diameter     {:9.2} m  {:6.3} L",
                    t.steady_turning_diameter_m,
                    t.steady_turning_diameter_m / l
                );
                outln!("  steady speed ratio  {:9.3}", t.steady_speed_ratio);
                outln!(
                    "  time to 90° / 180°  {:9.1} s  {:6.1} s",
                    t.time_to_90_s,
                    t.time_to_180_s
                );
                outln!(
                    "  kick (midship/stern){:9.3} m  {:6.2} m",
                    t.kick_m,
                    t.stern_kick_m
                );
                outln!("  IMO MSC.137(76)     {imo}");
            }
        }
        MmgCommand::Zigzag {
            vessel,
            angle,
            json,
        } => {
            let z = simulator(&vessel)?.zigzag(angle)?;
            if json {
                outln!("{}", serde_json::to_string_pretty(&z)?);
            } else {
                let imo = z.imo_pass.map_or("n/a (IMO defines 10/10 and 20/20)", |p| {
                    if p {
                        "pass"
                    } else {
                        "FAIL"
                    }
                });
                outln!(
                    "zig-zag {0}/{0}: {1} at {2:.3} m/s (L/V = {3:.2} s)",
                    z.angle_deg,
                    z.vessel,
                    z.approach_speed_mps,
                    z.l_over_v_s
                );
                outln!("  first overshoot   {:7.2}°", z.first_overshoot_deg);
                outln!("  second overshoot  {:7.2}°", z.second_overshoot_deg);
                outln!("  IMO MSC.137(76)   {imo}");
            }
        }
        MmgCommand::Simulate {
            vessel,
            rudder_schedule,
            out,
            governor,
        } => {
            let v = Vessel::load(&vessel)?;
            let ship = Ship::new(v)?;
            let sim = if governor {
                Simulator::governed(ship)?
            } else {
                Simulator::constant_rate(ship)?
            };
            let path = rudder_schedule.display().to_string();
            let text = cgtc_mmg::read_text_file(&rudder_schedule, cgtc_mmg::MAX_INPUT_FILE_BYTES)
                .context("cannot read the rudder schedule")?;
            let schedule: RudderSchedule = ron::from_str(&text)
                .map_err(|e| anyhow::anyhow!("{path}: malformed rudder schedule: {e}"))?;
            sim.check_schedule(&schedule)
                .with_context(|| format!("{path}: invalid rudder schedule"))?;
            let u0 = sim.ship().vessel().service_speed_mps;
            let track = sim.run_schedule(ShipState::straight(0.0, 0.0, 0.0, u0), &schedule)?;
            let mut csv = String::from(
                "t_s,x_east_m,y_north_m,heading_deg,u_mps,v_mps,r_degps,rudder_deg,propeller_rps\n",
            );
            for s in &track {
                let _ = writeln!(
                    csv,
                    "{:.3},{:.4},{:.4},{:.5},{:.5},{:.5},{:.6},{:.4},{:.5}",
                    s.t_s,
                    s.x_east_m,
                    s.y_north_m,
                    rad_to_deg(s.heading_rad),
                    s.u_mps,
                    s.v_mps,
                    rad_to_deg(s.r_radps),
                    rad_to_deg(s.rudder_rad),
                    s.propeller_rps
                );
            }
            crate::write::write_file(&out, csv)?;
            outln!(
                "wrote {} states ({:.1} s) to {}",
                track.len(),
                track.last().map_or(0.0, |s| s.t_s),
                out.display()
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
