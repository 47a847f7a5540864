"""The master as a Python package (hauv_cosim) against the cosim CLI, and Parquet output."""
import inspect
import pathlib
import re
import threading
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

import hauv_cosim
from hauv_cosim import CosimError, System, _native

from conftest import ROOT
from test_cosim import cosim, read_csv

SYSTEMS = ROOT / "examples" / "systems"


def same_bits(a, b):
    """Bit for bit: the same shape and the same 64-bit patterns (so -0.0 != 0.0, NaN == NaN)."""
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))


@pytest.mark.parametrize("algorithm", [name for name, _ in hauv_cosim.algorithms()])
@pytest.mark.parametrize("case", [1, 2])
def test_the_python_api_gives_the_cli_numbers_bit_for_bit(tmp_path, case, algorithm):
    out = tmp_path / "cli.csv"
    cosim("run", SYSTEMS / f"case{case}.toml", "--algorithm", algorithm, "--stop", 6, "--output", out)
    cli = read_csv(out)
    run = System(SYSTEMS / f"case{case}.toml", algorithm=algorithm).run(stop=6)
    assert run.columns == list(cli)[1:]
    assert same_bits(run.time, cli["time"])
    for c in run.columns:
        assert same_bits(run[c], cli[c]), c
    assert run.rows == len(cli["time"]) == 3001 and run.end_time == 6.0
    assert run.counts["plant"][0] == 3000, "3000 doStep calls of the plant"


def test_a_model_exchange_instance_runs_from_its_system_file_as_in_the_cli(tmp_path):
    """A system file that asks for the ME plant runs through the package unchanged in use: the
    CLI's numbers bit for bit, and the solver's work in ``run.solvers``."""
    text = (SYSTEMS / "case1.toml").read_text().replace(
        'fmu = "../../out/HauvPlant.fmu"', 'fmu = "../../out/HauvPlant.fmu"\ninterface = "me"')
    assert 'interface = "me"' in text
    system = tmp_path / "case1_me.toml"
    system.write_text(text.replace('"../../out/', f'"{ROOT / "out"}/'))
    out = tmp_path / "cli.csv"
    cosim("run", system, "--stop", 2, "--output", out)
    cli = read_csv(out)
    run = System(system).run(stop=2)
    for c in run.columns:
        assert same_bits(run[c], cli[c]), c
    assert run.counts["plant"][0] == 0, "no doStep of an ME instance"
    st = run.solvers["plant"]
    assert set(run.solvers) == {"plant"}
    assert st["steps"] > 0 and st["rhs"] >= st["steps"] and st["jacobians"] > 0, st
    assert st["starts"] == 1000 and st["time_events"] == 20, st


def test_overrides_of_the_constructor_and_of_a_run_are_the_clis(tmp_path):
    out = tmp_path / "cli.csv"
    cosim("run", SYSTEMS / "case2.toml", "--set", "plant.seed=9", "--set", "controller.algorithm=3",
          "--all-outputs", "--stop", 2, "--output", out)
    cli = read_csv(out)
    # The same overrides three ways: in the constructor, per run as a dict, per run as strings.
    a = System(SYSTEMS / "case2.toml", set=["plant.seed=9", "controller.algorithm=3"], all_outputs=True, stop=2).run()
    b = System(SYSTEMS / "case2.toml").run(stop=2, all_outputs=True, set={"plant.seed": 9, "controller.algorithm": 3})
    s = System(SYSTEMS / "case2.toml")
    s.set("plant.seed=9")
    assert s.parameters()["plant"]["seed"] == 9
    c = s.run(stop=2, all_outputs=True, set=["controller.algorithm=3"])
    for r in (a, b, c):
        assert r.columns == list(cli)[1:] and len(r.columns) > 70, "every output"
        assert all(same_bits(r[k], cli[k]) for k in cli)
    # A run's overrides leave the system as it was.
    assert s.parameters()["controller"]["algorithm"] == 1 and s.stop == 30.0


def test_an_ssp_runs_as_in_the_cli(tmp_path):
    ssp = ROOT / "out" / "HauvSystem.ssp"
    out = tmp_path / "cli.csv"
    cosim("run", ssp, "--stop", 1, "--output", out)
    cli = read_csv(out)
    s = System(ssp, stop=1)
    assert s.step == 0.002 and sorted(s.instances) == ["controller", "plant"]
    r = s.run()
    assert all(same_bits(r[k], cli[k]) for k in cli)


