#!/usr/bin/env bash
# Mutation testing with cargo-mutants (issue 12): break the code one mutation at a time and see
# that a test fails. Usage:
#   scripts/mutants.sh            the full run over the crates that matter (hours on 2 cores)
#   scripts/mutants.sh --slice    a bounded slice for CI: the FMI state table (minutes)
# Results land in mutants.out/ (caught.txt, missed.txt, ...); the summary line says the score.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests
version=27.1.0
if ! cargo mutants --version 2>/dev/null | grep -q "$version"; then
  echo "mutants: installing cargo-mutants $version"
  cargo install --quiet --locked cargo-mutants --version "$version"
fi
# The C-ABI and packaged-FMU tests need the packaged FMUs.
cargo run --quiet --release -p build-fmu -- --out out fmi2-test-fmu fmu-plant fmu-controller fmu-ocean >/dev/null
export RUST_BACKTRACE=0
mkdir -p mutants.out
common=(--no-shuffle --timeout-multiplier 3)
if [ "${1:-}" = "--slice" ]; then
  # The state table (which function may be called in which state) is checked by the C-ABI tests
  # of the test FMU against the standard's table: every mutant of it must be caught.
  cargo mutants "${common[@]}" -p fmi2 --file fmi2/src/state.rs --re 'allowed|states_of|mask' \
    --test-package fmi2,fmi2-test-fmu --output mutants.out/slice
  exit 0
fi
for pkg in dynamics control fmi2 model-description cosim; do
  extra=()
  case $pkg in
    fmi2) extra=(--test-package fmi2,fmi2-test-fmu) ;;
    # The plant's bit-identity against the code before its external inputs lives in control's tests.
    dynamics) extra=(--test-package dynamics,control) ;;
    cosim) extra=(--file cosim/src/execution.rs --file cosim/src/coupling.rs --file cosim/src/observer.rs) ;;
  esac
  echo "== cargo mutants -p $pkg"
  cargo mutants "${common[@]}" -p "$pkg" "${extra[@]}" --output "mutants.out/$pkg" || true
done
