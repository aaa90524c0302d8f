//! The WebAssembly boundary: the FMU as a WebAssembly component of the draft layered standard
//! fmi-ls-wasm (modelica/fmi-ls-wasm, commit c1aac17), whose WIT package `fmi:fmi3@3.0.0` is in
//! `wit/deps/fmi3` and the component's world (both FMU worlds at once) in `wit/world.wit`.
//!
//! A third boundary beside [`crate::fmi2`] and [`crate::fmi3`], and the thinnest: each WIT
//! method translates its arguments into the FMI 3.0 C function of the same name
//! ([`crate::fmi3::functions`], which the wasm build compiles without exporting it) and its out-
//! arguments into the WIT result. So the state machine, every refusal and every logged reason
//! are FMI 3.0's, from the one place they live, and the models are reached through the same
//! dispatch as from C; this module names no model.
//!
//! What WIT changes, and how it is answered here:
//! - an instance is a resource: dropping it is fmi3FreeInstance;
//! - a result's error carries the status alone: a Warning returns the values (its reason went
//!   to the logger), and a Discarded step loses lastSuccessfulTime (the draft's `do-step`
//!   result has it only on success; `time` is a variable to read instead);
//! - `get-fmu-state` / `set-fmu-state` are fmi3GetFMUState + fmi3SerializeFMUState and
//!   fmi3DeserializeFMUState + fmi3SetFMUState on one state slot per instance, re-used;
//! - `set-input-derivatives` has no FMI 3.0 function behind it (FMI 3.0 dropped
//!   fmi2SetRealInputDerivatives): Error with that reason.
//!
//! The component imports the host's callbacks and nothing else: no WASI. The build aborts on a
//! panic (WebAssembly has no unwinding), and the host sees a trap, which it must take as Fatal;
//! no input reaches one, since every argument arrives as a list the C functions' checks (and
//! their fuzz targets) already cover.

use crate::fmi3::functions as c;
use crate::fmi3::types::{Fmi3Binary, Fmi3FmuState, Fmi3Instance, Fmi3Status, Fmi3String, FMI3_FALSE};
use crate::instance::Status as CoreStatus;
use std::cell::Cell;
use std::ffi::{c_char, c_int, c_void, CStr, CString};

wit_bindgen::generate!({
    path: "src/wasm/wit",
    world: "vibtable:fmu/fmu",
    generate_all,
});

use exports::fmi::fmi3::co_simulation::{self, CoSimulationInstance, DoStepResult};
use exports::fmi::fmi3::common;
use exports::fmi::fmi3::model_exchange::{self, CompletedStepResult, ModelExchangeInstance};
use fmi::fmi3::types::{
    DiscreteStatesInfo, IntervalFraction, IntervalQualifier, Status, ValueReference, VariableDependency,
};

/// The component: implements every exported interface.
struct Fmu;

export!(Fmu);

impl common::Guest for Fmu {
    fn get_version() -> String {
        // SAFETY: a static NUL-terminated string.
        unsafe { CStr::from_ptr(c::fmi3GetVersion()) }.to_string_lossy().into_owned()
    }
}

impl co_simulation::Guest for Fmu {
    type CoSimulationInstance = Held;
}

impl model_exchange::Guest for Fmu {
    type ModelExchangeInstance = Held;
}

/// An instance as a resource holds it: the C boundary's handle, the name the log callback
/// passes on (its address is the instance environment), and the FMU-state slot that the state
/// methods re-use.
pub struct Held {
    handle: Fmi3Instance,
    /// Read through the instance environment pointer only (by `log_message`).
    #[allow(dead_code)]
    name: Box<String>,
    state: Cell<Fmi3FmuState>,
}

impl Drop for Held {
    fn drop(&mut self) {
        c::fmi3FreeInstance(self.handle);
    }
}

fn status(s: Fmi3Status) -> Status {
    match s {
        CoreStatus::Ok => Status::Ok,
        CoreStatus::Warning => Status::Warning,
        CoreStatus::Discard => Status::Discard,
        CoreStatus::Error => Status::Error,
        CoreStatus::Fatal => Status::Fatal,
    }
}

/// The values of a call that succeeded (Ok or Warning), else its status.
fn answer<T>(s: Fmi3Status, value: T) -> Result<T, Status> {
    match s {
        CoreStatus::Ok | CoreStatus::Warning => Ok(value),
        other => Err(status(other)),
    }
}

