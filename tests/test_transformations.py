"""A linear transformation on a connection, in an SSP written here by hand (not by the project's
writer): the master applies it as libcosim does, and refuses ends of different units without it."""
import shutil
import zipfile

import numpy as np
from fmpy import read_model_description

from conftest import OUT
from test_cosim import cosim, read_csv

FACTOR, OFFSET = -2.5, 0.125
STEP, STOP = 0.1, 2.0


def oscillator_pair(path, transformation):
    """Two Oscillators in one SSP, a.x (m) into b.force (N) through `transformation` (an XML
    element, or "" for none)."""
    fmu = OUT / "Oscillator.fmu"
    assert fmu.exists(), "the test command packages out/Oscillator.fmu"
    components = "".join(
        f'<ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" '
        f'source="resources/Oscillator.fmu"><ssd:Connectors>'
        f'<ssd:Connector name="{conn}" kind="{kind}"><ssc:Real/></ssd:Connector>'
        f"</ssd:Connectors></ssd:Component>"
        for name, conn, kind in [("a", "x", "output"), ("b", "force", "input")])
    ssd = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<ssd:SystemStructureDescription version="1.0" name="pair" '
        'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
        'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon">'
        f'<ssd:System name="pair"><ssd:Elements>{components}</ssd:Elements><ssd:Connections>'
        '<ssd:Connection startElement="a" startConnector="x" endElement="b" endConnector="force">'
        f"{transformation}</ssd:Connection></ssd:Connections></ssd:System>"
        f'<ssd:DefaultExperiment startTime="0" stopTime="{STOP}"/>'
        "</ssd:SystemStructureDescription>\n")
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", ssd)
        z.write(fmu, "resources/Oscillator.fmu")
    return path


def test_the_master_applies_a_linear_transformation_as_libcosim_does(tmp_path):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    element = f'<ssc:LinearTransformation factor="{FACTOR!r}" offset="{OFFSET!r}"/>'
    ssp = oscillator_pair(tmp_path / "pair.ssp", element)
    out = tmp_path / "master.csv"
    cosim("run", ssp, "--step", STEP, "--algorithm", "jacobi", "--all-outputs", "--output", out)
    m = read_csv(out)
    # libcosim reads the same archive, unpacked (it runs an SSD from its folder).
    folder = tmp_path / "unpacked"
    shutil.unpack_archive(str(ssp), str(folder), "zip")
    ex = CosimExecution.from_ssp_file(str(folder), step_size=int(round(STEP * 1e9)))
    vr = {v.name: v.valueReference for v in read_model_description(str(OUT / "Oscillator.fmu")).modelVariables}
    a, b = ex.slave_index_from_instance_name("a"), ex.slave_index_from_instance_name("b")
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    steps = int(round(STOP / STEP))
    lib_a, lib_b = [], []
    for _ in range(steps):
        ex.step(step_count=1)
        lib_a.append(obs.last_real_values(a, [vr["x"]])[0])
        lib_b.append(obs.last_real_values(b, [vr["x"]])[0])
    assert np.array_equal(m["a.x"][1:], lib_a)
    # The transformed force moved b: without it b's trajectory would be that of an oscillator
    # pushed by a.x itself.
    worst = float(np.max(np.abs(m["b.x"][1:] - np.array(lib_b))))
    print(f"b.x through factor {FACTOR}, offset {OFFSET}: master vs libcosim, max difference {worst:.2e} m")
    assert worst == 0.0
    plain = oscillator_pair(tmp_path / "plain.ssp", '<ssc:LinearTransformation factor="1"/>')
    p = tmp_path / "plain.csv"
    cosim("run", plain, "--step", STEP, "--algorithm", "jacobi", "--all-outputs", "--output", p)
    assert not np.array_equal(read_csv(p)["b.x"], m["b.x"]), "the transformation changes the run"


def test_ends_of_different_units_without_a_transformation_are_refused_naming_both(tmp_path):
    ssp = oscillator_pair(tmp_path / "bare.ssp", "")
    r = cosim("run", ssp, "--step", STEP, "--output", tmp_path / "x.csv", check=False)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert 'connection a.x -> b.force: unit mismatch, "m" -> "N"' in r.stderr, r.stderr
    r = cosim("check", ssp, "--step", STEP, check=False)
    assert r.returncode != 0 and 'unit mismatch, "m" -> "N"' in r.stdout + r.stderr, r
    assert not (tmp_path / "x.csv").exists()
