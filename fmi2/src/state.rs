//! The FMI 2.0 Co-Simulation state machine as data (FMI 2.0.x section 4.2.4, the call table).
//!
//! Each function has a mask of the states it may be called in; [`allowed`] checks it on entry.

use serde::{Deserialize, Serialize};

/// The states of a Co-Simulation slave.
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
}

impl State {
    /// Every state, in the order of the standard's table (instantiated … fatal).
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    const fn bit(self) -> u16 {
        1 << (self as u8)
    }
}

macro_rules! functions_with_an_instance {
    (global { $($global:tt)* }
     instance { $($f:ident $c:ident $t:ident $r:ident ($($a:tt)*) -> $ret:ty;)* }) => {
        /// Every FMI 2.0 Co-Simulation function that takes an instance (from the one list in
        /// `fmi2-abi`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Func {
            $(#[doc = concat!("`", stringify!($c), "`")] $f,)*
        }

        impl Func {
            /// Every function, for exhaustive tests.
            pub const ALL: [Func; [$(stringify!($f)),*].len()] = [$(Func::$f),*];

            /// The C name, for log messages.
            pub fn c_name(self) -> &'static str {
                match self {
                    $(Func::$f => stringify!($c),)*
                }
            }
        }
    };
}

fmi2_abi::with_functions!(functions_with_an_instance);

use State as S;

const fn mask(states: &[State]) -> u16 {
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
]);
const GETTERS: u16 = mask(&[
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::StepCanceled,
    S::Terminated,
    S::Error,
]);
const SETTERS: u16 = mask(&[S::Instantiated, S::InitializationMode, S::StepComplete]);
const FMU_STATE: u16 = mask(&[
    S::Instantiated,
    S::InitializationMode,
    S::StepComplete,
    S::StepFailed,
    S::StepCanceled,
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
        Func::Terminate => mask(&[S::StepComplete, S::StepFailed]),
        Func::Reset => FMU_STATE,
        Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => GETTERS,
        Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => SETTERS,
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
    }
}

/// Whether `f` may be called in `s`.
pub const fn allowed(f: Func, s: State) -> bool {
    states_of(f) & s.bit() != 0
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL_STATES: [State; 9] = State::ALL;

    #[test]
    fn fatal_allows_only_free() {
        for f in Func::ALL {
            assert_eq!(allowed(f, S::Fatal), f == Func::FreeInstance, "{f:?}");
        }
    }

    #[test]
    fn do_step_only_when_step_complete() {
        for s in ALL_STATES {
            assert_eq!(allowed(Func::DoStep, s), s == S::StepComplete, "{s:?}");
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
