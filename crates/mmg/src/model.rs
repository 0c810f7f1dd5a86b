//! The MMG standard method's forces and equations of motion.
//!
//! Everything here is in the body frame (x forward, y starboard, r positive to starboard) at
//! midship, exactly as in Yasukawa & Yoshimura (2015). [`Ship`] holds a validated [`Vessel`] and
//! the dimensional constants derived from it once, so the force evaluation on the hot path does
//! no repeated set-up.

use crate::error::MmgError;
use crate::fast::Memo;
use crate::vessel::{Vessel, WakeModel};

/// Below this speed (m/s) the non-dimensional hull forces are undefined; the model treats the
/// ship as at rest (a planning library never simulates a ship that has stopped).
pub const MIN_SPEED_MPS: f64 = 1e-6;

/// Forces (N) and yaw moment (N·m) on the ship, by component, in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct Forces {
    /// Hull surge force X_H.
    pub x_hull_n: f64,
    /// Hull sway force Y_H.
    pub y_hull_n: f64,
    /// Hull yaw moment N_H.
    pub n_hull_nm: f64,
    /// Propeller thrust contribution X_P.
    pub x_propeller_n: f64,
    /// Rudder surge force X_R.
    pub x_rudder_n: f64,
    /// Rudder sway force Y_R.
    pub y_rudder_n: f64,
    /// Rudder yaw moment N_R.
    pub n_rudder_nm: f64,
}

impl Forces {
    /// Total surge force.
    pub fn x_n(&self) -> f64 {
        self.x_hull_n + self.x_propeller_n + self.x_rudder_n
    }
    /// Total sway force.
    pub fn y_n(&self) -> f64 {
        self.y_hull_n + self.y_rudder_n
    }
    /// Total yaw moment.
    pub fn n_nm(&self) -> f64 {
        self.n_hull_nm + self.n_rudder_nm
    }
}

/// Body-frame accelerations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accelerations {
    /// du/dt (m/s²).
    pub u_dot: f64,
    /// dv/dt (m/s²).
    pub v_dot: f64,
    /// dr/dt (rad/s²).
    pub r_dot: f64,
}

/// A validated vessel with its derived dimensional constants.
#[derive(Debug, Clone)]
pub struct Ship {
    vessel: Vessel,
    /// Mass m (kg).
    pub mass_kg: f64,
    /// Surge added mass m_x (kg).
    pub added_mass_x_kg: f64,
    /// Sway added mass m_y (kg).
    pub added_mass_y_kg: f64,
    /// Yaw moment of inertia about the centre of gravity I_zG (kg·m²).
    pub inertia_zg_kgm2: f64,
    /// Added yaw moment of inertia J_z (kg·m²).
    pub added_inertia_z_kgm2: f64,
    half_rho_ld: f64,
    half_rho_l2d: f64,
    // The 2×2 sway–yaw mass matrix, inverted once.
    inv_m11: f64,
    inv_m12: f64,
    inv_m21: f64,
    inv_m22: f64,
    k: Coefficients,
}

/// The wake model with its constants folded, as (1 − w_P) = A − B eᵃ: the standard model
/// (1 − w_P0)(1 + (1 − e^(−C1|β_P|))(C2 − 1)) has A = (1 − w_P0) C2 and B = (1 − w_P0)(C2 − 1)
/// (one pair for each sign of β_P), the exponential one 1 − w_P0 e^(−k β_P²) has A = 1 and
/// B = w_P0. Written so, the axial inflow u_P = u A − (u B) eᵃ waits on the exponential for one
/// multiplication and one subtraction.
#[derive(Debug, Clone, Copy)]
enum Wake {
    Standard {
        c1: f64,
        /// (A, B) for β_P > 0 (C2 = `c2_plus`) and otherwise (`c2_minus`).
        plus: (f64, f64),
        minus: (f64, f64),
    },
    Exponential {
        k: f64,
        w_p0: f64,
    },
}

