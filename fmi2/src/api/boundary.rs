//! The pointer-checking boundary: every call from the host passes through [`with_instance`] (handle
//! lookup, state-table check, `catch_unwind`, logging of the outcome) and reads host memory only
//! through [`slice`], [`slice_mut`], [`host_str`], [`host_bytes`], [`host_bytes_mut`],
//! [`host_read`] and [`host_write`].

use super::registry::lookup;
use super::{Fail, INSTANCE_MAGIC, Instance, MAX_VALUE_REFERENCES, err};
use crate::logger::{Category, Status};
use crate::state::{Call, State};
use crate::{Model, sys};
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;

pub(super) static PANIC_LOCATION: Mutex<Option<String>> = Mutex::new(None);

/// Route panics inside the FMU to the FMI logger only: the library's own panic hook records where
/// it happened and prints nothing, so a host's console stays clean (the message and place reach
/// the host through its logger as an fmi2Fatal line). Each cdylib has its own standard library, so
/// this hook governs this library's panics only.
/// Not under `cfg(fuzzing)`: a fuzzer links the FMU into its own binary and needs its own hook, which
/// turns a panic (a finding) into an abort with the message.
pub(crate) fn install_panic_hook() {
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

/// The log category of a failed call's message, by the status it returns.
fn category_of(s: Status) -> Category {
    match s {
        Status::Discard => Category::Discard,
        Status::Warning => Category::Warning,
        Status::Fatal => Category::Fatal,
        _ => Category::Error,
    }
}

pub(super) fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

/// Run `body` for the instance behind `c`: registry lookup, magic check, state-table check,
/// catch_unwind, logging of the outcome and the state change an error implies.
///
/// Any handle may be passed: one that is not a live instance of `M` in the registry is refused
/// before anything behind it is read. Sound only under the threading rule of the module (see
/// [`crate::api`]): every public function that reaches it is `unsafe` with that contract, which is
/// why this module-private function can be safe.
pub(crate) fn with_instance<M: Model>(
    c: sys::fmi2Component,
    f: impl Into<Call>,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, Fail>,
) -> sys::fmi2Status {
    let f: Call = f.into();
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
        if f.version() != inst.version {
            return Err(Fail(
                Status::Error,
                format!(
                    "this is an instance of the {} interface, not of {}",
                    inst.version,
                    f.version()
                ),
            ));
        }
        if !f.allowed(inst.cur.state, inst.cur.interface) {
            let why = match f.interface() {
                Some(i) if i != inst.cur.interface => {
                    format!(
                        " (a {i:?} function, and this is a {:?} instance)",
                        inst.cur.interface
                    )
                }
                _ => String::new(),
            };
            return Err(Fail(
                Status::Error,
                format!("illegal call in state {:?}{why}", inst.cur.state),
            ));
        }
        body(inst)
    }));
    // SAFETY: as above; the closure's borrow has ended.
    let inst = unsafe { &mut *ptr };
    let status = match outcome {
        Ok(Ok(s)) => s,
        Ok(Err(Fail(s, msg))) => {
            inst.log
                .log(s, category_of(s), &format!("{}: {msg}", f.c_name()));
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
        Status::Error if inst.cur.state != State::Fatal && !f.is_free() => {
            inst.cur.state = State::Error
        }
        Status::Fatal => inst.cur.state = State::Fatal,
        _ => {}
    }
    status.to_c()
}

/// Read the live instance behind `c` after a call (for the out-arguments FMI 3.0 returns beside
/// the status); `None` for a handle that is not a live instance of `M`.
///
/// Sound under the threading rule of the module, as [`with_instance`].
pub(crate) fn peek<M: Model, R>(
    c: sys::fmi2Component,
    f: impl FnOnce(&Instance<M>) -> R,
) -> Option<R> {
    let ptr = lookup::<M>(c as usize)?;
    // SAFETY: the handle is in the live set, so `ptr` is an instance of `M` not yet freed, and
    // the host calls an instance from one thread at a time (see `with_instance`).
    let inst = unsafe { &*ptr };
    (inst.magic == INSTANCE_MAGIC).then(|| f(inst))
}

