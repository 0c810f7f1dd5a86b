//! Geographic coordinates: latitude/longitude on the WGS84 ellipsoid ↔ the planner's local
//! east-north plane. The one place where the conversion is done.
//!
//! # The projection
//!
//! The plane is the tangent plane of the ellipsoid at the scenario's origin (the local
//! east-north-up frame, ENU, with its up axis dropped): a point on the ellipsoid's surface
//! (height 0) is carried to Earth-centred Earth-fixed coordinates (ECEF), and its east and north
//! components relative to the origin are its plane coordinates. This is the orthographic
//! projection of the ellipsoid onto its tangent plane along the origin's normal. Going back, the
//! plane point is moved along that normal onto the ellipsoid, which is a quadratic in the height
//! and is solved in closed form; the latitude of a point on the surface is then exact,
//! `tan φ = Z / ((1 − e²) p)`. Both directions are closed form, so a round trip is exact up to
//! floating-point rounding (below a micrometre over 100 km, tested).
//!
//! Formulas: the WGS84 defining constants (a = 6 378 137 m, 1/f = 298.257 223 563) and the
//! geodetic → ECEF → ENU conversions as given in NIMA TR8350.2 (*Department of Defense World
//! Geodetic System 1984*, 3rd ed., ch. 4) and any geodesy textbook (e.g. Hofmann-Wellenhof,
//! Lichtenegger & Wasle, *GNSS*, 2008, §5.6). Written here rather than taken from a geodesy
//! crate: the forward map is a dozen lines, and the inverse needed (back onto the surface from a
//! 2-D plane point, not from a 3-D ENU vector) is not what those crates offer.
//!
//! # Its error, and where it is refused
//!
//! On the plane every distance is at most the true one: an orthogonal projection never
//! lengthens a chord, and a chord is shorter than the arc. So a clearance or a ship domain kept
//! on the plane is kept on the Earth (the safety verdicts stay on the safe side). What the plane
//! gets wrong is length: at an angular distance c from the origin, radial lengths are shortened
//! by the factor cos c and tangential ones are true, so a track (or a ship's run) measured on the
//! plane is short by at most 1 − cos c of the true one. Positions of the scenario are accepted
//! only where this scale error stays within [`MAX_SCALE_ERROR`] (1e-4: 0.1 m per km sailed),
//! which is a distance of [`max_extent_m`] ≈ 90 km from the origin; further out the scenario is
//! refused (choose an origin nearer its middle, or split the route).
//!
//! Headings: a heading written with a latitude/longitude position is a true heading (from the
//! meridian through that point); on the plane, north is the origin's meridian. The two differ by
//! the meridian convergence, up to about 1.4° at 90 km at 60° latitude, and
//! [`GeoFrame::grid_heading_deg`] converts exactly (through the projection's differential).

use serde::{Deserialize, Serialize};

/// WGS84 semi-major axis (m).
pub(crate) const WGS84_A_M: f64 = 6_378_137.0;
/// WGS84 flattening.
pub(crate) const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// The largest scale error of the plane accepted for a scenario's positions (see the module
/// docs): 1e-4, a track or run measured on the plane is short by at most 0.01 % of the true one.
pub(crate) const MAX_SCALE_ERROR: f64 = 1.0e-4;

/// The distance from the origin (m, on the plane) within which the scale error stays within
/// [`MAX_SCALE_ERROR`], for the mean Earth radius: `R · sin(acos(1 − MAX_SCALE_ERROR))`, ≈ 90 km.
pub(crate) fn max_extent_m() -> f64 {
    let c = (1.0 - MAX_SCALE_ERROR).acos();
    MEAN_RADIUS_M * c.sin()
}

/// The mean Earth radius used for the extent bound (m), (2a + b) / 3 of WGS84.
const MEAN_RADIUS_M: f64 = 6_371_008.8;

/// A geographic point (degrees, WGS84).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatLon {
    /// Latitude, north positive (deg).
    pub lat_deg: f64,
    /// Longitude, east positive (deg).
    pub lon_deg: f64,
}

