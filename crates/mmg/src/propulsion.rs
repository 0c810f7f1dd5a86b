//! Propeller settings: the self-propulsion point and the speed governor.
//!
//! No propeller rate is hard-coded anywhere in the workspace: the default is always the
//! self-propulsion rate, the n_P at which X_H + X_P = 0 in straight running at the requested speed.
//! With the quadratic K_T of the vessel file the thrust is a quadratic in n_P, so the solver
//! takes its positive root in closed form and then checks the full force model's residual.
//!
//! Two propeller modes exist. [`PropellerMode::Constant`] is what the standard manoeuvres use
//! (IMO trials are run at a fixed engine setting). [`PropellerMode::Governor`] is the paper's
//! Assumption 3: the engine's speed control raises the rate when the load rises so that the ship
//! returns to the commanded speed; trajectory cells use it, because rule 1 demands the end speed
//! equal the start speed. The governor is a proportional law on the surge-speed error around the exact
//! self-propulsion feed-forward, designed from the linearised surge dynamics for a first-order
//! closed loop (no overshoot), within the rate limits of the engine.

use crate::error::MmgError;
use crate::model::Ship;

/// Relative surge-force residual below which a self-propulsion point is accepted (of the
/// resistance; the closed form is exact, this guards against a K_T with no positive root).
pub const SELF_PROPULSION_RESIDUAL_RATIO: f64 = 1e-9;

/// How the propeller rate is set during a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum PropellerMode {
    /// A fixed propeller rate (rps).
    Constant {
        /// Propeller rate in revolutions per second.
        rps: f64,
    },
    /// A speed governor holding a target surge speed.
    Governor(SpeedGovernor),
}

/// Proportional speed governor with exact feed-forward: n = clamp(n₀ + k_p (u₀ − u)).
///
/// n₀ is the self-propulsion rate at u₀, so straight running at u₀ is an exact equilibrium and
/// the steady-state error there is zero without an integrator. An integral term was rejected:
/// after the large speed loss of a turn it winds up and the speed overshoots u₀ (a critically
/// damped PI loop started from a speed deficit crosses zero at t = τ and overshoots by e⁻² of
/// the deficit), which breaks rule 1 of the trajectory cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedGovernor {
    /// Commanded surge speed u₀ (m/s).
    pub target_speed_mps: f64,
    /// Self-propulsion rate at u₀ (rps), the governor's feed-forward.
    pub base_rps: f64,
    /// Proportional gain (rps per m/s).
    pub k_p_rps_per_mps: f64,
    /// Lowest rate (rps).
    pub min_rps: f64,
    /// Highest rate (rps).
    pub max_rps: f64,
}

impl SpeedGovernor {
    /// Propeller rate for a surge speed.
    pub fn rate(&self, u_mps: f64) -> f64 {
        (self.base_rps + self.k_p_rps_per_mps * (self.target_speed_mps - u_mps))
            .clamp(self.min_rps, self.max_rps)
    }
}

impl Ship {
    /// Surge force in straight running (v = r = δ = 0) at speed `u` and rate `n`.
    fn straight_surge_force(&self, u: f64, n: f64) -> f64 {
        self.forces(u, 0.0, 0.0, 0.0, n).x_n()
    }

