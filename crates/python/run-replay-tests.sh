#!/usr/bin/env bash
# The replay page (replay.html of `cgtc plan --out` and `cgtc simulate --out`) tested in a real
# headless browser: Debian's Chromium driven by Playwright for Python, crates/python/tests_replay.
# Installs Chromium with apt-get where /usr/bin/chromium is missing (a fresh machine; needs root
# and Debian's package registry), the pinned Python packages into a virtual environment of its
# own (PyPI). Uses the CLI binary in $CGTC_BIN (default: target/debug/cgtc, built if missing).
# Arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ ! -x "${CGTC_CHROMIUM:-/usr/bin/chromium}" ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q chromium >/dev/null || { apt-get update -q >/dev/null && apt-get install -y -q chromium >/dev/null; }
fi
venv="$PWD/target/replay-venv"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check -r crates/python/requirements-replay.txt
if [ -z "${CGTC_BIN:-}" ]; then
  [ -x target/debug/cgtc ] || cargo build -p cgtc
  export CGTC_BIN="$PWD/target/debug/cgtc"
fi
"$venv/bin/python" -m pytest -q crates/python/tests_replay "$@"
