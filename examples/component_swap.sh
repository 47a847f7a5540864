#!/usr/bin/env bash
# The same plant with each of the three controllers (algorithm 1, 2, 3) through the Rust master.
# To put any other controller FMU in, copy examples/systems/case1.toml and change the `fmu` of the
# `controller` instance; `cosim check` tells what does not fit the contract.
set -euo pipefail
cd "$(dirname "$0")/.."
for alg in 1 2 3; do
  cargo run --quiet --release -p cosim -- run examples/systems/case1.toml \
    --set controller.algorithm=$alg --output out/case1_algorithm$alg.csv
done
