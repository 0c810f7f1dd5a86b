//! Seeded fields of polygon islands, for the tests, `cargo xtask generate-polygon-fields` and
//! the benchmarks: the own ship at the origin, the destination 5–12 km away on any bearing,
//! 2–12 islands between them (10–90 % along the way, up to 35 % of it across), each one of
//!
//! * a **convex** island: 5–12 vertices at jittered even angles on an ellipse (axes 0.5–1 of its
//!   size, turned at random) — every such polygon is convex;
//! * a **star**: 6–14 vertices at jittered even angles, radii alternating between the size and
//!   0.35–0.7 of it — concave, and simple because star-shaped about its centre;
//! * a **bay**: an annulus sector of 120–270° (a C whose mouth faces any way) — concave, with a
//!   pocket the search can run into.
//!
//! Island sizes 150 m to 9 % of the way; every island's bounding circle keeps the clearance
//! twice over and 150 m from every other's (so no two touch and no passage closes), and the
//! cell radius and the clearance from the start and the destination. Start headings: seven in
//! ten within 90° of the destination's bearing, the rest uniform. Vertices are rounded to 0.1 m
//! (the field is checked on the numbers it writes). Written with `sin`/`cos`: the same bytes
//! on one platform, not promised across platforms.

use crate::SplitMix64;

/// The fields' clearance (m).
pub const POLYGON_FIELD_CLEARANCE_M: f64 = 50.0;

/// Room between an island's bounding circle (plus the clearance) and the start or the
/// destination (m): one cell radius of the bundled library.
const END_ROOM_M: f64 = 600.0;

