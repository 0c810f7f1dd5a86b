//! The scenario format (RON): own ship, destination, static obstacles, moving ships, settings.
//! Documented in `docs/scenario-format.md`; loading validates everything and names the field.

use serde::{Deserialize, Serialize};

use std::path::Path;

use crate::error::WorldError;
use crate::settings::{PlannerSettings, MAX_SHIP_SPEED_LIMIT_MPS};

mod behaviour;
mod chart;
mod check;
mod geo;
mod polygons;
pub use polygons::MAX_POLYGON_VERTICES;

pub use behaviour::{Behaviour, CourseChange};
use check::Check;

/// A planning problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name.
    pub name: String,
    /// What the scenario shows.
    #[serde(default)]
    pub description: String,
    /// The geographic origin of the east-north plane (WGS84). With one, positions may be given
    /// in latitude/longitude (they are converted when the scenario is read, so a `Scenario` is
    /// always metric) and outputs such as GeoJSON are written in WGS84. See [`crate::GeoFrame`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<crate::geo::LatLon>,
    /// The own ship.
    pub own_ship: OwnShip,
    /// Where to go.
    pub destination: Destination,
    /// Static obstacles (circles to keep out of).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Polygon keep-outs (land, islands, shoals, harbour walls), kept out of by the clearance
    /// as the circles are. Not written when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub polygons: Vec<Polygon>,
    /// Other ships on constant course and speed.
    #[serde(default)]
    pub ships: Vec<MovingShip>,
    /// Planner settings.
    #[serde(default)]
    pub settings: PlannerSettings,
}

/// The own ship at the start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OwnShip {
    /// Bundled vessel name or vessel file.
    pub vessel: String,
    /// Start east (m).
    pub x_east_m: f64,
    /// Start north (m).
    pub y_north_m: f64,
    /// Start heading, clockwise from north (deg).
    pub heading_deg: f64,
    /// Speed (m/s); must be the cell library's speed. Omitted: the library's speed.
    #[serde(default)]
    pub speed_mps: Option<f64>,
    /// Ship-domain radius (m); the circle grid radius of the library by default.
    #[serde(default)]
    pub domain_radius_m: Option<f64>,
}

/// The destination.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Destination {
    /// East (m).
    pub x_east_m: f64,
    /// North (m).
    pub y_north_m: f64,
    /// The plan has arrived when the track passes within this distance (m).
    pub arrival_tolerance_m: f64,
}

/// A static obstacle: a circle the track must keep out of (by the clearance).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Name for reports.
    #[serde(default)]
    pub name: String,
    /// Centre east (m).
    pub x_east_m: f64,
    /// Centre north (m).
    pub y_north_m: f64,
    /// Radius (m).
    pub radius_m: f64,
}

/// A polygon keep-out: an outer ring and any holes, in metres (x east, y north), each ring at
/// least three vertices, simple (no edge crosses another), the first vertex not repeated at the
/// end (a closed ring, as GeoJSON writes it, is opened when read). Inside is by the even-odd
/// rule: a hole is water.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Polygon {
    /// Name for reports.
    #[serde(default)]
    pub name: String,
    /// The outer ring's vertices (m, east and north).
    pub points: Vec<(f64, f64)>,
    /// Holes (rings of water inside the outer ring). Not written when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub holes: Vec<Vec<(f64, f64)>>,
}

impl Polygon {
    /// The rings as points, the outer first.
    pub fn rings(&self) -> Vec<Vec<nalgebra::Point2<f64>>> {
        std::iter::once(&self.points)
            .chain(&self.holes)
            .map(|r| {
                r.iter()
                    .map(|&(x, y)| nalgebra::Point2::new(x, y))
                    .collect()
            })
            .collect()
    }
}

/// Another ship on a constant course and speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingShip {
    /// Name for reports.
    #[serde(default)]
    pub name: String,
    /// Position east at t = 0 (m).
    pub x_east_m: f64,
    /// Position north at t = 0 (m).
    pub y_north_m: f64,
    /// Course, clockwise from north (deg).
    pub course_deg: f64,
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Ship-domain radius (m).
    pub domain_radius_m: f64,
    /// How the ship behaves in the closed loop (`cgtc-sim`); default [`Behaviour::Straight`].
    /// The planners predict every ship on its present course and speed whatever its
    /// behaviour: a behaviour is what the ship does, not what the own ship knows.
    #[serde(default, skip_serializing_if = "Behaviour::is_straight")]
    pub behaviour: Behaviour,
}

