#!/usr/bin/env bash
# Runs every test of wetmodes: the Rust tests (unit, BEM against analytic results, model
# validation, FMI C API in-process, the container ship) and the Python tests that load the FMU
# in fmpy and libcosim. This is the test command README.md gives; .ci/run calls it.
#
# Python packages (fmpy, pytest, libcosimpy) go into a venv of the project's own (.venv),
# made here on first use from the package registry.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== Rust tests (release profile: the BEM tests assemble systems of a few thousand unknowns)"
cargo test --release

if [ -d tests/python ]; then
  echo "== Python tests (fmpy, libcosim)"
  if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
  fi
  .venv/bin/pip install --quiet -r tests/python/requirements.txt
  cargo build --release
  .venv/bin/python -m pytest tests/python -q
fi
