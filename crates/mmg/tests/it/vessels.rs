//! The bundled `paper-usv-empirical`: its regression coefficients are recomputed here from the
//! particulars (Kijima et al. 1990; Zhou's added-mass regressions;
//! `shared/reference/mmg-standard-method.md`). The behaviour of both estimates of the paper's
//! ship — the empirical one and `paper-usv`, identified from the paper's Fig. 13 — is checked
//! against what the CGTC paper reports.

use cgtc_mmg::{Ship, Simulator, Vessel};

use crate::sim;

fn close(what: &str, stored: f64, computed: f64, rel: f64) {
    assert!(
        (stored - computed).abs() <= rel * computed.abs(),
        "{what}: stored {stored} vs regression {computed}"
    );
}

#[test]
fn paper_usv_empirical_regression_values_are_what_the_regressions_give() {
    let v = Vessel::bundled("paper-usv-empirical").expect("bundled");
    let p = &v.particulars;
    let (l, b, d) = (p.lpp_m, p.breadth_m, p.draft_m);
    let cb = p.displacement_m3 / (l * b * d);
    let k = 2.0 * d / l;
    let cbl = cb * b / l;
    let pi = std::f64::consts::PI;
    // Stored to 4 significant digits.
    let rel = 5e-4;
    close("y_v", v.hull.y_v, -(pi * k / 2.0 + 1.4 * cbl), rel);
    close("n_v", v.hull.n_v, -k, rel);
    close("n_r", v.hull.n_r, -(0.54 * k - k * k), 1e-3);
    close("y_r (Inoue)", v.hull.y_r, pi * k / 4.0, rel);
    let m = 2.0 * p.displacement_m3 / (l * l * d);
    let (lb, db) = (l / b, d / b);
    let mx = 0.01
        * (0.398 + 11.97 * cb * (1.0 + 3.73 * db) - 2.89 * cb * lb * (1.0 + 1.13 * db)
            + 0.175 * cb * lb * lb * (1.0 + 0.541 * db)
            - 1.107 * lb * db);
    let my = 0.882 - 0.54 * cb * (1.0 - 1.6 * db) - 0.156 * (1.0 - 0.673 * cb) * lb
        + 0.826 * db * lb * (1.0 - 0.678 * db)
        - 0.638 * cb * db * lb * (1.0 - 0.669 * db);
    let jz =
        (0.01 * (33.0 - 76.85 * cb * (1.0 - 0.784 * cb) + 3.43 * lb * (1.0 - 0.63 * cb))).powi(2);
    close("m_x", v.inertia.m_x, mx * m, 2e-3);
    close("m_y", v.inertia.m_y, my * m, rel);
    close("j_z", v.inertia.j_z, jz * m, 2e-3);
    close(
        "t_r",
        v.rudder.t_r,
        0.2618 + 0.0539 * cb - 0.1755 * cb * cb,
        2e-3,
    );
    close(
        "a_h",
        v.rudder.a_h,
        0.6784 - 1.3374 * cb + 1.8992 * cb * cb,
        2e-3,
    );
    close("w_p0", v.propeller.w_p0, 0.5 * cb - 0.05, 2e-3);
    // Displacement from the paper's 4522 t in sea water.
    close("displacement", p.displacement_m3, 4522.0 / 1.025, 1e-4);
}

#[test]
fn paper_usv_is_course_stable_with_a_margin() {
    for name in PAPER_SHIPS {
        course_stable_with_a_margin(name);
    }
}

/// The two estimates of the paper's ship.
const PAPER_SHIPS: [&str; 2] = ["paper-usv", "paper-usv-empirical"];

fn course_stable_with_a_margin(name: &str) {
    let s = sim(name);
    let v = s.ship().vessel().clone();
    let both = s
        .ship()
        .linear_stability(v.service_speed_mps)
        .expect("stability");
    let lin = both.worst();
    // Margin: the index is at least half of the destabilising term N'_v (Y'_r − m' − m'_x)
    // (hull ≈ 0.045), i.e. far from marginal; and the slow yaw mode settles in < 15 s so that a
    // 90° cell's yaw rate decays by e⁻⁴ or more in the ≥ 60 s between release and the circle.
    assert!(lin.stability_index > 0.02, "{name}: {lin:?}");
    assert!(
        !lin.complex && lin.t1_s > 0.0 && lin.t1_s < 15.0,
        "{name}: {lin:?}"
    );
    assert!(
        lin.hull_only_index < 0.0,
        "the bare hull is unstable: the rudder stabilises it"
    );
}

#[test]
fn paper_usv_turns_better_to_starboard_and_kicks() {
    for name in PAPER_SHIPS {
        turns_better_to_starboard_and_kicks(name);
    }
}

fn turns_better_to_starboard_and_kicks(name: &str) {
    let s = sim(name);
    let stbd = s.turning_circle(35.0).expect("stbd");
    let port = s.turning_circle(-35.0).expect("port");
    assert!(stbd.steady_turning_diameter_m < port.steady_turning_diameter_m);
    assert!(stbd.tactical_diameter_m < port.tactical_diameter_m);
    assert!(
        stbd.kick_m > 0.0 && port.kick_m > 0.0,
        "a reverse displacement at the start"
    );
    assert!(
        stbd.stern_kick_m > 0.05 * s.ship().vessel().particulars.breadth_m,
        "{name}: the stern kick is visible: {}",
        stbd.stern_kick_m
    );
    assert_eq!(stbd.imo_pass, Some(true));
    assert_eq!(port.imo_pass, Some(true));
    assert_eq!(s.zigzag(10.0).expect("10/10").imo_pass, Some(true));
    assert_eq!(s.zigzag(20.0).expect("20/20").imo_pass, Some(true));
    assert!(s.initial_turning().expect("initial").imo_pass);
}

#[test]
fn paper_usv_self_propulsion_is_near_180_rpm() {
    for name in PAPER_SHIPS {
        let ship = Ship::new(Vessel::bundled(name).expect("bundled")).expect("valid");
        let n = ship
            .self_propulsion_rps(ship.vessel().service_speed_mps)
            .expect("n");
        assert!((n * 60.0 - 180.0).abs() < 5.0, "{name}: {} rpm", n * 60.0);
        let _ = Simulator::governed(ship).expect("governor");
    }
}

#[test]
fn bundled_files_round_trip_through_ron() {
    for name in Vessel::bundled_names() {
        let v = Vessel::bundled(name).expect("bundled");
        let again = Vessel::from_ron(&v.to_ron(), "round trip").expect("parse");
        assert_eq!(v, again);
    }
}
