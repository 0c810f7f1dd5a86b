#!/usr/bin/env python3
"""Plans a directory of scenarios with cgtc and judges every plan twice: by cgtc's own COLREGs
judge (the plan's ``audit_encounters``, judged on the audit's re-simulated track) and by TUM's
CommonOcean traffic-rule monitor (``cgtc.commonocean``, rule set F_0).

Writes one JSON line per plan (``--out``, default stdout) and a summary on stderr: how many
plans pass TUM's monitor, the failures per rule, and how the two judges agree.

    python crates/python/tools/commonocean_suite.py scenarios/encounters --every 5 --out co.jsonl

Needs the ``commonocean`` extra (``pip install "cgtc[commonocean]"``, or the environment that
``crates/python/run-commonocean-tests.sh`` makes).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Dict, List, Optional

RULES = ["R_G1", "R_G2", "R_G3", "R_G4", "R_G5", "R_G6"]


def ours(plan: Any) -> Dict[str, Any]:
    """cgtc's own verdict: every encounter of the audited track compliant (the planned track's
    ``encounters`` when there is no audit)."""
    s = plan.summary
    encounters = s.get("audit_encounters")
    source = "audit_encounters"
    if encounters is None:
        encounters, source = s.get("encounters"), "encounters"
    if encounters is None:
        return {"compliant": None, "source": None, "with_duty": None, "violations": []}
    return {
        "compliant": all(e["compliant"] for e in encounters),
        "source": source,
        "with_duty": any(e["role"] != "none" for e in encounters),
        "violations": [
            {"ship": e["ship"], "type": e["type"], "violations": e["violations"]}
            for e in encounters
            if not e["compliant"]
        ],
    }


def tum(plan: Any, rule_set: str) -> Dict[str, Any]:
    """TUM's verdict, per rule: passed, the violated steps, the ships it failed against."""
    import cgtc.commonocean as co

    r = co.judge(plan, rule_set=rule_set)
    rules = {}
    for name, v in r["rules"].items():
        entry = {"passed": v["passed"], "violated_steps": v["violated_steps"]}
        if "ships" in v:
            entry["failed_ships"] = [s["ship"] for s in v["ships"] if not s["passed"]]
        rules[name] = entry
    return {
        "passed": r["passed"],
        "failed_rules": r["failed_rules"],
        "steps": r["steps"],
        "rules": rules,
    }


def judge_file(path: str, planner: str, rule_set: str) -> Dict[str, Any]:
    """Plans one scenario file and judges the plan: one JSON line's content."""
    import cgtc

    t0 = time.perf_counter()
    plan = cgtc.plan(path, planner=planner)
    t1 = time.perf_counter()
    line: Dict[str, Any] = {
        "file": os.path.basename(path),
        "scenario": plan.summary.get("scenario"),
        "planner": planner,
        "ships": len(plan.scenario.get("ships") or []),
        "reached": plan.reached,
        "reason": None if plan.reached else plan.reason,
        "ours": ours(plan),
        "tum": None,
        "tum_error": None,
    }
    if len(plan.track) >= 2:
        try:
            line["tum"] = tum(plan, rule_set)
        except ValueError as e:  # a track too short for two grid times
            line["tum_error"] = str(e)
    else:
        line["tum_error"] = "no track"
    line["plan_s"] = round(t1 - t0, 3)
    line["judge_s"] = round(time.perf_counter() - t1, 3)
    return line


