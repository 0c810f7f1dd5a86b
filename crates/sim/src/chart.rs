//! The executed run drawn: `plot.svg` (the tracks as sailed), `plan.geojson` (the same as
//! GeoJSON, in WGS84 where the scenario has an origin) and `replay.html` (the run played back
//! in time, `cgtc-plot`'s replay page), for `cgtc simulate --out`.
//!
//! The plot: obstacles with their clearance rings, the destination and its arrival circle, the
//! own ship's executed track coloured by its rudder (blue to port, red to starboard: the plans'
//! colours), every other ship's executed track, and for each ship the instant of its least
//! distance: both ships' positions joined by a line, the ship's domain there; the events (a
//! replan's start as a dot, an emergency as a red ring) on the own track.

use cgtc_mmg::TrackPoint;
use cgtc_planner::geojson::{feature, round, GeoWriter};
use cgtc_planner::replay::{
    engine_order_text as order_text, replay_discs, replay_samples, replay_shapes,
};
use cgtc_planner::{PlanError, Scenario};
use cgtc_plot::replay::{Body, Happening, Mark, Replay, TimedPath};
use cgtc_plot::{padded_extent, signed_color, Figure, Style};
use serde_json::{json, Value};

use crate::events::Event;
use crate::run::{judge_executed, Run};

/// The rudder angle at which the track's colour saturates (deg), as in the plans' plots.
const RUDDER_SPAN_DEG: f64 = 35.0;

/// The track's colour for a rudder angle, as the plans' plots draw it: grey below 0.5°, else
/// the side's colour at no less than 40 %.
fn rudder_color(rudder_deg: f64) -> String {
    signed_color(rudder_deg / RUDDER_SPAN_DEG, 0.5 / RUDDER_SPAN_DEG, 0.4)
}

/// The track sample at time `t_s` (the last at or before it).
fn at(track: &[TrackPoint], t_s: f64) -> Option<&TrackPoint> {
    let i = track.partition_point(|p| p.t_s <= t_s + 1e-9);
    track.get(i.checked_sub(1)?)
}

fn ship_name(run: &Run, j: usize) -> String {
    match run.ship_names.get(j) {
        Some(n) if !n.is_empty() => n.clone(),
        _ => format!("ships[{j}]"),
    }
}

