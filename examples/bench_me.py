"""The plant as a Model Exchange FMU under fmpy's CVODE against the Co-Simulation plant, over case 1's
50 s: wall time, right-hand-side evaluations and the tracking errors; writes the `me` block of
docs/performance.md.

Two runs of the ME plant: closed with the CS controller (`hauv_me.closed_loop`, CVODE between
the controller's 2 ms samples, as the CS plant integrates between them), and in open loop through
fmpy's own `simulate_fmu(..., fmi_type="ModelExchange")` replaying the thrust and torques the CS
closed loop recorded (an input table with a jump at every sample). The CS plant's cost is counted
from its own settings: RK4 in whole sub-steps of at most `max_step` (default 1 ms), four
derivative evaluations each.

    .venv/bin/python examples/bench_me.py [--print-only]
"""
import argparse
import datetime
import math
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import hauv_fmpy  # noqa: E402
import hauv_me  # noqa: E402
from criterion_table import estimates, fmt  # noqa: E402
from doc_block import place, stamp  # noqa: E402

STEP = 0.002


def rms(e):
    return np.sqrt(np.mean(np.asarray(e) ** 2, axis=0))


def cs_loop():
    """The CS closed loop through fmpy (best of three wall times), its errors and its RK4 count."""
    walls = []
    for _ in range(3):
        res, wall = hauv_fmpy.run(case=1)
        walls.append(wall)
    plant = hauv_fmpy.Unit(hauv_fmpy.OUT / "HauvPlant.fmu", "probe")
    max_step = float(next(v.start for v in plant.md.modelVariables if v.name == "max_step"))
    n = len(res["time"]) - 1
    substeps = n * math.ceil(STEP / max_step - 1e-9)
    errors = np.column_stack([res["e_x"], res["e_y"], res["e_z"]])
    return res, errors, min(walls), substeps


def replay(res, rtol):
    """fmpy's simulate_fmu with CVODE on the ME plant, driven by the recorded commands: wall time,
    the number of fmi2GetDerivatives calls (a second run with fmpy's call logger), and the largest
    distance from the CS plant's position."""
    from fmpy import simulate_fmu
    # The thrust and torques held over each sample (row k + 1 of the run holds the command
    # computed at t_k), the external environment inputs zero.
    names = ["time"] + hauv_fmpy.COMMANDS + hauv_fmpy.ENVIRONMENT
    zeros = (0.0,) * len(hauv_fmpy.ENVIRONMENT)
    cmd = lambda k: [res[c][k] for c in hauv_fmpy.COMMANDS]  # noqa: E731
    rows = [(0.0, *cmd(1), *zeros)]
    n = len(res["time"]) - 1
    for k in range(1, n):
        rows.append((k * STEP, *cmd(k), *zeros))
        rows.append((k * STEP, *cmd(k + 1), *zeros))
    rows.append((n * STEP, *cmd(n), *zeros))
    table = np.array(rows, dtype=[(c, np.float64) for c in names])
    start = hauv_fmpy.CASES[1][1]
    kwargs = dict(fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                  stop_time=n * STEP, output_interval=STEP, start_values=start, input=table,
                  output=["x", "y", "z"])
    path = str(hauv_fmpy.OUT / "HauvPlant.fmu")
    t0 = time.perf_counter()
    me = simulate_fmu(path, **kwargs)
    wall = time.perf_counter() - t0
    calls = [0]

    def count(message):
        if message.startswith("fmi2GetDerivatives"):
            calls[0] += 1

    simulate_fmu(path, fmi_call_logger=count, **kwargs)
    idx = np.searchsorted(me["time"], res["time"] + 1e-12, side="right") - 1
    dist = np.sqrt(sum((me[c][idx] - res[c]) ** 2 for c in ("x", "y", "z")))
    first = float(res["time"][np.argmax(dist > 1e-4)]) if np.any(dist > 1e-4) else None
    return wall, calls[0], float(np.max(dist)), first


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--print-only", action="store_true", help="print the block, write nothing")
    args = ap.parse_args()
    res, cs_errors, cs_wall, substeps = cs_loop()
    rms_cs = rms(cs_errors)
    rows = [("CS plant, fmpy loop (RK4, 1 ms sub-steps)", cs_wall, 4 * substeps, rms_cs,
             f"{substeps:,} RK4 sub-steps")]
    for rtol in (1e-6, 1e-8):
        e, stats = hauv_me.closed_loop(case=1, solver="CVode", rtol=rtol)
        rows.append((f"ME plant, CVODE rtol {rtol:g}, re-initialised at every 2 ms sample",
                     stats["wall"], stats["rhs_calls"], rms(e),
                     f"{stats['time_events']} time events"))
    wall, calls, dist, first = replay(res, 1e-8)
    lines = ["| closed loop, case 1, 50 s | wall | fmi2GetDerivatives (RHS) | RMS e_x, e_y, e_z (mm) "
             "| |", "|---|---|---|---|---|"]
    for name, w, n, r, note in rows:
        rel = np.max(np.abs(r - rms_cs) / rms_cs)
        mm = ", ".join(f"{1e3 * v:.3f}" for v in r)
        lines.append(f"| {name} | {w:.2f} s | {n:,} ({n / (4 * substeps):.2f}x the CS plant's) "
                     f"| {mm} (largest relative difference {rel:.1e}) | {note} |")
    drift = (f"it leaves the CS trajectory by more than 0.1 mm at t = {first:.2f} s and by {dist:.2g} m "
             "at most" if first is not None else f"it stays within {dist:.1e} m of the CS trajectory")
    text = "\n".join(lines) + (
        f"\n\nOpen loop, fmpy's `simulate_fmu(..., fmi_type=\"ModelExchange\", solver=\"CVode\", "
        f"relative_tolerance=1e-8)` replaying the commands the CS closed loop recorded (a jump at "
        f"every sample, so 25,000 input events): {wall:.1f} s, {calls:,} fmi2GetDerivatives calls; "
        f"the open loop is unstable at the surface, so {drift}.\n\n{stamp('examples/bench_me.py')}")
    me6 = rows[1]
    jac = [m for i, m, _, _ in estimates(0.0) if i.startswith("ME Jacobian")]
    summary = (f"The 13 x 29 Jacobian through the C ABI takes {fmt(jac[0])} (criterion). " if jac
               else "") + (f"Case 1 (50 s) closed with the CS controller under fmpy's CVODE (rtol 1e-6): "
               f"{me6[1]:.1f} s and {me6[2]:,} right-hand sides, against {cs_wall:.1f} s and "
               f"{4 * substeps:,} for the CS plant's RK4, the RMS errors within "
               f"{np.max(np.abs(me6[3] - rms_cs) / rms_cs):.0e} (relative) of the CS plant's "
               f"(`examples/bench_me.py`, {datetime.date.today().isoformat()}).")
    if args.print_only:
        print(text + "\n\n" + summary)
    else:
        place("me", text)
        place("me-readme", summary)
        print(text + "\n\n" + summary)


if __name__ == "__main__":
    main()
