//! The other ships as they move: each on its [`Behaviour`], advanced step by step.
//!
//! A scripted alteration ([`Behaviour::Course`]) is sailed kinematically: the course turns the
//! shorter way at `other_turn_rate_dps` and the speed changes at `other_acceleration_mps2`, the
//! position advanced by the step's mean velocity.
//!
//! A rule-following ship ([`Behaviour::Colregs`]) reads the own ship every step as a seaman
//! would from its bridge, on the two ships' present velocities: it is the give-way ship where
//! the own ship bears 5°–112.5° on its starboard bow and beam (a crossing, rule 15), within 6°
//! of its bow on a reciprocal course within 10° (head-on, rule 14), or where it comes up on the
//! own ship from more than 22.5° abaft its beam, faster, on a course within 67.5° of its own
//! (overtaking, rule 13, which comes before the others: "notwithstanding"). Where the own ship
//! comes up on it so, it is overtaken and stands on. Either overtaking is found once the two
//! close toward a closest approach below the domain sum, and lasts until past and clear,
//! whatever the bearing does after (rule 13(d)). It gives way when the closest
//! approach is below the domain sum and comes in 0–600 s ([`ACT_TCPA_S`], the 10
//! minutes): an alteration of at least 30° ([`ALTERATION_DEG`], readily apparent, rule 8(b)),
//! and as much more, in steps of 10° up to 90° ([`MAX_ALTERATION_DEG`]), as it takes to pass at
//! the domain sum and a tenth more ([`CLEAR_RATIO`]; rule 8(d), "at a safe distance", and rule
//! 16, "keep well clear"), judged from where the turn at `other_turn_rate_dps` ends. Head-on and
//! crossing it turns to starboard (rules 14, 15); overtaking, away from the ship it overtakes —
//! to port where that ship bears to starboard of its bow, else to starboard (rule 13 names no
//! side, and a turn across the bow of the ship overtaken is what rules 8 and 15 keep a ship
//! from). While it gives way it reads the own ship again every step and turns further, within
//! the same 90°, where the own ship's motion has brought the closest approach below the sum
//! again. It holds the new course until the own ship is past and clear (abaft its beam, the
//! range opening and at least the domain sum, and the course it had would pass at the sum and
//! a tenth more), then resumes that course. Otherwise it stands on.
//!
//! Not an MMG model of the other ship (a scenario gives another ship a speed and a domain, no
//! hull); what the own ship's planner must cope with is the alteration itself, unannounced.
use cgtc_colregs::cpa;
use cgtc_mmg::frame::{
    bearing_rad, deg_to_rad, heading_unit, rad_to_deg, wrap_180_deg, wrap_360_deg,
};
use cgtc_world::{Behaviour, MovingShip, SimulationSettings};
use nalgebra::{Point2, Vector2};

/// A rule-following ship gives way once the closest approach comes within this (s).
pub const ACT_TCPA_S: f64 = 600.0;
/// Its least alteration (deg): readily apparent (rule 8(b)).
pub const ALTERATION_DEG: f64 = 30.0;
/// Its largest alteration from the course it had (deg).
pub const MAX_ALTERATION_DEG: f64 = 90.0;
/// The steps in which it makes the alteration larger (deg).
pub const ALTERATION_STEP_DEG: f64 = 10.0;
/// The closest approach it alters for: the domain sum times this (rule 16, "well clear").
pub const CLEAR_RATIO: f64 = 1.1;

/// One other ship's state.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipNow {
    /// Position (m, east/north).
    pub position: Point2<f64>,
    /// Course, clockwise from north (deg, in [0, 360)).
    pub course_deg: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// In the scene: false once a planning ship ([`Behaviour::Planner`]) has arrived and left.
    pub present: bool,
}

impl ShipNow {
    /// Velocity (m/s, east/north).
    pub fn velocity(&self) -> Vector2<f64> {
        heading_unit(deg_to_rad(self.course_deg)) * self.speed_mps
    }
}

/// Every other ship, moving.
#[derive(Debug, Clone)]
pub struct Traffic {
    ships: Vec<Moving>,
    turn_rate_dps: f64,
    acceleration_mps2: f64,
}

