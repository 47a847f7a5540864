//! FMI 3.0 export: the same instances, values, checks and model as FMI 2.0, behind the FMI 3.0
//! C API. One binary exports both standards' functions (their names do not collide); an instance
//! made by fmi3InstantiateCoSimulation or fmi3InstantiateModelExchange answers the fmi3 functions
//! only, one made by fmi2Instantiate the fmi2 ones.
//!
//! This module holds what differs: the FMI 3.0 state table over the layer's states ([`allowed`];
//! FMI 3.0.2 sections 2.3, 3.2 and 4.2: Step Mode is the layer's `StepComplete`; a step after
//! which the model asked to terminate leaves it in `StepFailed`, where only what leads to
//! fmi3Terminate is allowed; after fmi3Error an instance is in the layer's `Error` state, which
//! FMI 3.0 calls Terminated: getters, FMU state, reset and free), and the entry points ([`api`]), which read
//! FMI 3.0's arguments (array lengths, C `bool`, the out-arguments of fmi3DoStep and
//! fmi3UpdateDiscreteStates) and run the layer's own functions under the FMI 3.0 names.
//! Co-Simulation has no Event Mode here (`hasEventMode="false"`, an instantiation asking for it
//! is refused), no early return, no clocks and no configuration mode.

pub mod api;

use crate::state::{Interface, State, mask};

macro_rules! fmi3_function_enum {
    (global { $($global:tt)* }
     instance { $($f:ident $c:ident $t:ident $r:ident ($($a:tt)*) -> $ret:ty;)* }
     model_exchange { $($m:ident $mc:ident $mt:ident $mr:ident ($($ma:tt)*) -> $mret:ty;)* }
     co_simulation { $($s:ident $sc:ident $st:ident $sr:ident ($($sa:tt)*) -> $sret:ty;)* }
     scheduled_execution { $($x:ident $xc:ident $xt:ident $xr:ident ($($xa:tt)*) -> $xret:ty;)* }) => {
        /// Every FMI 3.0 function that takes an instance (from the one list in `fmi2-abi`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Func3 {
            $(#[doc = concat!("`", stringify!($c), "`")] $f,)*
            $(#[doc = concat!("`", stringify!($mc), "`")] $m,)*
            $(#[doc = concat!("`", stringify!($sc), "`")] $s,)*
            $(#[doc = concat!("`", stringify!($xc), "`")] $x,)*
        }

        impl Func3 {
            /// Every function, for exhaustive tests.
            pub const ALL: [Func3; [$(stringify!($f),)* $(stringify!($m),)* $(stringify!($s),)*
                $(stringify!($x)),*].len()] = [$(Func3::$f,)* $(Func3::$m,)* $(Func3::$s,)* $(Func3::$x),*];

            /// The C name, for log messages.
            pub fn c_name(self) -> &'static str {
                match self {
                    $(Func3::$f => stringify!($c),)*
                    $(Func3::$m => stringify!($mc),)*
                    $(Func3::$s => stringify!($sc),)*
                    $(Func3::$x => stringify!($xc),)*
                }
            }

            /// The interface whose section defines the function; `None` for the common ones.
            /// Scheduled Execution counts as Co-Simulation's (this layer offers neither it nor
            /// its one function).
            pub const fn section(self) -> Option<Interface> {
                match self {
                    $(Func3::$m => Some(Interface::ModelExchange),)*
                    $(Func3::$s => Some(Interface::CoSimulation),)*
                    $(Func3::$x => Some(Interface::CoSimulation),)*
                    _ => None,
                }
            }
        }
    };
}

fmi2_abi::with_fmi3_functions!(fmi3_function_enum);

use Func3 as F;
use State as S;

/// Every state but fatal.
const ANY_BUT_FATAL: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::Terminated,
    S::Error,
    S::EventMode,
    S::ContinuousTimeMode,
]);
/// The getters: also in Instantiated (section 2.3 lists "get variable start values" there,
/// although its list of allowed calls does not), and after an error, which FMI 3.0 answers
/// as Terminated.
const GETTERS: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::Terminated,
    S::Error,
    S::EventMode,
    S::ContinuousTimeMode,
]);
/// fmi3SetFloat64: continuous inputs also in Continuous-Time Mode.
const SET_FLOAT: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::EventMode,
    S::ContinuousTimeMode,
]);
/// The setters of discrete types: at events (Model Exchange) and between steps.
const SET_DISCRETE: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::EventMode,
]);
/// The FMU-state functions: in every state but fatal, once instantiated.
const FMU_STATE: u16 = ANY_BUT_FATAL;
/// Model Exchange's vectors (states, derivatives, event indicators).
const ME_VECTORS: u16 = mask(&[
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::Terminated,
    S::Error,
]);

