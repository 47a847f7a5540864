#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust unit/integration tests, packaging of every FMU, and
# the Python tests that drive the packaged .fmu files through fmpy and the validators.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --quiet -- -D warnings
# The master as the main job builds it, without Parquet output.
cargo clippy -p cosim --no-default-features --all-targets --quiet -- -D warnings
echo "== cargo doc (warnings denied: broken links, missing docs)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace --quiet
echo "== cargo test: the build (with the packager, which runs next)"
# The packager is the test build's own binary (build-fmu's CLI tests need it): `cargo run -p
# build-fmu` would resolve the features of that one package and build its dependencies again.
packager=$(RUST_BACKTRACE=0 cargo test --workspace --exclude cosim-py --no-run --message-format=json-render-diagnostics \
  | .venv/bin/python -c '
import json, sys
bins = [m["executable"] for m in map(json.loads, sys.stdin) if m.get("reason") == "compiler-artifact"
        and m["target"]["name"] == "build-fmu" and m["target"]["kind"] == ["bin"] and not m["profile"]["test"]]
print(bins[-1]) if bins else sys.exit("test.sh: the test build made no build-fmu binary")')
echo "== build-fmu (the master's Rust tests and the Python tests use the packaged FMUs)"
"$packager" --out out fmi2-test-fmu fmu-plant fmu-controller fmu-ocean
cargo build --quiet --release -p cosim
echo "== the master's Python package (hauv_cosim: PyO3 + maturin) into .venv"
scripts/python-package.sh
echo "== test-fmus (C FMUs that behave like other tools' exports, for the master's Python tests)"
cargo run --quiet --release -p test-fmus -- out/test-fmus --win64 >/dev/null
echo "== cargo test"
# The fault-injection tests panic inside the FMU on purpose; without backtraces that is one line each.
# cosim-py is an extension module (no test harness without libpython): its tests are the Python
# ones, through the wheel built above.
RUST_BACKTRACE=0 cargo test --workspace --exclude cosim-py
# The master's unit tests as the main job builds it, without Parquet output.
cargo test --quiet -p cosim --no-default-features --lib
echo "== win64: the export layer's C-ABI tests and the master's tests, cross-built, under wine"
# shellcheck source=scripts/wine-env.sh
source scripts/wine-env.sh
wine_env
win=x86_64-pc-windows-gnu
# Without Parquet output: its writer is platform-independent Rust, tested on linux64 above, and
# building it for win64 took a minute of the test command.
RUST_BACKTRACE=0 cargo test --release --target "$win" -p fmi2-test-fmu -p cosim --no-default-features
# A state serialized by the linux64 Oscillator continues in the win64 one (the Windows c_abi test
# binary as the child process).
# The same selection of packages and features as above, so that nothing is built again.
child=$(cargo test --release --target "$win" -p fmi2-test-fmu -p cosim --no-default-features --test c_abi --no-run \
  --message-format=json \
  | .venv/bin/python -c 'import json, sys; print([json.loads(l)["executable"] for l in sys.stdin if "\"executable\":\"" in l][-1])')
FMI2_WINE_CHILD="$child" FMI2_WINE="$WINE" cargo test --quiet --release -p fmi2-test-fmu --test c_abi -- \
  --ignored --exact a_state_serialized_on_linux_continues_in_the_windows_binary
echo "== pytest"
# On every core (pytest-xdist), each test handed to the next free worker: the tests write only to
# their own temporary directories, and the session fixtures (the packaged FMUs, the master) only read.
.venv/bin/python -m pytest -q -n auto --dist worksteal tests
