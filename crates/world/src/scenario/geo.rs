//! Reading a scenario whose positions may be in latitude/longitude: the file's form
//! ([`RawScenario`], each position either metric or geographic) and its conversion into a
//! [`Scenario`], which is always metric. The conversion itself is [`crate::geo`]'s.

use serde::Deserialize;

use super::{Destination, MovingShip, Obstacle, OwnShip, Polygon, Scenario};
use crate::error::WorldError;
use crate::geo::{max_extent_m, GeoFrame, LatLon, MAX_SCALE_ERROR};
use crate::settings::PlannerSettings;

/// A coordinate that may be left out, written as a plain number (not `Some(..)`) when given.
fn given<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    f64::deserialize(d).map(Some)
}

/// A list that may be left out, written plainly (not `Some(..)`) when given.
fn given_list<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<Vec<T>>, D::Error> {
    Vec::<T>::deserialize(d).map(Some)
}

/// A position as the file gives it: `x_east_m`/`y_north_m`, or `lat_deg`/`lon_deg`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "OwnShip")]
struct RawOwnShip {
    vessel: String,
    #[serde(default, deserialize_with = "given")]
    x_east_m: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    y_north_m: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    lat_deg: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    lon_deg: Option<f64>,
    heading_deg: f64,
    #[serde(default)]
    speed_mps: Option<f64>,
    #[serde(default)]
    domain_radius_m: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Destination")]
struct RawDestination {
    #[serde(default, deserialize_with = "given")]
    x_east_m: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    y_north_m: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    lat_deg: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    lon_deg: Option<f64>,
    arrival_tolerance_m: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Obstacle")]
struct RawObstacle {
    #[serde(default)]
    name: String,
    #[serde(default, deserialize_with = "given")]
    x_east_m: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    y_north_m: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    lat_deg: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    lon_deg: Option<f64>,
    radius_m: f64,
}

/// A polygon as the file gives it: rings in metres (`points`, `holes`) or in latitude/longitude
/// (`lat_lon`, `holes_lat_lon`: (lat_deg, lon_deg) pairs, with a scenario origin).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Polygon")]
struct RawPolygon {
    #[serde(default)]
    name: String,
    #[serde(default, deserialize_with = "given_list")]
    points: Option<Vec<(f64, f64)>>,
    #[serde(default, deserialize_with = "given_list")]
    holes: Option<Vec<Vec<(f64, f64)>>>,
    #[serde(default, deserialize_with = "given_list")]
    lat_lon: Option<Vec<(f64, f64)>>,
    #[serde(default, deserialize_with = "given_list")]
    holes_lat_lon: Option<Vec<Vec<(f64, f64)>>>,
}

/// A ring with its first vertex repeated at the end (as GeoJSON closes rings) opened.
fn opened(mut ring: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    if ring.len() > 3 && ring.first() == ring.last() {
        ring.pop();
    }
    ring
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "MovingShip")]
struct RawShip {
    #[serde(default)]
    name: String,
    #[serde(default, deserialize_with = "given")]
    x_east_m: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    y_north_m: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    lat_deg: Option<f64>,
    #[serde(default, deserialize_with = "given")]
    lon_deg: Option<f64>,
    course_deg: f64,
    speed_mps: f64,
    domain_radius_m: f64,
    #[serde(default)]
    behaviour: super::Behaviour,
}

/// A scenario as the file gives it (the fields of [`Scenario`], positions either way).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename = "Scenario")]
pub(crate) struct RawScenario {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    origin: Option<LatLon>,
    own_ship: RawOwnShip,
    destination: RawDestination,
    #[serde(default)]
    obstacles: Vec<RawObstacle>,
    #[serde(default)]
    polygons: Vec<RawPolygon>,
    #[serde(default)]
    ships: Vec<RawShip>,
    #[serde(default)]
    settings: PlannerSettings,
}

struct Resolver<'a> {
    origin: &'a str,
    frame: Option<GeoFrame>,
}

