//! The companions of the vibration table in a plant: the induction-motor drive, the frequency
//! converter and the foundation (issue 22), each an FMU of its own built from this same library.
//!
//! Each companion's equations are a [`Dynamics`]: a small continuous system with Real
//! parameters, inputs, states and outputs, no events, given by position in its lists.
//! [`Companion`] makes any of them a model of the one instance core ([`crate::contract::Model`]),
//! as the table is: its variable table generated from the lists, its values, and Co-Simulation
//! steps by the crate's Rosenbrock stepper (Rodas5P) with the inputs held. fmiXInstantiate picks
//! the model by the GUID (instantiation token) of the archive; every archive carries this library
//! under its own model identifier.

pub mod amplitude;
pub mod converter;
pub mod drive;
pub mod foundation;

use crate::contract::variables::{
    guid_of, named, time_variable, Binding, Builder, Causality, VarType, Variability, Variable,
};
pub use crate::contract::variables::{quantity, Quantity};
use crate::contract::{Linear, Model, Seeds, StepFailure, StepperWork};
pub use crate::math::Dual;
use crate::solver::{tableau, FullLu, Goal, OdeSystem, Rosenbrock, Stepper, Tolerances};
use nalgebra::{SMatrix, SVector};
use std::sync::OnceLock;

/// Room for the states of the largest companion (the foundation's six). A model with fewer
/// leaves the rest at zero with zero derivative; see [`tolerances`] for the error norm.
pub const COMPANION_STATES: usize = 6;
/// Room for the parameters and for the inputs of any companion.
pub const MAX_PARAMS: usize = 10;
pub const MAX_INPUTS: usize = 4;
pub const MAX_OUTPUTS: usize = 4;

pub type CState = SVector<f64, COMPANION_STATES>;

/// The numbers a companion's equations are differentiated in: each value with its partial
/// derivatives by the states (the first [`COMPANION_STATES`]), the inputs (the next [`MAX_INPUTS`])
/// and time. Plain values are `Dual<0>`: the same operations with no partials to carry.
pub type D = Dual<PARTIALS>;
pub const TIME: usize = COMPANION_STATES + MAX_INPUTS;
pub const PARTIALS: usize = TIME + 1;

/// The first `K` values of a list of `M`, the rest constant zeros (a model's states and outputs
/// in the room of the largest).
pub fn padded<const N: usize, const K: usize, const M: usize>(values: [Dual<N>; K]) -> [Dual<N>; M] {
    std::array::from_fn(|i| values.get(i).copied().unwrap_or(Dual::constant(0.0)))
}

