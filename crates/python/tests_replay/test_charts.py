"""The real-coastline scenarios (scenarios/geo/solent.ron, oresund.ron) checked apart from cgtc:
the chart's polygons read from the committed GeoJSON (not through cgtc), the plan's and the
closed loop's tracks from their WGS84 GeoJSON, both projected with pyproj onto a transverse
Mercator centred on the scenario's origin (WGS84 ellipsoid; scale error below 1e-5 within
30 km of it), and with shapely: every track, grown by the scenario's clearance less a
millimetre, touches no land. Their replays open on the chart in the browser.
"""

import json
import re

import pytest
from pyproj import Transformer
from shapely.geometry import LineString, shape
from shapely.ops import transform, unary_union

from conftest import ROOT

SCENARIOS = ["solent", "oresund"]


def scenario_facts(name):
    text = (ROOT / "scenarios" / "geo" / f"{name}.ron").read_text()
    lat, lon = map(float, re.search(r"origin: Some\(\(lat_deg: ([-\d.]+), lon_deg: ([-\d.]+)\)\)", text).groups())
    chart = re.search(r'chart: Some\("([^"]+)"\)', text).group(1)
    clearance = float(re.search(r"clearance_m: ([\d.]+)", text).group(1))
    return lat, lon, (ROOT / "scenarios" / "geo" / chart).resolve(), clearance


def projector(lat, lon):
    t = Transformer.from_crs(
        "EPSG:4326", f"+proj=tmerc +lat_0={lat} +lon_0={lon} +k=1 +x_0=0 +y_0=0 +ellps=WGS84", always_xy=True
    )
    return lambda geom: transform(t.transform, geom)


def land_of(chart, project):
    doc = json.loads(chart.read_text())
    return unary_union([project(shape(f["geometry"])) for f in doc["features"]])


def track_of(geojson, kind, project):
    doc = json.loads(geojson.read_text())
    (f,) = [f for f in doc["features"] if f["properties"]["kind"] == kind]
    return project(LineString(f["geometry"]["coordinates"]))


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_plan_and_the_closed_loop_keep_the_clearance_from_the_real_coast(name, tmp_path, run_cgtc):
    lat, lon, chart, clearance = scenario_facts(name)
    project = projector(lat, lon)
    land = land_of(chart, project)
    scen = ROOT / "scenarios" / "geo" / f"{name}.ron"
    run_cgtc("plan", scen, "--out", tmp_path / "plan", "--no-timing")
    run_cgtc("simulate", scen, "--out", tmp_path / "sim", "--no-timing")
    for what, track in [
        ("plan", track_of(tmp_path / "plan" / "plan.geojson", "track", project)),
        ("closed loop", track_of(tmp_path / "sim" / "plan.geojson", "executed_track", project)),
    ]:
        assert track.length > 10_000, (what, track.length)
        assert not track.buffer(clearance - 1e-3).intersects(land), f"{name} {what}: within the clearance of land"
        print(f"{name} {what}: {track.length:.0f} m, {track.distance(land):.1f} m from land (clearance {clearance} m)")


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_replay_opens_on_the_chart(name, tmp_path, run_cgtc, open_page):
    scen = ROOT / "scenarios" / "geo" / f"{name}.ron"
    run_cgtc("plan", scen, "--out", tmp_path, "--no-timing")
    page = open_page(tmp_path / "replay.html")
    n = len(json.loads(scenario_facts(name)[2].read_text())["features"])
    assert page.page.locator("path.land").count() == n
    page.slide_to(1000.0)
    assert page.errors == [], page.errors
    assert all(u.startswith("file://") for u in page.requests), page.requests


@pytest.mark.parametrize("name", SCENARIOS)
def test_the_plans_geojson_holds_the_chart(name, tmp_path, run_cgtc):
    # plan.geojson carries every land polygon back in WGS84: the same shapes as the chart's
    # (each vertex within 1e-6° after the round trip through the plane), one feature each.
    _, _, chart, _ = scenario_facts(name)
    run_cgtc("plan", ROOT / "scenarios" / "geo" / f"{name}.ron", "--out", tmp_path, "--no-timing")
    doc = json.loads((tmp_path / "plan.geojson").read_text())
    land = [f for f in doc["features"] if f["properties"]["kind"] == "polygon"]
    source = json.loads(chart.read_text())["features"]
    assert len(land) == len(source)
    for mine, theirs in zip(land, source):
        a = shape(mine["geometry"])
        b = shape(theirs["geometry"])
        assert a.is_valid
        assert a.symmetric_difference(b).area < 1e-9 * max(b.area, 1e-12) + 1e-10, mine["properties"]["name"]