impl Resolver<'_> {
    fn err(&self, field: String, value: f64, requirement: String) -> WorldError {
        WorldError::InvalidField {
            origin: self.origin.to_string(),
            field,
            value,
            requirement,
        }
    }

    /// The plane position of `at` and, for a geographic one, its point (for the heading).
    fn position(
        &self,
        at: &str,
        [x, y, lat, lon]: [Option<f64>; 4],
    ) -> Result<(f64, f64, Option<LatLon>), WorldError> {
        let either = "give x_east_m and y_north_m, or lat_deg and lon_deg with a scenario origin";
        let missing = |name: &str| {
            self.err(
                format!("{at}.{name}"),
                f64::NAN,
                format!("missing: {either}"),
            )
        };
        let (x, y, point) = match ([x, y], [lat, lon]) {
            ([None, None], [None, None]) => return Err(missing("x_east_m")),
            ([Some(x), Some(y)], [None, None]) => (x, y, None),
            ([_, _], [None, None]) => {
                return Err(missing(if x.is_none() { "x_east_m" } else { "y_north_m" }))
            }
            ([None, None], [Some(lat), Some(lon)]) => {
                let Some(frame) = &self.frame else {
                    return Err(self.err(
                        format!("{at}.lat_deg"),
                        lat,
                        "a latitude/longitude position needs the scenario's origin: add origin: Some((lat_deg: …, lon_deg: …))".into(),
                    ));
                };
                let p = LatLon {
                    lat_deg: lat,
                    lon_deg: lon,
                };
                let (x, y) = frame.to_plane(p).map_err(|e| {
                    let (field, v) = match e {
                        crate::geo::GeoError::OutOfRange("longitude", v) => ("lon_deg", v),
                        _ => ("lat_deg", lat),
                    };
                    self.err(format!("{at}.{field}"), v, e.to_string())
                })?;
                (x, y, Some(p))
            }
            ([None, None], [_, _]) => {
                return Err(missing(if lat.is_none() { "lat_deg" } else { "lon_deg" }))
            }
            (_, _) => {
                return Err(self.err(
                    format!("{at}.lat_deg"),
                    lat.unwrap_or(f64::NAN),
                    format!("a position is given twice: {either}, not both"),
                ))
            }
        };
        if self.frame.is_some() {
            let d = x.hypot(y);
            if d.is_finite() && d > max_extent_m() {
                let field = if point.is_some() {
                    "lat_deg"
                } else {
                    "x_east_m"
                };
                return Err(self.err(
                    format!("{at}.{field}"),
                    point.map_or(x, |p| p.lat_deg),
                    format!(
                        "lies {:.1} km from the origin; the flat east-north plane's scale error stays within {MAX_SCALE_ERROR:e} only within {:.1} km of it: put the origin nearer the middle of the scenario, or split the route",
                        d / 1000.0,
                        max_extent_m() / 1000.0
                    ),
                ));
            }
        }
        Ok((x, y, point))
    }

    /// A true heading at a geographic point on the plane (a metric position's heading is
    /// already the plane's); non-finite values are left for validation to name.
    fn heading(&self, at: &str, point: Option<LatLon>, deg: f64) -> Result<f64, WorldError> {
        match (&self.frame, point) {
            (Some(frame), Some(p)) if deg.is_finite() && deg.abs() <= 3600.0 => frame
                .grid_heading_deg(p, deg)
                .map_err(|e| self.err(at.to_string(), deg, e.to_string())),
            _ => Ok(deg),
        }
    }
}

