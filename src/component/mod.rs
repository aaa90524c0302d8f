//! The companions of the vibration table in a plant: the induction-motor drive, the frequency
//! converter and the foundation (issue 22), each an FMU of its own built from this same library.
//!
//! A companion is a [`Model`]: a small continuous system with Real parameters, inputs, states and
//! outputs, no events. [`Companion`] is the one instance core all of them share: the same call
//! sequence, logger and refusal rules as the table's (`instance::Core`, `boundary`), its own
//! variable table generated from the model's lists, Model Exchange on the model's derivatives,
//! and Co-Simulation steps by the crate's Rosenbrock stepper (Rodas5P) with the inputs held.
//! fmiXInstantiate picks the model by the GUID (instantiation token) of the archive; every
//! archive carries this library under its own model identifier.

pub mod amplitude;
pub mod converter;
pub mod drive;
pub mod foundation;
pub mod serialize;

use crate::boundary::Guarded;
use crate::instance::variables::{guid_of, Binding, Causality, Initial, VarType, Variability, Variable};
use crate::instance::{
    refuse, states, Answer, Api, BooleanValue, Core, Experiment, IntegerValue, LogSink, Refusal, Saved, Status,
};
use crate::solver::{tableau, FullLu, OdeSystem, Rosenbrock, Tolerances};
use nalgebra::{SMatrix, SVector};
use std::sync::OnceLock;

/// Room for the states of the largest companion (the foundation's six). A model with fewer
/// leaves the rest at zero with zero derivative; see [`tolerances`] for the error norm.
pub const MAX_STATES: usize = 6;
/// Room for the parameters and for the inputs of any companion.
pub const MAX_PARAMS: usize = 10;
pub const MAX_INPUTS: usize = 4;
pub const MAX_OUTPUTS: usize = 4;

pub type CState = SVector<f64, MAX_STATES>;

/// Default relative tolerance of a companion's stepper: tighter than the table's 1e-6, since a
/// companion's steps cost little and the coupling error should be the master's alone.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// The refusal of a state made by another model's instance.
pub const OTHER_MODEL: &str = "the FMU state was made by an instance of another model";

/// A named Real quantity of a model: its unit, meaning, start value and admissible range.
#[derive(Debug, Clone, Copy)]
pub struct Quantity {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub start: f64,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// A quantity without an upper bound (all of the companions' are so).
pub const fn quantity(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    start: f64,
    min: Option<f64>,
) -> Quantity {
    Quantity { name, unit, description, start, min, max: None }
}

/// The companions' anti-windup (conditional integration, Astrom and Hagglund, "Advanced PID
/// Control", 2006, section 3.5) with its switch spread over a band: the integral runs at the
/// rate `e` times the share `1 - s` that is free, where `s` rises from 0 to 1 as the command
/// `excess` (how far a limit is passed, in the direction `e` drives) goes from 0 to `band`. A
/// sharp switch (0 or 1) lets a command that a moving limit holds slide along it, the integral
/// switching on and off at every step, and an adaptive stepper then takes ever shorter steps
/// (a sliding mode); the band makes the integral's rate continuous, the sliding a smooth
/// equilibrium just past the limit. Returns (s, ds/d excess).
pub fn windup_share(excess: f64, band: f64) -> (f64, f64) {
    if excess <= 0.0 {
        (0.0, 0.0)
    } else if excess >= band {
        (1.0, 0.0)
    } else {
        (excess / band, 1.0 / band)
    }
}

/// A continuous state: its quantity, its nominal magnitude (the stepper's absolute weight and
/// fmiXGetNominalsOfContinuousStates), and whether it is an output (else a local).
#[derive(Debug, Clone, Copy)]
pub struct StateInfo {
    pub quantity: Quantity,
    pub nominal: f64,
    pub output: bool,
    /// Unit of its time derivative.
    pub rate_unit: &'static str,
}

/// The values a model computes with: parameters and inputs in the order of its lists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Values {
    pub p: [f64; MAX_PARAMS],
    pub u: [f64; MAX_INPUTS],
}

/// What a model declares of itself: its names and its lists, each quantity by position.
pub struct Interface {
    pub identifier: &'static str,
    pub description: &'static str,
    pub states: &'static [StateInfo],
    /// Outputs computed from states, inputs and parameters (beside the states that are outputs).
    pub outputs: &'static [Quantity],
    pub inputs: &'static [Quantity],
    pub parameters: &'static [Quantity],
}

