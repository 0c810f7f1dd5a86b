//! Fig. 25 and Table 2: the paper-like multi-obstacle field, planned by the grid baseline and by
//! the circle grid with the look-ahead and with the paper's tangent rule; the paper's claim
//! (half the steering, a shorter path) judged on it, also with other steering thresholds.
//!
//! Public, as every experiment's module is: its `run` and result types are named through it
//! (`multi_obstacle::run`, `multi_obstacle::StartPass`).

use std::fmt::Write as _;

use cgtc_planner::{Plan, Scenario};
use serde_json::{json, Value};

use crate::common::{comparison_figure, count_from, plan_row, ratio, STEERING_THRESHOLDS_DEG};
use crate::paper::PAPER_TABLE2;
use crate::{fields, Comparison, Context, Result};

/// The paper-like field (bundled with the planner).
pub const SCENARIO: &str = "multi-obstacle";

/// How close the start heading, held to the destination's distance, passes an obstacle.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct StartPass {
    /// The obstacle passed closest.
    pub obstacle: String,
    /// Distance from its edge (m); negative when the held heading runs into it.
    pub edge_m: f64,
}

/// The steering counts of the three plans from one threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ThresholdCounts {
    /// A steering action counts from |δ| ≥ this (deg).
    pub threshold_deg: f64,
    /// The grid baseline's count.
    pub grid: usize,
    /// The look-ahead's count.
    pub look_ahead: usize,
    /// The tangent rule's count.
    pub tangent_rule: usize,
}

/// Fig. 25 / Table 2.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct MultiObstacle {
    /// The cell radius R (m) of the library planned with: the grid unit of Table 2's distances.
    pub radius_m: f64,
    /// The field planned three ways.
    pub comparison: Comparison,
    /// The obstacle the start heading, held, passes closest (none without obstacles).
    pub start_pass: Option<StartPass>,
}

/// Plans the paper-like field three ways.
pub fn run(ctx: &Context) -> Result<MultiObstacle> {
    let s = fields::scenario(SCENARIO)?;
    Ok(MultiObstacle {
        radius_m: ctx.radius_m(),
        start_pass: start_pass(&s),
        comparison: Comparison::run(ctx, s)?,
    })
}

/// The obstacle edge the start heading, held to the destination's distance, passes closest.
pub fn start_pass(s: &Scenario) -> Option<StartPass> {
    let o = &s.own_ship;
    let h = o.heading_deg.to_radians();
    let (ux, uy) = (h.sin(), h.cos());
    let reach = ((s.destination.x_east_m - o.x_east_m).powi(2)
        + (s.destination.y_north_m - o.y_north_m).powi(2))
    .sqrt();
    s.obstacles
        .iter()
        .map(|ob| {
            let (px, py) = (ob.x_east_m - o.x_east_m, ob.y_north_m - o.y_north_m);
            let along = (px * ux + py * uy).clamp(0.0, reach);
            let d = ((px - along * ux).powi(2) + (py - along * uy).powi(2)).sqrt();
            StartPass {
                obstacle: ob.name.clone(),
                edge_m: d - ob.radius_m,
            }
        })
        .min_by(|a, b| a.edge_m.total_cmp(&b.edge_m))
}

impl MultiObstacle {
    /// The steering counts of the three plans from each of the report's thresholds.
    pub fn steering_by_threshold(&self) -> Vec<ThresholdCounts> {
        let c = &self.comparison;
        STEERING_THRESHOLDS_DEG
            .iter()
            .map(|&t| ThresholdCounts {
                threshold_deg: t,
                grid: count_from(&c.grid, t),
                look_ahead: count_from(&c.look_ahead, t),
                tangent_rule: count_from(&c.tangent_rule, t),
            })
            .collect()
    }

    /// Why every plan must steer at once, when the held start heading passes inside the
    /// clearance (else empty).
    fn start_pass_sentence(&self) -> String {
        let clearance = self.comparison.scenario.settings.clearance_m;
        match &self.start_pass {
            Some(p) if p.edge_m < clearance => format!(
                "(Held, the start heading passes obstacle {} {:.0} m from its edge, inside the {} m clearance, so every plan must steer a little at once.)",
                p.obstacle, p.edge_m, clearance
            ),
            _ => String::new(),
        }
    }