impl RawScenario {
    /// Positions onto the plane, then [`Scenario::validate`].
    pub(crate) fn finish(
        self,
        origin: &str,
        base: &std::path::Path,
    ) -> Result<Scenario, WorldError> {
        let frame = match self.origin {
            None => None,
            Some(o) => Some(GeoFrame::new(o).map_err(|e| WorldError::InvalidField {
                origin: origin.to_string(),
                field: "origin".into(),
                value: if o.lat_deg.abs() <= 90.0 {
                    o.lon_deg
                } else {
                    o.lat_deg
                },
                requirement: e.to_string(),
            })?),
        };
        let r = Resolver { origin, frame };
        let o = self.own_ship;
        let (x, y, p) = r.position("own_ship", [o.x_east_m, o.y_north_m, o.lat_deg, o.lon_deg])?;
        let own_ship = OwnShip {
            vessel: o.vessel,
            x_east_m: x,
            y_north_m: y,
            heading_deg: r.heading("own_ship.heading_deg", p, o.heading_deg)?,
            speed_mps: o.speed_mps,
            domain_radius_m: o.domain_radius_m,
        };
        let d = self.destination;
        let (x, y, _) = r.position(
            "destination",
            [d.x_east_m, d.y_north_m, d.lat_deg, d.lon_deg],
        )?;
        let destination = Destination {
            x_east_m: x,
            y_north_m: y,
            arrival_tolerance_m: d.arrival_tolerance_m,
        };
        let mut obstacles = Vec::with_capacity(self.obstacles.len());
        for (i, ob) in self.obstacles.into_iter().enumerate() {
            let (x, y, _) = r.position(
                &format!("obstacles[{i}]"),
                [ob.x_east_m, ob.y_north_m, ob.lat_deg, ob.lon_deg],
            )?;
            obstacles.push(Obstacle {
                name: ob.name,
                x_east_m: x,
                y_north_m: y,
                radius_m: ob.radius_m,
            });
        }
        let mut polygons = Vec::with_capacity(self.polygons.len());
        for (i, pg) in self.polygons.into_iter().enumerate() {
            let at = format!("polygons[{i}]");
            let geo_ring =
                |field: String, ring: Vec<(f64, f64)>| -> Result<Vec<(f64, f64)>, WorldError> {
                    ring.into_iter()
                        .enumerate()
                        .map(|(k, (lat, lon))| {
                            r.position(&format!("{field}[{k}]"), [None, None, Some(lat), Some(lon)])
                                .map(|(x, y, _)| (x, y))
                        })
                        .collect()
                };
            let (points, holes) = match (pg.points, pg.lat_lon) {
                (Some(points), None) => {
                    if pg.holes_lat_lon.is_some() {
                        return Err(r.err(
                            format!("{at}.holes_lat_lon"),
                            f64::NAN,
                            "holes in latitude/longitude go with an outer ring in latitude/longitude (lat_lon); in metres write holes".into(),
                        ));
                    }
                    (points, pg.holes.unwrap_or_default())
                }
                (None, Some(lat_lon)) => {
                    if pg.holes.is_some() {
                        return Err(r.err(
                            format!("{at}.holes"),
                            f64::NAN,
                            "holes in metres go with an outer ring in metres (points); with lat_lon write holes_lat_lon".into(),
                        ));
                    }
                    let outer = geo_ring(format!("{at}.lat_lon"), lat_lon)?;
                    let mut holes = Vec::new();
                    for (h, ring) in pg.holes_lat_lon.unwrap_or_default().into_iter().enumerate() {
                        holes.push(geo_ring(format!("{at}.holes_lat_lon[{h}]"), ring)?);
                    }
                    (outer, holes)
                }
                (None, None) => {
                    return Err(r.err(
                        format!("{at}.points"),
                        f64::NAN,
                        "missing: give points [(x_east_m, y_north_m), …], or lat_lon [(lat_deg, lon_deg), …] with a scenario origin".into(),
                    ))
                }
                (Some(_), Some(_)) => {
                    return Err(r.err(
                        format!("{at}.lat_lon"),
                        f64::NAN,
                        "the ring is given twice: points or lat_lon, not both".into(),
                    ))
                }
            };
            polygons.push(Polygon {
                name: pg.name,
                points: opened(points),
                holes: holes.into_iter().map(opened).collect(),
            });
        }
        let mut ships = Vec::with_capacity(self.ships.len());
        for (i, sh) in self.ships.into_iter().enumerate() {
            let at = format!("ships[{i}]");
            let (x, y, p) = r.position(&at, [sh.x_east_m, sh.y_north_m, sh.lat_deg, sh.lon_deg])?;
            ships.push(MovingShip {
                name: sh.name,
                x_east_m: x,
                y_north_m: y,
                course_deg: r.heading(&format!("{at}.course_deg"), p, sh.course_deg)?,
                speed_mps: sh.speed_mps,
                domain_radius_m: sh.domain_radius_m,
                behaviour: match sh.behaviour {
                    super::Behaviour::Course { mut changes } => {
                        // Courses are true bearings in a geographic scenario, as the ship's is.
                        for (k, ch) in changes.iter_mut().enumerate() {
                            ch.course_deg = r.heading(
                                &format!("{at}.behaviour.changes[{k}].course_deg"),
                                p,
                                ch.course_deg,
                            )?;
                        }
                        super::Behaviour::Course { changes }
                    }
                    b => b,
                },
            });
        }
        let mut s = Scenario {
            name: self.name,
            description: self.description,
            origin: self.origin,
            own_ship,
            destination,
            obstacles,
            polygons,
            ships,
            settings: self.settings,
        };
        super::chart::apply_chart(&mut s, base, origin)?;
        s.validate(origin)?;
        Ok(s)
    }
}
