//! The instance core shared by the FMI 2.0 and FMI 3.0 boundaries: one FMU instance with its
//! call-sequence state, its logger and its values, the table of variables and the serialized
//! FMU state.
//!
//! Everything here is safe Rust; the exported functions of [`crate::fmi2`] and [`crate::fmi3`]
//! translate C arguments into the calls below (the second standard is a thin layer, not a
//! second instance). A refused call (illegal in the current state, bad arguments, bad values)
//! answers Error with a logged reason and changes nothing, so the instance stays usable.

mod core;
pub mod serialize;
pub mod variables;

pub use self::core::Core;

use crate::boundary::Guarded;

use crate::model::{Inputs, Outputs, State, VibrationTable};
use crate::simulation::{Simulation, SolverSettings};
use variables::{Binding, Causality, Derived, InputId, VarType, Variability, Variable};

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

/// The interface an instance was made through: it decides the names in messages, how value
/// references map to variables, and the two places where the standards differ in behaviour (a
/// failed step, non-finite continuous states).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Api {
    Fmi2,
    Fmi3,
}

impl Api {
    /// The standard's name of function `name` (without prefix): `ExitInitializationMode` ->
    /// `fmi2ExitInitializationMode`.
    pub fn call(self, name: &str) -> String {
        match self {
            Api::Fmi2 => format!("fmi2{name}"),
            Api::Fmi3 => format!("fmi3{name}"),
        }
    }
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

/// Log categories offered in the modelDescription.xml.
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    ("logStatusError", "Calls that return Error or Fatal"),
    ("logStatusWarning", "Warnings: calls that return Warning, and importer mistakes the FMU tolerates"),
    ("logStatusDiscard", "Calls that return Discard (a step the stepper cannot complete)"),
    ("logCalls", "Every call into the FMU, with its arguments"),
    ("logSolver", "Work of the stepper in each communication step"),
    (
        "logStepperSwitch",
        "solver_method auto: each hand-over between DOP853 and Rodas5P, with the time and the |h lambda| that decided it",
    ),
];

/// An integer type of a getter or setter: FMI 2.0's Integer and FMI 3.0's Int32 (i32), FMI 3.0's
/// UInt64 (u64).
pub trait IntegerValue: Copy {
    /// The FMI 3.0 type name a variable must have to be read or written as this type.
    const FMI3_TYPE: &'static str;
    /// A count or an index, saturated where the type is too narrow.
    fn from_count(count: u64) -> Self;
    fn as_i128(self) -> i128;
}

impl IntegerValue for i32 {
    const FMI3_TYPE: &'static str = "Int32";
    fn from_count(count: u64) -> Self {
        count.min(i32::MAX as u64) as i32
    }
    fn as_i128(self) -> i128 {
        self as i128
    }
}

impl IntegerValue for u64 {
    const FMI3_TYPE: &'static str = "UInt64";
    fn from_count(count: u64) -> Self {
        count
    }
    fn as_i128(self) -> i128 {
        self as i128
    }
}

/// A boolean as a boundary passes it: FMI 2.0's fmi2Boolean (a C int) and FMI 3.0's fmi3Boolean
/// (a C99 bool, read as a byte so that a value other than 0 or 1 is not undefined behaviour);
/// any non-zero value is true (fmi2TypesPlatform.h, fmi3PlatformTypes.h).
pub trait BooleanValue: Copy {
    fn from_bool(b: bool) -> Self;
    fn is_true(self) -> bool;
}

impl BooleanValue for i32 {
    fn from_bool(b: bool) -> Self {
        b as i32
    }
    fn is_true(self) -> bool {
        self != 0
    }
}

impl BooleanValue for u8 {
    fn from_bool(b: bool) -> Self {
        b as u8
    }
    fn is_true(self) -> bool {
        self != 0
    }
}

impl BooleanValue for bool {
    fn from_bool(b: bool) -> Self {
        b
    }
    fn is_true(self) -> bool {
        self
    }
}

/// A refused call: the status to answer and the reason to log.
pub struct Refusal {
    pub status: Status,
    pub message: String,
}

pub type Answer<T = ()> = Result<T, Refusal>;

pub fn refuse<T>(message: impl Into<String>) -> Answer<T> {
    Err(Refusal { status: Status::Error, message: message.into() })
}

