"""The FMI 3.0 C FMUs of the test-fmus crate (c/fmu3.c; scripts/test.sh builds them into
out/test-fmus beside the FMI 2.0 ones) against fmpy: its validation, simulate_fmu, and its FMU3Slave
directly for what simulate_fmu does not show (the out-arguments of fmi3DoStep, String variables,
calls the state machine refuses).

What fmpy 0.3.x does with them, measured here: it stops simulate_fmu after the step that returns
terminateSimulation, recording that step's row at its communication point tc + h, not at
lastSuccessfulTime (it reads lastSuccessfulTime only when earlyReturn is set); after an early
return it records a row at lastSuccessfulTime and steps on from there to its next output point."""
import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from conftest import OUT

TEST_FMUS = OUT / "test-fmus"
NAMES = ["Ender3", "Feedthrough3", "EarlyReturn3"]


def c_fmu(name):
    """The path of a C test FMU."""
    p = TEST_FMUS / f"{name}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: run `cargo run --release -p test-fmus -- out/test-fmus` first")
    return p


class Instance:
    """An instantiated FMU3Slave of a C test FMU, with its value references by name and the
    messages it logged, as (status, category, message)."""

    def __init__(self, name, early_return_allowed=False, logging_on=False, **kwargs):
        path = c_fmu(name)
        md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.log = []
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(loggingOn=logging_on, earlyReturnAllowed=early_return_allowed,
                             logMessage=self._logged, **kwargs)

    def _logged(self, env, status, category, message):
        self.log.append((status, category and category.decode(), message.decode()))

    def initialize(self, start=0.0, stop=None, **start_values):
        self.fmu.enterInitializationMode(startTime=start, stopTime=stop)
        for name, value in start_values.items():
            self.set(name, value)
        self.fmu.exitInitializationMode()

    def set(self, name, value):
        setter = {float: self.fmu.setFloat64, int: self.fmu.setInt32, bool: self.fmu.setBoolean,
                  str: self.fmu.setString}[type(value)]
        setter([self.vr[name]], [value])

    def f64(self, name):
        return self.fmu.getFloat64([self.vr[name]])[0]

    def i32(self, name):
        return self.fmu.getInt32([self.vr[name]])[0]

    def refused(self, text, call, *args):
        """Assert that `call` fails with fmi3Error and that the FMU logged an error with `text`."""
        n = len(self.log)
        with pytest.raises(FMICallException) as e:
            call(*args)
        assert e.value.status == 3, e.value
        errors = [m for s, _, m in self.log[n:] if s == 3]
        assert any(text in m for m in errors), f"expected a logged error with {text!r}: {errors}"

    def free(self):
        self.fmu.freeInstance()


@pytest.mark.importer("fmpy validate_fmu")
@pytest.mark.parametrize("name", NAMES)
def test_the_fmi3_test_fmus_pass_fmpys_validation(name):
    assert validate_fmu(str(c_fmu(name))) == []
    md = read_model_description(str(c_fmu(name)))
    assert md.fmiVersion == "3.0"
    [time] = [v for v in md.modelVariables if v.causality == "independent"]
    assert (time.name, time.valueReference, time.type) == ("time", 0, "Float64")


@pytest.mark.importer("fmpy simulate_fmu (FMI 3.0 CS)", "Ender3")
def test_fmpy_stops_at_the_step_that_returns_terminate_simulation():
    # end_time 0.35 falls inside the step 0.25..0.375: fmpy records that step's row at 0.375 (its
    # communication point: it ignores lastSuccessfulTime without earlyReturn) and stops there,
    # although stop_time is 1.
    r = simulate_fmu(str(c_fmu("Ender3")), stop_time=1.0, output_interval=0.125)
    assert list(r["time"]) == [0, 0.125, 0.25, 0.375]
    assert list(r["count"]) == [0, 1, 2, 3]
    # On a grid that has end_time on it, the run ends at end_time.
    r = simulate_fmu(str(c_fmu("Ender3")), stop_time=1.0, output_interval=0.05)
    assert r["time"][-1] == pytest.approx(0.35, abs=1e-12)
    assert list(r["count"]) == list(range(8))
    # end_time is a parameter.
    r = simulate_fmu(str(c_fmu("Ender3")), stop_time=1.0, output_interval=0.125,
                     start_values={"end_time": 0.6})
    assert list(r["time"]) == [0, 0.125, 0.25, 0.375, 0.5, 0.625]