/// Every product of vessel constants the force model needs, formed once in [`Ship::new`] so that
/// one force evaluation does only the state-dependent arithmetic (the profile of the hot loop
/// is in docs/performance.md).
#[derive(Debug, Clone, Copy)]
struct Coefficients {
    lpp_m: f64,
    wake: Wake,
    /// x'_P.
    x_p: f64,
    /// K_T n² = k0 n² + (k1/D) n u_P + (k2/D²) u_P²: the thrust written without J, so the
    /// evaluation needs no division.
    k_t0: f64,
    k_t1_over_d: f64,
    k_t2_over_d2: f64,
    /// (1 − t_P) ρ D⁴: X_P = this × K_T n².
    thrust: f64,
    /// The slipstream's radicand S = u_P² + (8D²/π) K_T n² (for K_T > 0) as the quadratic
    /// `slip_uu` u_P² + `slip_un` n u_P + `slip_nn` n², so that it waits on u_P for one
    /// multiplication and one addition after u_P² instead of the whole K_T.
    slip_uu: f64,
    slip_un: f64,
    slip_nn: f64,
    /// u_R² = ε² (η (u_P + κ(√S − u_P))² + (1 − η) u_P²), the square expanded with (√S)² = S:
    /// `u_r_uu` u_P² + `u_r_ss` S + `u_r_us` u_P √S with u_r_uu = ε²(η(1 − κ)² + 1 − η),
    /// u_r_ss = ε²ηκ² and u_r_us = 2ε²ηκ(1 − κ) (η = min(D/H_R, 1)). Every term is ≥ 0
    /// (0 ≤ κ ≤ 1, u_P ≥ 0), so nothing cancels; the square root √S is one multiplication and
    /// one addition from u_R² instead of five operations.
    u_r_uu: f64,
    u_r_ss: f64,
    u_r_us: f64,
    l_r: f64,
    gamma_minus: f64,
    gamma_plus: f64,
    /// ½ ρ A_R f_α: F_N = this × U_R² sin α_R.
    normal: f64,
    /// −(1 − t_R), −(1 + a_H) and −(x_R + a_H x_H) L: the rudder's surge, sway and yaw factors.
    x_rudder: f64,
    y_rudder: f64,
    n_rudder_m: f64,
    /// x_G m, m + m_x, m + m_y and 1/(m + m_x) for the equations of motion.
    xg_mass: f64,
    mass_plus_mx: f64,
    mass_plus_my: f64,
    inv_mass_plus_mx: f64,
    /// The rudder's share of each acceleration per unit of U_R (u_R sin δ − v_R cos δ): u̇ gets
    /// `acc_x` sin δ, v̇ `acc_v` cos δ and ṙ `acc_r` cos δ times it, where `acc_x` is ½ρA f_α ×
    /// −(1 − t_R)/(m + m_x) and `acc_v`, `acc_r` are ½ρA f_α times the inverse sway–yaw mass
    /// matrix applied to the sway and yaw factors (−(1 + a_H), −(x_R + a_H x_H) L).
    acc_x: f64,
    acc_v: f64,
    acc_r: f64,
}

/// One force evaluation before the rudder normal force is formed: the hull forces, the
/// propeller thrust, and the rudder inflow (u_R, v_R and U_R) from which the normal force is
/// ½ρA f_α U_R (u_R sin δ − v_R cos δ).
#[derive(Debug, Clone, Copy, Default)]
struct Parts {
    x_h: f64,
    y_h: f64,
    n_h: f64,
    x_p: f64,
    u_r: f64,
    v_r: f64,
    big_u_r: f64,
}