/// Default relative tolerance of a companion's stepper: tighter than the table's 1e-6, since a
/// companion's steps cost little and the coupling error should be the master's alone.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// The companions' anti-windup (conditional integration, Astrom and Hagglund, "Advanced PID
/// Control", 2006, section 3.5) with its switch spread over a band: the integral runs at the
/// rate `e` times the share `1 - s` that is free, where `s` rises from 0 to 1 as the command
/// `excess` (how far a limit is passed, in the direction `e` drives) goes from 0 to `band`. A
/// sharp switch (0 or 1) lets a command that a moving limit holds slide along it, the integral
/// switching on and off at every step, and an adaptive stepper then takes ever shorter steps
/// (a sliding mode); the band makes the integral's rate continuous, the sliding a smooth
/// equilibrium just past the limit.
pub fn windup_share<const N: usize>(excess: Dual<N>, band: f64) -> Dual<N> {
    if excess.value <= 0.0 {
        Dual::constant(0.0)
    } else if excess.value >= band {
        Dual::constant(1.0)
    } else {
        excess / band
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

/// A continuous state of `quantity` with its nominal magnitude, whether it is an output, and the
/// unit of its time derivative.
pub const fn state_info(quantity: Quantity, nominal: f64, output: bool, rate_unit: &'static str) -> StateInfo {
    StateInfo { quantity, nominal, output, rate_unit }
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

/// State derivatives and outputs, in dual numbers with `N` partials.
pub type Equations<const N: usize> = ([Dual<N>; COMPANION_STATES], [Dual<N>; MAX_OUTPUTS]);

/// Where a companion's equations are evaluated: time, inputs and states, in dual numbers with
/// `N` partials.
pub struct At<const N: usize> {
    pub t: Dual<N>,
    pub u: [Dual<N>; MAX_INPUTS],
    pub y: [Dual<N>; COMPANION_STATES],
}

/// [`Dynamics::equations`] of a `dyn` model at time `t`, values `v` and states `y`.
pub trait Evaluate {
    /// The state derivatives and outputs.
    fn values(&self, t: f64, v: &Values, y: &CState) -> (CState, [f64; MAX_OUTPUTS]);
    /// The same, differentiated by the states, the inputs and time.
    fn at(&self, t: f64, v: &Values, y: &CState) -> Point;
}

impl<M: Dynamics> Evaluate for M {
    fn values(&self, t: f64, v: &Values, y: &CState) -> (CState, [f64; MAX_OUTPUTS]) {
        let x: At<0> = At { t: t.into(), u: v.u.map(Dual::from), y: std::array::from_fn(|i| y[i].into()) };
        let (f, out) = self.equations(&v.p, &x);
        (CState::from_fn(|i, _| f[i].value), out.map(|o| o.value))
    }
    fn at(&self, t: f64, v: &Values, y: &CState) -> Point {
        let u = std::array::from_fn(|k| D::variable(v.u[k], COMPANION_STATES + k));
        let x = At { t: D::variable(t, TIME), u, y: std::array::from_fn(|i| D::variable(y[i], i)) };
        Point(self.equations(&v.p, &x))
    }
}

/// A companion model. Everything is given by position in the model's lists.
pub trait Dynamics: Evaluate + Sync {
    /// Its names and lists.
    fn interface(&self) -> &'static Interface;
    /// dy/dt (entries past the model's states zero) and the computed outputs (in the order of
    /// [`Interface::outputs`]) at `x`, with the parameters `p`, written once over dual numbers
    /// with any number `N` of partials: plain values with `N` = 0 (the stepper's f, GetReal,
    /// GetDerivatives), and, exactly, their partial derivatives with [`D`] (the stepper's
    /// Jacobian, the directional and the output derivatives: [`Point`]). A `dyn` model is
    /// evaluated through [`Evaluate`].
    fn equations<const N: usize>(&self, p: &[f64; MAX_PARAMS], x: &At<N>) -> Equations<N>
    where
        Self: Sized;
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
    pub fn model(self) -> &'static dyn Dynamics {
        match self {
            Kind::Drive => &drive::DRIVE,
            Kind::Converter => &converter::CONVERTER,
            Kind::Foundation => &foundation::FOUNDATION,
            Kind::Amplitude => &amplitude::AMPLITUDE,
        }
    }

    /// The companion a model identifier names.
    pub fn by_identifier(identifier: &str) -> Option<Kind> {
        KINDS.into_iter().find(|k| k.model().interface().identifier == identifier)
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
}

struct VariableTable {
    vars: Vec<Variable>,
    guid: String,
    /// FMI 3.0's independent variable, numbered after the last variable.
    time: Variable,
    nominals: Vec<f64>,
}

static TABLES: [OnceLock<VariableTable>; KINDS.len()] = [const { OnceLock::new() }; KINDS.len()];

fn table(kind: Kind) -> &'static VariableTable {
    TABLES[kind as usize].get_or_init(|| {
        let model = kind.model();
        let vars = build_variables(model);
        let guid = guid_of(&vars);
        let time = time_variable(vars.len() as u32 + 1);
        VariableTable { vars, guid, time, nominals: model.interface().states.iter().map(|s| s.nominal).collect() }
    })
}

/// The variable table of a companion: states, computed outputs, state derivatives, inputs,
/// parameters, then `tolerance`; value references 1, 2, ... in this order (the 1-based
/// positions, as for the table since 0.2.0).
fn build_variables(model: &dyn Dynamics) -> Vec<Variable> {
    use Causality::*;
    let mut b = Builder::default();
    for (i, s) in model.interface().states.iter().enumerate() {
        b.state(s.quantity, i, if s.output { Output } else { Local });
    }
    for (k, q) in model.interface().outputs.iter().enumerate() {
        b.computed(*q, Binding::ComponentOutput(k), Output);
    }
    for (i, s) in model.interface().states.iter().enumerate() {
        let name: &'static str = Box::leak(format!("der_{}", s.quantity.name).into_boxed_str());
        let description: &'static str = Box::leak(format!("Time derivative of {}", s.quantity.name).into_boxed_str());
        b.computed(named(name, s.rate_unit, description), Binding::ComponentDerivative(i), Local);
    }
    for (k, q) in model.interface().inputs.iter().enumerate() {
        b.input(*q, Binding::ComponentInput(k));
    }
    let (real, fixed) = (VarType::Real, Variability::Fixed);
    for (k, q) in model.interface().parameters.iter().enumerate() {
        b.parameter(*q, real, fixed, Binding::CompanionParam(k));
    }
    let (lo, hi) = crate::simulation::TOLERANCE_RANGE;
    let description = "Relative tolerance of the built-in Rodas5P stepper, used when the master defines none";
    let q = quantity("tolerance", "1", description, DEFAULT_TOLERANCE, Some(lo)).up_to(Some(hi));
    b.parameter(q, real, fixed, Binding::Tolerance);
    b.vars
}

/// The start values of a model's parameters and inputs.
pub fn start_values(model: &dyn Dynamics) -> Values {
    let (i, mut v) = (model.interface(), Values { p: [0.0; MAX_PARAMS], u: [0.0; MAX_INPUTS] });
    v.p.iter_mut().zip(i.parameters).for_each(|(p, q)| *p = q.start);
    v.u.iter_mut().zip(i.inputs).for_each(|(u, q)| *u = q.start);
    v
}

/// The start values of a model's states.
pub fn start_state(model: &dyn Dynamics) -> CState {
    let states = model.interface().states;
    CState::from_fn(|i, _| states.get(i).map_or(0.0, |s| s.quantity.start))
}

/// Is `value` within the quantity's range (finite always)? Else the refusal's reason.
pub(crate) fn check_range(q: &Quantity, value: f64) -> Result<(), String> {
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
/// error norm is the root mean square over all [`COMPANION_STATES`] components, of which only the
/// model's `n` carry error (the rest stay zero): the weights are scaled by sqrt(n / COMPANION_STATES)
/// so that the norm is the root mean square over the model's own states, as for the table.
pub fn tolerances(model: &dyn Dynamics, tol: f64) -> Tolerances<COMPANION_STATES> {
    let states = model.interface().states;
    let scale = (states.len() as f64 / COMPANION_STATES as f64).sqrt();
    let rtol = SVector::from_fn(|i, _| if i < states.len() { tol * scale } else { 0.0 });
    let atol = SVector::from_fn(|i, _| states.get(i).map_or(tol * scale, |s| tol * s.nominal * scale));
    Tolerances { rtol, atol }
}

/// A companion's state derivatives and outputs at a point, with their partials.
pub struct Point(pub Equations<PARTIALS>);

impl Point {
    /// d(dy/dt)/dy, and d(dy/dt)/dt.
    pub fn jacobian(&self) -> (SMatrix<f64, COMPANION_STATES, COMPANION_STATES>, CState) {
        let f = &self.0 .0;
        (SMatrix::from_fn(|i, j| f[i].partials[j]), CState::from_fn(|i, _| f[i].partials[TIME]))
    }
    /// The change of every derivative and output along a change of the states `dy`, the
    /// inputs `du` and time `dt` (entries past the model's own states and inputs meet zero
    /// partials).
    fn along(&self, dy: &[f64], du: &[f64], dt: f64) -> Evaluation {
        let seed: [f64; PARTIALS] = std::array::from_fn(|j| match j {
            j if j < COMPANION_STATES => dy[j],
            TIME => dt,
            j => du[j - COMPANION_STATES],
        });
        let dot = |d: &D| d.partials.iter().zip(seed).map(|(p, s)| p * s).sum();
        Evaluation { derivatives: CState::from_fn(|i, _| dot(&self.0 .0[i])), outputs: self.0 .1.map(|o| dot(&o)) }
    }
}

/// A model with held inputs as an ODE system for the stepper.
struct Held<'a> {
    model: &'a dyn Dynamics,
    values: Values,
}

impl OdeSystem<COMPANION_STATES> for Held<'_> {
    type Factorisation = FullLu<COMPANION_STATES>;

    fn rhs(&self, t: f64, y: &CState) -> CState {
        self.model.values(t, &self.values, y).0
    }

    fn jacobian(&self, t: f64, y: &CState, _f: &CState) -> (SMatrix<f64, COMPANION_STATES, COMPANION_STATES>, CState) {
        self.model.at(t, &self.values, y).jacobian()
    }
}

/// A companion where it is: its model, the values of its parameters and inputs, and its
/// stepper, whose time and states (landing on every communication point) are the model's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Companion {
    pub kind: Kind,
    pub values: Values,
    pub integrator: Rosenbrock<COMPANION_STATES>,
}

