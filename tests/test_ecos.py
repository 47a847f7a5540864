"""Ecos (the C++ co-simulation engine, Python package ecospy) as an importer of the packaged HAUV
FMUs and of the system archives the packager writes (out/HauvSystem.ssp, out/HauvOceanSystem.ssp).

What Ecos does, as measured with ecospy 0.7.2, and what the tests below hold it to:

- Coupling: Ecos's fixed-step algorithm is Jacobi (every instance steps from t_n, in parallel, then
  every connection is copied: all outputs read, then all inputs set); it has no Gauss-Seidel
  order. Its runs are therefore compared bit for bit with a plain fmpy Jacobi loop (below), and
  only within a tolerance with the project's Gauss-Seidel loop (examples/hauv_fmpy.py).
- Time: Ecos adds the step to its clock, t_(n+1) = t_n + h in floating point, and passes the FMUs
  that t_n with the constant h. After 25,000 steps of 2 ms its clock reads 50.00000000001514, not
  n * h; the master, libcosim and hauv_fmpy count whole nanoseconds (t_n = n * h_ns / 1e9). The
  Jacobi loop here counts time as Ecos does and so agrees exactly; counting n * h instead moves
  the plant's positions by up to 4.4e-12 m over the 50 s (the controller's trajectory reads t).
- Errors: Ecos goes on stepping when an FMU's fmi2DoStep fails (the instance stays where it was)
  and logs the FMU's message at its debug level only. The tests therefore log at that level,
  assert that no FMU logged an error, and compare every step's values, which a frozen instance
  would not pass.
- SSP parameters: Ecos reads each ParameterBinding's .ssv as a parameter set named by the file's
  ssv:ParameterSet name, applies none of them unless init() is given a name, and applies one name
  per init(), to every instance that has a set of that name. The packager gives every component
  a set named "default" (the system file's values) and one per named parameter set of the system
  file, complete; the tests apply "default", and "case2" for the named set, and check that every
  value of the applied set is then the instance's value.
"""
import functools
import sys
import tomllib
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from conftest import OUT, ROOT

# Only a missing package skips. An ecospy that is installed but cannot load its native library
# (libtbb.so.12 missing: scripts/setup.sh --tests installs libtbb12) raises OSError and fails.
ecospy = pytest.importorskip("ecospy", reason="ecospy is not installed (tests/requirements.txt)")
from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure, SimulationListener  # noqa: E402

sys.path.insert(0, str(ROOT / "examples"))
import hauv_fmpy  # noqa: E402
from hauv_fmpy import Unit  # noqa: E402

SYSTEMS = ROOT / "examples" / "systems"
STEP = 0.002
# The whole of case 1: Ecos runs it in under a second, each fmpy loop in about two.
STOP = 50.0
STEPS = int(round(STOP / STEP))
POSITION = ["x", "y", "z"]
# What an FMU's failed call looks like in Ecos's log (the FMU's logger, at Ecos's debug level).
FMU_ERRORS = ("fmi2Error", "fmi2Fatal")

# Measured with the FMUs of this repository over the 50 s: the largest difference of the plant's
# position between Ecos (Jacobi) and the project's Gauss-Seidel loop was 3.7e-4 m without the
# ocean and 3.6e-4 m with it. Jacobi gives the plant the command computed from the plant's state
# one step earlier (and, with the ocean, the loads from the pose one step earlier); the closed loop
# keeps that lag's effect at a fraction of a millimetre. The bound leaves a margin of under 3x.
JACOBI_VS_GAUSS_SEIDEL = 1e-3


def system(name):
    with open(SYSTEMS / f"{name}.toml", "rb") as f:
        return tomllib.load(f)


def wires(sys_):
    """(source instance, sink instance, variable) of each connection of a system file."""
    return [(c["from"], c["to"], v) for c in sys_["connection"] for v in c["variables"]]


def parameters(sys_):
    """The system file's parameters as one Ecos parameter set: {"instance::name": value}. TOML
    keeps the types (1 an integer, 2.5 a float, false a boolean), which picks ecospy's add_int,
    add_real or add_bool."""
    return {f"{i['name']}::{k}": v for i in sys_["instance"] for k, v in i.get("parameters", {}).items()}


