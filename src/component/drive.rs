//! `InductionMotorDrive`: the table's induction motor as an FMU of its own (model-notes sections
//! 4 and 4b, rotor-flux form, variable supply). Its inputs are the shaft speed and the supply a
//! converter sets; its output is the torque on the shaft, which the table takes as `M_ext` with
//! `external_torque = true`. The equations are the table's own (`model::motor`), on the same
//! parameters with the same defaults and ranges:
//!
//! ```text
//! psi = u_supply omega_nom / omega0,   a = (omega0 - w) / (s_k omega_nom)
//! T_D X' = psi - X + a Y,   T_D Y' = -Y - a X,   M = -2 Mmax psi Y
//! ```

use super::{CState, Model, Quantity, StateInfo, Values, MAX_OUTPUTS, MAX_STATES};
use crate::model::{motor, Params};
use nalgebra::SMatrix;
use std::sync::LazyLock;

pub struct Drive;

/// The equations and connections, as the documentation page shows them.
pub const EQUATIONS: &str = "psi = u_supply omega_nom / omega0,   a = (omega0 - shaft_speed) / (s_k omega_nom)
T_D flux_X' = psi - flux_X + a flux_Y
T_D flux_Y' =     - flux_Y - a flux_X
M = -2 Mmax psi flux_Y,   P_shaft = M shaft_speed           (model-notes 4 and 4b)

Connections: shaft_speed <- table phi2_dot; M -> table M_ext (external_torque = true);
omega0, u_supply <- FrequencyConverter.";

pub static DRIVE: Drive = Drive;

/// The motor's parameters, taken from the table's declarations: names, defaults, units,
/// descriptions and lower bounds are the table's.
const PARAMETER_NAMES: [&str; 4] = ["Mmax", "T_D", "s_k", "omega_nom"];

static PARAMETERS: LazyLock<Vec<Quantity>> = LazyLock::new(|| {
    PARAMETER_NAMES
        .iter()
        .map(|name| {
            let info = Params::find(name).expect("a motor parameter of the table");
            Quantity {
                name: info.name,
                unit: info.unit,
                description: info.description,
                start: info.default,
                min: Some(info.range.lower),
                max: None,
            }
        })
        .collect()
});

const STATES: [StateInfo; 2] = [
    StateInfo {
        quantity: Quantity {
            name: "flux_X",
            unit: "1",
            description: "Rotor flux, real part (normalised to rated flux)",
            start: 0.0,
            min: None,
            max: None,
        },
        nominal: 1.0,
        output: false,
        rate_unit: "1/s",
    },
    StateInfo {
        quantity: Quantity {
            name: "flux_Y",
            unit: "1",
            description: "Rotor flux, imaginary part (normalised); M = -2 Mmax psi flux_Y",
            start: 0.0,
            min: None,
            max: None,
        },
        nominal: 1.0,
        output: false,
        rate_unit: "1/s",
    },
];

const OUTPUTS: [Quantity; 2] = [
    Quantity {
        name: "M",
        unit: "N.m",
        description: "Electromagnetic torque on the shaft (to the table's M_ext)",
        start: 0.0,
        min: None,
        max: None,
    },
    Quantity {
        name: "P_shaft",
        unit: "W",
        description: "Mechanical power delivered to the shaft, M * shaft_speed",
        start: 0.0,
        min: None,
        max: None,
    },
];

const INPUTS: [Quantity; 3] = [
    Quantity {
        name: "shaft_speed",
        unit: "rad/s",
        description: "Speed of the shaft the motor drives (the table's phi2_dot)",
        start: 0.0,
        min: None,
        max: None,
    },
    Quantity {
        name: "omega0",
        unit: "rad/s",
        description: "Synchronous speed of the supply (2 pi f for the 2-pole motor); must be positive",
        start: 314.0,
        min: Some(0.0),
        max: None,
    },
    Quantity {
        name: "u_supply",
        unit: "1",
        description: "Supply voltage ratio: 1 rated, 0 switched off (V/f: omega0/omega_nom)",
        start: 1.0,
        min: Some(0.0),
        max: None,
    },
];

impl Drive {
    /// The table's parameter set with the motor's four from `v` (the rest unused here).
    fn params(v: &Values) -> Params {
        let mut p = Params::default();
        for (k, name) in PARAMETER_NAMES.iter().enumerate() {
            let info = Params::find(name).expect("a motor parameter of the table");
            (info.set)(&mut p, v.p[k]);
        }
        p
    }

    fn supply(v: &Values) -> motor::Supply {
        motor::Supply { omega0: v.u[1], u_supply: v.u[2] }
    }
}

impl Model for Drive {
    fn identifier(&self) -> &'static str {
        "InductionMotorDrive"
    }
    fn description(&self) -> &'static str {
        "Induction motor (Kloss characteristic, rotor-flux form, model-notes 4 and 4b) as a drive for the \
         vibration table: shaft speed and supply in, torque out"
    }
    fn states(&self) -> &'static [StateInfo] {
        &STATES
    }
    fn outputs(&self) -> &'static [Quantity] {
        &OUTPUTS
    }
    fn inputs(&self) -> &'static [Quantity] {
        &INPUTS
    }
    fn parameters(&self) -> &'static [Quantity] {
        &PARAMETERS
    }

    fn derivatives(&self, v: &Values, y: &CState) -> CState {
        let [dx, dy] = motor::flux_derivative(&Self::params(v), &Self::supply(v), v.u[0], y[0], y[1]);
        let mut d = CState::zeros();
        d[0] = dx;
        d[1] = dy;
        d
    }

    fn jacobian(&self, v: &Values, y: &CState) -> SMatrix<f64, MAX_STATES, MAX_STATES> {
        // Rows [d/dw, d/dX, d/dY] of (X', Y').
        let rows = motor::flux_jacobian(&Self::params(v), &Self::supply(v), v.u[0], y[0], y[1]);
        let mut jac = SMatrix::zeros();
        for (i, row) in rows.iter().enumerate() {
            jac[(i, 0)] = row[1];
            jac[(i, 1)] = row[2];
        }
        jac
    }

    fn output_values(&self, v: &Values, y: &CState) -> [f64; MAX_OUTPUTS] {
        let torque = motor::torque(&Self::params(v), &Self::supply(v), y[1]);
        [torque, torque * v.u[0], 0.0, 0.0]
    }

    fn check(&self, v: &Values) -> Result<(), String> {
        for (k, name) in PARAMETER_NAMES.iter().enumerate() {
            let info = Params::find(name).expect("a motor parameter of the table");
            if !info.range.contains(v.p[k]) {
                return Err(format!("{name} = {} is outside its admissible range {}", v.p[k], info.range.describe()));
            }
        }
        let supply = Self::supply(v);
        if supply.omega0.is_nan() || supply.omega0 <= 0.0 {
            return Err(format!(
                "omega0 = {} rad/s: the synchronous speed must be positive (switch the motor off with u_supply = 0)",
                supply.omega0
            ));
        }
        motor::check_supply(&Self::params(v), &supply)
    }

    fn generic_points(&self) -> Vec<(Values, CState)> {
        let mut v = super::start_values(self);
        v.u = [250.0, 300.0, 0.95, 0.0];
        let mut y = CState::zeros();
        y[0] = 0.5;
        y[1] = -0.3;
        vec![(v, y)]
    }
}
