"""The export layer's test FMU (Oscillator) through fmpy and the PyPI validators."""
import os
import shutil
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave


def test_model_description_as_fmpy_reads_it(oscillator_fmu):
    md = read_model_description(str(oscillator_fmu))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "Oscillator"
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    units = {u.name for u in md.unitDefinitions}
    assert {"N", "m", "m/s", "kg"} <= units
    assert md.guid.startswith("{") and len(md.guid) == 38
    assert md.generationDateAndTime.endswith("Z")


def test_simulate_matches_the_analytic_solution(oscillator_fmu):
    r = simulate_fmu(str(oscillator_fmu), stop_time=2.0, output_interval=0.01,
                     start_values={"c": 0.0, "substeps": 20})
    t = r["time"]
    err = np.max(np.abs(r["x"] - np.cos(2.0 * t)))
    print(f"max |x - cos 2t| = {err:.3e} over {len(t)} points")
    assert err < 1e-9


def test_variable_communication_steps_agree(oscillator_fmu):
    # A 2 s run in 0.01 s steps with 10 substeps equals one in 0.1 s steps with 100 substeps.
    a = simulate_fmu(str(oscillator_fmu), stop_time=2.0, output_interval=0.01,
                     start_values={"substeps": 10, "c": 0.4})
    b = simulate_fmu(str(oscillator_fmu), stop_time=2.0, output_interval=0.1,
                     start_values={"substeps": 100, "c": 0.4})
    d = abs(a["x"][-1] - b["x"][-1])
    print(f"|x_a - x_b| at t = 2 s: {d:.3e}")
    assert d < 1e-12


def _rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def test_many_load_step_free_unload_cycles_do_not_crash_or_leak(oscillator_fmu):
    md = read_model_description(str(oscillator_fmu))
    unzipdir = extract(str(oscillator_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    try:
        def cycle(k):
            fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                            modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"cycle{k}")
            fmu.instantiate()  # loads the shared library
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            for n in range(10):
                fmu.setReal([vr["force"]], [0.1 * n])
                fmu.doStep(currentCommunicationPoint=n * 0.01, communicationStepSize=0.01)
            x = fmu.getReal([vr["x"]])[0]
            fmu.terminate()
            fmu.freeInstance()  # frees and dlcloses
            return x

        first = [cycle(k) for k in range(200)]
        before = _rss_kib()
        rest = [cycle(k) for k in range(200, 2000)]
        after = _rss_kib()
        growth = (after - before) / 1024
        print(f"2000 cycles: RSS {before / 1024:.1f} MiB after 200, {after / 1024:.1f} MiB after 2000 "
              f"(growth {growth:.2f} MiB)")
        assert len(set(first + rest)) == 1, "every cycle computes the same result"
        assert growth < 4.0
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)


@pytest.mark.importer("fmpy simulate_fmu (ME, CVODE and Euler)", "Oscillator")
def test_model_exchange_under_fmpys_solvers_matches_the_analytic_solution(oscillator_fmu):
    """The same binary as a Model Exchange FMU: one <ModelExchange> beside <CoSimulation> with the
    same modelIdentifier, the derivatives pointing at their states, and fmpy's CVODE and Euler
    following x = cos 2t (CVODE to its tolerance, Euler to first order in its step)."""
    md = read_model_description(str(oscillator_fmu))
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "Oscillator"
    assert md.numberOfEventIndicators == 0 and md.numberOfContinuousStates == 2
    ders = {v.name: v.derivative.name for v in md.modelVariables if v.derivative is not None}
    assert ders == {"der(x)": "x", "der(v)": "v"}
    assert [d.variable.name for d in md.derivatives] == ["der(x)", "der(v)"]
    r = simulate_fmu(str(oscillator_fmu), fmi_type="ModelExchange", stop_time=3.0,
                     output_interval=0.01, relative_tolerance=1e-10, start_values={"c": 0.0},
                     output=["x", "energy"])
    err = np.max(np.abs(r["x"] - np.cos(2.0 * r["time"])))
    drift = np.max(np.abs(r["energy"] - 2.0))
    print(f"CVODE: max |x - cos 2t| = {err:.2e}, energy drift {drift:.2e}")
    assert err < 1e-6 and drift < 1e-6
    errors = []
    for h in (1e-3, 2.5e-4):
        # fmpy's Euler takes one step per output interval, whatever step_size says.
        r = simulate_fmu(str(oscillator_fmu), fmi_type="ModelExchange", solver="Euler", step_size=h,
                         stop_time=1.0, output_interval=h, start_values={"c": 0.0}, output=["x"])
        errors.append(np.max(np.abs(r["x"] - np.cos(2.0 * r["time"]))))
    print(f"Euler: max |x - cos 2t| at h = 1 ms and 0.25 ms: {errors}")
    assert 3.0 < errors[0] / errors[1] < 5.0, "first order"
