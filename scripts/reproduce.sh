#!/usr/bin/env bash
# Regenerate the paper's comparison: FMUs, master, the five runs, docs/results.md (and its copy in
# README.md), the figures in docs/figures/, the scenario table and figures (docs/scenarios.md), and
# the three controllers in four seas with HauvOcean (docs/ocean.md, docs/figures/ocean_spectrum.png).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests
cargo run --quiet --release -p build-fmu -- --out out fmu-plant fmu-controller fmu-ocean
cargo build --quiet --release -p cosim
.venv/bin/python examples/reproduce.py
.venv/bin/python examples/scenarios.py
.venv/bin/python examples/ocean_study.py
