"""The packaged HauvController FMU, alone and in the loop with HauvPlant, through fmpy."""
import sys

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import ROOT, logged_instance, refused, rust_closed_loop

sys.path.insert(0, str(ROOT / "examples"))
from hauv_analysis import ALGORITHMS  # noqa: E402
from hauv_fmpy import COMMANDS, MEASURED, run  # noqa: E402


def test_the_algorithm_codes_are_the_fmus(controller_fmu):
    """The Python names of the algorithm codes (examples/hauv_analysis.py) are those the FMU
    declares (its `algorithm` variable lists "code name" for each, from control::Algorithm)."""
    a = {v.name: v for v in read_model_description(str(controller_fmu)).modelVariables}["algorithm"]
    assert (int(a.min), int(a.max)) == (min(ALGORITHMS), max(ALGORITHMS))
    for code, name in ALGORITHMS.items():
        assert f"{code} {name}" in a.description, (code, name, a.description)


def test_interface_contract(controller_fmu, plant_fmu):
    c = {v.name: v for v in read_model_description(str(controller_fmu)).modelVariables}
    p = {v.name: v for v in read_model_description(str(plant_fmu)).modelVariables}
    # Every measured signal is a plant output and a controller input of the same unit.
    for n in MEASURED:
        assert p[n].causality == "output" and c[n].causality == "input", n
        assert p[n].unit == c[n].unit, n
    for n in COMMANDS:
        assert c[n].causality == "output" and p[n].causality == "input" and c[n].unit == p[n].unit
    for n in ["x_ref", "y_ref", "z_ref", "yaw_ref"]:
        assert c[n].causality == "input"
    assert c["algorithm"].type == "Integer" and int(c["algorithm"].start) == 1
    assert c["trajectory"].type == "Integer" and int(c["trajectory"].start) == 1


@pytest.mark.parametrize("case,algorithm", [(1, 1), (2, 2), (1, 3)])
def test_fmpy_closed_loop_equals_the_rust_crates(plant_fmu, controller_fmu, case, algorithm):
    stop = 6.0
    res, _ = run(plant_fmu, controller_fmu, case=case, algorithm=algorithm, stop=stop)
    ref = rust_closed_loop(case, algorithm)
    n = len(res["time"])
    # States at every point. A row of the FMU run holds the command of the interval that ends there
    # (computed one step earlier); the Rust samples hold the command computed at their time.
    worst = max(
        max(np.max(np.abs(res[k] - ref[k][:n])) for k in ["x", "y", "z", "q0", "q1", "q2", "q3"]),
        max(np.max(np.abs(res[k][1:] - ref[k][:n - 1])) for k in ["thrust", "torque_x", "torque_y", "e_z"]),
    )
    print(f"case {case}, algorithm {algorithm}: max |fmpy FMUs - Rust crates| = {worst:.2e} over {n} points")
    assert worst < 1e-9


def _instance(controller_fmu, name):
    return logged_instance(controller_fmu, name)


def test_invalid_parameters_are_refused(controller_fmu):
    fmu, vr, log = _instance(controller_fmu, "unknown_algorithm")
    refused(log, '"algorithm" = 7 is above its maximum 3', fmu.setInteger, [vr["algorithm"]], [7])
    fmu.freeInstance()
    fmu, vr, log = _instance(controller_fmu, "negative_gain")
    refused(log, '"Kd_x" = -0.5 is below its minimum 0', fmu.setReal, [vr["Kd_x"]], [-0.5])
    fmu.freeInstance()
    # Individually in range, jointly refused at initialization: a tilt clamp at 90 degrees is
    # refused by its max; a nominal buoyancy centre outside the hull only at initialization.
    fmu, vr, log = _instance(controller_fmu, "nominal_model")
    fmu.setReal([vr["z_b0"]], [3.0])
    fmu.enterInitializationMode()
    refused(log, "nominal model", fmu.exitInitializationMode)
    fmu.freeInstance()


def _hold(plant_fmu, controller_fmu, ref, start):
    res, _ = run(plant_fmu, controller_fmu, case=1, algorithm=1, stop=20.0,
                 controller_start={"trajectory": 0, "x_ref": ref[0], "y_ref": ref[1], "z_ref": ref[2]},
                 plant_start={"x0": start[0], "y0": start[1], "z0": start[2]})
    assert np.all(res["x_des"] == ref[0]) and np.all(res["y_des"] == ref[1]) and np.all(res["z_des"] == ref[2])
    err = np.sqrt(res["e_x"] ** 2 + res["e_y"] ** 2 + res["e_z"] ** 2)
    print(f"hold {ref} from {start}: error {err[0]:.3f} m at t = 0, {err[-1]:.4f} m at t = 20 s")
    return err


def test_external_reference_mode_holds_a_point_in_air(plant_fmu, controller_fmu):
    # trajectory = 0: hold the external reference (1, -1, 3) from 0.87 m away; run() sets the
    # reference inputs once and never changes them.
    err = _hold(plant_fmu, controller_fmu, (1.0, -1.0, 3.0), (0.5, -0.5, 2.5))
    assert err[0] > 0.5 and err[-1] < 0.01


def test_external_reference_mode_holds_a_point_underwater(plant_fmu, controller_fmu):
    # A hold below the surface: the decomposition of the virtual control (model §10) must keep the
    # tilt small so that the vehicle neither tips over nor climbs out of the water.
    err = _hold(plant_fmu, controller_fmu, (1.0, -1.0, -3.0), (0.5, -0.5, -3.5))
    res, _ = run(plant_fmu, controller_fmu, case=1, algorithm=1, stop=20.0,
                 controller_start={"trajectory": 0, "x_ref": 1.0, "y_ref": -1.0, "z_ref": -3.0},
                 plant_start={"x0": 0.5, "y0": -0.5, "z0": -3.5})
    tilt = np.degrees(np.arccos(np.clip(1 - 2 * (res["q1"] ** 2 + res["q2"] ** 2), -1, 1)))
    assert err[0] > 0.5 and np.max(err[res["time"] >= 10.0]) < 0.03 and err[-1] < 0.01
    assert np.max(tilt) < 75.0 and np.all(res["z"] < -1.0), "tumbled or left the water"


def test_a_zero_quaternion_is_forgiven_on_the_first_step_only(controller_fmu):
    # fmpy's SSP runner sets every connected input to 0 and steps before it passes outputs on.
    fmu, vr, log = _instance(controller_fmu, "first_step")
    fmu.setDebugLogging(True, [])  # warnings are logged with logging on (FMI 2.0 2.1.5)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    q = [vr[n] for n in ["q0", "q1", "q2", "q3"]]
    cmd = [vr[n] for n in ["thrust", "torque_x", "torque_y", "torque_z"]]
    fmu.setReal(q, [0.0, 0.0, 0.0, 0.0])
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.002)
    assert fmu.getReal(cmd) == [0.0, 0.0, 0.0, 0.0]
    warnings = [m for s, m in log if s == 1]
    assert any("its inputs are not set yet" in m and "zero thrust and torques" in m for m in warnings), log
    refused(log, "has norm 0, not 1: are the inputs connected?", fmu.doStep,
            currentCommunicationPoint=0.002, communicationStepSize=0.002)
    fmu.freeInstance()
    # A valid quaternion on the first step is a normal step (non-zero thrust).
    fmu, vr, log = _instance(controller_fmu, "first_step_valid")
    fmu.setDebugLogging(True, [])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.002)
    assert fmu.getReal([vr["thrust"]])[0] > 0.0
    assert not [m for s, m in log if s == 1]
    fmu.freeInstance()
