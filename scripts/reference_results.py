"""Reference results inside every FMU (FMI-LS-REF) and the cross-check tree, by running the FMUs.

For every row of the FMU manifest this takes the packaged `out/<Model>.fmu`, chooses a short
experiment from its DefaultExperiment (its start and communication step, and a stop time of at most
REF_STEPS steps, so that a reference stays well under the cross-check's 1 MB), writes an input table
that holds each input at its start value, runs the FMU with fmpy's Co-Simulation master and
records its first MAX_VARIABLES outputs at every communication point. Then it

- adds to the archive, beside what build-fmu packaged, `extra/org.fmi-standard.fmi-ls-ref/`:
  `fmi-ls-manifest.xml` (the layered standard's manifest, every file with its SHA-256),
  `<Model>.exp` (the experiment: start, stop, step, its stimuli and its reference), `<Model>_ref.csv`
  and, for an FMU with inputs, `<Model>_in.csv`; the entries keep build-fmu's fixed timestamp and
  the archive is rewritten only when what it would hold changed; the FMU's FMI 3.0 twin
  (`out/fmi3/<Model>.fmu`, the same binary) gets the same files;
- writes the cross-check tree `out/cross-check/fmus/2.0/cs/linux64/<tool>/<version>/<Model>/`
  with `<Model>.fmu`, `_ref.csv`, `_in.csv`, `_ref.opt` and a ReadMe, the layout fmpy's
  `fmpy.cross_check.validate_vendor_repo` walks.

The references inside the FMUs are results of the linux64 binary. With `--win64 COSIM_EXE` the
script writes the win64 branch of the tree instead, `.../cs/win64/<tool>/<version>/<Model>/`:
the same FMUs, experiments and inputs, and as `_ref.csv` the result of the win64 binary, run by
the master built for Windows under wine (WINE names the wine binary, WINEPREFIX its prefix, as
scripts/wine-env.sh sets them); Windows' libm differs from glibc's in the last bits, so the two
platforms' references agree to round-off, not bit for bit. Numbers are written in the shortest
form that reads back bit for bit, so running the FMU again with the listed experiment and inputs
gives the same file.

    .venv/bin/python scripts/reference_results.py [--out OUT] [--win64 COSIM_EXE]

The main job (scripts/run.sh) and the test command (scripts/test.sh) run it after build-fmu; the
test command runs it with --win64 once it has built the master for Windows.
"""
import argparse
import csv
import hashlib
import os
import pathlib
import shutil
import subprocess
import tempfile
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from xml.sax.saxutils import quoteattr

ROOT = pathlib.Path(__file__).resolve().parent.parent
TOOL = "hauv-fmu"
EXTRA = "extra/org.fmi-standard.fmi-ls-ref"
LS_NS = "http://fmi-standard.org/fmi-ls-manifest"
LS_DESCRIPTION = "Layered Standard providing information on related files included in an FMU."
LS_VERSION = "1.0.0-alpha.1"
# The cross-check rules: at most 10 important variables, files under 1 MB.
MAX_VARIABLES = 10
REF_STEPS = 1000
NUMERIC = ("Real", "Integer", "Boolean", "Enumeration")


def workspace():
    with open(ROOT / "Cargo.toml", "rb") as f:
        ws = tomllib.load(f)["workspace"]
    return [r["model_identifier"] for r in ws["metadata"]["fmu"]], ws["package"]["version"]


def number(v):
    """The shortest text that reads back as the same double (Python's repr)."""
    f = float(v)
    return repr(int(f)) if f.is_integer() and abs(f) < 2**53 else repr(f)


def csv_text(names, rows):
    head = ",".join(f'"{n}"' for n in names)
    return head + "\n" + "".join(",".join(number(v) for v in row) + "\n" for row in rows)


def read_csv(text):
    """(names, rows of floats) of a CSV this script wrote."""
    lines = text.strip("\n").split("\n")
    names = [n.strip('"') for n in lines[0].split(",")]
    return names, [[float(x) for x in line.split(",")] for line in lines[1:]]


