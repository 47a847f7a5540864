#!/usr/bin/env bash
# Regenerate the paper's comparison: FMUs, master, the five runs, docs/results.md (and its copy in
# README.md) and the figures in docs/figures/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo run --quiet --release -p build-fmu -- --out out fmu-plant fmu-controller
cargo build --quiet --release -p cosim
.venv/bin/python examples/reproduce.py
