"""The batch tool tools/commonocean_suite.py on two seeded encounters: one JSON line per plan
with both judges' verdicts, and the summary on stderr."""

import json
import subprocess
import sys


def test_the_suite_tool_writes_a_line_per_plan_and_a_summary(repo, tmp_path):
    out = tmp_path / "co.jsonl"
    r = subprocess.run(
        [
            sys.executable,
            str(repo / "crates/python/tools/commonocean_suite.py"),
            str(repo / "scenarios/encounters"),
            "--every",
            "250",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert [x["file"] for x in lines] == ["enc-000.ron", "enc-250.ron"]
    for x in lines:
        assert x["planner"] == "search"
        assert isinstance(x["reached"], bool)
        assert set(x["ours"]) >= {"compliant", "violations"}
        assert list(x["tum"]["rules"]) == ["R_G1", "R_G2", "R_G3", "R_G4", "R_G5", "R_G6"]
        assert x["tum"]["passed"] == all(v["passed"] for v in x["tum"]["rules"].values())
    passed = sum(x["tum"]["passed"] for x in lines)
    assert f"TUM monitor passed: {passed}/2" in r.stderr
    assert "TUM failures per rule (plans): R_G1" in r.stderr
    assert "wall-clock" in r.stderr
