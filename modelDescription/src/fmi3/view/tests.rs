use super::*;
use crate::fmi3::tests::sample;
use crate::{ModelDescription, VariableKind};

/// The sample as the view gives it back: what FMI 3.0 has no words for reads as the default.
fn viewed() -> ModelDescription {
    let fmi3 = crate::fmi3::from_fmi2(&sample()).expect("converts");
    let xml = fmi3.to_xml().expect("writes");
    let (read, view) = read_with_fmi2_view(&xml).expect("reads with a view");
    assert_eq!(read, fmi3);
    view
}

#[test]
fn from_fmi2_then_the_view_gives_back_the_variables_and_the_structure() {
    let (original, view) = (sample(), viewed());
    assert_eq!(view.model_variables, original.model_variables);
    assert_eq!(view.model_structure, original.model_structure);
    assert_eq!(view.guid, original.guid);
    assert_eq!(view.fmi_version, "2.0");
    assert_eq!(view.default_experiment, original.default_experiment);
    assert_eq!(view.unit_definitions, original.unit_definitions);
    assert_eq!(view.type_definitions, original.type_definitions);
    assert_eq!(view.log_categories, original.log_categories);
    assert_eq!(view.validate(), vec![]);
}

#[test]
fn the_interface_flags_come_back_under_fmi2_names() {
    let (original, view) = (sample(), viewed());
    let (cs, cs0) = (view.co_simulation.unwrap(), original.co_simulation.unwrap());
    assert_eq!(cs.model_identifier, cs0.model_identifier);
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(cs.can_get_and_set_fmu_state);
    assert!(cs.can_serialize_fmu_state);
    assert!(cs.provides_directional_derivative);
    // FMI 3.0 has no memory callbacks, hence no flag about them.
    assert!(!cs.can_not_use_memory_management_functions);
    let me = view.model_exchange.unwrap();
    assert!(me.completed_integrator_step_not_needed);
    assert!(me.can_get_and_set_fmu_state);
    assert_eq!(view.number_of_event_indicators, None);
}

const HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
  <CoSimulation modelIdentifier="M"/>"#;

fn document(variables: &str, structure: &str) -> String {
    format!(
        "{HEAD}\n  <ModelVariables>\n    <Float64 name=\"time\" valueReference=\"9\" \
         causality=\"independent\" variability=\"continuous\"/>\n{variables}\n  </ModelVariables>\n  \
         <ModelStructure>{structure}</ModelStructure>\n</fmiModelDescription>"
    )
}

