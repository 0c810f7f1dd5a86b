"""The closed loop from Python: the CLI's files, byte for byte."""

import json
import subprocess

import cgtc


def test_the_closed_loop_gives_the_clis_files(cli, repo, tmp_path):
    for name in ["closed-loop/surprise-turn", "three-ships"]:
        scenario = repo / "scenarios" / f"{name}.ron"
        out = tmp_path / name.replace("/", "-")
        r = subprocess.run(
            [cli, "simulate", str(scenario), "--out", str(out), "--no-timing"],
            capture_output=True,
            text=True,
        )
        assert r.returncode == 0, r.stderr
        run = cgtc.closed_loop(scenario, timing=False)
        assert run["summary"] == json.loads((out / "summary.json").read_text())
        assert run["tracks_csv"] == (out / "tracks.csv").read_text()
        lines = (out / "events.jsonl").read_text().splitlines()
        assert run["events"] == [json.loads(line) for line in lines]
        assert run["plot_svg"] == (out / "plot.svg").read_text()
        assert run["geojson"] == json.loads((out / "plan.geojson").read_text())
        assert run["replay_html"] == (out / "replay.html").read_text()
    # The surprise: replanned on the prediction, and clear of the domain; three-ships: the
    # first plan sailed, judged by both of cgtc's judges.
    s = cgtc.closed_loop(repo / "scenarios" / "closed-loop" / "surprise-turn.ron", timing=False)
    assert s["summary"]["reached"] and s["summary"]["domain_violations"] == []
    assert s["events"][0]["trigger"] == "prediction_off"
    t = cgtc.closed_loop(cgtc.bundled_scenario("three-ships"), timing=False)
    assert t["events"] == [] and t["summary"]["colregs"]["compliant"]


def test_bad_behaviours_raise_naming_the_field(repo):
    s = cgtc.load_scenario(repo / "scenarios" / "closed-loop" / "surprise-turn.ron")
    s["ships"][0]["behaviour"] = {"Course": {"changes": [{"t_s": -1.0, "course_deg": 0.0, "speed_mps": 5.0}]}}
    try:
        cgtc.closed_loop(s)
    except cgtc.InvalidFieldError as e:
        assert e.field == "ships[0].behaviour.changes[0].t_s"
    else:
        raise AssertionError("accepted")


def test_a_monte_carlo_study_on_dask_equals_a_sequential_one_seed_for_seed(repo):
    # cgtc.montecarlo on a LocalCluster of two process workers: the same runs, in seed order,
    # as one after another here; and the seeds matter (sensing noise on), so the comparison
    # could fail.
    from dask.distributed import Client, LocalCluster

    import cgtc.montecarlo as mc

    s = cgtc.load_scenario(repo / "scenarios" / "closed-loop" / "surprise-turn.ron")
    s["settings"]["simulation"]["sensing"]["position_sigma_m"] = 30.0
    s["settings"]["simulation"]["sensing"]["course_sigma_deg"] = 2.0
    seeds = [3, 0, 7, 1]
    here = mc.closed_loop_runs(None, s, seeds)
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            there = mc.closed_loop_runs(client, s, seeds)
    assert there == here
    assert [r["summary"] for r in here] == [cgtc.closed_loop(s, seed=k, timing=False)["summary"] for k in seeds]
    assert len({json.dumps(r["summary"], sort_keys=True) for r in here}) > 1
