//! The one place where frames and angle units meet.
//!
//! World frame (used by every crate of the workspace): `x` east, `y` north, metres; headings and
//! bearings in radians or degrees **clockwise from north**. Body frame (the MMG convention): `x`
//! forward, `y` starboard, yaw rate positive to starboard. Because the MMG earth frame is
//! (x₀ north, y₀ east, ψ clockwise from north), the world frame is the MMG earth frame with its two
//! axes swapped; the conversion below is the only place that knows this.
//!
//! The one public module of the crate: its functions are small free conversions that every
//! layer above calls by the dozen (`frame::deg_to_rad`, `frame::bearing_rad`, …), and the module
//! name says which convention they belong to; re-exported flat at the crate root they would read
//! as ship-model API and crowd it.

use nalgebra::{Point2, Vector2};

/// Degrees to radians.
#[inline]
pub fn deg_to_rad(deg: f64) -> f64 {
    deg.to_radians()
}

/// Radians to degrees.
#[inline]
pub fn rad_to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// Wraps an angle in radians into (−π, π].
pub fn wrap_pi(angle_rad: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut a = angle_rad.rem_euclid(two_pi);
    if a > std::f64::consts::PI {
        a -= two_pi;
    }
    a
}

/// Wraps an angle in degrees into (−180, 180].
pub fn wrap_180_deg(angle_deg: f64) -> f64 {
    rad_to_deg(wrap_pi(deg_to_rad(angle_deg)))
}

/// Wraps a heading in degrees into [0, 360).
pub fn wrap_360_deg(angle_deg: f64) -> f64 {
    let a = angle_deg.rem_euclid(360.0);
    if a >= 360.0 {
        0.0
    } else {
        a
    }
}

/// Unit vector of a heading (clockwise from north) in the world frame (east, north).
#[inline]
pub fn heading_unit(heading_rad: f64) -> Vector2<f64> {
    Vector2::new(heading_rad.sin(), heading_rad.cos())
}

/// Bearing (clockwise from north, radians in (−π, π]) of the vector from `from` to `to`.
#[inline]
pub fn bearing_rad(from: &Point2<f64>, to: &Point2<f64>) -> f64 {
    let d = to - from;
    d.x.atan2(d.y)
}

/// World-frame velocity (east, north) of a body moving with surge `u_mps` (forward) and sway
/// `v_mps` (to starboard) at heading `heading_rad`.
#[inline]
pub fn body_to_world_velocity(u_mps: f64, v_mps: f64, heading_rad: f64) -> Vector2<f64> {
    let (s, c) = heading_rad.sin_cos();
    let (east, north) = body_to_world_sc(u_mps, v_mps, s, c);
    Vector2::new(east, north)
}

/// [`body_to_world_velocity`] with the heading given by its sine and cosine (the integrator
/// forms them by rotation): (east, north).
#[inline]
pub fn body_to_world_sc(u_mps: f64, v_mps: f64, sin_heading: f64, cos_heading: f64) -> (f64, f64) {
    (
        u_mps * sin_heading + v_mps * cos_heading,
        u_mps * cos_heading - v_mps * sin_heading,
    )
}

/// Components of a world-frame vector along the heading (forward) and to starboard of it.
#[inline]
pub fn world_to_body(vector: &Vector2<f64>, heading_rad: f64) -> (f64, f64) {
    let (s, c) = heading_rad.sin_cos();
    (vector.x * s + vector.y * c, vector.x * c - vector.y * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_velocity(u: f64, v: f64, heading_deg: f64, east: f64, north: f64) {
        let w = body_to_world_velocity(u, v, deg_to_rad(heading_deg));
        assert!((w.x - east).abs() < 1e-12, "east {} vs {}", w.x, east);
        assert!((w.y - north).abs() < 1e-12, "north {} vs {}", w.y, north);
        let (f, s) = world_to_body(&w, deg_to_rad(heading_deg));
        assert!((f - u).abs() < 1e-12 && (s - v).abs() < 1e-12);
    }

    #[test]
    fn body_to_world_cases() {
        check_velocity(1.0, 0.0, 0.0, 0.0, 1.0); // north-bound
        check_velocity(1.0, 0.0, 90.0, 1.0, 0.0); // east-bound
        check_velocity(0.0, 1.0, 0.0, 1.0, 0.0); // starboard of north is east
        check_velocity(0.0, 1.0, 90.0, 0.0, -1.0); // starboard of east is south
        check_velocity(1.0, 0.0, 180.0, 0.0, -1.0);
    }

    #[test]
    fn wrapping_and_bearing() {
        assert!((wrap_180_deg(190.0) + 170.0).abs() < 1e-12);
        assert!((wrap_180_deg(-180.0) - 180.0).abs() < 1e-12);
        assert!((wrap_360_deg(-10.0) - 350.0).abs() < 1e-12);
        let b = bearing_rad(&Point2::new(0.0, 0.0), &Point2::new(1.0, 1.0));
        assert!((rad_to_deg(b) - 45.0).abs() < 1e-12);
        let b = bearing_rad(&Point2::new(0.0, 0.0), &Point2::new(-1.0, 0.0));
        assert!((rad_to_deg(b) + 90.0).abs() < 1e-12);
    }
}