#[test]
fn a_variable_of_another_type_is_refused_by_name_and_type() {
    let xml = document(
        r#"    <Float64 name="x" valueReference="0" causality="output"/>
    <Int8 name="small" valueReference="1" causality="output"/>"#,
        r#"<Output valueReference="0"/><Output valueReference="1"/>"#,
    );
    let e = read_with_fmi2_view(&xml).expect_err("an Int8 has no FMI 2.0 view");
    assert!(
        matches!(&e, ViewError::UnsupportedType { name, type_name } if name == "small" && type_name == "Int8"),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains("\"small\"") && text.contains("Int8"),
        "{text}"
    );
    for ty in ["Float32", "UInt64", "Binary", "Clock"] {
        let xml = document(
            &format!(r#"    <{ty} name="v" valueReference="1" causality="output"/>"#),
            r#"<Output valueReference="1"/>"#,
        );
        let e = read_with_fmi2_view(&xml).expect_err(ty);
        assert!(e.to_string().contains(ty), "{ty}: {e}");
    }
}

#[test]
fn an_array_and_a_type_definition_of_another_type_are_refused() {
    let xml = document(
        r#"    <Float64 name="xs" valueReference="0" causality="output"><Dimension start="3"/></Float64>"#,
        r#"<Output valueReference="0"/>"#,
    );
    let e = read_with_fmi2_view(&xml).expect_err("arrays have no FMI 2.0 view");
    assert!(
        matches!(&e, ViewError::Array { name, type_name } if name == "xs" && type_name == "Float64"),
        "{e:?}"
    );
    let xml = document("", "").replace(
        "  <ModelVariables>",
        "  <TypeDefinitions><Float32Type name=\"F\"/></TypeDefinitions>\n  <ModelVariables>",
    );
    let e = read_with_fmi2_view(&xml).expect_err("a Float32Type");
    assert!(
        e.to_string().contains("\"F\"") && e.to_string().contains("Float32Type"),
        "{e}"
    );
}

#[test]
fn the_independent_variable_is_left_out_and_indices_are_positions_of_the_view() {
    // time comes in the middle, so every index after it moves up by one.
    let xml = format!(
        "{HEAD}\n  <ModelVariables>\n    \
         <Float64 name=\"u\" valueReference=\"10\" causality=\"input\" start=\"0\"/>\n    \
         <Float64 name=\"time\" valueReference=\"0\" causality=\"independent\" variability=\"continuous\"/>\n    \
         <Float64 name=\"x\" valueReference=\"11\" start=\"1\" initial=\"exact\"/>\n    \
         <Float64 name=\"der_x\" valueReference=\"12\" derivative=\"11\"/>\n    \
         <Int32 name=\"n\" valueReference=\"13\" causality=\"output\"/>\n  </ModelVariables>\n  \
         <ModelStructure>\n    <Output valueReference=\"13\" dependencies=\"10 0 11\"/>\n    \
         <ContinuousStateDerivative valueReference=\"12\"/>\n  </ModelStructure>\n</fmiModelDescription>"
    );
    let (_, view) = read_with_fmi2_view(&xml).expect("reads");
    let names: Vec<&str> = view
        .model_variables
        .variables
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(names, ["u", "x", "der_x", "n"]);
    let VariableKind::Real(d) = &view.model_variables.variables[2].kind else {
        panic!("der_x is Real")
    };
    assert_eq!(d.derivative, Some(2));
    let outputs = view.model_structure.outputs.as_ref().expect("outputs");
    assert_eq!(outputs.unknowns[0].index, 4);
    // The dependency on time has no index in the view.
    assert_eq!(outputs.unknowns[0].dependencies, Some(vec![1, 2]));
    assert_eq!(
        view.model_structure
            .derivatives
            .as_ref()
            .expect("derivatives")
            .unknowns[0]
            .index,
        3
    );
    assert_eq!(view.model_structure.initial_unknowns, None);
    // FMI 3.0's defaults are written out: Int32 is discrete; an input has no initial in FMI 2.0.
    assert_eq!(
        view.model_variables.variables[3].variability,
        crate::Variability::Discrete
    );
    assert_eq!(view.model_variables.variables[0].initial, None);
}

#[test]
fn a_reference_to_no_variable_is_refused() {
    let xml = document(
        r#"    <Float64 name="y" valueReference="0" causality="output"/>"#,
        r#"<Output valueReference="5"/>"#,
    );
    let e = read_with_fmi2_view(&xml).expect_err("5 names nothing");
    assert!(
        matches!(
            e,
            ViewError::UnknownReference {
                value_reference: 5,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn the_version_is_read_from_the_root_before_parsing() {
    let v = |xml: &str| fmi_version(xml).map_err(|e| e.to_string());
    assert_eq!(v(HEAD).as_deref(), Ok("3.0"));
    assert_eq!(
        v(r#"<?xml version="1.0"?><!-- c --><fmiModelDescription fmiVersion="2.0" guid="g"/>"#)
            .as_deref(),
        Ok("2.0")
    );
    assert_eq!(
        v(r#"<fmiModelDescription fmiVersion="1.0">"#).as_deref(),
        Ok("1.0")
    );
    assert!(
        v("<fmiModelDescription/>")
            .unwrap_err()
            .contains("no fmiVersion")
    );
    assert!(v("<other/>").unwrap_err().contains("<other>"));
    assert!(v("").unwrap_err().contains("no root element"));
}
