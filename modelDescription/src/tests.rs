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
    let ms = ModelDescription::derive_model_structure(&vars, |_| Some(vec![]), |_| None);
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
    // Read leniently, validated strictly: the enumeration's type is not defined, and an output
    // depends on a parameter while stepping (FMI 2.0 allows inputs, states and the independent
    // variable there); validation reports exactly these two.
    let problems: Vec<String> = md.validate().iter().map(|p| p.to_string()).collect();
    assert_eq!(problems.len(), 2, "{problems:?}");
    assert!(problems[0].contains("declaredType \"E\""), "{problems:?}");
    assert!(
        problems[1].contains("dependency 3 (e) of index 2 is not an input"),
        "{problems:?}"
    );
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

/// A mutation of the sample and the problem it must produce.
type Case = (&'static str, fn(&mut ModelDescription), &'static str);

fn var(md: &mut ModelDescription, i: usize) -> &mut ScalarVariable {
    &mut md.model_variables.variables[i]
}

fn real_of(v: &mut ScalarVariable) -> &mut RealVariable {
    match &mut v.kind {
        VariableKind::Real(r) => r,
        _ => panic!("not a Real"),
    }
}

fn int_of(v: &mut ScalarVariable) -> &mut IntegerVariable {
    match &mut v.kind {
        VariableKind::Integer(r) => r,
        _ => panic!("not an Integer"),
    }
}

