//! Every function of the standard called in every reachable state, Co-Simulation and Model
//! Exchange, against an oracle written from the standard's state-machine tables (FMI 2.0.4
//! section 4.2.4 for Co-Simulation, section 3.2.3 for Model Exchange), not from the code's masks:
//! where the table forbids a call it answers fmi2Error with "Illegal call sequence" and leaves
//! the instance as it was (its serialized state bit for bit); where the table allows it, it is
//! not refused for the call sequence.

mod common;

use common::importer::Slave;
use common::*;
use std::ffi::c_int;
use std::ptr::{null, null_mut};
use vibtable::fmi2::types::*;
use vibtable::instance::states;
use vibtable::table::variables::guid;

type Call = fn(Fmi2Component) -> Fmi2Status;

/// The states of the two tables, as the standard names them.
const STATES: [(&str, u32); 9] = [
    ("instantiated", states::INSTANTIATED),
    ("initializationMode", states::INITIALIZATION_MODE),
    ("stepComplete", states::STEP_COMPLETE),
    ("stepFailed", states::STEP_FAILED),
    ("stepCanceled", states::STEP_CANCELED),
    ("terminated", states::TERMINATED),
    ("error", states::ERROR),
    ("eventMode", states::EVENT_MODE),
    ("continuousTimeMode", states::CONTINUOUS_TIME_MODE),
];

// Column groups that recur in the tables (written out once here, as the tables mark them).
/// Every state but stepInProgress (and fatal): CS table rows such as fmi2Reset, fmi2GetFMUstate.
const CS_ALIVE: &str = "instantiated initializationMode stepComplete stepFailed stepCanceled terminated error";
/// Every ME state (but fatal): ME table rows such as fmi2Reset, fmi2GetFMUstate.
const ME_ALIVE: &str = "instantiated initializationMode eventMode continuousTimeMode terminated error";
/// Where values can be read: the CS rows of fmi2GetReal etc.
const CS_VALUES: &str = "initializationMode stepComplete stepFailed stepCanceled terminated error";
/// The ME rows of fmi2GetReal etc.
const ME_VALUES: &str = "initializationMode eventMode continuousTimeMode terminated error";
/// The CS rows of fmi2GetStatus and its typed variants.
const CS_STATUS: &str = "stepComplete stepInProgress stepFailed terminated";

