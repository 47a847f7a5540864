//! FMI 3.0 Co-Simulation FMUs beside FMI 2.0 ones: loading (`open`, reached through
//! [`Fmu::open`]) and instances ([`Instance3`], a [`Slave`]).
//!
//! The master plans a system from FMI 2.0 descriptions: an FMI 3.0 FMU's [`Fmu::md`] is the FMI
//! 2.0 view of its description ([`model_description::fmi3::to_fmi2`]), with the same value
//! references, so a plan, its records, sweeps and the Python package treat both alike. What
//! differs is the calls: FMI 3.0 has no fmi3SetupExperiment (its arguments go to
//! fmi3EnterInitializationMode), typed getters and setters with a value count, a C `bool`
//! Boolean, Enumerations as Int64, fmi3DoStep's out-arguments instead of status queries, and a
//! logger that is not variadic. Only Co-Simulation without Event Mode, early return or
//! intermediate update is used; FMI 3.0 Model Exchange is refused.

use crate::Error;
use crate::fmu::{Binary as Tables, Counts, Fmu, LogBook, LogSink, load_host_libraries};
use crate::slave::{Slave, length_mismatch};
use crate::unpack::unpack;
use fmi2_abi::sys3;
use model_description::fmi3::Fmi3ModelDescription;
use model_description::{BaseType, error_chain};
use std::collections::HashSet;
use std::ffi::{CStr, CString, c_char, c_void};
use std::path::Path;
use std::sync::atomic::AtomicUsize;
use std::sync::{Arc, Mutex};

/// The FMI 3.0 side of a loaded FMU: its functions and its own description.
#[derive(Clone)]
pub struct Binary {
    /// The common FMI 3.0 functions.
    pub(crate) functions: fmi2_abi::Fmi3Functions,
    /// The Co-Simulation functions, for an FMU that declares Co-Simulation.
    pub(crate) cs: Option<fmi2_abi::Fmi3CoSimulationFunctions>,
    /// The FMI 3.0 description as read (the FMU's [`Fmu::md`] is its FMI 2.0 view).
    pub description: Fmi3ModelDescription,
}

impl Fmu {
    /// The FMI version of the FMU: "2.0", or the FMI 3.0 description's `fmiVersion`.
    pub fn fmi_version(&self) -> &str {
        match &self.binary {
            Tables::Fmi2 { .. } => "2.0",
            Tables::Fmi3(b) => &b.description.fmi_version,
        }
    }

    /// The FMI 3.0 description, for an FMI 3.0 FMU.
    pub fn fmi3_description(&self) -> Option<&Fmi3ModelDescription> {
        match &self.binary {
            Tables::Fmi2 { .. } => None,
            Tables::Fmi3(b) => Some(&b.description),
        }
    }

    /// Whether the FMU is an FMI 3.0 one.
    pub fn is_fmi3(&self) -> bool {
        matches!(self.binary, Tables::Fmi3(_))
    }

    /// The Model Exchange functions of an FMI 2.0 binary that has them.
    #[cfg(feature = "me")]
    pub(crate) fn me(&self) -> Option<fmi2_abi::ModelExchangeFunctions> {
        match &self.binary {
            Tables::Fmi2 { me, .. } => *me,
            Tables::Fmi3(_) => None,
        }
    }
}

/// Whether the FMU at `path` declares FMI 3.x, from the root element's `fmiVersion` (read from
/// the archive before anything is unpacked). An archive or description that cannot be read this
/// way is left to the FMI 2.0 path, which reports what is wrong with it as it always has; a
/// version that is neither 2.0 nor 3.x is refused here.
pub(crate) fn declares_fmi3(path: &Path) -> Result<bool, Error> {
    let limits = system_description::archive::Limits::default();
    let Ok(Some(bytes)) =
        system_description::archive::read_entry(path, "modelDescription.xml", limits)
    else {
        return Ok(false);
    };
    let Ok(version) = model_description::fmi3::fmi_version(&String::from_utf8_lossy(&bytes)) else {
        return Ok(false);
    };
    if version == "2.0" {
        return Ok(false);
    }
    if version.starts_with("3.") {
        return Ok(true);
    }
    Err(Error::ModelDescription {
        path: path.to_path_buf(),
        reason: format!("fmiVersion is \"{version}\": this master reads FMI 2.0 and FMI 3.x FMUs"),
    })
}

