"""Shared fixtures of the CommonOcean suite: the repository root (scenario dicts: helpers.py).

These tests need the `commonocean` extra (commonocean-rules, commonocean-io, numpy < 2) and run
in a virtual environment of their own: crates/python/run-commonocean-tests.sh.
"""

import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


def pytest_configure(config):
    # commonroad-io 2023.1 imports scipy's deprecated rotation module; not ours to mend.
    config.addinivalue_line("filterwarnings", "ignore:Please import `Rotation`:DeprecationWarning")
