use super::*;
use crate::{
    BooleanVariable, EnumerationVariable, IntegerVariable, ModelDescription, RealVariable,
    ScalarVariable, SimpleType, SimpleTypeKind, StringVariable, UnknownList, VariableKind,
};

fn scalar(
    name: &str,
    vr: u32,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    kind: VariableKind,
) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: Some(format!("the {name}")),
        causality,
        variability,
        initial,
        can_handle_multiple_set_per_time_instant: None,
        kind,
        annotations: None,
    }
}

fn real(unit: Option<&str>, start: Option<f64>, derivative: Option<u32>) -> VariableKind {
    VariableKind::Real(RealVariable {
        unit: unit.map(str::to_owned),
        start,
        derivative,
        ..Default::default()
    })
}

fn unknown(index: u32, dependencies: Option<Vec<u32>>) -> crate::Unknown {
    crate::Unknown {
        index,
        dependencies,
        dependencies_kind: None,
    }
}

/// A small FMI 2.0 description whose value references are not its positions, so that an index
/// taken for a value reference (or the other way round) shows.
pub(super) fn sample() -> ModelDescription {
    use Causality as C;
    use Variability as V;
    let vars = vec![
        scalar(
            "u",
            7,
            C::Input,
            V::Continuous,
            None,
            real(Some("m"), Some(0.5), None),
        ),
        scalar(
            "x",
            3,
            C::Local,
            V::Continuous,
            Some(Initial::Exact),
            real(Some("m"), Some(1.0), None),
        ),
        // The derivative of x, the 2nd variable (FMI 2.0 names the state by 1-based index).
        scalar(
            "der_x",
            5,
            C::Local,
            V::Continuous,
            Some(Initial::Calculated),
            real(Some("m/s"), None, Some(2)),
        ),
        scalar(
            "y",
            0,
            C::Output,
            V::Continuous,
            None,
            real(Some("rad"), None, None),
        ),
        scalar(
            "label",
            2,
            C::Parameter,
            V::Fixed,
            None,
            VariableKind::String(StringVariable {
                declared_type: None,
                start: Some("a \"label\" & <more>".into()),
            }),
        ),
        scalar(
            "mode",
            4,
            C::Parameter,
            V::Fixed,
            None,
            VariableKind::Enumeration(EnumerationVariable {
                declared_type: "Mode".into(),
                min: None,
                max: None,
                start: Some(2),
            }),
        ),
        scalar(
            "n",
            1,
            C::Parameter,
            V::Tunable,
            None,
            VariableKind::Integer(IntegerVariable {
                declared_type: None,
                min: Some(1),
                max: Some(3),
                start: Some(2),
            }),
        ),
        scalar(
            "on",
            6,
            C::Parameter,
            V::Fixed,
            None,
            VariableKind::Boolean(BooleanVariable {
                declared_type: None,
                start: Some(true),
            }),
        ),
    ];
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "Sample".into(),
        guid: "{01234567-89ab-cdef-0123-456789abcdef}".into(),
        description: Some("sample".into()),
        author: Some("someone".into()),
        version: Some("1".into()),
        copyright: None,
        license: Some("MIT".into()),
        generation_tool: Some("test".into()),
        generation_date_and_time: Some("2026-12-13T10:00:00Z".into()),
        variable_naming_convention: Some("flat".into()),
        number_of_event_indicators: Some(0),
        model_exchange: Some(crate::ModelExchange {
            model_identifier: "Sample".into(),
            completed_integrator_step_not_needed: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            ..Default::default()
        }),
        co_simulation: Some(crate::CoSimulation {
            model_identifier: "Sample".into(),
            can_handle_variable_communication_step_size: true,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            provides_directional_derivative: true,
            ..Default::default()
        }),
        unit_definitions: Some(crate::UnitDefinitions {
            units: ["m", "m/s", "rad"]
                .into_iter()
                .map(|u| crate::Unit {
                    name: u.into(),
                    base_unit: Some(crate::BaseUnit {
                        m: i32::from(u.starts_with('m')),
                        s: -i32::from(u == "m/s"),
                        rad: i32::from(u == "rad"),
                        ..Default::default()
                    }),
                    display_units: if u == "rad" {
                        vec![crate::DisplayUnit {
                            name: "deg".into(),
                            factor: Some(57.29577951308232),
                            offset: None,
                        }]
                    } else {
                        vec![]
                    },
                })
                .collect(),
        }),
        type_definitions: Some(crate::TypeDefinitions {
            simple_types: vec![SimpleType {
                name: "Mode".into(),
                description: None,
                kind: SimpleTypeKind::Enumeration(crate::EnumerationType {
                    quantity: None,
                    items: vec![
                        crate::EnumerationItem {
                            name: "slow".into(),
                            value: 1,
                            description: None,
                        },
                        crate::EnumerationItem {
                            name: "fast".into(),
                            value: 2,
                            description: Some("quick".into()),
                        },
                    ],
                }),
            }],
        }),
        log_categories: Some(crate::LogCategories {
            categories: vec![crate::Category {
                name: "logAll".into(),
                description: Some("everything".into()),
            }],
        }),
        default_experiment: Some(crate::DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: None,
            step_size: Some(0.01),
        }),
        model_variables: crate::ModelVariables { variables: vars },
        model_structure: crate::ModelStructure {
            // y (4th) on u (1st) and x (2nd); der_x (3rd) on x; y initially on nothing, der_x
            // initially on every known (no list).
            outputs: Some(UnknownList {
                unknowns: vec![unknown(4, Some(vec![1, 2]))],
            }),
            derivatives: Some(UnknownList {
                unknowns: vec![unknown(3, Some(vec![2]))],
            }),
            initial_unknowns: Some(UnknownList {
                unknowns: vec![unknown(3, None), unknown(4, Some(vec![]))],
            }),
        },
    }
}

