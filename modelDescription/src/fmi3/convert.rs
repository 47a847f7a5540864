//! The FMI 3.0 description of a binary described as FMI 2.0: same variables, same value
//! references, FMI 3.0's spelling, plus the independent variable.

use super::*;
use crate::{ModelDescription, ScalarVariable, SimpleTypeKind, VariableKind};
use std::collections::HashMap;

/// Name of the independent variable the conversion adds.
pub const TIME_NAME: &str = "time";

/// Description of the independent variable the conversion adds.
pub const TIME_DESCRIPTION: &str = "Simulation time";

/// Derive the FMI 3.0 description of the binary `md` describes as FMI 2.0.
///
/// - `instantiationToken` is the 2.0 `guid` (the binary checks either against the same string);
/// - every 2.0 variable keeps its name, value reference, causality, variability, initial, unit,
///   bounds, start and description: Real becomes `<Float64>`, Integer `<Int32>`, String gets
///   its start as a `<Start>` child; a derivative names its state by value reference;
/// - an independent `<Float64 name="time">` comes first, without start, under the value
///   reference one past the largest of the 2.0 description (0 for none): for a table whose
///   value references are its positions 0..n-1, that is n, the number of variables;
/// - `ModelStructure` lists Outputs, then ContinuousStateDerivatives, then InitialUnknowns, by
///   value reference, with the dependency lists converted (an empty list stays empty, an absent
///   one absent).
///
/// Refused: a 2.0 variable named `time` or with causality independent, two variables sharing a
/// value reference (FMI 3.0 has no such aliases), an index that names no variable.
pub fn from_fmi2(md: &ModelDescription) -> Result<Fmi3ModelDescription, Error> {
    let vars = &md.model_variables.variables;
    let mut by_vr: HashMap<u32, &str> = HashMap::new();
    for v in vars {
        if v.name == TIME_NAME {
            return Err(Error::NameTaken(v.name.clone()));
        }
        if v.causality == Causality::Independent {
            return Err(Error::Independent(v.name.clone()));
        }
        if let Some(other) = by_vr.insert(v.value_reference, &v.name) {
            return Err(Error::SharedValueReference(
                other.to_owned(),
                v.name.clone(),
                v.value_reference,
            ));
        }
    }
    let time_vr = match vars.iter().map(|v| v.value_reference).max() {
        None => 0,
        Some(m) => m.checked_add(1).ok_or(Error::NoValueReference)?,
    };
    // The value reference of the variable at a 1-based FMI 2.0 index.
    let vr_of = |place: &dyn Fn() -> String, index: u32| -> Result<u32, Error> {
        index
            .checked_sub(1)
            .and_then(|i| vars.get(i as usize))
            .map(|v| v.value_reference)
            .ok_or_else(|| Error::Index {
                place: place(),
                index,
                count: vars.len(),
            })
    };
    let mut variables = Vec::with_capacity(vars.len() + 1);
    variables.push(Variable::Float64(Float64 {
        name: TIME_NAME.into(),
        value_reference: time_vr,
        description: Some(TIME_DESCRIPTION.into()),
        causality: Causality::Independent,
        variability: Some(Variability::Continuous),
        ..Default::default()
    }));
    for v in vars {
        variables.push(variable(v, &vr_of)?);
    }
    let structure = &md.model_structure;
    let unknowns = |list: &Option<crate::UnknownList>, name: &str| -> Result<Vec<Unknown>, Error> {
        let Some(list) = list else {
            return Ok(Vec::new());
        };
        list.unknowns
            .iter()
            .map(|u| {
                let place = || format!("ModelStructure/{name}/Unknown index {}", u.index);
                let dependencies = match &u.dependencies {
                    None => None,
                    Some(d) => Some(
                        d.iter()
                            .map(|&i| vr_of(&place, i))
                            .collect::<Result<Vec<_>, _>>()?,
                    ),
                };
                Ok(Unknown {
                    value_reference: vr_of(&place, u.index)?,
                    dependencies,
                    dependencies_kind: u.dependencies_kind.clone(),
                })
            })
            .collect()
    };
    let model_structure = ModelStructure {
        outputs: unknowns(&structure.outputs, "Outputs")?,
        continuous_state_derivatives: unknowns(&structure.derivatives, "Derivatives")?,
        initial_unknowns: unknowns(&structure.initial_unknowns, "InitialUnknowns")?,
        event_indicators: Vec::new(),
    };
    Ok(Fmi3ModelDescription {
        fmi_version: "3.0".into(),
        model_name: md.model_name.clone(),
        instantiation_token: md.guid.clone(),
        description: md.description.clone(),
        author: md.author.clone(),
        version: md.version.clone(),
        copyright: md.copyright.clone(),
        license: md.license.clone(),
        generation_tool: md.generation_tool.clone(),
        generation_date_and_time: md.generation_date_and_time.clone(),
        variable_naming_convention: md.variable_naming_convention.clone(),
        model_exchange: md.model_exchange.as_ref().map(|me| ModelExchange {
            model_identifier: me.model_identifier.clone(),
            needs_execution_tool: me.needs_execution_tool,
            can_be_instantiated_only_once_per_process: me.can_be_instantiated_only_once_per_process,
            can_get_and_set_fmu_state: me.can_get_and_set_fmu_state,
            can_serialize_fmu_state: me.can_serialize_fmu_state,
            provides_directional_derivatives: me.provides_directional_derivative,
            provides_adjoint_derivatives: false,
            needs_completed_integrator_step: !me.completed_integrator_step_not_needed,
            provides_evaluate_discrete_states: false,
        }),
        co_simulation: md.co_simulation.as_ref().map(|cs| CoSimulation {
            model_identifier: cs.model_identifier.clone(),
            needs_execution_tool: cs.needs_execution_tool,
            can_be_instantiated_only_once_per_process: cs.can_be_instantiated_only_once_per_process,
            can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state,
            can_serialize_fmu_state: cs.can_serialize_fmu_state,
            provides_directional_derivatives: cs.provides_directional_derivative,
            provides_adjoint_derivatives: false,
            can_handle_variable_communication_step_size: cs
                .can_handle_variable_communication_step_size,
            fixed_internal_step_size: None,
            max_output_derivative_order: cs.max_output_derivative_order,
            provides_intermediate_update: false,
            might_return_early_from_do_step: false,
            can_return_early_after_intermediate_update: false,
            // Without Event Mode the importer never enters it in Co-Simulation (section 4.1.1).
            has_event_mode: false,
            provides_evaluate_discrete_states: false,
        }),
        unit_definitions: md.unit_definitions.as_ref().map(|ud| UnitDefinitions {
            units: ud
                .units
                .iter()
                .map(|u| Unit {
                    name: u.name.clone(),
                    base_unit: u.base_unit.clone(),
                    display_units: u
                        .display_units
                        .iter()
                        .map(|d| DisplayUnit {
                            name: d.name.clone(),
                            factor: d.factor,
                            offset: d.offset,
                            inverse: None,
                        })
                        .collect(),
                })
                .collect(),
        }),
        type_definitions: md
            .type_definitions
            .as_ref()
            .filter(|t| !t.simple_types.is_empty())
            .map(|t| TypeDefinitions {
                types: t.simple_types.iter().map(type_definition).collect(),
            }),
        log_categories: md.log_categories.clone(),
        default_experiment: md.default_experiment.clone(),
        model_variables: ModelVariables { variables },
        model_structure,
    })
}

