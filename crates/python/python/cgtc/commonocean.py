"""cgtc.commonocean — TUM's CommonOcean traffic-rule monitor, a second, independent COLREGs judge.

cgtc judges its own plans (``plan.summary["audit_encounters"]``). This module hands a plan to
another judge that shares no code with cgtc: the marine traffic-rule monitor of TU Munich's
CommonOcean project (``commonocean-rules``, rules R_G1 … R_G6 in metric temporal logic, after
Krasowski and Althoff, *Temporal Logic Formalization of Marine Traffic Rules*). It is opt-in::

    pip install "cgtc[commonocean]"        # commonocean-rules 1.0.3, commonocean-io 2025.1
    import cgtc.commonocean as co
    verdict = co.judge(cgtc.plan(cgtc.bundled_scenario("three-ships")))

``import cgtc`` never imports this module or its dependencies (numpy < 2, matplotlib, scipy,
shapely, …); ``import cgtc.commonocean`` imports them all.

The set-up (fixed: published figures were made with it):

- Every ship, the own ship included, is a CommonOcean ``DynamicObstacle`` of type
  ``MOTORVESSEL`` with a ``TrajectoryPrediction`` of ``YPState``\\ s every ``dt_s`` = 10 s
  (time step k is t = k·dt_s): position in metres (x east, y north), orientation
  counter-clockwise from east in radians, orientation = radians(90 − heading_deg) (cgtc headings
  are clockwise from north in degrees; not wrapped, so a turning track stays continuous), and
  velocity the speed over ground.
- Shapes are ``Rectangle(length = the ship's domain radius, width = 50 m)``: the monitor's
  collision radius is the sum of the two lengths, so it is the sum of the two domain radii that
  cgtc keeps apart.
- The own track is interpolated linearly to the 10 s grid (heading unwrapped first); its speed
  over ground is the track's own (central differences of position over time, interpolated
  likewise). The other ships keep course and speed from their t = 0 positions and are sampled
  on the same grid. The own domain radius is ``own_ship.domain_radius_m``, else the cell
  library's radius R (600 m for the embedded library), as cgtc itself defaults it.
- Rule set ``F_0`` (R_G1 safe distance, R_G2 safe speed, R_G3 crossing, R_G4 head-on, R_G5
  overtaking, R_G6 stand-on) is evaluated for the own ship in the monitor's
  ``single_vehicle`` mode with the package's own parameter files.

Two things are done about the monitor (both documented in ``docs/python.md``):

- ``commonocean-rules`` 1.0.3 imports ``shapely.ops.cascaded_union``, which shapely 2.1
  removed; it is aliased to ``unary_union`` (only where missing) before the monitor is imported.
- The monitor feeds each predicate's trace, one sample per time step, to the ``mtl`` package,
  whose evaluation grows with the square of the samples (minutes on a 2000 s plan). ``mtl``
  reads a trace as a piecewise-constant signal, so each trace is first reduced to its change
  points (:func:`change_points`): the same signal, the same verdicts, in milliseconds. Pass
  ``reduce=False`` to evaluate the full traces (the test suite compares the two and the
  monitor's own unmodified evaluation loop).
"""

from __future__ import annotations

import math
import os
import warnings
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

import shapely.ops

if not hasattr(shapely.ops, "cascaded_union"):
    # commonocean-rules 1.0.3 imports it; shapely >= 2.1 dropped it in favour of unary_union.
    shapely.ops.cascaded_union = shapely.ops.unary_union  # type: ignore[attr-defined]

import mtl  # noqa: E402
import rules as _rules_package  # noqa: E402
from commonocean.prediction.prediction import TrajectoryPrediction  # noqa: E402
from commonocean.scenario.obstacle import DynamicObstacle, ObstacleType  # noqa: E402
from commonocean.scenario.scenario import Scenario, ScenarioID  # noqa: E402
from commonocean.scenario.state import YPState  # noqa: E402
from commonocean.scenario.trajectory import Trajectory  # noqa: E402
from commonroad.geometry.shape import Rectangle  # noqa: E402
from rules.common.commonocean_evaluation_ship import CommonOceanObstacleEvaluation  # noqa: E402
from rules.common.helper import OperatingMode, load_yaml  # noqa: E402
from rules.common.utils_ship import create_scenario_vehicles  # noqa: E402
from rules.monitor.traffic_rule_dispatcher_ship import TrafficRuleDispatcher  # noqa: E402

import cgtc  # noqa: E402

__all__ = [
    "GRID_DT_S",
    "SHAPE_WIDTH_M",
    "OWN_SHIP_ID",
    "FIRST_SHIP_ID",
    "to_scenario",
    "track_to_scenario",
    "judge",
    "judge_track",
    "judge_scenario",
    "change_points",
]

