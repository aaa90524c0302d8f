//! The exported FMI 3.0 functions: every function of fmi3FunctionTypes.h (FMI 3.0.2), for
//! Model Exchange and Co-Simulation on the shared instance core.
//!
//! Each function is a thin translation of its C arguments into a call on
//! [`crate::instance::Instance`] through `boundary::with_instance` (pointer check, call log,
//! call-sequence mask, all-or-nothing, no panic across the boundary). What the FMU does not have
//! (Scheduled Execution, Event Mode in Co-Simulation, Configuration Mode, clocks, String, Binary
//! and the narrow numeric types) is answered with fmi3Error and a logged reason.

use super::types::*;
use super::{with_instance, with_instance_checked_first};
use crate::boundary::{self, arg, arg_mut, non_null, null_argument, slice, slice_mut, string, Shown};
use crate::instance::{refuse, states, Answer, Core, LogSink, Status};
use std::ffi::{c_char, c_int};

/// Which states each FMI 3.0 function may be called in, from the standard's state machine
/// (FMI 3.0.2 section 2.3 for the common states, 3.2.1 for Model Exchange, 4.2.1 for
/// Co-Simulation; the lists "Allowed Function Calls" of each state). Configuration, Event Mode
/// in Co-Simulation, Intermediate Update and Clock Activation Mode are never entered.
pub mod masks {
    use crate::instance::states::*;
    /// Super state FMU State Settable (2.3.1): every state of a live instance but Fatal.
    const SETTABLE: u32 =
        INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | STEP_COMPLETE | TERMINATED | ERROR;
    /// Super state Initialized (2.3.4): Event Mode, Continuous-Time Mode (ME), Step Mode (CS).
    const INITIALIZED: u32 = EVENT_MODE | CONTINUOUS_TIME_MODE | STEP_COMPLETE;
    const CS: u32 = CO_SIMULATION_ONLY;
    const ME: u32 = MODEL_EXCHANGE_ONLY;

    pub const SET_DEBUG_LOGGING: u32 = SETTABLE;
    pub const RESET: u32 = SETTABLE;
    pub const FMU_STATE: u32 = SETTABLE;
    pub const ENTER_INITIALIZATION_MODE: u32 = INSTANTIATED;
    pub const EXIT_INITIALIZATION_MODE: u32 = INITIALIZATION_MODE;
    pub const TERMINATE: u32 = INITIALIZED;
    /// fmi3Get{VariableType}: start values in Instantiated (table-math-instantiated), then
    /// Initialization Mode, Event Mode, Continuous-Time Mode, Step Mode and Terminated.
    pub const GET_VALUES: u32 = INSTANTIATED | INITIALIZATION_MODE | INITIALIZED | TERMINATED;
    /// fmi3SetFloat64: in Continuous-Time Mode continuous inputs and states only (3.2.1), which
    /// the instance checks per variable.
    pub const SET_FLOAT64: u32 = INSTANTIATED | INITIALIZATION_MODE | INITIALIZED;
    /// The other setters: not in Continuous-Time Mode (3.2.1: continuous-time variables only).
    pub const SET_OTHER: u32 = INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | STEP_COMPLETE;
    /// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative (2.3.3 - 2.3.7, 4.2.1).
    pub const PARTIAL_DERIVATIVES: u32 = INITIALIZATION_MODE | INITIALIZED | TERMINATED;
    /// fmi3EnterConfigurationMode is listed in Instantiated, Event Mode and Step Mode; the body
    /// refuses it (no structural parameters). fmi3ExitConfigurationMode: only in Configuration
    /// Mode, which is never entered.
    pub const ENTER_CONFIGURATION_MODE: u32 = INSTANTIATED | EVENT_MODE | STEP_COMPLETE;
    pub const EXIT_CONFIGURATION_MODE: u32 = 0;
    /// Functions whose subject this FMU does not have (clocks, dependencies at run time, model
    /// partitions): refused with that reason wherever the instance is alive.
    pub const ABSENT: u32 = SETTABLE;
    // Model Exchange (3.2.1) and Event Mode (2.3.6).
    pub const ENTER_EVENT_MODE: u32 = ME | CONTINUOUS_TIME_MODE;
    pub const UPDATE_DISCRETE_STATES: u32 = EVENT_MODE;
    pub const ENTER_CONTINUOUS_TIME_MODE: u32 = ME | EVENT_MODE;
    pub const COMPLETED_INTEGRATOR_STEP: u32 = ME | CONTINUOUS_TIME_MODE;
    pub const SET_TIME: u32 = ME | EVENT_MODE | CONTINUOUS_TIME_MODE;
    pub const SET_CONTINUOUS_STATES: u32 = ME | CONTINUOUS_TIME_MODE;
    /// fmi3GetContinuousStateDerivatives, fmi3GetContinuousStates, fmi3GetEventIndicators:
    /// Initialization Mode (2.3.3), Event Mode, Continuous-Time Mode, Terminated.
    pub const GET_CONTINUOUS: u32 = ME | INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED;
    pub const GET_NOMINALS: u32 = ME | INITIALIZATION_MODE | INITIALIZED | TERMINATED;
    /// fmi3GetNumberOfContinuousStates, fmi3GetNumberOfEventIndicators: Instantiated (2.3.2)
    /// and Event Mode (2.3.6).
    pub const GET_NUMBER_OF: u32 = ME | INSTANTIATED | EVENT_MODE;
    // Co-Simulation (4.2.1). fmi3EnterStepMode leaves Event Mode, which a Co-Simulation
    // instance of this FMU never enters (hasEventMode = false).
    pub const ENTER_STEP_MODE: u32 = CS | EVENT_MODE;
    pub const GET_OUTPUT_DERIVATIVES: u32 = CS | STEP_COMPLETE | TERMINATED;
    pub const DO_STEP: u32 = CS | STEP_COMPLETE;
}

