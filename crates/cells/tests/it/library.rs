//! The default library against what the paper reports.

use crate::default_lib;

#[test]
fn port_limit_gives_exactly_minus_90() {
    let lib = default_lib();
    let first = &lib.cells()[0];
    assert_eq!(first.rudder_deg, -35.0);
    assert!(
        (first.heading_change_deg + 90.0).abs() <= 0.05,
        "{}",
        first.heading_change_deg
    );
}

#[test]
fn starboard_reaches_90_between_28_and_34() {
    // The paper: +31°. Our ship model is an estimate (docs/vessels.md).
    let lib = default_lib();
    let last = lib.cells().last().expect("cells");
    assert!(
        (28.0..=34.0).contains(&lib.rudder_max_deg()),
        "{}",
        lib.rudder_max_deg()
    );
    assert!(
        (last.heading_change_deg - 90.0).abs() <= 0.05,
        "{}",
        last.heading_change_deg
    );
}

#[test]
fn heading_change_is_monotonic_in_rudder_and_the_fit_too() {
    let lib = default_lib();
    assert!(lib
        .cells()
        .windows(2)
        .all(|w| w[1].heading_change_deg > w[0].heading_change_deg));
    assert!(lib
        .cells()
        .windows(2)
        .all(|w| w[1].rudder_deg - w[0].rudder_deg <= 0.5 + 1e-12));
    let f = &lib.fits().theta_of_delta;
    assert!(f
        .fit
        .polynomial
        .is_monotone(lib.rudder_min_deg(), lib.rudder_max_deg()));
}

#[test]
fn correlations_are_high_and_degrees_reported() {
    let lib = default_lib();
    for r in lib.fits().all() {
        assert!(r.correlation >= 0.99, "{}: r = {}", r.name, r.correlation);
        assert_eq!(r.std_by_degree_deg.len(), lib.settings().max_degree);
        assert!(r.degree() >= 1 && r.degree() <= lib.settings().max_degree);
        assert!((r.fit.residual_std - r.std_by_degree_deg[r.degree() - 1]).abs() < 1e-15);
    }
}

#[test]
fn every_cell_satisfies_rule_1_and_rule_3() {
    let lib = default_lib();
    let t = lib.settings().tolerances;
    for c in lib.cells() {
        let r = &c.residuals;
        assert!(r.speed_error_ratio.abs() <= t.speed_error_ratio, "{c:?}");
        assert!(r.sway_ratio.abs() <= t.sway_ratio);
        assert!(r.yaw_rate_nd.abs() <= t.yaw_rate_nd);
        assert!(r.rudder_deg.abs() <= t.rudder_deg);
        let d = (c.end_x_m.powi(2) + c.end_y_m.powi(2)).sqrt();
        assert!((d - lib.settings().radius_m).abs() < 1e-6, "rule 3: {d}");
        // Rule 2: the rudder leaves zero once and comes back once.
        let nonzero: Vec<bool> = c.track.rudder_deg.iter().map(|d| d.abs() > 1e-12).collect();
        let changes = nonzero.windows(2).filter(|w| w[0] != w[1]).count();
        assert!(
            changes <= 2,
            "δ0 = {}: {changes} rudder transitions",
            c.rudder_deg
        );
    }
}

#[test]
fn a_course_unstable_hull_is_refused_with_the_rule() {
    // KVLCC2 is course-unstable: its yaw rate does not decay with the rudder amidships. Take a
    // radius of 10 L so that the ship has room to settle if it could.
    let v = cgtc_mmg::Vessel::bundled("kvlcc2-l7").expect("bundled");
    let ship = cgtc_mmg::Ship::new(v.clone()).expect("valid");
    let s = cgtc_cells::CellSettings::new(70.0, cgtc_mmg::Simulator::default_step_s(&ship));
    let err = cgtc_cells::CellLibrary::build(&v, &s, Default::default()).expect_err("refused");
    let text = err.to_string();
    assert!(text.contains("rule 1"), "{text}");
}

