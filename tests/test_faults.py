"""Faults, rollback, load and determinism of the packaged HAUV FMUs through fmpy."""
import shutil
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import ROOT, log_callbacks, refused

sys.path.insert(0, str(ROOT / "examples"))
from hauv_fmpy import CASES, COMMANDS, MEASURED, Unit, run  # noqa: E402


class Slave:
    def __init__(self, path, name, unzipdir=None):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = unzipdir or extract(str(path))
        self.callbacks, self.messages = log_callbacks()
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)

    def instantiate(self):
        self.fmu.instantiate(loggingOn=False, callbacks=self.callbacks)

    def start(self, stop=None, **params):
        self.instantiate()
        self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        for k, v in params.items():
            if isinstance(v, bool):
                self.fmu.setBoolean([self.vr[k]], [v])
            elif isinstance(v, int):
                self.fmu.setInteger([self.vr[k]], [v])
            else:
                self.fmu.setReal([self.vr[k]], [v])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        return self


def test_nan_input_mid_run_is_refused_and_the_state_is_kept(plant_fmu):
    p = Slave(plant_fmu, "nan").start()
    for k in range(50):
        p.fmu.setReal([p.vr["thrust"]], [2.0])
        p.fmu.doStep(currentCommunicationPoint=k * 0.002, communicationStepSize=0.002)
    z = p.fmu.getReal([p.vr["z"]])
    refused(p.messages, '"thrust" = NaN: non-finite values are refused', p.fmu.setReal, [p.vr["thrust"]],
            [float("nan")])
    # Refused before anything changed: the input keeps its value, the state is untouched.
    assert p.fmu.getReal([p.vr["thrust"]]) == [2.0] and p.fmu.getReal([p.vr["z"]]) == z
    p.fmu.freeInstance()


def test_absurd_parameters_are_refused(plant_fmu, controller_fmu):
    for path, name, value in [(plant_fmu, "max_step", 0.0), (plant_fmu, "rho_water", -1.0),
                              (plant_fmu, "g", float("inf")), (controller_fmu, "gamma", 1.5),
                              (controller_fmu, "L1", 0.0)]:
        s = Slave(path, f"absurd_{name}")
        s.instantiate()
        s.fmu.setupExperiment(startTime=0.0)
        refused(s.messages, f'"{name}" = ', s.fmu.setReal, [s.vr[name]], [value])
        s.fmu.freeInstance()


def test_tiny_and_huge_communication_steps(plant_fmu):
    p = Slave(plant_fmu, "steps").start()
    p.fmu.setReal([p.vr["thrust"]], [20.0])
    p.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-9)
    p.fmu.doStep(currentCommunicationPoint=1e-9, communicationStepSize=100.0)
    z = p.fmu.getReal([p.vr["z"], p.vr["q0"]])
    assert all(np.isfinite(z))
    p.fmu.freeInstance()
    # A step that would need more than a million RK4 sub-steps is refused, not left to stall the host.
    p = Slave(plant_fmu, "endless").start()
    refused(p.messages, "RK4 sub-steps", p.fmu.doStep, currentCommunicationPoint=0.0,
            communicationStepSize=1e5)
    p.fmu.freeInstance()
    # With a stop time defined, a step past it is an error with a reason.
    p = Slave(plant_fmu, "past_stop").start(stop=50.0)
    refused(p.messages, "passes the stop time 50", p.fmu.doStep, currentCommunicationPoint=0.0,
            communicationStepSize=100.0)
    p.fmu.freeInstance()


