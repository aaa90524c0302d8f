//! The FMI 3.0 C boundary: its C types and its exported functions, a thin layer on the same
//! instance core as FMI 2.0 ([`crate::instance`]), with the rules of FMI 3.0 that the core leaves
//! to it: its names and variables ([`DIALECT`]), Discard with everything undone ([`Fmi3`]), and
//! the states it cannot restore. Both sets of functions are exported by the same shared library;
//! the FMI 3.0 archive carries the FMI 3.0 modelDescription.xml.

pub mod functions;
pub mod types;

use crate::boundary::{undo, Standard};
use crate::contract::variables::{VarType, Variable};
use crate::instance::{refuse, states, Answer, Dialect, Instance, Refusal, Saves, Snapshot, Status};

/// FMI 3.0's names: the state between steps is Step Mode; `time` is a variable (FMI 3.0.2
/// section 2.4.7.4) and the Float64 setter may set continuous states in Model Exchange
/// (sections 3.2.1 and 2.3.6).
pub static DIALECT: Dialect = Dialect {
    prefix: "fmi3",
    experiment_function: "fmi3EnterInitializationMode",
    state_name,
    time_is_a_variable: true,
    typed_accessors: true,
    setter_sets_states: true,
    type_name,
    generic_type_name: |ty: VarType| match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    },
};

/// The FMI 3.0 type element of a variable (FMI 3.0.2 section 2.4.7): Float64 for the models'
/// Reals, UInt64 for the stepper's counters, Int32 for other Integers, Boolean for the switches.
pub fn type_name(v: &Variable) -> &'static str {
    match v.ty {
        VarType::Real => "Float64",
        VarType::Integer if v.is_count() => "UInt64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    }
}

/// The name of a call-sequence state in FMI 3.0.2 (sections 2.3, 3.2 and 4.2).
pub fn state_name(state: u32) -> &'static str {
    match state {
        states::STEP_COMPLETE => "StepMode",
        other => crate::fmi2::state_name(other),
    }
}

/// FMI 3.0's rules for a call that did not succeed.
pub struct Fmi3;

impl Standard for Fmi3 {
    /// FMI 3.0.2 section 3.2.1 (fmi3SetContinuousStates): "fmi3Discard should be returned if
    /// the FMU rejects any of the state values"; nothing is stored.
    const REJECTED: Status = Status::Discard;

    /// FMI 3.0.2 sections 4.2.1 (fmi3DoStep) and 2.2.3 (fmi3Discard): the FMU is in the same
    /// state as before the call and the computation may go on, e.g. with a shorter step. There
    /// is no Step Failed state in FMI 3.0.
    fn failed_step<M: Saves>(
        instance: &mut Instance<M>,
        before: Option<&Snapshot<M>>,
        refusal: &mut Refusal,
    ) -> Status {
        undo(instance, before);
        refusal.message += &format!(
            "; nothing was done: the FMU is back at t = {} as before the call (a shorter step, other inputs \
             or an earlier FMU state can go on)",
            instance.last_successful_time()
        );
        Status::Discard
    }
}

/// fmi3SetFMUState's rule beside the core's: a state saved in one of FMI 2.0's Co-Simulation
/// states that FMI 3.0 does not have (Step Failed, Step Canceled, Step In Progress) does not
/// restore into an FMI 3.0 instance.
pub fn admit(state: u32) -> Answer {
    let fmi2_only = states::STEP_FAILED | states::STEP_CANCELED | states::STEP_IN_PROGRESS;
    if state & fmi2_only != 0 {
        return refuse(format!(
            "the FMU state was saved in FMI 2.0's state {}, which FMI 3.0 does not have",
            crate::fmi2::state_name(state)
        ));
    }
    Ok(())
}

/// `boundary::dispatch_with!` under FMI 3.0's rules, for any call.
macro_rules! with_instance {
    ($($call:tt)*) => {
        $crate::boundary::dispatch_with!($crate::fmi3::Fmi3, true, $($call)*)
    };
}
pub(crate) use with_instance;

/// As [`with_instance!`], for a body that refuses before it changes anything and changes neither
/// parameters nor inputs (no checkpoint: `boundary::dispatch`).
macro_rules! with_instance_checked_first {
    ($($call:tt)*) => {
        $crate::boundary::dispatch_with!($crate::fmi3::Fmi3, false, $($call)*)
    };
}
pub(crate) use with_instance_checked_first;
