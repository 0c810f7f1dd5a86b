//! Classifying an encounter by relative bearing and aspect, the closest point of approach, and
//! the stand-on ship's permission to act (rule 17).

use super::*;

/// Relative bearings (β of the target from the own ship, α of the own ship from the target), deg.
pub fn relative_bearings(
    own: &Point2<f64>,
    own_heading_deg: f64,
    target: &Point2<f64>,
    target_course_deg: f64,
) -> (f64, f64) {
    let beta = wrap_180_deg(rad_to_deg(bearing_rad(own, target)) - own_heading_deg);
    let alpha = wrap_180_deg(rad_to_deg(bearing_rad(target, own)) - target_course_deg);
    (beta, alpha)
}

/// The sector rules of the module docs, for a ship known to pose a risk.
pub fn classify_bearings(beta_deg: f64, alpha_deg: f64) -> EncounterKind {
    let (b, a) = (beta_deg, alpha_deg);
    if b.abs() > ABAFT_DEG && a.abs() <= OVERTAKING_BOW_DEG {
        EncounterKind::Overtaken
    } else if a.abs() > ABAFT_DEG && b.abs() <= OVERTAKING_BOW_DEG {
        EncounterKind::Overtaking
    } else if b.abs() <= HEAD_ON_DEG && a.abs() <= HEAD_ON_DEG {
        EncounterKind::HeadOn
    } else if b > 0.0 && b < ABAFT_DEG && a > -ABAFT_DEG && a <= HEAD_ON_DEG {
        EncounterKind::CrossingGiveWay
    } else if a > 0.0 && a < ABAFT_DEG && b > -ABAFT_DEG && b <= HEAD_ON_DEG {
        EncounterKind::CrossingStandOn
    } else {
        EncounterKind::Ambiguous
    }
}

/// Closest approach of two constant velocities from relative position `p` (target − own) and
/// relative velocity `w` (target − own): (DCPA m, TCPA s; 0 when the distance only opens).
pub fn cpa(p: &Vector2<f64>, w: &Vector2<f64>) -> (f64, f64) {
    let w2 = w.norm_squared();
    let tcpa = if w2 > 0.0 {
        (-p.dot(w) / w2).max(0.0)
    } else {
        0.0
    };
    ((p + w * tcpa).norm(), tcpa)
}

/// Rule 17(a)(ii): whether the own ship (at `here` on `heading_deg` at `own_speed_mps`, at
/// `t_s`) may act as the stand-on ship of ship `j`: within the action-permitted distance
/// (`action_permitted_ratio` × the domain sum) or the permitted TCPA; or, where the give-way
/// ships are not taken to act (`passage.give_way_ships_act` false, the default), once it is
/// apparent that ship `j` is not taking the action it must — the closest approach projected
/// within `passage.early_tcpa_s` from the present velocities still meets the domains (see
/// [`crate::judge_passage`]).
pub fn stand_on_action_permitted(
    world: &World,
    j: usize,
    here: &Point2<f64>,
    heading_deg: f64,
    own_speed_mps: f64,
    t_s: f64,
    settings: &ColregsSettings,
) -> bool {
    let (range, tcpa) = range_and_tcpa(world, j, here, heading_deg, own_speed_mps, t_s);
    let sum = world.domain_sum_m(j);
    if range <= settings.action_permitted_ratio * sum || tcpa <= settings.permitted_tcpa_s {
        return true;
    }
    let p = &settings.passage;
    if p.give_way_ships_act {
        return false;
    }
    let s = &world.ships()[j];
    let q = s.position_at(t_s) - here;
    let w = s.velocity - heading_unit(deg_to_rad(heading_deg)) * own_speed_mps;
    let (dcpa, tc) = cpa(&q, &w);
    let projected = if tc <= p.early_tcpa_s {
        dcpa
    } else {
        (q + w * p.early_tcpa_s).norm()
    };
    projected < sum
}

/// Whether an alteration begun at `t_s` (at `here`, on `heading_deg`) is excused toward the
/// stand-on ship `j` by a duty to another ship `k` whose closest approach (on the courses at
/// t = 0, `kinds[k].2`) is still ahead: `k` is a ship the own ship gives way to, or one it
/// stands on for and may already act for (rule 17(a)(ii)). One manoeuvre serves every ship;
/// an action one ship's situation requires or permits is no breach of the stand-on duty to
/// another (rule 2(b)). The search and the evaluator both judge by this.
#[allow(clippy::too_many_arguments)]
pub fn stand_on_excused(
    world: &World,
    kinds: &[(EncounterKind, f64, f64)],
    j: usize,
    here: &Point2<f64>,
    heading_deg: f64,
    own_speed_mps: f64,
    t_s: f64,
    settings: &ColregsSettings,
) -> bool {
    stand_on_excused_by(
        world,
        kinds,
        j,
        here,
        heading_deg,
        own_speed_mps,
        t_s,
        settings,
    )
    .is_some()
}

/// [`stand_on_excused`] naming the ship: the first other ship whose duty calls for the
/// alteration (rule 2(b)), if any.
#[allow(clippy::too_many_arguments)]
pub fn stand_on_excused_by(
    world: &World,
    kinds: &[(EncounterKind, f64, f64)],
    j: usize,
    here: &Point2<f64>,
    heading_deg: f64,
    own_speed_mps: f64,
    t_s: f64,
    settings: &ColregsSettings,
) -> Option<usize> {
    kinds.iter().enumerate().position(|(k, (other, _, tcpa0))| {
        k != j
            && *tcpa0 >= t_s
            && match other.role() {
                Role::GiveWay => true,
                Role::StandOn => stand_on_action_permitted(
                    world,
                    k,
                    here,
                    heading_deg,
                    own_speed_mps,
                    t_s,
                    settings,
                ),
                Role::None => false,
            }
    })
}

/// The encounter with ship `j` at t = 0 for an own ship at `own` with heading and speed.
pub fn classify(
    world: &World,
    j: usize,
    own: &Point2<f64>,
    own_heading_deg: f64,
    own_speed_mps: f64,
    settings: &ColregsSettings,
) -> (EncounterKind, f64, f64) {
    let s = &world.ships()[j];
    let p = s.start - own;
    let w = s.velocity - heading_unit(deg_to_rad(own_heading_deg)) * own_speed_mps;
    let (dcpa, tcpa) = cpa(&p, &w);
    if dcpa >= world.domain_sum_m(j) || tcpa > settings.risk_horizon_s {
        return (EncounterKind::NoRisk, dcpa, tcpa);
    }
    let (beta, alpha) = relative_bearings(own, own_heading_deg, &s.start, s.course_deg);
    (classify_bearings(beta, alpha), dcpa, tcpa)
}

/// Range (m) to ship `j` and the time to the closest approach (s) on the present courses, seen
/// from the own ship at `p` on `heading_deg` at `t_s`.
pub(crate) fn range_and_tcpa(
    world: &World,
    j: usize,
    p: &Point2<f64>,
    heading_deg: f64,
    own_speed_mps: f64,
    t_s: f64,
) -> (f64, f64) {
    let s = &world.ships()[j];
    let q = s.position_at(t_s) - p;
    let w = s.velocity - heading_unit(deg_to_rad(heading_deg)) * own_speed_mps;
    (q.norm(), cpa(&q, &w).1)
}