def test_rollback_in_the_water_crossing_is_bit_identical(plant_fmu, controller_fmu):
    """Case 1 to 22 s, with a save at 19.9 s, a detour to 21 s with other commands, and a restore."""
    h = 0.002
    plant, ctrl = Unit(plant_fmu, "rb_plant"), Unit(controller_fmu, "rb_ctrl")
    for u in (plant, ctrl):
        u.fmu.instantiate()
        u.fmu.setupExperiment(startTime=0.0)
    plant.set_start(CASES[1][1])
    for u in (plant, ctrl):
        u.fmu.enterInitializationMode()
    mp, mc, cc, cp = plant.refs(MEASURED), ctrl.refs(MEASURED), ctrl.refs(COMMANDS), plant.refs(COMMANDS)
    ctrl.fmu.setReal(mc, plant.fmu.getReal(mp))
    plant.fmu.setReal(cp, ctrl.fmu.getReal(cc))
    for u in (plant, ctrl):
        u.fmu.exitInitializationMode()

    def step(k, detour=False):
        t = k * 2_000_000 / 1e9
        ctrl.fmu.setReal(mc, plant.fmu.getReal(mp))
        ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        cmd = ctrl.fmu.getReal(cc)
        plant.fmu.setReal(cp, [c * 1.5 for c in cmd] if detour else cmd)
        plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        return plant.fmu.getReal(mp) + ctrl.fmu.getReal(cc)

    save_k, end_k = int(19.9 / h), int(22.0 / h)
    for k in range(save_k):
        step(k)
    sp, sc = plant.fmu.getFMUstate(), ctrl.fmu.getFMUstate()
    reference = [step(k) for k in range(save_k, end_k)]
    z = plant.fmu.getReal([plant.vr["z"]])[0]
    assert z > 0.0, "the reference run crossed the surface"
    # Back to 19.9 s, detour to 21 s, back again, and the same run once more.
    plant.fmu.setFMUstate(sp)
    ctrl.fmu.setFMUstate(sc)
    for k in range(save_k, int(21.0 / h)):
        step(k, detour=True)
    # Serialize and deserialize on the way, as a master saving to disk would.
    plant.fmu.setFMUstate(plant.fmu.deSerializeFMUstate(plant.fmu.serializeFMUstate(sp)))
    ctrl.fmu.setFMUstate(ctrl.fmu.deSerializeFMUstate(ctrl.fmu.serializeFMUstate(sc)))
    again = [step(k) for k in range(save_k, end_k)]
    assert again == reference, "the run after the rollback differs from the run without it"
    for u, s in ((plant, sp), (ctrl, sc)):
        u.fmu.freeFMUstate(s)
        u.fmu.terminate()
        u.fmu.freeInstance()


def _rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


@pytest.mark.parametrize("which,output", [("plant", "z"), ("controller", "thrust"), ("ocean", "f_ext_x")])
def test_ten_thousand_cycles_of_each_fmu(request, which, output):
    path = request.getfixturevalue(f"{which}_fmu")
    unzipdir = extract(str(path))
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    out = vr[output]
    try:
        def cycle(k):
            fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                            instanceName=f"c{k}")
            fmu.instantiate()
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            # A few steps per cycle: the cycles test loading and freeing (10,000 of them); the
            # stepping itself is tested at length elsewhere.
            for n in range(10):
                fmu.doStep(currentCommunicationPoint=n * 0.002, communicationStepSize=0.002)
            x = fmu.getReal([out])[0]
            fmu.terminate()
            fmu.freeInstance()
            return x

        first = [cycle(k) for k in range(1000)]
        before = _rss_mib()
        rest = [cycle(k) for k in range(1000, 10_000)]
        after = _rss_mib()
        print(f"{which}: 10,000 cycles; RSS {before:.1f} MiB after 1,000, {after:.1f} MiB after 10,000")
        assert len(set(first + rest)) == 1
        assert after - before < 4.0
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)


def test_same_seed_same_bits_other_seed_other_disturbance(plant_fmu, controller_fmu):
    a, _ = run(plant_fmu, controller_fmu, case=2, algorithm=1, stop=3.0)
    b, _ = run(plant_fmu, controller_fmu, case=2, algorithm=1, stop=3.0)
    c, _ = run(plant_fmu, controller_fmu, case=2, algorithm=1, stop=3.0, plant_start={"seed": 7})
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    assert not np.array_equal(a["x"], c["x"])