#[test]
fn bad_settings_are_refused() {
    let v = cgtc_mmg::Vessel::bundled("paper-usv").expect("bundled");
    for (radius, step) in [
        (-600.0, 0.5),
        (f64::NAN, 0.5),
        (0.0, 0.5),
        (600.0, 0.0),
        (600.0, -1.0),
    ] {
        let mut s = cgtc_cells::CellSettings::new(radius, 0.08);
        s.rudder_step_deg = step;
        assert!(
            cgtc_cells::CellLibrary::build(&v, &s, Default::default()).is_err(),
            "{radius} {step}"
        );
    }
}

#[test]
fn checking_helm_mode_makes_cells_for_a_course_unstable_hull() {
    // KVLCC2 L7 is refused under rule 2 (test above); with the checking helm (δ = −k r after the
    // release, a departure from rule 2) its yaw is damped and every cell meets rule 1.
    let v = cgtc_mmg::Vessel::bundled("kvlcc2-l7").expect("bundled");
    let ship = cgtc_mmg::Ship::new(v.clone()).expect("valid");
    let mut s = cgtc_cells::CellSettings::new(100.0, cgtc_mmg::Simulator::default_step_s(&ship))
        .with_checking_helm(10.0);
    s.rudder_step_deg = 5.0;
    let lib = cgtc_cells::CellLibrary::build(&v, &s, Default::default()).expect("builds");
    assert!((lib.cells()[0].heading_change_deg + 90.0).abs() < 0.05);
    let (speed, sway, yaw) = lib.max_residuals();
    assert!(
        speed <= 1e-3 && sway <= 1e-3 && yaw <= 1e-3,
        "{speed} {sway} {yaw}"
    );
    // The counter-rudder really acts: some cell's rudder crosses to the other side after release.
    let c = &lib.cells()[0];
    assert!(
        c.track.rudder_deg.iter().any(|d| *d > 0.1),
        "no counter-rudder in a port cell"
    );
    // Without the checking helm the same settings are refused.
    let mut plain = s.clone();
    plain.checking_helm_gain_s = None;
    plain.tolerances = cgtc_cells::Tolerances::default();
    assert!(cgtc_cells::CellLibrary::build(&v, &plain, Default::default()).is_err());
}

#[test]
fn the_calibration_meets_its_tolerance_on_both_sides() {
    // The hold time is within CALIBRATION_TOLERANCE of where the port-limit cell turns −90°,
    // the starboard cut within it of where the cell turns +90°: the heading change crosses the
    // target between the value − tolerance and the value + tolerance.
    let lib = default_lib();
    let v = cgtc_mmg::Vessel::bundled("paper-usv").expect("bundled");
    let cs = cgtc_cells::CellSimulator::new(cgtc_mmg::Ship::new(v).expect("ship"), lib.settings())
        .expect("simulator");
    let tol = cgtc_cells::CALIBRATION_TOLERANCE;
    let (hold, cut) = (lib.hold_time_s(), lib.rudder_max_deg());
    let theta = |d: f64, h: f64| cs.heading_change_deg(d, h).expect("simulates");
    assert!(theta(-35.0, hold - tol) > -90.0 && theta(-35.0, hold + tol) < -90.0);
    assert!(theta(cut - tol, hold) < 90.0 && theta(cut + tol, hold) > 90.0);
}

#[test]
fn a_radius_too_small_for_the_port_limit_cell_to_turn_90_is_refused_with_the_reason() {
    // With R = 40 m the ship crosses the circle before it can turn −90° whatever the hold:
    // the search for an upper bracket runs out at MAX_HOLD_FACTOR R/u₀ and says so.
    let v = cgtc_mmg::Vessel::bundled("paper-usv").expect("bundled");
    let step = cgtc_mmg::Simulator::default_step_s(&cgtc_mmg::Ship::new(v.clone()).expect("ship"));
    let s = cgtc_cells::CellSettings::new(40.0, step);
    let Err(err) = cgtc_cells::CellLibrary::build(&v, &s, Default::default()) else {
        panic!("a 40 m library is refused");
    };
    let text = err.to_string();
    assert!(
        text.contains("never reaches -90°") && text.contains("the radius is too small"),
        "{text}"
    );
}
