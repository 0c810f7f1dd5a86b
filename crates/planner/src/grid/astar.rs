//! A* over a discrete lattice, with a label carried along each path and an expansion budget.
//!
//! Written here rather than taken from the `pathfinding` crate: the grid baseline needs the
//! time at which a path reaches a state (its *label*) to check a unit against moving ships, so
//! successors depend on the path, not only on the state; and it needs an expansion budget that
//! is told apart from an exhausted open list. `pathfinding::directed::astar` offers neither. The
//! search is deterministic: ties in f are broken by g and then by the state's own order.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};
use std::hash::Hash;

/// One successor of a state: the next state, the edge's cost (≥ 0), what the edge is (returned
/// with the path) and the label at the next state.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Successor<S, E, L> {
    pub(crate) state: S,
    pub(crate) cost: f64,
    pub(crate) edge: E,
    pub(crate) label: L,
}

/// How a search ended.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Outcome<S, E, L> {
    /// A goal was reached: the path's edges in order, each with the state and label it starts
    /// from, and the path's cost.
    Reached {
        path: Vec<(S, L, E)>,
        cost: f64,
        expansions: usize,
    },
    /// The open list ran empty: the lattice holds no way to a goal.
    Exhausted { expansions: usize },
    /// The expansion budget ran out first.
    Budget { expansions: usize },
}

#[derive(Debug, Clone, Copy)]
struct Open<S> {
    f: f64,
    g: f64,
    state: S,
}

impl<S: Ord> PartialEq for Open<S> {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl<S: Ord> Eq for Open<S> {}

impl<S: Ord> Ord for Open<S> {
    fn cmp(&self, other: &Self) -> Ordering {
        // A min-heap on f, then g, then the state, all total: the search is deterministic.
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.g.total_cmp(&self.g))
            .then_with(|| other.state.cmp(&self.state))
    }
}

