//! The FMI 2.0 Co-Simulation functions, generic over a [`Model`].
//!
//! [`export_fmu!`](crate::export_fmu) wraps each of these in an `extern "C"` function with the
//! standard's name. Every function here takes raw pointers from the host, checks them, and runs its
//! body inside `catch_unwind`.

use crate::logger::{Category, Logger, Status};
use crate::state::{Func, State, allowed};
use crate::vars::{SetPhase, Start, Values, Variables, to_cstring};
use crate::{Model, StepError, sys};
use serde::{Deserialize, Serialize};
use std::any::TypeId;
use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

const INSTANCE_MAGIC: u64 = 0x4649_324d_494e_5354; // "FI2MINST"
const SNAPSHOT_MAGIC: u64 = 0x4649_324d_5354_4154; // "FI2MSTAT"
const FREED_MAGIC: u64 = 0xdead_dead_dead_dead;

/// Header of a serialized FMU state.
const SERIAL_TAG: &[u8; 8] = b"FMI2RSST";
/// Version of the serialized layout; bump when [`Snapshot`] changes. Version 2 added the SHA-256 of
/// the payload to the header (issue 18).
pub const SERIAL_VERSION: u32 = 2;

/// Largest number of value references accepted in one get/set call. The C API cannot tell us how long
/// the host's arrays are; a count beyond this is taken as a corrupted argument, not read.
pub const MAX_VALUE_REFERENCES: usize = 1 << 20;

/// How far `currentCommunicationPoint` may be from the FMU's own time, relative to max(1, |t|); see
/// [`time_tolerance`].
pub const TIME_TOLERANCE: f64 = 1e-9;

/// The tolerance on a communication point near `t` for a step `h`: 1e-9 relative to max(1, |t|),
/// but never more than a thousandth of the step (at t = 1e9 the relative bound alone would accept a
/// point 450 steps of 2 ms away), and never less than four units in the last place of `t`, which a
/// host that adds up its steps in floating point can always be off by.
pub fn time_tolerance(t: f64, h: f64) -> f64 {
    let ulp = f64::from_bits(t.abs().to_bits() + 1) - t.abs();
    (TIME_TOLERANCE * t.abs().max(1.0))
        .min(1e-3 * h)
        .max(4.0 * ulp)
}

/// The live instances of this library (issue 18): the handle given to the host, the instance's
/// address and its model type. The handle is a token that is never reused (not the address, which
/// the allocator may hand to the next instance), so a freed, foreign or made-up `fmi2Component`
/// is looked up, not dereferenced, and gets fmi2Error instead of a crash or another instance. The
/// vector is emptied to no capacity when the last instance goes, so a host that unloads the library
/// leaves no heap memory behind.
static LIVE: Mutex<Vec<(usize, usize, TypeId)>> = Mutex::new(Vec::new());

/// The next handle: far from any address a host could make up from a small integer, never 0.
static NEXT_HANDLE: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(1);

fn live_set() -> std::sync::MutexGuard<'static, Vec<(usize, usize, TypeId)>> {
    LIVE.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Register an instance; returns its handle.
fn register<M: Model>(p: usize) -> usize {
    let n = NEXT_HANDLE.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let handle = (0x4649_usize << (usize::BITS - 16)) | (n << 4);
    live_set().push((handle, p, TypeId::of::<M>()));
    handle
}

/// The instance behind a handle, if it is a live instance of `M`.
fn lookup<M: Model>(handle: usize) -> Option<*mut Instance<M>> {
    live_set()
        .iter()
        .find(|e| e.0 == handle && e.2 == TypeId::of::<M>())
        .map(|e| e.1 as *mut Instance<M>)
}

/// Remove a handle from the registry; returns the instance it stood for.
fn unregister<M: Model>(handle: usize) -> Option<*mut Instance<M>> {
    let mut set = live_set();
    let at = set
        .iter()
        .position(|e| e.0 == handle && e.2 == TypeId::of::<M>())?;
    let (_, p, _) = set.swap_remove(at);
    if set.is_empty() {
        set.shrink_to_fit();
    }
    Some(p as *mut Instance<M>)
}

/// Where the last panic inside this library happened (set by its panic hook, read once).
static PANIC_LOCATION: Mutex<Option<String>> = Mutex::new(None);

/// Route panics inside the FMU to the FMI logger only: the library's own panic hook records where
/// it happened and prints nothing, so a host's console stays clean (the message and place reach
/// the host through its logger as an fmi2Fatal line). Each cdylib has its own standard library, so
/// this hook governs this library's panics only.
/// Not under `cfg(fuzzing)`: a fuzzer links the FMU into its own binary and needs its own hook, which
/// turns a panic (a finding) into an abort with the message.
fn install_panic_hook() {
    if cfg!(fuzzing) {
        return;
    }
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            if let Some(l) = info.location() {
                let mut slot = PANIC_LOCATION
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                *slot = Some(format!("{}:{}", l.file(), l.line()));
            }
        }));
    });
}

/// An error to report: the status and the reason.
struct Fail(Status, String);

fn err<T>(msg: impl Into<String>) -> Result<T, Fail> {
    Err(Fail(Status::Error, msg.into()))
}

/// Everything that a saved FMU state holds: what is needed to continue bit-identically.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "")]
struct Snapshot<M: Model> {
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    tolerance: Option<f64>,
    last_successful_time: f64,
    terminated_by_model: bool,
    dirty: bool,
    values: Values<M::Var>,
    model: M,
}

/// An FMU state handed to the host as `fmi2FMUstate`.
struct SnapshotBox<M: Model> {
    magic: u64,
    snap: Snapshot<M>,
}

/// One FMU instance; `fmi2Component` points to it.
pub struct Instance<M: Model> {
    magic: u64,
    /// The table's declarations, evaluated once per instance (the hot paths look them up by vr).
    defs: Vec<crate::VarDef>,
    log: Logger,
    guid: String,
    resource_dir: Option<PathBuf>,
    cur: Snapshot<M>,
    live_snapshots: HashSet<usize>,
    pending_status: CString,
}

