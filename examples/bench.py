"""Whole-run benchmark: case 1 (50 s, 2 ms steps, plant + controller) computed
(a) by the Rust crates directly (no FMI), (b) through the Rust master with the packaged FMUs,
(and with HauvOcean as a third FMU), (c) through a plain fmpy loop; and a sweep of 64
runs on 1 and on 2 threads. Each figure is the
best of several repetitions (the Rust figures of ROUNDS interleaved rounds). Prints a markdown table and writes it into docs/performance.md (the `perf` block)."""
import os
import pathlib
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
# Cargo's target directory (CARGO_TARGET_DIR, relative to the root, or target/).
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
sys.path.insert(0, str(ROOT / "examples"))
from hauv_fmpy import run  # noqa: E402
from doc_block import place, stamp  # noqa: E402

COSIM = TARGET / "release" / "cosim"
SYSTEM = ROOT / "examples" / "systems" / "case1.toml"


# Interleaved rounds of the Rust figures: this virtual machine's speed varies by tens of percent from
# second to second, so the best of many short runs is what the code costs.
ROUNDS = 15


def best(f, n):
    return min(f() for _ in range(n))


CLOSED_LOOP = TARGET / "release" / "examples" / "closed_loop"


def direct():
    # The example's binary itself (built once in main): a `cargo run` per round would leave cargo's
    # own work on the cores while the next figure is measured.
    out = subprocess.run([str(CLOSED_LOOP), "1", "1", "--summary"], cwd=ROOT, capture_output=True, text=True,
                         check=True).stdout
    return float(re.search(r"in ([0-9.]+) s", out).group(1))


OCEAN_SYSTEM = ROOT / "examples" / "systems" / "case1_ocean.toml"


def master(record=True, all_outputs=False, system_file=SYSTEM, sets=()):
    """The master's wall time (instantiation to the end of the recording, without opening the
    archives) and its stepping time (the CLI's "s of it stepping": from the first communication step
    on, without instantiating and initializing the FMUs); without `record`, the same system with no CSV at all (the
    FMI-free loop formats nothing either); with `all_outputs`, every output of both FMUs recorded;
    `sets` are `--set` arguments."""
    with tempfile.TemporaryDirectory() as d:
        text = system_file.read_text().replace('"../../out/', f'"{ROOT / "out"}/')
        if not record:
            text = "\n".join(line for line in text.splitlines() if not line.startswith("output"))
        system = pathlib.Path(d) / "system.toml"
        system.write_text(text)
        args = [str(COSIM), "run", str(system)] + (["--output", os.devnull] if record else [])
        args += ["--all-outputs"] if all_outputs else []
        for x in sets:
            args += ["--set", x]
        out = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, check=True).stdout
    t = re.search(r"in ([0-9.]+) s wall \(([0-9.]+) s of it stepping", out)
    return float(t.group(1)), float(t.group(2))


def fmpy_loop():
    _, wall = run(ROOT / "out" / "HauvPlant.fmu", ROOT / "out" / "HauvController.fmu", case=1, algorithm=1,
                  record={"plant": ["z"], "controller": ["thrust"]})
    return wall


def sweep(jobs):
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        subprocess.run([str(COSIM), "sweep", str(SYSTEM), "--vary", "plant.seed=1:64", "--stop", "10",
                        "--out-dir", d, "--jobs", str(jobs)], cwd=ROOT, capture_output=True, check=True)
        return time.perf_counter() - t0


