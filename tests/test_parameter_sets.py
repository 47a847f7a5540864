"""Named parameter sets: examples/systems/case1.toml's [parameter_sets.*] and the bindings of
the same names that build-fmu writes into out/HauvSystem.ssp, applied by `--parameter-set` and
the Python package, each equal to the run of the system file that sets the same values."""
import numpy as np
import pytest

from conftest import OUT, ROOT
from test_cosim import cosim, read_csv

SYSTEMS = ROOT / "examples" / "systems"
STOP = 3


def run(tmp_path, name, *args):
    out = tmp_path / f"{name}.csv"
    cosim("run", *args, "--stop", STOP, "--output", out)
    return read_csv(out)


def same(a, b):
    common = [c for c in b if c in a]
    assert len(common) >= 20, common
    for c in common:
        assert np.array_equal(a[c], b[c]), c


@pytest.mark.parametrize("system", [OUT / "HauvSystem.ssp", SYSTEMS / "case1.toml"], ids=["ssp", "toml"])
def test_the_case2_set_runs_as_case2_toml(tmp_path, system):
    named = run(tmp_path, "named", system, "--parameter-set", "case2")
    same(named, run(tmp_path, "case2", SYSTEMS / "case2.toml"))
    # It changed the run: case 1 starts elsewhere.
    assert not np.array_equal(named["plant.x"], run(tmp_path, "case1", system)["plant.x"])


@pytest.mark.parametrize("name, algorithm", [("do-removed", 2), ("baseline", 3)])
def test_a_controller_set_runs_as_the_assignment_it_names(tmp_path, name, algorithm):
    ssp = OUT / "HauvSystem.ssp"
    named = run(tmp_path, "named", ssp, "--parameter-set", name)
    same(named, run(tmp_path, "set", SYSTEMS / "case1.toml", "--set", f"controller.algorithm={algorithm}"))


@pytest.mark.parametrize("name, assignments", [
    ("calm", ["ocean.wave_model=0"]),
    ("jonswap-hs05-tp4", ["ocean.wave_model=2", "ocean.hs=0.5", "ocean.tp=4"]),
    ("jonswap-hs125-tp6", ["ocean.wave_model=2", "ocean.hs=1.25", "ocean.tp=6"]),
])
def test_a_sea_state_set_of_the_ocean_system_runs_as_its_assignments(tmp_path, name, assignments):
    sets = [a for x in assignments for a in ("--set", x)]
    by_hand = run(tmp_path, "set", SYSTEMS / "case1_ocean.toml", *sets)
    for system in [OUT / "HauvOceanSystem.ssp", SYSTEMS / "case1_ocean.toml"]:
        same(run(tmp_path, "named", system, "--parameter-set", name), by_hand)
    assert not np.array_equal(by_hand["plant.x"], run(tmp_path, "plain", SYSTEMS / "case1_ocean.toml")["plant.x"])


def test_the_python_package_takes_a_parameter_set(tmp_path):
    from hauv_cosim import System
    cli = run(tmp_path, "cli", OUT / "HauvSystem.ssp", "--parameter-set", "case2")
    r = System(str(OUT / "HauvSystem.ssp"), parameter_set="case2").run(stop=STOP)
    for c in ["plant.x", "plant.z", "controller.thrust"]:
        assert np.array_equal(r[c], cli[c]), c


def test_an_unknown_set_is_refused_with_the_names_the_system_has(tmp_path):
    for system in [OUT / "HauvSystem.ssp", SYSTEMS / "case1.toml"]:
        r = cosim("run", system, "--parameter-set", "case3", "--output", tmp_path / "x.csv", check=False)
        assert r.returncode == 2, (system, r.returncode, r.stderr)
        assert 'no parameter set "case3"' in r.stderr and "case2" in r.stderr and "baseline" in r.stderr, r.stderr
        assert not (tmp_path / "x.csv").exists()
    # Our own archive names its first set "default": a run without a set prints no note.
    r = cosim("check", OUT / "HauvSystem.ssp")
    assert "note:" not in r.stderr, r.stderr