impl<M: Model> Instance<M> {
    fn fresh(log: Logger, guid: String, resource_dir: Option<PathBuf>) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            defs: M::Var::ALL.iter().map(|v| v.def()).collect(),
            log,
            guid,
            resource_dir,
            cur: Self::initial_snapshot(),
            live_snapshots: HashSet::new(),
            pending_status: CString::default(),
        }
    }

    fn initial_snapshot() -> Snapshot<M> {
        Snapshot {
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            last_successful_time: 0.0,
            terminated_by_model: false,
            dirty: true,
            values: Values::from_start(),
            model: M::new(),
        }
    }

    /// The directory of the FMU's resources, when the host gave a usable location.
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }

    fn phase(&self) -> Option<SetPhase> {
        match self.cur.state {
            State::Instantiated => Some(SetPhase::Instantiated),
            State::InitializationMode => Some(SetPhase::Initialization),
            State::StepComplete => Some(SetPhase::Stepping),
            _ => None,
        }
    }

    /// Recompute the initial values when something changed during initialization mode.
    fn refresh_initial(&mut self) -> Result<(), Fail> {
        if self.cur.state == State::InitializationMode && self.cur.dirty {
            let start = self.cur.start_time;
            self.cur
                .model
                .initialize(&mut self.cur.values, start, &self.log)
                .or_else(|e| err(format!("initialization failed: {e}")))?;
            // No state whose outputs are not finite is accepted (issue 18): the host gets the reason
            // now, not a NaN with fmi2OK or a failure at the first step.
            self.check_finite(|| "initialization".into())?;
            self.cur.dirty = false;
        }
        Ok(())
    }

    /// Refuse a state in which any Real is not finite, naming the first such variable and, through
    /// `when` (only called then, so the hot path formats nothing), what produced it.
    fn check_finite(&self, when: impl FnOnce() -> String) -> Result<(), Fail> {
        // Entries of non-Real variables stay 0.0 in `reals`, so one pass over it checks every Real.
        match self.cur.values.reals.iter().position(|x| !x.is_finite()) {
            Some(i) => err(format!(
                "{} gives \"{}\" = {}: the parameters and inputs lead to a non-finite value",
                when(),
                self.defs[i].name,
                self.cur.values.reals[i]
            )),
            None => Ok(()),
        }
    }

    /// Check value references for a get/set of the given base type; return them as indices.
    fn check_vrs(
        &self,
        vrs: &[sys::fmi2ValueReference],
        ty: fn(&Start) -> bool,
        ty_name: &str,
    ) -> Result<(), Fail> {
        for &vr in vrs {
            let Some(d) = self.defs.get(vr as usize) else {
                return err(format!(
                    "unknown value reference {vr} (this FMU has 0..{})",
                    self.defs.len()
                ));
            };
            if !ty(&d.start) {
                return err(format!(
                    "value reference {vr} (\"{}\") is not of type {ty_name}",
                    d.name
                ));
            }
        }
        Ok(())
    }

    fn check_settable(&self, vrs: &[sys::fmi2ValueReference]) -> Result<(), Fail> {
        let Some(phase) = self.phase() else {
            return err(format!(
                "variables cannot be set in state {:?}",
                self.cur.state
            ));
        };
        for &vr in vrs {
            let d = &self.defs[vr as usize];
            if !d.settable_in(phase) {
                return err(format!(
                    "\"{}\" (causality {:?}, variability {:?}) cannot be set in state {:?}",
                    d.name, d.causality, d.variability, self.cur.state
                ));
            }
        }
        Ok(())
    }

    fn check_range(&self, vr: u32, x: f64) -> Result<(), Fail> {
        let d = &self.defs[vr as usize];
        if let Some(m) = d.min.filter(|m| x < *m) {
            return err(format!("\"{}\" = {x} is below its minimum {m}", d.name));
        }
        if let Some(m) = d.max.filter(|m| x > *m) {
            return err(format!("\"{}\" = {x} is above its maximum {m}", d.name));
        }
        Ok(())
    }

    fn after_set(&mut self) {
        self.cur.dirty = true;
    }
}

fn is_real(s: &Start) -> bool {
    matches!(s, Start::Real(_))
}
fn is_integer(s: &Start) -> bool {
    matches!(s, Start::Integer(_))
}
fn is_boolean(s: &Start) -> bool {
    matches!(s, Start::Boolean(_))
}
fn is_string(s: &Start) -> bool {
    matches!(s, Start::String(_))
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

/// Run `body` for the instance behind `c`: null and magic check, state-table check, catch_unwind,
/// logging of the outcome and the state change an error implies.
///
/// # Safety
/// `c` must be null or a pointer returned by [`instantiate`] for the same `M` and not yet freed.
unsafe fn with_instance<M: Model>(
    c: sys::fmi2Component,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Fail>,
) -> sys::fmi2Status {
    // A handle that is not a live instance of this library has no logger to report to: the FMI
    // logger is part of the instance. It gets fmi2Error and nothing behind it is read.
    let Some(ptr) = lookup::<M>(c as usize) else {
        return sys::fmi2Status_fmi2Error;
    };
    // SAFETY: the handle is in the live set, so `ptr` is an instance of `M` created by
    // `instantiate` and not yet freed (an instance is called from one thread at a time, FMI 2.0
    // 2.1.1, so no free runs concurrently). The magic is a second line of defence.
    if unsafe { (*ptr).magic } != INSTANCE_MAGIC {
        return sys::fmi2Status_fmi2Error;
    }
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: as above; the host calls one instance from one thread at a time (FMI 2.0 2.1.1),
        // so this is the only reference for the duration of the call.
        let inst = unsafe { &mut *ptr };
        if !allowed(f, inst.cur.state) {
            return Err(Fail(
                Status::Error,
                format!("illegal call in state {:?}", inst.cur.state),
            ));
        }
        body(inst)
    }));
    // SAFETY: as above; the closure's borrow has ended.
    let inst = unsafe { &mut *ptr };
    let status = match outcome {
        Ok(Ok(s)) => s,
        Ok(Err(Fail(s, msg))) => {
            let cat = match s {
                Status::Discard => Category::Discard,
                Status::Warning => Category::Warning,
                Status::Fatal => Category::Fatal,
                _ => Category::Error,
            };
            inst.log.log(s, cat, &format!("{}: {msg}", f.c_name()));
            s
        }
        Err(p) => {
            let msg = panic_message(&*p);
            let place = PANIC_LOCATION
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .take()
                .map(|l| format!(" at {l}"))
                .unwrap_or_default();
            inst.log.log(
                Status::Fatal,
                Category::Fatal,
                &format!("{}: internal error (panic{place}): {msg}", f.c_name()),
            );
            Status::Fatal
        }
    };
    match status {
        Status::Error if inst.cur.state != State::Fatal && f != Func::FreeInstance => {
            inst.cur.state = State::Error
        }
        Status::Fatal => inst.cur.state = State::Fatal,
        _ => {}
    }
    status.to_c()
}

/// A slice from a host pointer and count; `None` when the pointer is null but the count is not zero.
///
/// # Safety
/// When non-null, `p` must point to at least `n` readable elements.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], Fail> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return err(format!("null array pointer with length {n}"));
    }
    if n > MAX_VALUE_REFERENCES {
        return err(format!(
            "length {n} exceeds the limit of {MAX_VALUE_REFERENCES} values per call"
        ));
    }
    // SAFETY: non-null, and the caller guarantees `n` readable elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice from a host pointer and count.