/// A companion model. Everything is given by position in the model's lists.
pub trait Model: Sync {
    fn interface(&self) -> &'static Interface;
    fn identifier(&self) -> &'static str {
        self.interface().identifier
    }
    fn description(&self) -> &'static str {
        self.interface().description
    }
    fn states(&self) -> &'static [StateInfo] {
        self.interface().states
    }
    /// Outputs computed from states, inputs and parameters (beside the states that are outputs).
    fn outputs(&self) -> &'static [Quantity] {
        self.interface().outputs
    }
    fn inputs(&self) -> &'static [Quantity] {
        self.interface().inputs
    }
    fn parameters(&self) -> &'static [Quantity] {
        self.interface().parameters
    }
    /// dy/dt; entries past the model's states stay zero.
    fn derivatives(&self, v: &Values, y: &CState) -> CState;
    /// d(dy/dt)/dy.
    fn jacobian(&self, v: &Values, y: &CState) -> SMatrix<f64, MAX_STATES, MAX_STATES>;
    /// The computed outputs at time `t`, in the order of [`Model::outputs`].
    fn output_values(&self, t: f64, v: &Values, y: &CState) -> [f64; MAX_OUTPUTS];
    /// Is this an operating point the model means (parameters and inputs together)? Else why not.
    fn check(&self, v: &Values) -> Result<(), String>;
    /// Points, one in each of the model's smooth regions, where every dependency that exists
    /// shows (the ModelStructure is found there by perturbation: the union over the points):
    /// values and states.
    fn generic_points(&self) -> Vec<(Values, CState)>;
    /// Dependencies that no perturbation finds because the unknown jumps where the known moves
    /// (a switch's condition): (unknown, knowns) by name.
    fn switching_dependencies(&self) -> &'static [(&'static str, &'static [&'static str])] {
        &[]
    }
    /// DefaultExperiment: stop time and step size.
    fn default_experiment(&self) -> (f64, f64) {
        (2.0, 1e-3)
    }
}

/// The companions, in a fixed order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Drive = 0,
    Converter = 1,
    Foundation = 2,
    Amplitude = 3,
}

pub const KINDS: [Kind; 4] = [Kind::Drive, Kind::Converter, Kind::Foundation, Kind::Amplitude];

impl Kind {
    pub fn model(self) -> &'static dyn Model {
        match self {
            Kind::Drive => &drive::DRIVE,
            Kind::Converter => &converter::CONVERTER,
            Kind::Foundation => &foundation::FOUNDATION,
            Kind::Amplitude => &amplitude::AMPLITUDE,
        }
    }

    /// The companion a model identifier names.
    pub fn by_identifier(identifier: &str) -> Option<Kind> {
        KINDS.into_iter().find(|k| k.model().identifier() == identifier)
    }

    /// The companion whose GUID (instantiation token) this is.
    pub fn by_guid(guid: &str) -> Option<Kind> {
        KINDS.into_iter().find(|k| k.guid() == guid)
    }

    pub fn variables(self) -> &'static [Variable] {
        &table(self).vars
    }

    pub fn guid(self) -> &'static str {
        &table(self).guid
    }

    /// The variable behind a value reference (FMI 2.0 and 3.0 alike: there is no `time` variable
    /// in a companion's FMI 2.0 description, and FMI 3.0's `time` is [`Kind::time_vr`]).
    pub fn find(self, vr: u32) -> Option<&'static Variable> {
        let vars = self.variables();
        vr.checked_sub(1).and_then(|i| vars.get(i as usize))
    }

    /// FMI 3.0's `time`: the number after the last variable.
    pub fn time_vr(self) -> u32 {
        self.variables().len() as u32 + 1
    }
}

struct Table {
    vars: Vec<Variable>,
    guid: String,
}

static TABLES: [OnceLock<Table>; KINDS.len()] = [const { OnceLock::new() }; KINDS.len()];

fn table(kind: Kind) -> &'static Table {
    TABLES[kind as usize].get_or_init(|| {
        let vars = build_variables(kind.model());
        let guid = guid_of(&vars);
        Table { vars, guid }
    })
}

