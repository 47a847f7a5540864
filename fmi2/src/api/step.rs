//! fmi2DoStep, fmi2CancelStep, the status queries and the unsupported input and output derivative
//! functions.

use super::boundary::{host_write, with_instance};
use super::{Fail, err, time_tolerance};
use crate::logger::{Category, Status};
use crate::state::{Call, Func, State, Version};
use crate::{Model, StepError, sys};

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
    // SAFETY: the contract of this function is that of `get_real_output_derivatives_as`.
    unsafe {
        get_real_output_derivatives_as::<M>(
            Func::GetRealOutputDerivatives.into(),
            c,
            _vr,
            _n,
            _order,
            _value,
        )
    }
}

/// [`get_real_output_derivatives`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`get_real_output_derivatives`].
pub(crate) unsafe fn get_real_output_derivatives_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    _vr: *const sys::fmi2ValueReference,
    _n: usize,
    _order: *const sys::fmi2Integer,
    _value: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |_| {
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
    // SAFETY: the contract of this function is that of `do_step_as`.
    unsafe { do_step_as::<M>(Func::DoStep.into(), c, t, h, _no_set_fmu_state_prior) }
}

/// [`do_step`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`do_step`].
pub(crate) unsafe fn do_step_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    t: f64,
    h: f64,
    _no_set_fmu_state_prior: sys::fmi2Boolean,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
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
            inst.log
                .info(&format!("{}: t = {t}, h = {h}", call.c_name()));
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
                // The state reached is reported as a success in FMI 3.0 (below): it must pass the
                // check of a completed step.
                if inst.cur.values.take_non_finite_written() {
                    inst.check_finite(|| format!("the step from {t} to {last_successful_time}"))?;
                }
                // FMI 3.0 has no discarded step that ends a run: the step succeeds short, with
                // terminateSimulation (the FMI 3.0 entry point sets it from the state), and the
                // reason is a warning.
                return Err(Fail(
                    match call.version() {
                        Version::Fmi2 => Status::Discard,
                        Version::Fmi3 => Status::Warning,
                    },
                    reason,
                ));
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
    use super::super::registry::{lookup, register};
    use super::super::{Instance, enter_initialization_mode, exit_initialization_mode};
    use super::super::{free_instance, setup_experiment};
    use super::*;
    use crate::Logger;
    use crate::description::tests::Probe;
    use std::sync::Mutex;

    /// What the instances of these tests logged through the fmi-sys C shim: (instance, message).
    static LOGGED: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

    struct Capture;
    impl log::Log for Capture {
        fn enabled(&self, _: &log::Metadata) -> bool {
            true
        }
        fn log(&self, r: &log::Record) {
            if let Ok(mut l) = LOGGED.lock() {
                l.push((r.target().to_owned(), r.args().to_string()));
            }
        }
        fn flush(&self) {}
    }

    fn logged(instance: &str) -> Vec<String> {
        LOGGED
            .lock()
            .map(|l| {
                l.iter()
                    .filter(|m| m.0 == instance)
                    .map(|m| m.1.clone())
                    .collect()
            })
            .unwrap_or_default()
    }

    /// A Probe instance named `name` in the layer's registry, initialized through the layer's own
    /// functions and stepping from `start`; it logs (errors only) to [`LOGGED`] through the
    /// fmi-sys C shim. Made as fmi2Instantiate makes it but without calling it: that installs the
    /// layer's panic hook, which prints nothing, and every failing test of this binary would then
    /// fail without its message.
    fn stepping(name: &str, start: f64) -> sys::fmi2Component {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            let _ = log::set_logger(&Capture);
            log::set_max_level(log::LevelFilter::Trace);
        });
        let callback: sys::fmi2CallbackLogger = Some(sys::logger::callback_logger_handler);
        let log = Logger::new(callback, std::ptr::null_mut(), name, false);
        let inst = Box::new(Instance::<Probe>::fresh(
            log,
            String::new(),
            None,
            crate::state::Interface::CoSimulation,
        ));
        let c = register::<Probe>(Box::into_raw(inst) as usize) as sys::fmi2Component;
        // SAFETY: a live instance, called from one thread.
        unsafe {
            assert_eq!(setup_experiment::<Probe>(c, 0, 0.0, start, 0, 0.0), OK);
            assert_eq!(enter_initialization_mode::<Probe>(c), OK);
            assert_eq!(exit_initialization_mode::<Probe>(c), OK);
            c
        }
    }

    const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;
    const ERROR: sys::fmi2Status = sys::fmi2Status_fmi2Error;

    /// The instance's time and state.
    fn now(c: sys::fmi2Component) -> (f64, State) {
        let p = lookup::<Probe>(c as usize).expect("live");
        // SAFETY: a live instance, used by this test's thread only, between calls.
        let inst = unsafe { &*p };
        (inst.cur.time, inst.cur.state)
    }

    fn step(c: sys::fmi2Component, t: f64, h: f64) -> sys::fmi2Status {
        // SAFETY: a live instance, called from one thread.
        unsafe { do_step::<Probe>(c, t, h, 0) }
    }

    /// fmi2DoStep takes a step from the instance's own time (to within the tolerance of
    /// `time_tolerance`: 1e-9 s here) and refuses with fmi2Error, a logged reason and the time
    /// unchanged a step from any other point: ahead of it, behind it (the previous point again),
    /// just outside the tolerance, and the default start 0 when the experiment starts at 1.
    #[test]
    fn do_step_takes_a_step_only_from_the_instances_own_time() {
        let c = stepping("from-own-time", 0.0);
        assert_eq!(step(c, 0.0, 0.1), OK);
        assert_eq!(now(c), (0.1, State::StepComplete));
        let within = 0.1 + 5e-10;
        assert_eq!(step(c, within, 0.1), OK, "{:?}", logged("from-own-time"));
        assert_eq!(now(c), (within + 0.1, State::StepComplete));
        assert!(logged("from-own-time").is_empty());
        // SAFETY: a live instance, freed once.
        unsafe { free_instance::<Probe>(c) };

        let refused = [
            ("ahead", 0.0, &[][..], 0.5),
            ("behind", 0.0, &[0.0, 0.1][..], 0.1),
            ("outside-the-tolerance", 1.0, &[1.0][..], 1.1 + 3e-9),
            ("not-the-start", 1.0, &[][..], 0.0),
        ];
        for (name, start, before, t) in refused {
            let c = stepping(name, start);
            for &b in before {
                assert_eq!(step(c, b, 0.1), OK, "{name}: the step from {b}");
            }
            let (time, _) = now(c);
            assert!((t - time).abs() > 2e-9, "{name}: {t} is not {time}");
            assert_eq!(step(c, t, 0.1), ERROR, "{name}: a step from {t} at {time}");
            assert_eq!(
                now(c),
                (time, State::Error),
                "{name}: the time is unchanged"
            );
            let want = format!(
                "fmi2DoStep: currentCommunicationPoint {t} does not match the FMU's time {time}"
            );
            let log = logged(name);
            assert!(
                log.len() == 1 && log[0].starts_with(&want),
                "{name}: {log:?}, want {want:?}"
            );
            // SAFETY: a live instance, freed once.
            unsafe { free_instance::<Probe>(c) };
        }
    }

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
