//! The ten Model Exchange functions (FMI 2.0 section 3.2) and fmi2GetDirectionalDerivative.
//!
//! A Model Exchange instance keeps its continuous states in the variable table (the state
//! variables of [`Model::continuous_states`]); fmi2SetTime, fmi2SetContinuousStates and the
//! setters mark the derivatives and outputs stale, and the next getter has the model evaluate them
//! ([`Model::evaluate`]) once. The model has no event indicators; its time events come from
//! [`Model::next_time_event`] through fmi2NewDiscreteStates, and no event changes a state.

use super::boundary::{host_write, slice, slice_mut, with_instance};
use super::values::reals_finite;
use super::{Fail, Instance, REAL, all_finite, err};
use crate::logger::{Category, Status};
use crate::state::{Call, Func, Interface, State};
use crate::vars::Variables;
use crate::{Causality, Model, sys};

/// Refuse a vector length other than the model's number of states.
fn check_nx<M: Model>(nx: usize, what: &str) -> Result<(), Fail> {
    let n = M::continuous_states().len();
    if nx != n {
        return err(format!(
            "{what} has {nx} elements; this FMU has {n} continuous states"
        ));
    }
    Ok(())
}

/// fmi2EnterEventMode.
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn enter_event_mode<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `enter_event_mode_as`.
    unsafe { enter_event_mode_as::<M>(Func::EnterEventMode.into(), c) }
}

/// [`enter_event_mode`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`enter_event_mode`].
pub(crate) unsafe fn enter_event_mode_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        inst.cur.state = State::EventMode;
        Ok(Status::Ok)
    })
}

/// fmi2NewDiscreteStates: nothing discrete changes in this layer's models; the event information
/// announces the model's next time event.
///
/// # Safety
/// `event_info` must be null or point to a writable `fmi2EventInfo`.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn new_discrete_states<M: Model>(
    c: sys::fmi2Component,
    event_info: *mut sys::fmi2EventInfo,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `new_discrete_states_as`.
    unsafe { new_discrete_states_as::<M>(Func::NewDiscreteStates.into(), c, event_info) }
}

/// [`new_discrete_states`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`new_discrete_states`].
pub(crate) unsafe fn new_discrete_states_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    event_info: *mut sys::fmi2EventInfo,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        let t = inst.cur.time;
        let next = inst.cur.model.next_time_event(&inst.cur.values, t);
        if let Some(n) = next
            && !(n.is_finite() && n > t)
        {
            return err(format!(
                "the model's next time event {n} is not a finite time after t = {t}"
            ));
        }
        let info = sys::fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: sys::fmi2Boolean::from(next.is_some()),
            nextEventTime: next.unwrap_or(0.0),
        };
        // SAFETY: null or a writable fmi2EventInfo (this function's contract).
        unsafe { host_write(event_info, "fmi2eventInfo", info) }?;
        if inst.log.is_enabled(Category::Calls) {
            inst.log.info(&format!(
                "{} at t = {t}: next time event {next:?}",
                call.c_name()
            ));
        }
        Ok(Status::Ok)
    })
}

/// fmi2EnterContinuousTimeMode.
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn enter_continuous_time_mode<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `enter_continuous_time_mode_as`.
    unsafe { enter_continuous_time_mode_as::<M>(Func::EnterContinuousTimeMode.into(), c) }
}

/// [`enter_continuous_time_mode`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`enter_continuous_time_mode`].
pub(crate) unsafe fn enter_continuous_time_mode_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        inst.cur.state = State::ContinuousTimeMode;
        Ok(Status::Ok)
    })
}

/// fmi2CompletedIntegratorStep: no step events, no termination (the description says
/// `completedIntegratorStepNotNeeded="true"`; a host that calls it anyway gets false twice).
///
/// # Safety
/// `enter_event_mode` and `terminate_simulation` must be null or writable.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn completed_integrator_step<M: Model>(
    c: sys::fmi2Component,
    _no_set_prior_state: sys::fmi2Boolean,
    enter_event_mode: *mut sys::fmi2Boolean,
    terminate_simulation: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `completed_integrator_step_as`.
    unsafe {
        completed_integrator_step_as::<M>(
            Func::CompletedIntegratorStep.into(),
            c,
            _no_set_prior_state,
            enter_event_mode,
            terminate_simulation,
        )
    }
}

/// [`completed_integrator_step`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`completed_integrator_step`].
pub(crate) unsafe fn completed_integrator_step_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    _no_set_prior_state: sys::fmi2Boolean,
    enter_event_mode: *mut sys::fmi2Boolean,
    terminate_simulation: *mut sys::fmi2Boolean,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |_| {
        // SAFETY: null or writable (this function's contract); a null one is refused.
        unsafe { host_write(enter_event_mode, "enterEventMode", 0) }?;
        // SAFETY: as above.
        unsafe { host_write(terminate_simulation, "terminateSimulation", 0) }?;
        Ok(Status::Ok)
    })
}

