//! An outer bound of where the ship can be, and the proof built on it that a domain cannot be
//! avoided: when every position the ship can reach at some time lies inside one keep-out
//! circle at that time (a ship's domain sum about its predicted position, or an obstacle grown
//! by the clearance), no track of the ship avoids that circle, so no planner can.
//!
//! **The envelope** ([`ReachEnvelope`]) is measured on the ship's own MMG model, never assumed:
//! from steady straight running at the start speed, the ship is sailed through a set of rudder
//! programmes (steps to either side at the full rudder, at half and at a quarter of it, and
//! full-rudder reversals after 20, 40 and 80 s), each with the speed governor holding the start
//! speed and with the propeller stopped. From those tracks, with the margins of
//! [`ENVELOPE_MARGINS`] added:
//!
//! - `max_speed_mps`: the largest speed over ground (the governor never pushes the ship past
//!   its order in a manoeuvre; the bound holds for engine orders up to the start speed);
//! - `max_course_rate_radps`: the largest rate of turn of the course over ground;
//! - `course_change_rad(t)`: the largest change of the course over ground reached by time t;
//! - `min_speed_mps(t)`: the smallest speed over ground reached by time t (the propeller
//!   stopped and the rudder hard over lose speed fastest; the model has no astern thrust).
//!
//! A track whose course and speed stay within those bounds at every time covers everything the
//! ship can do: full rudder is the fastest turn the gear gives, so the course change by time t
//! of any rudder programme is at most the full-rudder step's; a rudder programme that is not in
//! the set (a zig-zag of other timing, a partial angle) loses no more speed than the propeller
//! stopped with the rudder hard over, within the margin. These are the assumptions; a measured
//! track outside the envelope would break them, and the tests sail such tracks to check.
//! [`ReachEnvelope::from_any_state`] drops what needs a steady start (a ship mid-turn can turn
//! at the full rate at once and may be at any speed down to zero): course change up to
//! `max_course_rate · t`, speed down to 0.
//!
//! **The bound.** For a direction n (the unit vector of bearing θ), the farthest the ship can
//! get along n by time t is at most h(θ, t) = ∫₀ᵗ g(θ, τ) dτ, where g is the largest value of
//! s · n·u(χ) over the speeds s in [`min_speed_mps(τ)`, `max_speed_mps`] and the courses χ within
//! `course_change_rad(τ)` of the start course (u(χ) the unit vector of course χ): a pointwise
//! maximum bounds the integral of any track. g never falls as τ grows (the course interval
//! widens, the lowest speed falls), so the right-hand Riemann sum over whole seconds is at least
//! the integral. The half-planes n·(p − p₀) ≤ h(θ, t) at [`DIRECTIONS`] bearings hold every
//! position the ship can be in at t; their intersection, a convex polygon cut out of a square,
//! is the outer bound, and it lies inside a circle exactly when each of its vertices does.
//!
//! The test is one circle at a time and so only ever proves a domain that swallows all of the
//! ship's reach at once (a ship overtaking at twice the own speed from close astern, a crossing
//! ship met inside the own ship's turning room). A way blocked by two circles together is not
//! shown; a `None` means "not shown", never "avoidable".

use std::f64::consts::PI;
use std::sync::{Arc, Mutex, OnceLock};

use cgtc_mmg::frame::wrap_pi;
use cgtc_mmg::{Helm, MmgError, PropellerMode, Ship, ShipState, Simulator, Vessel};
use nalgebra::{Point2, Vector2};

/// Margins added to what the rudder programmes measured: the course change ×1.1 and +1°, the
/// course rate ×1.2, the largest speed ×1.01, the smallest speed ×0.85.
pub const ENVELOPE_MARGINS: (f64, f64, f64, f64) = (1.1, 1.2, 1.01, 0.85);

/// Bearings of the half-planes that cut out the bound (every 5°).
pub const DIRECTIONS: usize = 72;

/// The seconds the envelope is measured for; past it the course change is taken as free and
/// the lowest speed as 0.
pub const ENVELOPE_HORIZON_S: usize = 900;

/// What the ship can do at most, measured on its MMG model (the module's doc).
#[derive(Debug, Clone, PartialEq)]
pub struct ReachEnvelope {
    /// The largest speed over ground (m/s).
    pub max_speed_mps: f64,
    /// The largest rate of turn of the course over ground (rad/s).
    pub max_course_rate_radps: f64,
    /// `course_change_rad[k]`: the largest change of the course over ground by `k` s (rad,
    /// never falling; `ENVELOPE_HORIZON_S + 1` entries).
    pub course_change_rad: Vec<f64>,
    /// `min_speed_mps[k]`: the smallest speed over ground by `k` s (m/s, never rising).
    pub min_speed_mps: Vec<f64>,
    /// The largest rate of change of the speed over ground, either way (m/s², ×1.2).
    pub max_speed_change_mps2: f64,
}