/// Experiment set up by the master.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub tolerance: Option<f64>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// Everything that defines where an instance is: what fmi2GetFMUstate saves. The parameters are
/// those of `sim.model`, before initialization as well (one copy, nothing to keep in step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    pub state: u32,
    pub tolerance_param: f64,
    pub method: usize,
    pub experiment: Experiment,
    pub sim: Simulation,
    pub terminate_requested: bool,
    /// Instantiated for Model Exchange (the importer integrates) rather than Co-Simulation.
    pub model_exchange: bool,
}

pub struct Instance {
    /// Name, interface and logger: what every model's instance has (`core.rs`).
    pub core: Core,
    pub now: Snapshot,
    /// The derivatives Model Exchange last asked for, at the current states: a tool may ask
    /// again at the same point (after an output, or through another function), and f is then
    /// not evaluated twice. Outside the snapshot, so FMU states never carry it. Dropped by
    /// fmiXSetContinuousStates and by every call that may change parameters, inputs or the state
    /// (`boundary::guarded`); fmiXSetTime keeps it (the model is autonomous: in Model Exchange
    /// the inputs are held, there are no input derivatives).
    pub derivative_cache: Option<State>,
}

fn fresh_snapshot(model_exchange: bool) -> Snapshot {
    Snapshot {
        state: states::INSTANTIATED,
        tolerance_param: crate::simulation::DEFAULT_TOLERANCE,
        method: 0,
        experiment: Experiment { tolerance: None, start_time: 0.0, stop_time: None },
        sim: Simulation::new(
            VibrationTable::default(),
            Inputs::default(),
            &SolverSettings::default(),
            0.0,
            State::zeros(),
        ),
        terminate_requested: false,
        model_exchange,
    }
}

impl Instance {
    pub fn new(name: String, api: Api, logger: Option<LogSink>, logging_on: bool, model_exchange: bool) -> Self {
        Self::with_core(Core::new(name, api, logger, logging_on), model_exchange)
    }

    pub fn with_core(core: Core, model_exchange: bool) -> Self {
        Instance { core, now: fresh_snapshot(model_exchange), derivative_cache: None }
    }

    // ---- logging and the call sequence (the shared core; log, log_call and log_refusal come
    // with boundary::Guarded) ----------------------------------------------------------------

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Answer {
        self.core.set_debug_logging(on, categories)
    }

    /// Is `function` (its mask of allowed states and interface) allowed now? Inlined into every
    /// exported function: the answer is a few bit tests; the refusal's message is built apart.
    #[inline]
    pub fn check_state(&self, function: &str, mask: u32) -> Answer {
        self.core.check_state(self.now.state, self.now.model_exchange, function, mask)
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Answer {
        self.now.experiment = checked_experiment(tolerance, start, stop)?;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Answer {
        self.now.state = states::INITIALIZATION_MODE;
        Ok(())
    }

    /// Build the simulation from the parameters, start values and experiment.
    pub fn exit_initialization_mode(&mut self) -> Answer {
        let s = &mut self.now;
        s.sim.model.params().validate().or_else(refuse)?;
        s.sim.inputs.validate_with(s.sim.model.params()).or_else(refuse)?;
        let tolerance = s.experiment.tolerance.unwrap_or(s.tolerance_param);
        let (table, auto) = crate::simulation::method_settings(s.method);
        let settings = SolverSettings { tolerance, tableau: table, auto, ..SolverSettings::default() };
        let y0 = *s.sim.state();
        let inputs = s.sim.inputs;
        let (rates, interpolate) = (s.sim.rates, s.sim.interpolate);
        s.sim = Simulation::new(s.sim.model, inputs, &settings, s.experiment.start_time, y0);
        s.sim.rates = rates;
        s.sim.interpolate = interpolate;
        s.sim.stop_time = s.experiment.stop_time.unwrap_or(f64::INFINITY);
        s.state = if s.model_exchange { states::EVENT_MODE } else { states::STEP_COMPLETE };
        if s.model_exchange {
            // The importer integrates; the built-in stepper is not used, so nothing to report.
            return Ok(());
        }
        let message = format!(
            "initialized at t = {} with {} at tolerance {tolerance:e} ({})",
            s.experiment.start_time,
            settings.tableau.name,
            if s.experiment.tolerance.is_none() {
                "from parameter tolerance".to_string()
            } else if self.core.api == Api::Fmi2 {
                "from fmi2SetupExperiment".to_string()
            } else {
                "from fmi3EnterInitializationMode".to_string()
            }
        );
        self.log(Status::Ok, "logSolver", &message);
        Ok(())
    }

    pub fn terminate(&mut self) -> Answer {
        self.now.state = states::TERMINATED;
        Ok(())
    }

    pub fn reset(&mut self) -> Answer {
        self.now = fresh_snapshot(self.now.model_exchange);
        Ok(())
    }

    // ---- values --------------------------------------------------------------------------

    /// The variable of type `ty` behind value reference `vr`, in this instance's interface.
    /// The value references are unique over all types in both interfaces (since 0.2.0), so a
    /// value reference of another type is refused with the variable's name and type; in FMI 3.0
    /// the getter's type must be the variable's ([`Variable::fmi3_type`]: `fmi3` names that
    /// type, e.g. "UInt64"), and `time` is a variable there.
    fn lookup(&self, ty: VarType, vr: u32) -> Answer<&'static Variable> {
        self.lookup_typed(ty, None, vr)
    }

    fn lookup_typed(&self, ty: VarType, fmi3: Option<&str>, vr: u32) -> Answer<&'static Variable> {
        let (found, expected, actual): (_, &str, fn(&Variable) -> &'static str) = match self.core.api {
            Api::Fmi2 => (variables::find(vr), ty.name(), |v| v.ty.name()),
            Api::Fmi3 => (
                variables::find_fmi3(vr),
                fmi3.unwrap_or(match ty {
                    VarType::Real => "Float64",
                    VarType::Integer => "Int32",
                    VarType::Boolean => "Boolean",
                }),
                Variable::fmi3_type,
            ),
        };
        match found {
            None if self.core.api == Api::Fmi2 => refuse(format!("unknown {expected} value reference {vr}")),
            None => refuse(format!("unknown value reference {vr}")),
            Some(v) if v.ty != ty || (self.core.api == Api::Fmi3 && fmi3.is_some() && v.fmi3_type() != expected) => {
                refuse(format!("value reference {vr} is {} of type {}, not {expected}", v.name, actual(v)))
            }
            Some(v) => Ok(v),
        }
    }

