#!/usr/bin/env bash
# Build the Python package of the master (hauv_cosim: cosim-py, PyO3 + maturin, an abi3 wheel) and
# install it into .venv, with its console script hauv-sweep. Run it yourself after changing cosim or
# cosim-py, or to replace the test command's build with the release one. The wheel is left in
# target/wheels (under CARGO_TARGET_DIR when set) for other environments (pip install
# target/wheels/hauv_cosim-*.whl).
#   scripts/python-package.sh         the release build (the package to use)
#   scripts/python-package.sh --dev   the dev profile, for scripts/test.sh: the same code, built in
#                                     a fraction of the release build's time from a clean clone (it
#                                     shares the test build's dependencies), for Python tests
#                                     hardly slower (docs/building.md)
set -euo pipefail
cd "$(dirname "$0")/.."
profile=(--release)
case ${1:-} in
  --dev) profile=() ;;
  "") ;;
  *) echo "python-package: unknown argument '$1' (--dev or nothing)" >&2; exit 2 ;;
esac
[ -x .venv/bin/maturin ] || scripts/setup.sh --tests
wheels=${CARGO_TARGET_DIR:-target}/wheels
rm -f "$wheels"/hauv_cosim-*.whl
# The interpreter pyo3 builds against: the venv's (the wheel is abi3, for CPython 3.9 and later).
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# .venv/bin on the PATH: maturin runs patchelf (from .venv) to bundle the shared libraries the
# extension links (SUNDIALS') into the wheel.
if ! PATH="$PWD/.venv/bin:$PATH" PYO3_PYTHON="$PWD/.venv/bin/python" .venv/bin/maturin build ${profile[@]+"${profile[@]}"} \
  -m cosim-py/Cargo.toml -i .venv/bin/python -o "$wheels" >"$log" 2>&1; then
  cat "$log" >&2
  echo "python-package: maturin could not build the wheel (above)" >&2
  exit 1
fi
wheel=$(ls "$wheels"/hauv_cosim-*.whl)
.venv/bin/python -m pip install --quiet --force-reinstall --no-deps "$wheel"
.venv/bin/python -c 'import hauv_cosim; print(f"hauv_cosim {hauv_cosim.__version__} installed in .venv")'
