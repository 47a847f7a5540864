"""The master against FMUs that behave like other tools' exports, with fmpy as the
reference: the C FMUs of the test-fmus crate (scripts/test.sh builds them into out/test-fmus).
For each, fmpy's simulate_fmu and the master give the same rows, bit for bit.

fmpy computes communication points as start + n·h, the master (on whole nanoseconds) as libcosim
does, n·h_ns / 1e9; the two agree exactly for steps that are binary fractions (0.125 s) and off the
nanosecond grid (1/30 s), which is what these tests use."""
import csv
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import OUT, ROOT, master_binary

TEST_FMUS = OUT / "test-fmus"


def c_fmu(name):
    """The path of a C test FMU."""
    p = TEST_FMUS / f"{name}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: run `cargo run --release -p test-fmus -- out/test-fmus` first")
    return p


def master(tmp_path, name, text, *args):
    """Run a one-instance system of the FMU through the cosim binary; return (rows, stdout)."""
    system = tmp_path / "system.toml"
    system.write_text(f'{text}\n[[instance]]\nname = "m"\nfmu = "{c_fmu(name)}"\n')
    out = tmp_path / "out.csv"
    r = subprocess.run([str(master_binary()), "run", str(system), "--output", str(out), *map(str, args)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    with open(out) as f:
        rows = list(csv.reader(f))
    names = [h.removeprefix("m.") for h in rows[0]]
    data = np.array([[float(x) for x in row] for row in rows[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}, r.stdout


def assert_same(ours, fmpy_result, names):
    assert len(ours["time"]) == len(fmpy_result), (ours["time"], fmpy_result["time"])
    np.testing.assert_array_equal(ours["time"], fmpy_result["time"])
    for n in names:
        np.testing.assert_array_equal(ours[n], fmpy_result[n].astype(float), err_msg=n)


@pytest.mark.importer("fmpy validate_fmu")
@pytest.mark.parametrize("name", ["Counter", "Alloc", "Feedthrough"])
def test_the_test_fmus_pass_fmpys_validation(name):
    assert validate_fmu(str(c_fmu(name))) == []


@pytest.mark.importer("the master (cosim), C FMUs of other tools' kind", "Counter")
def test_an_fmu_that_ends_its_simulation_ends_both_runs_at_the_same_row(tmp_path):
    ref = simulate_fmu(str(c_fmu("Counter")), stop_time=1.0, output_interval=0.125,
                       output=["clock", "count"])
    ours, stdout = master(tmp_path, "Counter", "stop = 1.0\nstep = 0.125")
    assert list(ref["time"]) == [0, 0.125, 0.25, 0.35]
    assert_same(ours, ref, ["clock", "count"])
    assert 'instance "m" ended the simulation at t = 0.35 s' in stdout


@pytest.mark.importer("the master (cosim), C FMUs of other tools' kind", "Alloc")
def test_memory_callbacks_libm_tolerance_and_a_thirtieth_of_a_second(tmp_path):
    # Alloc refuses to instantiate without memory callbacks, calls libm's fmax without linking
    # libm, reports its tolerance, and steps 1/30 s by default.
    path = c_fmu("Alloc")
    ref = simulate_fmu(str(path), start_values={"u": 2.0}, output=["x", "y", "tolerance"])
    ours, _ = master(tmp_path, "Alloc",
                     "stop = 1.0\nstep = 0.03333333333333333\n", "--set", "m.u=2.0")
    assert_same(ours, ref, ["x", "y", "tolerance"])
    assert ours["tolerance"][-1] == 1e-5
    # A tolerance given to both.
    ref = simulate_fmu(str(path), relative_tolerance=1e-3, output=["tolerance"])
    ours, _ = master(tmp_path, "Alloc", "stop = 1.0\nstep = 0.03333333333333333\n",
                     "--tolerance", "1e-3")
    assert_same(ours, ref, ["tolerance"])


@pytest.mark.importer("the master (cosim), C FMUs of other tools' kind", "Feedthrough")
def test_inputs_from_a_table_equal_fmpys(tmp_path):
    # The cross-check _in.csv format: a time column, one column per input; a jump at 0.25. The
    # table's times are communication points: fmpy shortens steps to land on a table's events, the
    # master keeps its grid (docs/master.md), so only then are the two runs the same.
    table = tmp_path / "in.csv"
    table.write_text("time,r_in,i_in,b_in\n0,0,1,0\n0.25,1,2,1\n0.25,3,2,1\n0.625,-2,7,0\n1,0,5,0\n")
    signals = np.array(
        [(0, 0, 1, False), (0.25, 1, 2, True), (0.25, 3, 2, True), (0.625, -2, 7, False),
         (1, 0, 5, False)],
        dtype=[("time", float), ("r_in", float), ("i_in", np.int32), ("b_in", np.bool_)])
    outputs = ["r_out", "i_out", "b_out"]
    ref = simulate_fmu(str(c_fmu("Feedthrough")), stop_time=1.0, output_interval=0.125,
                       input=signals, output=outputs)
    ours, _ = master(tmp_path, "Feedthrough", "stop = 1.0\nstep = 0.125", "--input", table)
    assert_same(ours, ref, outputs)
    assert ours["i_out"][-1] == 7
