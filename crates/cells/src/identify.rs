//! Identification of the paper's ship from the paper's own numbers: a few MMG parameters of a
//! base vessel fitted by Levenberg–Marquardt ([`cgtc_fit::levenberg_marquardt`]) so that the
//! heading changes θ(δ) of its trajectory cells match the twelve points of the paper's Fig. 13,
//! and, through [`ExtraData`], any further rows a caller computes from a candidate vessel
//! (`cargo xtask identify-paper-ship` adds Table 1's first and second commands, which this
//! crate cannot compute: Table 1 is a procedure of `cgtc-experiments`, a layer above).
//!
//! The residual of a parameter vector is exactly what the cell library of that vessel would
//! hold: the hold time is calibrated as [`crate::CellLibrary::build`] calibrates it (the
//! port-limit cell turns −90°, the paper's own protocol), the starboard cut is found, and the
//! cells of the twelve rudder angles are simulated with the library's settings. So the fitted θ(δ) is the library's
//! θ(δ), not a proxy. Everything is sequential and in a fixed order: the same base vessel gives
//! the same bits.
//!
//! The parameters, their bounds and why they were chosen are in [`PAPER_SHIP_PARAMETERS`] and
//! `docs/vessels.md`; the command is `cargo xtask identify-paper-ship [--check]`.
//!
//! The crate's one public module: the paper's data and the procedure are one study, named
//! through the module (`identify::FIG13_RUDDER_DEG`, `identify::identify`); at the crate root
//! they would read as properties of every library.

use cgtc_fit::{covariance, levenberg_marquardt, LmOptions, LmProblem, LmSolution, LmStop};
use cgtc_mmg::{Ship, Simulator, Vessel};

use crate::cell::CellSimulator;
use crate::error::CellError;
use crate::library::calibrate;
use crate::settings::CellSettings;

/// The rudder angles of the paper's Fig. 13 points (deg).
pub const FIG13_RUDDER_DEG: [f64; 12] = [
    -35.0, -29.0, -23.0, -17.0, -11.0, -5.0, 1.0, 7.0, 13.0, 19.0, 25.0, 31.0,
];
/// The heading changes of the paper's Fig. 13 points (deg), as printed.
pub const FIG13_HEADING_DEG: [f64; 12] = [
    -89.2433, -80.761, -69.3535, -54.8467, -37.0651, -17.0874, 3.8501, 26.1262, 46.9387, 64.3923,
    78.3661, 89.3798,
];
/// The circle radius of the paper's cells (m): the own-ship domain of its experiments.
pub const PAPER_RADIUS_M: f64 = 600.0;
/// The paper's propeller rate (rpm), which the identified ship must keep at its service speed.
pub const PAPER_PROPELLER_RPM: f64 = 180.0;
/// Significant digits kept of each identified value in the vessel file: finer digits are far
/// below the estimate's uncertainty and would only make the file hard to read.
pub const IDENTIFIED_SIGNIFICANT_DIGITS: i32 = 4;

/// The identified ship's worst Fig. 13 cell must end with rule-1 residuals (yaw rate |r| L/U,
/// sway |v|/u₀, speed |u − u₀|/u₀) of at most this fraction of their tolerances, so that the
/// cells between the points (and the ±90° ends) keep a margin: beyond it the fit pays
/// [`STABILITY_PENALTY_DEG`] per unit of excess ratio. Without it the fit trades course
/// stability for turning (session 10's unconstrained fit of the γ split ended its cells at up
/// to 12 × the yaw tolerance, and no library could be built from it).
pub const RULE1_RESIDUAL_MARGIN: f64 = 0.8;
/// Weight of the stability constraint (degrees of residual per unit of excess ratio): large
/// against the Fig. 13 residuals, so the constraint is met to a few per cent.
pub const STABILITY_PENALTY_DEG: f64 = 100.0;

/// One identified parameter: where it lives in the vessel, its bounds and its difference step.
#[derive(Debug, Clone, Copy)]
pub struct Parameter {
    /// Field path in the vessel file, e.g. `hull.n_r`.
    pub field: &'static str,
    /// Symbol for the report, e.g. `N'_r`.
    pub symbol: &'static str,
    /// Lowest plausible value.
    pub lower: f64,
    /// Highest plausible value.
    pub upper: f64,
    /// Central-difference step of the Jacobian (in the parameter's unit).
    pub difference_step: f64,
    /// Where the bounds come from.
    pub bounds_reason: &'static str,
    /// Reads the parameter.
    pub get: fn(&Vessel) -> f64,
    /// Writes the parameter.
    pub set: fn(&mut Vessel, f64),
}