/// Largest coordinate magnitude accepted (m): 10 000 km, a quarter of the Earth's circumference.
/// A flat-water local planner has no business beyond it, and the bound keeps grid indices and
/// time sums far from overflow.
pub const MAX_COORDINATE_M: f64 = 1.0e7;

impl Scenario {
    /// A scenario in free water: the own ship (bundled vessel or vessel file `vessel`, its
    /// service speed and default domain) at the origin heading `heading_deg`, the destination
    /// at `destination_m` (x east, y north) with a 300 m arrival tolerance, no obstacles, no
    /// ships, default settings. Add obstacles and ships to the fields; validate with
    /// [`Scenario::validate`] before planning.
    ///
    /// ```
    /// let s = cgtc_world::Scenario::free_water("paper-usv", 90.0, (8000.0, 0.0));
    /// s.validate("example").expect("a valid scenario");
    /// assert_eq!(s.destination.x_east_m, 8000.0);
    /// ```
    pub fn free_water(vessel: &str, heading_deg: f64, destination_m: (f64, f64)) -> Scenario {
        Scenario {
            name: "free water".into(),
            description: String::new(),
            origin: None,
            own_ship: OwnShip {
                vessel: vessel.into(),
                x_east_m: 0.0,
                y_north_m: 0.0,
                heading_deg,
                speed_mps: None,
                domain_radius_m: None,
            },
            destination: Destination {
                x_east_m: destination_m.0,
                y_north_m: destination_m.1,
                arrival_tolerance_m: 300.0,
            },
            obstacles: Vec::new(),
            polygons: Vec::new(),
            ships: Vec::new(),
            settings: PlannerSettings::default(),
        }
    }

    /// Parses and validates a scenario; `origin` names it in errors. A chart
    /// (`settings.chart`) is read relative to the working directory.
    pub fn from_ron(text: &str, origin: &str) -> Result<Scenario, WorldError> {
        Self::from_ron_at(text, origin, Path::new("."))
    }

    /// [`Scenario::from_ron`] with a chart (`settings.chart`) read relative to `base`.
    pub fn from_ron_at(text: &str, origin: &str, base: &Path) -> Result<Scenario, WorldError> {
        let s: geo::RawScenario = ron::from_str(text).map_err(|e| {
            // RON's words for a bare value where an option is declared do not say what to write.
            let hint = if e.to_string().contains("Expected option") {
                " (this field is optional: write Some(value), e.g. Some(600.0), or None)"
            } else {
                ""
            };
            WorldError::Parse {
                origin: origin.to_string(),
                source: Box::new(e),
                hint,
            }
        })?;
        s.finish(origin, base)
    }

    /// Parses and validates a scenario written as JSON (the same fields as the RON format; what
    /// the Python package passes); `origin` names it in errors.
    pub fn from_json(text: &str, origin: &str) -> Result<Scenario, WorldError> {
        let s: geo::RawScenario = serde_json::from_str(text).map_err(|e| WorldError::Json {
            origin: origin.to_string(),
            source: std::sync::Arc::new(e),
        })?;
        s.finish(origin, Path::new("."))
    }

    /// The scenario as JSON (the same fields as the RON format, positions in metres).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Reads a scenario file.
    pub fn load(path: &std::path::Path) -> Result<Scenario, WorldError> {
        let origin = path.display().to_string();
        let text = cgtc_mmg::read_text_file(path, cgtc_mmg::MAX_INPUT_FILE_BYTES)
            .map_err(cgtc_mmg::MmgError::from)?;
        // A chart is read relative to the scenario file's folder.
        let base = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        Self::from_ron_at(&text, &origin, base)
    }