    /// The report's section "Fig. 25 / Table 2" (before the seeded fields).
    pub fn report(&self) -> String {
        let mut r = String::new();
        let radius = self.radius_m;
        let cmp = &self.comparison;
        let (grid, circle, tangent) = (&cmp.grid, &cmp.look_ahead, &cmp.tangent_rule);
        let (g, c, t) = (&grid.summary, &circle.summary, &tangent.summary);
        let _ = writeln!(r, "## Fig. 25 / Table 2: multiple obstacles\n\n![Fig. 25](figures/fig25-multi-obstacle.svg)\n\n| | grid based | circle grid, look-ahead (default) | circle grid, paper's tangent rule | look-ahead / grid | tangent rule / grid | paper: grid | paper: circle |\n|---|---|---|---|---|---|---|---|\n| distance (grid units of R) | {:.1} | {:.1} | {:.1} | {:.3} | {:.3} | {} | {} |\n| steering (times, \\|δ\\| ≥ 1°) | {} | {} | {} | {:.2} | {:.2} | {} | {} |\n| Σ\\|δ\\| (°) | {:.1} | {:.1} | {:.1} | {:.2} | {:.2} | — | — |\n",
            g.distance_m / radius, c.distance_m / radius, t.distance_m / radius, ratio(c.distance_m, g.distance_m), ratio(t.distance_m, g.distance_m), PAPER_TABLE2[0].0, PAPER_TABLE2[1].0,
            g.steering_count, c.steering_count, t.steering_count, ratio(c.steering_count as f64, g.steering_count as f64), ratio(t.steering_count as f64, g.steering_count as f64), PAPER_TABLE2[0].1, PAPER_TABLE2[1].1,
            g.steering_cost_deg, c.steering_cost_deg, t.steering_cost_deg, ratio(c.steering_cost_deg, g.steering_cost_deg), ratio(t.steering_cost_deg, g.steering_cost_deg));
        let holds = |circle: usize, grid: usize| (circle as f64) <= 0.5 * grid as f64;
        let verdict = |circle: &Plan| {
            let shorter = circle.summary.distance_m < g.distance_m;
            let half = holds(circle.summary.steering_count, g.steering_count);
            format!(
                "distance {} and steering {} against {} ({}): the claim {}",
                if shorter { "shorter" } else { "not shorter" },
                circle.summary.steering_count,
                g.steering_count,
                if half {
                    "at most half"
                } else {
                    "more than half"
                },
                if shorter && half {
                    "holds"
                } else {
                    "does not hold"
                }
            )
        };
        let _ = writeln!(r, "The paper's claim is that the circle grid steers half as often as the grid and sails a shorter path. On our paper-like field, counting a steering action from |δ| ≥ 1° (the project's count, fixed before any comparison): with the look-ahead, {}; with the paper's tangent rule, {}.\n", verdict(circle), verdict(tangent));
        // How the count depends on its threshold.
        let _ = writeln!(r, "The count depends on where a steering action starts. The same three plans counted from other thresholds:\n\n| steering counted from \\|δ\\| ≥ | grid | look-ahead | tangent rule | look-ahead / grid | within half |\n|---|---|---|---|---|---|");
        for thr in STEERING_THRESHOLDS_DEG {
            let (ng, nc, nt) = (
                count_from(grid, thr),
                count_from(circle, thr),
                count_from(tangent, thr),
            );
            let _ = writeln!(
                r,
                "| {thr}° | {ng} | {nc} | {nt} | {:.2} | {} |",
                ratio(nc as f64, ng as f64),
                if holds(nc, ng) { "yes" } else { "no" }
            );
        }
        let top = STEERING_THRESHOLDS_DEG[STEERING_THRESHOLDS_DEG.len() - 1];
        let small: Vec<String> = circle
            .steps
            .iter()
            .filter(|st| st.rudder_deg.abs() >= 1e-6 && st.rudder_deg.abs() < top)
            .map(|st| format!("{:+.3}°", st.rudder_deg))
            .collect();
        let (yes, no): (Vec<f64>, Vec<f64>) = STEERING_THRESHOLDS_DEG
            .iter()
            .partition(|t| holds(count_from(circle, **t), count_from(grid, **t)));
        let list = |v: &[f64]| {
            v.iter()
                .map(|t| format!("{t}°"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(r, "\nThe look-ahead's commands smaller than {top}° on this field: {}. {} {} We keep the count fixed before the comparison (1°) and report this rather than choose a threshold.\n",
            if small.is_empty() { "none".to_string() } else { small.join(", ") },
            match (yes.is_empty(), no.is_empty()) {
                (false, true) => "The claim holds from every threshold.".to_string(),
                (true, false) => "The claim holds from none of the thresholds.".to_string(),
                _ => format!("The claim holds when counting from {} and not from {}: on this one field the verdict hangs on where a small command starts to count.", list(&yes), list(&no)),
            },
            self.start_pass_sentence());
        r
    }

    /// `fig25-multi-obstacle.svg`.
    pub fn figures(&self) -> Vec<(String, String)> {
        vec![(
            "fig25-multi-obstacle.svg".into(),
            comparison_figure(
                "Fig. 25: the paper-like multi-obstacle field",
                &self.comparison,
                self.radius_m,
            ),
        )]
    }

    /// `results.json`'s `table2`: the three plans and the paper's two.
    pub fn to_json(&self) -> Value {
        let (c, radius) = (&self.comparison, self.radius_m);
        json!({"grid": plan_row(&c.grid, radius), "circle": plan_row(&c.look_ahead, radius), "circle_tangent_rule": plan_row(&c.tangent_rule, radius), "paper": {"grid": {"distance_units": PAPER_TABLE2[0].0, "steering_count": PAPER_TABLE2[0].1}, "circle": {"distance_units": PAPER_TABLE2[1].0, "steering_count": PAPER_TABLE2[1].1}}})
    }
}