fn flag(b: bool) -> u8 {
    u8::from(b)
}

fn c_strings(strings: &[String]) -> Vec<CString> {
    strings.iter().map(|s| crate::boundary::c_string(s)).collect()
}

/// fmi3LogMessageCallback onto the host's `log-message`; the environment is the instance's name.
unsafe extern "C" fn log_message(environment: *mut c_void, s: c_int, category: *const c_char, message: *const c_char) {
    // SAFETY: the environment is the `Held::name` of a live instance (or of one being made),
    // the strings NUL-terminated C strings of the instance's logger.
    let (name, category, message) = unsafe {
        (
            &*(environment as *const String),
            CStr::from_ptr(category).to_string_lossy(),
            CStr::from_ptr(message).to_string_lossy(),
        )
    };
    let s = match s {
        0 => Status::Ok,
        1 => Status::Warning,
        2 => Status::Discard,
        3 => Status::Error,
        _ => Status::Fatal,
    };
    fmi::fmi3::callbacks::log_message(name, s, &category, &message);
}

/// The name as the C functions and the log callback get it: the C string (an interior NUL
/// becomes a space, as for every string this FMU passes to C) and the boxed name.
fn named(instance_name: &str) -> (CString, Box<String>) {
    (crate::boundary::c_string(instance_name), Box::new(instance_name.to_string()))
}

fn held(handle: Fmi3Instance, name: Box<String>) -> Option<Held> {
    (!handle.is_null()).then(|| Held { handle, name, state: Cell::new(std::ptr::null_mut()) })
}

fn environment(name: &String) -> *mut c_void {
    name as *const String as *mut c_void
}

/// A getter of `n` values of C type `T`, converted to the WIT type by `into`.
macro_rules! get_values {
    ($self:ident, $function:ident, $vrs:ident, $zero:expr, $into:expr) => {{
        let mut values = vec![$zero; $vrs.len()];
        // SAFETY: both arrays as long as the counts passed.
        let s = unsafe { c::$function($self.handle, $vrs.as_ptr(), $vrs.len(), values.as_mut_ptr(), values.len()) };
        answer(s, values.into_iter().map($into).collect())
    }};
}

/// A setter of the values, converted to the C type first where WIT's differs.
macro_rules! set_values {
    ($self:ident, $function:ident, $vrs:ident, $values:expr) => {{
        let values = $values;
        // SAFETY: both arrays as long as the counts passed.
        status(unsafe { c::$function($self.handle, $vrs.as_ptr(), $vrs.len(), values.as_ptr(), values.len()) })
    }};
}

/// fmi3Get{Type} and fmi3Set{Type} of the numeric types, whose C and WIT types are the same:
/// (WIT getter, WIT setter, C getter, C setter, type).
macro_rules! numeric_accessors {
    ($(($get:ident, $set:ident, $c_get:ident, $c_set:ident, $ty:ty)),* $(,)?) => {$(
        fn $get(&self, vrs: Vec<ValueReference>) -> Result<Vec<$ty>, Status> {
            get_values!(self, $c_get, vrs, <$ty>::default(), |v| v)
        }
        fn $set(&self, vrs: Vec<ValueReference>, values: Vec<$ty>) -> Status {
            set_values!(self, $c_set, vrs, values)
        }
    )*};
}

/// The clock functions: every call has the value references, and out-arrays as many.
macro_rules! clock_out {
    ($self:ident, $function:ident, $vrs:ident, $($buffer:ident: $zero:expr),*) => {{
        $(let mut $buffer = vec![$zero; $vrs.len()];)*
        // SAFETY: every array as long as the value references.
        let s = unsafe { c::$function($self.handle, $vrs.as_ptr(), $vrs.len(), $($buffer.as_mut_ptr()),*) };
        (s, $($buffer),*)
    }};
}

/// The clock setters: C takes one count, the value references', for every array; WIT's lists
/// carry their own lengths, so `what` (the values' list, `n` long) must be as long, else the call
/// is refused with that reason. The arrays are passed after the value references.
macro_rules! clock_in {
    ($self:ident, $function:ident, $vrs:ident, $what:literal, $n:expr, $($array:expr),*) => {{
        if $n != $vrs.len() {
            return $self.absent(stringify!($function), concat!("the ", $what, " are not as many as the value references"));
        }
        // SAFETY: every array as long as the value references.
        status(unsafe { c::$function($self.handle, $vrs.as_ptr(), $vrs.len(), $($array.as_ptr()),*) })
    }};
}

