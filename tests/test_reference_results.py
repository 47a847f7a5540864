"""What every packaged FMU carries for its users and importers, and the compatibility kit made from
running it (scripts/reference_results.py, which the main job and the test command run after
build-fmu): the licence files (the repository's own), the icon, the packager named as the
generation tool, the FMI-LS-REF folder with its manifest, experiment, reference result and inputs,
and the cross-check tree that fmpy's vendor-repository validator walks."""
import hashlib
import importlib.util
import struct
import tomllib
import xml.etree.ElementTree as ET
import zipfile

import pytest

from conftest import FMUS, OUT, ROOT, every_fmu, fmu_path

EXTRA = "extra/org.fmi-standard.fmi-ls-ref/"
LS = "{http://fmi-standard.org/fmi-ls-manifest}"


def load_script():
    spec = importlib.util.spec_from_file_location("reference_results",
                                                  ROOT / "scripts" / "reference_results.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def version():
    with open(ROOT / "Cargo.toml", "rb") as f:
        return tomllib.load(f)["workspace"]["package"]["version"]


def archive(row):
    with zipfile.ZipFile(fmu_path(row["model_identifier"])) as z:
        return {n: z.read(n) for n in z.namelist()}


@pytest.mark.parametrize("row", every_fmu())
def test_the_fmu_carries_the_repositorys_licences_and_an_icon(row):
    files = archive(row)
    for name in ["LICENSE-MIT", "LICENSE-APACHE"]:
        assert files.get(f"documentation/licenses/{name}") == (ROOT / name).read_bytes(), name
    icon = files.get("model.png")
    assert icon == (ROOT / "build-fmu" / "assets" / "model.png").read_bytes()
    assert icon[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", icon[16:24])
    assert (width, height) == (128, 128)


@pytest.mark.parametrize("row", every_fmu())
def test_the_generation_tool_is_this_projects_packager(row):
    md = ET.fromstring(archive(row)["modelDescription.xml"])
    assert md.get("generationTool") == f"hauv-fmu build-fmu {version()}"


def manifest_entries(files, ident):
    root = ET.fromstring(files[EXTRA + "fmi-ls-manifest.xml"])
    assert root.tag == "fmiReferences"
    assert root.get(LS + "fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    assert root.get(LS + "fmi-ls-version")
    assert root.get(LS + "fmi-ls-description") == (
        "Layered Standard providing information on related files included in an FMU.")
    entries = {}
    for rel in root:
        assert rel.tag == "Related"
        assert set(rel.attrib) <= {"type", "source", "role", "description", "checksum",
                                   "checksumType"}, rel.attrib
        assert rel.get("checksumType") == "SHA-256"
        entries[rel.get("role")] = rel
    return entries


@pytest.mark.parametrize("row", every_fmu())
def test_the_fmi_ls_ref_manifest_lists_files_that_exist_with_their_checksums(row):
    ident = row["model_identifier"]
    files = archive(row)
    entries = manifest_entries(files, ident)
    assert {"experiment/smoke-test", "result"} <= set(entries), set(entries)
    for rel in entries.values():
        data = files.get(EXTRA + rel.get("source"))
        assert data is not None, f"{rel.get('source')} is not in the FMU"
        assert hashlib.sha256(data).hexdigest() == rel.get("checksum"), rel.get("source")
    md = ET.fromstring(files["modelDescription.xml"])
    has_inputs = any(v.get("causality") == "input" for v in md.iter("ScalarVariable"))
    assert ("other" in entries) == has_inputs
    exp = ET.fromstring(files[EXTRA + entries["experiment/smoke-test"].get("source")])
    (e,) = exp.findall("Experiment")
    assert float(e.get("startTime")) < float(e.get("stopTime"))
    assert float(e.get("stepSize")) > 0
    assert e.find("References").get("source") == entries["result"].get("source")
    if has_inputs:
        assert e.find("Stimuli").get("source") == entries["other"].get("source")


@pytest.mark.importer("fmpy simulate_fmu, FMI-LS-REF experiment (bit for bit)")
@pytest.mark.parametrize("row", every_fmu())
def test_running_the_listed_experiment_reproduces_the_reference_bit_for_bit(row):
    rr = load_script()
    ident = row["model_identifier"]
    files = archive(row)
    entries = manifest_entries(files, ident)
    e = ET.fromstring(files[EXTRA + entries["experiment/smoke-test"].get("source")]).find(
        "Experiment")
    names, ref = rr.read_csv(files[EXTRA + e.find("References").get("source")].decode())
    stimuli = e.find("Stimuli")
    table = None
    if stimuli is not None:
        table = rr.read_csv(files[EXTRA + stimuli.get("source")].decode())
    rows = rr.simulate(fmu_path(ident), float(e.get("startTime")), float(e.get("stopTime")),
                       float(e.get("stepSize")), table, names[1:])
    assert len(rows) == len(ref) > 100
    assert rows == ref, "the FMU no longer gives its reference result"
    assert rr.csv_text(names, rows) == files[EXTRA + e.find("References").get("source")].decode()


PLATFORMS = ["linux64", "win64"]


def tree(platform="linux64"):
    """The cross-check folder of this version on PLATFORM: the main job writes linux64, the test
    command win64 too (from the master built for Windows)."""
    d = OUT / "cross-check" / "fmus" / "2.0" / "cs" / platform / "hauv-fmu" / version()
    assert d.is_dir(), f"no {d}: scripts/test.sh writes it (scripts/reference_results.py)"
    return d


def ref_rows(path):
    lines = path.read_text().strip("\n").split("\n")
    return lines[0], [[float(x) for x in line.split(",")] for line in lines[1:]]


@pytest.mark.parametrize("platform", PLATFORMS)
@pytest.mark.parametrize("row", every_fmu())
def test_the_cross_check_folder_follows_the_rules(row, platform):
    ident = row["model_identifier"]
    d = tree(platform) / ident
    fmu = d / f"{ident}.fmu"
    assert fmu.read_bytes() == fmu_path(ident).read_bytes()
    assert fmu.stat().st_size < 10e6
    ref = (d / f"{ident}_ref.csv").read_text()
    names = ref.split("\n", 1)[0].split(",")
    assert names[0] == '"time"' and all(n.startswith('"') and n.endswith('"') for n in names)
    assert 2 <= len(names) <= 11, "at most 10 important variables"
    for f in d.iterdir():
        if f.suffix != ".fmu":
            assert f.stat().st_size < 1e6, f
    opt = dict(line.split(",") for line in (d / f"{ident}_ref.opt").read_text().splitlines())
    assert set(opt) == {"StartTime", "StopTime", "StepSize", "RelTol"}
    times = [float(line.split(",", 1)[0]) for line in ref.strip().split("\n")[1:]]
    assert times[0] == float(opt["StartTime"]) and times[-1] == float(opt["StopTime"])
    assert all(a < b for a, b in zip(times, times[1:]))
    assert (d / "ReadMe.md").read_text().startswith(f"# {ident}")
    files = archive(row)
    if platform == "linux64":
        assert (d / f"{ident}_ref.csv").read_bytes() == files[f"{EXTRA}{ident}_ref.csv"]
    else:
        linux = tree() / ident
        for name in (f"{ident}_in.csv", f"{ident}_ref.opt"):
            assert (d / name).exists() == (linux / name).exists(), name
            if (d / name).exists():
                assert (d / name).read_bytes() == (linux / name).read_bytes(), name


@pytest.mark.importer("the master (cosim) built for Windows, under wine, on the win64 binaries")
@pytest.mark.parametrize("row", every_fmu())
def test_the_win64_binary_gives_the_linux64_reference_to_round_off(row):
    """The win64 branch's _ref.csv comes from the win64 binary (the master built for Windows runs
    it under wine): the same rows and variables as the linux64 reference, the values within
    round-off (Windows' libm differs from glibc's in the last bits)."""
    ident = row["model_identifier"]
    head_l, linux = ref_rows(tree() / ident / f"{ident}_ref.csv")
    head_w, win = ref_rows(tree("win64") / ident / f"{ident}_ref.csv")
    assert head_w == head_l
    assert len(win) == len(linux) > 100
    worst = max(abs(a - b) / max(1.0, abs(b)) for rw, rl in zip(win, linux) for a, b in zip(rw, rl))
    print(f"{ident}: win64 against linux64 over {len(win)} rows, largest difference {worst:.1e}")
    assert worst <= 1e-9


@pytest.mark.importer("fmpy cross-check vendor-repository validator", *[r["model_identifier"] for r in FMUS])
def test_fmpys_vendor_repository_validator_passes_on_the_cross_check_tree():
    from fmpy.cross_check.validate_vendor_repo import validate_repo
    fmu_count, result_count, problems = validate_repo(str(OUT / "cross-check"))
    assert problems == [], problems
    assert fmu_count == len(PLATFORMS) * len(FMUS)
    for platform in PLATFORMS:
        fmus = sorted(p.name for p in tree(platform).iterdir())
        assert fmus == sorted(r.values[0]["model_identifier"] for r in every_fmu()), platform


@pytest.mark.importer("fmpy cross-check (simulates the tree, compares with _ref.csv)",
                     *[r["model_identifier"] for r in FMUS])
def test_fmpys_cross_check_runs_every_fmu_of_the_tree_and_passes(tmp_path, monkeypatch):
    """fmpy's cross-check as an importer: it walks the tree, simulates each FMU with its _ref.opt
    and _in.csv, compares the result with _ref.csv and writes a `passed`, `failed` or `rejected`
    file per model into its result tree. It runs the host's binary, so it is given the linux64
    branch only: on the win64 branch it would hold the linux64 binary against the win64 one's
    reference, and its band around a constant signal (a test FMU's energy, 2 to the last bits)
    is narrower than the two libms' round-off. The win64 references have their own test
    above."""
    import fmpy
    import fmpy.cross_check.cross_check as cc
    from fmpy.util import read_csv
    # Its result plot needs plotly, which nothing else here does: the verdicts are what counts.
    monkeypatch.setattr(cc, "plot_result", lambda *args, **kwargs: None)

    def simulate(options):
        return fmpy.simulate_fmu(filename=options["fmu_filename"], validate=False,
                                 step_size=options["step_size"], stop_time=options["stop_time"],
                                 input=read_csv(options["input_filename"]) if "input_filename" in options
                                 else None, output=options["output_variable_names"])

    results = tmp_path / "results"
    cc.cross_check(fmus_dir=str(OUT / "cross-check" / "fmus"), report=str(tmp_path / "report.html"),
                result_dir=str(results), simulate=simulate, tool_name="FMPy",
                tool_version=fmpy.__version__, readme=lambda: "fmpy",
                skip=lambda options: options["platform"] != "linux64")
    verdicts = {(platform, p.parent.name): p.name for platform in PLATFORMS
                for p in results.rglob("*")
                if p.name in ("passed", "failed", "rejected") and platform in p.parts}
    assert verdicts == {("linux64", r["model_identifier"]): "passed" for r in FMUS}, verdicts


def test_the_validator_finds_a_broken_tree(tmp_path):
    import shutil
    from fmpy.cross_check.validate_vendor_repo import validate_repo
    broken = tmp_path / "cross-check"
    shutil.copytree(OUT / "cross-check", broken)
    ident = every_fmu()[0].values[0]["model_identifier"]
    d = broken.joinpath(*tree().relative_to(OUT / "cross-check").parts) / ident
    (d / f"{ident}_ref.opt").write_text("StartTime,0\n")
    ref = d / f"{ident}_ref.csv"
    ref.write_text(ref.read_text().replace('"time",', '"time","no_such_variable",', 1))
    _, _, problems = validate_repo(str(broken))
    assert len(problems) == 2, problems


def test_the_archive_keeps_build_fmus_entries_and_timestamp():
    row = every_fmu()[0].values[0]
    with zipfile.ZipFile(fmu_path(row["model_identifier"])) as z:
        infos = z.infolist()
    assert infos[0].filename == "modelDescription.xml"
    assert len({i.date_time for i in infos}) == 1
    assert all(i.compress_type == zipfile.ZIP_DEFLATED for i in infos)


@pytest.mark.importer("the master (cosim), the FMI-LS-REF experiment")
@pytest.mark.parametrize("row", every_fmu())
def test_the_master_reproduces_every_fmus_reference_result(row, tmp_path):
    """The master as an importer of every FMU of the manifest: the FMU alone with its reference
    experiment (_ref.opt) and inputs (_in.csv) gives its _ref.csv, which fmpy wrote, to round-off:
    the master counts time in whole nanoseconds, fmpy adds the step, so a step's length can
    differ in its last bit (measured: at most 4e-14 relative, the pendulum over 10 s)."""
    import csv
    import subprocess
    from conftest import master_binary
    ident = row["model_identifier"]
    d = tree() / ident
    opts = dict(line.split(",", 1) for line in (d / f"{ident}_ref.opt").read_text().splitlines())
    out = tmp_path / "out.csv"
    args = [str(master_binary()), "run", str(d / f"{ident}.fmu"), "--stop", opts["StopTime"],
            "--step", opts["StepSize"], "--output", str(out)]
    if (d / f"{ident}_in.csv").exists():
        args += ["--input", str(d / f"{ident}_in.csv")]
    subprocess.run(args, check=True, capture_output=True, timeout=300)
    with open(d / f"{ident}_ref.csv") as f:
        ref = list(csv.DictReader(f))
    with open(out) as f:
        ours = list(csv.DictReader(f))
    assert len(ours) == len(ref), (len(ours), len(ref))
    names = [n for n in ref[0] if n != "time"]
    worst = max(abs(float(a[f"{ident}.{n}"]) - float(b[n])) / max(1.0, abs(float(b[n])))
                for a, b in zip(ours, ref) for n in names)
    print(f"{ident}: the master against _ref.csv over {len(ref)} rows, largest difference {worst:.1e}")
    assert worst <= 1e-12
