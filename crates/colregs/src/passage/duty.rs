//! What the passage judge reports: the duties, how each was met, the report per ship.

use serde::Serialize;

use crate::report::{EncounterKind, Role};

/// A duty of the passage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Duty {
    /// No collision course once near: measured the least projected closest approach (m) within
    /// `soon_s`, required the domain sum.
    NoCollisionCourse,
    /// The give-way ship's first action early: measured the TCPA when it began (s), required
    /// `early_tcpa_s`.
    EarlyAction,
    /// The first action to starboard: measured its size (deg, + starboard), required > 0.
    StarboardAction,
    /// The first action readily apparent: measured the heading change within
    /// `apparent_within_s` of its beginning (deg), required `apparent_deg`.
    ReadilyApparent,
    /// The alteration enough by itself: measured the projected closest approach once the
    /// heading is steady again (m), required the domain sum.
    EnoughByItself,
    /// The new course (give-way) or the course (stand-on) held until past and clear: measured
    /// the largest departure (deg), required at most `hold_deg`.
    CourseHeld,
    /// Head-on port to port, crossing astern: measured nothing (the side is in the note).
    PassingSide,
    /// A stand-on ship's permitted action to starboard: measured its size (deg), required > 0.
    StandOnStarboard,
}

/// How the track met one duty.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct DutyCheck {
    /// The duty.
    pub duty: Duty,
    /// The rules it reads (COLREGs numbers, and TUM's rule where it has one).
    pub rule: &'static str,
    /// When it was measured or broken (s), where a time says it.
    pub t_s: Option<f64>,
    /// The value measured (in the duty's unit, see [`Duty`]).
    pub measured_value: Option<f64>,
    /// The value required.
    pub required_value: Option<f64>,
    /// Met.
    pub held: bool,
    /// What happened, in words.
    pub note: String,
}

/// The passage past one ship.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct PassageReport {
    /// Index into the scenario's ships.
    pub ship: usize,
    /// The encounter at the track's start.
    #[serde(rename = "type")]
    pub kind: EncounterKind,
    /// The own ship's role.
    pub role: Role,
    /// When the ship was past and clear (s); `None` if not within the track.
    pub clear_t_s: Option<f64>,
    /// The duties, in the order above.
    pub duties: Vec<DutyCheck>,
    /// Another ship whose duty the own ship held to where the duties conflict (rule 2(b)).
    pub conflict_with: Option<usize>,
    /// Every duty held.
    pub compliant: bool,
}