@pytest.mark.importer("fmpy FMU3Slave (FMI 3.0 CS)", "Ender3")
def test_ender3_returns_ok_with_terminate_simulation_and_end_time_as_last_successful_time():
    fmu = Instance("Ender3", logging_on=True)
    fmu.initialize()
    t, h, steps = 0.0, 0.125, []
    while True:
        steps.append(fmu.fmu.doStep(t, h))
        event, terminate, early, last = steps[-1]
        assert not event and not early
        if terminate:
            break
        assert last == t + h
        t = last
    assert len(steps) == 3
    assert steps[-1][3] == 0.35  # lastSuccessfulTime: end_time, not tc + h = 0.375
    assert fmu.f64("time") == 0.35 and fmu.i32("count") == 3
    assert any(s == 0 and c == "logEvents" and "end_time 0.35 reached" in m for s, c, m in fmu.log)
    # No step after the end; the refused call leaves the instance in Terminated.
    fmu.refused("the simulation ended at 0.35", fmu.fmu.doStep, 0.35, h)
    fmu.refused("not allowed in Terminated", fmu.fmu.doStep, 0.35, h)
    assert fmu.i32("count") == 3  # getters still work in Terminated
    fmu.free()


@pytest.mark.importer("fmpy simulate_fmu (FMI 3.0 CS)", "Feedthrough3")
def test_feedthrough3_outputs_are_gain_times_its_inputs_from_a_table():
    # Jumps at 0.25 and 0.625 (points of the output grid, so fmpy's steps land on them). The
    # inputs are recorded beside the outputs: each row holds the inputs the FMU has then.
    signals = np.array(
        [(0, 0.5, 1, False), (0.25, 1, 2, True), (0.25, 3, 2, True), (0.625, -2, 7, False),
         (1, 0, 5, False)],
        dtype=[("time", float), ("f_in", float), ("i_in", np.int32), ("b_in", np.bool_)])
    names = ["f_in", "f_out", "i_in", "i_out", "b_in", "b_out"]
    for gain in (1.0, 2.5):
        r = simulate_fmu(str(c_fmu("Feedthrough3")), stop_time=1.0, output_interval=0.125,
                         input=signals, start_values={"gain": gain}, output=names)
        assert len(r) == 9
        np.testing.assert_array_equal(r["f_out"], gain * r["f_in"])
        np.testing.assert_array_equal(r["i_out"], r["i_in"])
        np.testing.assert_array_equal(r["b_out"], r["b_in"])
        # The table reached the FMU: every Int32 and both Boolean values of it were seen.
        assert set(r["i_in"]) == {1, 2, 7} and set(r["b_in"]) == {False, True}
        assert r["f_out"][4] == gain * r["f_in"][4] != 0


