//! A plan as GeoJSON (RFC 7946), for QGIS and any map viewer: the planned track, the cell
//! ends, the obstacles, the moving ships' tracks and domains, the destination.
//!
//! With a scenario origin the coordinates are WGS84 longitude/latitude (through
//! [`cgtc_world::geo`]) and headings are true headings; without one they are the plane's east/north
//! metres, and the collection says so in a foreign member `cgtc_frame` (RFC 7946 §6.1), since
//! GeoJSON itself knows only WGS84. Circles (obstacles, domains, the arrival circle) are
//! polygons of [`CIRCLE_VERTICES`] vertices, counterclockwise as §3.1.6 asks. A plan whose
//! features cross the antimeridian is refused with an error: GeoJSON would need them split there
//! (§3.1.9), which this writer does not do.

use cgtc_cells::TrackPoint;
use serde_json::{json, Map, Value};

use crate::error::PlanError;
use crate::plan::Plan;
use cgtc_world::GeoFrame;
use cgtc_world::Target;
use cgtc_world::{MovingShip, Scenario};

/// Vertices of a circle drawn as a polygon.
pub const CIRCLE_VERTICES: usize = 72;

/// Longitude/latitude rounding (deg): 1e-8° is ≈ 1 mm.
const DEG_DECIMALS: f64 = 1e8;

/// Writes a scenario's plane positions, headings and circles as GeoJSON, in WGS84 where the
/// scenario has an origin, and collects them into a FeatureCollection: what [`plan_geojson`]
/// and the closed loop's executed tracks (`cgtc-sim`) share.
#[derive(Debug)]
pub struct GeoWriter<'a> {
    frame: Option<GeoFrame>,
    scenario: &'a Scenario,
    /// Smallest and largest longitude written (deg), for the antimeridian check.
    lon_range: std::cell::Cell<(f64, f64)>,
}

/// Rounds `v` to `1 / scale`.
pub fn round(v: f64, scale: f64) -> f64 {
    (v * scale).round() / scale
}

