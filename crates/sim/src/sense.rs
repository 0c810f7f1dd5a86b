//! What the own ship knows of the other ships: observations every `sensing.period_s`, with
//! seeded Gaussian errors (exact by default), predicted on at constant velocity.
//!
//! The random numbers are SplitMix64 with the Box–Muller transform: a few lines, seeded, the
//! same bytes on every platform; no dependency for it.

use cgtc_mmg::frame::wrap_360_deg;
use cgtc_world::SensingSettings;
use nalgebra::{Point2, Vector2};

use crate::traffic::{ShipNow, Traffic};

/// One observation of another ship.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// When it was made (s).
    pub t_s: f64,
    /// What was seen.
    pub seen: ShipNow,
}

impl Observation {
    /// Where the ship is predicted at `t_s` (constant velocity from the observation).
    pub fn predict(&self, t_s: f64) -> Point2<f64> {
        self.seen.position + self.seen.velocity() * (t_s - self.t_s)
    }

    /// The position the constant-velocity prediction puts the ship at t = 0, and its velocity:
    /// the form of the world's exact checks.
    pub fn as_line(&self) -> (Point2<f64>, Vector2<f64>) {
        let v = self.seen.velocity();
        (self.seen.position - v * self.t_s, v)
    }
}

/// The own ship's sensor.
#[derive(Debug, Clone)]
pub struct Sensor {
    settings: SensingSettings,
    rng: Rng,
    next_t_s: f64,
    last: Vec<Observation>,
}

impl Sensor {
    /// A sensor of these settings, its errors seeded by `seed`, with a first (exact-timed)
    /// observation of `traffic` at t = 0.
    pub fn new(settings: &SensingSettings, seed: u64, traffic: &Traffic) -> Sensor {
        Sensor::of(settings, seed, traffic.now())
    }

    /// [`Sensor::new`] over any ships.
    pub fn of<'a>(
        settings: &SensingSettings,
        seed: u64,
        ships: impl Iterator<Item = &'a ShipNow>,
    ) -> Sensor {
        let mut s = Sensor {
            settings: settings.clone(),
            rng: Rng::new(seed),
            next_t_s: 0.0,
            last: Vec::new(),
        };
        s.observe_ships(0.0, ships);
        s
    }

    /// Observes `traffic` if an observation is due at `t_s`; true when one was made.
    pub fn observe(&mut self, t_s: f64, traffic: &Traffic) -> bool {
        self.observe_ships(t_s, traffic.now())
    }

    /// [`Sensor::observe`] over any ships. A ship no longer in the scene is observed as it was
    /// last (marked absent), so the list keeps its order.
    pub fn observe_ships<'a>(
        &mut self,
        t_s: f64,
        ships: impl Iterator<Item = &'a ShipNow>,
    ) -> bool {
        if t_s + 1e-9 < self.next_t_s {
            return false;
        }
        let st = self.settings.clone();
        self.last = ships
            .map(|s| {
                let mut seen = s.clone();
                if st.position_sigma_m > 0.0 {
                    seen.position.x += st.position_sigma_m * self.rng.gaussian();
                    seen.position.y += st.position_sigma_m * self.rng.gaussian();
                }
                if st.course_sigma_deg > 0.0 {
                    seen.course_deg =
                        wrap_360_deg(seen.course_deg + st.course_sigma_deg * self.rng.gaussian());
                }
                if st.speed_sigma_mps > 0.0 {
                    seen.speed_mps =
                        (seen.speed_mps + st.speed_sigma_mps * self.rng.gaussian()).max(0.0);
                }
                Observation { t_s, seen }
            })
            .collect();
        self.next_t_s = t_s + st.period_s;
        true
    }

    /// The latest observation of every ship.
    pub fn latest(&self) -> &[Observation] {
        &self.last
    }
}

/// SplitMix64.
#[derive(Debug, Clone)]
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    pub(crate) fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller, the cosine branch).
    pub(crate) fn gaussian(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gaussian_has_mean_zero_and_unit_variance_and_repeats_by_seed() {
        let mut r = Rng::new(7);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| r.gaussian()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: 1/√n = 0.0022 for the mean, √(2/n) = 0.0032 for the variance; five
        // of each.
        assert!(mean.abs() < 0.011, "mean {mean}");
        assert!((var - 1.0).abs() < 0.016, "variance {var}");
        let mut a = Rng::new(7);
        assert_eq!(xs[0].to_bits(), a.gaussian().to_bits());
    }
}
