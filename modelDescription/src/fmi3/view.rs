//! The FMI 2.0 view of an FMI 3.0 description: the reverse of [`super::from_fmi2`].
//!
//! A host written against [`crate::ModelDescription`] (names, value references, types,
//! causality, variability, initial, start, units, bounds, ModelStructure by index, interface
//! flags, DefaultExperiment) reads an FMI 3.0 FMU through this view. The view covers the scalar
//! variables of the four FMI 2.0 types (and Enumeration); anything else (`Float32`, `Int8` …
//! `UInt64`, `Binary`, `Clock`, arrays) is refused by variable name and type, since a variable
//! the view leaves out could not be coupled, recorded or set.

use super::{Fmi3ModelDescription, TypeDefinition, Unknown, Variable};
use crate::Causality;
use quick_xml::events::{BytesStart, Event};
use std::collections::HashMap;

/// Why an FMI 3.0 description has no FMI 2.0 view.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The description does not read as FMI 3.0 (the reader's error is the source).
    #[error(transparent)]
    Read(#[from] super::Error),
    /// The XML is not well-formed (the tokenizer's error is the source).
    #[error("cannot read the FMI 3.0 modelDescription.xml")]
    Xml(#[source] quick_xml::Error),
    /// A variable of a type the view has no FMI 2.0 counterpart for.
    #[error(
        "variable \"{name}\" is of type {type_name}; only scalar Float64, Int32, Boolean, String \
         and Enumeration variables are supported"
    )]
    UnsupportedType {
        /// The variable's name.
        name: String,
        /// Its element name (`Int8`, `Binary`, `Clock`, ...).
        type_name: String,
    },
    /// An array variable (a `<Dimension>` child).
    #[error(
        "variable \"{name}\" ({type_name}) is an array (it has a <Dimension>); only scalar \
         variables are supported"
    )]
    Array {
        /// The variable's name.
        name: String,
        /// Its element name.
        type_name: String,
    },
    /// A type definition of a type the view has no FMI 2.0 counterpart for.
    #[error(
        "type definition \"{name}\" is a {type_name}; only Float64Type, Int32Type, BooleanType, \
         StringType and EnumerationType are supported"
    )]
    UnsupportedTypeDefinition {
        /// The type's name.
        name: String,
        /// Its element name.
        type_name: String,
    },
    /// An Enumeration value outside FMI 2.0's 32-bit integers.
    #[error("{place}: {value} does not fit FMI 2.0's 32-bit Enumeration values")]
    OutOfRange {
        /// The variable or type and attribute.
        place: String,
        /// The value.
        value: i64,
    },
    /// A value reference (ModelStructure, derivative) names no variable of the view.
    #[error("{place}: value reference {value_reference} names no variable")]
    UnknownReference {
        /// Where the value reference is.
        place: String,
        /// The value reference.
        value_reference: u32,
    },
    /// An Enumeration variable without the `declaredType` FMI 2.0 requires.
    #[error("Enumeration variable \"{0}\" has no declaredType")]
    NoDeclaredType(String),
}

/// The variable elements the view maps (FMI 3.0 name, in the reader's [`Variable`]).
const SCALAR_TYPES: &[&str] = &["Float64", "Int32", "Boolean", "String", "Enumeration"];

/// The type definition elements the reader has ([`TypeDefinition`]).
const TYPE_DEFINITIONS: &[&str] = &[
    "Float64Type",
    "Int32Type",
    "BooleanType",
    "StringType",
    "EnumerationType",
];

/// Read an FMI 3.0 description and its FMI 2.0 view ([`to_fmi2`]). Before the typed reading,
/// the variables and type definitions are scanned, so that a variable of another type or an
/// array is refused by name and type (the typed reader would only say that it found an element
/// it does not know, or read an array as a scalar).
pub fn read_with_fmi2_view(
    text: &str,
) -> Result<(Fmi3ModelDescription, crate::ModelDescription), ViewError> {
    check_scalars(text)?;
    let md = Fmi3ModelDescription::from_xml(text)?;
    let view = to_fmi2(&md)?;
    Ok((md, view))
}

