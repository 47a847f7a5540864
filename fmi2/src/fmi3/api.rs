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

use super::Func3;
use crate::api::boundary::{host_str, peek, slice, with_instance};
use crate::api::{self as a, Fail, Request, create, err};
use crate::logger::{Callback, Category, Logger, Status};
use crate::state::{Call, Interface, Version};
use crate::vars::Variables;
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

/// The value reference of the independent variable `time`: the first after the table's.
pub fn time_value_reference<M: Model>() -> Vr {
    M::Var::ALL.len() as Vr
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

/// Check the length of a get or set: every variable here is a scalar, so it must be the number of
/// value references (section 2.2.6); `Err` is the refusal.
fn check_lengths<M: Model>(i: Inst, f: Func3, n_vr: usize, n_values: usize) -> Result<(), Status3> {
    if n_vr == n_values {
        return Ok(());
    }
    Err(refuse::<M>(
        i,
        f,
        format!(
            "nValues = {n_values} for {n_vr} value references; every variable of this FMU is a \
             scalar"
        ),
    ))
}

/// fmi3GetFloat64, which also answers the independent variable `time` with the current time.
///
/// # Safety
/// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module documentation.
pub unsafe fn get_float64<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    values: *mut f64,
    n_values: usize,
) -> Status3 {
    let f = Func3::GetFloat64;
    if let Err(s) = check_lengths::<M>(i, f, n_vr, n_values) {
        return s;
    }
    let time = time_value_reference::<M>();
    // SAFETY: null or `n_vr` elements (this function's contract).
    let asks_time = unsafe { slice(vr, n_vr) }.is_ok_and(|v| v.contains(&time));
    if !asks_time {
        // SAFETY: the contract of this function.
        return st(unsafe { a::get_real_as::<M>(call(f), i, vr, n_vr, values) });
    }
    // One by one, `time` from the instance's clock.
    for k in 0..n_vr {
        // SAFETY: k < n_vr, and `vr` holds n_vr elements (it was read above).
        let r = unsafe { *vr.add(k) };
        // SAFETY: k < n_vr = n_values, and `values` holds that many (this function's contract).
        let out = unsafe { values.add(k) };
        let s = if r == time {
            with_instance::<M>(i, call(f), |inst| {
                // SAFETY: `out` is one of the host's n_values writable elements.
                unsafe { out.write(inst.cur.time) };
                Ok(Status::Ok)
            })
        } else {
            // SAFETY: one element of each array.
            unsafe { a::get_real_as::<M>(call(f), i, vr.add(k), 1, out) }
        };
        if !succeeded(s) {
            return st(s);
        }
    }
    st(sys::fmi2Status_fmi2OK)
}

/// fmi3SetFloat64; the independent variable is refused (FMI 3.0 section 2.4.7.4).
///
/// # Safety
/// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module documentation.
pub unsafe fn set_float64<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    values: *const f64,
    n_values: usize,
) -> Status3 {
    let f = Func3::SetFloat64;
    if let Err(s) = check_lengths::<M>(i, f, n_vr, n_values) {
        return s;
    }
    let time = time_value_reference::<M>();
    // SAFETY: null or `n_vr` elements (this function's contract).
    if unsafe { slice(vr, n_vr) }.is_ok_and(|v| v.contains(&time)) {
        return refuse::<M>(
            i,
            f,
            format!(
                "value reference {time} is \"time\", the independent variable: it cannot be set"
            ),
        );
    }
    // SAFETY: the contract of this function.
    st(unsafe { a::set_real_as::<M>(call(f), i, vr, n_vr, values) })
}

