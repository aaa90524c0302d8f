//! Every function of the standard called in every reachable state where the standard forbids
//! it: each answers fmi2Error with "Illegal call sequence" and leaves the instance as it was.
//! The allowed states come from the masks of the FMI 2.0 state machine (section 4.2.4 for
//! Co-Simulation, 3.2.3 for Model Exchange), as `fmi2::instance::masks` encodes them.

mod common;

use common::importer::Slave;
use common::*;
use std::ffi::c_int;
use std::ptr::{null, null_mut};
use vibtable::fmi2::instance::{masks, state_name, states};
use vibtable::fmi2::types::*;
use vibtable::fmi2::variables::GUID;

type Call = fn(Fmi2Component) -> Fmi2Status;

/// (function, allowed states, a call with harmless arguments).
fn calls() -> Vec<(&'static str, u32, Call)> {
    // SAFETY (all closures): a live instance; null arrays only with zero lengths, and every
    // pointer that is written points to a local of the right size.
    vec![
        ("fmi2SetDebugLogging", masks::SET_DEBUG_LOGGING, |c| unsafe {
            (library().fns.set_debug_logging)(c, 0, 0, null())
        }),
        ("fmi2SetupExperiment", masks::SETUP_EXPERIMENT, |c| unsafe {
            (library().fns.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0)
        }),
        ("fmi2EnterInitializationMode", masks::ENTER_INITIALIZATION_MODE, |c| unsafe {
            (library().fns.enter_initialization_mode)(c)
        }),
        ("fmi2ExitInitializationMode", masks::EXIT_INITIALIZATION_MODE, |c| unsafe {
            (library().fns.exit_initialization_mode)(c)
        }),
        ("fmi2Terminate", masks::TERMINATE, |c| unsafe { (library().fns.terminate)(c) }),
        ("fmi2Reset", masks::RESET, |c| unsafe { (library().fns.reset)(c) }),
        ("fmi2GetReal", masks::GET_VALUES, |c| unsafe { (library().fns.get_real)(c, null(), 0, null_mut()) }),
        ("fmi2GetInteger", masks::GET_VALUES, |c| unsafe { (library().fns.get_integer)(c, null(), 0, null_mut()) }),
        ("fmi2GetBoolean", masks::GET_VALUES, |c| unsafe { (library().fns.get_boolean)(c, null(), 0, null_mut()) }),
        ("fmi2GetString", masks::GET_VALUES, |c| unsafe { (library().fns.get_string)(c, null(), 0, null_mut()) }),
        ("fmi2SetReal", masks::SET_REAL, |c| unsafe { (library().fns.set_real)(c, null(), 0, null()) }),
        ("fmi2SetInteger", masks::SET_OTHER, |c| unsafe { (library().fns.set_integer)(c, null(), 0, null()) }),
        ("fmi2SetBoolean", masks::SET_OTHER, |c| unsafe { (library().fns.set_boolean)(c, null(), 0, null()) }),
        ("fmi2SetString", masks::SET_OTHER, |c| unsafe { (library().fns.set_string)(c, null(), 0, null()) }),
        ("fmi2GetFMUstate", masks::FMU_STATE, |c| unsafe {
            let mut st = null_mut();
            let status = (library().fns.get_fmu_state)(c, &mut st);
            (library().fns.free_fmu_state)(c, &mut st);
            status
        }),
        ("fmi2SetFMUstate", masks::FMU_STATE, |c| unsafe { (library().fns.set_fmu_state)(c, null_mut()) }),
        ("fmi2FreeFMUstate", masks::FMU_STATE, |c| unsafe {
            let mut st = null_mut();
            (library().fns.free_fmu_state)(c, &mut st)
        }),
        ("fmi2SerializedFMUstateSize", masks::FMU_STATE, |c| unsafe {
            let mut n = 0usize;
            (library().fns.serialized_fmu_state_size)(c, null_mut(), &mut n)
        }),
        ("fmi2SerializeFMUstate", masks::FMU_STATE, |c| unsafe {
            (library().fns.serialize_fmu_state)(c, null_mut(), null_mut(), 0)
        }),
        ("fmi2DeSerializeFMUstate", masks::FMU_STATE, |c| unsafe {
            let mut st = null_mut();
            (library().fns.deserialize_fmu_state)(c, null(), 0, &mut st)
        }),
        ("fmi2GetDirectionalDerivative", masks::DIRECTIONAL_DERIVATIVE, |c| unsafe {
            (library().fns.get_directional_derivative)(c, null(), 0, null(), 0, null(), null_mut())
        }),
        ("fmi2SetRealInputDerivatives", masks::SET_REAL_INPUT_DERIVATIVES, |c| unsafe {
            (library().fns.set_real_input_derivatives)(c, null(), 0, null(), null())
        }),
        ("fmi2GetRealOutputDerivatives", masks::GET_REAL_OUTPUT_DERIVATIVES, |c| unsafe {
            (library().fns.get_real_output_derivatives)(c, null(), 0, null(), null_mut())
        }),
        ("fmi2DoStep", masks::DO_STEP, |c| unsafe { (library().fns.do_step)(c, 0.0, 1e-3, 0) }),
        ("fmi2CancelStep", masks::CANCEL_STEP, |c| unsafe { (library().fns.cancel_step)(c) }),
        ("fmi2GetStatus", masks::GET_STATUS, |c| unsafe {
            let mut v: c_int = 0;
            (library().fns.get_status)(c, FMI2_DO_STEP_STATUS, &mut v)
        }),
        ("fmi2GetRealStatus", masks::GET_STATUS, |c| unsafe {
            let mut v = 0.0;
            (library().fns.get_real_status)(c, FMI2_LAST_SUCCESSFUL_TIME, &mut v)
        }),
        ("fmi2GetIntegerStatus", masks::GET_STATUS, |c| unsafe {
            let mut v: c_int = 0;
            (library().fns.get_integer_status)(c, FMI2_DO_STEP_STATUS, &mut v)
        }),
        ("fmi2GetBooleanStatus", masks::GET_STATUS, |c| unsafe {
            let mut v: c_int = 0;
            (library().fns.get_boolean_status)(c, FMI2_TERMINATED, &mut v)
        }),
        ("fmi2GetStringStatus", masks::GET_STATUS, |c| unsafe {
            let mut v: Fmi2String = null();
            (library().fns.get_string_status)(c, FMI2_PENDING_STATUS, &mut v)
        }),
        ("fmi2EnterEventMode", masks::ENTER_EVENT_MODE, |c| unsafe { (library().fns.enter_event_mode)(c) }),
        ("fmi2NewDiscreteStates", masks::NEW_DISCRETE_STATES, |c| unsafe {
            let mut info = [0u64; 8];
            (library().fns.new_discrete_states)(c, info.as_mut_ptr() as *mut _)
        }),
        ("fmi2EnterContinuousTimeMode", masks::ENTER_CONTINUOUS_TIME_MODE, |c| unsafe {
            (library().fns.enter_continuous_time_mode)(c)
        }),
        ("fmi2CompletedIntegratorStep", masks::COMPLETED_INTEGRATOR_STEP, |c| unsafe {
            let (mut a, mut b): (c_int, c_int) = (0, 0);
            (library().fns.completed_integrator_step)(c, 1, &mut a, &mut b)
        }),
        ("fmi2SetTime", masks::SET_TIME, |c| unsafe { (library().fns.set_time)(c, 0.0) }),
        ("fmi2SetContinuousStates", masks::SET_CONTINUOUS_STATES, |c| unsafe {
            let x = [0.0; 12];
            (library().fns.set_continuous_states)(c, x.as_ptr(), 12)
        }),
        ("fmi2GetDerivatives", masks::GET_DERIVATIVES, |c| unsafe {
            let mut x = [0.0; 12];
            (library().fns.get_derivatives)(c, x.as_mut_ptr(), 12)
        }),
        ("fmi2GetEventIndicators", masks::GET_EVENT_INDICATORS, |c| unsafe {
            (library().fns.get_event_indicators)(c, null_mut(), 0)
        }),
        ("fmi2GetContinuousStates", masks::GET_CONTINUOUS_STATES, |c| unsafe {
            let mut x = [0.0; 12];
            (library().fns.get_continuous_states)(c, x.as_mut_ptr(), 12)
        }),
        ("fmi2GetNominalsOfContinuousStates", masks::GET_NOMINALS, |c| unsafe {
            let mut x = [0.0; 12];
            (library().fns.get_nominals_of_continuous_states)(c, x.as_mut_ptr(), 12)
        }),
    ]
}

