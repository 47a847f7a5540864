//! Typed FMI 3.0 `modelDescription.xml`: write and read, derived from the FMI 2.0 description.
//!
//! The exporter describes an FMU once, as FMI 2.0 ([`crate::ModelDescription`]); [`from_fmi2`]
//! derives the FMI 3.0 description of the same binary from it: the same variables under the same
//! value references, plus the independent variable `time` that FMI 3.0 requires (section 2.4.7.4:
//! exactly one variable with causality independent). Element and attribute names follow the FMI
//! 3.0 XSDs (`fmi3ModelDescription.xsd`, `fmi3InterfaceType.xsd`, `fmi3Variable.xsd`,
//! `fmi3Type.xsd`, `fmi3Unit.xsd`, `fmi3VariableDependency.xsd`); field order is the schemas'
//! element order.
//!
//! The reader covers the scalar variable types this workspace writes (`Float64`, `Int32`,
//! `Boolean`, `String`, `Enumeration`); a description with another type (`Float32`, `Int8`,
//! `Binary`, `Clock`, ...) or with arrays does not read.

mod convert;
#[cfg(test)]
mod tests;
mod validate;
mod view;

pub use convert::{TIME_DESCRIPTION, TIME_NAME, from_fmi2};
pub use view::{VersionError, ViewError, check_scalars, fmi_version, read_with_fmi2_view, to_fmi2};

use crate::structure::index_list;
use crate::{
    BaseUnit, Causality, DefaultExperiment, Ignored, Initial, LogCategories, Problem, Variability,
};
use serde::{Deserialize, Serialize};

/// Errors of reading, writing or deriving an FMI 3.0 model description.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The text is not a well-formed FMI 3.0 model description (the parser's error is the source).
    #[error("cannot read the FMI 3.0 modelDescription.xml")]
    Read(#[from] quick_xml::DeError),
    /// The description could not be serialized (the serializer's error is the source).
    #[error("cannot write the FMI 3.0 modelDescription.xml")]
    Write(#[from] quick_xml::SeError),
    /// The description was read but is not FMI 3.
    #[error("fmiVersion is \"{0}\", expected 3.x")]
    Version(String),
    /// The FMI 2.0 description already has a variable of the name the independent variable takes.
    #[error(
        "the FMI 2.0 description has a variable named \"{0}\", the name FMI 3.0's independent variable takes"
    )]
    NameTaken(String),
    /// The FMI 2.0 description declares an independent variable; the conversion adds its own.
    #[error("variable \"{0}\" is independent: the conversion adds the independent variable itself")]
    Independent(String),
    /// Two FMI 2.0 variables share a value reference, which FMI 3.0 does not allow (aliases).
    #[error("variables \"{0}\" and \"{1}\" share value reference {2}; FMI 3.0 needs unique ones")]
    SharedValueReference(String, String, u32),
    /// An FMI 2.0 index (derivative, ModelStructure) names no variable.
    #[error("{place}: index {index} names no variable (1..={count})")]
    Index {
        /// Where the index is.
        place: String,
        /// The 1-based index.
        index: u32,
        /// The number of variables.
        count: usize,
    },
    /// The FMI 2.0 description has a largest value reference of u32::MAX: none is left for time.
    #[error("no value reference is left for the independent variable")]
    NoValueReference,
}

