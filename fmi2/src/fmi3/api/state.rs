//! FMU state, directional derivatives, and the functions of features not offered.

use super::*;

macro_rules! not_offered {
    ($($(#[$doc:meta])* $name:ident, $f:ident, $why:literal, ($($arg:ident: $at:ty),*);)*) => {$(
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        #[allow(clippy::too_many_arguments)]
        pub unsafe fn $name<M: Model>(i: Inst, $(_: $at),*) -> Status3 {
            refuse::<M>(i, Func3::$f, $why.into())
        }
    )*};
}

not_offered! {
    /// fmi3GetNumberOfVariableDependencies.
    get_number_of_variable_dependencies, GetNumberOfVariableDependencies,
        "not provided (providesPerElementDependencies=\"false\"): the dependencies are in \
         modelDescription.xml's ModelStructure",
        (vr: Vr, n: *mut usize);
    /// fmi3GetVariableDependencies.
    get_variable_dependencies, GetVariableDependencies,
        "not provided (providesPerElementDependencies=\"false\"): the dependencies are in \
         modelDescription.xml's ModelStructure",
        (dependent: Vr, element_of_dependent: *mut usize, independents: *mut Vr,
         element_of_independents: *mut usize, kinds: *mut sys3::fmi3DependencyKind, n: usize);
    /// fmi3GetAdjointDerivative.
    get_adjoint_derivative, GetAdjointDerivative,
        "not provided (providesAdjointDerivatives=\"false\"); fmi3GetDirectionalDerivative is",
        (unknowns: *const Vr, n_unknowns: usize, knowns: *const Vr, n_knowns: usize,
         seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize);
    /// fmi3EnterConfigurationMode.
    enter_configuration_mode, EnterConfigurationMode,
        "this FMU has no structural parameters, so no configuration mode", ();
    /// fmi3ExitConfigurationMode.
    exit_configuration_mode, ExitConfigurationMode,
        "this FMU has no structural parameters, so no configuration mode", ();
    /// fmi3EvaluateDiscreteStates.
    evaluate_discrete_states, EvaluateDiscreteStates,
        "not provided (providesEvaluateDiscreteStates=\"false\")", ();
    /// fmi3EnterStepMode: only after Event Mode, which Co-Simulation here does not have.
    enter_step_mode, EnterStepMode, "this FMU has no Event Mode in Co-Simulation", ();
    /// fmi3ActivateModelPartition.
    activate_model_partition, ActivateModelPartition,
        "this FMU offers no Scheduled Execution", (clock: Vr, activation_time: f64);
}

/// fmi3GetFMUState.
///
/// # Safety
/// `state` must be null or point to a readable and writable handle; see the module documentation.
pub unsafe fn get_fmu_state<M: Model>(i: Inst, state: *mut sys3::fmi3FMUState) -> Status3 {
    // SAFETY: the contract of this function; the handle types are the same (void*).
    st(unsafe { a::get_fmu_state_as::<M>(call(Func3::GetFMUState), i, state) })
}

/// fmi3SetFMUState.
///
/// # Safety
/// See the module documentation; any handle may be passed.
pub unsafe fn set_fmu_state<M: Model>(i: Inst, state: sys3::fmi3FMUState) -> Status3 {
    // SAFETY: the contract of this function.
    st(unsafe { a::set_fmu_state_as::<M>(call(Func3::SetFMUState), i, state) })
}

/// fmi3FreeFMUState.
///
/// # Safety
/// `state` must be null or point to a readable and writable handle; see the module documentation.
pub unsafe fn free_fmu_state<M: Model>(i: Inst, state: *mut sys3::fmi3FMUState) -> Status3 {
    // SAFETY: the contract of this function.
    st(unsafe { a::free_fmu_state_as::<M>(call(Func3::FreeFMUState), i, state) })
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// `size` must be null or writable; see the module documentation.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    i: Inst,
    state: sys3::fmi3FMUState,
    size: *mut usize,
) -> Status3 {
    // SAFETY: the contract of this function.
    st(unsafe {
        a::serialized_fmu_state_size_as::<M>(call(Func3::SerializedFMUStateSize), i, state, size)
    })
}

/// fmi3SerializeFMUState: the same bytes as FMI 2.0's (a state serialized by one standard's
/// instance can be restored by the other's of the same build).
///
/// # Safety
/// `bytes` must be null or hold `size` writable bytes; see the module documentation.
pub unsafe fn serialize_fmu_state<M: Model>(
    i: Inst,
    state: sys3::fmi3FMUState,
    bytes: *mut u8,
    size: usize,
) -> Status3 {
    // SAFETY: the contract of this function; fmi2Byte (char) and fmi3Byte (uint8_t) are bytes.
    st(unsafe {
        a::serialize_fmu_state_as::<M>(call(Func3::SerializeFMUState), i, state, bytes.cast(), size)
    })
}

/// fmi3DeserializeFMUState.
///
/// # Safety
/// `bytes` must be null or hold `size` readable bytes, `state` null or writable; see the module
/// documentation.
pub unsafe fn deserialize_fmu_state<M: Model>(
    i: Inst,
    bytes: *const u8,
    size: usize,
    state: *mut sys3::fmi3FMUState,
) -> Status3 {
    // SAFETY: the contract of this function; both byte types are bytes.
    st(unsafe {
        a::deserialize_fmu_state_as::<M>(
            call(Func3::DeserializeFMUState),
            i,
            bytes.cast(),
            size,
            state,
        )
    })
}

/// fmi3GetDirectionalDerivative: sensitivity = J · seed, the seed and sensitivity as long as
/// the knowns and unknowns (all scalars).
///
/// # Safety
/// Each array must hold its count of elements; see the module documentation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    i: Inst,
    unknowns: *const Vr,
    n_unknowns: usize,
    knowns: *const Vr,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status3 {
    let f = Func3::GetDirectionalDerivative;
    if n_seed != n_knowns || n_sensitivity != n_unknowns {
        return refuse::<M>(
            i,
            f,
            format!(
                "nSeed = {n_seed} for {n_knowns} knowns and nSensitivity = {n_sensitivity} for \
                 {n_unknowns} unknowns; every variable of this FMU is a scalar"
            ),
        );
    }
    // SAFETY: the contract of this function.
    st(unsafe {
        a::get_directional_derivative_as::<M>(
            call(f),
            i,
            unknowns,
            n_unknowns,
            knowns,
            n_knowns,
            seed,
            sensitivity,
        )
    })
}
