//! The FMI 3.0 functions, listed once (fmi3FunctionTypes.h of FMI 3.0.2, in the header's order).
//!
//! [`with_fmi3_functions!`] hands the list to a macro of the caller's, as [`with_functions!`]
//! does for FMI 2.0: the export layer's `extern "C"` definitions and their signature checks, the
//! FMI 3.0 state table's function enum and a host's loader expand it. An entry reads
//! `Short cName cTYPE rust_name (argument: Type, ...) -> Return;` with the header's types (as
//! `$crate::sys3` paths). Groups: `global` (no instance), `instance` (the common functions,
//! FMI 3.0 section 2.3), `model_exchange` (section 3.2), `co_simulation` (section 4.2) and
//! `scheduled_execution` (section 5.2).
//!
//! [`with_functions!`]: crate::with_functions

/// Invoke `$callback! { extra global { entries } instance { entries } model_exchange { entries }
/// co_simulation { entries } scheduled_execution { entries } }` with every FMI 3.0 function. The
/// callback is a macro name or a path in brackets; tokens after it are passed on in front.
#[macro_export]
macro_rules! with_fmi3_functions {
    ($callback:ident $($extra:tt)*) => {
        $crate::with_fmi3_functions! { [$callback] $($extra)* }
    };
    ([$($callback:tt)*] $($extra:tt)*) => {
        $($callback)*! {
            $($extra)*
            global {
                GetVersion fmi3GetVersion fmi3GetVersionTYPE get_version
                    () -> *const ::std::ffi::c_char;
                InstantiateModelExchange fmi3InstantiateModelExchange fmi3InstantiateModelExchangeTYPE
                    instantiate_model_exchange
                    (instance_name: $crate::sys3::fmi3String, token: $crate::sys3::fmi3String,
                     resource_path: $crate::sys3::fmi3String, visible: $crate::sys3::fmi3Boolean,
                     logging_on: $crate::sys3::fmi3Boolean,
                     environment: $crate::sys3::fmi3InstanceEnvironment,
                     log_message: $crate::sys3::fmi3LogMessageCallback)
                    -> $crate::sys3::fmi3Instance;
                InstantiateCoSimulation fmi3InstantiateCoSimulation fmi3InstantiateCoSimulationTYPE
                    instantiate_co_simulation
                    (instance_name: $crate::sys3::fmi3String, token: $crate::sys3::fmi3String,
                     resource_path: $crate::sys3::fmi3String, visible: $crate::sys3::fmi3Boolean,
                     logging_on: $crate::sys3::fmi3Boolean,
                     event_mode_used: $crate::sys3::fmi3Boolean,
                     early_return_allowed: $crate::sys3::fmi3Boolean,
                     required_intermediate: *const $crate::sys3::fmi3ValueReference,
                     n_required_intermediate: usize,
                     environment: $crate::sys3::fmi3InstanceEnvironment,
                     log_message: $crate::sys3::fmi3LogMessageCallback,
                     intermediate_update: $crate::sys3::fmi3IntermediateUpdateCallback)
                    -> $crate::sys3::fmi3Instance;
                InstantiateScheduledExecution fmi3InstantiateScheduledExecution fmi3InstantiateScheduledExecutionTYPE
                    instantiate_scheduled_execution
                    (instance_name: $crate::sys3::fmi3String, token: $crate::sys3::fmi3String,
                     resource_path: $crate::sys3::fmi3String, visible: $crate::sys3::fmi3Boolean,
                     logging_on: $crate::sys3::fmi3Boolean,
                     environment: $crate::sys3::fmi3InstanceEnvironment,
                     log_message: $crate::sys3::fmi3LogMessageCallback,
                     clock_update: $crate::sys3::fmi3ClockUpdateCallback,
                     lock_preemption: $crate::sys3::fmi3LockPreemptionCallback,
                     unlock_preemption: $crate::sys3::fmi3UnlockPreemptionCallback)
                    -> $crate::sys3::fmi3Instance;
            }
            instance {
                FreeInstance fmi3FreeInstance fmi3FreeInstanceTYPE free_instance
                    (i: $crate::sys3::fmi3Instance) -> ();
                SetDebugLogging fmi3SetDebugLogging fmi3SetDebugLoggingTYPE set_debug_logging
                    (i: $crate::sys3::fmi3Instance, logging_on: $crate::sys3::fmi3Boolean,
                     n_categories: usize,
                     categories: *const $crate::sys3::fmi3String) -> $crate::sys3::fmi3Status;
                EnterInitializationMode fmi3EnterInitializationMode fmi3EnterInitializationModeTYPE
                    enter_initialization_mode
                    (i: $crate::sys3::fmi3Instance, tolerance_defined: $crate::sys3::fmi3Boolean,
                     tolerance: $crate::sys3::fmi3Float64, start_time: $crate::sys3::fmi3Float64,
                     stop_time_defined: $crate::sys3::fmi3Boolean,
                     stop_time: $crate::sys3::fmi3Float64) -> $crate::sys3::fmi3Status;
                ExitInitializationMode fmi3ExitInitializationMode fmi3ExitInitializationModeTYPE
                    exit_initialization_mode
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                EnterEventMode fmi3EnterEventMode fmi3EnterEventModeTYPE enter_event_mode
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                Terminate fmi3Terminate fmi3TerminateTYPE terminate
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                Reset fmi3Reset fmi3ResetTYPE reset
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                GetFloat32 fmi3GetFloat32 fmi3GetFloat32TYPE get_float32
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3Float32,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetFloat64 fmi3GetFloat64 fmi3GetFloat64TYPE get_float64
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3Float64,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetInt8 fmi3GetInt8 fmi3GetInt8TYPE get_int8
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3Int8,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetUInt8 fmi3GetUInt8 fmi3GetUInt8TYPE get_uint8
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3UInt8,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetInt16 fmi3GetInt16 fmi3GetInt16TYPE get_int16
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3Int16,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetUInt16 fmi3GetUInt16 fmi3GetUInt16TYPE get_uint16
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3UInt16,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetInt32 fmi3GetInt32 fmi3GetInt32TYPE get_int32
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3Int32,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetUInt32 fmi3GetUInt32 fmi3GetUInt32TYPE get_uint32
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3UInt32,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetInt64 fmi3GetInt64 fmi3GetInt64TYPE get_int64
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3Int64,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetUInt64 fmi3GetUInt64 fmi3GetUInt64TYPE get_uint64
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3UInt64,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetBoolean fmi3GetBoolean fmi3GetBooleanTYPE get_boolean
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3Boolean,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetString fmi3GetString fmi3GetStringTYPE get_string
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3String,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetBinary fmi3GetBinary fmi3GetBinaryTYPE get_binary
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, sizes: *mut usize, values: *mut $crate::sys3::fmi3Binary,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                GetClock fmi3GetClock fmi3GetClockTYPE get_clock
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *mut $crate::sys3::fmi3Clock) -> $crate::sys3::fmi3Status;
                SetFloat32 fmi3SetFloat32 fmi3SetFloat32TYPE set_float32
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3Float32,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetFloat64 fmi3SetFloat64 fmi3SetFloat64TYPE set_float64
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3Float64,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetInt8 fmi3SetInt8 fmi3SetInt8TYPE set_int8
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3Int8,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetUInt8 fmi3SetUInt8 fmi3SetUInt8TYPE set_uint8
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3UInt8,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetInt16 fmi3SetInt16 fmi3SetInt16TYPE set_int16
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3Int16,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetUInt16 fmi3SetUInt16 fmi3SetUInt16TYPE set_uint16
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3UInt16,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetInt32 fmi3SetInt32 fmi3SetInt32TYPE set_int32
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3Int32,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetUInt32 fmi3SetUInt32 fmi3SetUInt32TYPE set_uint32
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3UInt32,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetInt64 fmi3SetInt64 fmi3SetInt64TYPE set_int64
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3Int64,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetUInt64 fmi3SetUInt64 fmi3SetUInt64TYPE set_uint64
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3UInt64,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetBoolean fmi3SetBoolean fmi3SetBooleanTYPE set_boolean
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3Boolean,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetString fmi3SetString fmi3SetStringTYPE set_string
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, values: *const $crate::sys3::fmi3String,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetBinary fmi3SetBinary fmi3SetBinaryTYPE set_binary
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, sizes: *const usize, values: *const $crate::sys3::fmi3Binary,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                SetClock fmi3SetClock fmi3SetClockTYPE set_clock
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize,
                     values: *const $crate::sys3::fmi3Clock) -> $crate::sys3::fmi3Status;
                GetNumberOfVariableDependencies fmi3GetNumberOfVariableDependencies fmi3GetNumberOfVariableDependenciesTYPE
                    get_number_of_variable_dependencies
                    (i: $crate::sys3::fmi3Instance, vr: $crate::sys3::fmi3ValueReference,
                     n: *mut usize) -> $crate::sys3::fmi3Status;
                GetVariableDependencies fmi3GetVariableDependencies fmi3GetVariableDependenciesTYPE
                    get_variable_dependencies
                    (i: $crate::sys3::fmi3Instance, dependent: $crate::sys3::fmi3ValueReference,
                     element_of_dependent: *mut usize,
                     independents: *mut $crate::sys3::fmi3ValueReference,
                     element_of_independents: *mut usize,
                     kinds: *mut $crate::sys3::fmi3DependencyKind,
                     n: usize) -> $crate::sys3::fmi3Status;
                GetFMUState fmi3GetFMUState fmi3GetFMUStateTYPE get_fmu_state
                    (i: $crate::sys3::fmi3Instance,
                     state: *mut $crate::sys3::fmi3FMUState) -> $crate::sys3::fmi3Status;
                SetFMUState fmi3SetFMUState fmi3SetFMUStateTYPE set_fmu_state
                    (i: $crate::sys3::fmi3Instance,
                     state: $crate::sys3::fmi3FMUState) -> $crate::sys3::fmi3Status;
                FreeFMUState fmi3FreeFMUState fmi3FreeFMUStateTYPE free_fmu_state
                    (i: $crate::sys3::fmi3Instance,
                     state: *mut $crate::sys3::fmi3FMUState) -> $crate::sys3::fmi3Status;
                SerializedFMUStateSize fmi3SerializedFMUStateSize fmi3SerializedFMUStateSizeTYPE
                    serialized_fmu_state_size
                    (i: $crate::sys3::fmi3Instance, state: $crate::sys3::fmi3FMUState,
                     size: *mut usize) -> $crate::sys3::fmi3Status;
                SerializeFMUState fmi3SerializeFMUState fmi3SerializeFMUStateTYPE
                    serialize_fmu_state
                    (i: $crate::sys3::fmi3Instance, state: $crate::sys3::fmi3FMUState,
                     bytes: *mut $crate::sys3::fmi3Byte, size: usize) -> $crate::sys3::fmi3Status;
                DeserializeFMUState fmi3DeserializeFMUState fmi3DeserializeFMUStateTYPE
                    deserialize_fmu_state
                    (i: $crate::sys3::fmi3Instance, bytes: *const $crate::sys3::fmi3Byte,
                     size: usize,
                     state: *mut $crate::sys3::fmi3FMUState) -> $crate::sys3::fmi3Status;
                GetDirectionalDerivative fmi3GetDirectionalDerivative fmi3GetDirectionalDerivativeTYPE
                    get_directional_derivative
                    (i: $crate::sys3::fmi3Instance,
                     unknowns: *const $crate::sys3::fmi3ValueReference, n_unknowns: usize,
                     knowns: *const $crate::sys3::fmi3ValueReference, n_knowns: usize,
                     seed: *const $crate::sys3::fmi3Float64, n_seed: usize,
                     sensitivity: *mut $crate::sys3::fmi3Float64,
                     n_sensitivity: usize) -> $crate::sys3::fmi3Status;
                GetAdjointDerivative fmi3GetAdjointDerivative fmi3GetAdjointDerivativeTYPE
                    get_adjoint_derivative
                    (i: $crate::sys3::fmi3Instance,
                     unknowns: *const $crate::sys3::fmi3ValueReference, n_unknowns: usize,
                     knowns: *const $crate::sys3::fmi3ValueReference, n_knowns: usize,
                     seed: *const $crate::sys3::fmi3Float64, n_seed: usize,
                     sensitivity: *mut $crate::sys3::fmi3Float64,
                     n_sensitivity: usize) -> $crate::sys3::fmi3Status;
                EnterConfigurationMode fmi3EnterConfigurationMode fmi3EnterConfigurationModeTYPE
                    enter_configuration_mode
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                ExitConfigurationMode fmi3ExitConfigurationMode fmi3ExitConfigurationModeTYPE
                    exit_configuration_mode
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                GetIntervalDecimal fmi3GetIntervalDecimal fmi3GetIntervalDecimalTYPE
                    get_interval_decimal
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, intervals: *mut $crate::sys3::fmi3Float64,
                     qualifiers: *mut $crate::sys3::fmi3IntervalQualifier)
                    -> $crate::sys3::fmi3Status;
                GetIntervalFraction fmi3GetIntervalFraction fmi3GetIntervalFractionTYPE
                    get_interval_fraction
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, counters: *mut $crate::sys3::fmi3UInt64,
                     resolutions: *mut $crate::sys3::fmi3UInt64,
                     qualifiers: *mut $crate::sys3::fmi3IntervalQualifier)
                    -> $crate::sys3::fmi3Status;
                GetShiftDecimal fmi3GetShiftDecimal fmi3GetShiftDecimalTYPE get_shift_decimal
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize,
                     shifts: *mut $crate::sys3::fmi3Float64) -> $crate::sys3::fmi3Status;
                GetShiftFraction fmi3GetShiftFraction fmi3GetShiftFractionTYPE get_shift_fraction
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, counters: *mut $crate::sys3::fmi3UInt64,
                     resolutions: *mut $crate::sys3::fmi3UInt64) -> $crate::sys3::fmi3Status;
                SetIntervalDecimal fmi3SetIntervalDecimal fmi3SetIntervalDecimalTYPE
                    set_interval_decimal
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize,
                     intervals: *const $crate::sys3::fmi3Float64) -> $crate::sys3::fmi3Status;
                SetIntervalFraction fmi3SetIntervalFraction fmi3SetIntervalFractionTYPE
                    set_interval_fraction
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, counters: *const $crate::sys3::fmi3UInt64,
                     resolutions: *const $crate::sys3::fmi3UInt64) -> $crate::sys3::fmi3Status;
                SetShiftDecimal fmi3SetShiftDecimal fmi3SetShiftDecimalTYPE set_shift_decimal
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize,
                     shifts: *const $crate::sys3::fmi3Float64) -> $crate::sys3::fmi3Status;
                SetShiftFraction fmi3SetShiftFraction fmi3SetShiftFractionTYPE set_shift_fraction
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, counters: *const $crate::sys3::fmi3UInt64,
                     resolutions: *const $crate::sys3::fmi3UInt64) -> $crate::sys3::fmi3Status;
                EvaluateDiscreteStates fmi3EvaluateDiscreteStates fmi3EvaluateDiscreteStatesTYPE
                    evaluate_discrete_states
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                UpdateDiscreteStates fmi3UpdateDiscreteStates fmi3UpdateDiscreteStatesTYPE
                    update_discrete_states
                    (i: $crate::sys3::fmi3Instance,
                     discrete_states_need_update: *mut $crate::sys3::fmi3Boolean,
                     terminate_simulation: *mut $crate::sys3::fmi3Boolean,
                     nominals_changed: *mut $crate::sys3::fmi3Boolean,
                     values_changed: *mut $crate::sys3::fmi3Boolean,
                     next_event_time_defined: *mut $crate::sys3::fmi3Boolean,
                     next_event_time: *mut $crate::sys3::fmi3Float64) -> $crate::sys3::fmi3Status;
            }
            model_exchange {
                EnterContinuousTimeMode fmi3EnterContinuousTimeMode fmi3EnterContinuousTimeModeTYPE
                    enter_continuous_time_mode
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                CompletedIntegratorStep fmi3CompletedIntegratorStep fmi3CompletedIntegratorStepTYPE
                    completed_integrator_step
                    (i: $crate::sys3::fmi3Instance, no_set_prior_state: $crate::sys3::fmi3Boolean,
                     enter_event_mode: *mut $crate::sys3::fmi3Boolean,
                     terminate_simulation: *mut $crate::sys3::fmi3Boolean)
                    -> $crate::sys3::fmi3Status;
                SetTime fmi3SetTime fmi3SetTimeTYPE set_time
                    (i: $crate::sys3::fmi3Instance,
                     time: $crate::sys3::fmi3Float64) -> $crate::sys3::fmi3Status;
                SetContinuousStates fmi3SetContinuousStates fmi3SetContinuousStatesTYPE
                    set_continuous_states
                    (i: $crate::sys3::fmi3Instance, x: *const $crate::sys3::fmi3Float64,
                     nx: usize) -> $crate::sys3::fmi3Status;
                GetContinuousStateDerivatives fmi3GetContinuousStateDerivatives fmi3GetContinuousStateDerivativesTYPE
                    get_continuous_state_derivatives
                    (i: $crate::sys3::fmi3Instance, dx: *mut $crate::sys3::fmi3Float64,
                     nx: usize) -> $crate::sys3::fmi3Status;
                GetEventIndicators fmi3GetEventIndicators fmi3GetEventIndicatorsTYPE
                    get_event_indicators
                    (i: $crate::sys3::fmi3Instance, z: *mut $crate::sys3::fmi3Float64,
                     nz: usize) -> $crate::sys3::fmi3Status;
                GetContinuousStates fmi3GetContinuousStates fmi3GetContinuousStatesTYPE
                    get_continuous_states
                    (i: $crate::sys3::fmi3Instance, x: *mut $crate::sys3::fmi3Float64,
                     nx: usize) -> $crate::sys3::fmi3Status;
                GetNominalsOfContinuousStates fmi3GetNominalsOfContinuousStates fmi3GetNominalsOfContinuousStatesTYPE
                    get_nominals_of_continuous_states
                    (i: $crate::sys3::fmi3Instance, nominals: *mut $crate::sys3::fmi3Float64,
                     nx: usize) -> $crate::sys3::fmi3Status;
                GetNumberOfEventIndicators fmi3GetNumberOfEventIndicators fmi3GetNumberOfEventIndicatorsTYPE
                    get_number_of_event_indicators
                    (i: $crate::sys3::fmi3Instance, n: *mut usize) -> $crate::sys3::fmi3Status;
                GetNumberOfContinuousStates fmi3GetNumberOfContinuousStates fmi3GetNumberOfContinuousStatesTYPE
                    get_number_of_continuous_states
                    (i: $crate::sys3::fmi3Instance, n: *mut usize) -> $crate::sys3::fmi3Status;
            }
            co_simulation {
                EnterStepMode fmi3EnterStepMode fmi3EnterStepModeTYPE enter_step_mode
                    (i: $crate::sys3::fmi3Instance) -> $crate::sys3::fmi3Status;
                GetOutputDerivatives fmi3GetOutputDerivatives fmi3GetOutputDerivativesTYPE
                    get_output_derivatives
                    (i: $crate::sys3::fmi3Instance, vr: *const $crate::sys3::fmi3ValueReference,
                     n_vr: usize, orders: *const $crate::sys3::fmi3Int32,
                     values: *mut $crate::sys3::fmi3Float64,
                     n_values: usize) -> $crate::sys3::fmi3Status;
                DoStep fmi3DoStep fmi3DoStepTYPE do_step
                    (i: $crate::sys3::fmi3Instance, current_time: $crate::sys3::fmi3Float64,
                     step_size: $crate::sys3::fmi3Float64,
                     no_set_prior_state: $crate::sys3::fmi3Boolean,
                     event_handling_needed: *mut $crate::sys3::fmi3Boolean,
                     terminate_simulation: *mut $crate::sys3::fmi3Boolean,
                     early_return: *mut $crate::sys3::fmi3Boolean,
                     last_successful_time: *mut $crate::sys3::fmi3Float64)
                    -> $crate::sys3::fmi3Status;
            }
            scheduled_execution {
                ActivateModelPartition fmi3ActivateModelPartition fmi3ActivateModelPartitionTYPE
                    activate_model_partition
                    (i: $crate::sys3::fmi3Instance, clock: $crate::sys3::fmi3ValueReference,
                     activation_time: $crate::sys3::fmi3Float64) -> $crate::sys3::fmi3Status;
            }
        }
    };
}

