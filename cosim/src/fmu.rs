//! Loading an FMI 2.0 FMU (Co-Simulation, Model Exchange or both) and driving one instance of it;
//! the Model Exchange calls and their integration are in [`crate::me`]. An FMI 3.0 FMU opens
//! here too ([`Fmu::open`] tells the versions apart); its loading and instances are in
//! [`crate::fmi3`].

use crate::Error;
use crate::unpack::{Unpacked, unpack};
use fmi_sys::fmi2 as sys;
use model_description::ModelDescription;
use std::ffi::{CStr, CString, c_char, c_void};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// The common FMI 2.0 functions of a loaded binary, resolved at open time from the one list in
/// `fmi2-abi`, so an FMU that lacks one is refused with its name, even if this master never calls
/// it; the Co-Simulation and Model Exchange ones likewise, for each interface the FMU declares.
type Api = fmi2_abi::CommonFunctions;

/// An opened FMU: its extracted folder, its description and its loaded binary.
pub struct Fmu {
    /// The .fmu file.
    pub path: PathBuf,
    /// The parsed modelDescription.xml.
    pub md: ModelDescription,
    /// modelIdentifier of the interface whose binary was loaded: Co-Simulation's when the FMU
    /// declares it, else Model Exchange's.
    pub model_identifier: String,
    /// The binary's functions, of the FMI version the description declares.
    pub(crate) binary: Binary,
    // Dropped after `binary` (whose pointers point into it) and before the folder is removed.
    pub(crate) _lib: libloading::Library,
    pub(crate) dir: Unpacked,
}

/// The function tables of a loaded binary (one per opened FMU, so its size does not matter).
#[derive(Clone)]
#[allow(clippy::large_enum_variant)]
pub(crate) enum Binary {
    /// FMI 2.0: the common functions, and those of each interface the binary has.
    Fmi2 {
        /// The common functions.
        api: Api,
        /// The Co-Simulation functions, for an FMU that declares Co-Simulation.
        cs: Option<fmi2_abi::CoSimulationFunctions>,
        /// The Model Exchange functions, for an FMU that declares Model Exchange in this binary.
        me: Option<fmi2_abi::ModelExchangeFunctions>,
    },
    /// FMI 3.0 (Co-Simulation only in this master).
    Fmi3(Box<crate::fmi3::Binary>),
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Fmu({}, {})", self.path.display(), self.model_identifier)
    }
}