/// `plot.svg` of an executed run of `scenario`. Deterministic text.
pub fn run_svg(scenario: &Scenario, run: &Run) -> String {
    let d = &scenario.destination;
    let mut xs = vec![d.x_east_m];
    let mut ys = vec![d.y_north_m];
    for p in run.own.iter().chain(run.ships.iter().flatten()) {
        xs.push(p.x_east_m);
        ys.push(p.y_north_m);
    }
    for ob in &scenario.obstacles {
        xs.extend([ob.x_east_m - ob.radius_m, ob.x_east_m + ob.radius_m]);
        ys.extend([ob.y_north_m - ob.radius_m, ob.y_north_m + ob.radius_m]);
    }
    let (x_range, y_range) = padded_extent(&xs, &ys, 0.6 * run.own_domain_m.max(100.0));
    let mut f = Figure::new(900.0, 760.0, x_range, y_range, true);
    for pg in &scenario.polygons {
        let rings: Vec<Vec<(f64, f64)>> = std::iter::once(pg.points.clone())
            .chain(pg.holes.iter().cloned())
            .collect();
        f.polygon(&rings, Style::filled("#7a6a4f", "#d9cba3", 0.9));
    }
    let replans = run
        .events
        .iter()
        .filter(|e| matches!(e, Event::Replan { .. }))
        .count();
    let title = format!(
        "{} (closed loop): {}, {} replans, {} domains entered",
        run.scenario,
        if run.reached {
            "reached"
        } else {
            "not reached"
        },
        replans,
        run.domain_violations.len()
    );
    f.labels(&title, "east (m)", "north (m)");
    for ob in &scenario.obstacles {
        f.circle(
            ob.x_east_m,
            ob.y_north_m,
            ob.radius_m,
            Style::filled("#555", "#999", 0.5),
        );
        if run.clearance_m > 0.0 {
            f.circle(
                ob.x_east_m,
                ob.y_north_m,
                ob.radius_m + run.clearance_m,
                Style::dashed("#999", 0.8),
            );
        }
    }
    f.circle(
        d.x_east_m,
        d.y_north_m,
        d.arrival_tolerance_m,
        Style::dashed("#2ca02c", 1.0),
    );
    for (j, track) in run.ships.iter().enumerate() {
        let pts: Vec<(f64, f64)> = track.iter().map(|p| (p.x_east_m, p.y_north_m)).collect();
        f.polyline(&pts, Style::line("#8c564b", 1.0));
        // The instant of the least distance: both ships there, joined, and the ship's domain.
        let t = run.min_distance_t_s.get(j).copied().unwrap_or(0.0);
        if let (Some(o), Some(s)) = (at(&run.own, t), at(track, t)) {
            f.polyline(
                &[(o.x_east_m, o.y_north_m), (s.x_east_m, s.y_north_m)],
                Style::dashed("#444", 0.8),
            );
            let sum = run.domain_sum_per_ship_m.get(j).copied().unwrap_or(0.0);
            f.circle(
                s.x_east_m,
                s.y_north_m,
                (sum - run.own_domain_m).max(1.0),
                Style::dashed("#8c564b", 0.8),
            );
            f.dot(s.x_east_m, s.y_north_m, 2.5, "#8c564b");
            f.dot(o.x_east_m, o.y_north_m, 2.5, "#000");
            f.label(
                s.x_east_m,
                s.y_north_m,
                &format!(
                    "{} at {:.0} s: {:.0} m",
                    ship_name(run, j),
                    t,
                    run.min_distance_per_ship_m.get(j).copied().unwrap_or(0.0)
                ),
                "#333",
            );
        }
    }
    // The own track in runs of one colour (one polyline each, not one per step).
    let mut k = 0;
    while k + 1 < run.own.len() {
        let color = rudder_color(run.own[k].rudder_deg);
        let mut pts = vec![(run.own[k].x_east_m, run.own[k].y_north_m)];
        while k + 1 < run.own.len() {
            k += 1;
            pts.push((run.own[k].x_east_m, run.own[k].y_north_m));
            if rudder_color(run.own[k].rudder_deg) != color {
                break;
            }
        }
        f.polyline(&pts, Style::line(&color, 2.0));
    }
    for e in &run.events {
        match e {
            Event::Replan { start_t_s, .. } => {
                if let Some(p) = at(&run.own, *start_t_s) {
                    f.dot(p.x_east_m, p.y_north_m, 2.0, "#ff7f0e");
                }
            }
            Event::Emergency { t_s, .. } => {
                if let Some(p) = at(&run.own, *t_s) {
                    f.circle(
                        p.x_east_m,
                        p.y_north_m,
                        0.3 * run.own_domain_m.max(100.0),
                        Style::line("#d62728", 1.5),
                    );
                }
            }
            Event::ReplanFailedKept { .. } => {}
        }
    }
    f.legend(
        &rudder_color(-RUDDER_SPAN_DEG),
        "own ship as sailed, port rudder",
    )
    .legend(
        &rudder_color(RUDDER_SPAN_DEG),
        "own ship as sailed, starboard rudder",
    )
    .legend(&rudder_color(0.0), "own ship as sailed, rudder amidships")
    .legend(
        "#8c564b",
        "other ships as sailed; domain at the least distance",
    )
    .legend("#ff7f0e", "a new plan takes over")
    .legend("#d62728", "emergency manoeuvre");
    f.to_svg()
}

