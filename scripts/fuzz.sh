#!/usr/bin/env bash
# Fuzz the FMUs' C ABI (random FMI call sequences), the modelDescription reader and the master's
# archive opener with cargo fuzz (libFuzzer + AddressSanitizer). Usage:
#   scripts/fuzz.sh [SECONDS] [--readme]
# SECONDS per target (default 15). Prints a table of the executions per target with the date and
# the machine; --readme also places it in README.md (the `fuzz` block). RUSTC_BOOTSTRAP=1 lets the
# stable toolchain build with -Z flags.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=15
readme=
for a in "$@"; do
  case $a in
    --readme) readme=1 ;;
    ''|*[!0-9]*) echo "fuzz.sh: unknown argument '$a' (usage: scripts/fuzz.sh [SECONDS] [--readme])" >&2; exit 2 ;;
    *) seconds=$a ;;
  esac
done
command -v cargo-fuzz >/dev/null 2>&1 || cargo install --quiet --locked cargo-fuzz
root=$PWD
# 1234567 -> 1,234,567 (printf's %'d depends on the locale).
group() { sed -e ':a' -e 's/\B[0-9]\{3\}\>/,&/' -e 'ta' <<<"$1"; }
table="| target | what it fuzzes | run | executions | findings |
|---|---|---|---|---|"
cd fuzz
export RUSTC_BOOTSTRAP=1
cargo fuzz build -O
for t in fmi_calls_plant fmi_calls_controller fmi_calls_ocean model_description archive; do
  case $t in
    fmi_calls_plant) what="random FMI call sequences into HauvPlant" ;;
    fmi_calls_controller) what="random FMI call sequences into HauvController" ;;
    fmi_calls_ocean) what="random FMI call sequences into HauvOcean" ;;
    model_description) what="the modelDescription reader" ;;
    archive) what="the master's archive opener" ;;
  esac
  echo "== fuzz $t for ${seconds}s"
  log=$(cargo fuzz run -O "$t" -- -max_total_time="$seconds" -print_final_stats=1 2>&1) || true
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|==|SUMMARY|Done)" <<<"$log" || true
  # cargo fuzz exits non-zero on a finding, so the artifacts folder says whether it found one.
  if compgen -G "artifacts/$t/*" >/dev/null; then
    echo "fuzz $t found a failing input: fuzz/artifacts/$t/" >&2
    exit 1
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' <<<"$log" | tail -1)
  if [ -z "$execs" ]; then
    echo "fuzz $t: libFuzzer printed no execution count; its output:" >&2
    tail -20 <<<"$log" >&2
    exit 1
  fi
  table+="
| \`$t\` | $what | ${seconds} s | $(group "$execs") | none |"
done
cd "$root"
only=--print-only
[ -n "$readme" ] && only=
python3 examples/readme_block.py fuzz $only --stamp "scripts/fuzz.sh $seconds${readme:+ --readme}" <<<"$table"