impl Fmu {
    /// Unpack, read and load an FMU. Errors name the file and what is wrong with it.
    pub fn open(path: &Path) -> Result<Arc<Fmu>, Error> {
        if crate::fmi3::declares_fmi3(path)? {
            return crate::fmi3::open(path);
        }
        let host = fmi2_abi::host_platform();
        // What a run of the FMU on this host reads: its description, its resources and the
        // host's binary folder (with any libraries beside the binary). Other platforms' binaries
        // (a win64 DLL is as large as the linux64 library), sources and documentation stay
        // packed: inflating and writing them was most of the time an opening took. The folder is
        // an entry of the unpack cache (see `crate::unpack`) when it is on.
        let plat_dir = host.map_or(String::new(), |(plat, _)| format!("binaries/{plat}/"));
        let needed = |name: &str| {
            name == "modelDescription.xml"
                || name.starts_with("resources/")
                || (!plat_dir.is_empty() && name.starts_with(plat_dir.as_str()))
        };
        let dir = unpack(path, &plat_dir, &needed)?;
        let xml_path = dir.path().join("modelDescription.xml");
        let xml =
            std::fs::read_to_string(&xml_path).map_err(|_| system_description::Error::Archive {
                path: path.to_path_buf(),
                reason: "contains no modelDescription.xml".into(),
            })?;
        let md = ModelDescription::from_xml(&xml).map_err(|e| Error::ModelDescription {
            path: path.to_path_buf(),
            reason: model_description::error_chain(&e),
        })?;
        let cs_id = md
            .co_simulation
            .as_ref()
            .map(|c| c.model_identifier.clone());
        let me_id = md
            .model_exchange
            .as_ref()
            .map(|m| m.model_identifier.clone());
        let id =
            cs_id
                .clone()
                .or_else(|| me_id.clone())
                .ok_or_else(|| Error::ModelDescription {
                    path: path.to_path_buf(),
                    reason: "the FMU declares neither CoSimulation nor ModelExchange".into(),
                })?;
        let (plat, ext) = host.ok_or_else(|| Error::Library {
            path: path.to_path_buf(),
            reason: format!(
                "FMI 2.0 defines no binary folder for this host ({}/{})",
                std::env::consts::OS,
                std::env::consts::ARCH
            ),
        })?;
        let bin = dir
            .path()
            .join("binaries")
            .join(plat)
            .join(format!("{id}.{ext}"));
        if !bin.is_file() {
            return Err(Error::Library {
                path: path.to_path_buf(),
                reason: format!("no binary binaries/{plat}/{id}.{ext} for this platform"),
            });
        }
        load_host_libraries();
        // SAFETY: loading a shared library runs its initialisers; that is what opening an FMU means,
        // and the archive came from the user who asked to run it.
        let lib = unsafe { load_library(&bin) }.or_else(|e| {
            let reason = format!("cannot load binaries/{plat}/{id}.{ext}: {e}");
            // An FMU written in Python (PythonFMU) expects its host to have libpython loaded:
            // give the process one, say so, and try again.
            if !(cfg!(unix) && crate::host::wants_python(&e.to_string())) {
                return Err(reason);
            }
            let note = crate::host::preload_python().map_err(|why| format!("{reason}; {why}"))?;
            eprintln!("cosim: {}: {note}", path.display());
            // SAFETY: as above.
            unsafe { load_library(&bin) }
                .map_err(|e| format!("cannot load binaries/{plat}/{id}.{ext}: {e}"))
        });
        let lib = lib.map_err(|reason| Error::Library {
            path: path.to_path_buf(),
            reason,
        })?;
        let missing = |m: fmi2_abi::MissingFunction| Error::MissingSymbol {
            path: path.to_path_buf(),
            symbol: m.0.into(),
        };
        let api = Api::load(&lib).map_err(missing)?;
        let cs = match &cs_id {
            Some(_) => Some(fmi2_abi::CoSimulationFunctions::load(&lib).map_err(missing)?),
            None => None,
        };
        // An ME interface with a modelIdentifier of its own is a second binary, not loaded here.
        let me = match &me_id {
            Some(m) if *m == id => {
                Some(fmi2_abi::ModelExchangeFunctions::load(&lib).map_err(missing)?)
            }
            _ => None,
        };
        // SAFETY: fmi2GetVersion takes no arguments (the header's type, resolved above).
        let p = unsafe { (api.fmi2GetVersion)() };
        let version = if p.is_null() {
            "a null pointer".to_owned()
        } else {
            // SAFETY: non-null; an FMU returns a NUL-terminated static string (FMI 2.0 2.1.4).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        };
        if version != "2.0" {
            return Err(Error::Library {
                path: path.to_path_buf(),
                reason: format!("fmi2GetVersion returns \"{version}\", expected \"2.0\""),
            });
        }
        Ok(Arc::new(Fmu {
            path: path.to_path_buf(),
            md,
            model_identifier: id,
            binary: Binary::Fmi2 { api, cs, me },
            _lib: lib,
            dir,
        }))
    }

    /// The `file://` URI of the extracted resources folder (see [`file_uri`]).
    pub fn resource_uri(&self) -> String {
        let p = self.dir.path().join("resources");
        file_uri(&p.to_string_lossy(), cfg!(windows))
    }
}

/// An RFC 8089 `file:` URI of an absolute path, percent-encoded except for unreserved characters
/// and `/`. A Windows path (`windows`: `C:\Users\a b`) becomes `file:///C:/Users/a%20b`: its
/// backslashes are slashes and its drive letter follows a third slash, unescaped.
pub fn file_uri(path: &str, windows: bool) -> String {
    let mut s = String::from("file://");
    let path = if windows {
        path.replace('\\', "/")
    } else {
        path.to_owned()
    };
    let b = path.as_bytes();
    let drive = windows && b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':';
    let rest = if drive {
        s.push('/');
        s.push(b[0] as char);
        s.push(':');
        &b[2..]
    } else {
        b
    };
    for &c in rest {
        match c {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                s.push(c as char)
            }
            _ => s.push_str(&format!("%{c:02X}")),
        }
    }
    s
}

