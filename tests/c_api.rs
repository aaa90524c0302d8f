//! The FMU driven through its C ABI, as an importer drives it: life cycle, call sequence,
//! logging, start-up figures and accuracy against an independent integrator.
#![allow(clippy::disallowed_methods)] // host side: references and figures with the platform's functions; the FMU uses vibtable::math

mod common;

use common::analysis::Figures;
use common::importer::{Slave, EXPORTED};
use common::*;
use std::ffi::CStr;
use vibtable::fmi2::types::{Fmi2Status, FMI2_COSIMULATION, FMI2_MODEL_EXCHANGE};
use vibtable::model::{Inputs, Params, State, VibrationTable};
use vibtable::table::variables::guid;

/// Under valgrind (scripts/valgrind_c_abi.sh) the long numerical runs are left out: they go
/// through the same few C calls as the short tests thousands of times, which memcheck makes
/// 50 x slower without checking anything new at the boundary. They run in the normal test run.
/// True when `test` is to be skipped; the skip is recorded with its reason (`common::skipped`).
fn skipped_under_valgrind(test: &str) -> bool {
    let under = std::env::var_os("UNDER_VALGRIND").is_some();
    if under {
        common::skipped(test, "a long numerical run, left out under valgrind (it runs in the Rust tests)");
    }
    under
}

#[test]
fn exports_every_fmi2_function() {
    // Library::load resolves each of them and fails on the first missing one.
    let lib = library();
    assert_eq!(EXPORTED.len(), 44);
    // SAFETY: both return static C strings.
    unsafe {
        assert_eq!(CStr::from_ptr((lib.fns.get_version)()).to_str().unwrap(), "2.0");
        assert_eq!(CStr::from_ptr((lib.fns.get_types_platform)()).to_str().unwrap(), "default");
    }
}

#[test]
fn wrong_guid_and_model_exchange_are_refused_with_a_message() {
    let err = Slave::instantiate(library(), "x", "{not-the-guid}", false).err().expect("refused");
    assert!(err.iter().any(|m| m.text.contains("does not match")), "{err:?}");
    let _ = (FMI2_COSIMULATION, FMI2_MODEL_EXCHANGE);
}

#[test]
fn calls_out_of_sequence_are_refused_and_logged() {
    let s = slave();
    assert_eq!(s.do_step(0.0, 1e-3), Fmi2Status::Error);
    assert!(s.last_message().contains("Illegal call sequence"), "{}", s.last_message());
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Error);
    // The instance is still usable.
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.do_step(0.0, 1e-3), Fmi2Status::Ok);
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Error);
}

#[test]
fn fixed_parameters_cannot_change_after_initialization() {
    let s = initialized(&[], None);
    assert_eq!(s.set_real(&[vr("m1")], &[300.0]), Fmi2Status::Error);
    assert!(s.last_message().contains("fixed parameter"), "{}", s.last_message());
    assert_eq!(get(&s, &["m1"])[0], 293.0);
    // Inputs can.
    assert_eq!(s.set_real(&[vr("omega0")], &[300.0]), Fmi2Status::Ok);
    assert_eq!(get(&s, &["omega0"])[0], 300.0);
}

#[test]
fn bad_values_are_refused_all_or_nothing() {
    let s = slave();
    let status = s.set_real(&[vr("m2"), vr("m3")], &[25.0, -1.0]);
    assert_eq!(status, Fmi2Status::Error);
    assert!(s.last_message().contains("m3"), "{}", s.last_message());
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    // m2 was not changed either: the call stored nothing.
    assert_eq!(get(&s, &["m2"])[0], 20.0);
    assert_eq!(s.set_real(&[vr("omega0")], &[f64::NAN]), Fmi2Status::Error);
    assert_eq!(s.set_real(&[9999], &[1.0]), Fmi2Status::Error);
    assert!(s.last_message().contains("unknown"), "{}", s.last_message());
}

