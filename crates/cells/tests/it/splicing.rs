//! Rule 1 in action: cells laid end to end are what the ship sails when it is given their
//! rudder schedules one after another without stopping.

use cgtc_cells::{CellSimulator, Pose};
use cgtc_mmg::frame::rad_to_deg;
use cgtc_mmg::{RudderCommand, RudderSchedule, Ship, ShipState, Vessel};

use crate::default_lib;

/// Allowed end-position difference, as a fraction of R (the 1 %).
const SPLICE_POSITION_FRACTION: f64 = 0.01;
/// Allowed end-heading difference (deg).
const SPLICE_HEADING_DEG: f64 = 1.0;

/// The rudder orders of one cell started at `t0_s`: δ₀, then zero at the release.
fn push_orders(commands: &mut Vec<RudderCommand>, t0_s: f64, rudder_deg: f64, release_s: f64) {
    commands.push(RudderCommand {
        t_s: t0_s,
        rudder_deg,
    });
    commands.push(RudderCommand {
        t_s: t0_s + release_s,
        rudder_deg: 0.0,
    });
}

#[test]
fn six_spliced_cells_match_one_continuous_simulation() {
    let lib = default_lib();
    let vessel = Vessel::bundled(lib.vessel()).expect("vessel");
    lib.check_vessel(&vessel).expect("same vessel");
    let cs = CellSimulator::new(Ship::new(vessel).expect("ship"), lib.settings()).expect("sim");
    // Mixed signs, both ±90° cells.
    let rudders = [
        lib.rudder_min_deg(),
        12.0,
        -7.3,
        lib.rudder_max_deg(),
        3.0,
        -20.0,
    ];
    let mut pose = Pose::new(0.0, 0.0, 0.0);
    let mut commands = Vec::new();
    let mut t0 = 0.0;
    for &d in &rudders {
        let cell = cs.cell(d, lib.hold_time_s()).expect("cell");
        push_orders(&mut commands, t0, d, cell.release_s);
        let end = pose.to_world(cell.end_x_m, cell.end_y_m);
        pose = Pose::new(end.x, end.y, pose.heading_deg + cell.heading_change_deg);
        t0 += cell.duration_s;
    }
    let schedule = RudderSchedule {
        commands,
        duration_s: t0,
    };
    let track = cs
        .simulator()
        .run_schedule(
            ShipState::straight(0.0, 0.0, 0.0, lib.speed_mps()),
            &schedule,
        )
        .expect("continuous run");
    // Interpolate the continuous run at exactly t0.
    let k = track
        .iter()
        .position(|s| s.t_s >= t0)
        .expect("reaches the end");
    let (a, b) = (&track[k - 1], &track[k]);
    let f = (t0 - a.t_s) / (b.t_s - a.t_s);
    let x = a.x_east_m + (b.x_east_m - a.x_east_m) * f;
    let y = a.y_north_m + (b.y_north_m - a.y_north_m) * f;
    let h = rad_to_deg(a.heading_rad + (b.heading_rad - a.heading_rad) * f);
    let dp = ((x - pose.x_east_m).powi(2) + (y - pose.y_north_m).powi(2)).sqrt();
    let dh = (h - pose.heading_deg).abs();
    eprintln!("splicing: 6 cells, {t0:.1} s: end position differs by {dp:.3} m ({:.4} % of R), heading by {dh:.4}°", 100.0 * dp / lib.settings().radius_m);
    assert!(
        dp < SPLICE_POSITION_FRACTION * lib.settings().radius_m,
        "position {dp} m"
    );
    assert!(dh < SPLICE_HEADING_DEG, "heading {dh}°");
}

/// Issue 11's splicing target: ten cells spliced agree with one continuous run within 1 m and
/// 0.05°.
const EXACT_SPLICE_POSITION_M: f64 = 1.0;
/// Heading part of the target (deg).
const EXACT_SPLICE_HEADING_DEG: f64 = 0.05;

