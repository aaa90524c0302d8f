//! Unit tests of the model: the mass matrix, the exact Jacobian against finite differences, and
//! the power balance that the Lagrangian structure implies.

// Test problems and references with the platform's own functions (an independent
// implementation); the FMU's code uses crate::math.
#![allow(clippy::disallowed_methods)]

use super::*;

/// A state in steady operation (amplitudes as in model-notes section 5), away from any symmetry.
fn running_state() -> State {
    State::from_column_slice(&[0.9e-4, -2.7e-4, 1.6e-4, 123.4, 0.012, 0.028, 0.081, 0.061, 300.2, -0.017, 0.62, -0.41])
}

fn parameter_sets() -> Vec<Params> {
    let printed = Params { gravity_as_printed: true, ..Params::default() };
    let loaded = Params { m_load: 150.0, k_load: 0.6, eps: 0.002, Hi3: 0.4, ..Params::default() };
    let external = Params { external_torque: true, ..Params::default() };
    let exact = Params { exact_kinematics: true, ..Params::default() };
    let exact_printed = Params { exact_kinematics: true, gravity_as_printed: true, m_load: 80.0, ..Params::default() };
    vec![Params::default(), printed, loaded, external, exact, exact_printed]
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for p in parameter_sets() {
        for k in 0..64 {
            let phi2 = -50.0 + 1.7 * k as f64;
            // Angles well beyond the small ones of operation, for the exact kinematics.
            let q = mechanics::Vec5::new(1e-4, -2e-4, 0.3 * (k as f64).sin(), phi2, 0.5 * (k as f64).cos());
            let m = mechanics::mass_matrix(&p, &q);
            assert_eq!(m, m.transpose(), "mass matrix symmetric at phi2 = {phi2}");
            let eig = m.symmetric_eigenvalues();
            let min = eig.min();
            assert!(min > 0.0, "smallest eigenvalue {min} at phi2 = {phi2}");
        }
    }
}

#[test]
fn mass_matrix_derivatives_match_finite_differences() {
    for p in [Params::default(), Params { exact_kinematics: true, ..Params::default() }] {
        let q = mechanics::Vec5::new(1e-4, -2e-4, 0.21, 0.77, -0.33);
        let terms = mechanics::mass_terms(&p, &q);
        let hessian = mechanics::mass_hessian_with(&p, &q, &mechanics::trig_of(&q));
        let h = 1e-6;
        for (k, &a) in mechanics::ANGLES.iter().enumerate() {
            let (mut qp, mut qm) = (q, q);
            qp[a] += h;
            qm[a] -= h;
            let (tp, tm) = (mechanics::mass_terms(&p, &qp), mechanics::mass_terms(&p, &qm));
            // Central differences: truncation ~h^2 * 0.15 kg m, round-off ~1e-16 * 470 / h.
            let fd = (tp.m - tm.m) / (2.0 * h);
            assert!((fd - terms.d[k]).amax() < 1e-8, "dM/d angle {k}: {}", (fd - terms.d[k]).amax());
            for (l, row) in hessian.iter().enumerate() {
                let fd2 = (tp.d[l] - tm.d[l]) / (2.0 * h);
                assert!((fd2 - row[k]).amax() < 1e-8, "d2M/d {l} d {k}");
            }
        }
    }
}

#[test]
fn exact_kinematics_reduces_to_the_small_angle_model_at_zero_angles() {
    let y = {
        let mut y = running_state();
        y[idx::PHI1] = 0.0;
        y[idx::PHI3] = 0.0;
        y[idx::PHI1_DOT] = 0.0;
        y[idx::PHI3_DOT] = 0.0;
        y
    };
    let inputs = Inputs::default();
    let small = VibrationTable::default().derivatives(&y, &inputs);
    let exact = VibrationTable::new(Params { exact_kinematics: true, ..Params::default() }).derivatives(&y, &inputs);
    assert!((small - exact).amax() < 1e-9 * small.amax(), "{}", (small - exact).amax());
}

/// Central finite-difference Jacobian with steps scaled to each state's size.
fn fd_jacobian(model: &VibrationTable, y: &State, inputs: &Inputs) -> Jacobian {
    let mut jac = Jacobian::zeros();
    for j in 0..N_STATES {
        let h = 1e-6 * y[j].abs().max(1e-3);
        let (mut yp, mut ym) = (*y, *y);
        yp[j] += h;
        ym[j] -= h;
        let col = (model.derivatives(&yp, inputs) - model.derivatives(&ym, inputs)) / (2.0 * h);
        jac.set_column(j, &col);
    }
    jac
}

