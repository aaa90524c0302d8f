//! A minimal FMI 2.0 importer: loads a built FMU library (through `libloading`: dlopen on Linux
//! and macOS, LoadLibrary on Windows) and drives it through its C functions, exactly as a
//! simulation tool would. Host-side code: the packager's main job, the integration tests and the
//! examples include this module; the shipped library does not contain it.
//!
//! Messages from the FMU's logger are collected per instance and can be read back.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;
use vibtable::fmi2::types::*;

macro_rules! functions {
    ($($field:ident : $sym:literal => fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// Pointers to the library's exported functions.
        #[allow(non_snake_case)]
        pub struct Functions {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Functions {
            fn load(lib: &libloading::Library) -> Result<Self, String> {
                Ok(Functions {
                    $($field: {
                        // SAFETY: the symbol is the FMI function of this signature (FMI 2.0
                        // fmi2FunctionTypes.h); the pointer is used only while `lib` is loaded.
                        let symbol = unsafe { lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>($sym.as_bytes()) };
                        *symbol.map_err(|e| format!("symbol {} not exported: {e}", $sym))?
                    },)*
                })
            }
        }

        /// Every function name the library must export (FMI 2.0 common, Co-Simulation and Model Exchange sets).
        pub const EXPORTED: &[&str] = &[$($sym),*];
    };
}

functions! {
    get_types_platform: "fmi2GetTypesPlatform" => fn() -> *const c_char;
    get_version: "fmi2GetVersion" => fn() -> *const c_char;
    set_debug_logging: "fmi2SetDebugLogging" => fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2Status;
    instantiate: "fmi2Instantiate" => fn(Fmi2String, c_int, Fmi2String, Fmi2String, *const Fmi2CallbackFunctions, Fmi2Boolean, Fmi2Boolean) -> Fmi2Component;
    free_instance: "fmi2FreeInstance" => fn(Fmi2Component);
    setup_experiment: "fmi2SetupExperiment" => fn(Fmi2Component, Fmi2Boolean, f64, f64, Fmi2Boolean, f64) -> Fmi2Status;
    enter_initialization_mode: "fmi2EnterInitializationMode" => fn(Fmi2Component) -> Fmi2Status;
    exit_initialization_mode: "fmi2ExitInitializationMode" => fn(Fmi2Component) -> Fmi2Status;
    terminate: "fmi2Terminate" => fn(Fmi2Component) -> Fmi2Status;
    reset: "fmi2Reset" => fn(Fmi2Component) -> Fmi2Status;
    get_real: "fmi2GetReal" => fn(Fmi2Component, *const u32, usize, *mut f64) -> Fmi2Status;
    get_integer: "fmi2GetInteger" => fn(Fmi2Component, *const u32, usize, *mut c_int) -> Fmi2Status;
    get_boolean: "fmi2GetBoolean" => fn(Fmi2Component, *const u32, usize, *mut c_int) -> Fmi2Status;
    get_string: "fmi2GetString" => fn(Fmi2Component, *const u32, usize, *mut Fmi2String) -> Fmi2Status;
    set_real: "fmi2SetReal" => fn(Fmi2Component, *const u32, usize, *const f64) -> Fmi2Status;
    set_integer: "fmi2SetInteger" => fn(Fmi2Component, *const u32, usize, *const c_int) -> Fmi2Status;
    set_boolean: "fmi2SetBoolean" => fn(Fmi2Component, *const u32, usize, *const c_int) -> Fmi2Status;
    set_string: "fmi2SetString" => fn(Fmi2Component, *const u32, usize, *const Fmi2String) -> Fmi2Status;
    get_fmu_state: "fmi2GetFMUstate" => fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
    set_fmu_state: "fmi2SetFMUstate" => fn(Fmi2Component, Fmi2FmuState) -> Fmi2Status;
    free_fmu_state: "fmi2FreeFMUstate" => fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status;
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize" => fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2Status;
    serialize_fmu_state: "fmi2SerializeFMUstate" => fn(Fmi2Component, Fmi2FmuState, *mut c_char, usize) -> Fmi2Status;
    deserialize_fmu_state: "fmi2DeSerializeFMUstate" => fn(Fmi2Component, *const c_char, usize, *mut Fmi2FmuState) -> Fmi2Status;
    get_directional_derivative: "fmi2GetDirectionalDerivative" => fn(Fmi2Component, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> Fmi2Status;
    set_real_input_derivatives: "fmi2SetRealInputDerivatives" => fn(Fmi2Component, *const u32, usize, *const c_int, *const f64) -> Fmi2Status;
    get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => fn(Fmi2Component, *const u32, usize, *const c_int, *mut f64) -> Fmi2Status;
    do_step: "fmi2DoStep" => fn(Fmi2Component, f64, f64, Fmi2Boolean) -> Fmi2Status;
    cancel_step: "fmi2CancelStep" => fn(Fmi2Component) -> Fmi2Status;
    get_status: "fmi2GetStatus" => fn(Fmi2Component, c_int, *mut c_int) -> Fmi2Status;
    get_real_status: "fmi2GetRealStatus" => fn(Fmi2Component, c_int, *mut f64) -> Fmi2Status;
    get_integer_status: "fmi2GetIntegerStatus" => fn(Fmi2Component, c_int, *mut c_int) -> Fmi2Status;
    get_boolean_status: "fmi2GetBooleanStatus" => fn(Fmi2Component, c_int, *mut c_int) -> Fmi2Status;
    get_string_status: "fmi2GetStringStatus" => fn(Fmi2Component, c_int, *mut Fmi2String) -> Fmi2Status;
    enter_event_mode: "fmi2EnterEventMode" => fn(Fmi2Component) -> Fmi2Status;
    new_discrete_states: "fmi2NewDiscreteStates" => fn(Fmi2Component, *mut c_void) -> Fmi2Status;
    enter_continuous_time_mode: "fmi2EnterContinuousTimeMode" => fn(Fmi2Component) -> Fmi2Status;
    completed_integrator_step: "fmi2CompletedIntegratorStep" => fn(Fmi2Component, Fmi2Boolean, *mut Fmi2Boolean, *mut Fmi2Boolean) -> Fmi2Status;
    set_time: "fmi2SetTime" => fn(Fmi2Component, f64) -> Fmi2Status;
    set_continuous_states: "fmi2SetContinuousStates" => fn(Fmi2Component, *const f64, usize) -> Fmi2Status;
    get_derivatives: "fmi2GetDerivatives" => fn(Fmi2Component, *mut f64, usize) -> Fmi2Status;
    get_event_indicators: "fmi2GetEventIndicators" => fn(Fmi2Component, *mut f64, usize) -> Fmi2Status;
    get_continuous_states: "fmi2GetContinuousStates" => fn(Fmi2Component, *mut f64, usize) -> Fmi2Status;
    get_nominals_of_continuous_states: "fmi2GetNominalsOfContinuousStates" => fn(Fmi2Component, *mut f64, usize) -> Fmi2Status;
}

/// A loaded FMU shared library.
pub struct Library {
    pub fns: Functions,
    // Declared last: the function pointers above must not outlive the loaded library.
    _library: libloading::Library,
}

impl Library {
    pub fn load(path: &Path) -> Result<Library, String> {
        // SAFETY: loading runs the library's initialisers; ours has none beyond Rust's std.
        let library =
            unsafe { libloading::Library::new(path) }.map_err(|e| format!("loading {}: {e}", path.display()))?;
        let fns = Functions::load(&library)?;
        Ok(Library { fns, _library: library })
    }
}

/// One logged message.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub status: i32,
    pub category: String,
    pub text: String,
}

/// Where an instance's logger writes; boxed so its address is stable for the FMU.
pub struct LogSink {
    pub messages: Mutex<Vec<Message>>,
    pub echo: bool,
}

/// The logger handed to the FMU. FMI declares it variadic; this one takes the five fixed
/// arguments only, which is ABI-compatible for callers on the System V (Linux) calling
/// convention because our FMU passes no variadic arguments. Formatting is not applied: the
/// FMU sends finished messages with '%' doubled, so "%%" is turned back into "%".
unsafe extern "C" fn collect_log(
    env: *mut c_void,
    _instance: Fmi2String,
    status: c_int,
    category: Fmi2String,
    message: Fmi2String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is the LogSink we registered, alive as long as the instance.
    let sink = unsafe { &*(env as *const LogSink) };
    let text = |p: Fmi2String| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let msg = Message { status, category: text(category), text: text(message).replace("%%", "%") };
    if sink.echo {
        eprintln!("[{}] {}", msg.category, msg.text);
    }
    if let Ok(mut m) = sink.messages.lock() {
        m.push(msg);
    }
}

pub fn callbacks(sink: &LogSink) -> Fmi2CallbackFunctions {
    Fmi2CallbackFunctions {
        // SAFETY: see `collect_log`: same fixed arguments, no variadic ones are ever passed.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(*mut c_void, Fmi2String, c_int, Fmi2String, Fmi2String),
                Fmi2CallbackLogger,
            >(collect_log)
        }),
        allocate_memory: Some(libc_calloc),
        free_memory: Some(libc_free),
        step_finished: None,
        component_environment: sink as *const LogSink as *mut c_void,
    }
}