GRID_DT_S = 10.0
"""The time step of the CommonOcean scenario (s): the set-up's 10 s grid."""

SHAPE_WIDTH_M = 50.0
"""Every ship's rectangle width (m); the monitor only reads the length (the domain radius)."""

OWN_SHIP_ID = 1
"""The own ship's obstacle id (the monitor's ego vehicle)."""

FIRST_SHIP_ID = 2
"""The obstacle id of the scenario's first other ship; ship j is ``FIRST_SHIP_ID + j``."""

_GRID_EPS = 1e-9
"""Relative slack (of dt) when cutting the grid at the track's ends, for float round-off."""

_RULES_DIR = os.path.dirname(os.path.abspath(_rules_package.__file__)) + os.sep
"""Where commonocean-rules keeps config_ship.yaml and traffic_rules_ship.yaml."""

Trace = List[Tuple[float, bool]]


# ---------------------------------------------------------------------------------------------
# Conversion


def _own_domain_m(scenario: Mapping[str, Any], own_domain_m: Optional[float]) -> float:
    """The own ship's domain radius: the argument, the scenario's, else the library's R."""
    if own_domain_m is not None:
        return float(own_domain_m)
    value = (scenario.get("own_ship") or {}).get("domain_radius_m")
    if value is not None:
        return float(value)
    library = (scenario.get("settings") or {}).get("library")
    lib = cgtc.Library.load(library) if library else cgtc.Library.default()
    return float(lib.radius_m)


def _obstacle(
    obstacle_id: int,
    steps: np.ndarray,
    x_east_m: np.ndarray,
    y_north_m: np.ndarray,
    orientation_rad: np.ndarray,
    speed_mps: np.ndarray,
    length_m: float,
) -> DynamicObstacle:
    """A MOTORVESSEL with a YPState at every grid step (the first is its initial state)."""
    states = [
        YPState(
            position=np.array([float(x), float(y)]),
            orientation=float(o),
            velocity=float(v),
            time_step=int(k),
        )
        for k, x, y, o, v in zip(steps, x_east_m, y_north_m, orientation_rad, speed_mps)
    ]
    shape = Rectangle(length=float(length_m), width=SHAPE_WIDTH_M)
    prediction = TrajectoryPrediction(Trajectory(states[1].time_step, states[1:]), shape)
    return DynamicObstacle(obstacle_id, ObstacleType.MOTORVESSEL, shape, states[0], prediction)


def track_to_scenario(
    scenario: Mapping[str, Any],
    t_s: Sequence[float],
    x_east_m: Sequence[float],
    y_north_m: Sequence[float],
    heading_deg: Sequence[float],
    dt_s: float = GRID_DT_S,
    *,
    own_domain_m: Optional[float] = None,
) -> Tuple[Scenario, DynamicObstacle]:
    """The CommonOcean scenario of an own-ship track (plain arrays: absolute times, metres,
    headings clockwise from north in degrees) among the ``scenario`` dict's other ships.

    Returns the ``Scenario`` and the own ship's ``DynamicObstacle`` (id :data:`OWN_SHIP_ID`,
    the monitor's ego; ship j of ``scenario["ships"]`` is id ``FIRST_SHIP_ID + j``). Time step
    k is t = k·``dt_s``, for every k with k·dt_s within the track's time span.
    """
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(x_east_m, dtype=float)
    y = np.asarray(y_north_m, dtype=float)
    h = np.asarray(heading_deg, dtype=float)
    if not (t.shape == x.shape == y.shape == h.shape) or t.ndim != 1:
        raise ValueError("t_s, x_east_m, y_north_m and heading_deg must be 1-D and of one length")
    if not np.all(np.isfinite(np.concatenate([t, x, y, h]))):
        raise ValueError("the track has a NaN or infinite value")
    if np.any(np.diff(t) < 0):
        raise ValueError("the track's times t_s must not decrease")
    if not dt_s > 0:
        raise ValueError(f"dt_s must be positive, not {dt_s}")
    # Repeated times (cgtc's track repeats each cell's joint): keep the first sample of each.
    t, first = np.unique(t, return_index=True)
    x, y, h = x[first], y[first], np.unwrap(h[first], period=360.0)
    k0 = int(math.ceil(t[0] / dt_s - _GRID_EPS))
    k1 = int(math.floor(t[-1] / dt_s + _GRID_EPS))
    if len(t) < 2 or k1 - k0 < 1:
        raise ValueError(
            f"the track spans {t[-1] - t[0]:.1f} s: it needs two {dt_s:g} s grid times at least"
        )
    steps = np.arange(k0, k1 + 1)
    grid_s = steps * dt_s
    speed = np.hypot(np.gradient(x, t), np.gradient(y, t))
    gx, gy, gh, gv = (np.interp(grid_s, t, a) for a in (x, y, h, speed))

    name = str(scenario.get("name") or "cgtc")
    map_name = "".join(c for c in name.title() if c.isalnum()) or "Cgtc"
    co_scenario = Scenario(dt_s, ScenarioID(map_name=map_name))
    own = _obstacle(
        OWN_SHIP_ID, steps, gx, gy, np.radians(90.0 - gh), gv, _own_domain_m(scenario, own_domain_m)
    )
    co_scenario.add_objects(own)
    for j, ship in enumerate(scenario.get("ships") or []):
        course_rad = math.radians(float(ship["course_deg"]))
        v = float(ship["speed_mps"])
        n = len(steps)
        co_scenario.add_objects(
            _obstacle(
                FIRST_SHIP_ID + j,
                steps,
                float(ship["x_east_m"]) + v * math.sin(course_rad) * grid_s,
                float(ship["y_north_m"]) + v * math.cos(course_rad) * grid_s,
                np.full(n, math.radians(90.0 - float(ship["course_deg"]))),
                np.full(n, v),
                float(ship["domain_radius_m"]),
            )
        )
    return co_scenario, own


