//! The FMI 2.0 Co-Simulation functions, listed once.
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
//! The entries come in two groups: `global { ... }` (the functions without an instance:
//! fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate) and `instance { ... }` (every function whose
//! first argument is an `fmi2Component`), in the order of the standard's section 4 and its call table.
#![deny(unsafe_code)]

pub use fmi_sys::fmi2 as sys;

/// Invoke `$callback! { extra global { entries } instance { entries } }` with every FMI 2.0 CS
/// function. See the crate documentation for the form of an entry. The callback is a macro name, or
/// a path in brackets (`[$crate::some_macro]`); any tokens after it are passed on in front of the
/// list (for example a type the callback needs).
#[macro_export]
macro_rules! with_functions {
    ($callback:ident $($extra:tt)*) => {
        $crate::with_functions! { [$callback] $($extra)* }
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
        }
    };
}

/// Declare every FMI 2.0 CS function as an `extern "C"` import, for a host that links an FMU's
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
     instance { $($i:ident $ic:ident $it:ident $ir:ident ($($ia:ident : $iat:ty),*) -> $iret:ty;)* }) => {
        #[allow(dead_code, clippy::unused_unit)]
        unsafe extern "C" {
            $(fn $gc($($ga: $gat),*) -> $gret;)*
            $(fn $ic($($ia: $iat),*) -> $iret;)*
        }
    };
}

/// The C names of every function, in the list's order.
pub const NAMES: &[&str] = {
    macro_rules! names {
        (global { $($g:ident $gc:ident $gt:ident $gr:ident ($($ga:tt)*) -> $gret:ty;)* }
         instance { $($i:ident $ic:ident $it:ident $ir:ident ($($ia:tt)*) -> $iret:ty;)* }) => {
            &[$(stringify!($gc),)* $(stringify!($ic),)*]
        };
    }
    with_functions!(names)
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

#[cfg(feature = "load")]
#[allow(unsafe_code)]
mod load;
#[cfg(feature = "load")]
pub use load::{Functions, MissingFunction};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_has_every_co_simulation_function_once() {
        // FMI 2.0 sections 2.1 and 4: 3 functions without an instance, 22 common ones that take an
        // instance and 9 for Co-Simulation (the Model Exchange functions are not part of a CS-only
        // FMU).
        assert_eq!(NAMES.len(), 34);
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