fn converted() -> Fmi3ModelDescription {
    from_fmi2(&sample()).expect("converts")
}

fn float64<'a>(md: &'a Fmi3ModelDescription, name: &str) -> &'a Float64 {
    match md.variable(name) {
        Some(Variable::Float64(f)) => f,
        other => panic!("{name}: {other:?}"),
    }
}

#[test]
fn the_sample_is_a_valid_fmi2_description() {
    assert_eq!(sample().validate(), vec![]);
}

#[test]
fn the_root_keeps_the_fmi2_facts_and_the_guid_becomes_the_instantiation_token() {
    let md = converted();
    let two = sample();
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.instantiation_token, two.guid);
    assert_eq!(md.model_name, two.model_name);
    assert_eq!(md.description, two.description);
    assert_eq!(md.author, two.author);
    assert_eq!(md.version, two.version);
    assert_eq!(md.license, two.license);
    assert_eq!(md.generation_tool, two.generation_tool);
    assert_eq!(md.generation_date_and_time, two.generation_date_and_time);
    assert_eq!(
        md.variable_naming_convention,
        two.variable_naming_convention
    );
    assert_eq!(md.default_experiment, two.default_experiment);
    assert_eq!(md.log_categories, two.log_categories);
    assert_eq!(md.validate(), vec![]);
}

#[test]
fn the_interfaces_carry_the_fmi2_flags_under_fmi3_names() {
    let md = converted();
    let cs = md.co_simulation.as_ref().expect("CS");
    assert_eq!(cs.model_identifier, "Sample");
    assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state);
    assert!(cs.provides_directional_derivatives);
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(!cs.has_event_mode && !cs.needs_execution_tool);
    let me = md.model_exchange.as_ref().expect("ME");
    assert_eq!(me.model_identifier, "Sample");
    assert!(!me.provides_directional_derivatives);
    // FMI 2.0 says completedIntegratorStepNotNeeded: FMI 3.0 says it is not needed either.
    assert!(!me.needs_completed_integrator_step);
    let mut cs_only = sample();
    cs_only.model_exchange = None;
    assert_eq!(from_fmi2(&cs_only).expect("converts").model_exchange, None);
}

#[test]
fn time_comes_first_as_the_one_independent_variable_with_the_next_value_reference() {
    let md = converted();
    let first = &md.model_variables.variables[0];
    assert_eq!(md.independent(), Some(first));
    let Variable::Float64(t) = first else {
        panic!("{first:?}")
    };
    // The sample's value references are 0..=7: time takes 8, the number of variables.
    assert_eq!(
        (t.name.as_str(), t.value_reference, t.start, t.initial),
        (TIME_NAME, 8, None, None)
    );
    assert_eq!(t.causality, Causality::Independent);
    assert_eq!(t.variability, Some(Variability::Continuous));
    assert_eq!(t.description.as_deref(), Some(TIME_DESCRIPTION));
    let xml = md.to_xml().expect("xml");
    assert!(
        xml.contains("<Float64 name=\"time\" valueReference=\"8\" description=\"Simulation time\" causality=\"independent\" variability=\"continuous\"/>"),
        "{xml}"
    );
    assert_eq!(md.model_variables.variables.len(), 9);
}

