//! Semantic rules of FMI 2.0 (section 2.2) that the XML schema does not express.

use crate::{
    BaseType, Causality, Initial, ModelDescription, ScalarVariable, Variability, VariableKind,
};
use std::collections::{BTreeSet, HashMap, HashSet};

/// One rule the description breaks, with the place it breaks it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// Where: a variable name, an element, or "fmiModelDescription".
    pub place: String,
    /// What is wrong, with the expected and actual value.
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.place, self.message)
    }
}

pub(crate) fn push(out: &mut Vec<Problem>, place: impl Into<String>, message: impl Into<String>) {
    out.push(Problem {
        place: place.into(),
        message: message.into(),
    });
}

/// Whether `text` is an `xs:dateTime` of the form YYYY-MM-DDThh:mm:ss[.f][Z|±hh:mm].
pub(crate) fn is_xs_date_time(text: &str) -> bool {
    let b = text.as_bytes();
    let digits =
        |r: std::ops::Range<usize>| r.clone().all(|i| b.get(i).is_some_and(u8::is_ascii_digit));
    if b.len() < 19
        || !digits(0..4)
        || b[4] != b'-'
        || !digits(5..7)
        || b[7] != b'-'
        || !digits(8..10)
        || b[10] != b'T'
        || !digits(11..13)
        || b[13] != b':'
        || !digits(14..16)
        || b[16] != b':'
        || !digits(17..19)
    {
        return false;
    }
    let mut rest = &text[19..];
    if let Some(frac) = rest.strip_prefix('.') {
        let n = frac.bytes().take_while(u8::is_ascii_digit).count();
        if n == 0 {
            return false;
        }
        rest = &frac[n..];
    }
    match rest {
        "" | "Z" => true,
        tz => {
            let t = tz.as_bytes();
            t.len() == 6
                && (t[0] == b'+' || t[0] == b'-')
                && t[1].is_ascii_digit()
                && t[2].is_ascii_digit()
                && t[3] == b':'
                && t[4].is_ascii_digit()
                && t[5].is_ascii_digit()
        }
    }
}

pub(crate) fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The legal `initial` values for a causality/variability pair, and whether the pair is legal at all
/// (FMI 2.0 section 2.2.7, table of combinations and cases A–E).
fn legal_initials(c: Causality, v: Variability) -> Option<&'static [Initial]> {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    const A: &[Initial] = &[I::Exact];
    const B: &[Initial] = &[I::Exact];
    const CC: &[Initial] = &[I::Approx, I::Calculated];
    const D: &[Initial] = &[];
    const E: &[Initial] = &[I::Exact, I::Approx, I::Calculated];
    match (c, v) {
        (C::Output | C::Local, V::Constant) => Some(A),
        (C::Parameter, V::Fixed | V::Tunable) => Some(B),
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => Some(CC),
        (C::Input, V::Discrete | V::Continuous) => Some(D),
        (C::Independent, V::Continuous) => Some(D),
        (C::Output | C::Local, V::Discrete | V::Continuous) => Some(E),
        _ => None,
    }
}

fn check_variable(
    md: &ModelDescription,
    units: &HashMap<&str, Vec<&str>>,
    types: &HashMap<&str, BaseType>,
    v: &ScalarVariable,
    out: &mut Vec<Problem>,
) {
    let place = format!("variable \"{}\"", v.name);
    if v.name.is_empty() {
        push(out, &place, "empty name");
    }
    check_combination(v, &place, out);
    check_start_rules(v, &place, out);
    match &v.kind {
        VariableKind::Real(r) => check_real(md, units, r, &place, out),
        VariableKind::Integer(i) => check_integer(i, &place, out),
        _ => {}
    }
    check_declared_type(types, v, &place, out);
}

