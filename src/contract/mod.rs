//! The model contract: what the one instance ([`crate::instance`]) asks of every model it runs,
//! the vibration table ([`crate::table`]) and each of its companions ([`crate::companions`]).
//!
//! A model value is everything that defines where a model is, apart from the call sequence:
//! its parameters and inputs, its states and time at the communication point, and its stepper's
//! memory. It is `Copy`, so that the instance can keep a checkpoint of it for all-or-nothing
//! calls and the FMU state is a plain copy. The instance does the rest once for every model:
//! the call sequence, the logger, the checks a value must pass before the model sees it, the
//! guard against non-finite results, Model Exchange, the FMU state, directional, adjoint and
//! output derivatives. The model knows nothing of FMI 2.0 or 3.0.

pub mod variables;

use crate::solver::{Stats, Switch};
use variables::{Binding, Variable};

/// The most continuous states and inputs any model has (the table's 12 and 9): the room of the
/// instance's derivative cache and of a directional derivative's seeds.
pub const MAX_STATES: usize = 12;
pub const MAX_INPUTS: usize = 9;

/// Changes of the knowns of a directional derivative: of the states and the inputs, by
/// position (a parameter's is the instance's, by differences: [`Model::with_parameter`]).
#[derive(Debug, Clone, Default)]
pub struct Seeds {
    pub states: [f64; MAX_STATES],
    pub inputs: [f64; MAX_INPUTS],
}

/// Values that combine linearly, `a * self + b * other`: an evaluation, and a change of one.
pub trait Linear {
    fn combine(&self, a: f64, other: &Self, b: f64) -> Self;
}

/// What a stepper did so far, for the log categories logSolver and logStepperSwitch: its
/// counters, the step size the next step will try, and the stiffness switch (solver_method
/// auto: hand-overs between DOP853 and Rodas5P; at rest for any other stepper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepperWork {
    pub stats: Stats,
    pub h_next: Option<f64>,
    pub switch: Switch,
}

/// Why a step did not reach its target.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// Refused before it began (the inputs are no operating point): nothing changed.
    Refused(String),
    /// The stepper could not go on: the model stands at the last point it reached.
    Failed(String),
}

/// A model as the instance runs it. Positions (`i` of a state, `k` of an input) are those of
/// the model's variables' bindings.
pub trait Model: Copy + PartialEq + std::fmt::Debug + 'static {
    /// The values the model computes at a point (outputs, state derivatives): what GetReal
    /// reads computed variables from. The directional derivatives and the output derivatives
    /// are values of the same type (the change of each computed value), read the same way.
    type Evaluation: Copy + Linear;

    // ---- what it is --------------------------------------------------------------------------

    fn identifier(&self) -> &'static str;
    /// The same model at its start values, not initialized (what fmiXReset returns to).
    fn fresh(&self) -> Self;
    /// Every variable, in value-reference order: value reference k is at position k - 1.
    fn variables(&self) -> &'static [Variable];
    /// The independent variable `time` of an interface that lists it (FMI 3.0): the value
    /// reference after the last variable.
    fn time_variable(&self) -> &'static Variable;
    /// The `tolerance` parameter's start value.
    fn default_tolerance(&self) -> f64;

    // ---- states at the communication point -------------------------------------------------

    fn n_states(&self) -> usize;
    fn time(&self) -> f64;
    /// Model Exchange's fmiXSetTime: the importer's integrator owns the time.
    fn set_time(&mut self, t: f64);
    fn states(&self) -> &[f64];
    /// All states at once (Model Exchange), `x.len() == n_states()`.
    fn set_states(&mut self, x: &[f64]);
    /// One state (a start value, or FMI 3.0's SetFloat64 of a state in Model Exchange).
    fn set_state(&mut self, i: usize, value: f64);
    fn state_name(&self, i: usize) -> &'static str;
    /// The binding of the variable that holds the time derivative of state i.
    fn derivative_binding(&self, i: usize) -> Binding;
    fn nominals(&self) -> &[f64];
    /// dx/dt at the current point into `dx`; entries past `n_states()` are zero. A fixed-size
    /// array, so that Model Exchange's per-evaluation path fills, checks and copies it without
    /// loops of unknown length or calls to memcpy.
    fn derivatives(&self, dx: &mut [f64; MAX_STATES]);

    // ---- values ----------------------------------------------------------------------------

    fn evaluate(&self) -> Self::Evaluation;
    /// The value of a computed variable (an output, a local, a derivative) in `e`; None for a
    /// binding that is not computed.
    fn computed(&self, binding: Binding, e: &Self::Evaluation) -> Option<f64>;
    /// The value of a stored Real (a parameter or an input); None for another binding.
    fn stored(&self, binding: Binding) -> Option<f64>;
    /// Store a Real parameter or input that the instance has checked (a known variable,
    /// settable now, finite). Err with the reason where the model refuses the value (outside
    /// its range); Ok(true) where a value the running model depends on changed (an input or a
    /// tunable parameter jumped).
    fn store(&mut self, var: &Variable, value: f64) -> Result<bool, String>;
    /// After inputs changed during the run: is the whole still an operating point?
    fn check_operating_point(&self) -> Result<(), String> {
        Ok(())
    }
    /// Go on from the communication point after a jump of an input: the stepper's error
    /// history belongs to the old input.
    fn restart(&mut self);
    /// Integer and Boolean variables, where a model has them.
    fn integer(&self, _binding: Binding) -> Option<u64> {
        None
    }
    fn set_integer(&mut self, var: &Variable, _value: i128) -> Result<(), String> {
        Err(format!("{} is not an Integer", var.name))
    }
    fn boolean(&self, _binding: Binding) -> Option<bool> {
        None
    }
    fn set_boolean(&mut self, var: &Variable, _value: bool) -> Result<(), String> {
        Err(format!("{} is not a Boolean", var.name))
    }
    /// The first time derivative of an input over the next communication step (inputs ramped
    /// rather than held), where the model can interpolate its inputs.
    fn set_input_rate(&mut self, _input: &Variable, _rate: f64) -> Result<(), String> {
        Err("this FMU holds its inputs over a communication step (canInterpolateInputs = false): input \
             derivatives are not used"
            .into())
    }
    fn clear_input_rates(&mut self) {}

    // ---- life cycle ------------------------------------------------------------------------

    /// Leave initialization: check parameters and inputs together, set the stepper up for
    /// `tolerance` from `start` (to a `stop`, if any). Ok with what logSolver reports.
    fn initialize(&mut self, tolerance: f64, start: f64, stop: Option<f64>) -> Result<String, String>;
    /// Advance to `target`, inputs held (or ramped by their rates).
    fn step_to(&mut self, target: f64) -> Result<(), StepFailure>;
    fn stepper_work(&self) -> StepperWork;

    // ---- derivatives -----------------------------------------------------------------------

    /// The directional derivative of every computed value along `seeds`, exactly.
    fn directional(&self, seeds: &Seeds) -> Self::Evaluation;
    /// The same model with the Real parameter `binding` at `value`, unchecked: a probe of a
    /// parameter derivative, nothing else changed.
    fn with_parameter(&self, binding: Binding, value: f64) -> Self;
    /// The time derivative of every computed value along the solution at the communication
    /// point, inputs as the master set them (held or ramped).
    fn rates(&self) -> Self::Evaluation;
}
