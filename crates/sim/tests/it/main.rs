//! The closed loop against what can be worked out without it: the plan sailed where nothing
//! changes, a surprise that a plan made once cannot survive, determinism, bad input.

mod current;
mod planners;
mod speeds;

use cgtc_planner::{bundled_scenario, Scenario, Status};
use cgtc_sim::{simulate, tracks_csv, Event, Trigger};
use cgtc_world::{Behaviour, CourseChange};

fn surprise() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/closed-loop/surprise-turn.ron"
    );
    Scenario::load(std::path::Path::new(path)).expect("scenario")
}

#[test]
fn with_ships_on_their_courses_and_exact_sensing_the_loop_sails_the_first_plan() {
    // Nothing the plan assumed changes, so no replan is due, and the executed track is the
    // plan re-simulated: the audit's re-simulation (adaptive Dormand–Prince) and the loop's
    // (RK4 at 1/13 s, the loop's step split into whole steps) of the same rudder orders
    // agree on the least distances to well within a metre (measured 0.045, 0.050, 0.037 m).
    let s = bundled_scenario("three-ships").expect("bundled");
    let run = simulate(&s, None, 0, false, "three-ships").expect("run");
    assert!(run.reached, "{}", run.reason);
    assert!(run.events.is_empty(), "{:?}", run.events);
    assert!(run.domain_violations.is_empty());
    let plan = cgtc_planner::plan_scenario(s, None, "three-ships").expect("plan");
    assert_eq!(plan.status, Status::Reached);
    let audit = plan.audit.expect("audit");
    for (j, (a, b)) in run
        .min_distance_per_ship_m
        .iter()
        .zip(&audit.distance_per_ship_m)
        .enumerate()
    {
        assert!((a - b).abs() < 1.0, "ship {j}: loop {a} m, audit {b} m");
    }
}

#[test]
fn a_ship_turning_onto_a_collision_course_is_avoided_by_replanning_and_not_by_a_plan_made_once() {
    // surprise-turn.ron: at 300 s the other ship turns from 180° onto 234.8°, the collision
    // course worked out in the file (closest approach 0 for an instant turn). At 1°/s the turn
    // takes 55 s, in which it sails 275 m on an arc instead of the chord: the track is off the
    // straight collision line by well under 275 m, far inside the 1500 m domain sum.
    let s = surprise();
    let sum = 600.0 + 900.0;
    let closed = simulate(&s, None, 0, false, "surprise").expect("run");
    assert!(closed.reached, "{}", closed.reason);
    assert!(
        closed.min_distance_per_ship_m[0] >= sum,
        "closed loop {} m",
        closed.min_distance_per_ship_m[0]
    );
    // The first replan is triggered by the prediction, once the turn has moved the ship
    // 50 m off it (after 300 s, within the next periods), and starts at a cell's end.
    match closed.events.first() {
        Some(Event::Replan {
            t_s,
            trigger: Trigger::PredictionOff,
            start_t_s,
            ..
        }) => {
            assert!(*t_s > 300.0 && *t_s <= 400.0, "first replan at {t_s} s");
            assert!(start_t_s >= t_s);
        }
        other => panic!("expected a replan on the prediction, got {other:?}"),
    }
    // Planned once (no replan): the own ship holds on into it.
    let mut once = s.clone();
    once.settings.simulation.replan = false;
    let open = simulate(&once, None, 0, false, "surprise once").expect("run");
    assert!(open.events.is_empty());
    assert!(
        open.min_distance_per_ship_m[0] < 600.0,
        "planned once {} m",
        open.min_distance_per_ship_m[0]
    );
    assert_eq!(open.domain_violations, vec![0]);
}

#[test]
fn the_same_seed_gives_the_same_bytes_and_another_seed_other_ones() {
    let mut s = surprise();
    s.settings.simulation.sensing.position_sigma_m = 10.0;
    s.settings.simulation.sensing.course_sigma_deg = 1.0;
    s.settings.simulation.sensing.period_s = 5.0;
    let a = simulate(&s, None, 11, false, "a").expect("run");
    let b = simulate(&s, None, 11, false, "b").expect("run");
    let c = simulate(&s, None, 12, false, "c").expect("run");
    assert_eq!(tracks_csv(&a), tracks_csv(&b));
    assert_eq!(cgtc_sim::events_jsonl(&a), cgtc_sim::events_jsonl(&b));
    assert_ne!(cgtc_sim::events_jsonl(&a), cgtc_sim::events_jsonl(&c));
    // With 10 m and 1° of sensing error the loop still keeps the domains.
    for r in [&a, &c] {
        assert!(r.reached, "{}", r.reason);
        assert!(
            r.domain_violations.is_empty(),
            "{:?}",
            r.min_distance_per_ship_m
        );
    }
}