#[test]
fn exact_jacobian_matches_finite_differences() {
    let inputs = Inputs { m_ext: 3.1, ..Inputs::default() };
    for p in parameter_sets() {
        let model = VibrationTable::new(p);
        for y in [running_state(), State::zeros()] {
            let exact = model.jacobian(&y, &inputs);
            let fd = fd_jacobian(&model, &y, &inputs);
            for i in 0..N_STATES {
                let row_scale = exact.row(i).amax().max(1e-12);
                for j in 0..N_STATES {
                    // Relative to the row's largest entry: central differences with relative step
                    // 1e-6 are accurate to ~1e-9 of it; 1e-6 leaves room for round-off.
                    let err = (exact[(i, j)] - fd[(i, j)]).abs();
                    assert!(
                        err <= 1e-6 * row_scale,
                        "d f[{}] / d {}: exact {} vs fd {} (gravity printed: {}, external: {})",
                        STATE_NAMES[i],
                        STATE_NAMES[j],
                        exact[(i, j)],
                        fd[(i, j)],
                        p.gravity_as_printed,
                        p.external_torque
                    );
                }
            }
        }
    }
}

#[test]
fn input_sensitivity_matches_finite_differences() {
    let y = running_state();
    for p in parameter_sets() {
        let model = VibrationTable::new(p);
        let base = moving_inputs();
        let exact = model.input_sensitivity(&y, &base);
        for (k, name) in INPUT_NAMES.iter().enumerate() {
            let h = 1e-6 * (base.get(k).abs() + 1e-3);
            let (mut up, mut down) = (base, base);
            up.set(k, base.get(k) + h);
            down.set(k, base.get(k) - h);
            let fd = (model.derivatives(&y, &up) - model.derivatives(&y, &down)) / (2.0 * h);
            let scale = fd.amax().max(exact.column(k).amax()).max(1e-12);
            assert!((fd - exact.column(k)).amax() <= 1e-6 * scale, "input {name}");
        }
    }
}

/// Inputs with the supply off its rated point, a torque, and a moving foundation.
fn moving_inputs() -> Inputs {
    Inputs {
        supply: Supply { omega0: 290.0, u_supply: 0.8 },
        m_ext: 2.0,
        base: Base { q: [3.1e-5, -4.2e-5, 1.7e-5], qd: [2.3e-3, -1.9e-3, 6.1e-4] },
    }
}

/// The rate of change of the mechanical energy along the flow, by Richardson-extrapolated
/// central differences along the tangent y + s f(y).
fn energy_rate(model: &VibrationTable, y: &State, inputs: &Inputs) -> f64 {
    let f = model.derivatives(y, inputs);
    // The foundation moves on with its rates (held: over 1e-5 s they change by nothing that
    // matters to a first derivative).
    let energy = |s: f64| {
        let mut moved = *inputs;
        for k in 0..3 {
            moved.base.q[k] += inputs.base.qd[k] * s;
        }
        model.outputs(&(y + f * s), &moved).energy
    };
    let central = |s: f64| (energy(s) - energy(-s)) / (2.0 * s);
    let s = 1e-5;
    (4.0 * central(s / 2.0) - central(s)) / 3.0
}

#[test]
fn power_balance_closes() {
    // The drive's power equals the dissipation plus the rate of change of the mechanical energy
    // (model-notes section 5). It holds for the consistent gravity, which has a potential.
    let fixed = Inputs { m_ext: 3.7, ..Inputs::default() };
    let states = [running_state(), {
        let mut y = running_state();
        y[idx::PHI2] = 2.1;
        y[idx::PHI2_DOT] = 150.0;
        y[idx::FLUX_Y] = -0.9;
        y
    }];
    let exact = Params { exact_kinematics: true, ..Params::default() };
    for p in [Params::default(), Params { external_torque: true, ..Params::default() }, exact] {
        let model = VibrationTable::new(p);
        for (y, inputs) in states.iter().flat_map(|y| [(y, fixed), (y, moving_inputs())]) {
            let out = model.outputs(y, &inputs);
            let losses: f64 = out.dissipation.iter().sum();
            let rate = energy_rate(&model, y, &inputs);
            // On a moving foundation the isolators also pass power to it: the force on it times
            // its velocity (model-notes 3b: F_found = 2c stretch + 2mu stretch rate).
            let to_foundation: f64 = (0..3).map(|k| out.foundation[k] * inputs.base.qd[k]).sum();
            let scale = out.drive_power.abs() + losses + to_foundation.abs();
            let residual = (out.drive_power - losses - to_foundation - rate).abs() / scale;
            // 1e-6 relative as model-notes section 5 asks; the differences are good to ~1e-10.
            assert!(residual < 1e-6, "power balance residual {residual:e} (P = {}, D = {losses})", out.drive_power);
        }
    }
}