///
/// # Safety
/// When non-null, `p` must point to at least `n` writable elements.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], Fail> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return err(format!("null output pointer with length {n}"));
    }
    if n > MAX_VALUE_REFERENCES {
        return err(format!(
            "length {n} exceeds the limit of {MAX_VALUE_REFERENCES} values per call"
        ));
    }
    // SAFETY: non-null, and the caller guarantees `n` writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A borrowed string from a host pointer.
///
/// # Safety
/// When non-null, `p` must point to a NUL-terminated string.
unsafe fn host_str<'a>(p: *const c_char, what: &str) -> Result<&'a str, Fail> {
    if p.is_null() {
        return err(format!("{what} is a null pointer"));
    }
    // SAFETY: non-null and NUL-terminated per the caller.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .or_else(|_| err(format!("{what} is not valid UTF-8")))
}

// ---------------------------------------------------------------------------------------------
// Functions without an instance

/// fmi2GetTypesPlatform.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate. Returns null (after logging the reason, when a logger was given) if the type is
/// not Co-Simulation, the GUID does not match, the name is empty or the callbacks are missing.
///
/// # Safety
/// Pointer arguments must be null or valid for their C types.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    guid_cache: &'static OnceLock<Option<[u8; 38]>>,
    instance_name: sys::fmi2String,
    fmu_type: sys::fmi2Type,
    fmu_guid: sys::fmi2String,
    resource_location: sys::fmi2String,
    functions: *const sys::fmi2CallbackFunctions,
    _visible: sys::fmi2Boolean,
    logging_on: sys::fmi2Boolean,
) -> sys::fmi2Component {
    install_panic_hook();
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null; the host passes a valid fmi2CallbackFunctions (we copy it).
        let cb = unsafe { *functions };
        if cb.logger.is_none() {
            return std::ptr::null_mut();
        }
        // SAFETY: null or NUL-terminated per the C API.
        let named = unsafe { host_str(instance_name, "instanceName") }.map(str::to_owned);
        let name = named.as_deref().unwrap_or("").to_owned();
        let log = Logger::new(cb.logger, cb.componentEnvironment, &name, logging_on != 0);
        let fail = |msg: String| {
            log.log(
                Status::Error,
                Category::Error,
                &format!("fmi2Instantiate: {msg}"),
            );
            std::ptr::null_mut()
        };
        match &named {
            Err(Fail(_, m)) => return fail(m.clone()),
            Ok(n) if n.is_empty() => return fail("instanceName is empty".into()),
            Ok(_) => {}
        }
        if fmu_type != sys::fmi2Type_fmi2CoSimulation {
            return fail(format!(
                "fmuType {fmu_type} requested; this FMU supports only Co-Simulation (fmi2CoSimulation = 1)"
            ));
        }
        // The cache holds the GUID's 38 bytes inline: a static must own no heap memory, because a
        // host that dlcloses the library never runs its destructor (valgrind showed the leak).
        let cached = guid_cache.get_or_init(|| {
            crate::description::guid::<M>()
                .ok()
                .and_then(|g| g.as_bytes().try_into().ok())
        });
        let ours = match cached {
            Some(bytes) => String::from_utf8_lossy(bytes).into_owned(),
            None => {
                let why = crate::description::guid::<M>()
                    .err()
                    .unwrap_or_else(|| "it is not 38 characters long".into());
                return fail(format!("cannot compute the model's GUID: {why}"));
            }
        };
        // SAFETY: null or NUL-terminated per the C API.
        let given = match unsafe { host_str(fmu_guid, "fmuGUID") } {
            Ok(g) => g,
            Err(Fail(_, m)) => return fail(m),
        };
        if given != ours {
            return fail(format!(
                "fmuGUID \"{given}\" does not match this binary's GUID \"{ours}\"; the modelDescription.xml belongs to another build"
            ));
        }
        let resource_dir = if resource_location.is_null() {
            None
        } else {
            // SAFETY: non-null, NUL-terminated per the C API.
            match unsafe { host_str(resource_location, "fmuResourceLocation") }
                .map_err(|Fail(_, m)| m)
                .and_then(crate::uri::resource_path)
            {
                Ok(p) => Some(p),
                Err(m) => {
                    // This FMU reads no resources, so an unusable location is not fatal.
                    log.warning(&format!(
                        "fmi2Instantiate: {m}; continuing without resources"
                    ));
                    None
                }
            }
        };
        if log.is_enabled(Category::Calls) {
            log.info(&format!(
                "fmi2Instantiate: instance \"{name}\" of {} created",
                M::info().model_identifier
            ));
        }
        let inst = Box::new(Instance::<M>::fresh(log, ours, resource_dir));
        let p = Box::into_raw(inst);
        register::<M>(p as usize) as sys::fmi2Component
    }));
    r.unwrap_or_else(|_| {
        // A panic here has no instance to log to; drop its recorded place (no heap left behind).
        PANIC_LOCATION
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take();
        std::ptr::null_mut()
    })
}

/// fmi2FreeInstance: frees the instance and any FMU states the host did not free.
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn free_instance<M: Model>(c: sys::fmi2Component) {
    // SAFETY: forwarded contract.
    let status = unsafe {
        with_instance::<M>(c, Func::FreeInstance, |inst| {
            for p in inst.live_snapshots.drain() {
                // SAFETY: every pointer in the set came from Box::into_raw in get_fmu_state and is
                // removed from the set when freed, so each is live and freed exactly once.
                let mut b = Box::from_raw(p as *mut SnapshotBox<M>);
                b.magic = FREED_MAGIC;
            }
            if inst.log.is_enabled(Category::Calls) {
                inst.log.info("fmi2FreeInstance");
            }
            Ok(Status::Ok)
        })
    };
    if status == sys::fmi2Status_fmi2OK
        && let Some(ptr) = unregister::<M>(c as usize)
    {
        // SAFETY: the handle was live and is now out of the registry, so no later call reaches
        // `ptr`; taking back the box here is the one and only free.
        let mut b = unsafe { Box::from_raw(ptr) };
        b.magic = FREED_MAGIC;
        drop(b);
    }
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `categories` must hold `n` string pointers.
pub unsafe fn set_debug_logging<M: Model>(
    c: sys::fmi2Component,
    logging_on: sys::fmi2Boolean,
    n: usize,
    categories: *const sys::fmi2String,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SetDebugLogging, |inst| {
            let cats = slice(categories, n)?;
            let mut names = Vec::with_capacity(n);
            for (i, &p) in cats.iter().enumerate() {
                names.push(host_str(p, &format!("categories[{i}]"))?);
            }
            inst.log
                .set_debug_logging(logging_on != 0, &names)
                .or_else(err)?;
            Ok(Status::Ok)
        })
    }
}