#[test]
fn bad_behaviours_and_settings_are_refused_naming_the_field() {
    let mut s = surprise();
    s.ships[0].behaviour = Behaviour::Course {
        changes: vec![
            CourseChange {
                t_s: 300.0,
                course_deg: 235.0,
                speed_mps: 5.0,
            },
            CourseChange {
                t_s: 200.0,
                course_deg: 180.0,
                speed_mps: 5.0,
            },
        ],
    };
    let e = simulate(&s, None, 0, false, "bad")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("ships[0].behaviour.changes[1].t_s"), "{e}");
    let mut s = surprise();
    s.ships[0].behaviour = Behaviour::Course {
        changes: vec![CourseChange {
            t_s: 300.0,
            course_deg: f64::NAN,
            speed_mps: 5.0,
        }],
    };
    let e = simulate(&s, None, 0, false, "bad")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("changes[0].course_deg"), "{e}");
    let mut s = surprise();
    s.settings.simulation.step_s = 2.0;
    let e = simulate(&s, None, 0, false, "bad")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("settings.simulation.step_s"), "{e}");
}

#[test]
fn behaviours_read_from_ron_and_json_alike() {
    let s = surprise();
    let json = serde_json::to_string(&s).expect("json");
    assert!(
        json.contains(r#""behaviour":{"Course":{"changes":[{"t_s":300.0"#),
        "{json}"
    );
    let back: Scenario = serde_json::from_str(&json).expect("back");
    assert_eq!(back, s);
}

#[test]
fn seeded_runs_over_behaviours_noise_and_current_never_error_and_repeat_byte_for_byte() {
    // A bounded few in every run; CGTC_SIM_RUNS=n for a longer pass (the issue's 2000: n runs
    // over the encounter suite's files and the static fields, every combination of behaviour,
    // sensing noise, own-fix noise and current in turn, seeds 0..n). Every run must come back
    // (no error, no panic); every 50th is run twice and must give the same bytes. The loop's
    // verdicts are measured in docs/closed-loop.md and printed here (`--nocapture`), not
    // asserted.
    let runs: usize = std::env::var("CGTC_SIM_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(6);
    let ron_files = |dir: &str| {
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .expect("suite")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "ron"))
            .collect();
        files.sort();
        files
    };
    let encounters = ron_files(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/encounters"
    ));
    let fields = ron_files(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/static"
    ));
    let speed = cgtc_mmg::Vessel::bundled("paper-usv")
        .expect("vessel")
        .service_speed_mps;
    let (mut reached, mut entered, mut too_close, mut replans, mut no_start) = (0, 0, 0, 0, 0);
    for k in 0..runs {
        // Behaviour 0 straight, 1 a surprise, 2 rule-following; noise of the other ships'
        // observations 0, 10 m and 1°, 30 m and 3°; own fixes 0, 5, 10 m; current none, 0.5
        // known, 0.5 unknown, 1.0 known. Odd runs on a static field, even on an encounter.
        let seed = k as u64;
        let f = if k % 2 == 0 {
            &encounters[(k * 37) % encounters.len()]
        } else {
            &fields[(k * 41) % fields.len()]
        };
        let mut s = Scenario::load(f).expect("scenario");
        match k % 3 {
            1 => s = cgtc_sim::with_surprises(&s, speed, seed),
            2 => s
                .ships
                .iter_mut()
                .for_each(|sh| sh.behaviour = Behaviour::Colregs),
            _ => {}
        }
        let sensing = &mut s.settings.simulation.sensing;
        (sensing.position_sigma_m, sensing.course_sigma_deg) =
            [(0.0, 0.0), (10.0, 1.0), (30.0, 3.0)][(k / 3) % 3];
        let own_sigma = [0.0, 5.0, 10.0][(k / 9) % 3];
        let (c, known) = [(0.0, true), (0.5, true), (0.5, false), (1.0, true)][(k / 27) % 4];
        let (s, _) = cgtc_sim::with_current(&s, c, known, own_sigma, seed);
        let a = simulate(&s, None, seed, false, "pass")
            .unwrap_or_else(|e| panic!("run {k} ({}): {e}", f.display()));
        if k % 50 == 0 {
            let b = simulate(&s, None, seed, false, "pass").expect("a run");
            assert_eq!(tracks_csv(&a), tracks_csv(&b), "run {k}");
            assert_eq!(
                cgtc_sim::events_jsonl(&a),
                cgtc_sim::events_jsonl(&b),
                "run {k}"
            );
        }
        // A run either sails or ends at once with no plan at the start (a field the surprise,
        // the current or the noise leaves no way through from the start), and says so.
        if a.end_t_s == 0.0 {
            assert!(
                a.reason.starts_with("no plan at the start"),
                "run {k}: {}",
                a.reason
            );
            no_start += 1;
        }
        reached += usize::from(a.reached);
        entered += usize::from(!a.domain_violations.is_empty());
        too_close += usize::from(!a.clearance_violations.is_empty());
        replans += a.events.len();
    }
    eprintln!(
        "{runs} runs: {reached} reached, {no_start} with no plan at the start, {entered} with a domain entered, {too_close} with a clearance not kept, {replans} events"
    );
}

