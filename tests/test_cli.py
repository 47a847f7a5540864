"""The master's command line as a new user meets it: negative values, an FMU as the system, one
exit code per kind of failure, refused time grids, --progress in a pipe, the sweep's default
folder, hauv-plot and Run.plot, and the fmpy example imported from another folder."""
import csv
import os
import pathlib
import shutil
import struct
import subprocess
import sys
import zipfile

import pytest

from conftest import ROOT, master_binary

SYSTEMS = ROOT / "examples" / "systems"
VENV_BIN = pathlib.Path(sys.executable).parent


def cosim(*args, cwd=ROOT, timeout=600):
    return subprocess.run([str(master_binary()), *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          timeout=timeout)


def header(path):
    with open(path, newline="") as f:
        return next(csv.reader(f))


def rows(path):
    with open(path, newline="") as f:
        r = list(csv.reader(f))
    return r[0], [[float(x) for x in row] for row in r[1:]]


def test_negative_values_reach_the_masters_own_message():
    for opt, value, expect in [("--step", "-0.01", "--step -0.01: the communication step must be a positive"),
                               ("--stop", "-1", "stop = -1 must be a finite time at or after start = 0"),
                               ("--tolerance", "-1e-6", "--tolerance -0.000001: the tolerance must be a positive")]:
        r = cosim("run", SYSTEMS / "case1.toml", opt, value)
        assert r.returncode == 2, (opt, r.stderr)
        assert "unexpected argument" not in r.stderr and r.stderr.startswith("cosim: error: "), r.stderr
        assert expect in r.stderr, r.stderr
    r = cosim("run", SYSTEMS / "case1.toml", "--timeout", "-1")
    assert r.returncode == 2 and "unexpected argument" not in r.stderr and "cosim: error:" in r.stderr, r.stderr


def test_an_fmu_as_the_system_runs_its_default_experiment_and_records_its_outputs(oscillator_fmu, tmp_path):
    from fmpy import read_model_description
    md = read_model_description(str(oscillator_fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    de = md.defaultExperiment
    r = cosim("run", oscillator_fmu, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "Oscillator_out.csv"
    names, data = rows(out)
    assert names == ["time"] + [f"Oscillator.{n}" for n in outputs]
    assert data[0][0] == float(de.startTime or 0) and data[-1][0] == pytest.approx(float(de.stopTime))
    assert data[1][0] - data[0][0] == pytest.approx(float(de.stepSize))
    # --stop and --step override the DefaultExperiment; `check` takes an FMU too.
    r = cosim("run", oscillator_fmu, "--stop", "0.5", "--step", "0.1", "-o", tmp_path / "o.csv", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert [row[0] for row in rows(tmp_path / "o.csv")[1]] == pytest.approx([0, 0.1, 0.2, 0.3, 0.4, 0.5])
    r = cosim("check", oscillator_fmu)
    assert r.returncode == 0 and "1 instances" in r.stdout and r.stdout.strip().endswith("OK"), r.stderr


def _broken_fmu(src, dst):
    """`src` with a modelDescription.xml that is not XML."""
    with zipfile.ZipFile(src) as zi, zipfile.ZipFile(dst, "w") as zo:
        for item in zi.infolist():
            data = zi.read(item)
            zo.writestr(item, b"<fmiModelDescription" if item.filename == "modelDescription.xml" else data)


def test_every_kind_of_failure_has_its_exit_code(oscillator_fmu, tmp_path):
    # 0: a run.
    assert cosim("run", SYSTEMS / "case1.toml", "--stop", "0.1", "-o", tmp_path / "a.csv").returncode == 0
    # 2: usage.
    r = cosim("run", SYSTEMS / "case1.toml", "--no-such-option")
    assert r.returncode == 2, r.stderr
    r = cosim("run", SYSTEMS / "case1.toml", "--set", "plant.nope=1")
    assert r.returncode == 2 and "has no variable \"nope\"" in r.stderr, r.stderr
    # 3: the wall-clock limit.
    r = cosim("run", SYSTEMS / "case1.toml", "--timeout", "0", "-o", tmp_path / "t.csv")
    assert r.returncode == 3 and "wall-clock limit" in r.stderr, r.stderr
    # 4: a missing system file, whatever its kind; an unknown kind; a file of none of the kinds.
    for missing in ["nothere.toml", "nothere.ssp", "nothere.fmu"]:
        r = cosim("run", tmp_path / missing)
        assert r.returncode == 4 and f"cannot read {tmp_path / missing}" in r.stderr, (missing, r.stderr)
    (tmp_path / "case.csv").write_text("time,x\n0,1\n")
    r = cosim("run", tmp_path / "case.csv")
    assert r.returncode == 4 and "unknown kind of system file (.csv)" in r.stderr, r.stderr
    assert "a .toml system file, a .ssp archive or a single .fmu" in r.stderr
    shutil.copy(oscillator_fmu, tmp_path / "renamed.toml")
    r = cosim("run", tmp_path / "renamed.toml")
    assert r.returncode == 4 and "not a TOML system file" in r.stderr and "UTF-8" in r.stderr, r.stderr
    (tmp_path / "text.fmu").write_text("not a zip\n")
    r = cosim("run", tmp_path / "text.fmu")
    assert r.returncode == 4 and "not an FMU" in r.stderr, r.stderr
    (tmp_path / "bad.toml").write_text("stop = 1\n")
    assert cosim("run", tmp_path / "bad.toml").returncode == 4
    # 5: an FMU that fails to load, as the system or named by one.
    _broken_fmu(oscillator_fmu, tmp_path / "broken.fmu")
    r = cosim("run", tmp_path / "broken.fmu")
    assert r.returncode == 5 and "modelDescription.xml" in r.stderr, r.stderr
    (tmp_path / "uses_broken.toml").write_text(
        'stop = 1\nstep = 0.1\n[[instance]]\nname = "osc"\nfmu = "broken.fmu"\n')
    r = cosim("run", tmp_path / "uses_broken.toml")
    assert r.returncode == 5 and "modelDescription.xml" in r.stderr, r.stderr
    # 6: the simulation failed (an FMU returned fmi2Error).
    (tmp_path / "faulty.toml").write_text(
        f'stop = 1.0\nstep = 0.1\n[[instance]]\nname = "osc"\nfmu = "{oscillator_fmu}"\n'
        "parameters = { fault = 4 }\n")
    r = cosim("run", tmp_path / "faulty.toml", "-o", tmp_path / "f.csv")
    assert r.returncode == 6 and "fmi2DoStep" in r.stderr, r.stderr
    # 7: the output cannot be written (its folder would be a file).
    r = cosim("run", SYSTEMS / "case1.toml", "--stop", "0.1", "-o", tmp_path / "a.csv" / "b.csv")
    assert r.returncode == 7, (r.returncode, r.stderr)


def test_the_exit_codes_are_in_the_help():
    r = cosim("--help")
    assert r.returncode == 0
    for line in ["0  success", "2  bad command line", "3  the wall-clock limit", "4  the system file",
                 "5  an FMU failed to load", "6  the simulation failed", "7  an output file"]:
        assert line in r.stdout, line
    assert "refused (exit code 2)" in r.stdout


def test_a_step_longer_than_the_run_and_an_empty_run_are_refused(tmp_path):
    r = cosim("run", SYSTEMS / "case1.toml", "--stop", "50", "--step", "100", "-o", tmp_path / "x.csv")
    assert r.returncode == 2 and "100 s is longer than the run, 50 s" in r.stderr, r.stderr
    assert not (tmp_path / "x.csv").exists()
    r = cosim("run", SYSTEMS / "case1.toml", "--stop", "0", "-o", tmp_path / "x.csv")
    assert r.returncode == 2 and "stop = 0 s is not after start = 0 s" in r.stderr, r.stderr
    r = cosim("check", SYSTEMS / "case1.toml", "--stop", "0")
    assert r.returncode == 2
    # A step equal to the run is one step.
    assert cosim("run", SYSTEMS / "case1.toml", "--stop", "0.5", "--step", "0.5", "-o",
                 tmp_path / "y.csv").returncode == 0


def test_progress_prints_plain_lines_in_a_pipe(tmp_path):
    r = cosim("run", SYSTEMS / "case1.toml", "--stop", "2", "--progress", "-o", tmp_path / "p.csv")
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("progress: ")]
    assert lines[0] == "progress: 10 % (t = 0.2 s of 2 s)", r.stderr
    assert lines[-1] == "progress: 100 % (t = 2 s of 2 s)"
    assert [int(ln.split()[1]) for ln in lines] == list(range(10, 101, 10))
    assert "\r" not in r.stderr
    # Without it, nothing in a pipe.
    r = cosim("run", SYSTEMS / "case1.toml", "--stop", "2", "-o", tmp_path / "p.csv")
    assert "progress" not in r.stderr and "\r" not in r.stderr


def test_the_default_sweep_folder_is_under_out_and_ignored():
    r = cosim("sweep", "--help")
    assert "[default: out/sweep]" in r.stdout, r.stdout
    ignored = subprocess.run(["git", "check-ignore", "-q", "out/sweep/summary.csv"], cwd=ROOT)
    assert ignored.returncode == 0, "out/sweep is not git-ignored"


def test_hauv_plot_writes_a_png_with_the_asked_labels(tmp_path):
    pytest.importorskip("matplotlib")
    result = tmp_path / "short.csv"
    assert cosim("run", SYSTEMS / "case1.toml", "--stop", "1", "-o", result).returncode == 0
    png = tmp_path / "z.png"
    exe = VENV_BIN / "hauv-plot"
    assert exe.exists(), "hauv-plot is not installed beside the Python (scripts/python-package.sh)"
    r = subprocess.run([str(exe), str(result), "plant.z", "plant.x", "-o", str(png)], capture_output=True,
                       text=True, cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stderr
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    from hauv_cosim.plot import DPI, FIGSIZE, plot_result
    assert (width, height) == (FIGSIZE[0] * DPI, FIGSIZE[1] * DPI)
    fig = plot_result(result, ["plant.z", "plant.x"])
    ax = fig.axes[0]
    assert ax.get_xlabel() == "time (s)" and ax.get_ylabel() == "plant.z, plant.x"
    assert ax.get_title() == "short.csv" and [ln.get_label() for ln in ax.lines] == ["plant.z", "plant.x"]
    # A Parquet result reads as the same columns.
    pytest.importorskip("pyarrow")
    from hauv_cosim.plot import read_result
    assert cosim("run", SYSTEMS / "case1.toml", "--stop", "1", "-o", tmp_path / "short.parquet").returncode == 0
    a, b = read_result(result), read_result(tmp_path / "short.parquet")
    assert list(a) == list(b) and all((a[k] == b[k]).all() for k in a)
    r = subprocess.run([str(exe), str(result), "plant.nope", "-o", str(png)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 2 and "plant.nope" in r.stderr and "Traceback" not in r.stderr, r.stderr


def test_run_plot_returns_a_figure_with_one_line_per_variable():
    pytest.importorskip("matplotlib")
    import hauv_cosim
    from matplotlib.figure import Figure
    run = hauv_cosim.System(SYSTEMS / "case1.toml", stop=1).run()
    fig = run.plot("plant.z", "plant.y", "plant.x")
    assert isinstance(fig, Figure) and len(fig.axes[0].lines) == 3
    xs, ys = fig.axes[0].lines[0].get_data()
    assert list(xs) == list(run.time) and list(ys) == list(run["plant.z"])


def test_the_fmpy_example_runs_from_another_folder(tmp_path):
    code = ("import sys; sys.path.insert(0, sys.argv[1]); from hauv_fmpy import run; "
            "res, wall = run('out/HauvPlant.fmu', 'out/HauvController.fmu', case=1, stop=0.1); "
            "res2, _ = run(case=1, stop=0.1); "
            "assert list(res['z']) == list(res2['z']); print(len(res['time']), res['time'][-1])")
    r = subprocess.run([sys.executable, "-c", code, str(ROOT / "examples")], capture_output=True, text=True,
                       cwd=tmp_path, timeout=300, env={**os.environ, "PYTHONPATH": ""})
    assert r.returncode == 0, r.stderr
    n, last = r.stdout.split()
    assert int(n) > 1 and float(last) == pytest.approx(0.1)
