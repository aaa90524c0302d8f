//! The model coupled to the integrator: what one FMU instance advances in time.
//!
//! [`Plant`] is the model seen as an ODE system, with its inputs held (or ramped with the rates
//! a master passed) over a communication step. [`Simulation`] owns the model, the inputs and the
//! integrator, and is all that the FMI layer drives.

use crate::model::{idx, Inputs, State, VibrationTable, N_INPUTS, N_STATES};
use crate::solver::{
    tableau, Auto, Goal, Integrator, OdeSystem, Rosenbrock, SecondOrder, StepError, Stepper, Tableau, Tolerances,
};
use nalgebra::{SMatrix, SVector};

/// Typical magnitude of each state in operation: the absolute tolerance is `tol * nominal`.
/// The shaft angle grows without bound, so its error is controlled absolutely (no relative part,
/// model-notes section 6): at tol = 1e-6 every step keeps it within about 1e-6 rad.
pub const NOMINALS: [f64; N_STATES] = [1e-4, 3e-4, 2e-4, 1.0, 3e-3, 3e-2, 1e-1, 7e-2, 1.0, 7e-1, 1.0, 1.0];

/// Default relative tolerance of the built-in stepper.
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// The tolerances the stepper accepts: tighter than 1e-14 is below double precision's reach for
/// these states, looser than 0.1 is no longer an accuracy.
pub const TOLERANCE_RANGE: (f64, f64) = (1e-14, 0.1);

/// Ok for an admissible tolerance, else the reason.
pub fn check_tolerance(tol: f64) -> Result<(), String> {
    let (lo, hi) = TOLERANCE_RANGE;
    if tol.is_finite() && (lo..=hi).contains(&tol) {
        Ok(())
    } else {
        Err(format!("tolerance = {tol} is outside [{lo:e}, {hi}]"))
    }
}

/// Per-component tolerances for a scalar tolerance `tol`.
pub fn tolerances(tol: f64) -> Tolerances<N_STATES> {
    let mut rtol = SVector::<f64, N_STATES>::from_element(tol);
    rtol[idx::PHI2] = 0.0;
    let atol = SVector::<f64, N_STATES>::from_iterator(NOMINALS.iter().map(|n| n * tol));
    Tolerances { rtol, atol }
}

/// The weights of solver_method auto: every state controlled absolutely, `tol * nominal`. The
/// relative part of [`tolerances`] lets the shaft speed (about 300 rad/s against its nominal 1)
/// err 300 times more than its nominal says, and the speed's error integrates into the phase of
/// every vibration: over a long run that phase error is most of the error in y1. Rodas5P keeps
/// [`tolerances`] (its results are the released ones); auto, new, controls the phase.
pub fn absolute_tolerances(tol: f64) -> Tolerances<N_STATES> {
    Tolerances { rtol: SVector::zeros(), ..tolerances(tol) }
}

/// The model as an ODE system over one communication step. Inputs are `inputs + rates (t - t_ref)`
/// (rates zero when the master holds them).
pub struct Plant<'a> {
    pub model: &'a VibrationTable,
    pub inputs: Inputs,
    /// d/dt of the inputs, in the order of [`crate::model::INPUT_NAMES`].
    pub rates: [f64; N_INPUTS],
    pub t_ref: f64,
}

impl Plant<'_> {
    pub fn inputs_at(&self, t: f64) -> Inputs {
        let dt = t - self.t_ref;
        let mut inputs = self.inputs;
        for (k, rate) in self.rates.iter().enumerate().filter(|(_, r)| **r != 0.0) {
            inputs.set(k, inputs.get(k) + rate * dt);
        }
        inputs
    }

    fn ramped(&self) -> bool {
        self.rates.iter().any(|r| *r != 0.0)
    }
}

