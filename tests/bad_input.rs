//! The catalogue of bad input, through the C ABI: each case names the call, the status the FMU
//! must answer, a piece of the message it must log, and checks afterwards that the instance is
//! still usable (or, for refused instantiations, that none was made).

mod common;

use common::importer::{callbacks, LogSink, Slave};
use common::*;
use std::ffi::{c_int, CString};
use std::ptr::{null, null_mut};
use vibtable::fmi2::types::*;
use vibtable::table::variables::guid;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Stage {
    Instantiated,
    Initialized,
    Terminated,
}

struct Case {
    name: &'static str,
    stage: Stage,
    expect: Fmi2Status,
    message: &'static str,
    call: Box<dyn Fn(&Slave) -> Fmi2Status>,
}

fn case(
    name: &'static str,
    stage: Stage,
    expect: Fmi2Status,
    message: &'static str,
    call: impl Fn(&Slave) -> Fmi2Status + 'static,
) -> Case {
    Case { name, stage, expect, message, call: Box::new(call) }
}

fn prepared(stage: Stage) -> Slave<'static> {
    let s = slave();
    if stage != Stage::Instantiated {
        assert_eq!(s.setup_experiment(None, 0.0, Some(10.0)), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.do_step(0.0, 0.01), Fmi2Status::Ok);
    }
    if stage == Stage::Initialized {
        // A ramp set for the next step: a refused call must not clear it (issue 10, item 3).
        // SAFETY: live instance, one element each.
        let status = unsafe { (fns().set_real_input_derivatives)(s.component, &vr("omega0"), 1, &1, &0.5) };
        assert_eq!(status, Fmi2Status::Ok);
    }
    if stage == Stage::Terminated {
        assert_eq!(s.terminate(), Fmi2Status::Ok);
    }
    s
}

/// The instance answers a legal call of its stage normally after the refused one.
fn still_usable(s: &Slave, stage: Stage) -> bool {
    match stage {
        Stage::Instantiated => {
            s.setup_experiment(None, 0.0, None) == Fmi2Status::Ok
                && s.enter_initialization_mode() == Fmi2Status::Ok
                && s.exit_initialization_mode() == Fmi2Status::Ok
                && s.do_step(0.0, 0.01) == Fmi2Status::Ok
        }
        Stage::Initialized => get(s, &["phi2_dot"])[0].is_finite() && s.do_step(0.01, 0.01) == Fmi2Status::Ok,
        Stage::Terminated => s.reset() == Fmi2Status::Ok,
    }
}

fn fns() -> &'static common::importer::Functions {
    &library().fns
}

