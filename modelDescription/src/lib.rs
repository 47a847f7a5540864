//! Typed FMI 2.0 `modelDescription.xml`.
//!
//! The same types serve both directions: an exporter builds a [`ModelDescription`] and calls
//! [`ModelDescription::to_xml`]; an importer calls [`ModelDescription::from_xml`] on a third-party file.
//! [`ModelDescription::validate`] applies the semantic rules of the FMI 2.0 standard (section 2.2) that an
//! XML schema cannot express: the legal causality/variability/initial combinations, start-value rules,
//! unit references and the `ModelStructure` sets. Element and attribute names follow
//! `fmi2ModelDescription.xsd` exactly; field order is the schema's element order.
//!
//! [`fmi3`] is the FMI 3.0 description: its types (write and read), its semantic checks, and
//! [`fmi3::from_fmi2`], which derives the FMI 3.0 description of a binary from its FMI 2.0 one.
#![forbid(unsafe_code)]

pub mod fmi3;
mod structure;
mod validate;
mod variables;

pub use structure::*;
pub use variables::*;

pub use validate::Problem;

use serde::{Deserialize, Serialize};

/// The message of an error and of every source below it, joined by ": ".
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cur = e.source();
    while let Some(s) = cur {
        text.push_str(": ");
        text.push_str(&s.to_string());
        cur = s.source();
    }
    text
}

/// Errors of reading or writing a model description.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The text is not a well-formed FMI 2.0 model description.
    /// (The parser's error is the [`source`](std::error::Error::source); a message of the whole
    /// chain reads "cannot read modelDescription.xml: <the parser's reason>".)
    #[error("cannot read modelDescription.xml")]
    Read(#[from] quick_xml::DeError),
    /// The description could not be serialized (the serializer's error is the source).
    #[error("cannot write modelDescription.xml")]
    Write(#[from] quick_xml::SeError),
    /// The description was read but is not FMI 2.0.
    #[error("fmiVersion is \"{0}\", expected \"2.0\"")]
    Version(String),
}

/// The root element `fmiModelDescription`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// Always "2.0" for this crate.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    /// Name of the model.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// Fingerprint of the description; the binary checks it at instantiation.
    #[serde(rename = "@guid")]
    pub guid: String,
    /// Free text.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// Author.
    #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    /// Version of the model.
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    /// Copyright notice.
    #[serde(
        rename = "@copyright",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub copyright: Option<String>,
    /// License.
    #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    /// Tool that generated the description.
    #[serde(
        rename = "@generationTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_tool: Option<String>,
    /// `xs:dateTime`, e.g. `2026-01-31T12:00:00Z`.
    #[serde(
        rename = "@generationDateAndTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_date_and_time: Option<String>,
    /// "flat" or "structured".
    #[serde(
        rename = "@variableNamingConvention",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<String>,
    /// Number of event indicators (Model Exchange only).
    #[serde(
        rename = "@numberOfEventIndicators",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub number_of_event_indicators: Option<u32>,
    /// Present when the FMU supports Model Exchange (read from third-party FMUs).
    #[serde(
        rename = "ModelExchange",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub model_exchange: Option<ModelExchange>,
    /// Present when the FMU supports Co-Simulation.
    #[serde(
        rename = "CoSimulation",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub co_simulation: Option<CoSimulation>,
    /// Units used by the variables.
    #[serde(
        rename = "UnitDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unit_definitions: Option<UnitDefinitions>,
    /// Named variable types.
    #[serde(
        rename = "TypeDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub type_definitions: Option<TypeDefinitions>,
    /// Log categories the FMU understands.
    #[serde(
        rename = "LogCategories",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub log_categories: Option<LogCategories>,
    /// Default experiment.
    #[serde(
        rename = "DefaultExperiment",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub default_experiment: Option<DefaultExperiment>,
    /// All variables, in index order (index = position + 1).
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    /// Outputs, derivatives and initial unknowns with their dependencies.
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// `<CoSimulation>` capability flags (all default to false / 0 in the standard).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CoSimulation {
    /// Prefix of the C functions and name of the binary.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// The FMU needs an external tool.
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
    /// doStep accepts a different step size on each call.
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    /// The FMU interpolates inputs from their derivatives.
    #[serde(rename = "@canInterpolateInputs", default)]
    pub can_interpolate_inputs: bool,
    /// Highest order of output derivatives the FMU provides.
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    /// doStep can run asynchronously (spelling as in the standard).
    #[serde(rename = "@canRunAsynchronuously", default)]
    pub can_run_asynchronuously: bool,
    /// Only one instance per process.
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    /// The FMU does not use the host's memory callbacks.
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default)]
    pub can_not_use_memory_management_functions: bool,
    /// fmi2Get/SetFMUstate are supported.
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    pub can_get_and_set_fmu_state: bool,
    /// fmi2(De)SerializeFMUstate are supported.
    #[serde(rename = "@canSerializeFMUstate", default)]
    pub can_serialize_fmu_state: bool,
    /// fmi2GetDirectionalDerivative is supported.
    #[serde(rename = "@providesDirectionalDerivative", default)]
    pub provides_directional_derivative: bool,
}