/// Variability against the type, and the causality/variability/initial combination (FMI 2.0
/// section 2.2.7).
fn check_combination(v: &ScalarVariable, place: &str, out: &mut Vec<Problem>) {
    let base = v.base_type();
    if v.variability == Variability::Continuous && base != BaseType::Real {
        push(
            out,
            place,
            format!("variability \"continuous\" is only allowed for Real, not {base:?}"),
        );
    }
    match legal_initials(v.causality, v.variability) {
        None => push(
            out,
            place,
            format!(
                "causality {:?} with variability {:?} is not a legal combination",
                v.causality, v.variability
            ),
        ),
        Some(legal) => {
            if let Some(init) = v.initial
                && !legal.contains(&init)
            {
                push(
                    out,
                    place,
                    format!(
                        "initial {init:?} is not allowed for causality {:?} and variability {:?} (allowed: {legal:?})",
                        v.causality, v.variability
                    ),
                );
            }
        }
    }
}

/// Which variables need a start value and which may not have one; the independent variable is Real.
fn check_start_rules(v: &ScalarVariable, place: &str, out: &mut Vec<Problem>) {
    let init = v.effective_initial();
    let needs_start =
        matches!(init, Some(Initial::Exact | Initial::Approx)) || v.causality == Causality::Input;
    if needs_start && !v.has_start() {
        push(
            out,
            place,
            format!(
                "a start value is required (causality {:?}, initial {init:?})",
                v.causality
            ),
        );
    }
    let forbids_start = init == Some(Initial::Calculated) || v.causality == Causality::Independent;
    if forbids_start && v.has_start() {
        push(
            out,
            place,
            format!(
                "a start value is not allowed (causality {:?}, initial {init:?})",
                v.causality
            ),
        );
    }
    if v.causality == Causality::Independent && v.base_type() != BaseType::Real {
        push(out, place, "the independent variable must be Real");
    }
}

/// A Real: its unit and display unit, min ≤ max, a finite start within them, the derivative index.
fn check_real(
    md: &ModelDescription,
    units: &HashMap<&str, Vec<&str>>,
    r: &crate::RealVariable,
    place: &str,
    out: &mut Vec<Problem>,
) {
    if let Some(u) = &r.unit {
        match units.get(u.as_str()) {
            None => push(
                out,
                place,
                format!("unit \"{u}\" is not defined in UnitDefinitions"),
            ),
            Some(display) => {
                if let Some(d) = &r.display_unit
                    && !display.contains(&d.as_str())
                {
                    push(
                        out,
                        place,
                        format!("displayUnit \"{d}\" is not defined for unit \"{u}\""),
                    );
                }
            }
        }
    } else if r.display_unit.is_some() {
        push(out, place, "displayUnit given without unit");
    }
    if let (Some(min), Some(max)) = (r.min, r.max)
        && min > max
    {
        push(out, place, format!("min {min} is greater than max {max}"));
    }
    if let Some(s) = r.start {
        if !s.is_finite() {
            push(out, place, format!("start {s} is not finite"));
        }
        if r.min.is_some_and(|m| s < m) || r.max.is_some_and(|m| s > m) {
            push(
                out,
                place,
                format!("start {s} is outside [{:?}, {:?}]", r.min, r.max),
            );
        }
    }
    if let Some(d) = r.derivative {
        let n = md.model_variables.variables.len() as u32;
        if d == 0 || d > n {
            push(
                out,
                place,
                format!("derivative index {d} is outside 1..={n}"),
            );
        }
    }
}

/// An Integer: min ≤ max and the start within them.
fn check_integer(i: &crate::IntegerVariable, place: &str, out: &mut Vec<Problem>) {
    if let (Some(min), Some(max)) = (i.min, i.max)
        && min > max
    {
        push(out, place, format!("min {min} is greater than max {max}"));
    }
    if let Some(s) = i.start
        && (i.min.is_some_and(|m| s < m) || i.max.is_some_and(|m| s > m))
    {
        push(
            out,
            place,
            format!("start {s} is outside [{:?}, {:?}]", i.min, i.max),
        );
    }
}

