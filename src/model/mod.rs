//! The physics of the vibration table and nothing else: parameters, mechanics, motor and the
//! derived quantities. It knows nothing of FMI or of the integrator.
//!
//! The first-order system has [`N_STATES`] = 12 states, laid out as
//! `(x1, y1, phi1, phi2, phi3, x1', y1', phi1', phi2', phi3', X, Y)`:
//! the five coordinates, their velocities and the motor's two rotor-flux states.

pub mod mechanics;
pub mod motor;
pub mod params;

use mechanics::{Mat5, Vec5};
pub use motor::Supply;
use nalgebra::{SMatrix, SVector};
pub use params::{ParamInfo, Params, PARAMETERS};

pub const N_STATES: usize = 12;
pub type State = SVector<f64, N_STATES>;
pub type Jacobian = SMatrix<f64, N_STATES, N_STATES>;

/// Index of each state in [`State`].
pub mod idx {
    pub const X1: usize = 0;
    pub const Y1: usize = 1;
    pub const PHI1: usize = 2;
    pub const PHI2: usize = 3;
    pub const PHI3: usize = 4;
    pub const X1_DOT: usize = 5;
    pub const Y1_DOT: usize = 6;
    pub const PHI1_DOT: usize = 7;
    pub const PHI2_DOT: usize = 8;
    pub const PHI3_DOT: usize = 9;
    pub const FLUX_X: usize = 10;
    pub const FLUX_Y: usize = 11;
}

/// Names of the states, in layout order (used for messages and tables).
pub const STATE_NAMES: [&str; N_STATES] =
    ["x1", "y1", "phi1", "phi2", "phi3", "x1_dot", "y1_dot", "phi1_dot", "phi2_dot", "phi3_dot", "flux_X", "flux_Y"];

/// The foundation's motion under the isolators (model-notes 3b): its translation and rocking
/// (x0, y0, phi0), absolute like x1, y1, phi1, and their rates (given by the foundation's model,
/// not derived here). Zero: the fixed foundation of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Base {
    pub q: [f64; 3],
    pub qd: [f64; 3],
}

/// Number of inputs, in the order of [`Inputs::get`] and [`INPUT_NAMES`].
pub const N_INPUTS: usize = 9;

/// The inputs' names as the FMU shows them, in the order of [`Inputs::get`].
pub const INPUT_NAMES: [&str; N_INPUTS] =
    ["omega0", "u_supply", "M_ext", "x_found", "y_found", "phi_found", "x_found_dot", "y_found_dot", "phi_found_dot"];

/// The inputs of the model, held or interpolated by the caller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    pub supply: Supply,
    /// External shaft torque, N m, used when `Params::external_torque` is set.
    pub m_ext: f64,
    /// The foundation's motion.
    pub base: Base,
}

impl Inputs {
    /// Input k in the order of [`INPUT_NAMES`].
    pub fn get(&self, k: usize) -> f64 {
        match k {
            0 => self.supply.omega0,
            1 => self.supply.u_supply,
            2 => self.m_ext,
            3..=5 => self.base.q[k - 3],
            _ => self.base.qd[k - 6],
        }
    }

    /// Set input k in the order of [`INPUT_NAMES`].
    pub fn set(&mut self, k: usize, value: f64) {
        match k {
            0 => self.supply.omega0 = value,
            1 => self.supply.u_supply = value,
            2 => self.m_ext = value,
            3..=5 => self.base.q[k - 3] = value,
            _ => self.base.qd[k - 6] = value,
        }
    }

    pub fn validate(&self) -> Result<(), String> {
        let s = &self.supply;
        if !(s.omega0.is_finite() && s.omega0 > 0.0) {
            return Err(format!("omega0 = {} must be a positive finite synchronous speed", s.omega0));
        }
        if !(s.u_supply.is_finite() && s.u_supply >= 0.0) {
            return Err(format!("u_supply = {} must be a finite voltage ratio >= 0", s.u_supply));
        }
        if !self.m_ext.is_finite() {
            return Err(format!("M_ext = {} must be finite", self.m_ext));
        }
        if let Some(k) = (3..N_INPUTS).find(|&k| !self.get(k).is_finite()) {
            return Err(format!("{} = {} must be finite", INPUT_NAMES[k], self.get(k)));
        }
        Ok(())
    }

    /// [`Inputs::validate`] and, for the built-in motor, the supply as an operating point of
    /// the motor with these parameters ([`motor::check_supply`]: the stator flux ratio).
    pub fn validate_with(&self, params: &Params) -> Result<(), String> {
        self.validate()?;
        if params.external_torque {
            return Ok(());
        }
        motor::check_supply(params, &self.supply)
    }
}