def test_a_system_runs_again_and_concurrently_with_the_same_numbers():
    s = System(SYSTEMS / "case1.toml", stop=3)
    first = s.run(set={"plant.seed": 4})
    runs = [None, None]

    def go(k):
        runs[k] = s.run(set={"plant.seed": 4})

    threads = [threading.Thread(target=go, args=(k,)) for k in range(2)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    for r in runs:
        assert same_bits(r.values, first.values) and same_bits(r.time, first.time)


def test_the_gil_is_released_while_a_run_steps():
    """Another Python thread keeps running while a run steps: the largest gap between its ticks is
    a small part of the run (with the GIL held, one gap would be the whole run). What is timed is
    the native run (`run_raw`); turning its recording into arrays (`Run`) copies it with the GIL
    held, 92 MB here, which under a loaded suite took up to 0.8 s and is not the stepping."""
    s = System(SYSTEMS / "case1.toml")
    ticks, stop = [], threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.05)
    t0 = time.perf_counter()
    raw = s.run_raw(stop=1000)
    t1 = time.perf_counter()
    stop.set()
    t.join()
    r = hauv_cosim.Run(raw)
    during = [x for x in ticks if t0 <= x <= t1]
    gaps = np.diff([t0, *during, t1])
    assert r.end_time == 1000.0 and t1 - t0 > 0.2, "a run long enough to tell"
    assert len(during) > 20 and gaps.max() < 0.25 * (t1 - t0), (len(during), gaps.max(), t1 - t0)


def test_python_and_the_cli_read_the_schemes_from_one_registry():
    """hauv_cosim.algorithms() is what `cosim algorithms` lists, the default first; an unknown name
    is refused by both with the same message, which lists the registered names."""
    names = [n for n, _ in hauv_cosim.algorithms()]
    listed = cosim("algorithms").stdout.splitlines()
    assert [line.split()[0] for line in listed] == names
    assert [line.split(None, 1)[1] for line in listed] == [d for _, d in hauv_cosim.algorithms()]
    assert names[0] == System(SYSTEMS / "case1.toml").algorithm == "gauss-seidel"
    assert {"jacobi", "gauss-seidel-reverse"} <= set(names)
    r = cosim("run", SYSTEMS / "case1.toml", "--algorithm", "sequential", check=False)
    with pytest.raises(CosimError) as e:
        System(SYSTEMS / "case1.toml", algorithm="sequential")
    assert r.returncode == 2 and r.stderr.strip() == f"cosim: error: {e.value}"
    assert str(e.value).endswith("the registered schemes are " + ", ".join(names))


def test_errors_are_python_exceptions_with_the_clis_message(tmp_path):
    r = cosim("run", SYSTEMS / "case1.toml", "--set", "plant.nope=1", check=False)
    with pytest.raises(CosimError) as e:
        System(SYSTEMS / "case1.toml").run(set={"plant.nope": 1})
    assert r.returncode == 2 and r.stderr.strip() == f"cosim: error: {e.value}"
    assert e.value.exit_code == 2 and e.value.kind == "system" and e.value.run is None
    with pytest.raises(CosimError, match=r"nothere\.toml") as e:
        System(tmp_path / "nothere.toml")
    assert e.value.kind == "description" and e.value.exit_code == 4
    with pytest.raises(CosimError, match="unknown coupling scheme \"sequential\""):
        System(SYSTEMS / "case1.toml", algorithm="sequential")
    with pytest.raises(CosimError, match="below the declared min 0"):
        System(SYSTEMS / "case1.toml").run(set=["plant.seed=-1"])


def test_an_fmu_error_names_instance_function_time_and_status_and_keeps_the_rows(tmp_path):
    system = tmp_path / "faulty.toml"
    system.write_text(
        "stop = 1.0\nstep = 0.1\n"
        f"[[instance]]\nname = \"osc\"\nfmu = \"{ROOT / 'out' / 'Oscillator.fmu'}\"\nparameters = {{ fault = 4 }}\n"
    )
    r = cosim("run", system, "--output", tmp_path / "cli.csv", check=False)
    with pytest.raises(CosimError) as e:
        System(system).run()
    err = e.value
    assert r.returncode == 6 and r.stderr.strip() == f"cosim: error: {err}"
    assert (err.kind, err.instance, err.function, err.time, err.status) == ("fmi", "osc", "fmi2DoStep", 0.0, "fmi2Error")
    assert "fault injection: error at t = 0" in err.fmu_message
    assert isinstance(err.run, hauv_cosim.Run) and err.run.rows == 1 and err.run.time.tolist() == [0.0]
    assert err.exit_code == 6


def test_a_timeout_stops_the_run_with_the_rows_so_far():
    with pytest.raises(CosimError, match="wall-clock limit") as e:
        System(SYSTEMS / "case1.toml").run(stop=1e6, timeout=0.2)
    assert e.value.kind == "deadline" and e.value.exit_code == 3
    assert 1 < e.value.run.rows and e.value.run.end_time == e.value.time < 1e6


def test_the_run_object_and_help():
    r = hauv_cosim.run(SYSTEMS / "case2.toml", stop=0.1)
    df = r.to_pandas()
    assert list(df.columns) == ["time", *r.columns] and len(df) == r.rows == 51
    assert same_bits(df["plant.z"].to_numpy(), r["plant.z"]) and "plant.z" in r and "nope" not in r
    with pytest.raises(KeyError, match="'plant.nope' is not recorded; recorded: plant.x"):
        r["plant.nope"]
    assert re.fullmatch(r"Run\(51 rows to t = 0\.1 s, 22 columns, .* s wall\)", repr(r))
    assert "GIL" in System.run.__doc__ and "Parquet" in System.run.__doc__
    assert "instance" in CosimError.__doc__ and "exit_code" in CosimError.__doc__
    assert hauv_cosim.__version__ == _native.__version__