#[derive(Debug, Clone)]
struct Moving {
    now: ShipNow,
    behaviour: Behaviour,
    /// Index of the next scripted change not yet begun.
    next: usize,
    target_course_deg: f64,
    target_speed_mps: f64,
    /// A rule-following ship giving way: the course it resumes once clear.
    giving_way_from_deg: Option<f64>,
    /// The side it gives way to: +1 starboard, −1 port.
    giving_way_side: f64,
    /// An overtaking with the own ship, found while the own ship or this ship came up from
    /// abaft the other's beam: [`Overtaking::Overtaken`] (this ship stands on) or
    /// [`Overtaking::Overtaking`] (it keeps out of the way); it lasts until past and clear
    /// whatever the bearing does after (rule 13(d)).
    overtaking: Option<Overtaking>,
    /// The domain sum with the own ship (m).
    sum_m: f64,
}

impl Traffic {
    /// The ships of a scenario at t = 0; `own_domain_m` for the domain sums a rule-following
    /// ship keeps.
    pub fn new(ships: &[MovingShip], settings: &SimulationSettings, own_domain_m: f64) -> Traffic {
        Traffic {
            ships: ships
                .iter()
                .map(|s| Moving {
                    now: ShipNow {
                        position: Point2::new(s.x_east_m, s.y_north_m),
                        course_deg: wrap_360_deg(s.course_deg),
                        speed_mps: s.speed_mps,
                        present: true,
                    },
                    behaviour: s.behaviour.clone(),
                    next: 0,
                    target_course_deg: wrap_360_deg(s.course_deg),
                    target_speed_mps: s.speed_mps,
                    giving_way_from_deg: None,
                    giving_way_side: 1.0,
                    overtaking: None,
                    sum_m: s.domain_radius_m + own_domain_m,
                })
                .collect(),
            turn_rate_dps: settings.other_turn_rate_dps,
            acceleration_mps2: settings.other_acceleration_mps2,
        }
    }

    /// The ships now.
    pub fn now(&self) -> impl Iterator<Item = &ShipNow> + '_ {
        self.ships.iter().map(|m| &m.now)
    }

    /// Ship `j` now.
    pub fn ship(&self, j: usize) -> &ShipNow {
        &self.ships[j].now
    }

    /// Sets ship `j`'s state: a planning ship's, which the loop sails by its own model.
    pub(crate) fn set(&mut self, j: usize, now: ShipNow) {
        self.ships[j].now = now;
    }

    /// Advances every ship from `t_s` by `dt_s`, the own ship at `own` moving at `own_v`.
    pub fn advance(&mut self, t_s: f64, dt_s: f64, own: &Point2<f64>, own_v: &Vector2<f64>) {
        for m in &mut self.ships {
            match &m.behaviour {
                Behaviour::Course { changes } => {
                    while let Some(c) = changes.get(m.next).filter(|c| c.t_s <= t_s) {
                        m.target_course_deg = wrap_360_deg(c.course_deg);
                        m.target_speed_mps = c.speed_mps;
                        m.next += 1;
                    }
                }
                Behaviour::Colregs => rule_following(m, own, own_v, self.turn_rate_dps),
                // Sailed by its own model in the loop.
                Behaviour::Planner { .. } => continue,
                _ => {}
            }
            let (course, speed) = (m.target_course_deg, m.target_speed_mps);
            let rates = (self.turn_rate_dps, self.acceleration_mps2);
            m.now.steer_toward(course, speed, rates, dt_s);
        }
    }
}

impl ShipNow {
    /// One kinematic step of `dt_s` toward `course_deg` and `speed_mps`: the course turned the
    /// shorter way at most `turn_rate_dps` × `dt_s`, the speed changed at most
    /// `acceleration_mps2` × `dt_s`, the position advanced by the step's mean velocity.
    fn steer_toward(
        &mut self,
        course_deg: f64,
        speed_mps: f64,
        (turn_rate_dps, acceleration_mps2): (f64, f64),
        dt_s: f64,
    ) {
        let v0 = self.velocity();
        let turn = wrap_180_deg(course_deg - self.course_deg);
        let max_turn = turn_rate_dps * dt_s;
        self.course_deg = wrap_360_deg(self.course_deg + turn.clamp(-max_turn, max_turn));
        let dv = speed_mps - self.speed_mps;
        let max_dv = acceleration_mps2 * dt_s;
        self.speed_mps += dv.clamp(-max_dv, max_dv);
        let v1 = self.velocity();
        self.position += (v0 + v1) * (0.5 * dt_s);
    }
}