/// The description of an FMU from its modelDescription.xml text, whichever FMI version it
/// declares: an FMI 2.0 one as read, an FMI 3.x one as its FMI 2.0 view. For the readers that
/// do not load the binary (the `--fmu` override's names, a lone FMU's experiment).
pub fn read_description(
    path: &Path,
    xml: &str,
) -> Result<model_description::ModelDescription, Error> {
    let bad = |reason: String| Error::ModelDescription {
        path: path.to_path_buf(),
        reason,
    };
    match model_description::fmi3::fmi_version(xml) {
        Ok(v) if v.starts_with("3.") => model_description::fmi3::read_with_fmi2_view(xml)
            .map(|(_, view)| view)
            .map_err(|e| bad(format!("FMI 3.0: {}", error_chain(&e)))),
        Ok(v) if v != "2.0" => Err(bad(format!(
            "fmiVersion is \"{v}\": this master reads FMI 2.0 and FMI 3.x FMUs"
        ))),
        _ => model_description::ModelDescription::from_xml(xml).map_err(|e| bad(error_chain(&e))),
    }
}

/// Unpack, read and load an FMI 3.0 FMU: its description, resources and the host's FMI 3.0
/// binary folder (a platform tuple such as `x86_64-linux`), the common functions and, when it
/// declares Co-Simulation, those of Co-Simulation; fmi3GetVersion must say 3.x.
pub(crate) fn open(path: &Path) -> Result<Arc<Fmu>, Error> {
    let host = fmi2_abi::fmi3_host_platform();
    let plat_dir = host.map_or(String::new(), |(plat, _)| format!("binaries/{plat}/"));
    let needed = |name: &str| {
        name == "modelDescription.xml"
            || name.starts_with("resources/")
            || (!plat_dir.is_empty() && name.starts_with(plat_dir.as_str()))
    };
    let dir = unpack(path, &plat_dir, &needed)?;
    let bad = |reason: String| Error::ModelDescription {
        path: path.to_path_buf(),
        reason,
    };
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml"))
        .map_err(|_| bad("cannot read the unpacked modelDescription.xml".into()))?;
    let (description, md) = model_description::fmi3::read_with_fmi2_view(&xml)
        .map_err(|e| bad(format!("FMI 3.0: {}", error_chain(&e))))?;
    let id = description
        .co_simulation
        .as_ref()
        .map(|c| c.model_identifier.clone())
        .or_else(|| {
            description
                .model_exchange
                .as_ref()
                .map(|m| m.model_identifier.clone())
        })
        .ok_or_else(|| bad("the FMU declares neither CoSimulation nor ModelExchange".into()))?;
    let library = |reason: String| Error::Library {
        path: path.to_path_buf(),
        reason,
    };
    let (plat, ext) = host.ok_or_else(|| {
        library(format!(
            "FMI 3.0 defines no binary folder for this host ({}/{})",
            std::env::consts::OS,
            std::env::consts::ARCH
        ))
    })?;
    let rel = format!("binaries/{plat}/{id}.{ext}");
    let bin = dir.path().join(&rel);
    if !bin.is_file() {
        return Err(library(format!("no binary {rel} for this platform")));
    }
    load_host_libraries();
    // SAFETY: loading a shared library runs its initialisers; that is what opening an FMU means,
    // and the archive came from the user who asked to run it.
    let lib = unsafe { crate::fmu::load_library(&bin) }
        .map_err(|e| library(format!("cannot load {rel}: {e}")))?;
    let missing = |m: fmi2_abi::MissingFunction| Error::MissingSymbol {
        path: path.to_path_buf(),
        symbol: m.0.into(),
    };
    let functions = fmi2_abi::Fmi3Functions::load(&lib).map_err(missing)?;
    let get_version = functions
        .fmi3GetVersion
        .ok_or_else(|| missing(fmi2_abi::MissingFunction("fmi3GetVersion")))?;
    let cs = match &description.co_simulation {
        Some(_) => {
            if functions.fmi3InstantiateCoSimulation.is_none() {
                return Err(missing(fmi2_abi::MissingFunction(
                    "fmi3InstantiateCoSimulation",
                )));
            }
            Some(fmi2_abi::Fmi3CoSimulationFunctions::load(&lib).map_err(missing)?)
        }
        None => None,
    };
    // SAFETY: fmi3GetVersion takes no arguments (the header's type, resolved above).
    let p = unsafe { get_version() };
    let version = if p.is_null() {
        "a null pointer".to_owned()
    } else {
        // SAFETY: non-null; an FMU returns a NUL-terminated static string.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    };
    if !version.starts_with("3.") {
        return Err(library(format!(
            "fmi3GetVersion returns \"{version}\", expected \"3.x\""
        )));
    }
    Ok(Arc::new(Fmu {
        path: path.to_path_buf(),
        md,
        model_identifier: id,
        binary: Tables::Fmi3(Box::new(Binary {
            functions,
            cs,
            description,
        })),
        _lib: lib,
        dir,
    }))
}

/// fmi3Instantiate's resourcePath for an FMU unpacked in `dir`: the absolute path of its
/// `resources` folder with a trailing separator (a path, not a URI as in FMI 2.0), or `None` (a
/// null pointer) when the FMU has no such folder.
pub fn resource_path(dir: &Path) -> Option<String> {
    let resources = dir.join("resources");
    if !resources.is_dir() {
        return None;
    }
    let mut s = resources.to_string_lossy().into_owned();
    if !s.ends_with(std::path::MAIN_SEPARATOR) {
        s.push(std::path::MAIN_SEPARATOR);
    }
    Some(s)
}

/// The name of an FMI 3.0 status.
fn status_name(s: sys3::fmi3Status) -> &'static str {
    match s {
        sys3::fmi3Status_fmi3OK => "fmi3OK",
        sys3::fmi3Status_fmi3Warning => "fmi3Warning",
        sys3::fmi3Status_fmi3Discard => "fmi3Discard",
        sys3::fmi3Status_fmi3Error => "fmi3Error",
        sys3::fmi3Status_fmi3Fatal => "fmi3Fatal",
        _ => "an unknown status",
    }
}

