"""The win64 side of every FMU: each packaged FMU holds binaries/win64/<id>.dll beside
the linux64 library, one modelDescription for both; the DLLs export every FMI 2.0 CS function and
import only Windows' system DLLs (read with MinGW's objdump, apart from build-fmu's own check); and
the master built for Windows runs case 1 and case 2 under wine with those DLLs, with the RMS errors
of the Linux run to 3 significant digits. scripts/test.sh builds cosim.exe and the wine prefix
(scripts/wine-env.sh) before pytest runs."""
import csv
import os
import pathlib
import re
import shutil
import subprocess
import zipfile

import numpy as np
import pytest

from conftest import OUT, ROOT, TARGET, every_fmu, master_binary

# Built by scripts/test.sh with the `wine` profile (the release optimisation without LTO).
COSIM_EXE = TARGET / "x86_64-pc-windows-gnu" / "wine" / "cosim.exe"
PREFIX = TARGET / "wine-prefix"
# Every FMI 2.0 function: the common and Co-Simulation ones (34) and the Model Exchange ones (10);
# the export layer exports all of them from every FMU.
FMI2_FUNCTIONS = 44
SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll",
               "bcryptprimitives.dll", "advapi32.dll", "bcrypt.dll", "synchronization.dll"}


def wine():
    for w in ["/usr/lib/wine/wine64", shutil.which("wine64"), shutil.which("wine")]:
        if w and os.access(w, os.X_OK):
            return w
    pytest.fail("wine is not installed (scripts/setup.sh installs it)")


def wine_env():
    if not (PREFIX / "drive_c" / "windows" / "system32" / "bcryptprimitives.dll").exists():
        pytest.fail(f"no wine prefix in {PREFIX}: scripts/test.sh makes it (scripts/wine-env.sh)")
    return {**os.environ, "WINEPREFIX": str(PREFIX), "WINEDEBUG": "-all"}


@pytest.mark.parametrize("fmu", every_fmu(platform="win64"))
def test_every_fmu_holds_a_linux64_and_a_win64_binary_that_export_every_function(fmu, tmp_path):
    """Every FMU of the manifest packaged for win64."""
    name = fmu["model_identifier"]
    with zipfile.ZipFile(OUT / f"{name}.fmu") as z:
        names = z.namelist()
        assert f"binaries/win64/{name}.dll" in names, names
        assert ("linux64" in fmu["platforms"]) == (f"binaries/linux64/{name}.so" in names), names
        assert names.count("modelDescription.xml") == 1
        dll = tmp_path / f"{name}.dll"
        dll.write_bytes(z.read(f"binaries/win64/{name}.dll"))
    dump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True,
                          text=True, check=True).stdout
    imports = {line.split("DLL Name:")[1].strip().lower() for line in dump.splitlines() if "DLL Name:" in line}
    foreign = {d for d in imports if d not in SYSTEM_DLLS and not d.startswith("api-ms-win-")}
    assert not foreign, f"{name}.dll imports {foreign}"
    # The export table lists "[ordinal] name" lines after "[Ordinal/Name Pointer] Table".
    table = dump.split("[Ordinal/Name Pointer] Table", 1)[1]
    exported = {line.split()[-1] for line in table.splitlines()[1:] if line.strip().startswith("[")}
    fmi = {e for e in exported if e.startswith("fmi2")}
    assert len(fmi) == FMI2_FUNCTIONS, sorted(fmi)


def rms_errors(csv_path):
    with open(csv_path) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    col = {h: data[:, i] for i, h in enumerate(header)}
    after = col["time"] >= 5.0
    return [float(np.sqrt(np.mean(col[f"controller.e_{a}"][after] ** 2))) for a in "xyz"], col


