"""Every FMU's FMI 3.0 twin (out/fmi3/<Id>.fmu, the same binary behind the FMI 3.0 API) run by
fmpy against the FMI 2.0 FMU: Co-Simulation bit for bit, alone and over the inputs of case 1 and
case 2; Model Exchange of the plant under CVODE against its FMI 2.0 twin and its Co-Simulation.
Through fmpy's FMU3Slave directly: the independent variable, the out-arguments of fmi3DoStep and a
serialized state continued in a fresh instance."""
import pathlib
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave

from conftest import OUT, every_fmu, fmu_path

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))
import hauv_fmpy  # noqa: E402

STEP = 0.002  # the controller's sample time
PLANT_TO_CONTROLLER = hauv_fmpy._wires(hauv_fmpy._system(1), "plant", "controller")


def twin(model_identifier: str) -> pathlib.Path:
    p = OUT / "fmi3" / f"{model_identifier}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: build-fmu writes it beside {model_identifier}.fmu")
    return p


def assert_bit_identical(a, b, what):
    assert a.dtype.names == b.dtype.names, what
    for n in a.dtype.names:
        same = np.array_equal(a[n].view(np.uint64), b[n].view(np.uint64)) \
            if a[n].dtype == np.float64 else np.array_equal(a[n], b[n])
        assert same, f"{what}: {n} differs, max |diff| {np.max(np.abs(a[n] - b[n]))}"


def stepwise(names, table, n):
    """fmpy's input table for values held over each sample interval (two rows at each sample
    time), from `table[k]`, the values over [t_k, t_k+1]."""
    rows = [(0.0, *table[0])]
    for k in range(1, n):
        rows.append((k * STEP, *table[k - 1]))
        rows.append((k * STEP, *table[k]))
    rows.append((n * STEP, *table[n - 1]))
    return np.array(rows, dtype=[(c, np.float64) for c in ["time"] + names])


@pytest.mark.importer("fmpy simulate_fmu (FMI 3.0 CS)")
@pytest.mark.parametrize("row", every_fmu())
def test_simulate_fmu_of_the_fmi3_twin_equals_the_fmi2_fmu_bit_for_bit(row):
    model = row["model_identifier"]
    two, three = fmu_path(model), twin(model)
    md = read_model_description(str(two))
    step = md.defaultExperiment.stepSize if md.defaultExperiment else None
    step = float(step or 0.01)
    stop = min(1.0, 200 * step)
    a = simulate_fmu(str(two), stop_time=stop, output_interval=step)
    b = simulate_fmu(str(three), stop_time=stop, output_interval=step)
    assert len(a) > 10
    assert_bit_identical(a, b, model)


@pytest.fixture(scope="module")
def closed_loops():
    """The FMI 2.0 closed loop of case 1 and of case 2 through fmpy, recording what passes between
    plant and controller: the first 10 s of each (the whole cases through fmpy took five minutes
    here; the master compares the whole cases, byte for byte, in test_master_fmi3.py)."""
    record = {"plant": PLANT_TO_CONTROLLER, "controller": hauv_fmpy.COMMANDS}
    return {case: hauv_fmpy.run(case=case, stop=10.0, record=record)[0] for case in (1, 2)}


@pytest.mark.importer("fmpy simulate_fmu (FMI 3.0 CS)", "HauvPlant", "HauvController")
@pytest.mark.parametrize("case", [1, 2])
def test_plant_and_controller_twins_agree_over_the_inputs_of_the_cases(closed_loops, case):
    run = closed_loops[case]
    n = len(run["time"]) - 1
    _, p0, _ = hauv_fmpy.CASES[case]
    trajectory = hauv_fmpy.CASES[case][0]
    # The plant, fed the controller's commands (row k + 1 holds the command computed at t_k).
    commands = np.column_stack([run[c] for c in hauv_fmpy.COMMANDS])[1:]
    plant_in = stepwise(hauv_fmpy.COMMANDS, commands, n)
    # The controller, fed the plant's outputs at each sample time.
    states = np.column_stack([run[c] for c in PLANT_TO_CONTROLLER])
    ctrl_in = stepwise(PLANT_TO_CONTROLLER, states, n)
    for model, start, table in [("HauvPlant", p0, plant_in),
                                ("HauvController", {"trajectory": trajectory}, ctrl_in)]:
        kw = dict(stop_time=n * STEP, output_interval=STEP, start_values=start, input=table)
        a = simulate_fmu(str(fmu_path(model)), **kw)
        b = simulate_fmu(str(twin(model)), **kw)
        assert len(a) == n + 1, model
        assert_bit_identical(a, b, f"{model}, case {case}")
        assert np.ptp(a[a.dtype.names[1]]) > 0, f"{model}: the run does not move"


