"""cgtc — Circle Grid Trajectory Cell motion planning for unmanned surface vehicles.

Plan a ship's route among static obstacles and moving ships with tracks that come from a 3-DOF
MMG hydrodynamic model, with the rudder command of every step, and run the MMG manoeuvres.

Scenarios are plain dicts with the fields of the RON scenario format (docs/scenario-format.md);
positions are metres in the local east-north plane, or latitude/longitude with an ``origin``.
Plans come back as :class:`Plan`: ``plan.summary`` is the dict of plan.json (the same bytes the
``cgtc plan`` command writes), ``plan.track`` a numpy structured array. Everything converts to
plain dicts and JSON, so a process pool or a cluster framework can ship scenarios and plans.

Conventions: x east, y north (m), headings clockwise from north (deg), rudder positive to
starboard; units in every name.

Planning releases the GIL: threads plan in parallel (see :func:`plan_many`).
"""

from __future__ import annotations

import functools
import json
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, TypeVar, Union

import numpy as np

from . import _cgtc

__version__: str = _cgtc.__version__

__all__ = [
    "CgtcError",
    "ParseError",
    "InvalidFieldError",
    "UnknownVesselError",
    "InfeasibleError",
    "LibraryError",
    "ModelError",
    "CgtcIOError",
    "Library",
    "Plan",
    "Manoeuvre",
    "bundled_scenarios",
    "bundled_scenario",
    "bundled_vessels",
    "load_scenario",
    "scenario_from_ron",
    "scenario_to_ron",
    "validate_scenario",
    "plan",
    "plan_many",
    "closed_loop",
    "turning",
    "zigzag",
    "simulate",
]

Scenario = Dict[str, Any]
"""A scenario: a dict with the fields of the RON scenario format."""


class CgtcError(Exception):
    """An error from cgtc. ``kind`` sorts it, ``field`` names the field at fault (or ``None``),
    ``message`` is the same text the ``cgtc`` command prints."""

    def __init__(self, kind: str, message: str, field: Optional[str] = None) -> None:
        super().__init__(message)
        self.kind = kind
        self.message = message
        self.field = field


class ParseError(CgtcError, ValueError):
    """Input that cannot be parsed (malformed RON or JSON, a wrong type)."""


class InvalidFieldError(CgtcError, ValueError):
    """A field out of range; ``field`` is its path, e.g. ``obstacles[0].radius_m``."""


class UnknownVesselError(InvalidFieldError):
    """A vessel name that is neither bundled nor a readable vessel file."""


class InfeasibleError(CgtcError, ValueError):
    """A scenario that is inconsistent as a whole (a start inside an obstacle, …)."""


class LibraryError(CgtcError):
    """A cell library that is corrupted, malformed, or built for another ship."""


class ModelError(CgtcError):
    """The ship model could not complete a simulation."""


class CgtcIOError(CgtcError, OSError):
    """A file that cannot be read or written."""


_KINDS: Dict[str, type] = {
    "parse": ParseError,
    "invalid_field": InvalidFieldError,
    "unknown_vessel": UnknownVesselError,
    "infeasible": InfeasibleError,
    "library": LibraryError,
    "model": ModelError,
    "io": CgtcIOError,
}

F = TypeVar("F", bound=Callable[..., Any])


