//! Scenarios in latitude/longitude and plans as GeoJSON.

use cgtc_planner::{
    plan_geojson, plan_with, GeoFrame, LatLon, PlanError, PlannerKind, Scenario, TrackPoint,
};
use serde_json::Value;

fn channel_crossing_text() -> String {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/geo/channel-crossing.ron"
    );
    std::fs::read_to_string(path).expect("the bundled geographic example")
}

/// A scenario in latitude/longitude around `origin`, with obstacles on a grid of `span_m`.
fn spread(origin: LatLon, span_m: f64) -> (String, Vec<LatLon>) {
    let frame = GeoFrame::new(origin).expect("frame");
    let mut obstacles = String::new();
    let mut points = Vec::new();
    for i in -2..=2 {
        for j in -2..=2 {
            if i == 0 && j == 0 {
                continue;
            }
            // Positions off any round value, so that nothing is exact by accident.
            let x = span_m / 4.0 * f64::from(i) + 13.7;
            let y = span_m / 4.0 * f64::from(j) - 7.9;
            let p = frame.to_latlon(x, y).expect("latlon");
            obstacles.push_str(&format!(
                "Obstacle(lat_deg: {}, lon_deg: {}, radius_m: 100.0),",
                p.lat_deg, p.lon_deg
            ));
            points.push(p);
        }
    }
    let text = format!(
        "Scenario(name: \"spread\", origin: Some((lat_deg: {}, lon_deg: {})),
          own_ship: OwnShip(vessel: \"paper-usv\", lat_deg: {}, lon_deg: {}, heading_deg: 0.0),
          destination: Destination(x_east_m: 3000.0, y_north_m: 3000.0, arrival_tolerance_m: 300.0),
          obstacles: [{obstacles}])",
        origin.lat_deg, origin.lon_deg, origin.lat_deg, origin.lon_deg
    );
    (text, points)
}

/// The distance between two nearby points (m), from the local radii of curvature of WGS84 —
/// a formula independent of the projection under test.
fn near_distance_m(a: LatLon, b: LatLon) -> f64 {
    let (a_m, f) = (6_378_137.0_f64, 1.0 / 298.257_223_563);
    let e2 = f * (2.0 - f);
    let s2 = a.lat_deg.to_radians().sin().powi(2);
    let m = a_m * (1.0 - e2) / (1.0 - e2 * s2).powf(1.5);
    let n = a_m / (1.0 - e2 * s2).sqrt();
    let dn = m * (b.lat_deg - a.lat_deg).to_radians();
    let de = n * a.lat_deg.to_radians().cos() * (b.lon_deg - a.lon_deg).to_radians();
    dn.hypot(de)
}

#[test]
fn a_latitude_longitude_scenario_round_trips_within_a_millimetre_over_50_km() {
    for origin in [
        LatLon {
            lat_deg: 50.3,
            lon_deg: -1.0,
        },
        LatLon {
            lat_deg: -41.3,
            lon_deg: 174.8,
        },
        LatLon {
            lat_deg: 1.2,
            lon_deg: 103.8,
        },
    ] {
        let (text, points) = spread(origin, 50_000.0);
        let s = Scenario::from_ron(&text, "spread").expect("valid");
        let frame = GeoFrame::new(origin).expect("frame");
        let mut worst: f64 = 0.0;
        for (ob, p) in s.obstacles.iter().zip(&points) {
            let back = frame.to_latlon(ob.x_east_m, ob.y_north_m).expect("back");
            worst = worst.max(near_distance_m(*p, back));
        }
        assert!(worst < 1e-3, "{origin:?}: {worst} m");
        // The metric scenario written out and read again is the same scenario (the origin is
        // kept, the positions are now metres): exactly through JSON, to RON's float text
        // (which is not always the shortest round-trip form, a last-digit difference) through RON.
        let json = Scenario::from_json(&s.to_json(), "json").expect("valid");
        assert_eq!(json, s);
        let again = Scenario::from_ron(&s.to_ron(), "again").expect("valid");
        assert_eq!(again.origin, s.origin);
        for (a, b) in again.obstacles.iter().zip(&s.obstacles) {
            assert!((a.x_east_m - b.x_east_m).hypot(a.y_north_m - b.y_north_m) < 1e-9);
        }
    }
}