/// The `name` attribute of an element, or "" when it has none.
fn name_of(e: &BytesStart<'_>) -> String {
    e.try_get_attribute("name")
        .ok()
        .flatten()
        .and_then(|a| {
            a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                .ok()
                .map(|v| v.into_owned())
        })
        .unwrap_or_default()
}

/// Refuse a variable that is not one of the scalar types the view maps, an array variable and a
/// type definition of another type.
pub fn check_scalars(text: &str) -> Result<(), ViewError> {
    let mut reader = quick_xml::Reader::from_str(text);
    // The open elements, by local name.
    let mut stack: Vec<String> = Vec::new();
    // The variable being read: (name, element name).
    let mut current: Option<(String, String)> = None;
    loop {
        let event = reader.read_event().map_err(ViewError::Xml)?;
        let (e, empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                stack.pop();
                if stack.len() < 3 {
                    current = None;
                }
                continue;
            }
            Event::Eof => return Ok(()),
            _ => continue,
        };
        let local = e.local_name().as_ref().to_owned();
        let parent = stack.last().map(String::as_str);
        match (stack.len(), parent) {
            (2, Some("ModelVariables")) => {
                let name = name_of(e);
                if !SCALAR_TYPES.contains(&local.as_str()) {
                    return Err(ViewError::UnsupportedType {
                        name,
                        type_name: local,
                    });
                }
                current = Some((name, local.clone()));
            }
            (2, Some("TypeDefinitions")) if !TYPE_DEFINITIONS.contains(&local.as_str()) => {
                return Err(ViewError::UnsupportedTypeDefinition {
                    name: name_of(e),
                    type_name: local,
                });
            }
            (3, _) if local == "Dimension" => {
                if let Some((name, type_name)) = current.take() {
                    return Err(ViewError::Array { name, type_name });
                }
            }
            _ => {}
        }
        if !empty {
            stack.push(local);
        }
    }
}

