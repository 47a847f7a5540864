//! Logging through the host's `fmi2CallbackLogger`, filtered by loggingOn and the log categories.

use crate::sys;
use std::ffi::{CStr, CString};

/// The log categories every FMU of this layer declares, with their descriptions.
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    (
        "logStatusWarning",
        "Messages of calls that return fmi2Warning",
    ),
    (
        "logStatusDiscard",
        "Messages of calls that return fmi2Discard",
    ),
    (
        "logStatusError",
        "Messages of calls that return fmi2Error (always logged)",
    ),
    (
        "logStatusFatal",
        "Messages of calls that return fmi2Fatal (always logged)",
    ),
    (
        "logCalls",
        "Every FMI function call with its main arguments",
    ),
    ("logAll", "All of the above"),
];

/// Index into [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// logStatusWarning.
    Warning = 0,
    /// logStatusDiscard.
    Discard = 1,
    /// logStatusError.
    Error = 2,
    /// logStatusFatal.
    Fatal = 3,
    /// logCalls.
    Calls = 4,
}

/// Status values of the C API, as a Rust enum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK.
    Ok,
    /// fmi2Warning.
    Warning,
    /// fmi2Discard.
    Discard,
    /// fmi2Error.
    Error,
    /// fmi2Fatal.
    Fatal,
}

impl Status {
    /// The C value.
    pub fn to_c(self) -> sys::fmi2Status {
        match self {
            Status::Ok => sys::fmi2Status_fmi2OK,
            Status::Warning => sys::fmi2Status_fmi2Warning,
            Status::Discard => sys::fmi2Status_fmi2Discard,
            Status::Error => sys::fmi2Status_fmi2Error,
            Status::Fatal => sys::fmi2Status_fmi2Fatal,
        }
    }
}

/// The host's logger with this instance's name and filter.
pub struct Logger {
    callback: sys::fmi2CallbackLogger,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
    enabled: [bool; 5],
}

// SAFETY: the environment pointer is only handed back to the host's own logger, which the standard
// requires to accept calls for this instance; an instance is used by one thread at a time.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger for one instance.
    pub(crate) fn new(
        callback: sys::fmi2CallbackLogger,
        environment: sys::fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: crate::vars::to_cstring(instance_name),
            logging_on,
            enabled: [logging_on; 5],
        }
    }

    /// The instance name.
    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    /// Whether a message of this category would reach the host (lets callers skip formatting).
    pub fn is_enabled(&self, cat: Category) -> bool {
        matches!(cat, Category::Error | Category::Fatal)
            || (self.logging_on && self.enabled[cat as usize])
    }

    /// Apply fmi2SetDebugLogging: with no categories all are switched to `on`; otherwise the named
    /// ones (logAll names all). Unknown names are refused before anything changes.
    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[&str],
    ) -> Result<(), String> {
        let mut idx = Vec::new();
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(5) => idx.extend(0..5),
                Some(i) => idx.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(format!("unknown log category \"{c}\"; known: {known:?}"));
                }
            }
        }
        self.logging_on = on;
        if categories.is_empty() {
            self.enabled = [on; 5];
        } else {
            for i in idx {
                self.enabled[i] = on;
            }
        }
        Ok(())
    }

    /// Send a message, if the filter lets it through.
    pub fn log(&self, status: Status, cat: Category, message: &str) {
        if !self.is_enabled(cat) {
            return;
        }
        let Some(cb) = self.callback else { return };
        // In FMI 2.0 logging '#' starts a value-reference escape (#r12#); user text (names, paths,
        // numbers) is written with "##" so the host shows a '#'.
        let msg = crate::vars::to_cstring(&message.replace('#', "##"));
        let cat_name = crate::vars::to_cstring(LOG_CATEGORIES[cat as usize].0);
        // SAFETY: `cb` is the host's fmi2CallbackLogger given at instantiation; every pointer passed is
        // a valid NUL-terminated string that lives for the call, and the format is the literal "%s"
        // with exactly one string argument, so the host's printf-style formatting reads nothing else.
        unsafe {
            cb(
                self.environment,
                self.instance_name.as_ptr(),
                status.to_c(),
                cat_name.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }

    /// Log an informational message under logCalls.
    pub fn info(&self, message: &str) {
        self.log(Status::Ok, Category::Calls, message);
    }

    /// Log a warning.
    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, Category::Warning, message);
    }
}