/// The states each function may be called in.
pub const fn states_of(f: Func3) -> u16 {
    match f {
        F::FreeInstance => mask(&State::ALL),
        F::SetDebugLogging | F::Reset => ANY_BUT_FATAL,
        F::EnterInitializationMode => mask(&[S::Instantiated]),
        F::ExitInitializationMode => mask(&[S::InitializationMode]),
        F::EnterEventMode => mask(&[S::ContinuousTimeMode]),
        F::Terminate => mask(&[
            S::StepComplete,
            S::StepFailed,
            S::EventMode,
            S::ContinuousTimeMode,
        ]),
        F::GetFloat32
        | F::GetFloat64
        | F::GetInt8
        | F::GetUInt8
        | F::GetInt16
        | F::GetUInt16
        | F::GetInt32
        | F::GetUInt32
        | F::GetInt64
        | F::GetUInt64
        | F::GetBoolean
        | F::GetString
        | F::GetBinary => GETTERS,
        // Not in Instantiated (section 2.3).
        F::GetDirectionalDerivative | F::GetAdjointDerivative => mask(&[
            S::InitializationMode,
            S::StepComplete,
            S::StepFailed,
            S::Terminated,
            S::Error,
            S::EventMode,
            S::ContinuousTimeMode,
        ]),
        F::SetFloat32 | F::SetFloat64 => SET_FLOAT,
        F::SetInt8
        | F::SetUInt8
        | F::SetInt16
        | F::SetUInt16
        | F::SetInt32
        | F::SetUInt32
        | F::SetInt64
        | F::SetUInt64
        | F::SetBoolean
        | F::SetString
        | F::SetBinary => SET_DISCRETE,
        F::GetFMUState
        | F::SetFMUState
        | F::FreeFMUState
        | F::SerializedFMUStateSize
        | F::SerializeFMUState
        | F::DeserializeFMUState => FMU_STATE,
        // Clocks, dependencies, configuration mode: not offered; refused with a reason in
        // every state an instance can be called in.
        F::GetClock
        | F::SetClock
        | F::GetIntervalDecimal
        | F::GetIntervalFraction
        | F::GetShiftDecimal
        | F::GetShiftFraction
        | F::SetIntervalDecimal
        | F::SetIntervalFraction
        | F::SetShiftDecimal
        | F::SetShiftFraction
        | F::GetNumberOfVariableDependencies
        | F::GetVariableDependencies
        | F::EnterConfigurationMode
        | F::ExitConfigurationMode
        | F::EvaluateDiscreteStates
        | F::ActivateModelPartition => ANY_BUT_FATAL,
        F::UpdateDiscreteStates | F::EnterContinuousTimeMode => mask(&[S::EventMode]),
        F::CompletedIntegratorStep | F::SetContinuousStates => mask(&[S::ContinuousTimeMode]),
        // Continuous-Time Mode is the only state that lists it (section 3.2).
        F::SetTime => mask(&[S::ContinuousTimeMode]),
        F::GetContinuousStateDerivatives | F::GetEventIndicators | F::GetContinuousStates => {
            ME_VECTORS
        }
        F::GetNominalsOfContinuousStates => mask(&[
            S::InitializationMode,
            S::EventMode,
            S::ContinuousTimeMode,
            S::Terminated,
            S::Error,
        ]),
        F::GetNumberOfEventIndicators | F::GetNumberOfContinuousStates => ANY_BUT_FATAL,
        // Only with Event Mode, which this layer's Co-Simulation does not have.
        F::EnterStepMode => 0,
        F::GetOutputDerivatives => mask(&[S::StepComplete, S::StepFailed, S::Terminated, S::Error]),
        F::DoStep => mask(&[S::StepComplete]),
    }
}