#[test]
fn geographic_headings_are_true_and_become_the_planes() {
    let s = Scenario::from_ron(&channel_crossing_text(), "channel").expect("valid");
    let frame = GeoFrame::new(s.origin.expect("origin")).expect("frame");
    // The ship from starboard sails 270° true at 50.354° N, 0.9316° W: on the plane its course
    // differs by the meridian convergence, about Δλ·sin φ = 0.068° · 0.77 ≈ 0.05°.
    let p = LatLon {
        lat_deg: 50.3540,
        lon_deg: -0.9316,
    };
    let expect = frame.grid_heading_deg(p, 270.0).expect("grid");
    assert!((s.ships[0].course_deg - expect).abs() < 1e-12);
    let convergence = s.ships[0].course_deg - 270.0;
    assert!(
        convergence.abs() > 0.03 && convergence.abs() < 0.08,
        "{convergence}"
    );
    // The own ship starts at the origin, where true and grid north agree.
    assert!(s.own_ship.heading_deg.abs() < 1e-12);
    assert!(s.own_ship.x_east_m.abs() < 1e-6 && s.own_ship.y_north_m.abs() < 1e-6);
}

fn field_of(e: impl Into<PlanError>) -> String {
    match e.into() {
        PlanError::World(cgtc_planner::WorldError::InvalidField { field, .. }) => field,
        other => panic!("expected a field error, got {other}"),
    }
}

#[test]
fn geographic_mistakes_name_their_field() {
    let base = "Scenario(name: \"x\", ORIGIN own_ship: OwnShip(vessel: \"paper-usv\", OWN heading_deg: 0.0),
        destination: Destination(x_east_m: 0.0, y_north_m: 5000.0, arrival_tolerance_m: 300.0))";
    let case = |origin: &str, own: &str| {
        let text = base.replace("ORIGIN", origin).replace("OWN", own);
        Scenario::from_ron(&text, "t").map(|_| ()).map_err(field_of)
    };
    let origin = "origin: Some((lat_deg: 10.0, lon_deg: 20.0)),";
    // Latitude/longitude without an origin.
    assert_eq!(
        case("", "lat_deg: 10.0, lon_deg: 20.0,"),
        Err("own_ship.lat_deg".into())
    );
    // Both forms at once.
    assert_eq!(
        case(
            origin,
            "x_east_m: 0.0, y_north_m: 0.0, lat_deg: 10.0, lon_deg: 20.0,"
        ),
        Err("own_ship.lat_deg".into())
    );
    // Half of each.
    assert_eq!(
        case(origin, "lat_deg: 10.0,"),
        Err("own_ship.lon_deg".into())
    );
    assert_eq!(case("", "x_east_m: 0.0,"), Err("own_ship.y_north_m".into()));
    // Neither.
    assert_eq!(case("", ""), Err("own_ship.x_east_m".into()));
    // Out of range.
    assert_eq!(
        case(origin, "lat_deg: 95.0, lon_deg: 20.0,"),
        Err("own_ship.lat_deg".into())
    );
    assert_eq!(
        case(
            "origin: Some((lat_deg: 10.0, lon_deg: 200.0)),",
            "x_east_m: 0.0, y_north_m: 0.0,"
        ),
        Err("origin".into())
    );
    // Too far from the origin for the flat plane: 1° of latitude is 111 km.
    assert_eq!(
        case(origin, "lat_deg: 11.0, lon_deg: 20.0,"),
        Err("own_ship.lat_deg".into())
    );
    assert_eq!(
        case(origin, "x_east_m: 0.0, y_north_m: 95000.0,"),
        Err("own_ship.x_east_m".into())
    );
    // And the accepted forms.
    assert_eq!(case(origin, "lat_deg: 10.01, lon_deg: 20.0,"), Ok(()));
    assert_eq!(case(origin, "x_east_m: 0.0, y_north_m: 0.0,"), Ok(()));
    assert_eq!(case("", "x_east_m: 0.0, y_north_m: 0.0,"), Ok(()));
}

