//! The FMI 2.0 functions, Co-Simulation and Model Exchange, listed once.
//!
//! [`with_functions!`] hands the list to a macro of the caller's. Everything in this workspace that
//! needs "every FMI 2.0 CS function" expands it: the export layer's `extern "C"` definitions and their
//! compile-time signature checks, the state table's `Func` enum, the master's and the test host's
//! loader ([`Functions`], feature `load`) and the fuzz targets' declarations. Adding or renaming a
//! function is one edit here.
//!
//! Each entry reads `Short cName cTYPE rust_name (argument: Type, ...) -> Return;`:
//! - `Short`: the name without the `fmi2` prefix (the variant of the state table's `Func`);
//! - `cName`: the exported C symbol; `cTYPE`: its function-pointer type in the bindgen bindings of the
//!   official headers (`fmi_sys::fmi2`), so a definition can be checked against the header;
//! - `rust_name`: the export layer's generic function that implements it;
//! - the arguments with the header's types (as `$crate::sys` paths) and the return type.
//!
//! The entries come in three groups: `global { ... }` (the functions without an instance:
//! fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate), `instance { ... }` (the common and the
//! Co-Simulation functions whose first argument is an `fmi2Component`, in the order of the
//! standard's section 4 and its call table) and `model_exchange { ... }` (the ten functions of
//! Model Exchange, section 3.2, in the order of its call table). [`with_function_groups!`] hands
//! the same list over with the Co-Simulation functions in a group of their own. Every FMU of the layer exports all
//! three groups (the standard asks for the functions of each interface an FMU declares; an extra
//! export is harmless), while a host may find only the first two in a Co-Simulation-only FMU.
#![deny(unsafe_code)]

pub use fmi_sys::fmi2 as sys;
pub use fmi_sys::fmi3 as sys3;

mod fmi3;
pub use fmi3::FMI3_NAMES;

/// Invoke `$callback! { extra global { entries } instance { entries } model_exchange { entries } }`
/// with every FMI 2.0 function. See the crate documentation for the form of an entry. The callback is a macro name, or
/// a path in brackets (`[$crate::some_macro]`); any tokens after it are passed on in front of the
/// list (for example a type the callback needs).
#[macro_export]
macro_rules! with_functions {
    ($callback:ident $($extra:tt)*) => {
        $crate::with_functions! { [$callback] $($extra)* }
    };
    ([$($callback:tt)*] $($extra:tt)*) => {
        $crate::with_function_groups! { [$crate::__merge_groups] [$($callback)*] [$($extra)*] }
    };
}

/// Implementation detail of [`with_functions!`]: the Co-Simulation group joined to the common one.
#[doc(hidden)]
#[macro_export]
macro_rules! __merge_groups {
    ([$($callback:tt)*] [$($extra:tt)*]
     global { $($g:tt)* } instance { $($i:tt)* } co_simulation { $($c:tt)* }
     model_exchange { $($m:tt)* }) => {
        $($callback)*! { $($extra)* global { $($g)* } instance { $($i)* $($c)* } model_exchange { $($m)* } }
    };
}