/// The variable table of a companion: states, computed outputs, state derivatives, inputs,
/// parameters, then `tolerance`; value references 1, 2, ... in this order (the 1-based
/// positions, as for the table since 0.2.0).
fn build_variables(model: &dyn Model) -> Vec<Variable> {
    let mut vars = vec![];
    let mut push = |name: &'static str,
                    causality: Causality,
                    variability: Variability,
                    initial: Option<Initial>,
                    binding: Binding,
                    q: (&'static str, &'static str, Option<f64>, Option<f64>, Option<f64>)| {
        let (unit, description, start, min, max) = q;
        vars.push(Variable {
            name,
            vr: vars.len() as u32 + 1,
            ty: VarType::Real,
            causality,
            variability,
            initial,
            binding,
            unit,
            description,
            start,
            min,
            max,
        });
    };
    for (i, s) in model.states().iter().enumerate() {
        let q = s.quantity;
        let causality = if s.output { Causality::Output } else { Causality::Local };
        push(
            q.name,
            causality,
            Variability::Continuous,
            Some(Initial::Exact),
            Binding::State(i),
            (q.unit, q.description, Some(q.start), q.min, q.max),
        );
    }
    for (k, q) in model.outputs().iter().enumerate() {
        push(
            q.name,
            Causality::Output,
            Variability::Continuous,
            Some(Initial::Calculated),
            Binding::ComponentOutput(k),
            (q.unit, q.description, None, q.min, q.max),
        );
    }
    for (i, s) in model.states().iter().enumerate() {
        let name: &'static str = Box::leak(format!("der_{}", s.quantity.name).into_boxed_str());
        let description: &'static str = Box::leak(format!("Time derivative of {}", s.quantity.name).into_boxed_str());
        push(
            name,
            Causality::Local,
            Variability::Continuous,
            Some(Initial::Calculated),
            Binding::ComponentDerivative(i),
            (s.rate_unit, description, None, None, None),
        );
    }
    for (k, q) in model.inputs().iter().enumerate() {
        push(
            q.name,
            Causality::Input,
            Variability::Continuous,
            None,
            Binding::ComponentInput(k),
            (q.unit, q.description, Some(q.start), q.min, q.max),
        );
    }
    for (k, q) in model.parameters().iter().enumerate() {
        push(
            q.name,
            Causality::Parameter,
            Variability::Fixed,
            Some(Initial::Exact),
            Binding::ComponentParam(k),
            (q.unit, q.description, Some(q.start), q.min, q.max),
        );
    }
    let (lo, hi) = crate::simulation::TOLERANCE_RANGE;
    push(
        "tolerance",
        Causality::Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        Binding::Tolerance,
        (
            "1",
            "Relative tolerance of the built-in Rodas5P stepper, used when the master defines none",
            Some(DEFAULT_TOLERANCE),
            Some(lo),
            Some(hi),
        ),
    );
    vars
}

/// The start values of a model's parameters and inputs.
pub fn start_values(model: &dyn Model) -> Values {
    let mut v = Values { p: [0.0; MAX_PARAMS], u: [0.0; MAX_INPUTS] };
    for (k, q) in model.parameters().iter().enumerate() {
        v.p[k] = q.start;
    }
    for (k, q) in model.inputs().iter().enumerate() {
        v.u[k] = q.start;
    }
    v
}

/// The start values of a model's states.
pub fn start_state(model: &dyn Model) -> CState {
    let mut y = CState::zeros();
    for (i, s) in model.states().iter().enumerate() {
        y[i] = s.quantity.start;
    }
    y
}

/// Is `value` within the quantity's range (finite always)? Else the refusal's reason.
fn check_range(q: &Quantity, value: f64) -> Result<(), String> {
    let low = q.min.is_some_and(|m| value < m);
    let high = q.max.is_some_and(|m| value > m);
    if !value.is_finite() {
        Err(format!("{} = {value} is not finite", q.name))
    } else if low || high {
        Err(format!(
            "{} = {value} is outside its admissible range [{}, {}]",
            q.name,
            q.min.map_or("-inf".into(), |m| m.to_string()),
            q.max.map_or("inf".into(), |m| m.to_string())
        ))
    } else {
        Ok(())
    }
}

/// The stepper's weights for tolerance `tol`: relative `tol`, absolute `tol * nominal`. The
/// error norm is the root mean square over all [`MAX_STATES`] components, of which only the
/// model's `n` carry error (the rest stay zero): the weights are scaled by sqrt(n / MAX_STATES)
/// so that the norm is the root mean square over the model's own states, as for the table.
pub fn tolerances(model: &dyn Model, tol: f64) -> Tolerances<MAX_STATES> {
    let n = model.states().len();
    let scale = (n as f64 / MAX_STATES as f64).sqrt();
    let mut rtol = SVector::<f64, MAX_STATES>::from_element(tol * scale);
    let mut atol = SVector::<f64, MAX_STATES>::from_element(tol * scale);
    for (i, s) in model.states().iter().enumerate() {
        atol[i] = tol * s.nominal * scale;
    }
    for i in n..MAX_STATES {
        rtol[i] = 0.0;
    }
    Tolerances { rtol, atol }
}

