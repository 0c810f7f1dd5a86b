"""replay.html in a real browser (Debian's Chromium through Playwright).

Expected positions come from the run's own CSV files (trajectory.csv of a plan, tracks.csv of a
closed-loop run), interpolated here linearly between samples, and for a plan's ships from the
straight courses of the scenario this test writes: never from the page's data. The page's map
from metres to pixels is read from the browser (the world group's screen matrix), checked to be
one scale on both axes with north up, and the drawn markers must sit within a pixel of where it
puts the expected positions.
"""

import csv
import json
import math

import pytest

PIXEL_TOLERANCE = 1.0  # px: the "within a pixel"
# The page draws at the interpolated position itself, so what is left is the data's rounding
# (1e-4 m) and the browser's single-precision geometry: far below this. A page that drew a
# sample instead of interpolating is off by up to half a sample spacing (5 m here, about 0.2 px
# at these drawings' scale of 0.04 px/m), and fails it.
EXACT_PX = 0.02

SHIPS = [
    # name, x_east_m, y_north_m, course_deg, speed_mps, domain_radius_m
    ("from starboard", 4860.0, 6000.0, 270.0, 5.0, 900.0),
    ("head-on", 300.0, 16000.0, 180.0, 3.0, 900.0),
]


def scenario_text(ships, name="replay-check"):
    ships_ron = ", ".join(
        f'MovingShip(name: {json.dumps(n)}, x_east_m: {x}, y_north_m: {y}, course_deg: {c}, '
        f"speed_mps: {v}, domain_radius_m: {d})"
        for n, x, y, c, v, d in ships
    )
    return f"""Scenario(
    name: {json.dumps(name)},
    own_ship: OwnShip(vessel: "paper-usv", x_east_m: 0.0, y_north_m: 0.0, heading_deg: 0.0, domain_radius_m: Some(600.0)),
    destination: Destination(x_east_m: 0.0, y_north_m: 12000.0, arrival_tolerance_m: 300.0),
    obstacles: [Obstacle(name: "rock", x_east_m: -1500.0, y_north_m: 3000.0, radius_m: 400.0)],
    ships: [{ships_ron}],
)
"""


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def interpolate(track, t):
    """(x, y) at t, linear between the samples around it (the last at or before t and the
    next); track: [(t, x, y)] in time order."""
    lo = max(i for i, p in enumerate(track) if p[0] <= t + 1e-9)
    hi = min(lo + 1, len(track) - 1)
    (t0, x0, y0), (t1, x1, y1) = track[lo], track[hi]
    f = 0.0 if t1 <= t0 else min(max((t - t0) / (t1 - t0), 0.0), 1.0)
    return (x0 + (x1 - x0) * f, y0 + (y1 - y0) * f)


def straight(ship, t):
    _, x, y, course, v, _ = ship
    c = math.radians(course)
    return (x + v * t * math.sin(c), y + v * t * math.cos(c))


def check_north_up_one_scale(page):
    a, b, c, d, _, _ = page.ctm()
    assert a > 0 and abs(b) < 1e-9 and abs(c) < 1e-9, (a, b, c, d)
    assert d == pytest.approx(-a, rel=1e-9), "one scale on both axes, north up"


def check_within_a_pixel(page, j, expected_world, what):
    want = page.world_to_px(*expected_world)
    got = page.marker_px(j)
    err = math.hypot(got[0] - want[0], got[1] - want[1])
    assert err <= PIXEL_TOLERANCE, f"{what}: drawn at {got}, expected {want} ({err:.2f} px off)"
    assert err <= EXACT_PX, f"{what}: {err:.3f} px off, the page does not interpolate as the CSV"
    return err


def visible_events(page):
    return page.page.evaluate(
        "Array.from(document.querySelectorAll('#events li')).filter(li => !li.classList.contains('future')).map(li => li.textContent)"
    )


@pytest.fixture(scope="module")
def planned(tmp_path_factory, run_cgtc):
    d = tmp_path_factory.mktemp("plan")
    scen = d / "replay-check.ron"
    scen.write_text(scenario_text(SHIPS))
    run_cgtc("plan", scen, "--out", d / "out", "--no-timing")
    rows = read_rows(d / "out" / "trajectory.csv")
    own = [(float(r["t_s"]), float(r["x_east_m"]), float(r["y_north_m"])) for r in rows]
    return d / "out", own