    fn outputs(&self) -> Outputs {
        // Before initialization the state is the start state and the model holds the parameters
        // set so far.
        self.now.sim.model.outputs(self.now.sim.state(), &self.now.sim.inputs)
    }

    fn derived_value(&self, d: Derived, out: &Outputs) -> f64 {
        variables::derived_value(d, out, self.now.sim.model.params().g)
    }

    fn input_value(&self, id: InputId) -> f64 {
        self.now.sim.inputs.get(id as usize)
    }

    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Answer {
        let mut outputs: Option<Outputs> = None;
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup(VarType::Real, *vr)?;
            *value = match var.binding {
                Binding::State(i) => self.now.sim.state()[i],
                Binding::Param(info) => (info.get)(self.now.sim.model.params()),
                Binding::Tolerance => self.now.tolerance_param,
                Binding::Input(id) => self.input_value(id),
                Binding::Derived(d) => {
                    let out = *outputs.get_or_insert_with(|| self.outputs());
                    self.derived_value(d, &out)
                }
                Binding::Time => self.now.sim.time(),
                _ => return refuse(format!("{} is not a Real", var.name)),
            };
        }
        Ok(())
    }

    /// Integer values as `T`: i32 for FMI 2.0's Integer (the counters saturate at i32::MAX)
    /// and FMI 3.0's Int32, u64 for FMI 3.0's UInt64 counters.
    pub fn get_integer<T: IntegerValue>(&self, vrs: &[u32], values: &mut [T]) -> Answer {
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup_typed(VarType::Integer, Some(T::FMI3_TYPE), *vr)?;
            let stats = &self.now.sim.integrator.stats;
            let counter = T::from_count;
            *value = match var.binding {
                Binding::SolverMethod => T::from_count(self.now.method as u64),
                Binding::SolverStat(0) => counter(stats.accepted_steps),
                Binding::SolverStat(1) => counter(stats.rejected_steps),
                Binding::SolverStat(2) => counter(stats.rhs_evaluations),
                Binding::SolverStat(3) => counter(stats.jacobian_evaluations),
                Binding::SolverStat(_) => counter(stats.lu_decompositions),
                _ => return refuse(format!("{} is not an Integer", var.name)),
            };
        }
        Ok(())
    }

    pub fn get_boolean<T: BooleanValue>(&self, vrs: &[u32], values: &mut [T]) -> Answer {
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup(VarType::Boolean, *vr)?;
            let b = match var.binding {
                Binding::GravityAsPrinted => self.now.sim.model.params().gravity_as_printed,
                Binding::ExternalTorque => self.now.sim.model.params().external_torque,
                Binding::ExactKinematics => self.now.sim.model.params().exact_kinematics,
                Binding::InterpolateCommunicationPoints => self.now.sim.interpolate,
                _ => return refuse(format!("{} is not a Boolean", var.name)),
            };
            *value = T::from_bool(b);
        }
        Ok(())
    }

    /// First derivatives of outputs at the current communication point (inputs held): states
    /// from f(y) exactly, derived outputs along the solution (`VibrationTable::output_rates`).
    pub fn get_output_derivatives(&self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> Answer {
        let model = &self.now.sim.model;
        let (y, inputs) = (self.now.sim.state(), &self.now.sim.inputs);
        let dy = model.derivatives(y, inputs);
        let mut rates: Option<Outputs> = None;
        for ((vr, &order), value) in vrs.iter().zip(orders).zip(values.iter_mut()) {
            let var = self.lookup(VarType::Real, *vr)?;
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
                Binding::State(i) => dy[i],
                Binding::Derived(d) => {
                    let r = *rates.get_or_insert_with(|| model.output_rates(y, inputs));
                    self.derived_value(d, &r)
                }
                _ => return refuse(format!("{} has no time derivative", var.name)),
            };
        }
        Ok(())
    }

    fn initializing(&self) -> bool {
        self.now.state & (states::INSTANTIATED | states::INITIALIZATION_MODE) != 0
    }

    /// May this variable be set now? Inputs always (where SetReal is allowed at all); parameters
    /// and start values only before initialization ends (they are fixed).
    fn check_settable(&self, var: &Variable) -> Answer {
        match var.causality {
            Causality::Input => Ok(()),
            Causality::Independent => refuse(format!(
                "{} is the independent variable: it is set by fmi3EnterInitializationMode (startTime), fmi3DoStep \
                 and fmi3SetTime, not by a setter",
                var.name
            )),
            // FMI 2.0.4 section 3.2.3: in Continuous-Time Mode only continuous inputs may be
            // set; a tunable parameter changes in Event Mode (or Step Complete in Co-Simulation).
            Causality::Parameter if var.variability == Variability::Tunable => {
                if self.now.state == states::CONTINUOUS_TIME_MODE {
                    refuse(format!(
                        "{} is a tunable parameter: in Continuous-Time Mode only continuous inputs can be set (call {} first)",
                        var.name,
                        self.core.api.call("EnterEventMode")
                    ))
                } else {
                    Ok(())
                }
            }
            // FMI 3.0.2 section 3.2.1 (Continuous-Time Mode) and 2.3.6 (Event Mode): the
            // importer may set continuous-time states with fmi3SetFloat64 as well.
            _ if matches!(var.binding, Binding::State(_))
                && self.core.api == Api::Fmi3
                && self.now.model_exchange
                && self.now.state & (states::EVENT_MODE | states::CONTINUOUS_TIME_MODE) != 0 =>
            {
                Ok(())
            }
            _ if var.start.is_none() => refuse(format!("{} is calculated by the FMU and cannot be set", var.name)),
            _ if !self.initializing() => refuse(format!(
                "{} is a fixed {} and can only be set before {}",
                var.name,
                if var.causality == Causality::Parameter { "parameter" } else { "start value" },
                self.core.api.call("ExitInitializationMode")
            )),
            _ => Ok(()),
        }
    }

    /// Set Real values, all or nothing: every value is checked before any is stored.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Answer {
        let mut next = self.now;
        let mut inputs_changed = false;
        for (vr, &value) in vrs.iter().zip(values) {
            let var = self.lookup(VarType::Real, *vr)?;
            self.check_settable(var)?;
            if !value.is_finite() {
                return refuse(format!("{} = {value} is not finite", var.name));
            }
            match var.binding {
                Binding::State(i) => next.sim.set_state(i, value),
                Binding::Param(info) => {
                    if !info.range.contains(value) {
                        return refuse(format!(
                            "{} = {value} is outside its admissible range {}",
                            var.name,
                            info.range.describe()
                        ));
                    }
                    next.sim.model.update_params(|p| (info.set)(p, value));
                    // A tunable parameter changed during the run is a jump like an input's.
                    inputs_changed |= (info.get)(self.now.sim.model.params()) != value;
                }
                Binding::Tolerance => {
                    crate::simulation::check_tolerance(value).or_else(refuse)?;
                    next.tolerance_param = value;
                }
                Binding::Input(id) => {
                    let inputs = &mut next.sim.inputs;
                    let old = self.input_value(id);
                    inputs.set(id as usize, value);
                    inputs.validate().or_else(refuse)?;
                    inputs_changed |= old != value;
                }
                _ => return refuse(format!("{} is not a Real", var.name)),
            }
        }
        if inputs_changed && !self.initializing() {
            // The supply as a whole (after every value of this call) must be an operating point
            // of the motor; before fmi2ExitInitializationMode, where omega_nom may still change,
            // that check waits for fmi2ExitInitializationMode.
            next.sim.inputs.validate_with(next.sim.model.params()).or_else(refuse)?;
        }
        if inputs_changed && next.state == states::STEP_COMPLETE {
            // A jump of an input is a discontinuity: the step-size history and the dense output
            // belong to the old input and must not be carried across it.
            next.sim.restart();
        }
        self.now = next;
        Ok(())
    }

    pub fn set_integer<T: IntegerValue>(&mut self, vrs: &[u32], values: &[T]) -> Answer {
        let mut next = self.now;
        for (vr, value) in vrs.iter().zip(values) {
            let var = self.lookup_typed(VarType::Integer, Some(T::FMI3_TYPE), *vr)?;
            let value = value.as_i128();
            self.check_settable(var)?;
            match var.binding {
                Binding::SolverMethod => {
                    if value < 0 || value >= crate::simulation::METHODS as i128 {
                        return refuse(format!(
                            "solver_method = {value} is not one of 0..={}",
                            crate::simulation::METHODS - 1
                        ));
                    }
                    next.method = value as usize;
                }
                _ => return refuse(format!("{} is not an Integer", var.name)),
            }
        }
        self.now = next;
        Ok(())
    }

    pub fn set_boolean<T: BooleanValue>(&mut self, vrs: &[u32], values: &[T]) -> Answer {
        let mut next = self.now;
        for (vr, &value) in vrs.iter().zip(values) {
            let var = self.lookup(VarType::Boolean, *vr)?;
            self.check_settable(var)?;
            let b = value.is_true();
            match var.binding {
                Binding::GravityAsPrinted => next.sim.model.update_params(|p| p.gravity_as_printed = b),
                Binding::ExternalTorque => next.sim.model.update_params(|p| p.external_torque = b),
                Binding::ExactKinematics => next.sim.model.update_params(|p| p.exact_kinematics = b),
                Binding::InterpolateCommunicationPoints => next.sim.interpolate = b,
                _ => return refuse(format!("{} is not a Boolean", var.name)),
            }
        }
        self.now = next;
        Ok(())
    }

    // ---- stepping ------------------------------------------------------------------------

    pub fn do_step(&mut self, current: f64, step: f64) -> Answer {
        let t = self.now.sim.time();
        let target = checked_step(current, step, t, self.now.experiment.stop_time)?;
        if self.now.sim.rates.iter().any(|r| *r != 0.0) {
            // The ramp is linear, so omega0 and u_supply are monotone over the step and
            // psi = u omega_nom/omega0 too (where omega0 > 0): the end point decides.
            let end = self.now.sim.inputs_at(target);
            if let Err(e) = end.validate_with(self.now.sim.model.params()) {
                return refuse(format!(
                    "the input derivatives would take the inputs out of range by the end of this step (t = {target}): \
                     {e}; nothing was done, a shorter step or other derivatives can go on"
                ));
            }
        }
        let before = self.now.sim.integrator.stats;
        let switches_before = self.now.sim.integrator.switches;
        let result = self.now.sim.advance_to(target);
        if self.now.sim.integrator.switches != switches_before && self.core.enabled(5) {
            let integ = &self.now.sim.integrator;
            let (at, h_lambda) = integ.last_switch.unwrap_or((f64::NAN, f64::NAN));
            let (now, why) = if integ.explicit {
                ("DOP853", "the Jacobian's spectral radius times the step size stayed below 3")
            } else {
                ("Rodas5P", "DOP853's stiffness test found its steps limited by stability")
            };
            self.log(
                Status::Ok,
                "logStepperSwitch",
                &format!(
                    "{} switch(es) in the step to t = {target}; the last at t = {at}: {now} takes over ({why}; |h lambda| = {h_lambda:.3})",
                    integ.switches - switches_before
                ),
            );
        }
        match result {
            Ok(()) => {
                if self.core.enabled(4) {
                    let s = self.now.sim.integrator.stats;
                    self.log(
                        Status::Ok,
                        "logSolver",
                        &format!(
                            "t = {target}: {} steps ({} rejected), {} f evaluations, next h = {:e}",
                            s.accepted_steps - before.accepted_steps,
                            s.rejected_steps - before.rejected_steps,
                            s.rhs_evaluations - before.rhs_evaluations,
                            self.now.sim.integrator.h_next.unwrap_or(f64::NAN)
                        ),
                    );
                }
                Ok(())
            }
            Err(e) if self.core.api == Api::Fmi2 => {
                // The stepper cannot go on from here: the slave asks to terminate
                // (fmi2GetBooleanStatus(fmi2Terminated)); restoring an earlier state clears it.
                self.now.state = states::STEP_FAILED;
                self.now.terminate_requested = true;
                Err(Refusal {
                    status: Status::Discard,
                    message: format!(
                        "{e}; the FMU stopped at t = {} (fmi2LastSuccessfulTime); restore an earlier FMU state to go on",
                        self.now.sim.time()
                    ),
                })
            }
            Err(e) => {
                // FMI 3.0.2 section 4.2.1 (fmi3DoStep) and 2.2.3 (fmi3Discard): Discard means
                // "the FMU is in the same state as before the call" and the computation may go
                // on, e.g. with a shorter step. There is no Step Failed state in FMI 3.0. The
                // boundary puts the instance back for every FMI 3.0 Discard (`boundary.rs`).
                Err(Refusal {
                    status: Status::Discard,
                    message: format!(
                        "{e}; nothing was done: the FMU is back at t = {t} as before the call (a shorter \
                         step, other inputs or an earlier FMU state can go on)"
                    ),
                })
            }
        }
    }

    /// fmi2SetRealInputDerivatives: first derivatives of inputs for the next step, all or
    /// nothing.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Answer {
        let mut rates = self.now.sim.rates;
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let var = self.lookup(VarType::Real, vr)?;
            let Binding::Input(id) = var.binding else {
                return refuse(format!("{} is not an input", var.name));
            };
            if order != 1 {
                return refuse(format!(
                    "derivative order {order} for {}: only order 1 is supported (maxInputDerivativeOrder 1)",
                    var.name
                ));
            }
            if !value.is_finite() {
                return refuse(format!("derivative of {} = {value} is not finite", var.name));
            }
            rates[id as usize] = value;
        }
        self.now.sim.rates = rates;
        Ok(())
    }

    /// Input derivatives hold for one communication step; afterwards inputs are held again
    /// unless the master sets new ones.
    pub fn clear_input_derivatives(&mut self) {
        self.now.sim.rates = [0.0; crate::model::N_INPUTS];
    }

    pub fn n_states(&self) -> usize {
        crate::model::N_STATES
    }

    pub fn last_successful_time(&self) -> f64 {
        self.now.sim.time()
    }
}