/// One rudder programme of the envelope: the angle at time t for a full-rudder limit.
fn programme(k: usize, limit_rad: f64, t_s: f64) -> f64 {
    let side = if k % 2 == 0 { 1.0 } else { -1.0 };
    match k / 2 {
        0 => side * limit_rad,
        1 => side * 0.5 * limit_rad,
        2 => side * 0.25 * limit_rad,
        r => {
            let reverse_s = [20.0, 40.0, 80.0][(r - 3).min(2)];
            if t_s < reverse_s {
                side * limit_rad
            } else {
                -side * limit_rad
            }
        }
    }
}

/// Rudder programmes sailed (six steps, six reversals).
const PROGRAMMES: usize = 12;

impl ReachEnvelope {
    /// The envelope from steady straight running at `speed_mps` (the module's doc).
    pub fn from_steady_start(vessel: &Vessel, speed_mps: f64) -> Result<ReachEnvelope, MmgError> {
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            return Err(MmgError::InvalidArgument {
                field: "speed_mps".into(),
                value: speed_mps,
                requirement: "must be finite and positive".into(),
            });
        }
        let ship = Ship::new(vessel.clone())?;
        let governor = ship.speed_governor(speed_mps)?;
        // A step of 0.25 s: the envelope's margins are far larger than RK4's error at it.
        let step_s = 0.25f64.min(Simulator::default_step_s(&ship));
        let governed = Simulator::new(ship.clone(), step_s, PropellerMode::Governor(governor))?;
        let stopped = Simulator::new(ship, step_s, PropellerMode::Constant { rps: 0.0 })?;
        let limit_rad = vessel.steering.limit_deg.to_radians();
        let n = ENVELOPE_HORIZON_S + 1;
        let mut change = vec![0.0f64; n];
        let mut low = vec![speed_mps; n];
        let mut high = speed_mps;
        let mut rate = 0.0f64;
        let mut dspeed = 0.0f64;
        for sim in [&governed, &stopped] {
            for k in 0..PROGRAMMES {
                let start = ShipState::straight(0.0, 0.0, 0.0, speed_mps);
                let track = sim.run(
                    start,
                    |s| Helm::Hold(programme(k, limit_rad, s.t_s)),
                    |_| false,
                    ENVELOPE_HORIZON_S as f64,
                )?;
                let mut course = 0.0f64;
                let mut last: Option<(f64, f64)> = None;
                let mut last_speed: Option<f64> = None;
                for s in &track {
                    let v =
                        cgtc_mmg::frame::body_to_world_velocity(s.u_mps, s.v_mps, s.heading_rad);
                    let speed = v.norm();
                    let chi = v.x.atan2(v.y);
                    if let Some((t0, chi0)) = last {
                        let d = wrap_pi(chi - chi0);
                        course += d;
                        if s.t_s > t0 {
                            rate = rate.max(d.abs() / (s.t_s - t0));
                        }
                    }
                    if let (Some((t0, _)), Some(v0)) = (last, last_speed) {
                        if s.t_s > t0 {
                            dspeed = dspeed.max((speed - v0).abs() / (s.t_s - t0));
                        }
                    }
                    last = Some((s.t_s, chi));
                    last_speed = Some(speed);
                    // Whole second at or after this sample: the tables hold "by k s".
                    let k_s = (s.t_s.ceil() as usize).min(n - 1);
                    change[k_s] = change[k_s].max(course.abs());
                    low[k_s] = low[k_s].min(speed);
                    high = high.max(speed);
                }
            }
        }
        let (m_change, m_rate, m_high, m_low) = ENVELOPE_MARGINS;
        let mut running_change = 0.0f64;
        let mut running_low = f64::INFINITY;
        for k in 0..n {
            running_change = running_change.max(change[k]);
            running_low = running_low.min(low[k]);
            change[k] = (running_change * m_change + 1f64.to_radians()).min(PI);
            low[k] = running_low * m_low;
        }
        Ok(ReachEnvelope {
            max_speed_mps: high * m_high,
            max_course_rate_radps: rate * m_rate,
            course_change_rad: change,
            min_speed_mps: low,
            max_speed_change_mps2: dspeed * m_rate,
        })
    }

    /// The envelope for a ship in any state (mid-turn, at any speed up to the steady start's):
    /// the course may change at the full rate from the start, the speed may be anything down
    /// to 0.
    pub fn from_any_state(steady: &ReachEnvelope) -> ReachEnvelope {
        let n = steady.course_change_rad.len();
        ReachEnvelope {
            max_speed_mps: steady.max_speed_mps,
            max_course_rate_radps: steady.max_course_rate_radps,
            course_change_rad: (0..n)
                .map(|k| (steady.max_course_rate_radps * k as f64).min(PI))
                .collect(),
            min_speed_mps: vec![0.0; n],
            max_speed_change_mps2: steady.max_speed_change_mps2,
        }
    }

    /// The envelope for a ship mid-manoeuvre sailing at `speed_mps` over ground: the course
    /// may change at the full rate from the start; the speed falls no faster than from steady
    /// running it falls once down to `speed_mps` (the steady start's lowest-speed table taken
    /// from the second at which it reaches `speed_mps`). The assumption: no state at a given
    /// speed loses speed faster than the fastest-losing rudder programme from steady running
    /// does when it passes that speed, whose rudder is hard over and propeller stopped by
    /// then, within the 0.85 margin; the tests sail random programmes from mid-turn states.
    pub fn from_state(steady: &ReachEnvelope, speed_mps: f64) -> ReachEnvelope {
        let n = steady.course_change_rad.len();
        let k0 = steady
            .min_speed_mps
            .iter()
            .position(|&v| v <= speed_mps)
            .unwrap_or(n);
        ReachEnvelope {
            min_speed_mps: (0..n).map(|k| steady.low_by(k0 + k)).collect(),
            ..Self::from_any_state(steady)
        }
    }

    /// [`Self::from_steady_start`] measured once per process for each vessel and speed
    /// (measuring sails the MMG model for about 0.2 s; a batch or a closed loop asks for the same
    /// envelope again and again).
    pub fn shared(vessel: &Vessel, speed_mps: f64) -> Result<Arc<ReachEnvelope>, MmgError> {
        type Cache = Mutex<Vec<(String, u64, Arc<ReachEnvelope>)>>;
        static CACHE: OnceLock<Cache> = OnceLock::new();
        let key = format!("{vessel:?}");
        let bits = speed_mps.to_bits();
        let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
        if let Ok(held) = cache.lock() {
            if let Some((_, _, e)) = held.iter().find(|(k, b, _)| *k == key && *b == bits) {
                return Ok(e.clone());
            }
        }
        let env = Arc::new(Self::from_steady_start(vessel, speed_mps)?);
        if let Ok(mut held) = cache.lock() {
            held.push((key, bits, env.clone()));
        }
        Ok(env)
    }

    /// The whole seconds before any track from `start` can be within the arrival tolerance of
    /// the destination (at most [`ENVELOPE_HORIZON_S`]): a plan ends on arrival, so nothing met
    /// later counts against it.
    pub fn seconds_before_arrival(
        &self,
        start: &Point2<f64>,
        destination: &Point2<f64>,
        arrival_tolerance_m: f64,
    ) -> usize {
        let to_go_m = (destination - start).norm() - arrival_tolerance_m;
        ((to_go_m / self.max_speed_mps).floor().max(0.0) as usize).min(ENVELOPE_HORIZON_S)
    }

    /// The course change allowed by `k` whole seconds (π past the horizon).
    fn change_by(&self, k: usize) -> f64 {
        self.course_change_rad.get(k).copied().unwrap_or(PI)
    }

    /// The lowest speed by `k` whole seconds (0 past the horizon).
    fn low_by(&self, k: usize) -> f64 {
        self.min_speed_mps.get(k).copied().unwrap_or(0.0)
    }
}