    /// The self-propulsion rate (rps) at `speed_mps`: X_H + X_P = 0 with v = r = δ = 0.
    pub fn self_propulsion_rps(&self, speed_mps: f64) -> Result<f64, MmgError> {
        let fail = |reason: String| MmgError::NoSelfPropulsion {
            vessel: self.vessel().name.clone(),
            speed_mps,
            reason,
        };
        if !(speed_mps.is_finite() && speed_mps > 0.0) {
            return Err(fail("the speed must be positive and finite".into()));
        }
        let v = self.vessel();
        let rho = v.particulars.water_density_kgpm3;
        let pr = &v.propeller;
        let dp = pr.diameter_m;
        let resistance = -self.straight_surge_force(speed_mps, 0.0);
        let u_p = speed_mps * (1.0 - pr.w_p0);
        // (1 − t_P) ρ D⁴ (k0 n² + k1 (u_P/D) n + k2 (u_P/D)²) = R
        let a = pr.k_t[0];
        let b = pr.k_t[1] * u_p / dp;
        let c = pr.k_t[2] * (u_p / dp).powi(2) - resistance / ((1.0 - pr.t_p) * rho * dp.powi(4));
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return Err(fail(
                "the thrust curve never balances the resistance".into(),
            ));
        }
        // Positive root, written to avoid cancellation.
        let q = -0.5 * (b - disc.sqrt());
        let n = if q > 0.0 { q / a } else { c / q };
        if !(n.is_finite() && n > 0.0) {
            return Err(fail(format!("the root n = {n} rps is not positive")));
        }
        let residual = self.straight_surge_force(speed_mps, n);
        if residual.abs() > SELF_PROPULSION_RESIDUAL_RATIO * resistance.abs().max(1e-12) {
            return Err(fail(format!(
                "the residual surge force {residual} N is not negligible"
            )));
        }
        Ok(n)
    }

    /// Partial derivatives of the straight-running surge force with respect to u and n at
    /// (u₀, n₀), by central differences.
    pub fn surge_derivatives(&self, u0: f64, n0: f64) -> (f64, f64) {
        let hu = 1e-6 * u0.max(1e-3);
        let hn = 1e-6 * n0.max(1e-3);
        let dx_du = (self.straight_surge_force(u0 + hu, n0)
            - self.straight_surge_force(u0 - hu, n0))
            / (2.0 * hu);
        let dx_dn = (self.straight_surge_force(u0, n0 + hn)
            - self.straight_surge_force(u0, n0 - hn))
            / (2.0 * hn);
        (dx_du, dx_dn)
    }

    /// The speed governor for `speed_mps`, designed so that the linearised closed loop
    /// (m + m_x) δu̇ = (∂X/∂u − k_p ∂X/∂n) δu has the time constant τ of the vessel's
    /// `engine.governor_time_constant_s` (first order: no overshoot).
    pub fn speed_governor(&self, speed_mps: f64) -> Result<SpeedGovernor, MmgError> {
        let n0 = self.self_propulsion_rps(speed_mps)?;
        let (dx_du, dx_dn) = self.surge_derivatives(speed_mps, n0);
        let e = &self.vessel().engine;
        let m_total = self.mass_kg + self.added_mass_x_kg;
        // Closed-loop pole: −(k_p ∂X/∂n − ∂X/∂u)/M = −1/τ.
        let k_p = ((m_total / e.governor_time_constant_s + dx_du) / dx_dn).max(0.0);
        Ok(SpeedGovernor {
            target_speed_mps: speed_mps,
            base_rps: n0,
            k_p_rps_per_mps: k_p,
            min_rps: e.min_rps_ratio * n0,
            max_rps: e.max_rps_ratio * n0,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::{Ship, Vessel};

    #[test]
    fn self_propulsion_residual_is_negligible_for_every_bundled_vessel() {
        for name in Vessel::bundled_names() {
            let ship = Ship::new(Vessel::bundled(name).expect("bundled")).expect("valid");
            let u0 = ship.vessel().service_speed_mps;
            let n = ship.self_propulsion_rps(u0).expect("self-propulsion");
            let f = ship.forces(u0, 0.0, 0.0, 0.0, n);
            let resistance = -f.x_hull_n;
            assert!(
                f.x_n().abs() < 1e-9 * resistance,
                "{name}: residual {} N of {} N",
                f.x_n(),
                resistance
            );
        }
    }

    #[test]
    fn kvlcc2_l7_self_propulsion_point_is_near_the_published_11_8_rps() {
        // The reference page: ≈ 11.8 rps for the L7 data at 1.179 m/s (not 17.95 rps).
        let ship = Ship::new(Vessel::bundled("kvlcc2-l7").expect("bundled")).expect("valid");
        let n = ship.self_propulsion_rps(1.179).expect("self-propulsion");
        assert!((n - 11.8).abs() < 0.2, "n = {n}");
    }

    #[test]
    fn bad_speed_is_refused() {
        let ship = Ship::new(Vessel::bundled("kvlcc2-l7").expect("bundled")).expect("valid");
        assert!(ship.self_propulsion_rps(f64::NAN).is_err());
        assert!(ship.self_propulsion_rps(-1.0).is_err());
    }
}
