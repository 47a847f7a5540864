//! The FMI 3.0 functions, generic over a [`Model`].
//!
//! [`export_fmu!`](crate::export_fmu) wraps each in an `extern "C"` function with the standard's
//! name. Each reads FMI 3.0's arguments and runs the layer's own function of the same role under
//! its FMI 3.0 name ([`Call::Fmi3`]), so the checks, the state machine's moves, the logging and
//! the model are those of FMI 2.0; what is FMI 3.0's own is done here: instantiation (a resource
//! path, not a URI; no fmuType), the array lengths of the getters and setters, C `bool`, the
//! independent variable `time`, and the out-arguments of fmi3DoStep, fmi3CompletedIntegratorStep
//! and fmi3UpdateDiscreteStates. The functions of features this layer does not offer (the other
//! number types, binaries, clocks, configuration mode, adjoint derivatives, per-element
//! dependencies, Scheduled Execution) refuse with a reason.
//!
//! Every function that takes an instance is `unsafe` under the rule of [`crate::api`]: the host
//! calls an instance from one thread at a time and frees it during no other call on it (FMI 3.0
//! section 2.2.1); a handle that is not a live instance is refused whatever the host passes.

mod state;
mod step;
mod values;

pub use state::*;
pub use step::*;
pub use values::*;

use super::Func3;
use crate::api::boundary::{host_str, peek, slice, with_instance};
use crate::api::{self as a, Fail, Request, create, err};
use crate::description::time_value_reference;
use crate::logger::{Callback, Category, Logger, Status};
use crate::state::{Call, Interface, Version};
use crate::{Model, sys, sys3};
use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

type Inst = sys3::fmi3Instance;
type Status3 = sys3::fmi3Status;
type Vr = sys3::fmi3ValueReference;

/// The FMI 3.0 status of an FMI 2.0 one: the same numbers for OK … Fatal (FMI 2.0 section 2.1.3,
/// FMI 3.0 section 2.2.3); fmi2Pending is never returned by this layer.
fn st(s: sys::fmi2Status) -> Status3 {
    s as Status3
}

fn call(f: Func3) -> Call {
    Call::Fmi3(f)
}

/// Whether an FMI 2.0 status is OK or Warning: the out-arguments are then written.
fn succeeded(s: sys::fmi2Status) -> bool {
    s == sys::fmi2Status_fmi2OK || s == sys::fmi2Status_fmi2Warning
}

/// Refuse a call with a reason, logged through the instance (which then enters the error state).
fn refuse<M: Model>(i: Inst, f: Func3, why: String) -> Status3 {
    st(with_instance::<M>(i, call(f), |_| err(why)))
}

/// fmi3GetVersion.
pub fn get_version<M: Model>() -> *const c_char {
    c"3.0".as_ptr()
}

/// The resource folder of an FMI 3.0 instantiation: a path (with a trailing separator), or null
/// when the FMU has none (FMI 3.0 section 2.3.1).
///
/// # Safety
/// `p` must be null or NUL-terminated.
unsafe fn resource_folder(p: sys3::fmi3String) -> Result<Option<PathBuf>, String> {
    if p.is_null() {
        return Ok(None);
    }
    // SAFETY: non-null and NUL-terminated (this function's contract).
    let path = unsafe { host_str(p, "resourcePath") }.map_err(|Fail(_, m)| m)?;
    if path.is_empty() {
        return Err("resourcePath is empty".into());
    }
    Ok(Some(PathBuf::from(path)))
}

/// The shared part of the two instantiation functions.
///
/// # Safety
/// Pointer arguments must be null or NUL-terminated strings.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate<M: Model>(
    function: &'static str,
    instance_name: sys3::fmi3String,
    token: sys3::fmi3String,
    resource_path: sys3::fmi3String,
    logging_on: bool,
    environment: sys3::fmi3InstanceEnvironment,
    log_message: sys3::fmi3LogMessageCallback,
    interface: Result<Interface, String>,
) -> Inst {
    crate::api::boundary::install_panic_hook();
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: null or NUL-terminated per the C API.
        let named = unsafe { host_str(instance_name, "instanceName") }.map(str::to_owned);
        let name = named.as_deref().unwrap_or("").to_owned();
        let log =
            Logger::with_callback(Callback::Fmi3(log_message), environment, &name, logging_on);
        let request = Request {
            function,
            token_name: "instantiationToken",
            name: named,
            interface,
            // SAFETY: null or NUL-terminated per the C API.
            resource_dir: unsafe { resource_folder(resource_path) },
            version: Version::Fmi3,
        };
        // SAFETY: `token` is null or NUL-terminated per the C API.
        unsafe { create::<M>(request, log, token) }
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// fmi3InstantiateModelExchange: for a model with continuous states.
///
/// # Safety
/// Pointer arguments must be null or valid for their C types.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_model_exchange<M: Model>(
    instance_name: sys3::fmi3String,
    token: sys3::fmi3String,
    resource_path: sys3::fmi3String,
    _visible: bool,
    logging_on: bool,
    environment: sys3::fmi3InstanceEnvironment,
    log_message: sys3::fmi3LogMessageCallback,
) -> Inst {
    let interface = if M::continuous_states().is_empty() {
        Err("this FMU has no Model Exchange interface (it has no continuous states)".into())
    } else {
        Ok(Interface::ModelExchange)
    };
    // SAFETY: as this function's contract.
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateModelExchange",
            instance_name,
            token,
            resource_path,
            logging_on,
            environment,
            log_message,
            interface,
        )
    }
}

