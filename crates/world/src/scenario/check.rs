//! The field checks of [`super::Scenario::validate`]: each names the field and the value at fault.

use super::MAX_COORDINATE_M;
use crate::error::WorldError;

pub(super) struct Check<'a> {
    pub(super) origin: &'a str,
}

impl Check<'_> {
    pub(super) fn err(&self, field: String, value: f64, requirement: &str) -> WorldError {
        WorldError::InvalidField {
            origin: self.origin.to_string(),
            field,
            value,
            requirement: requirement.to_string(),
        }
    }
    pub(super) fn finite(&self, field: String, v: f64) -> Result<(), WorldError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(self.err(field, v, "must be a finite number"))
        }
    }
    pub(super) fn coordinate(&self, field: String, v: f64) -> Result<(), WorldError> {
        self.finite(field.clone(), v)?;
        if v.abs() <= MAX_COORDINATE_M {
            Ok(())
        } else {
            Err(self.err(field, v, "must be within ±10 000 km (1e7 m) of the origin"))
        }
    }
    pub(super) fn positive(&self, field: String, v: f64) -> Result<(), WorldError> {
        self.finite(field.clone(), v)?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.err(field, v, "must be positive"))
        }
    }
    pub(super) fn non_negative(&self, field: String, v: f64) -> Result<(), WorldError> {
        self.finite(field.clone(), v)?;
        if v >= 0.0 {
            Ok(())
        } else {
            Err(self.err(field, v, "must not be negative"))
        }
    }
}
