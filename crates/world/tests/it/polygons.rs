//! Polygon keep-outs: the scenario format and its refusals, and the world's exact checks
//! against a brute-force second method (every edge, no grid).

use cgtc_testkit::SplitMix64;
use cgtc_world::land::{segment_segment_distance, Land};
use cgtc_world::{Scenario, TrackPoint, World, WorldError};
use nalgebra::Point2;

const HEAD: &str = r#"Scenario(
    name: "p",
    own_ship: OwnShip(vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0),
    destination: Destination(x_east_m: 0.0, y_north_m: 10000.0, arrival_tolerance_m: 300.0),"#;

fn scenario(polygons: &str, extra: &str) -> Result<Scenario, WorldError> {
    Scenario::from_ron(
        &format!("{HEAD}\n    polygons: [{polygons}],\n{extra}\n)"),
        "test",
    )
}

fn refused(polygons: &str, extra: &str, wanted: &[&str]) {
    let e = scenario(polygons, extra).expect_err("refused").to_string();
    for w in wanted {
        assert!(e.contains(w), "{e}\n  does not say {w:?}");
    }
}

const ISLE: &str = "Polygon(name: \"isle\", points: [(-500.0, 4000.0), (500.0, 4000.0), (500.0, 5000.0), (-500.0, 5000.0)])";

#[test]
fn polygons_are_read_in_metres_and_latitude_longitude_and_closed_rings_are_opened() {
    let s = scenario(ISLE, "").expect("valid");
    assert_eq!(s.polygons.len(), 1);
    assert_eq!(s.polygons[0].points.len(), 4);
    // A ring written closed, as GeoJSON writes it, is opened.
    let closed =
        "Polygon(points: [(-500.0, 4000.0), (500.0, 4000.0), (500.0, 5000.0), (-500.0, 4000.0)])";
    assert_eq!(
        scenario(closed, "").expect("valid").polygons[0]
            .points
            .len(),
        3
    );
    // With a hole.
    let holed = "Polygon(points: [(-900.0, 3000.0), (900.0, 3000.0), (900.0, 6000.0), (-900.0, 6000.0)], holes: [[(-300.0, 4000.0), (300.0, 4000.0), (0.0, 5000.0)]])";
    assert_eq!(
        scenario(holed, "").expect("valid").polygons[0].holes.len(),
        1
    );
    // In latitude/longitude about an origin: 0.01° of latitude is about 1.1 km.
    let geo = Scenario::from_ron(
        r#"Scenario(
    name: "g",
    origin: Some((lat_deg: 50.0, lon_deg: -1.0)),
    own_ship: OwnShip(vessel: "paper-usv", lat_deg: 50.0, lon_deg: -1.0, heading_deg: 0.0),
    destination: Destination(lat_deg: 50.09, lon_deg: -1.0, arrival_tolerance_m: 300.0),
    polygons: [Polygon(name: "bank", lat_lon: [(50.03, -1.005), (50.03, -0.995), (50.04, -0.995), (50.04, -1.005)])],
)"#,
        "geo",
    )
    .expect("valid");
    let p = &s.polygons[0];
    let q = &geo.polygons[0].points;
    assert_eq!(p.points.len(), 4);
    assert!((q[0].1 - 3336.0).abs() < 20.0, "{q:?}");
    assert!((q[1].0 - q[0].0 - 716.0).abs() < 10.0, "{q:?}");
    // Written back as RON and JSON (the metric form), read again the same.
    let again = Scenario::from_ron(&s.to_ron(), "again").expect("round trip");
    assert_eq!(again, s);
    assert_eq!(Scenario::from_json(&s.to_json(), "json").expect("json"), s);
    // A scenario without polygons writes no `polygons` field: the old bytes.
    let plain = Scenario::free_water("paper-usv", 0.0, (0.0, 8000.0));
    assert!(!plain.to_ron().contains("polygons") && !plain.to_json().contains("polygons"));
}