class Recorder(SimulationListener):
    """Reads the given variables after every step, and Ecos's clock."""

    def __init__(self, sim, identifiers):
        self.sim, self.ids = sim, identifiers
        self.rows, self.times = [], []

    def sample(self):
        self.rows.append([self.sim.get_real(i) for i in self.ids])

    def post(self, info):
        self.times.append(info.time)
        self.sample()


def ecos_run(sim, parameter_set=None, steps=STEPS):
    """Initialise `sim`, step it `steps` times, recording the plant's position (row 0 after init);
    return (positions, Ecos's clock after each step)."""
    rec = Recorder(sim, [f"plant::{v}" for v in POSITION])
    sim.add_listener("positions", rec)
    assert sim.init(parameter_set=parameter_set), EcosLib.get_last_error()
    rec.sample()
    sim.step(steps)
    sim.terminate()
    assert len(rec.rows) == steps + 1
    return np.array(rec.rows), np.array(rec.times)


def no_fmu_errors(capfd):
    """Ecos's log so far (it writes to the process's stdout), asserting that no FMU logged an error."""
    out, err = capfd.readouterr()
    log = out + err
    bad = [ln for ln in log.splitlines() if any(e in ln for e in FMU_ERRORS)]
    assert not bad, "an FMU failed in Ecos:\n" + "\n".join(bad[:10])
    return log


@pytest.fixture
def ecos_log(capfd):
    """Ecos logging at its debug level, where it reports an FMU's failed calls; warnings only after."""
    EcosLib.set_log_level("debug")
    yield capfd
    EcosLib.set_log_level("warn")


def ecos_clock(steps):
    """Ecos's clock: the step added to it once per step."""
    t, ts = 0.0, []
    for _ in range(steps):
        t += STEP
        ts.append(t)
    return np.array(ts)


def jacobi_loop(fmus, sys_, steps=STEPS):
    """The system file `sys_` coupled Jacobi in a plain fmpy loop, with Ecos's time: every
    instance steps from t_n with h (t_(n+1) = t_n + h), then every connection's output is read and
    then every input set. Connections are copied once in initialisation mode and once after it
    (which gives Ecos's first rows exactly). Returns the plant's position after init and after each
    step."""
    units = {i["name"]: Unit(fmus[i["name"]], i["name"]) for i in sys_["instance"]}
    for u in units.values():
        u.fmu.instantiate()
        u.fmu.setupExperiment(startTime=0.0)
    for i in sys_["instance"]:
        units[i["name"]].set_start(i.get("parameters", {}))
    for u in units.values():
        u.fmu.enterInitializationMode()
    links = [(units[a], units[a].vr[v], units[b], units[b].vr[v]) for a, b, v in wires(sys_)]

    def copy():
        values = [src.fmu.getReal([vr])[0] for src, vr, _, _ in links]
        for (_, _, dst, vr), x in zip(links, values):
            dst.fmu.setReal([vr], [x])

    copy()
    for u in units.values():
        u.fmu.exitInitializationMode()
    copy()
    plant = units["plant"]
    pos = plant.refs(POSITION)
    rows = [plant.fmu.getReal(pos)]
    t = 0.0
    for _ in range(steps):
        for u in units.values():
            u.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
        t += STEP
        copy()
        rows.append(plant.fmu.getReal(pos))
    for u in units.values():
        u.fmu.terminate()
        u.fmu.freeInstance()
    return np.array(rows)


@functools.cache
def gauss_seidel(plant, controller, ocean=None):
    """The project's plain fmpy loop (Gauss-Seidel, nanosecond ticks): the plant's positions."""
    res, _ = hauv_fmpy.run(plant, controller, case=1, stop=STOP, ocean_path=ocean, record={
        "plant": POSITION, "controller": []})
    return np.column_stack([res[v] for v in POSITION])


