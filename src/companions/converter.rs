//! `FrequencyConverter`: a V/f frequency converter with a speed controller, the drive's supply.
//!
//! A PI controller on the shaft-speed error e = speed_setpoint - speed commands the synchronous
//! speed, with the setpoint fed forward (the motor runs a little below its synchronous speed;
//! the integral supplies that slip):
//!
//! ```text
//! c = speed_setpoint + kp e + ki z                      PI command, z the error's integral
//! r = clamp(c, omega_min, omega_max)                    the converter's frequency range
//! omega0' = clamp((r - omega0) / T_f, -ramp_rate, ramp_rate)
//!                                                       first-order response, ramp-limited
//! u_supply = clamp(omega0 / omega_nom, 0, 1)            V/f, rated voltage at most
//! z' = e (1 - s_range) (1 - s_ramp)
//! ```
//! where s_range rises from 0 to 1 as the command passes the range (in the direction e drives
//! it) by 0 to 1 rad/s, and s_ramp as the rate (omega_command - omega0)/T_f passes the ramp by 0
//! to 5 % of it (`companions::windup_share`).
//!
//! The last line is the anti-windup (conditional integration, Astrom and Hagglund, "Advanced
//! PID Control", 2006, section 3.5): while the range or the ramp limits the output, the
//! integral stops growing in the limiting direction, so the speed does not overshoot by the
//! windup once the limit releases. u_supply = omega0/omega_nom keeps the motor's flux at its
//! rated value below rated frequency (model-notes 4b: the same breakdown torque at every
//! frequency) and holds the voltage at rated above it (field weakening).

use super::{
    quantity as q, state_info as s, CState, Dynamics, Interface, Quantity, Sensitivities, StateInfo, Values,
    MAX_OUTPUTS, MAX_STATES,
};
use nalgebra::SMatrix;

pub struct Converter;

pub static CONVERTER: Converter = Converter;

const PARAMETERS: [Quantity; 7] = [
    q("kp", "1", "Proportional gain: synchronous-speed command per unit of speed error", 2.0, Some(0.0)),
    q("ki", "1/s", "Integral gain of the speed controller", 10.0, Some(0.0)),
    q("T_f", "s", "Time constant of the converter's frequency response", 0.02, Some(1e-6)),
    q(
        "ramp_rate",
        "rad/s2",
        "Largest rate of change of the synchronous speed (the converter's ramp)",
        300.0,
        Some(1e-6),
    ),
    q("omega_min", "rad/s", "Lowest synchronous speed the converter gives", 10.0, Some(1e-6)),
    q("omega_max", "rad/s", "Highest synchronous speed the converter gives", 360.0, Some(1e-6)),
    q(
        "omega_nom",
        "rad/s",
        "Rated synchronous speed of the motor: u_supply = omega0/omega_nom up to 1 (V/f)",
        314.0,
        Some(1e-6),
    ),
];

const INPUTS: [Quantity; 2] = [
    q("speed_setpoint", "rad/s", "Shaft speed to reach", 0.0, None),
    q("speed", "rad/s", "Measured shaft speed (the table's phi2_dot)", 0.0, None),
];

const STATES: [StateInfo; 2] = [
    s(
        q("omega0", "rad/s", "Synchronous speed of the supply (to the drive's omega0)", 10.0, None),
        300.0,
        true,
        "rad/s2",
    ),
    s(q("z", "rad", "Integral of the speed error (the PI controller's state)", 0.0, None), 1.0, false, "rad/s"),
];

const OUTPUTS: [Quantity; 2] = [
    q("u_supply", "1", "Supply voltage ratio (to the drive's u_supply): omega0/omega_nom, at most 1", 0.0, None),
    q("omega_command", "rad/s", "The PI command within the frequency range, before the ramp", 0.0, None),
];

/// The anti-windup bands: 1 rad/s past the frequency range, 5 % of the ramp rate past the ramp.
pub const RANGE_BAND: f64 = 1.0;
pub const RAMP_BAND_SHARE: f64 = 0.05;