#[test]
fn a_run_too_long_to_record_is_refused_before_it_starts() {
    // 5000 km north at paper-usv's service speed: the default limit, 3 × the straight run +
    // 30 min, is about 2.5e6 steps of 1 s; with ten ships, 11 tracks: about 2.8e7 samples,
    // over the 2e7 the loop records.
    let mut s = Scenario::free_water("paper-usv", 0.0, (0.0, 5.0e6));
    s.settings.max_steps = 10_000;
    for k in 0..10 {
        s.ships.push(cgtc_world::MovingShip {
            name: format!("far {k}"),
            x_east_m: 1.0e6 + 1.0e4 * k as f64,
            y_north_m: 0.0,
            course_deg: 90.0,
            speed_mps: 5.0,
            domain_radius_m: 500.0,
            behaviour: Behaviour::Straight,
        });
    }
    let e = simulate(&s, None, 0, false, "long")
        .expect_err("refused")
        .to_string();
    assert!(e.contains("max_time_s"), "{e}");
}

#[test]
fn the_executed_run_is_drawn_and_written_as_geojson_point_for_point() {
    let s = surprise();
    let run = simulate(&s, None, 0, false, "surprise").expect("run");
    let g = cgtc_sim::run_geojson(&s, &run).expect("geojson");
    let features = g["features"].as_array().expect("features");
    let own = features
        .iter()
        .find(|f| f["properties"]["kind"] == "executed_track")
        .expect("own track");
    let coords = own["geometry"]["coordinates"].as_array().expect("coords");
    // Every loop sample, in order, in the plane's metres (no origin), to the millimetre.
    assert_eq!(coords.len(), run.own.len());
    assert_eq!(
        own["properties"]["t_s"].as_array().map(Vec::len),
        Some(run.own.len())
    );
    for (c, p) in coords.iter().zip(&run.own).step_by(97) {
        assert!((c[0].as_f64().expect("x") - p.x_east_m).abs() <= 5e-4);
        assert!((c[1].as_f64().expect("y") - p.y_north_m).abs() <= 5e-4);
    }
    // The other ship's domain at the instant of the least distance: its centre that far
    // (less the domain sum's own part, measured to the own ship's position then).
    let ship = &run.ships[0];
    let t = run.min_distance_t_s[0];
    let k = ship.partition_point(|p| p.t_s <= t + 1e-9) - 1;
    let dom = features
        .iter()
        .find(|f| f["properties"]["kind"] == "ship_domain")
        .expect("domain");
    let ring = dom["geometry"]["coordinates"][0].as_array().expect("ring");
    let (mut cx, mut cy) = (0.0, 0.0);
    for v in &ring[..ring.len() - 1] {
        cx += v[0].as_f64().expect("x");
        cy += v[1].as_f64().expect("y");
    }
    let n = (ring.len() - 1) as f64;
    assert!((cx / n - ship[k].x_east_m).abs() < 0.01 && (cy / n - ship[k].y_north_m).abs() < 0.01);
    // One event point per event.
    let events = features
        .iter()
        .filter(|f| f["properties"]["kind"] == "event")
        .count();
    assert_eq!(events, run.events.len());
    let svg = cgtc_sim::run_svg(&s, &run);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(
        svg.contains("surprise-turn (closed loop): reached, 2 replans"),
        "title"
    );
}

