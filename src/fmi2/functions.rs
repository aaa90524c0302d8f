//! The exported FMI 2.0 functions (common and Co-Simulation sets).
//!
//! Each function checks its pointers, looks its instance up, checks the call sequence and runs
//! its body inside `catch_unwind`, so that no panic crosses the C boundary: a panic answers
//! fmi2Fatal and leaves the instance in the Fatal state.

use super::types::*;
use super::{with_instance, with_instance_checked_first};
use crate::boundary::{self, arg, arg_mut, non_null, null_argument, slice, slice_mut, string, Shown};
use crate::instance::{refuse, states, Answer, Core, LogSink, Refusal, Status};
use std::ffi::{c_char, c_int};

/// Which states each FMI 2.0 function may be called in. Taken from the state machine of the standard
/// (FMI 2.0.4, section 4.2.4, figure 10 and the table after it), as the Reference FMUs encode it.
pub mod masks {
    use crate::instance::states::*;
    const ME: u32 = EVENT_MODE | CONTINUOUS_TIME_MODE;
    pub const SET_DEBUG_LOGGING: u32 = INSTANTIATED
        | INITIALIZATION_MODE
        | ME
        | STEP_COMPLETE
        | STEP_IN_PROGRESS
        | STEP_FAILED
        | STEP_CANCELED
        | TERMINATED
        | ERROR;
    pub const FREE_INSTANCE: u32 =
        INSTANTIATED | INITIALIZATION_MODE | ME | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
    pub const SETUP_EXPERIMENT: u32 = INSTANTIATED;
    pub const ENTER_INITIALIZATION_MODE: u32 = INSTANTIATED;
    pub const EXIT_INITIALIZATION_MODE: u32 = INITIALIZATION_MODE;
    pub const TERMINATE: u32 = ME | STEP_COMPLETE | STEP_FAILED;
    pub const RESET: u32 = FREE_INSTANCE;
    pub const GET_VALUES: u32 =
        INITIALIZATION_MODE | ME | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
    pub const SET_REAL: u32 = INSTANTIATED | INITIALIZATION_MODE | ME | STEP_COMPLETE;
    pub const SET_OTHER: u32 = INSTANTIATED | INITIALIZATION_MODE | EVENT_MODE | STEP_COMPLETE;
    pub const FMU_STATE: u32 = FREE_INSTANCE;
    pub const DIRECTIONAL_DERIVATIVE: u32 = GET_VALUES;
    // Co-Simulation.
    const CS: u32 = CO_SIMULATION_ONLY;
    pub const SET_REAL_INPUT_DERIVATIVES: u32 = CS | INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE;
    pub const GET_REAL_OUTPUT_DERIVATIVES: u32 = CS | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
    pub const DO_STEP: u32 = CS | STEP_COMPLETE;
    pub const CANCEL_STEP: u32 = CS | STEP_IN_PROGRESS;
    pub const GET_STATUS: u32 = CS | STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED;
    // Model Exchange.
    const MEO: u32 = MODEL_EXCHANGE_ONLY;
    pub const ENTER_EVENT_MODE: u32 = MEO | ME;
    pub const NEW_DISCRETE_STATES: u32 = MEO | EVENT_MODE;
    pub const ENTER_CONTINUOUS_TIME_MODE: u32 = MEO | EVENT_MODE;
    pub const COMPLETED_INTEGRATOR_STEP: u32 = MEO | CONTINUOUS_TIME_MODE;
    pub const SET_TIME: u32 = MEO | ME;
    pub const SET_CONTINUOUS_STATES: u32 = MEO | CONTINUOUS_TIME_MODE;
    pub const GET_EVENT_INDICATORS: u32 = MEO | INITIALIZATION_MODE | ME | TERMINATED | ERROR;
    pub const GET_CONTINUOUS_STATES: u32 = GET_EVENT_INDICATORS;
    pub const GET_DERIVATIVES: u32 = MEO | ME | TERMINATED | ERROR;
    pub const GET_NOMINALS: u32 = MEO | INSTANTIATED | ME | TERMINATED | ERROR;
}

