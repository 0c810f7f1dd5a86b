//! Linear course stability of the straight-running equilibrium, rudder and propeller included.
//!
//! The sway–yaw equations are linearised numerically (central differences of the full force
//! model) about u = u₀, v = r = δ = 0 at the self-propulsion rate. Writing M ẋ = D x + b δ with
//! x = (v, r), the ship is course-stable with the rudder amidships iff both eigenvalues of M⁻¹D
//! have negative real parts; the classical stability index is
//! C' = Y'_v (N'_r − m' x'_G) − N'_v (Y'_r − m' − m'_x) > 0 (non-dimensional, total derivatives).
//! The transfer function r/δ = K (1 + T₃ s) / ((1 + T₁ s)(1 + T₂ s)) gives Nomoto's first-order
//! time constant T = T₁ + T₂ − T₃ and gain K.
//!
//! The standard method's flow-straightening coefficient switches between γ_R⁻ and γ_R⁺ at
//! β_R = 0, so the linearised system is piecewise linear: one matrix for motions with β_R > 0 (a
//! starboard turn and its pull-out) and another for β_R < 0. A central difference across the
//! kink would average the two and describe neither; [`CourseStability`] holds both sides.

use serde::Serialize;

use crate::error::MmgError;
use crate::model::Ship;

/// Linear stability on both sides of the γ_R switch.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct CourseStability {
    /// Motions with β_R ≥ 0 (starboard turns), linearised with γ_R⁺.
    pub starboard: LinearStability,
    /// Motions with β_R < 0 (port turns), linearised with γ_R⁻.
    pub port: LinearStability,
}

impl CourseStability {
    /// The less stable side (smaller stability index).
    pub fn worst(&self) -> &LinearStability {
        if self.starboard.stability_index <= self.port.stability_index {
            &self.starboard
        } else {
            &self.port
        }
    }
}

/// Linear stability figures of a ship at its service speed, for one side of the γ_R switch.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct LinearStability {
    /// Total (hull + rudder) non-dimensional derivatives.
    pub y_v: f64,
    /// ∂Y'/∂r' (hull + rudder), without the −(m' + m'_x) centripetal term.
    pub y_r: f64,
    /// ∂N'/∂v'.
    pub n_v: f64,
    /// ∂N'/∂r'.
    pub n_r: f64,
    /// Stability index C' (> 0: stable).
    pub stability_index: f64,
    /// Stability index of the bare hull (rudder and propeller removed).
    pub hull_only_index: f64,
    /// Eigenvalues of the sway–yaw system (1/s); real parts when complex are equal.
    pub eigenvalues_per_s: [f64; 2],
    /// True if the eigenvalues are a complex pair (then `eigenvalues_per_s` holds re, im).
    pub complex: bool,
    /// T₁ (s), slowest time constant (the one that governs the decay of yaw after a turn).
    pub t1_s: f64,
    /// T₂ (s).
    pub t2_s: f64,
    /// T₃ (s), the zero of the rudder-to-yaw transfer function.
    pub t3_s: f64,
    /// Nomoto's first-order T = T₁ + T₂ − T₃ (s).
    pub nomoto_t_s: f64,
    /// Nomoto T' = T U / L.
    pub nomoto_t_nd: f64,
    /// Nomoto gain K (1/s).
    pub nomoto_k_per_s: f64,
    /// Nomoto K' = K L / U.
    pub nomoto_k_nd: f64,
}

impl Ship {
    /// Linear stability at `speed_mps` with the self-propulsion rate, on each side.
    pub fn linear_stability(&self, speed_mps: f64) -> Result<CourseStability, MmgError> {
        let side = |gamma: f64| -> Result<LinearStability, MmgError> {
            let mut v = self.vessel().clone();
            v.rudder.gamma_minus = gamma;
            v.rudder.gamma_plus = gamma;
            Ship::new(v)?.one_sided_stability(speed_mps)
        };
        Ok(CourseStability {
            starboard: side(self.vessel().rudder.gamma_plus)?,
            port: side(self.vessel().rudder.gamma_minus)?,
        })
    }

