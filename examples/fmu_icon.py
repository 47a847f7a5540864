"""The icon every FMU carries as model.png (FMI 2.0's optional icon at the archive's root, which
modelling tools show on the block): the vehicle crossing the sea surface, drawn to scale from the
plant's hull geometry (the `height` and `radius` parameters of the packaged HauvPlant.fmu), with the
coaxial rotors on top and a wave of the paper's sea behind it.

    .venv/bin/python examples/fmu_icon.py [--fmu out/HauvPlant.fmu] [-o build-fmu/assets/model.png]

build-fmu embeds the PNG written here (build-fmu/assets/model.png) into every FMU it packages.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Ellipse, FancyBboxPatch  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
PIXELS = 128


def hull_geometry(fmu):
    """(height, radius) of the hull, in metres: the start values of the plant's parameters."""
    from fmpy import read_model_description
    starts = {v.name: float(v.start) for v in read_model_description(str(fmu)).modelVariables
              if v.name in ("height", "radius")}
    return starts["height"], starts["radius"]


def draw(height, radius, path):
    fig = plt.figure(figsize=(1, 1), dpi=PIXELS)
    ax = fig.add_axes([0, 0, 1, 1])
    span = 1.35 * height  # the picture's width and height, in metres
    ax.set_xlim(-span / 2, span / 2)
    ax.set_ylim(-span / 2, span / 2)
    ax.axis("off")
    fig.patch.set_alpha(0)
    x = np.linspace(-span / 2, span / 2, 200)
    surface = 0.04 * height * np.sin(2 * np.pi * x / (0.8 * span))
    ax.fill_between(x, surface, -span / 2, color="#2f74b5", zorder=1)
    # The hull: an upright cylinder, its centre of gravity on the surface (half wet).
    ax.add_patch(FancyBboxPatch((-radius, -height / 2), 2 * radius, height,
                                boxstyle=f"round,pad=0,rounding_size={radius * 0.9}",
                                facecolor="#d9d9d9", edgecolor="#222222", linewidth=1.2, zorder=2))
    # Two coaxial rotors above the hull's top.
    for k in range(2):
        ax.add_patch(Ellipse((0, height / 2 + (0.03 + 0.05 * k) * height), 6 * radius,
                             0.025 * height, facecolor="#444444", zorder=3))
    ax.plot([0, 0], [height / 2, height / 2 + 0.09 * height], color="#222222", lw=1.2, zorder=2)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=PIXELS, transparent=True, metadata={"Software": None})
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", type=pathlib.Path, default=ROOT / "out" / "HauvPlant.fmu")
    ap.add_argument("-o", "--output", type=pathlib.Path, default=ROOT / "build-fmu" / "assets" / "model.png")
    args = ap.parse_args()
    height, radius = hull_geometry(args.fmu)
    draw(height, radius, args.output)
    print(f"wrote {args.output} (hull {height} m by {2 * radius} m, {PIXELS} x {PIXELS} px)")


if __name__ == "__main__":
    main()