#[test]
fn printed_gravity_differs_only_in_gravity_terms() {
    let y = running_state();
    let inputs = Inputs::default();
    let consistent = VibrationTable::new(Params::default()).derivatives(&y, &inputs);
    let printed =
        VibrationTable::new(Params { gravity_as_printed: true, ..Params::default() }).derivatives(&y, &inputs);
    // Positions, velocities and flux do not depend on gravity at all.
    for i in (0..5).chain(10..12) {
        assert_eq!(consistent[i], printed[i]);
    }
    assert_ne!(consistent[idx::PHI1_DOT], printed[idx::PHI1_DOT]);
}

#[test]
fn at_rest_only_the_motor_flux_moves() {
    let model = VibrationTable::default();
    let dy = model.derivatives(&State::zeros(), &Inputs::default());
    assert!((dy[idx::FLUX_X] - 1.0 / model.params().T_D).abs() < 1e-9);
    // phi2 = 0 puts the eccentric's weight on the lever arm eps: the shaft starts to turn.
    assert!(dy[idx::PHI2_DOT] != 0.0);
    assert_eq!(dy[idx::X1], 0.0);
}

#[test]
fn non_finite_state_gives_nan_not_a_panic() {
    let model = VibrationTable::default();
    let mut y = running_state();
    y[idx::PHI2] = f64::NAN;
    let dy = model.derivatives(&y, &Inputs::default());
    assert!(dy.iter().any(|v| v.is_nan()));
    let _ = model.jacobian(&y, &Inputs::default());
}

#[test]
fn output_rates_follow_the_chain_rule() {
    let model = VibrationTable::default();
    let y = running_state();
    let inputs = Inputs::default();
    let rates = model.output_rates(&y, &inputs);
    let out = model.outputs(&y, &inputs);
    let p = model.params();
    // Foundation force 2 (cy y1 + muy y1'): its rate is 2 (cy y1' + muy y1'').
    let exact = 2.0 * (p.cy * y[idx::Y1_DOT] + p.muy * out.accel[1]);
    assert!((rates.foundation[1] - exact).abs() < 1e-7 * exact.abs(), "{} vs {exact}", rates.foundation[1]);
    // Power balance again, now through the rate of the energy.
    let losses: f64 = out.dissipation.iter().sum();
    assert!((rates.energy - (out.drive_power - losses)).abs() < 1e-6 * out.drive_power.abs());
}

/// Every field of the outputs as one list (for comparisons).
fn flat(o: &Outputs) -> Vec<f64> {
    let mut v = vec![o.torque, o.drive_power, o.energy];
    v.extend(o.accel);
    v.extend(o.foundation);
    v.extend(o.dissipation);
    v.extend(o.flux_rate);
    v
}