/// A model with held inputs as an ODE system for the stepper.
struct Held<'a> {
    model: &'a dyn Model,
    values: Values,
}

impl OdeSystem<MAX_STATES> for Held<'_> {
    type Factorisation = FullLu<MAX_STATES>;

    fn rhs(&self, _t: f64, y: &CState) -> CState {
        self.model.derivatives(&self.values, y)
    }

    fn jacobian(&self, _t: f64, y: &CState, _f: &CState) -> (SMatrix<f64, MAX_STATES, MAX_STATES>, CState) {
        // Autonomous with held inputs: no time derivative.
        (self.model.jacobian(&self.values, y), CState::zeros())
    }
}

/// Everything that defines where a companion instance is: what fmiXGetFMUState saves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompanionSnapshot {
    pub kind: Kind,
    pub state: u32,
    pub terminate_requested: bool,
    pub model_exchange: bool,
    pub experiment: Experiment,
    pub tolerance_param: f64,
    pub values: Values,
    /// Time and states (the stepper's own, which land on every communication point), step-size
    /// history and counters.
    pub integrator: Rosenbrock<MAX_STATES>,
}

impl CompanionSnapshot {
    pub fn fresh(kind: Kind, model_exchange: bool) -> Self {
        let model = kind.model();
        let tol = tolerances(model, DEFAULT_TOLERANCE);
        CompanionSnapshot {
            kind,
            state: states::INSTANTIATED,
            terminate_requested: false,
            model_exchange,
            experiment: Experiment { tolerance: None, start_time: 0.0, stop_time: None },
            tolerance_param: DEFAULT_TOLERANCE,
            values: start_values(model),
            integrator: Rosenbrock::new(&tableau::RODAS5P, tol, 0.0, start_state(model)),
        }
    }
}

/// An instance of a companion model.
pub struct Companion {
    pub core: Core,
    pub now: CompanionSnapshot,
    /// The derivatives last asked for in Model Exchange, at the current states (as the table's).
    derivative_cache: Option<CState>,
}

impl Companion {
    pub fn new(kind: Kind, name: String, api: Api, logger: Option<LogSink>, logging_on: bool, me: bool) -> Self {
        Self::with_core(kind, Core::new(name, api, logger, logging_on), me)
    }

    pub fn with_core(kind: Kind, core: Core, model_exchange: bool) -> Self {
        Companion { core, now: CompanionSnapshot::fresh(kind, model_exchange), derivative_cache: None }
    }

