//! Steps, plan-wide summaries and the plans of an attempt (before their audit).

use cgtc_cells::WorldCell;
use nalgebra::Point2;

use super::Planner;
use crate::plan::{Plan, Status, Step, StepReason, Summary};
use crate::world::track_length_m;

impl Planner {
    /// A plan of these steps (summary filled in, no audit yet).
    pub(crate) fn finish_plan(&self, steps: Vec<Step>, status: Status, reason: String) -> Plan {
        Plan {
            scenario: self.scenario.name.clone(),
            vessel: self.vessel.name.clone(),
            status,
            reason,
            summary: self.summary(&steps),
            steps,
            audit: None,
            plan_time_us: 0,
            audit_time_us: 0,
            attempts: Vec::new(),
            checking_helm_gain_s: self.library.settings.checking_helm_gain_s,
            encounters: Vec::new(),
            search: None,
        }
    }

    pub(crate) fn step_from(
        &self,
        cell: &WorldCell,
        t0: f64,
        reason: StepReason,
        partial: bool,
    ) -> Step {
        Step {
            rudder_deg: cell.rudder_deg,
            heading_change_deg: cell.end.heading_deg - cell.start.heading_deg,
            central_angle_deg: cell.central_angle_deg,
            start: cell.start,
            end: cell.end,
            start_t_s: t0,
            command_t_s: t0,
            end_t_s: t0 + cell.duration_s,
            release_t_s: t0 + cell.release_s,
            partial,
            reason,
            track: cell
                .track
                .iter()
                .map(|p| [t0 + p[0], p[1], p[2], p[3], p[4]])
                .collect(),
        }
    }

    /// Plan-wide figures of a list of steps.
    pub fn summary(&self, steps: &[Step]) -> Summary {
        let thr = self.scenario.settings.steering_threshold_deg;
        let mut distance = 0.0;
        let mut clear = vec![f64::INFINITY; self.scenario.obstacles.len()];
        let mut dist = vec![f64::INFINITY; self.scenario.ships.len()];
        for s in steps {
            distance += track_length_m(&s.track);
            for p in &s.track {
                let here = Point2::new(p[1], p[2]);
                for (k, ob) in self.scenario.obstacles.iter().enumerate() {
                    clear[k] = clear[k]
                        .min((here - Point2::new(ob.x_east_m, ob.y_north_m)).norm() - ob.radius_m);
                }
                for (j, d) in dist.iter_mut().enumerate() {
                    *d = d.min((here - self.ship_at(j, p[0]).0).norm());
                }
            }
        }
        let end = steps.last().map_or(
            Point2::new(
                self.scenario.own_ship.x_east_m,
                self.scenario.own_ship.y_north_m,
            ),
            |s| s.end.point(),
        );
        Summary {
            distance_m: distance,
            time_s: steps.last().map_or(0.0, |s| s.end_t_s),
            steering_count: steps.iter().filter(|s| s.rudder_deg.abs() >= thr).count(),
            // `+ 0.0` turns the empty sum's −0 into 0.
            steering_cost_deg: steps.iter().map(|s| s.rudder_deg.abs()).sum::<f64>() + 0.0,
            total_heading_change_deg: steps
                .iter()
                .map(|s| s.heading_change_deg.abs())
                .sum::<f64>()
                + 0.0,
            min_clearance_per_obstacle_m: clear,
            min_distance_per_ship_m: dist,
            final_distance_m: (self.destination() - end).norm(),
        }
    }
}
