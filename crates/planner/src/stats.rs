//! What a search did and how it ended: carried by every plan the search made (`plan.search`),
//! so it lives below the plans and the planners.

use serde::{Deserialize, Serialize};

/// How a search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SearchOutcome {
    /// A plan was found.
    Found,
    /// The expansion or time budget ran out first.
    BudgetExceeded,
    /// The open list ran empty: no safe way on this lattice.
    Exhausted,
}

/// What the search did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct SearchStats {
    /// States expanded.
    pub expansions: usize,
    /// Cells whose safety was tested (laid, or refused by where they end); a child dropped by
    /// its bucket before any test is not counted.
    pub cells_checked: usize,
    /// How it ended.
    pub outcome: SearchOutcome,
    /// Cost of the plan found (m-equivalent), if any.
    pub cost: Option<f64>,
    /// The phase that ended the search.
    pub phase: SearchPhase,
}

/// The phases of a search (see [`cgtc_world::SearchSettings::compliant_first_share`],
/// [`cgtc_world::SearchSettings::fallback_weight`] and [`cgtc_world::SearchSettings::refine_above_ratio`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SearchPhase {
    /// No edge may break a rule.
    CompliantFirst,
    /// The rules as weighted costs, the heuristic weight of the settings.
    Weighted,
    /// The rules as weighted costs, the fallback weight.
    Fallback,
    /// Static water: the weighted search's plan, searched again with weight 1 and found
    /// cheaper ([`cgtc_world::SearchSettings::refine_above_ratio`]).
    Refined,
    /// Static water: the plan searched again on distance alone and found shorter
    /// ([`cgtc_world::SearchSettings::shorten_above_ratio`]).
    Shortened,
    /// The seaman's manoeuvre ([`cgtc_world::SearchSettings::manoeuvre`]): one alteration held
    /// until past and clear, passed by both judges before the lattice was searched.
    Manoeuvre,
}
