//! A minimal FMI 3.0 importer for the tests: the built library loaded as an importer loads it,
//! each function looked up by its FMI 3.0 name and called with the signature of
//! fmi3FunctionTypes.h (FMI 3.0.2); messages of logMessage collected per instance.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::{Mutex, OnceLock};
use vibtable::fmi3::types::Fmi3Status;
use vibtable::table::variables;

pub fn library3() -> &'static libloading::Library {
    static LIB: OnceLock<libloading::Library> = OnceLock::new();
    LIB.get_or_init(|| {
        let exe = std::env::current_exe().unwrap();
        let path =
            super::importer_extra::built_library_near(&exe).expect("the FMU library next to the test executable");
        // SAFETY: loading runs the library's initialisers; ours has none beyond Rust's std.
        unsafe { libloading::Library::new(path) }.expect("load the FMU library")
    })
}

/// Call the exported FMI 3.0 function `$name` with the given C signature.
#[macro_export]
macro_rules! fmi3 {
    ($name:literal: fn($($t:ty),*) $(-> $r:ty)?; $($a:expr),*) => {{
        // SAFETY: the symbol is the FMI 3.0 function of this signature (fmi3FunctionTypes.h).
        let f: libloading::Symbol<unsafe extern "C" fn($($t),*) $(-> $r)?> =
            unsafe { $crate::common::fmi3::library3().get($name.as_bytes()) }.expect($name);
        // SAFETY: the arguments are as the test built them for this function's contract (the
        // tests call this macro with pointers to locals and counts that match them).
        #[allow(unused_unsafe, clippy::macro_metavars_in_unsafe)]
        let result = unsafe { f($($a),*) };
        result
    }};
}

pub type Handle = *mut c_void;

/// One logged message: (status, category, text).
#[derive(Debug, Clone)]
pub struct Message {
    pub status: i32,
    pub category: String,
    pub text: String,
}

pub struct Sink {
    pub messages: Mutex<Vec<Message>>,
}

pub unsafe extern "C" fn collect(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is the Sink we registered, alive as long as the instance.
    let sink = unsafe { &*(env as *const Sink) };
    // SAFETY: the FMU passes NUL-terminated strings.
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    sink.messages.lock().unwrap().push(Message { status, category: text(category), text: text(message) });
}

pub type LogMessage = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

/// The FMI 3.0 value reference of a variable by name.
pub fn vr3(name: &str) -> u32 {
    if name == "time" {
        return variables::FMI3_TIME_VR;
    }
    variables::by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
}

pub fn token() -> CString {
    CString::new(variables::guid()).unwrap()
}

/// An FMI 3.0 instance (Co-Simulation or Model Exchange), freed on drop.
pub struct Instance3 {
    pub ptr: Handle,
    pub sink: Box<Sink>,
}

impl Instance3 {
    pub fn new_sink() -> Box<Sink> {
        Box::new(Sink { messages: Mutex::new(vec![]) })
    }

    pub fn co_simulation(logging_on: bool) -> Instance3 {
        let sink = Self::new_sink();
        let name = CString::new("cs3").unwrap();
        let ptr = fmi3!("fmi3InstantiateCoSimulation": fn(
            *const c_char, *const c_char, *const c_char, u8, u8, u8, u8, *const u32, usize,
            *mut c_void, Option<LogMessage>, *const c_void) -> Handle;
            name.as_ptr(), token().as_ptr(), null(), 0, logging_on as u8, 0, 0, null(), 0,
            &*sink as *const Sink as *mut c_void, Some(collect), null());
        assert!(!ptr.is_null(), "{:?}", sink.messages.lock().unwrap());
        Instance3 { ptr, sink }
    }

    pub fn model_exchange(logging_on: bool) -> Instance3 {
        let sink = Self::new_sink();
        let name = CString::new("me3").unwrap();
        let ptr = fmi3!("fmi3InstantiateModelExchange": fn(
            *const c_char, *const c_char, *const c_char, u8, u8, *mut c_void, Option<LogMessage>) -> Handle;
            name.as_ptr(), token().as_ptr(), null(), 0, logging_on as u8,
            &*sink as *const Sink as *mut c_void, Some(collect));
        assert!(!ptr.is_null(), "{:?}", sink.messages.lock().unwrap());
        Instance3 { ptr, sink }
    }

    pub fn messages(&self) -> Vec<Message> {
        self.sink.messages.lock().unwrap().clone()
    }

    pub fn last_message(&self) -> String {
        self.messages().last().map(|m| m.text.clone()).unwrap_or_default()
    }