/// Everything the model computes at one state, beyond the derivatives.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs {
    /// Torque on the shaft, N m (the motor's, or `M_ext`).
    pub torque: f64,
    /// Generalised accelerations (x1'', y1'', phi1'', phi2'', phi3'').
    pub accel: [f64; 5],
    /// Forces and moment on the foundation through the isolators (Fx, Fy, M).
    pub foundation: [f64; 3],
    /// Mechanical power the drive delivers to the shaft, W.
    pub drive_power: f64,
    /// Power dissipated in isolators and bearings, W (see [`mechanics::dissipation`]).
    pub dissipation: [f64; 5],
    /// Kinetic plus potential energy, J (the potential is exact for consistent gravity).
    pub energy: f64,
    /// Time derivatives of the motor's flux states (X', Y').
    pub flux_rate: [f64; 2],
}

fn split(y: &State) -> (Vec5, Vec5) {
    (y.fixed_rows::<5>(0).into_owned(), y.fixed_rows::<5>(5).into_owned())
}

/// The vibration table with its parameters; the pure function `f(y, inputs)`.
///
/// The parameters are read with [`VibrationTable::params`] and changed with
/// [`VibrationTable::update_params`], which keeps what is computed from them once per parameter
/// set (the small-angle mass matrix taken apart) in step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VibrationTable {
    params: Params,
    small_angle: Option<mechanics::SmallAngleMass>,
}

impl Default for VibrationTable {
    fn default() -> Self {
        VibrationTable::new(Params::default())
    }
}

