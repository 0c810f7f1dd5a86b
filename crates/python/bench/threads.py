"""Planning throughput from Python in 1 and 2 threads (the GIL is released while planning).

    python crates/python/bench/threads.py [--dir scenarios/static] [--count 1000] [--planner search]

Loads the scenarios first (as dicts), then times `cgtc.plan_many` over all of them with
threads=1 and threads=2, alternating three times, and prints the best of each and the ratio.
Speed is a measurement, reported in docs/performance.md, never a test.
"""

import argparse
import pathlib
import time

import cgtc


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", default="scenarios/static")
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--planner", default="search")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    files = sorted(pathlib.Path(a.dir).glob("*.ron"))[: a.count]
    scenarios = [cgtc.load_scenario(f) for f in files]
    lib = cgtc.Library.default()
    best = {1: float("inf"), 2: float("inf")}
    reached = {}
    for _ in range(a.rounds):
        for threads in (1, 2):
            t0 = time.perf_counter()
            plans = cgtc.plan_many(scenarios, a.planner, lib, threads=threads)
            best[threads] = min(best[threads], time.perf_counter() - t0)
            reached[threads] = sum(p.reached for p in plans)
    n = len(scenarios)
    print(f"{n} scenarios from {a.dir}, planner {a.planner}: reached {reached[1]} / {reached[2]}")
    for t in (1, 2):
        print(f"  {t} thread(s): {best[t]:.2f} s ({1e3 * best[t] / n:.2f} ms per plan)")
    print(f"  speed-up 2 vs 1: {best[1] / best[2]:.2f}x")


if __name__ == "__main__":
    main()