/// A circle to keep out of, as a function of time: a ship's domain sum about its predicted
/// position, or a fixed obstacle grown by the clearance.
pub struct KeepOutCircle<'a> {
    /// What the proof names (e.g. the ship's name).
    pub name: String,
    /// The circle's radius (m): what the own ship's position must stay at least that far from.
    pub radius_m: f64,
    /// The circle's centre at a time (s).
    pub center_at: Box<dyn Fn(f64) -> Point2<f64> + 'a>,
}

impl std::fmt::Debug for KeepOutCircle<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KeepOutCircle")
            .field("name", &self.name)
            .field("radius_m", &self.radius_m)
            .field("center_at(0)", &(self.center_at)(0.0))
            .finish()
    }
}

/// The proof that the circles cannot all be avoided: at `t_s` every position the ship can be
/// in lies inside one of `circles` (one circle, or where none holds it alone, several that
/// cover it together).
#[derive(Debug, Clone, PartialEq)]
pub struct Unavoidable {
    /// Indices of the circles, in the list given.
    pub circles: Vec<usize>,
    /// Their names.
    pub names: Vec<String>,
    /// The time (s).
    pub t_s: f64,
    /// How deep inside its circle the least covered part of the bound lies (m): the circle's
    /// radius less the farthest distance of that part from its centre.
    pub depth_m: f64,
}

