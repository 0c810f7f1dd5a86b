//! Seeded variations of a scenario's sea for studies of the loop (`cgtc evaluate --simulate
//! --current MPS`): a current of a given speed from a seeded direction, known or not, and the
//! own ship's position fixes with errors.

use cgtc_world::{Current, Scenario};

use crate::sense::Rng;

/// `scenario` in a uniform current of `speed_mps` setting toward a direction uniform in
/// [0°, 360°) drawn from `seed` and the scenario's name (so each scenario of a batch gets its
/// own direction, the same on every run), `known` to the planner or not; the own ship's fixes
/// with errors of `own_sigma_m` per coordinate. Returns the scenario and the direction the
/// current sets toward (deg, clockwise from north).
pub fn with_current(
    scenario: &Scenario,
    speed_mps: f64,
    known: bool,
    own_sigma_m: f64,
    seed: u64,
) -> (Scenario, f64) {
    // FNV-1a of the name: a scenario's own stream, independent of the batch's order.
    let name_hash = scenario
        .name
        .bytes()
        .fold(0xCBF2_9CE4_8422_2325u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01B3)
        });
    let mut rng = Rng::new(seed ^ name_hash);
    rng.next_u64();
    let toward_deg = (360.0 * rng.uniform()).rem_euclid(360.0);
    let u = cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(toward_deg));
    let mut s = scenario.clone();
    let c = Current::known(speed_mps * u.x, speed_mps * u.y);
    s.settings.current = if known { c } else { c.unknown() };
    s.settings.simulation.sensing.own_position_sigma_m = own_sigma_m;
    (s, toward_deg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_current_is_seeded_of_the_speed_given_and_valid() {
        let s = cgtc_world::Scenario::free_water("paper-usv", 0.0, (0.0, 10000.0));
        let (a, d) = with_current(&s, 1.0, false, 10.0, 5);
        assert_eq!(a, with_current(&s, 1.0, false, 10.0, 5).0);
        assert_ne!(d, with_current(&s, 1.0, false, 10.0, 6).1);
        let c = a.settings.current;
        assert!((c.speed_mps() - 1.0).abs() < 1e-12 && !c.known);
        // The components point where the direction says: east = sin, north = cos.
        let d_rad = d.to_radians();
        assert!((c.east_mps - d_rad.sin()).abs() < 1e-12);
        assert!((c.north_mps - d_rad.cos()).abs() < 1e-12);
        assert_eq!(a.settings.simulation.sensing.own_position_sigma_m, 10.0);
        a.validate("t").expect("valid");
    }
}