/// What the logger of an instance reaches through its instance environment: the instance's
/// name (FMI 3.0's logger is not given it) and its log book.
struct LogEnv {
    name: String,
    book: Arc<LogBook>,
}

/// The logMessage callback: FMI 3.0's is not variadic, the message comes formatted.
///
/// # Safety
/// `env` is the `LogEnv` pointer given at instantiation; the strings are NUL-terminated or null.
unsafe extern "C" fn log_message(
    env: sys3::fmi3InstanceEnvironment,
    status: sys3::fmi3Status,
    category: sys3::fmi3String,
    message: sys3::fmi3String,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: non-null and NUL-terminated, per the FMI logger contract.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if env.is_null() {
        return;
    }
    // SAFETY: `env` is the boxed LogEnv the instance keeps alive while it exists.
    let env = unsafe { &*(env as *const LogEnv) };
    let status = i32::try_from(status).unwrap_or(i32::MAX);
    env.book
        .push(&env.name, status, text(category), text(message));
}

/// One running Co-Simulation instance of an FMI 3.0 FMU.
pub struct Instance3 {
    /// The FMU.
    pub fmu: Arc<Fmu>,
    /// The instance name.
    pub name: String,
    inst: sys3::fmi3Instance,
    f: fmi2_abi::Fmi3Functions,
    cs: fmi2_abi::Fmi3CoSimulationFunctions,
    /// Whether the instance was created with earlyReturnAllowed (the FMU declares
    /// mightReturnEarlyFromDoStep): a step that returns early is then continued to its end.
    early_return_allowed: bool,
    /// The value references of Enumeration variables, whose values travel as Int64.
    enumerations: HashSet<u32>,
    /// Tolerance, start and stop of fmi3EnterInitializationMode (from `setup_experiment`).
    experiment: (Option<f64>, f64, Option<f64>),
    _env: Box<LogEnv>,
    /// What the FMU logged.
    pub log: Arc<LogBook>,
    /// Call counts.
    pub counts: Counts,
}