/// The FMI 2.0 view of an FMI 3.0 description.
///
/// - `guid` is the `instantiationToken`; `fmiVersion` is "2.0" (the view is an FMI 2.0
///   description; the FMU's own version is the FMI 3.0 description's);
/// - the independent variable is left out; every other variable keeps its position (less one
///   when it came after the independent variable), name, value reference, causality,
///   variability (FMI 3.0's default, which depends on the type, is written out), initial (an
///   input's is left out: FMI 2.0 inputs have none, and FMI 3.0 allows only exact), unit,
///   bounds, start and description: Float64 becomes Real, Int32 Integer, an Enumeration's
///   64-bit values must fit 32 bits, a String takes the value of its `<Start>`;
/// - a derivative names its state by 1-based index; ModelStructure lists the Outputs,
///   Derivatives and InitialUnknowns by 1-based index, an empty kind as absent; a dependency on
///   the independent variable (which has no index in the view) is dropped;
/// - the interface flags keep their meaning (`canGetAndSetFMUState` → `canGetAndSetFMUstate`,
///   `providesDirectionalDerivatives` → `providesDirectionalDerivative`,
///   `needsCompletedIntegratorStep` → not `completedIntegratorStepNotNeeded`); those FMI 3.0
///   does not have are false; `numberOfEventIndicators` counts the `<EventIndicator>`s;
/// - an inverse display unit loses its `inverse` (FMI 2.0 has none).
pub fn to_fmi2(md: &Fmi3ModelDescription) -> Result<crate::ModelDescription, ViewError> {
    let vars: Vec<&Variable> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.common().causality != Causality::Independent)
        .collect();
    let independent: Vec<u32> = md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.common().causality == Causality::Independent)
        .map(Variable::value_reference)
        .collect();
    let index: HashMap<u32, u32> = vars
        .iter()
        .enumerate()
        .map(|(i, v)| (v.value_reference(), i as u32 + 1))
        .collect();
    let index_of = |place: &dyn Fn() -> String, vr: u32| {
        index
            .get(&vr)
            .copied()
            .ok_or_else(|| ViewError::UnknownReference {
                place: place(),
                value_reference: vr,
            })
    };
    let variables = vars
        .iter()
        .map(|v| variable(v, &index_of))
        .collect::<Result<Vec<_>, _>>()?;
    let unknowns =
        |list: &[Unknown], name: &str| -> Result<Option<crate::UnknownList>, ViewError> {
            if list.is_empty() {
                return Ok(None);
            }
            let unknowns = list
                .iter()
                .map(|u| {
                    let place =
                        || format!("ModelStructure/{name} valueReference {}", u.value_reference);
                    let dependencies = match &u.dependencies {
                        None => None,
                        Some(d) => Some(
                            d.iter()
                                .filter(|vr| !independent.contains(vr))
                                .map(|&vr| index_of(&place, vr))
                                .collect::<Result<Vec<_>, _>>()?,
                        ),
                    };
                    Ok(crate::Unknown {
                        index: index_of(&place, u.value_reference)?,
                        dependencies,
                        dependencies_kind: u.dependencies_kind.clone(),
                    })
                })
                .collect::<Result<Vec<_>, ViewError>>()?;
            Ok(Some(crate::UnknownList { unknowns }))
        };
    let structure = &md.model_structure;
    let model_structure = crate::ModelStructure {
        outputs: unknowns(&structure.outputs, "Output")?,
        derivatives: unknowns(
            &structure.continuous_state_derivatives,
            "ContinuousStateDerivative",
        )?,
        initial_unknowns: unknowns(&structure.initial_unknowns, "InitialUnknown")?,
    };
    let type_definitions = match &md.type_definitions {
        Some(t) if !t.types.is_empty() => Some(crate::TypeDefinitions {
            simple_types: t
                .types
                .iter()
                .map(type_definition)
                .collect::<Result<Vec<_>, _>>()?,
        }),
        _ => None,
    };
    Ok(crate::ModelDescription {
        fmi_version: "2.0".into(),
        model_name: md.model_name.clone(),
        guid: md.instantiation_token.clone(),
        description: md.description.clone(),
        author: md.author.clone(),
        version: md.version.clone(),
        copyright: md.copyright.clone(),
        license: md.license.clone(),
        generation_tool: md.generation_tool.clone(),
        generation_date_and_time: md.generation_date_and_time.clone(),
        variable_naming_convention: md.variable_naming_convention.clone(),
        number_of_event_indicators: (!structure.event_indicators.is_empty())
            .then_some(structure.event_indicators.len() as u32),
        model_exchange: md.model_exchange.as_ref().map(|me| crate::ModelExchange {
            model_identifier: me.model_identifier.clone(),
            needs_execution_tool: me.needs_execution_tool,
            completed_integrator_step_not_needed: !me.needs_completed_integrator_step,
            can_be_instantiated_only_once_per_process: me.can_be_instantiated_only_once_per_process,
            can_not_use_memory_management_functions: false,
            can_get_and_set_fmu_state: me.can_get_and_set_fmu_state,
            can_serialize_fmu_state: me.can_serialize_fmu_state,
            provides_directional_derivative: me.provides_directional_derivatives,
        }),
        co_simulation: md.co_simulation.as_ref().map(|cs| crate::CoSimulation {
            model_identifier: cs.model_identifier.clone(),
            needs_execution_tool: cs.needs_execution_tool,
            can_handle_variable_communication_step_size: cs
                .can_handle_variable_communication_step_size,
            can_interpolate_inputs: false,
            max_output_derivative_order: cs.max_output_derivative_order,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: cs.can_be_instantiated_only_once_per_process,
            can_not_use_memory_management_functions: false,
            can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state,
            can_serialize_fmu_state: cs.can_serialize_fmu_state,
            provides_directional_derivative: cs.provides_directional_derivatives,
        }),
        unit_definitions: md
            .unit_definitions
            .as_ref()
            .map(|ud| crate::UnitDefinitions {
                units: ud
                    .units
                    .iter()
                    .map(|u| crate::Unit {
                        name: u.name.clone(),
                        base_unit: u.base_unit.clone(),
                        display_units: u
                            .display_units
                            .iter()
                            .map(|d| crate::DisplayUnit {
                                name: d.name.clone(),
                                factor: d.factor,
                                offset: d.offset,
                            })
                            .collect(),
                    })
                    .collect(),
            }),
        type_definitions,
        log_categories: md.log_categories.clone(),
        default_experiment: md.default_experiment.clone(),
        model_variables: crate::ModelVariables { variables },
        model_structure,
    })
}

