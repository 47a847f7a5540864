#!/usr/bin/env bash
# valgrind memcheck over the export layer's C-ABI tests (fmi2/test-fmu/tests: the test FMU loaded
# with dlopen and driven through every FMI function in every state, with null pointers, freed and
# foreign handles, forged FMU states and panics). Usage: scripts/valgrind.sh [--readme]
# Prints per test binary the tests run, memcheck's errors and the bytes lost, with the date and the
# machine; --readme also places the table in docs/reliability.md (the `valgrind` block). Exits non-zero when
# a test fails, memcheck reports an error, or memory is definitely lost.
set -euo pipefail
cd "$(dirname "$0")/.."
readme=
for a in "$@"; do
  case $a in
    --readme) readme=1 ;;
    *) echo "valgrind.sh: unknown argument '$a' (usage: scripts/valgrind.sh [--readme])" >&2; exit 2 ;;
  esac
done
scripts/setup.sh
if ! command -v valgrind >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "valgrind.sh: installing valgrind"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq valgrind >/dev/null
  else
    echo "valgrind.sh: please install valgrind first (sudo apt-get install valgrind)" >&2
    exit 1
  fi
fi
# The test binaries of the C-ABI tests (debug build: memcheck sees every access as written).
# The crates of those tests: `layer_tests` in the FMU manifest.
layer=()
packages=$(cargo run --quiet -p build-fmu -- --list --field package --with layer_tests)
for p in $packages; do layer+=(-p "$p"); done
[ ${#layer[@]} -gt 0 ] || { echo "valgrind.sh: no FMU of the manifest has layer_tests = true" >&2; exit 1; }
mapfile -t bins < <(cargo test --quiet "${layer[@]}" --tests --no-run --message-format=json \
  | python3 -c '
import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["kind"] == ["test"]:
        print(m["target"]["name"], m["executable"])')
[ ${#bins[@]} -gt 0 ] || { echo "valgrind.sh: cargo built no test binary of ${layer[*]}" >&2; exit 1; }
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
table="| test binary | tests passed | memcheck errors | definitely lost | indirectly lost | possibly lost |
|---|---|---|---|---|---|"
status=0
for entry in "${bins[@]}"; do
  name=${entry%% *}
  bin=${entry#* }
  echo "== valgrind memcheck: $name"
  rc=0
  valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=99 \
    --log-file="$logs/$name.vg" "$bin" --test-threads=1 >"$logs/$name.out" 2>&1 || rc=$?
  result=$(grep -E '^test result:' "$logs/$name.out" | tail -1 || true)
  passed=$(sed -n 's/.* \([0-9]*\) passed.*/\1/p' <<<"$result")
  errors=$(sed -n 's/.*ERROR SUMMARY: \([0-9,]*\) errors.*/\1/p' "$logs/$name.vg" | tail -1)
  lost() { sed -n "s/.*$1 lost: \([0-9,]* bytes\) in.*/\1/p" "$logs/$name.vg" | tail -1; }
  definite=$(lost definitely); indirect=$(lost indirectly); possible=$(lost possibly)
  echo "$result; memcheck: ${errors:-?} errors, definitely lost ${definite:-0 bytes}"
  if [ "$rc" != 0 ] || [ -z "$result" ]; then
    echo "valgrind.sh: $name failed under memcheck (exit $rc); its output and memcheck's log:" >&2
    tail -30 "$logs/$name.out" >&2
    grep -A12 -E 'Invalid|uninitialised|definitely lost in' "$logs/$name.vg" | head -60 >&2 || true
    status=1
  fi
  table+="
| \`$name\` | ${passed:-?} | ${errors:-?} | ${definite:-0 bytes} | ${indirect:-0 bytes} | ${possible:-0 bytes} |"
done
only=--print-only
[ -n "$readme" ] && [ "$status" = 0 ] && only=
python3 examples/doc_block.py valgrind $only --stamp "scripts/valgrind.sh${readme:+ --readme}" <<<"$table"
exit $status