    fn one_sided_stability(&self, speed_mps: f64) -> Result<LinearStability, MmgError> {
        let n0 = self.self_propulsion_rps(speed_mps)?;
        let u = speed_mps;
        let l = self.lpp_m();
        let hv = 1e-6 * u;
        let hr = 1e-6 * u / l;
        let hd = 1e-6;
        let f = |v: f64, r: f64, d: f64| {
            let f = self.forces(u, v, r, d, n0);
            (f.y_n(), f.n_nm())
        };
        let fh = |v: f64, r: f64| {
            let f = self.forces(u, v, r, 0.0, n0);
            (f.y_hull_n, f.n_hull_nm)
        };
        let diff = |g: &dyn Fn(f64, f64, f64) -> (f64, f64), dv: f64, dr: f64, dd: f64, h: f64| {
            let (a1, b1) = g(dv, dr, dd);
            let (a0, b0) = g(-dv, -dr, -dd);
            ((a1 - a0) / (2.0 * h), (b1 - b0) / (2.0 * h))
        };
        let (yv, nv) = diff(&f, hv, 0.0, 0.0, hv);
        let (yr, nr) = diff(&f, 0.0, hr, 0.0, hr);
        let (yd, nd) = diff(&f, 0.0, 0.0, hd, hd);
        let fh3 = |v: f64, r: f64, _d: f64| fh(v, r);
        let (hyv, hnv) = diff(&fh3, hv, 0.0, 0.0, hv);
        let (hyr, hnr) = diff(&fh3, 0.0, hr, 0.0, hr);

        let v = self.vessel();
        let rho = v.particulars.water_density_kgpm3;
        let d = v.particulars.draft_m;
        let q = 0.5 * rho * l * d * u; // scales ∂Y/∂v
        let nd_ = |yv: f64, yr: f64, nv: f64, nr: f64| {
            (yv / q, yr / (q * l), nv / (q * l), nr / (q * l * l))
        };
        let (y_v, y_r, n_v, n_r) = nd_(yv, yr, nv, nr);
        let (h_y_v, h_y_r, h_n_v, h_n_r) = nd_(hyv, hyr, hnv, hnr);
        let m = self.mass_nd();
        let m_x = v.inertia.m_x;
        let x_g = v.particulars.lcg_m / l;
        let index = |yv: f64, yr: f64, nv: f64, nr: f64| yv * (nr - m * x_g) - nv * (yr - m - m_x);
        let stability_index = index(y_v, y_r, n_v, n_r);
        let hull_only_index = index(h_y_v, h_y_r, h_n_v, h_n_r);

        // Dimensional state matrices: M ẋ = D x + b δ, x = (v, r).
        let mass = self.mass_kg;
        let x_gm = v.particulars.lcg_m;
        let m11 = mass + self.added_mass_y_kg;
        let m12 = x_gm * mass;
        let m22 = self.inertia_zg_kgm2 + x_gm * x_gm * mass + self.added_inertia_z_kgm2;
        let d11 = yv;
        let d12 = yr - (mass + self.added_mass_x_kg) * u;
        let d21 = nv;
        let d22 = nr - x_gm * mass * u;
        let det_m = m11 * m22 - m12 * m12;
        let a11 = (m22 * d11 - m12 * d21) / det_m;
        let a12 = (m22 * d12 - m12 * d22) / det_m;
        let a21 = (-m12 * d11 + m11 * d21) / det_m;
        let a22 = (-m12 * d12 + m11 * d22) / det_m;
        let b1 = (m22 * yd - m12 * nd) / det_m;
        let b2 = (-m12 * yd + m11 * nd) / det_m;
        let tr = a11 + a22;
        let det = a11 * a22 - a12 * a21;
        let disc = tr * tr - 4.0 * det;
        let (eig, complex) = if disc >= 0.0 {
            let s = disc.sqrt();
            ([0.5 * (tr + s), 0.5 * (tr - s)], false)
        } else {
            ([0.5 * tr, 0.5 * (-disc).sqrt()], true)
        };
        // Denominator s² − tr s + det = det (1 + T₁ s)(1 + T₂ s): T₁T₂ = 1/det, T₁+T₂ = −tr/det.
        let (t1, t2) = if complex {
            (-1.0 / eig[0], -1.0 / eig[0])
        } else {
            (-1.0 / eig[1].max(eig[0]), -1.0 / eig[1].min(eig[0]))
        };
        // Numerator of r/δ: b₂ s + (a₂₁ b₁ − a₁₁ b₂) = (a₂₁ b₁ − a₁₁ b₂)(1 + T₃ s).
        let num0 = a21 * b1 - a11 * b2;
        let t3 = b2 / num0;
        let k = num0 / det;
        let t_sum = -tr / det;
        let nomoto_t = t_sum - t3;
        Ok(LinearStability {
            y_v,
            y_r,
            n_v,
            n_r,
            stability_index,
            hull_only_index,
            eigenvalues_per_s: eig,
            complex,
            t1_s: t1,
            t2_s: t2,
            t3_s: t3,
            nomoto_t_s: nomoto_t,
            nomoto_t_nd: nomoto_t * u / l,
            nomoto_k_per_s: k,
            nomoto_k_nd: k * l / u,
        })
    }
}
