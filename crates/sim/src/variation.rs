//! Seeded variations of a scenario's sea for studies of the loop (`cgtc evaluate --simulate
//! --current MPS`): a current of a given speed from a seeded direction, known or not, and the
//! own ship's position fixes with errors; and a crowded sea of any number of ships crossing the
//! own ship's route (the benchmarks' table over 1–20 ships).

use cgtc_mmg::frame::{deg_to_rad, heading_unit, wrap_180_deg};
use cgtc_world::{segment_point_distance, Behaviour, Current, MovingShip, Scenario};
use nalgebra::{Point2, Vector2};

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

/// `scenario` with every ship planning for itself ([`Behaviour::Planner`]), bound for a
/// destination on its course beyond the own ship's track: as far along its course as it sails
/// in 1.2 × the own ship's straight run to its destination (at `own_speed_mps`), and at least
/// 3 km beyond the point of its course nearest the own ship's straight route; arrival
/// tolerance 300 m.
pub fn with_planners(scenario: &Scenario, own_speed_mps: f64) -> Scenario {
    let mut s = scenario.clone();
    let a = Point2::new(s.own_ship.x_east_m, s.own_ship.y_north_m);
    let b = Point2::new(s.destination.x_east_m, s.destination.y_north_m);
    let run_s = (b - a).norm() / own_speed_mps;
    for sh in &mut s.ships {
        let p = Point2::new(sh.x_east_m, sh.y_north_m);
        let u = heading_unit(deg_to_rad(sh.course_deg));
        // The distance along the course to the point nearest the route (sampled finely: the
        // route is a segment, the course a ray).
        let nearest_along = (0..=400)
            .map(|k| 100.0 * k as f64)
            .min_by(|x, y| {
                let dx = segment_point_distance(&a, &b, &(p + u * *x)).0;
                let dy = segment_point_distance(&a, &b, &(p + u * *y)).0;
                dx.total_cmp(&dy)
            })
            .unwrap_or(0.0);
        let along = (1.2 * sh.speed_mps * run_s).max(nearest_along + 3000.0);
        let d = p + u * along;
        sh.behaviour = Behaviour::Planner {
            destination: cgtc_world::Destination {
                x_east_m: (d.x * 10.0).round() / 10.0,
                y_north_m: (d.y * 10.0).round() / 10.0,
                arrival_tolerance_m: 300.0,
            },
        };
    }
    s
}

/// The crowded sea's route: the own ship from the origin heading north to 24 km north.
pub const CROWDED_ROUTE_M: f64 = 24_000.0;

/// A free-water scenario of `n` ships, each on a collision course with the own ship (sailing
/// north at `own_speed_mps` from the origin to [`CROWDED_ROUTE_M`]): ship j would be within
/// 0–300 m of the own ship (seeded, uniform) when the own ship reaches a point of the route
/// uniform in 4–20 km, coming from a course uniform over the circle but for the 30° either side
/// of the own ship's (no ship overtaken or overtaking along the route), at 3–8 m/s; domains of
/// 600 m for every ship. A draw whose start lies within 3 km of the own ship or within a
/// domain sum of another ship's start is drawn again. Seeded by `seed`: the same scenario
/// every time.
pub fn crowded(n: usize, own_speed_mps: f64, seed: u64) -> Scenario {
    let mut s = Scenario::free_water("paper-usv", 0.0, (0.0, CROWDED_ROUTE_M));
    s.name = format!("crowded-{n}-{seed}");
    s.own_ship.domain_radius_m = Some(600.0);
    let mut rng = Rng::new(seed ^ 0x6372_6F77_6465_6421);
    rng.next_u64();
    let own_v = Vector2::new(0.0, own_speed_mps);
    while s.ships.len() < n {
        let y_meet = 4000.0 + 16_000.0 * rng.uniform();
        let t_meet = y_meet / own_speed_mps;
        let off = 300.0 * (2.0 * rng.uniform() - 1.0);
        let course = 30.0 + 300.0 * rng.uniform();
        let speed = 3.0 + 5.0 * rng.uniform();
        let v = heading_unit(deg_to_rad(course)) * speed;
        // Abeam of the meeting point by `off`, across the relative velocity.
        let w = v - own_v;
        let across = Vector2::new(w.y, -w.x) / w.norm();
        let meet = Point2::new(0.0, y_meet) + across * off;
        let start = meet - v * t_meet;
        let far_from_own = start.coords.norm() > 3000.0;
        let clear_of_others = s
            .ships
            .iter()
            .all(|o| (Point2::new(o.x_east_m, o.y_north_m) - start).norm() > 1200.0);
        if far_from_own && clear_of_others {
            s.ships.push(MovingShip {
                name: format!("s{}", s.ships.len()),
                x_east_m: (start.x * 10.0).round() / 10.0,
                y_north_m: (start.y * 10.0).round() / 10.0,
                course_deg: (wrap_180_deg(course) * 10.0).round() / 10.0,
                speed_mps: (speed * 100.0).round() / 100.0,
                domain_radius_m: 600.0,
                behaviour: Default::default(),
            });
        }
    }
    s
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

    #[test]
    fn a_crowded_sea_has_its_ships_on_collision_courses_and_is_seeded() {
        let s = crowded(10, 6.0, 2);
        assert_eq!(s, crowded(10, 6.0, 2));
        assert_eq!(s.ships.len(), 10);
        s.validate("t").expect("valid");
        for sh in &s.ships {
            // The closest approach of the straight lines: within the 300 m drawn (plus the
            // rounding of the written start), at a time the own ship is 4–20 km up the route.
            let p = Vector2::new(sh.x_east_m, sh.y_north_m);
            let w = heading_unit(deg_to_rad(sh.course_deg)) * sh.speed_mps - Vector2::new(0.0, 6.0);
            let t = -p.dot(&w) / w.norm_squared();
            let d = (p + w * t).norm();
            assert!(d <= 301.0, "{sh:?}: {d} m");
            assert!(
                (4000.0 / 6.0 - 1.0..=20_000.0 / 6.0 + 1.0).contains(&t),
                "{t} s"
            );
        }
    }
}