/// fmi3InstantiateCoSimulation: without Event Mode, early return or intermediate update, which
/// the description does not offer (an instantiation that asks for Event Mode or intermediate
/// variables is refused).
///
/// # Safety
/// Pointer arguments must be null or valid for their C types.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: sys3::fmi3String,
    token: sys3::fmi3String,
    resource_path: sys3::fmi3String,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required_intermediate: *const Vr,
    n_required_intermediate: usize,
    environment: sys3::fmi3InstanceEnvironment,
    log_message: sys3::fmi3LogMessageCallback,
    _intermediate_update: sys3::fmi3IntermediateUpdateCallback,
) -> Inst {
    let interface = if event_mode_used {
        Err(
            "eventModeUsed is true; this FMU has no Event Mode in Co-Simulation \
             (hasEventMode=\"false\")"
                .into(),
        )
    } else if n_required_intermediate > 0 {
        Err(format!(
            "{n_required_intermediate} required intermediate variables; this FMU provides no \
             intermediate update (providesIntermediateUpdate=\"false\")"
        ))
    } else {
        Ok(Interface::CoSimulation)
    };
    // SAFETY: as this function's contract.
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateCoSimulation",
            instance_name,
            token,
            resource_path,
            logging_on,
            environment,
            log_message,
            interface,
        )
    }
}

/// fmi3InstantiateScheduledExecution: not offered (the description has no
/// `<ScheduledExecution>`); logs why and returns null.
///
/// # Safety
/// Pointer arguments must be null or valid for their C types.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_scheduled_execution<M: Model>(
    instance_name: sys3::fmi3String,
    _token: sys3::fmi3String,
    _resource_path: sys3::fmi3String,
    _visible: bool,
    _logging_on: bool,
    environment: sys3::fmi3InstanceEnvironment,
    log_message: sys3::fmi3LogMessageCallback,
    _clock_update: sys3::fmi3ClockUpdateCallback,
    _lock_preemption: sys3::fmi3LockPreemptionCallback,
    _unlock_preemption: sys3::fmi3UnlockPreemptionCallback,
) -> Inst {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: null or NUL-terminated per the C API.
        let name = unsafe { host_str(instance_name, "instanceName") }.unwrap_or("");
        let log = Logger::with_callback(Callback::Fmi3(log_message), environment, name, false);
        log.log(
            Status::Error,
            Category::Error,
            "fmi3InstantiateScheduledExecution: this FMU offers Co-Simulation and (with \
             continuous states) Model Exchange, not Scheduled Execution",
        );
    }));
    std::ptr::null_mut()
}

/// fmi3FreeInstance.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_instance<M: Model>(i: Inst) {
    // SAFETY: the contract of this function.
    unsafe { a::free_instance_as::<M>(call(Func3::FreeInstance), i) }
}

/// fmi3SetDebugLogging: with no categories, `categories` is not read (section 2.3.1).
///
/// # Safety
/// `categories` must hold `n` string pointers when `n` is not zero; see the module documentation.
pub unsafe fn set_debug_logging<M: Model>(
    i: Inst,
    logging_on: bool,
    n: usize,
    categories: *const sys3::fmi3String,
) -> Status3 {
    let cats = if n == 0 { std::ptr::null() } else { categories };
    // SAFETY: the contract of this function; a null pointer with n = 0 is not read.
    st(unsafe {
        a::set_debug_logging_as::<M>(call(Func3::SetDebugLogging), i, logging_on.into(), n, cats)
    })
}

/// fmi3EnterInitializationMode: the experiment (FMI 2.0's fmi2SetupExperiment) and the mode.
///
/// # Safety
/// See the module documentation.
pub unsafe fn enter_initialization_mode<M: Model>(
    i: Inst,
    tolerance_defined: bool,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> Status3 {
    let f = call(Func3::EnterInitializationMode);
    // SAFETY: the contract of this function.
    let s = unsafe {
        a::setup_experiment_as::<M>(
            f,
            i,
            tolerance_defined.into(),
            tolerance,
            start_time,
            stop_time_defined.into(),
            stop_time,
        )
    };
    if !succeeded(s) {
        return st(s);
    }
    // SAFETY: as above.
    st(unsafe { a::enter_initialization_mode_as::<M>(f, i) })
}

macro_rules! plain {
    ($($(#[$doc:meta])* $name:ident => $as:ident($f:ident);)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: Model>(i: Inst) -> Status3 {
            // SAFETY: the contract of this function.
            st(unsafe { a::$as::<M>(call(Func3::$f), i) })
        }
    )*};
}

plain! {
    /// fmi3ExitInitializationMode: to Step Mode (Co-Simulation) or Event Mode (Model Exchange).
    exit_initialization_mode => exit_initialization_mode_as(ExitInitializationMode);
    /// fmi3EnterEventMode (Model Exchange).
    enter_event_mode => enter_event_mode_as(EnterEventMode);
    /// fmi3Terminate.
    terminate => terminate_as(Terminate);
    /// fmi3Reset: back to Instantiated with the start values.
    reset => reset_as(Reset);
    /// fmi3EnterContinuousTimeMode.
    enter_continuous_time_mode => enter_continuous_time_mode_as(EnterContinuousTimeMode);
}