/// fmi2SetTime: any finite time (a solver may go back within its step).
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn set_time<M: Model>(c: sys::fmi2Component, time: f64) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `set_time_as`.
    unsafe { set_time_as::<M>(Func::SetTime.into(), c, time) }
}

/// [`set_time`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`set_time`].
pub(crate) unsafe fn set_time_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    time: f64,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        if !time.is_finite() {
            return err(format!("time {time} is not finite"));
        }
        if time != inst.cur.time {
            inst.cur.time = time;
            inst.cur.me_dirty = true;
        }
        Ok(Status::Ok)
    })
}

/// fmi2SetContinuousStates: all of them, finite, or none.
///
/// # Safety
/// `x` must hold `nx` elements.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn set_continuous_states<M: Model>(
    c: sys::fmi2Component,
    x: *const f64,
    nx: usize,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `set_continuous_states_as`.
    unsafe { set_continuous_states_as::<M>(Func::SetContinuousStates.into(), c, x, nx) }
}

/// [`set_continuous_states`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`set_continuous_states`].
pub(crate) unsafe fn set_continuous_states_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    x: *const f64,
    nx: usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        check_nx::<M>(nx, "x")?;
        // SAFETY: null or `nx` readable elements (this function's contract).
        let xs = unsafe { slice(x, nx) }?;
        if !all_finite(xs) {
            let (k, v) = xs
                .iter()
                .enumerate()
                .find(|(_, v)| !v.is_finite())
                .map(|(k, v)| (k, *v))
                .unwrap_or((0, f64::NAN));
            let name = M::continuous_states()[k].0.def().name;
            return err(format!(
                "x[{k}] (\"{name}\") = {v}: non-finite states are refused"
            ));
        }
        for ((state, _), &v) in M::continuous_states().iter().zip(xs) {
            inst.cur.values.reals[state.vr() as usize] = v;
        }
        inst.cur.me_dirty = true;
        Ok(Status::Ok)
    })
}

/// Read the Reals of one component of every (state, derivative) pair into `out`, after bringing
/// the values up to date, and refuse a non-finite one.
fn read_vector<M: Model>(
    inst: &mut Instance<M>,
    out: &mut [f64],
    pick: impl Fn(&(M::Var, M::Var)) -> M::Var,
) -> Result<(), Fail> {
    inst.refresh_initial()?;
    inst.refresh_model_exchange()?;
    let vrs: Vec<u32> = M::continuous_states()
        .iter()
        .map(|p| pick(p).vr())
        .collect();
    for (o, &vr) in out.iter_mut().zip(&vrs) {
        *o = inst.cur.values.reals[vr as usize];
    }
    reals_finite(inst, &vrs, out)
}

/// fmi2GetDerivatives.
///
/// # Safety
/// `derivatives` must hold `nx` writable elements.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_derivatives<M: Model>(
    c: sys::fmi2Component,
    derivatives: *mut f64,
    nx: usize,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `get_derivatives_as`.
    unsafe { get_derivatives_as::<M>(Func::GetDerivatives.into(), c, derivatives, nx) }
}

/// [`get_derivatives`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`get_derivatives`].
pub(crate) unsafe fn get_derivatives_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    derivatives: *mut f64,
    nx: usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        check_nx::<M>(nx, "derivatives")?;
        // SAFETY: null or `nx` writable elements (this function's contract).
        let out = unsafe { slice_mut(derivatives, nx) }?;
        read_vector(inst, out, |p| p.1)?;
        Ok(Status::Ok)
    })
}

/// fmi2GetContinuousStates.
///
/// # Safety
/// `x` must hold `nx` writable elements.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_continuous_states<M: Model>(
    c: sys::fmi2Component,
    x: *mut f64,
    nx: usize,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `get_continuous_states_as`.
    unsafe { get_continuous_states_as::<M>(Func::GetContinuousStates.into(), c, x, nx) }
}

/// [`get_continuous_states`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`get_continuous_states`].
pub(crate) unsafe fn get_continuous_states_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    x: *mut f64,
    nx: usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        check_nx::<M>(nx, "x")?;
        // SAFETY: null or `nx` writable elements (this function's contract).
        let out = unsafe { slice_mut(x, nx) }?;
        read_vector(inst, out, |p| p.0)?;
        Ok(Status::Ok)
    })
}

/// fmi2GetEventIndicators: the layer's models have none (`numberOfEventIndicators="0"`).
///
/// # Safety
/// `indicators` must hold `ni` writable elements.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_event_indicators<M: Model>(
    c: sys::fmi2Component,
    _indicators: *mut f64,
    ni: usize,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `get_event_indicators_as`.
    unsafe { get_event_indicators_as::<M>(Func::GetEventIndicators.into(), c, _indicators, ni) }
}

/// [`get_event_indicators`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`get_event_indicators`].
pub(crate) unsafe fn get_event_indicators_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    _indicators: *mut f64,
    ni: usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |_| {
        if ni != 0 {
            return err(format!(
                "eventIndicators has {ni} elements; this FMU has 0 event indicators"
            ));
        }
        Ok(Status::Ok)
    })
}

