//! The checks of a scenario's polygons: each ring's fields (vertices, coordinates, no repeated
//! vertex), each polygon simple (no two edges meet but neighbours at their shared vertex, holes
//! inside the outer ring), and the start and destination outside every polygon grown by the
//! clearance.

use nalgebra::Point2;

use super::check::Check;
use super::{Polygon, Scenario};
use crate::error::WorldError;
use crate::land::{segments_intersect, Land};

/// Most vertices of all polygons together: a coastline extract of a strait holds some
/// thousands; this bounds memory and the edge grid.
pub const MAX_POLYGON_VERTICES: usize = 1_000_000;

/// Field by field: vertices per ring, coordinates, no vertex repeated in a row, the total.
pub(super) fn check_fields(c: &Check<'_>, polygons: &[Polygon]) -> Result<(), WorldError> {
    let mut total = 0usize;
    for (i, p) in polygons.iter().enumerate() {
        for (r, ring) in std::iter::once(&p.points).chain(&p.holes).enumerate() {
            let at = if r == 0 {
                format!("polygons[{i}].points")
            } else {
                format!("polygons[{i}].holes[{}]", r - 1)
            };
            if ring.len() < 3 {
                return Err(c.err(
                    at,
                    ring.len() as f64,
                    "a ring needs at least three vertices",
                ));
            }
            total += ring.len();
            for (k, &(x, y)) in ring.iter().enumerate() {
                // The field's name is formed only for an error (a coastline has many vertices).
                let fine = |v: f64| v.is_finite() && v.abs() <= super::MAX_COORDINATE_M;
                if !fine(x) {
                    c.coordinate(format!("{at}[{k}].0 (x_east_m)"), x)?;
                }
                if !fine(y) {
                    c.coordinate(format!("{at}[{k}].1 (y_north_m)"), y)?;
                }
                let (nx, ny) = ring[(k + 1) % ring.len()];
                if (nx, ny) == (x, y) {
                    return Err(c.err(
                        format!("{at}[{k}]"),
                        x,
                        &format!(
                            "the vertex ({x}, {y}) is repeated by the next one: remove one (a ring is closed implicitly)"
                        ),
                    ));
                }
            }
        }
        if total > MAX_POLYGON_VERTICES {
            return Err(c.err(
                "polygons".into(),
                total as f64,
                &format!("too many vertices: at most {MAX_POLYGON_VERTICES} in all"),
            ));
        }
    }
    for (i, p) in polygons.iter().enumerate() {
        simple(c, i, p)?;
    }
    Ok(())
}

/// No two edges of a polygon meet, but neighbours in one ring at their shared vertex; each
/// hole lies inside the outer ring and outside the other holes (then, as no edges cross, the
/// whole hole does).
fn simple(c: &Check<'_>, i: usize, p: &Polygon) -> Result<(), WorldError> {
    let rings = p.rings();
    let (mut lo, mut hi) = (rings[0][0], rings[0][0]);
    for v in &rings[0] {
        lo = Point2::new(lo.x.min(v.x), lo.y.min(v.y));
        hi = Point2::new(hi.x.max(v.x), hi.y.max(v.y));
    }
    let n: usize = rings.iter().map(Vec::len).sum();
    // Buckets of about two edges' length on average, so a query meets a handful of edges.
    let perimeter: f64 = rings
        .iter()
        .flat_map(|r| (0..r.len()).map(move |k| (r[(k + 1) % r.len()] - r[k]).norm()))
        .sum();
    let land = Land::new(std::slice::from_ref(&rings), 2.0 * perimeter / n as f64);
    // (ring, index) of every edge in the order Land::new lays them.
    let ids: Vec<(usize, usize)> = rings
        .iter()
        .enumerate()
        .flat_map(|(r, ring)| (0..ring.len()).map(move |k| (r, k)))
        .collect();
    let edges = land.edges();
    for (e, &(r, k)) in ids.iter().enumerate() {
        let (a, b) = (edges[e].a, edges[e].b);
        let len = rings[r].len();
        let mut bad = None;
        land.all_edge_ids_near(
            &Point2::new(a.x.min(b.x), a.y.min(b.y)),
            &Point2::new(a.x.max(b.x), a.y.max(b.y)),
            0.0,
            |f| {
                if f <= e {
                    return true;
                }
                let other = &edges[f];
                let (r2, k2) = ids[f];
                let neighbours = r2 == r && ((k2 + 1) % len == k || (k + 1) % len == k2);
                let meet = if neighbours {
                    // Neighbours share one vertex; they must not fold back over each other.
                    let shared = if (k + 1) % len == k2 { b } else { a };
                    let (far_self, far_other) = if (k + 1) % len == k2 {
                        (a, other.b)
                    } else {
                        (b, other.a)
                    };
                    let u = far_self - shared;
                    let v = far_other - shared;
                    u.perp(&v) == 0.0 && u.dot(&v) > 0.0
                } else {
                    segments_intersect(&a, &b, &other.a, &other.b)
                };
                if meet {
                    bad = Some((r2, k2));
                    return false;
                }
                true
            },
        );
        if let Some((r2, k2)) = bad {
            let name = |r: usize| {
                if r == 0 {
                    "points".to_string()
                } else {
                    format!("holes[{}]", r - 1)
                }
            };
            return Err(c.err(
                format!("polygons[{i}].{}[{k}]", name(r)),
                a.x,
                &format!(
                    "{}the edge from vertex {k} meets the edge from {}[{k2}]: a polygon's rings must be simple and must not touch",
                    if p.name.is_empty() {
                        String::new()
                    } else {
                        format!("in `{}`, ", p.name)
                    },
                    name(r2)
                ),
            ));
        }
    }
    // Holes inside the outer ring (and not inside one another).
    let outer = Land::new(&[vec![rings[0].clone()]], f64::INFINITY);
    for (h, ring) in rings.iter().enumerate().skip(1) {
        if outer.inside(&ring[0]).is_none() {
            return Err(c.err(
                format!("polygons[{i}].holes[{}]", h - 1),
                ring[0].x,
                "a hole must lie inside the outer ring",
            ));
        }
        for (g, other) in rings.iter().enumerate().skip(1) {
            if g != h
                && Land::new(&[vec![other.clone()]], f64::INFINITY)
                    .inside(&ring[0])
                    .is_some()
            {
                return Err(c.err(
                    format!("polygons[{i}].holes[{}]", h - 1),
                    ring[0].x,
                    &format!("a hole must not lie inside another (holes[{}])", g - 1),
                ));
            }
        }
    }
    Ok(())
}

