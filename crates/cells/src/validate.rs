//! Structural validation of a loaded cell library: every invariant the on-line generator and
//! the planner rely on, checked after the checksum (which anyone can recompute after an edit).
//!
//! A library that passes is safe to use: the track arrays of every cell have the same length
//! (the generator indexes them together), every number is finite and of sane magnitude (no NaN
//! reaches a comparison or a `clamp`), the rudder range is ordered (`f64::clamp` panics on an
//! inverted range), the cells are in strictly increasing rudder angle from the port limit to the
//! starboard cut (the bracket search assumes it), there are not more cells than the rudder step
//! implies nor than the memory bounds allow, each cell's track starts at the origin at t = 0,
//! runs forward in time and ends on the circle (rule 3) after its release (which is where the
//! hold time puts it), and every fit has a
//! finite, ordered domain (`Relation::eval` clamps to it). A violation is
//! [`CellError::InvalidLibrary`] naming the cell index and the field.

use cgtc_mmg::Compact;

use crate::cell::Cell;
use crate::error::CellError;
use crate::library::CellLibrary;
use crate::relations::Relation;
use crate::settings::{implied_cell_count, max_cells_for, CellSettings};

/// Relative tolerance of the equalities a generated library satisfies up to rounding (end on the
/// circle, last sample at the duration, steps within the rudder spacing).
pub const LIBRARY_RELATIVE_TOLERANCE: f64 = 1e-6;

/// Largest magnitude of a position, speed, rate or angle stored in a library: far beyond any
/// physical value (positions are within the radius, at most 50 km), small enough that sums and
/// squares of such values stay finite.
pub const MAX_LIBRARY_MAGNITUDE: f64 = 1e9;

/// Largest heading change or central angle of a cell (deg): cells turn at most 90°; 360° is a
/// generous bound that still keeps angles meaningful.
pub const MAX_CELL_ANGLE_DEG: f64 = 360.0;

struct Check<'a> {
    origin: &'a str,
}