/// RFC 7946's rules for what this writer emits, checked independently of it: a
/// FeatureCollection of Features, each with a geometry of a known type, positions of two
/// numbers within the WGS84 ranges, LineStrings of two or more positions, Polygon rings closed,
/// of four or more positions, exterior rings counterclockwise (§3.1.6), properties objects.
fn rfc7946_violations(doc: &Value) -> Vec<String> {
    let mut out = Vec::new();
    if doc["type"] != "FeatureCollection" {
        out.push("not a FeatureCollection".into());
    }
    let Some(features) = doc["features"].as_array() else {
        return vec!["no features array".into()];
    };
    let position = |p: &Value, out: &mut Vec<String>| -> Option<(f64, f64)> {
        let a = p.as_array()?;
        let (lon, lat) = (a.first()?.as_f64()?, a.get(1)?.as_f64()?);
        if a.len() != 2 || !(-180.0..=180.0).contains(&lon) || !(-90.0..=90.0).contains(&lat) {
            out.push(format!("bad position {p}"));
        }
        Some((lon, lat))
    };
    for (i, f) in features.iter().enumerate() {
        if f["type"] != "Feature" || !f["properties"].is_object() {
            out.push(format!("feature {i}: not a Feature with properties"));
        }
        let g = &f["geometry"];
        let coords = &g["coordinates"];
        match g["type"].as_str() {
            Some("Point") => {
                if position(coords, &mut out).is_none() {
                    out.push(format!("feature {i}: bad point"));
                }
            }
            Some("LineString") => {
                let n = coords.as_array().map_or(0, Vec::len);
                if n < 2 {
                    out.push(format!("feature {i}: LineString of {n} positions"));
                }
                for p in coords.as_array().into_iter().flatten() {
                    if position(p, &mut out).is_none() {
                        out.push(format!("feature {i}: bad position"));
                    }
                }
            }
            Some("Polygon") => {
                for (k, ring) in coords.as_array().into_iter().flatten().enumerate() {
                    let pts: Vec<(f64, f64)> = ring
                        .as_array()
                        .into_iter()
                        .flatten()
                        .filter_map(|p| position(p, &mut out))
                        .collect();
                    if pts.len() < 4 || pts.first() != pts.last() {
                        out.push(format!("feature {i} ring {k}: not closed or too short"));
                    }
                    // Shoelace: positive area is counterclockwise.
                    let area: f64 = pts
                        .windows(2)
                        .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
                        .sum();
                    if k == 0 && area <= 0.0 {
                        out.push(format!("feature {i}: exterior ring not counterclockwise"));
                    }
                }
            }
            other => out.push(format!("feature {i}: geometry type {other:?}")),
        }
    }
    out
}

#[test]
fn the_geojson_of_a_geographic_plan_is_valid_and_lies_on_the_plan() {
    let s = Scenario::from_ron(&channel_crossing_text(), "channel").expect("valid");
    let lib = std::sync::Arc::new(crate::lib());
    let plan = plan_with(PlannerKind::Search, s.clone(), lib.clone(), "channel").expect("plans");
    assert_eq!(
        plan.status,
        cgtc_planner::Status::Reached,
        "{}",
        plan.reason
    );
    let doc = plan_geojson(&plan, &s, 600.0).expect("geojson");
    assert_eq!(rfc7946_violations(&doc), Vec::<String>::new());
    // The track's positions are the plan's track points, back on the ellipsoid to 1 mm.
    let frame = GeoFrame::new(s.origin.expect("origin")).expect("frame");
    let track = doc["features"]
        .as_array()
        .and_then(|f| f.iter().find(|f| f["properties"]["kind"] == "track"))
        .expect("a track");
    let coords = track["geometry"]["coordinates"].as_array().expect("coords");
    let points: Vec<&TrackPoint> = plan.steps.iter().flat_map(|s| s.track.iter()).collect();
    assert_eq!(coords.len(), points.len());
    assert_eq!(
        track["properties"]["t_s"].as_array().map(Vec::len),
        Some(points.len())
    );
    for (c, p) in coords.iter().zip(&points) {
        let q = LatLon {
            lon_deg: c[0].as_f64().expect("lon"),
            lat_deg: c[1].as_f64().expect("lat"),
        };
        let (x, y) = frame.to_plane(q).expect("plane");
        assert!(
            (x - p.x_east_m).hypot(y - p.y_north_m) < 2e-3,
            "{x} {y} vs {p:?}"
        );
    }
    // One cell end per step, every obstacle and ship present.
    let kinds: Vec<&str> = doc["features"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|f| f["properties"]["kind"].as_str())
        .collect();
    let count = |k: &str| kinds.iter().filter(|x| **x == k).count();
    assert_eq!(count("cell_end"), plan.steps.len());
    assert_eq!(count("obstacle"), s.obstacles.len());
    assert_eq!(count("ship_track"), s.ships.len());
    assert_eq!(count("ship_domain"), 2 * s.ships.len());
}