/// The start and the destination outside every polygon and at least the clearance from it.
pub(super) fn check_ends(
    s: &Scenario,
    infeasible: &dyn Fn(String) -> WorldError,
) -> Result<(), WorldError> {
    if s.polygons.is_empty() {
        return Ok(());
    }
    let rings: Vec<_> = s.polygons.iter().map(Polygon::rings).collect();
    let land = Land::new(&rings, 1000.0);
    let clearance = s.settings.clearance_m;
    let label = |k: usize| {
        let name = &s.polygons[k].name;
        if name.is_empty() {
            format!("polygons[{k}]")
        } else {
            format!("polygons[{k}] `{name}`")
        }
    };
    for (what, x, y) in [
        ("start", s.own_ship.x_east_m, s.own_ship.y_north_m),
        (
            "destination",
            s.destination.x_east_m,
            s.destination.y_north_m,
        ),
    ] {
        let p = Point2::new(x, y);
        if let Some(k) = land.inside(&p) {
            return Err(infeasible(format!(
                "the {what} ({x}, {y}) is inside {}",
                label(k)
            )));
        }
        let (d, k) = land.segment_distance(&p, &p, clearance);
        if let Some(k) = k.filter(|_| d < clearance) {
            return Err(infeasible(format!(
                "the {what} ({x}, {y}) is {d:.1} m from {}, within the clearance {clearance} m",
                label(k)
            )));
        }
    }
    // Walled off: a ring that holds one end and not the other (the start in a lagoon, the
    // destination beyond the atoll) separates them whatever its size; and, where the land is
    // small enough for the vertex graph, no way through its vertices at all (polygons that
    // together close a harbour).
    let start = Point2::new(s.own_ship.x_east_m, s.own_ship.y_north_m);
    let goal = Point2::new(s.destination.x_east_m, s.destination.y_north_m);
    for k in 0..land.len() {
        // Holes first: a start in a lagoon is in the outer ring too, and the hole says why.
        for (r, ring) in land.rings(k).iter().enumerate().rev() {
            let ring_land = Land::new(&[vec![ring.clone()]], f64::INFINITY);
            let (a, b) = (ring_land.inside(&start), ring_land.inside(&goal));
            if a.is_some() != b.is_some() {
                let which = if r == 0 {
                    "outer ring".to_string()
                } else {
                    format!("hole {}", r - 1)
                };
                return Err(infeasible(format!(
                    "the destination cannot be reached: {} of {} holds the {} and not the {}: the land walls one off from the other",
                    which,
                    label(k),
                    if a.is_some() { "start" } else { "destination" },
                    if a.is_some() { "destination" } else { "start" },
                )));
            }
        }
    }
    if let Some(g) = crate::land::LandDistances::new(&land, &goal) {
        if !g.lower_bound_m(&start).is_finite() {
            return Err(infeasible(
                "the destination cannot be reached: the polygons together wall it off from the start (no way round them through their vertices)".into(),
            ));
        }
    }
    Ok(())
}