fn tenth(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

/// One island: its kind, centre, bounding radius and vertices.
struct Island {
    kind: &'static str,
    x: f64,
    y: f64,
    r: f64,
    points: Vec<(f64, f64)>,
}

fn island(rng: &mut SplitMix64, x: f64, y: f64, size: f64) -> Island {
    let tau = std::f64::consts::TAU;
    let pick = rng.uniform();
    // n increasing angles round a turn: evenly spread, each jittered by under a third of the
    // spacing (so no two come close and their order holds).
    let angles = |n: usize, rng: &mut SplitMix64| -> Vec<f64> {
        let base = rng.range(0.0, tau);
        (0..n)
            .map(|k| base + tau * (k as f64 + rng.range(-0.3, 0.3)) / n as f64)
            .collect()
    };
    let (kind, pts): (&'static str, Vec<(f64, f64)>) = if pick < 0.4 {
        let n = 5 + rng.below(8);
        let (ax, ay) = (size * rng.range(0.5, 1.0), size * rng.range(0.5, 1.0));
        let turn = rng.range(0.0, tau);
        let (s, c) = turn.sin_cos();
        let pts = angles(n, rng)
            .into_iter()
            .map(|a| {
                let (px, py) = (ax * a.cos(), ay * a.sin());
                (x + c * px - s * py, y + s * px + c * py)
            })
            .collect();
        ("convex", pts)
    } else if pick < 0.75 {
        let n = 2 * (3 + rng.below(5));
        let inner = rng.range(0.35, 0.7);
        let pts = angles(n, rng)
            .into_iter()
            .enumerate()
            .map(|(k, a)| {
                let r = if k % 2 == 0 { size } else { size * inner };
                (x + r * a.cos(), y + r * a.sin())
            })
            .collect();
        ("star", pts)
    } else {
        let span = rng.range(120.0, 270.0).to_radians();
        let start = rng.range(0.0, tau);
        let width = rng.range(0.3, 0.5);
        let n = 8 + rng.below(8);
        let mut pts = Vec::with_capacity(2 * n);
        for k in 0..=n {
            let a = start + span * k as f64 / n as f64;
            pts.push((x + size * a.cos(), y + size * a.sin()));
        }
        for k in (0..=n).rev() {
            let a = start + span * k as f64 / n as f64;
            let r = size * (1.0 - width);
            pts.push((x + r * a.cos(), y + r * a.sin()));
        }
        ("bay", pts)
    };
    let points: Vec<(f64, f64)> = pts.into_iter().map(|(a, b)| (tenth(a), tenth(b))).collect();
    Island {
        kind,
        x,
        y,
        r: size,
        points,
    }
}

/// Field `k` (from 0) of the stream seeded `seed`: its name and its scenario text (RON).
pub fn polygon_field(seed: u64, k: usize) -> (String, String) {
    let mut rng = SplitMix64::new(seed ^ (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let bearing = rng.range(0.0, 360.0);
    let len = rng.range(5000.0, 12_000.0);
    let (ux, uy) = (bearing.to_radians().sin(), bearing.to_radians().cos());
    let (dx, dy) = (tenth(ux * len), tenth(uy * len));
    let heading = if rng.uniform() < 0.7 {
        tenth((bearing + rng.range(-90.0, 90.0)).rem_euclid(360.0)) % 360.0
    } else {
        tenth(rng.range(0.0, 360.0)) % 360.0
    };
    let n = 2 + rng.below(11);
    let c = POLYGON_FIELD_CLEARANCE_M;
    let mut islands: Vec<Island> = Vec::new();
    let mut tries = 0;
    while islands.len() < n && tries < 2000 {
        tries += 1;
        let along = rng.range(0.1, 0.9) * len;
        let across = rng.range(-0.35, 0.35) * len;
        let size = rng.range(150.0, (0.09 * len).max(151.0));
        let (x, y) = (ux * along + uy * across, uy * along - ux * across);
        let dist = |px: f64, py: f64| ((x - px).powi(2) + (y - py).powi(2)).sqrt();
        let ends = dist(0.0, 0.0) > size + c + END_ROOM_M && dist(dx, dy) > size + c + END_ROOM_M;
        let apart = islands
            .iter()
            .all(|o| dist(o.x, o.y) > size + o.r + 2.0 * c + 150.0);
        if ends && apart {
            islands.push(island(&mut rng, x, y, size));
        }
    }
    let name = format!("polygons-{seed}-{k:04}");
    let kinds: Vec<&str> = islands.iter().map(|i| i.kind).collect();
    let mut text = format!(
        "// generated by cgtc_testkit::polygon_field (seed {seed}, field {k}), do not edit\n// {name}: {} islands ({}), destination {len:.0} m away, start heading {heading:.1}°.\nScenario(\n    name: \"{name}\",\n    description: \"Seeded polygon field {k:04}\",\n    own_ship: OwnShip(vessel: \"paper-usv\", x_east_m: 0.0, y_north_m: 0.0, heading_deg: {heading:.1}, domain_radius_m: Some(600.0)),\n    destination: Destination(x_east_m: {dx:.1}, y_north_m: {dy:.1}, arrival_tolerance_m: 300.0),\n    polygons: [\n",
        islands.len(),
        kinds.join(", ")
    );
    for (i, isl) in islands.iter().enumerate() {
        let pts: Vec<String> = isl
            .points
            .iter()
            .map(|(x, y)| format!("({x:.1}, {y:.1})"))
            .collect();
        text.push_str(&format!(
            "        Polygon(name: \"{}{i}\", points: [{}]),\n",
            isl.kind,
            pts.join(", ")
        ));
    }
    text.push_str(&format!(
        "    ],\n    settings: (clearance_m: {c:.1}),\n)\n"
    ));
    (name, text)
}

/// A long coast of `n` vertices (at least 4): land south of a wavy line 40 km long (waves of
/// 300, 100 and 30 m on periods of 4.4 km, 610 m and 82 m), with a headland rising 4 km at its
/// middle; the own ship 3 km north of the mean line at its west end, bound for the east end,
/// the headland across the way. For the checks' and the search's cost on a coastline of many
/// short edges (20 000 vertices: 2 m apart).
pub fn coast_scenario(n: usize) -> String {
    let n = n.max(4);
    let mut ring = String::new();
    for k in 0..n - 2 {
        let x = -20_000.0 + 40_000.0 * k as f64 / (n - 3) as f64;
        let y = 4000.0 * (-(x / 3000.0) * (x / 3000.0)).exp()
            + 300.0 * (x / 700.0).sin()
            + 100.0 * (x / 97.0).sin()
            + 30.0 * (x / 13.0).sin();
        ring.push_str(&format!("({x:.2}, {y:.2}), "));
    }
    ring.push_str("(20000.0, -5000.0), (-20000.0, -5000.0)");
    format!(
        "Scenario(\n    name: \"coast-{n}\",\n    own_ship: OwnShip(vessel: \"paper-usv\", x_east_m: -18000.0, y_north_m: 3000.0, heading_deg: 90.0),\n    destination: Destination(x_east_m: 18000.0, y_north_m: 3000.0, arrival_tolerance_m: 300.0),\n    polygons: [Polygon(name: \"coast\", points: [{ring}])],\n)\n"
    )
}
