//! What the own ship knows of itself: its heading and its motion through the water exactly
//! (gyro compass and speed log: the model's own state), its position from a fix every loop
//! step with seeded Gaussian errors (`sensing.own_position_sigma_m`, exact by default), and
//! the current — given where the scenario's current is known, estimated from the fixes where
//! it is not.
//!
//! The estimate: the residual of a fix against the track through the water (dead reckoning
//! from the start) is the start's offset plus the current times the time, plus the fix's
//! error, so a straight line fitted by least squares to the residuals of the last
//! `sensing.current_window_s` seconds has the current as its slope and, at its end, the
//! position's offset from dead reckoning. The fitted line's end is the position the loop plans
//! from (its error shrinks as 2σ/√n for n fixes, against σ for one fix). The slope is used
//! once the fixes span half the window; before that the planner is told still water. With the
//! current known, only the offset is fitted (the slope is the current's).
//!
//! The standard error of the slope from n fixes evenly over T seconds is
//! σ·√(12 / (n·T²)) (ordinary least squares): 0.026 m/s for σ = 10 m and 120 fixes over 120 s.

use std::collections::VecDeque;

use nalgebra::{Point2, Vector2};

use crate::sense::Rng;

/// The own ship's navigation: fixes, dead reckoning through the water, the current's estimate.
#[derive(Debug, Clone)]
pub struct Navigator {
    sigma_m: f64,
    window_s: f64,
    /// The current where it is known (m/s, east and north).
    known_mps: Option<Vector2<f64>>,
    rng: Rng,
    /// (t, fix − position through the water) over the window.
    residuals: VecDeque<(f64, Vector2<f64>)>,
    /// The latest position through the water (dead reckoning) and its time.
    water: (f64, Point2<f64>),
    /// The latest true position (used as such when fixes are exact and the current known).
    truth: Point2<f64>,
}

impl Navigator {
    /// A navigator with fixes of error `sigma_m` (per coordinate; 0 exact), the current
    /// `known_mps` where known, fitting over `window_s`; its first fix at t = 0 seeded by `seed`.
    pub fn new(
        sigma_m: f64,
        window_s: f64,
        known_mps: Option<[f64; 2]>,
        seed: u64,
        start: Point2<f64>,
    ) -> Navigator {
        let mut n = Navigator {
            sigma_m,
            window_s,
            known_mps: known_mps.map(|[e, n]| Vector2::new(e, n)),
            // A stream of its own: the other ships' sensor keeps its numbers.
            rng: Rng::new(seed ^ 0x6E61_7669_6761_7465),
            residuals: VecDeque::new(),
            water: (0.0, start),
            truth: start,
        };
        n.fix(0.0, start, start);
        n
    }

    /// Fixes and dead reckoning are exact and the current known: the navigator is the truth.
    pub fn exact(&self) -> bool {
        self.sigma_m == 0.0 && self.known_mps.is_some()
    }

    /// Takes the fix of `t_s`: the ship is truly at `truth`, and at `water` by dead reckoning.
    pub fn fix(&mut self, t_s: f64, truth: Point2<f64>, water: Point2<f64>) {
        self.truth = truth;
        self.water = (t_s, water);
        if self.exact() {
            return;
        }
        let mut fix = truth;
        if self.sigma_m > 0.0 {
            fix.x += self.sigma_m * self.rng.gaussian();
            fix.y += self.sigma_m * self.rng.gaussian();
        }
        self.residuals.push_back((t_s, fix - water));
        while self
            .residuals
            .front()
            .is_some_and(|&(t0, _)| t0 < t_s - self.window_s)
        {
            self.residuals.pop_front();
        }
    }

