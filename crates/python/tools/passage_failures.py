#!/usr/bin/env python3
"""Lists every reached plan that fails cgtc's whole-passage judge or TUM's monitor, with the
duties and rules it fails and why: on a collision course at the start (no plan can keep that
duty), met late (the turn the rules ask crosses the projection at once; the manoeuvre begun at
once ends the collision course), duties in conflict (rule 2(b)), or the search found no seaman's
manoeuvre that passes and its lattice plan does not either (not shown impossible).

    cgtc evaluate --dir scenarios/encounters --no-timing --jsonl enc.jsonl
    python crates/python/tools/passage_failures.py enc.jsonl [--tum co.jsonl] [--title T]

Reads `cgtc evaluate`'s JSON lines (and, with --tum, `commonocean_suite.py`'s); writes Markdown.
Needs only the standard library.
"""

from __future__ import annotations

import argparse
import json
import re
from typing import Dict, List


def reason(line: dict) -> str:
    late = "the encounter met late" in line.get("reason", "")
    if line.get("collision_course_at_start"):
        if late:
            return ("on a collision course at the start: no plan can keep that duty; the "
                    "manoeuvre, begun at once, ends it")
        return "on a collision course at the start: no plan can keep that duty"
    if late:
        return ("met late: no candidate keeps the projection off the domains from the start "
                "(the turn the rules ask crosses it); the manoeuvre, begun at once, ends it")
    if any("duties in conflict" in f for f in line.get("passage_failed", [])):
        return "duties in conflict (rule 2(b)): the own ship held to another ship's duty"
    if "manoeuvre" not in line.get("reason", ""):
        return "no seaman's manoeuvre passed; the lattice's plan does not either (not shown impossible)"
    return "planned by the manoeuvre; the audited plan fails where the planned one passed"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("evaluate", help="cgtc evaluate --jsonl output")
    ap.add_argument("--tum", help="commonocean_suite.py --out output for the same scenarios")
    ap.add_argument("--title", default="Plans failing a judge")
    a = ap.parse_args()
    lines = [json.loads(l) for l in open(a.evaluate, encoding="utf-8") if l.strip()]
    tum: Dict[str, dict] = {}
    if a.tum:
        for l in open(a.tum, encoding="utf-8"):
            if l.strip():
                c = json.loads(l)
                tum[c["file"]] = c
    out: List[str] = [f"# {a.title}", ""]
    counts: Dict[str, int] = {}
    rows = []
    for l in lines:
        if l.get("status") != "reached":
            continue
        name = l["file"].split("/")[-1]
        t = tum.get(name, {}).get("tum")
        tum_failed = t is not None and not t["passed"]
        if l.get("passage_compliant", True) and not tum_failed:
            continue
        if not l.get("passage_compliant", True):
            why = reason(l)
        elif "as the search reads it" in l.get("reason", ""):
            why = ("TUM's monitor only: no candidate of the manoeuvre keeps the monitor's reading "
                   "quiet (a bow on a near ship's present position, a situation arising after the "
                   "start); cgtc's judge, on the true motion, passes it")
        elif "manoeuvre" in l.get("reason", ""):
            why = ("TUM's monitor only: the search's reading of the monitor finds the plan quiet, "
                   "the monitor does not (a gap in the reading)")
        else:
            why = "TUM's monitor only; planned by the lattice (no candidate of the manoeuvre passed)"
        counts[why] = counts.get(why, 0) + 1
        ours = "; ".join(re.sub(r"\s+", " ", f) for f in l.get("passage_failed", [])) or "—"
        theirs = "—"
        if t is not None:
            theirs = ", ".join(
                f"{r} ships {v.get('failed_ships', [])}" if v.get("failed_ships") else r
                for r, v in t["rules"].items()
                if not v["passed"]
            ) or "passes"
        elif a.tum:
            theirs = "not judged"
        rows.append(f"| {name} | {why} | {ours} | {theirs} |")
    out.append(f"{len(rows)} of {sum(1 for l in lines if l.get('status') == 'reached')} reached plans:")
    out.append("")
    for k, v in sorted(counts.items(), key=lambda kv: -kv[1]):
        out.append(f"- {v}: {k}")
    out += ["", "| plan | why | cgtc's whole-passage judge | TUM's monitor (F_0) |", "|---|---|---|---|"]
    out += rows
    print("\n".join(out))


if __name__ == "__main__":
    main()
