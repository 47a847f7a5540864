//! fmi2Get*/fmi2Set* for the four base types: value references, types, causality and variability,
//! ranges and finiteness checked before anything is read or written.

use super::boundary::{host_str, slice, slice_mut, with_instance};
use super::{BOOLEAN, Fail, INTEGER, Instance, REAL, STRING, all_finite, err};
use crate::logger::Status;
use crate::state::{Call, Func};
use crate::vars::to_cstring;
use crate::{Model, sys};

/// No getter returns fmi2OK with a non-finite Real, from any state (fmi2GetReal is also
/// allowed after an error, for diagnosis): `out` holds the values of `vrs` just read.
pub(super) fn reals_finite<M: Model>(
    inst: &Instance<M>,
    vrs: &[sys::fmi2ValueReference],
    out: &[f64],
) -> Result<(), Fail> {
    if all_finite(out) {
        return Ok(());
    }
    match vrs.iter().zip(out).find(|(_, x)| !x.is_finite()) {
        Some((&r, x)) => err(format!(
            "\"{}\" is {x}: no finite value to return (state {:?})",
            inst.defs[r as usize].name, inst.cur.state
        )),
        None => Ok(()),
    }
}

pub(super) fn nothing_to_check<M: Model, T>(
    _: &Instance<M>,
    _: &[sys::fmi2ValueReference],
    _: &[T],
) -> Result<(), Fail> {
    Ok(())
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $name_as:ident, $func:expr, $cty:ty, $kind:ident, $check_out:ident, |$vals:ident, $i:ident| $read:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `vr` and `value` must hold `nvr` elements.
        /// The host calls an instance from one thread at a time and frees it during no other call on it
        /// (FMI 2.0 section 2.1.1; see [`crate::api`]).
        pub unsafe fn $name<M: Model>(
            c: sys::fmi2Component,
            vr: *const sys::fmi2ValueReference,
            nvr: usize,
            value: *mut $cty,
        ) -> sys::fmi2Status {
            // SAFETY: the contract of this function is that of the one below.
            unsafe { $name_as::<M>($func.into(), c, vr, nvr, value) }
        }

        /// The getter above for a function of either standard (`call` names it for the state
        /// check and the log).
        ///
        /// # Safety
        /// As the getter above.
        pub(crate) unsafe fn $name_as<M: Model>(
            call: Call,
            c: sys::fmi2Component,
            vr: *const sys::fmi2ValueReference,
            nvr: usize,
            value: *mut $cty,
        ) -> sys::fmi2Status {
            with_instance::<M>(c, call, |inst| {
                // SAFETY: `vr` and `value` are null or hold `nvr` elements (the contract above).
                let vrs = unsafe { slice(vr, nvr) }?;
                // SAFETY: as above, and `value` does not overlap `vr` (the contract above).
                let out = unsafe { slice_mut(value, nvr) }?;
                let deferred = inst.check_vrs(vrs, $kind)?;
                inst.refresh_initial()?;
                inst.refresh_model_exchange()?;
                if deferred {
                    inst.complete_deferred();
                }
                let $vals = &inst.cur.values;
                for (o, &r) in out.iter_mut().zip(vrs) {
                    let $i = r as usize;
                    *o = $read;
                }
                $check_out(&inst, vrs, out)?;
                Ok(Status::Ok)
            })
        }
    };
}

getter!(
    /// fmi2GetReal.
    get_real, get_real_as, Func::GetReal, f64, REAL, reals_finite, |v, i| v.reals[i]
);
getter!(
    /// fmi2GetInteger.
    get_integer, get_integer_as, Func::GetInteger, sys::fmi2Integer, INTEGER, nothing_to_check, |v, i| v.integers[i]
);
getter!(
    /// fmi2GetBoolean.
    get_boolean, get_boolean_as, Func::GetBoolean, sys::fmi2Boolean, BOOLEAN, nothing_to_check, |v, i| sys::fmi2Boolean::from(v.booleans[i])
);
getter!(
    /// fmi2GetString: the pointers stay valid until the next call that sets a string or frees the instance.
    get_string, get_string_as, Func::GetString, sys::fmi2String, STRING, nothing_to_check, |v, i| v.strings[i].as_ptr()
);

