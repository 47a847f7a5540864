//! Semantic rules of FMI 3.0 (section 2.4) that the XML schema does not express and that are
//! cheap to check.

use super::*;
use crate::validate::{is_c_identifier, is_xs_date_time, push};
use std::collections::{HashMap, HashSet};

pub(crate) fn validate(md: &Fmi3ModelDescription) -> Vec<Problem> {
    let mut out = Vec::new();
    check_root(md, &mut out);
    let by_vr = check_variables(md, &mut out);
    check_structure(md, &by_vr, &mut out);
    out
}

/// The root's attributes and the interfaces.
fn check_root(md: &Fmi3ModelDescription, out: &mut Vec<Problem>) {
    let root = "fmiModelDescription";
    if !md.fmi_version.starts_with("3.") {
        push(
            out,
            root,
            format!("fmiVersion is \"{}\", expected 3.x", md.fmi_version),
        );
    }
    if md.model_name.is_empty() {
        push(out, root, "modelName is empty");
    }
    if md.instantiation_token.trim().is_empty() {
        push(out, root, "instantiationToken is empty");
    }
    if let Some(t) = &md.generation_date_and_time
        && !is_xs_date_time(t)
    {
        push(
            out,
            root,
            format!("generationDateAndTime \"{t}\" is not an xs:dateTime"),
        );
    }
    if md.co_simulation.is_none() && md.model_exchange.is_none() {
        push(out, root, "neither CoSimulation nor ModelExchange is given");
    }
    let interfaces = [
        md.model_exchange.as_ref().map(|i| {
            (
                "ModelExchange",
                &i.model_identifier,
                i.can_serialize_fmu_state,
                i.can_get_and_set_fmu_state,
            )
        }),
        md.co_simulation.as_ref().map(|i| {
            (
                "CoSimulation",
                &i.model_identifier,
                i.can_serialize_fmu_state,
                i.can_get_and_set_fmu_state,
            )
        }),
    ];
    for (place, id, serialize, get_set) in interfaces.into_iter().flatten() {
        if !is_c_identifier(id) {
            push(
                out,
                place,
                format!("modelIdentifier \"{id}\" is not a valid C identifier"),
            );
        }
        if serialize && !get_set {
            push(
                out,
                place,
                "canSerializeFMUState requires canGetAndSetFMUState",
            );
        }
    }
}

/// Names and value references unique, one independent variable, units, declared types, start
/// rules and derivatives; returns the variables by value reference.
fn check_variables<'a>(
    md: &'a Fmi3ModelDescription,
    out: &mut Vec<Problem>,
) -> HashMap<u32, &'a Variable> {
    let vars = &md.model_variables.variables;
    let mut names = HashSet::new();
    let mut by_vr: HashMap<u32, &Variable> = HashMap::new();
    for v in vars {
        let place = format!("variable \"{}\"", v.name());
        if !names.insert(v.name()) {
            push(out, &place, "the name is not unique");
        }
        if let Some(other) = by_vr.insert(v.value_reference(), v) {
            push(
                out,
                &place,
                format!(
                    "value reference {} is also that of \"{}\"",
                    v.value_reference(),
                    other.name()
                ),
            );
        }
    }
    let independent: Vec<&Variable> = vars
        .iter()
        .filter(|v| v.common().causality == Causality::Independent)
        .collect();
    if independent.len() != 1 {
        let names: Vec<&str> = independent.iter().map(|v| v.name()).collect();
        push(
            out,
            "ModelVariables",
            format!("exactly one independent variable is required, found {names:?}"),
        );
    }
    let units: HashMap<&str, Vec<&str>> = md
        .unit_definitions
        .iter()
        .flat_map(|d| &d.units)
        .map(|u| {
            (
                u.name.as_str(),
                u.display_units.iter().map(|d| d.name.as_str()).collect(),
            )
        })
        .collect();
    let types: HashMap<&str, &TypeDefinition> = md
        .type_definitions
        .iter()
        .flat_map(|t| &t.types)
        .map(|t| (t.name(), t))
        .collect();
    for v in vars {
        let place = format!("variable \"{}\"", v.name());
        check_start(v, &place, out);
        check_declared_type(v, &types, &place, out);
        if let Variable::Float64(f) = v {
            check_float64(f, &units, &by_vr, &place, out);
        }
    }
    by_vr
}

