//! One sample of a track in the world frame: the named type every layer above passes around (the
//! cells, the world's checks, the COLREGs judge, the planners). It lives here, at the bottom, so that
//! a crate that judges or checks tracks needs no cell library.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// One sample of a laid cell's or a plan's track, in the world frame (x east, y north, headings
/// clockwise from north).
///
/// Written to files as the array `[t_s, x_east_m, y_north_m, heading_deg, rudder_deg]`, the
/// order of the fields, so plan files stay compact and readable by any JSON tool.
///
/// ```
/// use cgtc_mmg::TrackPoint;
/// let p = TrackPoint::new(12.5, 100.0, -40.0, 30.0, -5.0);
/// assert_eq!(p.to_array(), [12.5, 100.0, -40.0, 30.0, -5.0]);
/// assert_eq!(TrackPoint::from(p.to_array()), p);
/// assert_eq!(p.point(), nalgebra::Point2::new(100.0, -40.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 5]", into = "[f64; 5]")]
pub struct TrackPoint {
    /// Time (s): from the cell's start for a laid cell, absolute for a plan's step.
    pub t_s: f64,
    /// East (m).
    pub x_east_m: f64,
    /// North (m).
    pub y_north_m: f64,
    /// Heading, clockwise from north (deg).
    pub heading_deg: f64,
    /// Rudder angle, positive to starboard (deg).
    pub rudder_deg: f64,
}

impl TrackPoint {
    /// A sample from its five values.
    pub const fn new(
        t_s: f64,
        x_east_m: f64,
        y_north_m: f64,
        heading_deg: f64,
        rudder_deg: f64,
    ) -> Self {
        TrackPoint {
            t_s,
            x_east_m,
            y_north_m,
            heading_deg,
            rudder_deg,
        }
    }

    /// The position as a point.
    pub fn point(&self) -> Point2<f64> {
        Point2::new(self.x_east_m, self.y_north_m)
    }

    /// The same sample `dt_s` later in time (a cell's sample made absolute).
    pub fn shifted_in_time(self, dt_s: f64) -> Self {
        TrackPoint {
            t_s: self.t_s + dt_s,
            ..self
        }
    }

    /// The five values in file order.
    pub const fn to_array(self) -> [f64; 5] {
        [
            self.t_s,
            self.x_east_m,
            self.y_north_m,
            self.heading_deg,
            self.rudder_deg,
        ]
    }

    /// Distance to another sample's position (m).
    pub fn distance_m(&self, other: &TrackPoint) -> f64 {
        ((self.x_east_m - other.x_east_m).powi(2) + (self.y_north_m - other.y_north_m).powi(2))
            .sqrt()
    }
}

impl From<[f64; 5]> for TrackPoint {
    fn from([t_s, x_east_m, y_north_m, heading_deg, rudder_deg]: [f64; 5]) -> Self {
        TrackPoint::new(t_s, x_east_m, y_north_m, heading_deg, rudder_deg)
    }
}

impl From<TrackPoint> for [f64; 5] {
    fn from(p: TrackPoint) -> Self {
        p.to_array()
    }
}
