//! The vibration table as a model of the one instance core ([`crate::contract::Model`]): its
//! variables ([`variables`]) and its values in a running [`Simulation`]. The physics is [`crate::model`]'s; the stepping [`crate::simulation`]'s.

pub mod variables;

use crate::contract::variables::{Binding, Variable};
use crate::contract::{Linear, Model, Seeds, StepFailure, StepperWork, MAX_STATES};
use crate::model::{Inputs, Outputs, State, VibrationTable, N_INPUTS, N_STATES, STATE_NAMES};
use crate::simulation::{Simulation, SolverSettings, DEFAULT_TOLERANCE, NOMINALS};
use crate::solver::Stepper;
use variables::derived_value;

/// The table where it is: the running simulation (parameters, inputs and their rates, states,
/// stepper) and the stepper chosen by `solver_method`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table {
    pub sim: Simulation,
    pub method: usize,
}

impl Default for Table {
    fn default() -> Self {
        Table {
            sim: Simulation::new(
                VibrationTable::default(),
                Inputs::default(),
                &SolverSettings::default(),
                0.0,
                State::zeros(),
            ),
            method: 0,
        }
    }
}

/// Every output is a plain number: combined field by field.
impl Linear for Outputs {
    fn combine(&self, a: f64, other: &Outputs, b: f64) -> Outputs {
        let mix = |x: f64, y: f64| a * x + b * y;
        fn arr<const K: usize>(x: &[f64; K], y: &[f64; K], mix: impl Fn(f64, f64) -> f64) -> [f64; K] {
            std::array::from_fn(|i| mix(x[i], y[i]))
        }
        Outputs {
            torque: mix(self.torque, other.torque),
            accel: arr(&self.accel, &other.accel, mix),
            foundation: arr(&self.foundation, &other.foundation, mix),
            drive_power: mix(self.drive_power, other.drive_power),
            dissipation: arr(&self.dissipation, &other.dissipation, mix),
            energy: mix(self.energy, other.energy),
            flux_rate: arr(&self.flux_rate, &other.flux_rate, mix),
        }
    }
}

impl Model for Table {
    type Evaluation = Outputs;

