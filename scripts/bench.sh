#!/usr/bin/env bash
# Benchmarks: criterion for the plant and the controller, and the whole-run harness of the master
# (examples/bench.py, which also updates the table in README.md). Run on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests
cargo run --quiet --release -p build-fmu -- --out out fmu-plant fmu-controller fmu-ocean
cargo build --quiet --release -p cosim
cargo bench -p dynamics --bench plant
cargo bench -p control --bench controller
cargo bench -p fmu-ocean --bench ocean
.venv/bin/python examples/bench.py
# The Python package and the Dask sweep against the CLI, Parquet against CSV (issue 17).
scripts/python-package.sh
.venv/bin/python examples/bench_cosim_py.py
