"""Swapping a component without editing a copy of the system: a controller written with PythonFMU
(examples/pd_controller.py, built here with `pythonfmu build`) in place of the HAUV controller,
through the CLI (`--fmu controller=...`, libpython loaded by the master itself) and the Python
package (`System(path, fmus=...)`); and `cosim check`'s report of every problem at once."""
import csv
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import ROOT, fmu_path, master_binary

HOVER = ROOT / "examples" / "systems" / "hover.toml"
# The PD controller holds z = 2 m: after 10 s the plant is within this of it (it stays within 3 cm
# all along, while the built-in wind pushes it some metres sideways and tilts it by about 1 degree).
Z_BOUND = 0.05


@pytest.fixture(scope="module")
def pd_fmu(tmp_path_factory) -> pathlib.Path:
    fmu_path("HauvPlant")
    fmu_path("HauvController")
    d = tmp_path_factory.mktemp("pd")
    exe = pathlib.Path(sys.executable).parent / "pythonfmu"
    subprocess.run([str(exe), "build", "-f", str(ROOT / "examples" / "pd_controller.py"), "-d", str(d)],
                   cwd=d, check=True, capture_output=True, timeout=300)
    p = d / "PDController.fmu"
    assert p.is_file()
    return p


def cosim(*args, cwd=ROOT):
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    return subprocess.run([str(master_binary()), *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)


def last_z(rows):
    return float(rows[-1]["plant.z"])


@pytest.mark.importer("the master (cosim), a PythonFMU export", "PDController")
def test_a_pythonfmu_controller_holds_the_altitude_through_the_cli(pd_fmu, tmp_path):
    swap = f"controller={pd_fmu}"
    r = cosim("check", HOVER, "--fmu", swap)
    assert r.returncode == 0, r.stderr
    # The master gave the process the project's libpython, and said so.
    assert "libpython" in r.stderr and "expects a Python host" in r.stderr, r.stderr
    # The HAUV controller's parameters and its z_des record entry are gone, each named.
    for stale in ("parameter value controller.algorithm", "parameter value controller.trajectory",
                  "record entry controller.z_des"):
        assert f"dropped the {stale}" in r.stderr, r.stderr
    out = tmp_path / "hover.csv"
    r = cosim("run", HOVER, "--fmu", swap, "-o", out)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(out.open()))
    assert float(rows[-1]["time"]) == pytest.approx(10.0)
    assert abs(last_z(rows) - 2.0) < Z_BOUND, last_z(rows)
    assert max(abs(float(x["plant.roll"])) for x in rows) < 0.05
    # From a folder without .venv the master falls back to python3 on PATH (or the system file's
    # workspace): the run still loads the controller.
    r = cosim("check", HOVER, "--fmu", swap, cwd=tmp_path)
    assert r.returncode == 0, r.stderr


@pytest.mark.importer("the master's Python package (hauv_cosim), a PythonFMU export", "PDController")
def test_the_same_swap_through_the_python_package(pd_fmu):
    import hauv_cosim

    run = hauv_cosim.System(HOVER, fmus={"controller": pd_fmu}).run()
    assert "controller.z_des" not in run.columns
    assert run.time[-1] == pytest.approx(10.0)
    assert abs(run["plant.z"][-1] - 2.0) < Z_BOUND, run["plant.z"][-1]


def test_preloading_a_missing_library_is_an_error_that_names_it(tmp_path):
    for cmd in ("check", "run"):
        r = cosim(cmd, HOVER, "--preload", "/nonexistent/libhostless.so")
        assert r.returncode != 0
        assert "cannot preload the library /nonexistent/libhostless.so" in r.stderr, r.stderr
    # The system file's own `preload`, a bare name for the dynamic loader, likewise.
    s = tmp_path / "preload.toml"
    s.write_text('preload = ["libhostless.so.9"]\n' + HOVER.read_text().replace("../../out", str(ROOT / "out")))
    r = cosim("check", s)
    assert r.returncode == 2 and "cannot preload the library libhostless.so.9" in r.stderr, r.stderr
    # One that exists loads, and the system checks.
    s.write_text('preload = ["libm.so.6"]\n' + HOVER.read_text().replace("../../out", str(ROOT / "out")))
    r = cosim("check", s, "--preload", "libz.so.1")
    assert r.returncode == 0, r.stderr


THREE_MISTAKES = """\
stop = 1.0
step = 0.01
record = ["plant.z",
  "plant.rol"]

[[instance]]
name = "controller"
fmu = "{out}/HauvController.fmu"

[[instance]]
name = "plant"
fmu = "{out}/HauvPlant.fmu"
parameters = {{ z00 = 2.0 }}

[[connection]]
from = "plant"
to = "controller"
variables = ["x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "wx", "wy", "wz"]

[[connection]]
from = "controller"
to = "plant"
variables = ["thrust", "torque_x", "torque_y", "torque_z"]

[[connection]]
from = "plant.z"
to = "controller.z_reff"
"""


def test_check_reports_every_mistake_with_its_place_and_a_suggestion(tmp_path):
    fmu_path("HauvPlant")
    s = tmp_path / "three.toml"
    s.write_text(THREE_MISTAKES.format(out=ROOT / "out"))
    r = cosim("check", s)
    assert r.returncode == 2, r.stderr
    err = r.stderr
    assert f'{s}:13 (parameter plant.z00): plant' in err and 'did you mean "z0"?' in err, err
    assert f'{s}:4 (record list, plant.rol): plant' in err and 'did you mean "roll"?' in err, err
    assert (f'{s}:27 (connection 18, plant.z -> controller.z_reff): controller' in err
            and 'did you mean "z_ref"?' in err), err
    assert "3 error(s)" in err and err.count("error: ") == 4, err


def test_a_unitless_end_against_newtons_warns_and_strict_refuses_it(pd_fmu):
    r = cosim("check", HOVER, "--fmu", f"controller={pd_fmu}")
    assert r.returncode == 0
    assert ('warning: ' in r.stderr and 'controller.thrust has no unit, plant.thrust has the unit "N"'
            in r.stderr), r.stderr
    r = cosim("check", HOVER, "--fmu", f"controller={pd_fmu}", "--strict")
    assert r.returncode == 2, r.stderr
    assert "--strict refuses warnings" in r.stderr