impl OdeSystem<N_STATES> for Plant<'_> {
    /// The first five equations are q' = v: W is solved by its 7 x 7 Schur complement.
    type Factorisation = SecondOrder<N_STATES, 5, { N_STATES - 5 }>;

    fn rhs(&self, t: f64, y: &State) -> State {
        self.model.derivatives(y, &self.inputs_at(t))
    }

    fn jacobian(&self, t: f64, y: &State, f: &State) -> (SMatrix<f64, N_STATES, N_STATES>, State) {
        let inputs = self.inputs_at(t);
        let jac = self.model.jacobian_with(y, &inputs, Some(f));
        let dfdt = if self.ramped() {
            self.model.input_sensitivity(y, &inputs) * SVector::<f64, N_INPUTS>::from(self.rates)
        } else {
            State::zeros()
        };
        (jac, dfdt)
    }
}

/// `solver_method`'s values, each with its number written out: users' scripts, saved FMU states
/// and the variable's description hold these numbers, so none follows from a list's position
/// or length. A new Rosenbrock table gets the next unused number here (a test checks that every
/// table of [`tableau::ALL`] has one, and that the numbers are distinct and contiguous).
/// `auto`: DOP853 with stiffness switching to Rodas5P.
pub const SOLVER_METHODS: [(usize, &Tableau, bool); 4] = [
    (0, &tableau::RODAS5P, false),
    (1, &tableau::RODAS4, false),
    (2, &tableau::RODAS4P, false),
    (3, &tableau::RODAS5P, true),
];
/// How many values `solver_method` has (they are 0..METHODS).
pub const METHODS: usize = SOLVER_METHODS.len();

/// The Rosenbrock table and whether stiffness switching is on, for `solver_method` = `method`;
/// None for a number that is no method.
pub fn method_settings(method: usize) -> Option<(&'static Tableau, bool)> {
    SOLVER_METHODS.iter().find(|(number, _, _)| *number == method).map(|&(_, table, auto)| (table, auto))
}

/// Solver choices a user can make.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    pub tolerance: f64,
    pub tableau: &'static Tableau,
    /// DOP853 while the problem is not stiff, the table where it is (solver_method auto).
    pub auto: bool,
    /// Upper bound of the internal step, s (infinite: only accuracy limits it).
    pub max_step: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            tolerance: DEFAULT_TOLERANCE,
            tableau: &tableau::RODAS5P,
            auto: false,
            max_step: f64::INFINITY,
        }
    }
}

/// A running simulation: model, inputs and integrator.
///
/// The master sees the communication time `t_comm` and the state `y_comm` there. Normally the
/// integrator's steps land exactly on every communication point, so both equal the integrator's
/// own. With `interpolate` the integrator takes its natural steps past communication points and
/// `y_comm` comes from the dense output; steps then land exactly only on `stop_time` and when
/// inputs are ramped, and a jump of an input rewinds the integrator to `t_comm`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Simulation {
    pub model: VibrationTable,
    pub inputs: Inputs,
    pub rates: [f64; N_INPUTS],
    pub integrator: Integrator<N_STATES>,
    pub t_comm: f64,
    pub y_comm: State,
    pub interpolate: bool,
    /// Where steps must land when interpolating (the experiment's stop time, else infinity).
    pub stop_time: f64,
}

impl Simulation {
    pub fn new(model: VibrationTable, inputs: Inputs, settings: &SolverSettings, t0: f64, y0: State) -> Self {
        let tol = if settings.auto { absolute_tolerances(settings.tolerance) } else { tolerances(settings.tolerance) };
        let mut rosenbrock = Rosenbrock::new(settings.tableau, tol, t0, y0);
        rosenbrock.stepping.h_max = settings.max_step;
        let integrator =
            if settings.auto { Integrator::Auto(Auto::new(rosenbrock)) } else { Integrator::Rosenbrock(rosenbrock) };
        Simulation {
            model,
            inputs,
            rates: [0.0; N_INPUTS],
            integrator,
            t_comm: t0,
            y_comm: y0,
            interpolate: false,
            stop_time: f64::INFINITY,
        }
    }

