//! `replay.html` of a plan (`cgtc plan --out`, the Python `Plan.replay_html`): the plan's data
//! put into `cgtc-plot`'s replay page, written here beside plan.json and the GeoJSON so that
//! every front end writes the same bytes. The closed loop (`cgtc-sim`) builds its runs' replays
//! from the same parts ([`replay_discs`], [`replay_samples`]).

use crate::{Plan, Scenario};

/// The colour of the own ship in the replays.
const OWN_COLOR: &str = "#1f77b4";
/// The colour of the other ships in the replays.
const SHIP_COLOR: &str = "#8c564b";

/// A ship's name as the plans' reasons give it: its name, else `ships[j]`.
fn ship_name(sh: &crate::MovingShip, j: usize) -> String {
    if sh.name.is_empty() {
        format!("ships[{j}]")
    } else {
        sh.name.clone()
    }
}

/// The scenario's obstacles (with the clearance) and destination as a replay's discs.
pub fn replay_discs(scenario: &Scenario) -> Vec<cgtc_plot::replay::Disc> {
    let clearance = scenario.settings.clearance_m;
    let mut discs: Vec<_> = scenario
        .obstacles
        .iter()
        .map(|ob| cgtc_plot::replay::Disc {
            name: ob.name.clone(),
            x_east_m: ob.x_east_m,
            y_north_m: ob.y_north_m,
            radius_m: ob.radius_m,
            ring_m: if clearance > 0.0 {
                ob.radius_m + clearance
            } else {
                0.0
            },
            goal: false,
        })
        .collect();
    let d = &scenario.destination;
    discs.push(cgtc_plot::replay::Disc {
        name: "destination".into(),
        x_east_m: d.x_east_m,
        y_north_m: d.y_north_m,
        radius_m: d.arrival_tolerance_m,
        ring_m: 0.0,
        goal: true,
    });
    discs
}

/// The scenario's polygon keep-outs as a replay's shapes.
pub fn replay_shapes(scenario: &Scenario) -> Vec<cgtc_plot::replay::Shape> {
    scenario
        .polygons
        .iter()
        .map(|pg| cgtc_plot::replay::Shape {
            name: pg.name.clone(),
            rings: std::iter::once(pg.points.clone())
                .chain(pg.holes.iter().cloned())
                .collect(),
        })
        .collect()
}

/// An engine order rung, in words: "engine order: slowing from 6.17 to 3.09 m/s (50 % of the
/// service speed)".
pub fn engine_order_text(from_mps: f64, to_mps: f64, service_mps: f64) -> String {
    let how = if to_mps < from_mps {
        "slowing"
    } else {
        "speeding up"
    };
    format!(
        "engine order: {how} from {from_mps:.2} to {to_mps:.2} m/s ({:.0} % of the service speed)",
        100.0 * to_mps / service_mps
    )
}

/// A track as a replay body's samples.
pub fn replay_samples(track: &[crate::TrackPoint]) -> Vec<cgtc_plot::replay::Sample> {
    track
        .iter()
        .map(|p| cgtc_plot::replay::Sample {
            t_s: p.t_s,
            x_east_m: p.x_east_m,
            y_north_m: p.y_north_m,
            heading_deg: p.heading_deg,
            rudder_deg: p.rudder_deg,
        })
        .collect()
}

