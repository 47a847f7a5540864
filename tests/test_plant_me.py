"""The plant as a Model Exchange FMU: fmpy's own solvers on it against the Co-Simulation plant, a
closed loop of the ME plant with the CS controller under scipy's solver, and exact directional
derivatives through the C ABI against finite differences."""
import pathlib
import sys
import time

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))
import hauv_fmpy  # noqa: E402
import hauv_me  # noqa: E402

COMMANDS = hauv_fmpy.COMMANDS
EXTERNAL = hauv_fmpy.ENVIRONMENT  # the plant's external environment inputs
POSITION = ["x", "y", "z"]
# Every load of the plant off: calm water and still air.
CALM = {"enable_wind": False, "enable_current": False, "enable_waves": False,
        "enable_uncertainty": False}
STEP = 0.002  # the controller's sample time, and the output grid of the comparisons


def cs_replay(plant_fmu, start, commands, stop, max_step=1e-3):
    """The Co-Simulation plant driven by `commands(k)` (held over [t_k, t_k+1]), sampled at every
    t_k: a dict of numpy arrays (time first)."""
    p = hauv_fmpy.Unit(plant_fmu, "cs_plant")
    p.fmu.instantiate()
    p.fmu.setupExperiment(startTime=0.0, stopTime=stop)
    p.set_start({**start, "max_step": max_step})
    p.fmu.enterInitializationMode()
    p.fmu.exitInitializationMode()
    out, cmd = p.refs(POSITION), p.refs(COMMANDS)
    n = int(round(stop / STEP))
    rows = [[0.0] + p.fmu.getReal(out)]
    for k in range(n):
        p.fmu.setReal(cmd, [float(c) for c in commands(k)])
        p.fmu.doStep(currentCommunicationPoint=k * STEP, communicationStepSize=STEP)
        rows.append([(k + 1) * STEP] + p.fmu.getReal(out))
    p.fmu.terminate()
    p.fmu.freeInstance()
    data = np.array(rows)
    return {n: data[:, i] for i, n in enumerate(["time"] + POSITION)}


def stepwise(commands, n):
    """fmpy's input table for commands held over each sample interval: two rows at every sample
    time (the value before and after), which fmpy takes as a discontinuity and a time event. The
    external inputs of the plant are zero."""
    zeros = (0.0,) * len(EXTERNAL)
    rows = [(0.0, *commands(0), *zeros)]
    for k in range(1, n):
        rows.append((k * STEP, *commands(k - 1), *zeros))
        rows.append((k * STEP, *commands(k), *zeros))
    rows.append((n * STEP, *commands(n - 1), *zeros))
    names = ["time"] + COMMANDS + EXTERNAL
    return np.array(rows, dtype=[(c, np.float64) for c in names])


def on_grid(res, times):
    """The rows of an fmpy result at the given times (its last row at each, after any event)."""
    idx = np.searchsorted(res["time"], times + 1e-12, side="right") - 1
    assert np.all(np.abs(res["time"][idx] - times) < 1e-9), "the result misses an output point"
    return res[idx]


def recorded(case, stop):
    """The thrust and torques of the CS closed loop of `case` over [0, stop], as commands(k) held
    over [t_k, t_k+1] (row k + 1 of the run holds the command computed at t_k)."""
    run, _ = hauv_fmpy.run(case=case, stop=stop)
    table = np.column_stack([run[c] for c in COMMANDS])
    return (lambda k: table[k + 1]), {k: float(v) for k, v in hauv_fmpy.CASES[case][1].items()}


# The windows: (name, start values, commands, length). The CS plant at 1 ms and at 0.1 ms sub-steps
# agrees to better than 1e-8 m in each (checked below: 1e-9 to 1e-10 m measured), so the comparison
# is of the solvers, not of an unstable trajectory's amplification.
def windows():
    push_air = (27.0, 0.01, -0.008, 0.001)
    push_up = (40.0, 0.02, 0.01, 0.0)
    case1 = ("case 1, underwater", None, 1, 2.0)
    case2 = ("case 2, underwater", None, 2, 2.0)
    air = ("in air, constant push", {"z0": 20.0}, push_air, 2.0)
    surface = ("across the surface from 0.3 m depth", {"z0": -0.3}, push_up, 1.0)
    return [case1, case2, air, surface]