/// fmi2SetupExperiment.
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn setup_experiment<M: Model>(
    c: sys::fmi2Component,
    tolerance_defined: sys::fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: sys::fmi2Boolean,
    stop_time: f64,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SetupExperiment, |inst| {
            if !start_time.is_finite() {
                return err(format!("startTime {start_time} is not finite"));
            }
            if tolerance_defined != 0 && !(tolerance.is_finite() && tolerance > 0.0) {
                return err(format!("tolerance {tolerance} is not a positive number"));
            }
            if stop_time_defined != 0 && !(stop_time.is_finite() && stop_time >= start_time) {
                return err(format!(
                    "stopTime {stop_time} is not a finite time at or after startTime {start_time}"
                ));
            }
            inst.cur.start_time = start_time;
            inst.cur.time = start_time;
            inst.cur.last_successful_time = start_time;
            inst.cur.stop_time = (stop_time_defined != 0).then_some(stop_time);
            inst.cur.tolerance = (tolerance_defined != 0).then_some(tolerance);
            inst.cur.dirty = true;
            if inst.log.is_enabled(Category::Calls) {
                inst.log.info(&format!(
                    "fmi2SetupExperiment: start {start_time}, stop {:?}, tolerance {:?}",
                    inst.cur.stop_time, inst.cur.tolerance
                ));
            }
            Ok(Status::Ok)
        })
    }
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn enter_initialization_mode<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::EnterInitializationMode, |inst| {
            inst.cur.state = State::InitializationMode;
            inst.cur.dirty = true;
            Ok(Status::Ok)
        })
    }
}

/// fmi2ExitInitializationMode: validates the parameters and computes the initial state.
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn exit_initialization_mode<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::ExitInitializationMode, |inst| {
            inst.cur.dirty = true;
            inst.refresh_initial()?;
            inst.cur.time = inst.cur.start_time;
            inst.cur.last_successful_time = inst.cur.start_time;
            inst.cur.state = State::StepComplete;
            Ok(Status::Ok)
        })
    }
}

/// fmi2Terminate.
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn terminate<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::Terminate, |inst| {
            inst.cur.state = State::Terminated;
            Ok(Status::Ok)
        })
    }
}

/// fmi2Reset: back to the instantiated state with start values; logging settings are kept.
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn reset<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::Reset, |inst| {
            inst.cur = Instance::<M>::initial_snapshot();
            Ok(Status::Ok)
        })
    }
}

/// No getter returns fmi2OK with a non-finite Real (issue 18), from any state (fmi2GetReal is also
/// allowed after an error, for diagnosis).
fn reals_finite<M: Model>(inst: &Instance<M>, vrs: &[sys::fmi2ValueReference]) -> Result<(), Fail> {
    match vrs
        .iter()
        .find(|&&r| !inst.cur.values.reals[r as usize].is_finite())
    {
        Some(&r) => err(format!(
            "\"{}\" is {}: no finite value to return (state {:?})",
            inst.defs[r as usize].name, inst.cur.values.reals[r as usize], inst.cur.state
        )),
        None => Ok(()),
    }
}

fn nothing_to_check<M: Model>(_: &Instance<M>, _: &[sys::fmi2ValueReference]) -> Result<(), Fail> {
    Ok(())
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $func:expr, $cty:ty, $check:ident, $check_out:ident, $tyname:literal, |$inst:ident, $i:ident| $read:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` must be null or a live instance of `M`; `vr` and `value` must hold `nvr` elements.
        pub unsafe fn $name<M: Model>(
            c: sys::fmi2Component,
            vr: *const sys::fmi2ValueReference,
            nvr: usize,
            value: *mut $cty,
        ) -> sys::fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                with_instance::<M>(c, $func, |$inst| {
                    let vrs = slice(vr, nvr)?;
                    let out = slice_mut(value, nvr)?;
                    $inst.check_vrs(vrs, $check, $tyname)?;
                    $inst.refresh_initial()?;
                    for (o, &r) in out.iter_mut().zip(vrs) {
                        let $i = r as usize;
                        *o = $read;
                    }
                    $check_out(&$inst, vrs)?;
                    Ok(Status::Ok)
                })
            }
        }
    };
}

getter!(
    /// fmi2GetReal.
    get_real, Func::GetReal, f64, is_real, reals_finite, "Real", |inst, i| inst.cur.values.reals[i]
);
getter!(
    /// fmi2GetInteger.
    get_integer, Func::GetInteger, sys::fmi2Integer, is_integer, nothing_to_check, "Integer", |inst, i| inst.cur.values.integers[i]
);
getter!(
    /// fmi2GetBoolean.
    get_boolean, Func::GetBoolean, sys::fmi2Boolean, is_boolean, nothing_to_check, "Boolean", |inst, i| sys::fmi2Boolean::from(inst.cur.values.booleans[i])
);
getter!(
    /// fmi2GetString: the pointers stay valid until the next call that sets a string or frees the instance.
    get_string, Func::GetString, sys::fmi2String, is_string, nothing_to_check, "String", |inst, i| inst.cur.values.strings[i].as_ptr()
);

/// fmi2SetReal: refuses non-finite values, values outside [min, max] and variables that cannot be set
/// in the current state, before anything is changed.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `vr` and `value` must hold `nvr` elements.
pub unsafe fn set_real<M: Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SetReal, |inst| {
            let vrs = slice(vr, nvr)?;
            let vals = slice(value, nvr)?;
            inst.check_vrs(vrs, is_real, "Real")?;
            inst.check_settable(vrs)?;
            for (&r, &x) in vrs.iter().zip(vals) {
                if !x.is_finite() {
                    let name = inst.defs[r as usize].name;
                    return err(format!("\"{name}\" = {x}: non-finite values are refused"));
                }
                inst.check_range(r, x)?;
            }
            for (&r, &x) in vrs.iter().zip(vals) {
                inst.cur.values.reals[r as usize] = x;
            }
            inst.after_set();
            Ok(Status::Ok)
        })
    }
}

/// fmi2SetInteger.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `vr` and `value` must hold `nvr` elements.
pub unsafe fn set_integer<M: Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Integer,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SetInteger, |inst| {
            let vrs = slice(vr, nvr)?;
            let vals = slice(value, nvr)?;
            inst.check_vrs(vrs, is_integer, "Integer")?;
            inst.check_settable(vrs)?;
            for (&r, &x) in vrs.iter().zip(vals) {
                inst.check_range(r, f64::from(x))?;
            }
            for (&r, &x) in vrs.iter().zip(vals) {
                inst.cur.values.integers[r as usize] = x;
            }
            inst.after_set();
            Ok(Status::Ok)
        })
    }
}

/// fmi2SetBoolean (any non-zero value is true).
///
/// # Safety
/// `c` must be null or a live instance of `M`; `vr` and `value` must hold `nvr` elements.
pub unsafe fn set_boolean<M: Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Boolean,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SetBoolean, |inst| {
            let vrs = slice(vr, nvr)?;
            let vals = slice(value, nvr)?;
            inst.check_vrs(vrs, is_boolean, "Boolean")?;
            inst.check_settable(vrs)?;
            for (&r, &x) in vrs.iter().zip(vals) {
                inst.cur.values.booleans[r as usize] = x != 0;
            }
            inst.after_set();
            Ok(Status::Ok)
        })
    }
}

/// fmi2SetString (the strings are copied).
///
/// # Safety
/// `c` must be null or a live instance of `M`; `vr` and `value` must hold `nvr` elements, each string
/// NUL-terminated.
pub unsafe fn set_string<M: Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2String,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SetString, |inst| {
            let vrs = slice(vr, nvr)?;
            let vals = slice(value, nvr)?;
            inst.check_vrs(vrs, is_string, "String")?;
            inst.check_settable(vrs)?;
            let mut copies = Vec::with_capacity(nvr);
            for (i, &p) in vals.iter().enumerate() {
                copies.push(to_cstring(host_str(p, &format!("value[{i}]"))?));
            }
            for (&r, s) in vrs.iter().zip(copies) {
                inst.cur.values.strings[r as usize] = s;
            }
            inst.after_set();
            Ok(Status::Ok)
        })
    }
}

/// fmi2GetFMUstate: a copy of everything needed to continue; reuses `*state` when it is ours.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `state` must be null or point to an `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::GetFMUstate, |inst| {
            if state.is_null() {
                return err("FMUstate is a null pointer");
            }
            let existing = *state;
            let snap = inst.cur.clone();
            if !existing.is_null() {
                if !inst.live_snapshots.contains(&(existing as usize)) {
                    return err("*FMUstate is neither null nor a state of this instance");
                }
                // SAFETY: the pointer is in our live set, so it is a SnapshotBox<M> we allocated.
                (*(existing.cast::<SnapshotBox<M>>())).snap = snap;
                return Ok(Status::Ok);
            }
            let b = Box::new(SnapshotBox {
                magic: SNAPSHOT_MAGIC,
                snap,
            });
            let p = Box::into_raw(b);
            inst.live_snapshots.insert(p as usize);
            *state = p.cast();
            Ok(Status::Ok)
        })
    }
}