impl Ship {
    /// Builds the model of a vessel; the vessel is validated again (a `Vessel` may have been
    /// built in code).
    pub fn new(vessel: Vessel) -> Result<Ship, MmgError> {
        vessel.validate(&format!("vessel `{}`", vessel.name))?;
        let p = &vessel.particulars;
        let rho = p.water_density_kgpm3;
        let l = p.lpp_m;
        let d = p.draft_m;
        let mass = rho * p.displacement_m3;
        let half_rho_l2d = 0.5 * rho * l * l * d;
        let m_x = vessel.inertia.m_x * half_rho_l2d;
        let m_y = vessel.inertia.m_y * half_rho_l2d;
        let j_z = vessel.inertia.j_z * 0.5 * rho * l.powi(4) * d;
        let k_zz = vessel.inertia.k_zz_over_lpp * l;
        let i_zg = mass * k_zz * k_zz;
        let x_g = p.lcg_m;
        let m11 = mass + m_y;
        let m12 = x_g * mass;
        let m21 = x_g * mass;
        let m22 = i_zg + x_g * x_g * mass + j_z;
        let det = m11 * m22 - m12 * m21;
        let pr = &vessel.propeller;
        let rd = &vessel.rudder;
        let dp = pr.diameter_m;
        let wake = match pr.wake_model {
            WakeModel::Standard {
                c1,
                c2_plus,
                c2_minus,
            } => {
                let w = 1.0 - pr.w_p0;
                Wake::Standard {
                    c1,
                    plus: (w * c2_plus, w * (c2_plus - 1.0)),
                    minus: (w * c2_minus, w * (c2_minus - 1.0)),
                }
            }
            WakeModel::Exponential { k } => Wake::Exponential { k, w_p0: pr.w_p0 },
        };
        let eta = (dp / rd.height_m).min(1.0);
        let kappa = rd.kappa;
        let epsilon2 = rd.epsilon * rd.epsilon;
        let slip = 8.0 * dp * dp / std::f64::consts::PI;
        let (inv_m11, inv_m12, inv_m21, inv_m22) = (m22 / det, -m12 / det, -m21 / det, m11 / det);
        let normal = 0.5 * rho * rd.area_m2 * rd.f_alpha;
        let x_rudder = -(1.0 - rd.t_r);
        let y_rudder = -(1.0 + rd.a_h);
        let n_rudder_m = -(rd.x_r * l + rd.a_h * rd.x_h * l);
        let inv_mass_plus_mx = 1.0 / (mass + m_x);
        let k = Coefficients {
            lpp_m: l,
            wake,
            x_p: pr.x_p,
            k_t0: pr.k_t[0],
            k_t1_over_d: pr.k_t[1] / dp,
            k_t2_over_d2: pr.k_t[2] / (dp * dp),
            thrust: (1.0 - pr.t_p) * rho * dp.powi(4),
            slip_uu: 1.0 + slip * (pr.k_t[2] / (dp * dp)),
            slip_un: slip * (pr.k_t[1] / dp),
            slip_nn: slip * pr.k_t[0],
            u_r_uu: epsilon2 * (eta * (1.0 - kappa) * (1.0 - kappa) + (1.0 - eta)),
            u_r_ss: epsilon2 * eta * kappa * kappa,
            u_r_us: 2.0 * epsilon2 * eta * kappa * (1.0 - kappa),
            l_r: rd.l_r,
            gamma_minus: rd.gamma_minus,
            gamma_plus: rd.gamma_plus,
            normal,
            x_rudder,
            y_rudder,
            n_rudder_m,
            xg_mass: x_g * mass,
            mass_plus_mx: mass + m_x,
            mass_plus_my: mass + m_y,
            inv_mass_plus_mx,
            acc_x: normal * x_rudder * inv_mass_plus_mx,
            acc_v: normal * (inv_m11 * y_rudder + inv_m12 * n_rudder_m),
            acc_r: normal * (inv_m21 * y_rudder + inv_m22 * n_rudder_m),
        };
        Ok(Ship {
            k,
            mass_kg: mass,
            added_mass_x_kg: m_x,
            added_mass_y_kg: m_y,
            inertia_zg_kgm2: i_zg,
            added_inertia_z_kgm2: j_z,
            half_rho_ld: 0.5 * rho * l * d,
            half_rho_l2d,
            inv_m11,
            inv_m12,
            inv_m21,
            inv_m22,
            vessel,
        })
    }