    fn identifier(&self) -> &'static str {
        variables::MODEL_IDENTIFIER
    }
    fn fresh(&self) -> Self {
        Table::default()
    }
    fn variables(&self) -> &'static [Variable] {
        variables::variables()
    }
    fn time_variable(&self) -> &'static Variable {
        &variables::FMI3_TIME
    }
    fn default_tolerance(&self) -> f64 {
        DEFAULT_TOLERANCE
    }

    #[inline]
    fn n_states(&self) -> usize {
        N_STATES
    }
    fn time(&self) -> f64 {
        self.sim.time()
    }
    fn set_time(&mut self, t: f64) {
        self.sim.t_comm = t;
        self.sim.integrator.stepping_mut().t = t;
    }
    #[inline]
    fn states(&self) -> &[f64] {
        self.sim.state().as_slice()
    }
    #[inline]
    fn set_states(&mut self, x: &[f64]) {
        if let Ok(x) = <&[f64; N_STATES]>::try_from(x) {
            self.sim.set_states(x);
        }
    }
    fn set_state(&mut self, i: usize, value: f64) {
        self.sim.set_state(i, value);
    }
    fn state_name(&self, i: usize) -> &'static str {
        STATE_NAMES[i]
    }
    fn derivative_binding(&self, i: usize) -> Binding {
        variables::derivative_of_state(i)
    }
    fn nominals(&self) -> &[f64] {
        &NOMINALS
    }
    #[inline]
    fn derivatives(&self, dx: &mut [f64; MAX_STATES]) {
        *dx = self.sim.model.derivatives(self.sim.state(), &self.sim.inputs).into();
    }

    fn evaluate(&self) -> Outputs {
        // Before initialization the state is the start state and the model holds the parameters
        // set so far.
        self.sim.model.outputs(self.sim.state(), &self.sim.inputs)
    }
    fn computed(&self, binding: Binding, e: &Outputs) -> Option<f64> {
        match binding {
            // Every derived quantity is linear in the model's outputs (overload = y1''/g, the
            // dissipated power a sum), so its derivative is the same map of theirs.
            Binding::Derived(d) => Some(derived_value(d, e, self.sim.model.params().g)),
            _ => None,
        }
    }
    fn stored(&self, binding: Binding) -> Option<f64> {
        match binding {
            Binding::Param(info) => Some((info.get)(self.sim.model.params())),
            Binding::Input(k) => Some(self.sim.inputs.get(k)),
            _ => None,
        }
    }
    fn store(&mut self, var: &Variable, value: f64) -> Result<bool, String> {
        match var.binding {
            Binding::Param(info) => {
                if !info.range.contains(value) {
                    return Err(info.range.refusal(var.name, value));
                }
                // A tunable parameter changed during the run is a jump like an input's.
                let changed = (info.get)(self.sim.model.params()) != value;
                self.sim.model.update_params(|p| (info.set)(p, value));
                Ok(changed)
            }
            Binding::Input(k) => {
                let old = self.sim.inputs.get(k);
                self.sim.inputs.set(k, value);
                self.sim.inputs.validate()?;
                Ok(old != value)
            }
            _ => Err(format!("{} is not a Real", var.name)),
        }
    }
    fn check_operating_point(&self) -> Result<(), String> {
        // The supply as a whole (after every value of a call) must be an operating point of the
        // motor; before initialization ends, where omega_nom may still change, that check
        // waits for initialize.
        self.sim.inputs.validate_with(self.sim.model.params())
    }
    fn restart(&mut self) {
        // The step-size history and the dense output belong to the old input.
        self.sim.restart();
    }

    fn integer(&self, binding: Binding) -> Option<u64> {
        let stats = &self.sim.integrator.stepping().stats;
        Some(match binding {
            Binding::SolverMethod => self.method as u64,
            Binding::SolverStat(0) => stats.accepted_steps,
            Binding::SolverStat(1) => stats.rejected_steps,
            Binding::SolverStat(2) => stats.rhs_evaluations,
            Binding::SolverStat(3) => stats.jacobian_evaluations,
            Binding::SolverStat(_) => stats.lu_decompositions,
            _ => return None,
        })
    }
    fn set_integer(&mut self, var: &Variable, value: i128) -> Result<(), String> {
        match var.binding {
            Binding::SolverMethod => {
                let methods = crate::simulation::METHODS;
                if usize::try_from(value).ok().and_then(crate::simulation::method_settings).is_none() {
                    return Err(format!("solver_method = {value} is not one of 0..={}", methods - 1));
                }
                self.method = value as usize;
                Ok(())
            }
            _ => Err(format!("{} is not an Integer", var.name)),
        }
    }
    fn boolean(&self, binding: Binding) -> Option<bool> {
        let p = self.sim.model.params();
        Some(match binding {
            Binding::GravityAsPrinted => p.gravity_as_printed,
            Binding::ExternalTorque => p.external_torque,
            Binding::ExactKinematics => p.exact_kinematics,
            Binding::InterpolateCommunicationPoints => self.sim.interpolate,
            _ => return None,
        })
    }
    fn set_boolean(&mut self, var: &Variable, b: bool) -> Result<(), String> {
        let model = &mut self.sim.model;
        match var.binding {
            Binding::GravityAsPrinted => model.update_params(|p| p.gravity_as_printed = b),
            Binding::ExternalTorque => model.update_params(|p| p.external_torque = b),
            Binding::ExactKinematics => model.update_params(|p| p.exact_kinematics = b),
            Binding::InterpolateCommunicationPoints => self.sim.interpolate = b,
            _ => return Err(format!("{} is not a Boolean", var.name)),
        }
        Ok(())
    }
    fn set_input_rate(&mut self, var: &Variable, rate: f64) -> Result<(), String> {
        let Binding::Input(k) = var.binding else {
            return Err(format!("{} is not an input", var.name));
        };
        self.sim.rates[k] = rate;
        Ok(())
    }
    fn clear_input_rates(&mut self) {
        self.sim.rates = [0.0; N_INPUTS];
    }

    fn initialize(&mut self, tolerance: f64, start: f64, stop: Option<f64>) -> Result<String, String> {
        let sim = &mut self.sim;
        sim.model.params().validate()?;
        sim.inputs.validate_with(sim.model.params())?;
        let (table, auto) = crate::simulation::method_settings(self.method)
            .ok_or_else(|| format!("solver_method = {} is not a method", self.method))?;
        let settings = SolverSettings { tolerance, tableau: table, auto, ..SolverSettings::default() };
        let (y0, inputs, rates, interpolate) = (*sim.state(), sim.inputs, sim.rates, sim.interpolate);
        *sim = Simulation::new(sim.model, inputs, &settings, start, y0);
        sim.rates = rates;
        sim.interpolate = interpolate;
        sim.stop_time = stop.unwrap_or(f64::INFINITY);
        Ok(settings.tableau.name.to_string())
    }

    fn step_to(&mut self, target: f64) -> Result<(), StepFailure> {
        let sim = &mut self.sim;
        if sim.rates.iter().any(|r| *r != 0.0) {
            // The ramp is linear, so omega0 and u_supply are monotone over the step and
            // psi = u omega_nom/omega0 too (where omega0 > 0): the end point decides.
            if let Err(e) = sim.inputs_at(target).validate_with(sim.model.params()) {
                return Err(StepFailure::Refused(format!(
                    "the input derivatives would take the inputs out of range by the end of this step (t = \
                     {target}): {e}; nothing was done, a shorter step or other derivatives can go on"
                )));
            }
        }
        sim.run_to(target).map_err(|e| StepFailure::Failed(e.to_string()))
    }

    fn stepper_work(&self) -> StepperWork {
        let st = self.sim.integrator.stepping();
        let switch = self.sim.integrator.switch().copied().unwrap_or_default();
        StepperWork { stats: st.stats, h_next: st.h_next, switch }
    }

    fn directional(&self, seeds: &Seeds) -> Outputs {
        let dy = State::from_column_slice(&seeds.states[..N_STATES]);
        let du: [f64; N_INPUTS] = seeds.inputs;
        self.sim.model.outputs_directional(self.sim.state(), &self.sim.inputs, &dy, &du)
    }

    fn with_parameter(&self, binding: Binding, value: f64) -> Self {
        let mut t = *self;
        if let Binding::Param(info) = binding {
            t.sim.model.update_params(|p| (info.set)(p, value));
        }
        t
    }

    fn rates(&self) -> Outputs {
        self.sim.model.output_rates(self.sim.state(), &self.sim.inputs)
    }
}