impl VibrationTable {
    pub fn new(params: Params) -> Self {
        VibrationTable { params, small_angle: mechanics::SmallAngleMass::new(&params) }
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Change the parameters in place.
    pub fn update_params(&mut self, change: impl FnOnce(&mut Params)) {
        change(&mut self.params);
        self.small_angle = mechanics::SmallAngleMass::new(&self.params);
    }

    fn shaft_torque(&self, y: &State, inputs: &Inputs) -> f64 {
        if self.params.external_torque {
            inputs.m_ext
        } else {
            motor::torque(&self.params, &inputs.supply, y[idx::FLUX_Y])
        }
    }

    /// Generalised accelerations solved from the mass matrix: by block elimination in the
    /// small-angle model, by Cholesky (it is SPD) with the exact kinematics.
    fn accelerations(&self, y: &State, torque: f64, base: &Base) -> (Vec5, Vec5) {
        let p = &self.params;
        let (q, qd) = split(y);
        let qdd = match &self.small_angle {
            Some(small) => small.accelerations(p, &q, &qd, torque, base),
            None => {
                let terms = mechanics::mass_terms(p, &q);
                MassSolver::new(terms.m).solve(&mechanics::forces_with(p, &terms, &q, &qd, torque, base))
            }
        };
        (qdd, qd)
    }

    /// dy/dt. Inlined into the Rosenbrock stages (scripts/step_instructions.sh measures it).
    #[inline]
    pub fn derivatives(&self, y: &State, inputs: &Inputs) -> State {
        let torque = self.shaft_torque(y, inputs);
        let (qdd, qd) = self.accelerations(y, torque, &inputs.base);
        let mut dy = State::zeros();
        dy.fixed_rows_mut::<5>(0).copy_from(&qd);
        dy.fixed_rows_mut::<5>(5).copy_from(&qdd);
        if !self.params.external_torque {
            let flux =
                motor::flux_derivative(&self.params, &inputs.supply, y[idx::PHI2_DOT], y[idx::FLUX_X], y[idx::FLUX_Y]);
            dy[idx::FLUX_X] = flux[0];
            dy[idx::FLUX_Y] = flux[1];
        }
        dy
    }

    /// Exact Jacobian d f / d y. From Mass qdd = rhs: d qdd/dz = Mass^-1 (d rhs/dz - dMass/dz qdd),
    /// and only the angles change the mass matrix (only phi2 in the small-angle model).
    pub fn jacobian(&self, y: &State, inputs: &Inputs) -> Jacobian {
        self.jacobian_with(y, inputs, None)
    }

    /// [`VibrationTable::jacobian`], given f(y) when the caller has it (an integrator always
    /// does): its accelerations are the qdd the Jacobian needs, so they are not solved again.
    pub fn jacobian_with(&self, y: &State, inputs: &Inputs, f: Option<&State>) -> Jacobian {
        let p = &self.params;
        let (q, qd) = split(y);
        let mut jac = Jacobian::zeros();
        for i in 0..5 {
            jac[(i, 5 + i)] = 1.0;
        }
        if !p.external_torque {
            let w = y[idx::PHI2_DOT];
            let fj = motor::flux_jacobian(p, &inputs.supply, w, y[idx::FLUX_X], y[idx::FLUX_Y]);
            for (r, row) in [idx::FLUX_X, idx::FLUX_Y].into_iter().enumerate() {
                jac[(row, idx::PHI2_DOT)] = fj[r][0];
                jac[(row, idx::FLUX_X)] = fj[r][1];
                jac[(row, idx::FLUX_Y)] = fj[r][2];
            }
        }
        // The torque enters rhs4 only, through the flux state Y.
        let torque_dy = if p.external_torque { 0.0 } else { motor::torque_dy(p, &inputs.supply) };
        let qdd = match f {
            Some(f) => f.fixed_rows::<5>(5).into_owned(),
            None => self.accelerations(y, self.shaft_torque(y, inputs), &inputs.base).0,
        };
        if let Some(small) = &self.small_angle {
            let rows = small.jacobian(p, &q, &qd, &qdd, torque_dy);
            jac.fixed_view_mut::<5, 10>(5, 0).copy_from(&rows.fixed_view::<5, 10>(0, 0));
            jac.fixed_view_mut::<5, 1>(5, idx::FLUX_Y).copy_from(&rows.fixed_view::<5, 1>(0, 10));
            return jac;
        }
        let terms = mechanics::mass_terms(p, &q);
        let chol = MassSolver::new(terms.m);
        let (mut dq, dqd) = mechanics::forces_jacobian(p, &terms, &q, &qd);
        for (k, &angle) in mechanics::ANGLES.iter().enumerate().filter(|(k, _)| terms.active[*k]) {
            let dmass_qdd = terms.d[k] * qdd;
            for r in 0..5 {
                dq[(r, angle)] -= dmass_qdd[r];
            }
        }
        // One solve for the 12 columns of d rhs / d y (positions, velocities, and the flux
        // states through the torque, which enters rhs4 only, through Y).
        let mut drhs = SMatrix::<f64, 5, N_STATES>::zeros();
        drhs.fixed_view_mut::<5, 5>(0, 0).copy_from(&dq);
        drhs.fixed_view_mut::<5, 5>(0, 5).copy_from(&dqd);
        drhs[(mechanics::PHI2, idx::FLUX_Y)] = torque_dy;
        jac.fixed_view_mut::<5, N_STATES>(5, 0).copy_from(&chol.solve(&drhs));
        jac
    }

    /// Derivative of f with respect to the inputs (in the order of [`INPUT_NAMES`]), column-wise.
    /// Multiplied by the inputs' time derivatives it gives df/dt for interpolated inputs.
    pub fn input_sensitivity(&self, y: &State, inputs: &Inputs) -> SMatrix<f64, N_STATES, N_INPUTS> {
        let p = &self.params;
        let mut sens = SMatrix::<f64, N_STATES, N_INPUTS>::zeros();
        let (q, _) = split(y);
        let chol = MassSolver::new(mechanics::mass_matrix(p, &q));
        // The foundation's motion enters the isolator rows linearly (model-notes 3b).
        for (k, (row, d_coordinate, d_rate)) in mechanics::base_coefficients(p).into_iter().enumerate() {
            for (col, d) in [(3 + k, d_coordinate), (6 + k, d_rate)] {
                let mut unit = Vec5::zeros();
                unit[row] = d;
                sens.fixed_view_mut::<5, 1>(5, col).copy_from(&chol.solve(&unit));
            }
        }
        if p.external_torque {
            let column = chol.solve(&Vec5::new(0.0, 0.0, 0.0, 1.0, 0.0));
            sens.fixed_view_mut::<5, 1>(5, 2).copy_from(&column);
        } else {
            let w = y[idx::PHI2_DOT];
            let fj = motor::flux_input_jacobian(p, &inputs.supply, w, y[idx::FLUX_X], y[idx::FLUX_Y]);
            for (r, row) in [idx::FLUX_X, idx::FLUX_Y].into_iter().enumerate() {
                sens[(row, 0)] = fj[r][0];
                sens[(row, 1)] = fj[r][1];
            }
            // The torque -2 Mmax psi Y depends on both supply inputs through psi = u omega_nom/omega0.
            let dtorque = motor::torque_input_derivative(p, &inputs.supply, y[idx::FLUX_Y]);
            for (col, d) in dtorque.into_iter().enumerate() {
                let column = chol.solve(&Vec5::new(0.0, 0.0, 0.0, d, 0.0));
                sens.fixed_view_mut::<5, 1>(5, col).copy_from(&column);
            }
        }
        sens
    }

    /// Time derivatives of the derived quantities along the solution through `y`, inputs held:
    /// d/dt g(y(t)) = g'(y) f(y), exactly.
    pub fn output_rates(&self, y: &State, inputs: &Inputs) -> Outputs {
        self.outputs_directional(y, inputs, &self.derivatives(y, inputs), &[0.0; N_INPUTS])
    }

    /// Exact directional derivative of every derived quantity at (y, inputs) along a change `dy`
    /// of the state and `du` of the inputs (in the order of [`INPUT_NAMES`]): the accelerations
    /// and flux rates from the exact Jacobian and input sensitivity, the torque from the motor
    /// law, the loads, losses and energy from their closed forms (the loads are linear in the
    /// state, the losses quadratic in the velocities, the energy 1/2 qd' M(q) qd + V(q)).
    pub fn outputs_directional(&self, y: &State, inputs: &Inputs, dy: &State, du: &[f64; N_INPUTS]) -> Outputs {
        let p = &self.params;
        let df =
            self.jacobian(y, inputs) * dy + self.input_sensitivity(y, inputs) * SVector::<f64, N_INPUTS>::from(*du);
        let base = &inputs.base;
        // The change of the foundation's motion, and of the table's relative to it.
        let dbase = Base { q: [du[3], du[4], du[5]], qd: [du[6], du[7], du[8]] };
        let (q, qd) = split(y);
        let (dq, dqd) = split(dy);
        let torque = self.shaft_torque(y, inputs);
        let dtorque = if p.external_torque {
            du[2]
        } else {
            // M = -2 Mmax psi(omega0, u) Y.
            let [d_omega0, d_u] = motor::torque_input_derivative(p, &inputs.supply, y[idx::FLUX_Y]);
            motor::torque_dy(p, &inputs.supply) * dy[idx::FLUX_Y] + d_omega0 * du[0] + d_u * du[1]
        };
        let terms = mechanics::mass_terms(p, &q);
        let mut dmass = Mat5::zeros();
        for (k, &angle) in mechanics::ANGLES.iter().enumerate().filter(|(k, _)| terms.active[*k]) {
            dmass += terms.d[k] * dq[angle];
        }
        Outputs {
            torque: dtorque,
            accel: [df[5], df[6], df[7], df[8], df[9]],
            // Linear in the stretch (q - base, qd - base rates) with no constant part: its
            // derivative is itself at the changes.
            foundation: mechanics::foundation_loads(p, &dq, &dqd, &dbase),
            drive_power: dtorque * qd[mechanics::PHI2] + torque * dqd[mechanics::PHI2],
            dissipation: mechanics::dissipation_derivative(p, &qd, &dqd, base, &dbase.qd),
            energy: qd.dot(&(terms.m * dqd))
                + 0.5 * qd.dot(&(dmass * qd))
                + mechanics::potential_gradient(p, &q, base).dot(&dq)
                - mechanics::base_coefficients(p)
                    .iter()
                    .enumerate()
                    .map(|(k, &(row, c, _))| c * (q[row] - base.q[k]) * dbase.q[k])
                    .sum::<f64>(),
            flux_rate: [df[idx::FLUX_X], df[idx::FLUX_Y]],
        }
    }

    /// Derived quantities at state `y`.
    pub fn outputs(&self, y: &State, inputs: &Inputs) -> Outputs {
        let p = &self.params;
        let torque = self.shaft_torque(y, inputs);
        let (qdd, qd) = self.accelerations(y, torque, &inputs.base);
        let (q, _) = split(y);
        Outputs {
            torque,
            accel: [qdd[0], qdd[1], qdd[2], qdd[3], qdd[4]],
            foundation: mechanics::foundation_loads(p, &q, &qd, &inputs.base),
            drive_power: torque * qd[mechanics::PHI2],
            dissipation: mechanics::dissipation(p, &qd, &inputs.base),
            energy: mechanics::kinetic_energy(p, &q, &qd) + mechanics::potential_energy(p, &q, &inputs.base),
            flux_rate: if p.external_torque {
                [0.0, 0.0]
            } else {
                motor::flux_derivative(p, &inputs.supply, y[idx::PHI2_DOT], y[idx::FLUX_X], y[idx::FLUX_Y])
            },
        }
    }
}

/// The factorised mass matrix. It is SPD for admissible parameters; a state that makes it
/// indefinite (only non-finite states can) yields NaN, which the integrator rejects, rather than
/// a panic.
struct MassSolver(Option<nalgebra::Cholesky<f64, nalgebra::U5>>);

impl MassSolver {
    fn new(mass: Mat5) -> Self {
        MassSolver(mass.cholesky())
    }

    fn solve<const C: usize>(&self, rhs: &SMatrix<f64, 5, C>) -> SMatrix<f64, 5, C> {
        match &self.0 {
            Some(chol) => chol.solve(rhs),
            None => SMatrix::<f64, 5, C>::from_element(f64::NAN),
        }
    }
}

#[cfg(test)]
mod tests;
