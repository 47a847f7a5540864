#!/usr/bin/env bash
# Benchmarks: criterion for the plant, the controller and the FMU crates that have benches, one
# fmi2DoStep through the C ABI, and the whole-run harness of the master (examples/bench.py). Each
# writes its table into docs/performance.md with the date and the machine (examples/criterion_table.py,
# examples/bench.py, examples/bench_hosts.py, examples/bench_me.py, examples/bench_cosim_py.py). Run on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests
cargo run --quiet --release -p build-fmu -- --out out --all
cargo build --quiet --release -p cosim --example dostep_timing
cargo build --quiet --release -p cosim
# The criterion table takes the estimates written from here on, not older ones of renamed benches.
target=${CARGO_TARGET_DIR:-target}
mkdir -p "$target/criterion"
since=$(mktemp "$target/criterion/.since.XXXXXX")
trap 'rm -f "$since"' EXIT
cargo bench -p dynamics --bench plant
cargo bench -p dynamics --bench me
cargo bench -p control --bench controller
# The criterion benches of the FMU crates that have any (a benches/ folder), from the FMU manifest.
fmus=$(cargo run --quiet --release -p build-fmu -- --list --field package --field path)
while IFS=$'\t' read -r pkg path; do
  if [ -d "$path/benches" ]; then cargo bench -p "$pkg" --benches; fi
done <<<"$fmus"
ME='^(me|ME) '  # the Model Exchange benchmarks: their own table
.venv/bin/python examples/criterion_table.py --since "$since" --exclude "$ME"
.venv/bin/python examples/criterion_table.py --since "$since" --ids "$ME" --block me-criterion
.venv/bin/python examples/bench.py
# Case 1 as whole processes: the master, a plain fmpy loop, libcosim and Ecos.
cargo build --quiet --release -p cosim --example open_timing
.venv/bin/python examples/bench_hosts.py
# The plant as a Model Exchange FMU under fmpy's CVODE over case 1 (about a minute).
.venv/bin/python examples/bench_me.py
# The Python package and the Dask sweep against the CLI, Parquet against CSV.
scripts/python-package.sh
.venv/bin/python examples/bench_cosim_py.py
