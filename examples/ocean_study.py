"""The three controllers in four seas, with the environment as its own component.

Runs `examples/systems/case{1,2}_ocean.toml` through the Rust master for each controller (algorithm
1, 2, 3) in calm water (ocean wave_model 0), the paper's regular sea (wave_model 1, the defaults) and
two irregular JONSWAP seas (wave_model 2: Hs 0.5 m, Tp 4 s and Hs 1.25 m, Tp 6 s, gamma 3.3, seed
1), the spec's wind and current in all four. Prints a Markdown table of the RMS and the largest
position error after 5 s and places it in docs/ocean.md between its `ocean:begin` and
`ocean:end` markers; records the ocean FMU's wave elevation at
a fixed point (30 min at 0.1 s, through fmpy) and plots its Welch spectrum against the JONSWAP
target in docs/figures/ocean_spectrum.png.

Usage: .venv/bin/python examples/ocean_study.py   (after build-fmu has packaged the three FMUs and
`cargo build --release -p cosim` has built the master; scripts/reproduce.sh does both)
"""
import csv
import os
import pathlib
import subprocess
import sys
import tempfile
import tomllib

import numpy as np

from doc_block import place, stamp

ROOT = pathlib.Path(__file__).resolve().parent.parent
# Cargo's target directory (CARGO_TARGET_DIR, relative to the root, or target/).
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
COSIM = TARGET / "release" / "cosim"
SYSTEMS = ROOT / "examples" / "systems"



def sea(name):
    """The assignments of a named parameter set of case1_ocean.toml, {"ocean.hs": 0.5, ...}; both
    cases run it as these assignments (case2_ocean.toml declares no sets of its own)."""
    with open(SYSTEMS / "case1_ocean.toml", "rb") as f:
        sets = tomllib.load(f)["parameter_sets"]
    return {f"{inst}.{var}": value for inst, values in sets[name].items() for var, value in values.items()}


SEAS = [
    ("calm water", sea("calm")),
    ("the paper's regular sea", {}),
    ("JONSWAP Hs 0.5 m, Tp 4 s", sea("jonswap-hs05-tp4")),
    ("JONSWAP Hs 1.25 m, Tp 6 s", sea("jonswap-hs125-tp6")),
]
ALGORITHMS = [(1, "proposed"), (2, "DO removed"), (3, "PID-PD baseline")]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {h: data[:, i] for i, h in enumerate(rows[0])}


def run(case, algorithm, sets, out):
    args = [str(COSIM), "run", str(SYSTEMS / f"case{case}_ocean.toml"), "--output", str(out),
            "--set", f"controller.algorithm={algorithm}"]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    r = subprocess.run(args, capture_output=True, text=True, cwd=ROOT)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed:\n{r.stdout}\n{r.stderr}")
    return read_csv(out)


def errors(m, t0=5.0):
    sel = m["time"] > t0
    e = np.array([m[f"controller.e_{a}"][sel] for a in "xyz"])
    rms = np.sqrt(np.mean(e ** 2, axis=1)) * 1e3
    return rms, float(np.max(np.linalg.norm(e, axis=0))) * 1e3


def table():
    lines = ["| case | sea | proposed: RMS (x, y, z) / max [mm] | DO removed: RMS / max [mm] | "
             "PID-PD baseline: RMS / max [mm] |", "|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as d:
        for case in (1, 2):
            for sea, sets in SEAS:
                cells = []
                for code, _ in ALGORITHMS:
                    rms, peak = errors(run(case, code, sets, pathlib.Path(d) / "run.csv"))
                    cells.append(f"{rms[0]:.1f}, {rms[1]:.1f}, {rms[2]:.1f} / {peak:.1f}")
                lines.append(f"| {case} | {sea} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def spectrum_figure(path, hs=1.0, tp=6.0, gamma=3.3):
    sys.path.insert(0, str(ROOT / "tests"))
    from test_ocean import Ocean, jonswap_hz, welch  # the same estimator and target as the tests
    o = Ocean(ROOT / "out" / "HauvOcean.fmu", wave_model=2, hs=hs, tp=tp, gamma=gamma, wave_seed=1)
    try:
        o.pose(x=4.0, y=-2.0, z=-1.0)
        zeta = o.record(["wave_elevation"], 1800.0, 0.1)[:, 0]
    finally:
        o.close()
    f, p = welch(zeta, 10.0, 1024)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    ff = np.linspace(0.01, 0.8, 800)
    ax.plot(ff, jonswap_hz(ff, hs, tp, gamma), "k-", label=f"JONSWAP target (Hs {hs} m, Tp {tp} s, γ {gamma})")
    ax.plot(f, p, "C0-", lw=1, label="Welch estimate of the ocean FMU's wave_elevation (30 min, 0.1 s)")
    ax.set_xlim(0, 0.8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("S(f) [m²/Hz]")
    ax.set_title(f"Irregular sea of HauvOcean: 4·std = {4 * np.std(zeta):.3f} m, peak {f[np.argmax(p)]:.3f} Hz")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return 4 * np.std(zeta), f[np.argmax(p)]


def main():
    if not COSIM.exists():
        sys.exit(f"{COSIM} is missing: run `cargo build --release -p cosim` (scripts/reproduce.sh does)")
    t = table()
    print(t)
    h, fp = spectrum_figure(ROOT / "docs" / "figures" / "ocean_spectrum.png")
    print(f"spectrum figure: 4 std = {h:.4f} m, Welch peak {fp:.4f} Hz")
    place("ocean", t + "\n\n" + stamp("examples/ocean_study.py"))


if __name__ == "__main__":
    main()