// SAFETY: as for the FMI 2.0 instance: separate instances may run in separate threads, and one
// instance is only ever used by the thread that owns it.
unsafe impl Send for Instance3 {}

impl Instance3 {
    /// Instantiate an FMI 3.0 `fmu` for Co-Simulation, without Event Mode, early return or
    /// intermediate variables; `sink` (if any) receives its warnings and errors as logged.
    pub fn new(fmu: Arc<Fmu>, name: &str, sink: Option<LogSink>) -> Result<Instance3, Error> {
        let refuse = |reason: String| Error::Instantiate {
            instance: name.into(),
            path: fmu.path.clone(),
            reason,
        };
        let Tables::Fmi3(b) = &fmu.binary else {
            return Err(refuse(
                "an FMI 2.0 FMU: its instances are fmu::Instance".into(),
            ));
        };
        let Some(cs) = b.cs else {
            return Err(refuse(
                "the FMI 3.0 FMU declares no CoSimulation interface (this master runs FMI 3.0 \
                 FMUs as Co-Simulation only)"
                    .into(),
            ));
        };
        let f = b.functions;
        // Present: the FMU declares Co-Simulation (checked when it was opened).
        let instantiate = f.fmi3InstantiateCoSimulation.ok_or_else(|| {
            refuse("the binary does not export fmi3InstantiateCoSimulation".into())
        })?;
        let early_return_allowed = b
            .description
            .co_simulation
            .as_ref()
            .is_some_and(|c| c.might_return_early_from_do_step);
        let log = Arc::new(LogBook {
            messages: Mutex::new(Vec::new()),
            count: AtomicUsize::new(0),
            sink,
        });
        let env = Box::new(LogEnv {
            name: name.into(),
            book: log.clone(),
        });
        let cname = CString::new(name)
            .map_err(|_| Error::System(format!("instance name \"{name}\" contains NUL")))?;
        let token = CString::new(b.description.instantiation_token.clone())
            .map_err(|_| refuse("the instantiationToken contains NUL".into()))?;
        let resource_path = match resource_path(fmu.dir.path()) {
            Some(p) => {
                Some(CString::new(p).map_err(|_| refuse("the resource path contains NUL".into()))?)
            }
            None => None,
        };
        // SAFETY: every pointer is valid for the call; the environment (and the log book it
        // holds) outlives the instance; no intermediate variables are named (count 0, no array).
        let inst = unsafe {
            instantiate(
                cname.as_ptr(),
                token.as_ptr(),
                resource_path
                    .as_ref()
                    .map_or(std::ptr::null(), |p| p.as_ptr()),
                false,
                false,
                false,
                early_return_allowed,
                std::ptr::null(),
                0,
                &*env as *const LogEnv as *mut c_void,
                Some(log_message),
                None,
            )
        };
        if inst.is_null() {
            let msgs: Vec<String> = log
                .messages
                .lock()
                .map(|m| m.iter().map(|x| x.2.clone()).collect())
                .unwrap_or_default();
            return Err(refuse(if msgs.is_empty() {
                "fmi3InstantiateCoSimulation returned NULL".into()
            } else {
                msgs.join("; ")
            }));
        }
        let enumerations = fmu
            .md
            .model_variables
            .variables
            .iter()
            .filter(|v| v.base_type() == BaseType::Enumeration)
            .map(|v| v.value_reference)
            .collect();
        Ok(Instance3 {
            fmu: fmu.clone(),
            name: name.into(),
            inst,
            f,
            cs,
            early_return_allowed,
            enumerations,
            experiment: (None, 0.0, None),
            _env: env,
            log,
            counts: Counts::default(),
        })
    }

    /// The tolerance to pass at initialization: `given` if any, else the FMU's DefaultExperiment
    /// tolerance, else none (as for FMI 2.0).
    pub fn tolerance(&self, given: Option<f64>) -> Option<f64> {
        given.or_else(|| {
            self.fmu
                .md
                .default_experiment
                .as_ref()
                .and_then(|d| d.tolerance)
        })
    }