/// fmi2GetNominalsOfContinuousStates: each state's `nominal` (1 where it declares none).
///
/// # Safety
/// `nominals` must hold `nx` writable elements.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_nominals_of_continuous_states<M: Model>(
    c: sys::fmi2Component,
    nominals: *mut f64,
    nx: usize,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `get_nominals_of_continuous_states_as`.
    unsafe {
        get_nominals_of_continuous_states_as::<M>(
            Func::GetNominalsOfContinuousStates.into(),
            c,
            nominals,
            nx,
        )
    }
}

/// [`get_nominals_of_continuous_states`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`get_nominals_of_continuous_states`].
pub(crate) unsafe fn get_nominals_of_continuous_states_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    nominals: *mut f64,
    nx: usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        check_nx::<M>(nx, "x_nominal")?;
        // SAFETY: null or `nx` writable elements (this function's contract).
        let out = unsafe { slice_mut(nominals, nx) }?;
        for (o, (state, _)) in out.iter_mut().zip(M::continuous_states()) {
            *o = inst.defs[state.vr() as usize].nominal.unwrap_or(1.0);
        }
        Ok(Status::Ok)
    })
}

/// What a value reference may be in fmi2GetDirectionalDerivative for an instance of `interface`:
/// a known (an input, or for Model Exchange a state) or an unknown (an output, or for Model
/// Exchange a state derivative).
fn check_dd_refs<M: Model>(
    inst: &Instance<M>,
    vrs: &[u32],
    known: bool,
) -> Result<Vec<M::Var>, Fail> {
    let me = inst.cur.interface == Interface::ModelExchange;
    let states = M::continuous_states();
    let mut vars = Vec::with_capacity(vrs.len());
    inst.check_vrs(vrs, REAL)?;
    for &vr in vrs {
        let var = M::Var::ALL[vr as usize];
        let d = &inst.defs[vr as usize];
        let ok = if known {
            d.causality == Causality::Input || (me && states.iter().any(|p| p.0 == var))
        } else {
            d.causality == Causality::Output || (me && states.iter().any(|p| p.1 == var))
        };
        if !ok {
            let want = match (known, me) {
                (true, true) => "an input or a continuous state",
                (true, false) => "an input",
                (false, true) => "an output or a state derivative",
                (false, false) => "an output",
            };
            return err(format!(
                "\"{}\" (value reference {vr}) is not {want}, as a{} must be",
                d.name,
                if known { " known" } else { "n unknown" }
            ));
        }
        vars.push(var);
    }
    Ok(vars)
}

/// fmi2GetDirectionalDerivative: `dvUnknown = J · dvKnown` for the unknowns and knowns named, at
/// the current values (section 2.1.9), from [`Model::directional_derivative`].
///
/// # Safety
/// `unknowns` and `d_unknown` must hold `n_unknowns` elements, `knowns` and `d_known` `n_knowns`.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_directional_derivative<M: Model>(
    c: sys::fmi2Component,
    unknowns: *const sys::fmi2ValueReference,
    n_unknowns: usize,
    knowns: *const sys::fmi2ValueReference,
    n_knowns: usize,
    d_known: *const sys::fmi2Real,
    d_unknown: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `get_directional_derivative_as`.
    unsafe {
        get_directional_derivative_as::<M>(
            Func::GetDirectionalDerivative.into(),
            c,
            unknowns,
            n_unknowns,
            knowns,
            n_knowns,
            d_known,
            d_unknown,
        )
    }
}

/// [`get_directional_derivative`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`get_directional_derivative`].
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn get_directional_derivative_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    unknowns: *const sys::fmi2ValueReference,
    n_unknowns: usize,
    knowns: *const sys::fmi2ValueReference,
    n_knowns: usize,
    d_known: *const sys::fmi2Real,
    d_unknown: *mut sys::fmi2Real,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        if !M::provides_directional_derivative() {
            return err("not supported: the FMU declares providesDirectionalDerivative=\"false\"");
        }
        // SAFETY: each pointer is null or holds its count of elements (this function's contract).
        let (u, k, dk) = unsafe {
            (
                slice(unknowns, n_unknowns)?,
                slice(knowns, n_knowns)?,
                slice(d_known, n_knowns)?,
            )
        };
        // SAFETY: as above; the output does not overlap the inputs.
        let out = unsafe { slice_mut(d_unknown, n_unknowns) }?;
        let uv = check_dd_refs(inst, u, false)?;
        let kv = check_dd_refs(inst, k, true)?;
        if !all_finite(dk) {
            return err("dvKnown holds a non-finite value");
        }
        inst.refresh_initial()?;
        inst.refresh_model_exchange()?;
        let (t, interface) = (inst.cur.time, inst.cur.interface);
        let cur = &mut inst.cur;
        cur.model
            .directional_derivative(&cur.values, t, interface, &uv, &kv, dk, out)
            .or_else(|e| err(format!("the directional derivative at t = {t}: {e}")))?;
        if !all_finite(out) {
            return err(format!(
                "the directional derivative at t = {t} is not finite"
            ));
        }
        Ok(Status::Ok)
    })
}