/// Declare every FMI 3.0 function as an `extern "C"` import, for a host that links an FMU's
/// library statically (the fuzz targets): `fmi2_abi::declare_fmi3_functions!();`.
#[macro_export]
macro_rules! declare_fmi3_functions {
    () => {
        $crate::with_fmi3_functions! { [$crate::__declare_fmi3_functions] }
    };
}

/// Implementation detail of [`declare_fmi3_functions!`].
#[doc(hidden)]
#[macro_export]
macro_rules! __declare_fmi3_functions {
    ($($group:ident { $($f:ident $c:ident $t:ident $r:ident ($($a:ident : $at:ty),*) -> $ret:ty;)* })*) => {
        #[allow(dead_code, clippy::unused_unit, clippy::too_many_arguments)]
        unsafe extern "C" {
            $($(fn $c($($a: $at),*) -> $ret;)*)*
        }
    };
}

/// The C names of every FMI 3.0 function, in the order of the list: what an FMI 3.0 binary of
/// this layer exports.
pub const FMI3_NAMES: &[&str] = {
    macro_rules! names {
        ($($group:ident { $($f:ident $c:ident $t:ident $r:ident ($($a:tt)*) -> $ret:ty;)* })*) => {
            &[$($(stringify!($c),)*)*]
        };
    }
    with_fmi3_functions!(names)
};