@pytest.mark.importer("fmpy simulate_fmu (FMI 3.0 ME, CVODE)", "HauvPlant")
def test_the_fmi3_plant_as_model_exchange_agrees_with_its_fmi2_twin_and_its_co_simulation():
    # A constant push underwater: the plant's states move, no input events.
    names = hauv_fmpy.COMMANDS
    u = (40.0, 0.02, 0.01, 0.0)
    table = np.array([(0.0, *u), (1.0, *u)], dtype=[(c, np.float64) for c in ["time"] + names])
    kw = dict(fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8, stop_time=1.0,
              output_interval=STEP, start_values={"z0": -3.0}, input=table,
              output=["x", "y", "z", "q0"])
    me2 = simulate_fmu(str(fmu_path("HauvPlant")), **kw)
    me3 = simulate_fmu(str(twin("HauvPlant")), **kw)
    cs3 = simulate_fmu(str(twin("HauvPlant")), stop_time=1.0, output_interval=STEP,
                       start_values={"z0": -3.0}, input=table, output=["x", "y", "z", "q0"])
    # fmpy's CVODE makes the same calls on either version: the same numbers.
    assert_bit_identical(me2, me3, "ME, FMI 3.0 against FMI 2.0")
    idx = np.searchsorted(me3["time"], cs3["time"] + 1e-12, side="right") - 1
    worst = max(np.max(np.abs(me3[c][idx] - cs3[c])) for c in ("x", "y", "z"))
    print(f"FMI 3.0 plant, 1 s push: max |CVODE ME - RK4 CS| {worst:.2e} m")
    assert worst < 1e-4
    assert np.ptp(cs3["z"]) > 1e-3


def test_fmpy_drives_the_fmi3_api_time_out_arguments_and_a_serialized_state(tmp_path):
    """fmpy's FMU3Slave on the plant: `time` reads as the clock, fmi3DoStep's out-arguments say
    no event, no termination, no early return, the end of the step; a state serialized after
    ten steps continues in a new instance bit for bit."""
    path = twin("HauvPlant")
    md = read_model_description(str(path))
    assert md.fmiVersion == "3.0"
    vr = {v.name: v.valueReference for v in md.modelVariables}
    assert [v.name for v in md.modelVariables if v.causality == "independent"] == ["time"]
    unzipped = extract(str(path), unzipdir=str(tmp_path / "plant"))

    def slave(name):
        s = FMU3Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate()
        s.enterInitializationMode(startTime=0.0, stopTime=1.0)
        s.exitInitializationMode()
        return s

    a = slave("a")
    outs = [vr[n] for n in ("x", "y", "z", "q0")]
    t = 0.0
    for _ in range(10):
        event, terminate, early, last = a.doStep(currentCommunicationPoint=t,
                                                 communicationStepSize=STEP)
        assert (event, terminate, early) == (False, False, False)
        assert last == t + STEP
        t += STEP
    assert a.getFloat64([vr["time"]]) == [t]
    state = a.serializeFMUState(a.getFMUState())
    b = slave("b")
    b.setFMUState(b.deserializeFMUState(state))
    for _ in range(10):
        a.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
        b.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
        t += STEP
        assert a.getFloat64(outs) == b.getFloat64(outs)
    for s in (a, b):
        s.terminate()
        s.freeInstance()


CHILD = """
import sys
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave
path, out, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
md = read_model_description(path)
s = FMU3Slave(guid=md.guid, unzipDirectory=extract(path),
              modelIdentifier=md.coSimulation.modelIdentifier, instanceName="child")
s.instantiate()
s.enterInitializationMode(startTime=0.0, stopTime=1.0)
s.exitInitializationMode()
vr = {v.name: v.valueReference for v in md.modelVariables}
s.setFloat64([vr["thrust"]], [40.0])
for k in range(steps):
    s.doStep(currentCommunicationPoint=k * 0.002, communicationStepSize=0.002)
open(out, "wb").write(s.serializeFMUState(s.getFMUState()))
"""


def test_a_state_serialized_in_another_process_continues_here_bit_for_bit(tmp_path):
    """The FMI 3.0 plant stepped 25 times in a child process, its state serialized to a file;
    this process restores it in a fresh instance and steps on: the same outputs, bit for bit, as
    an instance that ran all the steps here."""
    import subprocess
    path = twin("HauvPlant")
    state_file = tmp_path / "state.bin"
    subprocess.run([sys.executable, "-c", CHILD, str(path), str(state_file), "25"], check=True,
                   timeout=120)
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(str(path), unzipdir=str(tmp_path / "plant"))
    outs = [vr[n] for n in ("x", "y", "z", "q0", "q1", "wz")]

    def slave(name):
        s = FMU3Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate()
        s.enterInitializationMode(startTime=0.0, stopTime=1.0)
        s.exitInitializationMode()
        s.setFloat64([vr["thrust"]], [40.0])
        return s

    whole, restored = slave("whole"), slave("restored")
    for k in range(25):
        whole.doStep(currentCommunicationPoint=k * STEP, communicationStepSize=STEP)
    restored.setFMUState(restored.deserializeFMUState(state_file.read_bytes()))
    assert restored.getFloat64([vr["time"]]) == whole.getFloat64([vr["time"]])
    for k in range(25, 50):
        for s in (whole, restored):
            s.doStep(currentCommunicationPoint=k * STEP, communicationStepSize=STEP)
        assert restored.getFloat64(outs) == whole.getFloat64(outs), k
    assert whole.getFloat64([vr["z"]]) != [0.0]
    for s in (whole, restored):
        s.terminate()
        s.freeInstance()
