"""The change-point reduction: the same verdicts and the same violations as the full traces,
and as the monitor's own, unmodified evaluation loop, on a few short plans and tracks."""

import numpy as np
import pytest

import cgtc
import cgtc.commonocean as co
from helpers import north_run, ship


@pytest.mark.parametrize(
    "trace,expected",
    [
        ([(0.0, True)], [(0.0, True)]),
        ([(0.0, False), (10.0, False), (20.0, False)], [(0.0, False)]),
        (
            [(0.0, False), (10.0, True), (20.0, True), (30.0, False)],
            [(0.0, False), (10.0, True), (30.0, False)],
        ),
        ([(0.0, True), (10.0, False), (20.0, True)], [(0.0, True), (10.0, False), (20.0, True)]),
        ([], []),
    ],
)
def test_change_points(trace, expected):
    assert co.change_points(trace) == expected


# Plans of one encounter each, judged over their first 900 s (91 steps).
PLANNED = {
    "head-on": north_run("head-on", [ship("oncoming", 0.0, 4500.0, 180.0, 4.0)]),
    "crossing": north_run("crossing", [ship("from starboard", 3000.0, 2500.0, 270.0, 5.0)]),
    "overtaking": north_run("overtaking", [ship("slow ahead", 0.0, 1500.0, 0.0, 2.0)]),
}


def straight_through_head_on():
    """A hand-made track: north at 8 m/s into a ship 6 km ahead heading south (R_G1 and R_G4
    fail, test_judge.py)."""
    sc = north_run("straight", [ship("oncoming", 0.0, 6000.0, 180.0, 5.0, 900.0)])
    t = np.arange(0.0, 700.0 + 1e-9, 2.0)
    return sc, (t, 0.0 * t, 8.0 * t, 0.0 * t)


def stand_on_turning_to_port():
    """A hand-made track: stand-on to a ship from port, it turns 40 deg to port at 200-240 s
    (R_G6 fails)."""
    sc = north_run("stand-on", [ship("from port", -3000.0, 3000.0, 90.0, 6.0)])
    t = np.arange(0.0, 700.0 + 1e-9, 1.0)
    h = np.interp(t, [0.0, 200.0, 240.0, 700.0], [0.0, 0.0, -40.0, -40.0])
    x = np.concatenate([[0.0], np.cumsum(6.0 * np.sin(np.radians(h[:-1])))])
    y = np.concatenate([[0.0], np.cumsum(6.0 * np.cos(np.radians(h[:-1])))])
    return sc, (t, x, y, h)


PLANNED_SPAN_S = 900.0
"""How much of each plan is judged (its encounter is within it): the full traces' evaluation
grows with the square of their length, and the planner decides how long a plan is."""


def planned_track(scenario):
    p = cgtc.plan(scenario)
    assert p.reached, p.reason
    tr = p.track[p.track["t_s"] <= PLANNED_SPAN_S]
    return tr["t_s"], tr["x_east_m"], tr["y_north_m"], tr["heading_deg"]


def flat(result):
    """The verdict and violations of every rule (per ship where judged per ship), keyed as the
    monitor keys its verdicts: R_G1_veh_<id>, R_G2, …"""
    out = {}
    for rule, v in result["rules"].items():
        for s in v.get("ships") or [dict(v, id=None)]:
            key = rule if s["id"] is None else f"{rule}_veh_{s['id']}"
            out[key] = (s["passed"], s["violated_steps"], s["violated_s"])
    return out


def monitors_own_verdicts(scenario, track):
    """The monitor's own, unmodified evaluation loop on the full traces."""
    co_scenario, own = co.track_to_scenario(scenario, *track)
    return co._monitor_verdicts(co_scenario, own)


@pytest.mark.parametrize("name", list(PLANNED))
def test_on_short_plans_reduced_traces_give_the_monitors_own_verdicts(name):
    scenario = PLANNED[name]
    track = planned_track(scenario)
    reduced = co.judge_track(scenario, *track)
    assert reduced["reduced"]
    assert {k: v[0] for k, v in flat(reduced).items()} == monitors_own_verdicts(scenario, track)


@pytest.mark.parametrize(
    "case,failing",
    [
        (straight_through_head_on, {"R_G1_veh_2", "R_G4_veh_2"}),
        (stand_on_turning_to_port, {"R_G1_veh_2", "R_G6_veh_2"}),
    ],
    ids=["straight through head-on", "stand-on turning to port"],
)
def test_reduced_traces_give_the_verdicts_and_violations_of_the_full_ones(case, failing):
    scenario, track = case()
    reduced = flat(co.judge_track(scenario, *track))
    full = flat(co.judge_track(scenario, *track, reduce=False))
    assert reduced == full
    assert {k: v[0] for k, v in reduced.items()} == monitors_own_verdicts(scenario, track)
    # Not vacuous: rules fail, over intervals the reduction had to keep.
    assert {k for k, v in reduced.items() if not v[0]} == failing
    assert all(reduced[k][2] for k in failing)
