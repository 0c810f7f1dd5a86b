"""The ship model from Python: the standard manoeuvres and a rudder schedule."""

import json
import subprocess

import numpy as np
import pytest

import cgtc


def test_the_turning_circle_is_the_clis(cli):
    m = cgtc.turning("paper-usv", 35.0)
    r = subprocess.run(
        [cli, "mmg", "turn", "--vessel", "paper-usv", "--rudder", "35", "--json"],
        capture_output=True, text=True, check=True,
    )
    assert m.indices == json.loads(r.stdout)
    assert m.indices["imo_pass"] is True
    # The track turns to starboard through 540° (where the test stops).
    assert m.track["heading_deg"][-1] >= 540.0 - 1e-6
    assert np.all(np.diff(m.track["heading_deg"]) >= -1e-9)


def test_the_zigzag_is_the_clis(cli):
    m = cgtc.zigzag("paper-usv", 10.0)
    r = subprocess.run(
        [cli, "mmg", "zigzag", "--vessel", "paper-usv", "--angle", "10", "--json"],
        capture_output=True, text=True, check=True,
    )
    assert m.indices == json.loads(r.stdout)
    # Overshoot by definition: the largest heading past the 10° check angle in the first swing.
    first = m.track["heading_deg"].max() - 10.0
    assert first == pytest.approx(m.indices["first_overshoot_deg"], abs=1e-9)


def test_no_rudder_is_a_straight_line_at_the_service_speed():
    t = cgtc.simulate("paper-usv", [], 100.0, governor=True)
    u0 = cgtc.Library.default().speed_mps  # the library's speed: paper-usv's service speed
    assert np.all(t["x_east_m"] == 0.0)
    assert t["y_north_m"][-1] == pytest.approx(u0 * t["t_s"][-1], rel=1e-6)
    # The run ends on the first fixed step at or past the duration.
    step = t["t_s"][1] - t["t_s"][0]
    assert 100.0 <= t["t_s"][-1] < 100.0 + step


def test_a_held_rudder_agrees_with_the_turning_test():
    # A second way to the same turn: the schedule "35° from t = 0" with a constant propeller
    # rate is the turning test's helm; at the turning test's time to 90° the heading is 90°.
    m = cgtc.turning("paper-usv", 35.0)
    t90 = m.indices["time_to_90_s"]
    track = cgtc.simulate("paper-usv", [(0.0, 35.0)], t90 + 20.0)
    heading = np.interp(t90, track["t_s"], track["heading_deg"])
    assert heading == pytest.approx(90.0, abs=0.05)


def test_bad_manoeuvre_input_raises():
    with pytest.raises(cgtc.InvalidFieldError) as e:
        cgtc.turning("paper-usv", 90.0)
    assert e.value.field == "rudder_deg"
    with pytest.raises(cgtc.UnknownVesselError):
        cgtc.zigzag("no-such-ship", 10.0)
    with pytest.raises(cgtc.CgtcError):
        cgtc.simulate("paper-usv", [(5.0, 10.0), (1.0, 0.0)], 10.0)
