//! Judge a track made by another tool: a CSV of time, position and heading against a scenario's
//! ships, with nothing of cgtc's cells or planners. (`cgtc judge SCENARIO TRACK.csv` is the same
//! on the command line.)
//!
//! `cargo run -p cgtc-colregs --example judge_csv`

use cgtc_colregs::{evaluate, judge_passage, TrackPoint};
use cgtc_world::{Scenario, World};

/// A crossing: the other ship comes from the own starboard side; the track (every 60 s) turns
/// 40° to starboard at once and passes astern of it.
const SCENARIO: &str = r#"(
    name: "crossing from starboard",
    own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0,
               domain_radius_m: Some(600.0)),
    destination: (x_east_m: 0.0, y_north_m: 14000.0, arrival_tolerance_m: 300.0),
    ships: [(name: "coaster", x_east_m: 7000.0, y_north_m: 7000.0, course_deg: 270.0,
             speed_mps: 6.0, domain_radius_m: 900.0)],
)"#;

fn track_csv() -> String {
    // Written here as another tool would: 6 m/s, a steady 40° to starboard from t = 60 s, then
    // back to north once the coaster is well past.
    let mut csv = String::from("t_s,x_east_m,y_north_m,heading_deg\n");
    let (mut x, mut y) = (0.0_f64, 0.0_f64);
    for k in 0..=40 {
        let t = 60.0 * k as f64;
        csv.push_str(&format!("{t},{x:.2},{y:.2},{}\n", heading_at(t)));
        let h = heading_at(t + 30.0).to_radians();
        x += 360.0 * h.sin();
        y += 360.0 * h.cos();
    }
    csv
}

fn heading_at(t_s: f64) -> f64 {
    if (60.0..1500.0).contains(&t_s) {
        40.0
    } else {
        0.0
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scenario = Scenario::from_ron(SCENARIO, "example")?;
    let track: Vec<TrackPoint> = track_csv()
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect();
            TrackPoint::new(v[0], v[1], v[2], v[3], 0.0)
        })
        .collect();
    let world = World::new(&scenario, 600.0, 600.0);
    for e in evaluate(&world, &track, 6.0, &scenario.settings.colregs) {
        println!(
            "{}: {:?}, own ship {:?}; closest {:.0} m; passed {:?}; {}",
            scenario.ships[e.ship].name,
            e.kind,
            e.role,
            e.min_distance_m,
            e.passed,
            if e.compliant {
                "compliant".to_string()
            } else {
                e.violations
                    .iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join("; ")
            }
        );
    }
    // The whole passage, duty by duty, until the coaster is past and clear.
    for p in judge_passage(&world, &track, 6.0, &scenario.settings.colregs) {
        println!(
            "{} passage: {}",
            scenario.ships[p.ship].name,
            if p.compliant {
                "every duty held"
            } else {
                "a duty broken"
            }
        );
        for d in &p.duties {
            println!(
                "  {:?} (rule {}): {} — {}",
                d.duty,
                d.rule,
                if d.held { "held" } else { "BROKEN" },
                d.note
            );
        }
    }
    Ok(())
}
