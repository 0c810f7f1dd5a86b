//! What several experiments share: the three-planner [`Comparison`] of one scenario, steering
//! counts from a threshold, ratios and medians, and the overlay figure of several plans.

use cgtc_planner::{GridPlanner, HeadingRule, Plan, PlanContext, Scenario, Status};
use cgtc_plot::{padded_extent, Figure, Style};
use serde_json::{json, Value};

use crate::{Context, Result};

/// Thresholds from which the report also counts steering actions (deg).
pub(crate) const STEERING_THRESHOLDS_DEG: [f64; 4] = [0.1, 0.5, 1.0, 2.0];

/// One scenario planned three ways (plan timings zeroed, so results are deterministic).
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Comparison {
    /// The scenario as planned by the grid and the look-ahead (the tangent rule's differs only
    /// in `settings.heading_rule`).
    pub scenario: Scenario,
    /// The grid-based baseline (`docs/baseline.md`).
    pub grid: Plan,
    /// The circle grid with the scenario's heading rule (the default look-ahead).
    pub look_ahead: Plan,
    /// The circle grid with the paper's tangent rule alone.
    pub tangent_rule: Plan,
}

impl Comparison {
    /// Plans `scenario` with the grid baseline, the circle grid as given, and the circle grid
    /// with [`HeadingRule::Tangent`].
    pub fn run(ctx: &Context, scenario: Scenario) -> Result<Comparison> {
        let p = PlanContext::new(scenario.clone(), ctx.library.clone(), &scenario.name)?;
        let mut look_ahead = p.step_rule().plan()?;
        let mut grid =
            GridPlanner::new(p.scenario(), p.vessel(), &ctx.units, &scenario.name)?.plan()?;
        look_ahead.plan_time_us = 0;
        grid.plan_time_us = 0;
        let tangent_rule = plan_circle(ctx, &with_rule(&scenario, HeadingRule::Tangent, None))?;
        Ok(Comparison {
            scenario,
            grid,
            look_ahead,
            tangent_rule,
        })
    }
}

/// The circle grid's plan of a scenario (timing zeroed).
pub(crate) fn plan_circle(ctx: &Context, s: &Scenario) -> Result<Plan> {
    let mut p = PlanContext::new(s.clone(), ctx.library.clone(), &s.name)?
        .step_rule()
        .plan()?;
    p.plan_time_us = 0;
    Ok(p)
}

/// The scenario with another heading rule and, if given, another turn penalty (fraction of R).
pub(crate) fn with_rule(s: &Scenario, rule: HeadingRule, penalty_r: Option<f64>) -> Scenario {
    let mut s = s.clone();
    s.settings.heading_rule = rule;
    if let Some(p) = penalty_r {
        s.settings.turn_penalty_ratio = p;
    }
    s
}

/// Steps of a plan whose rudder command is at least `threshold_deg`.
pub(crate) fn count_from(p: &Plan, threshold_deg: f64) -> usize {
    p.steps
        .iter()
        .filter(|s| s.rudder_deg.abs() >= threshold_deg)
        .count()
}

/// `c / g`, NaN when `g` is not positive.
pub(crate) fn ratio(c: f64, g: f64) -> f64 {
    if g > 0.0 {
        c / g
    } else {
        f64::NAN
    }
}

/// The median (mean of the middle two for an even count), NaN of nothing.
pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// "reached" or "failed".
pub(crate) fn status_name(p: &Plan) -> &'static str {
    if p.status == Status::Reached {
        "reached"
    } else {
        "failed"
    }
}

/// A plan's row of `results.json`: distance, steering (also from each threshold), Σ|δ|, status.
pub(crate) fn plan_row(p: &Plan, radius: f64) -> Value {
    json!({"distance_units": p.summary.distance_m / radius, "distance_m": p.summary.distance_m, "steering_count": p.summary.steering_count, "steering_count_by_threshold": STEERING_THRESHOLDS_DEG.iter().map(|t| json!({"threshold_deg": t, "count": count_from(p, *t)})).collect::<Vec<_>>(), "steering_cost_deg": p.summary.steering_cost_deg, "status": status_name(p)})
}

