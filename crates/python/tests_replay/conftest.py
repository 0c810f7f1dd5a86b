"""Fixtures of the replay's browser tests: the CLI, a headless Chromium, a page with its errors."""

import os
import pathlib
import subprocess

import pytest
from playwright.sync_api import sync_playwright

ROOT = pathlib.Path(__file__).resolve().parents[3]
# The flags the machine's notes give for Chromium on a closed network: no background
# connections (refused here, many at a time), no sandbox as root. Playwright runs it headless
# with a fresh profile of its own.
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="session")
def cgtc_bin():
    path = os.environ.get("CGTC_BIN", str(ROOT / "target" / "debug" / "cgtc"))
    assert os.access(path, os.X_OK), f"no cgtc binary at {path} (set CGTC_BIN)"
    return path


@pytest.fixture(scope="session")
def run_cgtc(cgtc_bin):
    def run(*args, ok_codes=(0,)):
        p = subprocess.run([cgtc_bin, *map(str, args)], cwd=ROOT, capture_output=True, text=True)
        assert p.returncode in ok_codes, f"cgtc {' '.join(map(str, args))}: {p.returncode}\n{p.stderr}"
        return p

    return run


@pytest.fixture(scope="session")
def browser():
    exe = os.environ.get("CGTC_CHROMIUM", "/usr/bin/chromium")
    with sync_playwright() as pw:
        b = pw.chromium.launch(
            executable_path=exe,
            args=CHROMIUM_ARGS,
        )
        yield b
        b.close()


class Loaded:
    """A page opened from a file, with every console error and uncaught exception it raised and
    every request it made."""

    def __init__(self, browser, path):
        self.errors = []
        self.requests = []
        self.page = browser.new_page(viewport={"width": 1400, "height": 900})
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.url = pathlib.Path(path).resolve().as_uri()
        self.page.goto(self.url)
        self.page.wait_for_function("window.cgtcReplay !== undefined")

    def slide_to(self, t_s):
        """Moves the time slider as a user does (its value set, its `input` event fired) and
        returns the time it then stands at: the browser rounds a value to the slider's step."""
        loc = self.page.locator("#time")
        loc.evaluate(
            "(e, v) => { e.value = String(v); e.dispatchEvent(new Event('input', {bubbles: true})); }",
            t_s,
        )
        return float(loc.input_value())

    def marker_px(self, j):
        """The screen position (px) of body j's marker centre, as drawn."""
        box = self.page.locator(f"#body-{j} .centre").bounding_box()
        return (box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)

    def world_to_px(self, x, y):
        """Where the drawing's own map from metres puts a world point on the screen (px)."""
        return tuple(
            self.page.evaluate(
                """([x, y]) => { const m = document.getElementById('world').getScreenCTM();
                     return [m.a * x + m.c * y + m.e, m.b * x + m.d * y + m.f]; }""",
                [x, y],
            )
        )

    def ctm(self):
        return self.page.evaluate(
            "(() => { const m = document.getElementById('world').getScreenCTM();"
            " return [m.a, m.b, m.c, m.d, m.e, m.f]; })()"
        )

    def close(self):
        self.page.close()


@pytest.fixture
def open_page(browser):
    pages = []

    def open_(path):
        p = Loaded(browser, path)
        pages.append(p)
        return p

    yield open_
    for p in pages:
        p.close()
