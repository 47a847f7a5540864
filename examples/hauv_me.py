"""The HauvPlant FMU as a Model Exchange FMU under a solver of the host's choosing, closed with the
Co-Simulation controller.

The controller samples every 2 ms (Gauss-Seidel, controller first, as in `hauv_fmpy.run`); between
two samples the command is held, and the plant's 13 states are integrated by scipy's `solve_ivp`
(any of its methods) or by fmpy's CVODE (`fmpy.sundials.CVodeSolver`, BDF with a dense Newton
solver and a difference-quotient Jacobian). The held command jumps at every sample, so the solver
starts again there (CVODE is re-initialised, scipy is called afresh); it also stops at the plant's
time events (`fmi2NewDiscreteStates`' next event time: the knots of the uncertainty noise).

    from hauv_me import closed_loop
    errors, stats = closed_loop(case=1, solver="CVode", rtol=1e-6)
"""
import ctypes
import time

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model

import hauv_fmpy


class MeUnit:
    """One Model Exchange instance with name-based access and numpy views of its state vector;
    `rhs_calls` counts the fmi2GetDerivatives calls made through `rhs` and `derivatives`."""

    def __init__(self, path, name="me_plant"):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.fmu = FMU2Model(guid=self.md.guid, unzipDirectory=extract(str(path)),
                             modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName=name)
        self.nx = self.md.numberOfContinuousStates
        self.x = np.zeros(self.nx)
        self.dx = np.zeros(self.nx)
        self.px = self.x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self.pdx = self.dx.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
        self.rhs_calls = 0

    def refs(self, names):
        return [self.vr[n] for n in names]

    def start(self, stop, values):
        """Instantiate, set up the experiment and the start values, enter initialization mode."""
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        for k, v in values.items():
            if self.types[k] == "Boolean":
                self.fmu.setBoolean([self.vr[k]], [bool(v)])
            elif self.types[k] == "Integer":
                self.fmu.setInteger([self.vr[k]], [int(v)])
            else:
                self.fmu.setReal([self.vr[k]], [float(v)])
        self.fmu.enterInitializationMode()

    def events(self):
        """The event iteration; the next time event, or None."""
        while True:
            needed, terminate, _, _, defined, t_next = self.fmu.newDiscreteStates()
            if terminate:
                raise RuntimeError("the plant asked to terminate")
            if not needed:
                return t_next if defined else None

    def set_state(self, t, x):
        self.fmu.setTime(t)
        self.x[:] = x
        self.fmu.setContinuousStates(self.px, self.nx)

    def rhs(self, t, x):
        """f(t, x) with the inputs last set: a copy, for scipy."""
        self.set_state(t, x)
        return self.derivatives(self.pdx, self.nx).copy()

    def derivatives(self, pointer, n):
        """fmi2GetDerivatives into `pointer`, counted (CVODE's callback)."""
        self.rhs_calls += 1
        self.fmu.getDerivatives(pointer, n)
        return self.dx

    def states(self):
        self.fmu.getContinuousStates(self.px, self.nx)
        return self.x.copy()


class _Scipy:
    """solve_ivp from the current state over [t, end], a fresh call each time."""

    def __init__(self, plant, method, rtol):
        self.plant, self.method, self.rtol = plant, method, rtol

    def advance(self, t, end, x):
        from scipy.integrate import solve_ivp
        sol = solve_ivp(self.plant.rhs, (t, end), x, method=self.method, rtol=self.rtol,
                        atol=self.rtol)
        if not sol.success:
            raise RuntimeError(sol.message)
        return sol.y[:, -1]


class _Cvode:
    """fmpy's CVODE on the plant, re-initialised at every start (the input jumps there). Its
    absolute tolerance is rtol times each state's nominal, as fmpy's simulate_fmu sets it."""

    def __init__(self, plant, rtol, stop):
        global _set_stop_time
        from fmpy.sundials import CVodeSolver
        _set_stop_time = _set_stop_time or _stop_time_function()
        p = plant
        self.plant = p
        self.solver = CVodeSolver(
            nx=p.nx, nz=p.md.numberOfEventIndicators, get_x=p.fmu.getContinuousStates,
            set_x=p.fmu.setContinuousStates, get_dx=p.derivatives, get_z=p.fmu.getEventIndicators,
            get_nominals=p.fmu.getNominalsOfContinuousStates, set_time=p.fmu.setTime,
            input=_NoInput(), startTime=0.0, maxStep=stop / 50.0, relativeTolerance=rtol,
            maxNumSteps=100_000)

    def advance(self, t, end, x):
        self.plant.set_state(t, x)
        self.solver.reset(t)
        # Never past `end`: beyond it the input jumps or a time event's kink lies.
        if _set_stop_time(self.solver.cvode_mem, ctypes.c_double(end)) != 0:
            raise RuntimeError("CVodeSetStopTime failed")
        while True:
            _, _, t_ret = self.solver.step(t, end)
            if t_ret >= end:
                return self.plant.states()
            t = t_ret


