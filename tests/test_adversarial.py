"""The export layer's defences through fmpy on the packaged FMUs: an adversarial host's reproducers, and a sweep of every
Real input and parameter over its declared range and beyond. No call may return fmi2OK with a
non-finite Real; a value the FMU cannot take is refused with fmi2Error and a logged reason.
"""
import math
import subprocess
import sys
from ctypes import byref

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, calloc, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, free)
from fmpy.logging import addLoggerProxy

from conftest import ROOT


class Host:
    """One instance, reused across cases with fmi2Reset; the FMU's log lines are kept."""

    def __init__(self, path, name):
        self.md = read_model_description(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.reals = [v.valueReference for v in self.md.modelVariables if v.type == "Real"]
        self.log = []

        def logger(env, name, status, category, message):
            self.log.append(message.decode(errors="replace"))

        # fmpy's proxy formats the FMU's printf-style message before it reaches `logger`.
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=extract(str(path)),
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(loggingOn=False, callbacks=self.callbacks)

    def call(self, f, *args):
        """True when the call returned fmi2OK or fmi2Warning; False when it was refused."""
        try:
            f(*args)
            return True
        except FMICallException as e:
            assert e.status == 3, f"unexpected status {e.status}: {self.log[-1:]}"
            return False

    def finite_or_refused(self, what):
        """Read every Real; any value returned with OK or Warning must be finite."""
        for vr in self.reals:
            try:
                x = self.fmu.getReal([vr])[0]
            except FMICallException:
                continue
            assert math.isfinite(x), f"{what}: value reference {vr} returned {x} with fmi2OK"


# fmpy's logger proxy forwards to the callbacks registered last, so one Host lives at a time.
@pytest.fixture
def plant(plant_fmu):
    h = Host(plant_fmu, "adversary_plant")
    yield h
    h.fmu.freeInstance()


@pytest.fixture
def controller(controller_fmu):
    h = Host(controller_fmu, "adversary_controller")
    yield h
    h.fmu.freeInstance()


def test_plant_with_a_tiny_gravity_is_refused_not_nan(plant):
    # Reproducer: g = 1e-6 (its old declared minimum) gave 12 NaN outputs with fmi2OK.
    f = plant.fmu
    f.reset()
    f.setupExperiment(startTime=0.0)
    ok = plant.call(f.setReal, [plant.vars["g"].valueReference], [1e-6])
    if ok:
        f.enterInitializationMode()
        plant.finite_or_refused("g = 1e-6, initialization mode")
        plant.call(f.exitInitializationMode)
        plant.finite_or_refused("g = 1e-6, after exit")
    assert not ok or any("non-finite" in m for m in plant.log)
    assert float(plant.vars["g"].min) >= 1.0, "gravity's declared minimum is not physical"


def test_controller_with_an_absurd_velocity_is_refused_not_nan(controller):
    # Reproducer: vz = -1e300 in initialization mode gave q3_des = NaN with fmi2OK.
    f = controller.fmu
    f.reset()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    ok = controller.call(f.setReal, [controller.vars["vz"].valueReference], [-1e300])
    controller.finite_or_refused("vz = -1e300, initialization mode")
    if ok:
        controller.call(f.exitInitializationMode)
        controller.finite_or_refused("vz = -1e300, after exit")


def values_for(v):
    """The declared minimum and maximum, values just inside them, and extremes in and out of range."""
    lo = float(v.min) if v.min is not None else None
    hi = float(v.max) if v.max is not None else None
    out = [x for x in (lo, hi) if x is not None]
    for x in (-1e300, -1e12, -1e3, -1e-300, 0.0, 1e-300, 1e-9, 1e3, 1e12, 1e300):
        out.append(x)
    return out


def sweep(host, step=0.002):
    refused = inside = outputs_refused = 0
    f = host.fmu
    for v in host.md.modelVariables:
        if v.type != "Real" or v.causality not in ("input", "parameter"):
            continue
        for x in values_for(v):
            f.reset()
            f.setupExperiment(startTime=0.0)
            in_range = (v.min is None or x >= float(v.min)) and (v.max is None or x <= float(v.max))
            inside += in_range
            n_log = len(host.log)
            if not host.call(f.setReal, [v.valueReference], [x]):
                refused += 1
                assert host.log[n_log:], f"{v.name} = {x} refused without a logged reason"
                continue
            what = f"{v.name} = {x}"
            if not host.call(f.enterInitializationMode):
                continue
            host.finite_or_refused(what + ", initialization mode")
            if in_range and any("non-finite" in m for m in host.log[n_log:]):
                print(f"  in range, non-finite in initialization: {what}")
            if not host.call(f.exitInitializationMode):
                outputs_refused += 1
                if in_range:
                    print(f"  in range, refused at exit: {what}: {host.log[-1][:150]}")
                assert any(m for m in host.log[n_log:]), f"{what}: exit refused without a reason"
                continue
            host.finite_or_refused(what + ", after exit")
            if host.call(f.doStep, 0.0, step):
                host.finite_or_refused(what + ", after a step")
    return refused, inside, outputs_refused


@pytest.fixture
def ocean(ocean_fmu):
    h = Host(ocean_fmu, "adversary_ocean")
    yield h
    h.fmu.freeInstance()


@pytest.mark.parametrize("which", ["plant", "controller", "ocean"])
def test_sweep_of_every_real_input_and_parameter(which, request):
    host = request.getfixturevalue(which)
    refused, inside, exit_refused = sweep(host)
    print(f"{which}: {refused} values refused by fmi2SetReal, {exit_refused} refused at "
          f"fmi2ExitInitializationMode, {inside} cases inside the declared ranges")


def test_oscillator_sweep(oscillator_fmu):
    host = Host(oscillator_fmu, "adversary_oscillator")
    sweep(host, step=0.1)
    host.fmu.freeInstance()


PANIC_SCRIPT = r"""
import sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
md = read_model_description(sys.argv[1])
vr = {v.name: v.valueReference for v in md.modelVariables}
f = FMU2Slave(guid=md.guid, unzipDirectory=extract(sys.argv[1]), modelIdentifier="Oscillator",
              instanceName="panics")
f.instantiate()
f.setupExperiment(startTime=0.0)
f.enterInitializationMode()
f.exitInitializationMode()
f.setInteger([vr["fault"]], [1])
try:
    f.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.1)
except Exception as e:
    print("status", e.status)
"""


def test_a_panic_reaches_the_logger_only(oscillator_fmu):
    """A panic inside the FMU prints nothing of Rust's own on the host's stderr."""
    r = subprocess.run([sys.executable, "-c", PANIC_SCRIPT, str(oscillator_fmu)], capture_output=True,
                       text=True, timeout=120, env={"RUST_BACKTRACE": "1", "PATH": "/usr/bin:/bin"})
    assert "status 4" in r.stdout, r.stdout + r.stderr
    assert "panicked" not in r.stderr and "backtrace" not in r.stderr.lower(), r.stderr