def case1_structure(plant_fmu, controller_fmu):
    """Case 1 as an Ecos structure: the instances, connections and parameters of case1.toml."""
    s = system("case1")
    st = EcosSimulationStructure()
    paths = {"plant": plant_fmu, "controller": controller_fmu}
    for i in s["instance"]:
        st.add_model(i["name"], paths[i["name"]])
    for a, b, v in wires(s):
        st.make_real_connection(f"{a}::{v}", f"{b}::{v}")
    assert st.add_parameter_set("case1", parameters(s)), EcosLib.get_last_error()
    return st


def structure_run(plant_fmu, controller_fmu):
    st = case1_structure(plant_fmu, controller_fmu)
    sim = EcosSimulation(step_size=STEP, structure=st)
    try:
        return ecos_run(sim, parameter_set="case1")
    finally:
        sim.free()
        st.free()


def worst(a, b):
    return float(np.max(np.abs(a - b)))


@pytest.mark.importer("Ecos (ecospy)", "HauvPlant", "HauvController")
def test_ecos_runs_case_1_like_a_jacobi_loop(plant_fmu, controller_fmu, ecos_log):
    pos, clock = structure_run(plant_fmu, controller_fmu)
    no_fmu_errors(ecos_log)
    # Ecos's clock is the running sum of the step, not n * h (which it leaves by 1.5e-11 s at 50 s).
    assert np.array_equal(clock, ecos_clock(STEPS))
    assert clock[-1] != STEPS * STEP
    # Bit for bit the plain Jacobi loop with Ecos's communication points and step.
    jac = jacobi_loop({"plant": plant_fmu, "controller": controller_fmu}, system("case1"))
    assert np.array_equal(pos, jac), f"max |Ecos - Jacobi loop| = {worst(pos, jac):.2e} m"
    # Against the project's Gauss-Seidel loop: the first step is the same (both hand the plant the
    # command computed from the initial state), from the second on the coupling differs.
    gs = gauss_seidel(plant_fmu, controller_fmu)
    assert pos.shape == gs.shape
    assert np.array_equal(pos[:2], gs[:2])
    assert not np.array_equal(pos[2], gs[2])
    d = worst(pos, gs)
    print(f"case 1, {STEPS} steps: Ecos = Jacobi loop bit for bit; max |Ecos - Gauss-Seidel| = {d:.2e} m")
    assert d < JACOBI_VS_GAUSS_SEIDEL
    # The vehicle did its climb (the run is not stuck where it started): from z0 = -5.5 into the air.
    assert pos[0, 2] == -5.5 and pos[:, 2].max() > 0


def bound_parameters(ssp, parameter_set):
    """Every parameter value the archive binds to a component in the parameter set of that name
    (its ParameterBindings' ssv files of that ssv:ParameterSet name):
    {(component, parameter): (type, value as written)}."""
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    out = {}
    with zipfile.ZipFile(ssp) as z:
        ssd = ET.fromstring(z.read("SystemStructure.ssd"))
        for comp in ssd.iterfind(".//ssd:Component", ns):
            for binding in comp.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", ns):
                ssv = ET.fromstring(z.read(binding.get("source")))
                if ssv.get("name") != parameter_set:
                    continue
                for p in ssv.iterfind(".//ssv:Parameter", ns):
                    (v,) = list(p)
                    out[(comp.get("name"), p.get("name"))] = (v.tag.split("}")[1], v.get("value"))
    return out


def check_bound_parameters(sim, ssp, parameter_set):
    """After init: each instance's value of each parameter the set binds is the archive's."""
    bound = bound_parameters(ssp, parameter_set)
    assert bound
    for (inst, name), (kind, text) in bound.items():
        ident = f"{inst}::{name}"
        if kind == "Real":
            assert sim.get_real(ident) == float(text), ident
        elif kind == "Integer":
            assert sim.get_integer(ident) == int(text), ident
        elif kind == "Boolean":
            assert sim.get_bool(ident) == (text in ("true", "1")), ident
        else:
            raise AssertionError(f"{ident}: unexpected {kind}")
    return bound