@pytest.mark.importer("fmpy FMU3Slave (FMI 3.0 CS)", "Feedthrough3")
def test_feedthrough3_passes_every_type_through_in_every_state():
    fmu = Instance("Feedthrough3")
    vr = fmu.vr
    s = fmu.fmu
    # Instantiated: the start values (s_in's is "a"), outputs computed from them.
    assert s.getString([vr["s_in"], vr["s_out"]]) == ["a", "a"]
    s.enterInitializationMode(startTime=0.0)
    fmu.set("gain", 4.0)
    fmu.set("f_in", 0.5)
    fmu.set("s_in", "init ## é")
    assert fmu.f64("f_out") == 2.0  # computed when read, in Initialization Mode too
    assert s.getString([vr["s_out"]]) == ["init ## é"]
    s.exitInitializationMode()
    for k, (f, i, b, text) in enumerate([(1.5, -3, True, "x" * 255), (-2.0, 2**31 - 1, False, ""),
                                         (0.0, -2**31, True, "ünïcödé")]):
        fmu.set("f_in", f)
        fmu.set("i_in", i)
        fmu.set("b_in", b)
        fmu.set("s_in", text)
        assert s.doStep(k * 0.1, 0.1) == (False, False, False, pytest.approx((k + 1) * 0.1))
        assert fmu.f64("f_out") == 4.0 * f
        assert fmu.i32("i_out") == i
        assert s.getBoolean([vr["b_out"]]) == [b]
        assert s.getString([vr["s_out"], vr["s_in"]]) == [text, text]
    # Strings have room for 255 bytes; a longer one is refused, not cut.
    fmu.refused("longer than 255 bytes", s.setString, [vr["s_in"]], ["y" * 256])
    fmu.free()


def early_return_run(allowed, h=0.3, stop=1.0):
    """EarlyReturn3 stepped by `h` from wherever the previous step ended until `stop`: the
    (currentCommunicationPoint, earlyReturn, lastSuccessfulTime, events) of each step."""
    fmu = Instance("EarlyReturn3", early_return_allowed=allowed, logging_on=True)
    fmu.initialize()
    t, steps = 0.0, []
    while t < stop:
        event, terminate, early, last = fmu.fmu.doStep(t, h)
        assert not event and not terminate
        steps.append((t, early, last, fmu.i32("events")))
        assert fmu.f64("time") == last
        t = last
    fmu.free()
    return steps, fmu.log


@pytest.mark.importer("fmpy FMU3Slave (FMI 3.0 CS)", "EarlyReturn3")
def test_early_return3_returns_early_at_each_event_when_allowed():
    steps, log = early_return_run(allowed=True)
    # Every step of 0.3 crosses an event (every 0.25 s): it stops there, the next starts there.
    assert steps == [(0.0, True, 0.25, 1), (0.25, True, 0.5, 2), (0.5, True, 0.75, 3),
                     (0.75, True, 1.0, 4)]
    assert sum("returning early" in m for _, _, m in log) == 4
    # A step that ends on an event is not an early return.
    steps, _ = early_return_run(allowed=True, h=0.125, stop=0.5)
    assert [(e, last) for _, e, last, _ in steps] == [(False, 0.125), (False, 0.25),
                                                     (False, 0.375), (False, 0.5)]
    assert steps[-1][3] == 2


@pytest.mark.importer("fmpy FMU3Slave (FMI 3.0 CS)", "EarlyReturn3")
def test_early_return3_computes_whole_steps_when_early_return_is_not_allowed():
    steps, log = early_return_run(allowed=False)
    assert [(t, e) for t, e, _, _ in steps] == [(0.0, False), (0.3, False), (0.6, False),
                                                (0.8999999999999999, False)]
    assert [last for _, _, last, _ in steps] == [t + 0.3 for t, _, _, _ in steps]
    assert [n for *_, n in steps] == [1, 2, 3, 4]  # the events passed are still counted
    assert not any("returning early" in m for _, _, m in log)


@pytest.mark.importer("fmpy simulate_fmu (FMI 3.0 CS)", "EarlyReturn3")
def test_simulate_fmu_records_a_row_at_each_early_return():
    path = str(c_fmu("EarlyReturn3"))
    allowed = simulate_fmu(path, stop_time=1.0, output_interval=0.1, early_return_allowed=True)
    plain = simulate_fmu(path, stop_time=1.0, output_interval=0.1)
    # The events at 0.25 and 0.75 fall inside fmpy's steps; 0.5 and 1.0 are on its grid.
    extra = sorted(set(allowed["time"]) - set(plain["time"]))
    assert extra == [0.25, 0.75]
    assert list(allowed["events"][np.isin(allowed["time"], extra)]) == [1, 3]
    assert list(plain["last_event"]) == [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.5, 0.75, 0.75, 1.0]
    assert plain["events"][-1] == allowed["events"][-1] == 4


