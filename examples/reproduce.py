"""Regenerate the paper's comparison: run both cases with the packaged FMUs through the Rust master,
write the CSVs, the comparison table (the `results` block of docs/results.md) and the figures of
the paper (docs/figures/*.png).

Run with scripts/reproduce.sh (which builds the FMUs and the master first).
"""
import os
import pathlib
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from hauv_analysis import ALGORITHMS, load_csv, metrics, table  # noqa: E402
from doc_block import place, stamp  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
# Cargo's target directory (CARGO_TARGET_DIR, relative to the root, or target/).
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
RESULTS = ROOT / "out" / "results"
DOCS = ROOT / "docs"
FIGS = DOCS / "figures"
COSIM = TARGET / "release" / "cosim"
RUNS = [(1, 1), (1, 2), (1, 3), (2, 1), (2, 2)]
COMPARATOR = {1: 3, 2: 2}  # the paper compares case 1 with the baseline [16], case 2 with DO removed
STYLE = {1: dict(color="tab:blue", lw=1.2), 2: dict(color="tab:orange", lw=1.0, ls="--"),
         3: dict(color="tab:red", lw=1.0, ls="--")}


def run_all():
    RESULTS.mkdir(parents=True, exist_ok=True)
    runs = {}
    for case, alg in RUNS:
        out = RESULTS / f"case{case}_{ALGORITHMS[alg].split()[0].lower()}.csv"
        subprocess.run([str(COSIM), "run", str(ROOT / "examples" / "systems" / f"case{case}.toml"),
                        "--set", f"controller.algorithm={alg}", "--all-outputs", "--output", str(out)],
                       check=True, cwd=ROOT)
        runs[(case, alg)] = load_csv(out)
    return runs


def mark_surface(ax, t_surf):
    if np.isfinite(t_surf):
        ax.axvline(t_surf, color="0.5", lw=0.8, ls=":")


