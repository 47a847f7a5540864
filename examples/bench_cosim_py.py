"""Whole-run benchmark of the Python package and the Dask sweep, on this machine, each figure the median of interleaved rounds:

- a 256-run sweep of case 1 to 10 s: `cosim sweep --jobs 2` against `hauv-sweep` on a Dask
  cluster of two one-thread workers (a scheduler and two workers started here as processes), the
  CSVs sent back to the client (no shared filesystem) and written by the workers
  (--shared-dir); and hauv-sweep's default, a LocalCluster it starts itself;
- case 1 (50 s) through the Python API against the CLI's stepping time and a plain fmpy loop;
- a 500 s run of case 1 recording every output, as CSV and as Parquet: size and time.

Prints a markdown table and writes it into docs/python.md between the cosim-py-bench markers.
Run it on an otherwise idle machine (scripts/bench.sh runs it)."""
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
sys.path.insert(0, str(ROOT / "tests"))
from hauv_fmpy import run as fmpy_run  # noqa: E402
from doc_block import place, stamp  # noqa: E402
from test_dask_sweep import Cluster  # noqa: E402

import hauv_cosim  # noqa: E402

COSIM = TARGET / "release" / "cosim"
SWEEP = pathlib.Path(sys.executable).parent / "hauv-sweep"
CASE1 = ROOT / "examples" / "systems" / "case1.toml"
ROUNDS = int(os.environ.get("BENCH_ROUNDS", "5"))


def wall(args, own=None):
    """The wall time of a whole process; with `own`, also the time the process reports itself
    (hauv-sweep's "in X s wall": its sweep, without the interpreter's start and the imports)."""
    t0 = time.perf_counter()
    out = subprocess.run([str(a) for a in args], cwd=ROOT, check=True, capture_output=True, text=True).stdout
    t = time.perf_counter() - t0
    if own is not None:
        own.append(float(re.search(r"in ([0-9.]+) s wall", out).group(1)))
    return t


def stepping(out):
    return float(re.search(r"in ([0-9.]+) s wall", out).group(1))


def main():
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="bench-cosim-py-"))
    vary = ["--vary", "plant.seed=1:256", "--stop", "10"]
    times = {k: [] for k in ("cosim", "dask_send", "dask_shared", "dask_local", "cli", "py", "fmpy",
                             "csv", "parquet", "own_send", "own_shared", "own_local")}
    cluster = Cluster(tmp)
    try:
        for r in range(ROUNDS):
            times["cosim"].append(wall([COSIM, "sweep", CASE1, *vary, "--jobs", 2, "--out-dir", tmp / "cosim"]))
            times["dask_send"].append(wall([SWEEP, CASE1, *vary, "--scheduler", cluster.address,
                                            "--out-dir", tmp / "send"], times["own_send"]))
            times["dask_shared"].append(wall([SWEEP, CASE1, *vary, "--scheduler", cluster.address, "--shared-dir",
                                              "--out-dir", tmp / "shared"], times["own_shared"]))
            times["dask_local"].append(wall([SWEEP, CASE1, *vary, "--out-dir", tmp / "local"], times["own_local"]))
    finally:
        cluster.close()
    for k in range(256):
        a = (tmp / "cosim" / f"run_{k}.csv").read_bytes()
        for d in ("send", "shared", "local"):
            assert (tmp / d / f"run_{k}.csv").read_bytes() == a, (d, k)

    system = hauv_cosim.System(CASE1)
    for r in range(ROUNDS):
        out = subprocess.run([COSIM, "run", CASE1, "--output", os.devnull], cwd=ROOT, check=True,
                             capture_output=True, text=True).stdout
        times["cli"].append(stepping(out))
        times["py"].append(system.run().wall)
        _, w = fmpy_run(ROOT / "out" / "HauvPlant.fmu", ROOT / "out" / "HauvController.fmu", case=1, algorithm=1,
                        record={"plant": ["z"], "controller": ["thrust"]})
        times["fmpy"].append(w)

    sizes = {}
    for r in range(ROUNDS):
        for fmt in ("csv", "parquet"):
            f = tmp / f"full.{fmt}"
            out = subprocess.run([COSIM, "run", CASE1, "--stop", "500", "--all-outputs", "--output", f], cwd=ROOT,
                                 check=True, capture_output=True, text=True).stdout
            times[fmt].append(stepping(out))
            sizes[fmt] = f.stat().st_size
            f.unlink()

    m = {k: statistics.median(v) for k, v in times.items()}
    rows = [
        ("256 runs of case 1 to 10 s: `cosim sweep --jobs 2`", f"{m['cosim']:.2f} s", "1.00"),
        *[(what, f"{m['dask_' + k]:.2f} s (its sweep {m['own_' + k]:.2f} s)",
           f"{m['dask_' + k] / m['cosim']:.2f} ({m['own_' + k] / m['cosim']:.2f})")
          for k, what in (("send", "… `hauv-sweep` on a 2-worker Dask cluster, CSVs sent to the client"),
                          ("shared", "… `hauv-sweep` on the same cluster, `--shared-dir`"),
                          ("local", "… `hauv-sweep` with its own LocalCluster (start-up included)"))],
        ("case 1, 50 s: the CLI's stepping time", f"{m['cli']:.3f} s", "1.00"),
        ("… `hauv_cosim.System.run` (the same clock)", f"{m['py']:.3f} s", f"{m['py'] / m['cli']:.2f}"),
        ("… a plain fmpy loop on the same FMUs", f"{m['fmpy']:.3f} s",
         f"{m['fmpy'] / m['cli']:.1f} ({m['fmpy'] / m['py']:.1f}x the Python API)"),
        ("500 s of case 1, every output: CSV", f"{m['csv']:.3f} s, {sizes['csv'] / 1e6:.0f} MB", "1.00"),
        ("… Parquet", f"{m['parquet']:.3f} s, {sizes['parquet'] / 1e6:.0f} MB",
         f"{m['parquet'] / m['csv']:.2f} in time, {sizes['csv'] / sizes['parquet']:.2f}x smaller"),
    ]
    table = [
        f"Median of {ROUNDS} interleaved rounds; whole processes for the sweeps (in brackets: the time hauv-sweep "
        f"reports for its sweep, without the interpreter's start and imports), the master's own clock for runs.",
        "",
        "| what | time | ratio |",
        "|---|---|---|",
        *[f"| {a} | {b} | {c} |" for a, b, c in rows],
        "",
        stamp("examples/bench_cosim_py.py"),
    ]
    text = "\n".join(table)
    print(text)
    place("cosim-py-bench", text)


if __name__ == "__main__":
    main()
