//! The one instance core: an FMU instance of any model ([`crate::contract::Model`]) with its
//! call-sequence state, its logger, its values, Co-Simulation steps, Model Exchange, the FMU
//! state, and directional, adjoint and output derivatives, written once for every model.
//!
//! Everything here is safe Rust and knows no FMI version: the exported functions of
//! [`crate::fmi2`] and [`crate::fmi3`] translate C arguments into the calls below, and each
//! maps the neutral outcome of a refused call ([`Outcome`]) to its standard's status and state
//! (`boundary::Standard`). A refused call answers with a logged reason and changes nothing, so
//! the instance stays usable.

mod core;
pub mod saved;

pub use self::core::{category, Core, Dialect, LOG_CATEGORIES};

use crate::contract::variables::{Binding, Causality, VarType, Variability, Variable};
use crate::contract::{Linear, Model, Seeds, StepFailure, MAX_STATES};
pub use saved::{Saved, Saves};

/// The status of a call. fmi2Status and fmi3Status give these five the same numbers
/// (fmi2FunctionTypes.h, fmi3FunctionTypes.h). fmi3Status has exactly these, so the FMI 3.0
/// boundary returns this type as it is (a C enum: `repr(C)`); FMI 2.0's adds fmi2Pending and
/// converts.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Where the instance's messages go: (status, category, message), already filtered by the
/// logging switches. Each boundary wraps its importer's callback in one.
pub type LogSink = Box<dyn Fn(Status, &str, &str)>;

/// Call-sequence states (FMI 2.0.4 sections 3.2.3 and 4.2.4; FMI 3.0.2 sections 2.3, 3.2 and
/// 4.2), as bits. FMI 3.0's Step Mode is STEP_COMPLETE: the state between steps.
pub mod states {
    pub const INSTANTIATED: u32 = 1 << 1;
    pub const INITIALIZATION_MODE: u32 = 1 << 2;
    pub const STEP_COMPLETE: u32 = 1 << 3;
    pub const STEP_IN_PROGRESS: u32 = 1 << 4;
    pub const STEP_FAILED: u32 = 1 << 5;
    pub const STEP_CANCELED: u32 = 1 << 6;
    pub const TERMINATED: u32 = 1 << 7;
    pub const ERROR: u32 = 1 << 8;
    pub const FATAL: u32 = 1 << 9;
    /// Model Exchange only.
    pub const EVENT_MODE: u32 = 1 << 10;
    pub const CONTINUOUS_TIME_MODE: u32 = 1 << 11;
    /// Not states: marks on a mask for the functions of one interface only. A Co-Simulation
    /// function on a Model Exchange instance (and the other way round) is refused in every state
    /// (FMI 2.0.4 sections 3.2.3 and 4.2.4 list each interface's functions in its own table).
    pub const CO_SIMULATION_ONLY: u32 = 1 << 30;
    pub const MODEL_EXCHANGE_ONLY: u32 = 1 << 31;
}

/// An integer type of a getter or setter: FMI 2.0's Integer and FMI 3.0's Int32 (i32), FMI 3.0's
/// UInt64 (u64).
pub trait IntegerValue: Copy + Into<i128> + TryFrom<u64> {
    /// The name of this type where the standard's accessors are typed (`Dialect::typed_accessors`):
    /// a variable must have it to be read or written as this type.
    const TYPE_NAME: &'static str;
    /// What a count too large for the type reads as (saturated).
    const MAX: Self;
}

impl IntegerValue for i32 {
    const TYPE_NAME: &'static str = "Int32";
    const MAX: i32 = i32::MAX;
}

impl IntegerValue for u64 {
    const TYPE_NAME: &'static str = "UInt64";
    const MAX: u64 = u64::MAX;
}

/// A boolean as a boundary passes it: FMI 2.0's fmi2Boolean (a C int) and FMI 3.0's fmi3Boolean
/// (a C99 bool, read as a byte so that a value other than 0 or 1 is not undefined behaviour);
/// true is 1, and any value but 0 (the type's default) reads as true (fmi2TypesPlatform.h,
/// fmi3PlatformTypes.h).
pub trait BooleanValue: Copy + From<bool> + PartialEq + Default {}

impl<T: Copy + From<bool> + PartialEq + Default> BooleanValue for T {}

/// What became of a call that did not succeed, in the core's neutral terms; each boundary
/// turns it into its standard's status (and, for a failed step, its state).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Answered with this status; whatever the call changed is undone (Warning: nothing was
    /// changed, the call went on).
    Status(Status),
    /// A value the instance cannot take (a non-finite continuous state): refused, nothing
    /// changed.
    Rejected,
    /// A step the stepper could not finish: the model stands at the last point the stepper
    /// reached.
    StepFailed,
}

