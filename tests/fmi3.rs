//! The FMI 3.0 boundary through the C ABI, as an importer sees it: the exported functions, the
//! call-sequence table (written from the FMI 3.0.2 state machine, not from the code's masks),
//! bad input, the FMU state round trip, partial derivatives against finite differences, output
//! derivatives against their closed form, and logging.

#[macro_use]
mod common;

use common::fmi3::{collect, library3, token, vr3, Handle, Instance3, LogMessage, Sink};
use common::importer::Slave;
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use vibtable::fmi2::types::Fmi2Status;
use vibtable::fmi3::types::Fmi3Status;
use vibtable::table::variables;

/// Every function of fmi3FunctionTypes.h (FMI 3.0.2), in the header's order.
const HEADER_FUNCTIONS: [&str; 83] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
    // The FMI 2.0 set is exported by the same library (a few of its names, as a check that one
    // library serves both archives).
    "fmi2Instantiate",
    "fmi2DoStep",
    "fmi2GetReal",
    "fmi2SetReal",
    "fmi2GetFMUstate",
    "fmi2SerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2FreeInstance",
];

#[test]
fn the_library_exports_every_fmi3_function_and_the_fmi2_ones() {
    let _instances = common::shared();
    let missing: Vec<&str> = HEADER_FUNCTIONS
        .iter()
        .copied()
        // SAFETY: only looking the symbol up.
        .filter(|name| unsafe { library3().get::<*const c_void>(name.as_bytes()) }.is_err())
        .collect();
    assert!(missing.is_empty(), "not exported: {missing:?}");
    let version = fmi3!("fmi3GetVersion": fn() -> *const c_char;);
    // SAFETY: a static NUL-terminated string.
    assert_eq!(unsafe { CStr::from_ptr(version) }.to_str().unwrap(), "3.0");
}

// ---- the call-sequence table ----------------------------------------------------------------

/// Where the FMI 3.0.2 state machine allows each call (section 2.3: "Allowed Function Calls" of
/// FMU State Settable, Instantiated, Initialization Mode, Initialized, Event Mode, Terminated;
/// 3.2.1 Continuous-Time Mode; 4.2.1 Step Mode), per interface: (function, Co-Simulation states,
/// Model Exchange states). "-": never (a Co-Simulation instance of this FMU has no Event Mode,
/// hasEventMode = false; Configuration Mode is never entered).
const ALIVE_CS: &str = "instantiated initializationMode stepMode terminated";
const ALIVE_ME: &str = "instantiated initializationMode eventMode continuousTimeMode terminated";
const VALUES_CS: &str = "instantiated initializationMode stepMode terminated";
const VALUES_ME: &str = "instantiated initializationMode eventMode continuousTimeMode terminated";
const DERIVATIVES_CS: &str = "initializationMode stepMode terminated";
const DERIVATIVES_ME: &str = "initializationMode eventMode continuousTimeMode terminated";
const CONTINUOUS_ME: &str = "initializationMode eventMode continuousTimeMode terminated";

const ORACLE: [(&str, &str, &str); 32] = [
    ("fmi3SetDebugLogging", ALIVE_CS, ALIVE_ME),
    ("fmi3Reset", ALIVE_CS, ALIVE_ME),
    ("fmi3GetFMUState", ALIVE_CS, ALIVE_ME),
    ("fmi3SetFMUState", ALIVE_CS, ALIVE_ME),
    ("fmi3FreeFMUState", ALIVE_CS, ALIVE_ME),
    ("fmi3SerializedFMUStateSize", ALIVE_CS, ALIVE_ME),
    ("fmi3SerializeFMUState", ALIVE_CS, ALIVE_ME),
    ("fmi3DeserializeFMUState", ALIVE_CS, ALIVE_ME),
    ("fmi3EnterInitializationMode", "instantiated", "instantiated"),
    ("fmi3ExitInitializationMode", "initializationMode", "initializationMode"),
    ("fmi3Terminate", "stepMode", "eventMode continuousTimeMode"),
    ("fmi3EnterEventMode", "-", "continuousTimeMode"),
    ("fmi3GetFloat64", VALUES_CS, VALUES_ME),
    ("fmi3GetInt32", VALUES_CS, VALUES_ME),
    ("fmi3GetBoolean", VALUES_CS, VALUES_ME),
    (
        "fmi3SetFloat64",
        "instantiated initializationMode stepMode",
        "instantiated initializationMode eventMode continuousTimeMode",
    ),
    ("fmi3SetInt32", "instantiated initializationMode stepMode", "instantiated initializationMode eventMode"),
    ("fmi3SetBoolean", "instantiated initializationMode stepMode", "instantiated initializationMode eventMode"),
    ("fmi3GetDirectionalDerivative", DERIVATIVES_CS, DERIVATIVES_ME),
    ("fmi3GetAdjointDerivative", DERIVATIVES_CS, DERIVATIVES_ME),
    ("fmi3ExitConfigurationMode", "-", "-"),
    ("fmi3UpdateDiscreteStates", "-", "eventMode"),
    ("fmi3EnterContinuousTimeMode", "-", "eventMode"),
    ("fmi3CompletedIntegratorStep", "-", "continuousTimeMode"),
    ("fmi3SetTime", "-", "eventMode continuousTimeMode"),
    ("fmi3GetContinuousStateDerivatives", "-", CONTINUOUS_ME),
    ("fmi3GetContinuousStates", "-", CONTINUOUS_ME),
    ("fmi3GetEventIndicators", "-", CONTINUOUS_ME),
    ("fmi3GetNominalsOfContinuousStates", "-", "initializationMode eventMode continuousTimeMode terminated"),
    ("fmi3GetNumberOfContinuousStates", "-", "instantiated eventMode"),
    ("fmi3EnterStepMode", "-", "-"),
    ("fmi3GetOutputDerivatives", "stepMode terminated", "-"),
];

