//! fmi3DoStep and the Model Exchange functions, with their out-arguments.

use super::*;

/// Refuse a call whose out-argument is a null pointer, before anything is done (`names` pairs
/// each pointer's nullness with its name); `None` when every one can be written.
fn null_out<M: Model>(i: Inst, f: Func3, outs: &[(bool, &str)]) -> Option<Status3> {
    outs.iter()
        .find(|(null, _)| *null)
        .map(|(_, name)| refuse::<M>(i, f, format!("{name} is a null pointer")))
}

/// fmi3DoStep: the step of FMI 2.0, and its out-arguments: no event handling, no early return,
/// `terminateSimulation` when the model ended the run (then the step stops short, at
/// `lastSuccessfulTime`, with fmi3Warning), `lastSuccessfulTime` always.
///
/// # Safety
/// The out-arguments must be null or writable; see the module documentation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    i: Inst,
    t: f64,
    h: f64,
    no_set_prior_state: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status3 {
    let f = Func3::DoStep;
    let outs = [
        (event_handling_needed.is_null(), "eventHandlingNeeded"),
        (terminate_simulation.is_null(), "terminateSimulation"),
        (early_return.is_null(), "earlyReturn"),
        (last_successful_time.is_null(), "lastSuccessfulTime"),
    ];
    if let Some(s) = null_out::<M>(i, f, &outs) {
        return s;
    }
    // SAFETY: the contract of this function.
    let s = unsafe { a::do_step_as::<M>(call(f), i, t, h, no_set_prior_state.into()) };
    if !succeeded(s) {
        return st(s);
    }
    let Some((terminated, reached)) = peek::<M, _>(i, |inst| {
        (inst.cur.terminated_by_model, inst.cur.last_successful_time)
    }) else {
        return st(sys::fmi2Status_fmi2Error);
    };
    // SAFETY: all four are non-null (checked above) and writable (this function's contract).
    unsafe {
        event_handling_needed.write(false);
        terminate_simulation.write(terminated);
        early_return.write(false);
        last_successful_time.write(reached);
    }
    st(s)
}

/// fmi3GetOutputDerivatives: not provided (maxOutputDerivativeOrder = 0).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_output_derivatives<M: Model>(
    i: Inst,
    vr: *const Vr,
    n_vr: usize,
    orders: *const i32,
    values: *mut f64,
    _n_values: usize,
) -> Status3 {
    // SAFETY: the contract of this function; the refusal reads none of the arrays.
    st(unsafe {
        a::get_real_output_derivatives_as::<M>(
            call(Func3::GetOutputDerivatives),
            i,
            vr,
            n_vr,
            orders,
            values,
        )
    })
}

/// fmi3UpdateDiscreteStates (Model Exchange): nothing discrete changes; the next time event of
/// the model is announced.
///
/// # Safety
/// The out-arguments must be null or writable; see the module documentation.
pub unsafe fn update_discrete_states<M: Model>(
    i: Inst,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_changed: *mut bool,
    values_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> Status3 {
    let f = Func3::UpdateDiscreteStates;
    let outs = [
        (
            discrete_states_need_update.is_null(),
            "discreteStatesNeedUpdate",
        ),
        (terminate_simulation.is_null(), "terminateSimulation"),
        (
            nominals_changed.is_null(),
            "nominalsOfContinuousStatesChanged",
        ),
        (values_changed.is_null(), "valuesOfContinuousStatesChanged"),
        (next_event_time_defined.is_null(), "nextEventTimeDefined"),
        (next_event_time.is_null(), "nextEventTime"),
    ];
    if let Some(s) = null_out::<M>(i, f, &outs) {
        return s;
    }
    let mut info = sys::fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    // SAFETY: the contract of this function; `info` is writable.
    let s = unsafe { a::new_discrete_states_as::<M>(call(f), i, &mut info) };
    if succeeded(s) {
        // SAFETY: all six are non-null (checked above) and writable (this function's contract).
        unsafe {
            discrete_states_need_update.write(info.newDiscreteStatesNeeded != 0);
            terminate_simulation.write(info.terminateSimulation != 0);
            nominals_changed.write(false);
            values_changed.write(false);
            next_event_time_defined.write(info.nextEventTimeDefined != 0);
            next_event_time.write(info.nextEventTime);
        }
    }
    st(s)
}

/// fmi3CompletedIntegratorStep: no step event, no termination.
///
/// # Safety
/// The out-arguments must be null or writable; see the module documentation.
pub unsafe fn completed_integrator_step<M: Model>(
    i: Inst,
    no_set_prior_state: bool,
    enter_event_mode: *mut bool,
    terminate_simulation: *mut bool,
) -> Status3 {
    let f = Func3::CompletedIntegratorStep;
    let outs = [
        (enter_event_mode.is_null(), "enterEventMode"),
        (terminate_simulation.is_null(), "terminateSimulation"),
    ];
    if let Some(s) = null_out::<M>(i, f, &outs) {
        return s;
    }
    let (mut event, mut stop) = (0, 0);
    // SAFETY: the contract of this function; both locals are writable.
    let s = unsafe {
        a::completed_integrator_step_as::<M>(
            call(f),
            i,
            no_set_prior_state.into(),
            &mut event,
            &mut stop,
        )
    };
    if succeeded(s) {
        // SAFETY: both non-null (checked above) and writable (this function's contract).
        unsafe {
            enter_event_mode.write(event != 0);
            terminate_simulation.write(stop != 0);
        }
    }
    st(s)
}

/// fmi3SetTime.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_time<M: Model>(i: Inst, time: f64) -> Status3 {
    // SAFETY: the contract of this function.
    st(unsafe { a::set_time_as::<M>(call(Func3::SetTime), i, time) })
}

