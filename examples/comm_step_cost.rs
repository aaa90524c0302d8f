//! Cost of the 2 s start-up at communication steps 1e-2 and 1e-4 s through the C API (no Python
//! in the loop), with steps landing on every communication point (the default) and with
//! `interpolate_communication_points`. Prints steps, f evaluations and wall time per run.
//! Then a coupled run: the table in `external_torque` mode driven by a motor emulated here (the
//! built-in motor's equations, its flux integrated exactly for the held shaft speed, as the
//! InductionMotor companion FMU does), M_ext set at every 1 ms communication point, against the
//! built-in motor's run with its inputs held: the f evaluations show what an input that changes
//! a little at every communication point costs the stepper.
//!
//! cargo build --release --lib && cargo run --release --example comm_step_cost
#![allow(clippy::disallowed_methods)] // host side: references and figures with the platform's functions; the FMU uses vibtable::math

#[allow(dead_code)]
#[path = "../build_fmu/importer.rs"]
mod importer;
#[allow(dead_code)]
#[path = "../tests/common/importer_extra.rs"]
mod importer_extra;

use importer::{Library, Slave};
use importer_extra::built_library_near;
use std::time::Instant;
use vibtable::fmi2::types::Fmi2Status;
use vibtable::table::variables::{by_name, guid};

fn run(lib: &Library, step: f64, interpolate: bool) -> (i32, i32, f64, f64) {
    let s = Slave::instantiate(lib, "cost", guid(), false).expect("instantiate");
    let flag = by_name("interpolate_communication_points").unwrap().vr;
    assert_eq!(s.set_boolean(&[flag], &[interpolate]), Fmi2Status::Ok);
    assert_eq!(s.setup_experiment(None, 0.0, Some(2.0)), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    let n = (2.0 / step).round() as usize;
    let y1 = by_name("y1").unwrap().vr;
    let mut value = [0.0];
    let start = Instant::now();
    for k in 0..n {
        assert_eq!(s.do_step(k as f64 * step, step), Fmi2Status::Ok);
        assert_eq!(s.get_real(&[y1], &mut value), Fmi2Status::Ok);
    }
    let wall = start.elapsed().as_secs_f64();
    let mut counts = [0; 5];
    let vrs: Vec<u32> = [
        "solver_steps",
        "solver_rejected_steps",
        "solver_rhs_evaluations",
        "solver_jacobians",
        "solver_lu_decompositions",
    ]
    .iter()
    .map(|n| by_name(n).unwrap().vr)
    .collect();
    assert_eq!(s.get_integer(&vrs, &mut counts), Fmi2Status::Ok);
    (counts[0], counts[2], wall, value[0])
}

fn main() -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let lib = Library::load(&built_library_near(&exe).ok_or("build the library first")?)?;
    println!("2 s start-up through the C API, cost against the communication step:");
    for interpolate in [false, true] {
        let mode =
            if interpolate { "interpolate_communication_points = true" } else { "steps land on every point (default)" };
        let coarse = run(&lib, 1e-2, interpolate);
        let fine = run(&lib, 1e-4, interpolate);
        println!("  {mode}:");
        for (label, (steps, rhs, wall, y1)) in [("1e-2 s", coarse), ("1e-4 s", fine)] {
            println!(
                "    step {label}: {steps:>6} steps, {rhs:>7} f evaluations, {:>7.2} ms, y1(2 s) = {y1:.9e}",
                wall * 1e3
            );
        }
        println!(
            "    ratio 1e-4 / 1e-2: {:.2} in f evaluations, {:.2} in wall time (target <= 1.5)",
            fine.1 as f64 / coarse.1 as f64,
            fine.2 / coarse.2
        );
    }
    coupled(&lib);
    Ok(())
}

/// The built-in motor's flux (model-notes 4, rated supply), advanced by dt exactly for a held
/// shaft speed: the linear system T_D z' = (1 - z) - i a z relaxes to its steady state
/// z_s = 1/(1 + i a) with decay exp(-dt/T_D) and rotation a dt/T_D. Returns the torque.
struct Motor {
    x: f64,
    y: f64,
}

impl Motor {
    const MMAX: f64 = 18.7;
    const T_D: f64 = 0.0072;
    const OMEGA0: f64 = 314.0;

    fn step(&mut self, shaft_speed: f64, dt: f64) -> f64 {
        let a = (Self::OMEGA0 - shaft_speed) * Self::T_D; // s_k omega_nom = 1/T_D by default
        let (xs, ys) = (1.0 / (1.0 + a * a), -a / (1.0 + a * a));
        let decay = (-dt / Self::T_D).exp();
        let (s, c) = (a * dt / Self::T_D).sin_cos();
        let (dx, dy) = (self.x - xs, self.y - ys);
        self.x = xs + decay * (c * dx + s * dy);
        self.y = ys + decay * (-s * dx + c * dy);
        -2.0 * Self::MMAX * self.y
    }
}

fn coupled(lib: &Library) {
    let step: f64 = 1e-3;
    let n = (2.0 / step).round() as usize;
    let vr = |name: &str| by_name(name).unwrap().vr;
    let work = |s: &Slave| {
        let mut c = [0; 2];
        let vrs = [vr("solver_steps"), vr("solver_rhs_evaluations")];
        assert_eq!(s.get_integer(&vrs, &mut c), Fmi2Status::Ok);
        (c[0], c[1])
    };
    let start = |external: bool| {
        let s = Slave::instantiate(lib, "coupled", guid(), false).expect("instantiate");
        assert_eq!(s.set_boolean(&[vr("external_torque")], &[external]), Fmi2Status::Ok);
        assert_eq!(s.setup_experiment(None, 0.0, Some(2.0)), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
        s
    };
    let held = start(false);
    for k in 0..n {
        assert_eq!(held.do_step(k as f64 * step, step), Fmi2Status::Ok);
    }
    let (held_steps, held_f) = work(&held);
    let driven = start(true);
    let mut motor = Motor { x: 0.0, y: 0.0 };
    let mut shaft_speed = [0.0];
    for k in 0..n {
        let torque = motor.step(shaft_speed[0], step);
        assert_eq!(driven.set_real(&[vr("M_ext")], &[torque]), Fmi2Status::Ok);
        assert_eq!(driven.do_step(k as f64 * step, step), Fmi2Status::Ok);
        assert_eq!(driven.get_real(&[vr("phi2_dot")], &mut shaft_speed), Fmi2Status::Ok);
    }
    let (steps, f) = work(&driven);
    let mut held_speed = [0.0];
    assert_eq!(held.get_real(&[vr("phi2_dot")], &mut held_speed), Fmi2Status::Ok);
    let speeds = [held_speed[0], shaft_speed[0]];
    println!("coupled run, 2 s at 1 ms communication steps (tolerance 1e-6):");
    println!("  built-in motor, inputs held:        {held_steps:>6} steps, {held_f:>7} f evaluations, speed at 2 s {:.4} rad/s", speeds[0]);
    println!(
        "  external torque set every 1 ms:     {steps:>6} steps, {f:>7} f evaluations, speed at 2 s {:.4} rad/s",
        speeds[1]
    );
    println!("  ratio coupled / held: {:.3} in f evaluations (target <= 1.02)", f as f64 / held_f as f64);
}
