"""The controller as a general component: run the scenarios of the control crate, write
their table (the `scenarios` block of docs/scenarios.md) and figures of a hold and a dive through the
packaged FMUs (docs/figures/scenario_*.png).

Run with scripts/reproduce.sh (which builds the FMUs first), or alone after it:
    .venv/bin/python examples/scenarios.py
"""
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "examples"))
from hauv_analysis import ALGORITHMS  # noqa: E402
from hauv_fmpy import run  # noqa: E402
from doc_block import place, stamp  # noqa: E402
from test_scenarios import SCENARIOS, measures, reference  # noqa: E402

DOCS = ROOT / "docs"
FIGS = DOCS / "figures"
EXAMPLE = ["cargo", "run", "--quiet", "--release", "-p", "control", "--example", "scenarios", "--"]


def table():
    """The crate's scenario table (every scenario, every algorithm) as Markdown."""
    out = subprocess.run(EXAMPLE, cwd=ROOT, capture_output=True, text=True, check=True, timeout=900).stdout
    rows = [ln.split() for ln in out.strip().splitlines()[1:]]
    md = ["| scenario | controller | RMS / max error after settling [mm] | error at the end [mm] "
          "| peak tilt [deg] | clamped torque or thrust after 1 s, all / longest [s] "
          "| force limited after 1 s [s] |",
          "|---|---|---|---|---|---|---|"]
    for name, alg, rms, mx, end, tilt, sat, lim, longest in rows:
        spec = SCENARIOS[name]
        md.append(f"| {name} (from {spec['settle']:g} s) | {ALGORITHMS[int(alg)]} | {1000 * float(rms):.1f} / "
                  f"{1000 * float(mx):.1f} | {1000 * float(end):.1f} | {float(tilt):.1f} | "
                  f"{float(sat):.2f} / {float(longest):.3f} | {float(lim):.1f} |")
    return "\n".join(md) + "\n\n" + stamp("examples/scenarios.py") + "\n"


def figure(plant_fmu, controller_fmu, name, path):
    spec = SCENARIOS[name]
    rec = {"plant": ["x", "y", "z", "q0", "q1", "q2", "q3", "wave_elevation"],
           "controller": ["thrust", "torque_x", "torque_y", "torque_z", "x_des", "y_des", "z_des",
                          "roll_des", "pitch_des"]}
    res, _ = run(plant_fmu, controller_fmu, algorithm=1, stop=spec["stop"], record=rec,
                 plant_start=dict(zip(["x0", "y0", "z0"], spec["p0"])),
                 controller_start={"trajectory": 0}, reference=reference(spec))
    t = res["time"]
    ref = reference(spec)
    p_ref = np.array([[ref(x)[k] for k in ("x_ref", "y_ref", "z_ref")] for x in t])
    q = np.column_stack([res[f"q{i}"] for i in range(4)])
    tilt = np.degrees(np.arccos(np.clip(1 - 2 * (q[:, 1] ** 2 + q[:, 2] ** 2), -1, 1)))
    fig, axs = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for i, k in enumerate("xyz"):
        axs[0].plot(t, res[k], label=f"{k}")
        axs[0].plot(t, p_ref[:, i], "k:", lw=0.8)
    axs[0].plot(t, res["wave_elevation"], color="0.6", lw=0.6, label="wave elevation")
    axs[0].set_ylabel("position [m]")
    axs[0].legend(loc="best", fontsize=8, ncol=4)
    err = np.linalg.norm(np.column_stack([res["x"], res["y"], res["z"]]) - p_ref, axis=1)
    axs[1].semilogy(t, np.maximum(err, 1e-5))
    axs[1].axvline(spec["settle"], color="0.5", lw=0.8, ls=":")
    axs[1].set_ylabel("|p - p_ref| [m]")
    axs[2].plot(t, tilt, label="tilt")
    axs[2].axhline(75, color="r", lw=0.8, ls="--", label="75 deg")
    axs[2].set_ylabel("tilt [deg]")
    axs[2].legend(loc="best", fontsize=8)
    axs[3].plot(t, res["thrust"], label="thrust [N]")
    for k in ("torque_x", "torque_y"):
        axs[3].plot(t, res[k], lw=0.7, label=f"{k} [N.m]")
    axs[3].set_ylabel("command")
    axs[3].set_xlabel("t [s]")
    axs[3].legend(loc="best", fontsize=8, ncol=3)
    rms, worst, tmax, sat = measures(spec, {**res})
    fig.suptitle(f"{name}: proposed controller through the FMUs (fmpy)\nafter {spec['settle']:g} s "
                 f"RMS {1000 * rms:.1f} mm, max {1000 * worst:.1f} mm; peak tilt {tmax:.1f} deg", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    md = table()
    place("scenarios", md)
    FIGS.mkdir(parents=True, exist_ok=True)
    plant, ctrl = ROOT / "out" / "HauvPlant.fmu", ROOT / "out" / "HauvController.fmu"
    for name in ("hold_underwater", "dive"):
        path = FIGS / f"scenario_{name}.png"
        figure(plant, ctrl, name, path)
        print(f"wrote {path.relative_to(ROOT)}")
    print("wrote the table in docs/scenarios.md")


if __name__ == "__main__":
    main()