    /// The vessel description.
    pub fn vessel(&self) -> &Vessel {
        &self.vessel
    }

    /// Length between perpendiculars (m).
    pub fn lpp_m(&self) -> f64 {
        self.vessel.particulars.lpp_m
    }

    /// Non-dimensional mass m' = m / (½ρL²d).
    pub fn mass_nd(&self) -> f64 {
        self.mass_kg / self.half_rho_l2d
    }

    /// Axial inflow to the propeller u_P = u (1 − w_P) at surge speed `u` and propeller drift
    /// angle β_P, as u A − (u B) eᵃ ([`Wake`]). The exponential is formed from the step's first
    /// evaluation in `memo` when there is one (eᵃ = eᵃ¹ · e^(a − a₁), the second factor by its
    /// series), and recorded there when there is none.
    #[inline(always)]
    fn inflow(&self, u: f64, beta_p: f64, memo: &mut Memo) -> f64 {
        let ((a, b), exponent) = match self.k.wake {
            Wake::Standard { c1, plus, minus } => {
                let ab = if beta_p > 0.0 { plus } else { minus };
                (ab, -c1 * beta_p.abs())
            }
            Wake::Exponential { k, w_p0 } => ((1.0, w_p0), -k * beta_p * beta_p),
        };
        u * a - memo.exp_times(exponent, u * b)
    }

    /// Propeller thrust coefficient K_T at advance ratio J (the quadratic of the vessel file).
    pub fn k_t(&self, j: f64) -> f64 {
        let k = &self.vessel.propeller.k_t;
        k[0] + k[1] * j + k[2] * j * j
    }

    /// All force components at body velocities (`u`, `v` at midship, `r`), rudder angle
    /// `delta_rad` (positive = starboard helm) and propeller rate `n_rps`.
    pub fn forces(&self, u: f64, v: f64, r: f64, delta_rad: f64, n_rps: f64) -> Forces {
        let (sin_delta, cos_delta) = delta_rad.sin_cos();
        self.forces_at(u, v, r, (sin_delta, cos_delta), n_rps, &mut Memo::default())
    }

    /// [`Self::forces`] with the rudder angle given by its sine and cosine (the integrator
    /// evaluates four stages at no more than three rudder angles, and a held rudder at one).
    #[inline(always)]
    pub(crate) fn forces_at(
        &self,
        u: f64,
        v: f64,
        r: f64,
        (sin_delta, cos_delta): (f64, f64),
        n_rps: f64,
        memo: &mut Memo,
    ) -> Forces {
        let p = self.parts(u, v, r, n_rps, memo);
        let k = &self.k;
        let f_n = k.normal * p.big_u_r * (p.u_r * sin_delta - p.v_r * cos_delta);
        Forces {
            x_hull_n: p.x_h,
            y_hull_n: p.y_h,
            n_hull_nm: p.n_h,
            x_propeller_n: p.x_p,
            x_rudder_n: k.x_rudder * f_n * sin_delta,
            y_rudder_n: k.y_rudder * f_n * cos_delta,
            n_rudder_nm: k.n_rudder_m * f_n * cos_delta,
        }
    }

