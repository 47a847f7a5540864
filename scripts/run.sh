#!/usr/bin/env bash
# The main job: build and package the FMUs (plant, controller, ocean), then simulate the HAUV system
# with them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo run --quiet --release -p build-fmu -- --out out fmu-plant fmu-controller fmu-ocean
# Case 1 (spiral climb through the surface) through the Rust master: writes out/case1_proposed.csv.
cargo run --quiet --release -p cosim --no-default-features -- run examples/systems/case1.toml
# The same flight with the environment as its own FMU (HauvOcean): writes out/case1_ocean.csv.
cargo run --quiet --release -p cosim --no-default-features -- run examples/systems/case1_ocean.toml
# The same system coupled by a plain fmpy loop, with a summary of the paper's numbers.
.venv/bin/python examples/simulate_system.py
