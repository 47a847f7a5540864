"""The packaged HauvPlant FMU through fmpy and the validators."""
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import log_callbacks, refused, direct_run

INPUT_NAMES = ["thrust", "torque_x", "torque_y", "torque_z"]


def constant_inputs(stop, values):
    dtype = [("time", np.float64)] + [(n, np.float64) for n in INPUT_NAMES]
    return np.array([(0.0, *values), (stop, *values)], dtype=dtype)


def test_interface_contract(plant_fmu):
    md = read_model_description(str(plant_fmu))
    v = {x.name: x for x in md.modelVariables}
    for n, unit in [("thrust", "N"), ("torque_x", "N.m")]:
        assert v[n].causality == "input" and v[n].unit == unit and float(v[n].start) == 0.0
    for n, unit in [("x", "m"), ("vz", "m/s"), ("q0", "1"), ("wx", "rad/s"), ("roll", "rad"),
                    ("submersion", "1"), ("wave_elevation", "m"), ("f_env_z", "N")]:
        assert v[n].causality == "output" and v[n].unit == unit, n
    assert float(v["z0"].start) == -5.5 and v["seed"].type == "Integer" and int(v["seed"].start) == 42
    assert v["enable_waves"].type == "Boolean" and v["mass"].min is not None
    assert float(md.defaultExperiment.stopTime) == 50 and float(md.defaultExperiment.stepSize) == 0.002
    assert md.coSimulation.canHandleVariableCommunicationStepSize


@pytest.mark.parametrize("u", [(20.0, 0.0, 0.0, 0.0), (1.5, 0.05, -0.02, 0.01)])
def test_fmpy_reproduces_the_crate_trajectory(plant_fmu, u):
    stop, h = 3.0, 0.002
    ref = direct_run(*u, stop, h)
    res = simulate_fmu(str(plant_fmu), stop_time=stop, output_interval=h,
                       input=constant_inputs(stop, u), output=["x", "y", "z", "q0", "q1", "q2", "q3"])
    assert len(res) == len(ref["time"])
    worst = max(np.max(np.abs(res[n] - ref[n])) for n in ["x", "y", "z", "q0", "q1", "q2", "q3"])
    print(f"inputs {u}: max |fmpy - crate| = {worst:.2e} over {len(res)} points")
    assert worst < 1e-9


def test_results_do_not_depend_on_the_communication_step(plant_fmu):
    stop = 2.0
    u = (20.0, 0.02, -0.01, 0.0)
    finals = {}
    for h in [0.0005, 0.002, 0.01]:
        r = simulate_fmu(str(plant_fmu), stop_time=stop, output_interval=h,
                         start_values={"max_step": 0.0005}, input=constant_inputs(stop, u),
                         output=["x", "y", "z", "q0"])
        finals[h] = np.array([r[n][-1] for n in ["x", "y", "z", "q0"]])
    d1 = np.max(np.abs(finals[0.0005] - finals[0.002]))
    d2 = np.max(np.abs(finals[0.0005] - finals[0.01]))
    print(f"final-state differences: 0.5 vs 2 ms {d1:.2e}, 0.5 vs 10 ms {d2:.2e}")
    assert d1 < 1e-6 and d2 < 1e-6


def test_hover_in_air_and_quaternion_norm(plant_fmu):
    # Environment off, high in the air, thrust = weight: the vehicle stays put.
    res = simulate_fmu(str(plant_fmu), stop_time=5.0, output_interval=0.01,
                       start_values={"z0": 50.0, "roll0": 0.0, "pitch0": 0.0, "yaw0": 0.0,
                                     "enable_wind": False, "enable_current": False,
                                     "enable_waves": False, "enable_uncertainty": False},
                       input=constant_inputs(5.0, (2.6 * 9.81, 0, 0, 0)),
                       output=["x", "y", "z", "q0", "q1", "q2", "q3", "submersion"])
    assert np.max(np.abs(res["z"] - 50.0)) < 1e-9
    assert np.all(res["submersion"] == 0.0)
    norm = np.sqrt(res["q0"] ** 2 + res["q1"] ** 2 + res["q2"] ** 2 + res["q3"] ** 2)
    assert np.max(np.abs(norm - 1)) < 1e-12


def test_invalid_parameters_are_refused(plant_fmu):
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(plant_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = extract(str(plant_fmu))

    def fresh(name):
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="HauvPlant", instanceName=name)
        cb, log = log_callbacks()
        fmu.instantiate(callbacks=cb)
        fmu.setupExperiment(startTime=0.0)
        fmu.keep = cb
        return fmu, log

    # Outside a declared bound: refused by the setter.
    fmu, log = fresh("negative_mass")
    refused(log, '"mass" = -1 is below its minimum 0.01', fmu.setReal, [vr["mass"]], [-1.0])
    fmu.freeInstance()
    # Within the bounds of each variable but not physical together: refused at initialization.
    fmu, log = fresh("buoyancy_centre_outside_hull")
    fmu.setReal([vr["z_b0"]], [5.0])
    fmu.enterInitializationMode()
    refused(log, "z_b0 = 5 must lie within the hull", fmu.exitInitializationMode)
    fmu.freeInstance()
