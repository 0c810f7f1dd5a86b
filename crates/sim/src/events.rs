//! What the loop reports: why it planned again ([`Trigger`]) and what happened ([`Event`]).

use serde::Serialize;

/// Why the loop planned again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Trigger {
    /// A ship's sensed position lies more than `prediction_error_m` from the prediction the
    /// plan in force was made with.
    PredictionOff,
    /// The own ship lies more than `off_plan_m` from its plan's track.
    OffPlan,
    /// The plan in force, on the latest prediction, comes within a domain sum.
    PlanUnsafe,
    /// The plan in force has ended before the destination.
    PlanEnded,
    /// An emergency manoeuvre is under way: every period, a plan is sought again.
    Emergency,
    /// The current is unknown and its estimate differs from the one the plan in force was
    /// made with by more than `current_error_mps`.
    CurrentOff,
}

/// What happened in the loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Event {
    /// A new plan took over.
    Replan {
        /// When the trigger was seen (s).
        t_s: f64,
        /// What triggered it.
        trigger: Trigger,
        /// Where the new plan starts (s): the end of the cell being sailed.
        start_t_s: f64,
        /// From the trigger to the first rudder order that differs from the old plan's (s);
        /// `None` when the new plan's orders are the old ones.
        reaction_s: Option<f64>,
        /// Planning time (µs, wall clock; 0 with timing off).
        plan_us: u128,
    },
    /// A replan found no plan; the plan in force is kept (it is still safe on the prediction).
    ReplanFailedKept {
        /// When (s).
        t_s: f64,
        /// What triggered it.
        trigger: Trigger,
        /// Why no plan.
        reason: String,
        /// Planning time (µs).
        plan_us: u128,
    },
    /// A replan found no plan and the plan in force is not safe on the prediction: the
    /// emergency manoeuvre (`crate::evasive`, chosen again every period) until a plan is
    /// found; the reason names the manoeuvre chosen first.
    Emergency {
        /// When (s).
        t_s: f64,
        /// Why no plan.
        reason: String,
        /// Planning time (µs).
        plan_us: u128,
    },
}