#[cfg(test)]
mod tests {
    use super::FMI3_NAMES;

    /// fmi3FunctionTypes.h of FMI 3.0.2 declares 75 function types: 4 without an instance (the
    /// version and the three instantiations), 10 of Model Exchange (section 3.2), 3 of
    /// Co-Simulation (section 4.2), 1 of Scheduled Execution and 57 common ones.
    #[test]
    fn the_fmi3_list_has_every_function_of_the_header_once() {
        assert_eq!(FMI3_NAMES.len(), 75);
        let mut sorted = FMI3_NAMES.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), 75);
        assert!(FMI3_NAMES.iter().all(|n| n.starts_with("fmi3")));
        assert_eq!(
            FMI3_NAMES[..4],
            [
                "fmi3GetVersion",
                "fmi3InstantiateModelExchange",
                "fmi3InstantiateCoSimulation",
                "fmi3InstantiateScheduledExecution"
            ]
        );
        assert_eq!(FMI3_NAMES[74], "fmi3ActivateModelPartition");
        assert_eq!(
            FMI3_NAMES[71..74],
            [
                "fmi3EnterStepMode",
                "fmi3GetOutputDerivatives",
                "fmi3DoStep"
            ]
        );
        assert_eq!(FMI3_NAMES[61], "fmi3EnterContinuousTimeMode");
    }
}