#[test]
fn debug_logging_reports_solver_work_and_refuses_unknown_categories() {
    let s = Slave::instantiate(library(), "log", guid(), true).unwrap();
    assert_eq!(s.setup_experiment(Some(1e-5), 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    assert!(
        s.messages()
            .iter()
            .any(|m| m.category == "logSolver" && m.text.contains("1e-5") && m.text.contains("fmi2SetupExperiment")),
        "{:?}",
        s.messages()
    );
    assert_eq!(s.do_step(0.0, 0.01), Fmi2Status::Ok);
    assert!(s.messages().iter().any(|m| m.text.contains("steps")));
    let bogus = std::ffi::CString::new("noSuchCategory").unwrap();
    let list = [bogus.as_ptr()];
    // SAFETY: a live instance and a one-element array of C strings.
    let status = unsafe { (library().fns.set_debug_logging)(s.component, 1, 1, list.as_ptr()) };
    assert_eq!(status, Fmi2Status::Error);
    assert!(s.last_message().contains("noSuchCategory"));
}

/// Issue 10, item 9: category logCalls ("every call into the FMU", as the modelDescription's
/// LogCategories says) logs each call with its arguments, and only when switched on. A Model
/// Exchange instance does not report the Co-Simulation stepper's set-up.
#[test]
fn log_calls_shows_every_call_with_its_arguments() {
    let s = Slave::instantiate(library(), "calls", guid(), true).unwrap();
    let category = std::ffi::CString::new("logCalls").unwrap();
    let list = [category.as_ptr()];
    // SAFETY: a live instance and a one-element array of C strings.
    assert_eq!(unsafe { (library().fns.set_debug_logging)(s.component, 1, 1, list.as_ptr()) }, Fmi2Status::Ok);
    let omega0 = vr("omega0");
    assert_eq!(s.set_real(&[omega0], &[300.5]), Fmi2Status::Ok);
    assert_eq!(s.setup_experiment(Some(1e-5), 0.0, Some(2.0)), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.do_step(0.0, 0.00125), Fmi2Status::Ok);
    let y1 = vr("y1");
    assert_eq!(s.get_real(&[y1], &mut [0.0]), Fmi2Status::Ok);
    // SAFETY: live instance, one element each.
    assert_eq!(
        unsafe { (library().fns.set_real_input_derivatives)(s.component, &omega0, 1, &1, &2.5) },
        Fmi2Status::Ok
    );
    let calls: Vec<String> = s.messages().into_iter().filter(|m| m.category == "logCalls").map(|m| m.text).collect();
    for expected in [
        format!("fmi2SetReal(vr = [{omega0}], value = [300.5])"),
        "fmi2SetupExperiment(toleranceDefined = 1, tolerance = 0.00001, startTime = 0, stopTimeDefined = 1, stopTime = 2)"
            .to_string(),
        "fmi2EnterInitializationMode()".to_string(),
        "fmi2ExitInitializationMode()".to_string(),
        "fmi2DoStep(currentCommunicationPoint = 0, communicationStepSize = 0.00125, noSetFMUStatePriorToCurrentPoint = 1)"
            .to_string(),
        format!("fmi2GetReal(vr = [{y1}], nvr = 1)"),
        format!("fmi2SetRealInputDerivatives(vr = [{omega0}], order = [1], value = [2.5])"),
    ] {
        assert!(calls.contains(&expected), "{expected} not logged; logCalls gave {calls:#?}");
    }
    // Off again: no further call is logged.
    // SAFETY: as above.
    assert_eq!(unsafe { (library().fns.set_debug_logging)(s.component, 0, 1, list.as_ptr()) }, Fmi2Status::Ok);
    let before = s.messages().len();
    assert_eq!(s.get_real(&[y1], &mut [0.0]), Fmi2Status::Ok);
    assert_eq!(s.messages().len(), before);

    let me = Slave::instantiate_as(library(), "me-log", guid(), true, FMI2_MODEL_EXCHANGE).unwrap();
    assert_eq!(me.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(me.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(me.exit_initialization_mode(), Fmi2Status::Ok);
    let solver: Vec<_> = me.messages().into_iter().filter(|m| m.category == "logSolver").collect();
    assert!(solver.is_empty(), "a Model Exchange instance reported the stepper: {solver:?}");
}

#[test]
fn tolerance_parameter_is_used_when_the_master_gives_none() {
    let s = Slave::instantiate(library(), "tol", guid(), true).unwrap();
    assert_eq!(s.set_real(&[vr("tolerance")], &[1e-4]), Fmi2Status::Ok);
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    assert!(s.messages().iter().any(|m| m.text.contains("1e-4") && m.text.contains("parameter tolerance")));
}

/// Issue 31, item 4: a `tolerance` parameter the user set wins over a master's tolerance that
/// only repeats the DefaultExperiment's (1e-6: fmpy and PyFMI pass it when their user gives none);
/// the run is then bit for bit the one whose master passes the parameter's value itself. A
/// master's own tolerance wins over the parameter, with a warning that says so and how to pass
/// one; the run is the master's.
#[test]
fn a_tolerance_the_user_set_is_honoured_or_its_override_logged() {
    let _instances = common::shared();
    let run = |start: &[(&str, f64)], master: f64| {
        let s = Slave::instantiate(library(), "tol", guid(), true).unwrap();
        for (name, value) in start {
            assert_eq!(s.set_real(&[vr(name)], &[*value]), Fmi2Status::Ok);
        }
        assert_eq!(s.setup_experiment(Some(master), 0.0, None), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok, "{}", s.last_message());
        advance(&s, 0.0, 0.2, 1e-2);
        (get(&s, &["y1", "phi2", "phi3"]), s.messages())
    };
    const WARNING: i32 = 1;
    let (wanted, _) = run(&[], 1e-9);
    let (default, _) = run(&[], 1e-6);
    assert_ne!(default, wanted, "the two tolerances must give different runs for this test to tell them apart");
    let (honoured, log) = run(&[("tolerance", 1e-9)], 1e-6);
    assert_eq!(honoured, wanted);
    assert!(
        log.iter()
            .any(|m| m.category == "logSolver" && m.text.contains("tolerance 1e-9") && m.text.contains("only repeats")),
        "{log:#?}"
    );
    assert!(!log.iter().any(|m| m.status == WARNING), "{log:#?}");
    let (master, _) = run(&[], 1e-7);
    let (overridden, log) = run(&[("tolerance", 1e-9)], 1e-7);
    assert_eq!(overridden, master);
    let warning = log.iter().find(|m| m.status == WARNING).expect("a warning that the parameter is not used");
    assert!(warning.text.contains("tolerance = 1e-9 is not used"), "{}", warning.text);
    assert!(warning.text.contains("relative_tolerance"), "{}", warning.text);
}

#[test]
fn reset_gives_the_same_run_bit_for_bit() {
    let s = initialized(&[], None);
    advance(&s, 0.0, 0.3, 1e-3);
    let first = get(&s, &["y1", "phi2", "M"]);
    assert_eq!(s.reset(), Fmi2Status::Ok);
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    advance(&s, 0.0, 0.3, 1e-3);
    assert_eq!(first, get(&s, &["y1", "phi2", "M"]));
}

#[test]
fn restoring_an_fmu_state_repeats_the_same_numbers() {
    let s = initialized(&[], None);
    advance(&s, 0.0, 0.2, 1e-3);
    let mut state = std::ptr::null_mut();
    // SAFETY: live instance, a slot for the state.
    assert_eq!(unsafe { (library().fns.get_fmu_state)(s.component, &mut state) }, Fmi2Status::Ok);
    advance(&s, 0.2, 0.4, 1e-3);
    let first = get(&s, &["x1", "y1", "phi2", "phi2_dot"]);
    // SAFETY: the state we got above.
    assert_eq!(unsafe { (library().fns.set_fmu_state)(s.component, state) }, Fmi2Status::Ok);
    advance(&s, 0.2, 0.4, 1e-3);
    assert_eq!(first, get(&s, &["x1", "y1", "phi2", "phi2_dot"]));
    // SAFETY: freed once; the slot is cleared, so the second free is a no-op.
    unsafe {
        assert_eq!((library().fns.free_fmu_state)(s.component, &mut state), Fmi2Status::Ok);
        assert!(state.is_null());
        assert_eq!((library().fns.free_fmu_state)(s.component, &mut state), Fmi2Status::Ok);
    }
}

#[test]
fn start_up_meets_the_reference_figures() {
    if skipped_under_valgrind("c_api::start_up_meets_the_reference_figures") {
        return;
    }
    let run = common::main_job::simulate(library(), 1e-4, 2.0, &[], 0.0).unwrap();
    let f = Figures::of(&run.series, 9.81);
    // Model-notes section 5: steady speed within 0.1 %, amplitudes within 1 %, the pendulum
    // period within 1 % (the reference values are given to 3-4 digits).
    let close = |value: f64, reference: f64, rel: f64, what: &str| {
        assert!((value / reference - 1.0).abs() < rel, "{what}: {value} vs {reference}");
    };
    close(f.shaft_speed, 300.19, 1e-3, "shaft speed");
    close(f.y1_amplitude, 0.3225e-3, 1e-2, "y1 amplitude");
    close(f.x1_amplitude, 0.0949e-3, 1e-2, "x1 amplitude");
    close(f.phi1_amplitude, 2.166e-4, 1e-2, "phi1 amplitude");
    close(f.pendulum_period, 1.465, 1e-2, "pendulum period");
    close(f.torque, 3.682, 1e-3, "torque");
    close(f.motor_power, 1105.0, 1e-2, "motor power");
    // Run-up 0.83 s is given to two digits.
    assert!((f.run_up_time - 0.83).abs() < 0.01, "run-up {}", f.run_up_time);
}

/// Classical RK4 with a fixed step on the model's own equations: an integrator independent of
/// the Rosenbrock code. At h = 1e-5 s (|lambda| h <= 0.0035, omega h = 0.003) its global error
/// is ~1e-10 of the amplitudes, well below what the tolerance 1e-8 run is checked to.
fn rk4_reference(params: Params, inputs: Inputs, t_end: f64) -> State {
    let model = VibrationTable::new(params);
    let f = |y: &State| model.derivatives(y, &inputs);
    let h = 1e-5;
    let mut y = State::zeros();
    for _ in 0..(t_end / h).round() as usize {
        let k1 = f(&y);
        let k2 = f(&(y + k1 * (h / 2.0)));
        let k3 = f(&(y + k2 * (h / 2.0)));
        let k4 = f(&(y + k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    y
}

#[test]
fn other_parameter_sets_agree_with_an_independent_integrator() {
    if skipped_under_valgrind("c_api::other_parameter_sets_agree_with_an_independent_integrator") {
        return;
    }
    let loaded = (
        vec![("m_load", 120.0), ("k_load", 0.5), ("eps", 0.0015), ("cy", 30000.0), ("H23", 0.35)],
        Params { m_load: 120.0, k_load: 0.5, eps: 0.0015, cy: 30000.0, H23: 0.35, ..Params::default() },
        Inputs::default(),
    );
    let slow_supply = (
        vec![("omega0", 250.0), ("Mmax", 25.0), ("mu2", 0.01), ("s_k", 0.3)],
        Params { Mmax: 25.0, mu2: 0.01, s_k: 0.3, ..Params::default() },
        Inputs { supply: vibtable::model::Supply { omega0: 250.0, u_supply: 1.0 }, m_ext: 0.0, ..Inputs::default() },
    );
    let names = ["x1", "y1", "phi1", "phi2", "phi3", "x1_dot", "y1_dot", "phi1_dot", "phi2_dot", "phi3_dot"];
    for (start, params, inputs) in [loaded, slow_supply] {
        let t_end = 1.0;
        let reference = rk4_reference(params, inputs, t_end);
        for tol in [1e-6, 1e-8] {
            let s = initialized(&start, Some(tol));
            advance(&s, 0.0, t_end, 1e-3);
            let got = get(&s, &names);
            // Errors scaled by the state's nominal size (the stepper's own scaling); the global
            // error after ~50 forcing periods stays within 20 x the tolerance (measured: 10.1 x, on x1
            // at tolerance 1e-8, with the nominals at the amplitudes of the running table).
            for (i, name) in names.iter().enumerate() {
                let scale = vibtable::simulation::NOMINALS[i] + if i == 3 { 0.0 } else { reference[i].abs() };
                let err = (got[i] - reference[i]).abs() / scale;
                assert!(
                    err < 20.0 * tol,
                    "{start:?} tol {tol:e}: {name} = {} vs reference {} (scaled error {err:e})",
                    got[i],
                    reference[i]
                );
            }
        }
    }
}

fn output_derivatives(s: &Slave, names: &[&str]) -> (Fmi2Status, Vec<f64>) {
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    common::output_derivatives(s, &vrs)
}

#[test]
fn output_derivatives_are_consistent_with_the_outputs() {
    let s = initialized(&[], None);
    advance(&s, 0.0, 1.0, 1e-3);
    let (status, d) = output_derivatives(&s, &["y1", "x1_dot", "phi2", "F_found_y", "P_motor"]);
    assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
    let v = get(&s, &["y1_dot", "x1_ddot", "phi2_dot", "y1_dot", "y1_ddot"]);
    // States: exact. Derived outputs: chain rule along the solution, ~1e-9 relative.
    assert_eq!(d[0], v[0]);
    assert!((d[1] - v[1]).abs() <= 1e-12 * v[1].abs().max(1.0));
    assert_eq!(d[2], v[2]);
    let p = Params::default();
    let exact = 2.0 * (p.cy * v[3] + p.muy * v[4]);
    assert!((d[3] - exact).abs() < 1e-6 * exact.abs(), "{} vs {exact}", d[3]);
    // The time derivative agrees with a difference quotient of the output itself.
    let p0 = get(&s, &["P_motor"])[0];
    advance(&s, 1.0, 1.0 + 1e-6, 1e-6);
    let p1 = get(&s, &["P_motor"])[0];
    assert!(((p1 - p0) / 1e-6 - d[4]).abs() < 1e-3 * d[4].abs().max(100.0), "{} vs {}", (p1 - p0) / 1e-6, d[4]);
    let (status, _) = output_derivatives(&s, &["cx"]);
    assert_eq!(status, Fmi2Status::Error);
}

#[test]
fn a_load_put_on_the_table_during_the_run_changes_the_amplitude() {
    let s = initialized(&[], None);
    advance(&s, 0.0, 1.5, 1e-3);
    let empty = get(&s, &["y1_ddot"]);
    assert_eq!(s.set_real(&[vr("m_load")], &[200.0]), Fmi2Status::Ok, "{}", s.last_message());
    advance(&s, 1.5, 3.0, 1e-3);
    assert_eq!(get(&s, &["m_load"])[0], 200.0);
    // A heavier table moves less: compare peak accelerations over the last revolutions.
    let mut peak: f64 = 0.0;
    for k in 0..100 {
        assert_eq!(s.do_step(3.0 + k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
        peak = peak.max(get(&s, &["y1_ddot"])[0].abs());
    }
    assert!(peak < 0.8 * 29.0, "peak acceleration {peak} with 200 kg on the table (empty: ~29 m/s2, now {empty:?})");
}

#[test]
fn supply_cut_stops_the_torque_at_once_and_the_flux_decays_with_t_d() {
    // Model-notes 4b: u = 0 gives psi = 0, so M = -2 Mmax psi Y vanishes at once, and the flux
    // obeys T_D z' = -(1 + i a) z (z = X + iY): |z| decays exactly as exp(-t/T_D) whatever the
    // slip a(t) does as the shaft slows down. The stepper's error at tolerance 1e-10 is far
    // below the 1e-7 asked here.
    let s = initialized(&[], Some(1e-10));
    advance(&s, 0.0, 1.0, 1e-2);
    let running = get(&s, &["M", "flux_X", "flux_Y"]);
    assert!(running[0] > 3.0, "{running:?}");
    assert_eq!(s.set_real(&[vr("u_supply")], &[0.0]), Fmi2Status::Ok);
    assert_eq!(get(&s, &["M"])[0], 0.0);
    let z0 = running[1].hypot(running[2]);
    let t_d = 0.0072;
    for k in 1..=5 {
        assert_eq!(s.do_step(1.0 + (k - 1) as f64 * t_d, t_d), Fmi2Status::Ok);
        let v = get(&s, &["M", "flux_X", "flux_Y"]);
        assert_eq!(v[0], 0.0);
        let want = z0 * (-(k as f64)).exp();
        assert!((v[1].hypot(v[2]) - want).abs() < 1e-7 * z0, "after {k} T_D: |flux| {} vs {want}", v[1].hypot(v[2]));
    }
}

#[test]
fn external_torque_mode_follows_m_ext() {
    // With external_torque the built-in motor is off and a constant 3.682 N m (the steady motor
    // torque) accelerates the shaft against the bearing friction alone: J = 0.03 kg m2 and
    // mu2 + mu3 = 0.0105 N m s give a time constant of ~3 s, so ~100 rad/s after 1 s.
    let s = slave();
    assert_eq!(s.set_boolean(&[vr("external_torque")], &[true]), Fmi2Status::Ok);
    assert_eq!(s.set_real(&[vr("M_ext")], &[3.682]), Fmi2Status::Ok);
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(get(&s, &["M"])[0], 3.682);
    advance(&s, 0.0, 1.0, 1e-2);
    let v = get(&s, &["phi2_dot", "M", "flux_Y"]);
    assert!(v[0] > 80.0 && v[0] < 120.0, "shaft speed {}", v[0]);
    assert_eq!(v[1], 3.682);
    assert_eq!(v[2], 0.0, "the built-in motor's flux stays untouched");
}

fn counters(s: &Slave) -> Vec<i32> {
    let mut v = vec![0; 5];
    let vrs = [
        "solver_steps",
        "solver_rejected_steps",
        "solver_rhs_evaluations",
        "solver_jacobians",
        "solver_lu_decompositions",
    ]
    .map(vr);
    assert_eq!(s.get_integer(&vrs, &mut v), Fmi2Status::Ok);
    v
}

#[test]
fn interpolating_communication_points_saves_steps_and_keeps_accuracy() {
    if skipped_under_valgrind("c_api::interpolating_communication_points_saves_steps_and_keeps_accuracy") {
        return;
    }
    let names = ["x1", "y1", "phi1", "phi2", "phi3", "x1_dot", "y1_dot", "phi1_dot", "phi2_dot", "phi3_dot"];
    let run = |interpolate: bool| {
        let s = slave();
        assert_eq!(s.set_boolean(&[vr("interpolate_communication_points")], &[interpolate]), Fmi2Status::Ok);
        assert_eq!(s.setup_experiment(None, 0.0, Some(1.0)), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
        let mut landing_values = vec![];
        for k in 0..10_000 {
            assert_eq!(s.do_step(k as f64 * 1e-4, 1e-4), Fmi2Status::Ok);
            if k % 1000 == 999 {
                landing_values.push(get(&s, &names));
            }
        }
        (landing_values, counters(&s))
    };
    let (landed, work_landed) = run(false);
    let (interpolated, work_interpolated) = run(true);
    // Landing on every 1e-4 s point forces 10,000 steps; interpolating, the stepper keeps its
    // natural ~1 ms steps.
    assert!(work_landed[0] >= 10_000, "{work_landed:?}");
    assert!(work_interpolated[0] * 5 < work_landed[0], "{work_interpolated:?} vs {work_landed:?}");
    // Both agree to 1e-4 of the nominal sizes at tolerance 1e-6 (measured: 2e-5, on phi3): the
    // dense output of Rodas5P is of order 4, one below the steps', so interpolated values carry
    // a somewhat larger error than the step end points.
    for (a, b) in landed.iter().zip(&interpolated) {
        for i in 0..names.len() {
            let scale = vibtable::simulation::NOMINALS[i] + if i == 3 { 0.0 } else { a[i].abs() };
            let err = (a[i] - b[i]).abs() / scale;
            assert!(err < 1e-4, "{}: {} vs {} ({err:e})", names[i], a[i], b[i]);
        }
    }
}

#[test]
fn directional_derivatives_match_the_exact_jacobian() {
    let s = initialized(&[], None);
    advance(&s, 0.0, 0.5, 1e-3);
    let state_names = [
        "x1", "y1", "phi1", "phi2", "phi3", "x1_dot", "y1_dot", "phi1_dot", "phi2_dot", "phi3_dot", "flux_X", "flux_Y",
    ];
    let y = State::from_column_slice(&get(&s, &state_names));
    let model = VibrationTable::new(Params::default());
    let jac = model.jacobian(&y, &Inputs::default());
    let unknowns: Vec<u32> =
        ["x1_ddot", "y1_ddot", "phi2_ddot", "der_flux_X", "F_found_y", "y1_dot"].iter().map(|n| vr(n)).collect();
    for (k, known) in ["y1", "phi2_dot", "flux_Y"].iter().enumerate() {
        let col = [1, 8, 11][k];
        let mut out = vec![0.0; unknowns.len()];
        // SAFETY: arrays of the stated sizes.
        let status = unsafe {
            (library().fns.get_directional_derivative)(
                s.component,
                unknowns.as_ptr(),
                unknowns.len(),
                &vr(known),
                1,
                &1.0,
                out.as_mut_ptr(),
            )
        };
        assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
        for (u, row) in [(0, 5), (1, 6), (2, 8), (3, 10)] {
            assert!((out[u] - jac[(row, col)]).abs() <= 1e-12 * jac[(row, col)].abs().max(1.0), "d{row}/d{known}");
        }
        // F_found_y = 2 (cy y1 + muy y1'): 2 cy for the seed on y1, zero for the others.
        let expected = if *known == "y1" { 2.0 * 22500.0 } else { 0.0 };
        assert!((out[4] - expected).abs() < 1e-6 * 45000.0, "dF/d{known} = {}", out[4]);
        assert_eq!(out[5], 0.0, "y1_dot is a state: it does not move with {known}");
    }
}

#[test]
fn ramped_inputs_follow_the_ramp_inside_a_step() {
    // omega0 ramps down at -20 rad/s^2 from 314 during [0.5, 1.0] s. Three ways to feed it:
    // (a) 10 ms steps with fmi2SetRealInputDerivatives (the ramp inside each step), (b) 0.1 ms
    // steps with the value set at every step (a fine staircase, the reference), (c) 10 ms steps
    // with held values (a coarse staircase). (a) must be much closer to (b) than (c) is.
    let omega0 = vr("omega0");
    let rate = -20.0;
    let run = |h: f64, ramp: bool| {
        let s = initialized(&[], None);
        advance(&s, 0.0, 0.5, 1e-3);
        let n = (0.5 / h).round() as usize;
        for k in 0..n {
            let t = 0.5 + k as f64 * h;
            if ramp {
                // SAFETY: one element each.
                let status = unsafe { (library().fns.set_real_input_derivatives)(s.component, &omega0, 1, &1, &rate) };
                assert_eq!(status, Fmi2Status::Ok);
            } else {
                // Held inputs: the value at the middle of the step, the best a staircase can do.
                assert_eq!(s.set_real(&[omega0], &[314.0 + rate * (t + 0.5 * h - 0.5)]), Fmi2Status::Ok);
            }
            assert_eq!(s.do_step(t, h), Fmi2Status::Ok, "{}", s.last_message());
        }
        get(&s, &["phi2", "phi2_dot", "omega0"])
    };
    let ramped = run(1e-2, true);
    let fine = run(1e-4, false);
    let coarse = run(1e-2, false);
    // The ramp carried the input along: 314 - 20 * 0.5.
    assert!((ramped[2] - 304.0).abs() < 1e-9, "omega0 after the ramp: {}", ramped[2]);
    let err_ramped = (ramped[0] - fine[0]).abs();
    let err_coarse = (coarse[0] - fine[0]).abs();
    assert!(
        err_ramped * 10.0 < err_coarse,
        "shaft angle error: ramped {err_ramped:e}, coarse staircase {err_coarse:e}"
    );
}

#[test]
fn exact_kinematics_agrees_with_the_small_angle_model_on_the_fast_amplitudes() {
    if skipped_under_valgrind("c_api::exact_kinematics_agrees_with_the_small_angle_model_on_the_fast_amplitudes") {
        return;
    }
    let figures = |exact: bool| {
        let s = slave();
        assert_eq!(s.set_boolean(&[vr("exact_kinematics")], &[exact]), Fmi2Status::Ok);
        assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
        let mut series = common::analysis::Series::default();
        for k in 0..=20_000 {
            if k > 0 {
                assert_eq!(s.do_step((k - 1) as f64 * 1e-4, 1e-4), Fmi2Status::Ok);
            }
            let v = get(&s, &["x1", "y1", "phi1", "phi2_dot"]);
            series.t.push(k as f64 * 1e-4);
            series.x1.push(v[0]);
            series.y1.push(v[1]);
            series.phi1.push(v[2]);
            series.phi2_dot.push(v[3]);
        }
        let w = common::analysis::time_mean(&series.t, &series.phi2_dot, 1.8);
        let from = 18_000;
        let amp = |x: &[f64]| common::analysis::first_harmonic_amplitude(&series.t[from..], &x[from..], w);
        [amp(&series.x1), amp(&series.y1), amp(&series.phi1), w]
    };
    let small = figures(false);
    let exact = figures(true);
    // Model-notes section 3: the fast amplitudes agree to about 0.03 % (the angles stay below
    // 1e-2 rad); allow 0.1 %.
    for (i, name) in ["x1", "y1", "phi1", "shaft speed"].iter().enumerate() {
        let rel = (exact[i] / small[i] - 1.0).abs();
        assert!(rel < 1e-3, "{name}: small-angle {} vs exact {} ({rel:e})", small[i], exact[i]);
        eprintln!("{name}: relative difference exact vs small-angle {rel:.2e}");
    }
}

/// Issue 10, item 10: in Initialization Mode the knowns of <InitialUnknowns> include the
/// parameters (FMI 2.0.4 section 2.1.9), so fmi2GetDirectionalDerivative takes them there. The
/// expected values are closed forms: F_found_x = 2 (cx x1 + mux x1'), so d/dcx = 2 x1 and
/// d/dmux = 2 x1'; the motor torque M = -2 Mmax u Y, so dM/dMmax = -2 u Y (model-notes 3, 4).
/// After initialization a parameter is no known any more and is refused.
#[test]
fn parameters_are_knowns_of_directional_derivatives_in_initialization_mode() {
    let s = slave();
    for (name, value) in [("x1", 2e-3), ("x1_dot", 0.05), ("flux_Y", -0.4), ("u_supply", 0.9)] {
        assert_eq!(s.set_real(&[vr(name)], &[value]), Fmi2Status::Ok);
    }
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    let derivative = |s: &Slave, unknown: &str, known: &str| {
        let mut out = [f64::NAN];
        // SAFETY: one unknown, one known, one seed, one result.
        let status = unsafe {
            (library().fns.get_directional_derivative)(
                s.component,
                &vr(unknown),
                1,
                &vr(known),
                1,
                &1.0,
                out.as_mut_ptr(),
            )
        };
        (status, out[0])
    };
    for (unknown, known, expected) in
        [("F_found_x", "cx", 2.0 * 2e-3), ("F_found_x", "mux", 2.0 * 0.05), ("M", "Mmax", -2.0 * 0.9 * -0.4)]
    {
        let (status, value) = derivative(&s, unknown, known);
        assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
        // Richardson-extrapolated differences in the parameter: ~1e-12 relative.
        assert!(
            (value - expected).abs() < 1e-9 * expected.abs(),
            "d {unknown} / d {known} = {value}, expected {expected}"
        );
    }
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    let (status, _) = derivative(&s, "F_found_x", "cx");
    assert_eq!(status, Fmi2Status::Error);
    assert!(s.last_message().contains("only in Initialization Mode"), "{}", s.last_message());
}

/// Model Exchange's derivatives are cached between calls at the same states (issue 21); every
/// change of what they depend on must reach them. The expected values are the model's own f
/// evaluated directly (`VibrationTable::derivatives`, not through the FMU's boundary and cache).
#[test]
fn model_exchange_derivatives_follow_every_change_of_states_inputs_and_parameters() {
    use vibtable::model::{Supply, N_STATES};
    let s = Slave::instantiate_as(library(), "me-cache", guid(), false, FMI2_MODEL_EXCHANGE).unwrap();
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    let fns = &library().fns;
    let mut event_info = [0f64; 8]; // fmi2EventInfo, 32 bytes
    let derivatives = || {
        let mut dx = [0.0; N_STATES];
        // SAFETY: live instance; N_STATES elements.
        assert_eq!(unsafe { (fns.get_derivatives)(s.component, dx.as_mut_ptr(), N_STATES) }, Fmi2Status::Ok);
        dx
    };
    let set_states = |x: &[f64; N_STATES]| {
        // SAFETY: live instance; N_STATES elements.
        assert_eq!(unsafe { (fns.set_continuous_states)(s.component, x.as_ptr(), N_STATES) }, Fmi2Status::Ok);
    };
    let direct = |params: Params, inputs: Inputs, x: &[f64; N_STATES]| -> [f64; N_STATES] {
        VibrationTable::new(params).derivatives(&State::from(*x), &inputs).into()
    };
    // SAFETY: live instance, out of Initialization Mode; a buffer larger than fmi2EventInfo.
    unsafe {
        assert_eq!((fns.new_discrete_states)(s.component, event_info.as_mut_ptr().cast()), Fmi2Status::Ok);
        assert_eq!((fns.enter_continuous_time_mode)(s.component), Fmi2Status::Ok);
    }
    let mut x = [0.0; N_STATES];
    x[3] = 1.0;
    x[8] = 250.0; // phi2_dot
    x[11] = -0.2; // flux_Y
    set_states(&x);
    let first = derivatives();
    assert_eq!(first, direct(Params::default(), Inputs::default(), &x));
    assert_eq!(derivatives(), first, "asked again at the same point");
    // SAFETY: live instance.
    assert_eq!(unsafe { (fns.set_time)(s.component, 0.5) }, Fmi2Status::Ok);
    assert_eq!(derivatives(), first, "the model is autonomous");

    x[8] = 260.0;
    set_states(&x);
    assert_eq!(derivatives(), direct(Params::default(), Inputs::default(), &x), "new states");

    assert_eq!(s.set_real(&[vr("omega0")], &[300.0]), Fmi2Status::Ok);
    let inputs = Inputs { supply: Supply { omega0: 300.0, u_supply: 1.0 }, ..Inputs::default() };
    assert_eq!(derivatives(), direct(Params::default(), inputs, &x), "a new input");

    // A tunable parameter, in Event Mode (FMI 2.0.4 section 3.2.3).
    // SAFETY: live instance.
    assert_eq!(unsafe { (fns.enter_event_mode)(s.component) }, Fmi2Status::Ok);
    assert_eq!(s.set_real(&[vr("m_load")], &[150.0]), Fmi2Status::Ok);
    // SAFETY: live instance; the buffer as above.
    unsafe {
        assert_eq!((fns.new_discrete_states)(s.component, event_info.as_mut_ptr().cast()), Fmi2Status::Ok);
        assert_eq!((fns.enter_continuous_time_mode)(s.component), Fmi2Status::Ok);
    }
    let loaded = Params { m_load: 150.0, ..Params::default() };
    let expected = direct(loaded, inputs, &x);
    assert_ne!(expected, direct(Params::default(), inputs, &x), "the load changes f");
    assert_eq!(derivatives(), expected, "a new parameter");

    // A refused SetContinuousStates changes nothing, the cached derivatives included.
    let mut bad = x;
    bad[0] = f64::NAN;
    // SAFETY: live instance; N_STATES elements.
    assert_eq!(unsafe { (fns.set_continuous_states)(s.component, bad.as_ptr(), N_STATES) }, Fmi2Status::Error);
    assert_eq!(derivatives(), expected);
}

/// solver_method 3 (auto, issue 21). The expected answers come from another method: Rodas5P run
/// on the same problem at a much tighter tolerance.
fn run_with_method(
    method: i32,
    tolerance: f64,
    start: &[(&str, f64)],
    t_end: f64,
) -> (Vec<f64>, Vec<i32>, Slave<'static>) {
    let s = slave();
    assert_eq!(s.set_integer(&[vr("solver_method")], &[method]), Fmi2Status::Ok, "{}", s.last_message());
    for (name, value) in start {
        assert_eq!(s.set_real(&[vr(name)], &[*value]), Fmi2Status::Ok, "{name}: {}", s.last_message());
    }
    assert_eq!(s.setup_experiment(Some(tolerance), 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok, "{}", s.last_message());
    advance(&s, 0.0, t_end, 1e-2);
    let v = get(&s, &["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot"]);
    (v, counters(&s), s)
}

const AUTO: i32 = 3;
/// Scales of x1, y1, phi1, phi2, phi3, phi2_dot (amplitudes; the angle and the speed as they are).
const SCALES6: [f64; 6] = [1e-4, 3e-4, 2e-4, 300.0, 3e-3, 300.0];

fn within(a: &[f64], b: &[f64], rel: f64) -> bool {
    a.iter().zip(b).zip(SCALES6).all(|((x, y), s)| (x - y).abs() <= rel * s)
}

#[test]
fn auto_runs_dop853_at_the_paper_parameters_and_agrees_with_rodas5p() {
    if skipped_under_valgrind("c_api::auto_runs_dop853_at_the_paper_parameters_and_agrees_with_rodas5p") {
        return;
    }
    let (reference, _, _) = run_with_method(0, 1e-11, &[], 1.0);
    let (auto, work, _) = run_with_method(AUTO, 1e-8, &[], 1.0);
    // counters: steps, rejected, f evaluations, Jacobians, LU decompositions.
    assert_eq!((work[3], work[4]), (0, 0), "not stiff: no Jacobian, no factorisation ({work:?})");
    assert!(within(&auto, &reference, 1e-6), "{auto:?} vs {reference:?}");
    let (rodas, rodas_work, _) = run_with_method(0, 1e-8, &[], 1.0);
    assert!(within(&rodas, &reference, 1e-6));
    assert!(work[0] < rodas_work[0], "DOP853 takes longer steps: {work:?} vs {rodas_work:?}");
}

/// A rotor time constant far below the paper's (T_D = 2 us instead of 7.2 ms, with the critical
/// slip that goes with it): the motor's flux is stiff (eigenvalue about -1/T_D).
const STIFF_MOTOR: [(&str, f64); 2] = [("T_D", 2e-6), ("s_k", 1.0 / (314.0 * 2e-6))];

#[test]
fn auto_hands_a_stiff_motor_to_rodas5p_and_agrees_with_it() {
    if skipped_under_valgrind("c_api::auto_hands_a_stiff_motor_to_rodas5p_and_agrees_with_it") {
        return;
    }
    let (reference, _, _) = run_with_method(0, 1e-10, &STIFF_MOTOR, 0.3);
    let (auto, work, s) = run_with_method(AUTO, 1e-6, &STIFF_MOTOR, 0.3);
    assert!(work[3] > 0, "switched to Rodas5P: {work:?}");
    assert!(within(&auto, &reference, 1e-4), "{auto:?} vs {reference:?}");
    let (_, rodas_work, _) = run_with_method(0, 1e-6, &STIFF_MOTOR, 0.3);
    assert!(work[0] < rodas_work[0] + 100, "about Rodas5P's steps: {work:?} vs {rodas_work:?}");
    // The state after the switch (Rodas5P active) restores in a fresh instance and steps on bit
    // for bit.
    let bytes = s.serialized_state().unwrap();
    advance(&s, 0.3, 0.4, 1e-2);
    let later = get(&s, &["y1", "phi2_dot", "flux_Y"]);
    let fresh = slave();
    assert_eq!(fresh.restore_serialized(&bytes), Fmi2Status::Ok, "{}", fresh.last_message());
    advance(&fresh, 0.3, 0.4, 1e-2);
    assert_eq!(get(&fresh, &["y1", "phi2_dot", "flux_Y"]), later);
}

#[test]
fn the_switch_is_reported_in_its_log_category() {
    if skipped_under_valgrind("c_api::the_switch_is_reported_in_its_log_category") {
        return;
    }
    let s = Slave::instantiate(library(), "switch-log", guid(), true).unwrap();
    let list = [c"logStepperSwitch".as_ptr()];
    // SAFETY: live instance, one category name.
    assert_eq!(unsafe { (library().fns.set_debug_logging)(s.component, 1, 1, list.as_ptr()) }, Fmi2Status::Ok);
    assert_eq!(s.set_integer(&[vr("solver_method")], &[AUTO]), Fmi2Status::Ok);
    for (name, value) in STIFF_MOTOR {
        assert_eq!(s.set_real(&[vr(name)], &[value]), Fmi2Status::Ok);
    }
    assert_eq!(s.setup_experiment(Some(1e-6), 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    advance(&s, 0.0, 0.05, 1e-2);
    let switches: Vec<_> = s.messages().into_iter().filter(|m| m.category == "logStepperSwitch").collect();
    assert!(
        switches.iter().any(|m| m.status == Fmi2Status::Ok as i32 && m.text.contains("Rodas5P takes over")),
        "{switches:?}"
    );
    // Off by default: a run without the category says nothing about switches.
    let (_, _, quiet) = run_with_method(AUTO, 1e-6, &STIFF_MOTOR, 0.05);
    assert!(quiet.messages().iter().all(|m| m.category != "logStepperSwitch"));
}

/// auto restarts cleanly after an input jump (a frequency converter's step of omega0 at 0.5 s)
/// and a tunable parameter's (a load put on at 0.7 s): the same run as Rodas5P at a much
/// tighter tolerance (a different method) to the tolerance's order.
#[test]
fn auto_restarts_cleanly_after_input_and_parameter_jumps() {
    if skipped_under_valgrind("c_api::auto_restarts_cleanly_after_input_and_parameter_jumps") {
        return;
    }
    let run = |method: i32, tolerance: f64| {
        let s = slave();
        assert_eq!(s.set_integer(&[vr("solver_method")], &[method]), Fmi2Status::Ok);
        assert_eq!(s.setup_experiment(Some(tolerance), 0.0, None), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
        advance(&s, 0.0, 0.5, 1e-2);
        assert_eq!(s.set_real(&[vr("omega0"), vr("u_supply")], &[280.0, 280.0 / 314.0]), Fmi2Status::Ok);
        advance(&s, 0.5, 0.7, 1e-2);
        assert_eq!(s.set_real(&[vr("m_load")], &[100.0]), Fmi2Status::Ok, "{}", s.last_message());
        advance(&s, 0.7, 1.0, 1e-2);
        (get(&s, &["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot"]), counters(&s))
    };
    let (reference, _) = run(0, 1e-11);
    let (auto, work) = run(AUTO, 1e-8);
    assert!(within(&auto, &reference, 1e-6), "{auto:?} vs {reference:?}");
    assert_eq!(work[3], 0, "still not stiff after the jumps: no Jacobian ({work:?})");
}

/// auto with interpolate_communication_points: DOP853's continuous extension (order 7) answers
/// between its natural steps. Communication steps of 1e-4 s over 0.3 s against Rodas5P at 1e-11
/// landing on every point (another method): within 1e-6 of the amplitudes, in far fewer steps
/// than landing on every point takes.
#[test]
fn auto_answers_between_its_steps_from_dop853s_dense_output() {
    if skipped_under_valgrind("c_api::auto_answers_between_its_steps_from_dop853s_dense_output") {
        return;
    }
    let names = ["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot"];
    let run = |method: i32, tolerance: f64, interpolate: bool| {
        let s = slave();
        assert_eq!(s.set_integer(&[vr("solver_method")], &[method]), Fmi2Status::Ok);
        assert_eq!(s.set_boolean(&[vr("interpolate_communication_points")], &[interpolate]), Fmi2Status::Ok);
        assert_eq!(s.setup_experiment(Some(tolerance), 0.0, Some(0.3)), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
        let mut worst = vec![];
        for k in 0..3000 {
            assert_eq!(s.do_step(k as f64 * 1e-4, 1e-4), Fmi2Status::Ok, "{}", s.last_message());
            if k % 100 == 99 {
                worst.push(get(&s, &names));
            }
        }
        (worst, counters(&s))
    };
    let (reference, _) = run(0, 1e-11, false);
    let (dense, work) = run(AUTO, 1e-8, true);
    for (a, b) in dense.iter().zip(&reference) {
        assert!(within(a, b, 1e-6), "{a:?} vs {b:?}");
    }
    assert!(work[0] < 600, "natural steps, not one per point: {work:?}");
}