    /// The force evaluation up to the rudder normal force ([`Parts`]).
    ///
    /// Written for the hot loop, where one evaluation waits on the one before it, so what
    /// counts is the longest chain of dependent operations: the drift angle's arctangent,
    /// the wake's exponential, the slipstream's square root and the rudder inflow's, in that
    /// order. The arctangent and the exponential are the library's at a step's first
    /// evaluation and [`Memo`]'s difference formulas (one division, two short series) at the
    /// others; between them the formulas are arranged so that each waits on the one before for
    /// as few operations as possible ([`Wake`], and the slipstream coefficients of
    /// [`Coefficients`]). The rudder's angle of attack α_R = δ − atan2(v_R, u_R) enters only as
    /// U_R² sin α_R = U_R (u_R sin δ − v_R cos δ), and the thrust as K_T n² (no advance ratio).
    #[inline(always)]
    fn parts(&self, u: f64, v: f64, r: f64, n_rps: f64, memo: &mut Memo) -> Parts {
        let k = &self.k;
        let h = &self.vessel.hull;
        let l = k.lpp_m;
        let speed2 = u * u + v * v;
        let speed = speed2.sqrt();
        if speed < MIN_SPEED_MPS {
            return Parts::default();
        }
        // 1/U as U/U², so that the division runs beside the square root instead of after it.
        let inv_speed = speed * (1.0 / speed2);
        let vp = v * inv_speed;
        let rp = r * l * inv_speed;
        // β = atan2(−v, u); ahead (u > 0, always so in a simulation that has not diverged) it is
        // atan(−v/u), which the library evaluates faster than the four-quadrant function.
        let beta = if u > 0.0 {
            memo.atan_ratio(-v, u)
        } else {
            (-v).atan2(u)
        };
        let q_ld = self.half_rho_ld * speed2;
        let q_l2d = self.half_rho_l2d * speed2;

        // Hull.
        let (v2, r2) = (vp * vp, rp * rp);
        let x_h =
            q_ld * (-h.r0 + h.x_vv * v2 + h.x_vr * vp * rp + h.x_rr * r2 + h.x_vvvv * v2 * v2);
        let y_h = q_ld
            * (h.y_v * vp
                + h.y_r * rp
                + h.y_vvv * v2 * vp
                + h.y_vvr * v2 * rp
                + h.y_vrr * vp * r2
                + h.y_rrr * r2 * rp);
        let n_h = q_l2d
            * (h.n_v * vp
                + h.n_r * rp
                + h.n_vvv * v2 * vp
                + h.n_vvr * v2 * rp
                + h.n_vrr * vp * r2
                + h.n_rrr * r2 * rp);

        // Propeller: K_T n² = k0 n² + k1 n u_P/D + k2 (u_P/D)².
        let beta_p = beta - k.x_p * rp;
        let u_p = self.inflow(u, beta_p, memo);
        let u_p2 = u_p * u_p;
        let k_t_n2 = if n_rps > 0.0 {
            (k.k_t0 * n_rps + k.k_t1_over_d * u_p) * n_rps + k.k_t2_over_d2 * u_p2
        } else {
            0.0
        };
        let x_p = k.thrust * k_t_n2;

        // Rudder. u_R written without dividing by J so that it stays finite as J → 0:
        // u_P·√(1 + 8K_T/(πJ²)) = √S with S = u_P² + 8 K_T n² D²/π (K_T > 0; u_P² otherwise),
        // and u_R² expanded in u_P and √S ([`Coefficients`]).
        let radicand = if k_t_n2 > 0.0 {
            k.slip_uu * u_p2 + (k.slip_un * n_rps * u_p + k.slip_nn * n_rps * n_rps)
        } else {
            u_p2
        };
        let slip = radicand.sqrt();
        let beta_r = beta - k.l_r * rp;
        let gamma = if beta_r < 0.0 {
            k.gamma_minus
        } else {
            k.gamma_plus
        };
        let v_r = speed * gamma * beta_r;
        // u_R² and U_R² = u_R² + v_R² side by side, each one addition after √S, so that u_R and
        // U_R are two independent square roots.
        let u_r_rest = k.u_r_uu * u_p2 + k.u_r_ss * radicand;
        let u_r_slip = (k.u_r_us * u_p) * slip;
        let u_r = (u_r_rest + u_r_slip).sqrt();
        let big_u_r = ((u_r_rest + v_r * v_r) + u_r_slip).sqrt();
        Parts {
            x_h,
            y_h,
            n_h,
            x_p,
            u_r,
            v_r,
            big_u_r,
        }
    }

