"""The conversion of a cgtc track and scenario to a CommonOcean scenario, against values worked
out by hand: the 10 s grid, orientation (counter-clockwise from east, rad), speed over ground,
the other ships' constant-velocity samples, the shapes and the obstacle types."""

import math
import subprocess
import sys

import numpy as np
import pytest
from commonocean.scenario.obstacle import ObstacleType
from commonroad.geometry.shape import Rectangle

import cgtc
import cgtc.commonocean as co
from helpers import north_run, ship

# A hand-made track sampled at uneven times: heading 3 deg/s from north towards east, velocity
# (2, 3) m/s east and north, so the speed over ground is sqrt(13) m/s throughout.
T_S = np.array([0.0, 4.0, 4.0, 15.0, 31.5])  # the repeated 4 s sample is a cell joint
X_M = 2.0 * T_S
Y_M = 3.0 * T_S
H_DEG = 3.0 * T_S


def states(obstacle):
    return [obstacle.initial_state] + list(obstacle.prediction.trajectory.state_list)


def converted(scenario):
    return co.track_to_scenario(scenario, T_S, X_M, Y_M, H_DEG)


def test_the_own_track_is_interpolated_to_the_10_s_grid():
    sc = north_run("conv", [])
    co_scenario, own = converted(sc)
    assert co_scenario.dt == 10.0
    assert own.obstacle_id == co.OWN_SHIP_ID
    s = states(own)
    # 0, 10, 20, 30 s: 31.5 s is past the last grid time.
    assert [st.time_step for st in s] == [0, 1, 2, 3]
    assert own.prediction.trajectory.initial_time_step == 1
    expected_xy = [(0.0, 0.0), (20.0, 30.0), (40.0, 60.0), (60.0, 90.0)]
    for st, (x, y) in zip(s, expected_xy):
        assert st.position == pytest.approx([x, y], abs=1e-9)


def test_orientation_is_counter_clockwise_from_east_in_radians_and_velocity_the_speed_over_ground():
    _, own = converted(north_run("conv", []))
    # heading 0, 30, 60, 90 deg (clockwise from north) is orientation pi/2, pi/3, pi/6, 0.
    expected = [math.pi / 2, math.pi / 3, math.pi / 6, 0.0]
    for st, o in zip(states(own), expected):
        assert st.orientation == pytest.approx(o, abs=1e-12)
        assert st.velocity == pytest.approx(math.sqrt(13.0), abs=1e-9)


def test_a_heading_that_wraps_stays_a_continuous_orientation():
    t = np.array([0.0, 10.0, 20.0])
    _, own = co.track_to_scenario(north_run("wrap", []), t, 0 * t, 5 * t, [350.0, 0.0, 10.0])
    # radians(90 - 350), radians(90 - 360), radians(90 - 370): no jump of 2 pi.
    got = [st.orientation for st in states(own)]
    assert got == pytest.approx([math.radians(-260), math.radians(-270), math.radians(-280)])


def test_other_ships_keep_course_and_speed_from_their_start_on_the_same_grid():
    sc = north_run(
        "conv",
        [
            ship("west", 1000.0, 2000.0, 270.0, 5.0, 900.0),
            ship("north-east", -100.0, 0.0, 45.0, 2.0 * math.sqrt(2.0), 700.0),
        ],
    )
    co_scenario, _ = converted(sc)
    west = co_scenario.obstacle_by_id(co.FIRST_SHIP_ID)
    ne = co_scenario.obstacle_by_id(co.FIRST_SHIP_ID + 1)
    sw, sne = states(west), states(ne)
    assert [s.time_step for s in sw] == [0, 1, 2, 3]
    # Westbound at 5 m/s: x falls 50 m per step; orientation radians(90 - 270) = -pi.
    for k, s in enumerate(sw):
        assert s.position == pytest.approx([1000.0 - 50.0 * k, 2000.0], abs=1e-9)
        assert s.orientation == pytest.approx(-math.pi)
        assert s.velocity == 5.0
    # North-east at 2*sqrt(2) m/s: 20 m east and 20 m north per step; orientation pi/4.
    for k, s in enumerate(sne):
        assert s.position == pytest.approx([-100.0 + 20.0 * k, 20.0 * k], abs=1e-9)
        assert s.orientation == pytest.approx(math.pi / 4)


def test_shapes_are_domain_radius_by_50_m_rectangles_and_every_ship_a_motor_vessel():
    sc = north_run("conv", [ship("west", 1000.0, 2000.0, 270.0, 5.0, 900.0)], own_domain_m=750.0)
    co_scenario, own = converted(sc)
    other = co_scenario.obstacle_by_id(co.FIRST_SHIP_ID)
    for obstacle, length in ((own, 750.0), (other, 900.0)):
        assert obstacle.obstacle_type == ObstacleType.MOTORVESSEL
        assert isinstance(obstacle.obstacle_shape, Rectangle)
        assert obstacle.obstacle_shape.length == length
        assert obstacle.obstacle_shape.width == 50.0
        assert obstacle.prediction.shape.length == length
    assert {o.obstacle_id for o in co_scenario.dynamic_obstacles} == {1, 2}


def test_without_an_own_domain_the_library_radius_is_used():
    sc = north_run("conv", [])
    del sc["own_ship"]["domain_radius_m"]
    _, own = converted(sc)
    assert own.obstacle_shape.length == cgtc.Library.default().radius_m == 600.0


def test_to_scenario_takes_a_plans_track_and_scenario():
    p = cgtc.plan(cgtc.bundled_scenario("two-ships"))
    assert p.reached, p.reason
    co_scenario, own = co.to_scenario(p)
    t_end = p.track["t_s"][-1]
    s = states(own)
    assert len(s) == math.floor(t_end / 10.0) + 1
    assert s[0].position == pytest.approx([p.track["x_east_m"][0], p.track["y_north_m"][0]])
    assert s[0].orientation == pytest.approx(math.radians(90.0 - p.track["heading_deg"][0]))
    assert len(co_scenario.dynamic_obstacles) == 1 + len(p.scenario["ships"])
    # Between grid times the track is interpolated: the grid point at 100 s lies on the track.
    t = p.track["t_s"]
    assert s[10].position == pytest.approx(
        [np.interp(100.0, t, p.track["x_east_m"]), np.interp(100.0, t, p.track["y_north_m"])],
        abs=1e-6,
    )


@pytest.mark.parametrize(
    "t,message",
    [([0.0, 5.0], "two 10 s grid times"), ([0.0, 20.0, 10.0], "must not decrease")],
)
def test_a_track_too_short_or_out_of_order_is_refused(t, message):
    t = np.array(t)
    with pytest.raises(ValueError, match=message):
        co.track_to_scenario(north_run("bad", []), t, 0 * t, 0 * t, 0 * t)


def test_importing_cgtc_does_not_import_the_monitor():
    code = (
        "import sys, cgtc\n"
        "heavy = [m for m in ('cgtc.commonocean', 'rules', 'commonocean', 'commonroad', 'mtl',"
        " 'matplotlib', 'scipy', 'shapely') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