/// `<ModelExchange>` capability flags (read only; our FMUs are Co-Simulation).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelExchange {
    /// Prefix of the C functions and name of the binary.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// The FMU needs an external tool.
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
    /// fmi2CompletedIntegratorStep need not be called.
    #[serde(rename = "@completedIntegratorStepNotNeeded", default)]
    pub completed_integrator_step_not_needed: bool,
    /// Only one instance per process.
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    /// The FMU does not use the host's memory callbacks.
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default)]
    pub can_not_use_memory_management_functions: bool,
    /// fmi2Get/SetFMUstate are supported.
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    pub can_get_and_set_fmu_state: bool,
    /// fmi2(De)SerializeFMUstate are supported.
    #[serde(rename = "@canSerializeFMUstate", default)]
    pub can_serialize_fmu_state: bool,
    /// fmi2GetDirectionalDerivative is supported.
    #[serde(rename = "@providesDirectionalDerivative", default)]
    pub provides_directional_derivative: bool,
}

/// `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct UnitDefinitions {
    /// The units.
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// One `<Unit>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unit {
    /// Unit name as used in `unit` attributes, e.g. "N.m".
    #[serde(rename = "@name")]
    pub name: String,
    /// Exponents of the SI base units.
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    /// Display units derived from this unit.
    #[serde(rename = "DisplayUnit", default, skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`: value_SI = factor * value + offset, unit = kg^kg * m^m * s^s * A^A * K^K * mol^mol * cd^cd * rad^rad.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[allow(non_snake_case)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    #[serde(rename = "@kg", default, skip_serializing_if = "is_zero")]
    pub kg: i32,
    /// Exponent of metre.
    #[serde(rename = "@m", default, skip_serializing_if = "is_zero")]
    pub m: i32,
    /// Exponent of second.
    #[serde(rename = "@s", default, skip_serializing_if = "is_zero")]
    pub s: i32,
    /// Exponent of ampere.
    #[serde(rename = "@A", default, skip_serializing_if = "is_zero")]
    pub A: i32,
    /// Exponent of kelvin.
    #[serde(rename = "@K", default, skip_serializing_if = "is_zero")]
    pub K: i32,
    /// Exponent of mole.
    #[serde(rename = "@mol", default, skip_serializing_if = "is_zero")]
    pub mol: i32,
    /// Exponent of candela.
    #[serde(rename = "@cd", default, skip_serializing_if = "is_zero")]
    pub cd: i32,
    /// Exponent of radian.
    #[serde(rename = "@rad", default, skip_serializing_if = "is_zero")]
    pub rad: i32,
    /// Scale factor to SI.
    #[serde(rename = "@factor", default, skip_serializing_if = "Option::is_none")]
    pub factor: Option<f64>,
    /// Offset to SI.
    #[serde(rename = "@offset", default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<f64>,
}

fn is_zero(v: &i32) -> bool {
    *v == 0
}