    /// The scenario as pretty RON.
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new().struct_names(true);
        ron::ser::to_string_pretty(self, config).unwrap_or_default()
    }

    /// Field-by-field checks, then the geometric consistency checks that need no cell library.
    pub fn validate(&self, origin: &str) -> Result<(), WorldError> {
        // Bounds on what a scenario may hold (docs/scenario-format.md says what each protects):
        // angles beyond ten turns are typing mistakes whose normalisation loses all precision
        // (45·2³¹° reads as 315°, 1e14° has no fractional degrees left); the counts bound
        // memory and the per-cell safety checks.
        const MAX_ANGLE_DEG: f64 = 3600.0;
        const MAX_OBSTACLES: usize = 10_000;
        const MAX_POLYGONS: usize = 10_000;
        const MAX_SHIPS: usize = 1_000;
        let c = Check { origin };
        let angle = |field: &str, v: f64| -> Result<(), WorldError> {
            c.finite(field.to_string(), v)?;
            if v.abs() <= MAX_ANGLE_DEG {
                Ok(())
            } else {
                Err(c.err(field.to_string(), v, "must be within ±3600° (ten turns)"))
            }
        };
        for (field, n, max) in [
            ("obstacles", self.obstacles.len(), MAX_OBSTACLES),
            ("polygons", self.polygons.len(), MAX_POLYGONS),
            ("ships", self.ships.len(), MAX_SHIPS),
        ] {
            if n > max {
                return Err(c.err(
                    field.to_string(),
                    n as f64,
                    &format!("too many: at most {max}"),
                ));
            }
        }
        angle("own_ship.heading_deg", self.own_ship.heading_deg)?;
        for (i, sh) in self.ships.iter().enumerate() {
            angle(&format!("ships[{i}].course_deg"), sh.course_deg)?;
        }
        let o = &self.own_ship;
        c.coordinate("own_ship.x_east_m".into(), o.x_east_m)?;
        c.coordinate("own_ship.y_north_m".into(), o.y_north_m)?;
        c.finite("own_ship.heading_deg".into(), o.heading_deg)?;
        if let Some(v) = o.speed_mps {
            c.positive("own_ship.speed_mps".into(), v)?;
        }
        if let Some(r) = o.domain_radius_m {
            c.positive("own_ship.domain_radius_m".into(), r)?;
        }
        let d = &self.destination;
        c.coordinate("destination.x_east_m".into(), d.x_east_m)?;
        c.coordinate("destination.y_north_m".into(), d.y_north_m)?;
        c.positive(
            "destination.arrival_tolerance_m".into(),
            d.arrival_tolerance_m,
        )?;
        for (i, ob) in self.obstacles.iter().enumerate() {
            c.coordinate(format!("obstacles[{i}].x_east_m"), ob.x_east_m)?;
            c.coordinate(format!("obstacles[{i}].y_north_m"), ob.y_north_m)?;
            c.positive(format!("obstacles[{i}].radius_m"), ob.radius_m)?;
            c.coordinate(format!("obstacles[{i}].radius_m"), ob.radius_m)?;
        }
        polygons::check_fields(&c, &self.polygons)?;
        for (i, sh) in self.ships.iter().enumerate() {
            c.coordinate(format!("ships[{i}].x_east_m"), sh.x_east_m)?;
            c.coordinate(format!("ships[{i}].y_north_m"), sh.y_north_m)?;
            c.finite(format!("ships[{i}].course_deg"), sh.course_deg)?;
            c.non_negative(format!("ships[{i}].speed_mps"), sh.speed_mps)?;
            if sh.speed_mps > self.settings.max_ship_speed_mps {
                return Err(c.err(
                    format!("ships[{i}].speed_mps"),
                    sh.speed_mps,
                    &format!(
                        "must be at most settings.max_ship_speed_mps ({} m/s; a value in knots or km/h by mistake?); raise that setting for a faster craft",
                        self.settings.max_ship_speed_mps
                    ),
                ));
            }
            c.positive(format!("ships[{i}].domain_radius_m"), sh.domain_radius_m)?;
            c.coordinate(format!("ships[{i}].domain_radius_m"), sh.domain_radius_m)?;
            sh.behaviour
                .check(&c, i, self.settings.max_ship_speed_mps)?;
        }
        let st = &self.settings;
        c.non_negative("settings.clearance_m".into(), st.clearance_m)?;
        c.non_negative(
            "settings.steering_threshold_deg".into(),
            st.steering_threshold_deg,
        )?;
        c.non_negative("settings.turn_penalty_ratio".into(), st.turn_penalty_ratio)?;
        if st.turn_penalty_ratio > 1000.0 {
            return Err(c.err(
                "settings.turn_penalty_ratio".into(),
                st.turn_penalty_ratio,
                "must be at most 1000 (a turn worth more than 1000 cell radii of distance)",
            ));
        }
        if !(st.max_ship_speed_mps > 0.0 && st.max_ship_speed_mps <= MAX_SHIP_SPEED_LIMIT_MPS) {
            return Err(c.err(
                "settings.max_ship_speed_mps".into(),
                st.max_ship_speed_mps,
                &format!("must be above 0 and at most {MAX_SHIP_SPEED_LIMIT_MPS} m/s"),
            ));
        }
        if st.max_plan_time_ms == 0 || st.max_plan_time_ms > 3_600_000 {
            return Err(c.err(
                "settings.max_plan_time_ms".into(),
                st.max_plan_time_ms as f64,
                "must be between 1 and 3600000 (one hour)",
            ));
        }
        if st.max_steps == 0 || st.max_steps > 100_000 {
            return Err(c.err(
                "settings.max_steps".into(),
                st.max_steps as f64,
                "must be between 1 and 100000",
            ));
        }
        for check in [
            st.search.check(),
            st.colregs.check(),
            st.simulation.check(),
            st.current.check(),
        ] {
            if let Err((field, value, requirement)) = check {
                return Err(c.err(field, value, &requirement));
            }
        }
        let infeasible = |message: String| WorldError::Infeasible {
            origin: origin.to_string(),
            message,
        };
        let label = |name: &str, i: usize, what: &str| {
            if name.is_empty() {
                format!("{what}[{i}]")
            } else {
                format!("{what}[{i}] `{name}`")
            }
        };
        let to_go = (d.x_east_m - o.x_east_m).hypot(d.y_north_m - o.y_north_m);
        if to_go <= d.arrival_tolerance_m {
            return Err(infeasible(format!(
                "the start is already within the arrival tolerance of the destination ({to_go:.1} m ≤ {} m): nothing to plan",
                d.arrival_tolerance_m
            )));
        }
        for (i, ob) in self.obstacles.iter().enumerate() {
            let keep = ob.radius_m + st.clearance_m;
            let ds =
                ((o.x_east_m - ob.x_east_m).powi(2) + (o.y_north_m - ob.y_north_m).powi(2)).sqrt();
            if ds < keep {
                return Err(infeasible(format!(
                    "the start ({}, {}) is inside {} (centre ({}, {}), radius {} m + clearance {} m): distance {ds:.1} m",
                    o.x_east_m, o.y_north_m, label(&ob.name, i, "obstacles"), ob.x_east_m, ob.y_north_m, ob.radius_m, st.clearance_m
                )));
            }
            let dd =
                ((d.x_east_m - ob.x_east_m).powi(2) + (d.y_north_m - ob.y_north_m).powi(2)).sqrt();
            if dd < keep {
                return Err(infeasible(format!(
                    "the destination ({}, {}) is inside {} (radius {} m + clearance {} m): distance {dd:.1} m",
                    d.x_east_m, d.y_north_m, label(&ob.name, i, "obstacles"), ob.radius_m, st.clearance_m
                )));
            }
        }
        polygons::check_ends(self, &infeasible)?;
        let grown: Vec<crate::sight::Circle> = self
            .obstacles
            .iter()
            .map(|ob| crate::sight::Circle {
                center: nalgebra::Point2::new(ob.x_east_m, ob.y_north_m),
                radius_m: ob.radius_m + st.clearance_m,
            })
            .collect();
        if let Some(group) = crate::walls::walling_group(
            &nalgebra::Point2::new(o.x_east_m, o.y_north_m),
            &nalgebra::Point2::new(d.x_east_m, d.y_north_m),
            d.arrival_tolerance_m,
            &grown,
        ) {
            let names: Vec<String> = group
                .iter()
                .take(6)
                .map(|&i| label(&self.obstacles[i].name, i, "obstacles"))
                .collect();
            let more = group.len().saturating_sub(names.len());
            return Err(infeasible(format!(
                "the destination cannot be reached: {} overlapping obstacles ({}{}), grown by the clearance {} m, wall it off from the start",
                group.len(),
                names.join(", "),
                if more > 0 { format!(" and {more} more") } else { String::new() },
                st.clearance_m
            )));
        }
        Ok(())
    }
}
