#!/usr/bin/env bash
# Regenerate the paper's comparison: FMUs, master, the five runs, docs/results.md (and its copy in
# README.md), the figures in docs/figures/, and the scenario table and figures (docs/scenarios.md).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo run --quiet --release -p build-fmu -- --out out fmu-plant fmu-controller
cargo build --quiet --release -p cosim
.venv/bin/python examples/reproduce.py
.venv/bin/python examples/scenarios.py
