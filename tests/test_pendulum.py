"""The worked example of docs/export-your-own.md (Pendulum) as Model Exchange: fmpy's CVODE on its
derivative against its own Co-Simulation RK4, and what its description declares."""
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

# A large, damped swing under a constant torque, so that sin θ is far from θ.
START = {"theta0": 2.0, "damping": 0.5}
TORQUE = 1.5


def run(path, fmi_type, **kw):
    table = np.array([(0.0, TORQUE), (10.0, TORQUE)], dtype=[("time", np.float64), ("torque", np.float64)])
    return simulate_fmu(str(path), fmi_type=fmi_type, stop_time=10.0, output_interval=0.01,
                        start_values=START, input=table, output=["theta", "omega", "x", "y"], **kw)


def test_the_description_declares_the_states_and_what_depends_on_them(pendulum_fmu):
    md = read_model_description(str(pendulum_fmu))
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "Pendulum"
    assert md.numberOfContinuousStates == 2 and md.numberOfEventIndicators == 0
    assert {v.name: v.derivative.name for v in md.modelVariables if v.derivative} == {
        "der(theta)": "theta", "der(omega)": "omega"}
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.derivatives}
    assert deps == {"der(theta)": ["omega"], "der(omega)": ["omega", "theta", "torque"]}
    outputs = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.outputs}
    assert outputs["x"] == outputs["y"] == ["theta"]


@pytest.mark.importer("fmpy simulate_fmu (ME, CVODE)", "Pendulum")
def test_cvode_on_the_derivative_agrees_with_the_cs_rk4(pendulum_fmu):
    cs = run(pendulum_fmu, "CoSimulation")
    me = run(pendulum_fmu, "ModelExchange", solver="CVode", relative_tolerance=1e-10)
    assert np.allclose(me["time"], cs["time"])
    worst = max(np.max(np.abs(me[c] - cs[c])) for c in ("theta", "omega", "x", "y"))
    print(f"Pendulum, 10 s: max |CVODE ME - RK4 CS| = {worst:.1e}")
    # RK4 at 1 ms is accurate to about 1e-12 here, CVODE to its tolerance.
    assert worst < 1e-6
    # A large swing to both sides (where sin θ is far from θ), not a trivial run.
    assert np.min(cs["theta"]) < -0.9 and np.max(cs["theta"][100:]) > 0.9