/// The converter's law at one point, with the partial derivatives the Jacobian needs.
struct Law {
    d_omega0: f64,
    d_z: f64,
    u_supply: f64,
    command: f64,
    /// d omega0' / d omega0 and / d z.
    d_omega0_d: [f64; 2],
    /// d z' / d omega0 and / d z.
    d_z_d: [f64; 2],
    /// d omega0' and d z' by the inputs (speed_setpoint, speed).
    d_omega0_du: [f64; 2],
    d_z_du: [f64; 2],
    /// d command / d z and by the inputs; d u_supply / d omega0.
    command_dz: f64,
    command_du: [f64; 2],
    u_supply_d: f64,
}

fn law(v: &Values, y: &CState) -> Law {
    let [kp, ki, t_f, ramp, omega_min, omega_max, omega_nom, ..] = v.p;
    let (setpoint, speed) = (v.u[0], v.u[1]);
    let (omega0, z) = (y[0], y[1]);
    let e = setpoint - speed;
    let c = setpoint + kp * e + ki * z;
    let r = c.clamp(omega_min, omega_max);
    let in_range = (omega_min..=omega_max).contains(&c);
    let dr_dz = if in_range { ki } else { 0.0 };
    // d e and d c by (speed_setpoint, speed); the command follows c inside the range.
    let (de_du, dc_du) = ([1.0, -1.0], [1.0 + kp, -kp]);
    let dr_du = if in_range { dc_du } else { [0.0, 0.0] };
    let rate = (r - omega0) / t_f;
    let d_omega0 = rate.clamp(-ramp, ramp);
    let ramp_free = rate.abs() < ramp;
    // How far the command passes the range and the ramp in the direction e drives it.
    let sign = e.signum();
    let (range_excess, range_d) = if e >= 0.0 { (c - omega_max, 1.0) } else { (omega_min - c, -1.0) };
    let (ramp_excess, ramp_d) = (sign * rate - ramp, sign);
    let (s_c, ds_c) = super::windup_share(range_excess, RANGE_BAND);
    let (s_r, ds_r) = super::windup_share(ramp_excess, RAMP_BAND_SHARE * ramp);
    let d_z = e * (1.0 - s_c) * (1.0 - s_r);
    // d s_c/d z = ds_c * range_d * ki; d s_r/d omega0 = ds_r * ramp_d * (-1/T_f),
    // d s_r/d z = ds_r * ramp_d * dr_dz / T_f; by an input k, d s_c = ds_c * range_d * dc_du[k]
    // and d s_r = ds_r * ramp_d * dr_du[k] / T_f.
    let ds_c_dz = ds_c * range_d * ki;
    let d_z_du = [0, 1].map(|k| {
        let (ds_c_k, ds_r_k) = (ds_c * range_d * dc_du[k], ds_r * ramp_d * dr_du[k] / t_f);
        de_du[k] * (1.0 - s_c) * (1.0 - s_r) - e * ds_c_k * (1.0 - s_r) - e * (1.0 - s_c) * ds_r_k
    });
    let ds_r = [ds_r * ramp_d * (-1.0 / t_f), ds_r * ramp_d * dr_dz / t_f];
    let ratio = omega0 / omega_nom;
    Law {
        d_omega0,
        d_z,
        u_supply: ratio.clamp(0.0, 1.0),
        command: r,
        d_omega0_d: if ramp_free { [-1.0 / t_f, dr_dz / t_f] } else { [0.0, 0.0] },
        d_z_d: [-e * (1.0 - s_c) * ds_r[0], -e * (ds_c_dz * (1.0 - s_r) + (1.0 - s_c) * ds_r[1])],
        d_omega0_du: if ramp_free { dr_du.map(|d| d / t_f) } else { [0.0, 0.0] },
        d_z_du,
        command_dz: dr_dz,
        command_du: dr_du,
        u_supply_d: if (0.0..=1.0).contains(&ratio) { 1.0 / omega_nom } else { 0.0 },
    }
}