impl std::fmt::Display for Unavoidable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let which = match self.names.as_slice() {
            [one] => one.clone(),
            many => many.join(" and "),
        };
        let how = if self.names.len() == 1 {
            "inside it"
        } else {
            "inside one of them"
        };
        write!(
            f,
            "no track the ship can sail keeps out of {which}: at {:.0} s every position it can reach is {how}, by {:.1} m at least (an outer bound of its reach, cgtc_world::bounds::reach)",
            self.t_s, self.depth_m
        )
    }
}

/// The outer bound of the ship's positions at every whole second up to `horizon_s`: for each,
/// the vertices of the convex polygon (m, about the start point `(0, 0)`).
#[derive(Debug, Clone, PartialEq)]
pub struct ReachBound {
    /// `polygons[k]`: the bound at `k + 1` s.
    pub polygons: Vec<Vec<Vector2<f64>>>,
}

impl ReachBound {
    /// The bound for a ship starting on course `course_deg` (clockwise from north) with the
    /// envelope `env`, for the whole seconds 1..=`horizon_s`.
    pub fn new(env: &ReachEnvelope, course_deg: f64, horizon_s: usize) -> ReachBound {
        let chi0 = course_deg.to_radians();
        let bearings: Vec<f64> = (0..DIRECTIONS)
            .map(|i| 2.0 * PI * i as f64 / DIRECTIONS as f64)
            .collect();
        let mut h = vec![0.0f64; DIRECTIONS];
        let mut polygons = Vec::with_capacity(horizon_s);
        for k in 1..=horizon_s {
            let delta = env.change_by(k);
            let low = env.low_by(k);
            for (i, theta) in bearings.iter().enumerate() {
                // The largest n·u(χ) over the courses within δ of χ₀.
                let d = wrap_pi(theta - chi0).abs();
                let best = if d <= delta { 1.0 } else { (d - delta).cos() };
                let g = if best >= 0.0 {
                    env.max_speed_mps * best
                } else {
                    low * best
                };
                h[i] += g;
            }
            polygons.push(clip(&bearings, &h, env.max_speed_mps * k as f64 + 1.0));
        }
        ReachBound { polygons }
    }
}

/// The intersection of the half-planes n(θᵢ)·p ≤ hᵢ with the square of half side `half_m`
/// (Sutherland–Hodgman against each line).
fn clip(bearings: &[f64], h: &[f64], half_m: f64) -> Vec<Vector2<f64>> {
    let mut poly = vec![
        Vector2::new(-half_m, -half_m),
        Vector2::new(half_m, -half_m),
        Vector2::new(half_m, half_m),
        Vector2::new(-half_m, half_m),
    ];
    for (theta, hi) in bearings.iter().zip(h) {
        poly = clip_line(&poly, &Vector2::new(theta.sin(), theta.cos()), *hi);
        if poly.is_empty() {
            break;
        }
    }
    poly
}