/// As [`with_functions!`], with the functions in four groups: `global`, `instance` (the common
/// functions that take an instance, FMI 2.0 section 2.1), `co_simulation` (the nine of section 4
/// only a Co-Simulation FMU exports) and `model_exchange`. A host that loads a Model-Exchange-only
/// FMU resolves the first two and the last.
#[macro_export]
macro_rules! with_function_groups {
    ($callback:ident $($extra:tt)*) => {
        $crate::with_function_groups! { [$callback] $($extra)* }
    };
    ([$($callback:tt)*] $($extra:tt)*) => {
        $($callback)*! {
            $($extra)*
            global {
                GetTypesPlatform fmi2GetTypesPlatform fmi2GetTypesPlatformTYPE get_types_platform
                    () -> *const ::std::ffi::c_char;
                GetVersion fmi2GetVersion fmi2GetVersionTYPE get_version
                    () -> *const ::std::ffi::c_char;
                Instantiate fmi2Instantiate fmi2InstantiateTYPE instantiate
                    (instance_name: $crate::sys::fmi2String, fmu_type: $crate::sys::fmi2Type,
                     fmu_guid: $crate::sys::fmi2String, resource_location: $crate::sys::fmi2String,
                     functions: *const $crate::sys::fmi2CallbackFunctions,
                     visible: $crate::sys::fmi2Boolean, logging_on: $crate::sys::fmi2Boolean)
                    -> $crate::sys::fmi2Component;
            }
            instance {
                SetDebugLogging fmi2SetDebugLogging fmi2SetDebugLoggingTYPE set_debug_logging
                    (c: $crate::sys::fmi2Component, logging_on: $crate::sys::fmi2Boolean,
                     n_categories: usize, categories: *const $crate::sys::fmi2String)
                    -> $crate::sys::fmi2Status;
                FreeInstance fmi2FreeInstance fmi2FreeInstanceTYPE free_instance
                    (c: $crate::sys::fmi2Component) -> ();
                SetupExperiment fmi2SetupExperiment fmi2SetupExperimentTYPE setup_experiment
                    (c: $crate::sys::fmi2Component, tolerance_defined: $crate::sys::fmi2Boolean,
                     tolerance: $crate::sys::fmi2Real, start_time: $crate::sys::fmi2Real,
                     stop_time_defined: $crate::sys::fmi2Boolean, stop_time: $crate::sys::fmi2Real)
                    -> $crate::sys::fmi2Status;
                EnterInitializationMode fmi2EnterInitializationMode fmi2EnterInitializationModeTYPE
                    enter_initialization_mode (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status;
                ExitInitializationMode fmi2ExitInitializationMode fmi2ExitInitializationModeTYPE
                    exit_initialization_mode (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status;
                Terminate fmi2Terminate fmi2TerminateTYPE terminate
                    (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status;
                Reset fmi2Reset fmi2ResetTYPE reset
                    (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status;
                GetReal fmi2GetReal fmi2GetRealTYPE get_real
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     value: *mut $crate::sys::fmi2Real) -> $crate::sys::fmi2Status;
                GetInteger fmi2GetInteger fmi2GetIntegerTYPE get_integer
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     value: *mut $crate::sys::fmi2Integer) -> $crate::sys::fmi2Status;
                GetBoolean fmi2GetBoolean fmi2GetBooleanTYPE get_boolean
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     value: *mut $crate::sys::fmi2Boolean) -> $crate::sys::fmi2Status;
                GetString fmi2GetString fmi2GetStringTYPE get_string
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     value: *mut $crate::sys::fmi2String) -> $crate::sys::fmi2Status;
                SetReal fmi2SetReal fmi2SetRealTYPE set_real
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     value: *const $crate::sys::fmi2Real) -> $crate::sys::fmi2Status;
                SetInteger fmi2SetInteger fmi2SetIntegerTYPE set_integer
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     value: *const $crate::sys::fmi2Integer) -> $crate::sys::fmi2Status;
                SetBoolean fmi2SetBoolean fmi2SetBooleanTYPE set_boolean
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     value: *const $crate::sys::fmi2Boolean) -> $crate::sys::fmi2Status;
                SetString fmi2SetString fmi2SetStringTYPE set_string
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     value: *const $crate::sys::fmi2String) -> $crate::sys::fmi2Status;
                GetFMUstate fmi2GetFMUstate fmi2GetFMUstateTYPE get_fmu_state
                    (c: $crate::sys::fmi2Component, state: *mut $crate::sys::fmi2FMUstate)
                    -> $crate::sys::fmi2Status;
                SetFMUstate fmi2SetFMUstate fmi2SetFMUstateTYPE set_fmu_state
                    (c: $crate::sys::fmi2Component, state: $crate::sys::fmi2FMUstate)
                    -> $crate::sys::fmi2Status;
                FreeFMUstate fmi2FreeFMUstate fmi2FreeFMUstateTYPE free_fmu_state
                    (c: $crate::sys::fmi2Component, state: *mut $crate::sys::fmi2FMUstate)
                    -> $crate::sys::fmi2Status;
                SerializedFMUstateSize fmi2SerializedFMUstateSize fmi2SerializedFMUstateSizeTYPE
                    serialized_fmu_state_size
                    (c: $crate::sys::fmi2Component, state: $crate::sys::fmi2FMUstate, size: *mut usize)
                    -> $crate::sys::fmi2Status;
                SerializeFMUstate fmi2SerializeFMUstate fmi2SerializeFMUstateTYPE serialize_fmu_state
                    (c: $crate::sys::fmi2Component, state: $crate::sys::fmi2FMUstate,
                     bytes: *mut $crate::sys::fmi2Byte, size: usize) -> $crate::sys::fmi2Status;
                DeSerializeFMUstate fmi2DeSerializeFMUstate fmi2DeSerializeFMUstateTYPE
                    deserialize_fmu_state
                    (c: $crate::sys::fmi2Component, bytes: *const $crate::sys::fmi2Byte, size: usize,
                     state: *mut $crate::sys::fmi2FMUstate) -> $crate::sys::fmi2Status;
                GetDirectionalDerivative fmi2GetDirectionalDerivative fmi2GetDirectionalDerivativeTYPE
                    get_directional_derivative
                    (c: $crate::sys::fmi2Component, unknowns: *const $crate::sys::fmi2ValueReference,
                     n_unknowns: usize, knowns: *const $crate::sys::fmi2ValueReference, n_knowns: usize,
                     d_known: *const $crate::sys::fmi2Real, d_unknown: *mut $crate::sys::fmi2Real)
                    -> $crate::sys::fmi2Status;
            }
            co_simulation {
                SetRealInputDerivatives fmi2SetRealInputDerivatives fmi2SetRealInputDerivativesTYPE
                    set_real_input_derivatives
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     order: *const $crate::sys::fmi2Integer, value: *const $crate::sys::fmi2Real)
                    -> $crate::sys::fmi2Status;
                GetRealOutputDerivatives fmi2GetRealOutputDerivatives fmi2GetRealOutputDerivativesTYPE
                    get_real_output_derivatives
                    (c: $crate::sys::fmi2Component, vr: *const $crate::sys::fmi2ValueReference, n: usize,
                     order: *const $crate::sys::fmi2Integer, value: *mut $crate::sys::fmi2Real)
                    -> $crate::sys::fmi2Status;
                DoStep fmi2DoStep fmi2DoStepTYPE do_step
                    (c: $crate::sys::fmi2Component, current_time: $crate::sys::fmi2Real,
                     step_size: $crate::sys::fmi2Real, no_set_prior_state: $crate::sys::fmi2Boolean)
                    -> $crate::sys::fmi2Status;
                CancelStep fmi2CancelStep fmi2CancelStepTYPE cancel_step
                    (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status;
                GetStatus fmi2GetStatus fmi2GetStatusTYPE get_status
                    (c: $crate::sys::fmi2Component, kind: $crate::sys::fmi2StatusKind,
                     value: *mut $crate::sys::fmi2Status) -> $crate::sys::fmi2Status;
                GetRealStatus fmi2GetRealStatus fmi2GetRealStatusTYPE get_real_status
                    (c: $crate::sys::fmi2Component, kind: $crate::sys::fmi2StatusKind,
                     value: *mut $crate::sys::fmi2Real) -> $crate::sys::fmi2Status;
                GetIntegerStatus fmi2GetIntegerStatus fmi2GetIntegerStatusTYPE get_integer_status
                    (c: $crate::sys::fmi2Component, kind: $crate::sys::fmi2StatusKind,
                     value: *mut $crate::sys::fmi2Integer) -> $crate::sys::fmi2Status;
                GetBooleanStatus fmi2GetBooleanStatus fmi2GetBooleanStatusTYPE get_boolean_status
                    (c: $crate::sys::fmi2Component, kind: $crate::sys::fmi2StatusKind,
                     value: *mut $crate::sys::fmi2Boolean) -> $crate::sys::fmi2Status;
                GetStringStatus fmi2GetStringStatus fmi2GetStringStatusTYPE get_string_status
                    (c: $crate::sys::fmi2Component, kind: $crate::sys::fmi2StatusKind,
                     value: *mut $crate::sys::fmi2String) -> $crate::sys::fmi2Status;
            }
            model_exchange {
                EnterEventMode fmi2EnterEventMode fmi2EnterEventModeTYPE enter_event_mode
                    (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status;
                NewDiscreteStates fmi2NewDiscreteStates fmi2NewDiscreteStatesTYPE new_discrete_states
                    (c: $crate::sys::fmi2Component, event_info: *mut $crate::sys::fmi2EventInfo)
                    -> $crate::sys::fmi2Status;
                EnterContinuousTimeMode fmi2EnterContinuousTimeMode fmi2EnterContinuousTimeModeTYPE
                    enter_continuous_time_mode (c: $crate::sys::fmi2Component) -> $crate::sys::fmi2Status;
                CompletedIntegratorStep fmi2CompletedIntegratorStep fmi2CompletedIntegratorStepTYPE
                    completed_integrator_step
                    (c: $crate::sys::fmi2Component, no_set_prior_state: $crate::sys::fmi2Boolean,
                     enter_event_mode: *mut $crate::sys::fmi2Boolean,
                     terminate_simulation: *mut $crate::sys::fmi2Boolean) -> $crate::sys::fmi2Status;
                SetTime fmi2SetTime fmi2SetTimeTYPE set_time
                    (c: $crate::sys::fmi2Component, time: $crate::sys::fmi2Real) -> $crate::sys::fmi2Status;
                SetContinuousStates fmi2SetContinuousStates fmi2SetContinuousStatesTYPE
                    set_continuous_states
                    (c: $crate::sys::fmi2Component, x: *const $crate::sys::fmi2Real, nx: usize)
                    -> $crate::sys::fmi2Status;
                GetDerivatives fmi2GetDerivatives fmi2GetDerivativesTYPE get_derivatives
                    (c: $crate::sys::fmi2Component, derivatives: *mut $crate::sys::fmi2Real, nx: usize)
                    -> $crate::sys::fmi2Status;
                GetEventIndicators fmi2GetEventIndicators fmi2GetEventIndicatorsTYPE
                    get_event_indicators
                    (c: $crate::sys::fmi2Component, indicators: *mut $crate::sys::fmi2Real, ni: usize)
                    -> $crate::sys::fmi2Status;
                GetContinuousStates fmi2GetContinuousStates fmi2GetContinuousStatesTYPE
                    get_continuous_states
                    (c: $crate::sys::fmi2Component, x: *mut $crate::sys::fmi2Real, nx: usize)
                    -> $crate::sys::fmi2Status;
                GetNominalsOfContinuousStates fmi2GetNominalsOfContinuousStates
                    fmi2GetNominalsOfContinuousStatesTYPE get_nominals_of_continuous_states
                    (c: $crate::sys::fmi2Component, nominals: *mut $crate::sys::fmi2Real, nx: usize)
                    -> $crate::sys::fmi2Status;
            }
        }
    };
}