/// `<DisplayUnit>`: value_display = factor * value_unit + offset.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DisplayUnit {
    /// Name, e.g. "deg".
    #[serde(rename = "@name")]
    pub name: String,
    /// Factor.
    #[serde(rename = "@factor", default, skip_serializing_if = "Option::is_none")]
    pub factor: Option<f64>,
    /// Offset.
    #[serde(rename = "@offset", default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<f64>,
}

/// What values a variable may take ([`ModelDescription::limits`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Limits {
    /// Smallest allowed value.
    pub min: Option<f64>,
    /// Largest allowed value.
    pub max: Option<f64>,
    /// For an Enumeration: its items' (value, name).
    pub items: Option<Vec<(i32, String)>>,
}

impl Limits {
    /// Why `x` is not allowed, or `None` when it is.
    pub fn refuse(&self, x: f64) -> Option<String> {
        if !x.is_finite() {
            return Some(format!("{x} is not a finite number"));
        }
        if let Some(items) = &self.items
            && !items.iter().any(|(v, _)| f64::from(*v) == x)
        {
            let list: Vec<String> = items.iter().map(|(v, n)| format!("{v} ({n})")).collect();
            return Some(format!(
                "{x} is not an item of the enumeration: {}",
                list.join(", ")
            ));
        }
        match (self.min, self.max) {
            (Some(lo), _) if x < lo => Some(format!("{x} is below the declared min {lo}")),
            (_, Some(hi)) if x > hi => Some(format!("{x} is above the declared max {hi}")),
            _ => None,
        }
    }
}

/// `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TypeDefinitions {
    /// The types.
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
    /// Type name, referred to by `declaredType`.
    #[serde(rename = "@name")]
    pub name: String,
    /// Free text.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// The base type and its attributes.
    #[serde(rename = "$value")]
    pub kind: SimpleTypeKind,
}

/// The base type of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SimpleTypeKind {
    /// Real type.
    Real(RealType),
    /// Integer type.
    Integer(IntegerType),
    /// Boolean type.
    Boolean(EmptyElement),
    /// String type.
    String(EmptyElement),
    /// Enumeration type with its items.
    Enumeration(EnumerationType),
}

/// Attributes of a Real simple type.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealType {
    /// Physical quantity.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Unit.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Display unit.
    #[serde(
        rename = "@displayUnit",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub display_unit: Option<String>,
    /// Minimum.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Maximum.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// Nominal value.
    #[serde(rename = "@nominal", default, skip_serializing_if = "Option::is_none")]
    pub nominal: Option<f64>,
}

/// Attributes of an Integer simple type.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IntegerType {
    /// Physical quantity.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Minimum.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// Maximum.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
}

/// An Enumeration simple type.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationType {
    /// Physical quantity.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Items (at least one).
    #[serde(rename = "Item", default)]
    pub items: Vec<EnumerationItem>,
}

/// One `<Item>` of an enumeration.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationItem {
    /// Item name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Item value.
    #[serde(rename = "@value")]
    pub value: i32,
    /// Free text.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

/// An element without attributes we model (e.g. `<Boolean/>` in a SimpleType).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EmptyElement {}

/// `<LogCategories>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LogCategories {
    /// The categories.
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

/// One log `<Category>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Category {
    /// Name passed to fmi2SetDebugLogging and to the logger.
    #[serde(rename = "@name")]
    pub name: String,
    /// Free text.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    /// Start time, s.
    #[serde(
        rename = "@startTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub start_time: Option<f64>,
    /// Stop time, s.
    #[serde(rename = "@stopTime", default, skip_serializing_if = "Option::is_none")]
    pub stop_time: Option<f64>,
    /// Relative tolerance.
    #[serde(
        rename = "@tolerance",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub tolerance: Option<f64>,
    /// Communication step size, s.
    #[serde(rename = "@stepSize", default, skip_serializing_if = "Option::is_none")]
    pub step_size: Option<f64>,
}

impl ModelDescription {
    /// Read a model description from XML text (schema-level structure only; see [`Self::validate`]).
    pub fn from_xml(text: &str) -> Result<Self, Error> {
        let md: ModelDescription = quick_xml::de::from_str(text)?;
        if md.fmi_version != "2.0" {
            return Err(Error::Version(md.fmi_version));
        }
        Ok(md)
    }