/// The identified parameters of the paper's ship (see `docs/vessels.md` for the argument). The
/// bounds have at most [`IDENTIFIED_SIGNIFICANT_DIGITS`] significant digits, so that a value
/// on a bound stays on it when the identified vessel is rounded.
pub const PAPER_SHIP_PARAMETERS: &[Parameter] = &[
    Parameter {
        field: "steering.rate_degps",
        symbol: "δ̇_max (°/s)",
        lower: 2.32,
        upper: 7.0,
        difference_step: 0.01,
        bounds_reason: "SOLAS II-1/29 minimum (35° to 30° in 28 s) up to the fast gears of small naval and offshore ships",
        get: |v| v.steering.rate_degps,
        set: |v, x| v.steering.rate_degps = x,
    },
    Parameter {
        field: "hull.n_r",
        symbol: "N'_r",
        lower: -0.12,
        upper: -0.04,
        difference_step: 2e-4,
        bounds_reason: "Kijima's −(0.54k − k²) = −0.067 for this hull; KVLCC2 −0.049; ±0.04 about the regression",
        get: |v| v.hull.n_r,
        set: |v, x| v.hull.n_r = x,
    },
    Parameter {
        field: "hull.n_rrr",
        symbol: "N'_rrr",
        lower: -0.1,
        upper: 0.0,
        difference_step: 5e-4,
        bounds_reason: "KVLCC2 −0.013; the cubic yaw damping is negative and small against N'_r for published ships",
        get: |v| v.hull.n_rrr,
        set: |v, x| v.hull.n_rrr = x,
    },
    Parameter {
        field: "hull.n_vvr",
        symbol: "N'_vvr",
        lower: -1.0,
        upper: 0.0,
        difference_step: 2e-3,
        bounds_reason: "KVLCC2 −0.294; Kijima's regression gives −0.14 at this C_b B/L (outside its range)",
        get: |v| v.hull.n_vvr,
        set: |v, x| v.hull.n_vvr = x,
    },
    Parameter {
        field: "rudder.gamma_minus - rudder.gamma_plus",
        symbol: "γ_R⁻ − γ_R⁺",
        lower: -0.3,
        upper: 0.3,
        difference_step: 1e-3,
        bounds_reason: "the port/starboard split of the flow-straightening coefficient about a fixed mean (the mean sets the course-stability margin the cells need); KVLCC2's split is −0.245",
        get: |v| v.rudder.gamma_minus - v.rudder.gamma_plus,
        set: |v, x| {
            let mean = 0.5 * (v.rudder.gamma_minus + v.rudder.gamma_plus);
            v.rudder.gamma_minus = mean + 0.5 * x;
            v.rudder.gamma_plus = mean - 0.5 * x;
        },
    },
    Parameter {
        field: "rudder.area_m2",
        symbol: "A_R (m²)",
        lower: 8.0,
        upper: 20.0,
        difference_step: 0.02,
        bounds_reason: "A_R/(L d) from 1/50 (merchant practice) to 1/20 (high-manoeuvrability rudders)",
        get: |v| v.rudder.area_m2,
        set: |v, x| v.rudder.area_m2 = x,
    },
    Parameter {
        field: "inertia.j_z",
        symbol: "J'_z",
        lower: 0.006447,
        upper: 0.01197,
        difference_step: 1e-4,
        bounds_reason: "Zhou's regression 0.00921 ±30 % (a judgement of the regression's accuracy on a hull outside its C_b B/L range; on KVLCC2 it gives the measured 0.011 to 2 %)",
        get: |v| v.inertia.j_z,
        set: |v, x| v.inertia.j_z = x,
    },
    Parameter {
        field: "inertia.m_y",
        symbol: "m'_y",
        lower: 0.2052,
        upper: 0.381,
        difference_step: 1e-3,
        bounds_reason: "Zhou's regression 0.2931 ±30 % (a judgement of the regression's accuracy on a hull outside its C_b B/L range; on KVLCC2 it gives the measured 0.223 to 1 %)",
        get: |v| v.inertia.m_y,
        set: |v, x| v.inertia.m_y = x,
    },
    Parameter {
        field: "hull.y_v",
        symbol: "Y'_v",
        lower: -0.7185,
        upper: -0.3869,
        difference_step: 2e-3,
        bounds_reason: "Kijima's −(πk/2 + 1.4 C_b B/L) = −0.553 ±30 % (KVLCC2 measures 0.77 of Kijima's value for its hull); this hull's C_b B/L is outside the regression's range",
        get: |v| v.hull.y_v,
        set: |v, x| v.hull.y_v = x,
    },
    Parameter {
        field: "hull.y_r",
        symbol: "Y'_r",
        lower: 0.1075,
        upper: 0.1997,
        difference_step: 1e-3,
        bounds_reason: "Inoue's πk/4 = 0.154 ±30 % (KVLCC2 measures 0.81 of it)",
        get: |v| v.hull.y_r,
        set: |v, x| v.hull.y_r = x,
    },
    Parameter {
        field: "hull.n_v",
        symbol: "N'_v",
        lower: -0.2543,
        upper: -0.1369,
        difference_step: 1e-3,
        bounds_reason: "Kijima's −k = −0.196 ±30 % (KVLCC2 measures 1.05 of it)",
        get: |v| v.hull.n_v,
        set: |v, x| v.hull.n_v = x,
    },
    Parameter {
        field: "rudder.a_h",
        symbol: "a_H",
        lower: 0.4529,
        upper: 0.8411,
        difference_step: 2e-3,
        bounds_reason: "Kijima's regression 0.647 ±30 % (the hull's share of the rudder force; on KVLCC2 the regression gives 0.84 against the measured 0.312, so it is uncertain beyond this band)",
        get: |v| v.rudder.a_h,
        set: |v, x| v.rudder.a_h = x,
    },
    Parameter {
        field: "rudder.x_h",
        symbol: "x'_H",
        lower: -0.5,
        upper: -0.4,
        difference_step: 1e-3,
        bounds_reason: "Kijima's −0.45 ±0.05 (KVLCC2 −0.464): where the hull's share of the rudder force acts",
        get: |v| v.rudder.x_h,
        set: |v, x| v.rudder.x_h = x,
    },
    Parameter {
        field: "rudder.l_r",
        symbol: "l'_R",
        lower: -1.2,
        upper: -0.6,
        difference_step: 2e-3,
        bounds_reason: "Kijima's −0.9 ±0.3 (KVLCC2 −0.710): the lever of the yaw rate in the rudder's inflow angle",
        get: |v| v.rudder.l_r,
        set: |v, x| v.rudder.l_r = x,
    },
];

