//! The on-line generator: interpolated cells against exact simulation, and the world frame.

use cgtc_cells::{exact_cell, track_distance_m, Pose};
use cgtc_mmg::{Ship, Vessel};

use crate::default_lib;

/// Required accuracy of the interpolated generator, as a fraction of R (the 0.5 %).
const INTERPOLATION_FRACTION: f64 = 0.005;

#[test]
fn interpolation_is_within_half_a_percent_of_r_over_the_whole_range() {
    let lib = default_lib();
    let ship = Ship::new(Vessel::bundled(lib.vessel()).expect("vessel")).expect("ship");
    let start = Pose::new(1000.0, -500.0, 37.0);
    // Midpoints between library cells are where linear interpolation is worst.
    let mut worst = (0.0, 0.0);
    for w in lib.cells().windows(2) {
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
        100.0 * worst.0 / lib.settings().radius_m,
        worst.1
    );
    assert!(
        worst.0 < INTERPOLATION_FRACTION * lib.settings().radius_m,
        "{worst:?}"
    );
}

#[test]
fn library_cells_are_reproduced_exactly_and_rotate_with_the_pose() {
    let lib = default_lib();
    let c = &lib.cells()[40];
    let at_origin = lib
        .generate(&Pose::new(0.0, 0.0, 0.0), c.rudder_deg)
        .expect("gen");
    assert!((at_origin.end.x_east_m - c.end_x_m).abs() < 1e-9);
    // Heading east: the cell frame's north becomes east, its east becomes south.
    let east = lib
        .generate(&Pose::new(10.0, 20.0, 90.0), c.rudder_deg)
        .expect("gen");
    assert!((east.end.x_east_m - (10.0 + c.end_y_m)).abs() < 1e-9);
    assert!((east.end.y_north_m - (20.0 - c.end_x_m)).abs() < 1e-9);
    assert!((east.end.heading_deg - (90.0 + c.heading_change_deg)).abs() < 1e-12);
    let r = ((east.end.x_east_m - 10.0).powi(2) + (east.end.y_north_m - 20.0).powi(2)).sqrt();
    assert!((r - lib.settings().radius_m).abs() < 1e-6);
}

#[test]
fn out_of_range_rudder_is_an_error() {
    let lib = default_lib();
    let p = Pose::new(0.0, 0.0, 0.0);
    for d in [f64::NAN, -35.5, lib.rudder_max_deg() + 0.1] {
        assert!(lib.generate(&p, d).is_err(), "{d}");
    }
}

#[test]
fn generate_is_the_interpolated_cell_laid_at_the_pose_bit_for_bit() {
    // `generate` skips building the interpolated cell; it must give the very numbers of
    // laying that cell (`interpolate` + `lay_at`), at library rudders and between them.
    let lib = default_lib();
    let poses = [Pose::new(0.0, 0.0, 0.0), Pose::new(-1234.5, 987.25, 237.3)];
    let mut rudders: Vec<f64> = lib.cells().iter().map(|c| c.rudder_deg).collect();
    let (lo, hi) = (lib.rudder_min_deg(), lib.rudder_max_deg());
    rudders.extend([lo + 0.01, -7.3, -0.01, 0.37, 12.345, hi - 0.1]);
    for pose in &poses {
        for &d in &rudders {
            let fast = lib.generate(pose, d).expect("generate");
            let slow = lib.interpolate(d).expect("interpolate").lay_at(pose);
            assert_eq!(fast, slow, "δ = {d}° at {pose:?}");
        }
    }
}

#[test]
fn the_angle_table_is_the_library_relation_and_inverts_it() {
    // `AngleTable::angles` must give the very numbers of `CellLibrary::angles`; the inverse
    // of θ(δ) must return δ (to rounding) from θ(δ), over the range and between library rudders.
    let lib = default_lib();
    let table = lib.angle_table();
    let (lo, hi) = (lib.rudder_min_deg(), lib.rudder_max_deg());
    for i in 0..=700 {
        let d = lo + (hi - lo) * i as f64 / 700.0;
        let want = lib.angles(d).expect("in range");
        assert_eq!(table.angles(d), Some(want), "δ = {d}°");
        let back = table
            .rudder_for_heading_change(want.0)
            .expect("θ rises with δ in the default library");
        assert!((back - d).abs() < 1e-9, "δ = {d}°: inverse gives {back}°");
    }
    assert_eq!(table.angles(hi + 1.0), None);
    assert_eq!(table.angles(f64::NAN), None);
    let top = lib.angles(hi).expect("in range").0;
    assert_eq!(table.rudder_for_heading_change(top + 0.1), None);
}
