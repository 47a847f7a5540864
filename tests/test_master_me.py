"""The master integrating Model Exchange instances (CVODE) on the packaged FMUs: the HAUV plant as
Model Exchange closed with the Co-Simulation controller in case 1 and case 2 against the
Co-Simulation plant, the error control (halving rtol), the solver's statistics in the run
summary, and single ME FMUs against fmpy's simulate_fmu(fmi_type="ModelExchange") with CVODE.

The ME instance holds its inputs over each communication step, as the CS plant does, so the two
plants differ only by their integrators (RK4 at 1 ms against CVODE's BDF)."""
import csv
import math
import re
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import OUT, ROOT, fmu_path, master_binary

SYSTEMS = ROOT / "examples" / "systems"
STATS = re.compile(r"Model Exchange, CVODE: (\d+) steps \((\d+) rejected\), (\d+) RHS, (\d+) Jacobians")


def run(tmp_path, system, *args, tag="run"):
    """The master on `system` with extra CLI arguments: (rows as a dict of columns, stdout)."""
    out = tmp_path / f"{tag}.csv"
    r = subprocess.run([str(master_binary()), "run", str(system), "--output", str(out), *args],
                       capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    with open(out) as f:
        rows = list(csv.reader(f))
    data = np.array([[float(x) for x in row] for row in rows[1:]])
    return {n: data[:, i] for i, n in enumerate(rows[0])}, r.stdout


def rms_mm(rows):
    return [1e3 * math.sqrt(np.mean(rows[f"controller.e_{a}"] ** 2)) for a in "xyz"]


@pytest.mark.importer("the master (cosim), Model Exchange under CVODE", "HauvPlant", "HauvController")
@pytest.mark.parametrize("case", [1, 2])
def test_the_me_plant_in_the_master_tracks_within_one_percent_of_the_cs_plant(tmp_path, case):
    """examples/systems/case{1,2}_me.toml: the plant as Model Exchange, the rest as case{1,2}.toml."""
    cs, _ = run(tmp_path, SYSTEMS / f"case{case}.toml", tag="cs")
    me, stdout = run(tmp_path, SYSTEMS / f"case{case}_me.toml", tag="me")
    # The same system but for the plant's interface, as --interface plant=me gives it.
    flag, _ = run(tmp_path, SYSTEMS / f"case{case}.toml", "--interface", "plant=me", tag="flag")
    assert all(np.array_equal(me[k], flag[k]) for k in me)
    a, b = rms_mm(cs), rms_mm(me)
    worst = max(abs(x - y) / x for x, y in zip(a, b))
    print(f"case {case}: RMS e_x, e_y, e_z {a} (CS plant) against {b} (ME plant): {worst:.1e} relative")
    # Measured: 1.6e-5 (case 1) and 4.9e-5 (case 2) relative.
    assert worst < 0.01
    # The run summary reports the solver's work; a sampled controller restarts it every step.
    m = STATS.search(stdout)
    assert m, stdout
    steps, rejected, rhs, jacobians = map(int, m.groups())
    n_steps = {1: 25_000, 2: 15_000}[case]
    assert steps >= n_steps and rhs >= steps and 0 < jacobians and rejected < steps, m.group(0)
    assert f"{n_steps} starts" in stdout, stdout
    assert "plant: 0 doStep" in stdout, stdout


@pytest.mark.importer("the master (cosim), Model Exchange under CVODE", "HauvPlant", "HauvController")
@pytest.mark.parametrize("case", [1, 2])
def test_halving_rtol_moves_the_trajectory_by_less_than_a_tenth_of_a_millimetre(tmp_path, case):
    system = SYSTEMS / f"case{case}.toml"
    coarse, _ = run(tmp_path, system, "--interface", "plant=me", "--solver", "plant.rtol=1e-6",
                    tag="coarse")
    fine, _ = run(tmp_path, system, "--interface", "plant=me", "--solver", "plant.rtol=5e-7",
                  tag="fine")
    moved = max(np.max(np.abs(coarse[f"plant.{a}"] - fine[f"plant.{a}"])) for a in "xyz")
    print(f"case {case}: rtol 1e-6 -> 5e-7 moves the position by at most {moved:.2e} m")
    # Measured: 3.0e-5 m (case 1), 4.6e-5 m (case 2). Without error control (a fixed step) the
    # two runs would be the same.
    assert 0 < moved < 1e-4


def fmpy_me(path, stop, step, outputs, rtol=1e-8):
    return simulate_fmu(str(path), fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                        stop_time=stop, output_interval=step, output=outputs)


@pytest.mark.importer("the master (cosim), Model Exchange under CVODE", "Pendulum")
def test_the_pendulum_as_me_in_the_master_agrees_with_fmpys_cvode(tmp_path):
    ref = fmpy_me(fmu_path("Pendulum"), 10.0, 0.01, ["theta", "omega"])
    ours, stdout = run(tmp_path, fmu_path("Pendulum"), "--interface", "me", "--solver", "rtol=1e-8",
                       "--stop", "10", "--step", "0.01")
    assert len(ours["time"]) == len(ref)
    for n in ["theta", "omega"]:
        worst = np.max(np.abs(ours[f"Pendulum.{n}"] - ref[n]))
        print(f"Pendulum.{n}: the master's CVODE against fmpy's, largest difference {worst:.1e}")
        assert worst < 1e-5, n
    assert "Pendulum: 0 doStep" in stdout


TEST_FMUS = OUT / "test-fmus"


@pytest.mark.importer("the master (cosim), Model Exchange under CVODE", "BouncingBall", "Timer", "Stiff")
@pytest.mark.parametrize("name,stop,step,outputs,tol", [
    ("BouncingBall", 2.4, 0.01, ["h", "v"], 1e-4),
    ("Timer", 1.0, 0.03, ["x", "u"], 1e-9),
    ("Stiff", 1.0, 0.01, ["x1", "x2"], 1e-6),
])
def test_me_test_fmus_in_the_master_agree_with_fmpys_cvode(tmp_path, name, stop, step, outputs, tol):
    """fmpy's ME loop (CVODE, its own event handling) and the master's on the C test FMUs that are
    Model Exchange only, at the communication points (fmpy also records a row on each side of
    every event: two per bounce, two at the switch). The bouncing ball's tolerance is looser: near a bounce the two solvers'
    event times differ by their error (1e-8 s here), and v jumps there."""
    path = TEST_FMUS / f"{name}.fmu"
    assert path.exists(), "scripts/test.sh builds out/test-fmus"
    ref = fmpy_me(path, stop, step, outputs)
    ours, _ = run(tmp_path, path, "--solver", "rtol=1e-8", "--interface", "me", "--stop", str(stop),
                  "--step", str(step))
    # fmpy adds a row before and after each event; at a grid point the row after it counts.
    t_ref = ref["time"]
    at = [int(np.nonzero(np.abs(t_ref - t) < 1e-9)[0][-1]) for t in ours["time"]]
    assert len(at) == len(ours["time"]) and len(set(at)) == len(at)
    extra = len(ref) - len(at)
    assert extra == {"BouncingBall": 16, "Timer": 2, "Stiff": 0}[name], extra
    for n in outputs:
        a, b = ours[f"{name}.{n}"], ref[n][at]
        worst = np.max(np.abs(a - b))
        print(f"{name}.{n}: the master's CVODE against fmpy's, largest difference {worst:.1e}")
        assert worst < tol, n