// ---- inquiry ------------------------------------------------------------------------------

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

// ---- creation and destruction -------------------------------------------------------------

/// # Safety
/// Pointers as the FMI 2.0 standard defines them.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    _fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    boundary::instantiating(|| {
        // SAFETY: non-null, points to the importer's callback struct.
        let callbacks = unsafe { *functions };
        // SAFETY: null or NUL-terminated strings from the importer.
        let (name, guid) = unsafe { (string(instance_name), string(fmu_guid)) };
        let name_shown = name.clone().unwrap_or_else(|| "?".into());
        let sink = log_sink(&callbacks, &name_shown);
        let core = Core::new(name_shown, &super::DIALECT, sink, logging_on != FMI2_FALSE);
        let refusal = if name.as_deref().is_none_or(str::is_empty) {
            Some("instanceName must be a non-empty string".into())
        } else if fmu_type != FMI2_COSIMULATION && fmu_type != FMI2_MODEL_EXCHANGE {
            Some(format!("fmuType = {fmu_type} is not an fmi2Type"))
        } else {
            None
        };
        boundary::instantiate(core, "fmi2Instantiate", refusal, guid, "fmuGUID", fmu_type == FMI2_MODEL_EXCHANGE)
    })
}

/// The importer's logger as the instance's sink. '%' is doubled because the logger is a
/// printf-style function; no variadic arguments follow.
fn log_sink(callbacks: &Fmi2CallbackFunctions, instance_name: &str) -> Option<LogSink> {
    let logger = callbacks.logger?;
    let environment = callbacks.component_environment;
    let name = boundary::c_string(instance_name);
    Some(Box::new(move |status, category, message| {
        let category = boundary::c_string(category);
        let message = boundary::c_string(&message.replace('%', "%%"));
        // SAFETY: the importer gave us this logger with its environment pointer; the strings
        // are valid NUL-terminated C strings that live until the call returns.
        unsafe { logger(environment, name.as_ptr(), status as c_int, category.as_ptr(), message.as_ptr()) }
    }))
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    boundary::free(c, "fmi2FreeInstance");
}

// ---- set-up and life cycle ----------------------------------------------------------------

