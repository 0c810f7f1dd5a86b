//! Figs. 26–31: the three moving-ship situations. Each is planned by the circle grid; the
//! report gives the re-simulated minimum distance beside the sum of the two domains and whether
//! the own ship steered, each beside the paper's, and draws a snapshot of the plan and the
//! distance between the ships against time.
//!
//! Public, as every experiment's module is: its `run` and result types are named through it
//! (`moving_ships::run`, `moving_ships::Situation`).

use std::fmt::Write as _;

use cgtc_planner::{Plan, PlanContext, Scenario};
use cgtc_plot::{Figure, Style};
use serde_json::{json, Value};

use crate::paper::PAPER_DYNAMIC;
use crate::{fields, plot_svg, Context, ExperimentError, Result};

/// One moving-ship situation.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Situation {
    /// 1, 2 or 3.
    pub number: usize,
    /// `situation-1` … `situation-3` (bundled with the planner).
    pub name: String,
    /// The scenario.
    pub scenario: Scenario,
    /// The circle grid's plan (timing zeroed).
    pub plan: Plan,
    /// The own ship's domain radius (m): the scenario's, or R.
    pub own_domain_m: f64,
    /// Own domain plus the other ship's (m): the distance at which the domains touch.
    pub domain_sum_m: f64,
    /// The smallest distance between the ships on the audit's re-simulated track (m); NaN
    /// without an audit.
    pub min_distance_m: f64,
    /// Whether the plan steered at all.
    pub steered: bool,
    /// The paper's minimum distance (m).
    pub paper_min_distance_m: f64,
    /// Whether the paper's own ship steered (only in situation 3).
    pub paper_steered: bool,
    /// (time s, distance between the ships m) along the planned track.
    pub distance_series: Vec<(f64, f64)>,
}

/// Figs. 26–31.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct MovingShips {
    /// The cell radius R (m) of the library planned with.
    pub radius_m: f64,
    /// The three situations, in order.
    pub situations: Vec<Situation>,
}

/// Plans the three situations.
pub fn run(ctx: &Context) -> Result<MovingShips> {
    let radius = ctx.radius_m();
    let mut situations = Vec::new();
    for (k, (name, paper_min)) in PAPER_DYNAMIC.iter().enumerate() {
        let s = fields::scenario(name)?;
        let mut plan = PlanContext::new(s.clone(), ctx.library.clone(), name)?
            .step_rule()
            .plan()?;
        plan.plan_time_us = 0;
        let Some(sh) = s.ships.first() else {
            return Err(ExperimentError::Scenario {
                scenario: (*name).to_string(),
                message: "a moving-ship situation without a moving ship".into(),
            });
        };
        let own_domain_m = s.own_ship.domain_radius_m.unwrap_or(radius);
        let min_distance_m = plan
            .audit
            .as_ref()
            .and_then(|a| a.distance_per_ship_m.first().copied())
            .unwrap_or(f64::NAN);
        // Distance against time.
        let c = sh.course_deg.to_radians();
        let distance_series: Vec<(f64, f64)> = plan
            .steps
            .iter()
            .flat_map(|st| st.track.iter())
            .map(|p| {
                let (x, y) = (
                    sh.x_east_m + sh.speed_mps * p.t_s * c.sin(),
                    sh.y_north_m + sh.speed_mps * p.t_s * c.cos(),
                );
                (
                    p.t_s,
                    ((p.x_east_m - x).powi(2) + (p.y_north_m - y).powi(2)).sqrt(),
                )
            })
            .collect();
        situations.push(Situation {
            number: k + 1,
            name: (*name).to_string(),
            own_domain_m,
            domain_sum_m: own_domain_m + sh.domain_radius_m,
            min_distance_m,
            steered: plan.summary.steering_count > 0,
            paper_min_distance_m: *paper_min,
            paper_steered: k == 2,
            distance_series,
            scenario: s,
            plan,
        });
    }
    Ok(MovingShips {
        radius_m: radius,
        situations,
    })
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

impl MovingShips {
    /// The report's section "Figs. 26–31".
    pub fn report(&self) -> String {
        let mut r = String::new();
        let _ = writeln!(r, "## Figs. 26–31: the three moving-ship situations\n\nOwn domain 600 m, other ship 900 m: the domains touch at 1500 m. The paper gives no initial positions or speeds; ours are in `scenarios/situation-*.ron`.\n\n| situation | min distance (m), re-simulated | paper | domains (m) | steered | paper |\n|---|---|---|---|---|---|");
        for s in &self.situations {
            let _ = writeln!(
                r,
                "| {} | {:.0} | {:.0} | {:.0} | {} | {} |",
                s.number,
                s.min_distance_m,
                s.paper_min_distance_m,
                s.domain_sum_m,
                yes(s.steered),
                yes(s.paper_steered)
            );
        }
        let apart = self
            .situations
            .iter()
            .all(|s| s.min_distance_m > s.domain_sum_m);
        let as_paper = self.situations.iter().all(|s| s.steered == s.paper_steered);
        let _ = writeln!(r, "\n![s3](figures/fig30-situation-3-snapshot.svg)\n![s3 distance](figures/fig31-situation-3-distance.svg)\n\nAll three stay above the sum of the domains: {}; only situation 3 steers: {} (the paper: yes and yes). Our distances differ because the encounter geometry is ours. In situation 3 the disc of minimal radius R_x (eqs. 14–20) makes the own ship pass astern close to the limit (the paper: 1777 m); the per-cell check, not the disc, keeps the last metres.\n", yes(apart), yes(as_paper));
        r
    }

    /// Per situation, the snapshot (Figs. 26, 28, 30) and the distance chart (27, 29, 31).
    pub fn figures(&self) -> Vec<(String, String)> {
        let mut figures = Vec::new();
        for (k, s) in self.situations.iter().enumerate() {
            let (snapshot, distance) = (26 + 2 * k, 27 + 2 * k);
            figures.push((
                format!("fig{snapshot}-{}-snapshot.svg", s.name),
                plot_svg(&s.plan, &s.scenario, self.radius_m, s.own_domain_m),
            ));
            let series = &s.distance_series;
            let tmax = series.last().map_or(1.0, |p| p.0);
            let dmax = series.iter().map(|p| p.1).fold(0.0, f64::max);
            let mut f = Figure::new(640.0, 400.0, (0.0, tmax), (0.0, 1.05 * dmax), false);
            f.labels(
                &format!(
                    "Fig. {distance}: distance between the ships, situation {}",
                    s.number
                ),
                "time (s)",
                "distance (m)",
            );
            f.polyline(series, Style::line("#1f77b4", 1.8));
            let sum = s.domain_sum_m;
            f.polyline(&[(0.0, sum), (tmax, sum)], Style::dashed("#d62728", 1.2));
            f.legend("#1f77b4", "planned distance");
            f.legend("#d62728", "sum of the domain radii");
            figures.push((format!("fig{distance}-{}-distance.svg", s.name), f.to_svg()));
        }
        figures
    }

    /// `results.json`'s `dynamic`.
    pub fn to_json(&self) -> Value {
        Value::Array(
            self.situations
                .iter()
                .map(|s| json!({"situation": s.number, "name": s.name, "min_distance_m": s.min_distance_m, "domain_sum_m": s.domain_sum_m, "steered": s.steered, "paper_min_distance_m": s.paper_min_distance_m}))
                .collect(),
        )
    }
}