def _translated(fn: F) -> F:
    """Re-raises the native module's errors as this package's exception classes."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except _cgtc.NativeError as e:
            kind, message, field = e.args
            raise _KINDS.get(kind, CgtcError)(kind, message, field) from None

    return wrapper  # type: ignore[return-value]


def _structured(columns: Dict[str, np.ndarray]) -> np.ndarray:
    """Columns of equal length as one numpy structured array (in the given order)."""
    names = list(columns)
    n = len(columns[names[0]]) if names else 0
    out = np.empty(n, dtype=[(k, columns[k].dtype) for k in names])
    for k in names:
        out[k] = columns[k]
    return out


def _scenario_text(scenario: "ScenarioLike") -> Tuple[str, str]:
    """A scenario dict or RON file path as the native module's JSON text, and its origin (the
    name errors give)."""
    if isinstance(scenario, dict):
        return _to_json(scenario), str(scenario.get("name", "<dict>"))
    if isinstance(scenario, (str, os.PathLike)):
        origin = os.fspath(scenario)
        return _cgtc.scenario_load(origin), origin
    raise ParseError("parse", f"a scenario is a dict or a path, not {type(scenario).__name__}")


def _to_json(scenario: Scenario) -> str:
    if not isinstance(scenario, dict):
        raise ParseError("parse", f"a scenario is a dict, not {type(scenario).__name__}")
    try:
        return json.dumps(scenario, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise ParseError("parse", f"the scenario dict is not plain JSON data: {e}") from None


# ---------------------------------------------------------------------------------------------
# Cell libraries


class Library:
    """A trajectory-cell library: every cell of one ship for one circle radius.

    Immutable; one library is shared (never copied) by every plan that uses it, across threads.
    """

    __slots__ = ("_native",)

    def __init__(self, native: Any) -> None:
        self._native = native

    @classmethod
    @_translated
    def default(cls) -> "Library":
        """The embedded default library (``paper-usv``, R = 600 m)."""
        return cls(_cgtc.Library.default())

    @classmethod
    @_translated
    def load(cls, path: Union[str, os.PathLike]) -> "Library":
        """Loads a library file; its checksum, vessel and structure are checked."""
        return cls(_cgtc.Library.load(os.fspath(path)))

    @classmethod
    @_translated
    def build(
        cls,
        vessel: str = "paper-usv",
        radius_m: float = 600.0,
        rudder_step_deg: Optional[float] = None,
        step_s: Optional[float] = None,
        parallel: bool = True,
    ) -> "Library":
        """Builds the library of ``vessel`` (a bundled name or a vessel file) by simulating every
        cell with the MMG model (the GIL is released while it runs)."""
        return cls(_cgtc.Library.build(vessel, radius_m, rudder_step_deg, step_s, parallel))

    @_translated
    def save(self, path: Union[str, os.PathLike]) -> None:
        """Writes the library file (whole or not at all: through a temporary file)."""
        self._native.save(os.fspath(path))

    def to_text(self) -> str:
        """The library file's text (RON)."""
        return self._native.to_text()

    @property
    def vessel(self) -> str:
        """The vessel it was built for."""
        return self._native.vessel

    @property
    def radius_m(self) -> float:
        """The circle radius R (m)."""
        return self._native.radius_m

    @property
    def speed_mps(self) -> float:
        """The service speed every cell starts and ends at (m/s)."""
        return self._native.speed_mps

    @property
    def hold_time_s(self) -> float:
        """The calibrated rudder hold time (s)."""
        return self._native.hold_time_s

    @property
    def checksum(self) -> str:
        """The content checksum (FNV-1a 64, hex)."""
        return self._native.checksum

    @property
    def rudder_range_deg(self) -> Tuple[float, float]:
        """The smallest and largest rudder angle of its cells (deg)."""
        return self._native.rudder_range_deg

    def __len__(self) -> int:
        return self._native.cell_count

    def cells(self) -> np.ndarray:
        """Each cell's rudder angle δ0, end heading change θ and central angle α (deg), as a
        structured array with fields ``rudder_deg``, ``heading_change_deg``,
        ``central_angle_deg``."""
        rows = self._native.cell_angles_deg()
        a = np.array(rows, dtype=float).reshape(-1, 3)
        return _structured(
            {
                "rudder_deg": a[:, 0].copy(),
                "heading_change_deg": a[:, 1].copy(),
                "central_angle_deg": a[:, 2].copy(),
            }
        )

    def __repr__(self) -> str:
        return self._native.__repr__()


# ---------------------------------------------------------------------------------------------
# Scenarios


def bundled_scenarios() -> List[str]:
    """The names of the bundled scenarios."""
    return list(_cgtc.scenario_bundled_names())


def bundled_vessels() -> List[str]:
    """The names of the bundled vessels."""
    return list(_cgtc.bundled_vessels())


@_translated
def bundled_scenario(name: str) -> Scenario:
    """A bundled scenario as a dict."""
    return json.loads(_cgtc.scenario_bundled(name))


@_translated
def load_scenario(path: Union[str, os.PathLike]) -> Scenario:
    """Reads and validates a scenario RON file; the dict is metric (a latitude/longitude file's
    positions are converted, its ``origin`` kept)."""
    return json.loads(_cgtc.scenario_load(os.fspath(path)))


