//! `InductionMotorDrive`: the table's induction motor as an FMU of its own (model-notes sections
//! 4 and 4b, rotor-flux form, variable supply). Its inputs are the shaft speed and the supply a
//! converter sets; its output is the torque on the shaft, which the table takes as `M_ext` with
//! `external_torque = true`. The equations are the table's own (`model::motor`), on the same
//! parameters with the same defaults and ranges:
//!
//! ```text
//! psi = u_supply omega_nom / omega0,   a = (omega0 - w) / (s_k omega_nom)
//! T_D X' = psi - X + a Y,   T_D Y' = -Y - a X,   M_motor = -2 Mmax psi Y
//! M = M_motor - M_load r(t),   r = 0 before t_load, rising linearly to 1 over t_rise
//! ```
//! M_load is a load torque on the shaft beside the table (a brake on the test rig: the load step
//! of a drive test, as Modelica's Rotational.Sources.TorqueStep), off by default (M_load = 0).
//! Its rise over t_rise keeps the output continuous in time, so that a Model Exchange importer
//! needs no time event.

use super::{
    padded, quantity as q, state_info as s, At, Dynamics, Equations, Interface, Quantity, StateInfo, Values, MAX_PARAMS,
};
use crate::model::{motor, Params};
use std::sync::LazyLock;

pub struct Drive;

pub static DRIVE: Drive = Drive;

/// The motor's parameters, taken from the table's declarations: names, defaults, units,
/// descriptions and lower bounds are the table's.
const PARAMETER_NAMES: [&str; 4] = ["Mmax", "T_D", "s_k", "omega_nom"];

/// The load step's parameters, after the motor's four.
const LOAD: [Quantity; 3] = [
    q(
        "M_load",
        "N.m",
        "Load torque on the shaft beside the table (a brake), switched on at t_load; 0: no load",
        0.0,
        Some(0.0),
    ),
    q("t_load", "s", "Time the load torque starts to rise", 0.0, None),
    q("t_rise", "s", "Time the load torque takes to rise from 0 to M_load (linearly)", 0.01, Some(1e-9)),
];

static PARAMETERS: LazyLock<Vec<Quantity>> = LazyLock::new(|| {
    MOTOR_PARAMS
        .iter()
        .map(|info| Quantity {
            name: info.name,
            unit: info.unit,
            description: info.description,
            start: info.default,
            min: Some(info.range.lower),
            max: None,
        })
        .chain(LOAD)
        .collect()
});

const STATES: [StateInfo; 2] = [
    s(q("flux_X", "1", "Rotor flux, real part (normalised to rated flux)", 0.0, None), 1.0, false, "1/s"),
    s(
        q("flux_Y", "1", "Rotor flux, imaginary part (normalised); M = -2 Mmax psi flux_Y", 0.0, None),
        1.0,
        false,
        "1/s",
    ),
];

const OUTPUTS: [Quantity; 3] = [
    q("M", "N.m", "Torque on the table's shaft (to its M_ext): the motor's less the load torque", 0.0, None),
    q("M_motor", "N.m", "Electromagnetic torque of the motor", 0.0, None),
    q("P_shaft", "W", "Mechanical power the motor delivers to the shaft, M_motor * shaft_speed", 0.0, None),
];

const INPUTS: [Quantity; 3] = [
    q("shaft_speed", "rad/s", "Speed of the shaft the motor drives (the table's phi2_dot)", 0.0, None),
    q(
        "omega0",
        "rad/s",
        "Synchronous speed of the supply (2 pi f for the 2-pole motor); must be positive",
        314.0,
        Some(0.0),
    ),
    q("u_supply", "1", "Supply voltage ratio: 1 rated, 0 switched off (V/f: omega0/omega_nom)", 1.0, Some(0.0)),
];

/// The table's declarations of the motor's parameters, in the order of [`PARAMETER_NAMES`],
/// looked up once (f, its Jacobian and the outputs read them on every evaluation).
static MOTOR_PARAMS: LazyLock<[&'static crate::model::ParamInfo; 4]> =
    LazyLock::new(|| PARAMETER_NAMES.map(|name| Params::find(name).expect("a motor parameter of the table")));

impl Drive {
    /// The table's parameter set with the motor's four from `p` (the rest unused here).
    fn params(p: &[f64; MAX_PARAMS]) -> Params {
        let mut params = Params::default();
        for (k, info) in MOTOR_PARAMS.iter().enumerate() {
            (info.set)(&mut params, p[k]);
        }
        params
    }
}

/// Lazy like the parameter list it names (taken from the table's parameters).
static INTERFACE: LazyLock<Interface> = LazyLock::new(|| Interface {
    identifier: "InductionMotorDrive",
    description: "Induction motor (Kloss characteristic, rotor-flux form, model-notes 4 and 4b) as a drive for the \
        vibration table: shaft speed and supply in, torque out",
    states: &STATES,
    outputs: &OUTPUTS,
    inputs: &INPUTS,
    parameters: &PARAMETERS,
});

impl Dynamics for Drive {
    fn interface(&self) -> &'static Interface {
        &INTERFACE
    }

    fn equations<const N: usize>(&self, p: &[f64; MAX_PARAMS], x: &At<N>) -> Equations<N> {
        let (t, u, y) = (x.t, &x.u, &x.y);
        let (params, supply) = (Self::params(p), motor::Supply { omega0: u[1], u_supply: u[2] });
        let flux = motor::flux_derivative(&params, &supply, u[0], y[0], y[1]);
        let torque = motor::torque(&params, &supply, y[1]);
        let (m_load, t_load, t_rise) = (p[4], p[5], p[6]);
        let rise = ((t - t_load) / t_rise).clamp(0.0, 1.0);
        (padded(flux), padded([torque - rise * m_load, torque, torque * u[0]]))
    }

    fn check(&self, v: &Values) -> Result<(), String> {
        for (k, info) in MOTOR_PARAMS.iter().enumerate() {
            if !info.range.contains(v.p[k]) {
                return Err(info.range.refusal(info.name, v.p[k]));
            }
        }
        let supply = motor::Supply { omega0: v.u[1], u_supply: v.u[2] };
        if supply.omega0.is_nan() || supply.omega0 <= 0.0 {
            return Err(format!(
                "omega0 = {} rad/s: the synchronous speed must be positive (switch the motor off with u_supply = 0)",
                supply.omega0
            ));
        }
        motor::check_supply(&Self::params(&v.p), &supply)
    }

    fn generic_points(&self) -> Vec<(Values, super::CState)> {
        let mut v = super::start_values(self);
        v.u = [250.0, 300.0, 0.95, 0.0];
        // The structure is probed at t = 0.5 (description.rs): inside the load's rise.
        v.p[4] = 2.0;
        v.p[5] = 0.495;
        let mut y = super::CState::zeros();
        y[0] = 0.5;
        y[1] = -0.3;
        vec![(v, y)]
    }
}
