//! Whether the obstacles wall the destination off from the start: a question of topology that
//! no search should have to answer by running out of its budget.
//!
//! The plane less the open discs (obstacles grown by the clearance) falls into regions; start and
//! destination are separated exactly when some closed curve inside the discs' union runs between
//! them. Such a curve is connected, so it lies in one group of overlapping discs; and that group
//! alone separates them then. So: group the discs by overlap (union–find), and for each group of
//! at least three discs (one or two overlapping discs enclose nothing) whose bounding box holds
//! the start or the destination (otherwise both are outside it and joined round it), ask the
//! exact tangent graph of that group alone ([`shortest_path_among_circles`]) for a way. Its
//! grazing tests are lenient, so a gap it calls closed is closed: no plan is refused that a
//! planner could make. A group of more than [`WALL_CHECK_MAX_DISCS`] discs is not tested (the
//! tangent graph is O(n³)); the planners then find out by searching.

use nalgebra::Point2;

use crate::sight::Circle;
use crate::tangents::shortest_path_among_circles;

/// Largest group of overlapping discs tested (the tangent graph of 300 discs takes some tenths
/// of a second).
pub const WALL_CHECK_MAX_DISCS: usize = 300;

/// The indices of a group of overlapping discs that separates `start` from every point within
/// `tolerance_m` of `goal`, if there is one (the smallest index first within the group).
pub fn walling_group(
    start: &Point2<f64>,
    goal: &Point2<f64>,
    tolerance_m: f64,
    discs: &[Circle],
) -> Option<Vec<usize>> {
    let n = discs.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (&discs[i], &discs[j]);
            if (a.center - b.center).norm() < a.radius_m + b.radius_m {
                let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                if ri != rj {
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for i in 0..n {
        let r = find(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    for members in groups
        .into_values()
        .filter(|m| (3..=WALL_CHECK_MAX_DISCS).contains(&m.len()))
    {
        let circles: Vec<Circle> = members.iter().map(|&i| discs[i]).collect();
        let (lo, hi) = circles.iter().fold(
            (
                Point2::new(f64::INFINITY, f64::INFINITY),
                Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
            ),
            |(lo, hi), c| {
                (
                    Point2::new(
                        lo.x.min(c.center.x - c.radius_m),
                        lo.y.min(c.center.y - c.radius_m),
                    ),
                    Point2::new(
                        hi.x.max(c.center.x + c.radius_m),
                        hi.y.max(c.center.y + c.radius_m),
                    ),
                )
            },
        );
        let inside = |p: &Point2<f64>| p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y;
        if !inside(start) && !inside(goal) {
            continue;
        }
        // Every point within the tolerance of the goal in the goal's own region: the group keeps
        // farther than the tolerance from it.
        let near = circles
            .iter()
            .any(|c| (c.center - goal).norm() - c.radius_m <= tolerance_m);
        if near {
            continue;
        }
        if shortest_path_among_circles(start, goal, &circles).is_none() {
            return Some(members);
        }
    }
    None
}
