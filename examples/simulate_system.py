"""The main job's simulation: case 1 (spiral climb through the surface) with the proposed controller,
plant and controller FMUs coupled in fmpy. Writes out/case1_proposed_fmpy.csv and prints a summary."""
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from hauv_fmpy import ROOT, rms_after, run, write_csv  # noqa: E402

out = ROOT / "out"
res, wall = run(out / "HauvPlant.fmu", out / "HauvController.fmu", case=1, algorithm=1)
csv = out / "case1_proposed_fmpy.csv"
write_csv(csv, res)
t = res["time"]
under = res["thrust"][(t >= 2) & (t <= 15)].mean()
air = res["thrust"][(t >= 25) & (t <= 45)].mean()
print(f"case 1, proposed controller, {len(t)} points to t = {t[-1]:g} s in {wall:.1f} s of wall time")
print("RMS position error after 5 s (x, y, z): " + ", ".join(f"{e:.4f} m" for e in rms_after(res)))
print(f"mean thrust underwater (2-15 s) {under:.2f} N, in air (25-45 s) {air:.2f} N; "
      f"final altitude {res['z'][-1]:.3f} m")
print(f"wrote {csv}")