impl<'a> GeoWriter<'a> {
    /// A writer for `scenario`'s plane (its origin, if any, checked).
    pub fn new(scenario: &'a Scenario) -> Result<GeoWriter<'a>, PlanError> {
        let frame = match scenario.origin {
            Some(o) => Some(GeoFrame::new(o).map_err(|e| {
                PlanError::World(cgtc_world::WorldError::Infeasible {
                    origin: scenario.name.clone(),
                    message: format!("GeoJSON: the origin: {e}"),
                })
            })?),
            None => None,
        };
        Ok(GeoWriter {
            frame,
            scenario,
            lon_range: std::cell::Cell::new((f64::INFINITY, f64::NEG_INFINITY)),
        })
    }

    fn err(&self, message: String) -> PlanError {
        PlanError::World(cgtc_world::WorldError::Infeasible {
            origin: self.scenario.name.clone(),
            message: format!("GeoJSON: {message}"),
        })
    }

    /// A GeoJSON position of a plane point.
    pub fn position(&self, x: f64, y: f64) -> Result<Value, PlanError> {
        match &self.frame {
            None => Ok(json!([round(x, 1e3), round(y, 1e3)])),
            Some(f) => {
                let p = f.to_latlon(x, y).map_err(|e| self.err(e.to_string()))?;
                let (lo, hi) = self.lon_range.get();
                self.lon_range.set((lo.min(p.lon_deg), hi.max(p.lon_deg)));
                Ok(json!([
                    round(p.lon_deg, DEG_DECIMALS),
                    round(p.lat_deg, DEG_DECIMALS)
                ]))
            }
        }
    }

    /// A heading as the map should show it: true with an origin, the plane's without.
    pub fn heading(&self, x: f64, y: f64, grid_deg: f64) -> Result<f64, PlanError> {
        match &self.frame {
            None => Ok(grid_deg),
            Some(f) => f
                .true_heading_deg(x, y, grid_deg)
                .map_err(|e| self.err(e.to_string())),
        }
    }

    /// A circle as a polygon of [`CIRCLE_VERTICES`] vertices, counterclockwise.
    pub fn circle(&self, x: f64, y: f64, r: f64) -> Result<Value, PlanError> {
        let mut ring = Vec::with_capacity(CIRCLE_VERTICES + 1);
        for k in 0..=CIRCLE_VERTICES {
            // Mathematical angle from east, increasing: counterclockwise on the map.
            let a = std::f64::consts::TAU * (k % CIRCLE_VERTICES) as f64 / CIRCLE_VERTICES as f64;
            ring.push(self.position(x + r * a.cos(), y + r * a.sin())?);
        }
        Ok(json!({"type": "Polygon", "coordinates": [ring]}))
    }

    /// A polygon keep-out as a GeoJSON Polygon: each ring closed, the outer counterclockwise
    /// and the holes clockwise (RFC 7946 §3.1.6; the plane's and the map's senses agree, east
    /// right and north up).
    pub fn polygon(&self, pg: &cgtc_world::Polygon) -> Result<Value, PlanError> {
        let mut rings = Vec::with_capacity(1 + pg.holes.len());
        for (r, ring) in std::iter::once(&pg.points).chain(&pg.holes).enumerate() {
            let area2: f64 = (0..ring.len())
                .map(|k| {
                    let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                    a.0 * b.1 - b.0 * a.1
                })
                .sum();
            let ccw_wanted = r == 0;
            let mut pts: Vec<(f64, f64)> = ring.clone();
            if (area2 > 0.0) != ccw_wanted {
                pts.reverse();
            }
            pts.push(pts[0]);
            rings.push(
                pts.into_iter()
                    .map(|(x, y)| self.position(x, y))
                    .collect::<Result<Vec<_>, _>>()?,
            );
        }
        Ok(json!({"type": "Polygon", "coordinates": rings}))
    }

    /// A LineString of plane points.
    pub fn line(&self, points: impl IntoIterator<Item = (f64, f64)>) -> Result<Value, PlanError> {
        let coords = points
            .into_iter()
            .map(|(x, y)| self.position(x, y))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(json!({"type": "LineString", "coordinates": coords}))
    }

    /// The scenario's fixed features: every obstacle, the destination and its arrival circle.
    pub fn scenario_features(&self) -> Result<Vec<Value>, PlanError> {
        let mut features = self.obstacle_features()?;
        features.extend(self.destination_features()?);
        Ok(features)
    }

    /// Every obstacle as a polygon, with its name, radius and the clearance.
    pub fn obstacle_features(&self) -> Result<Vec<Value>, PlanError> {
        let clearance = self.scenario.settings.clearance_m;
        let mut features = Vec::new();
        for (i, ob) in self.scenario.obstacles.iter().enumerate() {
            features.push(feature(
                self.circle(ob.x_east_m, ob.y_north_m, ob.radius_m)?,
                json!({"kind": "obstacle", "index": i, "name": ob.name, "radius_m": ob.radius_m, "clearance_m": clearance}),
            ));
        }
        for (i, pg) in self.scenario.polygons.iter().enumerate() {
            features.push(feature(
                self.polygon(pg)?,
                json!({"kind": "polygon", "index": i, "name": pg.name, "clearance_m": clearance}),
            ));
        }
        Ok(features)
    }

    /// The destination as a point and its arrival circle.
    pub fn destination_features(&self) -> Result<Vec<Value>, PlanError> {
        let d = &self.scenario.destination;
        Ok(vec![
            feature(
                json!({"type": "Point", "coordinates": self.position(d.x_east_m, d.y_north_m)?}),
                json!({"kind": "destination", "arrival_tolerance_m": d.arrival_tolerance_m}),
            ),
            feature(
                self.circle(d.x_east_m, d.y_north_m, d.arrival_tolerance_m)?,
                json!({"kind": "arrival_circle", "radius_m": d.arrival_tolerance_m}),
            ),
        ])
    }

    /// The FeatureCollection of `features`, refused where they cross the antimeridian; in the
    /// plane's metres a foreign member says so.
    pub fn collection(&self, features: Vec<Value>) -> Result<Value, PlanError> {
        let (lo, hi) = self.lon_range.get();
        if hi - lo > 180.0 {
            return Err(self.err(format!(
                "the plan crosses the antimeridian (longitudes {lo:.3}° to {hi:.3}°), which GeoJSON would need split (RFC 7946 §3.1.9); not supported"
            )));
        }
        let mut doc = Map::new();
        doc.insert("type".into(), json!("FeatureCollection"));
        if self.frame.is_none() {
            doc.insert(
                "cgtc_frame".into(),
                json!("local east-north plane, metres (the scenario has no origin, so not WGS84)"),
            );
        }
        doc.insert("features".into(), Value::Array(features));
        Ok(Value::Object(doc))
    }
}

/// A GeoJSON Feature.
pub fn feature(geometry: Value, properties: Value) -> Value {
    json!({"type": "Feature", "geometry": geometry, "properties": properties})
}

fn ship_at(sh: &MovingShip, t: f64) -> (f64, f64) {
    let p = Target::from(sh).position_at(t);
    (p.x, p.y)
}

/// The plan as a GeoJSON FeatureCollection. `domain_m` is the own ship's domain radius.
pub fn plan_geojson(plan: &Plan, scenario: &Scenario, domain_m: f64) -> Result<Value, PlanError> {
    let w = GeoWriter::new(scenario)?;
    let mut features = Vec::new();
    let points: Vec<(usize, &TrackPoint)> = plan
        .steps
        .iter()
        .enumerate()
        .flat_map(|(k, s)| s.track.iter().map(move |p| (k, p)))
        .collect();
    if points.len() >= 2 {
        let mut coords = Vec::with_capacity(points.len());
        let (mut t, mut heading, mut rudder, mut step) = (vec![], vec![], vec![], vec![]);
        for (k, p) in &points {
            coords.push(w.position(p.x_east_m, p.y_north_m)?);
            t.push(round(p.t_s, 1e3));
            heading.push(round(
                w.heading(p.x_east_m, p.y_north_m, p.heading_deg)?,
                1e4,
            ));
            rudder.push(round(p.rudder_deg, 1e4));
            step.push(*k);
        }
        features.push(feature(
            json!({"type": "LineString", "coordinates": coords}),
            json!({
                "kind": "track",
                "scenario": plan.scenario,
                "vessel": plan.vessel,
                "status": match plan.status { crate::Status::Reached => "reached", crate::Status::Failed => "failed" },
                "distance_m": plan.summary.distance_m,
                "time_s": plan.summary.time_s,
                // One value per coordinate, in order (the per-point properties of a LineString).
                "t_s": t,
                "heading_deg": heading,
                "rudder_deg": rudder,
                "step": step,
            }),
        ));
    }
    for (k, s) in plan.steps.iter().enumerate() {
        features.push(feature(
            json!({"type": "Point", "coordinates": w.position(s.end.x_east_m, s.end.y_north_m)?}),
            json!({
                "kind": "cell_end",
                "step": k,
                "t_s": round(s.end_t_s, 1e3),
                "heading_deg": round(w.heading(s.end.x_east_m, s.end.y_north_m, s.end.heading_deg)?, 1e4),
                "rudder_deg": round(s.rudder_deg, 1e4),
                "reason": s.reason.label(),
            }),
        ));
    }
    features.extend(w.obstacle_features()?);
    let end_t = plan.summary.time_s.max(0.0);
    for (j, sh) in scenario.ships.iter().enumerate() {
        let (x0, y0) = ship_at(sh, 0.0);
        let (x1, y1) = ship_at(sh, end_t);
        features.push(feature(
            json!({"type": "LineString", "coordinates": [w.position(x0, y0)?, w.position(x1, y1)?]}),
            json!({"kind": "ship_track", "ship": j, "name": sh.name, "t_s": [0.0, round(end_t, 1e3)],
                   "course_deg": round(w.heading(x0, y0, sh.course_deg)?, 1e4), "speed_mps": sh.speed_mps}),
        ));
        // The domain at t = 0 and at the own ship's closest approach on the planned track.
        let closest = points
            .iter()
            .map(|(_, p)| {
                let (x, y) = ship_at(sh, p.t_s);
                ((p.x_east_m - x).hypot(p.y_north_m - y), p.t_s)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let mut times = vec![0.0];
        if let Some((_, t)) = closest {
            times.push(t);
        }
        for (n, t) in times.into_iter().enumerate() {
            let (x, y) = ship_at(sh, t);
            features.push(feature(
                w.circle(x, y, sh.domain_radius_m)?,
                json!({"kind": "ship_domain", "ship": j, "name": sh.name, "t_s": round(t, 1e3),
                       "at": if n == 0 { "start" } else { "closest_approach" }, "radius_m": sh.domain_radius_m}),
            ));
        }
    }
    let o = &scenario.own_ship;
    features.push(feature(
        w.circle(o.x_east_m, o.y_north_m, domain_m)?,
        json!({"kind": "own_domain", "t_s": 0.0, "radius_m": domain_m}),
    ));
    features.extend(w.destination_features()?);
    w.collection(features)
}