@pytest.mark.importer("fmpy FMU3Slave (FMI 3.0 CS)", *NAMES)
@pytest.mark.parametrize("name", NAMES)
def test_calls_the_state_machine_does_not_allow_return_fmi3_error(name):
    fmu = Instance(name)
    s = fmu.fmu
    fmu.refused("fmi3DoStep: not allowed in Instantiated", s.doStep, 0.0, 0.1)
    # After an fmi3Error the instance is in Terminated, until fmi3Reset.
    fmu.refused("fmi3EnterInitializationMode: not allowed in Terminated", s.enterInitializationMode)
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    fmu.refused("fmi3Terminate: not allowed in Initialization Mode", s.terminate)
    s.reset()
    fmu.initialize()
    fmu.refused("cannot be set in Step Mode", fmu.set, "time", 1.0)
    s.reset()
    fmu.initialize()
    output = [v for v in read_model_description(str(c_fmu(name))).modelVariables
              if v.causality == "output"][0]
    setter = s.setFloat64 if output.type == "Float64" else s.setInt32
    fmu.refused(f"{output.name} cannot be set", setter, [output.valueReference], [1])
    s.reset()
    fmu.initialize()
    fmu.refused("no Float64 variable has value reference 99", s.getFloat64, [99])
    s.reset()
    fmu.initialize()
    fmu.refused("is not the FMU's time", s.doStep, 0.5, 0.1)
    s.reset()
    fmu.initialize()
    fmu.refused("communicationStepSize 0 is not > 0", s.doStep, 0.0, 0.0)
    s.reset()
    fmu.initialize(stop=0.15)
    s.doStep(0.0, 0.1)
    fmu.refused("passes stopTime", s.doStep, 0.1, 0.1)
    # What it does not support says why.
    for call, why in [(s.enterEventMode, "no Event Mode"), (s.getFMUState, "canGetAndSetFMUState"),
                      (s.enterConfigurationMode, "no structural parameters"),
                      (s.enterStepMode, "no Event Mode")]:
        s.reset()
        fmu.initialize()
        fmu.refused(why, call)
    # A full run after a reset.
    s.reset()
    fmu.initialize()
    s.doStep(0.0, 0.1)
    s.terminate()
    fmu.refused("fmi3Terminate: not allowed in Terminated", s.terminate)
    fmu.free()


@pytest.mark.importer("fmpy FMU3Slave (FMI 3.0 CS)", "Feedthrough3")
def test_instantiation_refuses_what_the_fmu_cannot_do():
    md = read_model_description(str(c_fmu("Feedthrough3")))
    unzipped = extract(str(c_fmu("Feedthrough3")))
    log = []

    def attempt(guid=md.guid, **kwargs):
        fmu = FMU3Slave(guid=guid, unzipDirectory=unzipped, modelIdentifier="Feedthrough3",
                        instanceName="f")
        with pytest.raises(Exception, match="Failed to instantiate FMU"):
            fmu.instantiate(logMessage=lambda env, st, cat, msg: log.append((st, msg.decode())),
                            **kwargs)
        return log[-1]

    assert attempt(eventModeUsed=True) == (
        3, "fmi3InstantiateCoSimulation: eventModeUsed, but this FMU has no Event Mode "
        "(hasEventMode is false)")
    status, message = attempt(guid="{not-the-token}")
    assert status == 3 and "instantiationToken {not-the-token} is not this FMU's" in message
    status, message = attempt(requiredIntermediateVariables=[1])
    assert status == 3 and "provides no intermediate update" in message