impl Check<'_> {
    fn err(&self, field: String, value: String, requirement: impl Into<String>) -> CellError {
        CellError::InvalidLibrary {
            origin: self.origin.to_string(),
            field,
            value,
            requirement: requirement.into(),
        }
    }

    fn num(&self, field: String, v: f64, requirement: impl Into<String>) -> CellError {
        self.err(field, Compact(v).to_string(), requirement)
    }

    /// Finite and at most [`MAX_LIBRARY_MAGNITUDE`] in magnitude.
    fn finite(&self, field: impl Into<String>, v: f64) -> Result<(), CellError> {
        if v.is_finite() && v.abs() <= MAX_LIBRARY_MAGNITUDE {
            Ok(())
        } else {
            Err(self.num(
                field.into(),
                v,
                "must be finite and at most 1e9 in magnitude",
            ))
        }
    }

    fn positive(&self, field: impl Into<String>, v: f64) -> Result<(), CellError> {
        let field = field.into();
        self.finite(field.clone(), v)?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.num(field, v, "must be positive"))
        }
    }

    fn within(&self, field: impl Into<String>, v: f64, bound: f64) -> Result<(), CellError> {
        let field = field.into();
        self.finite(field.clone(), v)?;
        if v.abs() <= bound {
            Ok(())
        } else {
            Err(self.num(field, v, format!("must be at most {bound} in magnitude")))
        }
    }

    fn all_finite(&self, field: String, values: &[f64]) -> Result<(), CellError> {
        match values
            .iter()
            .position(|v| !(v.is_finite() && v.abs() <= MAX_LIBRARY_MAGNITUDE))
        {
            None => Ok(()),
            Some(i) => Err(self.num(
                format!("{field}[{i}]"),
                values[i],
                "must be finite and at most 1e9 in magnitude",
            )),
        }
    }

    fn settings(&self, s: &CellSettings) -> Result<(), CellError> {
        s.validate().map_err(|e| match e {
            CellError::InvalidSetting {
                field,
                value,
                requirement,
            } => self.num(format!("settings.{field}"), value, requirement),
            other => other,
        })
    }

    fn relation(&self, name: &str, r: &Relation, max_degree: usize) -> Result<(), CellError> {
        let f = &r.fit;
        let field = |what: &str| format!("fits.{name}.{what}");
        let (lo, hi) = f.domain;
        self.finite(field("fit.domain.0"), lo)?;
        self.finite(field("fit.domain.1"), hi)?;
        if lo >= hi {
            return Err(self.err(
                field("fit.domain"),
                format!("({}, {})", Compact(lo), Compact(hi)),
                "must be an interval with its lower end first",
            ));
        }
        let p = &f.polynomial;
        self.finite(field("fit.polynomial.center"), p.center)?;
        self.positive(field("fit.polynomial.scale"), p.scale)?;
        let n = p.coefficients.len();
        if n == 0 || n > max_degree + 1 {
            return Err(self.err(
                field("fit.polynomial.coefficients"),
                format!("{n} coefficients"),
                format!(
                    "must hold between 1 and settings.max_degree + 1 = {}",
                    max_degree + 1
                ),
            ));
        }
        self.all_finite(field("fit.polynomial.coefficients"), &p.coefficients)?;
        self.finite(field("fit.residual_std"), f.residual_std)?;
        self.finite(field("fit.max_abs_residual"), f.max_abs_residual)?;
        self.finite(field("fit.r_squared"), f.r_squared)?;
        self.all_finite(field("std_by_degree_deg"), &r.std_by_degree_deg)?;
        self.finite(field("correlation"), r.correlation)
    }

    fn cell(&self, i: usize, c: &Cell, lib: &CellLibrary) -> Result<(), CellError> {
        let f = |what: &str| format!("cells[{i}].{what}");
        let r_m = lib.settings().radius_m;
        let rudder_bound = lib.rudder_min_deg().abs().max(lib.rudder_max_deg().abs());
        self.finite(f("rudder_deg"), c.rudder_deg)?;
        self.within(
            f("heading_change_deg"),
            c.heading_change_deg,
            MAX_CELL_ANGLE_DEG,
        )?;
        self.within(
            f("central_angle_deg"),
            c.central_angle_deg,
            MAX_CELL_ANGLE_DEG,
        )?;
        self.finite(f("end_x_m"), c.end_x_m)?;
        self.finite(f("end_y_m"), c.end_y_m)?;
        self.positive(f("duration_s"), c.duration_s)?;
        self.finite(f("release_s"), c.release_s)?;
        if !(c.release_s >= 0.0 && c.release_s <= c.duration_s) {
            return Err(self.num(
                f("release_s"),
                c.release_s,
                format!(
                    "must lie within the cell's duration [0, {} s] (rule 1: the rudder is back at zero at the end)",
                    Compact(c.duration_s)
                ),
            ));
        }
        // The release order is |δ₀|/rate + T_h (the interpolated cells compute it so).
        let release = c.rudder_deg.abs() / lib.rudder_rate_degps() + lib.hold_time_s();
        if (c.release_s - release).abs() > LIBRARY_RELATIVE_TOLERANCE * release.max(1.0) {
            return Err(self.num(
                f("release_s"),
                c.release_s,
                format!(
                    "must be |rudder_deg| / rudder_rate_degps + hold_time_s = {} s",
                    Compact(release)
                ),
            ));
        }
        let end_r = (c.end_x_m * c.end_x_m + c.end_y_m * c.end_y_m).sqrt();
        if (end_r - r_m).abs() > LIBRARY_RELATIVE_TOLERANCE * r_m {
            return Err(self.num(
                f("end_x_m, end_y_m"),
                end_r,
                format!("the end must lie on the circle of radius {r_m} m (rule 3)"),
            ));
        }
        let res = &c.residuals;
        let tol = &lib.settings().tolerances;
        for (what, v, t) in [
            (
                "residuals.speed_error_ratio",
                res.speed_error_ratio,
                tol.speed_error_ratio,
            ),
            ("residuals.sway_ratio", res.sway_ratio, tol.sway_ratio),
            ("residuals.yaw_rate_nd", res.yaw_rate_nd, tol.yaw_rate_nd),
            ("residuals.rudder_deg", res.rudder_deg, tol.rudder_deg),
        ] {
            self.finite(f(what), v)?;
            if v.abs() > t {
                return Err(self.num(
                    f(what),
                    v,
                    format!("must be within the library's rule-1 tolerance {t}"),
                ));
            }
        }
        self.finite(f("end_carry.v_mps"), c.end_carry.v_mps)?;
        self.finite(f("end_carry.r_radps"), c.end_carry.r_radps)?;
        self.finite(f("end_carry.du_mps"), c.end_carry.du_mps)?;
        for (k, row) in c.sensitivity.d_end.iter().enumerate() {
            self.all_finite(f(&format!("sensitivity.d_end[{k}]")), row)?;
        }
        // Track: every array of the expected length, finite, time from 0 forward to the end.
        let tr = &c.track;
        let n = lib.settings().track_samples;
        for (what, v) in [
            ("track.t_s", &tr.t_s),
            ("track.x_m", &tr.x_m),
            ("track.y_m", &tr.y_m),
            ("track.heading_deg", &tr.heading_deg),
            ("track.u_mps", &tr.u_mps),
            ("track.v_mps", &tr.v_mps),
            ("track.r_degps", &tr.r_degps),
            ("track.rudder_deg", &tr.rudder_deg),
        ] {
            if v.len() != n {
                return Err(self.err(
                    f(what),
                    format!("{} samples", v.len()),
                    format!("must hold settings.track_samples = {n} samples"),
                ));
            }
            self.all_finite(f(what), v)?;
        }
        let slack_m = LIBRARY_RELATIVE_TOLERANCE * r_m;
        if tr.t_s[0] != 0.0 || tr.x_m[0].abs() > slack_m || tr.y_m[0].abs() > slack_m {
            return Err(self.err(
                f("track"),
                format!(
                    "first sample (t {} s, x {} m, y {} m)",
                    Compact(tr.t_s[0]),
                    Compact(tr.x_m[0]),
                    Compact(tr.y_m[0])
                ),
                "a cell starts at the origin at t = 0",
            ));
        }
        if let Some(k) = tr.t_s.windows(2).position(|w| w[1] <= w[0]) {
            return Err(self.num(
                f(&format!("track.t_s[{}]", k + 1)),
                tr.t_s[k + 1],
                "times must increase",
            ));
        }
        let last_t = tr.t_s[n - 1];
        if (last_t - c.duration_s).abs() > LIBRARY_RELATIVE_TOLERANCE * c.duration_s {
            return Err(self.num(
                f(&format!("track.t_s[{}]", n - 1)),
                last_t,
                format!("the last sample must be at the duration {} s", c.duration_s),
            ));
        }
        // The end state is the track's last sample, relative to steady running.
        let k = n - 1;
        for (what, stored, sampled) in [
            ("end_carry.v_mps", c.end_carry.v_mps, tr.v_mps[k]),
            (
                "end_carry.r_radps",
                c.end_carry.r_radps,
                cgtc_mmg::frame::deg_to_rad(tr.r_degps[k]),
            ),
            (
                "end_carry.du_mps",
                c.end_carry.du_mps,
                tr.u_mps[k] - lib.speed_mps(),
            ),
        ] {
            if (stored - sampled).abs() > 1e-12 * lib.speed_mps().max(1.0) {
                return Err(self.num(
                    f(what),
                    stored,
                    format!("must be the last track sample's state relative to steady running ({sampled})"),
                ));
            }
        }
        for (what, v, bound) in [
            ("track.x_m", &tr.x_m, r_m + slack_m),
            ("track.y_m", &tr.y_m, r_m + slack_m),
            ("track.heading_deg", &tr.heading_deg, MAX_CELL_ANGLE_DEG),
            ("track.rudder_deg", &tr.rudder_deg, rudder_bound + 1e-9),
        ] {
            if let Some(k) = v.iter().position(|x| x.abs() > bound) {
                return Err(self.num(
                    f(&format!("{what}[{k}]")),
                    v[k],
                    format!("must be at most {bound} in magnitude"),
                ));
            }
        }
        Ok(())
    }
}