    /// The line fitted to the residuals: (offset at the latest fix, slope); the slope the known
    /// current's where known, else the fit's (zero with fixes at one time only).
    fn fit(&self) -> (Vector2<f64>, Vector2<f64>) {
        let n = self.residuals.len() as f64;
        let t_mean = self.residuals.iter().map(|r| r.0).sum::<f64>() / n;
        let r_mean = self.residuals.iter().fold(Vector2::zeros(), |a, r| a + r.1) / n;
        let slope = match self.known_mps {
            Some(c) => c,
            None => {
                let stt: f64 = self.residuals.iter().map(|r| (r.0 - t_mean).powi(2)).sum();
                if stt > 0.0 {
                    self.residuals
                        .iter()
                        .fold(Vector2::zeros(), |a, r| a + (r.1 - r_mean) * (r.0 - t_mean))
                        / stt
                } else {
                    Vector2::zeros()
                }
            }
        };
        (r_mean + slope * (self.water.0 - t_mean), slope)
    }

    /// Where the own ship is, as best known at the latest fix.
    pub fn position(&self) -> Point2<f64> {
        if self.exact() {
            return self.truth;
        }
        self.water.1 + self.fit().0
    }

    /// The current to plan with (m/s, east and north): the known current; or the estimate once
    /// the fixes span half the window, still water before.
    pub fn current_mps(&self) -> [f64; 2] {
        if let Some(c) = self.known_mps {
            return [c.x, c.y];
        }
        let span = match (self.residuals.front(), self.residuals.back()) {
            (Some(a), Some(b)) => b.0 - a.0,
            _ => 0.0,
        };
        if span + 1e-9 < 0.5 * self.window_s {
            return [0.0, 0.0];
        }
        let c = self.fit().1;
        [c.x, c.y]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ship dead-reckoning north at 5 m/s in a 0.5 m/s easterly current, fixes of σ = 10 m:
    /// the estimate's error after a full window is a few standard errors of the slope
    /// (σ·√(12/(n·T²)) = 0.026 m/s for 121 fixes over 120 s), and the fitted position's a few
    /// of 2σ/√n = 1.8 m.
    #[test]
    fn the_current_is_estimated_to_its_standard_error() {
        let c = Vector2::new(0.5, 0.0);
        let mut nav = Navigator::new(10.0, 120.0, None, 3, Point2::origin());
        assert_eq!(nav.current_mps(), [0.0, 0.0]);
        let mut worst_c: f64 = 0.0;
        let mut worst_p: f64 = 0.0;
        for k in 1..=600 {
            let t = k as f64;
            let water = Point2::new(0.0, 5.0 * t);
            let truth = water + c * t;
            nav.fix(t, truth, water);
            if k >= 120 {
                let [e, n] = nav.current_mps();
                worst_c = worst_c.max((Vector2::new(e, n) - c).norm());
                worst_p = worst_p.max((nav.position() - truth).norm());
            }
        }
        // Four standard errors of each component, over 481 correlated windows.
        assert!(
            worst_c < 4.0 * 0.026 * 2f64.sqrt(),
            "current error {worst_c} m/s"
        );
        assert!(
            worst_p < 4.0 * 1.8 * 2f64.sqrt(),
            "position error {worst_p} m"
        );
        // The estimate is not the truth: the fixes have errors.
        assert!(worst_c > 0.0 && worst_p > 0.0);
    }

    /// Exact fixes: the fitted line is the truth itself (the current after two fixes).
    #[test]
    fn exact_fixes_give_the_current_exactly() {
        let c = Vector2::new(-0.3, 0.4);
        let mut nav = Navigator::new(0.0, 20.0, None, 0, Point2::origin());
        for k in 1..=30 {
            let t = k as f64;
            let water = Point2::new(2.0 * t, 0.0);
            nav.fix(t, water + c * t, water);
        }
        let [e, n] = nav.current_mps();
        assert!(
            (e + 0.3).abs() < 1e-12 && (n - 0.4).abs() < 1e-12,
            "{e} {n}"
        );
        let truth = Point2::new(60.0, 0.0) + c * 30.0;
        assert!((nav.position() - truth).norm() < 1e-9);
    }
}