#[test]
fn every_variable_keeps_its_name_value_reference_and_attributes() {
    let two = sample();
    let md = converted();
    for (v2, v3) in two
        .model_variables
        .variables
        .iter()
        .zip(&md.model_variables.variables[1..])
    {
        let c = v3.common();
        assert_eq!(
            (c.name, c.value_reference),
            (v2.name.as_str(), v2.value_reference)
        );
        assert_eq!(c.causality, v2.causality);
        assert_eq!(c.variability, Some(v2.variability));
        assert_eq!(c.initial, v2.initial);
        assert_eq!(c.description, v2.description.as_deref());
        assert_eq!(v3.has_start(), v2.has_start(), "{}", v2.name);
    }
    let u = float64(&md, "u");
    assert_eq!((u.unit.as_deref(), u.start), (Some("m"), Some(0.5)));
    let Some(Variable::Int32(n)) = md.variable("n") else {
        panic!()
    };
    assert_eq!((n.min, n.max, n.start), (Some(1), Some(3), Some(2)));
    let Some(Variable::Boolean(on)) = md.variable("on") else {
        panic!()
    };
    assert_eq!(on.start, Some(true));
    let Some(Variable::Enumeration(mode)) = md.variable("mode") else {
        panic!()
    };
    assert_eq!(
        (mode.declared_type.as_deref(), mode.start),
        (Some("Mode"), Some(2))
    );
    let Some(TypeDefinition::EnumerationType(t)) =
        md.type_definitions.as_ref().map(|t| &t.types[0])
    else {
        panic!()
    };
    assert_eq!(
        (t.name.as_str(), t.items.len(), t.items[1].value),
        ("Mode", 2, 2)
    );
    let units = &md.unit_definitions.as_ref().expect("units").units;
    assert_eq!(units[2].name, "rad");
    assert_eq!(units[2].display_units[0].name, "deg");
    assert_eq!(
        units[1].base_unit.as_ref().map(|b| (b.m, b.s)),
        Some((1, -1))
    );
}

#[test]
fn a_derivative_names_its_state_by_value_reference() {
    let md = converted();
    // x is the 2nd variable of the 2.0 description and has value reference 3.
    assert_eq!(float64(&md, "der_x").derivative, Some(3));
    assert_eq!(float64(&md, "x").derivative, None);
}

#[test]
fn a_string_start_is_a_start_element() {
    let md = converted();
    let Some(Variable::String(s)) = md.variable("label") else {
        panic!()
    };
    assert_eq!(
        s.start,
        vec![StringStart {
            value: "a \"label\" & <more>".into()
        }]
    );
    let xml = md.to_xml().expect("xml");
    let at = xml
        .find("<String name=\"label\"")
        .expect("the String element");
    let element = &xml[at..at + xml[at..].find("</String>").expect("closed")];
    assert!(!element.contains(" start="), "{element}");
    assert!(
        element.contains("<Start value=\"a &quot;label&quot; &amp; &lt;more&gt;\"/>"),
        "{element}"
    );
}

#[test]
fn the_model_structure_names_value_references_in_the_schemas_order() {
    let md = converted();
    let s = &md.model_structure;
    let list = |u: &[Unknown]| -> Vec<(u32, Option<Vec<u32>>)> {
        u.iter()
            .map(|u| (u.value_reference, u.dependencies.clone()))
            .collect()
    };
    // y = vr 0 on u = 7 and x = 3; der_x = 5 on x = 3.
    assert_eq!(list(&s.outputs), vec![(0, Some(vec![7, 3]))]);
    assert_eq!(
        list(&s.continuous_state_derivatives),
        vec![(5, Some(vec![3]))]
    );
    assert_eq!(
        list(&s.initial_unknowns),
        vec![(5, None), (0, Some(vec![]))]
    );
    let xml = md.to_xml().expect("xml");
    let output = xml.find("<Output valueReference=\"0\" dependencies=\"7 3\"/>");
    let derivative =
        xml.find("<ContinuousStateDerivative valueReference=\"5\" dependencies=\"3\"/>");
    let initial = xml.find("<InitialUnknown valueReference=\"5\"/>");
    let empty = xml.find("<InitialUnknown valueReference=\"0\" dependencies=\"\"/>");
    assert!(
        output.is_some() && derivative.is_some() && initial.is_some() && empty.is_some(),
        "{xml}"
    );
    assert!(
        output < derivative && derivative < initial && initial < empty,
        "{xml}"
    );
}