impl<S: Ord> PartialOrd for Open<S> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A* from `start` (with label `start_label`) to the first state popped for which `is_goal`
/// holds, expanding at most `max_expansions` states. `successors(state, label)` lists the
/// edges out of a state reached with that label; `heuristic` must not overestimate the cost to
/// a goal for the path to be the cheapest.
pub(crate) fn astar<S, E, L>(
    start: S,
    start_label: L,
    heuristic: impl Fn(&S) -> f64,
    is_goal: impl Fn(&S) -> bool,
    mut successors: impl FnMut(&S, &L) -> Vec<Successor<S, E, L>>,
    max_expansions: usize,
) -> Outcome<S, E, L>
where
    S: Copy + Eq + Hash + Ord,
    E: Clone,
    L: Clone,
{
    let mut open = BinaryHeap::new();
    let mut best_g: HashMap<S, f64> = HashMap::new();
    // Came-from: state → (previous state, its label when it was expanded, edge).
    let mut came: HashMap<S, (S, L, E)> = HashMap::new();
    let mut labels: HashMap<S, L> = HashMap::new();
    best_g.insert(start, 0.0);
    labels.insert(start, start_label);
    open.push(Open {
        f: heuristic(&start),
        g: 0.0,
        state: start,
    });
    let mut expansions = 0usize;
    while let Some(Open { g, state, .. }) = open.pop() {
        if g > best_g.get(&state).copied().unwrap_or(f64::INFINITY) {
            continue;
        }
        if is_goal(&state) {
            let mut path = Vec::new();
            let mut cur = state;
            while let Some((prev, label, edge)) = came.get(&cur) {
                path.push((*prev, label.clone(), edge.clone()));
                cur = *prev;
            }
            path.reverse();
            return Outcome::Reached {
                path,
                cost: g,
                expansions,
            };
        }
        expansions += 1;
        if expansions > max_expansions {
            return Outcome::Budget { expansions };
        }
        let label = labels[&state].clone();
        for s in successors(&state, &label) {
            let ng = g + s.cost;
            if ng < best_g.get(&s.state).copied().unwrap_or(f64::INFINITY) {
                best_g.insert(s.state, ng);
                came.insert(s.state, (state, label.clone(), s.edge));
                labels.insert(s.state, s.label);
                open.push(Open {
                    f: ng + heuristic(&s.state),
                    g: ng,
                    state: s.state,
                });
            }
        }
    }
    Outcome::Exhausted { expansions }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Edges of the test lattice: a cell, a compass letter, the step count.
    type Edges = Vec<Successor<(i32, i32), char, u32>>;

    /// A 5 × 5 four-connected lattice, unit steps, with blocked cells; the label counts steps.
    fn lattice(blocked: &[(i32, i32)]) -> impl FnMut(&(i32, i32), &u32) -> Edges + '_ {
        move |&(x, y), &steps| {
            [((1, 0), 'E'), ((-1, 0), 'W'), ((0, 1), 'N'), ((0, -1), 'S')]
                .iter()
                .map(|&((dx, dy), c)| ((x + dx, y + dy), c))
                .filter(|&((nx, ny), _)| {
                    (0..5).contains(&nx) && (0..5).contains(&ny) && !blocked.contains(&(nx, ny))
                })
                .map(|(state, edge)| Successor {
                    state,
                    cost: 1.0,
                    edge,
                    label: steps + 1,
                })
                .collect()
        }
    }

    fn manhattan(goal: (i32, i32)) -> impl Fn(&(i32, i32)) -> f64 {
        move |&(x, y)| f64::from((goal.0 - x).abs() + (goal.1 - y).abs())
    }

    #[test]
    fn open_lattice_takes_the_manhattan_distance() {
        let out = astar(
            (0, 0),
            0u32,
            manhattan((3, 2)),
            |s| *s == (3, 2),
            lattice(&[]),
            1000,
        );
        let Outcome::Reached { path, cost, .. } = out else {
            panic!("{out:?}")
        };
        assert_eq!(cost, 5.0);
        assert_eq!(path.len(), 5);
        // Each edge starts where the previous one ended, and the labels count the steps.
        for (k, (_, label, _)) in path.iter().enumerate() {
            assert_eq!(*label as usize, k);
        }
    }

    #[test]
    fn a_wall_forces_the_detour_worked_out_by_hand() {
        // A wall at x = 2 for y = 0…3: from (0, 0) to (4, 0) the only way is over the top,
        // up to y = 4, across and down: 4 up + 4 across + 4 down = 12 steps.
        let wall = [(2, 0), (2, 1), (2, 2), (2, 3)];
        let out = astar(
            (0, 0),
            0u32,
            manhattan((4, 0)),
            |s| *s == (4, 0),
            lattice(&wall),
            1000,
        );
        let Outcome::Reached { path, cost, .. } = out else {
            panic!("{out:?}")
        };
        assert_eq!(cost, 12.0);
        let edges: String = path.iter().map(|p| p.2).collect();
        assert_eq!(edges.matches('E').count(), 4);
        assert_eq!(edges.matches('N').count(), 4);
        assert_eq!(edges.matches('S').count(), 4);
        // The path passes (2, 4), the only gap.
        assert!(path.iter().any(|p| p.0 == (2, 4)));
    }

    #[test]
    fn an_enclosed_goal_exhausts_the_open_list() {
        // The goal (4, 4) walled in by (3, 4) and (4, 3).
        let out = astar(
            (0, 0),
            0u32,
            manhattan((4, 4)),
            |s| *s == (4, 4),
            lattice(&[(3, 4), (4, 3)]),
            1000,
        );
        // Each of the 22 cells it can reach is expanded once.
        assert_eq!(out, Outcome::Exhausted { expansions: 22 });
    }

    #[test]
    fn the_budget_is_told_apart_from_exhaustion() {
        let out = astar((0, 0), 0u32, |_| 0.0, |s| *s == (4, 4), lattice(&[]), 3);
        assert_eq!(out, Outcome::Budget { expansions: 4 });
    }

    #[test]
    fn ties_break_the_same_way_every_time() {
        let run = || {
            astar(
                (0, 0),
                0u32,
                manhattan((4, 4)),
                |s| *s == (4, 4),
                lattice(&[]),
                1000,
            )
        };
        assert_eq!(run(), run());
    }
}
