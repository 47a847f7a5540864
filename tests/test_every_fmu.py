"""What holds for every FMU of the FMU manifest (the [[workspace.metadata.fmu]] rows of Cargo.toml),
parametrised over its rows: a new FMU is checked here from its row alone. scripts/test.sh packages
every row (build-fmu --all) before pytest runs."""
import subprocess
import tomllib
import zipfile

import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMUS, OUT, ROOT, every_fmu, fmu_path, fmutool_check, rust_test_build

EXTENSIONS = {"linux64": "so", "win64": "dll"}


@pytest.mark.importer("fmpy validate_fmu")
@pytest.mark.parametrize("fmu", every_fmu())
def test_fmpys_validation_reports_nothing(fmu):
    assert validate_fmu(str(fmu_path(fmu["model_identifier"]))) == []


@pytest.mark.importer("fmutool -check")
@pytest.mark.parametrize("fmu", every_fmu())
def test_fmutools_check_passes(fmu):
    code, out = fmutool_check(fmu_path(fmu["model_identifier"]))
    assert code == 0 and "No semantic error" in out and "ERROR" not in out, out


@pytest.mark.parametrize("fmu", every_fmu())
def test_the_archive_is_what_the_manifest_row_says(fmu):
    """The model identifier of the row, and a binary for each of its platforms and for no other."""
    name = fmu["model_identifier"]
    path = fmu_path(name)
    md = read_model_description(str(path))
    assert md.coSimulation.modelIdentifier == name
    with zipfile.ZipFile(path) as z:
        binaries = {n for n in z.namelist() if n.startswith("binaries/") and not n.endswith("/")}
    assert binaries == {f"binaries/{p}/{name}.{EXTENSIONS[p]}" for p in fmu["platforms"]}


@pytest.mark.importer("fmpy simulate_fmu (CS)")
@pytest.mark.parametrize("fmu", every_fmu())
def test_fmpy_simulates_ten_steps_with_the_defaults(fmu):
    path = fmu_path(fmu["model_identifier"])
    de = read_model_description(str(path)).defaultExperiment
    start, step = float(de.startTime or 0.0), float(de.stepSize)
    result = simulate_fmu(str(path), start_time=start, stop_time=start + 10 * step, output_interval=step)
    assert len(result) == 11, result


def test_the_packagers_list_is_the_manifest():
    """`build-fmu --list` (what the scripts iterate) prints the rows of tomllib's reading. The
    packager of the test build (as scripts/test.sh runs it)."""
    r = subprocess.run([rust_test_build() / "build-fmu", "--list", "--field", "package",
                        "--field", "model_identifier", "--field", "platforms", "--field", "system",
                        "--field", "fuzz", "--field", "layer_tests", "--field", "path", "--field", "lib"],
                       cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    rows = [line.split("\t") for line in r.stdout.splitlines()]
    assert rows == [[f["package"], f["model_identifier"], ",".join(f["platforms"]), str(f["system"]).lower(),
                     str(f["fuzz"]).lower(), str(f["layer_tests"]).lower(), f["path"], f["lib"]] for f in FMUS]
    assert all((OUT / f"{f['model_identifier']}.fmu").exists() for f in FMUS), "build-fmu --all packages every row"


def test_every_fmu_crate_of_the_workspace_has_a_manifest_row():
    """A member with a cdylib and a `<package>-describe` binary (what build-fmu packages) that the
    manifest leaves out would be packaged, tested and fuzzed by nothing."""
    with open(ROOT / "Cargo.toml", "rb") as f:
        members = tomllib.load(f)["workspace"]["members"]
    crates = []
    for m in members:
        with open(ROOT / m / "Cargo.toml", "rb") as f:
            c = tomllib.load(f)
        name = c["package"]["name"]
        if "cdylib" in c.get("lib", {}).get("crate-type", []) and any(
                b.get("name") == f"{name}-describe" for b in c.get("bin", [])):
            crates.append(name)
    assert sorted(crates) == sorted(f["package"] for f in FMUS)
