//! # cgtc-world — the world a plan is made in, and its exact checks
//!
//! The layer between the ship model and any planner. A [`Scenario`] (RON or JSON, positions in
//! metres or in latitude/longitude about an origin) says where the own ship starts, where it
//! goes, which circles and polygons (land, from the file or a GeoJSON chart) to keep out of and
//! which ships move where, with every setting a planner
//! reads. A [`World`] is built from it with no I/O: the keep-out discs with a spatial index, the
//! moving ships as functions of time, the own domain and the clearance; it answers the exact
//! safety questions every planner and every judge of a track asks — is this track clear of the
//! obstacles and of each ship's domain, how close does it come ([`Margins`]), where does a
//! straight run first enter a circle, from where is a point in clear view ([`sight`]). The
//! [`bounds`] give independent lower bounds of a path's length, and an outer bound of the
//! ship's reach that shows where no plan can exist ([`bounds::reach`]).
//!
//! Why a crate of its own: a user who wants to check the track of a planner of their own against
//! a scenario, or to read scenarios and convert latitude/longitude, should not compile a cell
//! library or a planner. This crate knows no planner and no cell library; it depends only on the
//! ship model (`cgtc-mmg`: the frame conversions, the track sample [`TrackPoint`], file reading,
//! and the turning test behind [`bounds::full_rudder_turn_radius_of`]).
//!
//! The modules are private and their public items re-exported here, except four toolkits a
//! user reaches into, each a public module whose doc says why: [`bounds`] (lower bounds of a
//! path's length, the reach bound), [`sight`] (lines of sight among circles), [`geo`] (the WGS84 tangent
//! plane) and [`land`] (polygon keep-outs: their edge grid and exact distances, for a user
//! checking a track of their own against a coastline).
//!
//! ```
//! use cgtc_world::{Scenario, World};
//!
//! let scenario = Scenario::from_ron(
//!     r#"(
//!         name: "a rock ahead",
//!         own_ship: (vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0),
//!         destination: (x_east_m: 0.0, y_north_m: 8000.0, arrival_tolerance_m: 300.0),
//!         obstacles: [(name: "rock", x_east_m: 100.0, y_north_m: 3000.0, radius_m: 300.0)],
//!     )"#,
//!     "in code",
//! )?;
//! use nalgebra::{Point2, Vector2};
//! // Own domain 600 m, index buckets of 600 m.
//! let world = World::new(&scenario, 600.0, 600.0);
//! let start = Point2::new(0.0, 0.0);
//! let goal = world.destination();
//! // Straight north (heading 0°) for 1600 s passes 100 m from the rock's centre: inside it.
//! assert!(!world.run_is_clear(&start, &goal, 0.0, 1600.0, 0.0, 0.0));
//! // 1 km to the west the way north is clear of the rock grown by the 50 m clearance.
//! let (west, north_west) = (Point2::new(-1000.0, 0.0), Point2::new(-1000.0, 8000.0));
//! assert!(world.run_is_clear(&west, &north_west, 0.0, 1600.0, 0.0, 0.0));
//! // A line of sight: the run north enters the grown rock (radius 350 m, centre 100 m east)
//! // where 100² + (3000 − s)² = 350², s = 3000 − √112 500 = 2664.590 m.
//! let grown = cgtc_world::Circle { center: Point2::new(100.0, 3000.0), radius_m: 350.0 };
//! let s = cgtc_world::sight::entry(&grown, &start, &Vector2::new(0.0, 1.0)).unwrap();
//! assert!((s - (3000.0 - 112_500f64.sqrt())).abs() < 1e-9);
//! # Ok::<(), cgtc_world::WorldError>(())
//! ```
//!
//! Dependencies: `cgtc-mmg`, `nalgebra` (geometry), `serde` + `ron` + `serde_json` (the
//! scenario format in its two spellings).
#![deny(missing_docs)]

pub mod bounds;
mod error;
pub mod geo;
mod geometry;
mod grid;
pub mod land;
mod scenario;
mod settings;
pub mod sight;
mod tangents;
mod walls;
mod world;

pub use cgtc_mmg::TrackPoint;
pub use error::WorldError;
pub use geo::{Ellipsoid, GeoError, GeoFrame, LatLon};
pub use geometry::{chord_allowance_m, closest_approach, segment_point_distance};
pub use scenario::{
    Behaviour, CourseChange, Destination, MovingShip, Obstacle, OwnShip, Polygon, Scenario,
    MAX_COORDINATE_M, MAX_POLYGON_VERTICES,
};
pub use settings::{
    ColregsSettings, Current, HeadingRule, PassageSettings, PlannerSettings, Relations,
    SearchSettings, SensingSettings, SimulationSettings, DEFAULT_MAX_SHIP_SPEED_MPS,
    DEFAULT_TURN_PENALTY_RATIO, MAX_CURRENT_MPS, MAX_SHIP_SPEED_LIMIT_MPS,
};
pub use sight::Circle;
pub use walls::{walling_group, WALL_CHECK_MAX_DISCS};
pub use world::{
    track_length_m, Disc, Margins, Target, World, POINT_ROUNDING_M, SAMPLE_ALONG_TRACK_ALLOWANCE_M,
};