#[test]
fn what_fmi3_cannot_say_is_refused() {
    let mut md = sample();
    md.model_variables.variables[3].name = TIME_NAME.into();
    let e = from_fmi2(&md).expect_err("a variable named time");
    assert!(matches!(e, Error::NameTaken(ref n) if n == "time"), "{e}");
    let mut md = sample();
    md.model_variables.variables[0].causality = Causality::Independent;
    assert!(matches!(from_fmi2(&md), Err(Error::Independent(n)) if n == "u"));
    let mut md = sample();
    md.model_variables.variables[1].value_reference = 7;
    let e = from_fmi2(&md).expect_err("a shared value reference");
    assert_eq!(
        e.to_string(),
        "variables \"u\" and \"x\" share value reference 7; FMI 3.0 needs unique ones"
    );
    let mut md = sample();
    if let VariableKind::Real(r) = &mut md.model_variables.variables[2].kind {
        r.derivative = Some(9);
    }
    let e = from_fmi2(&md).expect_err("a derivative past the end");
    assert_eq!(
        e.to_string(),
        "variable \"der_x\": derivative: index 9 names no variable (1..=8)"
    );
    let mut md = sample();
    md.model_structure.outputs = Some(UnknownList {
        unknowns: vec![unknown(4, Some(vec![0]))],
    });
    let e = from_fmi2(&md).expect_err("index 0");
    assert!(matches!(e, Error::Index { index: 0, .. }), "{e}");
    let mut md = sample();
    md.model_variables.variables[0].value_reference = u32::MAX;
    assert!(matches!(from_fmi2(&md), Err(Error::NoValueReference)));
}

#[test]
fn written_and_read_back_it_is_equal() {
    let md = converted();
    let xml = md.to_xml().expect("xml");
    assert!(
        xml.starts_with(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"3.0\""
        ),
        "{xml}"
    );
    assert_eq!(Fmi3ModelDescription::from_xml(&xml).expect("reads"), md);
    let mut cs_only = sample();
    cs_only.model_exchange = None;
    cs_only.type_definitions = None;
    cs_only.unit_definitions = None;
    for v in &mut cs_only.model_variables.variables {
        if let VariableKind::Real(r) = &mut v.kind {
            r.unit = None;
        }
    }
    let md = from_fmi2(&cs_only).expect("converts");
    let xml = md.to_xml().expect("xml");
    assert_eq!(Fmi3ModelDescription::from_xml(&xml).expect("reads"), md);
}

#[test]
fn an_fmi2_document_or_garbage_does_not_read_as_fmi3() {
    let two = sample().to_xml().expect("xml");
    assert!(Fmi3ModelDescription::from_xml(&two).is_err());
    let xml = converted()
        .to_xml()
        .expect("xml")
        .replace("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\"");
    assert!(matches!(Fmi3ModelDescription::from_xml(&xml), Err(Error::Version(v)) if v == "2.0"));
    assert!(matches!(
        Fmi3ModelDescription::from_xml("<fmiModelDescription"),
        Err(Error::Read(_))
    ));
}