impl CellLibrary {
    /// Checks every structural invariant (see the module docs); `origin` names the library in
    /// errors. Called by [`CellLibrary::from_file_text`] after the checksum.
    pub fn validate(&self, origin: &str) -> Result<(), CellError> {
        let c = Check { origin };
        c.settings(self.settings())?;
        c.positive("speed_mps", self.speed_mps())?;
        c.positive("lpp_m", self.lpp_m())?;
        c.positive("rudder_rate_degps", self.rudder_rate_degps())?;
        c.finite("hold_time_s", self.hold_time_s())?;
        if self.hold_time_s() < 0.0 {
            return Err(c.num(
                "hold_time_s".into(),
                self.hold_time_s(),
                "must not be negative",
            ));
        }
        let g = &self.propeller_mode();
        for (what, v) in [
            ("propeller_mode.target_speed_mps", g.target_speed_mps),
            ("propeller_mode.base_rps", g.base_rps),
            ("propeller_mode.k_p_rps_per_mps", g.k_p_rps_per_mps),
            ("propeller_mode.min_rps", g.min_rps),
            ("propeller_mode.max_rps", g.max_rps),
        ] {
            c.finite(what, v)?;
        }
        c.within("rudder_min_deg", self.rudder_min_deg(), MAX_CELL_ANGLE_DEG)?;
        c.within("rudder_max_deg", self.rudder_max_deg(), MAX_CELL_ANGLE_DEG)?;
        if self.rudder_min_deg() >= self.rudder_max_deg() {
            return Err(c.num(
                "rudder_min_deg".into(),
                self.rudder_min_deg(),
                format!(
                    "must be below rudder_max_deg = {}",
                    Compact(self.rudder_max_deg())
                ),
            ));
        }
        // Count: bounded by memory, and consistent with the rudder step.
        let step = self.settings().rudder_step_deg;
        let implied = implied_cell_count(self.rudder_min_deg(), self.rudder_max_deg(), step);
        let max_cells = max_cells_for(self.settings().track_samples);
        if implied > max_cells as f64 {
            return Err(c.num(
                "settings.rudder_step_deg".into(),
                step,
                format!(
                    "implies {} cells over [{}°, {}°], more than the {max_cells} a library may hold (MAX_LIBRARY_CELLS, MAX_LIBRARY_SAMPLES)",
                    Compact(implied),
                    Compact(self.rudder_min_deg()),
                    Compact(self.rudder_max_deg())
                ),
            ));
        }
        let n = self.cells().len();
        if n < 2 || n as f64 > implied {
            return Err(c.err(
                "cells".into(),
                format!("{n} cells"),
                format!(
                    "must hold between 2 and {} cells (the rudder range divided by the step {step}°)",
                    Compact(implied)
                ),
            ));
        }
        // Order and ends: the port limit first, the starboard cut last, strictly increasing with
        // gaps of at most the step.
        if self.cells()[0].rudder_deg != self.rudder_min_deg() {
            return Err(c.num(
                "cells[0].rudder_deg".into(),
                self.cells()[0].rudder_deg,
                format!(
                    "the first cell must be at rudder_min_deg = {}",
                    self.rudder_min_deg()
                ),
            ));
        }
        if self.cells()[n - 1].rudder_deg != self.rudder_max_deg() {
            return Err(c.num(
                format!("cells[{}].rudder_deg", n - 1),
                self.cells()[n - 1].rudder_deg,
                format!(
                    "the last cell must be at rudder_max_deg = {}",
                    self.rudder_max_deg()
                ),
            ));
        }
        for (i, w) in self.cells().windows(2).enumerate() {
            let (a, b) = (w[0].rudder_deg, w[1].rudder_deg);
            if !(b > a && b - a <= step * (1.0 + LIBRARY_RELATIVE_TOLERANCE)) {
                return Err(c.num(
                    format!("cells[{}].rudder_deg", i + 1),
                    b,
                    format!(
                        "cells must increase in rudder angle by at most the step {step}° (previous {a})"
                    ),
                ));
            }
        }
        for (i, cell) in self.cells().iter().enumerate() {
            c.cell(i, cell, self)?;
        }
        let max_degree = self.settings().max_degree;
        let fits = &self.fits();
        for (name, r) in [
            ("theta_of_delta", &fits.theta_of_delta),
            ("alpha_of_delta", &fits.alpha_of_delta),
            ("delta_of_theta", &fits.delta_of_theta),
            ("delta_of_alpha", &fits.delta_of_alpha),
            ("theta_of_alpha", &fits.theta_of_alpha),
            ("alpha_of_theta", &fits.alpha_of_theta),
        ] {
            c.relation(name, r, max_degree)?;
        }
        Ok(())
    }
}