/// The interface a function may be called on: `None` for the common functions. fmi3EnterEventMode
/// and fmi3UpdateDiscreteStates are common in FMI 3.0, but without Event Mode in Co-Simulation
/// they are Model Exchange's here.
pub const fn interface_of(f: Func3) -> Option<Interface> {
    match f {
        F::EnterEventMode | F::UpdateDiscreteStates => Some(Interface::ModelExchange),
        _ => f.section(),
    }
}

/// Whether `f` may be called in state `s` of an instance of interface `i`.
pub const fn allowed(f: Func3, s: State, i: Interface) -> bool {
    let ours = match interface_of(f) {
        None => true,
        Some(Interface::CoSimulation) => matches!(i, Interface::CoSimulation),
        Some(Interface::ModelExchange) => matches!(i, Interface::ModelExchange),
    };
    ours && states_of(f) & s.bit() != 0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The FMI 3.0 call table, written out from the standard's text (sections 2.3, 3.2, 4.2) in
    /// its own names: I Instantiated, IM Initialization Mode, SM Step Mode, EM Event Mode, CT
    /// Continuous-Time Mode, T Terminated; E is Terminated after an error (the layer's error
    /// state) and SF Step Mode after a step whose model asked to terminate. For each function:
    /// where a Co-Simulation and where a Model Exchange instance may call it.
    const TABLE: &[(&str, &str, &str)] = &[
        ("fmi3FreeInstance", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3SetDebugLogging", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3Reset", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3GetFMUState", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3SetFMUState", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3FreeFMUState", "I IM SM SF T E", "I IM EM CT T E"),
        (
            "fmi3SerializedFMUStateSize",
            "I IM SM SF T E",
            "I IM EM CT T E",
        ),
        ("fmi3SerializeFMUState", "I IM SM SF T E", "I IM EM CT T E"),
        (
            "fmi3DeserializeFMUState",
            "I IM SM SF T E",
            "I IM EM CT T E",
        ),
        ("fmi3EnterInitializationMode", "I", "I"),
        ("fmi3ExitInitializationMode", "IM", "IM"),
        ("fmi3EnterEventMode", "", "CT"),
        ("fmi3Terminate", "SM SF", "EM CT"),
        ("fmi3GetFloat64", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3GetInt32", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3GetBoolean", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3GetString", "I IM SM SF T E", "I IM EM CT T E"),
        ("fmi3SetFloat64", "I IM SM", "I IM EM CT"),
        ("fmi3SetInt32", "I IM SM", "I IM EM"),
        ("fmi3SetBoolean", "I IM SM", "I IM EM"),
        ("fmi3SetString", "I IM SM", "I IM EM"),
        (
            "fmi3GetDirectionalDerivative",
            "IM SM SF T E",
            "IM EM CT T E",
        ),
        ("fmi3UpdateDiscreteStates", "", "EM"),
        ("fmi3EnterContinuousTimeMode", "", "EM"),
        ("fmi3CompletedIntegratorStep", "", "CT"),
        ("fmi3SetTime", "", "CT"),
        ("fmi3SetContinuousStates", "", "CT"),
        ("fmi3GetContinuousStateDerivatives", "", "IM EM CT T E"),
        ("fmi3GetEventIndicators", "", "IM EM CT T E"),
        ("fmi3GetContinuousStates", "", "IM EM CT T E"),
        ("fmi3GetNominalsOfContinuousStates", "", "IM EM CT T E"),
        ("fmi3GetNumberOfContinuousStates", "", "I IM EM CT T E"),
        ("fmi3GetNumberOfEventIndicators", "", "I IM EM CT T E"),
        ("fmi3EnterStepMode", "", ""),
        ("fmi3GetOutputDerivatives", "SM SF T E", ""),
        ("fmi3DoStep", "SM", ""),
    ];

    fn named(s: State, i: Interface) -> Option<&'static str> {
        Some(match (s, i) {
            (S::Instantiated, _) => "I",
            (S::InitializationMode, _) => "IM",
            (S::StepComplete, Interface::CoSimulation) => "SM",
            (S::StepFailed, Interface::CoSimulation) => "SF",
            (S::EventMode, Interface::ModelExchange) => "EM",
            (S::ContinuousTimeMode, Interface::ModelExchange) => "CT",
            (S::Terminated, _) => "T",
            (S::Error, _) => "E",
            _ => return None,
        })
    }

    #[test]
    fn the_state_table_is_the_standards_cell_by_cell() {
        let mut cells = 0;
        for &(name, cs, me) in TABLE {
            let f = Func3::ALL
                .into_iter()
                .find(|f| f.c_name() == name)
                .unwrap_or_else(|| panic!("{name} is not a function of the list"));
            for (i, want) in [
                (Interface::CoSimulation, cs),
                (Interface::ModelExchange, me),
            ] {
                for s in State::ALL {
                    let Some(n) = named(s, i) else { continue };
                    let expected = want.split(' ').any(|w| w == n);
                    assert_eq!(allowed(f, s, i), expected, "{name} in {n} ({i:?})");
                    cells += 1;
                }
                // Fatal: nothing but freeing the memory.
                assert_eq!(allowed(f, S::Fatal, i), f == Func3::FreeInstance, "{name}");
            }
        }
        assert_eq!(cells, TABLE.len() * 12);
    }

    /// fmi3EnterEventMode and fmi3UpdateDiscreteStates are common functions in FMI 3.0, but with
    /// no Event Mode in Co-Simulation they are Model Exchange's here: a Co-Simulation instance is
    /// told so, whatever its state, rather than that its state does not allow them.
    #[test]
    fn event_mode_is_model_exchanges_here() {
        for f in [Func3::EnterEventMode, Func3::UpdateDiscreteStates] {
            assert_eq!(f.section(), None, "{f:?}");
            assert_eq!(interface_of(f), Some(Interface::ModelExchange), "{f:?}");
        }
        assert_eq!(interface_of(Func3::DoStep), Some(Interface::CoSimulation));
        assert_eq!(interface_of(Func3::GetFloat64), None);
    }

    /// The functions of features the FMU does not offer are refused by their bodies, in every
    /// state of their interface (where the table above does not list them): the other number
    /// types, binaries and clocks follow the getters and setters of their kind.
    #[test]
    fn every_function_is_in_the_table_or_refused_by_its_body() {
        let refused_by_body = [
            "Float32",
            "Int8",
            "UInt8",
            "Int16",
            "UInt16",
            "UInt32",
            "Int64",
            "UInt64",
            "Binary",
            "Clock",
            "Interval",
            "Shift",
            "VariableDependencies",
            "Adjoint",
            "Configuration",
            "EvaluateDiscreteStates",
            "ActivateModelPartition",
        ];
        for f in Func3::ALL {
            let n = f.c_name();
            let listed = TABLE.iter().any(|(t, _, _)| *t == n);
            let refused = refused_by_body.iter().any(|r| n.contains(r));
            assert!(
                listed != refused,
                "{n}: listed {listed}, refused by its body {refused}"
            );
        }
    }
}
