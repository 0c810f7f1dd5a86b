//! The first action of a track, which both judges (the first-action judge, `evaluate`, and the
//! passage's give-way and stand-on duties) start from.

use cgtc_mmg::frame::wrap_180_deg;

use crate::{TrackPoint, RUDDER_ORDER_DEG};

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