/// The replay of a plan (`replay.html` of `cgtc plan --out`): the own ship on its planned
/// track (`trajectory.csv`'s samples) with its domain (`domain_m`), every ship on its course
/// at the same instants with its domain, the cells' ends, and the COLREGs judge's story of
/// each encounter (classified at t = 0, the first action, the closest approach, the rules
/// broken) as it happens.
pub fn plan_replay(plan: &Plan, scenario: &Scenario, domain_m: f64) -> cgtc_plot::replay::Replay {
    use cgtc_plot::replay::{Body, Happening, Mark, Replay, Sample, TimedPath};
    let own: Vec<_> = plan
        .steps
        .iter()
        .flat_map(|s| s.track.iter())
        .copied()
        .collect();
    let end_t = own.last().map_or(0.0, |p| p.t_s);
    let mut bodies = vec![Body {
        name: "own ship".into(),
        color: OWN_COLOR.into(),
        own: true,
        domain_m,
        track: replay_samples(&own),
    }];
    // Each ship on its straight course, sampled at the own ship's instants (exact for a
    // straight line, and the same-instant line then joins two samples).
    let mut cpa_t = Vec::with_capacity(scenario.ships.len());
    for (j, sh) in scenario.ships.iter().enumerate() {
        let target = crate::Target::from(sh);
        let mut track = Vec::with_capacity(own.len());
        let mut best = (f64::INFINITY, 0.0);
        for p in &own {
            let q = target.position_at(p.t_s);
            let d = (q.x - p.x_east_m).hypot(q.y - p.y_north_m);
            if d < best.0 {
                best = (d, p.t_s);
            }
            track.push(Sample {
                t_s: p.t_s,
                x_east_m: q.x,
                y_north_m: q.y,
                heading_deg: sh.course_deg,
                rudder_deg: 0.0,
            });
        }
        cpa_t.push(best.1);
        bodies.push(Body {
            name: ship_name(sh, j),
            color: SHIP_COLOR.into(),
            own: false,
            domain_m: sh.domain_radius_m,
            track,
        });
    }
    let mut events = Vec::new();
    let at = |t: f64| {
        let i = own.partition_point(|p| p.t_s <= t + 1e-9);
        own.get(i.saturating_sub(1))
            .map(|p| (p.x_east_m, p.y_north_m))
    };
    for e in &plan.encounters {
        let Some(sh) = scenario.ships.get(e.ship) else {
            continue;
        };
        let t_cpa = cpa_t.get(e.ship).copied().unwrap_or(0.0);
        for m in e.timeline(&ship_name(sh, e.ship), t_cpa) {
            let place = if m.kind == "colregs" { None } else { at(m.t_s) };
            events.push(Happening {
                t_s: m.t_s,
                kind: m.kind.into(),
                text: m.text,
                at: place,
            });
        }
    }
    // The engine orders as they are rung (the speed changes; the plot marks them too).
    let service_mps = plan.service_speed_mps.unwrap_or(f64::NAN);
    for s in &plan.steps {
        if let crate::StepReason::SpeedChange {
            from_speed_mps,
            to_speed_mps,
        } = s.reason
        {
            events.push(Happening {
                t_s: s.start_t_s,
                kind: "speed".into(),
                text: engine_order_text(from_speed_mps, to_speed_mps, service_mps),
                at: Some((s.start.x_east_m, s.start.y_north_m)),
            });
        }
    }
    if let Some(last) = plan.steps.last() {
        events.push(Happening {
            t_s: last.end_t_s,
            kind: "end".into(),
            text: format!("{:?}: {}", plan.status, plan.reason),
            at: Some((last.end.x_east_m, last.end.y_north_m)),
        });
    }
    events.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    Replay {
        title: plan.scenario.clone(),
        subtitle: format!(
            "{:?}: {} cells, {:.0} m, {:.0} s, {} steering actions ({})",
            plan.status,
            plan.steps.len(),
            plan.summary.distance_m,
            plan.summary.time_s,
            plan.summary.steering_count,
            plan.reason
        ),
        end_t_s: end_t,
        discs: replay_discs(scenario),
        shapes: replay_shapes(scenario),
        bodies,
        paths: vec![TimedPath {
            label: "the plan".into(),
            from_t_s: 0.0,
            until_t_s: end_t,
            points: own.iter().map(|p| (p.x_east_m, p.y_north_m)).collect(),
        }],
        marks: plan
            .steps
            .iter()
            .map(|s| Mark {
                t_s: s.end_t_s,
                x_east_m: s.end.x_east_m,
                y_north_m: s.end.y_north_m,
            })
            .collect(),
        events,
    }
}

/// `replay.html` of a plan ([`plan_replay`]). Deterministic text.
pub fn plan_replay_html(plan: &Plan, scenario: &Scenario, domain_m: f64) -> String {
    cgtc_plot::replay::replay_html(&plan_replay(plan, scenario, domain_m))
}