/// The oracle: (function, states where FMI 2.0.4 section 4.2.4's Co-Simulation table marks it,
/// states where section 3.2.3's Model Exchange table marks it). "-" means the function is not
/// in that interface's table at all: refused in every state. (stepInProgress and fatal are not
/// reachable here: fmi2DoStep never returns fmi2Pending, and no test call panics.)
const ORACLE: [(&str, &str, &str); 44 - 3] = [
    ("fmi2SetDebugLogging", CS_ALIVE, ME_ALIVE),
    ("fmi2SetupExperiment", "instantiated", "instantiated"),
    ("fmi2EnterInitializationMode", "instantiated", "instantiated"),
    ("fmi2ExitInitializationMode", "initializationMode", "initializationMode"),
    ("fmi2Terminate", "stepComplete stepFailed", "eventMode continuousTimeMode"),
    ("fmi2Reset", CS_ALIVE, ME_ALIVE),
    ("fmi2GetReal", CS_VALUES, ME_VALUES),
    ("fmi2GetInteger", CS_VALUES, ME_VALUES),
    ("fmi2GetBoolean", CS_VALUES, ME_VALUES),
    ("fmi2GetString", CS_VALUES, ME_VALUES),
    (
        "fmi2SetReal",
        "instantiated initializationMode stepComplete",
        "instantiated initializationMode eventMode continuousTimeMode",
    ),
    ("fmi2SetInteger", "instantiated initializationMode stepComplete", "instantiated initializationMode eventMode"),
    ("fmi2SetBoolean", "instantiated initializationMode stepComplete", "instantiated initializationMode eventMode"),
    ("fmi2SetString", "instantiated initializationMode stepComplete", "instantiated initializationMode eventMode"),
    ("fmi2GetFMUstate", CS_ALIVE, ME_ALIVE),
    ("fmi2SetFMUstate", CS_ALIVE, ME_ALIVE),
    ("fmi2FreeFMUstate", CS_ALIVE, ME_ALIVE),
    ("fmi2SerializedFMUstateSize", CS_ALIVE, ME_ALIVE),
    ("fmi2SerializeFMUstate", CS_ALIVE, ME_ALIVE),
    ("fmi2DeSerializeFMUstate", CS_ALIVE, ME_ALIVE),
    ("fmi2GetDirectionalDerivative", CS_VALUES, ME_VALUES),
    ("fmi2SetRealInputDerivatives", "instantiated initializationMode stepComplete", "-"),
    ("fmi2GetRealOutputDerivatives", "stepComplete stepFailed stepCanceled terminated error", "-"),
    ("fmi2DoStep", "stepComplete", "-"),
    ("fmi2CancelStep", "stepInProgress", "-"),
    ("fmi2GetStatus", CS_STATUS, "-"),
    ("fmi2GetRealStatus", CS_STATUS, "-"),
    ("fmi2GetIntegerStatus", CS_STATUS, "-"),
    ("fmi2GetBooleanStatus", CS_STATUS, "-"),
    ("fmi2GetStringStatus", CS_STATUS, "-"),
    ("fmi2EnterEventMode", "-", "eventMode continuousTimeMode"),
    ("fmi2NewDiscreteStates", "-", "eventMode"),
    ("fmi2EnterContinuousTimeMode", "-", "eventMode"),
    ("fmi2CompletedIntegratorStep", "-", "continuousTimeMode"),
    ("fmi2SetTime", "-", "eventMode continuousTimeMode"),
    ("fmi2SetContinuousStates", "-", "continuousTimeMode"),
    ("fmi2GetDerivatives", "-", "eventMode continuousTimeMode terminated error"),
    ("fmi2GetEventIndicators", "-", ME_VALUES),
    ("fmi2GetContinuousStates", "-", ME_VALUES),
    ("fmi2GetNominalsOfContinuousStates", "-", "instantiated eventMode continuousTimeMode terminated error"),
    // fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate and fmi2FreeInstance take no
    // instance state (the first three) or end the instance (the last); tested in c_api.rs.
    ("fmi2FreeInstance", CS_ALIVE, ME_ALIVE),
];

/// Is `function` allowed in `state` of interface `fmu_type`, by the oracle?
fn allowed(function: &str, fmu_type: c_int, state: u32) -> bool {
    let (_, cs, me) =
        ORACLE.iter().find(|(f, _, _)| *f == function).unwrap_or_else(|| panic!("{function} not in the oracle"));
    let row = if fmu_type == FMI2_MODEL_EXCHANGE { me } else { cs };
    let name = STATES.iter().find(|(_, bit)| *bit == state).unwrap().0;
    row.split_whitespace().any(|s| s == name)
}

