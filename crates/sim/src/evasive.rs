//! The emergency manoeuvre: where no plan is found and the plan in force is no longer safe on
//! the latest prediction, the ship still has to be steered somewhere. A fixed hard-over turn
//! (what the loop did first) circles the ship in place, often into the ship it meant to avoid
//! and blind to the obstacles; instead each candidate of a small set — the rudder at a quarter,
//! half or all of its limit to either side held for 10–120 s and then amidships, amidships at
//! once, and the hard-over turn held throughout — is sailed on the ship's own MMG model from
//! its present state for [`HORIZON_S`], and the one that breaks the clearance of the
//! obstacles and polygons least (not at all, where any keeps it) and then keeps the largest
//! least margin over that time is taken: the margin to each ship its distance from the ship's predicted position
//! (constant velocity from its last observation) less the domain sum, to each obstacle its
//! distance from the circle less the clearance, to each polygon its distance less the
//! clearance. Ties go to the earlier candidate of the list, so the choice is deterministic.
//! The loop chooses again at every look while the emergency lasts, and leaves it as soon as a
//! plan is found.
//!
//! A choice, not a guarantee: the margins are read at whole seconds on the prediction, which
//! a manoeuvring ship leaves; where every candidate enters a domain the one that enters least
//! deep is taken.

use cgtc_mmg::{Helm, ShipState, Simulator};
use cgtc_world::land::Land;
use cgtc_world::Scenario;
use nalgebra::{Point2, Vector2};

use crate::sense::Observation;

/// How far ahead each candidate is sailed (s).
pub const HORIZON_S: f64 = 300.0;
/// The step the candidates are sailed at (s): coarse, since the margins only rank them.
const SCORE_STEP_S: f64 = 0.5;
/// How long the rudder is held before it goes amidships (s).
const HOLDS_S: [f64; 5] = [10.0, 20.0, 40.0, 70.0, 120.0];
/// The rudder angles tried, as fractions of the limit (each to either side).
const FRACTIONS: [f64; 3] = [1.0, 0.5, 0.25];

/// One emergency manoeuvre: the rudder angle (deg) and how long it is held before it goes
/// amidships (`None`: held until the next look).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Evasion {
    pub(crate) rudder_deg: f64,
    pub(crate) hold_s: Option<f64>,
    /// Its least margin over the horizon (m; negative where it enters).
    pub(crate) margin_m: f64,
}

/// The candidates in their order of preference on a tie: amidships first (the stand-on
/// ship's course kept), then the turns to starboard before port, the shorter hold before the
/// longer, the larger angle before the smaller; the hard-over turn held last.
fn candidates(limit_deg: f64) -> Vec<(f64, Option<f64>)> {
    let mut out = vec![(0.0, Some(0.0))];
    for side in [1.0, -1.0] {
        for hold in HOLDS_S {
            for f in FRACTIONS {
                out.push((side * f * limit_deg, Some(hold)));
            }
        }
    }
    out.push((limit_deg, None));
    out
}

/// What the ship must keep clear of, read from its scenario once.
pub(crate) struct KeepOuts {
    discs: Vec<(Point2<f64>, f64)>,
    land: Option<Land>,
    clearance_m: f64,
}

impl KeepOuts {
    /// The scenario's obstacles (grown by the clearance) and polygons.
    pub(crate) fn of(scenario: &Scenario) -> KeepOuts {
        let clearance_m = scenario.settings.clearance_m;
        let discs = scenario
            .obstacles
            .iter()
            .map(|o| {
                (
                    Point2::new(o.x_east_m, o.y_north_m),
                    o.radius_m + clearance_m,
                )
            })
            .collect();
        let land = (!scenario.polygons.is_empty()).then(|| {
            let rings: Vec<_> = scenario
                .polygons
                .iter()
                .map(cgtc_world::Polygon::rings)
                .collect();
            Land::new(&rings, 1000.0)
        });
        KeepOuts {
            discs,
            land,
            clearance_m,
        }
    }

    /// The least margin of `p` to the obstacles and polygons within `reach_m` of `near`.
    fn margin(&self, p: &Point2<f64>, near: &[usize], land_near: &[usize]) -> f64 {
        let mut m = f64::INFINITY;
        for &i in near {
            let (c, r) = self.discs[i];
            m = m.min((p - c).norm() - r);
        }
        if let Some(land) = &self.land {
            for &k in land_near {
                m = m.min(land.signed_distance(k, std::slice::from_ref(p)) - self.clearance_m);
            }
        }
        m
    }
}

