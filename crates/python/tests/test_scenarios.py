"""Scenarios as dicts: the bundled ones, RON both ways, latitude/longitude, and bad input."""

import math

import pytest

import cgtc


def test_the_bundled_scenarios_are_dicts_with_the_ron_fields():
    names = cgtc.bundled_scenarios()
    assert "three-ships" in names and len(names) == 8
    s = cgtc.bundled_scenario("three-ships")
    assert s["name"] == "three-ships"
    assert set(s) >= {"own_ship", "destination", "obstacles", "ships", "settings"}
    assert len(s["ships"]) == 3
    assert s["own_ship"]["vessel"] == "paper-usv"


def test_a_scenario_goes_to_ron_and_back_unchanged():
    s = cgtc.bundled_scenario("multi-obstacle")
    again = cgtc.scenario_from_ron(cgtc.scenario_to_ron(s))
    assert again == s


def test_a_minimal_dict_is_completed_with_the_defaults():
    s = {
        "name": "minimal",
        "own_ship": {"vessel": "paper-usv", "x_east_m": 0.0, "y_north_m": 0.0, "heading_deg": 0.0},
        "destination": {"x_east_m": 0.0, "y_north_m": 5000.0, "arrival_tolerance_m": 300.0},
    }
    full = cgtc.validate_scenario(s)
    assert full["settings"]["clearance_m"] == 50.0
    assert full["obstacles"] == [] and full["ships"] == []


def test_latitude_longitude_positions_become_metres_on_the_origins_plane():
    # 0.01° of latitude north of the origin at 50° N: the meridian arc, M·Δφ with
    # M = a(1 − e²)/(1 − e² sin²φ)^{3/2} (WGS84), ≈ 1112.2 m (to 1e-6 relative over 1.1 km).
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    phi = math.radians(50.0)
    m = a * (1 - e2) / (1 - e2 * math.sin(phi) ** 2) ** 1.5
    s = {
        "name": "geo",
        "origin": {"lat_deg": 50.0, "lon_deg": -1.0},
        "own_ship": {"vessel": "paper-usv", "lat_deg": 50.0, "lon_deg": -1.0, "heading_deg": 0.0},
        "destination": {"lat_deg": 50.01, "lon_deg": -1.0, "arrival_tolerance_m": 300.0},
    }
    full = cgtc.validate_scenario(s)
    assert full["own_ship"]["x_east_m"] == pytest.approx(0.0, abs=1e-6)
    assert full["destination"]["x_east_m"] == pytest.approx(0.0, abs=1e-6)
    assert full["destination"]["y_north_m"] == pytest.approx(m * math.radians(0.01), rel=1e-5)
    assert full["origin"] == {"lat_deg": 50.0, "lon_deg": -1.0}
    assert "lat_deg" not in full["destination"]


def test_a_field_out_of_range_raises_with_the_field():
    s = cgtc.bundled_scenario("small-obstacle")
    s["obstacles"][0]["radius_m"] = -5.0
    with pytest.raises(cgtc.InvalidFieldError) as e:
        cgtc.validate_scenario(s)
    assert e.value.field == "obstacles[0].radius_m"
    assert "must be positive" in str(e.value)
    assert isinstance(e.value, ValueError)


def test_latitude_without_an_origin_names_the_field():
    s = cgtc.bundled_scenario("small-obstacle")
    del s["own_ship"]["x_east_m"], s["own_ship"]["y_north_m"]
    s["own_ship"].update(lat_deg=10.0, lon_deg=20.0)
    with pytest.raises(cgtc.InvalidFieldError) as e:
        cgtc.validate_scenario(s)
    assert e.value.field == "own_ship.lat_deg"
    assert "origin" in str(e.value)


def test_malformed_input_raises_parse_errors():
    with pytest.raises(cgtc.ParseError):
        cgtc.scenario_from_ron("Scenario(name: ")
    s = cgtc.bundled_scenario("small-obstacle")
    s["own_ship"]["heading_deg"] = "north"
    with pytest.raises(cgtc.ParseError):
        cgtc.validate_scenario(s)
    s["own_ship"]["heading_deg"] = float("nan")
    with pytest.raises(cgtc.ParseError):
        cgtc.validate_scenario(s)
    with pytest.raises(cgtc.ParseError):
        cgtc.validate_scenario(["not", "a", "dict"])


def test_a_start_inside_an_obstacle_is_infeasible():
    s = cgtc.bundled_scenario("small-obstacle")
    ob = s["obstacles"][0]
    s["own_ship"]["x_east_m"], s["own_ship"]["y_north_m"] = ob["x_east_m"], ob["y_north_m"]
    with pytest.raises(cgtc.InfeasibleError) as e:
        cgtc.plan(s)
    assert "inside" in str(e.value)


def test_an_unknown_vessel_names_the_vessel():
    s = cgtc.bundled_scenario("small-obstacle")
    s["own_ship"]["vessel"] = "queen-mary-3"
    with pytest.raises(cgtc.UnknownVesselError) as e:
        cgtc.plan(s)
    assert "queen-mary-3" in str(e.value)
    assert isinstance(e.value, cgtc.InvalidFieldError)


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(cgtc.CgtcIOError) as e:
        cgtc.load_scenario(tmp_path / "nope.ron")
    assert isinstance(e.value, OSError)
