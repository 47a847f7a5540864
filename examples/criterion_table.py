"""The criterion table of docs/performance.md (every number from a script that prints it): reads the
estimates criterion wrote under target/criterion for the benchmarks of this run, times one
fmi2DoStep through the C ABI (cosim's `dostep_timing` example, three runs), prints the table with
the date and the machine, and places it in docs/performance.md between the `criterion` markers.

Run by scripts/bench.sh after `cargo bench`; alone:
    .venv/bin/python examples/criterion_table.py [--since FILE] [--no-readme]
        [--block NAME] [--ids REGEX] [--exclude REGEX]
(the Model Exchange benchmarks go to their own block: `--block me-criterion --ids '^(me|ME) '`).
"""
import argparse
import json
import os
import pathlib
import re
import subprocess

from doc_block import place, stamp

ROOT = pathlib.Path(__file__).resolve().parent.parent
# Cargo's target directory (CARGO_TARGET_DIR, relative to the root, or target/).
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
CRITERION = TARGET / "criterion"
DOSTEP = TARGET / "release" / "examples" / "dostep_timing"
OSCILLATOR = ROOT / "out" / "Oscillator.fmu"

# What each benchmark is, in the words of docs/performance.md, and the target set for it (seconds).
BENCHES = {
    "derivative (all loads)": ("plant derivative, every load active (half-wet hull)", None),
    "rk4 step 1 ms": ("one 1 ms RK4 step of the plant", None),
    "time-only loads (gust, uncertainty)": ("the plant's time-only loads (gust, uncertainty)", None),
    "wave force": ("the Morison wave force on the hull", None),
    "whole run/50 s at 1 ms (50000 RK4 sub-steps in 2 ms steps)":
        ("a 50 s run at 1 ms sub-steps (25,000 communication steps of 2 ms)", 50e-3),
    "controller step (Proposed)": ("one controller step, proposed (command + observers)", 2e-6),
    "controller step (Baseline)": ("one controller step, baseline", None),
    "plant communication step 2 ms (2 RK4 sub-steps)":
        ("one plant communication step of 2 ms (2 RK4 sub-steps)", None),
    "me rhs": ("Model Exchange right-hand side f(t, x, u) (`dynamics::me::rhs`)", None),
    "me rhs and outputs": ("the right-hand side and the 20 outputs", None),
    "me directional (one seed)": ("one directional derivative (a one-direction dual pass)", None),
    "me jacobian (29 directions)":
        ("the full Jacobian, 13 x 13 states and 13 x 16 inputs with the outputs' rows (one "
         "29-direction dual pass)", 20e-6),
    "ME fmi2GetDerivatives (after SetTime, SetContinuousStates)":
        ("fmi2GetDerivatives of HauvPlant after fmi2SetTime and fmi2SetContinuousStates", None),
    "ME Jacobian of the derivatives, 13 x 29, by fmi2GetDirectionalDerivative":
        ("the Jacobian of the derivatives through the C ABI, 13 x 29: 29 "
         "fmi2GetDirectionalDerivative calls at a new point", 20e-6),
}
DOSTEP_TARGET = 43e-9  # in the noise of the layer before its boundary checks (34-43 ns)


def fmt(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds * 1e12:.3g} ps"


def estimates(since):
    """(full_id, mean, lower, upper) of every benchmark criterion wrote after `since` (a time)."""
    out = []
    for bench in sorted(CRITERION.glob("**/new/benchmark.json")):
        est = bench.with_name("estimates.json")
        if not est.exists() or est.stat().st_mtime < since:
            continue
        full_id = json.loads(bench.read_text())["full_id"]
        mean = json.loads(est.read_text())["mean"]
        ci = mean["confidence_interval"]
        out.append((full_id, mean["point_estimate"] * 1e-9, ci["lower_bound"] * 1e-9, ci["upper_bound"] * 1e-9))
    return out


def dostep(runs=3):
    """ns per fmi2DoStep of the Oscillator test FMU, one sub-step per call, in `runs` runs."""
    times = []
    for _ in range(runs):
        out = subprocess.run([str(DOSTEP), str(OSCILLATOR)], capture_output=True, text=True, check=True).stdout
        times.append(float(re.search(r"([0-9.]+) ns per call", out).group(1)) * 1e-9)
    return times


def verdict(value, target):
    if target is None:
        return ""
    return f"< {fmt(target)}: " + ("met" if value < target else f"**not met** ({value / target:.2f}x)")


def table(since, ids=None, exclude=None, dostep_row=True):
    """The table of the estimates since `since` whose id matches `ids` and not `exclude` (regular
    expressions, None for all and none), with the fmi2DoStep row if `dostep_row`."""
    rows = []
    for full_id, mean, lo, hi in estimates(since):
        if (ids and not re.search(ids, full_id)) or (exclude and re.search(exclude, full_id)):
            continue
        what, target = BENCHES.get(full_id, (full_id, None))
        rows.append((what, f"{fmt(mean)} ({fmt(lo)} – {fmt(hi)})", verdict(mean, target)))
    if not rows:
        raise SystemExit("criterion_table: no criterion estimates found (run cargo bench first)")
    if dostep_row and DOSTEP.exists() and OSCILLATOR.exists():
        t = dostep()
        rows.append(("one fmi2DoStep through the C ABI (Oscillator test FMU, one RK4 sub-step; three runs "
                     "of `cargo run --release -p cosim --example dostep_timing`)",
                     f"{min(t) * 1e9:.1f}–{max(t) * 1e9:.1f} ns", verdict(max(t), DOSTEP_TARGET)))
    md = ["| what | mean (95 % confidence interval) | target |", "|---|---|---|"]
    md += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return "\n".join(md) + "\n\n" + stamp("scripts/bench.sh") + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--since", type=pathlib.Path, help="only estimates newer than this file")
    ap.add_argument("--no-readme", action="store_true", help="print only")
    ap.add_argument("--block", default="criterion", help="the block to write (default: criterion)")
    ap.add_argument("--ids", help="only benchmarks whose id matches this regular expression")
    ap.add_argument("--exclude", help="no benchmark whose id matches this regular expression")
    args = ap.parse_args()
    since = args.since.stat().st_mtime if args.since else 0.0
    md = table(since, args.ids, args.exclude, dostep_row=args.block == "criterion")
    print(md)
    if not args.no_readme:
        place(args.block, md)


if __name__ == "__main__":
    main()