unsafe extern "C" fn libc_calloc(n: usize, size: usize) -> *mut c_void {
    // SAFETY: plain calloc.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn libc_free(p: *mut c_void) {
    // SAFETY: plain free of a calloc'd pointer.
    unsafe { libc::free(p) }
}

/// A Co-Simulation instance with a typed interface. Statuses are returned as they come.
pub struct Slave<'a> {
    pub lib: &'a Library,
    pub component: Fmi2Component,
    pub sink: Box<LogSink>,
}

impl<'a> Slave<'a> {
    pub fn instantiate(lib: &'a Library, name: &str, guid: &str, logging_on: bool) -> Result<Slave<'a>, Vec<Message>> {
        Self::instantiate_as(lib, name, guid, logging_on, FMI2_COSIMULATION)
    }

    /// Instantiate for `fmu_type` (FMI2_COSIMULATION or FMI2_MODEL_EXCHANGE).
    pub fn instantiate_as(
        lib: &'a Library,
        name: &str,
        guid: &str,
        logging_on: bool,
        fmu_type: c_int,
    ) -> Result<Slave<'a>, Vec<Message>> {
        let sink = Box::new(LogSink { messages: Mutex::new(vec![]), echo: std::env::var_os("FMU_LOG").is_some() });
        let cb = callbacks(&sink);
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        // SAFETY: valid C strings and callbacks that outlive the instance (the sink is boxed
        // and owned by the Slave).
        let component = unsafe {
            (lib.fns.instantiate)(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                FMI2_FALSE,
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        if component.is_null() {
            return Err(sink.messages.lock().unwrap().clone());
        }
        Ok(Slave { lib, component, sink })
    }

    pub fn messages(&self) -> Vec<Message> {
        self.sink.messages.lock().unwrap().clone()
    }

    pub fn last_message(&self) -> String {
        self.messages().last().map(|m| m.text.clone()).unwrap_or_default()
    }

    pub fn setup_experiment(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe {
            (self.lib.fns.setup_experiment)(
                self.component,
                tolerance.is_some() as c_int,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_initialization_mode(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.lib.fns.enter_initialization_mode)(self.component) }
    }

    pub fn exit_initialization_mode(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.lib.fns.exit_initialization_mode)(self.component) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.lib.fns.do_step)(self.component, t, h, FMI2_TRUE) }
    }

    pub fn terminate(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.lib.fns.terminate)(self.component) }
    }

    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both slices have vrs.len() elements.
        unsafe { (self.lib.fns.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both slices have vrs.len() elements.
        unsafe { (self.lib.fns.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed exactly once, here.
        unsafe { (self.lib.fns.free_instance)(self.component) };
    }
}
