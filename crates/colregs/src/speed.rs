//! The speed changes of a track, read only where the speed is steady: what the judge takes for
//! "an alteration of speed" (rules 8(b), 8(e)) and for a stand-on ship that does not keep her
//! speed (rule 17(a)). Below `evaluate`, beside [`crate::action`] (the course's first action).
//!
//! A ship loses speed in a turn (an MMG hull 20–40 % in a hard one) and its governor brings it
//! back on the straight that follows; neither is a change of speed, and a sample inside a turn
//! or its recovery says nothing about the speed ordered. So the speed is measured only over
//! straight running — the helm amidships and the heading turning more slowly than
//! `passage.steady_rate_deg_s` — in windows of at least [`SPEED_WINDOW_S`] whose two halves
//! agree within [`SPEED_STEADY_RATIO`] of the start speed. A governor's recovery after a turn
//! is not steady by that test until it is within about 1 % of the start speed (its halves
//! differ by more while it recovers), and an engine order's straight run not until it has
//! nearly reached its new speed; a track sampled at any spacing gives the same windows, since
//! each speed is a chord over many samples (on a straight run the chord is the path).
//!
//! Speeds are through the water. `evaluate` is given no current; a uniform steady current adds
//! the same velocity to every sample's motion over ground, so it is estimated from the track's
//! start, which is steady at the given speed on its heading (`evaluate`'s contract): the first
//! segment's velocity over ground less the given speed along its mean heading. A course change
//! in a current changes the speed over ground (a 90° turn in a 1.5 m/s current moves a 6 m/s
//! ship's by 18 %) and the speed through the water not at all. The estimate is exact in still
//! water and in a uniform current when the given speed is the speed through the water; where
//! the given speed is off by ε, a turn of Δψ reads as a change of about ε (1 − cos Δψ).

use cgtc_mmg::frame::{deg_to_rad, heading_unit, wrap_180_deg};
use nalgebra::Vector2;

use crate::{TrackPoint, RUDDER_ORDER_DEG, SPEED_STEADY_RATIO, SPEED_WINDOW_S};

/// One steady stretch of straight running: samples `start..=end`, and its speed.
#[derive(Debug, Clone, Copy)]
struct Window {
    start: usize,
    end: usize,
    speed_mps: f64,
}

/// A change of the steady speed found on a track ([`SpeedProfile::first_change`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Change {
    /// The sample where it began: the last one at which the speed was still the start speed
    /// (within [`SPEED_STEADY_RATIO`]).
    pub(crate) begin: usize,
    /// The first sample of the first steady window that shows it.
    pub(crate) detected: usize,
    /// The steady speed farthest from the start speed on its side before `until_s` (m/s).
    pub(crate) to_mps: f64,
}

/// The steady speeds of one track, measured once and asked per ship.
#[derive(Debug)]
pub(crate) struct SpeedProfile {
    /// The start speed (m/s through the water).
    u0: f64,
    /// Per segment `k` (samples `k`, `k + 1`): straight running.
    straight: Vec<bool>,
    /// Per segment: its speed through the water (m/s; `None` when it takes no time).
    segment_mps: Vec<Option<f64>>,
    /// The steady windows, in the order of their first sample.
    windows: Vec<Window>,
}

impl SpeedProfile {
    /// Measures `track`, which starts steady at `u0` (m/s through the water); a segment is
    /// straight running when the helm is amidships at both ends and the heading turns more
    /// slowly than `steady_rate_deg_s`.
    pub(crate) fn new(track: &[TrackPoint], u0: f64, steady_rate_deg_s: f64) -> SpeedProfile {
        let n = track.len().saturating_sub(1);
        let mut out = SpeedProfile {
            u0,
            straight: Vec::with_capacity(n),
            segment_mps: Vec::with_capacity(n),
            windows: Vec::new(),
        };
        if !(u0.is_finite() && u0 > 0.0) {
            return out;
        }
        let ground = |a: &TrackPoint, b: &TrackPoint| (b.point() - a.point()) / (b.t_s - a.t_s);
        // The current: the first segment's motion over ground less the start speed along its
        // mean heading.
        let current =
            track
                .windows(2)
                .find(|w| w[1].t_s > w[0].t_s)
                .map_or(Vector2::zeros(), |w| {
                    let mean =
                        w[0].heading_deg + wrap_180_deg(w[1].heading_deg - w[0].heading_deg) / 2.0;
                    ground(&w[0], &w[1]) - heading_unit(deg_to_rad(mean)) * u0
                });
        let through = |i: usize, k: usize| (ground(&track[i], &track[k]) - current).norm();
        for w in track.windows(2) {
            let dt = w[1].t_s - w[0].t_s;
            let helm = w[0].rudder_deg.abs() < RUDDER_ORDER_DEG
                && w[1].rudder_deg.abs() < RUDDER_ORDER_DEG;
            let turning = wrap_180_deg(w[1].heading_deg - w[0].heading_deg).abs();
            out.straight.push(
                helm && (if dt > 0.0 {
                    turning < steady_rate_deg_s * dt
                } else {
                    turning == 0.0
                }),
            );
            out.segment_mps
                .push((dt > 0.0).then(|| (ground(&w[0], &w[1]) - current).norm()));
        }
        // Every window of straight running at least SPEED_WINDOW_S long, from each sample: the
        // shortest one from there, split at its middle sample.
        let mut a = 0;
        while a < n {
            if !out.straight[a] {
                a += 1;
                continue;
            }
            let mut b = a;
            while b < n && out.straight[b] {
                b += 1;
            }
            // Segments a..b are straight: samples a..=b.
            let (mut k, mut m) = (a, a);
            for i in a..b {
                k = k.max(i + 1);
                while k <= b && track[k].t_s - track[i].t_s < SPEED_WINDOW_S {
                    k += 1;
                }
                if k > b {
                    break;
                }
                let half = (track[i].t_s + track[k].t_s) / 2.0;
                m = m.max(i + 1);
                while m < k && track[m].t_s < half {
                    m += 1;
                }
                if !(track[m].t_s > track[i].t_s && track[k].t_s > track[m].t_s) {
                    continue;
                }
                if (through(i, m) - through(m, k)).abs() <= SPEED_STEADY_RATIO * u0 {
                    out.windows.push(Window {
                        start: i,
                        end: k,
                        speed_mps: through(i, k),
                    });
                }
            }
            a = b;
        }
        out
    }

