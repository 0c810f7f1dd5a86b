//! The shortest curvature-bounded path from a pose to a point in open water (Dubins with a
//! free final heading): the closed-form candidates of the forms CS and CC.

use super::*;

/// The shortest path with curvature at most 1/`turn_radius_m` from `start` to `goal`, final
/// heading free, in open water (m). A radius that is not positive and finite means no bound on
/// the curvature: the straight distance.
///
/// Derivation (mathematical angles, counter-clockwise from east). Let p be the start, ĥ its
/// heading's unit vector, n̂ = ĥ turned 90° to port, ρ the radius. A turn of sense σ (+1 port,
/// counter-clockwise; −1 starboard) runs on the circle of centre c = p + σρn̂, starting at the
/// angle θ₀ of p − c; after turning φ the ship is at c + ρ û(θ₀ + σφ) heading û(θ₀ + σφ + σπ/2).
///
/// - CS_σ, for |goal − c| = D ≥ ρ: the ship leaves the circle at the point T whose tangent runs
///   through the goal forward: (goal − c)·û = ρ, so û is at angle(goal − c) − σ·acos(ρ/D) (the
///   other root leads away from the goal). Length ρφ + √(D² − ρ²), φ = σ(θ_T − θ₀) mod 2π.
/// - C_σ C_−σ, for ρ ≤ E = |goal − c| ≤ 3ρ: after the first turn (φ = u, at Q) the circle of the
///   opposite sense has its centre at c₂ = c + 2(Q − c) (its centre lies opposite c across Q).
///   The goal is on it when |goal − c₂| = ρ, i.e. (goal − c)·ĝ = (E² + 3ρ²)/(4ρ) with
///   ĝ = (Q − c)/ρ: ĝ at angle(goal − c) ± acos((E² + 3ρ²)/(4ρE)), two candidates. Then
///   u = σ(angle ĝ − θ₀) mod 2π and the second turn v = −σ(angle(goal − c₂) − angle(−ĝ))
///   mod 2π; length ρ(u + v).
///
/// CS_σ is impossible when the goal lies inside that turning circle; the C_−σ C_σ candidates
/// reach it there. The least candidate of both senses is returned.
pub fn dubins_to_point(
    start: &Point2<f64>,
    start_heading_deg: f64,
    goal: &Point2<f64>,
    turn_radius_m: f64,
) -> f64 {
    let p = *start;
    let straight = (goal - p).norm();
    let rho = turn_radius_m;
    if !(rho.is_finite() && rho > 0.0) || straight == 0.0 {
        return straight;
    }
    let h = heading_unit(deg_to_rad(start_heading_deg));
    let port = Vector2::new(-h.y, h.x);
    let mut best = f64::INFINITY;
    for sigma in [1.0, -1.0] {
        let c = p + port * (sigma * rho);
        let theta0 = angle(&(p - c));
        let w = goal - c;
        let d = w.norm();
        if d >= rho {
            let theta_t = angle(&w) - sigma * (rho / d).min(1.0).acos();
            let phi = turn(sigma * (theta_t - theta0));
            best = best.min(rho * phi + (d * d - rho * rho).max(0.0).sqrt());
        }
        if (rho..=3.0 * rho).contains(&d) {
            let gamma = ((d * d + 3.0 * rho * rho) / (4.0 * rho * d))
                .clamp(-1.0, 1.0)
                .acos();
            for g_angle in [angle(&w) + gamma, angle(&w) - gamma] {
                let u = turn(sigma * (g_angle - theta0));
                let c2 = c + unit(g_angle) * (2.0 * rho);
                let v = turn(-sigma * (angle(&(goal - c2)) - (g_angle + PI)));
                best = best.min(rho * (u + v));
            }
        }
    }
    // Every candidate is at least the straight distance; `max` guards rounding only.
    best.max(straight)
}