/// The closest approach (m) to the own ship (at `own`, moving at `own_v`) if the ship at `m`
/// turns now onto `course_deg` at `rate_dps` and holds it: the turn sailed as the loop sails
/// it (the shorter way at the rate, 1 s steps, the mean velocity of each), the closest approach
/// of the straight lines from where it ends (or the least range during the turn).
fn approach_after_turn(
    m: &Moving,
    course_deg: f64,
    rate_dps: f64,
    own: &Point2<f64>,
    own_v: &Vector2<f64>,
) -> f64 {
    let mut ship = m.now.clone();
    let mut q = *own;
    let mut least = f64::INFINITY;
    let speed = ship.speed_mps;
    let steps =
        (wrap_180_deg(course_deg - ship.course_deg).abs() / rate_dps.max(1e-9)).ceil() as usize;
    for _ in 0..steps.min(3600) {
        ship.steer_toward(course_deg, speed, (rate_dps, 0.0), 1.0);
        q += own_v;
        least = least.min((q - ship.position).norm());
    }
    let v = heading_unit(deg_to_rad(course_deg)) * speed;
    least.min(cpa(&(q - ship.position), &(own_v - v)).0)
}

/// The course a giving-way ship steers: the smallest alteration from `from_deg` to `side`, at
/// least `least_deg`, in steps of [`ALTERATION_STEP_DEG`] up to [`MAX_ALTERATION_DEG`], that
/// passes the own ship at the domain sum × [`CLEAR_RATIO`]; the largest where none does.
fn give_way_course(
    m: &Moving,
    from_deg: f64,
    side: f64,
    least_deg: f64,
    rate_dps: f64,
    own: &Point2<f64>,
    own_v: &Vector2<f64>,
) -> f64 {
    let mut a = least_deg.min(MAX_ALTERATION_DEG);
    loop {
        let course = wrap_360_deg(from_deg + side * a);
        if a >= MAX_ALTERATION_DEG
            || approach_after_turn(m, course, rate_dps, own, own_v) >= CLEAR_RATIO * m.sum_m
        {
            return course;
        }
        a = (a + ALTERATION_STEP_DEG).min(MAX_ALTERATION_DEG);
    }
}

/// Who overtakes whom, between a rule-following ship and the own ship.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Overtaking {
    /// The own ship overtakes this ship.
    Overtaken,
    /// This ship overtakes the own ship.
    Overtaking,
}

/// Whether the ship at `p` (course `c_deg`, speed `u_mps`) comes up on the ship at `q` (course
/// `d_deg`, speed `v_mps`) as rule 13 reads it: from more than 22.5° abaft its beam, faster,
/// on a course within 67.5° of its own.
fn overtakes(
    p: &Point2<f64>,
    c_deg: f64,
    u_mps: f64,
    q: &Point2<f64>,
    d_deg: f64,
    v_mps: f64,
) -> bool {
    let aspect = wrap_180_deg(rad_to_deg(bearing_rad(q, p)) - d_deg);
    aspect.abs() >= 112.5 && wrap_180_deg(c_deg - d_deg).abs() <= 67.5 && u_mps > v_mps
}