/// Make libm's symbols visible to every library loaded later, once per process.
///
/// Some exporters' binaries call `fmax`, `sin` and friends without listing libm among their
/// dependencies; they load in Python-based hosts (fmpy) because the interpreter has libm loaded
/// globally. A Rust program need not link libm at all, so the master loads it itself, with
/// RTLD_GLOBAL, and keeps it for the life of the process. Nothing to do off Linux (libm is part of
/// the C library on macOS and Windows).
pub fn load_host_libraries() {
    #[cfg(target_os = "linux")]
    {
        use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
        static LIBM: std::sync::OnceLock<Option<Library>> = std::sync::OnceLock::new();
        LIBM.get_or_init(|| {
            // SAFETY: the system's C math library, whose initialisers are the C runtime's own.
            unsafe { Library::open(Some("libm.so.6"), RTLD_NOW | RTLD_GLOBAL) }.ok()
        });
    }
}

/// Load an FMU's binary. On Unix with RTLD_NOW, so a binary with a symbol nothing provides is
/// refused at open with the loader's message ("undefined symbol: ..."), instead of ending the
/// process at the first call that needs it; RTLD_LOCAL keeps FMUs' symbols apart. On Windows with
/// LOAD_WITH_ALTERED_SEARCH_PATH, so DLLs beside the FMU's DLL are found.
///
/// # Safety
/// Loading a library runs its initialisers (see [`libloading::Library::new`]).
pub(crate) unsafe fn load_library(path: &Path) -> Result<libloading::Library, libloading::Error> {
    #[cfg(unix)]
    {
        use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
        // SAFETY: the caller's contract.
        unsafe { Library::open(Some(path), RTLD_NOW | RTLD_LOCAL) }.map(Into::into)
    }
    #[cfg(windows)]
    {
        // As fmpy does: DLLs the FMU's binary needs are looked for in its own folder first
        // (exporters ship them beside it), then where Windows looks by default. The path is
        // absolute (the extraction folder), as LOAD_WITH_ALTERED_SEARCH_PATH requires.
        use libloading::os::windows::{LOAD_WITH_ALTERED_SEARCH_PATH, Library};
        // SAFETY: the caller's contract.
        unsafe { Library::load_with_flags(path, LOAD_WITH_ALTERED_SEARCH_PATH) }.map(Into::into)
    }
    #[cfg(not(any(unix, windows)))]
    {
        // SAFETY: the caller's contract.
        unsafe { libloading::Library::new(path) }
    }
}

unsafe extern "C" {
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(obj: *mut c_void);
}

/// The allocateMemory callback: calloc, as FMI 2.0 (section 2.1.5) asks.
unsafe extern "C" fn allocate_memory(nobj: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc accepts any sizes and returns null when it cannot allocate.
    unsafe { calloc(nobj, size) }
}

/// The freeMemory callback: free (a null pointer is allowed).
unsafe extern "C" fn free_memory(obj: *mut c_void) {
    // SAFETY: the FMU passes null or a pointer it got from allocate_memory.
    unsafe { free(obj) }
}

/// Receives the messages an FMU logs with status warning or worse as they are logged, as
/// (instance, category, message): the CLI's `--verbose` prints them; the library prints nothing.
#[derive(Clone)]
pub struct LogSink(pub Arc<LogFn>);

/// The function behind a [`LogSink`]: (instance, category, message).
pub type LogFn = dyn Fn(&str, &str, &str) + Send + Sync;

impl std::fmt::Debug for LogSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("LogSink")
    }
}

/// Messages an instance logged.
#[derive(Debug, Default)]
pub struct LogBook {
    /// (status, category, message).
    pub messages: Mutex<Vec<(i32, String, String)>>,
    /// How many messages `messages` holds, readable without its lock (every fmi2DoStep notes it,
    /// to tell the messages of that step from earlier ones).
    pub count: AtomicUsize,
    /// Where messages with status warning and worse also go, as they are logged.
    pub sink: Option<LogSink>,
}

unsafe extern "C" {
    /// The variadic logger of `logger.c`, declared with the header's types (an `fmi2Status` is a C
    /// enum, passed like the shim's `int`).
    fn cosim_logger(
        env: sys::fmi2ComponentEnvironment,
        instance: sys::fmi2String,
        status: sys::fmi2Status,
        category: sys::fmi2String,
        format: sys::fmi2String,
        ...
    );
}