/// Look up an FMU state of this instance.
fn own_snapshot<M: Model>(
    inst: &Instance<M>,
    state: sys::fmi2FMUstate,
) -> Result<&'static SnapshotBox<M>, Fail> {
    if state.is_null() {
        return err("FMUstate is a null pointer");
    }
    if !inst.live_snapshots.contains(&(state as usize)) {
        return err("FMUstate was not created by this instance, or was already freed");
    }
    // SAFETY: in the live set, hence a SnapshotBox<M> allocated by get_fmu_state or deserialize and
    // not yet freed; it lives until free_fmu_state or free_instance, which need `&mut inst`.
    let b = unsafe { &*state.cast::<SnapshotBox<M>>() };
    if b.magic != SNAPSHOT_MAGIC {
        return err("FMUstate is corrupted");
    }
    Ok(b)
}

/// fmi2SetFMUstate: restore everything, including the state-machine state it was taken in.
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn set_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SetFMUstate, |inst| {
            let snap = own_snapshot(inst, state)?.snap.clone();
            inst.cur = snap;
            Ok(Status::Ok)
        })
    }
}

/// fmi2FreeFMUstate: frees `*state` and sets it to null.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `state` must be null or point to an `fmi2FMUstate`.
pub unsafe fn free_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::FreeFMUstate, |inst| {
            if state.is_null() {
                return err("FMUstate is a null pointer");
            }
            let p = *state;
            if p.is_null() {
                return Ok(Status::Ok);
            }
            own_snapshot(inst, p)?;
            inst.live_snapshots.remove(&(p as usize));
            // SAFETY: checked to be ours and live, now removed from the set: freed exactly once.
            let mut b = Box::from_raw(p.cast::<SnapshotBox<M>>());
            b.magic = FREED_MAGIC;
            drop(b);
            *state = std::ptr::null_mut();
            Ok(Status::Ok)
        })
    }
}

fn payload_digest(payload: &[u8]) -> [u8; 32] {
    use sha2::Digest;
    sha2::Sha256::digest(payload).into()
}

/// The serialized bytes of a snapshot: tag, layout version, GUID, payload length, SHA-256 of the
/// payload, payload.
fn encode<M: Model>(guid: &str, snap: &Snapshot<M>) -> Result<Vec<u8>, Fail> {
    let payload =
        postcard::to_allocvec(snap).or_else(|e| err(format!("cannot serialize state: {e}")))?;
    let mut out = Vec::with_capacity(payload.len() + 96);
    out.extend_from_slice(SERIAL_TAG);
    out.extend_from_slice(&SERIAL_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload_digest(&payload));
    out.extend_from_slice(&payload);
    Ok(out)
}

