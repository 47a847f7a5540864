#!/usr/bin/env bash
# The main job: build and package the FMUs of the HAUV system (the FMU manifest's rows with
# `system = true`, build-fmu's default), then simulate the system with them.
set -euo pipefail
cd "$(dirname "$0")/.."
# The packager and the master are one build of the dev profile, with their dependencies built
# once: about half the time of a release build (its optimisation is what costs, not LTO;
# docs/building.md). The FMUs the packager builds
# are release builds; the master's runs give the same numbers bit for bit in either profile (the
# tests run the dev build too); for timing use `cargo run --release -p cosim` (scripts/bench.sh
# does).
tools=(-p build-fmu -p cosim --no-default-features)
# Cargo's target directory (CARGO_TARGET_DIR, or target/ in the clone).
target=${CARGO_TARGET_DIR:-target}
prebuild=
# On an early exit, end what still runs in the background (jobs -p lists only live jobs).
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT
# A first pass of that build while the system packages install (on a fresh machine about 40 s):
# what needs them (fmi-sys runs bindgen, which loads libclang) fails in this pass when they are not
# there yet, and the second pass below builds it. Its messages are in $target/prebuild.log.
if command -v cargo >/dev/null 2>&1; then
  mkdir -p "$target"
  cargo build --quiet --keep-going "${tools[@]}" >"$target/prebuild.log" 2>&1 &
  prebuild=$!
fi
# What the build needs (system packages, the Rust target for win64).
scripts/setup.sh --system
# The Python environment, in the background: only the last step uses it.
scripts/setup.sh --python &
python_setup=$!
[ -z "$prebuild" ] || wait "$prebuild" || true
cargo build --quiet "${tools[@]}"
"$target/debug/build-fmu" --out out
# Case 1 (spiral climb through the surface) through the Rust master: writes out/case1_proposed.csv.
"$target/debug/cosim" run examples/systems/case1.toml
# The same flight with the environment as its own FMU (the ocean): writes out/case1_ocean.csv.
"$target/debug/cosim" run examples/systems/case1_ocean.toml
wait "$python_setup"
trap - EXIT
# Reference results of every FMU, from running it (FMI-LS-REF inside each FMU, and the cross-check
# tree in out/cross-check): about 3 s.
.venv/bin/python scripts/reference_results.py
# The same system coupled by a plain fmpy loop, with a summary of the paper's numbers.
.venv/bin/python examples/simulate_system.py
