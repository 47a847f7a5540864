use super::*;
use proptest::prelude::*;

fn real(name: &str, vr: u32, c: Causality, v: Variability, start: Option<f64>) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: Some(format!("the {name}")),
        causality: c,
        variability: v,
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        annotations: None,
        kind: VariableKind::Real(RealVariable {
            unit: Some("m".into()),
            start,
            ..Default::default()
        }),
    }
}

fn sample() -> ModelDescription {
    let vars = vec![
        real("u", 0, Causality::Input, Variability::Continuous, Some(0.0)),
        real("y", 1, Causality::Output, Variability::Continuous, None),
        real(
            "k",
            2,
            Causality::Parameter,
            Variability::Fixed,
            Some(1.5e-7),
        ),
        ScalarVariable {
            name: "on".into(),
            value_reference: 3,
            description: None,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            can_handle_multiple_set_per_time_instant: None,
            annotations: None,
            kind: VariableKind::Boolean(BooleanVariable {
                declared_type: None,
                start: Some(true),
            }),
        },
        ScalarVariable {
            name: "n".into(),
            value_reference: 4,
            description: Some("a <quoted> \"count\" & more".into()),
            causality: Causality::Parameter,
            variability: Variability::Tunable,
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            annotations: None,
            kind: VariableKind::Integer(IntegerVariable {
                declared_type: None,
                min: Some(1),
                max: Some(3),
                start: Some(2),
            }),
        },
    ];
    let ms = ModelDescription::derive_model_structure(&vars, |_| Some(vec![]));
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "Sample".into(),
        guid: "{01234567-89ab-cdef-0123-456789abcdef}".into(),
        description: Some("sample".into()),
        author: None,
        version: Some("1".into()),
        copyright: None,
        license: None,
        generation_tool: Some("test".into()),
        generation_date_and_time: Some("2026-12-13T10:00:00Z".into()),
        variable_naming_convention: Some("flat".into()),
        number_of_event_indicators: None,
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            model_identifier: "Sample".into(),
            can_handle_variable_communication_step_size: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            ..Default::default()
        }),
        unit_definitions: Some(UnitDefinitions {
            units: vec![Unit {
                name: "m".into(),
                base_unit: Some(BaseUnit {
                    m: 1,
                    ..Default::default()
                }),
                display_units: vec![DisplayUnit {
                    name: "mm".into(),
                    factor: Some(1000.0),
                    offset: None,
                }],
            }],
        }),
        type_definitions: None,
        log_categories: Some(LogCategories {
            categories: vec![Category {
                name: "logAll".into(),
                description: None,
            }],
        }),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(50.0),
            tolerance: None,
            step_size: Some(0.002),
        }),
        model_variables: ModelVariables { variables: vars },
        model_structure: ms,
    }
}

#[test]
fn round_trip_is_equal() {
    let md = sample();
    let xml = md.to_xml().unwrap();
    let back = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(md, back, "{xml}");
    assert!(md.validate().is_empty(), "{:?}", md.validate());
}

#[test]
fn written_xml_has_expected_shape() {
    let xml = sample().to_xml().unwrap();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
    assert!(
        xml.contains("<Unknown index=\"2\" dependencies=\"\"/>"),
        "{xml}"
    );
    assert!(
        xml.contains("start=\"0.00000015\"") || xml.contains("start=\"1.5e-7\""),
        "{xml}"
    );
    assert!(xml.contains("&lt;quoted&gt;"), "{xml}");
}

#[test]
fn reads_third_party_style() {
    // xs:boolean as 1/0, defaults left out, vendor annotations and unknown attributes present.
    let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="X" guid="{abc}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="X" canHandleVariableCommunicationStepSize="1" canGetAndSetFMUstate="true">
    <SourceFiles><File name="a.c"/></SourceFiles>
  </CoSimulation>
  <VendorAnnotations><Tool name="T"><Anything x="1"/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent"><Real/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1" causality="output"><Real/><Annotations><Tool name="T"/></Annotations></ScalarVariable>
    <ScalarVariable name="e" valueReference="0" causality="parameter" variability="fixed"><Enumeration declaredType="E" start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1 3" dependenciesKind="dependent fixed"/></Outputs>
    <InitialUnknowns><Unknown index="2"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;
    let md = ModelDescription::from_xml(xml).unwrap();
    let cs = md.co_simulation.as_ref().unwrap();
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(cs.can_get_and_set_fmu_state);
    assert!(!cs.can_serialize_fmu_state);
    assert_eq!(md.model_variables.variables.len(), 3);
    assert_eq!(
        md.model_variables.variables[0].causality,
        Causality::Independent
    );
    assert_eq!(
        md.model_variables.variables[2].base_type(),
        BaseType::Enumeration
    );
    let out = &md.model_structure.outputs.as_ref().unwrap().unknowns[0];
    assert_eq!(out.dependencies, Some(vec![1, 3]));
    // The enumeration's type is not defined: validation reports exactly that.
    let problems = md.validate();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(problems[0].message.contains("declaredType \"E\""));
}

#[test]
fn rejects_non_fmi2_and_malformed() {
    assert!(matches!(
        ModelDescription::from_xml(
            "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"a\" guid=\"b\"><ModelVariables/><ModelStructure/></fmiModelDescription>"
        ),
        Err(Error::Version(_))
    ));
    assert!(matches!(
        ModelDescription::from_xml("<fmiModelDescription fmiVersion=\"2.0\""),
        Err(Error::Read(_))
    ));
    assert!(ModelDescription::from_xml("").is_err());
}

#[test]
fn validation_catches_the_usual_mistakes() {
    let mut md = sample();
    md.generation_date_and_time = Some("13.12.2026".into());
    md.guid = String::new();
    md.model_variables.variables[0].initial = Some(Initial::Exact); // input with initial
    md.model_variables.variables[1].kind = VariableKind::Real(RealVariable {
        unit: Some("furlong".into()),
        start: Some(1.0), // calculated output with start
        ..Default::default()
    });
    md.model_variables.variables[3].variability = Variability::Continuous; // continuous Boolean
    md.model_structure.outputs = None;
    let problems = md.validate();
    let text: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
    let has = |s: &str| text.iter().any(|t| t.contains(s));
    assert!(has("generationDateAndTime"), "{text:?}");
    assert!(has("guid is empty"), "{text:?}");
    assert!(has("initial Exact is not allowed"), "{text:?}");
    assert!(has("furlong"), "{text:?}");
    assert!(has("a start value is not allowed"), "{text:?}");
    assert!(has("only allowed for Real"), "{text:?}");
    assert!(has("ModelStructure/Outputs"), "{text:?}");
}

#[test]
fn date_time_grammar() {
    for ok in [
        "2026-12-13T10:00:00Z",
        "2026-12-13T10:00:00",
        "2026-12-13T10:00:00.123+01:00",
    ] {
        assert!(validate::is_xs_date_time(ok), "{ok}");
    }
    for bad in [
        "2026-12-13",
        "2026-12-13 10:00:00",
        "2026-12-13T10:00:00.Z",
        "x026-12-13T10:00:00Z",
    ] {
        assert!(!validate::is_xs_date_time(bad), "{bad}");
    }
}

proptest! {
    #[test]
    fn reals_round_trip_exactly(start in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO,
                                desc in "[ -~]{0,40}") {
        let mut md = sample();
        md.model_variables.variables[2].kind = VariableKind::Real(RealVariable { start: Some(start), ..Default::default() });
        md.model_variables.variables[2].description = Some(desc);
        let back = ModelDescription::from_xml(&md.to_xml().unwrap()).unwrap();
        prop_assert_eq!(md, back);
    }
}