/// The emergency manoeuvre for a ship in `state` at `t_s` (over ground, the water setting it
/// by `drift_mps`), sailed by `sim`'s model, with the ships `seen` (their domain sums `sums`)
/// and the keep-outs.
#[allow(clippy::too_many_arguments)]
pub(crate) fn choose(
    sim: &Simulator,
    state: &ShipState,
    t_s: f64,
    seen: &[Observation],
    sums: &[f64],
    keepouts: &KeepOuts,
    drift_mps: Vector2<f64>,
    limit_deg: f64,
) -> Evasion {
    let fallback = Evasion {
        rudder_deg: limit_deg,
        hold_s: None,
        margin_m: f64::NEG_INFINITY,
    };
    let Ok(coarse) = sim.with_step(SCORE_STEP_S.min(sim.step_s().max(1e-3) * 8.0)) else {
        return fallback;
    };
    let here = Point2::new(state.x_east_m, state.y_north_m);
    let reach_m = (state.speed_mps() + drift_mps.norm()) * HORIZON_S * 1.2 + 1.0;
    let near: Vec<usize> = (0..keepouts.discs.len())
        .filter(|&i| (keepouts.discs[i].0 - here).norm() - keepouts.discs[i].1 <= reach_m)
        .collect();
    let land_near: Vec<usize> = keepouts.land.as_ref().map_or(Vec::new(), |land| {
        (0..land.len())
            .filter(|&k| {
                let (lo, hi) = land.bounding_box(k);
                let dx = (lo.x - here.x).max(here.x - hi.x).max(0.0);
                let dy = (lo.y - here.y).max(here.y - hi.y).max(0.0);
                dx.hypot(dy) <= reach_m + keepouts.clearance_m
            })
            .collect()
    });
    let mut best = fallback;
    // The best's (shortfall of the clearance, least margin); the fallback worse than any.
    let mut best_key = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (rudder_deg, hold_s) in candidates(limit_deg) {
        let release = hold_s.map_or(f64::INFINITY, |h| t_s + h);
        let mut s = *state;
        s.t_s = t_s;
        // The keep-outs first: how far the clearance is broken (0 where kept), then the least
        // margin to anything.
        let (mut fixed, mut least) = (0.0f64, f64::INFINITY);
        let steps = (HORIZON_S / coarse.step_s()).ceil() as usize;
        let per_second = (1.0 / coarse.step_s()).round().max(1.0) as usize;
        for k in 1..=steps {
            let delta = if s.t_s < release {
                rudder_deg.to_radians()
            } else {
                0.0
            };
            s = coarse.step(&s, Helm::Hold(delta));
            s.x_east_m += drift_mps.x * coarse.step_s();
            s.y_north_m += drift_mps.y * coarse.step_s();
            if !(s.x_east_m.is_finite() && s.y_north_m.is_finite()) {
                (fixed, least) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
                break;
            }
            if k % per_second != 0 {
                continue;
            }
            let p = Point2::new(s.x_east_m, s.y_north_m);
            for (o, sum) in seen.iter().zip(sums).filter(|(o, _)| o.seen.present) {
                least = least.min((p - o.predict(s.t_s)).norm() - sum);
            }
            let kept = keepouts.margin(&p, &near, &land_near);
            fixed = fixed.min(kept.min(0.0));
            least = least.min(kept);
            if (fixed, least) <= best_key {
                break;
            }
        }
        if (fixed, least) > best_key {
            best_key = (fixed, least);
            best = Evasion {
                rudder_deg,
                hold_s,
                margin_m: least,
            };
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgtc_mmg::{Ship, Vessel};

    fn usv() -> (Simulator, ShipState, f64) {
        let v = Vessel::bundled("paper-usv").expect("vessel");
        let u0 = v.service_speed_mps;
        let limit = v.steering.limit_deg;
        let sim = Simulator::governed(Ship::new(v).expect("ship")).expect("sim");
        let s = sim.prepare(ShipState::straight(0.0, 0.0, 0.0, u0));
        (sim, s, limit)
    }

    fn seen(x: f64, y: f64, course_deg: f64, speed_mps: f64) -> Observation {
        Observation {
            t_s: 0.0,
            seen: crate::traffic::ShipNow {
                position: Point2::new(x, y),
                course_deg,
                speed_mps,
                present: true,
            },
        }
    }

    /// The choice at t = 0 in still water.
    fn pick(
        sim: &Simulator,
        s: &ShipState,
        ships: &[Observation],
        sums: &[f64],
        keepouts: &KeepOuts,
        limit: f64,
    ) -> Evasion {
        choose(sim, s, 0.0, ships, sums, keepouts, Vector2::zeros(), limit)
    }

    fn empty() -> KeepOuts {
        KeepOuts {
            discs: Vec::new(),
            land: None,
            clearance_m: 50.0,
        }
    }

    /// Nothing near: amidships at once keeps the largest margin (infinite: nothing to measure),
    /// and it is first on a tie.
    #[test]
    fn with_nothing_near_the_course_is_kept() {
        let (sim, s, limit) = usv();
        let e = pick(&sim, &s, &[], &[], &empty(), limit);
        assert_eq!((e.rudder_deg, e.hold_s), (0.0, Some(0.0)));
    }

    /// A ship dead ahead 1600 m off, coming straight down the own course at 6 m/s, domain sum
    /// 1500 m: held straight, the own ship meets it head-on (margin −1500 m within 130 s); a
    /// hard-over turn held circles within about 140 m of the start (the turning circle) and is
    /// run down too. The choice turns away and stays away: its least margin is far above
    /// both, and it is a turn held for a time, not the circle.
    #[test]
    fn a_ship_coming_down_the_course_is_turned_away_from_not_circled_in_front_of() {
        let (sim, s, limit) = usv();
        let ships = [seen(0.0, 1600.0, 180.0, 6.0)];
        let e = pick(&sim, &s, &ships, &[1500.0], &empty(), limit);
        assert!(e.hold_s.is_some() && e.rudder_deg != 0.0, "{e:?}");
        // The two it was chosen over, scored the same way by hand-made runs.
        let score = |rudder_deg: f64, hold: f64| {
            let mut st = s;
            let mut least = f64::INFINITY;
            for k in 1..=300 {
                let d = if (k as f64) <= hold {
                    rudder_deg.to_radians()
                } else {
                    0.0
                };
                for _ in 0..(1.0 / sim.step_s()).round() as usize {
                    st = sim.step(&st, Helm::Hold(d));
                }
                let q = ships[0].predict(st.t_s);
                least = least.min((Point2::new(st.x_east_m, st.y_north_m) - q).norm() - 1500.0);
            }
            least
        };
        let straight = score(0.0, 0.0);
        let circle = score(limit, f64::INFINITY);
        assert!(
            straight < -1000.0 && circle < -1000.0,
            "{straight} {circle}"
        );
        assert!(
            e.margin_m > circle + 500.0 && e.margin_m > straight + 500.0,
            "{e:?}"
        );
    }

    /// A rock laid on the track of the manoeuvre chosen in open water (its position 90 s in,
    /// its circle grown by the clearance 200 m): the choice then is another manoeuvre, and
    /// re-sailed in the test its track keeps out of the grown rock — with the ship 3200 m ahead
    /// (room to turn clear of its domain too) and with it 1600 m ahead, where every candidate
    /// enters the domain and the rock's clearance still comes first.
    #[test]
    fn a_rock_on_the_chosen_track_moves_the_choice_off_it() {
        let (sim, s, limit) = usv();
        let sail = |e: &Evasion| {
            let mut st = s;
            let mut out = Vec::new();
            for k in 1..=300 {
                let d = match e.hold_s {
                    Some(h) if (k as f64) > h => 0.0,
                    _ => e.rudder_deg.to_radians(),
                };
                for _ in 0..(1.0 / sim.step_s()).round() as usize {
                    st = sim.step(&st, Helm::Hold(d));
                }
                out.push(Point2::new(st.x_east_m, st.y_north_m));
            }
            out
        };
        for ahead_m in [3200.0, 1600.0] {
            let ships = [seen(0.0, ahead_m, 180.0, 6.0)];
            let free = pick(&sim, &s, &ships, &[1500.0], &empty(), limit);
            let at = sail(&free)[89];
            let rock = KeepOuts {
                discs: vec![(at, 200.0)],
                land: None,
                clearance_m: 50.0,
            };
            let e = pick(&sim, &s, &ships, &[1500.0], &rock, limit);
            assert_ne!((e.rudder_deg, e.hold_s), (free.rudder_deg, free.hold_s));
            let least = sail(&e)
                .iter()
                .map(|p| (p - at).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                least > 200.0,
                "{ahead_m}: {least} m from the rock's centre, {e:?}"
            );
            if ahead_m > 3000.0 {
                assert!(free.margin_m > 0.0, "{free:?}");
            } else {
                assert!(
                    e.margin_m < 0.0 && e.margin_m < free.margin_m,
                    "{e:?} {free:?}"
                );
            }
        }
    }
}
