//! Lower bounds round polygon keep-outs grown by the clearance: the discs' exact tangent graph
//! with a circle of the clearance round every convex vertex of the land, its segments refused
//! where they enter a polygon ([`sees`]). The ungrown vertex graph, [`LandDistances`], lives with
//! the land (`crate::land`), where the scenario's checks use it too.

use nalgebra::Point2;

use crate::land::graph::cross;
pub use crate::land::graph::{sees, LandDistances, LAND_GRAPH_MAX_VERTICES};
use crate::land::Land;

/// The shortest way from `start` to `goal` that keeps out of the `discs` and keeps `clearance_m`
/// from the land, bounded from below (m): the exact tangent graph of the discs and of a circle of
/// radius `clearance_m` round every convex vertex of the land (every point within the clearance
/// of a vertex is forbidden, as every disc is), its segments refused where they enter a polygon
/// (leniently, [`sees`]). A taut path round the polygons grown by the clearance bends only on
/// those circles, so the graph holds it or one shorter: a lower bound, as tight as the discs'
/// alone where there is no land. `None` when the start or the goal lies inside a circle, the way
/// is walled off, or the land has more than [`LAND_GRAPH_MAX_VERTICES`] convex vertices (the
/// graph is O(n³)).
pub fn grown_shortest_path(
    land: &Land,
    clearance_m: f64,
    discs: &[crate::sight::Circle],
    start: &Point2<f64>,
    goal: &Point2<f64>,
) -> Option<f64> {
    let mut circles = discs.to_vec();
    if clearance_m > 0.0 {
        for k in 0..land.len() {
            for (r, ring) in land.rings(k).iter().enumerate() {
                // The ring's orientation (twice its signed area): a convex corner of the land
                // turns with the outer ring and against a hole.
                let area2: f64 = (0..ring.len())
                    .map(|i| {
                        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                        a.x * b.y - b.x * a.y
                    })
                    .sum();
                let sense = if r == 0 {
                    area2.signum()
                } else {
                    -area2.signum()
                };
                for i in 0..ring.len() {
                    let prev = ring[(i + ring.len() - 1) % ring.len()];
                    let next = ring[(i + 1) % ring.len()];
                    if cross(&prev, &ring[i], &next) * sense > 0.0 {
                        circles.push(crate::sight::Circle {
                            center: ring[i],
                            radius_m: clearance_m,
                        });
                    }
                }
            }
        }
    }
    if circles.len() - discs.len() > LAND_GRAPH_MAX_VERTICES {
        return None;
    }
    let blocked = |a: &Point2<f64>, b: &Point2<f64>| !sees(land, a, b);
    crate::tangents::shortest_path_among_circles_blocked(start, goal, &circles, Some(&blocked))
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::land::tests_support::land;

    #[test]
    fn grown_round_a_square_by_hand() {
        // The same square grown by 100 m, the way round its east side: from the start a
        // tangent to the circle round (1000, 1000) (centre √2·1000 m away, tangent length
        // √(d² − c²)) heading 45° + asin(c/d) east of north, an arc on that circle turning left
        // onto north (the same angle), 2000 m up the side 100 m off it, and the mirror image
        // to the goal.
        let l = land(vec![vec![
            (-1000.0, 1000.0),
            (1000.0, 1000.0),
            (1000.0, 3000.0),
            (-1000.0, 3000.0),
        ]]);
        let c = 100.0;
        let start = Point2::new(0.0, 0.0);
        let goal = Point2::new(0.0, 4000.0);
        let got = grown_shortest_path(&l, c, &[], &start, &goal).expect("a way");
        let d = 2f64.sqrt() * 1000.0;
        let tangent = (d * d - c * c).sqrt();
        let turn = std::f64::consts::FRAC_PI_4 + (c / d).asin();
        let want = 2.0 * (tangent + c * turn) + 2000.0;
        assert!((got - want).abs() < 1e-6, "{got} ≠ {want}");
        // Longer than the way round the square as it is.
        let plain = LandDistances::new(&l, &goal)
            .expect("graph")
            .lower_bound_m(&start);
        assert!(got > plain);
    }
}
