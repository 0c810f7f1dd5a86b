//! Judging a track against the duties toward every ship (rules 8 and 13–17).

use super::*;
use crate::action::first_action;
use crate::speed::SpeedProfile;

/// Where an action began, seen from the ship judged.
#[derive(Debug, Clone, Copy)]
struct At {
    /// When (s).
    t_s: f64,
    /// Range (m).
    range_m: f64,
    /// Time to the closest approach on the courses then (s).
    tcpa_s: f64,
    /// A duty to another ship called for it ([`stand_on_excused`]).
    excused: bool,
    /// The own ship may act as the stand-on ship ([`stand_on_action_permitted`]).
    may_act: bool,
}

/// Judges a track (samples `(t s absolute, x m, y m, heading deg, rudder deg)`, starting at
/// t = 0 on a steady course at `own_speed_mps` through the water) against the duties toward
/// every ship. The track is over ground; no current is given, and a change of speed is read
/// through the water with the current estimated from the track's start (module `speed`).
pub fn evaluate(
    world: &World,
    track: &[TrackPoint],
    own_speed_mps: f64,
    settings: &ColregsSettings,
) -> Vec<EncounterReport> {
    let Some(first) = track.first() else {
        return Vec::new();
    };
    let start = first.point();
    let psi0 = first.heading_deg;
    let kinds: Vec<(EncounterKind, f64, f64)> = (0..world.ships().len())
        .map(|j| classify(world, j, &start, psi0, own_speed_mps, settings))
        .collect();
    let speeds = SpeedProfile::new(track, own_speed_mps, settings.passage.steady_rate_deg_s);
    let mut out = Vec::new();
    for (j, &(kind, dcpa0, tcpa0)) in kinds.iter().enumerate() {
        let s = &world.ships()[j];
        let sum = world.domain_sum_m(j);
        // Exact closest approach on the track.
        let (mut dmin, mut t_cpa, mut seg_cpa) = (f64::INFINITY, first.t_s, 0usize);
        for (i, w) in track.windows(2).enumerate() {
            let (d, t) = closest_approach(
                &w[0].point(),
                &w[1].point(),
                w[0].t_s,
                w[1].t_s,
                &s.start,
                &s.velocity,
            );
            if d < dmin {
                (dmin, t_cpa, seg_cpa) = (d, t, i);
            }
        }
        if track.len() == 1 {
            dmin = (start - s.start).norm();
        }
        let mut violations = Vec::new();
        if dmin < sum {
            violations.push(Violation::DomainEntered {
                distance_m: dmin,
                required_m: sum,
            });
        }
        // The first alteration of course before the closest approach, its size, and the helm
        // order that began it (the track starts steady, so a helm order in its first sample
        // rose there); and the first change of the steady speed (for a give-way ship, only a
        // readily apparent reduction is an action, rules 8(b), 8(e)).
        let action = first_action(track, psi0, t_cpa, settings.detect_deg);
        let give_way = kind.role() == Role::GiveWay;
        let apparent = 1.0 - (settings.min_speed_reduction_ratio - SPEED_REDUCTION_TOLERANCE_RATIO);
        // A change begun before the closest approach counts even where its steady new speed
        // shows only after it (a ship that slows to follow another stops closing as it settles:
        // the closest approach falls within the change).
        let end_s = track[track.len() - 1].t_s;
        let change = speeds
            .first_change(track, end_s, settings.detect_speed_ratio, give_way)
            .filter(|c| track[c.begin].t_s < t_cpa)
            .filter(|c| !give_way || c.to_mps <= apparent * own_speed_mps);
        // Range, TCPA and the stand-on excuses at sample `k`, on its heading at the steady
        // speed then.
        // The speed then: the engine order in force (a course alteration after a slowing is
        // timed at the slower speed).
        let moment = |k: usize| {
            let begin = &track[k];
            let t_begin = begin.t_s;
            let here = begin.point();
            let u = speeds.speed_at(k, settings.detect_speed_ratio);
            let q = s.position_at(t_begin) - here;
            let w = s.velocity - heading_unit(deg_to_rad(begin.heading_deg)) * u;
            let excused = stand_on_excused(
                world,
                &kinds,
                j,
                &here,
                begin.heading_deg,
                u,
                t_begin,
                settings,
            );
            let may_act =
                stand_on_action_permitted(world, j, &here, begin.heading_deg, u, t_begin, settings);
            At {
                t_s: t_begin,
                range_m: q.norm(),
                tcpa_s: cpa(&q, &w).1,
                excused,
                may_act,
            }
        };
        let course = action.as_ref().map(|a| (a.size_deg, moment(a.begin)));
        let speed = change.map(|c| {
            let at = moment(c.begin);
            let sc = SpeedChange {
                t_s: at.t_s,
                from_mps: own_speed_mps,
                to_mps: c.to_mps,
                range_m: at.range_m,
            };
            (sc, c, at)
        });
        // The first action: the one that began first, or both where the one began before the
        // other was done (a course alteration is done once the track runs straight again, a
        // change of speed once its speed is steady).
        let (first_at, first_deg, first_speed) = match (&action, &course, &speed) {
            (Some(a), Some((size, ca)), Some((sc, c, sa))) => {
                let course_done = track[speeds.straight_from(a.at).min(track.len() - 1)].t_s;
                let speed_done = track[c.detected].t_s;
                if sa.t_s <= course_done && ca.t_s <= speed_done {
                    let at = if ca.t_s <= sa.t_s { *ca } else { *sa };
                    (Some(at), Some(*size), Some(*sc))
                } else if ca.t_s <= sa.t_s {
                    (Some(*ca), Some(*size), None)
                } else {
                    (Some(*sa), None, Some(*sc))
                }
            }
            (_, Some((size, ca)), None) => (Some(*ca), Some(*size), None),
            (_, None, Some((sc, _, sa))) => (Some(*sa), None, Some(*sc)),
            _ => (None, None, None),
        };
        let first_t = first_at.map(|a| a.t_s);
        // How the ships passed.
        let passed = passing_side(track, s.start, s.velocity, seg_cpa, t_cpa, kind);
        let action_distance = settings.action_distance_ratio * sum;
        let permitted = settings.action_permitted_ratio * sum;
        let extremis = settings.in_extremis_ratio * sum;
        match kind.role() {
            Role::GiveWay => match first_at {
                None => {
                    if dmin < settings.action_distance_ratio * sum {
                        violations.push(Violation::NoAction);
                    }
                }
                Some(at) => {
                    let at_once = first_t.is_some_and(|t| {
                        t <= first.t_s + settings.immediate_action_s
                            && in_action_window(
                                world,
                                j,
                                &start,
                                psi0,
                                own_speed_mps,
                                first.t_s,
                                settings,
                            )
                    });
                    if at.range_m < action_distance
                        && at.tcpa_s < settings.action_tcpa_s
                        && !at_once
                    {
                        violations.push(Violation::LateAction {
                            range_m: at.range_m,
                            action_distance_m: action_distance,
                        });
                    }
                    // A readily apparent reduction of speed makes the action apparent whatever
                    // the size of an alteration of course with it.
                    if let (Some(size), None) = (first_deg, first_speed) {
                        if size.abs() < settings.min_alteration_deg - ALTERATION_TOLERANCE_DEG {
                            violations.push(Violation::NotSubstantial {
                                alteration_deg: size,
                            });
                        }
                    }
                    // The first alteration of course, with the first action or after a change
                    // of speed, is to starboard (rules 14, 15).
                    if let Some((size, _)) = course {
                        if kind.starboard_required() && size < 0.0 {
                            violations.push(Violation::PortTurn {
                                alteration_deg: size,
                            });
                        }
                    }
                    // Rule 14 asks for an alteration of course: slowing alone does not answer it.
                    if let (EncounterKind::HeadOn, None, Some((sc, _, _))) = (kind, &course, &speed)
                    {
                        violations.push(Violation::HeadOnSpeedAlone {
                            from_mps: sc.from_mps,
                            to_mps: sc.to_mps,
                        });
                    }
                }
            },
            Role::StandOn => {
                // Each kind of departure is judged where it began; a duty to another ship at
                // that time excuses it.
                if let Some((size, at)) = course {
                    if !at.may_act && !at.excused {
                        violations.push(Violation::StandOnActedEarly {
                            range_m: at.range_m,
                            permitted_m: permitted,
                        });
                    }
                    if kind == EncounterKind::CrossingStandOn
                        && size < 0.0
                        && at.range_m > extremis
                        && !at.excused
                    {
                        violations.push(Violation::PortTurnForPortShip);
                    }
                }
                if let Some((sc, _, at)) = speed {
                    if !at.may_act && !at.excused {
                        violations.push(Violation::StandOnSpeedChanged {
                            range_m: at.range_m,
                            permitted_m: permitted,
                            from_mps: sc.from_mps,
                            to_mps: sc.to_mps,
                        });
                    }
                }
            }
            Role::None => {}
        }
        match (kind, passed) {
            (EncounterKind::CrossingGiveWay, Passed::Ahead) => {
                violations.push(Violation::CrossedAhead)
            }
            (EncounterKind::HeadOn, Passed::Starboard) => {
                violations.push(Violation::StarboardToStarboard)
            }
            _ => {}
        }
        out.push(EncounterReport {
            ship: j,
            kind,
            role: kind.role(),
            initial_dcpa_m: dcpa0,
            initial_tcpa_s: tcpa0,
            first_action_t_s: first_t,
            first_action_deg: first_deg,
            first_action_speed: first_speed,
            min_distance_m: dmin,
            passed: Some(passed),
            compliant: violations.is_empty(),
            violations,
        });
    }
    out
}

