//! What the passage judge reports — the duties, how each was met, the report per ship — and the
//! first action of a track, which the give-way and stand-on duties both start from.

use cgtc_mmg::frame::wrap_180_deg;
use serde::Serialize;

use crate::report::{EncounterKind, Role};
use crate::{TrackPoint, RUDDER_ORDER_DEG};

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

/// The first action of a track: the sample where the heading first leaves the start heading by
/// `detect_deg`, the helm order that began it, and its size on that side.
pub(crate) struct Action {
    /// Index of the sample where the heading left the start heading.
    pub(crate) at: usize,
    /// Index of the sample where it began (the helm order's rising edge).
    pub(crate) begin: usize,
    /// Its largest departure on its side before `until_s` (deg, + starboard).
    pub(crate) size_deg: f64,
}

pub(crate) fn first_action(
    track: &[TrackPoint],
    psi0: f64,
    until_s: f64,
    threshold_deg: f64,
) -> Option<Action> {
    let dev = |p: &TrackPoint| wrap_180_deg(p.heading_deg - psi0);
    let at = track
        .iter()
        .position(|p| p.t_s <= until_s && dev(p).abs() >= threshold_deg)?;
    let sign = dev(&track[at]).signum();
    let size_deg = track[at..]
        .iter()
        .take_while(|p| p.t_s <= until_s)
        .map(dev)
        .filter(|d| d.signum() == sign)
        .fold(0.0f64, |m, d| if d.abs() > m.abs() { d } else { m });
    let begin = (0..=at)
        .rev()
        .find(|&k| {
            track[k].rudder_deg.abs() >= RUDDER_ORDER_DEG
                && (k == 0 || track[k - 1].rudder_deg.abs() < RUDDER_ORDER_DEG)
        })
        .unwrap_or(at);
    Some(Action {
        at,
        begin,
        size_deg,
    })
}