def test_the_type_stubs_name_what_the_module_has():
    stub = (pathlib.Path(_native.__file__).parent / "_native.pyi").read_text()
    declared = set(re.findall(r"^(?:class|def) (\w+)", stub, re.M)) | {"__version__"}
    public = {n for n in dir(_native) if not n.startswith("_") or n == "__version__"}
    assert declared == public, (declared ^ public)
    for cls in ("System", "RawRun"):
        block = re.split(r"\n(?:class|def) ", stub.split(f"class {cls}")[1])[0]
        members = set(re.findall(r"def (\w+)\(|^    (\w+):", block, re.M))
        names = {a or b for a, b in members} - {"__new__"}
        have = {n for n in dir(getattr(_native, cls)) if not n.startswith("_")}
        assert names == have, (cls, names ^ have)


def test_the_type_stubs_give_the_modules_signatures():
    """Every function and method of the stub has the parameters, in order and of the same kind
    (positional or keyword-only), of the compiled one."""
    import ast

    tree = ast.parse((pathlib.Path(_native.__file__).parent / "_native.pyi").read_text())

    def stub_params(f):
        a = f.args
        return [(x.arg, "kw" if x in a.kwonlyargs else "pos") for x in [*a.posonlyargs, *a.args, *a.kwonlyargs]
                if x.arg not in ("self", "cls")]

    def real_params(obj):
        kinds = {inspect.Parameter.KEYWORD_ONLY: "kw"}
        return [(n, kinds.get(p.kind, "pos")) for n, p in inspect.signature(obj).parameters.items()
                if n not in ("self", "cls")]

    checked = 0
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            assert stub_params(node) == real_params(getattr(_native, node.name)), node.name
            checked += 1
        elif isinstance(node, ast.ClassDef):
            cls = getattr(_native, node.name)
            for f in node.body:
                if not isinstance(f, ast.FunctionDef) or any(getattr(d, "id", "") == "property" for d in f.decorator_list):
                    continue
                real = cls if f.name == "__new__" else getattr(cls, f.name)
                assert stub_params(f) == real_params(real), f"{node.name}.{f.name}"
                checked += 1
    assert checked == 12, "every function and method of the stub"


def test_a_system_runs_after_the_working_folder_changed(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    s = System("examples/systems/case2.toml", stop=0.5)
    assert all(p.is_absolute() for p in s.fmus().values())
    monkeypatch.chdir(tmp_path)
    assert s.run().rows == 251


def test_output_makes_its_folder_and_a_bad_timeout_is_an_error(tmp_path):
    out = tmp_path / "a" / "b" / "run.csv"
    r = System(SYSTEMS / "case2.toml").run(stop=0.1, output=out)
    assert out.read_text().count("\n") == r.rows + 1
    assert System(SYSTEMS / "case2.toml").run(stop=0.1, timeout=float("inf")).rows == 51
    with pytest.raises(CosimError, match="is not a number of seconds >= 0"):
        System(SYSTEMS / "case2.toml").run(stop=0.1, timeout=-1)
    r = cosim("run", SYSTEMS / "case2.toml", "--stop", 0.1, "--timeout", "inf", check=False)
    assert r.returncode == 0, r.stderr


def test_parquet_holds_the_columns_and_values_of_the_csv(tmp_path):
    csv_path, parquet_path = tmp_path / "run.csv", tmp_path / "run.parquet"
    for out in (csv_path, parquet_path):
        cosim("run", SYSTEMS / "case1.toml", "--all-outputs", "--stop", 5, "--output", out)
    csv = read_csv(csv_path)
    table = pq.read_table(parquet_path)
    assert table.column_names == list(csv)
    assert all(str(t) == "double" for t in table.schema.types)
    for c in csv:
        assert same_bits(table.column(c).to_numpy(), csv[c]), c
    # The package writes the same file as the CLI.
    py = tmp_path / "py.parquet"
    System(SYSTEMS / "case1.toml").run(stop=5, all_outputs=True, output=py)
    assert pq.read_table(py).equals(table)
    # And the pandas reading a user would do.
    df = pq.read_table(parquet_path).to_pandas()
    assert same_bits(df["plant.z"].to_numpy(), csv["plant.z"])


def test_a_parquet_of_a_failed_run_holds_the_rows_so_far(tmp_path):
    out = tmp_path / "cut.parquet"
    r = cosim("run", SYSTEMS / "case1.toml", "--stop", 1e6, "--timeout", 0.3, "--output", out, check=False)
    assert r.returncode == 3
    t = pq.read_table(out)
    assert t.num_rows > 10 and t.column("time").to_numpy()[0] == 0.0


def test_signatures_are_keyword_only_where_documented():
    sig = inspect.signature(System.run)
    assert all(p.kind is p.KEYWORD_ONLY for n, p in sig.parameters.items() if n != "self")