    /// The communication time.
    pub fn time(&self) -> f64 {
        self.t_comm
    }

    /// The state at the communication time.
    pub fn state(&self) -> &State {
        &self.y_comm
    }

    /// Set the state at the communication time (start values before initialization).
    pub fn set_state(&mut self, i: usize, value: f64) {
        self.y_comm[i] = value;
        self.integrator.stepping_mut().y[i] = value;
    }

    /// All states at once (Model Exchange's fmiXSetContinuousStates).
    pub fn set_states(&mut self, values: &[f64; N_STATES]) {
        self.y_comm = State::from(*values);
        self.integrator.stepping_mut().y = self.y_comm;
    }

    /// Go on from the communication point after a jump of an input or a tunable parameter:
    /// steps past it are dropped, the error history restarts, the step size carries over
    /// ([`Stepper::restart_after_jump`]).
    pub fn restart(&mut self) {
        self.integrator.restart_after_jump(self.t_comm, self.y_comm);
    }

    /// The inputs at time `t`, ramped from the communication time with `self.rates`.
    pub fn inputs_at(&self, t: f64) -> Inputs {
        Plant { model: &self.model, inputs: self.inputs, rates: self.rates, t_ref: self.t_comm }.inputs_at(t)
    }

    /// Run the table to `t_end`, inputs ramped from the current time with `self.rates` (one
    /// communication step; a stepper's own `Stepper::advance_to` only integrates).
    pub fn run_to(&mut self, t_end: f64) -> Result<(), StepError> {
        let plant = Plant { model: &self.model, inputs: self.inputs, rates: self.rates, t_ref: self.t_comm };
        let ramped = plant.ramped();
        if self.integrator.stepping().t > self.t_comm && ramped {
            // The steps past t_comm assumed held inputs: drop them.
            self.integrator.rewind(self.t_comm, self.y_comm);
        }
        let land_at = if self.interpolate && !ramped { self.stop_time.max(t_end) } else { t_end };
        // Only interpolation reads the continuous extension; without it the steps skip it.
        let result = self.integrator.advance(&plant, Goal { t_end, land_at, dense_output: self.interpolate });
        match result {
            Ok(()) => {
                let st = self.integrator.stepping();
                self.y_comm = match (&st.dense, st.t > t_end) {
                    (Some(dense), true) => dense.value(t_end),
                    _ => st.y,
                };
                self.t_comm = t_end;
            }
            Err(_) => {
                let st = self.integrator.stepping();
                self.t_comm = st.t;
                self.y_comm = st.y;
            }
        }
        // Inputs move on with their rates to the communication time reached.
        self.inputs = plant.inputs_at(self.t_comm);
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solver_method_numbers_are_the_released_ones_and_every_table_has_its_own() {
        // As released in 0.1.0 and 0.2.0 (the variable's description: "0 Rodas5P (default), 1
        // Rodas4, 2 Rodas4P (Rosenbrock methods), 3 auto"), and as python/vibtable and users'
        // scripts set them.
        let released = [(0, "Rodas5P", false), (1, "Rodas4", false), (2, "Rodas4P", false), (3, "Rodas5P", true)];
        for (number, name, auto) in released {
            let (table, switching) = method_settings(number).expect("a released number");
            assert_eq!((table.name, switching), (name, auto), "solver_method {number}");
        }
        // Distinct numbers 0..METHODS, so that the variable's range says them all.
        let mut numbers: Vec<usize> = SOLVER_METHODS.iter().map(|m| m.0).collect();
        numbers.sort_unstable();
        assert_eq!(numbers, (0..METHODS).collect::<Vec<_>>());
        // A table added to tableau::ALL without a number of its own fails here.
        for table in tableau::ALL {
            let plain = SOLVER_METHODS.iter().filter(|(_, t, auto)| t.name == table.name && !auto).count();
            assert_eq!(plain, 1, "{} needs exactly one solver_method number", table.name);
        }
        assert!(method_settings(METHODS).is_none());
    }
}