    /// The first change of the steady speed by at least `ratio` of the start speed whose window
    /// ends by `until_s` — only reductions when `reductions_only` — with where it began and the
    /// farthest steady speed on its side before `until_s`.
    pub(crate) fn first_change(
        &self,
        track: &[TrackPoint],
        until_s: f64,
        ratio: f64,
        reductions_only: bool,
    ) -> Option<Change> {
        let before: Vec<&Window> = self
            .windows
            .iter()
            .take_while(|w| track[w.end].t_s <= until_s)
            .collect();
        let dev = |w: &Window| (w.speed_mps - self.u0) / self.u0;
        let at = before
            .iter()
            .position(|w| dev(w).abs() >= ratio && (!reductions_only || dev(w) < 0.0))?;
        let sign = dev(before[at]).signum();
        let to_mps = before[at..]
            .iter()
            .filter(|w| dev(w).signum() == sign)
            .map(|w| w.speed_mps)
            .fold(self.u0, |m, v| {
                if (v - self.u0).abs() > (m - self.u0).abs() {
                    v
                } else {
                    m
                }
            });
        let detected = before[at].start;
        let begin = (0..detected)
            .rev()
            .find(|&k| {
                self.segment_mps[k]
                    .is_some_and(|v| (v - self.u0).abs() <= SPEED_STEADY_RATIO * self.u0)
            })
            .map_or(0, |k| k + 1);
        Some(Change {
            begin,
            detected,
            to_mps,
        })
    }

    /// The first steady window that begins at or after sample `from` and ends by `until_s`
    /// whose speed is at least `above_mps`: (its first sample, its speed), e.g. the speed taken
    /// up again after a reduction.
    pub(crate) fn steady_at_least(
        &self,
        track: &[TrackPoint],
        from: usize,
        until_s: f64,
        above_mps: f64,
    ) -> Option<(usize, f64)> {
        self.windows
            .iter()
            .filter(|w| w.start >= from)
            .take_while(|w| track[w.end].t_s <= until_s)
            .find(|w| w.speed_mps >= above_mps)
            .map(|w| (w.start, w.speed_mps))
    }

    /// The steady speed at sample `k` (m/s through the water): that of the last steady window
    /// that ends by `k` where it differs from the start speed by at least `ratio` of it (a
    /// change of speed, as [`Self::first_change`] reads one), else the start speed — the last
    /// steady speed measured, not the order rung: during a change that has shown no steady
    /// window yet it is still the speed before. What "the present course and speed" means for
    /// a moment after a change of speed: a course alteration begun after a slowing is timed at
    /// the slower speed.
    pub(crate) fn speed_at(&self, k: usize, ratio: f64) -> f64 {
        self.windows
            .iter()
            .filter(|w| w.end <= k)
            .max_by_key(|w| w.end)
            .map(|w| w.speed_mps)
            .filter(|v| (v - self.u0).abs() >= ratio * self.u0)
            .unwrap_or(self.u0)
    }