/// fmi2SetReal: refuses non-finite values, values outside [min, max] and variables that cannot be set
/// in the current state, before anything is changed.
///
/// # Safety
/// `vr` and `value` must hold `nvr` elements.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn set_real<M: Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `set_real_as`.
    unsafe { set_real_as::<M>(Func::SetReal.into(), c, vr, nvr, value) }
}

/// [`set_real`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`set_real`].
pub(crate) unsafe fn set_real_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: `vr` and `value` are null or hold `nvr` elements (this function's contract).
        let vrs = unsafe { slice(vr, nvr) }?;
        // SAFETY: as above.
        let vals = unsafe { slice(value, nvr) }?;
        // Every check in one pass first; only when one fails, the checks one after another for
        // the message (the first failing check of the first failing value, as always).
        if !inst.reals_settable(vrs, vals) {
            inst.check_vrs(vrs, REAL)?;
            inst.check_settable(vrs)?;
            for (&r, &x) in vrs.iter().zip(vals) {
                if !x.is_finite() {
                    let name = inst.defs[r as usize].name;
                    return err(format!("\"{name}\" = {x}: non-finite values are refused"));
                }
                inst.check_range(r, x)?;
            }
        }
        for (&r, &x) in vrs.iter().zip(vals) {
            inst.cur.values.reals[r as usize] = x;
        }
        inst.after_set();
        Ok(Status::Ok)
    })
}

/// fmi2SetInteger.
///
/// # Safety
/// `vr` and `value` must hold `nvr` elements.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn set_integer<M: Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Integer,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `set_integer_as`.
    unsafe { set_integer_as::<M>(Func::SetInteger.into(), c, vr, nvr, value) }
}

/// [`set_integer`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`set_integer`].
pub(crate) unsafe fn set_integer_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Integer,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: `vr` and `value` are null or hold `nvr` elements (this function's contract).
        let vrs = unsafe { slice(vr, nvr) }?;
        // SAFETY: as above.
        let vals = unsafe { slice(value, nvr) }?;
        inst.check_vrs(vrs, INTEGER)?;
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

/// fmi2SetBoolean (any non-zero value is true).
///
/// # Safety
/// `vr` and `value` must hold `nvr` elements.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn set_boolean<M: Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Boolean,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `set_boolean_as`.
    unsafe { set_boolean_as::<M>(Func::SetBoolean.into(), c, vr, nvr, value) }
}

/// [`set_boolean`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`set_boolean`].
pub(crate) unsafe fn set_boolean_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2Boolean,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: `vr` and `value` are null or hold `nvr` elements (this function's contract).
        let vrs = unsafe { slice(vr, nvr) }?;
        // SAFETY: as above.
        let vals = unsafe { slice(value, nvr) }?;
        inst.check_vrs(vrs, BOOLEAN)?;
        inst.check_settable(vrs)?;
        for (&r, &x) in vrs.iter().zip(vals) {
            inst.cur.values.booleans[r as usize] = x != 0;
        }
        inst.after_set();
        Ok(Status::Ok)
    })
}

/// fmi2SetString (the strings are copied).
///
/// # Safety
/// `vr` and `value` must hold `nvr` elements, each string
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
/// NUL-terminated.
pub unsafe fn set_string<M: Model>(
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2String,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `set_string_as`.
    unsafe { set_string_as::<M>(Func::SetString.into(), c, vr, nvr, value) }
}

/// [`set_string`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`set_string`].
pub(crate) unsafe fn set_string_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    vr: *const sys::fmi2ValueReference,
    nvr: usize,
    value: *const sys::fmi2String,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: `vr` and `value` are null or hold `nvr` elements (this function's contract).
        let vrs = unsafe { slice(vr, nvr) }?;
        // SAFETY: as above.
        let vals = unsafe { slice(value, nvr) }?;
        inst.check_vrs(vrs, STRING)?;
        inst.check_settable(vrs)?;
        let mut copies = Vec::with_capacity(nvr);
        for (i, &p) in vals.iter().enumerate() {
            // SAFETY: each string is null or NUL-terminated (this function's contract).
            copies.push(to_cstring(unsafe { host_str(p, &format!("value[{i}]")) }?));
        }
        for (&r, s) in vrs.iter().zip(copies) {
            inst.cur.values.strings[r as usize] = s;
        }
        inst.after_set();
        Ok(Status::Ok)
    })
}