/// The 1-based view index of a value reference, the place named for an error.
type IndexOf<'a> = dyn Fn(&dyn Fn() -> String, u32) -> Result<u32, ViewError> + 'a;

/// An FMI 3.0 Enumeration value as FMI 2.0's 32-bit one.
fn enum_value(place: impl Fn() -> String, value: i64) -> Result<i32, ViewError> {
    i32::try_from(value).map_err(|_| ViewError::OutOfRange {
        place: place(),
        value,
    })
}

/// An optional [`enum_value`].
fn enum_opt(place: impl Fn() -> String, value: Option<i64>) -> Result<Option<i32>, ViewError> {
    value.map(|x| enum_value(place, x)).transpose()
}

/// One FMI 3.0 variable as an FMI 2.0 ScalarVariable.
fn variable(v: &Variable, index_of: &IndexOf<'_>) -> Result<crate::ScalarVariable, ViewError> {
    let c = v.common();
    let name = c.name;
    let kind = match v {
        Variable::Float64(f) => crate::VariableKind::Real(crate::RealVariable {
            declared_type: f.declared_type.clone(),
            quantity: f.quantity.clone(),
            unit: f.unit.clone(),
            display_unit: f.display_unit.clone(),
            min: f.min,
            max: f.max,
            nominal: f.nominal,
            start: f.start,
            derivative: f
                .derivative
                .map(|vr| index_of(&|| format!("variable \"{name}\": derivative"), vr))
                .transpose()?,
        }),
        Variable::Int32(i) => crate::VariableKind::Integer(crate::IntegerVariable {
            declared_type: i.declared_type.clone(),
            min: i.min,
            max: i.max,
            start: i.start,
        }),
        Variable::Boolean(b) => crate::VariableKind::Boolean(crate::BooleanVariable {
            declared_type: b.declared_type.clone(),
            start: b.start,
        }),
        Variable::String(s) => crate::VariableKind::String(crate::StringVariable {
            declared_type: s.declared_type.clone(),
            start: s.start.first().map(|s| s.value.clone()),
        }),
        Variable::Enumeration(e) => {
            let at = |what: &str| {
                let what = what.to_owned();
                move || format!("variable \"{name}\": {what}")
            };
            crate::VariableKind::Enumeration(crate::EnumerationVariable {
                declared_type: e
                    .declared_type
                    .clone()
                    .ok_or_else(|| ViewError::NoDeclaredType(name.to_owned()))?,
                min: enum_opt(at("min"), e.min)?,
                max: enum_opt(at("max"), e.max)?,
                start: enum_opt(at("start"), e.start)?,
            })
        }
    };
    let can_handle_multiple_set_per_time_instant = match v {
        Variable::Float64(x) => x.can_handle_multiple_set_per_time_instant,
        Variable::Int32(x) => x.can_handle_multiple_set_per_time_instant,
        Variable::Boolean(x) => x.can_handle_multiple_set_per_time_instant,
        Variable::String(x) => x.can_handle_multiple_set_per_time_instant,
        Variable::Enumeration(x) => x.can_handle_multiple_set_per_time_instant,
    };
    Ok(crate::ScalarVariable {
        name: name.to_owned(),
        value_reference: c.value_reference,
        description: c.description.map(str::to_owned),
        causality: c.causality,
        variability: v.variability(),
        initial: match c.causality {
            Causality::Input => None,
            _ => c.initial,
        },
        can_handle_multiple_set_per_time_instant,
        kind,
        annotations: None,
    })
}