def summary(lines: List[Dict[str, Any]], wall_s: float, args: argparse.Namespace) -> str:
    n = len(lines)
    reached = sum(1 for x in lines if x["reached"])
    judged = [x for x in lines if x["tum"] is not None]
    tum_pass = sum(1 for x in judged if x["tum"]["passed"])
    ours_ok = sum(1 for x in lines if x["reached"] and x["ours"]["compliant"])
    which = "every file" if args.every == 1 else f"every {args.every}-th file"
    out = [
        f"{n} plans ({args.dir}, {which}, planner {args.planner}, rule set {args.rule_set})",
        f"reached: {reached}/{n}; cgtc compliant (reached, every audited encounter): {ours_ok}/{n}",
        f"TUM monitor passed: {tum_pass}/{n} (judged {len(judged)}; of the reached: "
        f"{sum(1 for x in judged if x['reached'] and x['tum']['passed'])}/{reached})",
    ]
    per_rule: Dict[str, int] = {}
    per_pair: Dict[str, int] = (
        {}
    )  # (plan, other ship) verdicts, as the monitor keys them (R_G1_veh_<id>)
    for x in judged:
        for rule, v in x["tum"]["rules"].items():
            per_rule[rule] = per_rule.get(rule, 0) + (0 if v["passed"] else 1)
            failed = len(v["failed_ships"]) if "failed_ships" in v else int(not v["passed"])
            per_pair[rule] = per_pair.get(rule, 0) + failed
    pairs = sum(x["ships"] for x in judged)
    out.append(
        "TUM failures per rule (plans): " + ", ".join(f"{r} {c}" for r, c in per_rule.items())
    )
    out.append(
        f"TUM failures per rule ((plan, ship) pairs, of {pairs}): "
        + ", ".join(f"{r} {c}" for r, c in per_pair.items())
    )
    both = [x for x in judged if x["reached"] and x["ours"]["compliant"] is not None]
    table = {(a, b): 0 for a in (True, False) for b in (True, False)}
    for x in both:
        table[(x["ours"]["compliant"], x["tum"]["passed"])] += 1
    out.append(
        "cgtc compliant & TUM passed {}, cgtc compliant & TUM failed {}, "
        "cgtc non-compliant & TUM passed {}, both failed {}".format(
            table[(True, True)], table[(True, False)], table[(False, True)], table[(False, False)]
        )
    )
    errors = [x for x in lines if x["tum_error"]]
    if errors:
        out.append(f"not judged by TUM: {len(errors)} ({', '.join(x['file'] for x in errors)})")
    out.append(f"wall-clock {wall_s:.1f} s on {args.jobs} process(es)")
    return "\n".join(out)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", help="a directory of scenario RON files (e.g. scenarios/encounters)")
    ap.add_argument("--every", type=int, default=1, help="take every N-th file (sorted by name)")
    ap.add_argument("--planner", choices=["search", "step"], default="search")
    ap.add_argument("--rule-set", default="F_0", help="the monitor's rule set (default F_0)")
    ap.add_argument("--out", help="write the JSON lines here (default: stdout)")
    ap.add_argument("--jobs", type=int, default=1, help="processes (default 1)")
    args = ap.parse_args(argv)
    if args.every < 1 or args.jobs < 1:
        ap.error("--every and --jobs must be at least 1")
    try:
        files = sorted(f for f in os.listdir(args.dir) if f.endswith(".ron"))
    except OSError as e:
        ap.error(f"cannot read {args.dir}: {e}")
    paths = [os.path.join(args.dir, f) for f in files[:: args.every]]
    if not paths:
        ap.error(f"no .ron files in {args.dir}")

    out = open(args.out, "w") if args.out else sys.stdout
    t0 = time.perf_counter()
    lines: List[Dict[str, Any]] = []
    try:
        if args.jobs == 1:
            results = (judge_file(p, args.planner, args.rule_set) for p in paths)
            pool = None
        else:
            pool = ProcessPoolExecutor(args.jobs, mp_context=multiprocessing.get_context("spawn"))
            n = len(paths)
            results = pool.map(judge_file, paths, [args.planner] * n, [args.rule_set] * n)
        for line in results:
            lines.append(line)
            out.write(json.dumps(line, sort_keys=True) + "\n")
            out.flush()
            tum_txt = "-" if line["tum"] is None else "pass"
            if line["tum"] is not None and not line["tum"]["passed"]:
                tum_txt = "fail " + ",".join(line["tum"]["failed_rules"])
            print(
                f"{line['file']}: reached {line['reached']}, "
                f"cgtc compliant {line['ours']['compliant']}, TUM {tum_txt}",
                file=sys.stderr,
            )
        if pool is not None:
            pool.shutdown()
    finally:
        if args.out:
            out.close()
    print(summary(lines, time.perf_counter() - t0, args), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