/// Start required for inputs and initial exact/approx, forbidden for calculated and the
/// independent variable (section 2.4.7.5); the independent variable is a continuous float.
fn check_start(v: &Variable, place: &str, out: &mut Vec<Problem>) {
    let c = v.common();
    let init = v.initial();
    let needs =
        matches!(init, Some(Initial::Exact | Initial::Approx)) || c.causality == Causality::Input;
    if needs && !v.has_start() {
        push(
            out,
            place,
            format!(
                "a start value is required (causality {:?}, initial {init:?})",
                c.causality
            ),
        );
    }
    let forbids = init == Some(Initial::Calculated) || c.causality == Causality::Independent;
    if forbids && v.has_start() {
        push(
            out,
            place,
            format!(
                "a start value is not allowed (causality {:?}, initial {init:?})",
                c.causality
            ),
        );
    }
    if v.variability() == Variability::Continuous && !matches!(v, Variable::Float64(_)) {
        push(
            out,
            place,
            format!(
                "variability continuous is for floats only, not {}",
                v.type_name()
            ),
        );
    }
    if c.causality == Causality::Independent {
        if !matches!(v, Variable::Float64(_)) || v.variability() != Variability::Continuous {
            push(
                out,
                place,
                "the independent variable must be a continuous Float64",
            );
        }
        if c.initial.is_some() {
            push(
                out,
                place,
                "the independent variable must not declare initial",
            );
        }
    }
}

/// A declared type exists and is of the variable's type; an Enumeration must declare one.
fn check_declared_type(
    v: &Variable,
    types: &HashMap<&str, &TypeDefinition>,
    place: &str,
    out: &mut Vec<Problem>,
) {
    let declared = v.common().declared_type;
    if matches!(v, Variable::Enumeration(_)) && declared.is_none() {
        push(out, place, "an Enumeration must have a declaredType");
    }
    let Some(name) = declared else { return };
    let fits = match (v, types.get(name)) {
        (_, None) => {
            push(
                out,
                place,
                format!("declaredType \"{name}\" is not defined"),
            );
            return;
        }
        (Variable::Float64(_), Some(TypeDefinition::Float64Type(_)))
        | (Variable::Int32(_), Some(TypeDefinition::Int32Type(_)))
        | (Variable::Boolean(_), Some(TypeDefinition::BooleanType(_)))
        | (Variable::String(_), Some(TypeDefinition::StringType(_)))
        | (Variable::Enumeration(_), Some(TypeDefinition::EnumerationType(_))) => true,
        _ => false,
    };
    if !fits {
        push(
            out,
            place,
            format!("declaredType \"{name}\" is not a type of {}", v.type_name()),
        );
    }
}

/// A Float64's unit and display unit are defined, min ≤ max, and its derivative names a Float64
/// by value reference.
fn check_float64(
    f: &Float64,
    units: &HashMap<&str, Vec<&str>>,
    by_vr: &HashMap<u32, &Variable>,
    place: &str,
    out: &mut Vec<Problem>,
) {
    match (&f.unit, &f.display_unit) {
        (Some(u), d) => match units.get(u.as_str()) {
            None => push(
                out,
                place,
                format!("unit \"{u}\" is not defined in UnitDefinitions"),
            ),
            Some(display) => {
                if let Some(d) = d
                    && !display.contains(&d.as_str())
                {
                    push(
                        out,
                        place,
                        format!("displayUnit \"{d}\" is not defined for unit \"{u}\""),
                    );
                }
            }
        },
        (None, Some(_)) if f.declared_type.is_none() => {
            push(out, place, "displayUnit given without unit");
        }
        _ => {}
    }
    if let (Some(min), Some(max)) = (f.min, f.max)
        && min > max
    {
        push(out, place, format!("min {min} is greater than max {max}"));
    }
    if let Some(d) = f.derivative {
        match by_vr.get(&d) {
            Some(Variable::Float64(_)) if d != f.value_reference => {}
            Some(Variable::Float64(_)) => push(out, place, "the variable is its own derivative"),
            Some(other) => push(
                out,
                place,
                format!(
                    "derivative {d} is the value reference of {} \"{}\", not of a Float64",
                    other.type_name(),
                    other.name()
                ),
            ),
            None => push(
                out,
                place,
                format!("derivative {d} is the value reference of no variable"),
            ),
        }
    }
}

