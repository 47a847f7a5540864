#!/usr/bin/env bash
# Regenerate the paper's comparison: FMUs, master, the five runs, the table of docs/results.md, the
# figures in docs/figures/, the scenario table and figures (docs/scenarios.md), and
# the three controllers in four seas with the ocean FMU (docs/ocean.md,
# docs/figures/ocean_spectrum.png).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests
# The HAUV system's FMUs (build-fmu's default: the manifest's rows with system = true).
cargo run --quiet --release -p build-fmu -- --out out
cargo build --quiet --release -p cosim
.venv/bin/python examples/reproduce.py
.venv/bin/python examples/scenarios.py
.venv/bin/python examples/ocean_study.py
