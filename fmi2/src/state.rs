//! The FMI 2.0 state machines of Co-Simulation and Model Exchange as data (FMI 2.0.x section 4.2.4
//! and section 3.2.3, the call tables).
//!
//! Each function has a mask of the states it may be called in, and an [`Interface`] (common,
//! Co-Simulation only, Model Exchange only); [`allowed`] checks both on entry. The two machines
//! share instantiated, initialization mode, terminated, error and fatal; stepComplete and the other
//! step states are Co-Simulation's, event mode and continuous-time mode Model Exchange's, so a mask
//! over the union of the states serves both.

use serde::{Deserialize, Serialize};

/// The states of an instance: a Co-Simulation slave or a Model Exchange model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[repr(u8)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 0,
    /// After fmi2EnterInitializationMode.
    InitializationMode = 1,
    /// Initialized, ready for fmi2DoStep.
    StepComplete = 2,
    /// An asynchronous step is running (never entered: canRunAsynchronuously = false).
    StepInProgress = 3,
    /// fmi2DoStep returned fmi2Discard.
    StepFailed = 4,
    /// An asynchronous step was cancelled (never entered).
    StepCanceled = 5,
    /// After fmi2Terminate.
    Terminated = 6,
    /// A function returned fmi2Error.
    Error = 7,
    /// A function returned fmi2Fatal.
    Fatal = 8,
    /// Model Exchange: after fmi2ExitInitializationMode or fmi2EnterEventMode.
    EventMode = 9,
    /// Model Exchange: after fmi2EnterContinuousTimeMode, while a solver integrates.
    ContinuousTimeMode = 10,
}

/// Which interface an instance was instantiated for (fmi2Instantiate's `fmuType`), and which
/// interface a function belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interface {
    /// FMI for Co-Simulation.
    CoSimulation,
    /// FMI for Model Exchange.
    ModelExchange,
}

impl State {
    /// Every state: those of the Co-Simulation table (instantiated … fatal), then Model Exchange's
    /// own two.
    pub const ALL: [State; 11] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ];

    pub(crate) const fn bit(self) -> u16 {
        1 << (self as u8)
    }
}

/// The standard an instance was instantiated through, and a function belongs to: one binary
/// serves both, and an instance answers only its own standard's functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Version {
    /// FMI 2.0 (fmi2Instantiate).
    Fmi2,
    /// FMI 3.0 (fmi3InstantiateCoSimulation, fmi3InstantiateModelExchange).
    Fmi3,
}

impl std::fmt::Display for Version {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Version::Fmi2 => "FMI 2.0",
            Version::Fmi3 => "FMI 3.0",
        })
    }
}

/// A call of the host as the boundary checks and logs it: a function of one standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// An FMI 2.0 function.
    Fmi2(Func),
    /// An FMI 3.0 function.
    Fmi3(crate::fmi3::Func3),
}

impl From<Func> for Call {
    fn from(f: Func) -> Self {
        Call::Fmi2(f)
    }
}

impl Call {
    /// The C name, for log messages.
    pub fn c_name(self) -> &'static str {
        match self {
            Call::Fmi2(f) => f.c_name(),
            Call::Fmi3(f) => f.c_name(),
        }
    }

    /// The standard of the function.
    pub fn version(self) -> Version {
        match self {
            Call::Fmi2(_) => Version::Fmi2,
            Call::Fmi3(_) => Version::Fmi3,
        }
    }

    /// Whether the function frees the instance (which then keeps no error state).
    pub fn is_free(self) -> bool {
        matches!(
            self,
            Call::Fmi2(Func::FreeInstance) | Call::Fmi3(crate::fmi3::Func3::FreeInstance)
        )
    }

    /// The interface the function belongs to; `None` for a common function.
    pub fn interface(self) -> Option<Interface> {
        match self {
            Call::Fmi2(f) => interface_of(f),
            Call::Fmi3(f) => crate::fmi3::interface_of(f),
        }
    }

    /// Whether the function may be called in state `s` of an instance of interface `i`.
    pub fn allowed(self, s: State, i: Interface) -> bool {
        match self {
            Call::Fmi2(f) => allowed(f, s, i),
            Call::Fmi3(f) => crate::fmi3::allowed(f, s, i),
        }
    }
}