/// # Safety
/// `categories` points to `n_categories` strings when not null.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n_categories: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    let args = format_args!("loggingOn = {logging_on}, nCategories = {n_categories}");
    with_instance!(c, "fmi2SetDebugLogging", masks::SET_DEBUG_LOGGING, args, |inst| {
        // SAFETY: n_categories entries by the standard's contract.
        let names = unsafe { boundary::categories(categories, n_categories) }?;
        inst.core.set_debug_logging(logging_on != FMI2_FALSE, &names)
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    let args = format_args!(
        "toleranceDefined = {tolerance_defined}, tolerance = {tolerance}, startTime = {start_time}, \
         stopTimeDefined = {stop_time_defined}, stopTime = {stop_time}"
    );
    with_instance!(c, "fmi2SetupExperiment", masks::SETUP_EXPERIMENT, args, |inst| {
        inst.setup_experiment(
            (tolerance_defined != FMI2_FALSE).then_some(tolerance),
            start_time,
            (stop_time_defined != FMI2_FALSE).then_some(stop_time),
        )
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance!(c, "fmi2EnterInitializationMode", masks::ENTER_INITIALIZATION_MODE, format_args!(""), |inst| {
        inst.enter_initialization_mode()
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance!(c, "fmi2ExitInitializationMode", masks::EXIT_INITIALIZATION_MODE, format_args!(""), |inst| {
        inst.exit_initialization_mode()
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    with_instance!(c, "fmi2Terminate", masks::TERMINATE, format_args!(""), |inst| inst.terminate())
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    with_instance!(c, "fmi2Reset", masks::RESET, format_args!(""), |inst| inst.reset())
}

// ---- getting and setting values -----------------------------------------------------------

macro_rules! getter {
    ($fname:ident, $ty:ty, $method:ident) => {
        /// # Safety
        /// `vr` and `value` point to `nvr` elements when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $ty,
        ) -> Fmi2Status {
            // SAFETY (the log's view and the body's): nvr elements each, by the standard's contract.
            let args = format_args!("vr = {}, nvr = {nvr}", Shown(unsafe { slice(vr, nvr) }));
            with_instance_checked_first!(c, stringify!($fname), masks::GET_VALUES, args, |inst| {
                let vrs = unsafe { arg(vr, nvr, "vr") }?;
                let values = unsafe { arg_mut(value, nvr, "value") }?;
                inst.$method(vrs, values)
            })
        }
    };
}

macro_rules! setter {
    ($fname:ident, $ty:ty, $mask:expr, $method:ident) => {
        /// # Safety
        /// `vr` and `value` point to `nvr` elements when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *const $ty,
        ) -> Fmi2Status {
            // SAFETY (the log's view and the body's): nvr elements each, by the standard's contract.
            let args = format_args!(
                "vr = {}, value = {}",
                Shown(unsafe { slice(vr, nvr) }),
                Shown(unsafe { slice(value, nvr) })
            );
            with_instance!(c, stringify!($fname), $mask, args, |inst| {
                let vrs = unsafe { arg(vr, nvr, "vr") }?;
                let values = unsafe { arg(value, nvr, "value") }?;
                inst.$method(vrs, values)
            })
        }
    };
}

getter!(fmi2GetReal, Fmi2Real, get_real);
getter!(fmi2GetInteger, Fmi2Integer, get_integer);
getter!(fmi2GetBoolean, Fmi2Boolean, get_boolean);
setter!(fmi2SetReal, Fmi2Real, masks::SET_REAL, set_real);
setter!(fmi2SetInteger, Fmi2Integer, masks::SET_OTHER, set_integer);
setter!(fmi2SetBoolean, Fmi2Boolean, masks::SET_OTHER, set_boolean);

/// fmi2GetString and fmi2SetString: the FMU has no String variables, so the arrays must be there
/// and any value reference is unknown.
macro_rules! no_strings {
    ($fname:ident, $ptr:ty, $mask:ident, $slice:ident) => {
        /// # Safety
        /// `vr` and `value` point to `nvr` elements when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: $ptr,
        ) -> Fmi2Status {
            // SAFETY (the log's view and the body's): nvr elements each, by the standard's contract.
            let args = format_args!("vr = {}, nvr = {nvr}", Shown(unsafe { slice(vr, nvr) }));
            with_instance!(c, stringify!($fname), masks::$mask, args, |_| {
                boundary::none_of_these("String", unsafe { slice(vr, nvr) }, unsafe { $slice(value, nvr) }.is_some())
            })
        }
    };
}

no_strings!(fmi2GetString, *mut Fmi2String, GET_VALUES, slice_mut);
no_strings!(fmi2SetString, *const Fmi2String, SET_OTHER, slice);

// ---- FMU state ----------------------------------------------------------------------------
// The handles and their rules are shared with FMI 3.0 (`boundary`).

boundary::fmu_state_functions!(Fmi2Component, Fmi2FmuState, Fmi2Byte, Fmi2Status, "FMUstate", |_| Ok(());
    fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate,
    fmi2DeSerializeFMUstate);

/// # Safety
/// Each array points to as many elements as its count says.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    unknown: *const Fmi2ValueReference,
    n_unknown: usize,
    known: *const Fmi2ValueReference,
    n_known: usize,
    dv_known: *const Fmi2Real,
    dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    let args = format_args!(
        "vUnknown_ref = {}, vKnown_ref = {}, dvKnown = {}",
        Shown(unsafe { slice(unknown, n_unknown) }),
        Shown(unsafe { slice(known, n_known) }),
        Shown(unsafe { slice(dv_known, n_known) })
    );
    with_instance!(c, "fmi2GetDirectionalDerivative", masks::DIRECTIONAL_DERIVATIVE, args, |inst| {
        // SAFETY: the counts given, by the standard's contract.
        let unknowns = unsafe { arg(unknown, n_unknown, "vUnknown_ref") }?;
        let knowns = unsafe { arg(known, n_known, "vKnown_ref") }?;
        let seed = unsafe { arg(dv_known, n_known, "dvKnown") }?;
        let out = unsafe { arg_mut(dv_unknown, n_unknown, "dvUnknown") }?;
        inst.directional_derivative(unknowns, knowns, seed, out)
    })
}

// ---- Model Exchange -----------------------------------------------------------------------

/// fmi2EventInfo.
#[repr(C)]
pub struct Fmi2EventInfo {
    pub new_discrete_states_needed: Fmi2Boolean,
    pub terminate_simulation: Fmi2Boolean,
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    pub values_of_continuous_states_changed: Fmi2Boolean,
    pub next_event_time_defined: Fmi2Boolean,
    pub next_event_time: Fmi2Real,
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
    with_instance!(c, "fmi2EnterEventMode", masks::ENTER_EVENT_MODE, format_args!(""), |inst| {
        inst.now.state = states::EVENT_MODE;
        Ok(())
    })
}

/// The model has no discrete states and no events: every event iteration ends at once.
///
/// # Safety
/// `info` points to a writable fmi2EventInfo.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Fmi2Component, info: *mut Fmi2EventInfo) -> Fmi2Status {
    with_instance!(c, "fmi2NewDiscreteStates", masks::NEW_DISCRETE_STATES, format_args!(""), |_| {
        non_null(info, "fmi2eventInfo")?;
        // SAFETY: non-null pointer to the importer's struct.
        unsafe {
            *info = Fmi2EventInfo {
                new_discrete_states_needed: FMI2_FALSE,
                terminate_simulation: FMI2_FALSE,
                nominals_of_continuous_states_changed: FMI2_FALSE,
                values_of_continuous_states_changed: FMI2_FALSE,
                next_event_time_defined: FMI2_FALSE,
                next_event_time: 0.0,
            }
        };
        Ok(())
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
    with_instance!(c, "fmi2EnterContinuousTimeMode", masks::ENTER_CONTINUOUS_TIME_MODE, format_args!(""), |inst| {
        inst.now.state = states::CONTINUOUS_TIME_MODE;
        Ok(())
    })
}

/// # Safety
/// `enter_event_mode` and `terminate_simulation` point to writable booleans.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Fmi2Component,
    _no_set_fmu_state_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    let args = format_args!("noSetFMUStatePriorToCurrentPoint = {_no_set_fmu_state_prior}");
    with_instance!(c, "fmi2CompletedIntegratorStep", masks::COMPLETED_INTEGRATOR_STEP, args, |_| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return null_argument("enterEventMode / terminateSimulation");
        }
        // SAFETY: non-null pointers to the importer's variables.
        unsafe {
            *enter_event_mode = FMI2_FALSE;
            *terminate_simulation = FMI2_FALSE;
        }
        Ok(())
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2SetTime(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
    with_instance_checked_first!(c, "fmi2SetTime", masks::SET_TIME, format_args!("time = {time}"), |inst| {
        inst.set_time(time)
    })
}

/// The states handed in by fmi2SetContinuousStates, for the call log (an output array holds
/// nothing worth showing before the call).
fn handed_in(input: bool, x: *const Fmi2Real, nx: usize) -> Shown<'static, Fmi2Real> {
    // SAFETY: nx elements by the standard's contract; read only when the call log is formatted.
    Shown(if input { unsafe { slice(x, nx) } } else { Some(&[]) })
}

/// fmi2SetContinuousStates (`in`) and the getters of a state-sized vector (`out`).
macro_rules! state_vector {
    (in $fname:ident, $mask:ident, $arg:literal, $method:ident) => {
        state_vector!(@ $fname, $mask, *const Fmi2Real, slice, $arg, $method, true);
    };
    (out $fname:ident, $mask:ident, $arg:literal, $method:ident) => {
        state_vector!(@ $fname, $mask, *mut Fmi2Real, slice_mut, $arg, $method, false);
    };
    (@ $fname:ident, $mask:ident, $ptr:ty, $slice:ident, $arg:literal, $method:ident, $input:literal) => {
        /// # Safety
        /// The array points to `nx` elements.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(c: Fmi2Component, x: $ptr, nx: usize) -> Fmi2Status {
            let args = format_args!("nx = {nx}, {} = {}", $arg, handed_in($input, x as *const Fmi2Real, nx));
            with_instance_checked_first!(c, stringify!($fname), masks::$mask, args, |inst| {
                // SAFETY: nx elements, by the standard's contract.
                // An Option and let-else rather than `arg`'s Result: on Model Exchange's per-evaluation
                // path the Result is returned through memory (scripts/me_instructions.sh shows it).
                let Some(v) = (unsafe { $slice(x, nx) }) else { return null_argument($arg) };
                inst.$method(v)
            })
        }
    };
}

state_vector!(in fmi2SetContinuousStates, SET_CONTINUOUS_STATES, "x", set_continuous_states);
state_vector!(out fmi2GetContinuousStates, GET_CONTINUOUS_STATES, "x", get_continuous_states);
state_vector!(out fmi2GetDerivatives, GET_DERIVATIVES, "derivatives", get_derivatives);
state_vector!(out fmi2GetNominalsOfContinuousStates, GET_NOMINALS, "x_nominal", get_nominals);

/// The model has no event indicators (numberOfEventIndicators = 0).
///
/// # Safety
/// `indicators` points to `ni` elements.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(c: Fmi2Component, indicators: *mut Fmi2Real, ni: usize) -> Fmi2Status {
    with_instance!(c, "fmi2GetEventIndicators", masks::GET_EVENT_INDICATORS, format_args!("ni = {ni}"), |_| {
        let _ = indicators;
        if ni == 0 {
            Ok(())
        } else {
            refuse(format!("ni = {ni}, but this FMU has no event indicators"))
        }
    })
}

// ---- Co-Simulation ------------------------------------------------------------------------

/// First-order input derivatives ramp the input over the next communication step.
///
/// # Safety
/// `vr`, `order` and `value` point to `nvr` elements when not null.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    let args = format_args!(
        "vr = {}, order = {}, value = {}",
        Shown(unsafe { slice(vr, nvr) }),
        Shown(unsafe { slice(order, nvr) }),
        Shown(unsafe { slice(value, nvr) })
    );
    with_instance!(c, "fmi2SetRealInputDerivatives", masks::SET_REAL_INPUT_DERIVATIVES, args, |inst| {
        // SAFETY: nvr elements each, by the standard's contract.
        let vrs = unsafe { arg(vr, nvr, "vr") }?;
        let orders = unsafe { arg(order, nvr, "order") }?;
        let values = unsafe { arg(value, nvr, "value") }?;
        inst.set_input_derivatives(vrs, orders, values)
    })
}