/// The track's (x east, y north) points, step after step.
pub(crate) fn track_points(plan: &Plan) -> Vec<(f64, f64)> {
    plan.steps
        .iter()
        .flat_map(|s| s.track.iter().map(|p| (p.x_east_m, p.y_north_m)))
        .collect()
}

/// Several plans of one scenario on one chart: obstacles, tracks (a dot where a step steers),
/// the arrival circle.
pub(crate) fn overlay(
    title: &str,
    s: &Scenario,
    plans: &[(&Plan, &str, &str)],
    radius: f64,
) -> String {
    let mut xs = vec![s.own_ship.x_east_m, s.destination.x_east_m];
    let mut ys = vec![s.own_ship.y_north_m, s.destination.y_north_m];
    for (p, _, _) in plans {
        for (x, y) in track_points(p) {
            xs.push(x);
            ys.push(y);
        }
    }
    for o in &s.obstacles {
        xs.extend([o.x_east_m - o.radius_m, o.x_east_m + o.radius_m]);
        ys.extend([o.y_north_m - o.radius_m, o.y_north_m + o.radius_m]);
    }
    let (x_range, y_range) = padded_extent(&xs, &ys, 0.5 * radius);
    let mut f = Figure::new(760.0, 680.0, x_range, y_range, true);
    f.labels(title, "east (m)", "north (m)");
    crate::plot_plan::draw_obstacles(&mut f, s);
    for (p, color, label) in plans {
        f.polyline(&track_points(p), Style::line(color, 1.8));
        for st in &p.steps {
            if st.rudder_deg.abs() >= s.settings.steering_threshold_deg {
                f.dot(st.start.x_east_m, st.start.y_north_m, 3.0, color);
            }
        }
        f.legend(color, label);
    }
    f.circle(
        s.destination.x_east_m,
        s.destination.y_north_m,
        s.destination.arrival_tolerance_m,
        Style::line("#2ca02c", 1.2),
    );
    f.to_svg()
}

/// The overlay of a [`Comparison`]'s three plans, in the report's colours.
pub(crate) fn comparison_figure(title: &str, c: &Comparison, radius: f64) -> String {
    overlay(
        title,
        &c.scenario,
        &[
            (&c.grid, "#ff7f0e", "grid based"),
            (
                &c.tangent_rule,
                "#2ca02c",
                "circle grid, paper's tangent rule",
            ),
            (
                &c.look_ahead,
                "#1f77b4",
                "circle grid, look-ahead (default)",
            ),
        ],
        radius,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_median(values: &[f64], expected: f64) {
        let m = median(values.to_vec());
        assert!(
            m == expected || (m.is_nan() && expected.is_nan()),
            "median of {values:?}: {m}, expected {expected}"
        );
    }

    #[test]
    fn medians_of_odd_even_and_empty_lists() {
        check_median(&[], f64::NAN);
        check_median(&[3.0], 3.0);
        check_median(&[3.0, 1.0, 2.0], 2.0);
        check_median(&[4.0, 1.0, 3.0, 2.0], 2.5);
        check_median(&[1.0, 1.0], 1.0);
    }

    fn check_ratio(c: f64, g: f64, expected: f64) {
        let r = ratio(c, g);
        assert!(
            r == expected || (r.is_nan() && expected.is_nan()),
            "{c}/{g}: {r}"
        );
    }

    #[test]
    fn ratios_against_a_grid_that_did_nothing_are_nan() {
        check_ratio(3.0, 6.0, 0.5);
        check_ratio(0.0, 2.0, 0.0);
        check_ratio(3.0, 0.0, f64::NAN);
        check_ratio(3.0, -1.0, f64::NAN);
    }
}