#[test]
fn the_replay_shows_each_plan_while_in_force_and_every_ship_as_sailed() {
    let s = surprise();
    let run = simulate(&s, None, 0, false, "surprise").expect("run");
    let replans: Vec<f64> = run
        .events
        .iter()
        .filter_map(|e| match e {
            Event::Replan { t_s, .. } => Some(*t_s),
            _ => None,
        })
        .collect();
    assert!(!replans.is_empty(), "the surprise replans");
    // One plan in force from the start and one from each replan, at its trigger.
    let from: Vec<f64> = run.plans.iter().map(|p| p.from_t_s).collect();
    assert_eq!(
        from,
        std::iter::once(0.0).chain(replans).collect::<Vec<_>>()
    );
    let r = cgtc_sim::run_replay(&s, &run);
    // The paths follow each other without gap or overlap, from 0 to the run's end.
    assert_eq!(r.paths.len(), run.plans.len());
    assert_eq!(r.paths[0].from_t_s, 0.0);
    for w in r.paths.windows(2) {
        assert_eq!(w[0].until_t_s, w[1].from_t_s);
    }
    assert_eq!(r.paths.last().map(|p| p.until_t_s), Some(run.end_t_s));
    // Each plan in force starts where the own ship then was to within the loop's off-plan
    // allowance: the spliced track is the old plan up to the new plan's start.
    for p in &run.plans {
        let own = run
            .own
            .iter()
            .find(|q| q.t_s >= p.from_t_s)
            .expect("own sample");
        let first = p.track.first().expect("a plan's track");
        assert!(first.t_s >= p.from_t_s && first.t_s - p.from_t_s < 10.0);
        let d = (first.x_east_m - own.x_east_m).hypot(first.y_north_m - own.y_north_m);
        assert!(
            d <= s.settings.simulation.off_plan_m,
            "plan from {} s starts {d} m off the ship",
            p.from_t_s
        );
    }
    // Bodies: the own ship and each ship on its executed track, sample for sample.
    assert_eq!(r.bodies.len(), 1 + run.ships.len());
    assert_eq!(r.bodies[0].track.len(), run.own.len());
    assert_eq!(r.bodies[1].track.len(), run.ships[0].len());
    assert!(r.bodies[1]
        .track
        .iter()
        .zip(&run.ships[0])
        .all(|(a, b)| a.t_s == b.t_s && a.x_east_m == b.x_east_m && a.y_north_m == b.y_north_m));
    // The events in time order, every replan among them, the end last.
    assert!(r.events.windows(2).all(|w| w[0].t_s <= w[1].t_s));
    assert_eq!(
        r.events.iter().filter(|e| e.kind == "replan").count(),
        run.plans.len() - 1
    );
    assert_eq!(r.events.last().map(|e| e.kind.as_str()), Some("end"));
}

#[test]
fn the_runs_least_distance_to_each_polygon_is_the_brute_force_one() {
    // Was: only edges within the clearance + 100 m of a step were measured, so a polygon the run
    // passed farther off kept its distance at the start. Measured here against every edge of
    // every polygon, segment by segment (the world's segment distance, no grid).
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/geo/oresund.ron"
    );
    let s = Scenario::load(std::path::Path::new(path)).expect("scenario");
    let run = simulate(&s, None, 0, false, "oresund").expect("run");
    assert!(run.reached, "{}", run.reason);
    for (k, pg) in s.polygons.iter().enumerate() {
        let rings = pg.rings();
        let mut least = f64::INFINITY;
        for w in run.own.windows(2) {
            for ring in &rings {
                for i in 0..ring.len() {
                    least = least.min(cgtc_world::land::segment_segment_distance(
                        &w[0].point(),
                        &w[1].point(),
                        &ring[i],
                        &ring[(i + 1) % ring.len()],
                    ));
                }
            }
        }
        let got = run.min_clearance_per_polygon_m[k];
        assert!(
            (got - least).abs() < 1e-9,
            "polygon {k}: {got} against {least}"
        );
    }
    assert!(run.polygon_clearance_violations.is_empty());
}

