//! fmi2DoStep, fmi2CancelStep, the status queries and the unsupported derivative functions.

use super::boundary::{host_write, with_instance};
use super::{Fail, err, time_tolerance};
use crate::logger::{Category, Status};
use crate::state::{Func, State};
use crate::{Model, StepError, sys};

/// fmi2GetDirectionalDerivative: not supported (providesDirectionalDerivative = false).
///
/// Any handle may be passed: one that is not a live instance is refused. The arrays are not read.
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_directional_derivative<M: Model>(
    c: sys::fmi2Component,
    _unknowns: *const sys::fmi2ValueReference,
    _n_unknowns: usize,
    _knowns: *const sys::fmi2ValueReference,
    _n_knowns: usize,
    _d_known: *const sys::fmi2Real,
    _d_unknown: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    with_instance::<M>(c, Func::GetDirectionalDerivative, |_| {
        err("not supported: the FMU declares providesDirectionalDerivative=\"false\"")
    })
}

/// fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false).
///
/// Any handle may be passed: one that is not a live instance is refused.
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: sys::fmi2Component,
    _vr: *const sys::fmi2ValueReference,
    _n: usize,
    _order: *const sys::fmi2Integer,
    _value: *const sys::fmi2Real,
) -> sys::fmi2Status {
    with_instance::<M>(c, Func::SetRealInputDerivatives, |_| {
        err("not supported: the FMU declares canInterpolateInputs=\"false\"")
    })
}

/// fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0).
///
/// Any handle may be passed: one that is not a live instance is refused.
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: sys::fmi2Component,
    _vr: *const sys::fmi2ValueReference,
    _n: usize,
    _order: *const sys::fmi2Integer,
    _value: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    with_instance::<M>(c, Func::GetRealOutputDerivatives, |_| {
        err("not supported: the FMU declares maxOutputDerivativeOrder=\"0\"")
    })
}

/// fmi2DoStep: checks the communication point, the step size and the stop time, runs the model,
/// and refuses to report success when any Real became non-finite.
///
/// Any handle may be passed: one that is not a live instance is refused.
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn do_step<M: Model>(
    c: sys::fmi2Component,
    t: f64,
    h: f64,
    _no_set_fmu_state_prior: sys::fmi2Boolean,
) -> sys::fmi2Status {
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
            }) if last_successful_time.is_finite() && (t..=end).contains(&last_successful_time) => {
                cur.state = State::StepFailed;
                cur.terminated_by_model = true;
                cur.last_successful_time = last_successful_time;
                cur.time = last_successful_time;
                cur.outputs_pending = inst.any_deferred;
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
        // The model has advanced: its deferred outputs are those of an earlier time from here on,
        // also if the check below refuses the step (getters remain allowed in the error state).
        inst.cur.outputs_pending = inst.any_deferred;
        // The model writes Reals only through `Values::set_real`, which marks a non-finite one:
        // the whole table is scanned only then (it was a sixth of the layer's cost of a step).
        if inst.cur.values.take_non_finite_written() {
            inst.check_finite(|| format!("the step from {t} to {end}"))?;
        }
        let cur = &mut inst.cur;
        cur.time = end;
        cur.last_successful_time = end;
        Ok(Status::Ok)
    })
}

/// fmi2CancelStep: never legal (canRunAsynchronuously = false, so no step is ever in progress).
///
/// Any handle may be passed: one that is not a live instance is refused.
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn cancel_step<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    with_instance::<M>(c, Func::CancelStep, |_| {
        err("not supported: the FMU declares canRunAsynchronuously=\"false\"")
    })
}

pub(super) fn status_kind_name(s: sys::fmi2StatusKind) -> String {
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
/// `value` must be null or writable.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut sys::fmi2Status,
) -> sys::fmi2Status {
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

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
///
/// # Safety
/// `value` must be null or writable.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_real_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut f64,
) -> sys::fmi2Status {
    with_instance::<M>(c, Func::GetRealStatus, |inst| {
        if s == sys::fmi2StatusKind_fmi2LastSuccessfulTime {
            // SAFETY: `value` is null or a writable fmi2Real (this function's contract).
            unsafe { host_write(value, "value", inst.cur.last_successful_time) }?;
            return Ok(Status::Ok);
        }
        Err(Fail(
            Status::Discard,
            format!("{} is not a Real status", status_kind_name(s)),
        ))
    })
}

/// fmi2GetIntegerStatus: FMI 2.0 defines no Integer status.
///
/// # Safety
/// `value` must be null or writable.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_integer_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut sys::fmi2Integer,
) -> sys::fmi2Status {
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

/// fmi2GetBooleanStatus: fmi2Terminated (true after the model asked to stop with fmi2Discard).
///
/// # Safety
/// `value` must be null or writable.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_boolean_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    with_instance::<M>(c, Func::GetBooleanStatus, |inst| {
        if s == sys::fmi2StatusKind_fmi2Terminated {
            let terminated = sys::fmi2Boolean::from(inst.cur.terminated_by_model);
            // SAFETY: `value` is null or a writable fmi2Boolean (this function's contract).
            unsafe { host_write(value, "value", terminated) }?;
            return Ok(Status::Ok);
        }
        Err(Fail(
            Status::Discard,
            format!("{} is not a Boolean status", status_kind_name(s)),
        ))
    })
}

/// fmi2GetStringStatus: fmi2PendingStatus, always empty (no step is ever pending).
///
/// # Safety
/// `value` must be null or writable.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_string_status<M: Model>(
    c: sys::fmi2Component,
    s: sys::fmi2StatusKind,
    value: *mut sys::fmi2String,
) -> sys::fmi2Status {
    with_instance::<M>(c, Func::GetStringStatus, |inst| {
        if s == sys::fmi2StatusKind_fmi2PendingStatus {
            // SAFETY: `value` is null or a writable fmi2String (this function's contract).
            unsafe { host_write(value, "value", inst.pending_status.as_ptr()) }?;
            return Ok(Status::Ok);
        }
        Err(Fail(
            Status::Discard,
            format!("{} is not a String status", status_kind_name(s)),
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_kinds_are_named_as_the_standard_names_them() {
        for (kind, name) in [
            (sys::fmi2StatusKind_fmi2DoStepStatus, "fmi2DoStepStatus"),
            (sys::fmi2StatusKind_fmi2PendingStatus, "fmi2PendingStatus"),
            (
                sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                "fmi2LastSuccessfulTime",
            ),
            (sys::fmi2StatusKind_fmi2Terminated, "fmi2Terminated"),
            (99, "unknown status kind 99"),
        ] {
            assert_eq!(status_kind_name(kind), name);
        }
    }
}
