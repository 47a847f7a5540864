"""The FMI 3.0 twin of every FMU of the manifest (build-fmu writes out/fmi3/<Model>.fmu beside
out/<Model>.fmu): its modelDescription.xml is valid against fmpy's copy of the FMI 3.0 XSDs, says
of every variable what the FMI 2.0 twin says, adds the independent variable `time`, spells every
flag as the schema declares it, and the archive holds the FMI 2.0 FMU's binaries and files."""
import pathlib
import zipfile

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from lxml import etree

from conftest import OUT, every_fmu, fmu_path

SCHEMA = pathlib.Path(fmpy.__file__).parent / "schema" / "fmi3"
XS = {"xs": "http://www.w3.org/2001/XMLSchema"}
# FMI 2.0 platform folders and the FMI 3.0 platform tuples of the same binaries.
FMI3_FOLDERS = {"linux64": "x86_64-linux", "win64": "x86_64-windows"}


def fmu3_path(model_identifier):
    p = OUT / "fmi3" / f"{model_identifier}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: run `cargo run --release -p build-fmu -- --out out ...` first")
    return p


def xml_of(path):
    with zipfile.ZipFile(path) as z:
        return z.read("modelDescription.xml")


def declared_attributes():
    """The attributes the FMI 3.0 XSDs declare on the root (fmi3ModelDescription.xsd) and on each
    interface (fmi3InterfaceType.xsd: the common fmi3InterfaceType and its extensions)."""
    root = etree.parse(str(SCHEMA / "fmi3ModelDescription.xsd"))
    interfaces = etree.parse(str(SCHEMA / "fmi3InterfaceType.xsd"))

    def of_type(name):
        return set(interfaces.xpath(f"//xs:complexType[@name='{name}']//xs:attribute/@name",
                                    namespaces=XS))
    common = of_type("fmi3InterfaceType")
    return {
        "fmiModelDescription": set(root.xpath(
            "/xs:schema/xs:element[@name='fmiModelDescription']/xs:complexType/xs:attribute/@name",
            namespaces=XS)),
        "ModelExchange": common | of_type("fmi3ModelExchange"),
        "CoSimulation": common | of_type("fmi3CoSimulation"),
    }


def test_the_schemas_declare_the_flags_this_test_relies_on():
    """The XSD reading finds the declarations (so that an empty reading cannot pass the test
    below)."""
    d = declared_attributes()
    assert {"fmiVersion", "instantiationToken", "modelName"} <= d["fmiModelDescription"]
    assert {"canGetAndSetFMUState", "needsCompletedIntegratorStep"} <= d["ModelExchange"]
    assert {"hasEventMode", "canHandleVariableCommunicationStepSize"} <= d["CoSimulation"]
    assert "canGetAndSetFMUstate" not in d["CoSimulation"]
    assert "hasEventMode" not in d["ModelExchange"]


@pytest.mark.parametrize("fmu", every_fmu())
def test_the_fmi3_description_is_valid_against_the_fmi3_schema(fmu):
    schema = etree.XMLSchema(file=str(SCHEMA / "fmi3ModelDescription.xsd"))
    doc = etree.fromstring(xml_of(fmu3_path(fmu["model_identifier"])))
    assert schema.validate(doc), [str(e) for e in schema.error_log]
    assert doc.get("fmiVersion") == "3.0"


@pytest.mark.parametrize("fmu", every_fmu())
def test_fmpys_validation_reports_nothing_on_the_fmi3_twin(fmu):
    """fmpy's validate_fmu reads and checks the description (schema, names, start values,
    combinations, units, ModelStructure); it does not load the binary."""
    assert validate_fmu(str(fmu3_path(fmu["model_identifier"]))) == []


@pytest.mark.parametrize("fmu", every_fmu())
def test_every_attribute_of_the_root_and_the_interfaces_is_declared_by_the_schema(fmu):
    """The interface schema accepts any attribute, so a misspelled flag would validate and read
    as false: every attribute written must be one the XSD declares."""
    declared = declared_attributes()
    doc = etree.fromstring(xml_of(fmu3_path(fmu["model_identifier"])))
    elements = {"fmiModelDescription": doc, "CoSimulation": doc.find("CoSimulation"),
                "ModelExchange": doc.find("ModelExchange")}
    assert elements["CoSimulation"] is not None
    for tag, element in elements.items():
        if element is None:
            continue
        stray = set(element.attrib) - declared[tag]
        assert not stray, f"<{tag}> has attributes the FMI 3.0 XSD does not declare: {stray}"
    cs = elements["CoSimulation"].attrib
    for flag in ("canGetAndSetFMUState", "canSerializeFMUState", "providesDirectionalDerivatives",
                 "needsExecutionTool", "canBeInstantiatedOnlyOncePerProcess", "hasEventMode",
                 "canHandleVariableCommunicationStepSize", "canReturnEarlyAfterIntermediateUpdate",
                 "providesIntermediateUpdate", "providesAdjointDerivatives"):
        assert cs.get(flag) in ("true", "false"), flag
    assert (cs["needsExecutionTool"], cs["hasEventMode"]) == ("false", "false")


