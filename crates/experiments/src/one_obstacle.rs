//! Fig. 24: one small and one large obstacle, each planned by the grid baseline and by the
//! circle grid with the look-ahead and with the paper's tangent rule alone.
//!
//! Public, as every experiment's module is: its `run` and result type are named through it
//! (`one_obstacle::run`).

use std::fmt::Write as _;

use cgtc_planner::Plan;

use crate::common::comparison_figure;
use crate::{fields, Comparison, Context, Result};

/// The two scenarios of Fig. 24 (bundled with the planner).
pub const SCENARIOS: [&str; 2] = ["small-obstacle", "large-obstacle"];

/// Fig. 24.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct OneObstacle {
    /// The cell radius R (m) of the library planned with.
    pub radius_m: f64,
    /// One comparison per scenario of [`SCENARIOS`], in that order.
    pub cases: Vec<Comparison>,
}

/// Plans both scenarios three ways.
pub fn run(ctx: &Context) -> Result<OneObstacle> {
    let mut cases = Vec::new();
    for name in SCENARIOS {
        cases.push(Comparison::run(ctx, fields::scenario(name)?)?);
    }
    Ok(OneObstacle {
        radius_m: ctx.radius_m(),
        cases,
    })
}

fn cell3(p: &Plan) -> String {
    format!(
        "{:.0} / {} / {:.1}°",
        p.summary.distance_m, p.summary.steering_count, p.summary.steering_cost_deg
    )
}

impl OneObstacle {
    /// The report's section "Fig. 24".
    pub fn report(&self) -> String {
        let mut r = String::new();
        let _ = writeln!(r, "## Fig. 24: one small and one large obstacle\n\nThe circle grid is run twice: with our default heading rule (the paper's tangent candidates plus holding the heading, judged by a look-ahead of up to three legs; `docs/scenario-format.md`, `settings.heading_rule`) and with the paper's tangent rule alone.\n\n| scenario | grid: distance (m) / steering / Σ\\|δ\\| | circle grid, look-ahead | circle grid, paper's tangent rule |\n|---|---|---|---|");
        let mut one: Vec<[usize; 3]> = Vec::new();
        for (name, c) in SCENARIOS.iter().zip(&self.cases) {
            one.push([
                c.grid.summary.steering_count,
                c.look_ahead.summary.steering_count,
                c.tangent_rule.summary.steering_count,
            ]);
            let _ = writeln!(
                r,
                "| {name} | {} | {} | {} |",
                cell3(&c.grid),
                cell3(&c.look_ahead),
                cell3(&c.tangent_rule)
            );
        }
        let at = |k: usize, j: usize| one.get(k).map_or(0, |c| c[j]);
        let _ = writeln!(r, "\n![small](figures/fig24-small-obstacle.svg) ![large](figures/fig24-large-obstacle.svg)\n\nThe paper: the circle grid steers once where the grid steers three times (small obstacle) and follows the large obstacle's curve where the grid makes two large early turns. Small obstacle: the grid steers {} times, the circle grid {} (look-ahead) and {} (tangent rule). Both obstacles lie across the straight line from the start, which is also the start heading, so a plan must turn off that line and turn back toward the destination: two steering actions at least, where the paper counts one. Large obstacle: grid {}, look-ahead {}, tangent rule {}; the tangent rule follows the obstacle's curve with continuous small corrections (the paper's \"same curve trend\"), the look-ahead holds the tangent heading until the destination is in clear view and turns once. A grid unit always turns by 45° with a large rudder angle; a cell turns by what the rule needs, so Σ|δ| is the fairer measure of steering effort beside the count.\n", at(0, 0), at(0, 1), at(0, 2), at(1, 0), at(1, 1), at(1, 2));
        r
    }

    /// `fig24-small-obstacle.svg` and `fig24-large-obstacle.svg`.
    pub fn figures(&self) -> Vec<(String, String)> {
        SCENARIOS
            .iter()
            .zip(&self.cases)
            .map(|(name, c)| {
                (
                    format!("fig24-{name}.svg"),
                    comparison_figure(&format!("Fig. 24: {name}"), c, self.radius_m),
                )
            })
            .collect()
    }
}