/// Called by the C shim with the formatted message.
///
/// # Safety
/// `env` is the `LogBook` pointer given at instantiation; the strings are NUL-terminated or null.
#[unsafe(no_mangle)]
unsafe extern "C" fn cosim_log_sink(
    env: *mut c_void,
    instance: *const c_char,
    status: i32,
    category: *const c_char,
    message: *const c_char,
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
    // SAFETY: `env` is the Arc<LogBook> pointer the instance keeps alive while it exists.
    let book = unsafe { &*(env as *const LogBook) };
    book.push(&text(instance), status, text(category), text(message));
}

impl LogBook {
    /// Note a message (the first 10 000 of an instance), and pass it to the sink when its status
    /// is warning or worse.
    pub(crate) fn push(&self, instance: &str, status: i32, category: String, message: String) {
        if status >= 1
            && let Some(sink) = &self.sink
        {
            (sink.0)(instance, &category, &message);
        }
        if let Ok(mut m) = self.messages.lock()
            && m.len() < 10_000
        {
            m.push((status, category, message));
            self.count.store(m.len(), Ordering::Release);
        }
    }

    /// The last message, for error reports.
    pub fn last(&self) -> Option<String> {
        self.messages
            .lock()
            .ok()
            .and_then(|m| m.last().map(|x| x.2.clone()))
    }

    /// How many messages there are (to tell the ones of a call from earlier ones).
    pub fn logged(&self) -> usize {
        self.count.load(Ordering::Acquire)
    }

    /// The messages logged since the first `from`, joined.
    pub fn since(&self, from: usize) -> String {
        self.messages
            .lock()
            .map(|m| {
                m.iter()
                    .skip(from)
                    .map(|x| x.2.as_str())
                    .collect::<Vec<_>>()
                    .join("; ")
            })
            .unwrap_or_default()
    }
}

/// How often each kind of call was made.
#[derive(Debug, Clone, Copy, Default)]
pub struct Counts {
    /// fmi2DoStep calls.
    pub do_step: u64,
    /// fmi2Get* calls.
    pub get: u64,
    /// fmi2Set* calls.
    pub set: u64,
}

/// The FMI 2.0 interface an instance is created for (fmi2Instantiate's fmuType).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Co-Simulation: the FMU integrates itself in fmi2DoStep.
    CoSimulation,
    /// Model Exchange: the host integrates the FMU's continuous states ([`crate::me`]).
    ModelExchange,
}

impl Interface {
    /// The interface's name in system files and messages: `cs` or `me`.
    pub fn short(self) -> &'static str {
        match self {
            Interface::CoSimulation => "cs",
            Interface::ModelExchange => "me",
        }
    }
}

/// One running instance of an FMU.
pub struct Instance {
    /// The FMU.
    pub fmu: Arc<Fmu>,
    /// The instance name.
    pub name: String,
    /// The interface it was instantiated for.
    pub interface: Interface,
    pub(crate) comp: sys::fmi2Component,
    pub(crate) api: Api,
    cs: Option<fmi2_abi::CoSimulationFunctions>,
    _cname: CString,
    _callbacks: Box<sys::fmi2CallbackFunctions>,
    /// What the FMU logged.
    pub log: Arc<LogBook>,
    /// Call counts.
    pub counts: Counts,
}

// SAFETY: an FMU with canBeInstantiatedOnlyOncePerProcess = false lets separate instances run in
// separate threads; one Instance is only ever used by the thread that owns it.
unsafe impl Send for Instance {}

fn status_name(s: sys::fmi2Status) -> &'static str {
    match s {
        sys::fmi2Status_fmi2OK => "fmi2OK",
        sys::fmi2Status_fmi2Warning => "fmi2Warning",
        sys::fmi2Status_fmi2Discard => "fmi2Discard",
        sys::fmi2Status_fmi2Error => "fmi2Error",
        sys::fmi2Status_fmi2Fatal => "fmi2Fatal",
        sys::fmi2Status_fmi2Pending => "fmi2Pending",
        _ => "unknown status",
    }
}

impl Instance {
    /// Instantiate `fmu` as a Co-Simulation slave named `name`; `sink` (if any) receives its
    /// warnings and errors as they are logged.
    pub fn new(fmu: Arc<Fmu>, name: &str, sink: Option<LogSink>) -> Result<Instance, Error> {
        Instance::new_as(fmu, name, sink, Interface::CoSimulation)
    }