/// An ellipsoid of revolution (the WGS84 one by default; a sphere in the tests, where the
/// projection has textbook closed forms to compare with).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    /// Semi-major axis (m).
    pub a_m: f64,
    /// Flattening.
    pub f: f64,
}

impl Ellipsoid {
    /// WGS84.
    pub const WGS84: Ellipsoid = Ellipsoid {
        a_m: WGS84_A_M,
        f: WGS84_F,
    };

    fn e2(&self) -> f64 {
        self.f * (2.0 - self.f)
    }

    /// ECEF (m) of a point on the surface (height 0).
    fn ecef(&self, lat_rad: f64, lon_rad: f64) -> [f64; 3] {
        let (sp, cp) = lat_rad.sin_cos();
        let (sl, cl) = lon_rad.sin_cos();
        let n = self.a_m / (1.0 - self.e2() * sp * sp).sqrt();
        [n * cp * cl, n * cp * sl, n * (1.0 - self.e2()) * sp]
    }
}

/// The local east (ê), north (n̂) and up (û) unit vectors in ECEF at a geodetic point.
fn enu_basis(lat_rad: f64, lon_rad: f64) -> [[f64; 3]; 3] {
    let (sp, cp) = lat_rad.sin_cos();
    let (sl, cl) = lon_rad.sin_cos();
    [
        [-sl, cl, 0.0],
        [-sp * cl, -sp * sl, cp],
        [cp * cl, cp * sl, sp],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Why a geographic conversion was refused.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum GeoError {
    /// A latitude outside ±90° or a longitude outside ±180° (or not finite).
    OutOfRange(&'static str, f64),
    /// A plane point with no point of the ellipsoid beneath it (beyond the horizon).
    BeyondHorizon,
}

impl std::fmt::Display for GeoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GeoError::OutOfRange(what, v) => write!(
                f,
                "{what} {} is out of range (latitude within ±90°, longitude within ±180°)",
                cgtc_mmg::Compact(*v)
            ),
            GeoError::BeyondHorizon => {
                write!(
                    f,
                    "the point lies beyond the horizon of the origin's tangent plane"
                )
            }
        }
    }
}

/// The tangent plane at an origin: the conversions both ways.
#[derive(Debug, Clone, Copy)]
pub struct GeoFrame {
    ellipsoid: Ellipsoid,
    origin: LatLon,
    origin_ecef: [f64; 3],
    basis: [[f64; 3]; 3],
}

fn check_latlon(p: LatLon) -> Result<(f64, f64), GeoError> {
    if !(p.lat_deg.is_finite() && p.lat_deg.abs() <= 90.0) {
        return Err(GeoError::OutOfRange("latitude", p.lat_deg));
    }
    if !(p.lon_deg.is_finite() && p.lon_deg.abs() <= 180.0) {
        return Err(GeoError::OutOfRange("longitude", p.lon_deg));
    }
    Ok((p.lat_deg.to_radians(), p.lon_deg.to_radians()))
}

impl GeoFrame {
    /// The WGS84 tangent plane at `origin`.
    pub fn new(origin: LatLon) -> Result<GeoFrame, GeoError> {
        GeoFrame::on(Ellipsoid::WGS84, origin)
    }

    /// The tangent plane of `ellipsoid` at `origin`.
    pub fn on(ellipsoid: Ellipsoid, origin: LatLon) -> Result<GeoFrame, GeoError> {
        let (lat, lon) = check_latlon(origin)?;
        Ok(GeoFrame {
            ellipsoid,
            origin,
            origin_ecef: ellipsoid.ecef(lat, lon),
            basis: enu_basis(lat, lon),
        })
    }

    /// The origin.
    pub fn origin(&self) -> LatLon {
        self.origin
    }

    /// Plane coordinates (east, north; m) of a point on the surface.
    pub fn to_plane(&self, p: LatLon) -> Result<(f64, f64), GeoError> {
        let (lat, lon) = check_latlon(p)?;
        let q = self.ellipsoid.ecef(lat, lon);
        let d = [
            q[0] - self.origin_ecef[0],
            q[1] - self.origin_ecef[1],
            q[2] - self.origin_ecef[2],
        ];
        Ok((dot(d, self.basis[0]), dot(d, self.basis[1])))
    }

