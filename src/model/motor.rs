//! Induction motor: Kloss dynamic characteristic in its singularity-free rotor-flux form, fed by
//! a supply of variable voltage and frequency (model-notes sections 4 and 4b).
//!
//! Two real states (X, Y), a normalised complex rotor flux:
//! ```text
//! psi    = u omega_nom / omega0                 stator flux ratio (voltage over frequency)
//! a      = (omega0 - phi2') / (s_k omega_nom)   slip frequency over critical slip frequency
//! T_D X' = psi - X + a Y
//! T_D Y' =     - Y - a X
//! M      = -2 Mmax psi Y
//! ```
//! The motor's constants (T_D, Mmax at rated flux, the critical slip frequency s_k omega_nom)
//! belong to the motor, not to the supply; a converter sets the synchronous speed omega0 and the
//! voltage ratio u (1 = rated). The steady torque is `M = 2 Mmax psi^2 a / (1 + a^2)`: V/f
//! operation (u = omega0/omega_nom) keeps psi = 1 and so the breakdown torque Mmax at the same
//! slip speed s_k omega_nom at every frequency; full voltage above rated frequency weakens the
//! field (breakdown torque falling as (omega_nom/omega0)^2). With u = 0 (supply cut) the torque
//! vanishes at once and the flux decays with T_D. At omega0 = omega_nom and u = 1 this is exactly
//! the notes' section 4 (psi = 1), and a zero initial state means M(0) = M'(0) = 0.

use super::params::Params;
use crate::math::Scalar;

/// The largest stator flux ratio psi the model accepts. The model has no magnetic saturation:
/// it is linear in the flux, which a real motor is only up to about rated flux (its magnetising
/// current grows steeply beyond). Full voltage at 80 % of rated frequency (psi = 1.25) is a
/// common, still meaningful over-fluxing; at twice rated flux the iron is deep in saturation and
/// the linear model's torque, growing as psi^2, describes no motor.
pub const MAX_FLUX_RATIO: f64 = 2.0;

/// Supply inputs of the built-in motor: plain numbers, or dual numbers where the drive
/// differentiates by them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supply<T = f64> {
    /// Synchronous speed, rad/s (2 pi f for the 2-pole motor).
    pub omega0: T,
    /// Supply voltage ratio, 1 = rated, 0 = switched off.
    pub u_supply: T,
}

impl Default for Supply {
    fn default() -> Self {
        Supply { omega0: 314.0, u_supply: 1.0 }
    }
}

/// Stator flux ratio psi = u omega_nom / omega0 and its derivatives by omega0 and by u.
fn flux_ratio<T: Scalar>(p: &Params, supply: &Supply<T>) -> (T, T, T) {
    let per_omega0 = T::from(p.omega_nom) / supply.omega0;
    let psi = supply.u_supply * per_omega0;
    (psi, -psi / supply.omega0, per_omega0)
}

/// The stator flux ratio psi = u omega_nom / omega0 of a supply.
pub fn stator_flux_ratio(p: &Params, supply: &Supply) -> f64 {
    flux_ratio(p, supply).0
}

/// Ok when the supply is an operating point the motor model means: omega0 > 0 (checked with the
/// inputs themselves) and psi <= [`MAX_FLUX_RATIO`]; else the reason, with the numbers.
pub fn check_supply(p: &Params, supply: &Supply) -> Result<(), String> {
    let psi = stator_flux_ratio(p, supply);
    if psi.is_finite() && psi <= MAX_FLUX_RATIO {
        return Ok(());
    }
    Err(format!(
        "the supply u_supply = {} at omega0 = {} rad/s gives the stator flux ratio psi = {psi:.3} \
         (psi = u_supply*omega_nom/omega0, omega_nom = {}), beyond {MAX_FLUX_RATIO} times rated flux, where this unsaturated motor model has no meaning; \
         lower u_supply with omega0 (V/f: u_supply = omega0/omega_nom), setting both in one call",
        supply.u_supply, supply.omega0, p.omega_nom
    ))
}

/// Relative slip a = (omega0 - w) / (s_k omega_nom) and its derivatives by w and by omega0.
fn slip<T: Scalar>(p: &Params, supply: &Supply<T>, shaft_speed: T) -> (T, f64, f64) {
    let scale = 1.0 / (p.s_k * p.omega_nom);
    ((supply.omega0 - shaft_speed) * scale, -scale, scale)
}

/// Time derivatives of the flux states (X', Y').
pub fn flux_derivative<T: Scalar>(p: &Params, supply: &Supply<T>, shaft_speed: T, x: T, y: T) -> [T; 2] {
    let (a, _, _) = slip(p, supply, shaft_speed);
    let (psi, _, _) = flux_ratio(p, supply);
    [(psi - x + a * y) / p.T_D, (-y - a * x) / p.T_D]
}

