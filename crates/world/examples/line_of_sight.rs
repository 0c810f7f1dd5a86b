//! Build a world from a bundled-style scenario and ask it the questions a planner asks: is a
//! straight run clear, where does it first enter an obstacle, from where is the destination in
//! view, and how short can any path be.
//!
//! `cargo run -p cgtc-world --example line_of_sight`

use cgtc_world::bounds::{dubins_to_point, shortest_path_among_circles};
use cgtc_world::sight::{entry, Views};
use cgtc_world::{Circle, Scenario, World, WorldError};
use nalgebra::{Point2, Vector2};

fn main() -> Result<(), WorldError> {
    let scenario = Scenario::from_ron(
        r#"(
            name: "two rocks",
            own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0),
            destination: (x_east_m: 0.0, y_north_m: 10000.0, arrival_tolerance_m: 300.0),
            obstacles: [
                (name: "north rock", x_east_m: 200.0, y_north_m: 6000.0, radius_m: 500.0),
                (name: "south rock", x_east_m: -300.0, y_north_m: 3000.0, radius_m: 400.0),
            ],
        )"#,
        "example",
    )?;
    let world = World::new(&scenario, 600.0, 600.0);
    let start = Point2::new(0.0, 0.0);
    let goal = world.destination();
    let north = Vector2::new(0.0, 1.0);
    println!(
        "straight run north clear: {}",
        world.run_is_clear(&start, &goal, 0.0, 10_000.0 / 6.0, 0.0, 0.0)
    );
    // The obstacles grown by the clearance, as every check and bound sees them.
    let grown: Vec<Circle> = world
        .discs()
        .iter()
        .map(|d| Circle {
            center: d.center,
            radius_m: d.radius_m + world.clearance_m(),
        })
        .collect();
    for (c, o) in grown.iter().zip(&scenario.obstacles) {
        match entry(c, &start, &north) {
            Some(s) => println!("the run north enters `{}` after {s:.1} m", o.name),
            None => println!("the run north misses `{}`", o.name),
        }
    }
    // Sailing east along y = 0: the first point from which the destination is in clear view.
    let views = Views::new(&grown, &goal);
    match views.first_clear(&start, &Vector2::new(1.0, 0.0), 5_000.0) {
        Some(s) => println!("sailing east, the destination comes into view after {s:.1} m"),
        None => println!("sailing east, the destination stays hidden for 5 km"),
    }
    let around = shortest_path_among_circles(&start, &goal, &grown);
    let turning = dubins_to_point(&start, 90.0, &goal, 130.0);
    println!(
        "no path is shorter than {:.1} m among the rocks; heading east with a 130 m turning radius, none shorter than {turning:.1} m in open water",
        around.unwrap_or(f64::NAN)
    );
    Ok(())
}
