//! The world a plan is made in, built from a [`Scenario`] with no I/O: keep-out discs, the moving
//! ships as straight lines in time, the destination, the own domain and the clearance, and the
//! exact safety checks every planner and the audit share.
//!
//! Exactness: a track is a polyline in time (samples `(t, x, y, heading, rudder)`). Between two
//! samples the own ship is taken to move linearly in time; a moving ship moves linearly too, so
//! their distance on each segment is the square root of a quadratic in t whose minimum is found
//! in closed form ([`closest_approach`]). Obstacles are measured by the point-to-segment distance
//! ([`segment_point_distance`]). No verdict rests on a sampled minimum. The real track bulges
//! off its chord between two samples by at most the sagitta of the arc through them, which
//! [`chord_allowance_m`] computes from the heading change and adds to every required distance,
//! so a "clear" answer holds for the curved track too.
//!
//! Polygons (`crate::land`) are kept out of by the clearance as the discs are: a track's first
//! point outside every polygon and every segment the clearance (plus its chord allowance) from
//! every edge, exactly per segment pair.
//!
//! A uniform grid over the obstacle discs (bucket = the cell radius R) keeps crowded water cheap:
//! a piece of track is measured only against the discs whose buckets its bounding box touches.
//! A uniform grid rather than an R-tree (`rstar`): the discs of one scenario are of one scale and
//! a query box is about one bucket, so a grid answers in O(1) with no dependency.

use cgtc_mmg::frame::{deg_to_rad, heading_unit};
use cgtc_mmg::TrackPoint;
use nalgebra::{Point2, Vector2};

pub use crate::geometry::SAMPLE_ALONG_TRACK_ALLOWANCE_M;
use crate::geometry::{chord_allowance_m, closest_approach, segment_point_distance};
use crate::geometry::{segments, Segment};
use crate::scenario::{MovingShip, Scenario};

mod checks;
mod index;
mod margins;

pub use checks::POINT_ROUNDING_M;
use index::DiscIndex;
pub use margins::Margins;

/// Length of a track's polyline (m).
pub fn track_length_m(track: &[TrackPoint]) -> f64 {
    track
        .windows(2)
        .map(|w| {
            ((w[1].x_east_m - w[0].x_east_m).powi(2) + (w[1].y_north_m - w[0].y_north_m).powi(2))
                .sqrt()
        })
        .sum()
}

/// A keep-out disc (a static obstacle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Centre (m, east/north).
    pub center: Point2<f64>,
    /// Radius of the obstacle itself (m); the clearance is added by the checks.
    pub radius_m: f64,
}

/// A moving ship on a constant course and speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Position at t = 0 (m).
    pub start: Point2<f64>,
    /// Velocity (m/s, east/north).
    pub velocity: Vector2<f64>,
    /// Course (deg, clockwise from north).
    pub course_deg: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Its domain radius (m).
    pub domain_radius_m: f64,
}

impl From<&MovingShip> for Target {
    fn from(s: &MovingShip) -> Target {
        Target {
            start: Point2::new(s.x_east_m, s.y_north_m),
            velocity: heading_unit(deg_to_rad(s.course_deg)) * s.speed_mps,
            course_deg: s.course_deg,
            speed_mps: s.speed_mps,
            domain_radius_m: s.domain_radius_m,
        }
    }
}

impl Target {
    /// Where the ship is at `t_s`.
    pub fn position_at(&self, t_s: f64) -> Point2<f64> {
        self.start + self.velocity * t_s
    }
}

/// The world of one scenario.
#[derive(Debug, Clone)]
pub struct World {
    discs: Vec<Disc>,
    ships: Vec<Target>,
    destination: Point2<f64>,
    arrival_tolerance_m: f64,
    own_domain_m: f64,
    clearance_m: f64,
    index: DiscIndex,
    land: crate::land::Land,
}

impl World {
    /// The world of `scenario`, with the own domain radius and the index bucket size (m; the
    /// cell radius R is a good one).
    pub fn new(scenario: &Scenario, own_domain_m: f64, bucket_m: f64) -> World {
        let discs: Vec<Disc> = scenario
            .obstacles
            .iter()
            .map(|o| Disc {
                center: Point2::new(o.x_east_m, o.y_north_m),
                radius_m: o.radius_m,
            })
            .collect();
        let ships = scenario.ships.iter().map(Target::from).collect();
        let clearance_m = scenario.settings.clearance_m;
        let bucket_m = if bucket_m.is_finite() && bucket_m > 0.0 {
            bucket_m
        } else {
            1000.0
        };
        let index = DiscIndex::new(&discs, clearance_m, bucket_m);
        let rings: Vec<_> = scenario
            .polygons
            .iter()
            .map(crate::scenario::Polygon::rings)
            .collect();
        let land = crate::land::Land::new(&rings, bucket_m);
        World {
            discs,
            ships,
            destination: Point2::new(
                scenario.destination.x_east_m,
                scenario.destination.y_north_m,
            ),
            arrival_tolerance_m: scenario.destination.arrival_tolerance_m,
            own_domain_m,
            clearance_m,
            index,
            land,
        }
    }

    /// The polygon keep-outs with their edges indexed.
    pub fn land(&self) -> &crate::land::Land {
        &self.land
    }

    /// The obstacles whose clearance-grown discs may reach the box `lo`–`hi` grown by `pad_m`,
    /// in ascending index order.
    pub fn obstacles_near(&self, lo: &Point2<f64>, hi: &Point2<f64>, pad_m: f64) -> Vec<usize> {
        let mut out = Vec::new();
        self.index.all_near(lo, hi, pad_m, |k| {
            out.push(k);
            true
        });
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The obstacle discs.
    pub fn discs(&self) -> &[Disc] {
        &self.discs
    }

    /// The moving ships.
    pub fn ships(&self) -> &[Target] {
        &self.ships
    }

    /// The destination.
    pub fn destination(&self) -> Point2<f64> {
        self.destination
    }

    /// The arrival tolerance (m).
    pub fn arrival_tolerance_m(&self) -> f64 {
        self.arrival_tolerance_m
    }

    /// The own ship's domain radius (m).
    pub fn own_domain_m(&self) -> f64 {
        self.own_domain_m
    }

    /// The clearance kept outside every obstacle circle (m).
    pub fn clearance_m(&self) -> f64 {
        self.clearance_m
    }

    /// The distance the own ship must keep from ship `j` (m): the sum of the two domains.
    pub fn domain_sum_m(&self, j: usize) -> f64 {
        self.own_domain_m + self.ships.get(j).map_or(0.0, |s| s.domain_radius_m)
    }
}

#[cfg(test)]
mod tests;
