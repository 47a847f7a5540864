#!/usr/bin/env bash
# The main job: build and package the FMUs, then simulate the HAUV system with them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo run --quiet --release -p build-fmu -- --out out fmu-plant fmu-controller
.venv/bin/python examples/simulate_system.py
