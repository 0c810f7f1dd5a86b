//! The turning-circle and 10/10 zig-zag tests of a bundled ship, with the IMO verdicts.
//!
//!     cargo run --release -p cgtc-mmg --example turning_circle [VESSEL]

use cgtc_mmg::{Ship, Simulator, Vessel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "paper-usv".into());
    let vessel = Vessel::load(&name)?;
    let limit = vessel.steering.limit_deg;
    let sim = Simulator::constant_rate(Ship::new(vessel)?)?;
    let t = sim.turning_circle(limit)?;
    println!(
        "{}: turning circle at {limit}°: advance {:.1} m ({:.2} L), tactical diameter {:.1} m ({:.2} L), IMO {}",
        t.vessel,
        t.advance_m,
        t.advance_over_l,
        t.tactical_diameter_m,
        t.tactical_diameter_over_l,
        if t.imo_pass == Some(true) { "pass" } else { "FAIL" }
    );
    let z = sim.zigzag(10.0)?;
    println!(
        "zig-zag 10/10: overshoots {:.2}° and {:.2}°, IMO {}",
        z.first_overshoot_deg,
        z.second_overshoot_deg,
        if z.imo_pass == Some(true) {
            "pass"
        } else {
            "FAIL"
        }
    );
    Ok(())
}