/// A time up to `horizon_s` (whole seconds) at which the outer bound of a ship starting at
/// `start` on course `course_deg` lies inside the circles: inside one of them alone (the time
/// and circle where it lies deepest), or else, tried where every vertex of the bound is inside
/// some circle, covered by several together (the first such time) (the bound cut into squares until each piece lies inside one circle, down to
/// [`COVER_MIN_SQUARE_M`]). A proof that no track of the ship keeps out of every circle;
/// `None`: not shown (the module's doc).
pub fn first_unavoidable(
    env: &ReachEnvelope,
    start: &Point2<f64>,
    course_deg: f64,
    horizon_s: usize,
    circles: &[KeepOutCircle<'_>],
) -> Option<Unavoidable> {
    if circles.is_empty() {
        return None;
    }
    let bound = ReachBound::new(env, course_deg, horizon_s);
    // The deepest single-circle proof over every time, else the first cover by several.
    let mut best: Option<Unavoidable> = None;
    let mut union: Option<Unavoidable> = None;
    // Pieces the cover test may cut over all times, so that a bound that is nearly but not
    // quite covered for many seconds costs little.
    let mut budget = COVER_BUDGET_PIECES;
    for (k, poly) in bound.polygons.iter().enumerate() {
        if poly.is_empty() {
            continue;
        }
        let t_s = (k + 1) as f64;
        let at: Vec<(Vector2<f64>, f64)> = circles
            .iter()
            .map(|c| ((c.center_at)(t_s) - start, c.radius_m))
            .collect();
        let mut alone = false;
        for (i, (center, r)) in at.iter().enumerate() {
            let d = r - farthest(poly, center);
            if d > r * INSIDE_RELATIVE {
                alone = true;
                if best.as_ref().is_none_or(|b| d > b.depth_m) {
                    best = Some(Unavoidable {
                        circles: vec![i],
                        names: vec![circles[i].name.clone()],
                        t_s,
                        depth_m: d,
                    });
                }
            }
        }
        if alone || best.is_some() || union.is_some() || at.len() < 2 {
            continue;
        }
        if !poly
            .iter()
            .all(|v| at.iter().any(|(c, r)| (v - c).norm() < *r))
        {
            continue;
        }
        let mut used = Vec::new();
        if let Some(depth_m) = covered(poly, &at, &mut used, &mut budget) {
            used.sort_unstable();
            used.dedup();
            union = Some(Unavoidable {
                names: used.iter().map(|&i| circles[i].name.clone()).collect(),
                circles: used,
                t_s,
                depth_m,
            });
        }
    }
    best.or(union)
}

/// The pieces the cover test may cut in one proof, over all its times.
pub const COVER_BUDGET_PIECES: usize = 16_384;

/// A relative margin so that rounding never turns "on the circle" into "inside".
const INSIDE_RELATIVE: f64 = 1e-9;

/// The smallest square side the cover test cuts the bound into (m): a piece that small not
/// inside one circle ends the test (not shown).
pub const COVER_MIN_SQUARE_M: f64 = 10.0;

/// The farthest vertex of a convex polygon from `center` (m): the farthest point of the
/// polygon, since the distance from a point is convex.
fn farthest(poly: &[Vector2<f64>], center: &Vector2<f64>) -> f64 {
    poly.iter()
        .map(|v| (v - center).norm())
        .fold(0.0f64, f64::max)
}

/// Whether the convex polygon `poly` lies inside the union of the circles: each piece of it
/// (the polygon cut by a quadtree of squares) inside one circle. The least depth of a piece
/// in its circle, and the circles used; `None` when a piece of the smallest size is in none.
fn covered(
    poly: &[Vector2<f64>],
    circles: &[(Vector2<f64>, f64)],
    used: &mut Vec<usize>,
    budget: &mut usize,
) -> Option<f64> {
    let (lo, hi) = poly.iter().fold(
        (
            Vector2::new(f64::INFINITY, f64::INFINITY),
            Vector2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), v| (lo.inf(v), hi.sup(v)),
    );
    let side = (hi - lo).max();
    let mut depth = f64::INFINITY;
    let mut stack = vec![(lo, side)];
    while let Some((corner, side)) = stack.pop() {
        let piece = clip_box(poly, &corner, side);
        if piece.is_empty() {
            continue;
        }
        let best = circles
            .iter()
            .enumerate()
            .map(|(i, (c, r))| (i, r - farthest(&piece, c), *r))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((i, d, r)) if d > r * INSIDE_RELATIVE => {
                depth = depth.min(d);
                used.push(i);
            }
            _ => {
                if side <= COVER_MIN_SQUARE_M || *budget < 4 {
                    return None;
                }
                *budget -= 4;
                let h = 0.5 * side;
                for (dx, dy) in [(0.0, 0.0), (h, 0.0), (0.0, h), (h, h)] {
                    stack.push((corner + Vector2::new(dx, dy), h));
                }
            }
        }
    }
    Some(depth)
}

/// The part of the convex polygon inside the square of lower-left `corner` and `side`.
fn clip_box(poly: &[Vector2<f64>], corner: &Vector2<f64>, side: f64) -> Vec<Vector2<f64>> {
    let mut out = poly.to_vec();
    // n·p ≤ h for the four sides: x ≤ x₀ + s, −x ≤ −x₀, y ≤ y₀ + s, −y ≤ −y₀.
    for (n, h) in [
        (Vector2::new(1.0, 0.0), corner.x + side),
        (Vector2::new(-1.0, 0.0), -corner.x),
        (Vector2::new(0.0, 1.0), corner.y + side),
        (Vector2::new(0.0, -1.0), -corner.y),
    ] {
        out = clip_line(&out, &n, h);
        if out.is_empty() {
            break;
        }
    }
    out
}

