#!/usr/bin/env bash
# The main job: build and package the FMUs, then simulate the HAUV system with them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
packages=(fmu-plant)
[ -d fmu-controller ] && packages+=(fmu-controller)
cargo run --quiet --release -p build-fmu -- --out out "${packages[@]}"
.venv/bin/python examples/simulate_system.py