/// Model Exchange: the importer's integrator owns time and state; the FMU evaluates.
impl Instance {
    fn check_length(what: &str, n: usize) -> Answer {
        if n == crate::model::N_STATES {
            Ok(())
        } else {
            Self::wrong_length(what, n)
        }
    }

    #[cold]
    #[inline(never)]
    fn wrong_length<T>(what: &str, n: usize) -> Answer<T> {
        refuse(format!("{what}: nx = {n}, this FMU has {} continuous states", crate::model::N_STATES))
    }

    pub fn set_time(&mut self, t: f64) -> Answer {
        if !t.is_finite() {
            return refuse(format!("time = {t} is not finite"));
        }
        self.now.sim.t_comm = t;
        self.now.sim.integrator.t = t;
        Ok(())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Answer {
        let x: &[f64; crate::model::N_STATES] = match x.try_into() {
            Ok(x) => x,
            Err(_) => return Self::wrong_length("x", x.len()),
        };
        // One pass that the compiler unrolls; the position only when there is something to say.
        if !x.iter().fold(true, |all, v| all & v.is_finite()) {
            let i = x.iter().position(|v| !v.is_finite()).unwrap_or(0);
            let message = format!("state {} = {} is not finite", crate::model::STATE_NAMES[i], x[i]);
            // FMI 3.0.2 section 3.2.1 (fmi3SetContinuousStates): "fmi3Discard should be
            // returned if the FMU rejects any of the state values"; nothing is stored either way.
            let status = if self.core.api == Api::Fmi3 { Status::Discard } else { Status::Error };
            return Err(Refusal { status, message });
        }
        self.now.sim.set_states(x);
        self.derivative_cache = None;
        Ok(())
    }

    pub fn get_continuous_states(&self, x: &mut [f64]) -> Answer {
        Self::check_length("x", x.len())?;
        x.copy_from_slice(self.now.sim.state().as_slice());
        Ok(())
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Answer {
        let n = dx.len();
        let dx: &mut [f64; crate::model::N_STATES] = match dx.try_into() {
            Ok(dx) => dx,
            Err(_) => return Self::wrong_length("derivatives", n),
        };
        let sim = &self.now.sim;
        let derivatives = self.derivative_cache.get_or_insert_with(|| sim.model.derivatives(sim.state(), &sim.inputs));
        *dx = (*derivatives).into();
        Ok(())
    }

    pub fn get_nominals(&self, x: &mut [f64]) -> Answer {
        Self::check_length("x_nominal", x.len())?;
        x.copy_from_slice(&crate::simulation::NOMINALS);
        Ok(())
    }

    /// Directional derivative of Real unknowns (states, derivatives, outputs) with respect to
    /// states and inputs, exactly (`VibrationTable::outputs_directional`).
    pub fn directional_derivative(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> Answer {
        let mut dy = State::zeros();
        let mut du = [0.0; crate::model::N_INPUTS];
        let mut by_parameters = vec![];
        // FMI 2.0.4 section 2.1.9: in Initialization Mode the knowns are those of
        // <InitialUnknowns>, which include the parameters; afterwards states and inputs.
        let initializing = self.now.state == states::INITIALIZATION_MODE;
        for (vr, &dv) in knowns.iter().zip(seed) {
            let var = self.lookup(VarType::Real, *vr)?;
            if !dv.is_finite() {
                return refuse(format!("seed of {} = {dv} is not finite", var.name));
            }
            match var.binding {
                Binding::State(i) => dy[i] += dv,
                Binding::Input(id) => du[id as usize] += dv,
                Binding::Param(info) if initializing => by_parameters.push((info, dv)),
                Binding::Param(_) => {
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
        let (y, inputs) = (*self.now.sim.state(), self.now.sim.inputs);
        let model = &self.now.sim.model;
        let mut derivative = model.outputs_directional(&y, &inputs, &dy, &du);
        for (info, dv) in by_parameters {
            derivative = derivative.combine(1.0, &model.parameter_derivative(&y, &inputs, info, dv), 1.0);
        }
        for (vr, value) in unknowns.iter().zip(out.iter_mut()) {
            let var = self.lookup(VarType::Real, *vr)?;
            *value = match var.binding {
                Binding::State(i) => dy[i],
                // Every derived quantity is linear in the model's outputs (overload = y1''/g,
                // the dissipated power a sum), so its derivative is the same map of theirs.
                Binding::Derived(d) => self.derived_value(d, &derivative),
                _ => {
                    return refuse(format!(
                        "{} is not an unknown of the model (a state, derivative or output)",
                        var.name
                    ))
                }
            };
        }
        Ok(())
    }
}

impl Instance {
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

    /// May this instance take `snapshot` (fmiXSetFMUState)? It must come from the same
    /// interface type (Model Exchange / Co-Simulation) and be in a state this standard has: an
    /// FMI 2.0 state saved in Step Failed (a state FMI 3.0 does not know) does not restore into an
    /// FMI 3.0 instance.
    pub fn check_snapshot(&self, snapshot: &Snapshot) -> Answer {
        check_restorable(self.core.api, self.now.model_exchange, snapshot.model_exchange, snapshot.state)
    }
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

/// May an instance of interface `api`, made for Model Exchange or not (`model_exchange`), take an
/// FMU state saved in call-sequence state `state` by an instance made for `saved_me`? It must
/// come from the same interface type and be in a state this standard has: an FMI 2.0 state
/// saved in Step Failed (a state FMI 3.0 does not know) does not restore into an FMI 3.0
/// instance.
pub fn check_restorable(api: Api, model_exchange: bool, saved_me: bool, state: u32) -> Answer {
    if saved_me != model_exchange {
        return refuse("the FMU state belongs to an instance of the other interface (Model Exchange / Co-Simulation)");
    }
    let fmi2_only = states::STEP_FAILED | states::STEP_CANCELED | states::STEP_IN_PROGRESS;
    if api == Api::Fmi3 && state & fmi2_only != 0 {
        return refuse(format!(
            "the FMU state was saved in FMI 2.0's state {}, which FMI 3.0 does not have",
            state_name(Api::Fmi2, state)
        ));
    }
    Ok(())
}

/// A saved FMU state (fmiXGetFMUState) of any model of the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)] // held boxed in the state registry, copied as a whole
pub enum Saved {
    Table(Snapshot),
    Companion(crate::component::CompanionSnapshot),
}

impl Saved {
    /// fmiXSerializeFMUState's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        match self {
            Saved::Table(s) => serialize::serialize(s),
            Saved::Companion(s) => crate::component::serialize::serialize(s),
        }
    }
}

impl crate::boundary::Guarded for Instance {
    fn core(&self) -> &Core {
        &self.core
    }
    #[inline]
    fn check_state(&self, function: &str, mask: u32) -> Answer {
        Instance::check_state(self, function, mask)
    }
    fn checkpoint(&mut self) -> Saved {
        self.derivative_cache = None;
        Saved::Table(self.now)
    }
    fn rollback(&mut self, saved: Saved) {
        if let Saved::Table(snapshot) = saved {
            self.now = snapshot;
        }
    }
    fn make_fatal(&mut self) {
        self.now.state = states::FATAL;
    }
    fn save(&self) -> Saved {
        Saved::Table(self.now)
    }
    fn restore(&mut self, saved: &Saved) -> Answer {
        let Saved::Table(snapshot) = saved else {
            return refuse(crate::component::OTHER_MODEL);
        };
        self.check_snapshot(snapshot)?;
        self.now = *snapshot;
        Ok(())
    }
    fn deserialize(&self, bytes: &[u8]) -> Answer<Saved> {
        serialize::deserialize(bytes).map(Saved::Table).or_else(|e| refuse(format!("refused: {e}")))
    }
}

pub fn state_name(api: Api, state: u32) -> &'static str {
    match state {
        states::STEP_COMPLETE if api == Api::Fmi3 => "StepMode",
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

#[cfg(test)]
mod tests {
    use super::*;

    fn running() -> Instance {
        let mut inst = Instance::new("t".into(), Api::Fmi2, None, false, false);
        assert!(inst.enter_initialization_mode().is_ok() && inst.exit_initialization_mode().is_ok());
        assert!(inst.do_step(0.0, 0.05).is_ok());
        inst
    }

    #[test]
    fn a_changed_input_restarts_the_error_history_an_unchanged_one_does_not() {
        let omega0 = variables::by_name("omega0").unwrap().vr;
        let mut inst = running();
        assert!(inst.now.sim.integrator.h_next.is_some());
        assert!(inst.now.sim.integrator.last_accepted.is_some());
        assert!(inst.set_real(&[omega0], &[314.0]).is_ok());
        assert!(inst.now.sim.integrator.last_accepted.is_some(), "same value: nothing changed, no restart");
        let h = inst.now.sim.integrator.h_next;
        assert!(inst.set_real(&[omega0], &[300.0]).is_ok());
        assert!(inst.now.sim.integrator.last_accepted.is_none(), "a jump forgets the error history");
        assert!(inst.now.sim.integrator.dense.is_none());
        assert_eq!(inst.now.sim.integrator.h_next, h, "and keeps the step size to try");
        assert!(inst.do_step(0.05, 0.05).is_ok());
    }

    #[test]
    fn a_tunable_load_can_change_during_the_run_a_fixed_parameter_cannot() {
        let m_load = variables::by_name("m_load").unwrap().vr;
        let m1 = variables::by_name("m1").unwrap().vr;
        let mut inst = running();
        assert!(inst.set_real(&[m_load], &[100.0]).is_ok());
        assert_eq!(inst.now.sim.model.params().m_load, 100.0);
        assert!(inst.now.sim.integrator.last_accepted.is_none());
        assert!(inst.set_real(&[m1], &[300.0]).is_err());
    }
}