const INTERFACE: Interface = Interface {
    identifier: "FrequencyConverter",
    description:
        "V/f frequency converter with a PI shaft-speed controller, frequency range, ramp limit and anti-windup: \
        the supply (omega0, u_supply) of the InductionMotorDrive",
    states: &STATES,
    outputs: &OUTPUTS,
    inputs: &INPUTS,
    parameters: &PARAMETERS,
};

impl Dynamics for Converter {
    fn interface(&self) -> &'static Interface {
        &INTERFACE
    }

    fn derivatives(&self, v: &Values, y: &CState) -> CState {
        let l = law(v, y);
        let mut d = CState::zeros();
        d[0] = l.d_omega0;
        d[1] = l.d_z;
        d
    }

    fn jacobian(&self, v: &Values, y: &CState) -> SMatrix<f64, MAX_STATES, MAX_STATES> {
        let l = law(v, y);
        let mut jac = SMatrix::zeros();
        jac[(0, 0)] = l.d_omega0_d[0];
        jac[(0, 1)] = l.d_omega0_d[1];
        jac[(1, 0)] = l.d_z_d[0];
        jac[(1, 1)] = l.d_z_d[1];
        jac
    }

    fn sensitivities(&self, _t: f64, v: &Values, y: &CState) -> Sensitivities {
        let l = law(v, y);
        let mut s = Sensitivities::default();
        for k in 0..2 {
            s.f_u[(0, k)] = l.d_omega0_du[k];
            s.f_u[(1, k)] = l.d_z_du[k];
            s.out_u[(1, k)] = l.command_du[k];
        }
        s.out_y[(0, 0)] = l.u_supply_d;
        s.out_y[(1, 1)] = l.command_dz;
        s
    }

    fn output_values(&self, _t: f64, v: &Values, y: &CState) -> [f64; MAX_OUTPUTS] {
        let l = law(v, y);
        [l.u_supply, l.command, 0.0, 0.0]
    }

    fn check(&self, v: &Values) -> Result<(), String> {
        let (omega_min, omega_max) = (v.p[4], v.p[5]);
        if omega_min >= omega_max {
            return Err(format!("omega_min = {omega_min} must lie below omega_max = {omega_max}"));
        }
        Ok(())
    }

    fn generic_points(&self) -> Vec<(Values, CState)> {
        let point = |setpoint: f64, speed: f64, omega0: f64, z: f64| {
            let mut v = super::start_values(self);
            v.u[0] = setpoint;
            v.u[1] = speed;
            let mut y = CState::zeros();
            y[0] = omega0;
            y[1] = z;
            (v, y)
        };
        vec![
            // Command 250 + 2*10 + 10*0.5 = 275 within the range, rate (275 - 270)/0.02 = 250
            // below the ramp.
            point(250.0, 240.0, 270.0, 0.5),
            // Command 350 + 2*50 + 10*0.5 = 455 above omega_max = 360, rate (360 - 359)/0.02 = 50.
            point(350.0, 300.0, 359.0, 0.5),
            // Command 12 - 2*8 + 10*0.1 = -3 below omega_min = 10, rate (10 - 10.5)/0.02 = -25.
            point(12.0, 20.0, 10.5, 0.1),
            // Within the range, ramp-limited: rate (275 - 100)/0.02 = 8750 > 300.
            point(250.0, 240.0, 100.0, 0.5),
            // Inside the anti-windup bands: command 350 + 100 - 89.5 = 360.5, half a band past
            // omega_max; rate (275 - 268.85)/0.02 = 307.5, half the ramp's band past 300.
            point(350.0, 300.0, 359.0, -8.95),
            point(250.0, 240.0, 268.85, 0.5),
        ]
    }

    /// z' switches between e and 0 on conditions that involve the states and most parameters.
    fn switching_dependencies(&self) -> &'static [(&'static str, &'static [&'static str])] {
        &[(
            "der_z",
            &["omega0", "z", "speed_setpoint", "speed", "kp", "ki", "T_f", "ramp_rate", "omega_min", "omega_max"],
        )]
    }

    fn default_experiment(&self) -> (f64, f64) {
        (4.0, 1e-3)
    }
}