fn flag(b: Fmi3Boolean) -> bool {
    b != FMI3_FALSE
}

/// Every variable of this FMU is a scalar: nValues must equal nValueReferences.
fn scalars(n_vr: usize, n_values: usize) -> Answer {
    if n_vr == n_values {
        Ok(())
    } else {
        refuse(format!("nValues = {n_values}, but nValueReferences = {n_vr}: every variable of this FMU is a scalar"))
    }
}

// ---- inquiry, creation and destruction ----------------------------------------------------

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// The importer's logMessage as the instance's sink.
fn log_sink(environment: Fmi3InstanceEnvironment, log_message: Option<Fmi3LogMessageCallback>) -> Option<LogSink> {
    let log_message = log_message?;
    Some(Box::new(move |status, category, message| {
        let category = boundary::c_string(category);
        let message = boundary::c_string(message);
        // SAFETY: the importer gave us this callback with its environment pointer; the strings
        // are valid NUL-terminated C strings that live until the call returns.
        unsafe { log_message(environment, status as c_int, category.as_ptr(), message.as_ptr()) }
    }))
}

/// The arguments both instantiate functions take and use: instanceName, instantiationToken,
/// loggingOn, instanceEnvironment, logMessage.
type Common = (Fmi3String, Fmi3String, Fmi3Boolean, Fmi3InstanceEnvironment, Option<Fmi3LogMessageCallback>);

/// What the instantiate functions share: name and token checks, then the instance. `refusal`
/// is the interface's own reason to refuse (checked after the common ones).
///
/// # Safety
/// Strings null or NUL-terminated.
unsafe fn instantiate(function: &str, common: Common, model_exchange: bool, refusal: Option<String>) -> Fmi3Instance {
    let (instance_name, instantiation_token, logging_on, environment, log_message) = common;
    boundary::instantiating(|| {
        // SAFETY: null or NUL-terminated strings from the importer.
        let (name, token) = unsafe { (string(instance_name), string(instantiation_token)) };
        let sink = log_sink(environment, log_message);
        let core = Core::new(name.clone().unwrap_or_else(|| "?".into()), &super::DIALECT, sink, flag(logging_on));
        // FMI 3.0.2 section 2.3.1: "must have at least one character that is not a white space".
        let refusal = if name.as_deref().is_none_or(|n| n.trim().is_empty()) {
            Some("instanceName must be a non-empty string that is not only white space".into())
        } else {
            refusal
        };
        boundary::instantiate(core, function, refusal, token, "instantiationToken", model_exchange)
    })
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    let common = (instance_name, instantiation_token, logging_on, instance_environment, log_message);
    // SAFETY: as the importer gave them.
    unsafe { instantiate("fmi3InstantiateModelExchange", common, true, None) }
}