/// The root element `fmiModelDescription` of FMI 3.0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct Fmi3ModelDescription {
    /// "3.0" for what this crate writes.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    /// Name of the model.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// Fingerprint the binary checks at fmi3Instantiate (FMI 2.0's guid).
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: String,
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
    /// Present when the FMU supports Model Exchange.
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
    /// All variables, each identified by its value reference.
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    /// Outputs, state derivatives and initial unknowns with their dependencies.
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// A struct of an interface element: the attributes FMI 3.0 gives every interface
/// (`fmi3InterfaceType`), all written explicitly, then the interface's own.
macro_rules! interface {
    ($(#[$m:meta])* $name:ident { $($(#[$fm:meta])* $field:ident : $ty:ty,)* }) => {
        $(#[$m])*
        #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
        pub struct $name {
            /// Prefix of the C functions and name of the binary.
            #[serde(rename = "@modelIdentifier")]
            pub model_identifier: String,
            /// The FMU needs an external tool.
            #[serde(rename = "@needsExecutionTool", default)]
            pub needs_execution_tool: bool,
            /// Only one instance per process.
            #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
            pub can_be_instantiated_only_once_per_process: bool,
            /// fmi3GetFMUState and fmi3SetFMUState are supported.
            #[serde(rename = "@canGetAndSetFMUState", default)]
            pub can_get_and_set_fmu_state: bool,
            /// fmi3SerializeFMUState and fmi3DeserializeFMUState are supported.
            #[serde(rename = "@canSerializeFMUState", default)]
            pub can_serialize_fmu_state: bool,
            /// fmi3GetDirectionalDerivative is supported.
            #[serde(rename = "@providesDirectionalDerivatives", default)]
            pub provides_directional_derivatives: bool,
            /// fmi3GetAdjointDerivative is supported.
            #[serde(rename = "@providesAdjointDerivatives", default)]
            pub provides_adjoint_derivatives: bool,
            $($(#[$fm])* pub $field: $ty,)*
        }
    };
}

interface! {
    /// `<ModelExchange>` (`fmi3ModelExchange`).
    ModelExchange {
        /// The importer must call fmi3CompletedIntegratorStep after every integrator step.
        #[serde(rename = "@needsCompletedIntegratorStep", default)]
        needs_completed_integrator_step: bool,
        /// fmi3EvaluateDiscreteStates is supported.
        #[serde(rename = "@providesEvaluateDiscreteStates", default)]
        provides_evaluate_discrete_states: bool,
    }
}

interface! {
    /// `<CoSimulation>` (`fmi3CoSimulation`).
    CoSimulation {
        /// fmi3DoStep accepts a different step size on each call.
        #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
        can_handle_variable_communication_step_size: bool,
        /// The FMU's fixed internal step, s.
        #[serde(
            rename = "@fixedInternalStepSize",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        fixed_internal_step_size: Option<f64>,
        /// Highest order of output derivatives the FMU provides.
        #[serde(rename = "@maxOutputDerivativeOrder", default)]
        max_output_derivative_order: u32,
        /// The FMU calls the intermediate-update callback.
        #[serde(rename = "@providesIntermediateUpdate", default)]
        provides_intermediate_update: bool,
        /// fmi3DoStep may return before the end of the step.
        #[serde(rename = "@mightReturnEarlyFromDoStep", default)]
        might_return_early_from_do_step: bool,
        /// The FMU can return early when the intermediate-update callback asks it to.
        #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate", default)]
        can_return_early_after_intermediate_update: bool,
        /// Co-Simulation with Event Mode is supported.
        #[serde(rename = "@hasEventMode", default)]
        has_event_mode: bool,
        /// fmi3EvaluateDiscreteStates is supported.
        #[serde(rename = "@providesEvaluateDiscreteStates", default)]
        provides_evaluate_discrete_states: bool,
    }
}

/// `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct UnitDefinitions {
    /// The units.
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// One `<Unit>` (`fmi3Unit`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unit {
    /// Unit name as used in `unit` attributes, e.g. "N.m".
    #[serde(rename = "@name")]
    pub name: String,
    /// Exponents of the SI base units, factor and offset (the same attributes as FMI 2.0).
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    /// Display units derived from this unit.
    #[serde(rename = "DisplayUnit", default, skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

/// `<DisplayUnit>`: value_display = factor * value_unit + offset (or its inverse).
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
    /// value_display = 1 / (factor * value_unit + offset) (new in FMI 3.0).
    #[serde(rename = "@inverse", default, skip_serializing_if = "Option::is_none")]
    pub inverse: Option<bool>,
}

/// `<TypeDefinitions>`: the named types, in document order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TypeDefinitions {
    /// The types.
    #[serde(rename = "$value", default)]
    pub types: Vec<TypeDefinition>,
}

/// One type definition (`fmi3TypeDefinition` group).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum TypeDefinition {
    /// `<Float64Type>`.
    Float64Type(Float64Type),
    /// `<Int32Type>`.
    Int32Type(Int32Type),
    /// `<BooleanType>`.
    BooleanType(PlainType),
    /// `<StringType>`.
    StringType(PlainType),
    /// `<EnumerationType>`.
    EnumerationType(EnumerationType),
}

impl TypeDefinition {
    /// The type's name.
    pub fn name(&self) -> &str {
        match self {
            TypeDefinition::Float64Type(t) => &t.name,
            TypeDefinition::Int32Type(t) => &t.name,
            TypeDefinition::BooleanType(t) | TypeDefinition::StringType(t) => &t.name,
            TypeDefinition::EnumerationType(t) => &t.name,
        }
    }
}

/// `<Float64Type>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Float64Type {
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

/// `<Int32Type>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Int32Type {
    /// Type name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Free text.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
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

/// A type with a name and a description only (`<BooleanType>`, `<StringType>`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlainType {
    /// Type name.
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

/// `<EnumerationType>` with its items.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationType {
    /// Type name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Free text.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// Physical quantity.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Items (at least one).
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

/// One `<Item>` of an enumeration (`xs:long` value).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Item {
    /// Item name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Item value.
    #[serde(rename = "@value")]
    pub value: i64,
    /// Free text.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelVariables {
    /// The variables, in document order.
    #[serde(rename = "$value", default)]
    pub variables: Vec<Variable>,
}

