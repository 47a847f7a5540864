"""The master with FMI 3.0 FMUs beside FMI 2.0 ones: build-fmu writes an FMI 3.0 twin of every FMU
to out/fmi3/ (the same binary, an FMI 3.0 description and platform folder), and a system whose
instances use the twins, some or all, must give the all-FMI-2.0 run's CSV byte for byte, from the
command line and from the Python package."""
import pathlib
import re

import pytest

from conftest import OUT, ROOT
from test_cosim import cosim, read_csv

SYSTEMS = ROOT / "examples" / "systems"


def fmi3_path(model_identifier: str) -> pathlib.Path:
    p = OUT / "fmi3" / f"{model_identifier}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: run `cargo run --release -p build-fmu -- --out out ...` first")
    return p


def variant(tmp_path, name, system, fmi3=()):
    """`system` with its FMU paths made absolute, the FMUs of the model identifiers in `fmi3`
    replaced by their FMI 3.0 twins; written to tmp_path/name.toml."""
    text = system.read_text()
    paths = re.findall(r'fmu = "\.\./\.\./out/(\w+)\.fmu"', text)
    assert paths, system
    for m in fmi3:
        assert m in paths, (m, paths)
    for m in paths:
        p = fmi3_path(m) if m in fmi3 else OUT / f"{m}.fmu"
        text = text.replace(f'fmu = "../../out/{m}.fmu"', f'fmu = "{p.as_posix()}"')
    out = tmp_path / f"{name}.toml"
    out.write_text(text)
    return out


def run_csv(system, out):
    r = cosim("run", system, "--output", out)
    return out.read_bytes(), r.stdout


CASES = {
    "case1": ("case1.toml", {"plant_fmi3": ["HauvPlant"],
                             "controller_fmi3": ["HauvController"],
                             "all_fmi3": ["HauvPlant", "HauvController"]}),
    "case1_ocean": ("case1_ocean.toml", {"all_fmi3": ["HauvOcean", "HauvController", "HauvPlant"],
                                         "ocean_fmi3": ["HauvOcean"]}),
}


@pytest.mark.parametrize("case,mix", [(c, m) for c, (_, mixes) in CASES.items() for m in mixes])
def test_fmi3_twins_give_the_fmi2_run_byte_for_byte(plant_fmu, controller_fmu, ocean_fmu, tmp_path, case, mix):
    file, mixes = CASES[case]
    reference, _ = run_csv(variant(tmp_path, "fmi2", SYSTEMS / file), tmp_path / "fmi2.csv")
    system = variant(tmp_path, mix, SYSTEMS / file, mixes[mix])
    r = cosim("check", system)
    assert r.stdout.rstrip().endswith(": OK"), r.stdout
    got, stdout = run_csv(system, tmp_path / f"{mix}.csv")
    rows = reference.count(b"\n")
    assert rows == 25002, rows  # the header and 50 s of 2 ms steps, from t = 0
    assert got == reference, f"{case} with {mixes[mix]} as FMI 3.0 differs from the FMI 2.0 run"
    print(f"{case}, {mix}: {rows - 1} rows byte-identical to the all-FMI-2.0 run")


def test_an_fmi3_fmu_runs_on_its_own_as_its_fmi2_twin(oscillator_fmu, tmp_path):
    """A lone FMU (its DefaultExperiment, every output), the --fmu override, --set and sweeps."""
    a = cosim("run", oscillator_fmu, "--set", "Oscillator.damping_on=false", "--set", "Oscillator.c=0.5",
              "--output", tmp_path / "a.csv")
    b = cosim("run", fmi3_path("Oscillator"), "--set", "Oscillator.damping_on=false", "--set", "Oscillator.c=0.5",
              "--output", tmp_path / "b.csv")
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes(), (a.stdout, b.stdout)
    system = variant(tmp_path, "case1", SYSTEMS / "case1.toml")
    c = cosim("run", system, "--fmu", f"plant={fmi3_path('HauvPlant')}", "--stop", 2, "--output", tmp_path / "c.csv")
    d = cosim("run", system, "--stop", 2, "--output", tmp_path / "d.csv")
    assert (tmp_path / "c.csv").read_bytes() == (tmp_path / "d.csv").read_bytes(), (c.stdout, d.stdout)
    # A sweep: each run's CSV as the FMI 2.0 sweep's.
    mixed = variant(tmp_path, "mixed", SYSTEMS / "case1.toml", ["HauvPlant"])
    for s, d in [(system, "sweep2"), (mixed, "sweep3")]:
        cosim("sweep", s, "--vary", "controller.algorithm=1,3", "--stop", 2, "--out-dir", tmp_path / d)
    for k in (0, 1):
        a, b = (tmp_path / d / f"run_{k}.csv" for d in ("sweep2", "sweep3"))
        assert a.read_bytes() == b.read_bytes(), k


def test_an_fmi3_fmu_as_model_exchange_is_refused_with_a_reason(tmp_path):
    text = variant(tmp_path, "plain", SYSTEMS / "case1.toml", ["HauvPlant"]).read_text()
    system = tmp_path / "me.toml"
    system.write_text(text.replace('name = "plant"', 'name = "plant"\ninterface = "me"'))
    r = cosim("check", system, check=False)
    assert r.returncode != 0
    assert "FMI 3.0" in r.stderr and "Model Exchange" in r.stderr, r.stderr


def test_the_python_package_runs_fmi3_twins_as_the_cli(tmp_path):
    hauv_cosim = pytest.importorskip("hauv_cosim")
    import numpy as np
    system = variant(tmp_path, "all_fmi3", SYSTEMS / "case1.toml", ["HauvPlant", "HauvController"])
    cosim("run", system, "--stop", 4, "--output", tmp_path / "cli.csv")
    data = read_csv(tmp_path / "cli.csv")
    run = hauv_cosim.System(system).run(stop=4)
    assert run.rows == len(data["time"]) == 2001
    for c in run.columns:
        a = np.ascontiguousarray(run[c], dtype=np.float64)
        b = np.ascontiguousarray(data[c], dtype=np.float64)
        assert np.array_equal(a.view(np.int64), b.view(np.int64)), c