/// Declare every FMI 2.0 function as an `extern "C"` import, for a host that links an FMU's
/// library statically (the fuzz targets): `fmi2_abi::declare_functions!();`.
#[macro_export]
macro_rules! declare_functions {
    () => {
        $crate::with_functions! { [$crate::__declare_functions] }
    };
}

/// Implementation detail of [`declare_functions!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __declare_functions {
    (global { $($g:ident $gc:ident $gt:ident $gr:ident ($($ga:ident : $gat:ty),*) -> $gret:ty;)* }
     instance { $($i:ident $ic:ident $it:ident $ir:ident ($($ia:ident : $iat:ty),*) -> $iret:ty;)* }
     model_exchange { $($m:ident $mc:ident $mt:ident $mr:ident ($($ma:ident : $mat:ty),*) -> $mret:ty;)* }) => {
        #[allow(dead_code, clippy::unused_unit)]
        unsafe extern "C" {
            $(fn $gc($($ga: $gat),*) -> $gret;)*
            $(fn $ic($($ia: $iat),*) -> $iret;)*
            $(fn $mc($($ma: $mat),*) -> $mret;)*
        }
    };
}

/// The C names of every function, in the list's order (Co-Simulation and common functions first,
/// then the Model Exchange ones).
pub const NAMES: &[&str] = {
    macro_rules! names {
        (global { $($g:ident $gc:ident $gt:ident $gr:ident ($($ga:tt)*) -> $gret:ty;)* }
         instance { $($i:ident $ic:ident $it:ident $ir:ident ($($ia:tt)*) -> $iret:ty;)* }
         model_exchange { $($m:ident $mc:ident $mt:ident $mr:ident ($($ma:tt)*) -> $mret:ty;)* }) => {
            &[$(stringify!($gc),)* $(stringify!($ic),)* $(stringify!($mc),)*]
        };
    }
    with_functions!(names)
};