#[test]
fn a_third_party_description_reads_with_the_defaults_of_fmi3() {
    let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Ball" instantiationToken="{1}">
  <CoSimulation modelIdentifier="Ball" canHandleVariableCommunicationStepSize="true" vendorFlag="x">
    <Annotations><Annotation type="t"/></Annotations>
  </CoSimulation>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="h" valueReference="1" causality="output" initial="exact" start="1">
      <Annotations><Annotation type="t"><x/></Annotation></Annotations>
    </Float64>
    <Float64 name="der(h)" valueReference="2" derivative="1"/>
    <Int32 name="count" valueReference="3" causality="output"/>
    <Boolean name="flag" valueReference="4" causality="parameter" start="false"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1"/>
    <Output valueReference="3"/>
    <ContinuousStateDerivative valueReference="2" dependencies="1" dependenciesKind="dependent"/>
  </ModelStructure>
</fmiModelDescription>"#;
    let md = Fmi3ModelDescription::from_xml(xml).expect("reads");
    assert_eq!(md.validate(), vec![]);
    let vars = &md.model_variables.variables;
    assert_eq!(vars.len(), 5);
    assert_eq!(vars[2].variability(), Variability::Continuous);
    assert_eq!(vars[2].initial(), Some(Initial::Calculated));
    assert_eq!(vars[3].variability(), Variability::Discrete);
    assert_eq!(vars[4].variability(), Variability::Fixed);
    assert_eq!(vars[4].initial(), Some(Initial::Exact));
    assert_eq!(md.independent().map(Variable::value_reference), Some(0));
    assert!(
        md.co_simulation
            .as_ref()
            .is_some_and(|c| c.can_handle_variable_communication_step_size)
    );
}

/// The attributes the FMI 3.0 XSDs declare, copied from fmpy's copy of them:
/// `fmi3ModelDescription.xsd` (the root), `fmi3InterfaceType.xsd` (fmi3InterfaceType,
/// fmi3ModelExchange, fmi3CoSimulation). Both accept any other attribute, so a misspelled flag
/// would validate and read as false.
const ROOT_ATTRIBUTES: &[&str] = &[
    "fmiVersion",
    "modelName",
    "instantiationToken",
    "description",
    "author",
    "version",
    "copyright",
    "license",
    "generationTool",
    "generationDateAndTime",
    "variableNamingConvention",
];
const INTERFACE_ATTRIBUTES: &[&str] = &[
    "modelIdentifier",
    "needsExecutionTool",
    "canBeInstantiatedOnlyOncePerProcess",
    "canGetAndSetFMUState",
    "canSerializeFMUState",
    "providesDirectionalDerivatives",
    "providesAdjointDerivatives",
    "providesPerElementDependencies",
];
const MODEL_EXCHANGE_ATTRIBUTES: &[&str] = &[
    "needsCompletedIntegratorStep",
    "providesEvaluateDiscreteStates",
];
const CO_SIMULATION_ATTRIBUTES: &[&str] = &[
    "canHandleVariableCommunicationStepSize",
    "fixedInternalStepSize",
    "maxOutputDerivativeOrder",
    "recommendedIntermediateInputSmoothness",
    "providesIntermediateUpdate",
    "mightReturnEarlyFromDoStep",
    "canReturnEarlyAfterIntermediateUpdate",
    "hasEventMode",
    "providesEvaluateDiscreteStates",
];

/// The attribute names of the first element `tag` of `xml`.
fn attributes_of(xml: &str, tag: &str) -> Vec<String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    loop {
        match reader.read_event().expect("well-formed") {
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e)
                if e.name().into_inner() == tag =>
            {
                return e
                    .attributes()
                    .map(|a| a.expect("attribute").key.into_inner().to_owned())
                    .collect();
            }
            quick_xml::events::Event::Eof => panic!("no <{tag}>"),
            _ => {}
        }
    }
}

#[test]
fn every_attribute_of_the_root_and_the_interfaces_is_one_the_schema_declares() {
    let xml = converted().to_xml().expect("xml");
    let root = attributes_of(&xml, "fmiModelDescription");
    assert!(
        root.iter().all(|a| ROOT_ATTRIBUTES.contains(&a.as_str())),
        "{root:?}"
    );
    let me = attributes_of(&xml, "ModelExchange");
    let cs = attributes_of(&xml, "CoSimulation");
    for (attributes, own) in [
        (&me, MODEL_EXCHANGE_ATTRIBUTES),
        (&cs, CO_SIMULATION_ATTRIBUTES),
    ] {
        for a in attributes {
            assert!(
                INTERFACE_ATTRIBUTES.contains(&a.as_str()) || own.contains(&a.as_str()),
                "{a} is not declared by the XSD"
            );
        }
    }
    // The flags are written whether true or false, so that no importer falls back on a default.
    for flag in [
        "canGetAndSetFMUState",
        "canSerializeFMUState",
        "providesDirectionalDerivatives",
        "needsExecutionTool",
        "canBeInstantiatedOnlyOncePerProcess",
    ] {
        assert!(
            me.iter().any(|a| a == flag) && cs.iter().any(|a| a == flag),
            "{flag}"
        );
    }
    for flag in [
        "canHandleVariableCommunicationStepSize",
        "hasEventMode",
        "canReturnEarlyAfterIntermediateUpdate",
        "providesIntermediateUpdate",
        "providesAdjointDerivatives",
    ] {
        assert!(cs.iter().any(|a| a == flag), "{flag}");
    }
    for flag in [
        "needsCompletedIntegratorStep",
        "providesEvaluateDiscreteStates",
    ] {
        assert!(me.iter().any(|a| a == flag), "{flag}");
    }
}