/// (function, a call with harmless arguments).
fn calls() -> Vec<(&'static str, Call)> {
    // SAFETY (all closures): a live instance; null arrays only with zero lengths, and every
    // pointer that is written points to a local of the right size.
    vec![
        ("fmi2SetDebugLogging", |c| unsafe { (library().fns.set_debug_logging)(c, 0, 0, null()) }),
        ("fmi2SetupExperiment", |c| unsafe { (library().fns.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0) }),
        ("fmi2EnterInitializationMode", |c| unsafe { (library().fns.enter_initialization_mode)(c) }),
        ("fmi2ExitInitializationMode", |c| unsafe { (library().fns.exit_initialization_mode)(c) }),
        ("fmi2Terminate", |c| unsafe { (library().fns.terminate)(c) }),
        ("fmi2Reset", |c| unsafe { (library().fns.reset)(c) }),
        ("fmi2GetReal", |c| unsafe { (library().fns.get_real)(c, null(), 0, null_mut()) }),
        ("fmi2GetInteger", |c| unsafe { (library().fns.get_integer)(c, null(), 0, null_mut()) }),
        ("fmi2GetBoolean", |c| unsafe { (library().fns.get_boolean)(c, null(), 0, null_mut()) }),
        ("fmi2GetString", |c| unsafe { (library().fns.get_string)(c, null(), 0, null_mut()) }),
        ("fmi2SetReal", |c| unsafe { (library().fns.set_real)(c, null(), 0, null()) }),
        ("fmi2SetInteger", |c| unsafe { (library().fns.set_integer)(c, null(), 0, null()) }),
        ("fmi2SetBoolean", |c| unsafe { (library().fns.set_boolean)(c, null(), 0, null()) }),
        ("fmi2SetString", |c| unsafe { (library().fns.set_string)(c, null(), 0, null()) }),
        ("fmi2GetFMUstate", |c| unsafe {
            let mut st = null_mut();
            let status = (library().fns.get_fmu_state)(c, &mut st);
            (library().fns.free_fmu_state)(c, &mut st);
            status
        }),
        ("fmi2SetFMUstate", |c| unsafe { (library().fns.set_fmu_state)(c, null_mut()) }),
        ("fmi2FreeFMUstate", |c| unsafe {
            let mut st = null_mut();
            (library().fns.free_fmu_state)(c, &mut st)
        }),
        ("fmi2SerializedFMUstateSize", |c| unsafe {
            let mut n = 0usize;
            (library().fns.serialized_fmu_state_size)(c, null_mut(), &mut n)
        }),
        ("fmi2SerializeFMUstate", |c| unsafe { (library().fns.serialize_fmu_state)(c, null_mut(), null_mut(), 0) }),
        ("fmi2DeSerializeFMUstate", |c| unsafe {
            let mut st = null_mut();
            (library().fns.deserialize_fmu_state)(c, null(), 0, &mut st)
        }),
        ("fmi2GetDirectionalDerivative", |c| unsafe {
            (library().fns.get_directional_derivative)(c, null(), 0, null(), 0, null(), null_mut())
        }),
        ("fmi2SetRealInputDerivatives", |c| unsafe {
            (library().fns.set_real_input_derivatives)(c, null(), 0, null(), null())
        }),
        ("fmi2GetRealOutputDerivatives", |c| unsafe {
            (library().fns.get_real_output_derivatives)(c, null(), 0, null(), null_mut())
        }),
        ("fmi2DoStep", |c| unsafe { (library().fns.do_step)(c, 0.0, 1e-3, 0) }),
        ("fmi2CancelStep", |c| unsafe { (library().fns.cancel_step)(c) }),
        ("fmi2GetStatus", |c| unsafe {
            let mut v: c_int = 0;
            (library().fns.get_status)(c, FMI2_DO_STEP_STATUS, &mut v)
        }),
        ("fmi2GetRealStatus", |c| unsafe {
            let mut v = 0.0;
            (library().fns.get_real_status)(c, FMI2_LAST_SUCCESSFUL_TIME, &mut v)
        }),
        ("fmi2GetIntegerStatus", |c| unsafe {
            let mut v: c_int = 0;
            (library().fns.get_integer_status)(c, FMI2_DO_STEP_STATUS, &mut v)
        }),
        ("fmi2GetBooleanStatus", |c| unsafe {
            let mut v: c_int = 0;
            (library().fns.get_boolean_status)(c, FMI2_TERMINATED, &mut v)
        }),
        ("fmi2GetStringStatus", |c| unsafe {
            let mut v: Fmi2String = null();
            (library().fns.get_string_status)(c, FMI2_PENDING_STATUS, &mut v)
        }),
        ("fmi2EnterEventMode", |c| unsafe { (library().fns.enter_event_mode)(c) }),
        ("fmi2NewDiscreteStates", |c| unsafe {
            let mut info = [0u64; 8];
            (library().fns.new_discrete_states)(c, info.as_mut_ptr() as *mut _)
        }),
        ("fmi2EnterContinuousTimeMode", |c| unsafe { (library().fns.enter_continuous_time_mode)(c) }),
        ("fmi2CompletedIntegratorStep", |c| unsafe {
            let (mut a, mut b): (c_int, c_int) = (0, 0);
            (library().fns.completed_integrator_step)(c, 1, &mut a, &mut b)
        }),
        ("fmi2SetTime", |c| unsafe { (library().fns.set_time)(c, 0.0) }),
        ("fmi2SetContinuousStates", |c| unsafe {
            let x = [0.0; 12];
            (library().fns.set_continuous_states)(c, x.as_ptr(), 12)
        }),
        ("fmi2GetDerivatives", |c| unsafe {
            let mut x = [0.0; 12];
            (library().fns.get_derivatives)(c, x.as_mut_ptr(), 12)
        }),
        ("fmi2GetEventIndicators", |c| unsafe { (library().fns.get_event_indicators)(c, null_mut(), 0) }),
        ("fmi2GetContinuousStates", |c| unsafe {
            let mut x = [0.0; 12];
            (library().fns.get_continuous_states)(c, x.as_mut_ptr(), 12)
        }),
        ("fmi2GetNominalsOfContinuousStates", |c| unsafe {
            let mut x = [0.0; 12];
            (library().fns.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 12)
        }),
    ]
}

