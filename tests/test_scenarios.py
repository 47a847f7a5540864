"""The controller as a component, through the packaged FMUs: it holds points, steps, dives, climbs and follows
a guided path with the external reference, in fmpy and in the Rust master.

The scenarios come from the control crate (`scenarios --list`), so the FMI-free tests
(`control/tests/scenarios.rs`) and these run the same ones; fmpy's runs are compared with the
crate's bit for bit, and their own measures are checked here independently.
"""
import json
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, example

sys.path.insert(0, str(ROOT / "examples"))
from hauv_fmpy import run  # noqa: E402

EXAMPLE = [str(example("scenarios"))]


def _scenarios():
    r = subprocess.run(EXAMPLE + ["--list"], cwd=ROOT, capture_output=True, text=True, timeout=600,
                       check=True)
    return {s["name"]: s for s in map(json.loads, r.stdout.strip().splitlines())}


SCENARIOS = _scenarios()


def reference(spec):
    """The scenario's external reference as controller inputs at time t (as `Path::at` in Rust)."""
    r = spec["reference"]
    zero = {"vx_ref": 0.0, "vy_ref": 0.0, "vz_ref": 0.0, "ax_ref": 0.0, "ay_ref": 0.0, "az_ref": 0.0}

    def point(p):
        return {"x_ref": p[0], "y_ref": p[1], "z_ref": p[2], "yaw_ref": 0.0, **zero}

    if r["kind"] == "hold":
        return lambda t: point(r["p"])
    if r["kind"] == "step":
        return lambda t: point(r["from"] if t < r["at"] else r["to"])
    if r["kind"] == "circle":
        c0, rad, w = r["centre"], r["radius"], 2.0 * math.pi / r["period"]

        def circle(t):
            s, c = math.sin(w * t), math.cos(w * t)
            out = point([c0[0] + rad * c, c0[1] + rad * s, c0[2]])
            if r["feed_forward"]:
                out.update(vx_ref=-rad * w * s, vy_ref=rad * w * c,
                           ax_ref=-rad * w * w * c, ay_ref=-rad * w * w * s)
            return out
        return circle
    if r["kind"] == "spiral":
        w = math.pi / 20.0

        def spiral(t):
            s, c = math.sin(w * t), math.cos(w * t)
            return {"x_ref": 2.0 * c, "y_ref": 2.0 * s, "z_ref": -5.0 + 0.25 * t, "yaw_ref": 0.0,
                    "vx_ref": -2.0 * w * s, "vy_ref": 2.0 * w * c, "vz_ref": 0.25,
                    "ax_ref": -2.0 * w * w * c, "ay_ref": -2.0 * w * w * s, "az_ref": 0.0}
        return spiral
    raise ValueError(r["kind"])


RECORD = {"plant": ["x", "y", "z", "q0", "q1", "q2", "q3"],
          "controller": ["thrust", "torque_x", "torque_y", "torque_z"]}


def run_scenario(plant_fmu, controller_fmu, spec, algorithm=1):
    res, _ = run(plant_fmu, controller_fmu, algorithm=algorithm, stop=spec["stop"], record=RECORD,
                 plant_start=dict(zip(["x0", "y0", "z0"], spec["p0"])),
                 controller_start={"trajectory": 0}, reference=reference(spec))
    return res


def measures(spec, res):
    """RMS and max of |p - p_ref| from `settle` on, the largest tilt, and the saturated time."""
    ref = reference(spec)
    t = res["time"]
    p_ref = np.array([[ref(x)[k] for k in ("x_ref", "y_ref", "z_ref")] for x in t])
    err = np.linalg.norm(np.column_stack([res["x"], res["y"], res["z"]]) - p_ref, axis=1)
    m = t >= spec["settle"]
    q = np.column_stack([res[f"q{i}"] for i in range(4)])
    cos_tilt = 1.0 - 2.0 * (q[:, 1] ** 2 + q[:, 2] ** 2) / np.sum(q ** 2, axis=1)
    tilt = np.degrees(np.arccos(np.clip(cos_tilt, -1.0, 1.0)))
    # A command at a limit (the defaults: |torque_x|, |torque_y| = 3 N.m, |torque_z| = 0.3 N.m, thrust
    # 54 N). Row k holds the command computed at t_(k-1).
    sat = ((np.abs(res["torque_x"]) >= 3.0) | (np.abs(res["torque_y"]) >= 3.0)
           | (np.abs(res["torque_z"]) >= 0.3) | (res["thrust"] >= 54.0))[1:]
    sat_time = float(np.sum(sat[t[:-1] >= 1.0])) * (t[1] - t[0])
    return float(np.sqrt(np.mean(err[m] ** 2))), float(np.max(err[m])), float(np.max(tilt)), sat_time