/// The suite's enc-319 with surprise seed 1: ship 0 alters 235° at 2310 m and comes within
/// 12 m of the own ship (measured, `cgtc evaluate --simulate --surprise 1`). The entry is shown
/// unavoidable after the alteration, and the proof is checked against what happened: the own
/// ship's executed track is one of the tracks the bound holds, so at the proof's time it must
/// lie inside the circle the proof names.
#[test]
fn a_domain_entry_after_a_surprise_is_shown_unavoidable_and_the_executed_track_agrees() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/encounters/enc-319.ron"
    );
    let base = Scenario::load(std::path::Path::new(path)).expect("scenario");
    let speed = cgtc_mmg::Vessel::bundled("paper-usv")
        .expect("vessel")
        .service_speed_mps;
    let s = cgtc_sim::with_surprises(&base, speed, 1);
    let run = simulate(&s, None, 0, false, "enc-319").expect("run");
    assert!(
        run.domain_violations.contains(&0),
        "{:?}",
        run.domain_violations
    );
    let entries = cgtc_sim::surprise::unavoidable_entries(&run, &s);
    let (ship, t_alt, proof) = entries
        .iter()
        .find(|(j, _, _)| *j == 0)
        .expect("an entry for ship 0");
    assert_eq!(*ship, 0);
    let Behaviour::Course { changes } = &s.ships[0].behaviour else {
        panic!("a surprise is a course change");
    };
    assert_eq!(*t_alt, changes[0].t_s);
    let proof = proof.as_ref().expect("shown unavoidable");
    assert_eq!(proof.circles.len(), 1);
    let j = proof.circles[0];
    // The proof's time is counted from the own ship's sample at the alteration.
    let k = run.own.partition_point(|p| p.t_s < *t_alt);
    let t = run.own[k].t_s + proof.t_s;
    let at = |tr: &[cgtc_mmg::TrackPoint]| {
        let i = tr.partition_point(|p| p.t_s < t - 1e-9);
        (tr[i].x_east_m, tr[i].y_north_m, tr[i].t_s)
    };
    let (ox, oy, ot) = at(&run.own);
    let (sx, sy, st) = at(&run.ships[j]);
    assert!(
        (ot - t).abs() < 1e-6 && (st - t).abs() < 1e-6,
        "samples at {ot} and {st}, not {t}"
    );
    let d = (ox - sx).hypot(oy - sy);
    assert!(d < run.domain_sum_per_ship_m[j], "{d} m at {t} s");
}

#[test]
fn rule_following_ships_give_way_clear_of_the_own_ship_and_stand_on_when_overtaken() {
    // Encounters of the suite in which, with every ship `Colregs`, the own ship entered a
    // domain while the rule-following model turned a fixed 30° to starboard whatever the
    // situation (measured 2026-12-25 on 28c4d05, `cgtc evaluate --simulate --colregs`, 11 runs
    // in all): an overtaker on the own port quarter turning across its bow (enc-154: 1346 m of
    // 1500 m), and enc-079, -320, -422 (1392, 1149, 1443 m). And two that a first version of
    // the model now in `cgtc_sim::traffic` entered: a ship the own ship overtakes taking itself
    // for a crossing give-way ship once the own ship drew abeam (enc-209: 1358 m; now the
    // overtaking is held until past and clear), a slow crossing ship resuming its course as soon
    // as the range opened and closing again (enc-322: 1432 m; now it resumes only onto a course
    // that passes well clear). None is entered now.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/encounters");
    for name in [
        "enc-079", "enc-154", "enc-209", "enc-320", "enc-322", "enc-422",
    ] {
        let path = std::path::Path::new(dir).join(format!("{name}.ron"));
        let mut s = Scenario::load(&path).expect("scenario");
        s.ships
            .iter_mut()
            .for_each(|sh| sh.behaviour = Behaviour::Colregs);
        let run = simulate(&s, None, 0, false, name).expect("run");
        assert!(run.reached, "{name}: {}", run.reason);
        assert!(
            run.domain_violations.is_empty(),
            "{name}: least distances {:?} against {:?}",
            run.min_distance_per_ship_m,
            run.domain_sum_per_ship_m
        );
    }
}