def names(variables):
    return sorted(v.name for v in variables)


@pytest.mark.parametrize("fmu", every_fmu())
def test_the_fmi3_twin_says_of_every_variable_what_the_fmi2_fmu_says(fmu):
    ident = fmu["model_identifier"]
    two = read_model_description(str(fmu_path(ident)))
    three = read_model_description(str(fmu3_path(ident)))
    assert three.fmiVersion == "3.0"
    assert three.instantiationToken == two.guid
    assert three.coSimulation.modelIdentifier == two.coSimulation.modelIdentifier == ident
    assert (three.modelExchange is None) == (two.modelExchange is None)
    assert three.modelName == two.modelName and three.description == two.description
    # The independent variable comes first, under the value reference after the table's.
    time = three.modelVariables[0]
    assert (time.name, time.causality, time.variability, time.type, time.start) == (
        "time", "independent", "continuous", "Float64", None)
    assert time.valueReference == len(two.modelVariables)
    assert sum(v.causality == "independent" for v in three.modelVariables) == 1
    by_name = {v.name: v for v in three.modelVariables[1:]}
    assert list(by_name) == [v.name for v in two.modelVariables]
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String",
             "Enumeration": "Enumeration"}
    for v2 in two.modelVariables:
        v3 = by_name[v2.name]
        facts = ("valueReference", "causality", "variability", "initial", "unit", "displayUnit",
                 "start", "min", "max", "nominal", "description")
        assert {f: getattr(v3, f) for f in facts} == {f: getattr(v2, f) for f in facts}, v2.name
        assert v3.type == types[v2.type], v2.name
        # fmpy resolves derivative to the state variable: by index in 2.0, by value reference in 3.0.
        assert getattr(v3.derivative, "name", None) == getattr(v2.derivative, "name", None), v2.name
    for attr in ("outputs", "derivatives", "initialUnknowns"):
        u2, u3 = getattr(two, attr), getattr(three, attr)
        assert [u.variable.name for u in u3] == [u.variable.name for u in u2], attr
        for a, b in zip(u2, u3):
            deps = [None if u.dependencies is None else names(u.dependencies) for u in (a, b)]
            assert deps[0] == deps[1], (attr, a.variable.name)
    units = lambda md: {u.name: [d.name for d in u.displayUnits] for u in md.unitDefinitions}
    assert units(three) == units(two)
    de2, de3 = two.defaultExperiment, three.defaultExperiment
    assert (de3.startTime, de3.stopTime, de3.stepSize) == (de2.startTime, de2.stopTime, de2.stepSize)


@pytest.mark.parametrize("fmu", every_fmu())
def test_the_fmi3_twin_holds_the_fmi2_fmus_binaries_and_files(fmu):
    """The same bytes under FMI 3.0's platform folders, and every other file of the FMI 2.0 FMU
    (documentation, licences, icon, extra/), but the description."""
    ident = fmu["model_identifier"]
    with zipfile.ZipFile(fmu_path(ident)) as z2, zipfile.ZipFile(fmu3_path(ident)) as z3:
        def moved(name):
            parts = name.split("/")
            if parts[0] == "binaries" and len(parts) == 3:
                parts[1] = FMI3_FOLDERS[parts[1]]
            return "/".join(parts)
        files2 = {moved(n): z2.read(n) for n in z2.namelist() if not n.endswith("/")}
        files3 = {n: z3.read(n) for n in z3.namelist() if not n.endswith("/")}
    assert files2.pop("modelDescription.xml") != files3.pop("modelDescription.xml")
    assert sorted(files3) == sorted(files2)
    assert files3 == files2
    assert {n for n in files3 if n.startswith("binaries/")} == {
        f"binaries/{FMI3_FOLDERS[p]}/{ident}.{'dll' if p == 'win64' else 'so'}"
        for p in fmu["platforms"]}