/// `plan.geojson` of an executed run: the own ship's track (per-coordinate `t_s`,
/// `heading_deg`, `rudder_deg`), every ship's track, each ship's domain at the least distance,
/// the events as points on the own track, the obstacles and the destination.
pub fn run_geojson(scenario: &Scenario, run: &Run) -> Result<Value, PlanError> {
    let w = GeoWriter::new(scenario)?;
    let mut features = Vec::new();
    let track_feature = |track: &[TrackPoint], props: Value| -> Result<Value, PlanError> {
        let mut t = Vec::with_capacity(track.len());
        let mut heading = Vec::with_capacity(track.len());
        let mut rudder = Vec::with_capacity(track.len());
        for p in track {
            t.push(round(p.t_s, 1e3));
            heading.push(round(
                w.heading(p.x_east_m, p.y_north_m, p.heading_deg)?,
                1e4,
            ));
            rudder.push(round(p.rudder_deg, 1e4));
        }
        let mut props = props;
        props["t_s"] = json!(t);
        props["heading_deg"] = json!(heading);
        props["rudder_deg"] = json!(rudder);
        Ok(feature(
            w.line(track.iter().map(|p| (p.x_east_m, p.y_north_m)))?,
            props,
        ))
    };
    features.push(track_feature(
        &run.own,
        json!({"kind": "executed_track", "ship": "own", "scenario": run.scenario,
               "reached": run.reached, "reason": run.reason}),
    )?);
    for (j, track) in run.ships.iter().enumerate() {
        features.push(track_feature(
            track,
            json!({"kind": "ship_executed_track", "ship": j, "name": ship_name(run, j)}),
        )?);
        let t = run.min_distance_t_s.get(j).copied().unwrap_or(0.0);
        if let Some(s) = at(track, t) {
            let sum = run.domain_sum_per_ship_m.get(j).copied().unwrap_or(0.0);
            features.push(feature(
                w.circle(s.x_east_m, s.y_north_m, (sum - run.own_domain_m).max(1.0))?,
                json!({"kind": "ship_domain", "ship": j, "name": ship_name(run, j),
                       "t_s": round(t, 1e3), "at": "least_distance",
                       "distance_m": round(run.min_distance_per_ship_m.get(j).copied().unwrap_or(0.0), 1e3)}),
            ));
        }
    }
    for e in &run.events {
        let (t, kind) = match e {
            Event::Replan { start_t_s, .. } => (*start_t_s, "replan"),
            Event::ReplanFailedKept { t_s, .. } => (*t_s, "replan_failed_kept"),
            Event::Emergency { t_s, .. } => (*t_s, "emergency"),
        };
        if let Some(p) = at(&run.own, t) {
            features.push(feature(
                json!({"type": "Point", "coordinates": w.position(p.x_east_m, p.y_north_m)?}),
                json!({"kind": "event", "event": kind, "t_s": round(t, 1e3),
                       "detail": serde_json::to_value(e).unwrap_or(Value::Null)}),
            ));
        }
    }
    features.extend(w.scenario_features()?);
    w.collection(features)
}