def main():
    subprocess.run(["cargo", "build", "--quiet", "--release", "-p", "control", "--example", "closed_loop"], cwd=ROOT,
                   check=True)
    # Interleaved rounds, best of each: this virtual machine's speed drifts by tens of percent over
    # seconds, and a ratio of two figures measured at different moments would show the drift.
    runs = {"d": direct, "m": lambda: master(False), "mr": master, "ma": lambda: master(True, True),
            "o": lambda: master(False, system_file=OCEAN_SYSTEM),
            "oj": lambda: master(False, system_file=OCEAN_SYSTEM, sets=["ocean.wave_model=2"]),
            "ojk": lambda: master(False, system_file=OCEAN_SYSTEM, sets=["ocean.wave_model=2", "ocean.gust_model=2"])}
    times = {k: [] for k in runs}
    stepping = {k: [] for k in runs}
    for _ in range(ROUNDS):
        for k, f in runs.items():
            t = f()
            wall, steps = t if isinstance(t, tuple) else (t, t)
            times[k].append(wall)
            stepping[k].append(steps)
    d, m, mr, ma, o, oj, ojk = (min(times[k]) for k in ("d", "m", "mr", "ma", "o", "oj", "ojk"))
    f = best(fmpy_loop, 2)
    s1, s2 = best(lambda: sweep(1), 2), best(lambda: sweep(2), 2)
    rows = [
        ("case 1, 50 s: Rust crates directly, no FMI", f"{d * 1e3:.1f} ms", "1.00x"),
        ("case 1, 50 s: Rust master with the FMUs, no recording (without opening the FMUs)",
         f"{m * 1e3:.1f} ms", f"{m / d:.2f}x direct"),
        ("case 1, 50 s: the same, recording 22 variables to CSV", f"{mr * 1e3:.1f} ms", f"{mr / d:.2f}x direct"),
        ("case 1, 50 s: the same, recording every output (80 columns, `--all-outputs`) to CSV",
         f"{ma * 1e3:.1f} ms", f"{ma / m:.2f}x no recording"),
        ("case 1, 50 s: plant + controller + HauvOcean (its defaults: the spec's regular sea), no recording",
         f"{o * 1e3:.1f} ms", f"{o / m:.2f}x plant + controller"),
        ("case 1, 50 s: the same with a 64-component JONSWAP sea", f"{oj * 1e3:.1f} ms",
         f"{oj / m:.2f}x plant + controller"),
        ("case 1, 50 s: the same with a 64-component JONSWAP sea and Kaimal gusts (64 per axis)",
         f"{ojk * 1e3:.1f} ms", f"{ojk / m:.2f}x plant + controller"),
        ("case 1, 50 s: plain fmpy loop with the FMUs", f"{f * 1e3:.0f} ms", f"{f / m:.0f}x the master"),
        ("sweep, 64 runs of case 1 to 10 s, 1 thread", f"{s1:.2f} s", ""),
        ("sweep, 64 runs of case 1 to 10 s, 2 threads", f"{s2:.2f} s", f"{s1 / s2:.2f}x speed-up"),
    ]
    def per_round(num, den, t=times):
        r = sorted(a / b for a, b in zip(t[num], t[den]))
        return f"median {statistics.median(r):.2f}x (from {r[0]:.2f}x to {r[-1]:.2f}x)"

    # The ratios of the master's targets also round by round: the two figures of a round are measured within a
    # second of each other, so a drift of the machine's speed between rounds cancels.
    md = ("| run | time | ratio |\n|---|---|---|\n" + "".join(f"| {a} | {b} | {c} |\n" for a, b, c in rows)
          + f"\nRound by round ({len(times['d'])} rounds): the master without recording against the direct loop "
          + per_round("m", "d") + "; recording every output against no recording " + per_round("ma", "m") + ".\n"
          + "\nThe master's stepping time instead (the CLI's \"s of it stepping\": from the first step on, without "
          + "instantiating and initializing the FMUs): without recording "
          + f"{min(stepping['m']) * 1e3:.1f} ms, {min(stepping['m']) / d:.2f}x direct, round by round "
          + per_round("m", "d", stepping) + f"; recording every output {min(stepping['ma']) / min(stepping['m']):.2f}x, "
          + "round by round " + per_round("ma", "m", stepping) + ".\n"
          + "\n" + stamp("examples/bench.py") + "\n")
    print(md)
    place("perf", md)


if __name__ == "__main__":
    main()
