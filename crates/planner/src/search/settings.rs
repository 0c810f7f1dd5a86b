//! The search's named constants (each with the measurement that fixed it); the settings a
//! scenario holds are `cgtc_world::SearchSettings`.

/// The heuristic weight with moving ships when the settings name none (see
/// [`SearchSettings::heuristic_weight`]). Measured on the bundled three-ship scenario (all
/// three encounters compliant at every weight): 1.5 needs 2560 expansions, 2 needs 356 for a
/// path 1.4 % longer, 3 needs 141 for 2.7 % longer; on the 500 encounters, 2 against 1.5: the
/// same share reached and compliant, median path +0.08 %, p90 +3.2 % (`docs/validation.md`).
pub(crate) const DEFAULT_MOVING_WEIGHT: f64 = 2.0;

/// How far beyond [`crate::ColregsSettings::min_alteration_deg`] a give-way ship's first alteration is
/// planned (deg): the audit's re-simulation of the spliced cells ends up to ~0.1° off the
/// planned headings (measured on the encounter suite), so a plan aimed exactly at the threshold
/// may be judged short of it on the track the ship sails.
pub(crate) const ALTERATION_PLANNING_MARGIN_DEG: f64 = 0.5;

/// The heuristic weight in static water when the settings name none: measured on the 20
/// seeded fields and the three bundled obstacle scenarios (`docs/validation.md`), 1.1 needs
/// 2–30× fewer expansions than 1.0 (multi-obstacle: 24 against 747) for paths within 2.2 % of
/// its length, a few of them shorter (the buckets make neither run exact).
pub(crate) const DEFAULT_STATIC_WEIGHT: f64 = 1.1;

/// Most discs for which the search builds the tangent graph to the destination (its heuristic
/// and its next-tangent action): the graph costs O(n³) visibility tests, about 1 ms at 60 discs;
/// above this the straight-line heuristic alone is used (crowded fields of small discs, where
/// it is close anyway: the 250-disc benchmark needs 102 expansions).
pub(crate) const GOAL_GRAPH_MAX_DISCS: usize = 80;

/// Most blocking circles whose two tangents are tried as focused actions at one expansion (the
/// nearest ones; the extreme tangents of all blocking circles are tried besides).
pub(crate) const FOCUSED_BLOCKING_CIRCLES: usize = 8;

/// Most obstacles for which a plan is measured against the lower bound
/// ([`SearchSettings::shorten_above_ratio`]): the bound's tangent graph among 300 circles takes
/// milliseconds, among thousands seconds.
pub(crate) const SHORTEN_MAX_DISCS: usize = 300;