/// One variable: the element names its type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Variable {
    /// `<Float64>`.
    Float64(Float64),
    /// `<Int32>`.
    Int32(Int32),
    /// `<Boolean>`.
    Boolean(Boolean),
    /// `<String>`.
    String(StringVar),
    /// `<Enumeration>`.
    Enumeration(Enumeration),
}

/// A struct of a variable element: the attributes every variable has (`fmi3AbstractVariable`,
/// `declaredType`, `initial`), then the type's own attributes and elements.
macro_rules! variable {
    ($(#[$m:meta])* $name:ident { $($(#[$fm:meta])* $field:ident : $ty:ty,)* }) => {
        $(#[$m])*
        #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
        pub struct $name {
            /// Unique name.
            #[serde(rename = "@name")]
            pub name: String,
            /// Unique handle used in the C API.
            #[serde(rename = "@valueReference")]
            pub value_reference: u32,
            /// Free text.
            #[serde(
                rename = "@description",
                default,
                skip_serializing_if = "Option::is_none"
            )]
            pub description: Option<String>,
            /// Causality (default local).
            #[serde(rename = "@causality", default)]
            pub causality: Causality,
            /// Variability; absent, it depends on type and causality ([`Variable::variability`]).
            #[serde(
                rename = "@variability",
                default,
                skip_serializing_if = "Option::is_none"
            )]
            pub variability: Option<Variability>,
            /// Whether the variable may be set more than once per instant.
            #[serde(
                rename = "@canHandleMultipleSetPerTimeInstant",
                default,
                skip_serializing_if = "Option::is_none"
            )]
            pub can_handle_multiple_set_per_time_instant: Option<bool>,
            /// Name of a type definition.
            #[serde(
                rename = "@declaredType",
                default,
                skip_serializing_if = "Option::is_none"
            )]
            pub declared_type: Option<String>,
            /// Initial (absent: the default of causality and variability, [`Variable::initial`]).
            #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
            pub initial: Option<Initial>,
            $($(#[$fm])* pub $field: $ty,)*
            /// Tool annotations of a third-party file: accepted when reading, never written.
            #[serde(rename = "Annotations", default, skip_serializing)]
            pub annotations: Option<Ignored>,
        }
    };
}

