//! The on-line generator: interpolated cells against exact simulation, and the world frame.

use cgtc_cells::{exact_cell, track_distance_m, Pose};
use cgtc_mmg::{Ship, Vessel};

use crate::default_lib;

/// Required accuracy of the interpolated generator, as a fraction of R (the 0.5 %).
const INTERPOLATION_FRACTION: f64 = 0.005;

#[test]
fn interpolation_is_within_half_a_percent_of_r_over_the_whole_range() {
    let lib = default_lib();
    let ship = Ship::new(Vessel::bundled(&lib.vessel).expect("vessel")).expect("ship");
    let start = Pose {
        x_east_m: 1000.0,
        y_north_m: -500.0,
        heading_deg: 37.0,
    };
    // Midpoints between library cells are where linear interpolation is worst.
    let mut worst = (0.0, 0.0);
    for w in lib.cells.windows(2) {
        let d = 0.5 * (w[0].rudder_deg + w[1].rudder_deg);
        let a = lib.generate(&start, d).expect("interpolated");
        let b = exact_cell(&lib, &ship, &start, d).expect("exact");
        let e = track_distance_m(&a, &b);
        if e > worst.0 {
            worst = (e, d);
        }
        assert!(
            (a.end.heading_deg - b.end.heading_deg).abs() < 0.05,
            "δ {d}: heading"
        );
    }
    eprintln!(
        "interpolated generator: worst position error {:.3} m ({:.4} % of R) at δ = {:.2}°",
        worst.0,
        100.0 * worst.0 / lib.settings.radius_m,
        worst.1
    );
    assert!(
        worst.0 < INTERPOLATION_FRACTION * lib.settings.radius_m,
        "{worst:?}"
    );
}

#[test]
fn library_cells_are_reproduced_exactly_and_rotate_with_the_pose() {
    let lib = default_lib();
    let c = &lib.cells[40];
    let at_origin = lib
        .generate(
            &Pose {
                x_east_m: 0.0,
                y_north_m: 0.0,
                heading_deg: 0.0,
            },
            c.rudder_deg,
        )
        .expect("gen");
    assert!((at_origin.end.x_east_m - c.end_x_m).abs() < 1e-9);
    // Heading east: the cell frame's north becomes east, its east becomes south.
    let east = lib
        .generate(
            &Pose {
                x_east_m: 10.0,
                y_north_m: 20.0,
                heading_deg: 90.0,
            },
            c.rudder_deg,
        )
        .expect("gen");
    assert!((east.end.x_east_m - (10.0 + c.end_y_m)).abs() < 1e-9);
    assert!((east.end.y_north_m - (20.0 - c.end_x_m)).abs() < 1e-9);
    assert!((east.end.heading_deg - (90.0 + c.heading_change_deg)).abs() < 1e-12);
    let r = ((east.end.x_east_m - 10.0).powi(2) + (east.end.y_north_m - 20.0).powi(2)).sqrt();
    assert!((r - lib.settings.radius_m).abs() < 1e-6);
}

#[test]
fn out_of_range_rudder_is_an_error() {
    let lib = default_lib();
    let p = Pose {
        x_east_m: 0.0,
        y_north_m: 0.0,
        heading_deg: 0.0,
    };
    for d in [f64::NAN, -35.5, lib.rudder_max_deg + 0.1] {
        assert!(lib.generate(&p, d).is_err(), "{d}");
    }
}