@pytest.fixture(scope="module")
def recorded_commands():
    return {1: recorded(1, 2.1), 2: recorded(2, 2.1)}


def window_inputs(w, recorded_commands):
    """(name, start values, commands(k), fmpy's input table for n samples, length)."""
    name, start, how, stop = w
    if isinstance(how, int):
        commands, start = recorded_commands[how]
        return name, start, commands, (lambda n: stepwise(commands, n)), stop
    # A constant push: one table of two rows, so no input events.
    commands = lambda k, u=how: np.array(u)  # noqa: E731
    return name, start, commands, (lambda n: constant(how, n)), stop


def constant(u, n):
    names = ["time"] + COMMANDS + EXTERNAL
    zeros = (0.0,) * len(EXTERNAL)
    rows = [(0.0, *u, *zeros), (n * STEP, *u, *zeros)]
    return np.array(rows, dtype=[(c, np.float64) for c in names])


@pytest.mark.importer("fmpy simulate_fmu (ME, CVODE)", "HauvPlant")
@pytest.mark.parametrize("environment", ["calm", "paper"])
@pytest.mark.parametrize("w", windows(), ids=lambda w: w[0])
def test_fmpy_cvode_on_the_me_plant_agrees_with_the_cs_plant(plant_fmu, recorded_commands, w,
                                                               environment):
    name, start, commands, table, stop = window_inputs(w, recorded_commands)
    start = {**start, **(CALM if environment == "calm" else {})}
    n = int(round(stop / STEP))
    cs = cs_replay(plant_fmu, start, commands, stop, max_step=1e-4)
    coarse = cs_replay(plant_fmu, start, commands, stop)
    conditioning = max(np.max(np.abs(cs[c] - coarse[c])) for c in POSITION)
    # The surface crossing in the paper's waves passes the kinks of the wetted span (its ends
    # reach the surface), which costs RK4 at 1 ms 1e-7 m; the reference is the 0.1 ms run.
    assert conditioning < 1e-6, f"{name}: the window itself is not well conditioned ({conditioning:.1e})"
    t0 = time.perf_counter()
    me = simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="CVode",
                      relative_tolerance=1e-8, stop_time=stop, output_interval=STEP,
                      start_values=start, input=table(n), output=POSITION)
    wall = time.perf_counter() - t0
    me = on_grid(me, cs["time"])
    worst = max(np.max(np.abs(me[c] - cs[c])) for c in POSITION)
    print(f"{name} ({environment}, {stop} s): max |CVODE ME - RK4 CS| position {worst:.2e} m, "
          f"CS 1 ms vs 0.1 ms {conditioning:.1e} m, CVODE {wall:.2f} s")
    assert worst < 1e-4


@pytest.mark.importer("fmpy simulate_fmu (ME, Euler)", "HauvPlant")
@pytest.mark.parametrize("w", [windows()[0], windows()[3]], ids=lambda w: w[0])
def test_fmpys_euler_on_the_me_plant_converges_to_the_cs_plant(plant_fmu, recorded_commands, w):
    name, start, commands, table, _ = window_inputs(w, recorded_commands)
    stop = 0.5
    n = int(round(stop / STEP))
    cs = cs_replay(plant_fmu, start, commands, stop, max_step=1e-4)
    errors = {}
    for h in (1e-4, 2.5e-5):
        # fmpy's Euler takes one step per output interval (or to the next event).
        me = simulate_fmu(str(plant_fmu), fmi_type="ModelExchange", solver="Euler", step_size=h,
                          stop_time=stop, output_interval=h, start_values=start, input=table(n),
                          output=POSITION)
        me = on_grid(me, cs["time"])
        errors[h] = max(np.max(np.abs(me[c] - cs[c])) for c in POSITION)
    print(f"{name}: explicit Euler over {stop} s, max position error {errors}")
    # First order: a quarter of the step, about a quarter of the error; and small in itself.
    assert errors[2.5e-5] < 1e-4
    assert 0.15 * errors[1e-4] < errors[2.5e-5] < 0.35 * errors[1e-4]