/// The declared type exists and has the variable's base type.
fn check_declared_type(
    types: &HashMap<&str, BaseType>,
    v: &ScalarVariable,
    place: &str,
    out: &mut Vec<Problem>,
) {
    let base = v.base_type();
    let declared = match &v.kind {
        VariableKind::Real(r) => r.declared_type.as_deref(),
        VariableKind::Integer(i) => i.declared_type.as_deref(),
        VariableKind::Boolean(b) => b.declared_type.as_deref(),
        VariableKind::String(s) => s.declared_type.as_deref(),
        VariableKind::Enumeration(e) => Some(e.declared_type.as_str()),
    };
    if let Some(t) = declared {
        match types.get(t) {
            None => push(out, place, format!("declaredType \"{t}\" is not defined")),
            Some(tb) if *tb != base => push(
                out,
                place,
                format!("declaredType \"{t}\" is a {tb:?} type, the variable is {base:?}"),
            ),
            _ => {}
        }
    }
}

pub(crate) fn validate(md: &ModelDescription) -> Vec<Problem> {
    let mut out = Vec::new();
    check_root(md, &mut out);
    let units = unit_table(md, &mut out);
    let types = type_table(md, &units, &mut out);
    check_variables(md, &units, &types, &mut out);
    check_structure_sets(md, &mut out);
    check_index_lists(md, &mut out);
    check_dependencies(md, &mut out);
    out
}

/// The attributes of the root element, the interfaces and the default experiment.
fn check_root(md: &ModelDescription, out: &mut Vec<Problem>) {
    let root = "fmiModelDescription";
    if md.fmi_version != "2.0" {
        push(
            out,
            root,
            format!("fmiVersion is \"{}\", expected \"2.0\"", md.fmi_version),
        );
    }
    if md.model_name.is_empty() {
        push(out, root, "modelName is empty");
    }
    if md.guid.trim().is_empty() {
        push(out, root, "guid is empty");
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
    if let Some(c) = &md.variable_naming_convention
        && c != "flat"
        && c != "structured"
    {
        push(
            out,
            root,
            format!("variableNamingConvention \"{c}\" is neither flat nor structured"),
        );
    }
    if md.co_simulation.is_none() && md.model_exchange.is_none() {
        push(out, root, "neither CoSimulation nor ModelExchange is given");
    }
    if let Some(cs) = &md.co_simulation {
        if !is_c_identifier(&cs.model_identifier) {
            push(
                out,
                "CoSimulation",
                format!(
                    "modelIdentifier \"{}\" is not a valid C identifier",
                    cs.model_identifier
                ),
            );
        }
        if cs.can_serialize_fmu_state && !cs.can_get_and_set_fmu_state {
            push(
                out,
                "CoSimulation",
                "canSerializeFMUstate requires canGetAndSetFMUstate",
            );
        }
    }
    if let Some(e) = &md.default_experiment {
        if let (Some(a), Some(b)) = (e.start_time, e.stop_time)
            && b < a
        {
            push(
                out,
                "DefaultExperiment",
                format!("stopTime {b} is before startTime {a}"),
            );
        }
        if e.step_size.is_some_and(|h| h <= 0.0) {
            push(out, "DefaultExperiment", "stepSize must be positive");
        }
    }
}

/// The units by name, with their display units; a unit defined twice is a problem.
fn unit_table<'a>(
    md: &'a ModelDescription,
    out: &mut Vec<Problem>,
) -> HashMap<&'a str, Vec<&'a str>> {
    let mut units: HashMap<&str, Vec<&str>> = HashMap::new();
    if let Some(ud) = &md.unit_definitions {
        for u in &ud.units {
            let display = u.display_units.iter().map(|d| d.name.as_str()).collect();
            if units.insert(u.name.as_str(), display).is_some() {
                push(
                    out,
                    "UnitDefinitions",
                    format!("unit \"{}\" is defined twice", u.name),
                );
            }
        }
    }
    units
}

