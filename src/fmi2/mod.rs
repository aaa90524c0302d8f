//! The FMI 2.0 C boundary: its C types, its exported functions (each a thin translation of C
//! arguments into a call on the one instance core, [`crate::instance`]), and the rules of FMI
//! 2.0 that the core leaves to it: the names its messages use ([`DIALECT`]) and what a refused
//! call or a failed step answers and leaves behind ([`Fmi2`]).

pub mod functions;
pub mod types;

use crate::boundary::Standard;
use crate::contract::variables::{VarType, Variable};
use crate::instance::{states, Dialect, Instance, Refusal, Saves, Snapshot, Status};

/// FMI 2.0's names: the state between steps is Step Complete, and there is no `time` variable.
pub static DIALECT: Dialect = Dialect {
    prefix: "fmi2",
    experiment_function: "fmi2SetupExperiment",
    state_name,
    time_is_a_variable: false,
    typed_accessors: false,
    setter_sets_states: false,
    type_name: |v: &Variable| v.ty.name(),
    generic_type_name: VarType::name,
};

/// The name of a call-sequence state in FMI 2.0.4 (sections 3.2.3 and 4.2.4).
pub fn state_name(state: u32) -> &'static str {
    match state {
        states::INSTANTIATED => "Instantiated",
        states::INITIALIZATION_MODE => "InitializationMode",
        states::STEP_COMPLETE => "StepComplete",
        states::STEP_IN_PROGRESS => "StepInProgress",
        states::STEP_FAILED => "StepFailed",
        states::STEP_CANCELED => "StepCanceled",
        states::TERMINATED => "Terminated",
        states::ERROR => "Error",
        states::FATAL => "Fatal",
        states::EVENT_MODE => "EventMode",
        states::CONTINUOUS_TIME_MODE => "ContinuousTimeMode",
        _ => "unknown",
    }
}

/// FMI 2.0's rules for a call that did not succeed.
pub struct Fmi2;

impl Standard for Fmi2 {
    /// A non-finite state is an error of the call (FMI 2.0.4 has no Discard for it).
    const REJECTED: Status = Status::Error;

    /// FMI 2.0.4 section 4.2.3 (fmi2DoStep returns fmi2Discard): the slave stopped where its
    /// stepper could go no further and asks to terminate (fmi2GetBooleanStatus fmi2Terminated);
    /// the master may restore an earlier FMU state, which clears it.
    fn failed_step<M: Saves>(
        instance: &mut Instance<M>,
        _before: Option<&Snapshot<M>>,
        refusal: &mut Refusal,
    ) -> Status {
        instance.now.state = states::STEP_FAILED;
        instance.now.terminate_requested = true;
        refusal.message += &format!(
            "; the FMU stopped at t = {} (fmi2LastSuccessfulTime); restore an earlier FMU state to go on",
            instance.last_successful_time()
        );
        Status::Discard
    }
}

/// `boundary::dispatch_with!` under FMI 2.0's rules, for any call.
macro_rules! with_instance {
    ($($call:tt)*) => {
        $crate::boundary::dispatch_with!($crate::fmi2::Fmi2, true, $($call)*)
    };
}
pub(crate) use with_instance;

/// As [`with_instance!`], for a body that refuses before it changes anything and changes neither
/// parameters nor inputs (no checkpoint: `boundary::dispatch`).
macro_rules! with_instance_checked_first {
    ($($call:tt)*) => {
        $crate::boundary::dispatch_with!($crate::fmi2::Fmi2, false, $($call)*)
    };
}
pub(crate) use with_instance_checked_first;