    /// The first sample at or after `k` from which the track runs straight (the end of a turn
    /// that is under way at `k`); the last sample if it never does.
    pub(crate) fn straight_from(&self, k: usize) -> usize {
        (k..self.straight.len())
            .find(|&i| self.straight[i])
            .unwrap_or(self.straight.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A track from the origin: legs of 5 s, each `(heading deg, speed m/s through the water,
    /// rudder deg at its first sample)`, in a current `(east, north)` m/s.
    fn legs(spec: &[(f64, f64, f64)], current: (f64, f64)) -> Vec<TrackPoint> {
        let (mut x, mut y, mut t) = (0.0, 0.0, 0.0);
        let mut out = Vec::new();
        for &(h, v, r) in spec {
            out.push(TrackPoint::new(t, x, y, h, r));
            x += 5.0 * (v * deg_to_rad(h).sin() + current.0);
            y += 5.0 * (v * deg_to_rad(h).cos() + current.1);
            t += 5.0;
        }
        let last = spec.last().map_or(0.0, |l| l.0);
        out.push(TrackPoint::new(t, x, y, last, 0.0));
        out
    }

    /// `n` legs on `h` at `v`, helm amidships.
    fn run(n: usize, h: f64, v: f64) -> Vec<(f64, f64, f64)> {
        vec![(h, v, 0.0); n]
    }

    /// The first change of at least 10 % before 10 000 s: `(begin s, to m/s)`, or `None`.
    fn check(track: &[TrackPoint], u0: f64, want: Option<(f64, f64)>) {
        let p = SpeedProfile::new(track, u0, 0.1);
        let got = p
            .first_change(track, 10_000.0, 0.1, false)
            .map(|c| (track[c.begin].t_s, c.to_mps));
        let ok = match (got, want) {
            (None, None) => true,
            (Some(g), Some(w)) => (g.0 - w.0).abs() < 1e-9 && (g.1 - w.1).abs() < 1e-9,
            _ => false,
        };
        assert!(ok, "got {got:?}, want {want:?}");
    }

    #[test]
    fn a_constant_speed_is_no_change() {
        check(&legs(&run(40, 0.0, 6.0), (0.0, 0.0)), 6.0, None);
    }

    #[test]
    fn a_step_to_half_speed_begins_at_the_step() {
        // 100 s at 6, then 3: the last sample at 6 m/s is at 100 s; every window from 100 s on
        // is at 3 m/s exactly.
        let spec = [run(20, 0.0, 6.0), run(30, 0.0, 3.0)].concat();
        check(&legs(&spec, (0.0, 0.0)), 6.0, Some((100.0, 3.0)));
    }

    #[test]
    fn a_ramp_to_half_speed_begins_where_the_speed_leaves_the_start_speed() {
        // 6 → 3 in 12 legs of −0.25 m/s from 100 s: the leg 95–100 s is the last at 6 m/s.
        let ramp: Vec<_> = (1..=12)
            .map(|j| (0.0, 6.0 - 0.25 * j as f64, 0.0))
            .collect();
        let spec = [run(20, 0.0, 6.0), ramp, run(30, 0.0, 3.0)].concat();
        check(&legs(&spec, (0.0, 0.0)), 6.0, Some((100.0, 3.0)));
    }

    #[test]
    fn a_turn_and_its_recovery_are_no_change() {
        // 90° to port in three steps with the helm over, the speed falling to 3.6 m/s (−40 %),
        // then a recovery with the helm amidships on a steady heading: 3.6, 4.2, 4.8, 5.3,
        // 5.6, 5.8, 5.9 m/s. A 30 s window's halves differ by more than 0.06 m/s until the
        // window starts at the 5.9 m/s leg ((5.9 + 6 + 6) / 3 against 6: 0.033 m/s), whose
        // speed, 35.9 / 6 = 5.983 m/s, is 0.3 % off the start speed.
        let turn = [
            (330.0, 5.0, -20.0),
            (300.0, 4.2, -20.0),
            (270.0, 3.6, -20.0),
        ];
        let recovery: Vec<_> = [4.2, 4.8, 5.3, 5.6, 5.8, 5.9]
            .iter()
            .map(|&v| (270.0, v, 0.0))
            .collect();
        let spec = [
            run(20, 0.0, 6.0),
            turn.to_vec(),
            recovery,
            run(30, 270.0, 6.0),
        ]
        .concat();
        check(&legs(&spec, (0.0, 0.0)), 6.0, None);
    }

    #[test]
    fn a_turn_in_a_current_is_no_change() {
        // In a 1.5 m/s current setting north, 6 m/s north is 7.5 m/s over ground and 6 m/s
        // east is |(6, 1.5)| = 6.185 m/s: −17.5 % over ground, nothing through the water.
        let spec = [
            run(20, 0.0, 6.0),
            vec![(90.0, 6.0, 20.0)],
            run(30, 90.0, 6.0),
        ]
        .concat();
        check(&legs(&spec, (0.0, 1.5)), 6.0, None);
    }

    #[test]
    fn a_slowing_in_a_current_is_measured_through_the_water() {
        // The same current; the ship slows from 6 to 4.5 m/s on its course north at 100 s:
        // 7.5 → 6 m/s over ground, 6 → 4.5 through the water.
        let spec = [run(20, 0.0, 6.0), run(30, 0.0, 4.5)].concat();
        check(&legs(&spec, (0.0, 1.5)), 6.0, Some((100.0, 4.5)));
    }

    #[test]
    fn a_change_after_until_is_not_seen() {
        // The step of `a_step_to_half_speed_begins_at_the_step`; its first window ends at 130 s.
        let spec = [run(20, 0.0, 6.0), run(30, 0.0, 3.0)].concat();
        let track = legs(&spec, (0.0, 0.0));
        let p = SpeedProfile::new(&track, 6.0, 0.1);
        assert!(p.first_change(&track, 129.0, 0.1, false).is_none());
        assert!(p.first_change(&track, 130.0, 0.1, false).is_some());
    }
}
