//! A ship domain grazed by 1 m, between two samples: the exact check sees it, by geometry.

use cgtc_planner::{MovingShip, TrackPoint, World};

/// The own track: straight north from the origin at 6 m/s, sampled only every 100 s.
fn coarse_track() -> Vec<TrackPoint> {
    (0..=3)
        .map(|k| TrackPoint::new(100.0 * f64::from(k), 0.0, 600.0 * f64::from(k), 0.0, 0.0))
        .collect()
}

fn world_with_ship_at(x_east_m: f64) -> World {
    let mut s = crate::free(0.0, (0.0, 5000.0));
    s.ships.push(MovingShip {
        name: "anchored".into(),
        x_east_m,
        y_north_m: 300.0,
        course_deg: 90.0,
        speed_mps: 0.0,
        domain_radius_m: 900.0,
        behaviour: Default::default(),
    });
    World::new(&s, 600.0, 600.0)
}

#[test]
fn a_domain_grazed_by_one_metre_between_samples_is_not_clear() {
    // The own line passes the anchored ship at exactly its x offset (at y = 300 m, t = 50 s,
    // halfway between the samples at 0 and 100 s); the domains need 600 + 900 = 1500 m. At the
    // samples the distance is √(d² + 300²) > 1529 m, so a sampled check would pass both.
    let track = coarse_track();
    assert!(!world_with_ship_at(1499.0).track_is_clear(&track, 0.0, 0.0));
    assert!(world_with_ship_at(1501.0).track_is_clear(&track, 0.0, 0.0));
    let sampled_min = (1499.0_f64).hypot(300.0);
    assert!(sampled_min > 1500.0);
}