/// What the cells of one vessel give at the Fig. 13 rudder angles.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Fig13Response {
    /// Calibrated hold time (s).
    pub hold_time_s: f64,
    /// Starboard cut: where the cells reach +90° (deg of rudder).
    pub rudder_max_deg: f64,
    /// θ of the cell at each Fig. 13 rudder angle (deg).
    pub heading_deg: Vec<f64>,
    /// Largest rule-1 yaw-rate residual |r| L/U over those cells.
    pub max_yaw_residual_nd: f64,
    /// Largest ratio of a rule-1 residual (yaw rate, sway, speed) to its tolerance over those
    /// cells.
    pub max_rule1_ratio: f64,
}

impl Fig13Response {
    /// θ(δ) − θ_paper(δ) at each point (deg).
    pub fn residuals_deg(&self) -> Vec<f64> {
        self.residuals_against(&FIG13_HEADING_DEG)
    }

    /// θ(δ) − target(δ) at each point (deg).
    pub fn residuals_against(&self, target_deg: &[f64]) -> Vec<f64> {
        self.heading_deg
            .iter()
            .zip(target_deg)
            .map(|(a, b)| a - b)
            .collect()
    }

    /// The stability constraint as a residual: zero while the worst rule-1 residual is within
    /// [`RULE1_RESIDUAL_MARGIN`] of its tolerance.
    pub fn stability_penalty_deg(&self) -> f64 {
        let ratio = self.max_rule1_ratio / RULE1_RESIDUAL_MARGIN;
        STABILITY_PENALTY_DEG * (ratio - 1.0).max(0.0)
    }

    /// Root mean square and largest absolute residual against the paper (deg).
    pub fn rms_and_worst_deg(&self) -> (f64, f64) {
        let r = self.residuals_deg();
        let rms = (r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64).sqrt();
        (rms, r.iter().fold(0.0, |a, x| a.max(x.abs())))
    }
}

/// The library settings of the paper's ship: the defaults at R = 600 m with the vessel's
/// default integration step (what `crates/cells/libraries/paper-usv-r600.ron` is built with).
pub fn paper_settings(vessel: &Vessel) -> Result<CellSettings, CellError> {
    let ship = Ship::new(vessel.clone())?;
    Ok(CellSettings::new(
        PAPER_RADIUS_M,
        Simulator::default_step_s(&ship),
    ))
}