/// How the own track passed a ship (`start`, `velocity`) whose closest approach on the track is at
/// `t_cpa` on segment `seg_cpa`: on which side of the own ship the other was then, or, in a
/// crossing, where the own track crossed the other's course line (ahead or astern of it).
pub fn passing_side(
    track: &[TrackPoint],
    start: Point2<f64>,
    velocity: Vector2<f64>,
    seg_cpa: usize,
    t_cpa: f64,
    kind: EncounterKind,
) -> Passed {
    let a = &track[seg_cpa.min(track.len() - 1)];
    let b = &track[(seg_cpa + 1).min(track.len() - 1)];
    let u = heading_unit(deg_to_rad(a.heading_deg));
    // Own position at the closest approach, on its segment.
    let f = if b.t_s > a.t_s {
        ((t_cpa - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let own_at = Point2::new(
        a.x_east_m + (b.x_east_m - a.x_east_m) * f,
        a.y_north_m + (b.y_north_m - a.y_north_m) * f,
    );
    let q = start + velocity * t_cpa - own_at;
    let stbd = Vector2::new(u.y, -u.x);
    let side = if q.dot(&stbd) > 0.0 {
        Passed::Starboard
    } else {
        Passed::Port
    };
    match kind {
        EncounterKind::CrossingGiveWay | EncounterKind::CrossingStandOn => {
            crossing_of_course_line(track, start, velocity).unwrap_or(side)
        }
        _ => side,
    }
}

/// True when ship `j` is inside the give-way ship's action window — range below the action
/// distance and time to the closest approach below the action TCPA — seen from the own ship at
/// `p` on `heading_deg` at `t_s`: an action begun there is late unless the encounter began there
/// and the action comes at once ([`ColregsSettings::immediate_action_s`]).
pub fn in_action_window(
    world: &World,
    j: usize,
    p: &Point2<f64>,
    heading_deg: f64,
    own_speed_mps: f64,
    t_s: f64,
    settings: &ColregsSettings,
) -> bool {
    let (range, tcpa) = range_and_tcpa(world, j, p, heading_deg, own_speed_mps, t_s);
    range < settings.action_distance_ratio * world.domain_sum_m(j) && tcpa < settings.action_tcpa_s
}

/// Where the own track first crosses the course line of a ship (`start`, `velocity`): ahead of
/// it or astern. `None` if it never does.
pub fn crossing_of_course_line(
    track: &[TrackPoint],
    start: Point2<f64>,
    velocity: Vector2<f64>,
) -> Option<Passed> {
    let speed = velocity.norm();
    if speed <= 0.0 {
        return None;
    }
    let v = velocity / speed;
    let rel = |p: &TrackPoint| p.point() - (start + velocity * p.t_s);
    let cross = |r: &Vector2<f64>| v.x * r.y - v.y * r.x;
    for w in track.windows(2) {
        let (r0, r1) = (rel(&w[0]), rel(&w[1]));
        let (c0, c1) = (cross(&r0), cross(&r1));
        if c0 == 0.0 || c0.signum() != c1.signum() {
            let f = if c0 == c1 { 0.0 } else { c0 / (c0 - c1) };
            let along = (r0 + (r1 - r0) * f).dot(&v);
            return Some(if along > 0.0 {
                Passed::Ahead
            } else {
                Passed::Astern
            });
        }
    }
    None
}