#[test]
fn validation_finds_the_broken_rules() {
    let ok = converted();
    type Break = fn(&mut Fmi3ModelDescription);
    let cases: &[(&str, Break, &str)] = &[
        (
            "a second time",
            |md| {
                let t = md.model_variables.variables[0].clone();
                if let Variable::Float64(mut t) = t {
                    t.name = "t2".into();
                    t.value_reference = 99;
                    md.model_variables.variables.push(Variable::Float64(t));
                }
            },
            "ModelVariables: exactly one independent variable is required, found [\"time\", \"t2\"]",
        ),
        (
            "no time",
            |md| {
                md.model_variables.variables.remove(0);
            },
            "ModelVariables: exactly one independent variable is required, found []",
        ),
        (
            "a shared value reference",
            |md| {
                if let Variable::Float64(t) = &mut md.model_variables.variables[0] {
                    t.value_reference = 7;
                }
            },
            "variable \"u\": value reference 7 is also that of \"time\"",
        ),
        (
            "a shared name",
            |md| {
                if let Variable::Float64(t) = &mut md.model_variables.variables[0] {
                    t.name = "u".into();
                }
            },
            "variable \"u\": the name is not unique",
        ),
        (
            "a derivative by index",
            |md| {
                if let Some(Variable::Float64(f)) = md
                    .model_variables
                    .variables
                    .iter_mut()
                    .find(|v| v.name() == "der_x")
                {
                    f.derivative = Some(2);
                }
            },
            "variable \"der_x\": derivative 2 is the value reference of String \"label\", not of a Float64",
        ),
        (
            "a derivative of nothing",
            |md| {
                if let Some(Variable::Float64(f)) = md
                    .model_variables
                    .variables
                    .iter_mut()
                    .find(|v| v.name() == "der_x")
                {
                    f.derivative = Some(42);
                }
            },
            "variable \"der_x\": derivative 42 is the value reference of no variable",
        ),
        (
            "an unknown of nothing",
            |md| md.model_structure.initial_unknowns[0].value_reference = 42,
            "ModelStructure/InitialUnknown 42: names no variable",
        ),
        (
            "a dependency on a parameter",
            |md| md.model_structure.outputs[0].dependencies = Some(vec![1]),
            "ModelStructure/Output 0: depends on \"n\", which is not known here (not an input, state or the independent variable)",
        ),
        (
            "an output left out",
            |md| md.model_structure.outputs.clear(),
            "variable \"y\": an output missing from ModelStructure/Output",
        ),
        (
            "a time with a start",
            |md| {
                if let Variable::Float64(t) = &mut md.model_variables.variables[0] {
                    t.start = Some(0.0);
                }
            },
            "variable \"time\": a start value is not allowed (causality Independent, initial None)",
        ),
        (
            "a derivative that is not one",
            |md| md.model_structure.continuous_state_derivatives[0].value_reference = 0,
            "ModelStructure/ContinuousStateDerivative 0: \"y\" has no derivative attribute",
        ),
        (
            "an unknown unit",
            |md| {
                md.unit_definitions = None;
            },
            "variable \"u\": unit \"m\" is not defined in UnitDefinitions",
        ),
    ];
    for (what, break_it, expected) in cases {
        let mut md = ok.clone();
        break_it(&mut md);
        let problems: Vec<String> = md.validate().iter().map(ToString::to_string).collect();
        assert!(
            problems.iter().any(|p| p == expected),
            "{what}: {problems:#?}"
        );
    }
}