/// The value reference of the variable at a 1-based FMI 2.0 index, the place named for an error.
type VrOf<'a> = dyn Fn(&dyn Fn() -> String, u32) -> Result<u32, Error> + 'a;

/// One FMI 2.0 variable in FMI 3.0's form.
fn variable(v: &ScalarVariable, vr_of: &VrOf<'_>) -> Result<Variable, Error> {
    macro_rules! with_common {
        ($ty:ident { $($field:ident : $value:expr),* $(,)? }) => {
            $ty {
                name: v.name.clone(),
                value_reference: v.value_reference,
                description: v.description.clone(),
                causality: v.causality,
                // Always written: FMI 3.0's default depends on the type (discrete for all but
                // floats), FMI 2.0's does not.
                variability: Some(v.variability),
                can_handle_multiple_set_per_time_instant: v
                    .can_handle_multiple_set_per_time_instant,
                initial: v.initial,
                annotations: None,
                $($field: $value),*
            }
        };
    }
    Ok(match &v.kind {
        VariableKind::Real(r) => {
            let derivative = match r.derivative {
                None => None,
                Some(i) => Some(vr_of(
                    &|| format!("variable \"{}\": derivative", v.name),
                    i,
                )?),
            };
            Variable::Float64(with_common!(Float64 {
                declared_type: r.declared_type.clone(),
                quantity: r.quantity.clone(),
                unit: r.unit.clone(),
                display_unit: r.display_unit.clone(),
                min: r.min,
                max: r.max,
                nominal: r.nominal,
                start: r.start,
                derivative: derivative,
            }))
        }
        VariableKind::Integer(i) => Variable::Int32(with_common!(Int32 {
            declared_type: i.declared_type.clone(),
            min: i.min,
            max: i.max,
            start: i.start,
        })),
        VariableKind::Boolean(b) => Variable::Boolean(with_common!(Boolean {
            declared_type: b.declared_type.clone(),
            start: b.start,
        })),
        VariableKind::String(s) => Variable::String(with_common!(StringVar {
            declared_type: s.declared_type.clone(),
            start: s
                .start
                .iter()
                .map(|value| StringStart {
                    value: value.clone()
                })
                .collect(),
        })),
        VariableKind::Enumeration(e) => Variable::Enumeration(with_common!(Enumeration {
            declared_type: Some(e.declared_type.clone()),
            min: e.min.map(i64::from),
            max: e.max.map(i64::from),
            start: e.start.map(i64::from),
        })),
    })
}

/// One FMI 2.0 SimpleType as an FMI 3.0 type definition.
fn type_definition(t: &crate::SimpleType) -> TypeDefinition {
    let name = t.name.clone();
    let description = t.description.clone();
    match &t.kind {
        SimpleTypeKind::Real(r) => TypeDefinition::Float64Type(Float64Type {
            name,
            description,
            quantity: r.quantity.clone(),
            unit: r.unit.clone(),
            display_unit: r.display_unit.clone(),
            min: r.min,
            max: r.max,
            nominal: r.nominal,
        }),
        SimpleTypeKind::Integer(i) => TypeDefinition::Int32Type(Int32Type {
            name,
            description,
            quantity: i.quantity.clone(),
            min: i.min,
            max: i.max,
        }),
        SimpleTypeKind::Boolean(_) => TypeDefinition::BooleanType(PlainType { name, description }),
        SimpleTypeKind::String(_) => TypeDefinition::StringType(PlainType { name, description }),
        SimpleTypeKind::Enumeration(e) => TypeDefinition::EnumerationType(EnumerationType {
            name,
            description,
            quantity: e.quantity.clone(),
            items: e
                .items
                .iter()
                .map(|i| Item {
                    name: i.name.clone(),
                    value: i64::from(i.value),
                    description: i.description.clone(),
                })
                .collect(),
        }),
    }
}