/// A refused call: what became of it and the reason to log.
pub struct Refusal {
    pub outcome: Outcome,
    pub message: String,
}

impl Refusal {
    pub fn new(status: Status, message: impl Into<String>) -> Self {
        Refusal { outcome: Outcome::Status(status), message: message.into() }
    }
}

pub type Answer<T = ()> = Result<T, Refusal>;

pub fn refuse<T>(message: impl Into<String>) -> Answer<T> {
    Err(Refusal::new(Status::Error, message))
}

/// Experiment set up by the master.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub tolerance: Option<f64>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// Everything that defines where an instance is: what fmiXGetFMUState saves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot<M> {
    pub state: u32,
    pub terminate_requested: bool,
    /// Instantiated for Model Exchange (the importer integrates) rather than Co-Simulation.
    pub model_exchange: bool,
    pub experiment: Experiment,
    pub tolerance_param: f64,
    pub model: M,
}

impl<M: Model> Snapshot<M> {
    /// A model at its start values in a new instance.
    pub fn fresh(model: M, model_exchange: bool) -> Self {
        Snapshot {
            state: states::INSTANTIATED,
            terminate_requested: false,
            model_exchange,
            experiment: Experiment { tolerance: None, start_time: 0.0, stop_time: None },
            tolerance_param: model.default_tolerance(),
            model,
        }
    }
}

pub struct Instance<M: Model> {
    /// Name, standard and logger.
    pub core: Core,
    pub now: Snapshot<M>,
    /// The derivatives Model Exchange last asked for, at the current states: a tool may ask
    /// again at the same point, and f is then not evaluated twice. Outside the snapshot, so FMU
    /// states never carry it. Dropped by fmiXSetContinuousStates and by every call that may
    /// change parameters, inputs or the state ([`Instance::checkpoint`]); fmiXSetTime keeps it
    /// (the models are autonomous, and Model Exchange holds the inputs). In place rather than
    /// an Option: the per-evaluation path writes it without a copy.
    derivative_cache: [f64; MAX_STATES],
    cached: bool,
}

impl<M: Model> Instance<M> {
    pub fn new(core: Core, model: M, model_exchange: bool) -> Self {
        let now = Snapshot::fresh(model, model_exchange);
        Instance { core, now, derivative_cache: [0.0; MAX_STATES], cached: false }
    }

    // ---- logging and the call sequence -----------------------------------------------------

    /// Is `function` (its mask of allowed states and interface) allowed now? Inlined into every
    /// exported function: the answer is a few bit tests; the refusal's message is built apart.
    #[inline]
    pub fn check_state(&self, function: &str, mask: u32) -> Answer {
        self.core.check_state(self.now.state, self.now.model_exchange, function, mask)
    }

    /// Keep what a refused call must give back; drop the cached derivatives, which any call that
    /// may change parameters, inputs or the state makes stale.
    pub fn checkpoint(&mut self) -> Snapshot<M> {
        self.cached = false;
        self.now
    }

    pub fn rollback(&mut self, saved: Snapshot<M>) {
        self.now = saved;
    }

    /// A panic in a body: nothing but fmiXFreeInstance is allowed any more.
    pub fn make_fatal(&mut self) {
        self.now.state = states::FATAL;
    }

    fn initializing(&self) -> bool {
        self.now.state & (states::INSTANTIATED | states::INITIALIZATION_MODE) != 0
    }