/// # Safety
/// `vr`, `order` and `value` point to `nvr` elements when not null.
#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    let args =
        format_args!("vr = {}, order = {}", Shown(unsafe { slice(vr, nvr) }), Shown(unsafe { slice(order, nvr) }));
    with_instance!(c, "fmi2GetRealOutputDerivatives", masks::GET_REAL_OUTPUT_DERIVATIVES, args, |inst| {
        // SAFETY: nvr elements each, by the standard's contract.
        let vrs = unsafe { arg(vr, nvr, "vr") }?;
        let orders = unsafe { arg(order, nvr, "order") }?;
        let values = unsafe { arg_mut(value, nvr, "value") }?;
        inst.get_output_derivatives(vrs, orders, values)
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    let args = format_args!(
        "currentCommunicationPoint = {current_communication_point}, communicationStepSize = {communication_step_size}, noSetFMUStatePriorToCurrentPoint = {_no_set_fmu_state_prior}"
    );
    with_instance!(c, "fmi2DoStep", masks::DO_STEP, args, |inst| {
        let result = inst.do_step(current_communication_point, communication_step_size);
        // Input derivatives hold for one communication step; afterwards inputs are held again
        // unless the master sets new ones.
        inst.clear_input_derivatives();
        result
    })
}

#[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
pub extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    // fmi2DoStep never returns fmi2Pending, so the state mask always refuses this call.
    with_instance!(c, "fmi2CancelStep", masks::CANCEL_STEP, format_args!(""), |_| {
        refuse("no asynchronous step is in progress")
    })
}