#[test]
fn bad_polygons_are_refused_naming_the_field() {
    refused(
        "Polygon(points: [(0.0, 4000.0), (10.0, 4000.0)])",
        "",
        &["polygons[0].points", "three vertices"],
    );
    refused(
        "Polygon(points: [(0.0, 4000.0), (0.0, 4000.0), (10.0, 4100.0), (-10.0, 4100.0)])",
        "",
        &["polygons[0].points[0]", "repeated"],
    );
    refused(
        "Polygon(points: [(0.0, 4000.0), (1.0e9, 4000.0), (10.0, 4100.0)])",
        "",
        &["polygons[0].points[1].0", "1e7"],
    );
    // A bow-tie crosses itself.
    refused(
        "Polygon(points: [(-500.0, 4000.0), (500.0, 5000.0), (500.0, 4000.0), (-500.0, 5000.0)])",
        "",
        &["polygons[0].points", "simple"],
    );
    // A spike folding back over its own edge.
    refused(
        "Polygon(points: [(-500.0, 4000.0), (500.0, 4000.0), (0.0, 4000.0), (0.0, 5000.0)])",
        "",
        &["polygons[0].points", "simple"],
    );
    refused(
        "Polygon(points: [(-500.0, 4000.0), (500.0, 4000.0), (0.0, 5000.0)], holes: [[(2000.0, 4000.0), (2100.0, 4000.0), (2050.0, 4100.0)]])",
        "",
        &["polygons[0].holes[0]", "inside the outer ring"],
    );
    refused(
        "Polygon(lat_lon: [(50.0, -1.0), (50.1, -1.0), (50.1, -0.9)])",
        "",
        &["polygons[0].lat_lon[0]", "origin"],
    );
    refused(
        "Polygon(points: [(0.0, 1.0), (1.0, 1.0), (1.0, 2.0)], lat_lon: [(50.0, -1.0), (50.1, -1.0), (50.1, -0.9)])",
        "",
        &["polygons[0].lat_lon", "twice"],
    );
    refused(
        "Polygon(name: \"x\")",
        "",
        &["polygons[0].points", "missing"],
    );
    // The start inside an island, the destination within the clearance of one.
    refused(
        "Polygon(name: \"home\", points: [(-100.0, -100.0), (100.0, -100.0), (0.0, 100.0)])",
        "",
        &["start", "inside", "`home`"],
    );
    refused(
        "Polygon(name: \"pier\", points: [(-100.0, 10020.0), (100.0, 10020.0), (0.0, 10500.0)])",
        "    settings: (clearance_m: 50.0),",
        &["destination", "20.0 m", "`pier`", "clearance 50"],
    );
}

/// A brute-force reading of "keeps the clearance": every segment at least `keep` from every
/// edge of every polygon (and meeting none), the first point outside all (a plain ray cast).
fn brute_clear(rings: &[Vec<Vec<Point2<f64>>>], pts: &[Point2<f64>], keep: f64) -> bool {
    let inside = |p: &Point2<f64>, poly: &Vec<Vec<Point2<f64>>>| {
        let mut odd = false;
        for ring in poly {
            for i in 0..ring.len() {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                if (a.y > p.y) != (b.y > p.y) && a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) > p.x
                {
                    odd = !odd;
                }
            }
        }
        odd
    };
    if rings.iter().any(|poly| inside(&pts[0], poly)) {
        return false;
    }
    for w in pts.windows(2) {
        for poly in rings {
            for ring in poly {
                for i in 0..ring.len() {
                    let d = segment_segment_distance(
                        &w[0],
                        &w[1],
                        &ring[i],
                        &ring[(i + 1) % ring.len()],
                    );
                    if d <= 0.0 || d < keep {
                        return false;
                    }
                }
            }
        }
    }
    true
}

/// A random star-shaped polygon (simple by construction) about (cx, cy).
fn star(rng: &mut SplitMix64, cx: f64, cy: f64, size: f64) -> Vec<Point2<f64>> {
    let n = 4 + rng.below(9);
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * (k as f64 + rng.range(-0.3, 0.3)) / n as f64;
            let r = size * rng.range(0.3, 1.0);
            Point2::new(cx + r * a.cos(), cy + r * a.sin())
        })
        .collect()
}