/// The part of the convex polygon with n·p ≤ h.
fn clip_line(poly: &[Vector2<f64>], n: &Vector2<f64>, h: f64) -> Vec<Vector2<f64>> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    for i in 0..poly.len() {
        let a = poly[i];
        let b = poly[(i + 1) % poly.len()];
        let (fa, fb) = (n.dot(&a) - h, n.dot(&b) - h);
        if fa <= 0.0 {
            out.push(a);
        }
        if (fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0) {
            out.push(a + (b - a) * (fa / (fa - fb)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn usv() -> (Vessel, ReachEnvelope) {
        let v = Vessel::bundled("paper-usv").expect("bundled");
        let env = ReachEnvelope::from_steady_start(&v, v.service_speed_mps).expect("envelope");
        (v, env)
    }

    /// Every sailed track stays inside the bound: random rudder programmes (seeded), with the
    /// governor and with the propeller stopped, each position at each whole second inside the
    /// polygon of that second. A second method: the MMG model itself, rudder switched at random
    /// times to random angles, none of them a programme the envelope was measured on.
    #[test]
    fn sailed_tracks_stay_inside_the_bound() {
        let (v, env) = usv();
        let ship = Ship::new(v.clone()).expect("ship");
        let u0 = v.service_speed_mps;
        let horizon = 300usize;
        let bound = ReachBound::new(&env, 30.0, horizon);
        let limit = v.steering.limit_deg.to_radians();
        let mut rnd = xorshift(0x9e37_79b9_7f4a_7c15);
        for run in 0..24 {
            let sim = programme_sim(&ship, u0, run);
            let mut switches = Vec::new();
            let mut t = 0.0;
            while t < horizon as f64 {
                t += 5.0 + 60.0 * rnd();
                switches.push((t, (2.0 * rnd() - 1.0) * limit));
            }
            let start = ShipState::straight(0.0, 0.0, 30f64.to_radians(), u0);
            let track = sim
                .run(
                    start,
                    |s| {
                        let i = switches.partition_point(|(ts, _)| *ts <= s.t_s);
                        Helm::Hold(if i == 0 {
                            limit * 0.8
                        } else {
                            switches[i - 1].1
                        })
                    },
                    |_| false,
                    horizon as f64,
                )
                .expect("run");
            for s in track.iter().filter(|s| s.t_s >= 1.0) {
                let k = s.t_s.round() as usize;
                if (s.t_s - k as f64).abs() > 1e-6 || k > horizon {
                    continue;
                }
                let p = Vector2::new(s.x_east_m, s.y_north_m);
                let poly = &bound.polygons[k - 1];
                assert!(
                    inside(poly, &p),
                    "run {run}: at {k} s ({:.1}, {:.1}) outside",
                    p.x,
                    p.y
                );
            }
        }
    }

    /// The model a random programme is sailed with: every third run with the propeller
    /// stopped, the others with the governor at `u0`; RK4 at 0.25 s.
    fn programme_sim(ship: &Ship, u0: f64, run: usize) -> Simulator {
        let mode = if run % 3 == 2 {
            PropellerMode::Constant { rps: 0.0 }
        } else {
            PropellerMode::Governor(ship.speed_governor(u0).expect("governor"))
        };
        Simulator::new(ship.clone(), 0.25, mode).expect("sim")
    }

    /// A seeded xorshift64 stream of uniform numbers in [0, 1).
    fn xorshift(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn inside(poly: &[Vector2<f64>], p: &Vector2<f64>) -> bool {
        // Counter-clockwise or clockwise: every edge leaves p on the same side.
        let mut sign = 0.0f64;
        for i in 0..poly.len() {
            let a = poly[i];
            let b = poly[(i + 1) % poly.len()];
            let cross = (b - a).perp(&(p - a));
            if cross.abs() < 1e-9 {
                continue;
            }
            if sign == 0.0 {
                sign = cross.signum();
            } else if cross.signum() != sign {
                return false;
            }
        }
        true
    }

    /// Straight ahead at the largest speed is the bound's farthest point along the start
    /// course: h(χ₀, t) = max_speed · t exactly (the integrand is max_speed every second).
    #[test]
    fn the_bound_reaches_straight_ahead_no_farther_than_the_largest_speed() {
        let (_, env) = usv();
        let bound = ReachBound::new(&env, 0.0, 100);
        let ahead = bound.polygons[99]
            .iter()
            .map(|v| v.y)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((ahead - env.max_speed_mps * 100.0).abs() < 1e-6, "{ahead}");
        // Astern after 30 s: the ship has turned at most course_change(30 s) < 90°, so it has
        // not moved astern at all (h(180°) ≤ 0 while the courses allowed stay within 90°).
        assert!(env.course_change_rad[30] < PI / 2.0);
        let astern = bound.polygons[29]
            .iter()
            .map(|v| -v.y)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(astern <= 1e-9, "{astern}");
    }

    /// A ship overtaking at twice the speed from close astern, dead on the own ship's course,
    /// its domain sum 1500 m, 1600 m astern at the start: it closes at (12.35 − u₀) ≈ 6.2 m/s.
    /// The bound must show it unavoidable; the same ship 6 km astern not (by then the own ship
    /// can be far off the line: at 400 s the bound's extent across the course passes 1500 m).
    #[test]
    fn an_overtaker_from_close_astern_is_shown_unavoidable_and_a_far_one_is_not() {
        let (v, env) = usv();
        let u0 = v.service_speed_mps;
        let speed = 2.0 * u0;
        let make = |astern_m: f64| KeepOutCircle {
            name: "overtaker".into(),
            radius_m: 1500.0,
            center_at: Box::new(move |t| Point2::new(0.0, -astern_m + speed * t)),
        };
        let close = first_unavoidable(&env, &Point2::origin(), 0.0, 900, &[make(1600.0)]);
        let proof = close.expect("shown unavoidable");
        assert!(proof.depth_m > 0.0 && proof.t_s > 0.0 && proof.circles == vec![0]);
        assert!(first_unavoidable(&env, &Point2::origin(), 0.0, 900, &[make(6000.0)]).is_none());
    }

    /// The cover test on a square worked by hand: the square [0, 100]² and circles of radius
    /// 75 m about (0, 50) and (100, 50). Every point with x ≤ 50 is within √(50² + 50²) =
    /// 70.7 m of the first centre, every other of the second: covered, the least depth
    /// 75 − 70.7 = 4.3 m at the pieces through (50, 0) and (50, 100) (a piece there reaches
    /// at most that far, so the depth is at most 4.3 m). At radius 70 m the points (50, 0) and
    /// (50, 100) are in neither: not covered.
    #[test]
    fn the_cover_test_on_a_square_worked_by_hand() {
        let square = vec![
            Vector2::new(0.0, 0.0),
            Vector2::new(100.0, 0.0),
            Vector2::new(100.0, 100.0),
            Vector2::new(0.0, 100.0),
        ];
        let circles = |r: f64| vec![(Vector2::new(0.0, 50.0), r), (Vector2::new(100.0, 50.0), r)];
        let mut used = Vec::new();
        let depth = covered(&square, &circles(75.0), &mut used, &mut 4096).expect("covered");
        assert!(
            depth > 0.0 && depth <= 75.0 - 50f64.hypot(50.0) + 1e-9,
            "{depth}"
        );
        used.sort_unstable();
        used.dedup();
        assert_eq!(used, vec![0, 1]);
        assert!(covered(&square, &circles(70.0), &mut Vec::new(), &mut 4096).is_none());
    }

    /// Two ships overtaking at twice the own speed from 1300 m astern, 700 m to either side of
    /// the own course, domain sums 1100 m: neither alone holds the own ship's reach, together
    /// they do. The proof's claim is checked by a second method at its time: the bound sampled
    /// on a 5 m grid, every point in one of the circles, and for each circle a point outside it.
    #[test]
    fn two_overtakers_side_by_side_are_shown_together() {
        let (v, env) = usv();
        let speed = 2.0 * v.service_speed_mps;
        let ship = |x: f64| KeepOutCircle {
            name: format!("ship at {x}"),
            radius_m: 1100.0,
            center_at: Box::new(move |t| Point2::new(x, -1300.0 + speed * t)),
        };
        let ships = [ship(-700.0), ship(700.0)];
        let proof = first_unavoidable(&env, &Point2::origin(), 0.0, 600, &ships).expect("shown");
        assert_eq!(proof.circles, vec![0, 1]);
        let k = proof.t_s as usize;
        let poly = &ReachBound::new(&env, 0.0, k).polygons[k - 1];
        let centers: Vec<Vector2<f64>> = ships
            .iter()
            .map(|c| (c.center_at)(proof.t_s).coords)
            .collect();
        let (mut outside_a, mut outside_b) = (false, false);
        let (lo, hi) = poly.iter().fold(
            (Vector2::repeat(1e9), Vector2::repeat(-1e9)),
            |(l, h), p| (l.inf(p), h.sup(p)),
        );
        let mut x = lo.x;
        while x <= hi.x {
            let mut y = lo.y;
            while y <= hi.y {
                let p = Vector2::new(x, y);
                if inside(poly, &p) {
                    let (da, db) = ((p - centers[0]).norm(), (p - centers[1]).norm());
                    assert!(da < 1100.0 || db < 1100.0, "({x:.0}, {y:.0}) in neither");
                    outside_a |= da >= 1100.0;
                    outside_b |= db >= 1100.0;
                }
                y += 5.0;
            }
            x += 5.0;
        }
        assert!(
            outside_a && outside_b,
            "each circle alone leaves part of the bound out"
        );
    }

    /// The mid-manoeuvre envelope against the MMG model: random rudder programmes sailed for a
    /// random time first (so the start is mid-turn, at a lower speed, with yaw rate and
    /// drift), then on; every later position at each whole second inside the bound made from
    /// that state's position, course over ground and speed ([`ReachEnvelope::from_state`]).
    #[test]
    fn tracks_from_mid_manoeuvre_states_stay_inside_the_bound_from_there() {
        let (v, env) = usv();
        let ship = Ship::new(v.clone()).expect("ship");
        let u0 = v.service_speed_mps;
        let limit = v.steering.limit_deg.to_radians();
        let mut rnd = xorshift(0x2545_f491_4f6c_dd1d);
        let horizon = 240usize;
        for run in 0..24 {
            let sim = programme_sim(&ship, u0, run);
            let split = (20.0 + 200.0 * rnd()).round();
            let mut switches = vec![(0.0, (2.0 * rnd() - 1.0) * limit)];
            let mut t = 0.0;
            while t < split + horizon as f64 {
                t += 5.0 + 50.0 * rnd();
                let angle = if rnd() < 0.5 {
                    limit
                } else {
                    (2.0 * rnd() - 1.0) * limit
                };
                switches.push((t, if rnd() < 0.5 { angle } else { -angle }));
            }
            let start = ShipState::straight(0.0, 0.0, 0.0, u0);
            let track = sim
                .run(
                    start,
                    |s| {
                        let i = switches.partition_point(|(ts, _)| *ts <= s.t_s);
                        Helm::Hold(switches[i.max(1) - 1].1)
                    },
                    |_| false,
                    split + horizon as f64,
                )
                .expect("run");
            let i0 = track.partition_point(|s| s.t_s < split - 1e-9);
            let s0 = track[i0];
            let vel = cgtc_mmg::frame::body_to_world_velocity(s0.u_mps, s0.v_mps, s0.heading_rad);
            let from = ReachEnvelope::from_state(&env, vel.norm());
            let course_deg = vel.x.atan2(vel.y).to_degrees();
            let bound = ReachBound::new(&from, course_deg, horizon);
            for s in &track[i0..] {
                let dt = s.t_s - s0.t_s;
                let k = dt.round() as usize;
                if (dt - k as f64).abs() > 1e-6 || k == 0 || k > horizon {
                    continue;
                }
                let p = Vector2::new(s.x_east_m - s0.x_east_m, s.y_north_m - s0.y_north_m);
                assert!(
                    inside(&bound.polygons[k - 1], &p),
                    "run {run}: {k} s after {split} s, ({:.1}, {:.1}) outside",
                    p.x,
                    p.y
                );
            }
        }
    }

    /// The seconds before arrival: a destination already within its tolerance gives 0; one
    /// 300 m + 40.5 s of the largest speed away gives 40 (the whole seconds before the track can
    /// be in the tolerance); one far away is capped at the envelope's horizon.
    #[test]
    fn the_seconds_before_any_track_can_arrive() {
        let (_, env) = usv();
        let o = Point2::origin();
        assert_eq!(
            env.seconds_before_arrival(&o, &Point2::new(100.0, 0.0), 300.0),
            0
        );
        let d = 300.0 + 40.5 * env.max_speed_mps;
        assert_eq!(
            env.seconds_before_arrival(&o, &Point2::new(0.0, d), 300.0),
            40
        );
        assert_eq!(
            env.seconds_before_arrival(&o, &Point2::new(0.0, 1.0e6), 300.0),
            ENVELOPE_HORIZON_S
        );
        // The cache hands back the envelope measured once.
        let v = Vessel::bundled("paper-usv").expect("bundled");
        let shared = ReachEnvelope::shared(&v, v.service_speed_mps).expect("shared");
        assert_eq!(*shared, env);
        assert!(std::sync::Arc::ptr_eq(
            &shared,
            &ReachEnvelope::shared(&v, v.service_speed_mps).expect("again")
        ));
    }

    /// The envelope's basic shape: the course change never falls and reaches 90° within the
    /// full-rudder turn's time for it (the turning test: about 60 s for this USV, measured in
    /// cgtc-mmg's turning circle), the lowest speed never rises and stays below the start speed.
    #[test]
    fn the_envelope_is_monotone_and_measured() {
        let (v, env) = usv();
        assert!(env.course_change_rad.windows(2).all(|w| w[1] >= w[0]));
        assert!(env.min_speed_mps.windows(2).all(|w| w[1] <= w[0]));
        assert!(env.course_change_rad[60] > PI / 2.0 && env.course_change_rad[30] < PI / 2.0);
        assert!(env.min_speed_mps[600] < 0.5 * v.service_speed_mps);
        assert!(env.max_speed_mps >= v.service_speed_mps);
        let any = ReachEnvelope::from_any_state(&env);
        assert!(any.course_change_rad[10] >= env.course_change_rad[10]);
        assert_eq!(any.min_speed_mps[1], 0.0);
    }
}