    /// The point of the surface beneath a plane point (east, north; m), as ECEF.
    fn surface_ecef(&self, x_east_m: f64, y_north_m: f64) -> Result<[f64; 3], GeoError> {
        let [e, n, u] = self.basis;
        let q: [f64; 3] =
            std::array::from_fn(|i| self.origin_ecef[i] + x_east_m * e[i] + y_north_m * n[i]);
        // (Qx + s·Ux)²/a² + (Qy + s·Uy)²/a² + (Qz + s·Uz)²/b² = 1, a quadratic in the height s.
        let a2 = self.ellipsoid.a_m * self.ellipsoid.a_m;
        let b2 = a2 * (1.0 - self.ellipsoid.e2());
        let qa = (u[0] * u[0] + u[1] * u[1]) / a2 + u[2] * u[2] / b2;
        let qb = 2.0 * ((q[0] * u[0] + q[1] * u[1]) / a2 + q[2] * u[2] / b2);
        let qc = (q[0] * q[0] + q[1] * q[1]) / a2 + q[2] * q[2] / b2 - 1.0;
        let disc = qb * qb - 4.0 * qa * qc;
        if disc.is_nan() || disc < 0.0 {
            return Err(GeoError::BeyondHorizon);
        }
        // The near root (small for points near the origin), in the form without cancellation.
        let s = -2.0 * qc / (qb + disc.sqrt());
        if !s.is_finite() {
            return Err(GeoError::BeyondHorizon);
        }
        Ok(std::array::from_fn(|i| q[i] + s * u[i]))
    }

    /// The point of the surface beneath a plane point (east, north; m).
    pub fn to_latlon(&self, x_east_m: f64, y_north_m: f64) -> Result<LatLon, GeoError> {
        let p = self.surface_ecef(x_east_m, y_north_m)?;
        let horizontal = p[0].hypot(p[1]);
        let lat = p[2].atan2((1.0 - self.ellipsoid.e2()) * horizontal);
        let lon = p[1].atan2(p[0]);
        Ok(LatLon {
            lat_deg: lat.to_degrees(),
            lon_deg: lon.to_degrees(),
        })
    }

    /// The plane (grid) heading of a true heading at `at` (deg, clockwise from north): the
    /// direction on the surface, carried onto the plane by the projection's differential.
    pub fn grid_heading_deg(&self, at: LatLon, true_heading_deg: f64) -> Result<f64, GeoError> {
        let (lat, lon) = check_latlon(at)?;
        let [e, n, _] = enu_basis(lat, lon);
        let (s, c) = true_heading_deg.to_radians().sin_cos();
        let d: [f64; 3] = std::array::from_fn(|i| s * e[i] + c * n[i]);
        let (de, dn) = (dot(d, self.basis[0]), dot(d, self.basis[1]));
        Ok(de.atan2(dn).to_degrees().rem_euclid(360.0))
    }

    /// The true heading at the surface point beneath (x, y) of a plane heading (deg): the
    /// inverse of [`GeoFrame::grid_heading_deg`].
    pub fn true_heading_deg(
        &self,
        x_east_m: f64,
        y_north_m: f64,
        grid_heading_deg: f64,
    ) -> Result<f64, GeoError> {
        let p = self.to_latlon(x_east_m, y_north_m)?;
        let (lat, lon) = (p.lat_deg.to_radians(), p.lon_deg.to_radians());
        let [e, n, up] = enu_basis(lat, lon);
        let (s, c) = grid_heading_deg.to_radians().sin_cos();
        let [e0, n0, u0] = self.basis;
        let v: [f64; 3] = std::array::from_fn(|i| s * e0[i] + c * n0[i]);
        // The inverse map moves along the origin's normal u0: the surface direction is
        // v + k·u0, tangent at p (normal `up`).
        let k = -dot(v, up) / dot(u0, up);
        let t: [f64; 3] = std::array::from_fn(|i| v[i] + k * u0[i]);
        Ok(dot(t, e).atan2(dot(t, n)).to_degrees().rem_euclid(360.0))
    }