/// A slice from a host pointer and count; `None` when the pointer is null but the count is not zero.
///
/// # Safety
/// When non-null, `p` must point to at least `n` readable elements.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Result<&'a [T], Fail> {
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
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Result<&'a mut [T], Fail> {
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
pub(crate) unsafe fn host_str<'a>(p: *const c_char, what: &str) -> Result<&'a str, Fail> {
    if p.is_null() {
        return err(format!("{what} is a null pointer"));
    }
    // SAFETY: non-null and NUL-terminated per the caller.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .or_else(|_| err(format!("{what} is not valid UTF-8")))
}

/// The bytes of a buffer the host passes (a serialized FMU state): any length a slice can have,
/// unlike [`slice`], whose limit is for value arrays.
///
/// # Safety
/// When non-null, `p` must point to `n` readable bytes.
pub(crate) unsafe fn host_bytes<'a>(p: *const u8, n: usize, what: &str) -> Result<&'a [u8], Fail> {
    if p.is_null() {
        return err(format!("{what} is a null pointer"));
    }
    if n > isize::MAX as usize {
        return err(format!(
            "{what}: {n} bytes is more than any buffer can hold"
        ));
    }
    // SAFETY: non-null, at most isize::MAX bytes, and the caller guarantees `n` readable bytes.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A writable byte buffer of the host (for fmi2SerializeFMUstate); see [`host_bytes`].
///
/// # Safety
/// When non-null, `p` must point to `n` writable bytes that nothing else accesses during the call.
pub(crate) unsafe fn host_bytes_mut<'a>(
    p: *mut u8,
    n: usize,
    what: &str,
) -> Result<&'a mut [u8], Fail> {
    if p.is_null() {
        return err(format!("{what} is a null pointer"));
    }
    if n > isize::MAX as usize {
        return err(format!(
            "{what}: {n} bytes is more than any buffer can hold"
        ));
    }
    // SAFETY: non-null, at most isize::MAX bytes, and the caller guarantees `n` writable bytes.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// Read a value the host passes by pointer (an in-out `fmi2FMUstate*`, for example).
///
/// # Safety
/// When non-null, `p` must point to a readable, initialised `T`.
pub(crate) unsafe fn host_read<T: Copy>(p: *const T, what: &str) -> Result<T, Fail> {
    if p.is_null() {
        return err(format!("{what} is a null pointer"));
    }
    // SAFETY: non-null, and the caller guarantees a readable, initialised `T`.
    Ok(unsafe { p.read() })
}

/// Write a result through a pointer the host passes (`size_t*`, `fmi2Real*`, `fmi2FMUstate*`).
///
/// # Safety
/// When non-null, `p` must point to a writable `T`.
pub(crate) unsafe fn host_write<T>(p: *mut T, what: &str, value: T) -> Result<(), Fail> {
    if p.is_null() {
        return err(format!("{what} is a null pointer"));
    }
    // SAFETY: non-null, and the caller guarantees a writable `T`.
    unsafe { p.write(value) };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failure_is_logged_in_the_category_of_its_status() {
        assert_eq!(category_of(Status::Discard), Category::Discard);
        assert_eq!(category_of(Status::Warning), Category::Warning);
        assert_eq!(category_of(Status::Fatal), Category::Fatal);
        assert_eq!(category_of(Status::Error), Category::Error);
    }

    #[test]
    fn a_panic_message_is_its_text_whatever_its_type() {
        let p = std::panic::catch_unwind(|| panic!("plain text")).expect_err("panicked");
        assert_eq!(panic_message(&*p), "plain text");
        let n = 3;
        let p = std::panic::catch_unwind(|| panic!("formatted {n}")).expect_err("panicked");
        assert_eq!(panic_message(&*p), "formatted 3");
        let p = std::panic::catch_unwind(|| std::panic::panic_any(42_u8)).expect_err("panicked");
        assert_eq!(panic_message(&*p), "unknown panic payload");
    }
}