/// One FMI 3.0 type definition as an FMI 2.0 SimpleType.
fn type_definition(t: &TypeDefinition) -> Result<crate::SimpleType, ViewError> {
    use crate::SimpleTypeKind as K;
    let (name, description, kind) = match t {
        TypeDefinition::Float64Type(f) => (
            &f.name,
            &f.description,
            K::Real(crate::RealType {
                quantity: f.quantity.clone(),
                unit: f.unit.clone(),
                display_unit: f.display_unit.clone(),
                min: f.min,
                max: f.max,
                nominal: f.nominal,
            }),
        ),
        TypeDefinition::Int32Type(i) => (
            &i.name,
            &i.description,
            K::Integer(crate::IntegerType {
                quantity: i.quantity.clone(),
                min: i.min,
                max: i.max,
            }),
        ),
        TypeDefinition::BooleanType(p) => (&p.name, &p.description, K::Boolean(Default::default())),
        TypeDefinition::StringType(p) => (&p.name, &p.description, K::String(Default::default())),
        TypeDefinition::EnumerationType(e) => (
            &e.name,
            &e.description,
            K::Enumeration(crate::EnumerationType {
                quantity: e.quantity.clone(),
                items: e
                    .items
                    .iter()
                    .map(|i| {
                        Ok(crate::EnumerationItem {
                            name: i.name.clone(),
                            value: enum_value(
                                || format!("type \"{}\": item \"{}\"", e.name, i.name),
                                i.value,
                            )?,
                            description: i.description.clone(),
                        })
                    })
                    .collect::<Result<Vec<_>, ViewError>>()?,
            }),
        ),
    };
    Ok(crate::SimpleType {
        name: name.clone(),
        description: description.clone(),
        kind,
    })
}

/// The FMI version a modelDescription.xml declares, read from its root element's `fmiVersion`
/// attribute before the typed reading (FMI 2.0 and 3.0 share the root element's name but not
/// its contents).
pub fn fmi_version(text: &str) -> Result<String, VersionError> {
    let mut reader = quick_xml::Reader::from_str(text);
    loop {
        match reader.read_event().map_err(VersionError::Xml)? {
            Event::Start(e) | Event::Empty(e) => {
                let local = e.local_name().as_ref().to_owned();
                if local != "fmiModelDescription" {
                    return Err(VersionError::Root(local));
                }
                return e
                    .try_get_attribute("fmiVersion")
                    .ok()
                    .flatten()
                    .and_then(|a| {
                        a.normalized_value(quick_xml::XmlVersion::Implicit1_0)
                            .ok()
                            .map(|v| v.trim().to_owned())
                    })
                    .ok_or(VersionError::NoVersion);
            }
            Event::Eof => return Err(VersionError::Empty),
            _ => {}
        }
    }
}

/// Why [`fmi_version`] found no version.
#[derive(Debug, thiserror::Error)]
pub enum VersionError {
    /// The XML is not well-formed before or at its root element.
    #[error("cannot read modelDescription.xml")]
    Xml(#[source] quick_xml::Error),
    /// The document has no element.
    #[error("modelDescription.xml has no root element")]
    Empty,
    /// The root element is not `fmiModelDescription`.
    #[error("the root element is <{0}>, expected <fmiModelDescription>")]
    Root(String),
    /// The root element has no `fmiVersion`.
    #[error("<fmiModelDescription> has no fmiVersion attribute")]
    NoVersion,
}

#[cfg(test)]
mod tests;