@_translated
def scenario_from_ron(text: str, origin: str = "<string>") -> Scenario:
    """Parses and validates scenario RON text; ``origin`` names it in errors."""
    return json.loads(_cgtc.scenario_from_ron(text, origin))


@_translated
def scenario_to_ron(scenario: Scenario) -> str:
    """The scenario (validated) as RON text, as the ``cgtc`` command reads it."""
    return _cgtc.scenario_to_ron(_to_json(scenario), "<dict>")


@_translated
def validate_scenario(scenario: Scenario) -> Scenario:
    """Validates a scenario dict and returns it complete and metric (defaults filled in,
    latitude/longitude positions converted to the origin's east-north plane)."""
    return json.loads(_cgtc.scenario_resolve(_to_json(scenario), "<dict>"))


# ---------------------------------------------------------------------------------------------
# Planning


class Plan:
    """A planned route, audited by an independent MMG re-simulation.

    ``reached`` is true only when the plan reached the destination and passed its audit.
    """

    __slots__ = ("_native", "_summary")

    def __init__(self, native: Any) -> None:
        self._native = native
        self._summary: Optional[Dict[str, Any]] = None

    @property
    def status(self) -> str:
        """``"reached"`` or ``"failed"``."""
        return self._native.status

    @property
    def reached(self) -> bool:
        """Whether the plan reached the destination and passed its audit."""
        return self._native.status == "reached"

    @property
    def reason(self) -> str:
        """Why the plan ended so."""
        return self._native.reason

    @property
    def summary(self) -> Dict[str, Any]:
        """plan.json as a dict (steps, distances, audit, encounters, timing)."""
        if self._summary is None:
            self._summary = json.loads(self._native.json(False))
        return self._summary

    def to_dict(self, no_timing: bool = False) -> Dict[str, Any]:
        """plan.json as a new dict (timings zero with ``no_timing``, for comparisons)."""
        return json.loads(self._native.json(no_timing))

    def json(self, no_timing: bool = False) -> str:
        """plan.json's text, byte for byte as ``cgtc plan --out`` writes it."""
        return self._native.json(no_timing)

    @property
    def track(self) -> np.ndarray:
        """The planned track sample by sample: a structured array with fields ``step``,
        ``t_s``, ``x_east_m``, ``y_north_m``, ``heading_deg``, ``rudder_deg`` (and ``lat_deg``,
        ``lon_deg`` when the scenario has an origin)."""
        return _structured(dict(self._native.track_columns()))

    def trajectory_csv(self) -> str:
        """trajectory.csv's text."""
        return self._native.trajectory_csv()

    @_translated
    def geojson(self) -> Dict[str, Any]:
        """The plan as a GeoJSON FeatureCollection (WGS84 with a scenario origin)."""
        return json.loads(self._native.geojson())

    def replay_html(self) -> str:
        """replay.html's text (``cgtc plan --out``): the plan played back in time, every ship at
        the same instant with its domain, the COLREGs events as they happen; one self-contained
        page that opens in a browser with no network."""
        return self._native.replay_html()

    @property
    def scenario(self) -> Scenario:
        """The (metric, validated) scenario the plan is for."""
        return json.loads(self._native.scenario_json())

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"Plan({s['scenario']!r}, {self.status}, {len(s['steps'])} cells, "
            f"{s['distance_m']:.0f} m)"
        )


ScenarioLike = Union[Scenario, str, os.PathLike]


@_translated
def plan(
    scenario: ScenarioLike,
    planner: str = "search",
    library: Optional[Library] = None,
) -> Plan:
    """Plans a scenario (a dict, or the path of a RON file) with ``planner``: ``"search"`` (the
    space-time search with COLREGs, the default), ``"step"`` (the paper's step rule) or
    ``"grid"`` (the grid baseline). ``library``: a :class:`Library`; by default the scenario's
    ``settings.library`` file or the embedded default. The GIL is released while planning.
    """
    native_lib = library._native if library is not None else None
    text, origin = _scenario_text(scenario)
    return Plan(_cgtc.plan(text, planner, native_lib, origin))


