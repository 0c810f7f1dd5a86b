//! The reading of TUM's CommonOcean monitor that the manoeuvre prefers to keep quiet.

use cgtc_cells::TrackPoint;
use cgtc_mmg::frame::wrap_180_deg;
use cgtc_world::World;

/// True when TUM's CommonOcean monitor (`commonocean-rules` 1.0.3) would see no situation arise
/// along `track`, as its predicates compute it: for every ship, `collision_possible_soon`
/// (R_G1) never holds, `collision_possible` (the situations of R_G3–R_G6) never begins after
/// the start, and while it holds from the start the heading stays within `hold_deg` of the
/// first (R_G6's `no_turning`). The monitor builds its velocity obstacle toward the other
/// ship's present position and discards the shift by the other's velocity
/// (`VO.translate_rotate` returns a new polygon that `collision_possible` does not keep), so a
/// collision is "possible" there when the own velocity itself points into the cone of the
/// domain sum around the other ship's present position and the relative speed would cover the
/// range within the horizon (300 s soon, 420 s for the situations). Read where the monitor
/// reads the track, at t = k · 10 s ([`on_monitor_grid`]), against `world`'s domain sums (grown
/// by the planning margin there); the step before a situation is the one 10 s earlier.
///
/// R_G6's stand-on situation (`keep`) holds also while the other ship is overtaking the own
/// ship as the monitor reads it from the other's side: the other dead astern within 45°
/// (`in_behind_sector`, twice the 67.5° parameter), heading within 67.5° of the own heading,
/// faster, and its own velocity pointing into the cone of the domain sum around the own ship's
/// present position with the range covered within 420 s. While that holds the heading stays
/// within `hold_deg` of the heading at the sample before it began (`no_turning`, which counts
/// the change into the first step). It may begin at any time: the overtaking ship's approach
/// is not the own ship's doing.
///
/// A preference of the manoeuvre, not a judge: a plan that points its bow at a near ship reads
/// as standing into danger to that ship too.
pub(super) fn monitor_quiet(world: &World, track: &[TrackPoint], hold_deg: f64) -> bool {
    monitor_reading(world, track, hold_deg).is_none()
}

/// Why TUM's monitor would not stay quiet along a track (see [`monitor_quiet`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Loud {
    /// `collision_possible_soon` (R_G1) holds toward `ship` at `t_s`.
    Soon { ship: usize, t_s: f64 },
    /// A situation with `ship` (R_G3–R_G6) begins after the start, at `t_s`.
    Began { ship: usize, t_s: f64 },
    /// The heading leaves the held course while a situation with `ship` holds (R_G6's `keep`
    /// where the own ship stands on; read so for every situation, conservatively).
    Turned { ship: usize, t_s: f64 },
}

/// The monitor's horizon of `collision_possible_soon` (R_G1), s.
pub(super) const SOON_S: f64 = 300.0;
/// The monitor's horizon of `collision_possible` (the situations of R_G3–R_G6), s.
pub(super) const SITUATION_S: f64 = 420.0;

/// What the monitor reads toward one ship at one instant (see [`monitor_quiet`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Reading {
    /// `collision_possible_soon`: the own velocity in the cone, the range covered within
    /// [`SOON_S`].
    pub(super) soon: bool,
    /// `collision_possible`: the same within [`SITUATION_S`].
    pub(super) situation: bool,
    /// R_G6's second `keep`: the ship overtaking the own ship as the monitor reads it from the
    /// ship's side.
    pub(super) overtaking: bool,
}

/// The own ship at one instant, as the monitor reads it.
#[derive(Debug, Clone, Copy)]
pub(super) struct OwnAt {
    pub(super) point: nalgebra::Point2<f64>,
    pub(super) heading_deg: f64,
    /// Speed over ground (m/s).
    pub(super) sog_mps: f64,
    pub(super) t_s: f64,
}