    /// The scale error of the plane at a plane point: 1 − cos c, c the angle between the
    /// origin's normal and the point's (the radial shortening, see the module docs).
    pub fn scale_error(&self, x_east_m: f64, y_north_m: f64) -> Result<f64, GeoError> {
        let p = self.to_latlon(x_east_m, y_north_m)?;
        let [_, _, up] = enu_basis(p.lat_deg.to_radians(), p.lon_deg.to_radians());
        Ok(1.0 - dot(up, self.basis[2]).clamp(-1.0, 1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPHERE_R_M: f64 = 6_371_000.0;
    const SPHERE: Ellipsoid = Ellipsoid {
        a_m: SPHERE_R_M,
        f: 0.0,
    };

    fn ll(lat_deg: f64, lon_deg: f64) -> LatLon {
        LatLon { lat_deg, lon_deg }
    }

    #[test]
    fn on_a_sphere_the_plane_is_the_textbook_orthographic_projection() {
        // Orthographic projection of a sphere (Snyder, *Map Projections — A Working Manual*,
        // USGS 1987, eqs. 20-3, 20-4): x = R cos φ sin(λ − λ0),
        // y = R [cos φ0 sin φ − sin φ0 cos φ cos(λ − λ0)].
        let (lat0, lon0) = (35.0_f64, 139.0_f64);
        let g = GeoFrame::on(SPHERE, ll(lat0, lon0)).expect("frame");
        for (lat, lon) in [(35.3, 139.4), (34.6, 138.2), (35.0, 139.0), (36.1, 140.9)] {
            let (x, y) = g.to_plane(ll(lat, lon)).expect("plane");
            let (p, p0, dl) = (
                f64::to_radians(lat),
                lat0.to_radians(),
                (lon - lon0).to_radians(),
            );
            let xs = SPHERE_R_M * p.cos() * dl.sin();
            let ys = SPHERE_R_M * (p0.cos() * p.sin() - p0.sin() * p.cos() * dl.cos());
            assert!(
                (x - xs).abs() < 1e-6 && (y - ys).abs() < 1e-6,
                "{x} {xs} {y} {ys}"
            );
        }
    }

    #[test]
    fn near_the_origin_wgs84_distances_are_the_radii_of_curvature() {
        // A small step north is M·Δφ and east N·cos φ·Δλ, with the meridian radius
        // M = a(1 − e²)/(1 − e² sin²φ)^{3/2} and the prime-vertical radius
        // N = a/(1 − e² sin²φ)^{1/2} (TR8350.2 §4); second-order terms are ~1e-9 relative.
        let lat0 = 52.0_f64;
        let g = GeoFrame::new(ll(lat0, 4.0)).expect("frame");
        let e2 = WGS84_F * (2.0 - WGS84_F);
        let s2 = lat0.to_radians().sin().powi(2);
        let m = WGS84_A_M * (1.0 - e2) / (1.0 - e2 * s2).powf(1.5);
        let n = WGS84_A_M / (1.0 - e2 * s2).sqrt();
        let d = 1e-4_f64;
        let (_, y) = g.to_plane(ll(lat0 + d, 4.0)).expect("plane");
        assert!((y - m * d.to_radians()).abs() < 1e-5 * y, "{y}");
        let (x, _) = g.to_plane(ll(lat0, 4.0 + d)).expect("plane");
        let expect = n * lat0.to_radians().cos() * d.to_radians();
        assert!((x - expect).abs() < 1e-5 * x, "{x} {expect}");
    }

    #[test]
    fn a_round_trip_over_50_km_is_within_a_millimetre() {
        // Over a 50 km square around origins from the equator to 80°, both hemispheres and the
        // antimeridian: lat/lon → plane → lat/lon, and the distance between the two points on
        // the plane.
        for (lat0, lon0) in [
            (0.0, 0.0),
            (43.3, 5.4),
            (-33.9, 151.2),
            (80.0, 179.9),
            (-60.0, -179.95),
        ] {
            let g = GeoFrame::new(ll(lat0, lon0)).expect("frame");
            for i in -5..=5 {
                for j in -5..=5 {
                    let (x, y) = (5_000.0 * f64::from(i), 5_000.0 * f64::from(j));
                    let p = g.to_latlon(x, y).expect("latlon");
                    let (x2, y2) = g.to_plane(p).expect("plane");
                    assert!(
                        (x2 - x).hypot(y2 - y) < 1e-3,
                        "{lat0} {lon0} {x} {y}: {x2} {y2}"
                    );
                    let q = g.to_latlon(x2, y2).expect("latlon");
                    let (x3, y3) = g.to_plane(q).expect("plane");
                    assert!((x3 - x2).hypot(y3 - y2) < 1e-6);
                }
            }
        }
    }

    #[test]
    fn the_grid_heading_is_the_direction_of_a_short_step_on_the_plane() {
        // A second method: step 1 m along the true heading on the sphere (great circle,
        // spherical direct problem) and take the direction of the step on the plane.
        let g = GeoFrame::on(SPHERE, ll(60.0, 10.0)).expect("frame");
        let at = ll(60.5, 11.3);
        for heading in [0.0_f64, 37.0, 90.0, 181.0, 300.0] {
            let (p1, l1, h) = (
                at.lat_deg.to_radians(),
                at.lon_deg.to_radians(),
                heading.to_radians(),
            );
            let d = 1.0 / SPHERE_R_M;
            let p2 = (p1.sin() * d.cos() + p1.cos() * d.sin() * h.cos()).asin();
            let l2 = l1 + (h.sin() * d.sin() * p1.cos()).atan2(d.cos() - p1.sin() * p2.sin());
            let (xa, ya) = g.to_plane(at).expect("plane");
            let (xb, yb) = g
                .to_plane(ll(p2.to_degrees(), l2.to_degrees()))
                .expect("plane");
            let stepped = (xb - xa).atan2(yb - ya).to_degrees().rem_euclid(360.0);
            let grid = g.grid_heading_deg(at, heading).expect("grid");
            let diff = (grid - stepped + 540.0).rem_euclid(360.0) - 180.0;
            assert!(diff.abs() < 1e-4, "{heading}: {grid} vs {stepped}");
            // And back.
            let back = g.true_heading_deg(xa, ya, grid).expect("true");
            let diff = (back - heading + 540.0).rem_euclid(360.0) - 180.0;
            assert!(diff.abs() < 1e-6, "{heading}: {back}");
        }
        // The convergence is real here (not a test of the identity): east of the origin in the
        // northern hemisphere the meridians lean west, by about Δλ·sin φ = 1.3° · 0.87 ≈ 1.1°.
        let grid = g.grid_heading_deg(at, 0.0).expect("grid") - 360.0;
        assert!(grid > -1.3 && grid < -0.9, "{grid}");
    }

    #[test]
    fn the_scale_error_is_one_minus_cos_of_the_angular_distance() {
        // On the sphere a point at plane distance r is at angle c = asin(r/R).
        let g = GeoFrame::on(SPHERE, ll(20.0, -30.0)).expect("frame");
        for r in [1_000.0, 50_000.0, 90_000.0] {
            let c = (r / SPHERE_R_M).asin();
            let s = g.scale_error(r * 0.6, r * 0.8).expect("scale");
            assert!((s - (1.0 - c.cos())).abs() < 1e-12, "{r}: {s}");
        }
        let extent = max_extent_m();
        assert!((89_000.0..91_000.0).contains(&extent), "{extent}");
    }

    #[test]
    fn bad_coordinates_are_refused_not_wrapped() {
        assert!(GeoFrame::new(ll(91.0, 0.0)).is_err());
        assert!(GeoFrame::new(ll(0.0, f64::NAN)).is_err());
        let g = GeoFrame::new(ll(0.0, 0.0)).expect("frame");
        assert!(g.to_plane(ll(0.0, 181.0)).is_err());
        assert_eq!(g.to_latlon(7.0e6, 0.0), Err(GeoError::BeyondHorizon));
    }
}