def ssp_run(ssp, steps=STEPS, parameter_set="default"):
    """The archive in Ecos with the named parameter set applied (see the module's docstring)."""
    sim = EcosSimulation(step_size=STEP, ssp_path=str(ssp))
    try:
        rec = Recorder(sim, [f"plant::{v}" for v in POSITION])
        sim.add_listener("positions", rec)
        assert sim.init(parameter_set=parameter_set), EcosLib.get_last_error()
        bound = check_bound_parameters(sim, ssp, parameter_set)
        rec.sample()
        sim.step(steps)
        end = sim.get_time()
        sim.terminate()
    finally:
        sim.free()
    return np.array(rec.rows), np.array(rec.times), end, bound


@pytest.mark.importer("Ecos (ecospy)", "HauvPlant", "HauvController")
def test_ecos_runs_the_system_archive_like_the_structure(plant_fmu, controller_fmu, ecos_log):
    ssp = OUT / "HauvSystem.ssp"
    assert ssp.exists(), "build-fmu writes out/HauvSystem.ssp"
    pos, clock, end, bound = ssp_run(ssp)
    log = no_fmu_errors(ecos_log)
    assert "Parameterset 'default' applied to 2 instances" in log, log
    assert bound[("plant", "z0")] == ("Real", "-5.5")
    assert end == clock[-1] and np.array_equal(clock, ecos_clock(STEPS))
    ref, _ = structure_run(plant_fmu, controller_fmu)
    no_fmu_errors(ecos_log)
    assert np.array_equal(pos, ref), f"max |SSP - structure| = {worst(pos, ref):.2e} m"


@pytest.mark.importer("Ecos (ecospy)", "HauvPlant", "HauvController", "HauvOcean")
def test_ecos_runs_the_ocean_system_archive(plant_fmu, controller_fmu, ocean_fmu, ecos_log):
    ssp = OUT / "HauvOceanSystem.ssp"
    assert ssp.exists(), "build-fmu writes out/HauvOceanSystem.ssp"
    pos, clock, end, bound = ssp_run(ssp)
    no_fmu_errors(ecos_log)
    # The plant's built-in environment is off (the ocean gives it): its booleans were applied.
    assert bound[("plant", "enable_waves")] == ("Boolean", "false")
    assert end == clock[-1] and np.array_equal(clock, ecos_clock(STEPS)) and len(pos) == STEPS + 1
    jac = jacobi_loop({"plant": plant_fmu, "controller": controller_fmu, "ocean": ocean_fmu},
                      system("case1_ocean"))
    assert np.array_equal(pos, jac), f"max |Ecos - Jacobi loop| = {worst(pos, jac):.2e} m"
    # The project's loop with the ocean runs Gauss-Seidel, ocean -> controller -> plant; Ecos's
    # Jacobi also hands the plant the ocean's loads one step late.
    gs = gauss_seidel(plant_fmu, controller_fmu, ocean_fmu)
    d = worst(pos, gs)
    print(f"case 1 with the ocean: Ecos = Jacobi loop bit for bit; max |Ecos - Gauss-Seidel| = {d:.2e} m")
    assert d < JACOBI_VS_GAUSS_SEIDEL


@pytest.mark.importer("Ecos (ecospy)", "HauvPlant", "HauvController")
def test_ecos_applies_a_named_parameter_set_of_the_archive_as_its_system_file_sets_it(
        plant_fmu, controller_fmu, ecos_log):
    """The archive's "case2" set (examples/systems/case1.toml's [parameter_sets.case2]) in Ecos
    equals the Jacobi loop of case2.toml, which sets the same values: the set reached both
    instances, complete."""
    ssp = OUT / "HauvSystem.ssp"
    steps = 2500
    pos, clock, end, bound = ssp_run(ssp, steps=steps, parameter_set="case2")
    log = no_fmu_errors(ecos_log)
    assert "Parameterset 'case2' applied to 2 instances" in log, log
    assert bound[("controller", "trajectory")] == ("Integer", "2")
    assert bound[("plant", "z0")] == ("Real", "-5.2")
    jac = jacobi_loop({"plant": plant_fmu, "controller": controller_fmu}, system("case2"), steps=steps)
    assert np.array_equal(pos, jac), f"max |Ecos case2 - Jacobi loop of case2.toml| = {worst(pos, jac):.2e} m"