/// Every validation rule has an input that breaks it, so disabling any rule fails a test.
/// Indices of the sample: 0 input u (Real), 1 output y (Real), 2 parameter k (Real), 3 parameter
/// on (Boolean), 4 parameter n (Integer in [1, 3]).
const CASES: &[Case] = &[
    (
        "version",
        |m| m.fmi_version = "3.0".into(),
        "fmiVersion is \"3.0\"",
    ),
    ("model name", |m| m.model_name.clear(), "modelName is empty"),
    ("guid", |m| m.guid = " ".into(), "guid is empty"),
    (
        "date",
        |m| m.generation_date_and_time = Some("yesterday".into()),
        "is not an xs:dateTime",
    ),
    (
        "naming",
        |m| m.variable_naming_convention = Some("nested".into()),
        "neither flat nor structured",
    ),
    (
        "no kind",
        |m| m.co_simulation = None,
        "neither CoSimulation nor ModelExchange",
    ),
    (
        "identifier",
        |m| m.co_simulation.as_mut().unwrap().model_identifier = "9 lives".into(),
        "is not a valid C identifier",
    ),
    (
        "serialize without get/set",
        |m| m.co_simulation.as_mut().unwrap().can_get_and_set_fmu_state = false,
        "canSerializeFMUstate requires canGetAndSetFMUstate",
    ),
    (
        "stop before start",
        |m| m.default_experiment.as_mut().unwrap().stop_time = Some(-1.0),
        "stopTime -1 is before startTime 0",
    ),
    (
        "step size",
        |m| m.default_experiment.as_mut().unwrap().step_size = Some(0.0),
        "stepSize must be positive",
    ),
    (
        "unit twice",
        |m| {
            let u = m.unit_definitions.as_ref().unwrap().units[0].clone();
            m.unit_definitions.as_mut().unwrap().units.push(u);
        },
        "unit \"m\" is defined twice",
    ),
    (
        "simple type unit",
        |m| {
            m.type_definitions = Some(TypeDefinitions {
                simple_types: vec![SimpleType {
                    name: "Len".into(),
                    description: None,
                    kind: SimpleTypeKind::Real(RealType {
                        unit: Some("ft".into()),
                        ..Default::default()
                    }),
                }],
            })
        },
        "SimpleType \"Len\": unit \"ft\" is not defined",
    ),
    (
        "empty enumeration",
        |m| {
            m.type_definitions = Some(TypeDefinitions {
                simple_types: vec![SimpleType {
                    name: "Mode".into(),
                    description: None,
                    kind: SimpleTypeKind::Enumeration(EnumerationType::default()),
                }],
            })
        },
        "an enumeration needs at least one Item",
    ),
    (
        "type twice",
        |m| {
            let t = SimpleType {
                name: "Flag".into(),
                description: None,
                kind: SimpleTypeKind::Boolean(EmptyElement {}),
            };
            m.type_definitions = Some(TypeDefinitions {
                simple_types: vec![t.clone(), t],
            })
        },
        "type \"Flag\" is defined twice",
    ),
    (
        "no variables",
        |m| m.model_variables.variables.clear(),
        "no variables",
    ),
    (
        "duplicate name",
        |m| var(m, 2).name = "u".into(),
        "the name is used more than once",
    ),
    (
        "two independents",
        |m| {
            for i in [2, 4] {
                let v = var(m, i);
                v.causality = Causality::Independent;
                v.variability = Variability::Continuous;
            }
        },
        "2 independent variables, at most one is allowed",
    ),
    ("empty name", |m| var(m, 2).name.clear(), "empty name"),
    (
        "continuous non-Real",
        |m| var(m, 4).variability = Variability::Continuous,
        "variability \"continuous\" is only allowed for Real",
    ),
    (
        "illegal combination",
        |m| var(m, 0).variability = Variability::Constant,
        "is not a legal combination",
    ),
    (
        "illegal initial",
        |m| var(m, 0).initial = Some(Initial::Calculated),
        "initial Calculated is not allowed",
    ),
    (
        "start required",
        |m| real_of(var(m, 0)).start = None,
        "a start value is required",
    ),
    (
        "start forbidden",
        |m| real_of(var(m, 1)).start = Some(1.0),
        "a start value is not allowed",
    ),
    (
        "independent not Real",
        |m| {
            let v = var(m, 4);
            v.causality = Causality::Independent;
            int_of(v).start = None;
        },
        "the independent variable must be Real",
    ),
    (
        "unit undefined",
        |m| real_of(var(m, 2)).unit = Some("ft".into()),
        "unit \"ft\" is not defined",
    ),
    (
        "display unit undefined",
        |m| real_of(var(m, 2)).display_unit = Some("km".into()),
        "displayUnit \"km\" is not defined for unit \"m\"",
    ),
    (
        "display unit without unit",
        |m| {
            let r = real_of(var(m, 2));
            r.unit = None;
            r.display_unit = Some("mm".into());
        },
        "displayUnit given without unit",
    ),
    (
        "real min above max",
        |m| {
            let r = real_of(var(m, 2));
            r.min = Some(2.0);
            r.max = Some(1.0);
        },
        "min 2 is greater than max 1",
    ),
    (
        "real start not finite",
        |m| real_of(var(m, 2)).start = Some(f64::NAN),
        "start NaN is not finite",
    ),
    (
        "real start outside",
        |m| real_of(var(m, 2)).max = Some(1e-9),
        "is outside [None, Some(1e-9)]",
    ),
    (
        "real start below",
        |m| real_of(var(m, 2)).min = Some(1.0),
        "is outside [Some(1.0), None]",
    ),
    (
        "derivative index",
        |m| real_of(var(m, 1)).derivative = Some(99),
        "derivative index 99 is outside 1..=5",
    ),
    (
        "integer min above max",
        |m| {
            let i = int_of(var(m, 4));
            i.min = Some(5);
            i.start = None;
        },
        "min 5 is greater than max 3",
    ),
    (
        "integer start outside",
        |m| int_of(var(m, 4)).start = Some(7),
        "start 7 is outside [Some(1), Some(3)]",
    ),
    (
        "declared type undefined",
        |m| real_of(var(m, 2)).declared_type = Some("Nope".into()),
        "declaredType \"Nope\" is not defined",
    ),
    (
        "declared type of another base",
        |m| {
            m.type_definitions = Some(TypeDefinitions {
                simple_types: vec![SimpleType {
                    name: "Flag".into(),
                    description: None,
                    kind: SimpleTypeKind::Boolean(EmptyElement {}),
                }],
            });
            real_of(var(m, 2)).declared_type = Some("Flag".into());
        },
        "declaredType \"Flag\" is a Boolean type, the variable is Real",
    ),
    (
        "outputs missing",
        |m| m.model_structure.outputs = None,
        "ModelStructure/Outputs: lists []",
    ),
    (
        "output listed twice",
        |m| {
            let l = m.model_structure.outputs.as_mut().unwrap();
            let u = l.unknowns[0].clone();
            l.unknowns.push(u);
        },
        "ModelStructure/Outputs: lists [2, 2]",
    ),
    (
        "initial unknowns wrong",
        |m| m.model_structure.initial_unknowns = None,
        "ModelStructure/InitialUnknowns: lists []",
    ),
    (
        "initial unknown listed twice",
        |m| {
            let l = m.model_structure.initial_unknowns.as_mut().unwrap();
            let u = l.unknowns[0].clone();
            l.unknowns.insert(0, u);
        },
        "ModelStructure/InitialUnknowns: lists [2, 2]",
    ),
    (
        "empty list",
        |m| m.model_structure.derivatives = Some(UnknownList { unknowns: vec![] }),
        "ModelStructure/Derivatives: present but empty",
    ),
    (
        "index outside",
        |m| {
            m.model_structure.derivatives = Some(UnknownList {
                unknowns: vec![Unknown {
                    index: 9,
                    ..Default::default()
                }],
            })
        },
        "ModelStructure/Derivatives: index 9 is outside 1..=5",
    ),
    (
        "dependency outside",
        |m| m.model_structure.outputs.as_mut().unwrap().unknowns[0].dependencies = Some(vec![0]),
        "dependency 0 of index 2 is outside 1..=5",
    ),
    (
        "dependencies not ascending",
        |m| {
            m.model_structure
                .initial_unknowns
                .as_mut()
                .unwrap()
                .unknowns[0]
                .dependencies = Some(vec![3, 1])
        },
        "ModelStructure/InitialUnknowns: the dependencies [3, 1] of index 2 are not in ascending",
    ),
    (
        "an output depending on a parameter while stepping",
        |m| m.model_structure.outputs.as_mut().unwrap().unknowns[0].dependencies = Some(vec![3]),
        "ModelStructure/Outputs: dependency 3 (k) of index 2 is not an input, a continuous-time state",
    ),
    (
        "an initial unknown depending on an output",
        |m| {
            m.model_structure
                .initial_unknowns
                .as_mut()
                .unwrap()
                .unknowns[0]
                .dependencies = Some(vec![2])
        },
        "ModelStructure/InitialUnknowns: dependency 2 (y) of index 2 is not an input, a variable with initial exact",
    ),
];

