#!/usr/bin/env bash
# Builds the `cgtc` Python package into a fresh virtual environment and runs its pytest suite.
# Needs python3 (with venv and pip) and the PyPI registry; compares with the CLI binary in
# $CGTC_BIN (default: target/debug/cgtc, which `cargo test --workspace` builds).
set -euo pipefail
cd "$(dirname "$0")/../.."
venv="$PWD/target/python-venv"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check -r crates/python/requirements-test.txt
if [ -z "${CGTC_BIN:-}" ]; then
  [ -x target/debug/cgtc ] || cargo build -p cgtc
  export CGTC_BIN="$PWD/target/debug/cgtc"
fi
export VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH"
maturin develop --release --quiet -m crates/python/Cargo.toml
python -m pytest -q crates/python/tests
