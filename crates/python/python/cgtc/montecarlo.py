"""Monte-Carlo studies of the closed loop on dask.distributed: one ``cgtc.closed_loop`` run per
seed, on the workers of any dask ``Client`` (a ``LocalCluster`` of processes on one machine, or a
cluster across many), gathered in seed order.

dask is an existing engine for this, so a study can leave one machine without cgtc running a
scheduler of its own; cgtc only needs to be importable on the workers. Each run is a pure function
of (scenario, seed) — the loop's sensing errors are seeded, ``timing=False`` writes 0 for the
planning times — so a study gives the same results on a cluster as in one process, seed for
seed (``tests/test_closed_loop.py`` checks it on a ``LocalCluster`` of process workers).

    from dask.distributed import Client, LocalCluster
    import cgtc.montecarlo
    with LocalCluster(n_workers=2, processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
        runs = cgtc.montecarlo.closed_loop_runs(client, "scenarios/closed-loop/surprise-turn.ron", range(100))
"""

from typing import Any, Dict, Iterable, List, Optional

from . import ScenarioLike, closed_loop

__all__ = ["closed_loop_runs", "run_seed"]


def run_seed(scenario: ScenarioLike, seed: int, timing: bool = False) -> Dict[str, Any]:
    """One closed-loop run (:func:`cgtc.closed_loop` with the scenario's library), as a worker
    runs it: importable by name, so dask ships the call, not the code."""
    return closed_loop(scenario, seed=seed, timing=timing)


def closed_loop_runs(
    client: Optional[Any],
    scenario: ScenarioLike,
    seeds: Iterable[int],
    timing: bool = False,
) -> List[Dict[str, Any]]:
    """One :func:`cgtc.closed_loop` run per seed of ``seeds``, in that order: on the workers of the
    dask ``client``, or here one after another when ``client`` is ``None``. A scenario path is
    read on each worker (it must exist there); a dict travels with the task. Errors raise as
    :func:`cgtc.closed_loop` raises them (the first, once all have finished)."""
    seeds = [int(s) for s in seeds]
    if client is None:
        return [run_seed(scenario, s, timing) for s in seeds]
    futures = client.map(run_seed, [scenario] * len(seeds), seeds, [timing] * len(seeds), pure=False)
    return client.gather(futures)