/// The library's θ at the Fig. 13 rudder angles for `vessel`. A rudder angle beyond the
/// starboard cut is simulated all the same (its θ then exceeds 90°, which the fit penalises).
pub fn fig13_response(
    vessel: &Vessel,
    settings: &CellSettings,
) -> Result<Fig13Response, CellError> {
    let ship = Ship::new(vessel.clone())?;
    let cs = CellSimulator::new(ship, settings)?;
    let (hold, rudder_max) = calibrate(&cs, vessel, settings)?;
    let mut heading_deg = Vec::with_capacity(FIG13_RUDDER_DEG.len());
    let mut max_yaw: f64 = 0.0;
    let mut max_ratio: f64 = 0.0;
    let tol = &settings.tolerances;
    for d in FIG13_RUDDER_DEG {
        let c = cs.cell_shape(d, hold)?;
        heading_deg.push(c.heading_change_deg);
        let r = &c.residuals;
        max_yaw = max_yaw.max(r.yaw_rate_nd.abs());
        max_ratio = max_ratio
            .max(r.yaw_rate_nd.abs() / tol.yaw_rate_nd)
            .max(r.sway_ratio.abs() / tol.sway_ratio)
            .max(r.speed_error_ratio.abs() / tol.speed_error_ratio);
    }
    Ok(Fig13Response {
        hold_time_s: hold,
        rudder_max_deg: rudder_max,
        heading_deg,
        max_yaw_residual_nd: max_yaw,
        max_rule1_ratio: max_ratio,
    })
}

/// `value` rounded to `digits` significant digits.
pub fn round_significant(value: f64, digits: i32) -> f64 {
    if value == 0.0 || !value.is_finite() {
        return value;
    }
    let scale = 10f64.powi(digits - 1 - value.abs().log10().floor() as i32);
    (value * scale).round() / scale
}

/// The result of an identification.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Identification {
    /// Rows of [`ExtraData`] in the solution's residuals, after the twelve Fig. 13 rows and
    /// before the stability penalty (0 without extra data).
    pub extra_rows: usize,
    /// The parameters fitted.
    pub parameters: Vec<Parameter>,
    /// Their values in the base vessel.
    pub base_values: Vec<f64>,
    /// The base vessel's response.
    pub base_response: Fig13Response,
    /// The solver's result (unrounded optimum; its residuals are the twelve Fig. 13 rows, the
    /// extra rows, and last the stability penalty).
    pub solution: LmSolution,
    /// Standard error of each parameter from the data rows (Fig. 13 and the extra rows) of the
    /// Jacobian at the optimum, √diag(s² (JᵀJ)⁻¹) with s² = Σr² / (rows − n_free), over the
    /// parameters inside their bounds;
    /// `None` for a parameter on a bound (the bound, not the data, fixes it) or when JᵀJ is
    /// singular.
    pub std_errors: Vec<Option<f64>>,
    /// Correlations of the estimates (same source); `None` where either parameter is on a
    /// bound.
    pub correlation: Vec<Vec<Option<f64>>>,
    /// The residual variance s² (deg²) behind the standard errors.
    pub residual_variance_deg2: f64,
    /// The identified vessel (values rounded to [`IDENTIFIED_SIGNIFICANT_DIGITS`]).
    pub vessel: Vessel,
    /// The identified vessel's response (of the rounded values).
    pub response: Fig13Response,
}

/// The residuals of [`ExtraData`]: computed from a candidate vessel, the library settings and
/// its Fig. 13 response (which holds the calibrated hold time and starboard cut); an error is a
/// sentence saying why the data could not be computed for that candidate.
pub type ExtraResiduals<'a> =
    dyn Fn(&Vessel, &CellSettings, &Fig13Response) -> Result<Vec<f64>, String> + 'a;

/// Data beyond Fig. 13 that the candidates are fitted to as well, in rows of their own after the
/// twelve Fig. 13 rows (weighted by whoever computes them, in degrees of heading or their
/// equivalent).
#[allow(missing_debug_implementations)] // holds a closure
pub struct ExtraData<'a> {
    /// What the rows are, for errors and reports (e.g. "Table 1's first and second commands").
    pub name: &'a str,
    /// How many residuals [`ExtraData::residuals`] returns.
    pub rows: usize,
    /// The residuals of a candidate.
    pub residuals: &'a ExtraResiduals<'a>,
}