/// Issue 10, item 8: the exact directional derivative of every output along every known (each
/// state and each input) against central differences, Richardson-extrapolated over three step
/// sizes h, h/2, h/4 (error O(h^6)); the expected answers come from `outputs` alone. Steps are
/// relative to each component's nominal size, h = 1e-3 of it, so the truncation error is ~1e-15
/// and round-off ~1e-13 / 1e-3: agreement to 1e-8 of the output's scale is asked.
#[test]
fn output_directional_derivatives_match_extrapolated_differences() {
    let nominal_inputs = [314.0, 1.0, 4.0, 1e-4, 1e-4, 1e-4, 1e-2, 1e-2, 1e-2];
    for params in parameter_sets() {
        let model = VibrationTable::new(params);
        let y = running_state();
        let inputs = Inputs { m_ext: 3.7, ..moving_inputs() };
        let base = flat(&model.outputs(&y, &inputs));
        for known in 0..N_STATES + N_INPUTS {
            let mut dy = State::zeros();
            let mut du = [0.0; N_INPUTS];
            let size = if known < N_STATES {
                dy[known] = 1.0;
                crate::simulation::NOMINALS[known].max(y[known].abs() * 1e-2)
            } else {
                du[known - N_STATES] = 1.0;
                nominal_inputs[known - N_STATES]
            };
            let at = |h: f64| {
                let mut shifted = inputs;
                for (k, d) in du.iter().enumerate() {
                    shifted.set(k, inputs.get(k) + h * d);
                }
                flat(&model.outputs(&(y + dy * h), &shifted))
            };
            let central = |h: f64| -> Vec<f64> { at(h).iter().zip(at(-h)).map(|(p, m)| (p - m) / (2.0 * h)).collect() };
            let h = 1e-3 * size;
            let (d1, d2, d4) = (central(h), central(h / 2.0), central(h / 4.0));
            let exact = flat(&model.outputs_directional(&y, &inputs, &dy, &du));
            for (k, &e) in exact.iter().enumerate() {
                // Richardson table for a central difference (errors in h^2, h^4).
                let r1 = (4.0 * d2[k] - d1[k]) / 3.0;
                let r2 = (4.0 * d4[k] - d2[k]) / 3.0;
                let reference = (16.0 * r2 - r1) / 15.0;
                let scale = (base[k].abs() + reference.abs()) / size + 1e-12;
                assert!(
                    (e - reference).abs() <= 1e-8 * scale.max(reference.abs()),
                    "{params:?}\noutput {k}, known {known}: exact {e:e}, differences {reference:e}"
                );
            }
        }
    }
}

/// The small-angle model's block elimination against the general path (mass matrix and its
/// derivatives assembled, Cholesky solve, the inertial terms of Lagrange's equations from
/// `inertial_forces`): a different method for the same f and Jacobian, equal to round-off.
#[test]
fn block_elimination_matches_the_general_cholesky_path() {
    let inputs = Inputs { m_ext: 3.1, ..Inputs::default() };
    let small_angle_sets = parameter_sets().into_iter().filter(|p| !p.exact_kinematics);
    let mut count = 0;
    for p in small_angle_sets {
        let fast = VibrationTable::new(p);
        assert!(fast.small_angle.is_some());
        let general = VibrationTable { params: p, small_angle: None };
        for k in 0..40 {
            // phi2 over several turns, the other states scaled from the running state.
            let mut y = running_state() * (0.5 + 0.03 * k as f64);
            y[idx::PHI2] = -20.0 + 1.37 * k as f64;
            let (f_fast, f_general) = (fast.derivatives(&y, &inputs), general.derivatives(&y, &inputs));
            let (j_fast, j_general) = (fast.jacobian(&y, &inputs), general.jacobian(&y, &inputs));
            for i in 0..N_STATES {
                let scale = f_general.amax();
                assert!(
                    (f_fast[i] - f_general[i]).abs() <= 1e-13 * scale,
                    "f[{}]: {f_fast} vs {f_general}",
                    STATE_NAMES[i]
                );
                let row_scale = j_general.row(i).amax().max(1e-300);
                for j in 0..N_STATES {
                    assert!(
                        (j_fast[(i, j)] - j_general[(i, j)]).abs() <= 1e-13 * row_scale,
                        "J[{}, {}]: {} vs {}",
                        STATE_NAMES[i],
                        STATE_NAMES[j],
                        j_fast[(i, j)],
                        j_general[(i, j)]
                    );
                }
            }
            count += 1;
        }
    }
    assert_eq!(count, 4 * 40);
}

#[test]
fn a_refused_parameter_says_what_its_range_means() {
    // Issue 41: "m1 = -5 is outside its admissible range (0, 179769313486231570000...)" printed
    // f64::MAX as its 309 digits where "must be positive" is meant.
    let refusal = |p: Params| p.validate().unwrap_err();
    assert_eq!(
        refusal(Params { m1: -5.0, ..Params::default() }),
        "parameter m1 = -5 is outside its admissible range: it must be positive"
    );
    assert_eq!(
        refusal(Params { m_load: -1.0, ..Params::default() }),
        "parameter m_load = -1 is outside its admissible range: it must not be negative"
    );
    assert_eq!(
        refusal(Params { k_load: 2.0, ..Params::default() }),
        "parameter k_load = 2 is outside its admissible range [0, 1]"
    );
    assert_eq!(refusal(Params { m1: f64::NAN, ..Params::default() }), "parameter m1 = NaN is not a finite number");
}
