//! `Foundation`: a rigid block on soil springs and dampers in x, y and rocking, the moving
//! foundation of model-notes 3b. The table's isolator forces (its outputs F_found_x, F_found_y,
//! M_found) drive it; its motion and rates are the table's base-motion inputs (x_found ...
//! phi_found_dot). Coordinates from static equilibrium, as the table's:
//!
//! ```text
//! M_f x''   = F_x - k x - c_x x',         c_x = 2 zeta sqrt(k M_f)
//! M_f y''   = F_y - k y - c_y y',         c_y = c_x
//! J_f phi'' = M - k_phi phi - c_phi phi', k_phi = k rocking_arm2, c_phi = 2 zeta sqrt(k_phi J_f)
//! ```
//! with k = k_soil, and rocking_arm2 = L^2/12 for springs spread evenly under a base of length L.

use super::{
    padded, quantity as q, At, CState, Dual, Dynamics, Equations, Interface, Quantity, StateInfo, Values,
    COMPANION_STATES, MAX_PARAMS,
};

pub struct Foundation;

pub static FOUNDATION: Foundation = Foundation;

/// A 2000 kg block, 1.5 m x 1.0 m in the rocking plane, on soil of 1e6 N/m per axis with 5 %
/// damping (the former Python foundation's values).
const PARAMETERS: [Quantity; 5] = [
    q("M_f", "kg", "Mass of the foundation block", 2000.0, Some(1e-9)),
    q(
        "J_f",
        "kg.m2",
        "Rocking moment of inertia of the block, M_f (a^2 + b^2)/12",
        2000.0 * (1.5 * 1.5 + 1.0) / 12.0,
        Some(1e-9),
    ),
    q("k_soil", "N/m", "Soil stiffness under the block, per axis", 1.0e6, Some(1e-9)),
    q("zeta", "1", "Damping ratio of the soil, per axis", 0.05, Some(0.0)),
    q(
        "rocking_arm2",
        "m2",
        "Squared rocking arm of the soil springs, L^2/12 for a base of length L",
        1.5 * 1.5 / 12.0,
        Some(1e-9),
    ),
];

const INPUTS: [Quantity; 3] = [
    q("F_x", "N", "Horizontal force of the table's isolators on the block (the table's F_found_x)", 0.0, None),
    q("F_y", "N", "Vertical force of the table's isolators on the block (the table's F_found_y)", 0.0, None),
    q("M", "N.m", "Rocking moment of the table's isolators on the block (the table's M_found)", 0.0, None),
];

const fn state(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    nominal: f64,
    rate_unit: &'static str,
) -> StateInfo {
    StateInfo { quantity: q(name, unit, description, 0.0, None), nominal, output: true, rate_unit }
}

const STATES: [StateInfo; 6] = [
    state("x", "m", "Horizontal displacement of the block (to the table's x_found)", 1e-5, "m/s"),
    state("y", "m", "Vertical displacement of the block (to the table's y_found)", 1e-5, "m/s"),
    state("phi", "rad", "Rocking angle of the block (to the table's phi_found)", 1e-5, "rad/s"),
    state("x_dot", "m/s", "Horizontal velocity of the block (to the table's x_found_dot)", 1e-3, "m/s2"),
    state("y_dot", "m/s", "Vertical velocity of the block (to the table's y_found_dot)", 1e-3, "m/s2"),
    state("phi_dot", "rad/s", "Rocking rate of the block (to the table's phi_found_dot)", 1e-3, "rad/s2"),
];

const OUTPUTS: [Quantity; 2] = [
    q("E", "J", "Energy of the block: kinetic plus the soil springs'", 0.0, None),
    q("P_soil", "W", "Power the soil dampers dissipate", 0.0, None),
];

/// (inertia, stiffness, damping) of the three axes.
fn axes(p: &[f64; MAX_PARAMS]) -> [(f64, f64, f64); 3] {
    let [m_f, j_f, k, zeta, arm2, ..] = *p;
    let k_phi = k * arm2;
    let damping = |inertia: f64, stiffness: f64| 2.0 * zeta * (stiffness * inertia).sqrt();
    [(m_f, k, damping(m_f, k)), (m_f, k, damping(m_f, k)), (j_f, k_phi, damping(j_f, k_phi))]
}

const INTERFACE: Interface = Interface {
    identifier: "Foundation",
    description:
        "Rigid foundation block on soil springs and dampers (x, y, rocking), the moving base of the vibration \
        table (model-notes 3b): isolator forces in, motion out",
    states: &STATES,
    outputs: &OUTPUTS,
    inputs: &INPUTS,
    parameters: &PARAMETERS,
};

impl Dynamics for Foundation {
    fn interface(&self) -> &'static Interface {
        &INTERFACE
    }

    fn equations<const N: usize>(&self, p: &[f64; MAX_PARAMS], x: &At<N>) -> Equations<N> {
        let zero = Dual::constant(0.0);
        let (mut f, mut energy, mut power) = ([zero; COMPANION_STATES], zero, zero);
        for (i, (inertia, stiffness, damping)) in axes(p).into_iter().enumerate() {
            let (q, rate) = (x.y[i], x.y[3 + i]);
            f[i] = rate;
            f[3 + i] = (x.u[i] - stiffness * q - damping * rate) / inertia;
            energy = energy + (0.5 * inertia * rate * rate + 0.5 * stiffness * q * q);
            power = power + damping * rate * rate;
        }
        (f, padded([energy, power]))
    }

    fn check(&self, _v: &Values) -> Result<(), String> {
        // Every parameter is positive by its range; any finite force is an operating point.
        Ok(())
    }

    fn generic_points(&self) -> Vec<(Values, CState)> {
        let mut v = super::start_values(self);
        v.u[..3].copy_from_slice(&[120.0, -340.0, 25.0]);
        let y = CState::from_column_slice(&[2e-5, -3e-5, 1e-5, 4e-3, -2e-3, 3e-3]);
        vec![(v, y)]
    }
}
