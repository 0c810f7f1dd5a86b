//! Toward the destination: eq. 8 solved for the cell that ends looking at it, and the rudder
//! angle of a heading change through the relational functions.

use cgtc_cells::Pose;
use cgtc_fit::find_root;
use cgtc_mmg::frame::{deg_to_rad, rad_to_deg, wrap_180_deg};

use super::geometry::{bearing_deg, heading_root};
use super::PlanContext;
use crate::plan::{Side, StepReason};
use cgtc_world::Relations;

impl PlanContext {
    /// The heading (deg) that makes good the course over ground `course_deg` in the plan's
    /// current: with the water's velocity c split along the course (c_a) and to its starboard
    /// side (c_x), the ship steers sin(ψ − χ) = −c_x / U off the course χ, the drift angle,
    /// and makes good U cos(ψ − χ) + c_a > 0 along it (the current is below half the ship's
    /// speed, [`PlanContext::new`]). In still water the course itself, bit for bit.
    pub(crate) fn heading_making_good(&self, course_deg: f64) -> f64 {
        let [ce, cn] = self.current_mps();
        if ce == 0.0 && cn == 0.0 {
            return course_deg;
        }
        let chi = deg_to_rad(course_deg);
        // The starboard normal of a course clockwise from north: (cos χ, −sin χ).
        let c_x = ce * chi.cos() - cn * chi.sin();
        course_deg - rad_to_deg((c_x / self.speed_mps).clamp(-1.0, 1.0).asin())
    }

    /// Rudder angle for a relative heading change, through δ(θ); beyond the library's range the
    /// largest cell on that side.
    pub(crate) fn rudder_for_heading(&self, rel_deg: f64) -> (f64, Option<Side>) {
        let lib = &self.library;
        let (lo, hi) = lib.heading_range_deg();
        if rel_deg >= hi {
            (lib.rudder_max_deg(), Some(Side::Starboard))
        } else if rel_deg <= lo {
            (lib.rudder_min_deg(), Some(Side::Port))
        } else {
            let d = match self.scenario.settings.relations {
                Relations::Fitted => lib.fits().delta_of_theta.eval(rel_deg),
                Relations::Cells => match self.angles.rudder_for_heading_change(rel_deg) {
                    Some(d) => d,
                    None => find_root(
                        |d| self.angles.angles(d).map_or(f64::NAN, |(t, _)| t - rel_deg),
                        lib.rudder_min_deg(),
                        lib.rudder_max_deg(),
                        1e-9,
                    )
                    .unwrap_or_else(|_| lib.fits().delta_of_theta.eval(rel_deg)),
                },
            };
            (d.clamp(lib.rudder_min_deg(), lib.rudder_max_deg()), None)
        }
    }

    /// [`Self::rudder_for_heading`] for a cell laid at `pose`: the heading change the state the
    /// pose carries adds (a few hundredths of a degree after a turn) is taken off the target
    /// once, at the first rudder's sensitivity, so the cell ends on the heading asked for.
    pub(crate) fn rudder_for_heading_at(&self, pose: &Pose, rel_deg: f64) -> (f64, Option<Side>) {
        let first = self.rudder_for_heading(rel_deg);
        if pose.carry == cgtc_cells::Carry::STEADY || first.1.is_some() {
            return first;
        }
        match self
            .library
            .carried_heading_change_deg(first.0, &pose.carry)
        {
            Ok(extra) if extra.is_finite() => self.rudder_for_heading(rel_deg - extra),
            _ => first,
        }
    }

    /// Eq. 8 solved on the cells themselves: the rudder angle δ whose cell ends at T(α(δ))
    /// looking at the destination with its end heading θ(δ); returns (δ, θ).
    fn goal_rudder_exact(&self, pose: &Pose) -> Option<(f64, f64)> {
        let lib = &self.library;
        let dest = self.destination();
        if !pose.is_still() {
            // In a current the cell's end over ground (drifted by the current over the cell's
            // duration) should look at the destination with the heading that makes good the
            // course there.
            let g = |d: f64| match lib.generate_end(pose, d) {
                Ok((end, _)) => {
                    let want = self.heading_making_good(bearing_deg(&end.point(), &dest));
                    wrap_180_deg(end.heading_deg - want)
                }
                Err(_) => f64::NAN,
            };
            let root = heading_root(g, lib.rudder_min_deg(), lib.rudder_max_deg())?;
            return Some((root, self.angles.angles(root).map_or(f64::NAN, |x| x.0)));
        }
        let r = self.radius_m;
        let axes = pose.axes();
        let g = |d: f64| {
            let Some((theta, a)) = self.angles.angles(d) else {
                return f64::NAN;
            };
            let t = axes.to_world(r * deg_to_rad(a).sin(), r * deg_to_rad(a).cos());
            theta - wrap_180_deg(bearing_deg(&t, &dest) - pose.heading_deg)
        };
        let root = heading_root(g, lib.rudder_min_deg(), lib.rudder_max_deg())?;
        Some((root, self.angles.angles(root).map_or(f64::NAN, |x| x.0)))
    }

    /// Eq. 8: the central angle α whose end point T(α) looks at the destination with the heading
    /// θ(α) the cell arrives with. `None` when no α in the library's range does.
    fn goal_alpha(&self, pose: &Pose) -> Option<f64> {
        let lib = &self.library;
        let f = &lib.fits().theta_of_alpha;
        let (a_lo, a_hi) = f.fit.domain;
        let dest = self.destination();
        let r = self.radius_m;
        let axes = pose.axes();
        let g = |a: f64| {
            let t = axes.to_world(r * deg_to_rad(a).sin(), r * deg_to_rad(a).cos());
            let want = wrap_180_deg(bearing_deg(&t, &dest) - pose.heading_deg);
            f.eval(a) - want
        };
        heading_root(g, a_lo, a_hi)
    }

    /// The free-water choice: (rudder, reason, heading the ship will have, world deg).
    pub(crate) fn goal_choice(&self, pose: &Pose) -> (f64, StepReason, f64) {
        let lib = &self.library;
        if self.scenario.settings.relations == Relations::Cells {
            if let Some((d, theta)) = self.goal_rudder_exact(pose) {
                return (d, StepReason::Goal, pose.heading_deg + theta);
            }
        } else if let Some(alpha) = self.goal_alpha(pose) {
            let d = lib
                .fits()
                .delta_of_alpha
                .eval(alpha)
                .clamp(lib.rudder_min_deg(), lib.rudder_max_deg());
            let theta = lib.fits().theta_of_alpha.eval(alpha);
            return (d, StepReason::Goal, pose.heading_deg + theta);
        }
        // The destination needs more than a cell's 90°: the largest cell on its side first.
        let rel = wrap_180_deg(bearing_deg(&pose.point(), &self.destination()) - pose.heading_deg);
        let (d, side) = if rel >= 0.0 {
            (lib.rudder_max_deg(), Side::Starboard)
        } else {
            (lib.rudder_min_deg(), Side::Port)
        };
        let theta = if rel >= 0.0 {
            lib.heading_range_deg().1
        } else {
            lib.heading_range_deg().0
        };
        (d, StepReason::MaxTurn { side }, pose.heading_deg + theta)
    }
}