/// Clock fractions as C passes them: two arrays, counters and resolutions.
fn split(fractions: &[IntervalFraction]) -> (Vec<u64>, Vec<u64>) {
    fractions.iter().map(|f| (f.counter, f.resolution)).unzip()
}

/// ... and back.
fn joined(counters: Vec<u64>, resolutions: Vec<u64>) -> impl Iterator<Item = IntervalFraction> {
    counters.into_iter().zip(resolutions).map(|(counter, resolution)| IntervalFraction { counter, resolution })
}

fn qualifier(q: c_int) -> IntervalQualifier {
    match q {
        1 => IntervalQualifier::IntervalUnchanged,
        2 => IntervalQualifier::IntervalChanged,
        _ => IntervalQualifier::IntervalNotYetKnown,
    }
}

/// A C string of the FMU's, or the empty string for NULL.
fn owned(s: Fmi3String) -> String {
    // SAFETY: null or a NUL-terminated string of the FMU's.
    unsafe { crate::boundary::string(s) }.unwrap_or_default()
}

/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative, which take the same arguments.
type PartialFunction = unsafe extern "C" fn(
    Fmi3Instance,
    *const u32,
    usize,
    *const u32,
    usize,
    *const f64,
    usize,
    *mut f64,
    usize,
) -> Fmi3Status;

/// A partial-derivative function on (unknowns, knowns, seed), its sensitivity `n` long.
fn partial(
    handle: Fmi3Instance,
    function: PartialFunction,
    args: (&[u32], &[u32], &[f64]),
    n: usize,
) -> Result<Vec<f64>, Status> {
    let (unknowns, knowns, seed) = args;
    let mut sensitivity = vec![0.0; n];
    // SAFETY: every array as long as the count passed with it.
    let s = unsafe {
        function(
            handle,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            seed.len(),
            sensitivity.as_mut_ptr(),
            n,
        )
    };
    answer(s, sensitivity)
}

