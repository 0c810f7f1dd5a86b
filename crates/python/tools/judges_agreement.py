#!/usr/bin/env python3
"""How cgtc's whole-passage judge and TUM's CommonOcean monitor agree, per (plan, ship) pair and
per rule, on the same plans.

    cgtc evaluate --dir scenarios/encounters --no-timing --jsonl enc.jsonl
    python crates/python/tools/commonocean_suite.py scenarios/encounters --jobs 2 --out co.jsonl
    python crates/python/tools/judges_agreement.py enc.jsonl co.jsonl

Both files plan the same scenarios with the same planner (the search, default), so the plans
are the same bytes. A pair is (reached plan, ship of its scenario); cgtc fails a pair when some
duty toward that ship fails (`passage_failed`, "ships[j] ..."), TUM when some rule lists the
ship among its failed ones. Per rule, cgtc's side reads:

- R_G1 (safe distance): the duty NoCollisionCourse toward the ship;
- R_G3 / R_G4 / R_G5 (crossing, head-on, overtaking; the give-way ship): any other duty toward a
  ship the own ship meets as crossing give-way / head-on / overtaking at the start;
- R_G6 (stand-on): any other duty toward a ship met as crossing stand-on or overtaken.

TUM classifies its situations as they arise along the track, cgtc at the start, so a TUM failure
of R_G5 may fall on a ship cgtc reads as crossing: it counts as "TUM only" under R_G5.
Writes a Markdown table. Needs only the standard library.
"""

from __future__ import annotations

import argparse
import json
import re
from typing import Dict, List, Set, Tuple

RULE_KINDS = {
    "R_G3": {"crossing_give_way"},
    "R_G4": {"head_on"},
    "R_G5": {"overtaking"},
    "R_G6": {"crossing_stand_on", "overtaken"},
}
RULES = ["R_G1", "R_G3", "R_G4", "R_G5", "R_G6"]
FAILED = re.compile(r"^ships\[(\d+)\] (\w+) ")


def ours_failed(line: dict) -> Dict[int, Set[str]]:
    """Per ship, the TUM rules whose reading cgtc's judge fails."""
    kinds = {e["ship"]: e["type"] for e in line.get("encounters", [])}
    out: Dict[int, Set[str]] = {}
    for f in line.get("passage_failed", []):
        m = FAILED.match(f)
        if not m:
            continue
        j, duty = int(m.group(1)), m.group(2)
        rules = out.setdefault(j, set())
        if duty == "NoCollisionCourse":
            rules.add("R_G1")
        else:
            rules.update(r for r, ks in RULE_KINDS.items() if kinds.get(j) in ks)
            rules.add("any")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("evaluate", help="cgtc evaluate --jsonl output")
    ap.add_argument("tum", help="commonocean_suite.py --out output for the same scenarios")
    a = ap.parse_args()
    ev = {}
    for l in open(a.evaluate, encoding="utf-8"):
        if l.strip():
            d = json.loads(l)
            ev[d["file"].split("/")[-1]] = d
    counts: Dict[str, List[int]] = {r: [0, 0, 0, 0] for r in ["pair"] + RULES}
    plans = [0, 0]
    for l in open(a.tum, encoding="utf-8"):
        if not l.strip():
            continue
        c = json.loads(l)
        e = ev.get(c["file"])
        if e is None or e.get("status") != "reached" or not c.get("tum"):
            continue
        plans[0] += 1
        plans[1] += int(c["tum"]["passed"])
        ours = ours_failed(e)
        tum: Dict[int, Set[str]] = {}
        for r, v in c["tum"]["rules"].items():
            for j in v.get("failed_ships", []):
                if j is not None:
                    tum.setdefault(j, set()).add(r)
        for j in range(c["ships"]):
            o, t = ours.get(j, set()), tum.get(j, set())
            for r in ["pair"] + RULES:
                of = bool(o) if r == "pair" else r in o
                tf = bool(t) if r == "pair" else r in t
                counts[r][(2 if of else 0) + (1 if tf else 0)] += 1

    def row(name: str, c: List[int]) -> str:
        n = sum(c)
        agree = c[0] + c[3]
        return f"| {name} | {n} | {c[0]} | {c[3]} | {c[2]} | {c[1]} | {agree}/{n} ({100 * agree / max(n, 1):.1f} %) |"

    print(f"TUM's monitor passes {plans[1]}/{plans[0]} reached plans ({100 * plans[1] / max(plans[0], 1):.1f} %).")
    print()
    print("| reading | pairs | both pass | both fail | cgtc only fails | TUM only fails | agree |")
    print("|---|---|---|---|---|---|---|")
    print(row("(plan, ship), any duty or rule", counts["pair"]))
    for r in RULES:
        print(row(r, counts[r]))


if __name__ == "__main__":
    main()