    pub fn enter_initialization_mode(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Fmi3Status {
        fmi3!("fmi3EnterInitializationMode": fn(Handle, u8, f64, f64, u8, f64) -> Fmi3Status;
            self.ptr, tolerance.is_some() as u8, tolerance.unwrap_or(0.0), start, stop.is_some() as u8, stop.unwrap_or(0.0))
    }

    pub fn exit_initialization_mode(&self) -> Fmi3Status {
        fmi3!("fmi3ExitInitializationMode": fn(Handle) -> Fmi3Status; self.ptr)
    }

    /// Instantiate-to-running: start values, Initialization Mode, out of it.
    pub fn initialized(self, start: &[(&str, f64)]) -> Instance3 {
        for (name, value) in start {
            assert_eq!(self.set_f64(&[name], &[*value]), Fmi3Status::Ok, "{}", self.last_message());
        }
        assert_eq!(self.enter_initialization_mode(None, 0.0, None), Fmi3Status::Ok, "{}", self.last_message());
        assert_eq!(self.exit_initialization_mode(), Fmi3Status::Ok, "{}", self.last_message());
        self.sink.messages.lock().unwrap().clear();
        self
    }

    pub fn get_f64(&self, names: &[&str]) -> (Fmi3Status, Vec<f64>) {
        let vrs: Vec<u32> = names.iter().map(|n| vr3(n)).collect();
        let mut values = vec![f64::NAN; vrs.len()];
        let status = fmi3!("fmi3GetFloat64": fn(Handle, *const u32, usize, *mut f64, usize) -> Fmi3Status;
            self.ptr, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len());
        (status, values)
    }

    pub fn get(&self, names: &[&str]) -> Vec<f64> {
        let (status, values) = self.get_f64(names);
        assert_eq!(status, Fmi3Status::Ok, "{}", self.last_message());
        values
    }

    pub fn set_f64(&self, names: &[&str], values: &[f64]) -> Fmi3Status {
        let vrs: Vec<u32> = names.iter().map(|n| vr3(n)).collect();
        fmi3!("fmi3SetFloat64": fn(Handle, *const u32, usize, *const f64, usize) -> Fmi3Status;
            self.ptr, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
    }

    /// fmi3DoStep: (status, lastSuccessfulTime, [eventHandlingNeeded, terminateSimulation, earlyReturn]).
    pub fn do_step(&self, t: f64, h: f64) -> (Fmi3Status, f64, [u8; 3]) {
        let (mut flags, mut last) = ([7u8; 3], f64::NAN);
        let [a, b, c] = &mut flags;
        let status = fmi3!("fmi3DoStep": fn(Handle, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> Fmi3Status;
            self.ptr, t, h, 0, a, b, c, &mut last);
        (status, last, flags)
    }

    /// Step from `t0` to `t1` in steps of `h`, each answered fmi3OK.
    pub fn advance(&self, t0: f64, t1: f64, h: f64) {
        let n = ((t1 - t0) / h).round() as usize;
        for k in 0..n {
            let (status, _, _) = self.do_step(t0 + k as f64 * h, h);
            assert_eq!(status, Fmi3Status::Ok, "step {k}: {}", self.last_message());
        }
    }

    /// The instance's state, serialized (get, size, serialize, free).
    pub fn serialized_state(&self) -> Option<Vec<u8>> {
        let mut state: *mut c_void = null_mut();
        if fmi3!("fmi3GetFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; self.ptr, &mut state) != Fmi3Status::Ok
        {
            return None;
        }
        let mut size = 0usize;
        let s1 = fmi3!("fmi3SerializedFMUStateSize": fn(Handle, *mut c_void, *mut usize) -> Fmi3Status;
            self.ptr, state, &mut size);
        let mut bytes = vec![0u8; size];
        let s2 = fmi3!("fmi3SerializeFMUState": fn(Handle, *mut c_void, *mut u8, usize) -> Fmi3Status;
            self.ptr, state, bytes.as_mut_ptr(), size);
        fmi3!("fmi3FreeFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; self.ptr, &mut state);
        (s1 == Fmi3Status::Ok && s2 == Fmi3Status::Ok).then_some(bytes)
    }

    /// Deserialize `bytes` and set the instance to them.
    pub fn restore(&self, bytes: &[u8]) -> Fmi3Status {
        let mut state: *mut c_void = null_mut();
        let s = fmi3!("fmi3DeserializeFMUState": fn(Handle, *const u8, usize, *mut *mut c_void) -> Fmi3Status;
            self.ptr, bytes.as_ptr(), bytes.len(), &mut state);
        if s != Fmi3Status::Ok {
            return s;
        }
        let s = fmi3!("fmi3SetFMUState": fn(Handle, *mut c_void) -> Fmi3Status; self.ptr, state);
        fmi3!("fmi3FreeFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; self.ptr, &mut state);
        s
    }
}

impl Drop for Instance3 {
    fn drop(&mut self) {
        fmi3!("fmi3FreeInstance": fn(Handle); self.ptr);
    }
}

/// An exported function by name, as a typed pointer (for loops where the lookup would count).
pub fn symbol<T: Copy>(name: &str) -> T {
    // SAFETY: the caller names the symbol with its fmi3FunctionTypes.h signature as `T`.
    *unsafe { library3().get::<T>(name.as_bytes()) }.expect(name)
}