#[test]
fn the_worlds_checks_agree_with_brute_force_on_random_tracks_round_random_polygons() {
    // Seeded: 300 worlds of 1–6 star-shaped islands in a 4 km square, each with 20 random
    // three-segment tracks; the world (grid, bucket 250 m) and the brute force must agree on
    // every track, with the clearance 0 and 60 m. CGTC_POLYGON_CASES raises the count.
    let cases: usize = std::env::var("CGTC_POLYGON_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let mut rng = SplitMix64::new(20_261_224);
    let (mut clear, mut blocked) = (0, 0);
    for _ in 0..cases {
        let n = 1 + rng.below(6);
        let polys: Vec<Vec<Vec<Point2<f64>>>> = (0..n)
            .map(|_| {
                let (x, y) = (rng.range(-2000.0, 2000.0), rng.range(-2000.0, 2000.0));
                let size = rng.range(50.0, 700.0);
                vec![star(&mut rng, x, y, size)]
            })
            .collect();
        for clearance in [0.0, 60.0] {
            let mut text = format!(
                "Scenario(name: \"w\", own_ship: OwnShip(vessel: \"paper-usv\", x_east_m: 5000.0, y_north_m: 5000.0, heading_deg: 0.0), destination: Destination(x_east_m: 9000.0, y_north_m: 9000.0, arrival_tolerance_m: 300.0), settings: (clearance_m: {clearance}), polygons: ["
            );
            for p in &polys {
                let pts: Vec<String> = p[0].iter().map(|v| format!("({}, {})", v.x, v.y)).collect();
                text.push_str(&format!("Polygon(points: [{}]),", pts.join(", ")));
            }
            text.push_str("])");
            // Overlapping islands are fine; a star can come out with a repeated vertex only
            // by accident of rounding (then skip the case).
            let Ok(s) = Scenario::from_ron(&text, "case") else {
                continue;
            };
            let world = World::new(&s, 600.0, 250.0);
            for _ in 0..20 {
                let pts: Vec<Point2<f64>> = (0..4)
                    .map(|_| Point2::new(rng.range(-2500.0, 2500.0), rng.range(-2500.0, 2500.0)))
                    .collect();
                let track: Vec<TrackPoint> = pts
                    .iter()
                    .enumerate()
                    .map(|(i, p)| TrackPoint::new(i as f64 * 100.0, p.x, p.y, 0.0, 0.0))
                    .collect();
                // Heading 0 throughout: a straight chord, whose allowance is the along-track
                // one alone (SAMPLE_ALONG_TRACK_ALLOWANCE_M), added to the clearance.
                let want = brute_clear(
                    &polys,
                    &pts,
                    clearance + cgtc_world::SAMPLE_ALONG_TRACK_ALLOWANCE_M,
                );
                assert_eq!(
                    world.track_is_clear(&track, 0.0, 0.0),
                    want,
                    "{text}\n{pts:?}"
                );
                let m = world.margins(&track);
                let least = m
                    .polygon_distance_m
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(
                    least >= clearance && least > 0.0,
                    want,
                    "margins {least} for {pts:?}"
                );
                if want {
                    clear += 1;
                } else {
                    blocked += 1;
                }
            }
        }
    }
    // Both verdicts are exercised.
    assert!(
        clear > 100 && blocked > 100,
        "{clear} clear, {blocked} blocked"
    );
}

#[test]
fn inside_through_the_grid_agrees_with_a_plain_ray_cast() {
    let mut rng = SplitMix64::new(7);
    for _ in 0..200 {
        let polys: Vec<Vec<Vec<Point2<f64>>>> = (0..3)
            .map(|_| {
                let (x, y) = (rng.range(-1000.0, 1000.0), rng.range(-1000.0, 1000.0));
                let size = rng.range(50.0, 900.0);
                vec![star(&mut rng, x, y, size)]
            })
            .collect();
        let land = Land::new(&polys, rng.range(20.0, 600.0));
        for _ in 0..50 {
            let p = Point2::new(rng.range(-2000.0, 2000.0), rng.range(-2000.0, 2000.0));
            let want = (0..polys.len()).find(|&k| land.inside_polygon(k, &p));
            assert_eq!(land.inside(&p), want, "{p:?}");
        }
    }
}

#[test]
fn a_chart_named_by_a_scenario_becomes_its_polygons() {
    let dir = std::env::temp_dir().join(format!("cgtc-chart-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    // A square island 0.01° on a side north of the start, as a closed GeoJSON ring; a
    // MultiPolygon of two far islands (one near the route, one 100 km off: left out); a Point
    // (a buoy: passed over).
    let chart = r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"name": "isle"}, "geometry": {"type": "Polygon",
         "coordinates": [[[-1.005, 50.03], [-0.995, 50.03], [-0.995, 50.04], [-1.005, 50.04], [-1.005, 50.03]]]}},
        {"type": "Feature", "properties": {}, "geometry": {"type": "MultiPolygon",
         "coordinates": [[[[-1.05, 50.05], [-1.04, 50.05], [-1.04, 50.06]]],
                         [[[0.4, 50.05], [0.41, 50.05], [0.41, 50.06]]]]}},
        {"type": "Feature", "properties": {"name": "buoy"}, "geometry": {"type": "Point", "coordinates": [-1.0, 50.02]}}
    ]}"#;
    std::fs::write(dir.join("land.geojson"), chart).expect("write");
    let text = |chart: &str, origin: &str| {
        format!(
            r#"Scenario(
    name: "c",
    {origin}
    own_ship: OwnShip(vessel: "paper-usv", lat_deg: 50.0, lon_deg: -1.0, heading_deg: 0.0),
    destination: Destination(lat_deg: 50.09, lon_deg: -1.0, arrival_tolerance_m: 300.0),
    settings: (chart: Some("{chart}")),
)"#
        )
    };
    let origin = "origin: Some((lat_deg: 50.0, lon_deg: -1.0)),";
    std::fs::write(dir.join("c.ron"), text("land.geojson", origin)).expect("write");
    // Loaded from the file: the chart is taken from the file's folder.
    let s = Scenario::load(&dir.join("c.ron")).expect("loaded");
    let names: Vec<&str> = s.polygons.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["isle", "chart feature 1 (0)"]);
    assert_eq!(s.polygons[0].points.len(), 4, "the closed ring opened");
    assert!(s.settings.chart.is_none(), "the setting is resolved");
    // Written out, the scenario is self-contained: polygons, no chart.
    let written = s.to_ron();
    assert!(!written.contains("chart:") && written.contains("isle"));
    assert_eq!(Scenario::from_ron(&written, "again").expect("again"), s);
    // Refusals: no origin; a missing file; a file that is not GeoJSON.
    let metric = format!("{HEAD}\n    settings: (chart: Some(\"land.geojson\")),\n)");
    let e = Scenario::from_ron_at(&metric, "no origin", &dir)
        .expect_err("refused")
        .to_string();
    assert!(e.contains("settings.chart") && e.contains("origin"), "{e}");
    let e = Scenario::from_ron_at(&text("none.geojson", origin), "missing", &dir)
        .expect_err("refused")
        .to_string();
    assert!(
        e.contains("settings.chart") && e.contains("none.geojson"),
        "{e}"
    );
    // A ring of two distinct vertices (a line of land) is refused, naming its feature.
    std::fs::write(
        dir.join("line.geojson"),
        r#"{"type": "Feature", "properties": {"name": "mole"}, "geometry": {"type": "Polygon",
            "coordinates": [[[-1.0, 50.03], [-0.99, 50.03], [-1.0, 50.03]]]}}"#,
    )
    .expect("write");
    let e = Scenario::from_ron_at(&text("line.geojson", origin), "line", &dir)
        .expect_err("refused")
        .to_string();
    assert!(e.contains("`mole`") && e.contains("2 distinct"), "{e}");
    std::fs::write(dir.join("bad.geojson"), "{\"type\": \"Topology\"}").expect("write");
    let e = Scenario::from_ron_at(&text("bad.geojson", origin), "bad", &dir)
        .expect_err("refused")
        .to_string();
    assert!(e.contains("FeatureCollection"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_bundled_charts_load_with_their_scenarios() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/geo/");
    for (name, polygons) in [("solent", 3), ("oresund", 2)] {
        let s = Scenario::load(std::path::Path::new(&format!("{root}{name}.ron"))).expect(name);
        assert_eq!(s.polygons.len(), polygons, "{name}");
    }
}

#[test]
fn a_destination_walled_off_by_land_is_refused_naming_the_land() {
    // The start in an atoll's lagoon, the destination beyond it.
    refused(
        "Polygon(name: \"atoll\", points: [(-5000.0, -5000.0), (5000.0, -5000.0), (5000.0, 5000.0), (-5000.0, 5000.0)], holes: [[(-3000.0, -3000.0), (3000.0, -3000.0), (3000.0, 3000.0), (-3000.0, 3000.0)]])",
        "",
        &["cannot be reached", "hole 0", "`atoll`", "start"],
    );
    // A harbour closed by two overlapping breakwaters round the start: no ring holds one end
    // alone, the vertex graph finds no way out.
    refused(
        "Polygon(name: \"west\", points: [(-3000.0, -3000.0), (500.0, -3000.0), (500.0, -2000.0), (-2000.0, -2000.0), (-2000.0, 2000.0), (500.0, 2000.0), (500.0, 3000.0), (-3000.0, 3000.0)]),
         Polygon(name: \"east\", points: [(-500.0, -3000.0), (3000.0, -3000.0), (3000.0, 3000.0), (-500.0, 3000.0), (-500.0, 2000.0), (2000.0, 2000.0), (2000.0, -2000.0), (-500.0, -2000.0)])",
        "",
        &["cannot be reached", "wall it off"],
    );
    // The same breakwaters apart, a 600 m gap at the north: reachable.
    scenario(
        "Polygon(name: \"west\", points: [(-3000.0, -3000.0), (500.0, -3000.0), (500.0, -2000.0), (-2000.0, -2000.0), (-2000.0, 2000.0), (-300.0, 2000.0), (-300.0, 3000.0), (-3000.0, 3000.0)]),
         Polygon(name: \"east\", points: [(-500.0, -3000.0), (3000.0, -3000.0), (3000.0, 3000.0), (300.0, 3000.0), (300.0, 2000.0), (2000.0, 2000.0), (2000.0, -2000.0), (-500.0, -2000.0)])",
        "",
    )
    .expect("a way out through the gap");
}
