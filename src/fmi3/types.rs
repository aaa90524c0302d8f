//! The C types of the FMI 3.0 API (fmi3PlatformTypes.h, fmi3FunctionTypes.h of FMI 3.0.2).

use std::ffi::{c_char, c_int, c_void};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3InstanceEnvironment = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3Float64 = f64;
pub type Fmi3String = *const c_char;
pub type Fmi3Byte = u8;
pub type Fmi3Binary = *const u8;
/// fmi3Boolean and fmi3Clock are C99 `bool`. They are read as bytes, so that a value other
/// than 0 or 1 from the importer is "true", not undefined behaviour.
pub type Fmi3Boolean = u8;
pub type Fmi3Clock = u8;

pub const FMI3_TRUE: Fmi3Boolean = 1;
pub const FMI3_FALSE: Fmi3Boolean = 0;

/// fmi3Status is the core's status itself: the same five values with the same numbers
/// (fmi3FunctionTypes.h), and the same C layout (`Status` is `repr(C)`).
pub use crate::instance::Status as Fmi3Status;

/// fmi3LogMessageCallback: not variadic (unlike FMI 2.0's logger), no instance name. The
/// status is the fmi3Status enum, an int in C.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment, c_int, Fmi3String, Fmi3String);

/// The callbacks this FMU never calls (intermediate update, clock update, preemption locks):
/// taken as opaque pointers.
pub type Fmi3UnusedCallback = *const c_void;