/// An instance of `fmu_type` brought into `state`.
fn in_state(fmu_type: c_int, state: u32) -> Slave<'static> {
    let s = Slave::instantiate_as(library(), "seq", GUID, false, fmu_type).unwrap();
    let ok = |status: Fmi2Status| assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
    if state == states::INSTANTIATED {
        return s;
    }
    if state == states::STEP_FAILED {
        // A shaft speed whose square overflows: the first step is discarded.
        ok(s.set_real(&[vr("phi2_dot")], &[1e160]));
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
        for (name, mask, call) in calls() {
            if mask & state != 0 {
                continue;
            }
            // A fresh instance per call, so that one refusal cannot hide behind another.
            let s = in_state(fmu_type, state);
            let status = call(s.component);
            let message = s.last_message();
            if status != Fmi2Status::Error || !message.contains("Illegal call sequence") {
                failures.push(format!("{name} in {}: {status:?} \"{message}\"", state_name(state)));
            }
            // Unchanged: the state's own legal calls still work (a value read where allowed).
            if masks::GET_VALUES & state != 0 && s.get_real(&[vr("phi2")], &mut [0.0]) != Fmi2Status::Ok {
                failures.push(format!("{name} in {}: the instance changed", state_name(state)));
            }
            checked += 1;
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {checked} forbidden calls misbehaved:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!("{checked} forbidden (function, state) pairs checked");
    assert!(checked > 150, "{checked} forbidden (function, state) pairs checked");
}