fn decode<M: Model>(guid: &str, bytes: &[u8]) -> Result<Snapshot<M>, Fail> {
    let mut at = 0usize;
    let mut take = |n: usize, what: &str| -> Result<&[u8], Fail> {
        let s = bytes.get(at..at.saturating_add(n)).ok_or_else(|| {
            Fail(
                Status::Error,
                format!("serialized state ends inside the {what}"),
            )
        })?;
        at += n;
        Ok(s)
    };
    if take(8, "tag")? != SERIAL_TAG {
        return err("serialized state does not start with the FMI2RSST tag");
    }
    let mut u32b = [0u8; 4];
    u32b.copy_from_slice(take(4, "version")?);
    let version = u32::from_le_bytes(u32b);
    if version != SERIAL_VERSION {
        return err(format!(
            "serialized state has layout version {version}, this FMU reads version {SERIAL_VERSION}"
        ));
    }
    u32b.copy_from_slice(take(4, "GUID length")?);
    let glen = u32::from_le_bytes(u32b) as usize;
    let g = take(glen, "GUID")?;
    if g != guid.as_bytes() {
        return err(format!(
            "serialized state belongs to GUID \"{}\", this FMU is \"{guid}\"",
            String::from_utf8_lossy(g)
        ));
    }
    let mut u64b = [0u8; 8];
    u64b.copy_from_slice(take(8, "payload length")?);
    let plen = usize::try_from(u64::from_le_bytes(u64b)).unwrap_or(usize::MAX);
    let mut digest = [0u8; 32];
    digest.copy_from_slice(take(32, "checksum")?);
    let payload = take(plen, "payload")?;
    // Bytes after the payload are ignored: a host may pass the (larger) buffer it serialized into.
    if payload_digest(payload) != digest {
        return err(
            "serialized state is corrupted: its SHA-256 checksum does not match the payload",
        );
    }
    let snap: Snapshot<M> = postcard::from_bytes(payload)
        .or_else(|e| err(format!("serialized state payload is malformed: {e}")))?;
    let n = M::Var::ALL.len();
    let v = &snap.values;
    if v.reals.len() != n || v.integers.len() != n || v.booleans.len() != n || v.strings.len() != n
    {
        return err(format!(
            "serialized state holds {} variables, this FMU has {n}",
            v.reals.len()
        ));
    }
    // A well-formed state must also be one the FMU could have been in: finite values and times,
    // and whatever the model checks of its own state (a quaternion's norm, say).
    if let Some(i) = v.reals.iter().position(|x| !x.is_finite()) {
        return err(format!(
            "serialized state holds a non-finite value for \"{}\"",
            M::Var::ALL[i].def().name
        ));
    }
    let times = [
        ("time", snap.time),
        ("start time", snap.start_time),
        ("last successful time", snap.last_successful_time),
        ("stop time", snap.stop_time.unwrap_or(0.0)),
        ("tolerance", snap.tolerance.unwrap_or(0.0)),
    ];
    if let Some((what, x)) = times.iter().find(|(_, x)| !x.is_finite()) {
        return err(format!("serialized state holds a non-finite {what} ({x})"));
    }
    // The clock runs from fmi2ExitInitializationMode on; before that only the stop is checked.
    let stepping = matches!(
        snap.state,
        State::StepComplete | State::StepFailed | State::Terminated
    );
    let ordered =
        snap.start_time <= snap.last_successful_time && snap.last_successful_time <= snap.time;
    if (stepping && !ordered) || snap.stop_time.is_some_and(|s| s < snap.start_time) {
        return err(format!(
            "serialized state holds times out of order (start {}, last successful {}, now {}, stop {:?})",
            snap.start_time, snap.last_successful_time, snap.time, snap.stop_time
        ));
    }
    if matches!(
        snap.state,
        State::Fatal | State::StepInProgress | State::StepCanceled
    ) {
        return err(format!(
            "serialized state is in state {:?}, which no saved state can be in",
            snap.state
        ));
    }
    for (k, var) in M::Var::ALL.iter().enumerate() {
        let d = var.def();
        let x = match d.start {
            Start::Real(_) => v.reals[k],
            Start::Integer(_) => f64::from(v.integers[k]),
            _ => continue,
        };
        if d.min.is_some_and(|m| x < m) || d.max.is_some_and(|m| x > m) {
            return err(format!(
                "serialized state holds \"{}\" = {x}, outside [{:?}, {:?}]",
                d.name, d.min, d.max
            ));
        }
    }
    snap.model.check_state().or_else(|e| {
        err(format!(
            "serialized state is not a valid state of this model: {e}"
        ))
    })?;
    Ok(snap)
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `size` must be null or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    size: *mut usize,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SerializedFMUstateSize, |inst| {
            if size.is_null() {
                return err("size is a null pointer");
            }
            let b = own_snapshot(inst, state)?;
            *size = encode(&inst.guid, &b.snap)?.len();
            Ok(Status::Ok)
        })
    }
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `out` must hold `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    out: *mut sys::fmi2Byte,
    size: usize,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SerializeFMUstate, |inst| {
            let b = own_snapshot(inst, state)?;
            let bytes = encode(&inst.guid, &b.snap)?;
            if size < bytes.len() {
                return err(format!(
                    "buffer of {size} bytes given, the state needs {} (fmi2SerializedFMUstateSize)",
                    bytes.len()
                ));
            }
            if out.is_null() {
                return err("serializedState is a null pointer");
            }
            // A larger buffer is fine: the bytes past the state are left as they are.
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), out.cast::<u8>(), bytes.len());
            Ok(Status::Ok)
        })
    }
}

/// fmi2DeSerializeFMUstate: checks tag, version, GUID and lengths, then creates a new FMU state.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `bytes` must hold `size` bytes; `state` must be null
/// or point to an `fmi2FMUstate`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: sys::fmi2Component,
    bytes: *const sys::fmi2Byte,
    size: usize,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::DeSerializeFMUstate, |inst| {
            if state.is_null() {
                return err("FMUstate is a null pointer");
            }
            if bytes.is_null() {
                return err("serializedState is a null pointer");
            }
            let data = std::slice::from_raw_parts(bytes.cast::<u8>(), size);
            let snap = decode::<M>(&inst.guid, data)?;
            let existing = *state;
            if !existing.is_null() && inst.live_snapshots.contains(&(existing as usize)) {
                (*(existing.cast::<SnapshotBox<M>>())).snap = snap;
                return Ok(Status::Ok);
            }
            let p = Box::into_raw(Box::new(SnapshotBox {
                magic: SNAPSHOT_MAGIC,
                snap,
            }));
            inst.live_snapshots.insert(p as usize);
            *state = p.cast();
            Ok(Status::Ok)
        })
    }
}

/// fmi2GetDirectionalDerivative: not supported (providesDirectionalDerivative = false).
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn get_directional_derivative<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::GetDirectionalDerivative, |_| {
            err("not supported: the FMU declares providesDirectionalDerivative=\"false\"")
        })
    }
}

/// fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false).
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn set_real_input_derivatives<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::SetRealInputDerivatives, |_| {
            err("not supported: the FMU declares canInterpolateInputs=\"false\"")
        })
    }
}

/// fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn get_real_output_derivatives<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::GetRealOutputDerivatives, |_| {
            err("not supported: the FMU declares maxOutputDerivativeOrder=\"0\"")
        })
    }
}

/// fmi2DoStep: checks the communication point, the step size and the stop time, runs the model,
/// and refuses to report success when any Real became non-finite.
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn do_step<M: Model>(
    c: sys::fmi2Component,
    t: f64,
    h: f64,
    _no_set_fmu_state_prior: sys::fmi2Boolean,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::DoStep, |inst| {
            if !(h.is_finite() && h > 0.0) {
                return err(format!(
                    "communicationStepSize {h} must be a positive number"
                ));
            }
            if !t.is_finite() {
                return err(format!("currentCommunicationPoint {t} is not finite"));
            }
            let now = inst.cur.time;
            let tol = time_tolerance(now, h);
            if (t - now).abs() > tol {
                return err(format!(
                    "currentCommunicationPoint {t} does not match the FMU's time {now} (tolerance {tol:e})"
                ));
            }
            let end = t + h;
            if !end.is_finite() {
                return err(format!("a step of {h} from {t} ends at {end}"));
            }
            if let Some(stop) = inst.cur.stop_time
                && end > stop + time_tolerance(stop, h)
            {
                return err(format!("a step to {end} passes the stop time {stop}"));
            }
            if inst.log.is_enabled(Category::Calls) {
                inst.log.info(&format!("fmi2DoStep: t = {t}, h = {h}"));
            }
            let cur = &mut inst.cur;
            match cur.model.do_step(&mut cur.values, t, h, &inst.log) {
                Ok(()) => {}
                Err(StepError::Discard {
                    reason,
                    last_successful_time,
                }) if last_successful_time.is_finite()
                    && (t..=end).contains(&last_successful_time) =>
                {
                    cur.state = State::StepFailed;
                    cur.terminated_by_model = true;
                    cur.last_successful_time = last_successful_time;
                    cur.time = last_successful_time;
                    return Err(Fail(Status::Discard, reason));
                }
                Err(StepError::Discard {
                    reason,
                    last_successful_time,
                }) => {
                    return err(format!(
                        "{reason}; the model's last successful time {last_successful_time} is not \
                         within the step from {t} to {end}"
                    ));
                }
                Err(StepError::Error(reason)) => return err(reason),
            }
            inst.check_finite(|| format!("the step from {t} to {end}"))?;
            let cur = &mut inst.cur;
            cur.time = end;
            cur.last_successful_time = end;
            Ok(Status::Ok)
        })
    }
}

/// fmi2CancelStep: never legal (canRunAsynchronuously = false, so no step is ever in progress).
///
/// # Safety
/// `c` must be null or a live instance of `M`.
pub unsafe fn cancel_step<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::CancelStep, |_| {
            err("not supported: the FMU declares canRunAsynchronuously=\"false\"")
        })
    }
}

fn status_kind_name(s: sys::fmi2StatusKind) -> String {
    match s {
        sys::fmi2StatusKind_fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        sys::fmi2StatusKind_fmi2PendingStatus => "fmi2PendingStatus".into(),
        sys::fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        sys::fmi2StatusKind_fmi2Terminated => "fmi2Terminated".into(),
        other => format!("unknown status kind {other}"),
    }
}

/// fmi2GetStatus: fmi2DoStepStatus is only defined after fmi2Pending, which this FMU never returns.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `value` must be null or writable.
pub unsafe fn get_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut sys::fmi2Status,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::GetStatus, |_| {
            if value.is_null() {
                return err("value is a null pointer");
            }
            Err(Fail(
                Status::Discard,
                format!(
                    "{} is not available as fmi2Status: no asynchronous step is ever pending",
                    status_kind_name(s)
                ),
            ))
        })
    }
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `value` must be null or writable.
pub unsafe fn get_real_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut f64,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::GetRealStatus, |inst| {
            if value.is_null() {
                return err("value is a null pointer");
            }
            if s == sys::fmi2StatusKind_fmi2LastSuccessfulTime {
                *value = inst.cur.last_successful_time;
                return Ok(Status::Ok);
            }
            Err(Fail(
                Status::Discard,
                format!("{} is not a Real status", status_kind_name(s)),
            ))
        })
    }
}

/// fmi2GetIntegerStatus: FMI 2.0 defines no Integer status.
///
/// # Safety
/// `c` must be null or a live instance of `M`; `value` must be null or writable.
pub unsafe fn get_integer_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut sys::fmi2Integer,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::GetIntegerStatus, |_| {
            if value.is_null() {
                return err("value is a null pointer");
            }
            Err(Fail(
                Status::Discard,
                format!("{} is not an Integer status", status_kind_name(s)),
            ))
        })
    }
}

/// fmi2GetBooleanStatus: fmi2Terminated (true after the model asked to stop with fmi2Discard).
///
/// # Safety
/// `c` must be null or a live instance of `M`; `value` must be null or writable.
pub unsafe fn get_boolean_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::GetBooleanStatus, |inst| {
            if value.is_null() {
                return err("value is a null pointer");
            }
            if s == sys::fmi2StatusKind_fmi2Terminated {
                *value = sys::fmi2Boolean::from(inst.cur.terminated_by_model);
                return Ok(Status::Ok);
            }
            Err(Fail(
                Status::Discard,
                format!("{} is not a Boolean status", status_kind_name(s)),
            ))
        })
    }
}

/// fmi2GetStringStatus: fmi2PendingStatus, always empty (no step is ever pending).
///
/// # Safety
/// `c` must be null or a live instance of `M`; `value` must be null or writable.
pub unsafe fn get_string_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut sys::fmi2String,
) -> sys::fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, Func::GetStringStatus, |inst| {
            if value.is_null() {
                return err("value is a null pointer");
            }
            if s == sys::fmi2StatusKind_fmi2PendingStatus {
                *value = inst.pending_status.as_ptr();
                return Ok(Status::Ok);
            }
            Err(Fail(
                Status::Discard,
                format!("{} is not a String status", status_kind_name(s)),
            ))
        })
    }
}

/// Export every FMI 2.0 Co-Simulation function for a [`Model`](crate::Model) type, with the C names
/// of the standard. Each function is checked at compile time against the function-pointer type that
/// bindgen generated from the official `fmi2FunctionTypes.h`.
///
/// Invoke once, in the FMU's cdylib crate: `fmi2::export_fmu!(MyModel);`
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use $crate::api;
            use $crate::sys;

            static GUID: ::std::sync::OnceLock<::std::option::Option<[u8; 38]>> =
                ::std::sync::OnceLock::new();

            #[unsafe(no_mangle)]
            extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                api::get_types_platform()
            }
            #[unsafe(no_mangle)]
            extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                api::get_version()
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SetDebugLogging(
                c: sys::fmi2Component,
                on: sys::fmi2Boolean,
                n: usize,
                cats: *const sys::fmi2String,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::set_debug_logging::<$model>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2Instantiate(
                name: sys::fmi2String,
                ty: sys::fmi2Type,
                guid: sys::fmi2String,
                res: sys::fmi2String,
                f: *const sys::fmi2CallbackFunctions,
                vis: sys::fmi2Boolean,
                log: sys::fmi2Boolean,
            ) -> sys::fmi2Component {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::instantiate::<$model>(&GUID, name, ty, guid, res, f, vis, log) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2FreeInstance(c: sys::fmi2Component) {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::free_instance::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SetupExperiment(
                c: sys::fmi2Component,
                td: sys::fmi2Boolean,
                tol: sys::fmi2Real,
                t0: sys::fmi2Real,
                sd: sys::fmi2Boolean,
                t1: sys::fmi2Real,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::setup_experiment::<$model>(c, td, tol, t0, sd, t1) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2EnterInitializationMode(
                c: sys::fmi2Component,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::enter_initialization_mode::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2ExitInitializationMode(
                c: sys::fmi2Component,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::exit_initialization_mode::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2Terminate(c: sys::fmi2Component) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::terminate::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2Reset(c: sys::fmi2Component) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::reset::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetReal(
                c: sys::fmi2Component,
                vr: *const sys::fmi2ValueReference,
                n: usize,
                v: *mut sys::fmi2Real,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_real::<$model>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetInteger(
                c: sys::fmi2Component,
                vr: *const sys::fmi2ValueReference,
                n: usize,
                v: *mut sys::fmi2Integer,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_integer::<$model>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetBoolean(
                c: sys::fmi2Component,
                vr: *const sys::fmi2ValueReference,
                n: usize,
                v: *mut sys::fmi2Boolean,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_boolean::<$model>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetString(
                c: sys::fmi2Component,
                vr: *const sys::fmi2ValueReference,
                n: usize,
                v: *mut sys::fmi2String,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_string::<$model>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SetReal(
                c: sys::fmi2Component,
                vr: *const sys::fmi2ValueReference,
                n: usize,
                v: *const sys::fmi2Real,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::set_real::<$model>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SetInteger(
                c: sys::fmi2Component,
                vr: *const sys::fmi2ValueReference,
                n: usize,
                v: *const sys::fmi2Integer,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::set_integer::<$model>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SetBoolean(
                c: sys::fmi2Component,
                vr: *const sys::fmi2ValueReference,
                n: usize,
                v: *const sys::fmi2Boolean,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::set_boolean::<$model>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SetString(
                c: sys::fmi2Component,
                vr: *const sys::fmi2ValueReference,
                n: usize,
                v: *const sys::fmi2String,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::set_string::<$model>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetFMUstate(
                c: sys::fmi2Component,
                s: *mut sys::fmi2FMUstate,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_fmu_state::<$model>(c, s) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SetFMUstate(
                c: sys::fmi2Component,
                s: sys::fmi2FMUstate,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::set_fmu_state::<$model>(c, s) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2FreeFMUstate(
                c: sys::fmi2Component,
                s: *mut sys::fmi2FMUstate,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::free_fmu_state::<$model>(c, s) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: sys::fmi2Component,
                s: sys::fmi2FMUstate,
                size: *mut usize,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::serialized_fmu_state_size::<$model>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SerializeFMUstate(
                c: sys::fmi2Component,
                s: sys::fmi2FMUstate,
                b: *mut sys::fmi2Byte,
                size: usize,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::serialize_fmu_state::<$model>(c, s, b, size) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: sys::fmi2Component,
                b: *const sys::fmi2Byte,
                size: usize,
                s: *mut sys::fmi2FMUstate,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::deserialize_fmu_state::<$model>(c, b, size, s) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: sys::fmi2Component,
                _u: *const sys::fmi2ValueReference,
                _nu: usize,
                _k: *const sys::fmi2ValueReference,
                _nk: usize,
                _dk: *const sys::fmi2Real,
                _du: *mut sys::fmi2Real,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_directional_derivative::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: sys::fmi2Component,
                _vr: *const sys::fmi2ValueReference,
                _n: usize,
                _o: *const sys::fmi2Integer,
                _v: *const sys::fmi2Real,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::set_real_input_derivatives::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: sys::fmi2Component,
                _vr: *const sys::fmi2ValueReference,
                _n: usize,
                _o: *const sys::fmi2Integer,
                _v: *mut sys::fmi2Real,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_real_output_derivatives::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2DoStep(
                c: sys::fmi2Component,
                t: sys::fmi2Real,
                h: sys::fmi2Real,
                ns: sys::fmi2Boolean,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::do_step::<$model>(c, t, h, ns) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2CancelStep(c: sys::fmi2Component) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::cancel_step::<$model>(c) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetStatus(
                c: sys::fmi2Component,
                s: sys::fmi2StatusKind,
                v: *mut sys::fmi2Status,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_status::<$model>(c, s, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetRealStatus(
                c: sys::fmi2Component,
                s: sys::fmi2StatusKind,
                v: *mut sys::fmi2Real,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_real_status::<$model>(c, s, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetIntegerStatus(
                c: sys::fmi2Component,
                s: sys::fmi2StatusKind,
                v: *mut sys::fmi2Integer,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_integer_status::<$model>(c, s, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetBooleanStatus(
                c: sys::fmi2Component,
                s: sys::fmi2StatusKind,
                v: *mut sys::fmi2Boolean,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_boolean_status::<$model>(c, s, v) }
            }
            #[unsafe(no_mangle)]
            unsafe extern "C" fn fmi2GetStringStatus(
                c: sys::fmi2Component,
                s: sys::fmi2StatusKind,
                v: *mut sys::fmi2String,
            ) -> sys::fmi2Status {
                // SAFETY: the host upholds the C API's contract for these arguments.
                unsafe { api::get_string_status::<$model>(c, s, v) }
            }

            // Compile-time check: each function has exactly the signature of the official header.
            const _: sys::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            const _: sys::fmi2GetVersionTYPE = Some(fmi2GetVersion);
            const _: sys::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
            const _: sys::fmi2InstantiateTYPE = Some(fmi2Instantiate);
            const _: sys::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
            const _: sys::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
            const _: sys::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
            const _: sys::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
            const _: sys::fmi2TerminateTYPE = Some(fmi2Terminate);
            const _: sys::fmi2ResetTYPE = Some(fmi2Reset);
            const _: sys::fmi2GetRealTYPE = Some(fmi2GetReal);
            const _: sys::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
            const _: sys::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
            const _: sys::fmi2GetStringTYPE = Some(fmi2GetString);
            const _: sys::fmi2SetRealTYPE = Some(fmi2SetReal);
            const _: sys::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
            const _: sys::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
            const _: sys::fmi2SetStringTYPE = Some(fmi2SetString);
            const _: sys::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
            const _: sys::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
            const _: sys::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
            const _: sys::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
            const _: sys::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
            const _: sys::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
            const _: sys::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
            const _: sys::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
            const _: sys::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
            const _: sys::fmi2DoStepTYPE = Some(fmi2DoStep);
            const _: sys::fmi2CancelStepTYPE = Some(fmi2CancelStep);
            const _: sys::fmi2GetStatusTYPE = Some(fmi2GetStatus);
            const _: sys::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
            const _: sys::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
            const _: sys::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
            const _: sys::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        };
    };
}