macro_rules! same_type {
    ($($(#[$doc:meta])* $name:ident, $f:ident, $as:ident, $ptr:ty;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module
        /// documentation.
        pub unsafe fn $name<M: Model>(
            i: Inst,
            vr: *const Vr,
            n_vr: usize,
            values: $ptr,
            n_values: usize,
        ) -> Status3 {
            if let Err(s) = check_lengths::<M>(i, Func3::$f, n_vr, n_values) {
                return s;
            }
            // SAFETY: the contract of this function; the C types are the same.
            st(unsafe { a::$as::<M>(call(Func3::$f), i, vr, n_vr, values) })
        }
    )*};
}

same_type! {
    /// fmi3GetInt32 (FMI 2.0's Integer).
    get_int32, GetInt32, get_integer_as, *mut i32;
    /// fmi3SetInt32.
    set_int32, SetInt32, set_integer_as, *const i32;
    /// fmi3GetString: the strings stay valid until the next call that sets a string or frees the
    /// instance.
    get_string, GetString, get_string_as, *mut sys3::fmi3String;
    /// fmi3SetString: the strings are copied.
    set_string, SetString, set_string_as, *const sys3::fmi3String;
}

/// fmi3GetBoolean: C `bool` (FMI 2.0's Boolean is an int).
///
/// # Safety
/// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module documentation.
pub unsafe fn get_boolean<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    values: *mut bool,
    n_values: usize,
) -> Status3 {
    let f = Func3::GetBoolean;
    if let Err(s) = check_lengths::<M>(i, f, n_vr, n_values) {
        return s;
    }
    if n_vr > 0 && values.is_null() {
        return refuse::<M>(i, f, format!("null output pointer with length {n_vr}"));
    }
    let mut ints = vec![0; n_vr.min(crate::api::MAX_VALUE_REFERENCES)];
    // SAFETY: `vr` holds n_vr elements (this function's contract); `ints` is as long, unless
    // n_vr exceeds the limit, which the getter refuses before writing.
    let s = unsafe { a::get_boolean_as::<M>(call(f), i, vr, n_vr, ints.as_mut_ptr()) };
    if succeeded(s) {
        for (k, b) in ints.iter().enumerate() {
            // SAFETY: k < n_vr = n_values, non-null (checked), writable per the contract.
            unsafe { values.add(k).write(*b != 0) };
        }
    }
    st(s)
}

/// fmi3SetBoolean.
///
/// # Safety
/// `vr` and `values` must hold `n_vr` and `n_values` elements; see the module documentation.
pub unsafe fn set_boolean<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    values: *const bool,
    n_values: usize,
) -> Status3 {
    let f = Func3::SetBoolean;
    if let Err(s) = check_lengths::<M>(i, f, n_vr, n_values) {
        return s;
    }
    // SAFETY: null or n_vr elements (this function's contract).
    let bools = match unsafe { slice(values, n_vr) } {
        Ok(b) => b,
        Err(Fail(_, m)) => return refuse::<M>(i, f, m),
    };
    let ints: Vec<sys::fmi2Boolean> = bools.iter().map(|&b| b.into()).collect();
    // SAFETY: `vr` holds n_vr elements, and `ints` as many.
    st(unsafe { a::set_boolean_as::<M>(call(f), i, vr, n_vr, ints.as_ptr()) })
}

/// A get or set of a type this FMU has no variables of: nothing to do for no value references,
/// otherwise refused naming the first one's type.
fn no_such_type<M: Model>(i: Inst, f: Func3, vr: *const Vr, n_vr: usize, ty: &str) -> Status3 {
    st(with_instance::<M>(i, call(f), |inst| {
        // SAFETY: null or n_vr elements (the contract of the exported function).
        let vrs = unsafe { slice(vr, n_vr) }?;
        match vrs.first() {
            None => Ok(Status::Ok),
            Some(&r) => match inst.defs.get(r as usize) {
                Some(d) => err(format!(
                    "value reference {r} (\"{}\") is not a {ty}; this FMU has no {ty} variables",
                    d.name
                )),
                None => err(format!(
                    "unknown value reference {r}; this FMU has no {ty} variables"
                )),
            },
        }
    }))
}

