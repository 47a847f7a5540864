//! Logging through the host's logger (FMI 2.0's variadic `fmi2CallbackLogger` or FMI 3.0's
//! `fmi3LogMessageCallback`), filtered by loggingOn and the log categories.

use crate::{sys, sys3};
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

    /// The FMI 3.0 value.
    pub fn to_c3(self) -> sys3::fmi3Status {
        match self {
            Status::Ok => sys3::fmi3Status_fmi3OK,
            Status::Warning => sys3::fmi3Status_fmi3Warning,
            Status::Discard => sys3::fmi3Status_fmi3Discard,
            Status::Error => sys3::fmi3Status_fmi3Error,
            Status::Fatal => sys3::fmi3Status_fmi3Fatal,
        }
    }
}

/// The host's callback, of one standard or the other.
#[derive(Clone, Copy)]
pub(crate) enum Callback {
    /// FMI 2.0: variadic, with the instance name; '#' escapes value references.
    Fmi2(sys::fmi2CallbackLogger),
    /// FMI 3.0: the message as it is (the environment identifies the instance).
    Fmi3(sys3::fmi3LogMessageCallback),
}

/// The host's logger with this instance's name and filter.
pub struct Logger {
    callback: Callback,
    environment: *mut std::ffi::c_void,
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
        Self::with_callback(
            Callback::Fmi2(callback),
            environment,
            instance_name,
            logging_on,
        )
    }

    /// A logger for one instance, through either standard's callback.
    pub(crate) fn with_callback(
        callback: Callback,
        environment: *mut std::ffi::c_void,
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
        let cat_name = crate::vars::to_cstring(LOG_CATEGORIES[cat as usize].0);
        // In FMI 2.0 and 3.0 logging alike '#' starts a value-reference escape (#r12# in 2.0,
        // #12# in 3.0); user text (names, paths, numbers) is written with "##" so the host shows
        // a '#'.
        let msg = crate::vars::to_cstring(&message.replace('#', "##"));
        match self.callback {
            Callback::Fmi2(Some(cb)) => {
                // SAFETY: `cb` is the host's fmi2CallbackLogger given at instantiation; every
                // pointer passed is a valid NUL-terminated string that lives for the call, and the
                // format is the literal "%s" with exactly one string argument, so the host's
                // printf-style formatting reads nothing else.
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
            Callback::Fmi3(Some(cb)) => {
                // SAFETY: `cb` is the host's fmi3LogMessageCallback given at instantiation, with
                // the environment it gave; both strings are NUL-terminated and live for the call
                // (FMI 3.0 section 2.2: the host copies what it keeps).
                unsafe {
                    cb(
                        self.environment,
                        status.to_c3(),
                        cat_name.as_ptr(),
                        msg.as_ptr(),
                    );
                }
            }
            Callback::Fmi2(None) | Callback::Fmi3(None) => {}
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