    // ---- life cycle ------------------------------------------------------------------------

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Answer {
        self.now.experiment = checked_experiment(tolerance, start, stop)?;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Answer {
        self.now.state = states::INITIALIZATION_MODE;
        Ok(())
    }

    /// Set the model's stepper up from the parameters, start values and experiment.
    pub fn exit_initialization_mode(&mut self) -> Answer {
        let (tolerance, source, overridden) = self.tolerance_in_force();
        let s = &mut self.now;
        let (start, stop) = (s.experiment.start_time, s.experiment.stop_time);
        let stepper = s.model.initialize(tolerance, start, stop).or_else(refuse)?;
        s.state = if s.model_exchange { states::EVENT_MODE } else { states::STEP_COMPLETE };
        if s.model_exchange {
            // The importer integrates: the built-in stepper and its tolerance are not used.
            return Ok(());
        }
        let (s, dialect) = (&self.now, self.core.dialect);
        if let Some(parameter) = overridden {
            self.core.log_status(
                &dialect.call("ExitInitializationMode"),
                Status::Warning,
                &format!(
                    "the parameter tolerance = {parameter:e} is not used: {} set the tolerance {tolerance:e}, \
                     which wins over the parameter; to have a tolerance of your own, pass it through the master \
                     (fmpy: simulate_fmu(..., relative_tolerance=...)), or let the master pass the \
                     DefaultExperiment's {:e} and the parameter wins",
                    dialect.experiment_function,
                    s.model.default_tolerance()
                ),
            );
        }
        self.core.debug(category::SOLVER, || {
            format!(
                "{} initialized at t = {start} with {stepper} at tolerance {tolerance:e} (from {source})",
                s.model.identifier()
            )
        });
        Ok(())
    }

    /// The stepper's tolerance, where it comes from, and the parameter's value where the master's
    /// tolerance overrides one the user set. The rule: the master's tolerance
    /// (fmi2SetupExperiment, fmi3EnterInitializationMode) wins, except where it only repeats the
    /// DefaultExperiment's, which fmpy and PyFMI pass when their user gives none: then a
    /// `tolerance` parameter the user set (one other than its start value) wins.
    fn tolerance_in_force(&self) -> (f64, String, Option<f64>) {
        let s = &self.now;
        let (parameter, default) = (s.tolerance_param, s.model.default_tolerance());
        let function = self.core.dialect.experiment_function;
        match s.experiment.tolerance {
            None => (parameter, "parameter tolerance".into(), None),
            Some(master) if parameter != default && master == default => (
                parameter,
                format!("parameter tolerance; {function}'s {master:e} only repeats the DefaultExperiment's"),
                None,
            ),
            Some(master) if parameter != default && master != parameter => (master, function.into(), Some(parameter)),
            Some(master) => (master, function.into(), None),
        }
    }

    pub fn terminate(&mut self) -> Answer {
        self.now.state = states::TERMINATED;
        Ok(())
    }

    pub fn reset(&mut self) -> Answer {
        self.now = Snapshot::fresh(self.now.model.fresh(), self.now.model_exchange);
        Ok(())
    }

    // ---- values ----------------------------------------------------------------------------

    /// The variable of type `ty` behind value reference `vr` in this instance's standard; where
    /// the getter names a type of its own (`typed`: FMI 3.0's "UInt64"), the variable must
    /// have it. Value references are unique over all types, so one of another type is refused
    /// with the variable's name and type.
    fn lookup(&self, ty: VarType, typed: Option<&str>, vr: u32) -> Answer<&'static Variable> {
        let model = &self.now.model;
        let dialect = self.core.dialect;
        let time = model.time_variable();
        let found = (vr as usize)
            .checked_sub(1)
            .and_then(|i| model.variables().get(i))
            .or_else(|| (dialect.time_is_a_variable && vr == time.vr).then_some(time));
        let typed = typed.filter(|_| dialect.typed_accessors);
        let expected = typed.unwrap_or((dialect.generic_type_name)(ty));
        match found {
            None => refuse(format!("unknown {expected} value reference {vr}")),
            Some(v) if v.ty != ty || typed.is_some_and(|t| (dialect.type_name)(v) != t) => {
                refuse(format!("value reference {vr} is {} of type {}, not {expected}", v.name, (dialect.type_name)(v)))
            }
            Some(v) => Ok(v),
        }
    }

    /// May this variable be set now? Inputs always (where the setter is allowed at all);
    /// tunable parameters outside Continuous-Time Mode; other parameters and start values only
    /// before initialization ends (they are fixed).
    fn check_settable(&self, var: &Variable) -> Answer {
        let dialect = self.core.dialect;
        let model_exchange_mode =
            self.now.model_exchange && self.now.state & (states::EVENT_MODE | states::CONTINUOUS_TIME_MODE) != 0;
        match var.causality {
            Causality::Input => Ok(()),
            Causality::Independent => refuse(format!(
                "{} is the independent variable: it is set by {} (startTime), {} and {}, not by a setter",
                var.name,
                dialect.call("EnterInitializationMode"),
                dialect.call("DoStep"),
                dialect.call("SetTime")
            )),
            // FMI 2.0.4 section 3.2.3: in Continuous-Time Mode only continuous inputs may be
            // set; a tunable parameter changes in Event Mode (or Step Complete in Co-Simulation).
            Causality::Parameter if var.variability == Variability::Tunable => {
                if self.now.state == states::CONTINUOUS_TIME_MODE {
                    refuse(format!(
                        "{} is a tunable parameter: in Continuous-Time Mode only continuous inputs can be set (call {} first)",
                        var.name,
                        dialect.call("EnterEventMode")
                    ))
                } else {
                    Ok(())
                }
            }
            _ if matches!(var.binding, Binding::State(_)) && dialect.setter_sets_states && model_exchange_mode => {
                Ok(())
            }
            _ if var.start.is_none() => refuse(format!("{} is calculated by the FMU and cannot be set", var.name)),
            _ if !self.initializing() => refuse(format!(
                "{} is a fixed {} and can only be set before {}",
                var.name,
                if var.causality == Causality::Parameter { "parameter" } else { "start value" },
                dialect.call("ExitInitializationMode")
            )),
            _ => Ok(()),
        }
    }

