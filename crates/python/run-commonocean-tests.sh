#!/usr/bin/env bash
# Builds the `cgtc` Python package with its `commonocean` extra (TUM's CommonOcean traffic-rule
# monitor) into a fresh virtual environment of its own and runs the CommonOcean suite,
# crates/python/tests_commonocean. Apart from crates/python/run-tests.sh because the monitor
# pins numpy 1.24, which needs CPython 3.9-3.11: $PYTHON, else python3.11, else python3.
# Needs that Python (with venv and pip), the Rust toolchain and the PyPI registry. Arguments
# go to pytest. The build honours CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "$0")/../.."
py="${PYTHON:-}"
if [ -z "$py" ]; then
  if command -v python3.11 >/dev/null 2>&1; then py=python3.11; else py=python3; fi
fi
if ! "$py" -c 'import sys; sys.exit(0 if (3, 9) <= sys.version_info[:2] <= (3, 11) else 1)'; then
  echo "run-commonocean-tests.sh: $py is $("$py" -V 2>&1); the monitor's numpy 1.24 needs CPython 3.9-3.11 (set PYTHON)" >&2
  exit 2
fi
venv="$PWD/target/commonocean-venv"
rm -rf "$venv"
"$py" -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check -r crates/python/requirements-commonocean.txt
export VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH"
# With the extra, so that the pins of pyproject.toml are checked against what is installed.
maturin develop --release --quiet --extras commonocean -m crates/python/Cargo.toml
python -m pytest -q crates/python/tests_commonocean "$@"
