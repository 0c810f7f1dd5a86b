//! The per-cell safety checks of the step rule: a cell clear of the world, an escape from its
//! end, the nearest safe rudder angle, and the final partial cell.

use cgtc_cells::{Pose, TrackPoint, WorldCell};

use super::geometry::{closest_approach_on_track, cut_at_closest_approach};
use super::{PlanContext, ARRIVAL_FRACTION};
use crate::plan::{Step, StepReason};

impl PlanContext {
    /// True when the cell (laid from time `t0`) keeps out of every obstacle by the clearance
    /// plus the buffer, and out of every ship domain by the buffer: exactly, per segment of its
    /// track (closest approach in time to each ship, segment to circle for each obstacle, with
    /// the chord allowance), through the same [`World`] checks as the search and the audit.
    pub(crate) fn safe(&self, track: &[TrackPoint], t0: f64, buffer: f64) -> bool {
        self.world.track_is_clear(track, t0, buffer)
    }

    /// True when, from the end of `cell`, at least one escape cell (the largest turn to each
    /// side, or straight on) is safe too: a one-step look-ahead that keeps the planner out of
    /// corners where every next cell would break a clearance or a domain.
    fn has_escape(&self, cell: &WorldCell, t0: f64, buffer: f64) -> bool {
        let lib = &self.library;
        let t1 = t0 + cell.duration_s;
        [0.0, lib.rudder_max_deg(), lib.rudder_min_deg()]
            .iter()
            .any(|d| {
                lib.generate(&cell.end, *d)
                    .is_ok_and(|c| self.safe(&c.track, t1, buffer))
            })
    }

    /// The wanted cell if it is safe and leaves an escape; else the nearest rudder angle that
    /// is; else the nearest that is at least safe itself.
    pub(crate) fn choose_safe(
        &self,
        pose: &Pose,
        t0: f64,
        rudder: f64,
        reason: StepReason,
        buffer: f64,
    ) -> Option<(WorldCell, StepReason)> {
        let lib = &self.library;
        let step = lib.settings().rudder_step_deg;
        let span = lib.rudder_max_deg() - lib.rudder_min_deg();
        let n = (span / step).ceil() as usize + 1;
        let mut candidates = vec![rudder];
        for k in 1..=n {
            for sign in [1.0, -1.0] {
                let d = rudder + sign * step * k as f64;
                if d >= lib.rudder_min_deg() - 1e-9 && d <= lib.rudder_max_deg() + 1e-9 {
                    candidates.push(d.clamp(lib.rudder_min_deg(), lib.rudder_max_deg()));
                }
            }
        }
        let mut fallback: Option<WorldCell> = None;
        for (i, d) in candidates.iter().enumerate() {
            let Ok(c) = lib.generate(pose, *d) else {
                continue;
            };
            if !self.safe(&c.track, t0, buffer) {
                continue;
            }
            if self.has_escape(&c, t0, buffer) {
                let reason = if i == 0 {
                    reason
                } else {
                    StepReason::SafetyOverride {
                        wanted: Box::new(reason),
                    }
                };
                return Some((c, reason));
            }
            fallback.get_or_insert(c);
        }
        fallback.map(|c| {
            let same = (c.rudder_deg - rudder).abs() < 1e-12;
            let reason = if same {
                reason
            } else {
                StepReason::SafetyOverride {
                    wanted: Box::new(reason),
                }
            };
            (c, reason)
        })
    }

    /// A final partial cell whose track passes the destination, if one exists from this pose:
    /// among the cells that pass within the arrival tolerance (× [`ARRIVAL_FRACTION`]) the one
    /// with the smallest rudder angle, cut at its closest approach.
    pub(crate) fn try_arrival(&self, pose: &Pose, t0: f64, buffer: f64) -> Option<Step> {
        let dest = self.destination();
        let tol = ARRIVAL_FRACTION * self.scenario.destination.arrival_tolerance_m;
        if (dest - pose.point()).norm() > self.radius_m + tol {
            return None;
        }
        let lib = &self.library;
        let mut best: Option<(f64, WorldCell)> = None;
        for cell in lib.cells() {
            let Ok(w) = lib.generate(pose, cell.rudder_deg) else {
                continue;
            };
            let Some(dmin) = closest_approach_on_track(&w.track, &dest).map(|c| c.0) else {
                continue;
            };
            if dmin > tol {
                continue;
            }
            let better = match &best {
                None => true,
                Some((bd, ..)) => cell.rudder_deg.abs() < bd.abs(),
            };
            if better {
                best = Some((cell.rudder_deg, w));
            }
        }
        let (_, w) = best?;
        let w = cut_at_closest_approach(w, &dest, tol)?;
        if !self.safe(&w.track, t0, buffer) {
            return None;
        }
        Some(self.step_from(&w, t0, StepReason::Arrival, true))
    }
}