#[test]
fn a_metric_plan_says_its_geojson_is_not_wgs84_and_the_antimeridian_is_refused() {
    let s = cgtc_planner::bundled_scenario("small-obstacle").expect("bundled");
    let lib = std::sync::Arc::new(crate::lib());
    let plan = plan_with(PlannerKind::Step, s.clone(), lib.clone(), "small").expect("plans");
    let doc = plan_geojson(&plan, &s, 600.0).expect("geojson");
    assert!(doc["cgtc_frame"]
        .as_str()
        .is_some_and(|t| t.contains("not WGS84")));
    // The same plan placed on the antimeridian: refused, not written wrong.
    let mut geo = s.clone();
    geo.origin = Some(LatLon {
        lat_deg: -16.0,
        lon_deg: 179.999,
    });
    match plan_geojson(&plan, &geo, 600.0) {
        Err(PlanError::World(cgtc_planner::WorldError::Infeasible { message, .. })) => {
            assert!(message.contains("antimeridian"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_plans_replay_holds_the_planned_track_and_every_ship_on_its_course() {
    use cgtc_planner::replay::plan_replay;
    let scenario = cgtc_planner::bundled_scenario("three-ships").expect("bundled");
    let plan = plan_with(
        PlannerKind::Search,
        scenario.clone(),
        std::sync::Arc::new(cgtc_cells::default_library().expect("library")),
        "three-ships",
    )
    .expect("plan");
    let r = plan_replay(&plan, &scenario, 600.0);
    let own: Vec<&TrackPoint> = plan.steps.iter().flat_map(|s| s.track.iter()).collect();
    assert_eq!(r.bodies.len(), 1 + scenario.ships.len());
    assert_eq!(r.bodies[0].track.len(), own.len());
    assert!(r.bodies[0]
        .track
        .iter()
        .zip(&own)
        .all(|(a, b)| a.t_s == b.t_s && a.x_east_m == b.x_east_m && a.y_north_m == b.y_north_m));
    // Each ship where its course and speed put it, worked out here from the scenario.
    for (j, sh) in scenario.ships.iter().enumerate() {
        let (s, c) = sh.course_deg.to_radians().sin_cos();
        for q in &r.bodies[j + 1].track {
            let x = sh.x_east_m + sh.speed_mps * q.t_s * s;
            let y = sh.y_north_m + sh.speed_mps * q.t_s * c;
            assert!((q.x_east_m - x).hypot(q.y_north_m - y) < 1e-6);
        }
        assert_eq!(r.bodies[j + 1].domain_m, sh.domain_radius_m);
    }
    // One mark per cell at its end; the encounter's story for every ship the judge reports.
    assert_eq!(r.marks.len(), plan.steps.len());
    for e in &plan.encounters {
        let name = &scenario.ships[e.ship].name;
        assert!(r
            .events
            .iter()
            .any(|h| h.kind == "cpa" && h.text.starts_with(&format!("{name}: closest approach"))));
    }
    assert!(r.events.windows(2).all(|w| w[0].t_s <= w[1].t_s));
}
