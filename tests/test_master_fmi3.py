"""The master with FMI 3.0 FMUs beside FMI 2.0 ones: build-fmu writes an FMI 3.0 twin of every FMU
to out/fmi3/ (the same binary, an FMI 3.0 description and platform folder), and a system whose
instances use the twins, some or all, must give the all-FMI-2.0 run's CSV byte for byte, from the
command line and from the Python package."""
import pathlib
import re

import numpy as np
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


@pytest.mark.importer("the master (cosim), FMI 3.0 C FMUs of other tools' kind", "Ender3")
def test_an_fmi3_fmu_that_ends_its_simulation_ends_the_masters_run_there(tmp_path):
    """Ender3 (C, test-fmus) sets terminateSimulation on the step that reaches end_time = 0.35:
    the master ends the run at lastSuccessfulTime, as for an FMI 2.0 discard with terminated."""
    from test_third_party import master
    ours, stdout = master(tmp_path, "Ender3", "stop = 1.0\nstep = 0.125")
    assert list(ours["time"]) == [0, 0.125, 0.25, 0.35], ours["time"]
    assert list(ours["count"]) == [0, 1, 2, 3]
    assert 'instance "m" ended the simulation at t = 0.35 s' in stdout


@pytest.mark.importer("the master (cosim), FMI 3.0 C FMUs of other tools' kind", "Feedthrough3")
def test_an_fmi3_feedthrough_of_every_type_from_a_table_equals_the_fmi2_ones(tmp_path):
    """Feedthrough3 (FMI 3.0) and Feedthrough (FMI 2.0), two C FMUs of test-fmus written apart, fed
    the same input table by the master: the same outputs (Float64 times the gain, Int32 and
    Boolean through)."""
    from test_third_party import master
    rows = [(0, 0.5, 1, 0), (0.25, 1, 2, 1), (0.625, -2, 7, 0), (1, 0, 5, 0)]
    got = {}
    for name, real in [("Feedthrough", "r"), ("Feedthrough3", "f")]:
        table = tmp_path / f"{name}.csv"
        table.write_text(f"time,{real}_in,i_in,b_in\n" + "".join(f"{t},{x},{i},{b}\n" for t, x, i, b in rows))
        got[name], _ = master(tmp_path, name, "stop = 1.0\nstep = 0.125", "--input", table,
                              "--set", "m.gain=2.5")
    two, three = got["Feedthrough"], got["Feedthrough3"]
    assert len(three["time"]) == 9
    np.testing.assert_array_equal(three["time"], two["time"])
    np.testing.assert_array_equal(three["f_out"], two["r_out"])
    np.testing.assert_array_equal(three["i_out"], two["i_out"])
    np.testing.assert_array_equal(three["b_out"], two["b_out"])
    assert len(set(three["f_out"])) > 3 and set(three["b_out"]) == {0.0, 1.0}


@pytest.mark.importer("the master (cosim), FMI 3.0 C FMUs of other tools' kind", "EarlyReturn3")
def test_an_fmu_that_returns_early_keeps_the_masters_grid(tmp_path):
    """EarlyReturn3 declares mightReturnEarlyFromDoStep, so the master allows early return and
    continues each step that returns at an event (every 0.25 s) to the step's end: the rows are
    the master's grid, and the events are counted as in whole steps."""
    from test_third_party import master
    ours, _ = master(tmp_path, "EarlyReturn3", "stop = 1.0\nstep = 0.2")
    assert list(ours["time"]) == pytest.approx([0, 0.2, 0.4, 0.6, 0.8, 1.0])
    assert list(ours["events"]) == [0, 0, 1, 2, 3, 4]


@pytest.mark.parametrize("archive,parameter_set", [("HauvSystem.ssp", None), ("HauvSystem.ssp", "case2"),
                                                   ("HauvOceanSystem.ssp", "jonswap-hs05-tp4")])
def test_the_ssp_of_the_fmi3_twins_runs_as_the_fmi2_ssp(tmp_path, archive, parameter_set):
    """build-fmu writes the systems of the twins as SSPs beside them (out/fmi3/): the master runs
    each as it runs the FMI 2.0 one, byte for byte, named parameter sets included."""
    args = ["--stop", 5] + (["--parameter-set", parameter_set] if parameter_set else [])
    cosim("run", OUT / archive, *args, "--output", tmp_path / "fmi2.csv")
    cosim("run", OUT / "fmi3" / archive, *args, "--output", tmp_path / "fmi3.csv")
    two, three = (tmp_path / "fmi2.csv").read_bytes(), (tmp_path / "fmi3.csv").read_bytes()
    assert two.count(b"\n") == 2502, two.count(b"\n")
    assert three == two


@pytest.mark.importer("the master (cosim), FMI 3.0 C FMUs of other tools' kind", "Feedthrough3", "EarlyReturn3")
@pytest.mark.parametrize("name,outputs", [("Feedthrough3", ["f_out", "i_out", "b_out"]),
                                          ("EarlyReturn3", ["events", "last_event"])])
def test_the_master_and_fmpy_agree_on_the_fmi3_c_fmus(tmp_path, name, outputs):
    """The same FMI 3.0 C FMU through the master (which continues a step that returns early) and
    through fmpy's simulate_fmu (which does not allow early return), on a grid of 0.125 s; Feedthrough3 with inputs from a
    table whose times are on that grid (fmpy lands its steps on a table's times)."""
    from fmpy import simulate_fmu

    from test_third_party import assert_same, c_fmu, master
    args, kw = [], {}
    if name == "Feedthrough3":
        table = tmp_path / "in.csv"
        table.write_text("time,f_in,i_in,b_in\n0,0.5,1,0\n0.25,1,2,1\n0.25,3,2,1\n0.625,-2,7,0\n1,0,5,0\n")
        signals = np.array([(0, 0.5, 1, False), (0.25, 1, 2, True), (0.25, 3, 2, True),
                            (0.625, -2, 7, False), (1, 0, 5, False)],
                           dtype=[("time", float), ("f_in", float), ("i_in", np.int32), ("b_in", np.bool_)])
        args, kw = ["--input", table], {"input": signals}
    ref = simulate_fmu(str(c_fmu(name)), stop_time=1.0, output_interval=0.125, output=outputs, **kw)
    ours, _ = master(tmp_path, name, "stop = 1.0\nstep = 0.125", *args)
    assert_same(ours, ref, outputs)