/// The monitor's reading toward ship `j` of `world` with the own ship `own`; `None` when no
/// relative speed can cover the range within [`SITUATION_S`] (nothing is possible). `own_unit`
/// holds the heading's unit vector once formed (only once some ship is within reach). The cone
/// is that of the domain sum times `sum_ratio` (1 for the monitor's own reading).
pub(super) fn read_ship(
    world: &World,
    j: usize,
    own: &OwnAt,
    own_unit: &mut Option<nalgebra::Vector2<f64>>,
    sum_ratio: f64,
) -> Option<Reading> {
    let OwnAt {
        point,
        heading_deg,
        sog_mps,
        t_s,
    } = *own;
    let ship = &world.ships()[j];
    let los = ship.position_at(t_s) - point;
    let d = los.norm();
    if d > (ship.speed_mps + sog_mps) * SITUATION_S {
        return None;
    }
    let own_unit = *own_unit.get_or_insert_with(|| {
        cgtc_mmg::frame::heading_unit(cgtc_mmg::frame::deg_to_rad(heading_deg))
    });
    let astern_cos = (135.0f64).to_radians().cos();
    let sum = world.domain_sum_m(j) * sum_ratio;
    let v = own_unit * sog_mps;
    let half_angle_cos = (1.0 - (sum / d).powi(2)).max(0.0).sqrt();
    let into_cone = |u: &nalgebra::Vector2<f64>, toward: &nalgebra::Vector2<f64>| {
        let n = u.norm();
        d <= sum || (n > 0.0 && u.dot(toward) / (n * d) > half_angle_cos)
    };
    let in_cone = into_cone(&v, &los);
    let rel = (ship.velocity - v).norm();
    let overtaking = d > 0.0
        && own_unit.dot(&los) / d <= astern_cos
        && wrap_180_deg(ship.course_deg - heading_deg).abs() < 67.5
        && ship.speed_mps > sog_mps
        && into_cone(&ship.velocity, &(-los))
        && rel * SITUATION_S >= d;
    Some(Reading {
        soon: in_cone && rel * SOON_S >= d,
        situation: in_cone && rel * SITUATION_S >= d,
        overtaking,
    })
}

/// The time step of TUM's monitor as `cgtc.commonocean` feeds it (s): the own track is
/// interpolated to t = k · 10 s and every predicate read there.
const MONITOR_DT_S: f64 = 10.0;

