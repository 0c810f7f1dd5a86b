//! The scenarios the experiments plan: the 20 seeded multi-obstacle fields of Table 2's wider
//! comparison, embedded from this crate's `fields/` (written once by `cargo xtask
//! generate-fields`, before any comparison; the top-level `scenarios/fields/` links to them), and
//! the planner's bundled scenarios.
//!
//! Public as a module: the fields are data a study reads on its own (`fields::FIELDS`,
//! `fields::scenario`), apart from the experiments that plan them.

use cgtc_planner::Scenario;

use crate::Result;

macro_rules! fields {
    ($($n:literal),*) => {
        &[$( (concat!("field-", $n), include_str!(concat!("../fields/field-", $n, ".ron"))) ),*]
    };
}

/// The seeded fields: (name, RON text), in order `field-01` … `field-20`.
pub const FIELDS: &[(&str, &str)] = fields!(
    "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16",
    "17", "18", "19", "20"
);

/// A seeded field ([`FIELDS`]) or a bundled scenario ([`cgtc_planner::BUNDLED_SCENARIOS`]) by
/// name, parsed and validated.
pub fn scenario(name: &str) -> Result<Scenario> {
    if let Some((_, text)) = FIELDS.iter().find(|(n, _)| *n == name) {
        return Ok(
            Scenario::from_ron(text, &format!("bundled scenario {name}"))
                .map_err(cgtc_planner::PlanError::from)?,
        );
    }
    Ok(cgtc_planner::bundled_scenario(name)?)
}