fn not_available<T>(kind: c_int) -> Answer<T> {
    Err(Refusal::new(
        Status::Discard,
        format!("status kind {kind} is not available from this FMU (it never returns fmi2Pending)"),
    ))
}

/// fmi2Get*Status (FMI 2.0.4 section 4.2.3): the one status kind of its type this FMU answers
/// (`$kind` with the value `$value`), every other not available.
macro_rules! status_getter {
    ($fname:ident, $ty:ty $(, $kind:ident => |$inst:ident| $value:expr)?) => {
        /// # Safety
        /// `value` points to a writable variable of the type when not null.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $fname(c: Fmi2Component, kind: c_int, value: *mut $ty) -> Fmi2Status {
            with_instance!(c, stringify!($fname), masks::GET_STATUS, format_args!("s = {kind}"), |_inst| {
                non_null(value, "value")?;
                $(if kind == $kind {
                    let $inst = _inst;
                    // SAFETY: non-null pointer to the importer's variable.
                    unsafe { *value = $value };
                    return Ok(());
                })?
                not_available(kind)
            })
        }
    };
}

status_getter!(fmi2GetStatus, c_int);
status_getter!(fmi2GetRealStatus, Fmi2Real, FMI2_LAST_SUCCESSFUL_TIME => |inst| inst.last_successful_time());
status_getter!(fmi2GetIntegerStatus, Fmi2Integer);
status_getter!(fmi2GetBooleanStatus, Fmi2Boolean, FMI2_TERMINATED => |inst| {
    if inst.now.terminate_requested { FMI2_TRUE } else { FMI2_FALSE }
});
status_getter!(fmi2GetStringStatus, Fmi2String);

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 10, item 10: a panic inside a function's body does not cross the C boundary: the
    /// call answers fmi2Fatal, the instance is in the Fatal state (FMI 2.0.4 section 2.1.3: only
    /// fmi2FreeInstance is allowed then) and frees cleanly. Every exported function goes through
    /// `with_instance`, so this is the path for all of them.
    fn boom() -> Answer {
        panic!("boom")
    }

    #[test]
    fn a_panic_in_a_body_answers_fatal_and_leaves_only_free_instance() {
        let callbacks = Fmi2CallbackFunctions::none();
        let guid = std::ffi::CString::new(crate::table::variables::guid()).unwrap();
        // SAFETY: valid C strings and callbacks that outlive the call.
        let c = unsafe {
            fmi2Instantiate(c"panics".as_ptr(), FMI2_COSIMULATION, guid.as_ptr(), std::ptr::null(), &callbacks, 0, 0)
        };
        assert!(!c.is_null());
        let status: Fmi2Status = with_instance!(c, "test", masks::SET_DEBUG_LOGGING, format_args!(""), |_| boom());
        assert_eq!(status, Fmi2Status::Fatal);
        // SAFETY: c is live (in the registry) and used from this thread only.
        let boundary::Live::Table(inst) = (unsafe { &*(c as *const boundary::Live) }) else { panic!("a table") };
        assert_eq!(inst.now.state, states::FATAL);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Error);
        assert_eq!(fmi2Reset(c), Fmi2Status::Error);
        fmi2FreeInstance(c);
        assert!(!boundary::is_live(c));
    }
}