    /// The last message the FMU logged.
    pub fn last_message(&self) -> Option<String> {
        self.log.last()
    }

    fn error(&self, function: &str, status: &str, message: String) -> Error {
        Error::Fmi {
            instance: self.name.clone(),
            function: function.into(),
            status: status.into(),
            message,
        }
    }

    fn check(&self, function: &str, s: sys3::fmi3Status) -> Result<(), Error> {
        if s == sys3::fmi3Status_fmi3OK || s == sys3::fmi3Status_fmi3Warning {
            return Ok(());
        }
        Err(self.error(
            function,
            status_name(s),
            self.last_message().unwrap_or_default(),
        ))
    }

    /// fmi3DoStep from `t` to `t + h`. A step that returns early (allowed when the FMU declares
    /// mightReturnEarlyFromDoStep) is continued from its lastSuccessfulTime to the end with the
    /// inputs held, so that the master's grid stays what it is; terminateSimulation ends the run
    /// at lastSuccessfulTime ([`Error::Terminated`]), as an FMI 2.0 discard with fmi2Terminated
    /// does; fmi3Discard, an early return that was not allowed or that does not advance, and
    /// eventHandlingNeeded (no Event Mode here) are errors.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        let end = t + h;
        // The same tolerance on the FMU's time as for fmi2LastSuccessfulTime.
        let tol = 1e-9 * end.abs().max(1.0);
        let before = self.log.logged();
        let mut now = t;
        loop {
            self.counts.do_step += 1;
            let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
            // SAFETY: a live instance and four writable out-arguments.
            let s = unsafe {
                (self.cs.fmi3DoStep)(
                    self.inst,
                    now,
                    end - now,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last,
                )
            };
            let message = self.log.since(before);
            let with = |why: String| {
                if message.is_empty() {
                    why
                } else {
                    format!("{message} ({why})")
                }
            };
            if s == sys3::fmi3Status_fmi3Discard {
                return Err(self.error(
                    "fmi3DoStep",
                    "fmi3Discard",
                    with("this master does not redo a step".into()),
                ));
            }
            self.check("fmi3DoStep", s)?;
            let status = status_name(s);
            if event {
                return Err(self.error(
                    "fmi3DoStep",
                    status,
                    with(
                        "eventHandlingNeeded is true, but the instance was created with \
                         eventModeUsed = false and this master has no Event Mode"
                            .into(),
                    ),
                ));
            }
            let within = last >= now - tol && last <= end + tol;
            if terminate {
                if !within {
                    return Err(self.error(
                        "fmi3DoStep",
                        status,
                        with(format!(
                            "the FMU ended the simulation, but its lastSuccessfulTime ({last}) \
                             is not within the step from {now} to {end}"
                        )),
                    ));
                }
                return Err(Error::Terminated {
                    instance: self.name.clone(),
                    time: last.clamp(now, end),
                    message,
                });
            }
            if !early {
                return Ok(());
            }
            if !self.early_return_allowed {
                return Err(self.error(
                    "fmi3DoStep",
                    status,
                    with(
                        "protocol violation: earlyReturn is true, but the instance was created \
                         with earlyReturnAllowed = false"
                            .into(),
                    ),
                ));
            }
            if !(within && last > now) {
                return Err(self.error(
                    "fmi3DoStep",
                    status,
                    with(format!(
                        "the FMU returned early at lastSuccessfulTime {last}, which is not \
                         after {now} within the step to {end}"
                    )),
                ));
            }
            if last >= end - tol {
                return Ok(());
            }
            now = last;
        }
    }

    /// Refuse value slices of different lengths.
    fn lengths(&self, function: &str, vrs: usize, values: usize) -> Result<(), Error> {
        if vrs == values {
            Ok(())
        } else {
            Err(length_mismatch(&self.name, function, vrs, values))
        }
    }

    /// fmi3GetInt32 of `vr` into `out`, nValues = the number of value references.
    fn get_int32(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.counts.get += 1;
        // SAFETY: a live instance, arrays of equal length that live for the call.
        let s = unsafe {
            (self.f.fmi3GetInt32)(self.inst, vr.as_ptr(), vr.len(), out.as_mut_ptr(), vr.len())
        };
        self.check("fmi3GetInt32", s)
    }

    /// fmi3GetInt64 of Enumerations, as 32-bit values (which the FMI 2.0 view requires).
    fn get_int64(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.counts.get += 1;
        let mut wide = vec![0i64; vr.len()];
        // SAFETY: as in get_int32.
        let s = unsafe {
            (self.f.fmi3GetInt64)(
                self.inst,
                vr.as_ptr(),
                vr.len(),
                wide.as_mut_ptr(),
                vr.len(),
            )
        };
        self.check("fmi3GetInt64", s)?;
        for (o, (w, r)) in out.iter_mut().zip(wide.iter().zip(vr)) {
            *o = i32::try_from(*w).map_err(|_| {
                self.error(
                    "fmi3GetInt64",
                    "fmi3OK",
                    format!("value reference {r}: {w} is not a 32-bit Enumeration value"),
                )
            })?;
        }
        Ok(())
    }
}

