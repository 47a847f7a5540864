#!/usr/bin/env bash
# Mutation testing with cargo-mutants: break the code one mutation at a time and see
# that a test fails. Usage:
#   scripts/mutants.sh [CRATE...]            every mutant of the crates (default: dynamics control
#                                            fmi2 model-description cosim; hours on 2 cores)
#   scripts/mutants.sh --sample N [CRATE...] one mutant in N of each crate (cargo-mutants' shard
#                                            0/N, round robin over the crate's mutants)
#   scripts/mutants.sh --slice               a bounded slice for CI: the FMI 2.0 and 3.0 state tables (minutes)
#   scripts/mutants.sh --table               print the table of the runs in mutants.out/
# Add --readme to place the table in docs/reliability.md (the `mutants` block) after the runs. Results land
# in mutants.out/CRATE/ (mutants.out/caught.txt, missed.txt, ...); mutants.out/CRATE/run.txt says
# what ran. Equivalent mutants are excluded, each with its reason, in .cargo/mutants.toml.
set -euo pipefail
cd "$(dirname "$0")/.."
sample= slice= readme= table_only=
crates=()
while [ $# -gt 0 ]; do
  case $1 in
    --slice) slice=1 ;;
    --readme) readme=1 ;;
    --table) table_only=1 ;;
    --sample)
      [[ ${2:-} =~ ^[1-9][0-9]*$ ]] || { echo "mutants.sh: --sample needs a positive whole number" >&2; exit 2; }
      sample=$2; shift ;;
    dynamics|control|fmi2|model-description|cosim) crates+=("$1") ;;
    *) echo "mutants.sh: unknown argument '$1' (see the usage at the top of scripts/mutants.sh)" >&2; exit 2 ;;
  esac
  shift
done
table() { python3 examples/mutants_table.py ${readme:+--readme}; }
if [ -n "$table_only" ]; then table; exit 0; fi
scripts/setup.sh --tests
version=27.1.0
if ! cargo mutants --version 2>/dev/null | grep -q "$version"; then
  echo "mutants: installing cargo-mutants $version"
  cargo install --quiet --locked cargo-mutants --version "$version"
fi
# The C-ABI and packaged-FMU tests need the packaged FMUs.
cargo run --quiet --release -p build-fmu -- --out out --all >/dev/null
# The crates whose tests are the export layer's C-ABI tests (`layer_tests` in the FMU manifest).
layer=$(cargo run --quiet --release -p build-fmu -- --list --field package --with layer_tests | paste -sd, -)
[ -n "$layer" ] || { echo "mutants.sh: no FMU of the manifest has layer_tests = true" >&2; exit 1; }
export RUST_BACKTRACE=0
mkdir -p mutants.out
# Two jobs: most of a mutant's time is linking and single-threaded tests, so the two cores help.
common=(--no-shuffle --jobs 2)
# The packages whose tests judge a crate's mutants (the C-ABI tests of the test FMU for fmi2; for
# dynamics the plant's bit-identity against the code before its external inputs, in control).
test_packages() {
  case $1 in
    fmi2) echo "fmi2,$layer" ;;
    dynamics) echo dynamics,control ;;
    *) echo "$1" ;;
  esac
}
# cargo-mutants runs only the mutated package's tests on the unmutated tree: a failing test of
# another test package would make every mutant look caught. So all of them must pass first.
unmutated_tests_pass() {
  local p args=()
  for p in ${1//,/ }; do args+=(-p "$p"); done
  echo "== the unmutated tests of ${1//,/, }"
  cargo test --quiet "${args[@]}" >/dev/null \
    || { echo "mutants.sh: the tests of ${1//,/, } fail without any mutant; fix them first" >&2; exit 1; }
}
if [ -n "$slice" ]; then
  unmutated_tests_pass "$(test_packages fmi2)"
  # The state table (which function may be called in which state) is checked by the C-ABI tests
  # of the test FMU against the standard's table: every mutant of it must be caught.
  cargo mutants "${common[@]}" --timeout-multiplier 3 -p fmi2 --file fmi2/src/state.rs --re 'allowed|states_of|mask' \
    --test-package "$(test_packages fmi2)" --output mutants.out/slice
  # The FMI 3.0 state table likewise, against the standard's call tables written out in its test.
  cargo mutants "${common[@]}" --timeout-multiplier 3 -p fmi2 --file fmi2/src/fmi3/mod.rs \
    --re 'allowed|states_of|interface_of|mask' --test-package "$(test_packages fmi2)" \
    --output mutants.out/slice-fmi3
  exit 0
fi
[ ${#crates[@]} -gt 0 ] || crates=(dynamics control fmi2 model-description cosim)
for pkg in "${crates[@]}"; do
  tested=$(test_packages "$pkg")
  extra=(--test-package "$tested")
  case $pkg in
    # cargo-mutants times its baseline on the mutated package's tests only, so the closed-loop tests
    # of control get an explicit limit.
    dynamics|control) extra+=(--timeout 300) ;;
    *) extra+=(--timeout-multiplier 3) ;;
  esac
  what="every mutant"
  if [ "$pkg" = cosim ]; then
    extra+=(--file cosim/src/execution.rs --file cosim/src/coupling.rs --file cosim/src/observer.rs)
    what="the coupling: execution.rs, coupling.rs, observer.rs"
  fi
  if [ -n "$sample" ]; then
    extra+=(--shard "0/$sample" --sharding round-robin)
    what="$what, one in $sample (shard 0/$sample)"
  fi
  unmutated_tests_pass "$tested"
  echo "== cargo mutants -p $pkg ($what)"
  rm -rf "mutants.out/$pkg"
  # cargo-mutants exits non-zero when a mutant survives; only a run without outcomes is an error.
  cargo mutants "${common[@]}" -p "$pkg" "${extra[@]}" --output "mutants.out/$pkg" || true
  if [ ! -f "mutants.out/$pkg/mutants.out/outcomes.json" ]; then
    echo "mutants.sh: cargo mutants gave no outcomes for $pkg (see its output above)" >&2
    exit 1
  fi
  echo "$what" >"mutants.out/$pkg/run.txt"
done
table