/// A Model Exchange instance in continuous-time mode.
fn me_instance() -> (Fmi2Component, Box<LogSink>) {
    let sink = Box::new(LogSink { messages: Default::default(), echo: false });
    let cb = callbacks(&sink);
    let name = CString::new("me").unwrap();
    let guid = CString::new(guid()).unwrap();
    // SAFETY: valid strings and callbacks; the sink outlives the instance (returned with it).
    unsafe {
        let c = (fns().instantiate)(name.as_ptr(), FMI2_MODEL_EXCHANGE, guid.as_ptr(), null(), &cb, 0, 0);
        assert!(!c.is_null());
        assert_eq!((fns().setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!((fns().enter_initialization_mode)(c), Fmi2Status::Ok);
        assert_eq!((fns().exit_initialization_mode)(c), Fmi2Status::Ok);
        assert_eq!((fns().enter_continuous_time_mode)(c), Fmi2Status::Ok);
        (c, sink)
    }
}

#[test]
fn model_exchange_bad_input_is_refused_and_the_instance_goes_on() {
    let _instances = common::shared();
    let (c, sink) = me_instance();
    let last = || sink.messages.lock().unwrap().last().map(|m| m.text.clone()).unwrap_or_default();
    // SAFETY: a live ME instance and arrays of the stated sizes.
    unsafe {
        let x = [0.0; 12];
        assert_eq!((fns().set_continuous_states)(c, x.as_ptr(), 11), Fmi2Status::Error);
        assert!(last().contains("nx = 11"), "{}", last());
        let bad = [f64::NAN; 12];
        assert_eq!((fns().set_continuous_states)(c, bad.as_ptr(), 12), Fmi2Status::Error);
        assert!(last().contains("not finite"));
        assert_eq!((fns().set_continuous_states)(c, null(), 12), Fmi2Status::Error);
        let mut ind = [0.0; 1];
        assert_eq!((fns().get_event_indicators)(c, ind.as_mut_ptr(), 1), Fmi2Status::Error);
        assert!(last().contains("no event indicators"));
        assert_eq!((fns().set_time)(c, f64::NAN), Fmi2Status::Error);
        assert_eq!((fns().do_step)(c, 0.0, 1e-3, 0), Fmi2Status::Error);
        assert!(last().contains("Illegal call sequence"));
        // Still usable: derivatives at rest are the motor's flux build-up.
        let mut dx = [0.0; 12];
        assert_eq!((fns().get_derivatives)(c, dx.as_mut_ptr(), 12), Fmi2Status::Ok);
        assert!((dx[10] - 1.0 / 0.0072).abs() < 1e-9);
        (fns().free_instance)(c);
    }
}

fn cases() -> Vec<Case> {
    use Fmi2Status::{Discard, Error};
    use Stage::*;
    let real = |name: &str| vr(name);
    let mut v = vec![
        // ---- null pointers
        case("GetReal vr null", Initialized, Error, "null pointer", |s| unsafe {
            let mut x = 0.0;
            (fns().get_real)(s.component, null(), 1, &mut x)
        }),
        case("GetReal value null", Initialized, Error, "null pointer", move |s| unsafe {
            (fns().get_real)(s.component, &0, 1, null_mut())
        }),
        case("SetReal vr null", Instantiated, Error, "null pointer", |s| unsafe {
            (fns().set_real)(s.component, null(), 1, &1.0)
        }),
        case("SetReal value null", Instantiated, Error, "null pointer", |s| unsafe {
            (fns().set_real)(s.component, &0, 1, null())
        }),
        case("GetInteger value null", Initialized, Error, "null pointer", |s| unsafe {
            (fns().get_integer)(s.component, &0, 1, null_mut())
        }),
        case("SetInteger vr null", Instantiated, Error, "null pointer", |s| unsafe {
            (fns().set_integer)(s.component, null(), 1, &0)
        }),
        case("GetBoolean vr null", Initialized, Error, "null pointer", |s| unsafe {
            let mut b: c_int = 0;
            (fns().get_boolean)(s.component, null(), 1, &mut b)
        }),
        case("SetBoolean value null", Instantiated, Error, "null pointer", |s| unsafe {
            (fns().set_boolean)(s.component, &0, 1, null())
        }),
        case("GetString value null", Initialized, Error, "null pointer", |s| unsafe {
            (fns().get_string)(s.component, &0, 1, null_mut())
        }),
        case("SetDebugLogging categories null", Instantiated, Error, "null pointer", |s| unsafe {
            (fns().set_debug_logging)(s.component, 1, 2, null())
        }),
        case("GetFMUstate slot null", Initialized, Error, "null pointer", |s| unsafe {
            (fns().get_fmu_state)(s.component, null_mut())
        }),
        case("SetFMUstate null", Initialized, Error, "null pointer", |s| unsafe {
            (fns().set_fmu_state)(s.component, null_mut())
        }),
        case("SerializedFMUstateSize size null", Initialized, Error, "null pointer", |s| unsafe {
            let mut st = null_mut();
            (fns().get_fmu_state)(s.component, &mut st);
            let status = (fns().serialized_fmu_state_size)(s.component, st, null_mut());
            (fns().free_fmu_state)(s.component, &mut st);
            status
        }),
        case("GetRealStatus value null", Initialized, Error, "null pointer", |s| unsafe {
            (fns().get_real_status)(s.component, FMI2_LAST_SUCCESSFUL_TIME, null_mut())
        }),
        case("SetRealInputDerivatives order null", Initialized, Error, "null pointer", move |s| unsafe {
            (fns().set_real_input_derivatives)(s.component, &vr("omega0"), 1, null(), &1.0)
        }),
        // ---- unknown value references
        case("GetReal unknown vr", Initialized, Error, "unknown Real value reference 4000", |s| {
            s.get_real(&[4000], &mut [0.0])
        }),
        case("SetReal unknown vr", Instantiated, Error, "unknown Real value reference", |s| {
            s.set_real(&[u32::MAX], &[1.0])
        }),
        case("GetInteger unknown vr", Initialized, Error, "unknown Integer value reference", |s| {
            s.get_integer(&[999], &mut [0])
        }),
        // Value references are unique across types (issue 24): a Real's number is no Integer.
        case("GetInteger with a Real's vr", Initialized, Error, "is y1 of type Real, not Integer", move |s| {
            s.get_integer(&[real("y1")], &mut [0])
        }),
        case("GetBoolean unknown vr", Initialized, Error, "unknown Boolean value reference", |s| {
            s.get_boolean(&[99], &mut [0])
        }),
        case("SetBoolean unknown vr", Instantiated, Error, "unknown Boolean value reference", |s| {
            s.set_boolean(&[999], &[true])
        }),
        case("GetString any vr", Initialized, Error, "no String variables", |s| unsafe {
            let mut p: Fmi2String = null();
            (fns().get_string)(s.component, &0, 1, &mut p)
        }),
        case("SetString any vr", Instantiated, Error, "no String variables", |s| unsafe {
            let text = CString::new("x").unwrap();
            (fns().set_string)(s.component, &0, 1, &text.as_ptr())
        }),
        // ---- non-finite values
        case("SetReal NaN parameter", Instantiated, Error, "not finite", move |s| {
            s.set_real(&[real("cx")], &[f64::NAN])
        }),
        case("SetReal +inf input", Initialized, Error, "not finite", move |s| {
            s.set_real(&[real("omega0")], &[f64::INFINITY])
        }),
        case("SetReal -inf start value", Instantiated, Error, "not finite", move |s| {
            s.set_real(&[real("y1")], &[f64::NEG_INFINITY])
        }),
        case("input derivative NaN", Initialized, Error, "not finite", move |s| unsafe {
            (fns().set_real_input_derivatives)(s.component, &vr("omega0"), 1, &1, &f64::NAN)
        }),
        // The foundation's motion (model-notes 3b) is checked like every input.
        case("SetReal NaN base displacement", Initialized, Error, "not finite", move |s| {
            s.set_real(&[real("y_found")], &[f64::NAN])
        }),
        case("SetReal -inf base rate before initialization", Instantiated, Error, "not finite", move |s| {
            s.set_real(&[real("phi_found_dot")], &[f64::NEG_INFINITY])
        }),
        case("base input derivative +inf", Initialized, Error, "not finite", move |s| unsafe {
            (fns().set_real_input_derivatives)(s.component, &vr("x_found"), 1, &1, &f64::INFINITY)
        }),
        // ---- out-of-range and physically impossible parameters
        case("m1 = 0", Instantiated, Error, "m1 = 0 is outside", move |s| s.set_real(&[real("m1")], &[0.0])),
        case("m3 negative", Instantiated, Error, "m3 = -5", move |s| s.set_real(&[real("m3")], &[-5.0])),
        case("cy negative", Instantiated, Error, "cy = -1", move |s| s.set_real(&[real("cy")], &[-1.0])),
        case("J2 = 0", Instantiated, Error, "J2 = 0", move |s| s.set_real(&[real("J2")], &[0.0])),
        case("T_D = 0", Instantiated, Error, "T_D = 0", move |s| s.set_real(&[real("T_D")], &[0.0])),
        case("s_k negative", Instantiated, Error, "s_k = -0.4", move |s| s.set_real(&[real("s_k")], &[-0.4])),
        case("k_load above 1", Instantiated, Error, "k_load = 1.5", move |s| s.set_real(&[real("k_load")], &[1.5])),
        case("omega0 = 0", Initialized, Error, "omega0 = 0", move |s| s.set_real(&[real("omega0")], &[0.0])),
        case("omega0 negative", Instantiated, Error, "omega0 = -314", move |s| {
            s.set_real(&[real("omega0")], &[-314.0])
        }),
        case("u_supply negative", Initialized, Error, "u_supply = -1", move |s| {
            s.set_real(&[real("u_supply")], &[-1.0])
        }),
        // model-notes 4b: psi = u_supply omega_nom/omega0; beyond twice rated flux the
        // unsaturated motor model means nothing (src/model/motor.rs, MAX_FLUX_RATIO).
        case("omega0 far below rated at full voltage", Initialized, Error, "psi = ", move |s| {
            s.set_real(&[real("omega0")], &[150.0])
        }),
        case("u_supply 2.5 at rated frequency", Initialized, Error, "beyond 2 times rated flux", move |s| {
            s.set_real(&[real("u_supply")], &[2.5])
        }),
        case("tolerance 0", Instantiated, Error, "tolerance = 0", move |s| s.set_real(&[real("tolerance")], &[0.0])),
        case("solver_method 5", Instantiated, Error, "solver_method = 5", move |s| {
            s.set_integer(&[vr("solver_method")], &[5])
        }),
        case("second value bad: nothing stored", Instantiated, Error, "m2 = -1", move |s| {
            let status = s.set_real(&[real("m1"), real("m2")], &[350.0, -1.0]);
            assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
            assert_eq!(get(s, &["m1"])[0], 293.0, "m1 must not change when the call is refused");
            // Back to Instantiated for the usability check.
            assert_eq!(s.reset(), Fmi2Status::Ok);
            status
        }),
        // ---- fixed values after initialization, calculated values
        case("fixed parameter after init", Initialized, Error, "can only be set before", move |s| {
            s.set_real(&[real("m1")], &[300.0])
        }),
        case("start value after init", Initialized, Error, "can only be set before", move |s| {
            s.set_real(&[real("x1")], &[1e-3])
        }),
        case("Boolean parameter after init", Initialized, Error, "can only be set before", |s| {
            s.set_boolean(&[vr("external_torque")], &[true])
        }),
        case("calculated output", Instantiated, Error, "calculated by the FMU", move |s| {
            s.set_real(&[real("M")], &[1.0])
        }),
        // ---- bad steps
        case("DoStep h = 0", Initialized, Error, "communicationStepSize = 0", |s| s.do_step(0.01, 0.0)),
        case("DoStep h < 0", Initialized, Error, "communicationStepSize = -0.01", |s| s.do_step(0.01, -0.01)),
        case("DoStep h NaN", Initialized, Error, "communicationStepSize = NaN", |s| s.do_step(0.01, f64::NAN)),
        case("DoStep h inf", Initialized, Error, "communicationStepSize = inf", |s| s.do_step(0.01, f64::INFINITY)),
        case("DoStep wrong point", Initialized, Error, "does not match", |s| s.do_step(0.5, 0.01)),
        case("DoStep point NaN", Initialized, Error, "does not match", |s| s.do_step(f64::NAN, 0.01)),
        case("DoStep past stop time", Initialized, Error, "stop time", |s| s.do_step(0.01, 20.0)),
        // ---- setup
        case("negative tolerance", Instantiated, Error, "is outside [1e-14, 0.1]", |s| {
            s.setup_experiment(Some(-1e-6), 0.0, None)
        }),
        case("stop before start", Instantiated, Error, "stopTime = 1", |s| s.setup_experiment(None, 2.0, Some(1.0))),
        case("start NaN", Instantiated, Error, "startTime = NaN", |s| s.setup_experiment(None, f64::NAN, None)),
        case("unknown log category", Instantiated, Error, "unknown log category", |s| unsafe {
            let cat = CString::new("logEverything").unwrap();
            (fns().set_debug_logging)(s.component, 1, 1, &cat.as_ptr())
        }),
        // ---- call sequence
        case("DoStep before init", Instantiated, Error, "Illegal call sequence", |s| s.do_step(0.0, 0.01)),
        case("GetReal when instantiated", Instantiated, Error, "Illegal call sequence", move |s| {
            s.get_real(&[real("x1")], &mut [0.0])
        }),
        case("SetupExperiment after init", Initialized, Error, "Illegal call sequence", |s| {
            s.setup_experiment(None, 0.0, None)
        }),
        case("EnterInitializationMode twice", Initialized, Error, "Illegal call sequence", |s| {
            s.enter_initialization_mode()
        }),
        case("ExitInitializationMode when instantiated", Instantiated, Error, "Illegal call sequence", |s| {
            s.exit_initialization_mode()
        }),
        case("Terminate twice", Terminated, Error, "Illegal call sequence", |s| s.terminate()),
        case("DoStep after Terminate", Terminated, Error, "Illegal call sequence", |s| s.do_step(0.01, 0.01)),
        case("SetReal input after Terminate", Terminated, Error, "Illegal call sequence", move |s| {
            s.set_real(&[real("omega0")], &[300.0])
        }),
        case("CancelStep", Initialized, Error, "Illegal call sequence", |s| unsafe {
            (fns().cancel_step)(s.component)
        }),
        case(
            "GetRealOutputDerivatives when instantiated",
            Instantiated,
            Error,
            "Illegal call sequence",
            move |s| unsafe {
                let mut x = 0.0;
                (fns().get_real_output_derivatives)(s.component, &vr("y1"), 1, &1, &mut x)
            },
        ),
        case("GetStatus(fmi2DoStepStatus)", Initialized, Discard, "not available", |s| unsafe {
            let mut st: c_int = 0;
            (fns().get_status)(s.component, FMI2_DO_STEP_STATUS, &mut st)
        }),
        case("GetStringStatus(fmi2PendingStatus)", Initialized, Discard, "not available", |s| unsafe {
            let mut p: Fmi2String = null();
            (fns().get_string_status)(s.component, FMI2_PENDING_STATUS, &mut p)
        }),
        // ---- input derivatives
        case("input derivative of order 2", Initialized, Error, "only order 1", move |s| unsafe {
            (fns().set_real_input_derivatives)(s.component, &vr("omega0"), 1, &2, &1.0)
        }),
        case("input derivative of a parameter", Initialized, Error, "is not an input", move |s| unsafe {
            (fns().set_real_input_derivatives)(s.component, &vr("cx"), 1, &1, &1.0)
        }),
        // ---- FMU states
        case("SetFMUstate foreign pointer", Initialized, Error, "not a live state of this FMU", |s| unsafe {
            let mut foreign = [0u64; 512];
            (fns().set_fmu_state)(s.component, foreign.as_mut_ptr() as Fmi2FmuState)
        }),
        case("DeSerialize truncated", Initialized, Error, "refused", |s| unsafe {
            let bytes = serialized(s);
            let mut st = null_mut();
            (fns().deserialize_fmu_state)(s.component, bytes.as_ptr() as *const _, bytes.len() - 9, &mut st)
        }),
        case("DeSerialize corrupt", Initialized, Error, "checksum", |s| unsafe {
            let mut bytes = serialized(s);
            bytes[100] ^= 1;
            let mut st = null_mut();
            (fns().deserialize_fmu_state)(s.component, bytes.as_ptr() as *const _, bytes.len(), &mut st)
        }),
        case("DeSerialize foreign bytes", Initialized, Error, "magic", |s| unsafe {
            let bytes = vec![7u8; 2000];
            let mut st = null_mut();
            (fns().deserialize_fmu_state)(s.component, bytes.as_ptr() as *const _, bytes.len(), &mut st)
        }),
        case("Serialize into a wrong size", Initialized, Error, "fmi2SerializedFMUstateSize", |s| unsafe {
            let mut st = null_mut();
            (fns().get_fmu_state)(s.component, &mut st);
            let mut buf = vec![0u8; 10];
            let status = (fns().serialize_fmu_state)(s.component, st, buf.as_mut_ptr() as *mut _, buf.len());
            (fns().free_fmu_state)(s.component, &mut st);
            status
        }),
    ];
    v.push(case(
        "GetDirectionalDerivative with a parameter as known after initialization",
        Initialized,
        Error,
        "a known only in Initialization Mode",
        move |s| unsafe {
            let mut out = 0.0;
            (fns().get_directional_derivative)(s.component, &vr("y1_ddot"), 1, &vr("cx"), 1, &1.0, &mut out)
        },
    ));
    v.push(case(
        "GetDirectionalDerivative with an input as unknown",
        Initialized,
        Error,
        "not an unknown",
        move |s| unsafe {
            let mut out = 0.0;
            (fns().get_directional_derivative)(s.component, &vr("omega0"), 1, &vr("y1"), 1, &1.0, &mut out)
        },
    ));
    v.push(case(
        "Model Exchange call on a Co-Simulation instance",
        Initialized,
        Error,
        "Illegal call sequence",
        |s| unsafe { (fns().enter_continuous_time_mode)(s.component) },
    ));
    v.push(case("SetTime on a Co-Simulation instance", Initialized, Error, "Illegal call sequence", |s| unsafe {
        (fns().set_time)(s.component, 1.0)
    }));
    v
}

/// Serialize the instance's current state through the C API.
unsafe fn serialized(s: &Slave) -> Vec<u8> {
    let mut st = null_mut();
    let mut size = 0usize;
    unsafe {
        assert_eq!((fns().get_fmu_state)(s.component, &mut st), Fmi2Status::Ok);
        assert_eq!((fns().serialized_fmu_state_size)(s.component, st, &mut size), Fmi2Status::Ok);
        let mut bytes = vec![0u8; size];
        assert_eq!((fns().serialize_fmu_state)(s.component, st, bytes.as_mut_ptr() as *mut _, size), Fmi2Status::Ok);
        (fns().free_fmu_state)(s.component, &mut st);
        bytes
    }
}

#[test]
fn catalogue_of_bad_input() {
    let _instances = common::shared();
    let cases = cases();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    let mut failures = vec![];
    for c in &cases {
        let s = prepared(c.stage);
        // SAFETY: a live instance.
        let before = unsafe { serialized(&s) };
        let status = (c.call)(&s);
        let message = s.last_message();
        if status != c.expect {
            failures.push(format!("{}: status {:?}, expected {:?} ({message})", c.name, status, c.expect));
        } else if status == Fmi2Status::Error && unsafe { serialized(&s) } != before {
            // A refused call changes nothing (the whole serialized state, bit for bit).
            failures.push(format!("{}: the refused call changed the instance's state", c.name));
        } else if !message.contains(c.message) {
            failures.push(format!("{}: message \"{message}\" lacks \"{}\"", c.name, c.message));
        } else if !still_usable(&s, c.stage) {
            failures.push(format!("{}: the instance is not usable afterwards ({})", c.name, s.last_message()));
        }
    }
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

fn instantiate_raw(
    name: Option<&str>,
    kind: c_int,
    guid: Option<&str>,
    with_callbacks: bool,
) -> (Fmi2Component, Vec<String>) {
    let sink = LogSink { messages: Default::default(), echo: false };
    let cb = callbacks(&sink);
    let name = name.map(|n| CString::new(n).unwrap());
    let guid = guid.map(|g| CString::new(g).unwrap());
    // SAFETY: C strings or null, and callbacks that outlive the call.
    let c = unsafe {
        (fns().instantiate)(
            name.as_ref().map_or(null(), |n| n.as_ptr()),
            kind,
            guid.as_ref().map_or(null(), |g| g.as_ptr()),
            null(),
            if with_callbacks { &cb } else { null() },
            0,
            0,
        )
    };
    let messages = sink.messages.lock().unwrap().iter().map(|m| m.text.clone()).collect();
    (c, messages)
}

#[test]
fn refused_instantiations_return_null_and_say_why() {
    let _instances = common::shared();
    // (what, instanceName, fmuType, guid(), callbacks given, expected message)
    type Attempt<'a> = (&'a str, Option<&'a str>, c_int, Option<&'a str>, bool, &'a str);
    let cases: [Attempt; 6] = [
        ("null name", None, FMI2_COSIMULATION, Some(guid()), true, "non-empty"),
        ("empty name", Some(""), FMI2_COSIMULATION, Some(guid()), true, "non-empty"),
        ("null GUID", Some("a"), FMI2_COSIMULATION, None, true, "null pointer"),
        ("wrong GUID", Some("a"), FMI2_COSIMULATION, Some("{0000}"), true, "does not match"),
        (
            "missing GUID braces",
            Some("a"),
            FMI2_COSIMULATION,
            Some(&guid()[1..guid().len() - 1]),
            true,
            "does not match",
        ),
        ("fmuType out of range", Some("a"), 7, Some(guid()), true, "not an fmi2Type"),
    ];
    for (what, name, kind, guid, cb, message) in cases {
        let (c, messages) = instantiate_raw(name, kind, guid, cb);
        assert!(c.is_null(), "{what}: an instance was made");
        assert!(messages.iter().any(|m| m.contains(message)), "{what}: {messages:?}");
    }
    let (c, _) = instantiate_raw(Some("a"), FMI2_COSIMULATION, Some(guid()), false);
    assert!(c.is_null(), "null callbacks: an instance was made");
}

#[test]
fn freed_null_and_foreign_components_are_refused_without_crashing() {
    // Alone in this binary: it calls functions on a freed pointer (see `common::exclusive`).
    let _instances = common::exclusive();
    let s = slave();
    let c = s.component;
    drop(s); // fmi2FreeInstance
             // A second fmi2FreeInstance and calls on the freed pointer: ignored / refused.
    unsafe {
        (fns().free_instance)(c);
        (fns().free_instance)(null_mut());
    }
    assert_eq!(unsafe { (fns().enter_initialization_mode)(c) }, Fmi2Status::Error);
    assert_eq!(unsafe { (fns().do_step)(null_mut(), 0.0, 1e-3, 0) }, Fmi2Status::Error);
    let mut foreign = [0u8; 64];
    assert_eq!(unsafe { (fns().terminate)(foreign.as_mut_ptr() as Fmi2Component) }, Fmi2Status::Error);
    // Freeing an FMU state twice: the slot is cleared by the first call.
    let s = prepared(Stage::Initialized);
    let mut st = null_mut();
    unsafe {
        assert_eq!((fns().get_fmu_state)(s.component, &mut st), Fmi2Status::Ok);
        assert_eq!((fns().free_fmu_state)(s.component, &mut st), Fmi2Status::Ok);
        assert_eq!((fns().free_fmu_state)(s.component, &mut st), Fmi2Status::Ok);
    }
}

/// The supply is an operating point as a whole (model-notes 4b): one fmi2SetReal call may move
/// omega0 and u_supply together, a combination set before initialization is checked when it ends,
/// and an input ramp is checked at the end of the step it would drive. Every refusal leaves the
/// instance as it was, and it goes on.
#[test]
fn supply_is_checked_as_a_whole_at_initialization_and_over_the_ramp() {
    let _instances = common::shared();
    let both = [vr("omega0"), vr("u_supply")];
    // V/f at 24 Hz in one call: psi = 1.
    let s = initialized(&[], None);
    assert_eq!(s.set_real(&both, &[150.0, 150.0 / 314.0]), Fmi2Status::Ok, "{}", s.last_message());
    assert_eq!(s.do_step(0.0, 0.01), Fmi2Status::Ok);

    // Before initialization the pair waits for fmi2ExitInitializationMode.
    let s = slave();
    assert_eq!(s.set_real(&[vr("omega0")], &[100.0]), Fmi2Status::Ok);
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Error);
    assert!(s.last_message().contains("psi = ") && s.last_message().contains("3.14"), "{}", s.last_message());
    assert_eq!(s.set_real(&[vr("u_supply")], &[100.0 / 314.0]), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok, "{}", s.last_message());
    assert_eq!(s.do_step(0.0, 0.01), Fmi2Status::Ok);

    // A ramp of omega0 at -1e4 rad/s^2: 0.1 s would end at omega0 < 0, 0.02 s at psi = 2.75;
    // 0.01 s ends at omega0 = 214, psi = 1.47: allowed.
    let s = initialized(&[], None);
    advance(&s, 0.0, 0.1, 0.01);
    // SAFETY: a live instance, one element each.
    let status = unsafe { (fns().set_real_input_derivatives)(s.component, &vr("omega0"), 1, &1, &-1e4) };
    assert_eq!(status, Fmi2Status::Ok);
    let before = unsafe { serialized(&s) };
    for (step, reason) in [(0.1, "omega0 = -686"), (0.02, "psi = 2.754")] {
        assert_eq!(s.do_step(0.1, step), Fmi2Status::Error);
        let message = s.last_message();
        assert!(message.contains("input derivatives") && message.contains(reason), "{message}");
        assert!(unsafe { serialized(&s) } == before, "the refused step changed the instance");
    }
    assert_eq!(s.do_step(0.1, 0.01), Fmi2Status::Ok, "{}", s.last_message());
    let omega0 = get(&s, &["omega0"])[0];
    assert!((omega0 - 214.0).abs() < 1e-9, "{omega0}");
}
