//! The closed loop's settings (`settings.simulation`): the time step, when to replan, how the
//! own ship senses the other ships, how other ships alter. Read by `cgtc-sim`; the planners
//! ignore them.

use serde::{Deserialize, Serialize};

/// The closed loop's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct SimulationSettings {
    /// The loop's time step (s): every ship is advanced, sensed and recorded at this step;
    /// at most 1 s. Default 1 s.
    pub step_s: f64,
    /// Replan at all; `false`: the first plan is sailed to its end whatever happens (to compare
    /// with a plan made once). Default true.
    pub replan: bool,
    /// How often the loop looks for a reason to replan (s). Default 10 s.
    pub replan_period_s: f64,
    /// A replan is made when some ship's sensed position lies further than this from where the
    /// plan in force predicted it (m). Default 50 m.
    pub prediction_error_m: f64,
    /// A replan is made when the own ship lies further than this from its plan's track at the
    /// same time (m). Default 50 m.
    pub off_plan_m: f64,
    /// The longest run (s); `None`: three times the straight run to the destination at the
    /// service speed, plus 30 minutes.
    pub max_time_s: Option<f64>,
    /// How the own ship senses the other ships and itself.
    pub sensing: SensingSettings,
    /// Where the current is unknown, a replan is made when its estimate differs from the one
    /// the plan in force was made with by more than this (m/s). Default 0.05 m/s (two standard
    /// errors of the estimate with 10 m fixes over the default window).
    pub current_error_mps: f64,
    /// The turn rate of another ship's scripted alteration (deg/s). Default 1°/s (a 60 m
    /// ship's hard-over turn at 6 m/s, about 0.9°/s for `paper-usv`, rounded up).
    pub other_turn_rate_dps: f64,
    /// The acceleration of another ship's scripted change of speed (m/s²). Default 0.05 m/s².
    pub other_acceleration_mps2: f64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            step_s: 1.0,
            replan: true,
            replan_period_s: 10.0,
            prediction_error_m: 50.0,
            off_plan_m: 50.0,
            max_time_s: None,
            sensing: SensingSettings::default(),
            current_error_mps: 0.05,
            other_turn_rate_dps: 1.0,
            other_acceleration_mps2: 0.05,
        }
    }
}

/// How the own ship senses the other ships: every `period_s`, their position, course and
/// speed with seeded Gaussian errors of these standard deviations. Exact by default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[non_exhaustive]
pub struct SensingSettings {
    /// The period of the observations (s). Default 1 s.
    pub period_s: f64,
    /// The standard deviation of each position coordinate's error (m). Default 0.
    pub position_sigma_m: f64,
    /// The standard deviation of the course's error (deg). Default 0.
    pub course_sigma_deg: f64,
    /// The standard deviation of the speed's error (m/s). Default 0.
    pub speed_sigma_mps: f64,
    /// The standard deviation of each coordinate of the own ship's position fix, taken every
    /// loop step (m). Default 0 (exact).
    pub own_position_sigma_m: f64,
    /// The window over which the own ship's fixes are fitted for its position and, where the
    /// current is unknown, the current (s). Default 120 s.
    pub current_window_s: f64,
}

impl Default for SensingSettings {
    fn default() -> Self {
        SensingSettings {
            period_s: 1.0,
            position_sigma_m: 0.0,
            course_sigma_deg: 0.0,
            speed_sigma_mps: 0.0,
            own_position_sigma_m: 0.0,
            current_window_s: 120.0,
        }
    }
}

impl SimulationSettings {
    /// Checks every value: `Err((field, value, requirement))` for the first out of range.
    pub fn check(&self) -> Result<(), (String, f64, String)> {
        let within = |f: &str, v: f64, lo: f64, hi: f64, r: &str| {
            if v.is_finite() && v > lo && v <= hi {
                Ok(())
            } else {
                Err((format!("settings.simulation.{f}"), v, r.to_string()))
            }
        };
        within(
            "step_s",
            self.step_s,
            0.0,
            1.0,
            "must be above 0 and at most 1 s",
        )?;
        within(
            "replan_period_s",
            self.replan_period_s,
            0.0,
            3600.0,
            "must be above 0 and at most 3600 s",
        )?;
        if self.replan_period_s < self.step_s {
            return Err((
                "settings.simulation.replan_period_s".into(),
                self.replan_period_s,
                "must be at least settings.simulation.step_s".into(),
            ));
        }
        within(
            "prediction_error_m",
            self.prediction_error_m,
            0.0,
            1.0e6,
            "must be above 0 and at most 1e6 m",
        )?;
        within(
            "off_plan_m",
            self.off_plan_m,
            0.0,
            1.0e6,
            "must be above 0 and at most 1e6 m",
        )?;
        if let Some(t) = self.max_time_s {
            within(
                "max_time_s",
                t,
                0.0,
                1.0e6,
                "must be above 0 and at most 1e6 s",
            )?;
        }
        within(
            "other_turn_rate_dps",
            self.other_turn_rate_dps,
            0.0,
            30.0,
            "must be above 0 and at most 30°/s",
        )?;
        within(
            "other_acceleration_mps2",
            self.other_acceleration_mps2,
            0.0,
            10.0,
            "must be above 0 and at most 10 m/s²",
        )?;
        let s = &self.sensing;
        within(
            "sensing.current_window_s",
            s.current_window_s,
            0.0,
            3600.0,
            "must be above 0 and at most 3600 s",
        )?;
        within(
            "current_error_mps",
            self.current_error_mps,
            0.0,
            10.0,
            "must be above 0 and at most 10 m/s",
        )?;
        within(
            "sensing.period_s",
            s.period_s,
            0.0,
            3600.0,
            "must be above 0 and at most 3600 s",
        )?;
        for (f, v) in [
            ("sensing.position_sigma_m", s.position_sigma_m),
            ("sensing.course_sigma_deg", s.course_sigma_deg),
            ("sensing.speed_sigma_mps", s.speed_sigma_mps),
            ("sensing.own_position_sigma_m", s.own_position_sigma_m),
        ] {
            if !(v.is_finite() && (0.0..=1.0e4).contains(&v)) {
                return Err((
                    format!("settings.simulation.{f}"),
                    v,
                    "must be between 0 and 10000".into(),
                ));
            }
        }
        Ok(())
    }
}