def to_scenario(
    plan: "cgtc.Plan",
    scenario: Optional[Mapping[str, Any]] = None,
    dt_s: float = GRID_DT_S,
    *,
    own_domain_m: Optional[float] = None,
) -> Tuple[Scenario, DynamicObstacle]:
    """The CommonOcean scenario of a :class:`cgtc.Plan`: its track (``plan.track``) among the
    ships of ``scenario`` (default: the metric scenario the plan was made for,
    ``plan.scenario``). Returns the ``Scenario`` and the own ship's ``DynamicObstacle``."""
    sc = plan.scenario if scenario is None else scenario
    tr = plan.track
    return track_to_scenario(
        sc,
        tr["t_s"],
        tr["x_east_m"],
        tr["y_north_m"],
        tr["heading_deg"],
        dt_s,
        own_domain_m=own_domain_m,
    )


# ---------------------------------------------------------------------------------------------
# The change-point reduction


def change_points(trace: Sequence[Tuple[float, Any]]) -> Trace:
    """A trace ``[(t, value), …]`` reduced to its first sample and every sample whose value
    differs from the one before.

    ``mtl`` reads a trace as a piecewise-constant signal that holds each value from its time to
    the next sample's and the last value for ever after, so the reduced trace is the same
    signal: samples that repeat the value before them carry no information.
    """
    out: Trace = []
    for t, v in trace:
        if not out or v != out[-1][1]:
            out.append((t, v))
    return out


# ---------------------------------------------------------------------------------------------
# Judging


def _rule_sets(rule_set: Union[str, Iterable[str]]) -> List[str]:
    return [rule_set] if isinstance(rule_set, str) else list(rule_set)


def _evaluation(
    co_scenario: Scenario, ego_id: int, rule_sets: List[str]
) -> CommonOceanObstacleEvaluation:
    """The monitor's evaluation object, set to judge the one ego ship (single_vehicle mode)."""
    known = load_yaml(_RULES_DIR + "traffic_rules_ship.yaml")["traffic_rule_sets"]
    unknown = [r for r in rule_sets if r not in known]
    if unknown or not rule_sets:
        raise ValueError(
            f"unknown rule set {(unknown or [None])[0]!r}: the monitor has {sorted(known)}"
        )
    ev = CommonOceanObstacleEvaluation(_RULES_DIR, rule_sets)
    ev.simulation_param["operating_mode"] = "single_vehicle"
    ev.simulation_param["ego_vehicle_id"] = ego_id
    ev.simulation_param["mode"] = "monitor"
    ev.simulation_param["generate_viz"] = False
    ev.simulation_param["dt"] = co_scenario.dt
    return ev


