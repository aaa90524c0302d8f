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
    padded, quantity as q, state_info as s, At, CState, Dynamics, Equations, Interface, Quantity, StateInfo, Values,
    MAX_PARAMS,
};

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

    fn equations<const N: usize>(&self, p: &[f64; MAX_PARAMS], x: &At<N>) -> Equations<N> {
        let [kp, ki, t_f, ramp, omega_min, omega_max, omega_nom, ..] = *p;
        let (setpoint, speed, omega0, z) = (x.u[0], x.u[1], x.y[0], x.y[1]);
        let e = setpoint - speed;
        let c = setpoint + kp * e + ki * z;
        let r = c.clamp(omega_min, omega_max);
        let rate = (r - omega0) / t_f;
        // How far the command passes the range and the ramp in the direction e drives it.
        let range_excess = if e.value >= 0.0 { c - omega_max } else { omega_min - c };
        let ramp_excess = e.value.signum() * rate - ramp;
        let s_c = super::windup_share(range_excess, RANGE_BAND);
        let s_r = super::windup_share(ramp_excess, RAMP_BAND_SHARE * ramp);
        let d_z = e * (1.0 - s_c) * (1.0 - s_r);
        (padded([rate.clamp(-ramp, ramp), d_z]), padded([(omega0 / omega_nom).clamp(0.0, 1.0), r]))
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
