#!/usr/bin/env bash
# Build the Python package of the master (hauv_cosim: cosim-py, PyO3 + maturin, an abi3 wheel) and
# install it into .venv, with its console script hauv-sweep. Run it yourself after changing cosim or
# cosim-py, or to replace the test command's build with the release one. The wheel is left in
# target/wheels for other environments (pip install target/wheels/hauv_cosim-*.whl).
#   scripts/python-package.sh         the release build (the package to use)
#   scripts/python-package.sh --dev   the dev profile, for scripts/test.sh: the same code, built in
#                                     29 s instead of 139 s from a clean clone (it shares the test
#                                     build's dependencies); the Python tests took 38 s with it
#                                     against 34 s with the release build
set -euo pipefail
cd "$(dirname "$0")/.."
profile=(--release)
case ${1:-} in
  --dev) profile=() ;;
  "") ;;
  *) echo "python-package: unknown argument '$1' (--dev or nothing)" >&2; exit 2 ;;
esac
[ -x .venv/bin/maturin ] || scripts/setup.sh --tests
rm -f target/wheels/hauv_cosim-*.whl
# The interpreter pyo3 builds against: the venv's (the wheel is abi3, for CPython 3.9 and later).
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! PYO3_PYTHON="$PWD/.venv/bin/python" .venv/bin/maturin build ${profile[@]+"${profile[@]}"} \
  -m cosim-py/Cargo.toml -i .venv/bin/python -o target/wheels >"$log" 2>&1; then
  cat "$log" >&2
  echo "python-package: maturin could not build the wheel (above)" >&2
  exit 1
fi
wheel=$(ls target/wheels/hauv_cosim-*.whl)
.venv/bin/python -m pip install --quiet --force-reinstall --no-deps "$wheel"
.venv/bin/python -c 'import hauv_cosim; print(f"hauv_cosim {hauv_cosim.__version__} installed in .venv")'