    /// Write the description as an indented UTF-8 XML document with declaration.
    pub fn to_xml(&self) -> Result<String, Error> {
        let mut body = String::new();
        let mut ser = quick_xml::se::Serializer::with_root(&mut body, Some("fmiModelDescription"))?;
        ser.indent(' ', 2);
        self.serialize(ser)?;
        Ok(format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"
        ))
    }

    /// The variable with this name, with its 1-based index.
    pub fn variable(&self, name: &str) -> Option<(u32, &ScalarVariable)> {
        self.model_variables
            .variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
            .map(|(i, v)| (i as u32 + 1, v))
    }

    /// The values a variable may take, from its own `min`/`max` or else its declared type's, and
    /// for an Enumeration the values of its type's items (FMI 2.0 section 2.2.7: a variable's
    /// attribute overrides its type's).
    pub fn limits(&self, v: &ScalarVariable) -> Limits {
        let declared = |name: Option<&str>| {
            let name = name?;
            self.type_definitions
                .as_ref()?
                .simple_types
                .iter()
                .find(|t| t.name == name)
                .map(|t| &t.kind)
        };
        match &v.kind {
            VariableKind::Real(r) => {
                let t = match declared(r.declared_type.as_deref()) {
                    Some(SimpleTypeKind::Real(t)) => Some(t),
                    _ => None,
                };
                Limits {
                    min: r.min.or(t.and_then(|t| t.min)),
                    max: r.max.or(t.and_then(|t| t.max)),
                    items: None,
                }
            }
            VariableKind::Integer(i) => {
                let t = match declared(i.declared_type.as_deref()) {
                    Some(SimpleTypeKind::Integer(t)) => Some(t),
                    _ => None,
                };
                Limits {
                    min: i.min.or(t.and_then(|t| t.min)).map(f64::from),
                    max: i.max.or(t.and_then(|t| t.max)).map(f64::from),
                    items: None,
                }
            }
            VariableKind::Enumeration(e) => Limits {
                min: e.min.map(f64::from),
                max: e.max.map(f64::from),
                items: match declared(Some(&e.declared_type)) {
                    Some(SimpleTypeKind::Enumeration(t)) => {
                        Some(t.items.iter().map(|i| (i.value, i.name.clone())).collect())
                    }
                    _ => None,
                },
            },
            _ => Limits::default(),
        }
    }

    /// The semantic problems of this description (empty when it is valid).
    pub fn validate(&self) -> Vec<Problem> {
        validate::validate(self)
    }

    /// The `ModelStructure` the standard requires for these variables: every output (with the given
    /// dependencies) and, as initial unknowns, the outputs with initial approx/calculated and the
    /// calculated parameters. `deps(position)` gives an output's dependencies during stepping
    /// (1-based indices; `Some(vec![])` for an output that does not depend on any input directly);
    /// `initial_deps(position)` an initial unknown's dependencies on the knowns of initialization
    /// (inputs and variables with initial exact; `None`: on all of them).
    pub fn derive_model_structure(
        variables: &[ScalarVariable],
        deps: impl Fn(usize) -> Option<Vec<u32>>,
        initial_deps: impl Fn(usize) -> Option<Vec<u32>>,
    ) -> ModelStructure {
        let mut outputs = Vec::new();
        let mut initial = Vec::new();
        for (i, v) in variables.iter().enumerate() {
            let index = i as u32 + 1;
            if v.causality == Causality::Output {
                outputs.push(Unknown {
                    index,
                    dependencies: deps(i),
                    dependencies_kind: None,
                });
            }
            let init = v.effective_initial();
            let is_initial_unknown = (v.causality == Causality::Output
                && matches!(init, Some(Initial::Approx | Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter;
            if is_initial_unknown {
                initial.push(Unknown {
                    index,
                    dependencies: initial_deps(i),
                    dependencies_kind: None,
                });
            }
        }
        let list = |u: Vec<Unknown>| (!u.is_empty()).then_some(UnknownList { unknowns: u });
        ModelStructure {
            outputs: list(outputs),
            derivatives: None,
            initial_unknowns: list(initial),
        }
    }
}

#[cfg(test)]
mod tests;