macro_rules! functions_with_an_instance {
    (global { $($global:tt)* }
     instance { $($f:ident $c:ident $t:ident $r:ident ($($a:tt)*) -> $ret:ty;)* }
     model_exchange { $($m:ident $mc:ident $mt:ident $mr:ident ($($ma:tt)*) -> $mret:ty;)* }) => {
        /// Every FMI 2.0 function that takes an instance (from the one list in `fmi2-abi`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Func {
            $(#[doc = concat!("`", stringify!($c), "`")] $f,)*
            $(#[doc = concat!("`", stringify!($mc), "`")] $m,)*
        }

        impl Func {
            /// Every function, for exhaustive tests.
            pub const ALL: [Func; [$(stringify!($f),)* $(stringify!($m)),*].len()] =
                [$(Func::$f,)* $(Func::$m),*];

            /// The C name, for log messages.
            pub fn c_name(self) -> &'static str {
                match self {
                    $(Func::$f => stringify!($c),)*
                    $(Func::$m => stringify!($mc),)*
                }
            }

            /// Whether the function is one of Model Exchange's own ten.
            pub const fn is_model_exchange(self) -> bool {
                matches!(self, $(Func::$m)|*)
            }
        }
    };
}

fmi2_abi::with_functions!(functions_with_an_instance);

use State as S;

pub(crate) const fn mask(states: &[State]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

/// Everything but fatal: where Reset, FreeInstance, SetDebugLogging and the FMU-state functions may go.
const ANY_BUT_FATAL: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
    S::EventMode,
    S::ContinuousTimeMode,
]);
const GETTERS: u16 = mask(&[
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
    S::EventMode,
    S::ContinuousTimeMode,
]);
/// fmi2SetReal: Model Exchange also sets continuous inputs in continuous-time mode.
const SET_REAL: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::EventMode,
    S::ContinuousTimeMode,
]);
/// fmi2SetInteger, fmi2SetBoolean, fmi2SetString: discrete values change at events only.
const SETTERS: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::EventMode,
]);
const FMU_STATE: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
    S::EventMode,
    S::ContinuousTimeMode,
]);
/// The getters of Model Exchange's own vectors. fmi2GetDerivatives is also allowed in
/// initialization mode: FMI 2.0.1 added it there with fmi2GetEventIndicators and
/// fmi2GetContinuousStates (fmi-standard#288, #301), as the initial derivatives are initial
/// unknowns.
const ME_VECTORS: u16 = mask(&[
    S::InitializationMode,
    S::EventMode,
    S::ContinuousTimeMode,
    S::Terminated,
    S::Error,
]);
const STATUS: u16 = mask(&[
    S::StepComplete,
    S::StepInProgress,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
]);

/// The states each function may be called in.
pub const fn states_of(f: Func) -> u16 {
    match f {
        Func::SetDebugLogging => ANY_BUT_FATAL,
        // The standard does not list fatal; we accept a free there too, so that a host can always
        // release the memory of an instance.
        Func::FreeInstance => mask(&State::ALL),
        Func::SetupExperiment | Func::EnterInitializationMode => mask(&[S::Instantiated]),
        Func::ExitInitializationMode => mask(&[S::InitializationMode]),
        Func::Terminate => mask(&[
            S::StepComplete,
            S::StepFailed,
            S::EventMode,
            S::ContinuousTimeMode,
        ]),
        Func::Reset => FMU_STATE,
        Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => GETTERS,
        Func::SetReal => SET_REAL,
        Func::SetInteger | Func::SetBoolean | Func::SetString => SETTERS,
        Func::GetFMUstate
        | Func::SetFMUstate
        | Func::FreeFMUstate
        | Func::SerializedFMUstateSize
        | Func::SerializeFMUstate
        | Func::DeSerializeFMUstate => FMU_STATE,
        Func::GetDirectionalDerivative => GETTERS,
        Func::SetRealInputDerivatives => SETTERS,
        Func::GetRealOutputDerivatives => mask(&[
            S::StepComplete,
            S::StepFailed,
            S::StepCanceled,
            S::Terminated,
            S::Error,
        ]),
        Func::DoStep => mask(&[S::StepComplete]),
        Func::CancelStep => mask(&[S::StepInProgress]),
        Func::GetStatus
        | Func::GetRealStatus
        | Func::GetIntegerStatus
        | Func::GetBooleanStatus
        | Func::GetStringStatus => STATUS,
        Func::EnterEventMode | Func::SetTime => mask(&[S::EventMode, S::ContinuousTimeMode]),
        Func::NewDiscreteStates | Func::EnterContinuousTimeMode => mask(&[S::EventMode]),
        Func::CompletedIntegratorStep | Func::SetContinuousStates => mask(&[S::ContinuousTimeMode]),
        Func::GetEventIndicators | Func::GetContinuousStates | Func::GetDerivatives => ME_VECTORS,
        Func::GetNominalsOfContinuousStates => mask(&[
            S::Instantiated,
            S::EventMode,
            S::ContinuousTimeMode,
            S::Terminated,
            S::Error,
        ]),
    }
}

