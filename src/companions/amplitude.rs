//! `AmplitudeController`: the outer loop of a vibration test, which sets the speed the
//! converter's PI holds so that the table's vertical acceleration amplitude reaches a target.
//!
//! ```text
//! mean_square' = (acceleration^2 - mean_square) / tau     first-order low-pass of a^2
//! amplitude    = sqrt(2 max(mean_square, 0))              of a sinusoid: its amplitude
//! e = target - amplitude
//! c = speed_nominal + kp e + ki z,   speed_setpoint = clamp(c, speed_min, speed_max)
//! z' = e (1 - s),  s from 0 to 1 as c passes the clamp (in e's direction) by 0 to 1 rad/s
//! ```
//! Above resonance the acceleration grows as the shaft speed squared, so raising the speed
//! raises the amplitude; a heavier load needs a faster shaft. During the run-up the estimate is
//! small, the command sits at speed_max and the integral holds (anti-windup), so the loop takes
//! over without a windup transient once the table vibrates.

use super::{
    padded, quantity as q, state_info as s, At, CState, Dynamics, Equations, Interface, Quantity, StateInfo, Values,
    MAX_PARAMS,
};

pub struct Amplitude;

pub static AMPLITUDE: Amplitude = Amplitude;

const PARAMETERS: [Quantity; 7] = [
    q("target", "m/s2", "Acceleration amplitude to reach", 24.5, Some(0.0)),
    q("kp", "rad.s/m", "Proportional gain: speed per unit of amplitude error", 1.0, Some(0.0)),
    q("ki", "rad/m", "Integral gain of the amplitude loop", 8.0, Some(0.0)),
    q("tau", "s", "Time constant of the mean-square estimate (a few shaft revolutions)", 0.1, Some(1e-6)),
    q("speed_nominal", "rad/s", "Speed setpoint without amplitude error and integral", 275.0, Some(0.0)),
    q("speed_min", "rad/s", "Lowest speed setpoint", 50.0, Some(0.0)),
    q("speed_max", "rad/s", "Highest speed setpoint", 340.0, Some(0.0)),
];

const INPUTS: [Quantity; 1] =
    [q("acceleration", "m/s2", "Measured vertical acceleration (the table's y1_ddot)", 0.0, None)];

const STATES: [StateInfo; 2] = [
    s(q("mean_square", "m2/s4", "Low-pass of the squared acceleration", 0.0, None), 300.0, false, "m2/s5"),
    s(q("z", "m/s", "Integral of the amplitude error (the PI controller's state)", 0.0, None), 1.0, false, "m/s2"),
];

const OUTPUTS: [Quantity; 2] = [
    q("speed_setpoint", "rad/s", "Speed the converter is to hold (to its speed_setpoint)", 0.0, None),
    q("amplitude", "m/s2", "Estimated acceleration amplitude", 0.0, None),
];

/// The anti-windup band: 1 rad/s past the setpoint's range.
pub const BAND: f64 = 1.0;

const INTERFACE: Interface = Interface {
    identifier: "AmplitudeController",
    description:
        "Outer loop of a vibration test: sets the speed the FrequencyConverter holds so that the table's vertical \
        acceleration amplitude reaches a target (mean-square estimate, PI with anti-windup)",
    states: &STATES,
    outputs: &OUTPUTS,
    inputs: &INPUTS,
    parameters: &PARAMETERS,
};

impl Dynamics for Amplitude {
    fn interface(&self) -> &'static Interface {
        &INTERFACE
    }

    fn equations<const N: usize>(&self, p: &[f64; MAX_PARAMS], x: &At<N>) -> Equations<N> {
        let (u, y) = (&x.u, &x.y);
        let [target, kp, ki, tau, nominal, lo, hi, ..] = *p;
        let amplitude = (2.0 * y[0].max(0.0)).sqrt();
        let e = target - amplitude;
        let c = nominal + kp * e + ki * y[1];
        let excess = if e.value >= 0.0 { c - hi } else { lo - c };
        let d_z = e * (1.0 - super::windup_share(excess, BAND));
        (padded([(u[0] * u[0] - y[0]) / tau, d_z]), padded([c.clamp(lo, hi), amplitude]))
    }

    fn check(&self, v: &Values) -> Result<(), String> {
        let (lo, hi) = (v.p[5], v.p[6]);
        if lo >= hi {
            return Err(format!("speed_min = {lo} must lie below speed_max = {hi}"));
        }
        Ok(())
    }

    fn generic_points(&self) -> Vec<(Values, CState)> {
        let point = |a: f64, ms: f64, z: f64| {
            let mut v = super::start_values(self);
            v.u[0] = a;
            let mut y = CState::zeros();
            y[0] = ms;
            y[1] = z;
            (v, y)
        };
        vec![
            // amplitude sqrt(2*250) = 22.4: e = 2.1, command 275 + 2.1 + 8*0.5 = 281 within range.
            point(20.0, 250.0, 0.5),
            // amplitude 0: command 275 + 24.5 + 8*20 = 459.5 above speed_max.
            point(5.0, 0.0, 20.0),
            // Inside the anti-windup band: amplitude 20, command 275 + 4.5 + 61 = 340.5.
            point(18.0, 200.0, 7.625),
        ]
    }

    /// z' switches between e and 0 on the clamp, which involves the states and parameters.
    fn switching_dependencies(&self) -> &'static [(&'static str, &'static [&'static str])] {
        &[("der_z", &["mean_square", "z", "target", "kp", "ki", "speed_nominal", "speed_min", "speed_max"])]
    }

    fn default_experiment(&self) -> (f64, f64) {
        (4.0, 1e-3)
    }
}