/// What a companion computes at a point: its state derivatives and its outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    pub derivatives: CState,
    pub outputs: [f64; MAX_OUTPUTS],
}

impl Companion {
    /// A companion of `kind` at its start values, not initialized.
    pub fn new(kind: Kind) -> Self {
        let model = kind.model();
        let tol = tolerances(model, DEFAULT_TOLERANCE);
        Companion {
            kind,
            values: start_values(model),
            integrator: Rosenbrock::new(&tableau::RODAS5P, tol, 0.0, start_state(model)),
        }
    }

    pub fn dynamics(&self) -> &'static dyn Dynamics {
        self.kind.model()
    }

    /// The equations where the companion is.
    fn point(&self) -> Point {
        self.dynamics().at(self.integrator.stepping.t, &self.values, &self.integrator.stepping.y)
    }
}

impl Linear for Evaluation {
    fn combine(&self, a: f64, other: &Evaluation, b: f64) -> Evaluation {
        let outputs = std::array::from_fn(|k| a * self.outputs[k] + b * other.outputs[k]);
        Evaluation { derivatives: self.derivatives * a + other.derivatives * b, outputs }
    }
}

impl Model for Companion {
    type Evaluation = Evaluation;

    fn identifier(&self) -> &'static str {
        self.dynamics().interface().identifier
    }
    fn fresh(&self) -> Self {
        Companion::new(self.kind)
    }
    fn variables(&self) -> &'static [Variable] {
        self.kind.variables()
    }
    fn time_variable(&self) -> &'static Variable {
        &table(self.kind).time
    }
    fn default_tolerance(&self) -> f64 {
        DEFAULT_TOLERANCE
    }

    fn n_states(&self) -> usize {
        self.dynamics().interface().states.len()
    }
    fn time(&self) -> f64 {
        self.integrator.stepping.t
    }
    fn set_time(&mut self, t: f64) {
        self.integrator.stepping.t = t;
    }
    fn states(&self) -> &[f64] {
        &self.integrator.stepping.y.as_slice()[..self.n_states()]
    }
    fn set_states(&mut self, x: &[f64]) {
        self.integrator.stepping.y.as_mut_slice()[..x.len()].copy_from_slice(x);
    }
    fn set_state(&mut self, i: usize, value: f64) {
        self.integrator.stepping.y[i] = value;
    }
    fn state_name(&self, i: usize) -> &'static str {
        self.dynamics().interface().states[i].quantity.name
    }
    fn derivative_binding(&self, i: usize) -> Binding {
        Binding::ComponentDerivative(i)
    }
    fn nominals(&self) -> &[f64] {
        &table(self.kind).nominals
    }
    fn derivatives(&self, dx: &mut [f64; crate::contract::MAX_STATES]) {
        *dx = [0.0; crate::contract::MAX_STATES];
        dx[..COMPANION_STATES].copy_from_slice(self.evaluate().derivatives.as_slice());
    }

    fn evaluate(&self) -> Evaluation {
        let (derivatives, outputs) =
            self.dynamics().values(self.integrator.stepping.t, &self.values, &self.integrator.stepping.y);
        Evaluation { derivatives, outputs }
    }
    fn computed(&self, binding: Binding, e: &Evaluation) -> Option<f64> {
        match binding {
            Binding::ComponentOutput(k) => Some(e.outputs[k]),
            Binding::ComponentDerivative(i) => Some(e.derivatives[i]),
            _ => None,
        }
    }
    fn stored(&self, binding: Binding) -> Option<f64> {
        match binding {
            Binding::ComponentInput(k) => Some(self.values.u[k]),
            Binding::CompanionParam(k) => Some(self.values.p[k]),
            _ => None,
        }
    }
    fn store(&mut self, var: &Variable, value: f64) -> Result<bool, String> {
        let model = self.dynamics();
        match var.binding {
            Binding::ComponentInput(k) => {
                check_range(&model.interface().inputs[k], value)?;
                let changed = self.values.u[k] != value;
                self.values.u[k] = value;
                Ok(changed)
            }
            Binding::CompanionParam(k) => {
                check_range(&model.interface().parameters[k], value)?;
                self.values.p[k] = value;
                Ok(false)
            }
            _ => Err(format!("{} is not a Real", var.name)),
        }
    }
    // The operating point as a whole (the drive's supply: omega0 and u_supply together) is
    // checked where it is used, by the step: a master that sets connected inputs one at a time
    // (fmpy's loop, libcosim) passes through combinations no step will see.
    fn restart(&mut self) {
        let (t, y) = (self.integrator.stepping.t, self.integrator.stepping.y);
        self.integrator.restart_after_jump(t, y);
    }

    fn initialize(&mut self, tolerance: f64, start: f64, _stop: Option<f64>) -> Result<String, String> {
        let model = self.dynamics();
        model.check(&self.values)?;
        let y0 = self.integrator.stepping.y;
        self.integrator = Rosenbrock::new(&tableau::RODAS5P, tolerances(model, tolerance), start, y0);
        Ok("Rodas5P".into())
    }

    fn step_to(&mut self, target: f64) -> Result<(), StepFailure> {
        let model = self.dynamics();
        if let Err(why) = model.check(&self.values) {
            return Err(StepFailure::Refused(format!(
                "{why}; nothing was done (set the inputs to an operating point, then step)"
            )));
        }
        let sys = Held { model, values: self.values };
        self.integrator
            .advance(&sys, Goal { t_end: target, land_at: target, dense_output: false })
            .map_err(|e| StepFailure::Failed(e.to_string()))?;
        // The last step lands on the target up to rounding: the communication time is the
        // master's.
        self.integrator.stepping.t = target;
        Ok(())
    }

    fn stepper_work(&self) -> StepperWork {
        let st = &self.integrator.stepping;
        StepperWork { stats: st.stats, h_next: st.h_next, switch: Default::default() }
    }

    fn directional(&self, seeds: &Seeds) -> Evaluation {
        self.point().along(&seeds.states, &seeds.inputs, 0.0)
    }

    fn with_parameter(&self, binding: Binding, value: f64) -> Self {
        let mut c = *self;
        if let Binding::CompanionParam(k) = binding {
            c.values.p[k] = value;
        }
        c
    }

    fn rates(&self) -> Evaluation {
        // Inputs held over the step (canInterpolateInputs = false): d/dt g(t, y) = g_y f + g_t.
        let point = self.point();
        point.along(&point.0 .0.map(|f| f.value), &[0.0; MAX_INPUTS], 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_model_fits_the_room_and_starts_at_an_operating_point() {
        for kind in KINDS {
            let model = kind.model();
            assert!(model.interface().states.len() <= COMPANION_STATES);
            assert!(model.interface().parameters.len() <= MAX_PARAMS);
            assert!(model.interface().inputs.len() <= MAX_INPUTS);
            assert!(model.interface().outputs.len() <= MAX_OUTPUTS);
            assert_eq!(model.check(&start_values(model)), Ok(()), "{}", model.interface().identifier);
            assert_eq!(Kind::by_identifier(model.interface().identifier), Some(kind));
            assert_eq!(Kind::by_guid(kind.guid()), Some(kind));
        }
    }

    /// The weights make the norm the RMS over the model's own states: an error of exactly its
    /// tolerance in every one of them is 1.
    #[test]
    fn the_tolerances_weigh_only_the_models_states() {
        let model = Kind::Drive.model();
        let tol = tolerances(model, 1e-6);
        let n = model.interface().states.len() as f64;
        let per_state = 1e-6 * model.interface().states[0].nominal;
        let norm: f64 = (0..2).map(|i| (per_state / tol.atol[i]).powi(2)).sum::<f64>() / COMPANION_STATES as f64;
        assert!((norm.sqrt() - 1.0).abs() < 1e-12, "{}", norm.sqrt());
        assert!((tol.atol[0] / per_state - (n / COMPANION_STATES as f64).sqrt()).abs() < 1e-15);
    }
}