def figures(runs, results):
    FIGS.mkdir(parents=True, exist_ok=True)
    written = []
    for case in (1, 2):
        p, c = runs[(case, 1)], runs[(case, COMPARATOR[case])]
        alg_c = COMPARATOR[case]
        ts = results[(case, 1)]["surface_time"]
        t = p["time"]
        name = lambda s: FIGS / f"case{case}_{s}.png"  # noqa: E731
        lab = {1: "proposed", alg_c: ALGORITHMS[alg_c]}

        fig, axs = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        for i, a in enumerate("xyz"):
            axs[i].plot(t, p[f"{a}_des"], "k", lw=0.8, label="desired")
            axs[i].plot(t, p[a], label=lab[1], **STYLE[1])
            axs[i].plot(t, c[a], label=lab[alg_c], **STYLE[alg_c])
            axs[i].set_ylabel(f"{a} [m]")
            mark_surface(axs[i], ts)
        axs[0].legend(loc="best", fontsize=8)
        axs[0].set_title(f"Case {case}: position (dotted line: surface crossing)")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("position"), dpi=110); plt.close(fig); written.append(name("position"))

        fig = plt.figure(figsize=(7, 6))
        ax = fig.add_subplot(projection="3d")
        ax.plot(p["x_des"], p["y_des"], p["z_des"], "k", lw=0.8, label="desired")
        ax.plot(p["x"], p["y"], p["z"], label=lab[1], **STYLE[1])
        ax.plot(c["x"], c["y"], c["z"], label=lab[alg_c], **STYLE[alg_c])
        xx, yy = np.meshgrid(np.linspace(min(p["x"]) - 0.5, max(p["x"]) + 0.5, 2),
                             np.linspace(min(p["y"]) - 0.5, max(p["y"]) + 0.5, 2))
        ax.plot_surface(xx, yy, 0 * xx, alpha=0.15, color="tab:cyan")
        ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
        ax.set_title(f"Case {case}: 3-D trajectory through the surface (z = 0)")
        ax.legend(fontsize=8)
        fig.tight_layout(); fig.savefig(name("trajectory3d"), dpi=110); plt.close(fig); written.append(name("trajectory3d"))

        # Observer estimate against the true lumped disturbance (shifted to common times).
        fig, axs = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        for i, a in enumerate("xyz"):
            d_true = p[f"a{a}"][:-1] - p[f"a_nom_{a}"][1:]
            axs[i].plot(t[:-1], d_true, color="0.6", lw=0.8, label="true (plant - nominal model)")
            axs[i].plot(t[:-1], p[f"d_hat_p_{a}"][1:], label="DO estimate", **STYLE[1])
            axs[i].set_ylabel(f"d_{a} [m/s²]")
            mark_surface(axs[i], ts)
        axs[0].legend(fontsize=8); axs[0].set_title(f"Case {case}: position disturbance observer")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("observer"), dpi=110); plt.close(fig); written.append(name("observer"))

        nodo = runs[(case, 2)]
        fig, axs = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
        for i, a in enumerate("xyz"):
            axs[i].plot(t, p[f"rho_hat_{a}"], label="with DO", **STYLE[1])
            axs[i].plot(t, nodo[f"rho_hat_{a}"], label="DO removed", **STYLE[2])
            axs[i].set_ylabel(f"ρ̂_{a} [m/s²]")
            mark_surface(axs[i], ts)
        axs[0].legend(fontsize=8); axs[0].set_title(f"Case {case}: adaptive gains")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("adaptive_gains"), dpi=110); plt.close(fig); written.append(name("adaptive_gains"))

        fig, axs = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        for i, a in enumerate(["roll", "pitch", "yaw"]):
            axs[i].plot(t, np.degrees(p[f"{a}_des"]), "k", lw=0.8, label="desired (proposed)")
            axs[i].plot(t, np.degrees(p[a]), label=lab[1], **STYLE[1])
            axs[i].plot(t, np.degrees(c[a]), label=lab[alg_c], **STYLE[alg_c])
            axs[i].set_ylabel(f"{a} [deg]")
            mark_surface(axs[i], ts)
        axs[0].legend(fontsize=8); axs[0].set_title(f"Case {case}: Euler angles")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("euler"), dpi=110); plt.close(fig); written.append(name("euler"))

        fig, axs = plt.subplots(4, 1, figsize=(8, 8), sharex=True)
        for i in range(4):
            axs[i].plot(t, p[f"q{i}_des"], "k", lw=0.8, label="desired")
            axs[i].plot(t, p[f"q{i}"], label=lab[1], **STYLE[1])
            axs[i].set_ylabel(f"q{i} [1]")
            mark_surface(axs[i], ts)
        axs[0].legend(fontsize=8); axs[0].set_title(f"Case {case}: attitude quaternion")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("quaternion"), dpi=110); plt.close(fig); written.append(name("quaternion"))

        fig, axs = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
        for i in range(1, 4):
            axs[i - 1].plot(t, p[f"qe{i}"], label=lab[1], **STYLE[1])
            axs[i - 1].plot(t, c[f"qe{i}"], label=lab[alg_c], **STYLE[alg_c])
            axs[i - 1].set_ylabel(f"q_e{i} [1]")
            mark_surface(axs[i - 1], ts)
        axs[0].legend(fontsize=8); axs[0].set_title(f"Case {case}: quaternion tracking error")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("quaternion_error"), dpi=110); plt.close(fig); written.append(name("quaternion_error"))

        fig, axs = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
        for a in "xyz":
            axs[0].plot(t, p[f"eta_p_{a}"], lw=1, label=f"position loop, {a}")
            axs[1].plot(t, p[f"eta_q_{a}"], lw=1, label=f"attitude loop, {a}")
        for ax in axs:
            ax.set_ylabel("η [1]"); ax.legend(fontsize=8); mark_surface(ax, ts)
        axs[0].set_title(f"Case {case}: learning rates (proposed)")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("learning_rates"), dpi=110); plt.close(fig); written.append(name("learning_rates"))

        fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        for run_, alg in [(p, 1), (c, alg_c)]:
            axs[0].plot(t, 1e3 * np.sqrt(run_["e_x"] ** 2 + run_["e_y"] ** 2 + run_["e_z"] ** 2), label=lab[alg], **STYLE[alg])
            axs[1].plot(t, np.degrees(2 * np.arccos(np.clip(np.abs(run_["qe0"]), 0, 1))), label=lab[alg], **STYLE[alg])
        axs[0].set_ylabel("|e| [mm]"); axs[0].set_yscale("log")
        axs[1].set_ylabel("attitude error [deg]"); axs[1].set_yscale("log")
        for ax in axs:
            ax.legend(fontsize=8); mark_surface(ax, ts)
        axs[0].set_title(f"Case {case}: position and attitude errors")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("errors"), dpi=110); plt.close(fig); written.append(name("errors"))

        fig, axs = plt.subplots(4, 1, figsize=(8, 8), sharex=True)
        for i, (v, u) in enumerate([("thrust", "N"), ("torque_x", "N·m"), ("torque_y", "N·m"), ("torque_z", "N·m")]):
            axs[i].plot(t, p[v], label=lab[1], **STYLE[1])
            axs[i].plot(t, c[v], label=lab[alg_c], **STYLE[alg_c])
            axs[i].set_ylabel(f"{v} [{u}]")
            mark_surface(axs[i], ts)
        axs[0].legend(fontsize=8); axs[0].set_title(f"Case {case}: control inputs")
        axs[-1].set_xlabel("t [s]")
        fig.tight_layout(); fig.savefig(name("controls"), dpi=110); plt.close(fig); written.append(name("controls"))
    return written


def main():
    if not COSIM.exists():
        sys.exit(f"{COSIM} is missing: run `cargo build --release -p cosim` (scripts/reproduce.sh does)")
    runs = run_all()
    results = {k: metrics(r, k[0]) for k, r in runs.items()}
    md = table(results)
    place("results", md + "\n" + stamp("scripts/reproduce.sh") + "\n")
    for path in figures(runs, results):
        print(f"wrote {path.relative_to(ROOT)}")
    print(md)


if __name__ == "__main__":
    main()