def test_a_plan_replays_every_ship_where_the_csv_and_the_courses_put_it(planned, open_page):
    out, own = planned
    page = open_page(out / "replay.html")
    check_north_up_one_scale(page)
    end = own[-1][0]
    # Times on samples, halfway between them (where a drawing of a sample would be most off),
    # and at both ends.
    mids = [0.5 * (a[0] + b[0]) for a, b in zip(own, own[1:]) if b[0] - a[0] > 0.5]
    times = [0.0, 37.3, mids[len(mids) // 4], 0.5 * end, mids[(3 * len(mids)) // 5], end - 0.4, end]
    worst = 0.0
    for t in times:
        t = page.slide_to(t)
        clock = page.page.locator("#clock").text_content()
        assert clock == f"t = {t:.1f} s", clock
        worst = max(worst, check_within_a_pixel(page, 0, interpolate(own, t), f"own ship at {t} s"))
        for j, ship in enumerate(SHIPS, start=1):
            worst = max(worst, check_within_a_pixel(page, j, straight(ship, t), f"{ship[0]} at {t} s"))
    assert page.errors == [], page.errors
    assert all(u.startswith("file://") for u in page.requests), page.requests
    print(f"plan replay: worst marker error {worst:.3f} px over {len(times)} times")


def test_a_plan_replay_tells_the_closest_approach_when_it_comes(planned, open_page):
    out, own = planned
    page = open_page(out / "replay.html")
    ship = SHIPS[0]
    # The closest approach on the track, found here from the CSV's samples.
    t_cpa = min(own, key=lambda p: math.dist(p[1:], straight(ship, p[0])))[0]
    prefix = f"{ship[0]}: closest approach"
    page.slide_to(max(t_cpa - 5.0, 0.0))
    assert not any(prefix in e for e in visible_events(page))
    page.slide_to(t_cpa + 5.0)
    shown = [e for e in visible_events(page) if prefix in e]
    assert len(shown) == 1, visible_events(page)
    # Listed at its time ("712 s — …"), to the second.
    assert abs(float(shown[0].split(" s")[0]) - t_cpa) <= 1.0, (shown, t_cpa)
    # The encounter itself is told from the start.
    page.slide_to(0.0)
    assert any(e.startswith("0 s — from starboard: crossing from starboard") for e in visible_events(page))
    assert page.errors == [], page.errors


def test_a_closed_loop_replay_follows_tracks_csv_and_shows_one_plan_at_a_time(
    tmp_path, run_cgtc, open_page
):
    out = tmp_path / "sim"
    run_cgtc("simulate", "scenarios/closed-loop/surprise-turn.ron", "--out", out, "--no-timing")
    tracks = {}
    for r in read_rows(out / "tracks.csv"):
        tracks.setdefault(r["ship"], []).append(
            (float(r["t_s"]), float(r["x_east_m"]), float(r["y_north_m"]))
        )
    names = list(tracks)  # own first, then the ships in order: the page's bodies
    assert names[0] == "own" and len(names) == 2
    replans = [json.loads(line) for line in (out / "events.jsonl").read_text().splitlines()]
    replans = [e for e in replans if e["event"] == "replan"]
    assert replans, "surprise-turn replans (the test needs plans that change)"
    page = open_page(out / "replay.html")
    check_north_up_one_scale(page)
    end = tracks["own"][-1][0]
    n_plans = page.page.locator("polyline.plan").count()
    assert n_plans == len(replans) + 1
    for t in [0.0, 299.9, 300.3, replans[0]["t_s"] + 0.45, 0.5 * end + 0.2, end - 1.3, end]:
        t = page.slide_to(t)
        for j, name in enumerate(names):
            check_within_a_pixel(page, j, interpolate(tracks[name], t), f"{name} at {t} s")
        shown = page.page.evaluate(
            "Array.from(document.querySelectorAll('polyline.plan')).filter(p => p.getAttribute('visibility') === 'visible').map(p => p.id)"
        )
        # The plan in force: the first until the first replan, then each in turn.
        k = sum(1 for e in replans if e["t_s"] <= t + 1e-9)
        assert shown == [f"plan-{k}"], (t, shown)
        listed = [e for e in visible_events(page) if "replan (" in e]
        assert len(listed) == k, (t, listed)
    assert page.errors == [], page.errors


def test_play_moves_time_on_and_pause_stops_it(planned, open_page):
    out, _ = planned
    page = open_page(out / "replay.html")
    page.page.locator("#play").click()
    page.page.wait_for_function("window.cgtcReplay.time() > 5")
    page.page.locator("#play").click()
    t = page.page.evaluate("window.cgtcReplay.time()")
    page.page.wait_for_timeout(300)
    assert page.page.evaluate("window.cgtcReplay.time()") == t
    # The slider stands where time is, to its step of 0.1 s.
    assert float(page.page.locator("#time").input_value()) == pytest.approx(t, abs=0.05 + 1e-9)
    assert page.errors == [], page.errors


def test_a_name_with_markup_is_shown_as_text(tmp_path, run_cgtc, open_page):
    hostile = '</script><img src=x onerror="window.pwned=1">'
    scen = tmp_path / "hostile.ron"
    scen.write_text(scenario_text([(hostile, 4860.0, 6000.0, 270.0, 5.0, 900.0)], name=hostile))
    run_cgtc("plan", scen, "--out", tmp_path / "out", "--no-timing")
    page = open_page(tmp_path / "out" / "replay.html")
    assert page.page.evaluate("document.images.length") == 0
    assert page.page.evaluate("window.pwned === undefined")
    assert page.page.locator("#title").text_content() == hostile
    assert hostile in page.page.locator("#readout").text_content()
    assert page.errors == [], page.errors