/// The attributes every variable has, borrowed from one ([`Variable::common`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Common<'a> {
    /// Unique name.
    pub name: &'a str,
    /// Unique handle used in the C API.
    pub value_reference: u32,
    /// Free text.
    pub description: Option<&'a str>,
    /// Causality.
    pub causality: Causality,
    /// Variability as written.
    pub variability: Option<Variability>,
    /// Name of a type definition.
    pub declared_type: Option<&'a str>,
    /// Initial as written.
    pub initial: Option<Initial>,
}

variable! {
    /// `<Float64>`.
    Float64 {
        /// Physical quantity.
        #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
        quantity: Option<String>,
        /// Unit (must be defined in UnitDefinitions).
        #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
        unit: Option<String>,
        /// Display unit.
        #[serde(
            rename = "@displayUnit",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        display_unit: Option<String>,
        /// Minimum.
        #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        /// Maximum.
        #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
        /// Nominal value.
        #[serde(rename = "@nominal", default, skip_serializing_if = "Option::is_none")]
        nominal: Option<f64>,
        /// Start value.
        #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
        start: Option<f64>,
        /// Value reference of the state this is the derivative of (FMI 2.0: the state's index).
        #[serde(
            rename = "@derivative",
            default,
            skip_serializing_if = "Option::is_none"
        )]
        derivative: Option<u32>,
    }
}

variable! {
    /// `<Int32>`.
    Int32 {
        /// Minimum.
        #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
        min: Option<i32>,
        /// Maximum.
        #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
        max: Option<i32>,
        /// Start value.
        #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
        start: Option<i32>,
    }
}

variable! {
    /// `<Boolean>`.
    Boolean {
        /// Start value.
        #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
        start: Option<bool>,
    }
}

variable! {
    /// `<String>`: FMI 3.0 gives its start value as a `<Start value=".."/>` child element, not
    /// as an attribute.
    StringVar {
        /// Start values (one for a scalar).
        #[serde(rename = "Start", default, skip_serializing_if = "Vec::is_empty")]
        start: Vec<StringStart>,
    }
}

/// `<Start value=".."/>` of a String variable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StringStart {
    /// The start value.
    #[serde(rename = "@value")]
    pub value: String,
}

variable! {
    /// `<Enumeration>` (its `declaredType` is required).
    Enumeration {
        /// Minimum.
        #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
        min: Option<i64>,
        /// Maximum.
        #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
        max: Option<i64>,
        /// Start value.
        #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
        start: Option<i64>,
    }
}

/// `<ModelStructure>`: the unknowns by kind, in the schema's order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    /// Every output.
    #[serde(rename = "Output", default, skip_serializing_if = "Vec::is_empty")]
    pub outputs: Vec<Unknown>,
    /// Every continuous-state derivative (Model Exchange).
    #[serde(
        rename = "ContinuousStateDerivative",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub continuous_state_derivatives: Vec<Unknown>,
    /// Unknowns computed during initialization.
    #[serde(
        rename = "InitialUnknown",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub initial_unknowns: Vec<Unknown>,
    /// Event indicators (Model Exchange).
    #[serde(
        rename = "EventIndicator",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub event_indicators: Vec<Unknown>,
}

/// One unknown (`fmi3Unknown`): a variable by value reference and what it depends on.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknown {
    /// Value reference of the unknown.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// Value references it depends on; `None`: on every known, `Some(vec![])`: on none.
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none",
        with = "index_list"
    )]
    pub dependencies: Option<Vec<u32>>,
    /// Kinds of the dependencies, space separated (dependent, constant, fixed, tunable, discrete).
    #[serde(
        rename = "@dependenciesKind",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies_kind: Option<String>,
}

