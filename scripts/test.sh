#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust unit/integration tests, packaging of every FMU, and
# the Python tests that drive the packaged .fmu files through fmpy and the validators.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== cargo doc (warnings denied: broken links, missing docs)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace --quiet
echo "== build-fmu (the master's Rust tests and the Python tests use the packaged FMUs)"
cargo run --quiet --release -p build-fmu -- --out out fmi2-test-fmu fmu-plant fmu-controller
cargo build --quiet --release -p cosim
echo "== test-fmus (C FMUs that behave like other tools' exports, for the master's Python tests)"
cargo run --quiet --release -p test-fmus -- out/test-fmus >/dev/null
echo "== cargo test"
# The fault-injection tests panic inside the FMU on purpose; without backtraces that is one line each.
RUST_BACKTRACE=0 cargo test --workspace
echo "== pytest"
.venv/bin/python -m pytest -q tests