@pytest.mark.parametrize("case", ["1", "2", "1_ocean"])
def test_the_windows_master_runs_the_cases_with_the_win64_binaries_like_linux(case, tmp_path):
    assert COSIM_EXE.exists(), "scripts/test.sh builds cosim.exe (cargo test --profile wine --target x86_64-pc-windows-gnu)"
    system = pathlib.Path("examples") / "systems" / f"case{case}.toml"
    win_csv, lin_csv = tmp_path / "win.csv", tmp_path / "linux.csv"
    # Paths relative to the repository: wine maps the working directory to drive Z:.
    r = subprocess.run([wine(), str(COSIM_EXE), "run", str(system), "--output", os.path.relpath(win_csv, ROOT)],
                       cwd=ROOT, env=wine_env(), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    subprocess.run([str(master_binary()), "run", str(system), "--output", str(lin_csv)], cwd=ROOT, check=True,
                   capture_output=True, timeout=600)
    win, wcol = rms_errors(win_csv)
    lin, lcol = rms_errors(lin_csv)
    worst = max(np.max(np.abs(wcol[f"plant.{k}"] - lcol[f"plant.{k}"])) for k in "xyz")
    print(f"case {case}: RMS e_x, e_y, e_z Linux {[f'{x * 1e3:.4f}' for x in lin]} mm, "
          f"Windows {[f'{x * 1e3:.4f}' for x in win]} mm; largest position difference {worst:.2e} m")
    assert np.array_equal(wcol["time"], lcol["time"])
    for a, b in zip(win, lin):
        assert f"{a:.3g}" == f"{b:.3g}", (win, lin)


def test_the_windows_master_finds_dlls_beside_the_fmus_own(tmp_path):
    """A win64 FMU whose DLL imports a second DLL shipped in the same binaries folder (the C
    Counter built with counterhelper.dll, out/test-fmus/win64): the master loads it with
    LOAD_WITH_ALTERED_SEARCH_PATH, as fmpy does (a plain LoadLibrary fails: "LoadLibraryExW
    failed", checked by hand), and the run ends as the FMU ends it."""
    fmu = OUT / "test-fmus" / "win64" / "Counter.fmu"
    assert fmu.exists(), "scripts/test.sh builds it (test-fmus --win64)"
    system = tmp_path / "counter.toml"
    system.write_text(f'stop = 1.0\nstep = 0.125\n[[instance]]\nname = "c"\nfmu = "{os.path.relpath(fmu, tmp_path)}"\n')
    out = tmp_path / "counter.csv"
    r = subprocess.run([wine(), str(COSIM_EXE), "run", os.path.relpath(system, ROOT), "--output",
                        os.path.relpath(out, ROOT)], cwd=ROOT, env=wine_env(), capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert 'instance "c" ended the simulation at t = 0.35 s' in r.stdout
    assert out.read_text().splitlines()[-1] == "0.35,0.35,2.0"


@pytest.mark.parametrize("fmu", every_fmu(platform="win64"))
def test_every_fmi3_twin_holds_the_same_win64_binary_exporting_every_fmi3_function(fmu, tmp_path):
    """The FMI 3.0 twin of every FMU packaged for win64: the FMI 2.0 archive's DLL under FMI 3.0's
    platform tuple, exporting the 75 functions of fmi3FunctionTypes.h beside the fmi2 ones."""
    name = fmu["model_identifier"]
    with zipfile.ZipFile(OUT / f"{name}.fmu") as z:
        dll2 = z.read(f"binaries/win64/{name}.dll")
    with zipfile.ZipFile(OUT / "fmi3" / f"{name}.fmu") as z:
        names = z.namelist()
        assert f"binaries/x86_64-windows/{name}.dll" in names, names
        assert not any(n.startswith("binaries/win64/") for n in names), names
        dll = tmp_path / f"{name}.dll"
        dll.write_bytes(z.read(f"binaries/x86_64-windows/{name}.dll"))
    assert dll.read_bytes() == dll2
    dump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True,
                          text=True, check=True).stdout
    table = dump.split("[Ordinal/Name Pointer] Table", 1)[1]
    exported = {line.split()[-1] for line in table.splitlines()[1:] if line.strip().startswith("[")}
    assert len({e for e in exported if e.startswith("fmi3")}) == 75
    assert "fmi3InstantiateCoSimulation" in exported and "fmi3DoStep" in exported


def test_the_windows_master_runs_case_1_with_the_fmi3_twins_like_linux(tmp_path):
    """The master built for Windows, under wine, with every FMU of case 1 an FMI 3.0 twin (their
    x86_64-windows DLLs), against the Linux master's all-FMI-2.0 run."""
    from test_master_fmi3 import variant
    assert COSIM_EXE.exists(), "scripts/test.sh builds cosim.exe"
    system = pathlib.Path("examples") / "systems" / "case1.toml"
    # Every FMU of the system file as its twin (the file names them, by model identifier).
    ids = re.findall(r'fmu = "\.\./\.\./out/(\w+)\.fmu"', (ROOT / system).read_text())
    assert len(ids) == 2, ids
    fmi3 = variant(tmp_path, "all_fmi3", ROOT / system, ids)
    win_csv, lin_csv = tmp_path / "win.csv", tmp_path / "linux.csv"
    r = subprocess.run([wine(), str(COSIM_EXE), "run", os.path.relpath(fmi3, ROOT), "--output",
                        os.path.relpath(win_csv, ROOT)], cwd=ROOT, env=wine_env(), capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    subprocess.run([str(master_binary()), "run", str(system), "--output", str(lin_csv)], cwd=ROOT, check=True,
                   capture_output=True, timeout=600)
    win, wcol = rms_errors(win_csv)
    lin, lcol = rms_errors(lin_csv)
    print(f"case 1, FMI 3.0 under wine: RMS {[f'{x * 1e3:.4f}' for x in win]} mm, "
          f"Linux FMI 2.0 {[f'{x * 1e3:.4f}' for x in lin]} mm")
    assert np.array_equal(wcol["time"], lcol["time"])
    for a, b in zip(win, lin):
        assert f"{a:.3g}" == f"{b:.3g}", (win, lin)