/// A rule-following ship's decision for this step (the model of [`Behaviour::Colregs`]).
fn rule_following(m: &mut Moving, own: &Point2<f64>, own_v: &Vector2<f64>, rate_dps: f64) {
    let r = own - m.now.position;
    let range = r.norm();
    let w = own_v - m.now.velocity();
    let opening = r.dot(&w) > 0.0;
    let (dcpa, tcpa) = cpa(&r, &w);
    let course = m.now.course_deg;
    let own_course = rad_to_deg(own_v.x.atan2(own_v.y));
    // An overtaking is found wherever the two are closing toward a closest approach below the
    // sum, and held until past and clear.
    if opening && range >= m.sum_m {
        m.overtaking = None;
    } else if m.overtaking.is_none() && tcpa > 0.0 && dcpa < m.sum_m {
        let (p, u) = (m.now.position, m.now.speed_mps);
        if overtakes(own, own_course, own_v.norm(), &p, course, u) {
            m.overtaking = Some(Overtaking::Overtaken);
        } else if overtakes(&p, course, u, own, own_course, own_v.norm()) {
            m.overtaking = Some(Overtaking::Overtaking);
        }
    }
    if let Some(from) = m.giving_way_from_deg {
        // Past and clear: the own ship abaft the beam, the range opening, at least the sum, and
        // the course it had would pass well clear too.
        let abaft =
            wrap_180_deg(rad_to_deg(bearing_rad(&m.now.position, own)) - course).abs() > 90.0;
        if opening
            && range >= m.sum_m
            && abaft
            && approach_after_turn(m, from, rate_dps, own, own_v) >= CLEAR_RATIO * m.sum_m
        {
            m.target_course_deg = from;
            m.giving_way_from_deg = None;
            return;
        }
        // The own ship's motion has brought the closest approach (on the course steered, once
        // the turn onto it is done) below the sum again: further, within the same 90°.
        let steered = wrap_180_deg(m.target_course_deg - from).abs();
        // (The wraps round a full alteration to 89.999…°: not a reason to turn further.)
        if !opening
            && steered < MAX_ALTERATION_DEG - 1e-6
            && approach_after_turn(m, m.target_course_deg, rate_dps, own, own_v) < m.sum_m
        {
            m.target_course_deg = give_way_course(
                m,
                from,
                m.giving_way_side,
                steered + ALTERATION_STEP_DEG,
                rate_dps,
                own,
                own_v,
            );
        }
        return;
    }
    if !(tcpa > 0.0 && tcpa <= ACT_TCPA_S && dcpa < m.sum_m) {
        return;
    }
    // Overtaken: it stands on.
    if m.overtaking == Some(Overtaking::Overtaken) {
        return;
    }
    let bearing = wrap_180_deg(rad_to_deg(bearing_rad(&m.now.position, own)) - course);
    let apart = wrap_180_deg(own_course - course);
    // Overtaking (rule 13) comes first: "notwithstanding" the crossing rule.
    let overtaking = m.overtaking == Some(Overtaking::Overtaking);
    let crossing = !overtaking && (5.0..=112.5).contains(&bearing);
    let head_on = !overtaking && bearing.abs() <= 6.0 && (apart.abs() - 180.0).abs() <= 10.0;
    if crossing || head_on || overtaking {
        // Overtaking: away from the ship overtaken (to port where it bears to starboard).
        let side = if overtaking && bearing > 0.0 {
            -1.0
        } else {
            1.0
        };
        let from = m.target_course_deg;
        m.giving_way_from_deg = Some(from);
        m.giving_way_side = side;
        m.target_course_deg = give_way_course(m, from, side, ALTERATION_DEG, rate_dps, own, own_v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgtc_world::CourseChange;

    fn ship(behaviour: Behaviour) -> MovingShip {
        MovingShip {
            name: "t".into(),
            x_east_m: 0.0,
            y_north_m: 0.0,
            course_deg: 0.0,
            speed_mps: 5.0,
            domain_radius_m: 500.0,
            behaviour,
        }
    }

    #[test]
    fn a_straight_ship_moves_on_its_course_and_a_scripted_one_turns_at_the_rate() {
        let settings = SimulationSettings::default();
        let (far, still) = (Point2::new(1.0e6, 0.0), Vector2::zeros());
        let mut t = Traffic::new(&[ship(Behaviour::Straight)], &settings, 600.0);
        for k in 0..100 {
            t.advance(k as f64, 1.0, &far, &still);
        }
        // 100 s north at 5 m/s.
        assert!((t.ship(0).position - Point2::new(0.0, 500.0)).norm() < 1e-9);
        let course = Behaviour::Course {
            changes: vec![CourseChange {
                t_s: 10.0,
                course_deg: 90.0,
                speed_mps: 5.0,
            }],
        };
        let mut t = Traffic::new(&[ship(course)], &settings, 600.0);
        for k in 0..60 {
            t.advance(k as f64, 1.0, &far, &still);
        }
        // From 10 s the course turns 1°/s: 50° at 60 s.
        assert!((t.ship(0).course_deg - 50.0).abs() < 1e-9);
        for k in 60..200 {
            t.advance(k as f64, 1.0, &far, &still);
        }
        assert!((t.ship(0).course_deg - 90.0).abs() < 1e-9);
        // Turning the shorter way: from 90° to 350° is 100° to port.
        let back = Behaviour::Course {
            changes: vec![CourseChange {
                t_s: 0.0,
                course_deg: 350.0,
                speed_mps: 2.0,
            }],
        };
        let mut s = ship(back);
        s.course_deg = 90.0;
        let mut t = Traffic::new(&[s], &settings, 600.0);
        t.advance(0.0, 1.0, &far, &still);
        assert!((t.ship(0).course_deg - 89.0).abs() < 1e-9);
        // And slowing at 0.05 m/s²: 4.95 m/s after the first second.
        assert!((t.ship(0).speed_mps - 4.95).abs() < 1e-12);
    }

    #[test]
    fn a_rule_following_ship_head_on_gives_way_at_ten_minutes_and_resumes_when_clear() {
        // Head-on: the other 12 000 m ahead, south at 5 m/s; the own ship north at 6 m/s, the
        // domains 900 + 600 m. Closing at 11 m/s the closest approach (0 m) comes 600 s ahead
        // once the range is 6600 m: at t = (12 000 − 6600) / 11 = 490.9 s. The first step at
        // or after it (t = 491 s) sets 210° and turns 1° that second.
        let settings = SimulationSettings::default();
        let mut s = ship(Behaviour::Colregs);
        s.y_north_m = 12_000.0;
        s.course_deg = 180.0;
        s.domain_radius_m = 900.0;
        let mut t = Traffic::new(&[s], &settings, 600.0);
        let own_v = Vector2::new(0.0, 6.0);
        for k in 0..=491 {
            let own = Point2::new(0.0, 6.0 * k as f64);
            if k == 491 {
                assert_eq!(t.ship(0).course_deg, 180.0, "no alteration before 490.9 s");
            }
            t.advance(k as f64, 1.0, &own, &own_v);
        }
        assert!(
            (t.ship(0).course_deg - 181.0).abs() < 1e-9,
            "{}",
            t.ship(0).course_deg
        );
        // Held at 210° until the own ship is past and clear, then back to 180°.
        let mut k = 492;
        while t.ships[0].giving_way_from_deg.is_some() && k < 5000 {
            let own = Point2::new(0.0, 6.0 * k as f64);
            t.advance(k as f64, 1.0, &own, &own_v);
            k += 1;
        }
        assert!(k < 5000, "never resumed");
        let own = Point2::new(0.0, 6.0 * k as f64);
        let r = own - t.ship(0).position;
        assert!(r.norm() >= 1500.0 && r.dot(&(own_v - t.ship(0).velocity())) > 0.0);
        assert_eq!(t.ships[0].target_course_deg, 180.0);
    }

    /// Sails `ship` against the own ship running north at 6 m/s from the origin for `secs`:
    /// the least range.
    fn sail(s: MovingShip, secs: usize) -> f64 {
        let settings = SimulationSettings::default();
        let mut t = Traffic::new(&[s], &settings, 600.0);
        let own_v = Vector2::new(0.0, 6.0);
        let mut least = f64::INFINITY;
        for k in 0..secs {
            let own = Point2::new(0.0, 6.0 * k as f64);
            least = least.min((own - t.ship(0).position).norm());
            t.advance(k as f64, 1.0, &own, &own_v);
        }
        least
    }

    #[test]
    fn a_rule_following_crossing_ship_alters_to_starboard_as_far_as_it_takes_to_pass_well_clear() {
        // Crossing from the own ship's port side: east at 3 m/s from (−1800, 3600), the own ship
        // north at 6 m/s from the origin; both reach (0, 3600) at 600 s, so the closest approach
        // (0 m) is 600 s ahead at t = 0 and the other, which has the own ship 26.6° on its
        // starboard bow, gives way at once. Domains 500 + 600 m: it must pass at 1210 m, which
        // a slow ship's 30° does not give (the own ship's 6 m/s is most of the relative motion).
        let mut s = ship(Behaviour::Colregs);
        (s.x_east_m, s.y_north_m, s.course_deg, s.speed_mps) = (-1800.0, 3600.0, 90.0, 3.0);
        let least = sail(s.clone(), 3000);
        assert!(least >= 1.1 * 1100.0, "passed at {least} m");
        // The alteration it chose, read from its course while giving way.
        let settings = SimulationSettings::default();
        let mut first = Traffic::new(&[s.clone()], &settings, 600.0);
        first.advance(0.0, 1.0, &Point2::origin(), &Vector2::new(0.0, 6.0));
        let chosen = wrap_180_deg(first.ships[0].target_course_deg - 90.0).round();
        assert!(chosen > 30.0 && chosen <= 90.0, "{chosen}");
        assert_eq!(chosen % 10.0, 0.0);
        // Ten degrees less, scripted at t = 0 and sailed the same way (a second path through
        // the kinematics), does not pass well clear: the alteration is the smallest that does.
        {
            let mut less = s;
            less.behaviour = Behaviour::Course {
                changes: vec![CourseChange {
                    t_s: 0.0,
                    course_deg: 90.0 + chosen - 10.0,
                    speed_mps: 6.0,
                }],
            };
            let least_less = sail(less, 3000);
            assert!(
                least_less < 1.1 * 1100.0,
                "{least_less} m at {}°",
                chosen - 10.0
            );
        }
    }

    #[test]
    fn a_rule_following_overtaking_ship_turns_away_from_the_ship_it_overtakes() {
        // Overtaking from the own ship's port quarter: course 5° at 10 m/s, set to meet the own
        // ship (north at 6 m/s) at (0, 3000) at 500 s: from (−500 sin 5° · 10, 3000 − 500 cos 5°
        // · 10). The own ship bears 7.4° on its starboard bow (a crossing by the bearing alone,
        // but overtaking comes first, rule 13): it turns to port, away, and passes clear.
        let mut s = ship(Behaviour::Colregs);
        let (sn, cs) = (5.0_f64.to_radians().sin(), 5.0_f64.to_radians().cos());
        (s.x_east_m, s.y_north_m, s.course_deg, s.speed_mps) =
            (-5000.0 * sn, 3000.0 - 5000.0 * cs, 5.0, 10.0);
        let settings = SimulationSettings::default();
        let mut t = Traffic::new(&[s.clone()], &settings, 600.0);
        t.advance(0.0, 1.0, &Point2::origin(), &Vector2::new(0.0, 6.0));
        let turn = wrap_180_deg(t.ships[0].target_course_deg - 5.0);
        assert!(turn <= -30.0, "turned {turn}° (port is negative)");
        let least = sail(s, 3000);
        assert!(least >= 1100.0, "passed at {least} m");
    }

    #[test]
    fn a_ship_at_its_largest_alteration_turns_no_further_however_the_wraps_round_it() {
        // A very slow crossing ship (1 m/s, domain 900 m: a sum of 1500 m) against the own ship
        // at 6 m/s, the closest approach 0 m 600 s ahead: no alteration up to 90° passes at
        // 1.1 × the sum (the own ship's motion is nearly all of the relative motion), so it
        // takes 90°, and the approach stays below the sum while the range closes. Every step
        // after, from start courses all round (the wraps through radians round 90° to
        // 89.999…° for some), the alteration stays within 90° of the course it had.
        let mut at_most = 0;
        for k in 0..72 {
            // Courses all round, not whole degrees (whole ones wrap exactly).
            let course = 4.987 * k as f64 + 0.31;
            // The own ship north at 6 m/s from the origin; the other set to meet it at (0, 3600)
            // at 600 s on `course`: from 600 m back along its course from the meeting point.
            let (sn, cs) = (course.to_radians().sin(), course.to_radians().cos());
            let mut s = ship(Behaviour::Colregs);
            (s.x_east_m, s.y_north_m, s.course_deg, s.speed_mps) =
                (-600.0 * sn, 3600.0 - 600.0 * cs, course, 1.0);
            s.domain_radius_m = 900.0;
            let settings = SimulationSettings::default();
            let mut t = Traffic::new(&[s], &settings, 600.0);
            let own_v = Vector2::new(0.0, 6.0);
            let mut largest: f64 = 0.0;
            for step in 0..600 {
                let own = Point2::new(0.0, 6.0 * step as f64);
                t.advance(step as f64, 1.0, &own, &own_v);
                if let Some(from) = t.ships[0].giving_way_from_deg {
                    let turn = wrap_180_deg(t.ships[0].target_course_deg - from).abs();
                    assert!(
                        turn <= MAX_ALTERATION_DEG + 1e-9,
                        "course {course}: {turn}°"
                    );
                    largest = largest.max(turn);
                }
            }
            at_most += usize::from(largest > MAX_ALTERATION_DEG - 1e-6);
        }
        // The case is met: many of the courses take the full 90°.
        assert!(at_most >= 10, "{at_most} courses at 90°");
    }
}