/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _intermediate_update: Fmi3UnusedCallback,
) -> Fmi3Instance {
    // earlyReturnAllowed needs nothing: this FMU never returns early (mightReturnEarlyFromDoStep
    // = false). The two capabilities it does not have refuse the instance (FMI 3.0.2 4.4.1).
    let refusal = if flag(event_mode_used) {
        Some("eventModeUsed = true, but this FMU has no Event Mode in Co-Simulation (hasEventMode = false)".to_string())
    } else if n_required_intermediate_variables > 0 {
        Some(format!(
            "nRequiredIntermediateVariables = {n_required_intermediate_variables}, but this FMU provides no \
             intermediate update (providesIntermediateUpdate = false)"
        ))
    } else {
        None
    };
    let common = (instance_name, instantiation_token, logging_on, instance_environment, log_message);
    // SAFETY: as the importer gave them.
    unsafe { instantiate("fmi3InstantiateCoSimulation", common, false, refusal) }
}

/// Scheduled Execution is not offered (no `<ScheduledExecution>` in modelDescription.xml):
/// NULL, with the reason sent to logMessage (FMI 3.0.2 section 2.3.1).
///
/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    _logging_on: Fmi3Boolean,
    instance_environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _clock_update: Fmi3UnusedCallback,
    _lock_preemption: Fmi3UnusedCallback,
    _unlock_preemption: Fmi3UnusedCallback,
) -> Fmi3Instance {
    boundary::instantiating(|| {
        // SAFETY: null or NUL-terminated string from the importer.
        let name = unsafe { string(instance_name) }.unwrap_or_else(|| "?".into());
        if let Some(sink) = log_sink(instance_environment, log_message) {
            sink(
                Status::Error,
                "logStatusError",
                &format!(
                    "fmi3InstantiateScheduledExecution ({name}): this FMU offers Model Exchange and Co-Simulation, \
                     not Scheduled Execution"
                ),
            );
        }
        std::ptr::null_mut()
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3FreeInstance(instance: Fmi3Instance) {
    boundary::free(instance, "fmi3FreeInstance");
}

/// # Safety
/// `categories` points to `n_categories` strings when not null.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n_categories: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    let args = format_args!("loggingOn = {logging_on}, nCategories = {n_categories}");
    with_instance!(instance, "fmi3SetDebugLogging", masks::SET_DEBUG_LOGGING, args, |inst| {
        // SAFETY: n_categories entries by the standard's contract.
        let names = unsafe { boundary::categories(categories, n_categories) }?;
        inst.core.set_debug_logging(flag(logging_on), &names)
    })
}

// ---- life cycle ---------------------------------------------------------------------------

/// FMI 3.0 sets the experiment up when entering Initialization Mode (fmi2SetupExperiment is
/// gone): both are checked before either takes effect.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: Fmi3Instance,
    tolerance_defined: Fmi3Boolean,
    tolerance: Fmi3Float64,
    start_time: Fmi3Float64,
    stop_time_defined: Fmi3Boolean,
    stop_time: Fmi3Float64,
) -> Fmi3Status {
    let args = format_args!(
        "toleranceDefined = {tolerance_defined}, tolerance = {tolerance}, startTime = {start_time}, \
         stopTimeDefined = {stop_time_defined}, stopTime = {stop_time}"
    );
    with_instance!(instance, "fmi3EnterInitializationMode", masks::ENTER_INITIALIZATION_MODE, args, |inst| {
        inst.setup_experiment(
            flag(tolerance_defined).then_some(tolerance),
            start_time,
            flag(stop_time_defined).then_some(stop_time),
        )?;
        inst.enter_initialization_mode()
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(instance: Fmi3Instance) -> Fmi3Status {
    with_instance!(instance, "fmi3ExitInitializationMode", masks::EXIT_INITIALIZATION_MODE, format_args!(""), |inst| {
        inst.exit_initialization_mode()
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3EnterEventMode(instance: Fmi3Instance) -> Fmi3Status {
    with_instance!(instance, "fmi3EnterEventMode", masks::ENTER_EVENT_MODE, format_args!(""), |inst| {
        inst.now.state = states::EVENT_MODE;
        Ok(())
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3Terminate(instance: Fmi3Instance) -> Fmi3Status {
    with_instance!(instance, "fmi3Terminate", masks::TERMINATE, format_args!(""), |inst| inst.terminate())
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3Reset(instance: Fmi3Instance) -> Fmi3Status {
    with_instance!(instance, "fmi3Reset", masks::RESET, format_args!(""), |inst| inst.reset())
}

// ---- getting and setting values -----------------------------------------------------------

macro_rules! getter {
    ($fname:ident, $ty:ty, $method:ident) => {
        /// # Safety
        /// `value_references` points to `n_value_references` and `values` to `n_values`
        /// elements when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(
            instance: Fmi3Instance,
            value_references: *const Fmi3ValueReference,
            n_value_references: usize,
            values: *mut $ty,
            n_values: usize,
        ) -> Fmi3Status {
            // SAFETY (the log's view and the body's): the counts given, by the standard's contract.
            let args = format_args!(
                "valueReferences = {}, nValues = {n_values}",
                Shown(unsafe { slice(value_references, n_value_references) })
            );
            with_instance_checked_first!(instance, stringify!($fname), masks::GET_VALUES, args, |inst| {
                scalars(n_value_references, n_values)?;
                let vrs = unsafe { arg(value_references, n_value_references, "valueReferences") }?;
                let values = unsafe { arg_mut(values, n_values, "values") }?;
                inst.$method(vrs, values)
            })
        }
    };
}

macro_rules! setter {
    ($fname:ident, $ty:ty, $mask:expr, $method:ident) => {
        /// # Safety
        /// `value_references` points to `n_value_references` and `values` to `n_values`
        /// elements when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(
            instance: Fmi3Instance,
            value_references: *const Fmi3ValueReference,
            n_value_references: usize,
            values: *const $ty,
            n_values: usize,
        ) -> Fmi3Status {
            // SAFETY (the log's view and the body's): the counts given, by the standard's contract.
            let args = format_args!(
                "valueReferences = {}, values = {}",
                Shown(unsafe { slice(value_references, n_value_references) }),
                Shown(unsafe { slice(values, n_values) })
            );
            with_instance!(instance, stringify!($fname), $mask, args, |inst| {
                scalars(n_value_references, n_values)?;
                let vrs = unsafe { arg(value_references, n_value_references, "valueReferences") }?;
                let values = unsafe { arg(values, n_values, "values") }?;
                inst.$method(vrs, values)
            })
        }
    };
}

getter!(fmi3GetFloat64, f64, get_real);
getter!(fmi3GetInt32, i32, get_integer);
getter!(fmi3GetUInt64, u64, get_integer);
getter!(fmi3GetBoolean, Fmi3Boolean, get_boolean);
setter!(fmi3SetFloat64, f64, masks::SET_FLOAT64, set_real);
setter!(fmi3SetInt32, i32, masks::SET_OTHER, set_integer);
setter!(fmi3SetUInt64, u64, masks::SET_OTHER, set_integer);
setter!(fmi3SetBoolean, Fmi3Boolean, masks::SET_OTHER, set_boolean);

/// The types this FMU has no variables of: an empty list is fine, any value reference is
/// unknown (FMI 3.0.2 section 2.2.6.2: the type of the function must be the variable's).
macro_rules! absent_type {
    ($get:ident, $set:ident, $ty:ty, $name:literal) => {
        /// # Safety
        /// The arrays point to as many elements as their counts say, when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $get(
            instance: Fmi3Instance,
            value_references: *const Fmi3ValueReference,
            n_value_references: usize,
            values: *mut $ty,
            n_values: usize,
        ) -> Fmi3Status {
            let args = format_args!("nValueReferences = {n_value_references}");
            with_instance!(instance, stringify!($get), masks::GET_VALUES, args, |_| {
                // SAFETY: the counts given, by the standard's contract.
                let vrs = unsafe { slice(value_references, n_value_references) };
                boundary::none_of_these($name, vrs, unsafe { slice_mut(values, n_values) }.is_some())
            })
        }

        /// # Safety
        /// The arrays point to as many elements as their counts say, when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $set(
            instance: Fmi3Instance,
            value_references: *const Fmi3ValueReference,
            n_value_references: usize,
            values: *const $ty,
            n_values: usize,
        ) -> Fmi3Status {
            let args = format_args!("nValueReferences = {n_value_references}");
            with_instance!(instance, stringify!($set), masks::SET_OTHER, args, |_| {
                // SAFETY: the counts given, by the standard's contract.
                let vrs = unsafe { slice(value_references, n_value_references) };
                boundary::none_of_these($name, vrs, unsafe { slice(values, n_values) }.is_some())
            })
        }
    };
}

absent_type!(fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
absent_type!(fmi3GetInt8, fmi3SetInt8, i8, "Int8");
absent_type!(fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
absent_type!(fmi3GetInt16, fmi3SetInt16, i16, "Int16");
absent_type!(fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
absent_type!(fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
absent_type!(fmi3GetInt64, fmi3SetInt64, i64, "Int64");
absent_type!(fmi3GetString, fmi3SetString, Fmi3String, "String");

/// fmi3GetBinary and fmi3SetBinary, which take the values' sizes too: no Binary variables.
macro_rules! no_binaries {
    ($fname:ident, $sizes:ty, $ptr:ty, $mask:ident, $slice:ident) => {
        /// # Safety
        /// The arrays point to as many elements as their counts say, when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(
            instance: Fmi3Instance,
            value_references: *const Fmi3ValueReference,
            n_value_references: usize,
            value_sizes: $sizes,
            values: $ptr,
            n_values: usize,
        ) -> Fmi3Status {
            let args = format_args!("nValueReferences = {n_value_references}");
            with_instance!(instance, stringify!($fname), masks::$mask, args, |_| {
                // SAFETY: the counts given, by the standard's contract.
                let vrs = unsafe { slice(value_references, n_value_references) };
                let given =
                    unsafe { $slice(values, n_values) }.is_some() && unsafe { $slice(value_sizes, n_values) }.is_some();
                boundary::none_of_these("Binary", vrs, given)
            })
        }
    };
}

no_binaries!(fmi3GetBinary, *mut usize, *mut Fmi3Binary, GET_VALUES, slice_mut);
no_binaries!(fmi3SetBinary, *const usize, *const Fmi3Binary, SET_OTHER, slice);

// ---- clocks, dependencies, configuration: not in this FMU ---------------------------------

/// Clock functions: the FMU has no clocks (no `<Clock>` variables). An empty list is fine, any
/// value reference is unknown.
macro_rules! no_clocks {
    ($fname:ident, $($arg:ident: $ty:ty),*) => {
        /// # Safety
        /// `value_references` points to `n_value_references` elements when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(
            instance: Fmi3Instance,
            value_references: *const Fmi3ValueReference,
            n_value_references: usize,
            $($arg: $ty),*
        ) -> Fmi3Status {
            $(let _ = $arg;)*
            let args = format_args!("nValueReferences = {n_value_references}");
            with_instance!(instance, stringify!($fname), masks::ABSENT, args, |_| {
                // SAFETY: the count given, by the standard's contract.
                boundary::none_of_these("Clock", unsafe { slice(value_references, n_value_references) }, true)
            })
        }
    };
}

no_clocks!(fmi3GetClock, values: *mut Fmi3Clock);
no_clocks!(fmi3SetClock, values: *const Fmi3Clock);
no_clocks!(fmi3GetIntervalDecimal, intervals: *mut f64, qualifiers: *mut c_int);
no_clocks!(fmi3GetIntervalFraction, counters: *mut u64, resolutions: *mut u64, qualifiers: *mut c_int);
no_clocks!(fmi3GetShiftDecimal, shifts: *mut f64);
no_clocks!(fmi3GetShiftFraction, counters: *mut u64, resolutions: *mut u64);
no_clocks!(fmi3SetIntervalDecimal, intervals: *const f64);
no_clocks!(fmi3SetIntervalFraction, counters: *const u64, resolutions: *const u64);
no_clocks!(fmi3SetShiftDecimal, shifts: *const f64);
no_clocks!(fmi3SetShiftFraction, counters: *const u64, resolutions: *const u64);

/// A function this FMU does not provide: fmi3Error with the reason, in every live state.
pub(crate) fn not_provided(instance: Fmi3Instance, function: &str, reason: &str) -> Fmi3Status {
    with_instance!(instance, function, masks::ABSENT, format_args!(""), |_| refuse(reason))
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3EvaluateDiscreteStates(instance: Fmi3Instance) -> Fmi3Status {
    not_provided(
        instance,
        "fmi3EvaluateDiscreteStates",
        "the model has no discrete states (providesEvaluateDiscreteStates = false)",
    )
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3ActivateModelPartition(
    instance: Fmi3Instance,
    _clock_reference: Fmi3ValueReference,
    _activation_time: Fmi3Float64,
) -> Fmi3Status {
    not_provided(
        instance,
        "fmi3ActivateModelPartition",
        "a function of Scheduled Execution, which this FMU does not offer",
    )
}

const DEPENDENCIES_AT_RUN_TIME: &str = "variable dependencies are not provided at run time: they are listed in \
                                        modelDescription.xml, <ModelStructure> (they do not change)";

/// # Safety
/// Not dereferenced.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: Fmi3Instance,
    _value_reference: Fmi3ValueReference,
    _n_dependencies: *mut usize,
) -> Fmi3Status {
    not_provided(instance, "fmi3GetNumberOfVariableDependencies", DEPENDENCIES_AT_RUN_TIME)
}

/// # Safety
/// Not dereferenced.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: Fmi3Instance,
    _dependent: Fmi3ValueReference,
    _element_indices_of_dependent: *mut usize,
    _independents: *mut Fmi3ValueReference,
    _element_indices_of_independents: *mut usize,
    _dependency_kinds: *mut c_int,
    _n_dependencies: usize,
) -> Fmi3Status {
    not_provided(instance, "fmi3GetVariableDependencies", DEPENDENCIES_AT_RUN_TIME)
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3EnterConfigurationMode(instance: Fmi3Instance) -> Fmi3Status {
    with_instance!(instance, "fmi3EnterConfigurationMode", masks::ENTER_CONFIGURATION_MODE, format_args!(""), |_| {
        refuse("this FMU has no structural parameters, so there is nothing to configure")
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3ExitConfigurationMode(instance: Fmi3Instance) -> Fmi3Status {
    with_instance!(instance, "fmi3ExitConfigurationMode", masks::EXIT_CONFIGURATION_MODE, format_args!(""), |_| {
        refuse("Configuration Mode is never entered")
    })
}

// ---- FMU state: the handles, rules and byte layout of FMI 2.0 (`boundary`) ----------------

boundary::fmu_state_functions!(Fmi3Instance, Fmi3FmuState, Fmi3Byte, Fmi3Status, "FMUState", super::admit;
    fmi3GetFMUState, fmi3SetFMUState, fmi3FreeFMUState, fmi3SerializedFMUStateSize, fmi3SerializeFMUState,
    fmi3DeserializeFMUState);

// ---- partial derivatives ------------------------------------------------------------------

/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative: the seed is as long as the knowns
/// (directional) or the unknowns (adjoint), the sensitivity as the other (FMI 3.0.2 section
/// 2.2.11; all variables are scalars).
macro_rules! partial_derivative {
    ($fname:ident, $method:ident, $adjoint:literal) => {
        /// # Safety
        /// Each array points to as many elements as its count says.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(
            instance: Fmi3Instance,
            unknowns: *const Fmi3ValueReference,
            n_unknowns: usize,
            knowns: *const Fmi3ValueReference,
            n_knowns: usize,
            seed: *const f64,
            n_seed: usize,
            sensitivity: *mut f64,
            n_sensitivity: usize,
        ) -> Fmi3Status {
            // SAFETY (the log's view and the body's): the counts given, by the standard's contract.
            let args = format_args!(
                "unknowns = {}, knowns = {}, seed = {}",
                Shown(unsafe { slice(unknowns, n_unknowns) }),
                Shown(unsafe { slice(knowns, n_knowns) }),
                Shown(unsafe { slice(seed, n_seed) })
            );
            with_instance!(instance, stringify!($fname), masks::PARTIAL_DERIVATIVES, args, |inst| {
                let (seed_len, sensitivity_len) =
                    if $adjoint { (n_unknowns, n_knowns) } else { (n_knowns, n_unknowns) };
                if n_seed != seed_len || n_sensitivity != sensitivity_len {
                    return refuse(format!(
                        "nSeed = {n_seed} and nSensitivity = {n_sensitivity}, but with {n_unknowns} unknowns and \
                         {n_knowns} knowns (all scalars) they must be {seed_len} and {sensitivity_len}"
                    ));
                }
                let u = unsafe { arg(unknowns, n_unknowns, "unknowns") }?;
                let k = unsafe { arg(knowns, n_knowns, "knowns") }?;
                let s = unsafe { arg(seed, n_seed, "seed") }?;
                let out = unsafe { arg_mut(sensitivity, n_sensitivity, "sensitivity") }?;
                inst.$method(u, k, s, out)
            })
        }
    };
}

partial_derivative!(fmi3GetDirectionalDerivative, directional_derivative, false);
partial_derivative!(fmi3GetAdjointDerivative, adjoint_derivative, true);

// ---- Model Exchange -----------------------------------------------------------------------

/// Write `false` to each out-flag (the model has no events, no discrete states).
///
/// # Safety
/// Every pointer is null or points to a writable fmi3Boolean.
unsafe fn clear_flags(flags: &[(*mut Fmi3Boolean, &str)]) -> Answer {
    if let Some((_, name)) = flags.iter().find(|(p, _)| p.is_null()) {
        return null_argument(name);
    }
    for (p, _) in flags {
        // SAFETY: non-null pointer to the importer's variable.
        unsafe { **p = FMI3_FALSE };
    }
    Ok(())
}

/// The model has no discrete states and no events: every event iteration ends at once.
///
/// # Safety
/// Each pointer points to a writable variable.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_of_continuous_states_changed: *mut Fmi3Boolean,
    values_of_continuous_states_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut Fmi3Float64,
) -> Fmi3Status {
    with_instance!(instance, "fmi3UpdateDiscreteStates", masks::UPDATE_DISCRETE_STATES, format_args!(""), |_| {
        non_null(next_event_time, "nextEventTime")?;
        // SAFETY: checked for null; the importer's variables.
        unsafe {
            clear_flags(&[
                (discrete_states_need_update, "discreteStatesNeedUpdate"),
                (terminate_simulation, "terminateSimulation"),
                (nominals_of_continuous_states_changed, "nominalsOfContinuousStatesChanged"),
                (values_of_continuous_states_changed, "valuesOfContinuousStatesChanged"),
                (next_event_time_defined, "nextEventTimeDefined"),
            ])?;
            *next_event_time = 0.0;
        }
        Ok(())
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3EnterContinuousTimeMode(instance: Fmi3Instance) -> Fmi3Status {
    let mask = masks::ENTER_CONTINUOUS_TIME_MODE;
    with_instance!(instance, "fmi3EnterContinuousTimeMode", mask, format_args!(""), |inst| {
        inst.now.state = states::CONTINUOUS_TIME_MODE;
        Ok(())
    })
}

/// # Safety
/// `enter_event_mode` and `terminate_simulation` point to writable booleans.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: Fmi3Instance,
    no_set_fmu_state_prior: Fmi3Boolean,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    let args = format_args!("noSetFMUStatePriorToCurrentPoint = {no_set_fmu_state_prior}");
    with_instance!(instance, "fmi3CompletedIntegratorStep", masks::COMPLETED_INTEGRATOR_STEP, args, |_| {
        // SAFETY: checked for null inside; the importer's variables.
        unsafe { clear_flags(&[(enter_event_mode, "enterEventMode"), (terminate_simulation, "terminateSimulation")]) }
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3SetTime(instance: Fmi3Instance, time: Fmi3Float64) -> Fmi3Status {
    with_instance_checked_first!(instance, "fmi3SetTime", masks::SET_TIME, format_args!("time = {time}"), |inst| {
        inst.set_time(time)
    })
}

/// fmi3SetContinuousStates (`in`) and the getters of a state-sized vector (`out`).
macro_rules! state_vector {
    (in $fname:ident, $mask:ident, $arg:literal, $method:ident) => {
        state_vector!(@ $fname, $mask, *const f64, slice, $arg, $method);
    };
    (out $fname:ident, $mask:ident, $arg:literal, $method:ident) => {
        state_vector!(@ $fname, $mask, *mut f64, slice_mut, $arg, $method);
    };
    (@ $fname:ident, $mask:ident, $ptr:ty, $slice:ident, $arg:literal, $method:ident) => {
        /// # Safety
        /// The array points to `n` elements.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(instance: Fmi3Instance, x: $ptr, n: usize) -> Fmi3Status {
            with_instance_checked_first!(instance, stringify!($fname), masks::$mask, format_args!("n = {n}"), |inst| {
                // SAFETY: n elements, by the standard's contract.
                // An Option and let-else rather than `arg`'s Result: on Model Exchange's per-evaluation
                // path the Result is returned through memory (scripts/me_instructions.sh shows it).
                let Some(v) = (unsafe { $slice(x, n) }) else { return null_argument($arg) };
                inst.$method(v)
            })
        }
    };
}

state_vector!(in fmi3SetContinuousStates, SET_CONTINUOUS_STATES, "continuousStates", set_continuous_states);
state_vector!(out fmi3GetContinuousStates, GET_CONTINUOUS, "continuousStates", get_continuous_states);
state_vector!(out fmi3GetContinuousStateDerivatives, GET_CONTINUOUS, "derivatives", get_derivatives);
state_vector!(out fmi3GetNominalsOfContinuousStates, GET_NOMINALS, "nominals", get_nominals);

/// The model has no event indicators.
///
/// # Safety
/// `indicators` points to `n` elements.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(instance: Fmi3Instance, indicators: *mut f64, n: usize) -> Fmi3Status {
    let _ = indicators;
    with_instance!(instance, "fmi3GetEventIndicators", masks::GET_CONTINUOUS, format_args!("n = {n}"), |_| {
        if n == 0 {
            Ok(())
        } else {
            refuse(format!("nEventIndicators = {n}, but this FMU has no event indicators"))
        }
    })
}

/// fmi3GetNumberOf*: the count (`|inst| value`) written to `n`.
macro_rules! number_of {
    ($fname:ident, |$inst:pat_param| $value:expr) => {
        /// # Safety
        /// `n` points to a writable size.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(instance: Fmi3Instance, n: *mut usize) -> Fmi3Status {
            with_instance!(instance, stringify!($fname), masks::GET_NUMBER_OF, format_args!(""), |$inst| {
                non_null(n, "n")?;
                // SAFETY: non-null pointer to the importer's variable.
                unsafe { *n = $value };
                Ok(())
            })
        }
    };
}

number_of!(fmi3GetNumberOfEventIndicators, |_| 0);
number_of!(fmi3GetNumberOfContinuousStates, |inst| inst.n_states());

// ---- Co-Simulation ------------------------------------------------------------------------

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi3EnterStepMode(instance: Fmi3Instance) -> Fmi3Status {
    // Only from Event Mode, which a Co-Simulation instance of this FMU never enters: the mask
    // refuses the call in every state.
    with_instance!(instance, "fmi3EnterStepMode", masks::ENTER_STEP_MODE, format_args!(""), |_| {
        refuse("no Event Mode in Co-Simulation (hasEventMode = false)")
    })
}

/// # Safety
/// `value_references`, `orders` point to `n_value_references`, `values` to `n_values`
/// elements when not null.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: Fmi3Instance,
    value_references: *const Fmi3ValueReference,
    n_value_references: usize,
    orders: *const i32,
    values: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY (the log's view and the body's): the counts given, by the standard's contract.
    let args = format_args!(
        "valueReferences = {}, orders = {}",
        Shown(unsafe { slice(value_references, n_value_references) }),
        Shown(unsafe { slice(orders, n_value_references) })
    );
    with_instance!(instance, "fmi3GetOutputDerivatives", masks::GET_OUTPUT_DERIVATIVES, args, |inst| {
        scalars(n_value_references, n_values)?;
        let vrs = unsafe { arg(value_references, n_value_references, "valueReferences") }?;
        let orders = unsafe { arg(orders, n_value_references, "orders") }?;
        let values = unsafe { arg_mut(values, n_values, "values") }?;
        inst.get_output_derivatives(vrs, orders, values)
    })
}

/// One communication step. The out-arguments are written on every answer but a refusal for a
/// null pointer; a failed step answers fmi3Discard with the FMU back where it was.
///
/// # Safety
/// The four out-pointers point to writable variables.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: Fmi3Instance,
    current_communication_point: Fmi3Float64,
    communication_step_size: Fmi3Float64,
    no_set_fmu_state_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut Fmi3Float64,
) -> Fmi3Status {
    let args = format_args!(
        "currentCommunicationPoint = {current_communication_point}, communicationStepSize = \
         {communication_step_size}, noSetFMUStatePriorToCurrentPoint = {no_set_fmu_state_prior}"
    );
    with_instance!(instance, "fmi3DoStep", masks::DO_STEP, args, |inst| {
        non_null(last_successful_time, "lastSuccessfulTime")?;
        // SAFETY: checked for null; the importer's variables.
        unsafe {
            clear_flags(&[
                (event_handling_needed, "eventHandlingNeeded"),
                (terminate_simulation, "terminateSimulation"),
                (early_return, "earlyReturn"),
            ])?;
        }
        let result = inst.do_step(current_communication_point, communication_step_size);
        // SAFETY: checked for null above.
        unsafe { *last_successful_time = inst.last_successful_time() };
        result
    })
}