/// ModelStructure names existing variables: every output once as an Output, derivatives as
/// ContinuousStateDerivatives; dependencies only on what may be known.
fn check_structure(
    md: &Fmi3ModelDescription,
    by_vr: &HashMap<u32, &Variable>,
    out: &mut Vec<Problem>,
) {
    let s = &md.model_structure;
    let states: HashSet<u32> = md
        .model_variables
        .variables
        .iter()
        .filter_map(|v| match v {
            Variable::Float64(f) => f.derivative,
            _ => None,
        })
        .collect();
    let c = |vr: u32| by_vr.get(&vr).map(|v| v.common().causality);
    // Knowns during stepping: inputs, states and the independent variable (section 2.4.8).
    let step_known = |vr: u32| {
        states.contains(&vr) || matches!(c(vr), Some(Causality::Input | Causality::Independent))
    };
    // Knowns of initialization: also every variable with initial exact.
    let init_known = |vr: u32| {
        step_known(vr)
            || by_vr
                .get(&vr)
                .is_some_and(|v| v.initial() == Some(Initial::Exact))
    };
    type Known<'a> = &'a dyn Fn(u32) -> bool;
    let lists: [(&str, &[Unknown], Known<'_>); 4] = [
        ("Output", &s.outputs, &step_known),
        (
            "ContinuousStateDerivative",
            &s.continuous_state_derivatives,
            &step_known,
        ),
        ("InitialUnknown", &s.initial_unknowns, &init_known),
        ("EventIndicator", &s.event_indicators, &step_known),
    ];
    for (name, list, known) in lists {
        let mut seen = HashSet::new();
        for u in list {
            let place = format!("ModelStructure/{name} {}", u.value_reference);
            let Some(v) = by_vr.get(&u.value_reference) else {
                push(out, &place, "names no variable");
                continue;
            };
            if !seen.insert(u.value_reference) {
                push(out, &place, format!("\"{}\" is listed twice", v.name()));
            }
            match name {
                "Output" if v.common().causality != Causality::Output => {
                    push(out, &place, format!("\"{}\" is not an output", v.name()));
                }
                "ContinuousStateDerivative" if !matches!(v, Variable::Float64(f) if f.derivative.is_some()) =>
                {
                    push(
                        out,
                        &place,
                        format!("\"{}\" has no derivative attribute", v.name()),
                    );
                }
                _ => {}
            }
            let deps = u.dependencies.as_deref().unwrap_or_default();
            for &d in deps {
                match by_vr.get(&d) {
                    None => push(out, &place, format!("dependency {d} names no variable")),
                    Some(dv) if !known(d) => push(
                        out,
                        &place,
                        format!(
                            "depends on \"{}\", which is not known here (not an input, state or \
                             the independent variable{})",
                            dv.name(),
                            if name == "InitialUnknown" {
                                ", nor initial exact"
                            } else {
                                ""
                            }
                        ),
                    ),
                    Some(_) => {}
                }
            }
            if let (Some(kinds), Some(d)) = (&u.dependencies_kind, &u.dependencies)
                && kinds.split_ascii_whitespace().count() != d.len()
            {
                push(
                    out,
                    &place,
                    "dependencies and dependenciesKind differ in length",
                );
            }
        }
    }
    let listed: HashSet<u32> = s.outputs.iter().map(|u| u.value_reference).collect();
    for v in &md.model_variables.variables {
        if v.common().causality == Causality::Output && !listed.contains(&v.value_reference()) {
            push(
                out,
                format!("variable \"{}\"", v.name()),
                "an output missing from ModelStructure/Output",
            );
        }
    }
}