/// The C names of the Model Exchange functions only (the `model_exchange` group).
pub const MODEL_EXCHANGE_NAMES: &[&str] = {
    macro_rules! names {
        (global { $($g:tt)* } instance { $($i:tt)* }
         model_exchange { $($m:ident $mc:ident $mt:ident $mr:ident ($($ma:tt)*) -> $mret:ty;)* }) => {
            &[$(stringify!($mc),)*]
        };
    }
    with_functions!(names)
};

/// The C names of the nine Co-Simulation functions only (the `co_simulation` group).
pub const CO_SIMULATION_NAMES: &[&str] = {
    macro_rules! names {
        (global { $($g:tt)* } instance { $($i:tt)* }
         co_simulation { $($c:ident $cc:ident $ct:ident $cr:ident ($($ca:tt)*) -> $cret:ty;)* }
         model_exchange { $($m:tt)* }) => {
            &[$(stringify!($cc),)*]
        };
    }
    with_function_groups!(names)
};

/// The FMI 2.0 binary folder and library extension for an operating system and architecture, as
/// Rust names them (`std::env::consts::{OS, ARCH}` or a target's `target_os`/`target_arch`).
/// `None` for a pair FMI 2.0 defines no folder for (FMI 2.0 section 2.3: win32, win64, linux32,
/// linux64, darwin32, darwin64; `aarch64-darwin` is the name that FMI 3.0 and the Reference FMUs
/// use for Apple silicon, which FMI 2.0 predates).
pub fn platform_of(os: &str, arch: &str) -> Option<(&'static str, &'static str)> {
    Some(match (os, arch) {
        ("linux", "x86_64") => ("linux64", "so"),
        ("linux", "x86") => ("linux32", "so"),
        ("macos", "x86_64") => ("darwin64", "dylib"),
        ("macos", "aarch64") => ("aarch64-darwin", "dylib"),
        ("windows", "x86_64") => ("win64", "dll"),
        ("windows", "x86") => ("win32", "dll"),
        _ => return None,
    })
}

