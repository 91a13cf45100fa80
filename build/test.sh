#!/usr/bin/env bash
# Runs every test of wetmodes: the Rust tests (unit, BEM against analytic results, model
# validation, FMI C API in-process, the container ship) and the Python tests that load the FMU
# in fmpy and libcosim. This is the test command README.md gives; .ci/run calls it.
#
# Python packages (fmpy, pytest, libcosimpy; ziglang and cargo-zigbuild for the FMU library) go
# into a venv of the project's own (.venv), made here on first use from the package registry.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== FMU library for distribution (build/fmu-library.sh: old glibc baseline, stripped)"
# After the plain release build, so that `wetmodes fmu` takes this one (it takes the plain
# build only when that is newer); tests/fmu_library.rs checks it.
cargo build --release
bash build/fmu-library.sh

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