/// The simple types by name, with their base type; their units must be defined.
fn type_table<'a>(
    md: &'a ModelDescription,
    units: &HashMap<&str, Vec<&str>>,
    out: &mut Vec<Problem>,
) -> HashMap<&'a str, BaseType> {
    let mut types: HashMap<&str, BaseType> = HashMap::new();
    if let Some(td) = &md.type_definitions {
        for t in &td.simple_types {
            let base = match &t.kind {
                crate::SimpleTypeKind::Real(r) => {
                    if let Some(u) = &r.unit
                        && !units.contains_key(u.as_str())
                    {
                        push(
                            out,
                            format!("SimpleType \"{}\"", t.name),
                            format!("unit \"{u}\" is not defined in UnitDefinitions"),
                        );
                    }
                    BaseType::Real
                }
                crate::SimpleTypeKind::Integer(_) => BaseType::Integer,
                crate::SimpleTypeKind::Boolean(_) => BaseType::Boolean,
                crate::SimpleTypeKind::String(_) => BaseType::String,
                crate::SimpleTypeKind::Enumeration(e) => {
                    if e.items.is_empty() {
                        push(
                            out,
                            format!("SimpleType \"{}\"", t.name),
                            "an enumeration needs at least one Item",
                        );
                    }
                    BaseType::Enumeration
                }
            };
            if types.insert(t.name.as_str(), base).is_some() {
                push(
                    out,
                    "TypeDefinitions",
                    format!("type \"{}\" is defined twice", t.name),
                );
            }
        }
    }

    types
}

/// Every variable on its own ([`check_variable`]), unique names, at most one independent one.
fn check_variables(
    md: &ModelDescription,
    units: &HashMap<&str, Vec<&str>>,
    types: &HashMap<&str, BaseType>,
    out: &mut Vec<Problem>,
) {
    let vars = &md.model_variables.variables;
    if vars.is_empty() {
        push(out, "ModelVariables", "no variables");
    }
    let mut names = HashSet::new();
    let mut independent = 0;
    for v in vars {
        if !names.insert(v.name.as_str()) {
            push(
                out,
                format!("variable \"{}\"", v.name),
                "the name is used more than once",
            );
        }
        if v.causality == Causality::Independent {
            independent += 1;
        }
        check_variable(md, units, types, v, out);
    }
    if independent > 1 {
        push(
            out,
            "ModelVariables",
            format!("{independent} independent variables, at most one is allowed"),
        );
    }
}

/// ModelStructure: Outputs must be exactly the outputs, InitialUnknowns exactly the required set.
fn check_structure_sets(md: &ModelDescription, out: &mut Vec<Problem>) {
    let vars = &md.model_variables.variables;
    let ms = &md.model_structure;
    let expected_outputs: BTreeSet<u32> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i as u32 + 1)
        .collect();
    let listed = |l: &Option<crate::UnknownList>| -> Vec<u32> {
        l.as_ref()
            .map(|l| l.unknowns.iter().map(|u| u.index).collect())
            .unwrap_or_default()
    };
    let outputs = listed(&ms.outputs);
    if outputs.iter().copied().collect::<BTreeSet<_>>() != expected_outputs
        || outputs.len() != expected_outputs.len()
    {
        push(
            out,
            "ModelStructure/Outputs",
            format!("lists {outputs:?}, expected every output exactly once: {expected_outputs:?}"),
        );
    }
    let mut expected_initial: BTreeSet<u32> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output
                && matches!(
                    v.effective_initial(),
                    Some(Initial::Approx | Initial::Calculated)
                ))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|(i, _)| i as u32 + 1)
        .collect();
    // States (variables with a derivative) and derivatives with approx/calculated initial.
    for (i, v) in vars.iter().enumerate() {
        if let VariableKind::Real(r) = &v.kind
            && let Some(d) = r.derivative
        {
            let state = vars.get(d as usize - 1).filter(|_| d >= 1);
            for (idx, var) in [(d, state), (i as u32 + 1, Some(v))] {
                if let Some(var) = var
                    && matches!(
                        var.effective_initial(),
                        Some(Initial::Approx | Initial::Calculated)
                    )
                {
                    expected_initial.insert(idx);
                }
            }
        }
    }
    let initial = listed(&ms.initial_unknowns);
    let is_sorted = initial.windows(2).all(|w| w[0] < w[1]);
    if initial.iter().copied().collect::<BTreeSet<_>>() != expected_initial || !is_sorted {
        push(
            out,
            "ModelStructure/InitialUnknowns",
            format!("lists {initial:?}, expected in ascending order: {expected_initial:?}"),
        );
    }
}

