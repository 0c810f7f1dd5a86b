"""Judging with TUM's monitor: a hand-made track through a head-on ship fails R_G1 (safe
distance) and R_G4 (head-on) where worked out by hand; the bundled three-ships plan, end to end."""

import json
import math

import numpy as np
import pytest

import cgtc
import cgtc.commonocean as co
from helpers import north_run, ship

RULES = ["R_G1", "R_G2", "R_G3", "R_G4", "R_G5", "R_G6"]


@pytest.fixture(scope="module")
def straight_through():
    # The own ship (domain 600 m) runs north at 8 m/s; a ship (domain 900 m) 6 km ahead runs
    # south at 5 m/s on the same line: they close at 13 m/s and meet at t = 6000/13 = 461.5 s.
    sc = north_run(
        "straight", [ship("oncoming", 0.0, 6000.0, 180.0, 5.0, 900.0)], destination_y_m=9000.0
    )
    t = np.arange(0.0, 1000.0 + 1e-9, 2.0)
    return co.judge_track(sc, t, 0.0 * t, 8.0 * t, 0.0 * t)


def test_sailing_straight_through_a_head_on_ship_fails_the_safe_distance_rule(straight_through):
    r = straight_through
    assert r["passed"] is False
    g1 = r["rules"]["R_G1"]
    assert g1["passed"] is False
    (s,) = g1["ships"]
    assert (s["ship"], s["name"], s["passed"]) == (0, "oncoming", False)
    # collision_possible_soon: the distance d = 6000 - 13 t is within the collision radius
    # 600 + 900 = 1500 m, or the relative velocity points into the velocity obstacle and
    # 13 m/s >= d / 300 s, i.e. d <= 3900 m: from t = 161.5 s, so from the 170 s sample (d =
    # 3790 m; at 160 s d = 3920 m) to the 570 s sample (d = 1410 m); at 580 s (d = 1540 m,
    # ahead of us no more) the ships draw apart.
    assert s["violated_s"] == [[170.0, 580.0]]
    assert s["violated_steps"] == list(range(17, 58))
    assert g1["violated_steps"] == list(range(17, 58))


def test_the_straight_run_fails_the_head_on_rule_and_keeps_a_safe_speed(straight_through):
    r = straight_through
    assert r["failed_rules"] == ["R_G1", "R_G4"]
    # head_on (collision possible within 420 s: d <= 13 * 420 = 5460 m) begins at the 50 s
    # sample (d = 5350 m; 5480 m at 40 s) and lasts: the rule wants an alteration and the
    # situation to end within 6-18 s of it beginning, so its body fails just before, at 49 s.
    (s,) = r["rules"]["R_G4"]["ships"]
    assert s["violated_s"] == [[49.0, 50.0]]
    assert s["violated_steps"] == [4]
    assert r["rules"]["R_G2"] == {"passed": True, "violated_steps": [], "violated_s": []}
    assert r["steps"] == 101 and r["dt_s"] == 10.0 and r["reduced"] is True


def test_the_bundled_three_ships_plan_is_judged_end_to_end():
    p = cgtc.plan(cgtc.bundled_scenario("three-ships"))
    assert p.reached, p.reason
    r = co.judge(p)
    json.loads(json.dumps(r))  # plain data
    assert r["rule_set"] == "F_0"
    assert list(r["rules"]) == RULES
    assert r["steps"] == math.floor(p.track["t_s"][-1] / 10.0) + 1
    names = [s["name"] for s in p.scenario["ships"]]
    for rule, v in r["rules"].items():
        if rule == "R_G2":
            assert "ships" not in v
            continue
        assert [s["name"] for s in v["ships"]] == names
        assert [s["ship"] for s in v["ships"]] == [0, 1, 2]
        assert v["passed"] == all(s["passed"] for s in v["ships"])
        for s in v["ships"]:
            assert s["passed"] == (s["violated_steps"] == [])
    assert r["rules"]["R_G2"]["passed"]  # 6.17 m/s is within the monitor's 0-20 m/s
    assert r["passed"] == all(v["passed"] for v in r["rules"].values())
    assert r["failed_rules"] == [k for k, v in r["rules"].items() if not v["passed"]]

    # Every step where R_G1 fails is one where the monitor's own precondition holds: the two
    # domains overlap, or the ships close fast enough to cover the distance within 300 s.
    co_scenario, own = co.to_scenario(p)
    own_states = {
        s.time_step: s for s in [own.initial_state] + own.prediction.trajectory.state_list
    }
    for s in r["rules"]["R_G1"]["ships"]:
        other = co_scenario.obstacle_by_id(s["id"])
        other_states = {
            x.time_step: x for x in [other.initial_state] + other.prediction.trajectory.state_list
        }
        for k in s["violated_steps"]:
            a, b = own_states[k], other_states[k]
            d = np.linalg.norm(a.position - b.position)
            va = a.velocity * np.array([math.cos(a.orientation), math.sin(a.orientation)])
            vb = b.velocity * np.array([math.cos(b.orientation), math.sin(b.orientation)])
            assert d < 600.0 + 900.0 or np.linalg.norm(vb - va) >= d / 300.0