macro_rules! vector {
    ($($(#[$doc:meta])* $name:ident, $f:ident, $as:ident, $ptr:ty;)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// The array must hold `n` elements; see the module documentation.
        pub unsafe fn $name<M: Model>(i: Inst, x: $ptr, n: usize) -> Status3 {
            // SAFETY: the contract of this function.
            st(unsafe { a::$as::<M>(call(Func3::$f), i, x, n) })
        }
    )*};
}

vector! {
    /// fmi3SetContinuousStates.
    set_continuous_states, SetContinuousStates, set_continuous_states_as, *const f64;
    /// fmi3GetContinuousStateDerivatives.
    get_continuous_state_derivatives, GetContinuousStateDerivatives, get_derivatives_as, *mut f64;
    /// fmi3GetEventIndicators (this layer's models have none).
    get_event_indicators, GetEventIndicators, get_event_indicators_as, *mut f64;
    /// fmi3GetContinuousStates.
    get_continuous_states, GetContinuousStates, get_continuous_states_as, *mut f64;
    /// fmi3GetNominalsOfContinuousStates.
    get_nominals_of_continuous_states, GetNominalsOfContinuousStates,
        get_nominals_of_continuous_states_as, *mut f64;
}

/// fmi3GetNumberOfEventIndicators: none.
///
/// # Safety
/// `n` must be null or writable; see the module documentation.
pub unsafe fn get_number_of_event_indicators<M: Model>(i: Inst, n: *mut usize) -> Status3 {
    // SAFETY: null or writable (this function's contract).
    unsafe {
        count::<M>(
            i,
            Func3::GetNumberOfEventIndicators,
            n,
            "nEventIndicators",
            0,
        )
    }
}

/// fmi3GetNumberOfContinuousStates.
///
/// # Safety
/// `n` must be null or writable; see the module documentation.
pub unsafe fn get_number_of_continuous_states<M: Model>(i: Inst, n: *mut usize) -> Status3 {
    let nx = M::continuous_states().len();
    // SAFETY: null or writable (this function's contract).
    unsafe {
        count::<M>(
            i,
            Func3::GetNumberOfContinuousStates,
            n,
            "nContinuousStates",
            nx,
        )
    }
}

/// Write a count through the host's pointer, in a call the state table allows.
///
/// # Safety
/// `n` must be null or writable.
unsafe fn count<M: Model>(i: Inst, f: Func3, n: *mut usize, name: &str, value: usize) -> Status3 {
    st(with_instance::<M>(i, call(f), |_| {
        // SAFETY: null or writable (this function's contract); a null one is refused.
        unsafe { crate::api::boundary::host_write(n, name, value) }?;
        Ok(Status::Ok)
    }))
}