/// Electromagnetic torque on the shaft, N m.
pub fn torque<T: Scalar>(p: &Params, supply: &Supply<T>, y: T) -> T {
    torque_dy(p, supply) * y
}

/// d torque / d Y (the torque depends on no other state).
pub fn torque_dy<T: Scalar>(p: &Params, supply: &Supply<T>) -> T {
    T::from(-2.0 * p.Mmax) * flux_ratio(p, supply).0
}

/// Partial derivatives of the torque by the inputs (omega0, u_supply) at flux state Y.
pub fn torque_input_derivative(p: &Params, supply: &Supply, y: f64) -> [f64; 2] {
    let (_, dpsi_domega0, dpsi_du) = flux_ratio(p, supply);
    [-2.0 * p.Mmax * dpsi_domega0 * y, -2.0 * p.Mmax * dpsi_du * y]
}

/// Partial derivatives of (X', Y') by (w, X, Y), as rows [d/dw, d/dX, d/dY].
pub fn flux_jacobian(p: &Params, supply: &Supply, shaft_speed: f64, x: f64, y: f64) -> [[f64; 3]; 2] {
    let (a, da_dw, _) = slip(p, supply, shaft_speed);
    let inv_t = 1.0 / p.T_D;
    [[da_dw * y * inv_t, -inv_t, a * inv_t], [-da_dw * x * inv_t, -a * inv_t, -inv_t]]
}

/// Partial derivatives of (X', Y') by the inputs (omega0, u_supply), as rows.
pub fn flux_input_jacobian(p: &Params, supply: &Supply, shaft_speed: f64, x: f64, y: f64) -> [[f64; 2]; 2] {
    let (_, _, da_domega0) = slip(p, supply, shaft_speed);
    let (_, dpsi_domega0, dpsi_du) = flux_ratio(p, supply);
    let inv_t = 1.0 / p.T_D;
    [[(dpsi_domega0 + da_domega0 * y) * inv_t, dpsi_du * inv_t], [-da_domega0 * x * inv_t, 0.0]]
}

#[cfg(test)]
mod tests {
    // Test problems and references with the platform's own functions (an independent
    // implementation); the FMU's code uses crate::math.
    #![allow(clippy::disallowed_methods)]
    use super::*;

    /// Static torque at shaft speed `w` (the flux in its steady state): 2 Mmax psi^2 a / (1 + a^2).
    fn static_torque(p: &Params, supply: &Supply, shaft_speed: f64) -> f64 {
        let (a, _, _) = slip(p, supply, shaft_speed);
        let (psi, _, _) = flux_ratio(p, supply);
        2.0 * p.Mmax * psi * psi * a / (1.0 + a * a)
    }