/// Fits `parameters` of `base` to the heading changes `target_deg` at the Fig. 13 rudder angles
/// (the paper's [`FIG13_HEADING_DEG`], or any other data), and to `extra` if given, starting
/// from the base values (clamped into the bounds), under the stability constraint. The
/// identified vessel is named `name`.
pub fn identify(
    base: &Vessel,
    parameters: &[Parameter],
    target_deg: &[f64; 12],
    extra: Option<&ExtraData<'_>>,
    name: &str,
    description: &str,
) -> Result<Identification, CellError> {
    let settings = paper_settings(base)?;
    let base_values: Vec<f64> = parameters.iter().map(|p| (p.get)(base)).collect();
    let base_response = fig13_response(base, &settings)?;
    let with = |x: &[f64]| {
        let mut v = base.clone();
        for (p, value) in parameters.iter().zip(x) {
            (p.set)(&mut v, *value);
        }
        v
    };
    let problem = LmProblem {
        start: parameters
            .iter()
            .zip(&base_values)
            .map(|(p, v)| v.clamp(p.lower, p.upper))
            .collect(),
        lower: parameters.iter().map(|p| p.lower).collect(),
        upper: parameters.iter().map(|p| p.upper).collect(),
        difference_step: parameters.iter().map(|p| p.difference_step).collect(),
    };
    let extra_rows = extra.map_or(0, |e| e.rows);
    let solution = levenberg_marquardt(
        |x: &[f64]| {
            let v = with(x);
            let r = fig13_response(&v, &settings)?;
            let mut res = r.residuals_against(target_deg);
            if let Some(e) = extra {
                let more = (e.residuals)(&v, &settings, &r).map_err(|message| {
                    CellError::IdentificationData {
                        data: e.name.to_string(),
                        message,
                    }
                })?;
                if more.len() != e.rows {
                    return Err(CellError::IdentificationData {
                        data: e.name.to_string(),
                        message: format!("{} residuals, not the {} announced", more.len(), e.rows),
                    });
                }
                res.extend(more);
            }
            res.push(r.stability_penalty_deg());
            Ok(res)
        },
        &problem,
        &LmOptions::default(),
    )
    .map_err(|e| CellError::Identification {
        vessel: base.name.clone(),
        source: Box::new(e),
    })?;
    let (std_errors, correlation, residual_variance_deg2) =
        uncertainty(&solution, FIG13_RUDDER_DEG.len() + extra_rows);
    let rounded: Vec<f64> = solution
        .params
        .iter()
        .map(|v| round_significant(*v, IDENTIFIED_SIGNIFICANT_DIGITS))
        .collect();
    let mut vessel = with(&rounded);
    vessel.name = name.to_string();
    vessel.description = description.to_string();
    vessel.validate(&format!("identified vessel `{name}`"))?;
    let response = fig13_response(&vessel, &settings)?;
    Ok(Identification {
        extra_rows,
        parameters: parameters.to_vec(),
        base_values,
        base_response,
        solution,
        std_errors,
        correlation,
        residual_variance_deg2,
        vessel,
        response,
    })
}

/// Standard errors, correlations and the residual variance (deg²).
type Uncertainty = (Vec<Option<f64>>, Vec<Vec<Option<f64>>>, f64);

/// Standard errors and correlations over the parameters inside their bounds, from the first
/// `points` rows (the data, not the stability constraint) of the Jacobian at the optimum.
fn uncertainty(sol: &LmSolution, points: usize) -> Uncertainty {
    let n = sol.params.len();
    let free: Vec<usize> = (0..n).filter(|j| !sol.at_bound[*j]).collect();
    let dof = points.saturating_sub(free.len()).max(1);
    let s2 = sol.residuals[..points].iter().map(|r| r * r).sum::<f64>() / dof as f64;
    let rows: Vec<Vec<f64>> = sol.jacobian[..points]
        .iter()
        .map(|row| free.iter().map(|j| row[*j]).collect())
        .collect();
    let mut se = vec![None; n];
    let mut corr = vec![vec![None; n]; n];
    if let Some(c) = covariance(&rows, s2) {
        for (a, ja) in free.iter().enumerate() {
            se[*ja] = Some(c[a][a].max(0.0).sqrt());
            for (b, jb) in free.iter().enumerate() {
                corr[*ja][*jb] = Some(c[a][b] / (c[a][a] * c[b][b]).sqrt());
            }
        }
    }
    (se, corr, s2)
}

/// A short name of why the solver stopped.
pub fn stop_reason(stop: LmStop) -> &'static str {
    match stop {
        LmStop::Cost => "the cost stopped falling",
        LmStop::Step => "the step became negligible",
        LmStop::Damping => "no lower cost nearby (damping limit)",
        LmStop::Iterations => "iteration limit",
        // `LmStop` is non-exhaustive: a stopping rule added to the solver later.
        _ => "another stopping rule of the solver",
    }
}