type Call = fn(Handle) -> Fmi3Status;

fn calls() -> Vec<(&'static str, Call)> {
    // Harmless arguments: empty arrays, or locals of the right size.
    vec![
        (
            "fmi3SetDebugLogging",
            |c| fmi3!("fmi3SetDebugLogging": fn(Handle, u8, usize, *const *const c_char) -> Fmi3Status; c, 0, 0, null()),
        ),
        ("fmi3Reset", |c| fmi3!("fmi3Reset": fn(Handle) -> Fmi3Status; c)),
        ("fmi3GetFMUState", |c| {
            let mut st = null_mut();
            let s = fmi3!("fmi3GetFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; c, &mut st);
            fmi3!("fmi3FreeFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; c, &mut st);
            s
        }),
        ("fmi3SetFMUState", |c| {
            let mut st = null_mut();
            fmi3!("fmi3GetFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; c, &mut st);
            let s = fmi3!("fmi3SetFMUState": fn(Handle, *mut c_void) -> Fmi3Status; c, st);
            fmi3!("fmi3FreeFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; c, &mut st);
            s
        }),
        ("fmi3FreeFMUState", |c| {
            let mut st = null_mut();
            fmi3!("fmi3FreeFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; c, &mut st)
        }),
        ("fmi3SerializedFMUStateSize", |c| {
            let mut n = 0usize;
            fmi3!("fmi3SerializedFMUStateSize": fn(Handle, *mut c_void, *mut usize) -> Fmi3Status; c, null_mut(), &mut n)
        }),
        (
            "fmi3SerializeFMUState",
            |c| fmi3!("fmi3SerializeFMUState": fn(Handle, *mut c_void, *mut u8, usize) -> Fmi3Status; c, null_mut(), null_mut(), 0),
        ),
        ("fmi3DeserializeFMUState", |c| {
            let mut st = null_mut();
            fmi3!("fmi3DeserializeFMUState": fn(Handle, *const u8, usize, *mut *mut c_void) -> Fmi3Status; c, null(), 0, &mut st)
        }),
        (
            "fmi3EnterInitializationMode",
            |c| fmi3!("fmi3EnterInitializationMode": fn(Handle, u8, f64, f64, u8, f64) -> Fmi3Status; c, 0, 0.0, 0.0, 0, 0.0),
        ),
        ("fmi3ExitInitializationMode", |c| fmi3!("fmi3ExitInitializationMode": fn(Handle) -> Fmi3Status; c)),
        ("fmi3Terminate", |c| fmi3!("fmi3Terminate": fn(Handle) -> Fmi3Status; c)),
        ("fmi3EnterEventMode", |c| fmi3!("fmi3EnterEventMode": fn(Handle) -> Fmi3Status; c)),
        (
            "fmi3GetFloat64",
            |c| fmi3!("fmi3GetFloat64": fn(Handle, *const u32, usize, *mut f64, usize) -> Fmi3Status; c, null(), 0, null_mut(), 0),
        ),
        (
            "fmi3GetInt32",
            |c| fmi3!("fmi3GetInt32": fn(Handle, *const u32, usize, *mut i32, usize) -> Fmi3Status; c, null(), 0, null_mut(), 0),
        ),
        (
            "fmi3GetBoolean",
            |c| fmi3!("fmi3GetBoolean": fn(Handle, *const u32, usize, *mut u8, usize) -> Fmi3Status; c, null(), 0, null_mut(), 0),
        ),
        (
            "fmi3SetFloat64",
            |c| fmi3!("fmi3SetFloat64": fn(Handle, *const u32, usize, *const f64, usize) -> Fmi3Status; c, null(), 0, null(), 0),
        ),
        (
            "fmi3SetInt32",
            |c| fmi3!("fmi3SetInt32": fn(Handle, *const u32, usize, *const i32, usize) -> Fmi3Status; c, null(), 0, null(), 0),
        ),
        (
            "fmi3SetBoolean",
            |c| fmi3!("fmi3SetBoolean": fn(Handle, *const u32, usize, *const u8, usize) -> Fmi3Status; c, null(), 0, null(), 0),
        ),
        (
            "fmi3GetDirectionalDerivative",
            |c| fmi3!("fmi3GetDirectionalDerivative": fn(Handle, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> Fmi3Status; c, null(), 0, null(), 0, null(), 0, null_mut(), 0),
        ),
        (
            "fmi3GetAdjointDerivative",
            |c| fmi3!("fmi3GetAdjointDerivative": fn(Handle, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> Fmi3Status; c, null(), 0, null(), 0, null(), 0, null_mut(), 0),
        ),
        ("fmi3ExitConfigurationMode", |c| fmi3!("fmi3ExitConfigurationMode": fn(Handle) -> Fmi3Status; c)),
        ("fmi3UpdateDiscreteStates", |c| {
            let (mut a, mut b, mut d, mut e, mut f, mut t) = (0u8, 0u8, 0u8, 0u8, 0u8, 0.0);
            fmi3!("fmi3UpdateDiscreteStates": fn(Handle, *mut u8, *mut u8, *mut u8, *mut u8, *mut u8, *mut f64) -> Fmi3Status; c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut t)
        }),
        ("fmi3EnterContinuousTimeMode", |c| fmi3!("fmi3EnterContinuousTimeMode": fn(Handle) -> Fmi3Status; c)),
        ("fmi3CompletedIntegratorStep", |c| {
            let (mut a, mut b) = (0u8, 0u8);
            fmi3!("fmi3CompletedIntegratorStep": fn(Handle, u8, *mut u8, *mut u8) -> Fmi3Status; c, 1, &mut a, &mut b)
        }),
        ("fmi3SetTime", |c| fmi3!("fmi3SetTime": fn(Handle, f64) -> Fmi3Status; c, 0.0)),
        ("fmi3GetContinuousStateDerivatives", |c| {
            let mut x = [0.0; 12];
            fmi3!("fmi3GetContinuousStateDerivatives": fn(Handle, *mut f64, usize) -> Fmi3Status; c, x.as_mut_ptr(), 12)
        }),
        ("fmi3GetContinuousStates", |c| {
            let mut x = [0.0; 12];
            fmi3!("fmi3GetContinuousStates": fn(Handle, *mut f64, usize) -> Fmi3Status; c, x.as_mut_ptr(), 12)
        }),
        (
            "fmi3GetEventIndicators",
            |c| fmi3!("fmi3GetEventIndicators": fn(Handle, *mut f64, usize) -> Fmi3Status; c, null_mut(), 0),
        ),
        ("fmi3GetNominalsOfContinuousStates", |c| {
            let mut x = [0.0; 12];
            fmi3!("fmi3GetNominalsOfContinuousStates": fn(Handle, *mut f64, usize) -> Fmi3Status; c, x.as_mut_ptr(), 12)
        }),
        ("fmi3GetNumberOfContinuousStates", |c| {
            let mut n = 0usize;
            fmi3!("fmi3GetNumberOfContinuousStates": fn(Handle, *mut usize) -> Fmi3Status; c, &mut n)
        }),
        ("fmi3EnterStepMode", |c| fmi3!("fmi3EnterStepMode": fn(Handle) -> Fmi3Status; c)),
        (
            "fmi3GetOutputDerivatives",
            |c| fmi3!("fmi3GetOutputDerivatives": fn(Handle, *const u32, usize, *const i32, *mut f64, usize) -> Fmi3Status; c, null(), 0, null(), null_mut(), 0),
        ),
    ]
}

/// A fresh instance of the interface brought into `state` by the standard's own transitions.
fn in_state(model_exchange: bool, state: &str) -> Instance3 {
    let s = if model_exchange { Instance3::model_exchange(false) } else { Instance3::co_simulation(false) };
    let ok = |status: Fmi3Status| assert_eq!(status, Fmi3Status::Ok, "{state}: {}", s.last_message());
    if state == "instantiated" {
        return s;
    }
    ok(s.enter_initialization_mode(None, 0.0, None));
    if state == "initializationMode" {
        return s;
    }
    ok(s.exit_initialization_mode());
    match state {
        "stepMode" | "eventMode" => {}
        "continuousTimeMode" => ok(fmi3!("fmi3EnterContinuousTimeMode": fn(Handle) -> Fmi3Status; s.ptr)),
        "terminated" => ok(fmi3!("fmi3Terminate": fn(Handle) -> Fmi3Status; s.ptr)),
        _ => unreachable!(),
    }
    s
}

#[test]
fn every_function_in_every_state_follows_the_fmi3_state_machine() {
    let _instances = common::shared();
    let scenarios: Vec<(bool, &str)> =
        ALIVE_CS.split_whitespace().map(|s| (false, s)).chain(ALIVE_ME.split_whitespace().map(|s| (true, s))).collect();
    let (mut forbidden, mut allowed, mut failures) = (0, 0, vec![]);
    for (me, state) in scenarios {
        for (name, call) in calls() {
            let (_, cs_row, me_row) = ORACLE.iter().find(|(f, _, _)| *f == name).expect(name);
            let row = if me { me_row } else { cs_row };
            let expected = row.split_whitespace().any(|s| s == state);
            let s = in_state(me, state);
            let before = s.serialized_state().unwrap();
            let status = call(s.ptr);
            let message = s.last_message();
            let refused = status == Fmi3Status::Error && message.contains("Illegal call sequence");
            let interface = if me { "ME" } else { "CS" };
            if expected {
                allowed += 1;
                if refused {
                    failures
                        .push(format!("{interface} {name} in {state}: allowed by FMI 3.0.2, refused: \"{message}\""));
                }
            } else {
                forbidden += 1;
                if !refused {
                    failures
                        .push(format!("{interface} {name} in {state}: forbidden, answered {status:?} \"{message}\""));
                } else if s.serialized_state().unwrap() != before {
                    failures.push(format!("{interface} {name} in {state}: the refused call changed the instance"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} disagreements with FMI 3.0.2:\n{}", failures.len(), failures.join("\n"));
    eprintln!("{forbidden} forbidden and {allowed} allowed (function, state) pairs checked");
    assert!(forbidden > 100, "{forbidden}");
}

// ---- bad input ------------------------------------------------------------------------------

/// Instantiate Co-Simulation with the given arguments; (handle, messages).
fn instantiate_cs(name: &str, token: &str, event_mode_used: u8, n_intermediate: usize) -> (Handle, Vec<String>) {
    let sink = Instance3::new_sink();
    let (name, token) = (CString::new(name).unwrap(), CString::new(token).unwrap());
    let required = [0u32; 2];
    let ptr = fmi3!("fmi3InstantiateCoSimulation": fn(
        *const c_char, *const c_char, *const c_char, u8, u8, u8, u8, *const u32, usize,
        *mut c_void, Option<LogMessage>, *const c_void) -> Handle;
        name.as_ptr(), token.as_ptr(), null(), 0, 0, event_mode_used, 1, required.as_ptr(), n_intermediate,
        &*sink as *const Sink as *mut c_void, Some(collect), null());
    let messages = sink.messages.lock().unwrap().iter().map(|m| m.text.clone()).collect();
    (ptr, messages)
}

#[test]
fn instantiation_refusals_return_null_with_a_logged_reason() {
    let _instances = common::shared();
    let guid = variables::guid();
    for (name, token, event_mode, n_intermediate, expect) in [
        ("ok", "{00000000-0000-0000-0000-000000000000}", 0, 0, "instantiationToken"),
        ("   ", guid, 0, 0, "white space"),
        ("ok", guid, 1, 0, "hasEventMode = false"),
        ("ok", guid, 0, 2, "providesIntermediateUpdate = false"),
    ] {
        let (ptr, messages) = instantiate_cs(name, token, event_mode, n_intermediate);
        assert!(ptr.is_null(), "{name} {token} {event_mode} {n_intermediate}");
        assert!(messages.iter().any(|m| m.contains(expect)), "{expect}: {messages:?}");
    }
    let (ptr, messages) = instantiate_cs("ok", guid, 0, 0);
    assert!(!ptr.is_null() && messages.is_empty(), "{messages:?}");
    fmi3!("fmi3FreeInstance": fn(Handle); ptr);
    // Scheduled Execution is not offered: NULL, and logMessage says why.
    let sink = Instance3::new_sink();
    let name = CString::new("se").unwrap();
    let se = fmi3!("fmi3InstantiateScheduledExecution": fn(
        *const c_char, *const c_char, *const c_char, u8, u8, *mut c_void, Option<LogMessage>,
        *const c_void, *const c_void, *const c_void) -> Handle;
        name.as_ptr(), token().as_ptr(), null(), 0, 0, &*sink as *const Sink as *mut c_void, Some(collect),
        null(), null(), null());
    assert!(se.is_null());
    let messages = sink.messages.lock().unwrap();
    assert!(messages.iter().any(|m| m.status == 3 && m.text.contains("not Scheduled Execution")), "{messages:?}");
}

/// (what, the call on a running Co-Simulation instance, status expected, message fragment).
type Case = (&'static str, fn(&Instance3) -> Fmi3Status, Fmi3Status, &'static str);

fn cases() -> Vec<Case> {
    vec![
        (
            "nValues differs from nValueReferences",
            |s| {
                let (vr, mut v) = ([vr3("y1")], [0.0; 2]);
                fmi3!("fmi3GetFloat64": fn(Handle, *const u32, usize, *mut f64, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, v.as_mut_ptr(), 2)
            },
            Fmi3Status::Error,
            "scalar",
        ),
        ("Float64 getter on an Int32 variable", |s| s.get_f64(&["solver_method"]).0, Fmi3Status::Error, "not Float64"),
        (
            "Int32 getter on a UInt64 counter",
            |s| {
                let (vr, mut v) = ([vr3("solver_steps")], [0i32]);
                fmi3!("fmi3GetInt32": fn(Handle, *const u32, usize, *mut i32, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, v.as_mut_ptr(), 1)
            },
            Fmi3Status::Error,
            "UInt64",
        ),
        (
            "unknown value reference",
            |s| {
                let (vr, mut v) = ([999u32], [0.0]);
                fmi3!("fmi3GetFloat64": fn(Handle, *const u32, usize, *mut f64, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, v.as_mut_ptr(), 1)
            },
            Fmi3Status::Error,
            "unknown Float64 value reference 999",
        ),
        (
            "values is NULL",
            |s| {
                let vr = [vr3("y1")];
                fmi3!("fmi3GetFloat64": fn(Handle, *const u32, usize, *mut f64, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, null_mut(), 1)
            },
            Fmi3Status::Error,
            "null pointer",
        ),
        ("setting time", |s| s.set_f64(&["time"], &[1.0]), Fmi3Status::Error, "independent variable"),
        ("NaN input", |s| s.set_f64(&["omega0"], &[f64::NAN]), Fmi3Status::Error, "not finite"),
        (
            "a good value and a bad one: nothing stored",
            |s| s.set_f64(&["omega0", "M_ext"], &[300.0, f64::INFINITY]),
            Fmi3Status::Error,
            "not finite",
        ),
        (
            "fixed parameter after initialization",
            |s| s.set_f64(&["m1"], &[300.0]),
            Fmi3Status::Error,
            "before fmi3ExitInitializationMode",
        ),
        ("a calculated output", |s| s.set_f64(&["P_motor"], &[1.0]), Fmi3Status::Error, "calculated"),
        ("DoStep at the wrong time", |s| s.do_step(0.5, 1e-3).0, Fmi3Status::Error, "does not match"),
        ("DoStep with a negative step", |s| s.do_step(0.0, -1e-3).0, Fmi3Status::Error, "positive"),
        (
            "DoStep without lastSuccessfulTime",
            |s| {
                let mut f = [0u8; 3];
                let [a, b, c] = &mut f;
                fmi3!("fmi3DoStep": fn(Handle, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> Fmi3Status; s.ptr, 0.0, 1e-3, 0, a, b, c, null_mut())
            },
            Fmi3Status::Error,
            "lastSuccessfulTime",
        ),
        (
            "String variable",
            |s| {
                let (vr, mut v) = ([3u32], [null::<c_char>()]);
                fmi3!("fmi3GetString": fn(Handle, *const u32, usize, *mut *const c_char, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, v.as_mut_ptr(), 1)
            },
            Fmi3Status::Error,
            "no String variables",
        ),
        (
            "Clock",
            |s| {
                let (vr, mut v) = ([3u32], [0u8]);
                fmi3!("fmi3GetClock": fn(Handle, *const u32, usize, *mut u8) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, v.as_mut_ptr())
            },
            Fmi3Status::Error,
            "no Clock variables",
        ),
        (
            "directional derivative, nSeed wrong",
            |s| {
                let (u, k, seed, mut out) = ([vr3("y1_ddot")], [vr3("y1")], [1.0, 2.0], [0.0]);
                fmi3!("fmi3GetDirectionalDerivative": fn(Handle, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> Fmi3Status;
                s.ptr, u.as_ptr(), 1, k.as_ptr(), 1, seed.as_ptr(), 2, out.as_mut_ptr(), 1)
            },
            Fmi3Status::Error,
            "nSeed",
        ),
        (
            "adjoint derivative, a parameter as known after initialization",
            |s| {
                let (u, k, seed, mut out) = ([vr3("y1_ddot")], [vr3("m1")], [1.0], [0.0]);
                fmi3!("fmi3GetAdjointDerivative": fn(Handle, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> Fmi3Status;
                s.ptr, u.as_ptr(), 1, k.as_ptr(), 1, seed.as_ptr(), 1, out.as_mut_ptr(), 1)
            },
            Fmi3Status::Error,
            "Initialization Mode",
        ),
        (
            "output derivative of order 2",
            |s| {
                let (vr, order, mut v) = ([vr3("y1")], [2i32], [0.0]);
                fmi3!("fmi3GetOutputDerivatives": fn(Handle, *const u32, usize, *const i32, *mut f64, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, order.as_ptr(), v.as_mut_ptr(), 1)
            },
            Fmi3Status::Error,
            "only order 1",
        ),
        (
            "configuration mode",
            |s| fmi3!("fmi3EnterConfigurationMode": fn(Handle) -> Fmi3Status; s.ptr),
            Fmi3Status::Error,
            "no structural parameters",
        ),
        (
            "dependencies at run time",
            |s| {
                let mut n = 0usize;
                fmi3!("fmi3GetNumberOfVariableDependencies": fn(Handle, u32, *mut usize) -> Fmi3Status; s.ptr, vr3("y1"), &mut n)
            },
            Fmi3Status::Error,
            "ModelStructure",
        ),
        (
            "unknown log category",
            |s| {
                let cat = CString::new("logEverything").unwrap();
                let cats = [cat.as_ptr()];
                fmi3!("fmi3SetDebugLogging": fn(Handle, u8, usize, *const *const c_char) -> Fmi3Status; s.ptr, 1, 1, cats.as_ptr())
            },
            Fmi3Status::Error,
            "unknown log category",
        ),
    ]
}

#[test]
fn catalogue_of_bad_input_is_refused_with_a_reason_and_changes_nothing() {
    let _instances = common::shared();
    let mut failures = vec![];
    for (what, call, expected, fragment) in cases() {
        let s = Instance3::co_simulation(false).initialized(&[]);
        s.advance(0.0, 0.01, 1e-3);
        let before = s.serialized_state().unwrap();
        let status = call(&s);
        let messages = s.messages();
        let logged = messages.iter().any(|m| m.text.contains(fragment) && m.status == expected as i32);
        if status != expected || !logged {
            failures.push(format!("{what}: {status:?}, messages {messages:?}"));
        } else if s.serialized_state().unwrap() != before {
            failures.push(format!("{what}: the refused call changed the instance"));
        }
        // And the instance goes on.
        if s.do_step(0.01, 1e-3).0 != Fmi3Status::Ok {
            failures.push(format!("{what}: the instance cannot step afterwards: {}", s.last_message()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_stop_time_is_an_error_a_failed_step_is_a_discard_that_leaves_the_fmu_as_it_was() {
    let _instances = common::shared();
    // FMI 3.0.2 section 2.3.2: computing past stopTime is fmi3Error.
    let s = Instance3::co_simulation(false);
    assert_eq!(s.enter_initialization_mode(None, 0.0, Some(0.01)), Fmi3Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi3Status::Ok);
    assert_eq!(s.do_step(0.0, 0.02).0, Fmi3Status::Error);
    assert!(s.last_message().contains("stop time"), "{}", s.last_message());
    assert_eq!(s.do_step(0.0, 0.01).0, Fmi3Status::Ok);
    // A shaft speed whose square overflows: the stepper cannot take a step. FMI 3.0.2 sections
    // 2.2.3 and 4.2.1: fmi3Discard, "the FMU is in the same state as before the call".
    let s = Instance3::co_simulation(false).initialized(&[("phi2_dot", 1e100)]);
    let before = s.serialized_state().unwrap();
    let (status, last, flags) = s.do_step(0.0, 1e-3);
    assert_eq!(status, Fmi3Status::Discard, "{}", s.last_message());
    assert!(s.last_message().contains("as before the call"), "{}", s.last_message());
    assert_eq!(last, 0.0);
    assert_eq!(flags, [0, 0, 0]);
    assert_eq!(s.serialized_state().unwrap(), before);
    // Still in Step Mode: values can be read and the importer may try again.
    assert_eq!(s.get(&["phi2_dot"]), vec![1e100]);
    assert_eq!(s.do_step(0.0, 1e-4).0, Fmi3Status::Discard);
}

#[test]
fn model_exchange_rejects_non_finite_states_with_discard_and_wrong_lengths_with_error() {
    let _instances = common::shared();
    let s = in_state(true, "continuousTimeMode");
    let before = s.serialized_state().unwrap();
    let mut x = [0.0; 12];
    x[3] = f64::NAN;
    let status = fmi3!("fmi3SetContinuousStates": fn(Handle, *const f64, usize) -> Fmi3Status; s.ptr, x.as_ptr(), 12);
    // FMI 3.0.2 section 3.2.1: "fmi3Discard should be returned if the FMU rejects any of the state values".
    assert_eq!(status, Fmi3Status::Discard);
    assert_eq!(s.serialized_state().unwrap(), before);
    let status = fmi3!("fmi3SetContinuousStates": fn(Handle, *const f64, usize) -> Fmi3Status; s.ptr, x.as_ptr(), 11);
    assert_eq!(status, Fmi3Status::Error);
    assert!(s.last_message().contains("12 continuous states"), "{}", s.last_message());
    let mut z = [0.0];
    let status = fmi3!("fmi3GetEventIndicators": fn(Handle, *mut f64, usize) -> Fmi3Status; s.ptr, z.as_mut_ptr(), 1);
    assert_eq!(status, Fmi3Status::Error);
    assert_eq!(s.serialized_state().unwrap(), before);
}

#[test]
fn booleans_are_bytes_and_counters_are_uint64() {
    let _instances = common::shared();
    let s = Instance3::co_simulation(false);
    // A C bool other than 0 or 1 (undefined in C, possible through a cast) is read as true.
    let vr = [vr3("exact_kinematics")];
    let status = fmi3!("fmi3SetBoolean": fn(Handle, *const u32, usize, *const u8, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, [2u8].as_ptr(), 1);
    assert_eq!(status, Fmi3Status::Ok);
    let mut b = [9u8];
    let status = fmi3!("fmi3GetBoolean": fn(Handle, *const u32, usize, *mut u8, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, b.as_mut_ptr(), 1);
    assert_eq!((status, b), (Fmi3Status::Ok, [1u8]));
    let s = s.initialized(&[]);
    s.advance(0.0, 0.05, 1e-2);
    let (vrs, mut counts) = ([vr3("solver_steps"), vr3("solver_rhs_evaluations")], [0u64; 2]);
    let status = fmi3!("fmi3GetUInt64": fn(Handle, *const u32, usize, *mut u64, usize) -> Fmi3Status; s.ptr, vrs.as_ptr(), 2, counts.as_mut_ptr(), 2);
    assert_eq!(status, Fmi3Status::Ok);
    // Each Rosenbrock step of Rodas5P evaluates f eight times (its stage count; the Jacobian
    // is exact, so it costs no f evaluations).
    assert!(counts[0] > 0 && counts[1] >= 8 * counts[0], "{counts:?}");
    let (vr, mut method) = ([vr3("solver_method")], [7i32]);
    let status = fmi3!("fmi3GetInt32": fn(Handle, *const u32, usize, *mut i32, usize) -> Fmi3Status; s.ptr, vr.as_ptr(), 1, method.as_mut_ptr(), 1);
    assert_eq!((status, method), (Fmi3Status::Ok, [0]));
}

#[test]
fn calls_on_a_freed_or_foreign_pointer_are_errors() {
    // Alone in this binary: it calls functions on a freed pointer (see `common::exclusive`).
    let _instances = common::exclusive();
    let s = Instance3::co_simulation(false);
    let dangling = s.ptr;
    drop(s);
    assert_eq!(fmi3!("fmi3Reset": fn(Handle) -> Fmi3Status; dangling), Fmi3Status::Error);
    let mut local = 0u64;
    assert_eq!(fmi3!("fmi3Terminate": fn(Handle) -> Fmi3Status; &mut local as *mut u64 as Handle), Fmi3Status::Error);
    // Freeing twice, or NULL, is ignored (FMI 3.0.2 section 2.3.1).
    fmi3!("fmi3FreeInstance": fn(Handle); dangling);
    fmi3!("fmi3FreeInstance": fn(Handle); null_mut());
}

// ---- FMU state -------------------------------------------------------------------------------

const COMPARED: [&str; 8] = ["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot", "M", "y1_ddot"];

#[test]
fn serialized_state_restores_in_a_fresh_instance_and_continues_bit_for_bit() {
    let _instances = common::shared();
    let h = 1e-3;
    // The uninterrupted run takes the same communication points (0.2 + k h, not k h).
    let whole = Instance3::co_simulation(false).initialized(&[]);
    whole.advance(0.0, 0.2, h);
    whole.advance(0.2, 0.4, h);
    let first = Instance3::co_simulation(false).initialized(&[]);
    first.advance(0.0, 0.2, h);
    let bytes = first.serialized_state().unwrap();
    drop(first);
    let second = Instance3::co_simulation(false).initialized(&[]);
    assert_eq!(second.restore(&bytes), Fmi3Status::Ok, "{}", second.last_message());
    assert_eq!(second.get(&["time"]), vec![0.2]);
    second.advance(0.2, 0.4, h);
    assert_eq!(second.get(&COMPARED), whole.get(&COMPARED));
    assert_eq!(second.get(&["time"]), whole.get(&["time"]));
}

#[test]
fn a_state_saved_through_fmi2_restores_through_fmi3_with_the_same_byte_layout() {
    let _instances = common::shared();
    let h = 1e-3;
    let fmi2 = common::initialized(&[], None);
    common::advance(&fmi2, 0.0, 0.1, h);
    let bytes = fmi2.serialized_state().unwrap();
    common::advance(&fmi2, 0.1, 0.2, h);
    let fmi3 = Instance3::co_simulation(false).initialized(&[]);
    assert_eq!(fmi3.restore(&bytes), Fmi3Status::Ok, "{}", fmi3.last_message());
    fmi3.advance(0.1, 0.2, h);
    assert_eq!(fmi3.get(&COMPARED), common::get(&fmi2, &COMPARED));
    // A state FMI 3.0 does not have (FMI 2.0's Step Failed) is refused, with the reason.
    let failed = Slave::instantiate(common::library(), "failed", variables::guid(), false).unwrap();
    assert_eq!(failed.set_real(&[common::vr("phi2_dot")], &[1e100]), Fmi2Status::Ok);
    assert_eq!(failed.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(failed.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(failed.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(failed.do_step(0.0, 1e-3), Fmi2Status::Discard);
    let before = fmi3.serialized_state().unwrap();
    assert_eq!(fmi3.restore(&failed.serialized_state().unwrap()), Fmi3Status::Error);
    assert!(fmi3.last_message().contains("StepFailed"), "{}", fmi3.last_message());
    assert_eq!(fmi3.serialized_state().unwrap(), before);
}

// ---- partial derivatives and output derivatives ----------------------------------------------

/// The value references of the states and of their derivatives, in the order of the state vector.
fn states_and_derivatives() -> (Vec<u32>, Vec<u32>) {
    let vars = variables::variables();
    (0..vibtable::model::N_STATES)
        .map(|i| {
            let state = vars.iter().find(|v| matches!(v.binding, variables::Binding::State(j) if j == i)).unwrap();
            let der =
                vars.iter().find(|v| variables::same_binding(&variables::derivative_of_state(i), &v.binding)).unwrap();
            (state.vr, der.vr)
        })
        .unzip()
}

#[test]
fn directional_and_adjoint_derivatives_match_central_differences_of_the_derivatives() {
    let _instances = common::shared();
    let s = in_state(true, "continuousTimeMode");
    let n = vibtable::model::N_STATES;
    // A state away from rest: shaft turning, pendulum swung, table displaced, flux built up.
    let x0: Vec<f64> = [2e-4, -3e-4, 1e-3, 0.7, 0.3, 0.01, -0.02, 0.05, 250.0, 4.0, 0.8, -0.3][..n].to_vec();
    let set = |x: &[f64]| {
        assert_eq!(
            fmi3!("fmi3SetContinuousStates": fn(Handle, *const f64, usize) -> Fmi3Status; s.ptr, x.as_ptr(), n),
            Fmi3Status::Ok
        );
    };
    let derivatives = || {
        let mut dx = vec![0.0; n];
        assert_eq!(
            fmi3!("fmi3GetContinuousStateDerivatives": fn(Handle, *mut f64, usize) -> Fmi3Status; s.ptr, dx.as_mut_ptr(), n),
            Fmi3Status::Ok
        );
        dx
    };
    let mut nominals = vec![0.0; n];
    fmi3!("fmi3GetNominalsOfContinuousStates": fn(Handle, *mut f64, usize) -> Fmi3Status; s.ptr, nominals.as_mut_ptr(), n);
    // The Jacobian by central differences of fmi3GetContinuousStateDerivatives (a different
    // function and a different method): column j with step 1e-5 of state j's nominal.
    let mut fd = vec![vec![0.0; n]; n];
    for j in 0..n {
        let d = 1e-5 * nominals[j];
        let (mut plus, mut minus) = (x0.clone(), x0.clone());
        plus[j] += d;
        minus[j] -= d;
        set(&plus);
        let fp = derivatives();
        set(&minus);
        let fm = derivatives();
        for i in 0..n {
            fd[i][j] = (fp[i] - fm[i]) / (2.0 * d);
        }
    }
    set(&x0);
    let (states, ders) = states_and_derivatives();
    let mut worst = 0.0f64;
    for j in 0..n {
        let mut column = vec![0.0; n];
        let status = fmi3!("fmi3GetDirectionalDerivative": fn(Handle, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> Fmi3Status;
            s.ptr, ders.as_ptr(), n, states[j..].as_ptr(), 1, [1.0].as_ptr(), 1, column.as_mut_ptr(), n);
        assert_eq!(status, Fmi3Status::Ok, "{}", s.last_message());
        for i in 0..n {
            let scale = fd[i].iter().map(|v| v.abs()).fold(1e-12, f64::max);
            worst = worst.max((column[i] - fd[i][j]).abs() / scale);
        }
    }
    for i in 0..n {
        let mut row = vec![0.0; n];
        let status = fmi3!("fmi3GetAdjointDerivative": fn(Handle, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> Fmi3Status;
            s.ptr, ders[i..].as_ptr(), 1, states.as_ptr(), n, [1.0].as_ptr(), 1, row.as_mut_ptr(), n);
        assert_eq!(status, Fmi3Status::Ok, "{}", s.last_message());
        let scale = fd[i].iter().map(|v| v.abs()).fold(1e-12, f64::max);
        for j in 0..n {
            worst = worst.max((row[j] - fd[i][j]).abs() / scale);
        }
    }
    eprintln!("largest difference to central differences, relative to the row's largest entry: {worst:.1e}");
    // Central differences at 1e-5 of the nominal: truncation ~1e-10 relative, round-off ~1e-11 / 1e-5.
    assert!(worst < 1e-5, "{worst}");
}

#[test]
fn output_derivatives_are_the_time_derivatives_of_the_outputs() {
    let _instances = common::shared();
    let s = Instance3::co_simulation(false).initialized(&[]);
    s.advance(0.0, 0.3, 1e-3);
    // d phi2/dt = phi2_dot and d y1/dt = y1_dot: the closed form of a state's derivative.
    let vrs = [vr3("phi2"), vr3("y1")];
    let (orders, mut values) = ([1i32, 1], [0.0; 2]);
    let status = fmi3!("fmi3GetOutputDerivatives": fn(Handle, *const u32, usize, *const i32, *mut f64, usize) -> Fmi3Status;
        s.ptr, vrs.as_ptr(), 2, orders.as_ptr(), values.as_mut_ptr(), 2);
    assert_eq!(status, Fmi3Status::Ok, "{}", s.last_message());
    assert_eq!(values.to_vec(), s.get(&["phi2_dot", "y1_dot"]));
}

#[test]
fn log_messages_reach_log_message_with_their_categories() {
    let _instances = common::shared();
    let s = Instance3::co_simulation(true).initialized(&[]);
    let cat = CString::new("logSolver").unwrap();
    let cats = [cat.as_ptr()];
    assert_eq!(
        fmi3!("fmi3SetDebugLogging": fn(Handle, u8, usize, *const *const c_char) -> Fmi3Status; s.ptr, 0, 0, null()),
        Fmi3Status::Ok
    );
    assert_eq!(
        fmi3!("fmi3SetDebugLogging": fn(Handle, u8, usize, *const *const c_char) -> Fmi3Status; s.ptr, 1, 1, cats.as_ptr()),
        Fmi3Status::Ok
    );
    // (The first call is itself logged under logCalls before it switches the categories off.)
    s.sink.messages.lock().unwrap().clear();
    s.advance(0.0, 0.01, 1e-2);
    let m = s.messages();
    assert!(m.iter().any(|m| m.category == "logSolver" && m.status == 0 && m.text.contains("f evaluations")), "{m:?}");
    assert!(!m.iter().any(|m| m.category == "logCalls"), "logCalls is off: {m:?}");
    // A refusal is always reported, with fmi3Error's number and its category; '%' arrives as is
    // (FMI 3.0's logMessage is not printf-like).
    assert_eq!(s.set_f64(&["omega0"], &[f64::NAN]), Fmi3Status::Error);
    let last = s.messages().pop().unwrap();
    assert_eq!((last.status, last.category.as_str()), (3, "logStatusError"));
    assert!(last.text.starts_with("fmi3SetFloat64: "), "{}", last.text);
}