def _violations(
    body: Any, traces: Dict[str, Trace], dt_s: float, steps_range: Tuple[int, int]
) -> Tuple[List[List[Optional[float]]], List[int]]:
    """Where a rule's body (the formula under its outer G) is false, as the monitor evaluates
    it: merged intervals ``[start_s, end_s]`` (absolute times; ``end_s`` None: to the end of the
    trace) and the time steps k whose interval [k·dt, (k+1)·dt) overlaps one.

    The monitor's traces start at 0 s at the first time step, ``steps_range[0]``."""
    first, last = steps_range
    offset_s = first * dt_s
    signal = [(t + offset_s, ok) for t, ok in body(traces, time=None, quantitative=False)]
    intervals: List[List[Optional[float]]] = []
    for i, (t, ok) in enumerate(signal):
        end = signal[i + 1][0] if i + 1 < len(signal) else None
        if ok:
            continue
        if intervals and intervals[-1][1] is not None and abs(intervals[-1][1] - t) < 1e-9:
            intervals[-1][1] = end
        else:
            intervals.append([t, end])
    steps: set = set()
    for start, end in intervals:
        k_start = int(math.floor(start / dt_s + _GRID_EPS))
        k_end = last if end is None else int(math.ceil(end / dt_s - _GRID_EPS)) - 1
        steps.update(range(max(k_start, first), min(max(k_end, k_start), last) + 1))
    rounded = [[round(a, 6), None if b is None else round(b, 6)] for a, b in intervals]
    return rounded, sorted(steps)


def _evaluate(
    monitor: Any, traces: Dict[str, Trace], reduce: bool, dt_s: float, steps_range: Tuple[int, int]
) -> Dict[str, Any]:
    """One rule on one set of predicate traces: the verdict and where it is violated."""
    if reduce:
        traces = {name: change_points(tr) for name, tr in traces.items()}
    passed = bool(monitor._monitor(traces, quantitative=False))
    phi = monitor._monitor
    out: Dict[str, Any] = {"passed": passed, "violated_steps": None, "violated_s": None}
    if isinstance(phi, mtl.G) and phi.interval[0] == 0 and phi.interval[1] == float("inf"):
        intervals, steps = _violations(phi.arg, traces, dt_s, steps_range)
        if bool(intervals) == (not passed):  # the body's signal explains the verdict
            out["violated_s"], out["violated_steps"] = intervals, steps
    return out


def judge_scenario(
    co_scenario: Scenario,
    ego: Union[DynamicObstacle, int] = OWN_SHIP_ID,
    rule_set: Union[str, Iterable[str]] = "F_0",
    *,
    reduce: bool = True,
    ship_names: Optional[Mapping[int, str]] = None,
) -> Dict[str, Any]:
    """Judges the ego ship of a CommonOcean scenario with the monitor's rule set(s).

    Returns a plain dict: ``passed`` (every rule), ``failed_rules``, and ``rules``: per rule
    ``passed`` and ``violated_steps`` (the time steps k, t = k·dt, whose interval
    [k·dt, (k+1)·dt) holds a time at which the rule's formula fails); for a rule judged against
    each other ship (R_G1, R_G3–R_G6) ``ships``: per ship ``id``, ``ship`` (its index in the
    cgtc scenario: id − FIRST_SHIP_ID), ``name``, ``passed``, ``violated_steps``,
    ``violated_s`` (merged intervals ``[start_s, end_s]``, ``end_s`` None for "to the end");
    for a rule of the ego alone (R_G2) ``violated_s`` at the rule's level. ``violated_*`` are
    None where the formula is not ``G(body)`` (then only the verdict is known).
    """
    ego_id = ego if isinstance(ego, int) else ego.obstacle_id
    sets = _rule_sets(rule_set)
    ev = _evaluation(co_scenario, ego_id, sets)
    dt_s = float(co_scenario.dt)
    dispatcher = TrafficRuleDispatcher(
        ev._traffic_rules_forward,
        ev._traffic_rule_sets,
        ev.simulation_param,
        ev._traffic_rules_param,
        ev.activated_traffic_rule_sets,
        ev._vehicle_dependent_rules,
        ev._operating_mode,
        ev._constraint_param,
        None,
    )
    ego_ship, others = create_scenario_vehicles(
        co_scenario.obstacle_by_id(ego_id),
        ev.ego_vehicle_param,
        ev._other_vehicles_param,
        co_scenario.dynamic_obstacles,
    )
    steps_range = (min(ego_ship.time_steps), max(ego_ship.time_steps))
    with np.errstate(
        divide="ignore", invalid="ignore"
    ):  # the monitor's half-space test divides by cos
        predicates = dispatcher.evaluate_predicates(ego_ship, others, (0, 1), OperatingMode.MONITOR)

    def trace(pred: str, vehicle_id: int) -> Trace:
        # As the monitor builds them: the i-th evaluated sample at t = i·dt.
        return [(i * dt_s, bool(v)) for i, v in enumerate(predicates[pred][vehicle_id].values())]

    names = dict(ship_names or {})
    result_rules: Dict[str, Dict[str, Any]] = {}
    for monitor in dispatcher._monitors_forward:
        if not monitor.vehicle_dependency:
            r = _evaluate(
                monitor,
                {p: trace(p, ego_ship.id) for p in monitor.predicates},
                reduce,
                dt_s,
                steps_range,
            )
            result_rules[monitor.name] = r
            continue
        per_ship = []
        for vehicle in others:
            traces = {}
            for p in monitor.predicates:
                by_vehicle = predicates[p]
                if by_vehicle.get(vehicle.id) is not None:
                    traces[p] = trace(p, vehicle.id)
                elif by_vehicle.get(ego_ship.id) is not None:
                    traces[p] = trace(p, ego_ship.id)
                else:
                    raise RuntimeError(f"the monitor evaluated no predicate {p} for {monitor.name}")
            r = _evaluate(monitor, traces, reduce, dt_s, steps_range)
            per_ship.append(
                {
                    "id": vehicle.id,
                    "ship": vehicle.id - FIRST_SHIP_ID if vehicle.id >= FIRST_SHIP_ID else None,
                    "name": names.get(vehicle.id),
                    **r,
                }
            )
        steps = None
        if all(s["violated_steps"] is not None for s in per_ship):
            steps = sorted({k for s in per_ship for k in s["violated_steps"]})
        result_rules[monitor.name] = {
            "passed": all(
                s["passed"] for s in per_ship
            ),  # no other ship: passed, as the monitor says
            "violated_steps": steps,
            "ships": per_ship,
        }
    failed = [name for name, r in result_rules.items() if not r["passed"]]
    return {
        "passed": not failed,
        "failed_rules": failed,
        "rule_set": sets[0] if isinstance(rule_set, str) else sets,
        "dt_s": dt_s,
        "steps": len(ego_ship.time_steps),
        "reduced": bool(reduce),
        "rules": result_rules,
    }