/// `track` where the monitor reads it: at every t = k · [`MONITOR_DT_S`] within its span, the
/// position and the heading linear between the samples on either side (the heading the short
/// way round), with the speed over ground of the segment between them.
fn on_monitor_grid(track: &[TrackPoint]) -> Vec<(TrackPoint, f64)> {
    let (Some(first), Some(last)) = (track.first(), track.last()) else {
        return Vec::new();
    };
    let k0 = (first.t_s / MONITOR_DT_S - 1e-9).ceil() as i64;
    let k1 = (last.t_s / MONITOR_DT_S + 1e-9).floor() as i64;
    let mut out = Vec::with_capacity((k1 - k0 + 1).max(0) as usize);
    let mut seg = 0usize;
    for k in k0..=k1 {
        let t = k as f64 * MONITOR_DT_S;
        while seg + 2 < track.len() && track[seg + 1].t_s <= t {
            seg += 1;
        }
        let (a, b) = (&track[seg], &track[(seg + 1).min(track.len() - 1)]);
        let dt = b.t_s - a.t_s;
        let f = if dt > 0.0 {
            ((t - a.t_s) / dt).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let pa = a.point();
        let pb = b.point();
        let x = pa.x + f * (pb.x - pa.x);
        let y = pa.y + f * (pb.y - pa.y);
        let h = a.heading_deg + f * wrap_180_deg(b.heading_deg - a.heading_deg);
        let sog = if dt > 0.0 { (pb - pa).norm() / dt } else { 0.0 };
        out.push((TrackPoint::new(t, x, y, h, a.rudder_deg), sog));
    }
    out
}

impl Loud {
    /// In words, for a plan's reason: what the monitor would read, toward which ship, when.
    pub(super) fn describe(&self) -> String {
        match *self {
            Loud::Soon { ship, t_s } => {
                format!("a collision possible soon with ships[{ship}] at {t_s:.0} s (R_G1)")
            }
            Loud::Began { ship, t_s } => format!(
                "a situation with ships[{ship}] begin at {t_s:.0} s, after the start (R_G3–R_G5)"
            ),
            Loud::Turned { ship, t_s } => format!(
                "a turn at {t_s:.0} s while it reads a situation with ships[{ship}] (R_G6 where \
                 the own ship stands on)"
            ),
        }
    }
}

/// The first reason TUM's monitor would flag `track`, as [`monitor_quiet`] reads it; `None`
/// when it stays quiet.
pub(super) fn monitor_reading(world: &World, track: &[TrackPoint], hold_deg: f64) -> Option<Loud> {
    scan(world, track, hold_deg, false)
}

/// The first thing on `track` that breaks one of the monitor's rules outright, as
/// [`monitor_quiet`] reads it: a collision possible soon (R_G1), or a turn of more than
/// `hold_deg` while a situation holds — one from the start, or one begun after it, which is
/// passed over as such ([`Loud::Began`]: R_G3–R_G5 then ask for a manoeuvre within 120 s and
/// the situation's end within 180 s, which a plan may give) but whose turn with the bow still
/// in the cone is counted ([`Loud::Turned`]). `None` when nothing does: among the candidates
/// no return keeps quiet, the manoeuvre prefers such a one.
pub(super) fn monitor_breach(world: &World, track: &[TrackPoint], hold_deg: f64) -> Option<Loud> {
    scan(world, track, hold_deg, true)
}

/// [`monitor_reading`], or with `past_began` [`monitor_breach`].
fn scan(world: &World, track: &[TrackPoint], hold_deg: f64, past_began: bool) -> Option<Loud> {
    let ships = world.ships();
    // Per ship: the heading at which a situation began and still holds. With `past_began` a
    // situation begun after the start is taken as begun there, and a turn of more than
    // `hold_deg` while it holds still counts: a plan whose manoeuvre for it turns on while the
    // bow stays in the cone reads, to the monitor, as one still standing into the situation
    // (measured: not counting those turns chose gentler candidates on held-out seed 7 that the
    // monitor failed in 7 plans, and in 1 of the suite's).
    let mut began: Vec<Option<f64>> = vec![None; ships.len()];
    // Per ship: the heading before the other ship's overtaking (R_G6's second `keep`) began.
    let mut overtaken: Vec<Option<f64>> = vec![None; ships.len()];
    let grid = on_monitor_grid(track);
    for (i, &(p, sog)) in grid.iter().enumerate() {
        let prev = if i > 0 { &grid[i - 1].0 } else { &p };
        let mut own_unit = None;
        let own = OwnAt {
            point: p.point(),
            heading_deg: p.heading_deg,
            sog_mps: sog,
            t_s: p.t_s,
        };
        for j in 0..ships.len() {
            let Some(r) = read_ship(world, j, &own, &mut own_unit, 1.0) else {
                began[j] = None;
                overtaken[j] = None;
                continue;
            };
            match (r.overtaking, overtaken[j]) {
                (true, None) => {
                    let h0 = prev.heading_deg;
                    if wrap_180_deg(p.heading_deg - h0).abs() >= hold_deg {
                        return Some(Loud::Turned {
                            ship: j,
                            t_s: p.t_s,
                        });
                    }
                    overtaken[j] = Some(h0);
                }
                (true, Some(h0)) if wrap_180_deg(p.heading_deg - h0).abs() >= hold_deg => {
                    return Some(Loud::Turned {
                        ship: j,
                        t_s: p.t_s,
                    })
                }
                (false, _) => overtaken[j] = None,
                _ => {}
            }
            if r.soon {
                return Some(Loud::Soon {
                    ship: j,
                    t_s: p.t_s,
                });
            }
            match (r.situation, began[j]) {
                (true, None) if i > 0 && !past_began => {
                    return Some(Loud::Began {
                        ship: j,
                        t_s: p.t_s,
                    })
                }
                (true, None) => began[j] = Some(p.heading_deg),
                (true, Some(h0)) if wrap_180_deg(p.heading_deg - h0).abs() > hold_deg => {
                    return Some(Loud::Turned {
                        ship: j,
                        t_s: p.t_s,
                    })
                }
                (false, Some(_)) => began[j] = None,
                _ => {}
            }
        }
    }
    None
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use cgtc_world::Scenario;

    /// The own ship north at 6 m/s from the origin, sampled every 5 s for `until_s`.
    fn north(until_s: f64) -> Vec<TrackPoint> {
        (0..=(until_s / 5.0) as usize)
            .map(|k| {
                let t = 5.0 * k as f64;
                TrackPoint::new(t, 0.0, 6.0 * t, 0.0, 0.0)
            })
            .collect()
    }

    /// The own ship (domain 600 m) at the origin heading north for a destination 20 km on, and
    /// `ship` (a `MovingShip` in RON).
    pub(in crate::search::manoeuvre) fn world(ship: &str) -> World {
        let s = Scenario::from_ron(
            &format!(
                r#"(name: "monitor", own_ship: (vessel: "paper-usv", x_east_m: 0.0,
                y_north_m: 0.0, heading_deg: 0.0, domain_radius_m: Some(600.0)),
                destination: (x_east_m: 0.0, y_north_m: 20000.0, arrival_tolerance_m: 300.0),
                ships: [{ship}])"#
            ),
            "test",
        )
        .expect("scenario");
        World::new(&s, 600.0, 600.0)
    }

    #[test]
    fn a_situation_begun_after_the_start_is_loud_but_no_breach() {
        // A ship 4000 m dead ahead, east at 5 m/s; the own ship north at 6 m/s (relative speed
        // √61 = 7.81 m/s: 420 s cover 3280.5 m, 300 s 2343.2 m). Range² = 25t² + (4000 − 6t)²:
        // at 130 s √(650² + 3220²) = 3284.9 m (out of reach), at 140 s √(700² + 3160²) =
        // 3236.6 m, the bow 12.5° off the bearing, inside the cone of asin(1500/3236.6) = 27.6°:
        // a situation begins at 140 s, after the start. The range is least at 48000/122 =
        // 393.4 s, √(25·393.4² + (4000 − 2360.7)²) = 2559 m > 2343 m: never "possible soon",
        // and the heading never turns. Loud (R_G3–R_G5 would look for a manoeuvre), no rule
        // broken outright. The 3000 m crosser of the test below is possible soon at 130 s: a
        // breach.
        let w = world(
            r#"(name: "crosser", x_east_m: 0.0, y_north_m: 4000.0, course_deg: 90.0,
               speed_mps: 5.0, domain_radius_m: 900.0)"#,
        );
        let track = north(600.0);
        assert_eq!(
            monitor_reading(&w, &track, 10.0),
            Some(Loud::Began {
                ship: 0,
                t_s: 140.0
            })
        );
        assert_eq!(monitor_breach(&w, &track, 10.0), None);
        let near = world(
            r#"(name: "crosser", x_east_m: 0.0, y_north_m: 3000.0, course_deg: 90.0,
               speed_mps: 5.0, domain_radius_m: 900.0)"#,
        );
        assert_eq!(
            monitor_breach(&near, &north(130.0), 10.0),
            Some(Loud::Soon {
                ship: 0,
                t_s: 130.0
            })
        );
    }

    #[test]
    fn a_bow_on_the_present_position_of_a_near_ship_is_a_collision_possible_soon() {
        // A ship 3000 m dead ahead, east at 5 m/s (domains 600 + 900 m). The true relative
        // motion, (5, −6) m/s from (0, 3000) m, passes |(1475, 1230)| = 1920 m off at 295 s:
        // no collision course. The monitor's reading: at t = 125 s the ship is at (625, 3000),
        // the own ship at (0, 750): range √(625² + 2250²) = 2335 m, 15.5° off the bow, inside
        // the cone of asin(1500 / 2335) = 40°, and 300 s of the relative speed √61 = 7.81 m/s
        // cover 2343 m ≥ 2335 m: "possible soon" (it was not at 120 s: 2358 m > 2343 m). The
        // monitor reads every 10 s: a track ending at 125 s is read up to 120 s, one ending at
        // 130 s at 130 s too (range √(650² + 2220²) = 2313 m, 16.3° off the bow, inside the
        // cone of 40.4°).
        let w = world(
            r#"(name: "crosser", x_east_m: 0.0, y_north_m: 3000.0, course_deg: 90.0,
               speed_mps: 5.0, domain_radius_m: 900.0)"#,
        );
        assert!(monitor_quiet(&w, &north(120.0), 10.0));
        assert!(monitor_quiet(&w, &north(125.0), 10.0));
        assert!(!monitor_quiet(&w, &north(130.0), 10.0));
    }

    #[test]
    fn a_ship_never_ahead_leaves_the_monitor_quiet_and_a_situation_beginning_does_not() {
        // 5000 m abeam to starboard on a parallel course: never in the cone of the own bow.
        let abeam = world(
            r#"(name: "abeam", x_east_m: 5000.0, y_north_m: 0.0, course_deg: 0.0,
               speed_mps: 5.0, domain_radius_m: 900.0)"#,
        );
        assert!(monitor_quiet(&abeam, &north(600.0), 10.0));
        // Dead ahead 9000 m, stopped: the relative speed 6 m/s covers the range within 420 s
        // once it is 2520 m, at t = (9000 − 2520) / 6 = 1080 s — a situation begins after the
        // start, which the monitor's R_G3–R_G6 take as one needing action. Read every 10 s:
        // quiet up to 1070 s, begun at 1090 s (2460 m).
        let ahead = world(
            r#"(name: "stopped", x_east_m: 0.0, y_north_m: 9000.0, course_deg: 0.0,
               speed_mps: 0.0, domain_radius_m: 900.0)"#,
        );
        assert!(monitor_quiet(&ahead, &north(1075.0), 10.0));
        assert!(!monitor_quiet(&ahead, &north(1095.0), 10.0));
    }

    #[test]
    fn a_turn_while_a_faster_ship_overtakes_from_astern_is_what_r_g6_flags() {
        // A ship 2000 m dead astern, north at 9 m/s, domain 100 m (sum 700 m). From its side
        // its velocity points straight at the own ship, and 420 s of the relative 3 m/s cover
        // the range once it is 1260 m: at (2000 − 1260) / 3 = 246.7 s R_G6's `keep` begins. The
        // own bow never points at it (it is astern), and the range stays above 700 m until
        // (2000 − 700) / 3 = 433 s, so straight on the monitor is quiet.
        let w = world(
            r#"(name: "overtaker", x_east_m: 0.0, y_north_m: -2000.0, course_deg: 0.0,
               speed_mps: 9.0, domain_radius_m: 100.0)"#,
        );
        assert_eq!(monitor_reading(&w, &north(400.0), 10.0), None);
        // Turning at 300 s: at 310 s the heading is 10° off the 0° held since 246.7 s. There
        // the own ship is about (5, 1860) m, the overtaker at (0, 790) m: 1070 m dead astern
        // (relative bearing 170°), 10° apart in heading, its velocity 0.3° off the line to the
        // own ship (the cone's half angle asin(700 / 1070) = 41°), the relative speed
        // |(−1.04, 3.09)| = 3.26 m/s covering 1369 m ≥ 1070 m within 420 s.
        match monitor_reading(&w, &north_then_turn_at(300.0, 1.0, 20.0, 5.0, 400.0), 10.0) {
            Some(Loud::Turned { ship: 0, t_s }) => assert_eq!(t_s, 310.0),
            other => panic!("expected the turn flagged at 310 s, got {other:?}"),
        }
        // The same turn with a slower ship astern (5 m/s): no overtaking, nothing to keep.
        let slower = world(
            r#"(name: "follower", x_east_m: 0.0, y_north_m: -2000.0, course_deg: 0.0,
               speed_mps: 5.0, domain_radius_m: 100.0)"#,
        );
        assert_eq!(
            monitor_reading(
                &slower,
                &north_then_turn_at(300.0, 1.0, 20.0, 5.0, 400.0),
                10.0
            ),
            None
        );
    }

    /// The own ship north at 6 m/s from the origin; from `turn_at_s` on it turns to starboard at
    /// `rate_dps` up to `total_deg`. Integrated every 1 s, sampled every `every_s` (1 s as a
    /// cell's track is) up to `until_s`; the helm 10° while it turns.
    fn north_then_turn_at(
        turn_at_s: f64,
        rate_dps: f64,
        total_deg: f64,
        every_s: f64,
        until_s: f64,
    ) -> Vec<TrackPoint> {
        let (mut x, mut y, mut h) = (0.0f64, 0.0f64, 0.0f64);
        let mut out = Vec::new();
        for t in 0..=until_s as usize {
            let t = t as f64;
            if t % every_s == 0.0 {
                let turning = t >= turn_at_s && h < total_deg;
                out.push(TrackPoint::new(
                    t,
                    x,
                    y,
                    h,
                    if turning { 10.0 } else { 0.0 },
                ));
            }
            if t >= turn_at_s {
                h = (h + rate_dps).min(total_deg);
            }
            x += 6.0 * h.to_radians().sin();
            y += 6.0 * h.to_radians().cos();
        }
        out
    }

    #[test]
    fn a_keep_that_begins_mid_turn_counts_the_turn_since_the_monitors_step_before() {
        // The overtaker of the test above (2000 m dead astern, north at 9 m/s, sum 700 m). The
        // own ship turns to starboard at 1.5°/s from 229 s to 15° (reached at 239 s). The turn
        // raises the relative speed, √(117 − 108 cos h) m/s, so R_G6's `keep` begins while it
        // turns: at 234 s (heading 7.5°: 420 s of 3.15 m/s cover 1323 m, the range 1298 m; at
        // 233 s, 6.0°, 1300.8 m against 1300.9 m). From the sample before (233 s) the turn adds
        // 9° < 10°, which a reading at the planner's samples would let pass,
        // but the monitor reads every 10 s: `keep` first holds at its step 240 s, and
        // `no_turning` sums the change from the step before, 230 s (1.5°), to 15°: 13.5° ≥ 10°.
        let w = world(
            r#"(name: "overtaker", x_east_m: 0.0, y_north_m: -2000.0, course_deg: 0.0,
               speed_mps: 9.0, domain_radius_m: 100.0)"#,
        );
        match monitor_reading(&w, &north_then_turn_at(229.0, 1.5, 15.0, 1.0, 300.0), 10.0) {
            Some(Loud::Turned { ship: 0, t_s }) => assert_eq!(t_s, 240.0),
            other => panic!("expected the turn flagged at 240 s, got {other:?}"),
        }
        // The same turn begun at 249 s, well after `keep` began (at 246.7 s straight on, held
        // since the step 240 s at 0°): by the step 260 s the heading is 15° off: flagged there.
        match monitor_reading(&w, &north_then_turn_at(249.0, 1.5, 15.0, 1.0, 300.0), 10.0) {
            Some(Loud::Turned { ship: 0, t_s }) => assert_eq!(t_s, 260.0),
            other => panic!("expected the turn flagged at 260 s, got {other:?}"),
        }
    }
}