    /// The flux after `duration` with the shaft speed held, by classical RK4 with steps of
    /// T_D/400 (a different method from the stepper; its error here is ~1e-12).
    fn held_speed_flux(p: &Params, s: &Supply, w: f64, start: [f64; 2], duration: f64) -> [f64; 2] {
        let h = p.T_D / 400.0;
        let n = (duration / h).round() as usize;
        let f = |z: [f64; 2]| flux_derivative(p, s, w, z[0], z[1]);
        let add = |z: [f64; 2], k: [f64; 2], c: f64| [z[0] + c * k[0], z[1] + c * k[1]];
        let mut z = start;
        for _ in 0..n {
            let k1 = f(z);
            let k2 = f(add(z, k1, h / 2.0));
            let k3 = f(add(z, k2, h / 2.0));
            let k4 = f(add(z, k3, h));
            z = [
                z[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
                z[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
            ];
        }
        z
    }

    /// Torque once the flux has settled (40 T_D: the transient is down to e^-40) at held speed.
    fn settled_torque(p: &Params, s: &Supply, w: f64) -> f64 {
        torque(p, s, held_speed_flux(p, s, w, [0.0, 0.0], 40.0 * p.T_D)[1])
    }

    /// Model-notes 4b, written out here: psi = u omega_nom/omega0, a = slip speed/(s_k omega_nom),
    /// M = 2 Mmax psi^2 a/(1 + a^2).
    fn closed_form(p: &Params, omega0: f64, u: f64, w: f64) -> f64 {
        let psi = u * p.omega_nom / omega0;
        let a = (omega0 - w) / (p.s_k * p.omega_nom);
        2.0 * p.Mmax * psi * psi * a / (1.0 + a * a)
    }

    #[test]
    fn settled_torque_is_the_closed_form_at_any_supply() {
        let p = Params::default();
        // (omega0, u, shaft speed): rated, V/f at 30 Hz, full voltage at 40 Hz (over-fluxed),
        // field weakening at 60 Hz, reduced voltage, generating (shaft above synchronous speed).
        let points = [
            (314.0, 1.0, 300.0),
            (188.4, 0.6, 150.0),
            (251.2, 1.0, 240.0),
            (376.8, 1.0, 200.0),
            (314.0, 0.7, 250.0),
            (314.0, 1.0, 330.0),
        ];
        for (omega0, u, w) in points {
            let s = Supply { omega0, u_supply: u };
            let want = closed_form(&p, omega0, u, w);
            let got = settled_torque(&p, &s, w);
            assert!((got - want).abs() < 1e-9 * p.Mmax, "({omega0}, {u}, {w}): {got} vs {want}");
            assert!((static_torque(&p, &s, w) - want).abs() < 1e-12 * p.Mmax);
        }
    }

    /// Golden-section search of the maximum of `f` on [lo, hi] (f unimodal there).
    fn maximise(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> (f64, f64) {
        let r = (5f64.sqrt() - 1.0) / 2.0;
        while hi - lo > 1e-7 {
            let (a, b) = (hi - r * (hi - lo), lo + r * (hi - lo));
            if f(a) > f(b) {
                hi = b
            } else {
                lo = a
            }
        }
        let w = 0.5 * (lo + hi);
        (w, f(w))
    }

    #[test]
    fn v_over_f_keeps_the_breakdown_torque_at_the_same_slip_speed() {
        let p = Params::default();
        // Notes 4b: breakdown torque Mmax at slip speed s_k omega_nom = 138.9 rad/s by default.
        let slip_speed = p.s_k * p.omega_nom;
        assert!((slip_speed - 1.0 / p.T_D).abs() < 1e-9);
        for hz in [20.0, 35.0, 50.0] {
            let omega0 = 2.0 * std::f64::consts::PI * hz;
            let s = Supply { omega0, u_supply: omega0 / p.omega_nom };
            let (w, m) = maximise(|w| settled_torque(&p, &s, w), omega0 - 400.0, omega0);
            assert!((m - p.Mmax).abs() < 1e-9 * p.Mmax, "{hz} Hz: breakdown torque {m}");
            assert!(((omega0 - w) - slip_speed).abs() < 1e-3, "{hz} Hz: breakdown at slip speed {}", omega0 - w);
        }
        // The old law (critical slip a fixed fraction of omega0, torque ~ u^2) would give
        // Mmax (f/50)^2 at 20 Hz; full voltage at 60 Hz weakens the field as (omega_nom/omega0)^2.
        let omega0 = 2.0 * std::f64::consts::PI * 60.0;
        let s = Supply { omega0, u_supply: 1.0 };
        let (_, m) = maximise(|w| settled_torque(&p, &s, w), omega0 - 400.0, omega0);
        assert!((m - p.Mmax * (p.omega_nom / omega0).powi(2)).abs() < 1e-9 * p.Mmax);
    }

    #[test]
    fn supply_cut_gives_zero_torque_at_once_and_the_flux_decays_with_t_d() {
        let p = Params::default();
        let on = Supply::default();
        let w = 200.0;
        let running = held_speed_flux(&p, &on, w, [0.0, 0.0], 40.0 * p.T_D);
        assert!(torque(&p, &on, running[1]) > 1.0);
        let off = Supply { u_supply: 0.0, ..on };
        assert_eq!(torque(&p, &off, running[1]), 0.0);
        // With psi = 0 the flux magnitude obeys d|z|^2/dt = -2|z|^2/T_D at any slip: exp(-t/T_D).
        let norm = |z: [f64; 2]| z[0].hypot(z[1]);
        for k in [1.0, 2.0, 5.0] {
            let z = held_speed_flux(&p, &off, w, running, k * p.T_D);
            let want = norm(running) * (-k).exp();
            assert!((norm(z) - want).abs() < 1e-10 * norm(running), "after {k} T_D: {} vs {want}", norm(z));
        }
    }

    #[test]
    fn at_rated_supply_the_flux_ratio_is_one_and_the_slip_that_of_section_4() {
        let p = Params::default();
        let s = Supply::default();
        assert_eq!(stator_flux_ratio(&p, &s), 1.0);
        // Section 4: a = (omega0 - w)/(s_k omega0) with omega0 = 314.
        let (a, _, _) = slip(&p, &s, 300.0);
        assert!((a - 14.0 / (p.s_k * 314.0)).abs() < 1e-15);
        let w_crit = s.omega0 * (1.0 - p.s_k);
        assert!((static_torque(&p, &s, w_crit) - p.Mmax).abs() < 1e-12);
    }

    #[test]
    fn supplies_beyond_twice_rated_flux_are_refused_with_the_reason() {
        let p = Params::default();
        assert!(check_supply(&p, &Supply { omega0: 157.0, u_supply: 1.0 }).is_ok());
        assert!(check_supply(&p, &Supply { omega0: 157.0, u_supply: 0.5 }).is_ok());
        let err = check_supply(&p, &Supply { omega0: 150.0, u_supply: 1.0 }).unwrap_err();
        assert!(err.contains("psi") && err.contains("omega_nom"), "{err}");
        assert!(check_supply(&p, &Supply { omega0: 1.0, u_supply: 0.0 }).is_ok());
    }
}
