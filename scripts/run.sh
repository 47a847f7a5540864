#!/usr/bin/env bash
# The main job: build and package the FMUs (plant, controller, ocean), then simulate the HAUV system
# with them.
set -euo pipefail
cd "$(dirname "$0")/.."
# What the build needs (system packages, the Rust target for win64), then the Python environment
# in the background while cargo builds (only the last step uses it).
scripts/setup.sh --system
scripts/setup.sh --python &
python_setup=$!
trap 'kill "$python_setup" 2>/dev/null || true' EXIT
# The packager and the master in one build of the dev profile: 48 s from scratch here against 86 s
# in release (its optimisation is what costs, not LTO), and their dependencies are built once. The
# FMUs the packager builds are release builds; the master's runs give the same numbers bit for bit
# in either profile (the tests run the dev build too); for timing use `cargo run --release -p
# cosim` (scripts/bench.sh does).
cargo build --quiet -p build-fmu -p cosim --no-default-features
target/debug/build-fmu --out out fmu-plant fmu-controller fmu-ocean
# Case 1 (spiral climb through the surface) through the Rust master: writes out/case1_proposed.csv.
target/debug/cosim run examples/systems/case1.toml
# The same flight with the environment as its own FMU (HauvOcean): writes out/case1_ocean.csv.
target/debug/cosim run examples/systems/case1_ocean.toml
# The same system coupled by a plain fmpy loop, with a summary of the paper's numbers.
wait "$python_setup"
trap - EXIT
.venv/bin/python examples/simulate_system.py