/// An instance of `fmu_type` brought into `state`.
fn in_state(fmu_type: c_int, state: u32) -> Slave<'static> {
    let s = Slave::instantiate_as(library(), "seq", guid(), false, fmu_type).unwrap();
    let ok = |status: Fmi2Status| assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
    if state == states::INSTANTIATED {
        return s;
    }
    if state == states::STEP_FAILED {
        // A shaft speed whose square overflows: the first step is discarded.
        ok(s.set_real(&[vr("phi2_dot")], &[1e100]));
    }
    ok(s.setup_experiment(None, 0.0, None));
    ok(s.enter_initialization_mode());
    if state == states::INITIALIZATION_MODE {
        return s;
    }
    ok(s.exit_initialization_mode());
    match state {
        states::STEP_COMPLETE | states::EVENT_MODE => {}
        states::STEP_FAILED => assert_eq!(s.do_step(0.0, 1e-3), Fmi2Status::Discard),
        // SAFETY: a live ME instance in event mode.
        states::CONTINUOUS_TIME_MODE => ok(unsafe { (library().fns.enter_continuous_time_mode)(s.component) }),
        states::TERMINATED => ok(s.terminate()),
        _ => unreachable!(),
    }
    s
}

#[test]
fn every_function_in_every_forbidden_state_is_refused() {
    let scenarios = [
        (FMI2_COSIMULATION, states::INSTANTIATED),
        (FMI2_COSIMULATION, states::INITIALIZATION_MODE),
        (FMI2_COSIMULATION, states::STEP_COMPLETE),
        (FMI2_COSIMULATION, states::STEP_FAILED),
        (FMI2_COSIMULATION, states::TERMINATED),
        (FMI2_MODEL_EXCHANGE, states::INSTANTIATED),
        (FMI2_MODEL_EXCHANGE, states::INITIALIZATION_MODE),
        (FMI2_MODEL_EXCHANGE, states::EVENT_MODE),
        (FMI2_MODEL_EXCHANGE, states::CONTINUOUS_TIME_MODE),
        (FMI2_MODEL_EXCHANGE, states::TERMINATED),
    ];
    let mut checked = 0;
    let mut failures = vec![];
    for (fmu_type, state) in scenarios {
        let state_name = STATES.iter().find(|(_, bit)| *bit == state).unwrap().0;
        for (name, call) in calls() {
            // A fresh instance per call, so that one refusal cannot hide behind another.
            let s = in_state(fmu_type, state);
            let before = s.serialized_state().unwrap();
            let status = call(s.component);
            let message = s.last_message();
            let refused = status == Fmi2Status::Error && message.contains("Illegal call sequence");
            let interface = if fmu_type == FMI2_MODEL_EXCHANGE { "ME" } else { "CS" };
            if allowed(name, fmu_type, state) {
                if refused {
                    failures.push(format!(
                        "{interface} {name} in {state_name}: allowed by the standard, refused: \"{message}\""
                    ));
                }
            } else {
                if !refused {
                    failures.push(format!(
                        "{interface} {name} in {state_name}: forbidden, answered {status:?} \"{message}\""
                    ));
                } else if s.serialized_state().unwrap() != before {
                    failures.push(format!("{interface} {name} in {state_name}: the refused call changed the instance"));
                }
                checked += 1;
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} (function, state) pairs disagree with the standard's tables:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!("{checked} forbidden (function, state) pairs checked");
    assert!(checked > 150, "{checked} forbidden (function, state) pairs checked");
}