/// The methods both resources have (the common part of the instance), written once.
macro_rules! common_methods {
    () => {
        fn set_debug_logging(&self, logging_on: bool, categories: Vec<String>) -> Status {
            let owned = c_strings(&categories);
            let pointers: Vec<*const c_char> = owned.iter().map(|s| s.as_ptr()).collect();
            // SAFETY: as many C strings as the count says.
            status(unsafe { c::fmi3SetDebugLogging(self.handle, flag(logging_on), pointers.len(), pointers.as_ptr()) })
        }

        fn enter_initialization_mode(&self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Status {
            status(c::fmi3EnterInitializationMode(
                self.handle,
                flag(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start_time,
                flag(stop_time.is_some()),
                stop_time.unwrap_or(0.0),
            ))
        }

        fn exit_initialization_mode(&self) -> Status {
            status(c::fmi3ExitInitializationMode(self.handle))
        }

        fn enter_event_mode(&self) -> Status {
            status(c::fmi3EnterEventMode(self.handle))
        }

        fn update_discrete_states(&self) -> Result<DiscreteStatesInfo, Status> {
            let mut flags = [FMI3_FALSE; 5];
            let mut next_event_time = 0.0;
            let [a, b, c, d, e] = flags.each_mut().map(|f| f as *mut u8);
            // SAFETY: six writable variables.
            let s = unsafe { c::fmi3UpdateDiscreteStates(self.handle, a, b, c, d, e, &mut next_event_time) };
            let [a, b, c, d, e] = flags.map(|f| f != FMI3_FALSE);
            answer(
                s,
                DiscreteStatesInfo {
                    new_discrete_states_needed: a,
                    terminate_simulation: b,
                    nominals_of_continuous_states_changed: c,
                    values_of_continuous_states_changed: d,
                    next_event_time_defined: e,
                    next_event_time,
                },
            )
        }

        fn terminate(&self) -> Status {
            status(c::fmi3Terminate(self.handle))
        }

        fn reset(&self) -> Status {
            status(c::fmi3Reset(self.handle))
        }

        fn enter_configuration_mode(&self) -> Status {
            status(c::fmi3EnterConfigurationMode(self.handle))
        }

        fn exit_configuration_mode(&self) -> Status {
            status(c::fmi3ExitConfigurationMode(self.handle))
        }

        numeric_accessors! {
            (get_float32, set_float32, fmi3GetFloat32, fmi3SetFloat32, f32),
            (get_float64, set_float64, fmi3GetFloat64, fmi3SetFloat64, f64),
            (get_int8, set_int8, fmi3GetInt8, fmi3SetInt8, i8),
            (get_int16, set_int16, fmi3GetInt16, fmi3SetInt16, i16),
            (get_int32, set_int32, fmi3GetInt32, fmi3SetInt32, i32),
            (get_int64, set_int64, fmi3GetInt64, fmi3SetInt64, i64),
            (get_uint8, set_uint8, fmi3GetUInt8, fmi3SetUInt8, u8),
            (get_uint16, set_uint16, fmi3GetUInt16, fmi3SetUInt16, u16),
            (get_uint32, set_uint32, fmi3GetUInt32, fmi3SetUInt32, u32),
            (get_uint64, set_uint64, fmi3GetUInt64, fmi3SetUInt64, u64),
        }
        fn get_boolean(&self, vrs: Vec<ValueReference>) -> Result<Vec<bool>, Status> {
            get_values!(self, fmi3GetBoolean, vrs, FMI3_FALSE, |v| v != FMI3_FALSE)
        }
        fn get_string(&self, vrs: Vec<ValueReference>) -> Result<Vec<String>, Status> {
            get_values!(self, fmi3GetString, vrs, std::ptr::null(), owned)
        }
        fn get_binary(&self, vrs: Vec<ValueReference>) -> Result<Vec<Vec<u8>>, Status> {
            let mut sizes = vec![0usize; vrs.len()];
            let mut values: Vec<Fmi3Binary> = vec![std::ptr::null(); vrs.len()];
            // SAFETY: every array as long as the counts passed.
            let s = unsafe {
                c::fmi3GetBinary(self.handle, vrs.as_ptr(), vrs.len(), sizes.as_mut_ptr(), values.as_mut_ptr(), values.len())
            };
            let blobs = values
                .iter()
                .zip(&sizes)
                // SAFETY: a value the FMU returned points to as many bytes as its size says.
                .map(|(&p, &n)| unsafe { crate::boundary::slice(p, n) }.map(<[u8]>::to_vec).unwrap_or_default())
                .collect();
            answer(s, blobs)
        }
        fn get_clock(&self, vrs: Vec<ValueReference>) -> Result<Vec<bool>, Status> {
            let (s, values) = clock_out!(self, fmi3GetClock, vrs, values: FMI3_FALSE);
            answer(s, values.into_iter().map(|v| v != FMI3_FALSE).collect())
        }

        fn set_boolean(&self, vrs: Vec<ValueReference>, values: Vec<bool>) -> Status {
            set_values!(self, fmi3SetBoolean, vrs, values.into_iter().map(flag).collect::<Vec<u8>>())
        }
        fn set_string(&self, vrs: Vec<ValueReference>, values: Vec<String>) -> Status {
            let owned = c_strings(&values);
            set_values!(self, fmi3SetString, vrs, owned.iter().map(|s| s.as_ptr()).collect::<Vec<Fmi3String>>())
        }
        fn set_binary(&self, vrs: Vec<ValueReference>, values: Vec<Vec<u8>>) -> Status {
            let sizes: Vec<usize> = values.iter().map(Vec::len).collect();
            let pointers: Vec<Fmi3Binary> = values.iter().map(|v| v.as_ptr()).collect();
            // SAFETY: every array as long as the counts passed; each blob as long as its size.
            status(unsafe {
                c::fmi3SetBinary(self.handle, vrs.as_ptr(), vrs.len(), sizes.as_ptr(), pointers.as_ptr(), pointers.len())
            })
        }
        fn set_clock(&self, vrs: Vec<ValueReference>, values: Vec<bool>) -> Status {
            let ticks: Vec<u8> = values.iter().copied().map(flag).collect();
            clock_in!(self, fmi3SetClock, vrs, "values", values.len(), ticks)
        }

        fn get_number_of_variable_dependencies(&self, vr: ValueReference) -> Result<u64, Status> {
            let mut n = 0usize;
            // SAFETY: a writable count.
            let s = unsafe { c::fmi3GetNumberOfVariableDependencies(self.handle, vr, &mut n) };
            answer(s, n as u64)
        }

        fn get_variable_dependencies(&self, dependent: ValueReference) -> Result<Vec<VariableDependency>, Status> {
            // The FMU refuses both calls in every state (its dependencies are in
            // modelDescription.xml): the C function answers with that reason.
            use std::ptr::null_mut as none;
            // SAFETY: no entries, so nothing is written.
            let s = unsafe { c::fmi3GetVariableDependencies(self.handle, dependent, none(), none(), none(), none(), 0) };
            answer(s, vec![])
        }

        fn get_fmu_state(&self) -> Result<Vec<u8>, Status> {
            let mut slot = self.state.get();
            // SAFETY: the instance's own slot; the size and bytes of the state it then holds.
            let bytes = unsafe {
                let s = c::fmi3GetFMUState(self.handle, &mut slot);
                self.state.set(slot);
                answer(s, ())?;
                let mut size = 0usize;
                answer(c::fmi3SerializedFMUStateSize(self.handle, slot, &mut size), ())?;
                let mut bytes = vec![0u8; size];
                answer(c::fmi3SerializeFMUState(self.handle, slot, bytes.as_mut_ptr(), size), ())?;
                bytes
            };
            Ok(bytes)
        }

        fn set_fmu_state(&self, state: Vec<u8>) -> Status {
            let mut slot = self.state.get();
            // SAFETY: the state's bytes and the instance's own slot.
            unsafe {
                let s = c::fmi3DeserializeFMUState(self.handle, state.as_ptr(), state.len(), &mut slot);
                self.state.set(slot);
                if answer(s, ()).is_err() {
                    return status(s);
                }
                status(c::fmi3SetFMUState(self.handle, slot))
            }
        }

        fn get_directional_derivative(
            &self,
            unknowns: Vec<ValueReference>,
            knowns: Vec<ValueReference>,
            seed: Vec<f64>,
        ) -> Result<Vec<f64>, Status> {
            // FMI 3.0.2 section 2.2.11: the sensitivity is as long as the unknowns.
            partial(self.handle, c::fmi3GetDirectionalDerivative, (&unknowns, &knowns, &seed), unknowns.len())
        }

        fn get_adjoint_derivative(
            &self,
            unknowns: Vec<ValueReference>,
            knowns: Vec<ValueReference>,
            seed: Vec<f64>,
        ) -> Result<Vec<f64>, Status> {
            // ... and for the adjoint, as long as the knowns.
            partial(self.handle, c::fmi3GetAdjointDerivative, (&unknowns, &knowns, &seed), knowns.len())
        }

        fn get_interval_decimal(&self, vrs: Vec<ValueReference>) -> Result<Vec<(f64, IntervalQualifier)>, Status> {
            let (s, intervals, qualifiers) = clock_out!(self, fmi3GetIntervalDecimal, vrs, intervals: 0.0, qualifiers: 0);
            answer(s, intervals.into_iter().zip(qualifiers.into_iter().map(qualifier)).collect())
        }
        fn get_interval_fraction(
            &self,
            vrs: Vec<ValueReference>,
        ) -> Result<Vec<(IntervalFraction, IntervalQualifier)>, Status> {
            let (s, counters, resolutions, qualifiers) =
                clock_out!(self, fmi3GetIntervalFraction, vrs, counters: 0, resolutions: 0, qualifiers: 0);
            answer(s, joined(counters, resolutions).zip(qualifiers.into_iter().map(qualifier)).collect())
        }
        fn get_shift_decimal(&self, vrs: Vec<ValueReference>) -> Result<Vec<f64>, Status> {
            let (s, shifts) = clock_out!(self, fmi3GetShiftDecimal, vrs, shifts: 0.0);
            answer(s, shifts)
        }
        fn get_shift_fraction(&self, vrs: Vec<ValueReference>) -> Result<Vec<IntervalFraction>, Status> {
            let (s, counters, resolutions) = clock_out!(self, fmi3GetShiftFraction, vrs, counters: 0, resolutions: 0);
            answer(s, joined(counters, resolutions).collect())
        }
        fn set_interval_decimal(&self, vrs: Vec<ValueReference>, intervals: Vec<f64>) -> Status {
            clock_in!(self, fmi3SetIntervalDecimal, vrs, "intervals", intervals.len(), intervals)
        }
        fn set_interval_fraction(&self, vrs: Vec<ValueReference>, intervals: Vec<IntervalFraction>) -> Status {
            let (counters, resolutions) = split(&intervals);
            clock_in!(self, fmi3SetIntervalFraction, vrs, "intervals", intervals.len(), counters, resolutions)
        }
        fn set_shift_decimal(&self, vrs: Vec<ValueReference>, shifts: Vec<f64>) -> Status {
            clock_in!(self, fmi3SetShiftDecimal, vrs, "shifts", shifts.len(), shifts)
        }
        fn set_shift_fraction(&self, vrs: Vec<ValueReference>, shifts: Vec<IntervalFraction>) -> Status {
            let (counters, resolutions) = split(&shifts);
            clock_in!(self, fmi3SetShiftFraction, vrs, "shifts", shifts.len(), counters, resolutions)
        }

        fn evaluate_discrete_states(&self) -> Status {
            status(c::fmi3EvaluateDiscreteStates(self.handle))
        }

        fn get_output_derivatives(&self, requests: Vec<(ValueReference, u32)>) -> Result<Vec<f64>, Status> {
            let vrs: Vec<u32> = requests.iter().map(|r| r.0).collect();
            // An order beyond i32 is no order this FMU has: it stays out of range.
            let orders: Vec<i32> = requests.iter().map(|r| i32::try_from(r.1).unwrap_or(i32::MAX)).collect();
            let mut values = vec![0.0; vrs.len()];
            // SAFETY: every array as long as the value references.
            let s = unsafe {
                c::fmi3GetOutputDerivatives(self.handle, vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_mut_ptr(), values.len())
            };
            answer(s, values)
        }

        fn enter_step_mode(&self) -> Status {
            status(c::fmi3EnterStepMode(self.handle))
        }
    };
}

impl Held {
    /// A call the C boundary has no function for, or whose arrays WIT lets disagree where C
    /// has one count: Error with the reason, through the instance's logger and state check.
    fn absent(&self, function: &str, reason: &str) -> Status {
        status(c::not_provided(self.handle, function, reason))
    }
}

impl co_simulation::GuestCoSimulationInstance for Held {
    fn instantiate_co_simulation(
        instance_name: String,
        instantiation_token: String,
        resource_path: String,
        visible: bool,
        logging_on: bool,
        event_mode_used: bool,
        early_return_allowed: bool,
        required_intermediate_variables: Vec<ValueReference>,
    ) -> Option<CoSimulationInstance> {
        let (c_name, name) = named(&instance_name);
        let (token, path) =
            (crate::boundary::c_string(&instantiation_token), crate::boundary::c_string(&resource_path));
        let required = &required_intermediate_variables;
        // SAFETY: NUL-terminated strings, the array as long as its count, the environment the
        // boxed name that the instance's Held keeps (or that outlives the refused call).
        let handle = unsafe {
            c::fmi3InstantiateCoSimulation(
                c_name.as_ptr(),
                token.as_ptr(),
                path.as_ptr(),
                flag(visible),
                flag(logging_on),
                flag(event_mode_used),
                flag(early_return_allowed),
                required.as_ptr(),
                required.len(),
                environment(&name),
                Some(log_message),
                std::ptr::null(),
            )
        };
        held(handle, name).map(CoSimulationInstance::new)
    }

    common_methods!();

    fn set_input_derivatives(&self, requests: Vec<(ValueReference, u32)>, values: Vec<f64>) -> Status {
        let _ = (requests, values);
        self.absent(
            "fmi3SetInputDerivatives",
            "FMI 3.0 has no such function (it dropped fmi2SetRealInputDerivatives; FMI 3.0.2 section 4.2.1 lists \
             none): set the inputs with set-float64",
        )
    }

    fn do_step(
        &self,
        current_communication_point: f64,
        communication_step_size: f64,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> Result<DoStepResult, Status> {
        let mut flags = [FMI3_FALSE; 3];
        let mut last_successful_time = 0.0;
        let [a, b, c] = flags.each_mut().map(|f| f as *mut u8);
        // SAFETY: four writable variables.
        let s = unsafe {
            c::fmi3DoStep(
                self.handle,
                current_communication_point,
                communication_step_size,
                flag(no_set_fmu_state_prior_to_current_point),
                a,
                b,
                c,
                &mut last_successful_time,
            )
        };
        let [event_handling_needed, terminate_simulation, early_return] = flags.map(|f| f != FMI3_FALSE);
        answer(s, DoStepResult { last_successful_time, event_handling_needed, terminate_simulation, early_return })
    }
}

/// A getter of a state-sized vector.
macro_rules! state_vector {
    ($self:ident, $function:ident) => {{
        // fmi3GetNumberOfContinuousStates may be called in Instantiated and Event Mode only
        // (FMI 3.0.2 section 3.2.1), not where these vectors are read: the instance's count.
        let n = $self.states();
        let mut values = vec![0.0; n];
        // SAFETY: as long as the count passed.
        let s = unsafe { c::$function($self.handle, values.as_mut_ptr(), n) };
        answer(s, values)
    }};
}

impl Held {
    /// The instance's number of continuous states, which Model Exchange's vectors have.
    fn states(&self) -> usize {
        crate::boundary::states_of(self.handle)
    }
}

impl model_exchange::GuestModelExchangeInstance for Held {
    fn instantiate_model_exchange(
        instance_name: String,
        instantiation_token: String,
        resource_path: String,
        visible: bool,
        logging_on: bool,
    ) -> Option<ModelExchangeInstance> {
        let (c_name, name) = named(&instance_name);
        let (token, path) =
            (crate::boundary::c_string(&instantiation_token), crate::boundary::c_string(&resource_path));
        // SAFETY: NUL-terminated strings; the environment as for Co-Simulation.
        let handle = unsafe {
            c::fmi3InstantiateModelExchange(
                c_name.as_ptr(),
                token.as_ptr(),
                path.as_ptr(),
                flag(visible),
                flag(logging_on),
                environment(&name),
                Some(log_message),
            )
        };
        held(handle, name).map(ModelExchangeInstance::new)
    }

    common_methods!();

    fn enter_continuous_time_mode(&self) -> Status {
        status(c::fmi3EnterContinuousTimeMode(self.handle))
    }

    fn set_time(&self, time: f64) -> Status {
        status(c::fmi3SetTime(self.handle, time))
    }

    fn set_continuous_states(&self, continuous_states: Vec<f64>) -> Status {
        // SAFETY: as long as the count passed.
        status(unsafe { c::fmi3SetContinuousStates(self.handle, continuous_states.as_ptr(), continuous_states.len()) })
    }

    fn get_continuous_state_derivatives(&self) -> Result<Vec<f64>, Status> {
        state_vector!(self, fmi3GetContinuousStateDerivatives)
    }

    fn get_event_indicators(&self) -> Result<Vec<f64>, Status> {
        // No event indicators: an empty vector, which the C function checks as such.
        let mut none: [f64; 0] = [];
        // SAFETY: an empty array.
        let s = unsafe { c::fmi3GetEventIndicators(self.handle, none.as_mut_ptr(), 0) };
        answer(s, vec![])
    }

    fn get_continuous_states(&self) -> Result<Vec<f64>, Status> {
        state_vector!(self, fmi3GetContinuousStates)
    }

    fn get_nominals_of_continuous_states(&self) -> Result<Vec<f64>, Status> {
        state_vector!(self, fmi3GetNominalsOfContinuousStates)
    }

    fn get_number_of_event_indicators(&self) -> Result<u64, Status> {
        let mut n = 0usize;
        // SAFETY: a writable count.
        let s = unsafe { c::fmi3GetNumberOfEventIndicators(self.handle, &mut n) };
        answer(s, n as u64)
    }

    fn get_number_of_continuous_states(&self) -> Result<u64, Status> {
        let mut n = 0usize;
        // SAFETY: a writable count.
        let s = unsafe { c::fmi3GetNumberOfContinuousStates(self.handle, &mut n) };
        answer(s, n as u64)
    }

    fn completed_integrator_step(
        &self,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> Result<CompletedStepResult, Status> {
        let (mut enter_event_mode, mut terminate_simulation) = (FMI3_FALSE, FMI3_FALSE);
        // SAFETY: two writable variables.
        let s = unsafe {
            c::fmi3CompletedIntegratorStep(
                self.handle,
                flag(no_set_fmu_state_prior_to_current_point),
                &mut enter_event_mode,
                &mut terminate_simulation,
            )
        };
        answer(
            s,
            CompletedStepResult {
                enter_event_mode: enter_event_mode != FMI3_FALSE,
                terminate_simulation: terminate_simulation != FMI3_FALSE,
            },
        )
    }
}
