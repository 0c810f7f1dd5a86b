//! KVLCC2 L7 against the MMG standard method paper (Yasukawa & Yoshimura 2015, Fig. 13, computed
//! values read from the plot; `shared/reference/mmg-standard-method.md`). Recorded in
//! docs/validation.md.

use crate::sim;

/// Allowed difference from the paper's computed indices, in ship lengths (the criterion;
/// the published values themselves are read from a plot to about ±0.1 L).
const TOLERANCE_L: f64 = 0.35;

fn check(rudder_deg: f64, advance_l: f64, tactical_l: f64) {
    let t = sim("kvlcc2-l7")
        .turning_circle(rudder_deg)
        .expect("turning circle");
    assert!(
        (t.advance_over_l - advance_l).abs() < TOLERANCE_L,
        "{rudder_deg}°: advance {:.3} L vs {advance_l} L",
        t.advance_over_l
    );
    assert!(
        (t.tactical_diameter_over_l - tactical_l).abs() < TOLERANCE_L,
        "{rudder_deg}°: tactical diameter {:.3} L vs {tactical_l} L",
        t.tactical_diameter_over_l
    );
    assert_eq!(t.imo_pass, Some(true));
}

#[test]
fn kvlcc2_l7_starboard_35_matches_the_standard_method() {
    check(35.0, 3.35, 3.3);
}

#[test]
fn kvlcc2_l7_port_35_matches_the_standard_method() {
    check(-35.0, 3.3, 3.25);
}

#[test]
fn kvlcc2_l7_is_course_unstable_as_published() {
    // KVLCC2 is the standard example of a course-unstable hull: its bare-hull index is negative
    // (hand value from the coefficients: Y'_v N'_r − N'_v (Y'_r − m' − m'_x) with m' = 2∇/(L²d)).
    let ship = sim("kvlcc2-l7").ship().clone();
    let m = 2.0 * 3.27 / (7.0 * 7.0 * 0.46);
    let x_g = 0.25 / 7.0;
    let hand = -0.315 * (-0.049 - m * x_g) - (-0.137) * (0.083 - m - 0.022);
    let s = ship.linear_stability(1.179).expect("stability");
    for side in [&s.starboard, &s.port] {
        assert!(
            (side.hull_only_index - hand).abs() < 1e-6,
            "{} vs {hand}",
            side.hull_only_index
        );
        assert!(side.hull_only_index < 0.0);
    }
}
