"""Case 1 (50 s at 2 ms) as whole processes, side by side: the Rust master, a plain fmpy loop,
libcosim (libcosimpy) and Ecos (ecospy) on the same packaged FMUs, the three engines from the same
SSP (out/HauvSystem.ssp); and what opening the two FMUs costs the master. Writes the `hosts` block
of docs/performance.md.

Each figure is the best of several interleaved rounds of a fresh process (start-up, imports,
opening the FMUs, the run, exit): this virtual machine's speed drifts between seconds. None of
them records anything (the master records only with --output). Each does the same 25,000 fixed steps of both FMUs, coupled as the engine does it: the
master with the SSP's coupling, libcosim and Ecos Jacobi, fmpy's loop Gauss-Seidel.

    .venv/bin/python examples/bench_hosts.py [--rounds N] [--print-only]
"""
import argparse
import os
import pathlib
import re
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from doc_block import place, stamp  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
COSIM = TARGET / "release" / "cosim"
OPEN_TIMING = TARGET / "release" / "examples" / "open_timing"
OUT = ROOT / "out"
SSP = OUT / "HauvSystem.ssp"
PYTHON = sys.executable
STOP, STEP = 50.0, 0.002

FMPY = f"""
import sys
sys.path.insert(0, {str(ROOT / 'examples')!r})
import hauv_fmpy
hauv_fmpy.run({str(OUT / 'HauvPlant.fmu')!r}, {str(OUT / 'HauvController.fmu')!r}, case=1,
              record={{"plant": ["z"], "controller": ["thrust"]}})
"""

LIBCOSIM = f"""
import shutil, tempfile
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.ERROR)
with tempfile.TemporaryDirectory() as d:
    shutil.unpack_archive({str(SSP)!r}, d, "zip")
    ex = CosimExecution.from_ssp_file(d, step_size=int(round({STEP} * 1e9)))
    assert ex.simulate_until(target_time=int(round({STOP} * 1e9)))
"""

ECOS = f"""
from ecospy import EcosSimulation
sim = EcosSimulation(ssp_path={str(SSP)!r}, step_size={STEP})
sim.init(parameter_set="plant")
sim.step({int(round(STOP / STEP))})
sim.terminate()
"""

HOSTS = {
    "the Rust master (`cosim run out/HauvSystem.ssp`)":
        [str(COSIM), "run", str(SSP)],
    "a plain fmpy loop (examples/hauv_fmpy.py)": [PYTHON, "-c", FMPY],
    "libcosim (libcosimpy 0.0.6, from the SSP)": [PYTHON, "-c", LIBCOSIM],
    "Ecos (ecospy 0.7.2, from the SSP)": [PYTHON, "-c", ECOS],
}
# What the master is to be at least, in times faster as a whole process.
TARGETS = {"a plain fmpy loop": 10.0, "libcosim": 8.0, "Ecos": 3.0}


def wall(cmd):
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def opening(rounds):
    """The best over fresh processes of opening both FMUs (unpack cache warm), and of the first
    fmi2Instantiate of each, in ms."""
    best_open, best_inst = float("inf"), float("inf")
    for _ in range(rounds):
        out = subprocess.run([str(OPEN_TIMING), str(OUT / "HauvPlant.fmu"), str(OUT / "HauvController.fmu")],
                             cwd=ROOT, check=True, capture_output=True, text=True).stdout
        opens = [float(x) for x in re.findall(r"open ([0-9.]+) ms", out)]
        insts = [float(x) for x in re.findall(r"first instantiate ([0-9.]+) ms", out)]
        best_open, best_inst = min(best_open, sum(opens)), min(best_inst, sum(insts))
    return best_open, best_inst


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--print-only", action="store_true")
    args = ap.parse_args()
    for f in (COSIM, OPEN_TIMING, SSP):
        if not f.exists():
            raise SystemExit(f"bench_hosts: {f} is missing (scripts/bench.sh builds and packages it)")
    for cmd in HOSTS.values():  # one untimed round: the unpack caches and the page cache warm
        wall(cmd)
    best = {k: float("inf") for k in HOSTS}
    for _ in range(args.rounds):
        for name, cmd in HOSTS.items():
            best[name] = min(best[name], wall(cmd))
    master = best[next(iter(HOSTS))]
    lines = ["| case 1, 50 s, whole process | wall (best of %d) | the master is | target |" % args.rounds,
             "|---|---|---|---|"]
    for name, t in best.items():
        ratio = t / master
        target = next((v for k, v in TARGETS.items() if name.startswith(k)), None)
        verdict = "" if target is None else f"≥ {target:g}x: " + ("met" if ratio >= target else "**not met**")
        lines.append(f"| {name} | {t * 1e3:.0f} ms | {'' if t == master else f'{ratio:.1f}x faster'} | {verdict} |")
    o, i = opening(args.rounds)
    text = "\n".join(lines) + (
        f"\n\nOpening both FMUs in the master (`cargo run --release -p cosim --example open_timing`, unpack "
        f"cache warm, best of {args.rounds} processes): {o:.2f} ms (target < 5 ms: "
        f"{'met' if o < 5 else '**not met**'}); their first fmi2Instantiate in the process "
        f"{i:.2f} ms.\n\n{stamp('examples/bench_hosts.py')}")
    print(text)
    if not args.print_only:
        place("hosts", text)


if __name__ == "__main__":
    main()
