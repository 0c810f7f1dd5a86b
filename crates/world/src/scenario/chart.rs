//! A GeoJSON chart named by a scenario (`settings.chart`): its land polygons read onto the
//! scenario's plane, those near the route kept, added to `polygons`.
//!
//! A chart is data from elsewhere, so it is read leniently where nothing is lost — rings written
//! closed are opened, a vertex repeated by the next dropped, features other than Polygon and
//! MultiPolygon (a buoy's Point, a LineString) passed over — and strictly where a plan could be
//! wrong: a ring of fewer than three distinct vertices (land that cannot be kept out of as a
//! polygon) is refused naming its feature, and a polygon that is not simple is refused by the
//! scenario's own checks, named by its feature's name.

use std::path::Path;

use serde_json::Value;

use super::{Polygon, Scenario};
use crate::error::WorldError;
use crate::geo::{GeoFrame, LatLon};

/// A chart's polygons are kept when their box comes within this of the box of the start and the
/// destination (m): room for any detour a plan makes.
pub const CHART_MARGIN_M: f64 = 20_000.0;

/// Reads `s.settings.chart` (relative to `base`) into `s.polygons` and clears the setting.
pub(crate) fn apply_chart(s: &mut Scenario, base: &Path, origin: &str) -> Result<(), WorldError> {
    let Some(chart) = s.settings.chart.take() else {
        return Ok(());
    };
    let path = base.join(&chart);
    let bad = |message: String| WorldError::Chart {
        origin: origin.to_string(),
        chart: path.display().to_string(),
        message,
    };
    let text = cgtc_mmg::read_text_file(&path, cgtc_mmg::MAX_INPUT_FILE_BYTES)
        .map_err(|e| bad(format!("cannot be read: {e}")))?;
    let Some(o) = s.origin else {
        return Err(bad(
            "is in latitude/longitude: the scenario needs an origin (origin: Some((lat_deg: …, lon_deg: …)))".into(),
        ));
    };
    let frame = GeoFrame::new(o).map_err(|e| bad(e.to_string()))?;
    let doc: Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("is not valid JSON: {e}")))?;
    let features: Vec<&Value> = match doc["type"].as_str() {
        Some("FeatureCollection") => doc["features"]
            .as_array()
            .map(|a| a.iter().collect())
            .unwrap_or_default(),
        Some("Feature") => vec![&doc],
        _ => return Err(bad("is not a GeoJSON FeatureCollection or Feature".into())),
    };
    let (ox, oy) = (s.own_ship.x_east_m, s.own_ship.y_north_m);
    let (dx, dy) = (s.destination.x_east_m, s.destination.y_north_m);
    let area = (
        ox.min(dx) - CHART_MARGIN_M,
        oy.min(dy) - CHART_MARGIN_M,
        ox.max(dx) + CHART_MARGIN_M,
        oy.max(dy) + CHART_MARGIN_M,
    );
    for (i, f) in features.iter().enumerate() {
        let geom = &f["geometry"];
        let parts: Vec<&Value> = match geom["type"].as_str() {
            Some("Polygon") => vec![&geom["coordinates"]],
            Some("MultiPolygon") => geom["coordinates"]
                .as_array()
                .map(|a| a.iter().collect())
                .unwrap_or_default(),
            _ => continue,
        };
        let name = f["properties"]["name"]
            .as_str()
            .map_or_else(|| format!("chart feature {i}"), str::to_string);
        for (p, part) in parts.iter().enumerate() {
            let at = format!("features[{i}] `{name}` part {p}");
            let mut rings: Vec<Vec<(f64, f64)>> = Vec::new();
            for (r, ring) in part.as_array().into_iter().flatten().enumerate() {
                let mut pts: Vec<(f64, f64)> = Vec::new();
                for v in ring.as_array().into_iter().flatten() {
                    let (Some(lon), Some(lat)) = (v[0].as_f64(), v[1].as_f64()) else {
                        return Err(bad(format!(
                            "{at} ring {r}: a position is not [longitude, latitude]"
                        )));
                    };
                    let xy = frame
                        .to_plane(LatLon {
                            lat_deg: lat,
                            lon_deg: lon,
                        })
                        .map_err(|e| bad(format!("{at} ring {r}: {e}")))?;
                    if pts.last() != Some(&xy) {
                        pts.push(xy);
                    }
                }
                if pts.len() > 1 && pts.first() == pts.last() {
                    pts.pop();
                }
                if pts.len() < 3 {
                    return Err(bad(format!(
                        "{at} ring {r} has {} distinct vertices: a polygon's ring needs at least three",
                        pts.len()
                    )));
                }
                rings.push(pts);
            }
            let Some(outer) = rings.first() else {
                continue;
            };
            let (lo_x, lo_y, hi_x, hi_y) = outer.iter().fold(
                (
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ),
                |b, &(x, y)| (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y)),
            );
            if hi_x < area.0 || hi_y < area.1 || lo_x > area.2 || lo_y > area.3 {
                continue;
            }
            s.polygons.push(Polygon {
                name: if parts.len() > 1 {
                    format!("{name} ({p})")
                } else {
                    name.clone()
                },
                points: rings[0].clone(),
                holes: rings[1..].to_vec(),
            });
        }
    }
    Ok(())
}