#[test]
fn ten_cells_spliced_with_their_sensitivity_match_one_continuous_run() {
    use cgtc_cells::{splice_error, Splicing};
    let lib = default_lib();
    let vessel = Vessel::bundled(lib.vessel()).expect("vessel");
    let cs = CellSimulator::new(Ship::new(vessel).expect("ship"), lib.settings()).expect("sim");
    let mixed = [12.0, -7.3, 30.0, -20.0, 3.0, -35.0, 22.0, -1.0, 17.0, -28.0];
    for (name, rudders) in [
        ("ten +22° cells", vec![22.0; 10]),
        ("ten −35° cells", vec![-35.0; 10]),
        ("a mixed sequence of ten", mixed.to_vec()),
    ] {
        let before = splice_error(&cs, lib.hold_time_s(), &rudders, Splicing::EndPose).expect("a");
        let tail = splice_error(&cs, lib.hold_time_s(), &rudders, Splicing::Tail).expect("b");
        let after =
            splice_error(&cs, lib.hold_time_s(), &rudders, Splicing::Sensitivity).expect("c");
        eprintln!(
            "{name}: at the end pose {:.3} m {:+.4}°; with the tail {:.3} m {:+.4}°; with the sensitivity {:.3} m {:+.4}°",
            before.position_m, before.heading_deg, tail.position_m, tail.heading_deg, after.position_m, after.heading_deg
        );
        assert!(
            after.position_m < EXACT_SPLICE_POSITION_M
                && after.heading_deg.abs() < EXACT_SPLICE_HEADING_DEG,
            "{name}: {after:?}"
        );
        assert!(after.position_m < before.position_m, "{name}");
    }
    // The measurement on main, reproduced with the ship main had then (the empirical
    // estimate, now `paper-usv-empirical`, at its own calibrated hold time): six +22° cells at
    // their end poses are 3.6 m and 0.28° off, of the sign of the turn (the ship keeps turning
    // after each cell).
    let empirical = Vessel::bundled("paper-usv-empirical").expect("vessel");
    let settings = cgtc_cells::identify::paper_settings(&empirical).expect("settings");
    let hold_s = cgtc_cells::identify::fig13_response(&empirical, &settings)
        .expect("calibrated")
        .hold_time_s;
    let cs = CellSimulator::new(Ship::new(empirical).expect("ship"), &settings).expect("sim");
    let six = splice_error(&cs, hold_s, &[22.0; 6], Splicing::EndPose).expect("six");
    assert!((six.position_m - 3.6).abs() < 0.05, "{six:?}");
    assert!((six.heading_deg + 0.28).abs() < 0.005, "{six:?}");
}

#[test]
fn a_single_cell_is_its_own_continuous_run() {
    use cgtc_cells::{splice_error, Splicing};
    let lib = default_lib();
    let vessel = Vessel::bundled(lib.vessel()).expect("vessel");
    let cs = CellSimulator::new(Ship::new(vessel).expect("ship"), lib.settings()).expect("sim");
    for d in [lib.rudder_min_deg(), -7.3, 22.0] {
        let e = splice_error(&cs, lib.hold_time_s(), &[d], Splicing::EndPose).expect("one");
        assert!(
            e.position_m < 1e-3 && e.heading_deg.abs() < 1e-4,
            "{d}: {e:?}"
        );
    }
}

/// What the planners do: each cell generated from the library at the previous cell's end pose,
/// which carries that cell's end state ([`Pose::carry`]); compared with one continuous run of
/// the same rudder orders (the continuous run from `cgtc-mmg` directly, steps aligned to the
/// orders), the 1 m and 0.05° after ten cells.
#[test]
fn library_cells_laid_at_carried_poses_match_one_continuous_run() {
    let lib = default_lib();
    let vessel = Vessel::bundled(lib.vessel()).expect("vessel");
    let cs = CellSimulator::new(Ship::new(vessel).expect("ship"), lib.settings()).expect("sim");
    let mixed = [12.0, -7.3, 30.0, -20.0, 3.0, -35.0, 22.0, -1.0, 17.0, -28.0];
    for (name, rudders) in [
        ("ten +22° cells", vec![22.0; 10]),
        ("ten −35° cells", vec![-35.0; 10]),
        ("a mixed sequence of ten", mixed.to_vec()),
    ] {
        let (mut carried, mut steady) = (Pose::new(0.0, 0.0, 0.0), Pose::new(0.0, 0.0, 0.0));
        let mut commands = Vec::new();
        let mut t0 = 0.0;
        for &d in &rudders {
            let cell = lib.generate(&carried, d).expect("cell");
            push_orders(&mut commands, t0, d, cell.release_s);
            t0 += cell.duration_s;
            carried = cell.end;
            // The same cell laid from steady running at the previous end: what laying at the
            // end pose alone gives.
            let plain = lib.generate(&steady, d).expect("cell");
            steady = Pose::new(
                plain.end.x_east_m,
                plain.end.y_north_m,
                plain.end.heading_deg,
            );
        }
        let schedule = RudderSchedule {
            commands,
            duration_s: t0,
        };
        let track = cs
            .simulator()
            .run_schedule_aligned(
                ShipState::straight(0.0, 0.0, 0.0, lib.speed_mps()),
                &schedule,
            )
            .expect("continuous run");
        let last = track[track.len() - 1];
        let off = |p: &Pose| {
            (
                (last.x_east_m - p.x_east_m).hypot(last.y_north_m - p.y_north_m),
                p.heading_deg - rad_to_deg(last.heading_rad),
            )
        };
        let (dp, dh) = off(&carried);
        let (dp0, dh0) = off(&steady);
        eprintln!(
            "{name}: laid at carried poses {dp:.3} m {dh:+.4}°; at steady end poses {dp0:.3} m {dh0:+.4}°"
        );
        assert!(
            dp < EXACT_SPLICE_POSITION_M && dh.abs() < EXACT_SPLICE_HEADING_DEG,
            "{name}: {dp} m, {dh}°"
        );
        assert!(
            dp < dp0,
            "{name}: the carried state must help ({dp} against {dp0} m)"
        );
    }
}