def test_an_unknown_rule_set_is_refused():
    t = np.arange(0.0, 100.0, 10.0)
    with pytest.raises(ValueError, match="unknown rule set 'F_99'"):
        co.judge_track(north_run("x", []), t, 0 * t, t, 0 * t, rule_set="F_99")


def test_a_single_rule_set_judges_its_rule_alone(straight_through):
    t = np.arange(0.0, 1000.0 + 1e-9, 2.0)
    sc = north_run("straight", [ship("oncoming", 0.0, 6000.0, 180.0, 5.0, 900.0)])
    r = co.judge_track(sc, t, 0.0 * t, 8.0 * t, 0.0 * t, rule_set="F_T1")
    assert list(r["rules"]) == ["R_G1"]
    assert r["rules"]["R_G1"] == straight_through["rules"]["R_G1"]


def test_a_track_that_starts_later_is_judged_in_absolute_time(straight_through):
    # The same run from t = 100 s (y = 800 m): the grid is 100, 110, … s (steps 10, 11, …) and
    # R_G1 fails where it did from t = 0; the head-on situation is already on at the first
    # sample, so the monitor sees no onset and R_G4 holds.
    sc = north_run(
        "straight", [ship("oncoming", 0.0, 6000.0, 180.0, 5.0, 900.0)], destination_y_m=9000.0
    )
    t = np.arange(100.0, 1000.0 + 1e-9, 2.0)
    r = co.judge_track(sc, t, 0.0 * t, 8.0 * t, 0.0 * t)
    assert r["steps"] == 91
    assert r["rules"]["R_G1"] == straight_through["rules"]["R_G1"]
    assert r["failed_rules"] == ["R_G1"]


# Encounters of the suite where every candidate's direct return toward the destination pointed
# the bow into a near ship's cone (the monitor's velocity obstacle round the ship's present
# position), so that the plan failed the monitor while cgtc's judges passed it: overtaking and
# crossing give-way (enc-018), two ships overtaken by the own ship (enc-098), crossing give-way
# with an overtaken ship (enc-221), crossing stand-on (enc-332). The search's quiet return
# (crates/planner/src/search/manoeuvre/quiet.rs) brings them home outside the cones; the monitor
# itself, not the planner's reading of it, is the judge here.
def _suite_plan_passes_the_monitor(repo, name: str, says: str) -> None:
    """Plans `name` of the encounter suite, checks that its reason says `says` (how the search
    made it), and has TUM's monitor judge it: every rule of F_0 passes."""
    p = cgtc.plan(str(repo / "scenarios" / "encounters" / f"{name}.ron"))
    assert p.reached, p.reason
    assert says in p.reason, p.reason
    r = co.judge(p)
    assert r["passed"], r["failed_rules"]


@pytest.mark.parametrize("name", ["enc-018", "enc-098", "enc-221", "enc-332"])
def test_plans_homed_by_the_quiet_return_pass_the_monitor(repo, name):
    _suite_plan_passes_the_monitor(repo, name, "seaman's manoeuvre")


# Encounters where no candidate keeps the monitor's reading quiet and the cheapest loud one
# would break a rule outright (a collision possible soon): the search prefers a costlier one on
# which the monitor sees only a situation begin after the start, met by its manoeuvre
# (crates/planner/src/search/manoeuvre/monitor.rs, `monitor_breach`): a fast crosser from
# starboard (enc-026), two crossing ships from starboard (enc-421). Before that preference they
# failed the monitor's R_G1 (and enc-421 its R_G3; docs/validation.md); the monitor itself is
# the judge here.
@pytest.mark.parametrize("name", ["enc-026", "enc-421"])
def test_plans_that_prefer_no_outright_breach_pass_the_monitor(repo, name):
    _suite_plan_passes_the_monitor(
        repo, name, "TUM's monitor, as the search reads it, would see a situation"
    )


# Encounters met late (a ship already on a collision course at the start): the manoeuvre acts
# at once (crates/planner/src/search/manoeuvre/judge.rs, `Judge::late`); before, the lattice's
# plan failed the monitor (enc-004: two overtakers, R_G1 and R_G3; enc-223: R_G1).
@pytest.mark.parametrize("name", ["enc-004", "enc-223"])
def test_encounters_met_late_and_met_at_once_pass_the_monitor(repo, name):
    _suite_plan_passes_the_monitor(repo, name, "the encounter met late")