impl Variable {
    /// The attributes every variable has.
    pub fn common(&self) -> Common<'_> {
        macro_rules! common {
            ($v:expr) => {
                Common {
                    name: &$v.name,
                    value_reference: $v.value_reference,
                    description: $v.description.as_deref(),
                    causality: $v.causality,
                    variability: $v.variability,
                    declared_type: $v.declared_type.as_deref(),
                    initial: $v.initial,
                }
            };
        }
        match self {
            Variable::Float64(v) => common!(v),
            Variable::Int32(v) => common!(v),
            Variable::Boolean(v) => common!(v),
            Variable::String(v) => common!(v),
            Variable::Enumeration(v) => common!(v),
        }
    }

    /// The variable's name.
    pub fn name(&self) -> &str {
        self.common().name
    }

    /// The variable's value reference.
    pub fn value_reference(&self) -> u32 {
        self.common().value_reference
    }

    /// The element name of the variable's type ("Float64", "Int32", ...).
    pub fn type_name(&self) -> &'static str {
        match self {
            Variable::Float64(_) => "Float64",
            Variable::Int32(_) => "Int32",
            Variable::Boolean(_) => "Boolean",
            Variable::String(_) => "String",
            Variable::Enumeration(_) => "Enumeration",
        }
    }

    /// Variability as written or, when absent, FMI 3.0's default: fixed for parameters,
    /// continuous for a Float64, discrete for the others (section 2.4.7.4).
    pub fn variability(&self) -> Variability {
        let c = self.common();
        c.variability.unwrap_or(match (c.causality, self) {
            (Causality::Parameter | Causality::CalculatedParameter, _) => Variability::Fixed,
            (_, Variable::Float64(_)) => Variability::Continuous,
            _ => Variability::Discrete,
        })
    }

    /// `initial` as written or, when absent, the default of the causality/variability table
    /// (section 2.4.7.5; an input's is exact, the independent variable has none).
    pub fn initial(&self) -> Option<Initial> {
        let c = self.common();
        if c.initial.is_some() {
            return c.initial;
        }
        use Causality as C;
        use Variability as V;
        match (c.causality, self.variability()) {
            (C::Independent, _) => None,
            (C::Input | C::Parameter, _) | (_, V::Constant) => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }

    /// Whether the variable has a start value.
    pub fn has_start(&self) -> bool {
        match self {
            Variable::Float64(v) => v.start.is_some(),
            Variable::Int32(v) => v.start.is_some(),
            Variable::Boolean(v) => v.start.is_some(),
            Variable::String(v) => !v.start.is_empty(),
            Variable::Enumeration(v) => v.start.is_some(),
        }
    }
}

impl Fmi3ModelDescription {
    /// Read an FMI 3.0 description from XML text (schema-level structure; see [`Self::validate`]).
    pub fn from_xml(text: &str) -> Result<Self, Error> {
        let md: Fmi3ModelDescription = quick_xml::de::from_str(text)?;
        if !md.fmi_version.starts_with("3.") {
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

    /// The variable with this value reference.
    pub fn variable_by_vr(&self, vr: u32) -> Option<&Variable> {
        self.model_variables
            .variables
            .iter()
            .find(|v| v.value_reference() == vr)
    }

    /// The variable with this name.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.model_variables
            .variables
            .iter()
            .find(|v| v.name() == name)
    }

    /// The independent variable (time), when there is exactly one.
    pub fn independent(&self) -> Option<&Variable> {
        let mut it = self
            .model_variables
            .variables
            .iter()
            .filter(|v| v.common().causality == Causality::Independent);
        match (it.next(), it.next()) {
            (Some(v), None) => Some(v),
            _ => None,
        }
    }

    /// The semantic problems of this description (empty when it is valid).
    pub fn validate(&self) -> Vec<Problem> {
        validate::validate(self)
    }
}