#[test]
fn every_validation_rule_has_an_input_that_breaks_it() {
    assert!(sample().validate().is_empty());
    for (what, mutate, expected) in CASES {
        let mut md = sample();
        mutate(&mut md);
        let text: Vec<String> = md.validate().iter().map(|p| p.to_string()).collect();
        assert!(
            text.iter().any(|t| t.contains(expected)),
            "{what}: expected a problem containing {expected:?}, got {text:?}"
        );
    }
    // Every rule (each `push` in validate.rs) is covered by a case above.
    let rules = include_str!("validate.rs").matches("push(").count() - 1; // the helper's own
    assert!(
        CASES.len() >= rules,
        "{} cases for {rules} rules",
        CASES.len()
    );
}

/// The other side of every bound: inputs on the edge of a rule are valid (kills the `>` → `>=`
/// and `<` → `<=` mutants of the rules above).
/// A valid edge case: its name and the change of the sample.
type Edge = (&'static str, fn(&mut ModelDescription));

const VALID_EDGES: &[Edge] = &[
    ("min equal to max, start on both", |m| {
        let r = real_of(var(m, 2));
        r.min = Some(1.5e-7);
        r.max = Some(1.5e-7);
    }),
    ("start on the minimum", |m| {
        real_of(var(m, 2)).min = Some(1.5e-7)
    }),
    ("start on the maximum", |m| {
        real_of(var(m, 2)).max = Some(1.5e-7)
    }),
    ("integer min equal to max", |m| {
        let i = int_of(var(m, 4));
        i.min = Some(2);
        i.max = Some(2);
    }),
    ("integer start on the minimum", |m| {
        int_of(var(m, 4)).start = Some(1)
    }),
    ("integer start on the maximum", |m| {
        int_of(var(m, 4)).start = Some(3)
    }),
    ("stop equal to start", |m| {
        m.default_experiment.as_mut().unwrap().stop_time = Some(0.0)
    }),
    ("derivative is the last variable", |m| {
        real_of(var(m, 1)).derivative = Some(5)
    }),
    ("a derivative list naming the last variable", |m| {
        m.model_structure.derivatives = Some(UnknownList {
            unknowns: vec![Unknown {
                index: 5,
                ..Default::default()
            }],
        })
    }),
    ("dependency on the last variable", |m| {
        m.model_structure
            .initial_unknowns
            .as_mut()
            .unwrap()
            .unknowns[0]
            .dependencies = Some(vec![5])
    }),
    ("declared type of the same base", |m| {
        m.type_definitions = Some(TypeDefinitions {
            simple_types: vec![SimpleType {
                name: "Len".into(),
                description: None,
                kind: SimpleTypeKind::Real(RealType {
                    unit: Some("m".into()),
                    ..Default::default()
                }),
            }],
        });
        real_of(var(m, 2)).declared_type = Some("Len".into());
    }),
    ("a constant output with initial exact", |m| {
        let v = var(m, 2);
        v.causality = Causality::Output;
        v.variability = Variability::Constant;
        v.initial = Some(Initial::Exact);
        m.model_structure = ModelDescription::derive_model_structure(
            &m.model_variables.variables,
            |_| Some(vec![]),
            |_| None,
        );
    }),
    ("a calculated parameter", |m| {
        let v = var(m, 2);
        v.causality = Causality::CalculatedParameter;
        real_of(v).start = None;
        m.model_structure = ModelDescription::derive_model_structure(
            &m.model_variables.variables,
            |_| Some(vec![]),
            |_| None,
        );
    }),
    ("dependencies on every kind of known", |m| {
        m.model_structure.outputs.as_mut().unwrap().unknowns[0].dependencies = Some(vec![1]);
        m.model_structure
            .initial_unknowns
            .as_mut()
            .unwrap()
            .unknowns[0]
            .dependencies = Some(vec![1, 3, 4]);
    }),
    ("an identifier with underscores and digits", |m| {
        m.co_simulation.as_mut().unwrap().model_identifier = "_my_FMU_2".into()
    }),
];

#[test]
fn inputs_on_the_edge_of_every_rule_are_valid() {
    for (what, mutate) in VALID_EDGES {
        let mut md = sample();
        mutate(&mut md);
        let problems = md.validate();
        assert!(problems.is_empty(), "{what}: {problems:?}");
    }
}

#[test]
fn every_part_of_an_xs_date_time_is_checked() {
    let good = "2026-12-13T10:00:00";
    assert!(validate::is_xs_date_time(good));
    // Break one character at a time: a digit made a letter, a separator made a digit.
    for i in 0..good.len() {
        let mut b = good.as_bytes().to_vec();
        b[i] = if b[i].is_ascii_digit() { b'x' } else { b'0' };
        let s = String::from_utf8(b).unwrap();
        assert!(!validate::is_xs_date_time(&s), "{s} accepted");
    }
    for ok in ["+01:30", "-11:00", "Z", ".5Z", ".125+02:00"] {
        assert!(validate::is_xs_date_time(&format!("{good}{ok}")), "{ok}");
    }
    for bad in [
        "+0130", "*01:30", "+01-30", "+x1:30", "+0x:30", "+01:x0", "+01:3x", ".", ".Z", "+01:300",
    ] {
        assert!(
            !validate::is_xs_date_time(&format!("{good}{bad}")),
            "{bad} accepted"
        );
    }
}

#[test]
fn c_identifiers() {
    for ok in ["a", "_", "A1_b", "_9"] {
        let mut md = sample();
        md.co_simulation.as_mut().unwrap().model_identifier = ok.into();
        assert!(md.validate().is_empty(), "{ok}");
    }
    for bad in ["", "1a", "a-b", "a b", "ä"] {
        let mut md = sample();
        md.co_simulation.as_mut().unwrap().model_identifier = bad.into();
        assert!(!md.validate().is_empty(), "{bad:?} accepted");
    }
}

#[test]
fn lookups_by_name_and_unit() {
    let md = sample();
    let (i, v) = md.variable("k").expect("k");
    assert_eq!((i, v.name.as_str()), (3, "k"));
    assert_eq!(md.variable("u").map(|x| x.0), Some(1));
    assert!(md.variable("nope").is_none());
    assert_eq!(v.unit(), Some("m"));
    assert_eq!(
        md.variable("n").expect("n").1.unit(),
        None,
        "an Integer has no unit"
    );
}

#[test]
fn a_zero_exponent_is_left_out_of_the_xml() {
    let xml = sample().to_xml().unwrap();
    assert!(xml.contains("<BaseUnit m=\"1\"/>"), "{xml}");
}