    /// The first state or computed value of `model` that is not finite, as "name = value".
    fn non_finite(model: &M) -> Option<String> {
        if let Some(i) = model.states().iter().position(|v| !v.is_finite()) {
            return Some(format!("{} = {}", model.state_name(i), model.states()[i]));
        }
        let evaluation = model.evaluate();
        model.variables().iter().find_map(|var| {
            let value = model.computed(var.binding, &evaluation)?;
            (!value.is_finite()).then(|| format!("{} = {value}", var.name))
        })
    }

    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Answer {
        let model = &self.now.model;
        let mut evaluation = None;
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup(VarType::Real, None, *vr)?;
            *value = match var.binding {
                Binding::State(i) => model.states()[i],
                Binding::Tolerance => self.now.tolerance_param,
                Binding::Time => model.time(),
                binding => match model.stored(binding) {
                    Some(v) => v,
                    None => {
                        let e = evaluation.get_or_insert_with(|| model.evaluate());
                        let Some(v) = model.computed(binding, e) else {
                            return refuse(format!("{} is not a Real", var.name));
                        };
                        if !v.is_finite() {
                            return refuse(format!(
                                "{} = {v} at t = {}: the model cannot be evaluated here",
                                var.name,
                                model.time()
                            ));
                        }
                        v
                    }
                },
            };
        }
        Ok(())
    }

    /// Integer values as `T`: i32 for FMI 2.0's Integer (the counters saturate at i32::MAX)
    /// and FMI 3.0's Int32, u64 for FMI 3.0's UInt64 counters.
    pub fn get_integer<T: IntegerValue>(&self, vrs: &[u32], values: &mut [T]) -> Answer {
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup(VarType::Integer, Some(T::TYPE_NAME), *vr)?;
            match self.now.model.integer(var.binding) {
                Some(v) => *value = T::try_from(v).unwrap_or(T::MAX),
                None => return refuse(format!("{} is not an Integer", var.name)),
            }
        }
        Ok(())
    }

    pub fn get_boolean<T: BooleanValue>(&self, vrs: &[u32], values: &mut [T]) -> Answer {
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup(VarType::Boolean, None, *vr)?;
            match self.now.model.boolean(var.binding) {
                Some(b) => *value = T::from(b),
                None => return refuse(format!("{} is not a Boolean", var.name)),
            }
        }
        Ok(())
    }

    /// Set Real values, all or nothing: every value is checked, and the result too (no state
    /// or computed value may become non-finite), before any is stored.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Answer {
        let mut next = self.now;
        let (mut inputs_changed, mut model_changed) = (false, false);
        for (vr, &value) in vrs.iter().zip(values) {
            let var = self.lookup(VarType::Real, None, *vr)?;
            self.check_settable(var)?;
            if !value.is_finite() {
                return refuse(format!("{} = {value} is not finite", var.name));
            }
            match var.binding {
                Binding::State(i) => {
                    model_changed |= next.model.states()[i] != value;
                    next.model.set_state(i, value);
                }
                Binding::Tolerance => {
                    crate::simulation::check_tolerance(value).or_else(refuse)?;
                    next.tolerance_param = value;
                }
                binding => {
                    model_changed |= next.model.stored(binding) != Some(value);
                    inputs_changed |= next.model.store(var, value).or_else(refuse)?;
                }
            }
        }
        if inputs_changed && !self.initializing() {
            next.model.check_operating_point().or_else(refuse)?;
        }
        if inputs_changed && next.state == states::STEP_COMPLETE {
            // A jump of an input is a discontinuity: the stepper's history belongs to the old one.
            next.model.restart();
        }
        // Only a value that changed can make a computed value non-finite: a master that sets the
        // same input at every step pays nothing for the check.
        if model_changed {
            if let Some(problem) = Self::non_finite(&next.model) {
                return refuse(format!("refused: with these values {problem} (not finite); nothing was set"));
            }
        }
        self.now = next;
        Ok(())
    }

    pub fn set_integer<T: IntegerValue>(&mut self, vrs: &[u32], values: &[T]) -> Answer {
        let mut next = self.now.model;
        for (vr, value) in vrs.iter().zip(values) {
            let var = self.lookup(VarType::Integer, Some(T::TYPE_NAME), *vr)?;
            self.check_settable(var)?;
            next.set_integer(var, (*value).into()).or_else(refuse)?;
        }
        self.now.model = next;
        Ok(())
    }

    pub fn set_boolean<T: BooleanValue>(&mut self, vrs: &[u32], values: &[T]) -> Answer {
        let mut next = self.now.model;
        for (vr, &value) in vrs.iter().zip(values) {
            let var = self.lookup(VarType::Boolean, None, *vr)?;
            self.check_settable(var)?;
            next.set_boolean(var, value != T::default()).or_else(refuse)?;
        }
        self.now.model = next;
        Ok(())
    }

    /// fmi2SetRealInputDerivatives: first derivatives of inputs for the next step, all or
    /// nothing.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Answer {
        let mut next = self.now.model;
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let var = self.lookup(VarType::Real, None, vr)?;
            if var.causality != Causality::Input {
                return refuse(format!("{} is not an input", var.name));
            }
            if order != 1 {
                return refuse(format!(
                    "derivative order {order} for {}: only order 1 is supported (maxInputDerivativeOrder 1)",
                    var.name
                ));
            }
            if !value.is_finite() {
                return refuse(format!("derivative of {} = {value} is not finite", var.name));
            }
            next.set_input_rate(var, value).or_else(refuse)?;
        }
        self.now.model = next;
        Ok(())
    }

    /// Input derivatives hold for one communication step; afterwards inputs are held again
    /// unless the master sets new ones.
    pub fn clear_input_derivatives(&mut self) {
        self.now.model.clear_input_rates();
    }

    /// First derivatives of outputs at the current communication point: a state's from f, a
    /// computed output's along the solution ([`Model::rates`]).
    pub fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> Answer {
        let model = &self.now.model;
        // Each computed only if a variable asks for it: a state's derivative from f, a computed
        // output's along the solution.
        let (mut dx, mut rates) = (None, None);
        for ((vr, &order), value) in vrs.iter().zip(orders).zip(values.iter_mut()) {
            let var = self.lookup(VarType::Real, None, *vr)?;
            if var.causality != Causality::Output {
                return refuse(format!("{} is not an output", var.name));
            }
            if order != 1 {
                return refuse(format!(
                    "derivative order {order} of {}: only order 1 is provided (maxOutputDerivativeOrder=\"1\")",
                    var.name
                ));
            }
            *value = match var.binding {
                Binding::State(i) => dx.get_or_insert_with(|| self.derivatives())[i],
                binding => match model.computed(binding, rates.get_or_insert_with(|| model.rates())) {
                    Some(v) if v.is_finite() => v,
                    Some(v) => return refuse(format!("the derivative of {} = {v} is not finite", var.name)),
                    None => return refuse(format!("{} has no time derivative", var.name)),
                },
            };
        }
        Ok(())
    }

    // ---- stepping --------------------------------------------------------------------------

    /// One communication step. A step the stepper cannot finish (its states would become
    /// non-finite, its step size underflows, ...) answers [`Outcome::StepFailed`] with the model
    /// where the stepper stopped. The computed values at the step's end are not evaluated here:
    /// each is checked where it is answered (GetReal, GetDerivatives, GetRealOutputDerivatives),
    /// since an evaluation on every step would cost an interpolating run, whose steps are cheap,
    /// a large share of its time.
    pub fn do_step(&mut self, current: f64, step: f64) -> Answer {
        let t = self.now.model.time();
        let target = checked_step(current, step, t, self.now.experiment.stop_time)?;
        let work = self.now.model.stepper_work();
        let result = self.now.model.step_to(target);
        self.log_work(&work, target, result.is_ok());
        match result {
            Ok(()) => Ok(()),
            Err(StepFailure::Refused(why)) => refuse(why),
            Err(StepFailure::Failed(why)) => Err(Refusal { outcome: Outcome::StepFailed, message: why }),
        }
    }

    /// logSolver's and logStepperSwitch's report of a step to `target`, from the stepper's
    /// work before it.
    fn log_work(&self, before: &crate::contract::StepperWork, target: f64, reached: bool) {
        let now = self.now.model.stepper_work();
        let (switch, switches) = (now.switch, now.switch.switches.saturating_sub(before.switch.switches));
        if switches > 0 {
            self.core.debug(category::STEPPER_SWITCH, || {
                let (at, h_lambda) = switch.last_switch.unwrap_or((f64::NAN, f64::NAN));
                let (method, why) = if switch.explicit {
                    ("DOP853", "the Jacobian's spectral radius times the step size stayed below 3")
                } else {
                    ("Rodas5P", "DOP853's stiffness test found its steps limited by stability")
                };
                format!(
                    "{switches} switch(es) in the step to t = {target}; the last at t = {at}: {method} takes over \
                     ({why}; |h lambda| = {h_lambda:.3})"
                )
            });
        }
        if reached {
            self.core.debug(category::SOLVER, || {
                let (s, b) = (now.stats, before.stats);
                format!(
                    "t = {target}: {} steps ({} rejected), {} f evaluations, next h = {:e}",
                    s.accepted_steps - b.accepted_steps,
                    s.rejected_steps - b.rejected_steps,
                    s.rhs_evaluations - b.rhs_evaluations,
                    now.h_next.unwrap_or(f64::NAN)
                )
            });
        }
    }

    pub fn n_states(&self) -> usize {
        self.now.model.n_states()
    }

    pub fn last_successful_time(&self) -> f64 {
        self.now.model.time()
    }

    // ---- Model Exchange: the importer's integrator owns time and state ---------------------

    #[cold]
    #[inline(never)]
    fn wrong_length<T>(&self, what: &str, n: usize) -> Answer<T> {
        refuse(format!("{what}: nx = {n}, this FMU has {} continuous states", self.n_states()))
    }

    fn check_length(&self, what: &str, n: usize) -> Answer {
        if n == self.n_states() {
            Ok(())
        } else {
            self.wrong_length(what, n)
        }
    }

    pub fn set_time(&mut self, t: f64) -> Answer {
        if !t.is_finite() {
            return refuse(format!("time = {t} is not finite"));
        }
        self.now.model.set_time(t);
        Ok(())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Answer {
        self.check_length("x", x.len())?;
        // One pass that the compiler unrolls where the length is the room's (the table's 12);
        // the position only when there is something to say.
        let finite = match <&[f64; MAX_STATES]>::try_from(x) {
            Ok(full) => all_finite(full),
            Err(_) => x.iter().all(|v| v.is_finite()),
        };
        if !finite {
            return self.non_finite_state(x);
        }
        self.now.model.set_states(x);
        self.cached = false;
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn non_finite_state(&self, x: &[f64]) -> Answer {
        let i = x.iter().position(|v| !v.is_finite()).unwrap_or(0);
        let message = format!("state {} = {} is not finite", self.now.model.state_name(i), x[i]);
        Err(Refusal { outcome: Outcome::Rejected, message })
    }

    pub fn get_continuous_states(&self, x: &mut [f64]) -> Answer {
        self.check_length("x", x.len())?;
        x.copy_from_slice(self.now.model.states());
        Ok(())
    }

    fn derivatives(&self) -> [f64; MAX_STATES] {
        let mut dx = [0.0; MAX_STATES];
        self.now.model.derivatives(&mut dx);
        dx
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Answer {
        self.check_length("derivatives", dx.len())?;
        if !self.cached {
            self.now.model.derivatives(&mut self.derivative_cache);
            // Entries past the model's states are zero: the whole room is checked at once.
            if !all_finite(&self.derivative_cache) {
                return self.non_finite_derivative(&self.derivative_cache);
            }
            self.cached = true;
        }
        match <&mut [f64; MAX_STATES]>::try_from(&mut *dx) {
            Ok(full) => *full = self.derivative_cache,
            Err(_) => dx.copy_from_slice(&self.derivative_cache[..dx.len()]),
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn non_finite_derivative(&self, d: &[f64]) -> Answer {
        let i = d.iter().position(|v| !v.is_finite()).unwrap_or(0);
        let model = &self.now.model;
        refuse(format!(
            "the derivative of {} = {} at t = {}: the model cannot be evaluated at these states",
            model.state_name(i),
            d[i],
            model.time()
        ))
    }

    pub fn get_nominals(&self, x: &mut [f64]) -> Answer {
        self.check_length("x_nominal", x.len())?;
        x.copy_from_slice(self.now.model.nominals());
        Ok(())
    }

    /// Directional derivative of Real unknowns (states, derivatives, outputs) with respect to
    /// states and inputs (in Initialization Mode also parameters), exactly ([`Model::directional`]).
    pub fn directional_derivative(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> Answer {
        let (mut seeds, mut parameters) = (Seeds::default(), vec![]);
        // FMI 2.0.4 section 2.1.9: in Initialization Mode the knowns are those of
        // <InitialUnknowns>, which include the parameters; afterwards states and inputs.
        let initializing = self.now.state == states::INITIALIZATION_MODE;
        for (vr, &dv) in knowns.iter().zip(seed) {
            let var = self.lookup(VarType::Real, None, *vr)?;
            if !dv.is_finite() {
                return refuse(format!("seed of {} = {dv} is not finite", var.name));
            }
            match (var.binding, var.binding.input_index()) {
                (Binding::State(i), _) => seeds.states[i] += dv,
                (_, Some(k)) => seeds.inputs[k] += dv,
                _ if var.causality == Causality::Parameter && initializing => parameters.push((var, dv)),
                _ if var.causality == Causality::Parameter => {
                    return refuse(format!(
                        "{} is a parameter: a known only in Initialization Mode (<InitialUnknowns>)",
                        var.name
                    ))
                }
                _ => {
                    return refuse(format!("{} is not a known (a continuous state, an input or a parameter)", var.name))
                }
            }
        }
        let model = &self.now.model;
        let derivative = parameters.iter().fold(model.directional(&seeds), |d, &(var, seed)| {
            d.combine(1.0, &parameter_derivative(model, var, seed), 1.0)
        });
        for (vr, value) in unknowns.iter().zip(out.iter_mut()) {
            let var = self.lookup(VarType::Real, None, *vr)?;
            *value = match var.binding {
                Binding::State(i) => seeds.states[i],
                binding => match model.computed(binding, &derivative) {
                    Some(v) => v,
                    None => {
                        return refuse(format!(
                            "{} is not an unknown of the model (a state, derivative or output)",
                            var.name
                        ))
                    }
                },
            };
        }
        Ok(())
    }

    /// The adjoint derivative (FMI 3.0.2 section 2.2.11): `sensitivity[j] = sum_i seed[i] *
    /// d unknown_i / d known_j`, the transpose of the same exact Jacobian that
    /// [`Instance::directional_derivative`] applies, one column per known.
    pub fn adjoint_derivative(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> Answer {
        if let Some(i) = seed.iter().position(|v| !v.is_finite()) {
            return refuse(format!("seed[{i}] = {} is not finite", seed[i]));
        }
        let mut column = vec![0.0; unknowns.len()];
        for (j, known) in knowns.iter().enumerate() {
            self.directional_derivative(unknowns, std::slice::from_ref(known), &[1.0], &mut column)?;
            out[j] = seed.iter().zip(&column).map(|(s, c)| s * c).sum();
        }
        Ok(())
    }
}

impl<M: Saves> Instance<M> {
    /// fmiXSetFMUState: refused (nothing changed) when the state cannot be this instance's: made
    /// by another model, or for the other interface (Model Exchange / Co-Simulation).
    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> Answer {
        if snapshot.model.identifier() != self.now.model.identifier() {
            return refuse("the FMU state was made by an instance of another model");
        }
        if snapshot.model_exchange != self.now.model_exchange {
            return refuse(
                "the FMU state belongs to an instance of the other interface (Model Exchange / Co-Simulation)",
            );
        }
        self.now = *snapshot;
        Ok(())
    }

    /// fmiXDeSerializeFMUState's parse, for this instance's model.
    pub fn deserialize(&self, bytes: &[u8]) -> Answer<Snapshot<M>> {
        saved::deserialize(bytes, &self.now.model).or_else(|e| refuse(format!("refused: {e}")))
    }
}

/// The change of every computed value with the Real parameter `var`, times `seed`: central
/// differences in the parameter, Richardson-extrapolated (error O(h^4) with h = 1e-4 of the
/// parameter's size: ~1e-12 relative, round-off included); states and inputs stay. The models
/// are smooth in their parameters, and a parameter without a model value (tolerance) moves nothing.
fn parameter_derivative<M: Model>(model: &M, var: &Variable, seed: f64) -> M::Evaluation {
    let value = model.stored(var.binding).unwrap_or(0.0);
    let h = 1e-4 * value.abs().max(1e-3 * var.start.unwrap_or(0.0).abs()).max(1e-6);
    let at = |x: f64| model.with_parameter(var.binding, x).evaluate();
    let central = |h: f64| at(value + h).combine(0.5 * seed / h, &at(value - h), -0.5 * seed / h);
    central(h / 2.0).combine(4.0 / 3.0, &central(h), -1.0 / 3.0)
}

/// Are all of `x` finite? Their sum is finite when they are, and NaN or infinite when one is
/// not; summed in two independent lanes (which the compiler keeps in one vector register) it is
/// a few additions on Model Exchange's per-evaluation path. Finite values whose sum overflows are
/// settled by the exact test, off that path.
#[inline]
fn all_finite(x: &[f64; MAX_STATES]) -> bool {
    let mut lanes = [0.0f64; 2];
    for pair in x.chunks_exact(2) {
        lanes[0] += pair[0];
        lanes[1] += pair[1];
    }
    (lanes[0] + lanes[1]).is_finite() || each_finite(x)
}

#[cold]
#[inline(never)]
fn each_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// The experiment of fmi2SetupExperiment / fmi3EnterInitializationMode, checked.
pub fn checked_experiment(tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Answer<Experiment> {
    if !start.is_finite() {
        return refuse(format!("startTime = {start} is not finite"));
    }
    if let Some(tol) = tolerance {
        crate::simulation::check_tolerance(tol).or_else(refuse)?;
    }
    if let Some(stop) = stop {
        if !(stop.is_finite() && stop >= start) {
            return refuse(format!("stopTime = {stop} must be finite and not before startTime = {start}"));
        }
    }
    Ok(Experiment { tolerance, start_time: start, stop_time: stop })
}

/// The target time of a communication step from `current` by `step`, for an instance at time
/// `t` with stop time `stop`; refused when the step is not positive, does not start at the
/// instance's time or passes the stop time.
pub fn checked_step(current: f64, step: f64, t: f64, stop: Option<f64>) -> Answer<f64> {
    if !(step.is_finite() && step > 0.0) {
        return refuse(format!("communicationStepSize = {step} must be positive and finite"));
    }
    if !current.is_finite() || (current - t).abs() > 1e-9 * t.abs().max(1.0) {
        return refuse(format!("currentCommunicationPoint = {current} does not match the FMU's time {t}"));
    }
    let target = current + step;
    if let Some(stop) = stop {
        if target > stop + 1e-9 * stop.abs().max(1.0) {
            return refuse(format!("the step to {target} would pass the stop time {stop}"));
        }
    }
    Ok(target)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{variables::by_name, Table};

    fn running() -> Instance<Table> {
        let core = Core::new("t".into(), &crate::fmi2::DIALECT, None, false);
        let mut inst = Instance::new(core, Table::default(), false);
        assert!(inst.enter_initialization_mode().is_ok() && inst.exit_initialization_mode().is_ok());
        assert!(inst.do_step(0.0, 0.05).is_ok());
        inst
    }

    #[test]
    fn a_changed_input_restarts_the_error_history_an_unchanged_one_does_not() {
        let omega0 = by_name("omega0").unwrap().vr;
        let mut inst = running();
        let integrator = |inst: &Instance<Table>| *inst.now.model.sim.integrator.rosenbrock();
        assert!(integrator(&inst).stepping.h_next.is_some());
        assert!(integrator(&inst).last_accepted.is_some());
        assert!(inst.set_real(&[omega0], &[314.0]).is_ok());
        assert!(integrator(&inst).last_accepted.is_some(), "same value: nothing changed, no restart");
        let h = integrator(&inst).stepping.h_next;
        assert!(inst.set_real(&[omega0], &[300.0]).is_ok());
        assert!(integrator(&inst).last_accepted.is_none(), "a jump forgets the error history");
        assert!(integrator(&inst).stepping.dense.is_none());
        assert_eq!(integrator(&inst).stepping.h_next, h, "and keeps the step size to try");
        assert!(inst.do_step(0.05, 0.05).is_ok());
    }

    #[test]
    fn a_tunable_load_can_change_during_the_run_a_fixed_parameter_cannot() {
        let m_load = by_name("m_load").unwrap().vr;
        let m1 = by_name("m1").unwrap().vr;
        let mut inst = running();
        assert!(inst.set_real(&[m_load], &[100.0]).is_ok());
        assert_eq!(inst.now.model.sim.model.params().m_load, 100.0);
        assert!(inst.now.model.sim.integrator.rosenbrock().last_accepted.is_none());
        assert!(inst.set_real(&[m1], &[300.0]).is_err());
    }
}