/// The interface a function belongs to: `None` for the common functions (section 2.1), which
/// both interfaces have.
pub const fn interface_of(f: Func) -> Option<Interface> {
    if f.is_model_exchange() {
        return Some(Interface::ModelExchange);
    }
    match f {
        Func::SetRealInputDerivatives
        | Func::GetRealOutputDerivatives
        | Func::DoStep
        | Func::CancelStep
        | Func::GetStatus
        | Func::GetRealStatus
        | Func::GetIntegerStatus
        | Func::GetBooleanStatus
        | Func::GetStringStatus => Some(Interface::CoSimulation),
        _ => None,
    }
}

/// Whether `f` may be called in state `s` of an instance of interface `i`.
pub const fn allowed(f: Func, s: State, i: Interface) -> bool {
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

    const ALL_STATES: [State; 11] = State::ALL;
    const CS: Interface = Interface::CoSimulation;
    const ME: Interface = Interface::ModelExchange;

    fn allowed(f: Func, s: State) -> bool {
        super::allowed(f, s, CS)
    }

    #[test]
    fn fatal_allows_only_free() {
        for i in [CS, ME] {
            for f in Func::ALL {
                assert_eq!(
                    super::allowed(f, S::Fatal, i),
                    f == Func::FreeInstance,
                    "{f:?}"
                );
            }
        }
    }

    #[test]
    fn do_step_only_when_step_complete() {
        for s in ALL_STATES {
            assert_eq!(allowed(Func::DoStep, s), s == S::StepComplete, "{s:?}");
            assert!(!super::allowed(Func::DoStep, s, ME), "{s:?}");
        }
    }

    #[test]
    fn initialization_sequence() {
        assert!(allowed(Func::SetupExperiment, S::Instantiated));
        assert!(!allowed(Func::SetupExperiment, S::InitializationMode));
        assert!(allowed(Func::EnterInitializationMode, S::Instantiated));
        assert!(!allowed(Func::EnterInitializationMode, S::StepComplete));
        assert!(allowed(Func::ExitInitializationMode, S::InitializationMode));
        assert!(!allowed(Func::ExitInitializationMode, S::Instantiated));
        assert!(!allowed(Func::GetReal, S::Instantiated));
        assert!(allowed(Func::GetReal, S::InitializationMode));
        assert!(allowed(Func::GetReal, S::Error));
        assert!(!allowed(Func::SetReal, S::Terminated));
        assert!(allowed(Func::Terminate, S::StepFailed));
        assert!(!allowed(Func::Terminate, S::Instantiated));
        assert!(allowed(Func::Reset, S::Error));
        assert!(!allowed(Func::CancelStep, S::StepComplete));
    }

    #[test]
    fn every_function_has_a_state_and_c_name() {
        for f in Func::ALL {
            assert!(states_of(f) != 0, "{f:?}");
            assert!(f.c_name().starts_with("fmi2"));
        }
    }
}
