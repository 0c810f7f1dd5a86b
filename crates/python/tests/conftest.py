"""Shared fixtures: the repository root and the `cgtc` command-line binary to compare with."""

import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


@pytest.fixture(scope="session")
def cli() -> str:
    """The CLI binary: $CGTC_BIN, else target/{debug,release}/cgtc of $CARGO_TARGET_DIR or of
    the workspace."""
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR") or REPO / "target")
    if not target.is_absolute():
        target = REPO / target
    candidates = [os.environ.get("CGTC_BIN")] + [
        str(target / p / "cgtc") for p in ("debug", "release")
    ]
    for c in candidates:
        if c and os.access(c, os.X_OK):
            return c
    pytest.fail("no cgtc binary: run `cargo build -p cgtc` first or set CGTC_BIN")
