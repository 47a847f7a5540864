#!/usr/bin/env bash
# The build and test times of docs/building.md, measured as a new user meets them: the main job in
# a fresh clone of HEAD, the test command in a second fresh clone, and the test command again right
# after the main job in the first. The test command's phases are timed from its "== " headings.
# With --readme the table and its stamp go into docs/building.md; without, they are printed only.
# About 25 minutes on 2 cores; run it on an otherwise idle machine. Uncommitted changes are not
# measured (the clones are of HEAD). The system packages the commands install are whatever this
# machine lacks: the table says which were missing; for a fresh machine's figure remove them first
# (`apt-get remove --autoremove libclang-dev gcc-mingw-w64-x86-64 wine64 libtbb12 libsundials-dev`).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
readme=
work=
while [ $# -gt 0 ]; do
  case "$1" in
    --readme) readme=1 ;;
    # The table again from the logs of an earlier run (its folder), without running anything.
    --logs) work=${2:?--logs needs the folder of an earlier run}; shift ;;
    *) echo "build_times.sh: unknown argument '$1' (usage: scripts/build_times.sh [--readme] [--logs DIR])" >&2; exit 2 ;;
  esac
  shift
done
rerun=
if [ -z "$work" ]; then
  work=$(mktemp -d "${TMPDIR:-/tmp}/hauv-build-times.XXXXXX")
  rerun=1
fi
echo "build_times.sh: clones and logs in $work"
packages=(libclang-dev gcc-mingw-w64-x86-64 wine64 libtbb12 libsundials-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Runs command $2 in clone $1, each line of its output prefixed by the seconds since the epoch, into
# $work/$3.log; prints the wall time in seconds.
timed() {
  local clone=$1 cmd=$2 log=$work/$3.log start end
  start=$(date +%s.%N)
  if ! (cd "$clone" && unset CARGO_TARGET_DIR && "$cmd" 2>&1) |
    while IFS= read -r line; do printf '%s %s\n' "$(date +%s.%N)" "$line"; done >"$log"; then
    echo "build_times.sh: $cmd failed in $clone; its output: $log" >&2
    tail -20 "$log" >&2
    exit 1
  fi
  end=$(date +%s.%N)
  echo "$start $end" >"$log.span"
}
if [ -n "$rerun" ]; then
  for c in a b; do git clone --quiet "$root" "$work/$c"; done
  git -C "$work/a" rev-parse --short HEAD >"$work/commit"
  echo "build_times.sh: main job in a fresh clone"
  timed "$work/a" scripts/run.sh main
  echo "build_times.sh: test command in a fresh clone"
  timed "$work/b" scripts/test.sh test
  echo "build_times.sh: test command after the main job"
  timed "$work/a" scripts/test.sh test_after
  printf '%s\n' "${missing[@]}" >"$work/missing"
fi
table=$(python3 - "$work" <<'PY'
import sys
from pathlib import Path

work = Path(sys.argv[1])
missing = (work / "missing").read_text().split() if (work / "missing").exists() else []
commit = (work / "commit").read_text().strip()


def span(name):
    start, end = map(float, (work / f"{name}.log.span").read_text().split())
    return start, end


def minutes(seconds):
    m, s = divmod(round(seconds), 60)
    return f"{m} min {s} s" if m else f"{s} s"


def phases(name):
    """The test command's phases: from each '== ' heading to the next (set-up before the first)."""
    start, end = span(name)
    marks = [(start, "set-up")]
    for line in (work / f"{name}.log").read_text().splitlines():
        when, _, text = line.partition(" ")
        if text.startswith("== "):
            label = text[3:].split(" (")[0]
            marks.append((float(when), label.split(":")[0] if len(label) > 30 else label))
    marks.append((end, None))
    return ", ".join(f"{a[1]} {minutes(b[0] - a[0])}" for a, b in zip(marks, marks[1:]))


main, test, after = (span(n) for n in ("main", "test", "test_after"))
installed = (f"Debian packages missing before the runs, installed by the commands: {', '.join(missing)}."
             if missing else "Every Debian package the commands need was installed before the runs.")
rows = [
    ("main job, `scripts/run.sh`", "fresh clone", main[1] - main[0], "", "3 min"),
    ("test command, `scripts/test.sh`", "fresh clone", test[1] - test[0], phases("test"), "15 min"),
    ("test command, right after the main job", "the main job's clone", after[1] - after[0],
     phases("test_after"), "15 min"),
]
print("| command | where | wall | target | note |")
print("|---|---|---|---|---|")
for what, where, seconds, note, target in rows:
    limit = int(target.split()[0]) * 60
    verdict = "met" if seconds <= limit else "**not met**"
    print(f"| {what} | {where} | {minutes(seconds)} | < {target}: {verdict} | {note} |")
print()
print(f"{installed} Commit {commit}; the crates came from cargo's cache of this machine, the Python "
      "packages from pip's.")
PY
)
only=--print-only
[ -z "$readme" ] || only=
python3 examples/doc_block.py build-times $only --stamp "scripts/build_times.sh${readme:+ --readme}" <<<"$table"
[ -z "$rerun" ] || rm -rf "$work/a" "$work/b"