def _stop_time_function():
    """CVODE's CVodeSetStopTime, from the library fmpy loads (fmpy does not bind it)."""
    from fmpy.sundials.libraries import sundials_cvode
    f = sundials_cvode.CVodeSetStopTime
    f.argtypes = [ctypes.c_void_p, ctypes.c_double]
    f.restype = ctypes.c_int
    return f


_set_stop_time = None


class _NoInput:
    """The inputs of the plant are set by the loop, not from a table."""

    def apply(self, t):
        pass


def closed_loop(plant_path=None, controller_path=None, case=1, solver="CVode", rtol=1e-6,
                step=0.002, stop=None):
    """Case `case` with the ME plant under `solver` ("CVode" or a method of scipy's solve_ivp)
    between the controller's samples. Returns the controller's position errors e_x, e_y, e_z at
    every sample (an array, one row per sample) and a dict of statistics: the number of
    fmi2GetDerivatives calls and the wall time."""
    plant_path = hauv_fmpy._fmu(plant_path, "HauvPlant.fmu")
    controller_path = hauv_fmpy._fmu(controller_path, "HauvController.fmu")
    trajectory, p0, duration = hauv_fmpy.CASES[case]
    duration = duration if stop is None else stop
    t_wall = time.perf_counter()
    plant = MeUnit(plant_path)
    ctrl = hauv_fmpy.Unit(controller_path, "controller")
    plant.start(duration, p0)
    ctrl.fmu.instantiate()
    ctrl.fmu.setupExperiment(startTime=0.0, stopTime=duration)
    ctrl.set_start({"algorithm": 1, "trajectory": trajectory})
    ctrl.fmu.enterInitializationMode()
    measured = hauv_fmpy.MEASURED
    meas_p, meas_c = plant.refs(measured), ctrl.refs(measured)
    cmd_c, cmd_p = ctrl.refs(hauv_fmpy.COMMANDS), plant.refs(hauv_fmpy.COMMANDS)
    err = ctrl.refs(["e_x", "e_y", "e_z"])
    ctrl.fmu.setReal(meas_c, plant.fmu.getReal(meas_p))
    plant.fmu.setReal(cmd_p, ctrl.fmu.getReal(cmd_c))
    plant.fmu.exitInitializationMode()
    ctrl.fmu.exitInitializationMode()
    t_event = plant.events()
    plant.fmu.enterContinuousTimeMode()
    x = plant.states()
    integrator = _Cvode(plant, rtol, duration) if solver == "CVode" else _Scipy(plant, solver, rtol)
    n = int(round(duration / step))
    errors = [ctrl.fmu.getReal(err)]
    events = 0
    for k in range(n):
        t, t1 = k * step, (k + 1) * step
        plant.set_state(t, x)
        ctrl.fmu.setReal(meas_c, plant.fmu.getReal(meas_p))
        ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        plant.fmu.setReal(cmd_p, ctrl.fmu.getReal(cmd_c))
        while t < t1:
            end = min(t1, t_event) if t_event is not None else t1
            # A time event a rounding error after a sample leaves nothing to integrate (and
            # CVODE refuses so short a span).
            if end - t > 1e-12 * max(1.0, abs(t)):
                x = integrator.advance(t, end, x)
            t = end
            if t_event is not None and t >= t_event:
                plant.set_state(t, x)
                plant.fmu.enterEventMode()
                t_event = plant.events()
                plant.fmu.enterContinuousTimeMode()
                events += 1
        errors.append(ctrl.fmu.getReal(err))
    for u in (plant, ctrl):
        u.fmu.terminate()
        u.fmu.freeInstance()
    stats = {"rhs_calls": plant.rhs_calls, "wall": time.perf_counter() - t_wall,
             "samples": n, "time_events": events}
    return np.array(errors), stats