/// Every index and dependency of the ModelStructure lists names a variable; no list is empty.
fn check_index_lists(md: &ModelDescription, out: &mut Vec<Problem>) {
    let n = md.model_variables.variables.len() as u32;
    let ms = &md.model_structure;
    for (what, list) in [
        ("Outputs", &ms.outputs),
        ("Derivatives", &ms.derivatives),
        ("InitialUnknowns", &ms.initial_unknowns),
    ] {
        if let Some(l) = list {
            if l.unknowns.is_empty() {
                push(
                    out,
                    format!("ModelStructure/{what}"),
                    "present but empty (the schema needs at least one Unknown)",
                );
            }
            for u in &l.unknowns {
                if u.index == 0 || u.index > n {
                    push(
                        out,
                        format!("ModelStructure/{what}"),
                        format!("index {} is outside 1..={n}", u.index),
                    );
                }
                for d in u.dependencies.iter().flatten() {
                    if *d == 0 || *d > n {
                        push(
                            out,
                            format!("ModelStructure/{what}"),
                            format!("dependency {d} of index {} is outside 1..={n}", u.index),
                        );
                    }
                }
            }
        }
    }
}

/// The dependencies of every Unknown name knowns, in ascending order without repeats (FMI 2.0
/// section 2.2.8): for Outputs and Derivatives the inputs, continuous-time states and the
/// independent variable; for InitialUnknowns the inputs, the variables with initial = exact and
/// the independent variable.
fn check_dependencies(md: &ModelDescription, out: &mut Vec<Problem>) {
    let vars = &md.model_variables.variables;
    let states: BTreeSet<u32> = vars
        .iter()
        .filter_map(|v| match &v.kind {
            VariableKind::Real(r) => r.derivative,
            _ => None,
        })
        .collect();
    let ms = &md.model_structure;
    for (what, list, initial) in [
        ("Outputs", &ms.outputs, false),
        ("Derivatives", &ms.derivatives, false),
        ("InitialUnknowns", &ms.initial_unknowns, true),
    ] {
        for u in list.iter().flat_map(|l| &l.unknowns) {
            let deps = u.dependencies.as_deref().unwrap_or(&[]);
            if !deps.windows(2).all(|w| w[0] < w[1]) {
                push(
                    out,
                    format!("ModelStructure/{what}"),
                    format!(
                        "the dependencies {deps:?} of index {} are not in ascending order without repeats",
                        u.index
                    ),
                );
            }
            for &d in deps {
                let Some(v) = vars.get((d as usize).wrapping_sub(1)) else {
                    continue; // reported by check_index_lists
                };
                let known = v.causality == Causality::Input
                    || v.causality == Causality::Independent
                    || if initial {
                        v.effective_initial() == Some(Initial::Exact)
                    } else {
                        states.contains(&d)
                    };
                if !known {
                    push(
                        out,
                        format!("ModelStructure/{what}"),
                        format!(
                            "dependency {d} ({}) of index {} is not {}",
                            v.name,
                            u.index,
                            if initial {
                                "an input, a variable with initial exact or the independent variable"
                            } else {
                                "an input, a continuous-time state or the independent variable"
                            }
                        ),
                    );
                }
            }
        }
    }
}