    fn model(&self) -> &'static dyn Model {
        self.now.kind.model()
    }

    pub fn n_states(&self) -> usize {
        self.model().states().len()
    }

    // ---- logging and the call sequence ---------------------------------------------------

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Answer {
        self.core.set_debug_logging(on, categories)
    }

    #[inline]
    pub fn check_state(&self, function: &str, mask: u32) -> Answer {
        self.core.check_state(self.now.state, self.now.model_exchange, function, mask)
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Answer {
        self.now.experiment = crate::instance::checked_experiment(tolerance, start, stop)?;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Answer {
        self.now.state = states::INITIALIZATION_MODE;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Answer {
        let model = self.model();
        let s = &mut self.now;
        model.check(&s.values).or_else(refuse)?;
        let tolerance = s.experiment.tolerance.unwrap_or(s.tolerance_param);
        let y0 = s.integrator.y;
        s.integrator = Rosenbrock::new(&tableau::RODAS5P, tolerances(model, tolerance), s.experiment.start_time, y0);
        s.state = if s.model_exchange { states::EVENT_MODE } else { states::STEP_COMPLETE };
        if !s.model_exchange {
            let message = format!(
                "{} initialized at t = {} with Rodas5P at tolerance {tolerance:e}",
                model.identifier(),
                s.experiment.start_time
            );
            self.log(Status::Ok, "logSolver", &message);
        }
        Ok(())
    }

    pub fn terminate(&mut self) -> Answer {
        self.now.state = states::TERMINATED;
        Ok(())
    }

    pub fn reset(&mut self) -> Answer {
        self.now = CompanionSnapshot::fresh(self.now.kind, self.now.model_exchange);
        Ok(())
    }

    // ---- values --------------------------------------------------------------------------

    /// The variable behind `vr`, which must be a Real (Float64): a companion has no other type.
    fn lookup(&self, ty: VarType, vr: u32) -> Answer<&'static Variable> {
        let found = self.now.kind.find(vr);
        let time = self.core.api == Api::Fmi3 && vr == self.now.kind.time_vr();
        match (found, ty) {
            (Some(v), VarType::Real) => Ok(v),
            (Some(v), _) => {
                refuse(format!("value reference {vr} is {} of type Float64 (Real), not {}", v.name, ty.name()))
            }
            (None, VarType::Real) if time => Ok(&TIME),
            (None, _) if time => refuse(format!("value reference {vr} is time, of type Float64")),
            (None, _) => refuse(format!(
                "unknown {} value reference {vr} (this FMU's variables are Real: {}..={})",
                ty.name(),
                1,
                self.now.kind.variables().len()
            )),
        }
    }

    fn outputs(&self) -> [f64; MAX_OUTPUTS] {
        self.model().output_values(self.now.integrator.t, &self.now.values, &self.now.integrator.y)
    }

    fn derivatives(&self) -> CState {
        self.model().derivatives(&self.now.values, &self.now.integrator.y)
    }

    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Answer {
        let mut outputs = None;
        let mut derivatives = None;
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup(VarType::Real, *vr)?;
            *value = match var.binding {
                Binding::State(i) => self.now.integrator.y[i],
                Binding::ComponentOutput(k) => outputs.get_or_insert_with(|| self.outputs())[k],
                Binding::ComponentDerivative(i) => {
                    derivatives.get_or_insert_with(|| self.derivative_cache.unwrap_or_else(|| self.derivatives()))[i]
                }
                Binding::ComponentInput(k) => self.now.values.u[k],
                Binding::ComponentParam(k) => self.now.values.p[k],
                Binding::Tolerance => self.now.tolerance_param,
                Binding::Time => self.now.integrator.t,
                _ => return refuse(format!("{} is not a Real", var.name)),
            };
        }
        Ok(())
    }

    /// A companion has only Real variables: any value reference given to another type's getter
    /// or setter is refused with what it is (checking the first suffices, every one refuses).
    fn none_of_type(&self, ty: VarType, vrs: &[u32]) -> Answer {
        match vrs.first() {
            Some(&vr) => self.lookup(ty, vr).map(|_| ()),
            None => Ok(()),
        }
    }

    pub fn get_integer<T: IntegerValue>(&self, vrs: &[u32], _values: &mut [T]) -> Answer {
        self.none_of_type(VarType::Integer, vrs)
    }

    pub fn get_boolean<T: BooleanValue>(&self, vrs: &[u32], _values: &mut [T]) -> Answer {
        self.none_of_type(VarType::Boolean, vrs)
    }

    pub fn set_integer<T: IntegerValue>(&mut self, vrs: &[u32], _values: &[T]) -> Answer {
        self.none_of_type(VarType::Integer, vrs)
    }

    pub fn set_boolean<T: BooleanValue>(&mut self, vrs: &[u32], _values: &[T]) -> Answer {
        self.none_of_type(VarType::Boolean, vrs)
    }

    fn initializing(&self) -> bool {
        self.now.state & (states::INSTANTIATED | states::INITIALIZATION_MODE) != 0
    }

    /// Set Real values, all or nothing: every value is checked before any is stored.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Answer {
        let model = self.model();
        let mut next = self.now;
        let mut inputs_changed = false;
        let in_me_mode =
            self.now.model_exchange && self.now.state & (states::EVENT_MODE | states::CONTINUOUS_TIME_MODE) != 0;
        for (vr, &value) in vrs.iter().zip(values) {
            let var = self.lookup(VarType::Real, *vr)?;
            if !value.is_finite() {
                return refuse(format!("{} = {value} is not finite", var.name));
            }
            match var.binding {
                Binding::ComponentInput(k) => {
                    check_range(&model.inputs()[k], value).or_else(refuse)?;
                    inputs_changed |= next.values.u[k] != value;
                    next.values.u[k] = value;
                }
                // FMI 3.0.2 sections 3.2.1 and 2.3.6: the importer may set continuous-time states
                // in Event and Continuous-Time Mode; start values before initialization ends.
                Binding::State(i) if self.initializing() || (in_me_mode && self.core.api == Api::Fmi3) => {
                    next.integrator.y[i] = value;
                }
                Binding::ComponentParam(k) if self.initializing() => {
                    check_range(&model.parameters()[k], value).or_else(refuse)?;
                    next.values.p[k] = value;
                }
                Binding::Tolerance if self.initializing() => {
                    crate::simulation::check_tolerance(value).or_else(refuse)?;
                    next.tolerance_param = value;
                }
                Binding::State(_) | Binding::ComponentParam(_) | Binding::Tolerance => {
                    return refuse(format!(
                        "{} is a fixed {} and can only be set before {}",
                        var.name,
                        if var.causality == Causality::Parameter { "parameter" } else { "start value" },
                        self.core.api.call("ExitInitializationMode")
                    ))
                }
                _ if var.causality == Causality::Independent => {
                    return refuse(format!(
                        "{} is the independent variable: it is set by the step and by fmi3SetTime",
                        var.name
                    ))
                }
                _ => return refuse(format!("{} is calculated by the FMU and cannot be set", var.name)),
            }
        }
        // The operating point as a whole (the drive's supply: omega0 and u_supply together) is
        // checked where it is used, by the step: a master that sets connected inputs one at a
        // time (fmpy's loop, libcosim) passes through combinations no step will see.
        if inputs_changed && next.state == states::STEP_COMPLETE {
            // A jump of an input: the step-size history belongs to the old input.
            let (t, y) = (next.integrator.t, next.integrator.y);
            next.integrator.restart_after_jump(t, y);
        }
        self.now = next;
        Ok(())
    }

    /// fmi2SetRealInputDerivatives: a companion holds its inputs over a step
    /// (canInterpolateInputs = false).
    pub fn set_input_derivatives(&mut self, _vrs: &[u32], _orders: &[i32], _values: &[f64]) -> Answer {
        refuse("this FMU holds its inputs over a communication step (canInterpolateInputs = false): input derivatives are not used")
    }

    pub fn clear_input_derivatives(&mut self) {}

    pub fn get_output_derivatives(&self, _vrs: &[u32], _orders: &[i32], _values: &mut [f64]) -> Answer {
        refuse("this FMU provides no output derivatives (maxOutputDerivativeOrder = 0)")
    }

    // ---- stepping ------------------------------------------------------------------------

    pub fn do_step(&mut self, current: f64, step: f64) -> Answer {
        let t = self.now.integrator.t;
        let target = crate::instance::checked_step(current, step, t, self.now.experiment.stop_time)?;
        let model = self.model();
        if let Err(why) = model.check(&self.now.values) {
            return refuse(format!("{why}; nothing was done (set the inputs to an operating point, then step)"));
        }
        let sys = Held { model, values: self.now.values };
        let before = self.now.integrator.stats;
        match self.now.integrator.advance(&sys, target, target, false) {
            Ok(()) => {
                // The last step lands on the target up to rounding: the communication time is
                // the master's.
                self.now.integrator.t = target;
                if self.core.enabled(4) {
                    let s = self.now.integrator.stats;
                    self.log(
                        Status::Ok,
                        "logSolver",
                        &format!(
                            "t = {target}: {} steps ({} rejected), {} f evaluations",
                            s.accepted_steps - before.accepted_steps,
                            s.rejected_steps - before.rejected_steps,
                            s.rhs_evaluations - before.rhs_evaluations
                        ),
                    );
                }
                Ok(())
            }
            Err(e) if self.core.api == Api::Fmi2 => {
                self.now.state = states::STEP_FAILED;
                self.now.terminate_requested = true;
                Err(Refusal {
                    status: Status::Discard,
                    message: format!(
                        "{e}; the FMU stopped at t = {} (fmi2LastSuccessfulTime); restore an earlier FMU state to go on",
                        self.now.integrator.t
                    ),
                })
            }
            Err(e) => Err(Refusal {
                status: Status::Discard,
                message: format!("{e}; nothing was done: the FMU is back at t = {t} as before the call"),
            }),
        }
    }

    pub fn last_successful_time(&self) -> f64 {
        self.now.integrator.t
    }

    // ---- Model Exchange ------------------------------------------------------------------

    fn wrong_length<T>(&self, what: &str, n: usize) -> Answer<T> {
        refuse(format!("{what}: nx = {n}, this FMU has {} continuous states", self.n_states()))
    }

    pub fn set_time(&mut self, t: f64) -> Answer {
        if !t.is_finite() {
            return refuse(format!("time = {t} is not finite"));
        }
        self.now.integrator.t = t;
        Ok(())
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Answer {
        let n = self.n_states();
        if x.len() != n {
            return self.wrong_length("x", x.len());
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let status = if self.core.api == Api::Fmi3 { Status::Discard } else { Status::Error };
            let name = self.model().states()[i].quantity.name;
            return Err(Refusal { status, message: format!("state {name} = {} is not finite", x[i]) });
        }
        self.now.integrator.y.as_mut_slice()[..n].copy_from_slice(x);
        self.derivative_cache = None;
        Ok(())
    }

    pub fn get_continuous_states(&self, x: &mut [f64]) -> Answer {
        let n = self.n_states();
        if x.len() != n {
            return self.wrong_length("x", x.len());
        }
        x.copy_from_slice(&self.now.integrator.y.as_slice()[..n]);
        Ok(())
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Answer {
        let n = self.n_states();
        if dx.len() != n {
            return self.wrong_length("derivatives", dx.len());
        }
        let d = match self.derivative_cache {
            Some(d) => d,
            None => *self.derivative_cache.insert(self.derivatives()),
        };
        dx.copy_from_slice(&d.as_slice()[..n]);
        Ok(())
    }

    pub fn get_nominals(&self, x: &mut [f64]) -> Answer {
        let states = self.model().states();
        if x.len() != states.len() {
            return self.wrong_length("x_nominal", x.len());
        }
        for (out, s) in x.iter_mut().zip(states) {
            *out = s.nominal;
        }
        Ok(())
    }

    pub fn directional_derivative(&self, _u: &[u32], _k: &[u32], _seed: &[f64], _out: &mut [f64]) -> Answer {
        refuse("this FMU provides no directional derivatives (providesDirectionalDerivative = false)")
    }

    pub fn adjoint_derivative(&self, _u: &[u32], _k: &[u32], _seed: &[f64], _out: &mut [f64]) -> Answer {
        refuse("this FMU provides no adjoint derivatives (providesAdjointDerivatives = false)")
    }
}

/// FMI 3.0's independent variable of a companion (its value reference is [`Kind::time_vr`]).
static TIME: Variable = crate::instance::variables::time_variable(0);

impl crate::boundary::Guarded for Companion {
    fn core(&self) -> &Core {
        &self.core
    }
    #[inline]
    fn check_state(&self, function: &str, mask: u32) -> Answer {
        Companion::check_state(self, function, mask)
    }
    fn checkpoint(&mut self) -> Saved {
        self.derivative_cache = None;
        Saved::Companion(self.now)
    }
    fn rollback(&mut self, saved: Saved) {
        if let Saved::Companion(snapshot) = saved {
            self.now = snapshot;
        }
    }
    fn make_fatal(&mut self) {
        self.now.state = states::FATAL;
    }
    fn save(&self) -> Saved {
        Saved::Companion(self.now)
    }
    fn restore(&mut self, saved: &Saved) -> Answer {
        let Saved::Companion(snapshot) = saved else {
            return refuse(OTHER_MODEL);
        };
        if snapshot.kind != self.now.kind {
            return refuse(OTHER_MODEL);
        }
        crate::instance::check_restorable(
            self.core.api,
            self.now.model_exchange,
            snapshot.model_exchange,
            snapshot.state,
        )?;
        self.now = *snapshot;
        Ok(())
    }
    fn deserialize(&self, bytes: &[u8]) -> Answer<Saved> {
        serialize::deserialize(bytes, self.now.kind).map(Saved::Companion).or_else(|e| refuse(format!("refused: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each generic point and points spread around it: states and inputs moved by up to +-30 %
    /// (a fixed pseudo-random sequence), so the checks below see more than the points the XML used.
    fn around(model: &dyn Model) -> Vec<(Values, CState)> {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            0.7 + 0.6 * (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut points = vec![];
        for (v, y) in model.generic_points() {
            points.push((v, y));
            for _ in 0..20 {
                let (mut v, mut y) = (v, y);
                v.u.iter_mut().for_each(|u| *u *= next());
                y.iter_mut().for_each(|x| *x *= next());
                points.push((v, y));
            }
        }
        points
    }

    /// The analytic Jacobian against central differences of the derivatives (a different method).
    #[test]
    fn every_jacobian_matches_central_differences() {
        for kind in KINDS {
            let model = kind.model();
            for (v, y) in around(model) {
                let jac = model.jacobian(&v, &y);
                for j in 0..model.states().len() {
                    let h = 1e-6 * y[j].abs().max(model.states()[j].nominal);
                    let (mut up, mut down) = (y, y);
                    up[j] += h;
                    down[j] -= h;
                    let fd = (model.derivatives(&v, &up) - model.derivatives(&v, &down)) / (2.0 * h);
                    for i in 0..MAX_STATES {
                        let scale = fd[i].abs().max(jac[(i, j)].abs()).max(1e-9);
                        assert!(
                            (fd[i] - jac[(i, j)]).abs() <= 1e-5 * scale,
                            "{} d f{i}/d y{j}: {} against {}",
                            model.identifier(),
                            jac[(i, j)],
                            fd[i]
                        );
                    }
                }
            }
        }
    }

    /// No unknown moves with a known that its ModelStructure entry (found at the generic points)
    /// leaves out, at any of the points around them.
    #[test]
    fn the_description_lists_every_dependency_seen_around_the_generic_points() {
        for kind in KINDS {
            let model = kind.model();
            let xml = crate::description::render_component(
                kind,
                &crate::description::RenderOptions { model_identifier: model.identifier(), generated_at: None },
            );
            let listed = |index: u32| -> Vec<u32> {
                let tag = format!("<Unknown index=\"{index}\" dependencies=\"");
                let outputs_and_derivatives = &xml[..xml.find("<InitialUnknowns>").unwrap()];
                let at = outputs_and_derivatives.rfind(&tag).unwrap_or_else(|| panic!("{index} not listed"));
                let rest = &outputs_and_derivatives[at + tag.len()..];
                rest[..rest.find('"').unwrap()].split_whitespace().map(|d| d.parse().unwrap()).collect()
            };
            let n = model.states().len();
            for (v, y) in around(model) {
                let base_d = model.derivatives(&v, &y);
                let base_o = model.output_values(0.5, &v, &y);
                for known in kind.variables() {
                    let (mut w, mut z) = (v, y);
                    match known.binding {
                        Binding::State(i) => z[i] += 1e-6 * z[i].abs().max(1e-3),
                        Binding::ComponentInput(k) => w.u[k] += 1e-6 * w.u[k].abs().max(1e-3),
                        _ => continue,
                    }
                    let (d, o) = (model.derivatives(&w, &z), model.output_values(0.5, &w, &z));
                    for unknown in kind.variables() {
                        let moved = match unknown.binding {
                            Binding::ComponentDerivative(i) => d[i] != base_d[i],
                            Binding::ComponentOutput(k) => o[k] != base_o[k],
                            _ => false,
                        };
                        if moved {
                            assert!(
                                listed(unknown.vr).contains(&known.vr),
                                "{}: {} moves with {} (not listed)",
                                model.identifier(),
                                unknown.name,
                                known.name
                            );
                        }
                    }
                    assert!(n <= MAX_STATES);
                }
            }
        }
    }

    #[test]
    fn every_model_fits_the_room_and_starts_at_an_operating_point() {
        for kind in KINDS {
            let model = kind.model();
            assert!(model.states().len() <= MAX_STATES);
            assert!(model.parameters().len() <= MAX_PARAMS);
            assert!(model.inputs().len() <= MAX_INPUTS);
            assert!(model.outputs().len() <= MAX_OUTPUTS);
            assert_eq!(model.check(&start_values(model)), Ok(()), "{}", model.identifier());
            assert_eq!(Kind::by_identifier(model.identifier()), Some(kind));
            assert_eq!(Kind::by_guid(kind.guid()), Some(kind));
        }
    }

    /// The weights make the norm the RMS over the model's own states: an error of exactly its
    /// tolerance in every one of them is 1.
    #[test]
    fn the_tolerances_weigh_only_the_models_states() {
        let model = Kind::Drive.model();
        let tol = tolerances(model, 1e-6);
        let n = model.states().len() as f64;
        let per_state = 1e-6 * model.states()[0].nominal;
        let norm: f64 = (0..2).map(|i| (per_state / tol.atol[i]).powi(2)).sum::<f64>() / MAX_STATES as f64;
        assert!((norm.sqrt() - 1.0).abs() < 1e-12, "{}", norm.sqrt());
        assert!((tol.atol[0] / per_state - (n / MAX_STATES as f64).sqrt()).abs() < 1e-15);
    }
}
