"""Couple the packaged HauvPlant and HauvController FMUs with fmpy, in a plain loop.

The coupling order is Gauss-Seidel, controller first: at every communication point t the controller
reads the plant's outputs at t and computes the command (its doStep from t to t + h), then the plant
integrates from t to t + h with that command held. This is the sampling of the paper (docs/model.md §16)
and the order of the Rust closed loop in `control::sim`.
"""
import pathlib
import time
import tomllib

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parent.parent

SYSTEMS = ROOT / "examples" / "systems"
# Where the packager writes the FMUs (`build-fmu --out out`).
OUT = ROOT / "out"


def _fmu(path, default):
    """An FMU's path: `default` in the repository's out/ when None; a relative path that does not
    exist from the current folder is taken from the repository root, so that the README's
    `run("out/HauvPlant.fmu", ...)` works started from any folder."""
    if path is None:
        return OUT / default
    p = pathlib.Path(path)
    if not p.is_absolute() and not p.exists() and (ROOT / p).exists():
        return ROOT / p
    return p


def _system(case):
    """The system file `case{case}.toml` (case: 1, 2, or a suffix such as "1_ocean")."""
    with open(SYSTEMS / f"case{case}.toml", "rb") as f:
        return tomllib.load(f)


def _wires(system, src, dst):
    return [v for c in system["connection"] if c["from"] == src and c["to"] == dst for v in c["variables"]]


def _case(case):
    """(trajectory code, plant start position, duration) of case 1 or 2, from its system file."""
    s = _system(case)
    params = {i["name"]: i.get("parameters", {}) for i in s["instance"]}
    start = {k: float(params["plant"][k]) for k in ("x0", "y0", "z0")}
    return params["controller"]["trajectory"], start, float(s["stop"]) - float(s["start"])


# The interface contract and the two cases, read from the system files the master runs (one source;
# control/tests/system_files.rs checks those against the Rust crates).
MEASURED = _wires(_system(1), "plant", "controller")  # plant outputs that are controller inputs
COMMANDS = _wires(_system(1), "controller", "plant")  # controller outputs that are plant inputs
CASES = {n: _case(n) for n in (1, 2)}
# The environment as a component (case1_ocean.toml): what the ocean reads and what it gives.
_OCEAN_SYSTEM = _system("1_ocean")
POSE = _wires(_OCEAN_SYSTEM, "plant", "ocean")  # plant outputs that are ocean inputs
ENVIRONMENT = _wires(_OCEAN_SYSTEM, "ocean", "plant")  # ocean outputs that are plant inputs
# The plant's built-in environment the ocean replaces.
BUILT_IN_OFF = {k: v for i in _OCEAN_SYSTEM["instance"] if i["name"] == "plant"
                for k, v in i["parameters"].items() if k.startswith("enable_")}


class Unit:
    """One FMU instance with name-based access."""

    def __init__(self, path, name):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)

    def refs(self, names):
        return [self.vr[n] for n in names]

    def set_start(self, values):
        for n, x in values.items():
            t = self.types[n]
            if t == "Real":
                self.fmu.setReal([self.vr[n]], [float(x)])
            elif t == "Integer":
                self.fmu.setInteger([self.vr[n]], [int(x)])
            elif t == "Boolean":
                self.fmu.setBoolean([self.vr[n]], [bool(x)])
            else:
                raise ValueError(f"cannot set {n} of type {t}")