def experiment(md):
    """(start, stop, step) of the reference run, from the FMU's DefaultExperiment."""
    ex = md.defaultExperiment
    start = float(ex.startTime) if ex and ex.startTime is not None else 0.0
    stop = float(ex.stopTime) if ex and ex.stopTime is not None else start + 1.0
    step = float(ex.stepSize) if ex and ex.stepSize is not None else (stop - start) / 500
    return start, min(stop, start + REF_STEPS * step), step


def variables(md):
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.type in NUMERIC]
    outputs = [v for v in md.modelVariables if v.causality == "output" and v.type in NUMERIC]
    return inputs, outputs[:MAX_VARIABLES]


def input_table(inputs, start, stop):
    """Each input held at its start value over the experiment: two rows."""
    names = ["time", *[v.name for v in inputs]]
    values = [float(v.start) if v.start not in (None, "") else 0.0 for v in inputs]
    return names, [[start, *values], [stop, *values]]


def simulate(fmu, start, stop, step, in_table, outputs):
    """Run the FMU with fmpy (Co-Simulation) and return the rows [time, outputs...]."""
    import numpy as np
    from fmpy import simulate_fmu
    signals = None
    if in_table is not None:
        names, rows = in_table
        signals = np.array([tuple(r) for r in rows], dtype=[(n, np.float64) for n in names])
    res = simulate_fmu(str(fmu), start_time=start, stop_time=stop, output_interval=step,
                       input=signals, output=outputs, fmi_type="CoSimulation")
    return [[float(row[n]) for n in ["time", *outputs]] for row in res]


def sha256(data):
    return hashlib.sha256(data).hexdigest()


def exp_file(ident, start, stop, step, has_inputs):
    stimuli = f'\n        <Stimuli source="{ident}_in.csv"/>' if has_inputs else ""
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<Experiments name="{ident}" description="The reference run of {ident}">\n'
            f'    <Experiment name="reference" description="smoke test: the FMU from its start '
            f'values{", inputs held at their start values" if has_inputs else ""}" '
            f'startTime="{number(start)}" stopTime="{number(stop)}" stepSize="{number(step)}">'
            f'{stimuli}\n        <References source="{ident}_ref.csv"/>\n'
            f'    </Experiment>\n</Experiments>\n')


def manifest(entries):
    """fmi-ls-manifest.xml for entries of (source, MIME type, role, description, bytes)."""
    related = "".join(
        f"    <Related type={quoteattr(t)} source={quoteattr(s)} role={quoteattr(r)} "
        f"description={quoteattr(d)} checksum=\"{sha256(b)}\" checksumType=\"SHA-256\"/>\n"
        for s, t, r, d, b in entries)
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<fmiReferences xmlns:fmi-ls="{LS_NS}"\n'
            f'    fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"\n'
            f'    fmi-ls:fmi-ls-version="{LS_VERSION}"\n'
            f'    fmi-ls:fmi-ls-description="{LS_DESCRIPTION}">\n{related}</fmiReferences>\n')


def reference_files(fmu):
    """{archive path: bytes} of the FMI-LS-REF folder of one FMU, from running it, and the
    experiment."""
    from fmpy import read_model_description
    md = read_model_description(str(fmu))
    ident = md.coSimulation.modelIdentifier
    start, stop, step = experiment(md)
    inputs, outputs = variables(md)
    table = input_table(inputs, start, stop) if inputs else None
    rows = simulate(fmu, start, stop, step, table, [v.name for v in outputs])
    ref = csv_text(["time", *[v.name for v in outputs]], rows).encode()
    files = {f"{ident}_ref.csv": ref}
    entries = []
    if table:
        files[f"{ident}_in.csv"] = csv_text(*table).encode()
    files[f"{ident}.exp"] = exp_file(ident, start, stop, step, table is not None).encode()
    entries.append((f"{ident}.exp", "application/x-ma-ls-experiments", "experiment/smoke-test",
                    "the reference experiment: start, stop and step, its stimuli and result",
                    files[f"{ident}.exp"]))
    entries.append((f"{ident}_ref.csv", "text/csv", "result",
                    f"the outputs {', '.join(v.name for v in outputs)} of the reference "
                    "experiment, from the linux64 binary", ref))
    if table:
        entries.append((f"{ident}_in.csv", "text/csv", "other",
                        "the inputs of the reference experiment (the stimuli)",
                        files[f"{ident}_in.csv"]))
    files["fmi-ls-manifest.xml"] = manifest(entries).encode()
    return ident, (start, stop, step), {f"{EXTRA}/{k}": v for k, v in files.items()}


