//! A pose in the world frame with the state the ship carries there, and the cell frame at a
//! pose: what a cell is laid at. Below the cells, the splicing and the generator, which all
//! take poses.

use cgtc_mmg::frame::{deg_to_rad, heading_unit};
use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::carry::Carry;

/// A pose in the world frame, with the state the ship is in there relative to steady straight
/// running ([`Carry`]): steady at a start, a cell's end state at a cell's end. A cell laid at a
/// pose starts from that state ([`Cell::lay_at`], [`CellLibrary::generate`]), so cells laid end
/// to end sail as one continuous run of their rudder orders, to first order in the residuals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// East (m).
    pub x_east_m: f64,
    /// North (m).
    pub y_north_m: f64,
    /// Heading, clockwise from north (deg).
    pub heading_deg: f64,
    /// The state carried from the cell that ended here (not written: a plan's poses are for
    /// reading, and a pose read back starts steady).
    #[serde(skip)]
    pub carry: Carry,
    /// The water's velocity over ground the ship sails in (m/s, east and north; zero in still
    /// water): a cell laid at this pose is its track through the water plus the current times
    /// the time since the cell's start, and its end pose carries the same current on. Exact
    /// for a uniform steady current (the water's frame is inertial and the hull's forces
    /// depend only on the velocity through the water). Not written: set by the planner from
    /// its scenario.
    #[serde(skip)]
    pub current_mps: [f64; 2],
}

impl Pose {
    /// A pose in steady straight running.
    pub fn new(x_east_m: f64, y_north_m: f64, heading_deg: f64) -> Pose {
        Pose {
            x_east_m,
            y_north_m,
            heading_deg,
            carry: Carry::STEADY,
            current_mps: [0.0; 2],
        }
    }

    /// This pose in a current of `current_mps` (east, north; m/s).
    pub fn in_current(self, current_mps: [f64; 2]) -> Pose {
        Pose {
            current_mps,
            ..self
        }
    }

    /// Where the water carries a point of this pose's cell after `t_s` seconds (m, east and
    /// north): the current times the time, zero in still water.
    pub fn drift_m(&self, t_s: f64) -> Vector2<f64> {
        Vector2::new(self.current_mps[0] * t_s, self.current_mps[1] * t_s)
    }

    /// In still water (no current).
    pub fn is_still(&self) -> bool {
        self.current_mps == [0.0; 2]
    }

    /// The position as a point.
    pub fn point(&self) -> Point2<f64> {
        Point2::new(self.x_east_m, self.y_north_m)
    }

    /// Maps a point of the cell frame (start at the origin heading north) into the world.
    pub fn to_world(&self, x_m: f64, y_m: f64) -> Point2<f64> {
        self.axes().to_world(x_m, y_m)
    }

    /// The cell frame at this pose, its axes formed once: for a caller that maps many points
    /// from one pose (the same numbers as [`Self::to_world`]).
    pub fn axes(&self) -> Axes {
        // The cell frame's north axis becomes the heading; its east axis the starboard side.
        let fwd = heading_unit(deg_to_rad(self.heading_deg));
        Axes {
            origin: self.point(),
            fwd,
            stbd: Vector2::new(fwd.y, -fwd.x),
        }
    }
}

/// A pose's cell frame in the world: its origin, forward (heading) and starboard unit vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    origin: Point2<f64>,
    fwd: Vector2<f64>,
    stbd: Vector2<f64>,
}

impl Axes {
    /// Maps a point of the cell frame into the world, as [`Pose::to_world`].
    pub fn to_world(&self, x_m: f64, y_m: f64) -> Point2<f64> {
        self.origin + self.fwd * y_m + self.stbd * x_m
    }
}
