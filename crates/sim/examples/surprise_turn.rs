//! The closed loop on a ship that turns onto a collision course unannounced: sailed with
//! replanning, and planned once, side by side.
//!
//!     cargo run --release -p cgtc-sim --example surprise_turn

use cgtc_world::{Behaviour, CourseChange, MovingShip, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // North from the origin to 15 km; a ship 4 km to starboard on the opposite course turns at
    // 300 s onto 235°, a collision course (scenarios/closed-loop/surprise-turn.ron works it out).
    let mut s = Scenario::free_water("paper-usv", 0.0, (0.0, 15_000.0));
    s.own_ship.domain_radius_m = Some(600.0);
    s.ships.push(MovingShip {
        name: "turner".into(),
        x_east_m: 4000.0,
        y_north_m: 12_000.0,
        course_deg: 180.0,
        speed_mps: 5.0,
        domain_radius_m: 900.0,
        behaviour: Behaviour::Course {
            changes: vec![CourseChange {
                t_s: 300.0,
                course_deg: 235.0,
                speed_mps: 5.0,
            }],
        },
    });
    let closed = cgtc_sim::simulate(&s, None, 0, true, "example")?;
    let mut once = s.clone();
    once.settings.simulation.replan = false;
    let open = cgtc_sim::simulate(&once, None, 0, true, "example, planned once")?;
    for (name, run) in [("closed loop", &closed), ("planned once", &open)] {
        println!(
            "{name}: {}; least distance {:.0} m against {:.0} m; {} events",
            run.reason,
            run.min_distance_per_ship_m[0],
            run.domain_sum_per_ship_m[0],
            run.events.len()
        );
    }
    for e in &closed.events {
        println!("  {}", serde_json::to_string(e)?);
    }
    Ok(())
}