impl Drop for Instance3 {
    fn drop(&mut self) {
        // SAFETY: live instance, freed exactly once.
        unsafe { (self.f.fmi3FreeInstance)(self.inst) };
    }
}

impl Slave for Instance3 {
    fn name(&self) -> &str {
        &self.name
    }
    /// Kept for fmi3EnterInitializationMode, which takes these arguments in FMI 3.0.
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), Error> {
        self.experiment = (tolerance, start, stop);
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        let (tolerance, start, stop) = self.experiment;
        // SAFETY: live instance.
        let s = unsafe {
            (self.f.fmi3EnterInitializationMode)(
                self.inst,
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", s)
    }
    fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        // SAFETY: live instance.
        let s = unsafe { (self.f.fmi3ExitInitializationMode)(self.inst) };
        self.check("fmi3ExitInitializationMode", s)
    }
    fn can_vary_step(&self) -> bool {
        self.fmu
            .md
            .co_simulation
            .as_ref()
            .is_some_and(|c| c.can_handle_variable_communication_step_size)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        Instance3::do_step(self, t, h)
    }
    fn terminate(&mut self) -> Result<(), Error> {
        // SAFETY: live instance.
        let s = unsafe { (self.f.fmi3Terminate)(self.inst) };
        self.check("fmi3Terminate", s)
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Error> {
        self.lengths("fmi3GetFloat64", vr.len(), out.len())?;
        self.counts.get += 1;
        // SAFETY: a live instance, arrays of equal length (checked) that live for the call.
        let s = unsafe {
            (self.f.fmi3GetFloat64)(self.inst, vr.as_ptr(), vr.len(), out.as_mut_ptr(), vr.len())
        };
        self.check("fmi3GetFloat64", s)
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), Error> {
        self.lengths("fmi3SetFloat64", vr.len(), values.len())?;
        self.counts.set += 1;
        // SAFETY: a live instance, arrays of equal length (checked) that live for the call.
        let s = unsafe {
            (self.f.fmi3SetFloat64)(self.inst, vr.as_ptr(), vr.len(), values.as_ptr(), vr.len())
        };
        self.check("fmi3SetFloat64", s)
    }
    /// Int32 variables through fmi3GetInt32, Enumerations through fmi3GetInt64.
    fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.lengths("fmi3GetInt32", vr.len(), out.len())?;
        if !vr.iter().any(|r| self.enumerations.contains(r)) {
            return self.get_int32(vr, out);
        }
        // Mixed: one call per value, each with the function of its type.
        for (r, o) in vr.iter().zip(out.iter_mut()) {
            let one = std::slice::from_mut(o);
            if self.enumerations.contains(r) {
                self.get_int64(&[*r], one)?;
            } else {
                self.get_int32(&[*r], one)?;
            }
        }
        Ok(())
    }
    /// Int32 variables through fmi3SetInt32, Enumerations through fmi3SetInt64.
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), Error> {
        self.lengths("fmi3SetInt32", vr.len(), values.len())?;
        for (r, v) in vr.iter().zip(values) {
            self.counts.set += 1;
            let s = if self.enumerations.contains(r) {
                let wide = i64::from(*v);
                // SAFETY: a live instance, one value reference and one value.
                let s = unsafe { (self.f.fmi3SetInt64)(self.inst, r, 1, &wide, 1) };
                ("fmi3SetInt64", s)
            } else {
                // SAFETY: as above.
                let s = unsafe { (self.f.fmi3SetInt32)(self.inst, r, 1, v, 1) };
                ("fmi3SetInt32", s)
            };
            self.check(s.0, s.1)?;
        }
        Ok(())
    }
    /// fmi3GetBoolean into C `bool`s, given back as 0 or 1.
    fn get_boolean(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.lengths("fmi3GetBoolean", vr.len(), out.len())?;
        self.counts.get += 1;
        // Bytes, not Rust bools: an FMU that writes a byte other than 0 or 1 is read as true
        // rather than leaving a value no Rust bool may hold.
        let mut b = vec![0u8; vr.len()];
        // SAFETY: a live instance, arrays of equal length that live for the call; a C bool is
        // one byte.
        let s = unsafe {
            (self.f.fmi3GetBoolean)(
                self.inst,
                vr.as_ptr(),
                vr.len(),
                b.as_mut_ptr().cast::<bool>(),
                vr.len(),
            )
        };
        self.check("fmi3GetBoolean", s)?;
        for (o, x) in out.iter_mut().zip(b) {
            *o = i32::from(x != 0);
        }
        Ok(())
    }
    /// fmi3SetBoolean of C `bool`s: any non-zero value is true.
    fn set_boolean(&mut self, vr: &[u32], values: &[i32]) -> Result<(), Error> {
        self.lengths("fmi3SetBoolean", vr.len(), values.len())?;
        self.counts.set += 1;
        let b: Vec<bool> = values.iter().map(|&x| x != 0).collect();
        // SAFETY: a live instance, arrays of equal length that live for the call.
        let s = unsafe {
            (self.f.fmi3SetBoolean)(self.inst, vr.as_ptr(), vr.len(), b.as_ptr(), vr.len())
        };
        self.check("fmi3SetBoolean", s)
    }
    fn get_string(&mut self, vr: u32) -> Result<String, Error> {
        self.counts.get += 1;
        let mut p: [sys3::fmi3String; 1] = [std::ptr::null()];
        // SAFETY: one value reference and one out pointer.
        let s = unsafe { (self.f.fmi3GetString)(self.inst, &vr, 1, p.as_mut_ptr(), 1) };
        self.check("fmi3GetString", s)?;
        if p[0].is_null() {
            return Ok(String::new());
        }
        // SAFETY: the FMU returned a NUL-terminated string valid until its next call.
        Ok(unsafe { CStr::from_ptr(p[0]) }
            .to_string_lossy()
            .into_owned())
    }
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), Error> {
        self.counts.set += 1;
        let c = CString::new(value)
            .map_err(|_| Error::System(format!("string value \"{value}\" contains NUL")))?;
        let p = [c.as_ptr()];
        // SAFETY: one value reference and one valid string pointer (the FMU copies it).
        let s = unsafe { (self.f.fmi3SetString)(self.inst, &vr, 1, p.as_ptr(), 1) };
        self.check("fmi3SetString", s)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_resource_path_is_the_folder_with_a_trailing_separator_or_none() {
        let tmp = tempfile::tempdir().expect("a temporary folder");
        assert_eq!(super::resource_path(tmp.path()), None);
        std::fs::create_dir(tmp.path().join("resources")).expect("resources");
        let p = super::resource_path(tmp.path()).expect("a path");
        assert!(p.ends_with(std::path::MAIN_SEPARATOR), "{p}");
        assert!(!p.starts_with("file:"), "{p}");
        assert_eq!(
            std::path::Path::new(&p),
            tmp.path().join("resources").as_path()
        );
    }
}