/// [`platform_of`] this host: where an FMU keeps the binary that this process can load.
pub fn host_platform() -> Option<(&'static str, &'static str)> {
    platform_of(std::env::consts::OS, std::env::consts::ARCH)
}

/// The FMI 3.0 binary folder (a platform tuple `<arch>-<sys>`, FMI 3.0 section 2.5.1.1) and
/// library extension for an operating system and architecture, as Rust names them. `None` for a
/// pair FMI 3.0 defines no tuple for.
pub fn fmi3_platform_of(os: &str, arch: &str) -> Option<(&'static str, &'static str)> {
    Some(match (os, arch) {
        ("linux", "x86_64") => ("x86_64-linux", "so"),
        ("linux", "x86") => ("x86-linux", "so"),
        ("linux", "aarch64") => ("aarch64-linux", "so"),
        ("macos", "x86_64") => ("x86_64-darwin", "dylib"),
        ("macos", "aarch64") => ("aarch64-darwin", "dylib"),
        ("windows", "x86_64") => ("x86_64-windows", "dll"),
        ("windows", "x86") => ("x86-windows", "dll"),
        _ => return None,
    })
}

/// [`fmi3_platform_of`] this host: where an FMI 3.0 FMU keeps the binary this process can load.
pub fn fmi3_host_platform() -> Option<(&'static str, &'static str)> {
    fmi3_platform_of(std::env::consts::OS, std::env::consts::ARCH)
}

#[cfg(feature = "load")]
#[allow(unsafe_code)]
mod load;
#[cfg(feature = "load")]
pub use load::{
    CoSimulationFunctions, CommonFunctions, Fmi3CoSimulationFunctions, Fmi3Functions,
    Fmi3ModelExchangeFunctions, Functions, MissingFunction, ModelExchangeFunctions,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_has_every_function_once() {
        // FMI 2.0 sections 2.1, 3 and 4: 3 functions without an instance, 22 common ones that take
        // an instance, 9 for Co-Simulation and 10 for Model Exchange.
        assert_eq!(NAMES.len(), 44);
        assert_eq!(MODEL_EXCHANGE_NAMES.len(), 10);
        assert_eq!(&NAMES[34..], MODEL_EXCHANGE_NAMES);
        assert_eq!(&NAMES[25..34], CO_SIMULATION_NAMES);
        assert_eq!(CO_SIMULATION_NAMES[0], "fmi2SetRealInputDerivatives");
        assert_eq!(CO_SIMULATION_NAMES[8], "fmi2GetStringStatus");
        let mut sorted = NAMES.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), NAMES.len());
        assert!(NAMES.iter().all(|n| n.starts_with("fmi2")));
        assert!(NAMES.contains(&"fmi2DoStep") && NAMES.contains(&"fmi2GetStringStatus"));
    }

    #[test]
    fn platforms_of_the_standard() {
        assert_eq!(platform_of("linux", "x86_64"), Some(("linux64", "so")));
        assert_eq!(platform_of("windows", "x86_64"), Some(("win64", "dll")));
        assert_eq!(platform_of("macos", "x86_64"), Some(("darwin64", "dylib")));
        assert_eq!(platform_of("linux", "riscv64"), None);
        assert_eq!(platform_of("freebsd", "x86_64"), None);
    }
}