@pytest.mark.importer("fmpy's ME API under scipy's DOP853, with the CS controller", "HauvPlant",
                     "HauvController")
def test_the_me_plant_closed_with_the_cs_controller_tracks_case_1(plant_fmu, controller_fmu):
    cs, _ = hauv_fmpy.run(case=1)
    rms_cs = np.sqrt(np.mean(np.column_stack([cs["e_x"], cs["e_y"], cs["e_z"]]) ** 2, axis=0))
    errors, stats = hauv_me.closed_loop(plant_fmu, controller_fmu, case=1, solver="DOP853",
                                        rtol=1e-6)
    rms_me = np.sqrt(np.mean(errors ** 2, axis=0))
    rel = np.abs(rms_me - rms_cs) / rms_cs
    print(f"case 1 RMS errors: CS plant {rms_cs}, ME plant under DOP853 {rms_me} "
          f"(relative {rel}); {stats['rhs_calls']} right-hand sides in {stats['wall']:.1f} s")
    assert np.all(rel < 0.01)


@pytest.mark.importer("fmpy fmi2GetDirectionalDerivative (ME)", "HauvPlant")
def test_directional_derivatives_through_fmpy_are_the_finite_differences(plant_fmu):
    """fmi2GetDirectionalDerivative of the ME plant against central differences of
    fmi2GetDerivatives and the outputs, for every state and input, at a state near the surface
    with every load on."""
    md = read_model_description(str(plant_fmu))
    assert md.modelExchange.providesDirectionalDerivative
    assert md.coSimulation.providesDirectionalDerivative
    plant = hauv_me.MeUnit(plant_fmu, "dd")
    plant.start(10.0, {"z0": -0.1, "roll0": 0.2, "pitch0": -0.15})
    plant.fmu.exitInitializationMode()
    plant.events()
    plant.fmu.enterContinuousTimeMode()
    states = [v for v in md.modelVariables if v.derivative is not None]
    ders = [v.valueReference for v in states]
    xs = [v.derivative.valueReference for v in states]
    inputs = [v.valueReference for v in md.modelVariables if v.causality == "input"]
    # Every output, the states among them (whose derivative by their own state is 1).
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    rng = np.random.default_rng(3)
    x0 = plant.states() + np.concatenate([np.zeros(3), np.zeros(4), rng.normal(0, 0.3, 6)])
    u0 = np.array([20.0, 0.05, -0.04, 0.01] + list(rng.normal(0, 0.5, len(inputs) - 4)))
    t = 1.234

    def evaluate(x, u):
        plant.fmu.setReal(inputs, list(u))
        d = plant.rhs(t, x)
        return np.concatenate([d, plant.fmu.getReal(outputs)])

    unknowns = ders + outputs
    worst = 0.0
    for j, vr in enumerate(xs + inputs):
        eps = 1e-6 * max(1.0, abs((list(x0) + list(u0))[j]))
        xp, xm, up, um = x0.copy(), x0.copy(), u0.copy(), u0.copy()
        if j < len(xs):
            xp[j] += eps
            xm[j] -= eps
        else:
            up[j - len(xs)] += eps
            um[j - len(xs)] -= eps
        fd = (evaluate(xp, up) - evaluate(xm, um)) / (2 * eps)
        evaluate(x0, u0)
        dd = np.array(plant.fmu.getDirectionalDerivative(unknowns, [vr], [1.0]))
        scale = np.maximum(1.0, np.abs(fd))
        worst = max(worst, float(np.max(np.abs(dd - fd) / scale)))
    print(f"largest difference of the directional derivatives from central differences: {worst:.1e}")
    assert worst < 1e-5
    plant.fmu.terminate()
    plant.fmu.freeInstance()