/// The replay of an executed run (`replay.html` of `cgtc simulate --out`): the own ship on its
/// executed track (`tracks.csv`'s samples) with its domain, every ship on its executed track
/// with its domain, each plan in force (dashed) while it was, the cells' ends of each, and as
/// they happen the replans and emergencies (every planning ship's too), each ship's closest
/// approach and — where the judges apply (every ship on a straight line) — the COLREGs
/// judge's story of each encounter, and the arrival.
pub fn run_replay(scenario: &Scenario, run: &Run) -> Replay {
    let bodies = std::iter::once(Body {
        name: "own ship".into(),
        color: "#1f77b4".into(),
        own: true,
        domain_m: run.own_domain_m,
        track: replay_samples(&run.own),
    })
    .chain(run.ships.iter().enumerate().map(|(j, track)| Body {
        name: ship_name(run, j),
        color: "#8c564b".into(),
        own: false,
        domain_m:
            (run.domain_sum_per_ship_m.get(j).copied().unwrap_or(0.0) - run.own_domain_m).max(0.0),
        track: replay_samples(track),
    }))
    .collect();
    let own_at = |t: f64| at(&run.own, t).map(|p| (p.x_east_m, p.y_north_m));
    let mut events = Vec::new();
    let mut push = |t_s: f64, kind: &str, text: String, place: Option<(f64, f64)>| {
        events.push(Happening {
            t_s,
            kind: kind.into(),
            text,
            at: place,
        });
    };
    let describe = |e: &Event| match e {
        Event::Replan {
            t_s,
            trigger,
            start_t_s,
            ..
        } => (
            *t_s,
            "replan",
            format!(
                "replan ({}): a new plan from {start_t_s:.0} s",
                serde_json::to_value(trigger)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_string))
                    .unwrap_or_default()
            ),
        ),
        Event::ReplanFailedKept { t_s, reason, .. } => (
            *t_s,
            "replan-failed",
            format!("no new plan ({reason}); the plan in force is kept"),
        ),
        Event::Emergency { t_s, reason, .. } => (
            *t_s,
            "emergency",
            format!("emergency: rudder hard to starboard ({reason})"),
        ),
    };
    for e in &run.events {
        let (t, kind, text) = describe(e);
        push(t, kind, text, own_at(t));
    }
    for p in &run.planners {
        for e in &p.events {
            let (t, kind, text) = describe(e);
            let place = run
                .ships
                .get(p.ship)
                .and_then(|tr| at(tr, t))
                .map(|q| (q.x_east_m, q.y_north_m));
            push(
                t,
                &format!("ship-{kind}"),
                format!("{}: {text}", p.name),
                place,
            );
        }
    }
    match judge_executed(scenario, run) {
        Some((reports, _)) => {
            for r in &reports {
                let t_cpa = run.min_distance_t_s.get(r.ship).copied().unwrap_or(0.0);
                for m in r.timeline(&ship_name(run, r.ship), t_cpa) {
                    let place = if m.kind == "colregs" {
                        None
                    } else {
                        own_at(m.t_s)
                    };
                    push(m.t_s, m.kind, m.text, place);
                }
            }
        }
        None => {
            for (j, d) in run.min_distance_per_ship_m.iter().enumerate() {
                let t = run.min_distance_t_s.get(j).copied().unwrap_or(0.0);
                let sum = run.domain_sum_per_ship_m.get(j).copied().unwrap_or(0.0);
                let inside = run.domain_violations.contains(&j);
                push(
                    t,
                    if inside { "domain-violation" } else { "cpa" },
                    format!(
                        "{}: least distance {d:.0} m (the domains' sum {sum:.0} m)",
                        ship_name(run, j)
                    ),
                    own_at(t),
                );
            }
        }
    }
    push(
        run.end_t_s,
        "end",
        format!(
            "{} ({})",
            if run.reached {
                "reached"
            } else {
                "not reached"
            },
            run.reason
        ),
        own_at(run.end_t_s),
    );
    // The engine orders as they were rung: each plan's while it was in force, where the
    // governor's target changes (the service speed before any order).
    let mut order_mps = run.own_speed_mps;
    for (k, p) in run.plans.iter().enumerate() {
        let until = run.plans.get(k + 1).map_or(run.end_t_s, |n| n.from_t_s);
        let orders: Vec<(f64, f64)> = if p.speed_orders.is_empty() {
            vec![(p.from_t_s, run.own_speed_mps)]
        } else {
            p.speed_orders.clone()
        };
        for (t, u) in orders.into_iter().filter(|&(t, _)| t < until) {
            if u != order_mps {
                push(
                    t,
                    "speed",
                    order_text(order_mps, u, run.own_speed_mps),
                    own_at(t),
                );
                order_mps = u;
            }
        }
    }
    events.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    let mut paths = Vec::new();
    let mut marks = Vec::new();
    for (k, p) in run.plans.iter().enumerate() {
        let until = run.plans.get(k + 1).map_or(run.end_t_s, |n| n.from_t_s);
        if p.track.is_empty() {
            continue;
        }
        paths.push(TimedPath {
            label: format!("plan {k}, from {:.0} s", p.from_t_s),
            from_t_s: p.from_t_s,
            until_t_s: until,
            points: p.track.iter().map(|q| (q.x_east_m, q.y_north_m)).collect(),
        });
        for &e in p.cell_ends_t_s.iter().filter(|&&e| e <= until) {
            if let Some(q) = at(&p.track, e) {
                marks.push(Mark {
                    t_s: e,
                    x_east_m: q.x_east_m,
                    y_north_m: q.y_north_m,
                });
            }
        }
    }
    let replans = run
        .events
        .iter()
        .filter(|e| matches!(e, Event::Replan { .. }))
        .count();
    Replay {
        title: format!("{} (closed loop)", run.scenario),
        subtitle: format!(
            "{} ({}); {} replans, domains entered {}, clearance not kept at {} obstacles",
            if run.reached {
                "reached"
            } else {
                "not reached"
            },
            run.reason,
            replans,
            run.domain_violations.len(),
            run.clearance_violations.len()
        ),
        end_t_s: run.end_t_s,
        discs: replay_discs(scenario),
        shapes: replay_shapes(scenario),
        bodies,
        paths,
        marks,
        events,
    }
}

/// `replay.html` of an executed run ([`run_replay`]). Deterministic text.
pub fn run_replay_html(scenario: &Scenario, run: &Run) -> String {
    cgtc_plot::replay::replay_html(&run_replay(scenario, run))
}