def judge_track(
    scenario: Mapping[str, Any],
    t_s: Sequence[float],
    x_east_m: Sequence[float],
    y_north_m: Sequence[float],
    heading_deg: Sequence[float],
    rule_set: Union[str, Iterable[str]] = "F_0",
    *,
    dt_s: float = GRID_DT_S,
    reduce: bool = True,
    own_domain_m: Optional[float] = None,
) -> Dict[str, Any]:
    """:func:`judge` for an own-ship track given as plain arrays (any planner's)."""
    co_scenario, own = track_to_scenario(
        scenario, t_s, x_east_m, y_north_m, heading_deg, dt_s, own_domain_m=own_domain_m
    )
    names = {FIRST_SHIP_ID + j: s.get("name") for j, s in enumerate(scenario.get("ships") or [])}
    return judge_scenario(co_scenario, own, rule_set, reduce=reduce, ship_names=names)


def judge(
    plan: "cgtc.Plan",
    scenario: Optional[Mapping[str, Any]] = None,
    rule_set: Union[str, Iterable[str]] = "F_0",
    *,
    dt_s: float = GRID_DT_S,
    reduce: bool = True,
    own_domain_m: Optional[float] = None,
) -> Dict[str, Any]:
    """Judges a :class:`cgtc.Plan`'s track with TUM's CommonOcean monitor (rule set ``F_0``,
    the own ship in ``single_vehicle`` mode); ``scenario`` defaults to ``plan.scenario``.

    Returns a plain dict (JSON-ready), described at :func:`judge_scenario`: ``passed``,
    ``failed_rules`` and per rule the verdict, the violated time steps and, for rules judged
    against each other ship, the same per ship.
    """
    sc = plan.scenario if scenario is None else scenario
    tr = plan.track
    return judge_track(
        sc,
        tr["t_s"],
        tr["x_east_m"],
        tr["y_north_m"],
        tr["heading_deg"],
        rule_set,
        dt_s=dt_s,
        reduce=reduce,
        own_domain_m=own_domain_m,
    )


def _monitor_verdicts(
    co_scenario: Scenario,
    ego: Union[DynamicObstacle, int] = OWN_SHIP_ID,
    rule_set: Union[str, Iterable[str]] = "F_0",
) -> Dict[str, bool]:
    """The verdicts of the monitor's own, unmodified evaluation loop on the full traces
    (``R_G1_veh_<id>``, ``R_G2``, …): slow (minutes on long plans); for tests."""
    ego_id = ego if isinstance(ego, int) else ego.obstacle_id
    ev = _evaluation(co_scenario, ego_id, _rule_sets(rule_set))
    with np.errstate(divide="ignore", invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        result = ev._execute_evaluation(co_scenario)
    ((vehicle_id, verdicts),) = result
    assert vehicle_id == ego_id
    return {k: bool(v) for k, v in verdicts.items()}