/// `Cell::end_at` is `lay_at(..).end` without the track, from a steady and from a carried pose,
/// bit for bit (the search takes fan-cell ends from it and lays only the cells it must check).
#[test]
fn the_end_alone_is_the_laid_cells_end() {
    let lib = default_lib();
    let steady = Pose::new(120.0, -40.0, 33.0);
    let carried = lib.generate(&steady, 22.0).expect("cell").end;
    assert_ne!(carried.carry, cgtc_cells::Carry::STEADY);
    for cell in [
        &lib.cells()[0],
        &lib.cells()[lib.cells().len() / 2],
        &lib.cells()[lib.cells().len() - 1],
    ] {
        for p in [steady, carried] {
            assert_eq!(cell.end_at(&p), cell.lay_at(&p).end, "{}°", cell.rudder_deg);
        }
    }
}

/// `CellLibrary::generate_end` is `generate(..)`'s end and duration without the track, for
/// rudders between library cells and on them, from a steady and from a carried pose, bit for
/// bit (the search prunes a focused cell by where it ends before laying it).
#[test]
fn the_generated_end_alone_is_the_generated_cells_end() {
    let lib = default_lib();
    let steady = Pose::new(-300.0, 75.0, 201.0);
    let carried = lib.generate(&steady, -13.3).expect("cell").end;
    assert_ne!(carried.carry, cgtc_cells::Carry::STEADY);
    let on_cell = lib.cells()[lib.cells().len() / 3].rudder_deg;
    for rudder in [
        lib.rudder_min_deg(),
        -7.77,
        0.0,
        on_cell,
        4.06,
        lib.rudder_max_deg(),
    ] {
        for p in [steady, carried] {
            let cell = lib.generate(&p, rudder).expect("cell");
            let (end, duration_s) = lib.generate_end(&p, rudder).expect("end");
            assert_eq!(end, cell.end, "{rudder}°");
            assert_eq!(duration_s.to_bits(), cell.duration_s.to_bits(), "{rudder}°");
        }
    }
    assert!(lib
        .generate_end(&steady, lib.rudder_max_deg() + 1.0)
        .is_err());
}

#[test]
fn a_cell_with_no_rudder_and_no_hold_is_straight_running() {
    // Its two orders would fall at the same instant (δ₀ = 0 at t = 0, back to 0 at t = 0): the
    // schedule keeps one, and the cell is the straight run to the circle.
    let lib = default_lib();
    let vessel = Vessel::bundled(lib.vessel()).expect("vessel");
    let cs = CellSimulator::new(Ship::new(vessel).expect("ship"), lib.settings()).expect("sim");
    let c = cs.cell(0.0, 0.0).expect("a straight cell");
    assert_eq!(c.heading_change_deg, 0.0);
    assert_eq!(c.central_angle_deg, 0.0);
    assert!(
        (c.end_y_m - lib.settings().radius_m).abs() < 1e-9,
        "{}",
        c.end_y_m
    );
}

/// In a uniform steady current the water's frame is inertial and the hull's forces depend only
/// on the velocity through it, so a cell sailed in a current is the still-water cell moved by
/// the current times the time (Galilean invariance): every sample, the end pose and the state
/// carried on. Six cells chained: the last end is the still-water chain's moved by the current
/// times the whole duration; headings and carried states unchanged.
#[test]
fn a_cell_in_a_current_is_the_still_water_cell_moved_by_the_current_times_the_time() {
    let lib = default_lib();
    let c = [0.7, -0.4];
    let mut still = Pose::new(50.0, 20.0, 75.0);
    let mut moving = still.in_current(c);
    let mut t_total = 0.0;
    for rudder in [
        lib.rudder_min_deg(),
        12.0,
        -7.3,
        0.0,
        3.0,
        lib.rudder_max_deg(),
    ] {
        let a = lib.generate(&still, rudder).expect("cell");
        let b = lib.generate(&moving, rudder).expect("cell");
        assert_eq!(a.track.len(), b.track.len());
        for (p, q) in a.track.iter().zip(&b.track) {
            assert_eq!(p.t_s, q.t_s);
            // Moved by the current over the cells before and this one's time so far.
            let t = t_total + p.t_s;
            assert!(
                (q.x_east_m - p.x_east_m - c[0] * t).abs() < 1e-9,
                "{rudder}°: {p:?} {q:?}"
            );
            assert!(
                (q.y_north_m - p.y_north_m - c[1] * t).abs() < 1e-9,
                "{rudder}°"
            );
            assert_eq!(p.heading_deg, q.heading_deg);
        }
        let (e, d) = lib.generate_end(&moving, rudder).expect("end");
        assert_eq!(
            (e, d),
            (b.end, b.duration_s),
            "the end alone is the laid cell's"
        );
        assert_eq!(b.end.current_mps, c, "the current is carried on");
        assert_eq!(a.end.carry, b.end.carry);
        t_total += a.duration_s;
        still = a.end;
        moving = b.end;
    }
    assert!((moving.x_east_m - still.x_east_m - c[0] * t_total).abs() < 1e-6);
    assert!((moving.y_north_m - still.y_north_m - c[1] * t_total).abs() < 1e-6);
    assert_eq!(moving.heading_deg, still.heading_deg);
}