    /// Solves the MMG equations of motion for the accelerations.
    ///
    /// (m + m_x) u̇ − (m + m_y) v r − x_G m r² = X;
    /// (m + m_y) v̇ + x_G m ṙ = Y − (m + m_x) u r;
    /// x_G m v̇ + (I_zG + x_G² m + J_z) ṙ = N − x_G m u r.
    pub fn accelerations(
        &self,
        u: f64,
        v: f64,
        r: f64,
        delta_rad: f64,
        n_rps: f64,
    ) -> Accelerations {
        let (sin_delta, cos_delta) = delta_rad.sin_cos();
        self.accelerations_at(u, v, r, (sin_delta, cos_delta), n_rps, &mut Memo::default())
    }

    /// [`Self::accelerations`] with the rudder angle given by its sine and cosine.
    #[inline(always)]
    pub(crate) fn accelerations_at(
        &self,
        u: f64,
        v: f64,
        r: f64,
        rudder_sin_cos: (f64, f64),
        n_rps: f64,
        memo: &mut Memo,
    ) -> Accelerations {
        let p = self.parts(u, v, r, n_rps, memo);
        let k = &self.k;
        let (sin_delta, cos_delta) = rudder_sin_cos;
        let (ss, sc, cc) = (
            sin_delta * sin_delta,
            sin_delta * cos_delta,
            cos_delta * cos_delta,
        );
        // The rudder's terms last, U_R (u_R sin δ − v_R cos δ) times each factor split into its
        // u_R and v_R parts: the rest of each right-hand side, and u_R and v_R times their
        // factors, are ready when U_R is.
        let rudder = |rhs: f64, u_r_factor: f64, v_r_factor: f64| {
            (rhs - p.big_u_r * (p.v_r * v_r_factor)) + p.big_u_r * (p.u_r * u_r_factor)
        };
        let rhs_x = p.x_h + p.x_p + k.mass_plus_my * v * r + k.xg_mass * r * r;
        let rhs_y = p.y_h - k.mass_plus_mx * u * r;
        let rhs_n = p.n_h - k.xg_mass * u * r;
        Accelerations {
            u_dot: rudder(rhs_x * k.inv_mass_plus_mx, k.acc_x * ss, k.acc_x * sc),
            v_dot: rudder(
                self.inv_m11 * rhs_y + self.inv_m12 * rhs_n,
                k.acc_v * sc,
                k.acc_v * cc,
            ),
            r_dot: rudder(
                self.inv_m21 * rhs_y + self.inv_m22 * rhs_n,
                k.acc_r * sc,
                k.acc_r * cc,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ship() -> Ship {
        Ship::new(Vessel::bundled("kvlcc2-l7").expect("bundled")).expect("valid")
    }

    /// Propeller and rudder forces of `ship` at one state, by the formulas as Yasukawa &
    /// Yoshimura (2015) write them (advance ratio J, K_T(J), u_R through √(1 + 8K_T/(πJ²)),
    /// α_R = δ − atan2(v_R, u_R)): the reference for the rewritten hot-loop formulas.
    fn textbook(ship: &Ship, u: f64, v: f64, r: f64, delta: f64, n: f64) -> [f64; 4] {
        let vs = ship.vessel();
        let (pr, rd) = (&vs.propeller, &vs.rudder);
        let (rho, l, dp) = (
            vs.particulars.water_density_kgpm3,
            vs.particulars.lpp_m,
            pr.diameter_m,
        );
        let speed = (u * u + v * v).sqrt();
        let rp = r * l / speed;
        let beta = (-v).atan2(u);
        let beta_p = beta - pr.x_p * rp;
        let one_minus_w = match pr.wake_model {
            WakeModel::Standard {
                c1,
                c2_plus,
                c2_minus,
            } => {
                let c2 = if beta_p > 0.0 { c2_plus } else { c2_minus };
                (1.0 - pr.w_p0) * (1.0 + (1.0 - (-c1 * beta_p.abs()).exp()) * (c2 - 1.0))
            }
            WakeModel::Exponential { k } => 1.0 - pr.w_p0 * (-k * beta_p * beta_p).exp(),
        };
        let u_p = u * one_minus_w;
        let j = u_p / (n * dp);
        let k_t = pr.k_t[0] + pr.k_t[1] * j + pr.k_t[2] * j * j;
        let x_p = (1.0 - pr.t_p) * rho * n * n * dp.powi(4) * k_t;
        let eta = (dp / rd.height_m).min(1.0);
        let slip = 1.0
            + rd.kappa * ((1.0 + 8.0 * k_t.max(0.0) / (std::f64::consts::PI * j * j)).sqrt() - 1.0);
        let u_r = rd.epsilon * u_p * (eta * slip * slip + (1.0 - eta)).sqrt();
        let beta_r = beta - rd.l_r * rp;
        let gamma = if beta_r < 0.0 {
            rd.gamma_minus
        } else {
            rd.gamma_plus
        };
        let v_r = speed * gamma * beta_r;
        let alpha = delta - v_r.atan2(u_r);
        let f_n = 0.5 * rho * rd.area_m2 * (u_r * u_r + v_r * v_r) * rd.f_alpha * alpha.sin();
        [
            x_p,
            -(1.0 - rd.t_r) * f_n * delta.sin(),
            -(1.0 + rd.a_h) * f_n * delta.cos(),
            -(rd.x_r + rd.a_h * rd.x_h) * l * f_n * delta.cos(),
        ]
    }

    /// The rewritten forces and accelerations against [`textbook`] and against the equations
    /// of motion solved from the forces, over drift, yaw, rudder and propeller rate, for every
    /// bundled vessel and one with the exponential wake model.
    #[test]
    fn hot_loop_formulas_match_the_textbook() {
        let mut ships: Vec<Ship> = Vessel::bundled_names()
            .into_iter()
            .map(|name| Ship::new(Vessel::bundled(name).expect("bundled")).expect("valid"))
            .collect();
        let mut exponential = Vessel::bundled("kvlcc2-l7").expect("bundled");
        exponential.propeller.wake_model = WakeModel::Exponential { k: 4.0 };
        ships.push(Ship::new(exponential).expect("valid"));
        let mut worst = 0.0f64;
        for ship in &ships {
            let u0 = ship.vessel().service_speed_mps;
            let n0 = ship.self_propulsion_rps(u0).expect("self-propulsion");
            let l = ship.lpp_m();
            let x_g = ship.vessel().particulars.lcg_m;
            let m = ship.mass_kg;
            for u in [0.5 * u0, u0, 1.2 * u0] {
                for v in [-0.3 * u, -0.05 * u, 0.0, 0.1 * u, 0.25 * u] {
                    let speed = (u * u + v * v).sqrt();
                    for r in [-0.5 * speed / l, 0.0, 0.3 * speed / l] {
                        for delta_deg in [-35.0f64, -5.0, 0.0, 10.0, 35.0] {
                            for n in [0.8 * n0, n0, 1.3 * n0] {
                                let delta = delta_deg.to_radians();
                                let f = ship.forces(u, v, r, delta, n);
                                let want = textbook(ship, u, v, r, delta, n);
                                let got =
                                    [f.x_propeller_n, f.x_rudder_n, f.y_rudder_n, f.n_rudder_nm];
                                // Rudder terms relative to the largest normal force at this
                                // inflow, thrust relative to itself.
                                let vs = ship.vessel();
                                let scale_f = 0.5
                                    * vs.particulars.water_density_kgpm3
                                    * vs.rudder.area_m2
                                    * vs.rudder.f_alpha
                                    * (u * u + v * v).max(1e-12)
                                    * 10.0;
                                let scale_t = (1.0 - vs.propeller.t_p)
                                    * vs.particulars.water_density_kgpm3
                                    * n
                                    * n
                                    * vs.propeller.diameter_m.powi(4)
                                    * vs.propeller.k_t[0].abs();
                                let scales = [scale_t, scale_f, scale_f, scale_f * l];
                                for i in 0..4 {
                                    worst = worst.max((got[i] - want[i]).abs() / scales[i]);
                                }
                                // Accelerations against the equations of motion from the forces.
                                let a = ship.accelerations(u, v, r, delta, n);
                                let u_dot = (f.x_n()
                                    + (m + ship.added_mass_y_kg) * v * r
                                    + x_g * m * r * r)
                                    / (m + ship.added_mass_x_kg);
                                let (m11, m12) = (m + ship.added_mass_y_kg, x_g * m);
                                let m22 = ship.inertia_zg_kgm2
                                    + x_g * x_g * m
                                    + ship.added_inertia_z_kgm2;
                                let b1 = f.y_n() - (m + ship.added_mass_x_kg) * u * r;
                                let b2 = f.n_nm() - x_g * m * u * r;
                                let det = m11 * m22 - m12 * m12;
                                let v_dot = (m22 * b1 - m12 * b2) / det;
                                let r_dot = (m11 * b2 - m12 * b1) / det;
                                let acc_scale = (f.x_hull_n.abs() + f.x_propeller_n.abs()) / m;
                                worst = worst.max((a.u_dot - u_dot).abs() / acc_scale);
                                worst = worst.max((a.v_dot - v_dot).abs() / acc_scale);
                                worst = worst.max((a.r_dot - r_dot).abs() * l / acc_scale);
                            }
                        }
                    }
                }
            }
        }
        assert!(worst < 1e-12, "worst relative difference {worst:e}");
    }

    #[test]
    fn straight_run_has_no_side_force() {
        let s = ship();
        let f = s.forces(1.179, 0.0, 0.0, 0.0, 11.0);
        assert_eq!(f.y_n(), 0.0);
        assert_eq!(f.n_nm(), 0.0);
        // Resistance is exactly −R'_0 ½ρLdU² with no drift or yaw.
        let expected = -0.022 * 0.5 * 1025.0 * 7.0 * 0.46 * 1.179 * 1.179;
        assert!((f.x_hull_n - expected).abs() < 1e-12 * expected.abs());
    }

    #[test]
    fn starboard_helm_pushes_stern_to_port_and_bow_to_starboard() {
        let s = ship();
        let f = s.forces(1.179, 0.0, 0.0, 10f64.to_radians(), 11.8);
        assert!(f.y_rudder_n < 0.0, "rudder side force to port");
        assert!(f.n_rudder_nm > 0.0, "yaw moment to starboard");
        assert!(f.x_rudder_n < 0.0, "rudder drag");
    }

    #[test]
    fn rudder_force_matches_hand_calculation_in_straight_run() {
        // δ = 10°, v = r = 0: β = 0, so w_P = w_P0 and v_R = 0 and α_R = δ.
        let s = ship();
        let (u, n, d) = (1.179, 11.8, 10f64.to_radians());
        let dp = 0.216;
        let up = u * (1.0 - 0.40);
        let j = up / (n * dp);
        let kt = 0.2931 - 0.2753 * j - 0.1385 * j * j;
        let eta = dp / 0.345;
        let pi = std::f64::consts::PI;
        let term = 1.0 + 0.5 * ((1.0 + 8.0 * kt / (pi * j * j)).sqrt() - 1.0);
        let ur = 1.09 * up * (eta * term * term + (1.0 - eta)).sqrt();
        let fnorm = 0.5 * 1025.0 * 0.0539 * ur * ur * 2.747 * d.sin();
        let f = s.forces(u, 0.0, 0.0, d, n);
        let y_expected = -(1.0 + 0.312) * fnorm * d.cos();
        assert!((f.y_rudder_n - y_expected).abs() < 1e-9 * y_expected.abs());
        let n_expected = -(-0.5 * 7.0 + 0.312 * (-0.464) * 7.0) * fnorm * d.cos();
        assert!((f.n_rudder_nm - n_expected).abs() < 1e-9 * n_expected.abs());
    }
}