def plan_many(
    scenarios: Iterable[ScenarioLike],
    planner: str = "search",
    library: Optional[Library] = None,
    threads: Optional[int] = None,
) -> List[Plan]:
    """Plans many scenarios on ``threads`` threads (default: the CPU count), in order. Bad input
    raises as :func:`plan` does (the first failure, after the others finish)."""
    items = list(scenarios)
    n = threads if threads is not None else (os.cpu_count() or 1)
    if n <= 1:
        return [plan(s, planner, library) for s in items]
    with ThreadPoolExecutor(max_workers=n) as pool:
        return list(pool.map(lambda s: plan(s, planner, library), items))


@_translated
def closed_loop(
    scenario: ScenarioLike,
    seed: int = 0,
    library: Optional[Library] = None,
    timing: bool = True,
) -> Dict[str, Any]:
    """The closed loop (``cgtc simulate``, docs/closed-loop.md): the plan sailed through the ship
    model while the other ships keep or alter course (their ``behaviour``), sensed with the
    errors of ``settings.simulation.sensing`` seeded by ``seed``, replanned when the world is
    not as predicted. Returns a dict: ``summary`` (summary.json's content), ``events`` (a list
    of dicts, events.jsonl's lines), ``tracks_csv`` (tracks.csv's text), ``plot_svg``
    (plot.svg's text), ``geojson`` (plan.geojson's content: the executed tracks) and
    ``replay_html`` (replay.html's text: the run played back in time). ``timing=False``
    writes 0 for the planning times, for byte-identical results. (Named so because
    :func:`simulate` is the ship model's free run.) The GIL is released while it runs.
    """
    native_lib = library._native if library is not None else None
    text, origin = _scenario_text(scenario)
    summary, events, tracks, svg, geojson, replay = _cgtc.closed_loop(
        text, seed, native_lib, origin, timing
    )
    return {
        "summary": json.loads(summary),
        "events": [json.loads(line) for line in events.splitlines() if line],
        "tracks_csv": tracks,
        "plot_svg": svg,
        "geojson": json.loads(geojson),
        "replay_html": replay,
    }


# ---------------------------------------------------------------------------------------------
# The ship model


class Manoeuvre:
    """A standard manoeuvre's result: ``indices`` (a dict: advance, transfer, overshoots, IMO
    verdict, …) and ``track`` (a structured array: ``t_s``, ``x_east_m``, ``y_north_m``,
    ``heading_deg``, ``u_mps``, ``v_mps``, ``r_degps``, ``rudder_deg``, ``propeller_rps``)."""

    __slots__ = ("indices", "track")

    def __init__(self, indices: Dict[str, Any], track: np.ndarray) -> None:
        self.indices = indices
        self.track = track

    def __repr__(self) -> str:
        return f"Manoeuvre({self.indices!r}, {len(self.track)} samples)"


@_translated
def turning(vessel: str = "paper-usv", rudder_deg: float = 35.0) -> Manoeuvre:
    """The turning-circle test (approach at the service speed, rudder to ``rudder_deg``, on to
    540° of heading change)."""
    indices, track = _cgtc.turning(vessel, float(rudder_deg))
    return Manoeuvre(json.loads(indices), _structured(dict(track)))


@_translated
def zigzag(vessel: str = "paper-usv", angle_deg: float = 10.0) -> Manoeuvre:
    """The zig-zag test ``angle_deg``/``angle_deg``, first to starboard."""
    indices, track = _cgtc.zigzag(vessel, float(angle_deg))
    return Manoeuvre(json.loads(indices), _structured(dict(track)))


@_translated
def simulate(
    vessel: str,
    commands: Sequence[Tuple[float, float]],
    duration_s: float,
    governor: bool = False,
) -> np.ndarray:
    """Simulates a rudder schedule from straight running north at the service speed:
    ``commands`` are ``(t_s, rudder_deg)`` command changes (before the first the command is 0).
    With ``governor`` the speed governor holds the service speed, else the propeller rate is
    constant. Returns the track as :class:`Manoeuvre` tracks are."""
    cmds = [(float(t), float(d)) for t, d in commands]
    return _structured(dict(_cgtc.simulate(vessel, cmds, float(duration_s), governor)))