def add_to_archive(fmu, files):
    """Rewrite the archive with `files` in place of any earlier entries under EXTRA, keeping every
    other entry and build-fmu's fixed timestamp. Returns False when nothing changed."""
    with zipfile.ZipFile(fmu) as z:
        old = {i.filename: (i, z.read(i)) for i in z.infolist()}
    kept = {n: e for n, e in old.items() if not n.startswith(EXTRA + "/")}
    if {n: d for n, (_, d) in old.items() if n.startswith(EXTRA + "/")} == files:
        return False
    stamp = next(iter(old.values()))[0].date_time
    tmp = fmu.with_suffix(".fmu.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, (info, data) in kept.items():
            z.writestr(info, data)
        for name, data in files.items():
            info = zipfile.ZipInfo(name, date_time=stamp)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            z.writestr(info, data)
    tmp.replace(fmu)
    return True


def cross_check_dir(out, platform, version, ident):
    return out / "cross-check" / "fmus" / "2.0" / "cs" / platform / TOOL / version / ident


def cross_check(out, ident, version, exp, files, platform="linux64", runner=None):
    """The cross-check folder of one FMU on PLATFORM (its reference files are those inside the FMU,
    or for win64 its `_ref.csv` from the win64 binary; RUNNER says who ran it)."""
    start, stop, step = exp
    d = cross_check_dir(out, platform, version, ident)
    if d.exists():
        shutil.rmtree(d)
    d.mkdir(parents=True)
    shutil.copy2(out / f"{ident}.fmu", d / f"{ident}.fmu")
    for suffix in ("_ref.csv", "_in.csv"):
        data = files.get(f"{EXTRA}/{ident}{suffix}")
        if data is not None:
            (d / f"{ident}{suffix}").write_bytes(data)
    (d / f"{ident}_ref.opt").write_text(
        f"StartTime,{number(start)}\nStopTime,{number(stop)}\nStepSize,{number(step)}\n"
        "RelTol,0.0001\n")
    (d / "ReadMe.md").write_text(
        f"# {ident}\n\nExported by {TOOL} {version} (build-fmu, this project's packager). "
        f"`{ident}_ref.csv` is the FMU's own result on {platform}, run by "
        f"{runner or 'fmpy' + chr(39) + 's Co-Simulation master'} from "
        f"{number(start)} s to {number(stop)} s with a communication step of {number(step)} s"
        + (f", the inputs held at their start values (`{ident}_in.csv`)" if f"{EXTRA}/{ident}_in.csv"
           in files else "")
        + (". The same files are inside the FMU under `extra/org.fmi-standard.fmi-ls-ref/` "
           "(FMI-LS-REF)" if platform == "linux64" else
           ". The FMU's own FMI-LS-REF folder holds the linux64 binary's result, which this one "
           "matches to round-off")
        + ", written by `scripts/reference_results.py`.\n")
    return d


def win64_reference(fmu, ident, exp, files, cosim_exe):
    """{archive path: bytes} of the reference files with `_ref.csv` replaced by the win64 binary's
    result: the master built for Windows runs the FMU under wine with the listed experiment and
    inputs and records the outputs the linux64 reference holds."""
    _, stop, step = exp
    wine = os.environ.get("WINE") or shutil.which("wine64") or shutil.which("wine")
    if not wine or not os.environ.get("WINEPREFIX"):
        raise SystemExit("reference_results.py --win64: set WINE and WINEPREFIX "
                         "(source scripts/wine-env.sh and call wine_env)")
    names, _ = read_csv(files[f"{EXTRA}/{ident}_ref.csv"].decode())
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        shutil.copy2(fmu, tmp / fmu.name)
        args = [wine, str(cosim_exe), "run", fmu.name, "--stop", number(stop), "--step",
                number(step), "--output", "out.csv"]
        # The start is the DefaultExperiment's, which the master takes for a lone FMU too.
        data = files.get(f"{EXTRA}/{ident}_in.csv")
        if data is not None:
            (tmp / "in.csv").write_bytes(data)
            args += ["--input", "in.csv"]
        r = subprocess.run(args, cwd=tmp, capture_output=True, text=True, timeout=600)
        if r.returncode != 0:
            raise SystemExit(f"{fmu.name}: the win64 master failed ({r.returncode}):\n{r.stderr}")
        with open(tmp / "out.csv", newline="") as f:
            table = list(csv.DictReader(f))
    columns = ["time", *[f"{ident}.{n}" for n in names[1:]]]
    missing = [c for c in columns if table and c not in table[0]]
    if missing:
        raise SystemExit(f"{fmu.name}: the win64 run recorded no {', '.join(missing)}")
    rows = [[float(row[c]) for c in columns] for row in table]
    return {**files, f"{EXTRA}/{ident}_ref.csv": csv_text(names, rows).encode()}


def read_archive(fmu, ident):
    """The FMI-LS-REF files and experiment of an FMU this script already completed."""
    with zipfile.ZipFile(fmu) as z:
        files = {n: z.read(n) for n in z.namelist() if n.startswith(EXTRA + "/")}
    if f"{EXTRA}/{ident}_ref.csv" not in files:
        raise SystemExit(f"{fmu.name}: no reference result inside; run this script without --win64 "
                         "first")
    ex = ET.fromstring(files[f"{EXTRA}/{ident}.exp"]).find("Experiment")
    return tuple(float(ex.get(k)) for k in ("startTime", "stopTime", "stepSize")), files


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "out")
    ap.add_argument("--win64", type=pathlib.Path, metavar="COSIM_EXE",
                    help="write the win64 branch of the cross-check tree, running the FMUs' win64 "
                    "binaries with this build of the master under wine")
    args = ap.parse_args()
    if args.win64 is not None and not args.win64.is_file():
        raise SystemExit(f"reference_results.py: no master for Windows at {args.win64}")
    idents, version = workspace()
    for ident in idents:
        fmu = args.out / f"{ident}.fmu"
        if not fmu.exists():
            # The main job packages the HAUV system's FMUs only; the test command every row.
            print(f"{fmu.name}: not packaged, skipped")
            continue
        if args.win64 is not None:
            exp, files = read_archive(fmu, ident)
            files = win64_reference(fmu, ident, exp, files, args.win64.resolve())
            d = cross_check(args.out, ident, version, exp, files, "win64",
                            "the master (cosim) built for Windows, under wine")
            print(f"{fmu.name}: win64 reference {number(exp[0])}-{number(exp[1])} s; "
                  f"cross-check win64/{d.name}/")
            continue
        ident, exp, files = reference_files(fmu)
        changed = add_to_archive(fmu, files)
        twin = args.out / "fmi3" / fmu.name
        if twin.exists():
            add_to_archive(twin, files)
        d = cross_check(args.out, ident, version, exp, files)
        print(f"{fmu.relative_to(args.out.parent) if args.out.is_relative_to(ROOT) else fmu}: "
              f"reference {number(exp[0])}-{number(exp[1])} s at {number(exp[2])} s"
              f"{' (added)' if changed else ' (unchanged)'}; cross-check {d.name}/")


if __name__ == "__main__":
    main()