def run(plant_path=None, controller_path=None, case=1, algorithm=1, step=0.002, stop=None,
        plant_start=None, controller_start=None, record=None, reference=None,
        ocean_path=None, ocean_start=None):
    """Run one case; return a dict of numpy arrays (time first) and the wall time in seconds.

    `plant_path` and `controller_path` default to the FMUs in the repository's out/; relative paths
    that do not exist from the current folder are taken from the repository root (any folder works).

    `reference`, if given, is a function of time returning a dict of controller inputs (for example
    x_ref, y_ref, z_ref, yaw_ref and the feed-forward vx_ref .. az_ref of a guidance model, with
    `trajectory = 0`); they are set before each controller step, at that step's start time.

    `ocean_path`, if given, adds the HauvOcean FMU (parameters `ocean_start`) as the plant's
    environment, wired as `examples/systems/case1_ocean.toml` wires it: the plant's built-in wind,
    current and waves off, and the order ocean -> controller -> plant. Record its outputs with
    `record["ocean"]` (returned as "ocean.<name>").
    """
    trajectory, p0, duration = CASES[case]
    stop = duration if stop is None else stop
    plant_path = _fmu(plant_path, "HauvPlant.fmu")
    controller_path = _fmu(controller_path, "HauvController.fmu")
    if ocean_path is not None:
        ocean_path = _fmu(ocean_path, "HauvOcean.fmu")
    plant = Unit(plant_path, "plant")
    ctrl = Unit(controller_path, "controller")
    record = record or {
        "plant": ["x", "y", "z", "q0", "q1", "q2", "q3", "roll", "pitch", "yaw", "submersion",
                  "ax", "ay", "az", "dwx", "dwy", "dwz"],
        "controller": COMMANDS + ["x_des", "y_des", "z_des", "roll_des", "pitch_des", "yaw_des",
                                  "q0_des", "q1_des", "q2_des", "q3_des", "e_x", "e_y", "e_z",
                                  "qe0", "qe1", "qe2", "qe3", "d_hat_p_x", "d_hat_p_y", "d_hat_p_z",
                                  "d_hat_w_x", "d_hat_w_y", "d_hat_w_z", "rho_hat_x", "rho_hat_y",
                                  "rho_hat_z", "eta_p_x", "eta_p_y", "eta_p_z", "eta_q_x", "eta_q_y",
                                  "eta_q_z", "a_nom_x", "a_nom_y", "a_nom_z", "dw_nom_x", "dw_nom_y",
                                  "dw_nom_z"],
    }
    ocean = Unit(ocean_path, "ocean") if ocean_path is not None else None
    units = [plant, ctrl] + ([ocean] if ocean else [])
    t0 = time.perf_counter()
    for u in units:
        u.fmu.instantiate()
        u.fmu.setupExperiment(startTime=0.0, stopTime=stop)
    if ocean:
        plant.set_start(BUILT_IN_OFF)
        ocean.set_start(ocean_start or {})
    plant.set_start({**p0, **(plant_start or {})})
    ctrl.set_start({"algorithm": algorithm, "trajectory": trajectory, **(controller_start or {})})
    if reference is not None:
        ctrl.set_start(reference(0.0))
    for u in units:
        u.fmu.enterInitializationMode()
    meas_p, meas_c = plant.refs(MEASURED), ctrl.refs(MEASURED)
    cmd_c, cmd_p = ctrl.refs(COMMANDS), plant.refs(COMMANDS)
    if ocean:
        pose_p, pose_o = plant.refs(POSE), ocean.refs(POSE)
        env_o, env_p = ocean.refs(ENVIRONMENT), plant.refs(ENVIRONMENT)

    def environment():
        # The ocean sees the plant's pose now and gives the loads the plant holds over the step.
        if ocean:
            ocean.fmu.setReal(pose_o, plant.fmu.getReal(pose_p))

    def environment_to_plant():
        if ocean:
            plant.fmu.setReal(env_p, ocean.fmu.getReal(env_o))

    # Initial values flow once, in the stepping order.
    environment()
    environment_to_plant()
    ctrl.fmu.setReal(meas_c, plant.fmu.getReal(meas_p))
    plant.fmu.setReal(cmd_p, ctrl.fmu.getReal(cmd_c))
    for u in units:
        u.fmu.exitInitializationMode()
    rec_p, rec_c = plant.refs(record["plant"]), ctrl.refs(record["controller"])
    rec_o = ocean.refs(record.get("ocean", [])) if ocean else []

    def sample(t):
        return [t] + plant.fmu.getReal(rec_p) + ctrl.fmu.getReal(rec_c) + (ocean.fmu.getReal(rec_o) if rec_o else [])
    n = int(round(stop / step))
    # Time in whole nanoseconds, as libcosim and the Rust master count it: t_k = k * step_ns / 1e9.
    step_ns = int(round(step * 1e9))
    # Row k holds every output at t_k = k * step once both instances reached it: the plant's state at
    # t_k and the controller's command computed at t_(k-1) and held over [t_(k-1), t_k] (row 0: the
    # initial values).
    rows = [sample(0.0)]
    for k in range(n):
        t = k * step_ns / 1e9
        h = (k + 1) * step_ns / 1e9 - t  # the step as the difference of tick times, like libcosim
        if ocean:
            environment()
            ocean.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            environment_to_plant()
        ctrl.fmu.setReal(meas_c, plant.fmu.getReal(meas_p))
        if reference is not None:
            ref = reference(t)
            ctrl.fmu.setReal(ctrl.refs(ref), list(ref.values()))
        ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        plant.fmu.setReal(cmd_p, ctrl.fmu.getReal(cmd_c))
        plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        rows.append(sample((k + 1) * step_ns / 1e9))
    for u in units:
        u.fmu.terminate()
        u.fmu.freeInstance()
    wall = time.perf_counter() - t0
    data = np.array(rows)
    names = ["time"] + record["plant"] + record["controller"] + [f"ocean.{n}" for n in (record.get("ocean", []) if ocean else [])]
    return {nm: data[:, i] for i, nm in enumerate(names)}, wall


def write_csv(path, res):
    names = list(res)
    data = np.column_stack([res[n] for n in names])
    header = ",".join(f'"{n}"' for n in names)
    np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.17g")


def rms_after(res, t0=5.0):
    m = res["time"] > t0
    return [float(np.sqrt(np.mean(res[f"e_{a}"][m] ** 2))) for a in "xyz"]