def rust_run(name, directory):
    """The FMI-free run of `name`, written by the example as NAME.csv into `directory` (each test its
    own: pytest runs on several workers)."""
    r = subprocess.run(EXAMPLE + ["--csv", name], cwd=directory, capture_output=True, text=True,
                       timeout=600, check=True)
    data = np.genfromtxt(pathlib.Path(directory) / f"{name}.csv", delimiter=",", names=True)
    return data, r


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_scenario_through_the_fmus_is_the_crates_run_and_never_tumbles(plant_fmu, controller_fmu, name, tmp_path):
    spec = SCENARIOS[name]
    res = run_scenario(plant_fmu, controller_fmu, spec)
    rms, worst, tilt, sat = measures(spec, res)
    print(f"{name}: rms {rms:.4f} m, max {worst:.4f} m (from {spec['settle']} s), tilt {tilt:.1f} deg, "
          f"saturated {sat:.3f} s after 1 s")
    # The FMUs are the crates: the same positions, bit for bit, as the FMI-free loop.
    ref, _ = rust_run(name, tmp_path)
    n = len(res["time"])
    assert len(ref) == n
    for k in "xyz":
        assert np.array_equal(res[k], ref[k]), f"{name}: {k} differs by {np.max(np.abs(res[k] - ref[k]))}"
    assert tilt < 75.0
    assert sat <= 1.5


def test_underwater_hold_and_ranking_through_fmpy(plant_fmu, controller_fmu):
    """Hold (1, -1, -3) from (0.5, -0.5, -3.5), every environment term on, 60 s; all three laws."""
    spec = SCENARIOS["hold_underwater"]
    out = {}
    for alg in (1, 2, 3):
        out[alg] = measures(spec, run_scenario(plant_fmu, controller_fmu, spec, alg))
        print(f"algorithm {alg}: rms {out[alg][0]:.4f} m, max {out[alg][1]:.4f} m, tilt {out[alg][2]:.1f} deg")
        assert out[alg][2] < 75.0, "tumbled"
    # The target: RMS of |e| over 10-60 s at most 1 cm, its max after 10 s at most 3 cm.
    assert out[1][0] <= 0.010 and out[1][1] <= 0.030
    assert out[1][0] < out[2][0] < out[3][0]


def test_feed_forward_makes_a_guided_circle_far_more_accurate(plant_fmu, controller_fmu):
    ff = measures(SCENARIOS["circle_feed_forward"],
                  run_scenario(plant_fmu, controller_fmu, SCENARIOS["circle_feed_forward"]))
    no = measures(SCENARIOS["circle_no_feed_forward"],
                  run_scenario(plant_fmu, controller_fmu, SCENARIOS["circle_no_feed_forward"]))
    print(f"circle: rms {ff[0]:.4f} m with feed-forward, {no[0]:.4f} m without")
    assert ff[0] < 0.2 * no[0]


def test_underwater_hold_through_the_rust_master(plant_fmu, controller_fmu, tmp_path):
    """The same hold through `cosim run` and a system file: the same run as fmpy's, bit for bit."""
    from test_cosim import cosim, read_csv

    spec = SCENARIOS["hold_underwater"]
    out = tmp_path / "hold.csv"
    cosim("run", ROOT / "examples/systems/hold_underwater.toml", "--output", out)
    m = read_csv(out)
    res = run_scenario(plant_fmu, controller_fmu, spec)
    for k in "xyz":
        assert np.array_equal(m[f"plant.{k}"], res[k]), k
    master = {"time": m["time"], **{k: m[f"plant.{k}"] for k in ["x", "y", "z", "q0", "q1", "q2", "q3"]},
              **{k: m[f"controller.{k}"] for k in ["thrust", "torque_x", "torque_y", "torque_z"]}}
    rms, worst, tilt, sat = measures(spec, master)
    print(f"master: rms {rms:.4f} m, max {worst:.4f} m, tilt {tilt:.1f} deg, saturated {sat:.3f} s")
    assert rms <= 0.010 and worst <= 0.030 and tilt < 75.0 and sat <= 1.5