macro_rules! other_types {
    ($($(#[$doc:meta])* $name:ident, $f:ident, $ty:literal, ($($arg:ident: $at:ty),*);)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` must hold `n_vr` elements; see the module documentation.
        pub unsafe fn $name<M: Model>(i: Inst, vr: *const Vr, n_vr: usize, $(_: $at),*) -> Status3 {
            no_such_type::<M>(i, Func3::$f, vr, n_vr, $ty)
        }
    )*};
}

other_types! {
    /// fmi3GetFloat32.
    get_float32, GetFloat32, "Float32", (values: *mut f32, n: usize);
    /// fmi3GetInt8.
    get_int8, GetInt8, "Int8", (values: *mut i8, n: usize);
    /// fmi3GetUInt8.
    get_uint8, GetUInt8, "UInt8", (values: *mut u8, n: usize);
    /// fmi3GetInt16.
    get_int16, GetInt16, "Int16", (values: *mut i16, n: usize);
    /// fmi3GetUInt16.
    get_uint16, GetUInt16, "UInt16", (values: *mut u16, n: usize);
    /// fmi3GetUInt32.
    get_uint32, GetUInt32, "UInt32", (values: *mut u32, n: usize);
    /// fmi3GetInt64.
    get_int64, GetInt64, "Int64", (values: *mut i64, n: usize);
    /// fmi3GetUInt64.
    get_uint64, GetUInt64, "UInt64", (values: *mut u64, n: usize);
    /// fmi3GetBinary.
    get_binary, GetBinary, "Binary", (sizes: *mut usize, values: *mut sys3::fmi3Binary, n: usize);
    /// fmi3GetClock.
    get_clock, GetClock, "Clock", (values: *mut bool);
    /// fmi3SetFloat32.
    set_float32, SetFloat32, "Float32", (values: *const f32, n: usize);
    /// fmi3SetInt8.
    set_int8, SetInt8, "Int8", (values: *const i8, n: usize);
    /// fmi3SetUInt8.
    set_uint8, SetUInt8, "UInt8", (values: *const u8, n: usize);
    /// fmi3SetInt16.
    set_int16, SetInt16, "Int16", (values: *const i16, n: usize);
    /// fmi3SetUInt16.
    set_uint16, SetUInt16, "UInt16", (values: *const u16, n: usize);
    /// fmi3SetUInt32.
    set_uint32, SetUInt32, "UInt32", (values: *const u32, n: usize);
    /// fmi3SetInt64.
    set_int64, SetInt64, "Int64", (values: *const i64, n: usize);
    /// fmi3SetUInt64.
    set_uint64, SetUInt64, "UInt64", (values: *const u64, n: usize);
    /// fmi3SetBinary.
    set_binary, SetBinary, "Binary", (sizes: *const usize, values: *const sys3::fmi3Binary, n: usize);
    /// fmi3SetClock.
    set_clock, SetClock, "Clock", (values: *const bool);
    /// fmi3GetIntervalDecimal.
    get_interval_decimal, GetIntervalDecimal, "Clock",
        (intervals: *mut f64, qualifiers: *mut sys3::fmi3IntervalQualifier);
    /// fmi3GetIntervalFraction.
    get_interval_fraction, GetIntervalFraction, "Clock",
        (counters: *mut u64, resolutions: *mut u64, qualifiers: *mut sys3::fmi3IntervalQualifier);
    /// fmi3GetShiftDecimal.
    get_shift_decimal, GetShiftDecimal, "Clock", (shifts: *mut f64);
    /// fmi3GetShiftFraction.
    get_shift_fraction, GetShiftFraction, "Clock", (counters: *mut u64, resolutions: *mut u64);
    /// fmi3SetIntervalDecimal.
    set_interval_decimal, SetIntervalDecimal, "Clock", (intervals: *const f64);
    /// fmi3SetIntervalFraction.
    set_interval_fraction, SetIntervalFraction, "Clock", (counters: *const u64, resolutions: *const u64);
    /// fmi3SetShiftDecimal.
    set_shift_decimal, SetShiftDecimal, "Clock", (shifts: *const f64);
    /// fmi3SetShiftFraction.
    set_shift_fraction, SetShiftFraction, "Clock", (counters: *const u64, resolutions: *const u64);
}

macro_rules! not_offered {
    ($($(#[$doc:meta])* $name:ident, $f:ident, $why:literal, ($($arg:ident: $at:ty),*);)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        #[allow(clippy::too_many_arguments)]
        pub unsafe fn $name<M: Model>(i: Inst, $(_: $at),*) -> Status3 {
            refuse::<M>(i, Func3::$f, $why.into())
        }
    )*};
}

not_offered! {
    /// fmi3GetNumberOfVariableDependencies.
    get_number_of_variable_dependencies, GetNumberOfVariableDependencies,
        "not provided (providesPerElementDependencies=\"false\"): the dependencies are in \
         modelDescription.xml's ModelStructure",
        (vr: Vr, n: *mut usize);
    /// fmi3GetVariableDependencies.
    get_variable_dependencies, GetVariableDependencies,
        "not provided (providesPerElementDependencies=\"false\"): the dependencies are in \
         modelDescription.xml's ModelStructure",
        (dependent: Vr, element_of_dependent: *mut usize, independents: *mut Vr,
         element_of_independents: *mut usize, kinds: *mut sys3::fmi3DependencyKind, n: usize);
    /// fmi3GetAdjointDerivative.
    get_adjoint_derivative, GetAdjointDerivative,
        "not provided (providesAdjointDerivatives=\"false\"); fmi3GetDirectionalDerivative is",
        (unknowns: *const Vr, n_unknowns: usize, knowns: *const Vr, n_knowns: usize,
         seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize);
    /// fmi3EnterConfigurationMode.
    enter_configuration_mode, EnterConfigurationMode,
        "this FMU has no structural parameters, so no configuration mode", ();
    /// fmi3ExitConfigurationMode.
    exit_configuration_mode, ExitConfigurationMode,
        "this FMU has no structural parameters, so no configuration mode", ();
    /// fmi3EvaluateDiscreteStates.
    evaluate_discrete_states, EvaluateDiscreteStates,
        "not provided (providesEvaluateDiscreteStates=\"false\")", ();
    /// fmi3EnterStepMode: only after Event Mode, which Co-Simulation here does not have.
    enter_step_mode, EnterStepMode, "this FMU has no Event Mode in Co-Simulation", ();
    /// fmi3ActivateModelPartition.
    activate_model_partition, ActivateModelPartition,
        "this FMU offers no Scheduled Execution", (clock: Vr, activation_time: f64);
}

/// fmi3GetFMUState.
///
/// # Safety
/// `state` must be null or point to a readable and writable handle; see the module documentation.
pub unsafe fn get_fmu_state<M: Model>(i: Inst, state: *mut sys3::fmi3FMUState) -> Status3 {
    // SAFETY: the contract of this function; the handle types are the same (void*).
    st(unsafe { a::get_fmu_state_as::<M>(call(Func3::GetFMUState), i, state) })
}

/// fmi3SetFMUState.
///
/// # Safety
/// See the module documentation; any handle may be passed.
pub unsafe fn set_fmu_state<M: Model>(i: Inst, state: sys3::fmi3FMUState) -> Status3 {
    // SAFETY: the contract of this function.
    st(unsafe { a::set_fmu_state_as::<M>(call(Func3::SetFMUState), i, state) })
}

/// fmi3FreeFMUState.
///
/// # Safety
/// `state` must be null or point to a readable and writable handle; see the module documentation.
pub unsafe fn free_fmu_state<M: Model>(i: Inst, state: *mut sys3::fmi3FMUState) -> Status3 {
    // SAFETY: the contract of this function.
    st(unsafe { a::free_fmu_state_as::<M>(call(Func3::FreeFMUState), i, state) })
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// `size` must be null or writable; see the module documentation.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    i: Inst,
    state: sys3::fmi3FMUState,
    size: *mut usize,
) -> Status3 {
    // SAFETY: the contract of this function.
    st(unsafe {
        a::serialized_fmu_state_size_as::<M>(call(Func3::SerializedFMUStateSize), i, state, size)
    })
}

/// fmi3SerializeFMUState: the same bytes as FMI 2.0's (a state serialized by one standard's
/// instance can be restored by the other's of the same build).
///
/// # Safety
/// `bytes` must be null or hold `size` writable bytes; see the module documentation.
pub unsafe fn serialize_fmu_state<M: Model>(
    i: Inst,
    state: sys3::fmi3FMUState,
    bytes: *mut u8,
    size: usize,
) -> Status3 {
    // SAFETY: the contract of this function; fmi2Byte (char) and fmi3Byte (uint8_t) are bytes.
    st(unsafe {
        a::serialize_fmu_state_as::<M>(call(Func3::SerializeFMUState), i, state, bytes.cast(), size)
    })
}

/// fmi3DeserializeFMUState.
///
/// # Safety
/// `bytes` must be null or hold `size` readable bytes, `state` null or writable; see the module
/// documentation.
pub unsafe fn deserialize_fmu_state<M: Model>(
    i: Inst,
    bytes: *const u8,
    size: usize,
    state: *mut sys3::fmi3FMUState,
) -> Status3 {
    // SAFETY: the contract of this function; both byte types are bytes.
    st(unsafe {
        a::deserialize_fmu_state_as::<M>(
            call(Func3::DeserializeFMUState),
            i,
            bytes.cast(),
            size,
            state,
        )
    })
}

/// fmi3GetDirectionalDerivative: sensitivity = J · seed, the seed and sensitivity as long as
/// the knowns and unknowns (all scalars).
///
/// # Safety
/// Each array must hold its count of elements; see the module documentation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    i: Inst,
    unknowns: *const Vr,
    n_unknowns: usize,
    knowns: *const Vr,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status3 {
    let f = Func3::GetDirectionalDerivative;
    if n_seed != n_knowns || n_sensitivity != n_unknowns {
        return refuse::<M>(
            i,
            f,
            format!(
                "nSeed = {n_seed} for {n_knowns} knowns and nSensitivity = {n_sensitivity} for \
                 {n_unknowns} unknowns; every variable of this FMU is a scalar"
            ),
        );
    }
    // SAFETY: the contract of this function.
    st(unsafe {
        a::get_directional_derivative_as::<M>(
            call(f),
            i,
            unknowns,
            n_unknowns,
            knowns,
            n_knowns,
            seed,
            sensitivity,
        )
    })
}

/// Write FMI 3.0 out-arguments after a call that succeeded; a null one is refused (the call's
/// effect stays, as the host asked for it).
///
/// # Safety
/// Each pointer must be null or writable.
unsafe fn write_outs<M: Model, T: Copy>(i: Inst, f: Func3, outs: &[(*mut T, &str, T)]) -> Status3 {
    for (p, name, _) in outs {
        if p.is_null() {
            return refuse::<M>(i, f, format!("{name} is a null pointer"));
        }
    }
    for &(p, _, v) in outs {
        // SAFETY: non-null (checked) and writable (this function's contract).
        unsafe { p.write(v) };
    }
    st(sys::fmi2Status_fmi2OK)
}

/// fmi3DoStep: the step of FMI 2.0, and its out-arguments: no event handling, no early return,
/// `terminateSimulation` when the model ended the run (then the step stops short, at
/// `lastSuccessfulTime`, with fmi3Warning), `lastSuccessfulTime` always.
///
/// # Safety
/// The out-arguments must be null or writable; see the module documentation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    i: Inst,
    t: f64,
    h: f64,
    no_set_prior_state: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status3 {
    let f = Func3::DoStep;
    for (p, name) in [
        (event_handling_needed.is_null(), "eventHandlingNeeded"),
        (terminate_simulation.is_null(), "terminateSimulation"),
        (early_return.is_null(), "earlyReturn"),
        (last_successful_time.is_null(), "lastSuccessfulTime"),
    ] {
        if p {
            return refuse::<M>(i, f, format!("{name} is a null pointer"));
        }
    }
    // SAFETY: the contract of this function.
    let s = unsafe { a::do_step_as::<M>(call(f), i, t, h, no_set_prior_state.into()) };
    if !succeeded(s) {
        return st(s);
    }
    let Some((terminated, reached)) = peek::<M, _>(i, |inst| {
        (inst.cur.terminated_by_model, inst.cur.last_successful_time)
    }) else {
        return st(sys::fmi2Status_fmi2Error);
    };
    // SAFETY: all four are non-null (checked above) and writable (this function's contract).
    unsafe {
        event_handling_needed.write(false);
        terminate_simulation.write(terminated);
        early_return.write(false);
        last_successful_time.write(reached);
    }
    st(s)
}

/// fmi3GetOutputDerivatives: not provided (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_output_derivatives<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    orders: *const i32,
    values: *mut f64,
    _n_values: usize,
) -> Status3 {
    // SAFETY: the contract of this function; the refusal reads none of the arrays.
    st(unsafe {
        a::get_real_output_derivatives_as::<M>(
            call(Func3::GetOutputDerivatives),
            i,
            vr,
            n_vr,
            orders,
            values,
        )
    })
}

/// fmi3UpdateDiscreteStates (Model Exchange): nothing discrete changes; the next time event of
/// the model is announced.
///
/// # Safety
/// The out-arguments must be null or writable; see the module documentation.
pub unsafe fn update_discrete_states<M: Model>(
    i: Inst,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_changed: *mut bool,
    values_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> Status3 {
    let f = Func3::UpdateDiscreteStates;
    let mut info = sys::fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    // SAFETY: the contract of this function; `info` is writable.
    let s = unsafe { a::new_discrete_states_as::<M>(call(f), i, &mut info) };
    if !succeeded(s) {
        return st(s);
    }
    // SAFETY: each null or writable (this function's contract).
    let w = unsafe {
        write_outs::<M, bool>(
            i,
            f,
            &[
                (
                    discrete_states_need_update,
                    "discreteStatesNeedUpdate",
                    info.newDiscreteStatesNeeded != 0,
                ),
                (
                    terminate_simulation,
                    "terminateSimulation",
                    info.terminateSimulation != 0,
                ),
                (nominals_changed, "nominalsOfContinuousStatesChanged", false),
                (values_changed, "valuesOfContinuousStatesChanged", false),
                (
                    next_event_time_defined,
                    "nextEventTimeDefined",
                    info.nextEventTimeDefined != 0,
                ),
            ],
        )
    };
    if w != sys3::fmi3Status_fmi3OK {
        return w;
    }
    // SAFETY: as above.
    let w = unsafe {
        write_outs::<M, f64>(
            i,
            f,
            &[(next_event_time, "nextEventTime", info.nextEventTime)],
        )
    };
    if w != sys3::fmi3Status_fmi3OK {
        w
    } else {
        st(s)
    }
}

/// fmi3CompletedIntegratorStep: no step event, no termination.
///
/// # Safety
/// The out-arguments must be null or writable; see the module documentation.
pub unsafe fn completed_integrator_step<M: Model>(
    i: Inst,
    no_set_prior_state: bool,
    enter_event_mode: *mut bool,
    terminate_simulation: *mut bool,
) -> Status3 {
    let f = Func3::CompletedIntegratorStep;
    let (mut event, mut stop) = (0, 0);
    // SAFETY: the contract of this function; both locals are writable.
    let s = unsafe {
        a::completed_integrator_step_as::<M>(
            call(f),
            i,
            no_set_prior_state.into(),
            &mut event,
            &mut stop,
        )
    };
    if !succeeded(s) {
        return st(s);
    }
    // SAFETY: each null or writable (this function's contract).
    let w = unsafe {
        write_outs::<M, bool>(
            i,
            f,
            &[
                (enter_event_mode, "enterEventMode", event != 0),
                (terminate_simulation, "terminateSimulation", stop != 0),
            ],
        )
    };
    if w != sys3::fmi3Status_fmi3OK {
        w
    } else {
        st(s)
    }
}

/// fmi3SetTime.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_time<M: Model>(i: Inst, time: f64) -> Status3 {
    // SAFETY: the contract of this function.
    st(unsafe { a::set_time_as::<M>(call(Func3::SetTime), i, time) })
}

macro_rules! vector {
    ($($(#[$doc:meta])* $name:ident, $f:ident, $as:ident, $ptr:ty;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// The array must hold `n` elements; see the module documentation.
        pub unsafe fn $name<M: Model>(i: Inst, x: $ptr, n: usize) -> Status3 {
            // SAFETY: the contract of this function.
            st(unsafe { a::$as::<M>(call(Func3::$f), i, x, n) })
        }
    )*};
}

vector! {
    /// fmi3SetContinuousStates.
    set_continuous_states, SetContinuousStates, set_continuous_states_as, *const f64;
    /// fmi3GetContinuousStateDerivatives.
    get_continuous_state_derivatives, GetContinuousStateDerivatives, get_derivatives_as, *mut f64;
    /// fmi3GetEventIndicators (this layer's models have none).
    get_event_indicators, GetEventIndicators, get_event_indicators_as, *mut f64;
    /// fmi3GetContinuousStates.
    get_continuous_states, GetContinuousStates, get_continuous_states_as, *mut f64;
    /// fmi3GetNominalsOfContinuousStates.
    get_nominals_of_continuous_states, GetNominalsOfContinuousStates,
        get_nominals_of_continuous_states_as, *mut f64;
}

/// fmi3GetNumberOfEventIndicators: none.
///
/// # Safety
/// `n` must be null or writable; see the module documentation.
pub unsafe fn get_number_of_event_indicators<M: Model>(i: Inst, n: *mut usize) -> Status3 {
    // SAFETY: null or writable (this function's contract).
    unsafe {
        count::<M>(
            i,
            Func3::GetNumberOfEventIndicators,
            n,
            "nEventIndicators",
            0,
        )
    }
}

/// fmi3GetNumberOfContinuousStates.
///
/// # Safety
/// `n` must be null or writable; see the module documentation.
pub unsafe fn get_number_of_continuous_states<M: Model>(i: Inst, n: *mut usize) -> Status3 {
    let nx = M::continuous_states().len();
    // SAFETY: null or writable (this function's contract).
    unsafe {
        count::<M>(
            i,
            Func3::GetNumberOfContinuousStates,
            n,
            "nContinuousStates",
            nx,
        )
    }
}

/// Write a count through the host's pointer, in a call the state table allows.
///
/// # Safety
/// `n` must be null or writable.
unsafe fn count<M: Model>(i: Inst, f: Func3, n: *mut usize, name: &str, value: usize) -> Status3 {
    st(with_instance::<M>(i, call(f), |_| {
        // SAFETY: null or writable (this function's contract); a null one is refused.
        unsafe { crate::api::boundary::host_write(n, name, value) }?;
        Ok(Status::Ok)
    }))
}