    /// Instantiate `fmu` for `interface`, which it must declare (in the binary that was loaded).
    pub fn new_as(
        fmu: Arc<Fmu>,
        name: &str,
        sink: Option<LogSink>,
        interface: Interface,
    ) -> Result<Instance, Error> {
        let Binary::Fmi2 { api, cs, me } = fmu.binary.clone() else {
            return Err(Error::Instantiate {
                instance: name.into(),
                path: fmu.path.clone(),
                reason: "an FMI 3.0 FMU: its instances are crate::fmi3::Instance3".into(),
            });
        };
        let offered = match interface {
            Interface::CoSimulation => cs.is_some(),
            Interface::ModelExchange => me.is_some(),
        };
        if !offered {
            return Err(Error::Instantiate {
                instance: name.into(),
                path: fmu.path.clone(),
                reason: match interface {
                    Interface::CoSimulation => "the FMU declares no CoSimulation interface".into(),
                    Interface::ModelExchange if fmu.md.model_exchange.is_some() => format!(
                        "the FMU's ModelExchange interface is a binary of its own (modelIdentifier \
                         differs from \"{}\"), which this master does not load",
                        fmu.model_identifier
                    ),
                    Interface::ModelExchange => {
                        "the FMU declares no ModelExchange interface".into()
                    }
                },
            });
        }
        let log = Arc::new(LogBook {
            messages: Mutex::new(Vec::new()),
            count: AtomicUsize::new(0),
            sink,
        });
        let logger: sys::fmi2CallbackLogger = Some(cosim_logger);
        let callbacks = Box::new(sys::fmi2CallbackFunctions {
            logger,
            allocateMemory: Some(allocate_memory),
            freeMemory: Some(free_memory),
            stepFinished: None,
            componentEnvironment: Arc::as_ptr(&log) as *mut c_void,
        });
        let cname = CString::new(name)
            .map_err(|_| Error::System(format!("instance name \"{name}\" contains NUL")))?;
        let guid = CString::new(fmu.md.guid.clone()).map_err(|_| Error::ModelDescription {
            path: fmu.path.clone(),
            reason: "the GUID contains NUL".into(),
        })?;
        let uri = CString::new(fmu.resource_uri()).unwrap_or_default();
        // SAFETY: every pointer is valid for the call; the callbacks and name outlive the instance.
        let comp = unsafe {
            (api.fmi2Instantiate)(
                cname.as_ptr(),
                match interface {
                    Interface::CoSimulation => sys::fmi2Type_fmi2CoSimulation,
                    Interface::ModelExchange => sys::fmi2Type_fmi2ModelExchange,
                },
                guid.as_ptr(),
                uri.as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        if comp.is_null() {
            let msgs: Vec<String> = log
                .messages
                .lock()
                .map(|m| m.iter().map(|x| x.2.clone()).collect())
                .unwrap_or_default();
            return Err(Error::Instantiate {
                instance: name.into(),
                path: fmu.path.clone(),
                reason: if msgs.is_empty() {
                    "fmi2Instantiate returned NULL".into()
                } else {
                    msgs.join("; ")
                },
            });
        }
        Ok(Instance {
            fmu,
            name: name.into(),
            interface,
            comp,
            api,
            cs,
            _cname: cname,
            _callbacks: callbacks,
            log,
            counts: Counts::default(),
        })
    }

    /// The last message the FMU logged, for error reports.
    pub fn last_message(&self) -> Option<String> {
        self.log.last()
    }

    pub(crate) fn check(&self, function: &str, s: sys::fmi2Status) -> Result<(), Error> {
        if s == sys::fmi2Status_fmi2OK || s == sys::fmi2Status_fmi2Warning {
            return Ok(());
        }
        Err(Error::Fmi {
            instance: self.name.clone(),
            function: function.into(),
            status: status_name(s).into(),
            message: self.last_message().unwrap_or_default(),
        })
    }

    /// fmi2SetupExperiment, with a tolerance when one is given (see [`Instance::tolerance`]).
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), Error> {
        // SAFETY: live instance.
        let s = unsafe {
            (self.api.fmi2SetupExperiment)(
                self.comp,
                i32::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }
    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        // SAFETY: live instance.
        let s = unsafe { (self.api.fmi2EnterInitializationMode)(self.comp) };
        self.check("fmi2EnterInitializationMode", s)
    }
    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        // SAFETY: live instance.
        let s = unsafe { (self.api.fmi2ExitInitializationMode)(self.comp) };
        self.check("fmi2ExitInitializationMode", s)
    }
    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), Error> {
        // SAFETY: live instance.
        let s = unsafe { (self.api.fmi2Terminate)(self.comp) };
        self.check("fmi2Terminate", s)
    }
    /// The tolerance fmpy and most masters pass to fmi2SetupExperiment: `given` if any, else the
    /// FMU's DefaultExperiment tolerance, else none.
    pub fn tolerance(&self, given: Option<f64>) -> Option<f64> {
        given.or_else(|| {
            self.fmu
                .md
                .default_experiment
                .as_ref()
                .and_then(|d| d.tolerance)
        })
    }

    /// fmi2DoStep. fmi2Discard asks the FMU whether it ended the simulation
    /// (fmi2GetBooleanStatus(fmi2Terminated)): if so, the error is [`Error::Terminated`] with its
    /// fmi2LastSuccessfulTime; otherwise a failure (this master does not retry a step).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        let Some(cs) = self
            .cs
            .filter(|_| self.interface == Interface::CoSimulation)
        else {
            return Err(Error::System(format!(
                "instance \"{}\" is a Model Exchange instance: fmi2DoStep is not its to call",
                self.name
            )));
        };
        self.counts.do_step += 1;
        let before = self.log.logged();
        // SAFETY: live instance.
        let s = unsafe { (cs.fmi2DoStep)(self.comp, t, h, 1) };
        if s != sys::fmi2Status_fmi2Discard {
            return self.check("fmi2DoStep", s);
        }
        // Only what the FMU logged during this step describes the discard.
        let message = self.log.since(before);
        let mut terminated: sys::fmi2Boolean = 0;
        // SAFETY: live instance, one out value.
        let st = unsafe {
            (cs.fmi2GetBooleanStatus)(
                self.comp,
                sys::fmi2StatusKind_fmi2Terminated,
                &mut terminated,
            )
        };
        let discard = |why: String| Error::Fmi {
            instance: self.name.clone(),
            function: "fmi2DoStep".into(),
            status: "fmi2Discard".into(),
            message: if message.is_empty() {
                why
            } else {
                format!("{message} ({why})")
            },
        };
        if st != sys::fmi2Status_fmi2OK || terminated == 0 {
            return Err(discard(
                "the FMU did not end the simulation (fmi2Terminated is not true) and this master \
                 does not redo a step"
                    .into(),
            ));
        }
        let mut time = f64::NAN;
        // SAFETY: live instance, one out value.
        let st = unsafe {
            (cs.fmi2GetRealStatus)(
                self.comp,
                sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                &mut time,
            )
        };
        let end = t + h;
        // The FMU's own time may differ from the master's by round-off (an FMU that adds up its
        // steps): the same tolerance on both sides, then clamped into the step.
        let tol = 1e-9 * end.abs().max(1.0);
        if st != sys::fmi2Status_fmi2OK || !(time >= t - tol && time <= end + tol) {
            return Err(discard(format!(
                "the FMU ended the simulation, but its fmi2LastSuccessfulTime ({}) is not within \
                 the step from {t} to {end}",
                if st == sys::fmi2Status_fmi2OK {
                    time.to_string()
                } else {
                    format!("not given: {}", status_name(st))
                }
            )));
        }
        Err(Error::Terminated {
            instance: self.name.clone(),
            time: time.clamp(t, end),
            message,
        })
    }
    /// fmi2GetReal.
    pub fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Error> {
        if vr.len() != out.len() {
            return Err(crate::slave::length_mismatch(
                &self.name,
                "fmi2GetReal",
                vr.len(),
                out.len(),
            ));
        }
        self.counts.get += 1;
        // SAFETY: a live instance, and arrays of equal length (checked above) that live for the call.
        let s =
            unsafe { (self.api.fmi2GetReal)(self.comp, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmi2GetReal", s)
    }
    /// fmi2SetReal.
    pub fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), Error> {
        if vr.len() != v.len() {
            return Err(crate::slave::length_mismatch(
                &self.name,
                "fmi2SetReal",
                vr.len(),
                v.len(),
            ));
        }
        self.counts.set += 1;
        // SAFETY: a live instance, and arrays of equal length (checked above) that live for the call.
        let s = unsafe { (self.api.fmi2SetReal)(self.comp, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmi2SetReal", s)
    }
    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        if vr.len() != out.len() {
            return Err(crate::slave::length_mismatch(
                &self.name,
                "fmi2GetInteger",
                vr.len(),
                out.len(),
            ));
        }
        self.counts.get += 1;
        // SAFETY: a live instance, and arrays of equal length (checked above) that live for the call.
        let s = unsafe {
            (self.api.fmi2GetInteger)(self.comp, vr.as_ptr(), vr.len(), out.as_mut_ptr())
        };
        self.check("fmi2GetInteger", s)
    }
    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<(), Error> {
        if vr.len() != v.len() {
            return Err(crate::slave::length_mismatch(
                &self.name,
                "fmi2SetInteger",
                vr.len(),
                v.len(),
            ));
        }
        self.counts.set += 1;
        // SAFETY: a live instance, and arrays of equal length (checked above) that live for the call.
        let s = unsafe { (self.api.fmi2SetInteger)(self.comp, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmi2SetInteger", s)
    }
    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        if vr.len() != out.len() {
            return Err(crate::slave::length_mismatch(
                &self.name,
                "fmi2GetBoolean",
                vr.len(),
                out.len(),
            ));
        }
        self.counts.get += 1;
        // SAFETY: a live instance, and arrays of equal length (checked above) that live for the call.
        let s = unsafe {
            (self.api.fmi2GetBoolean)(self.comp, vr.as_ptr(), vr.len(), out.as_mut_ptr())
        };
        self.check("fmi2GetBoolean", s)
    }
    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vr: &[u32], v: &[i32]) -> Result<(), Error> {
        if vr.len() != v.len() {
            return Err(crate::slave::length_mismatch(
                &self.name,
                "fmi2SetBoolean",
                vr.len(),
                v.len(),
            ));
        }
        self.counts.set += 1;
        // SAFETY: a live instance, and arrays of equal length (checked above) that live for the call.
        let s = unsafe { (self.api.fmi2SetBoolean)(self.comp, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmi2SetBoolean", s)
    }
    /// fmi2SetString (one value).
    pub fn set_string(&mut self, vr: u32, v: &str) -> Result<(), Error> {
        self.counts.set += 1;
        let c = CString::new(v)
            .map_err(|_| Error::System(format!("string value \"{v}\" contains NUL")))?;
        let p = [c.as_ptr()];
        // SAFETY: one valid string pointer.
        let s = unsafe { (self.api.fmi2SetString)(self.comp, [vr].as_ptr(), 1, p.as_ptr()) };
        self.check("fmi2SetString", s)
    }
    /// fmi2GetString (one value, copied).
    pub fn get_string(&mut self, vr: u32) -> Result<String, Error> {
        self.counts.get += 1;
        let mut p: [sys::fmi2String; 1] = [std::ptr::null()];
        // SAFETY: one out pointer.
        let s = unsafe { (self.api.fmi2GetString)(self.comp, [vr].as_ptr(), 1, p.as_mut_ptr()) };
        self.check("fmi2GetString", s)?;
        if p[0].is_null() {
            return Ok(String::new());
        }
        // SAFETY: the FMU returned a NUL-terminated string valid until the next call.
        Ok(unsafe { CStr::from_ptr(p[0]) }
            .to_string_lossy()
            .into_owned())
    }
    /// fmi2Reset.
    pub fn reset(&mut self) -> Result<(), Error> {
        // SAFETY: live instance.
        let s = unsafe { (self.api.fmi2Reset)(self.comp) };
        self.check("fmi2Reset", s)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: live instance, freed exactly once.
        unsafe { (self.api.fmi2FreeInstance)(self.comp) };
    }
}

#[cfg(test)]
mod tests {
    use super::file_uri;

    #[test]
    fn resource_uris_of_unix_and_windows_paths() {
        assert_eq!(
            file_uri("/var/fmu/resources", false),
            "file:///var/fmu/resources"
        );
        assert_eq!(file_uri("/a b/{c}", false), "file:///a%20b/%7Bc%7D");
        assert_eq!(
            file_uri(r"C:\Users\A B\Temp\resources", true),
            "file:///C:/Users/A%20B/Temp/resources"
        );
        // The export layer reads them back to the same folders.
        for (uri, path) in [
            (file_uri("/a b/{c}", false), "/a b/{c}"),
            (file_uri(r"C:\x y\ü", true), "C:/x y/ü"),
        ] {
            assert_eq!(
                fmi2::resource_path(&uri),
                Ok(std::path::PathBuf::from(path)),
                "{uri}"
            );
        }
    }
}
