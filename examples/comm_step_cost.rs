//! Cost of the 2 s start-up at communication steps 1e-2 and 1e-4 s through the C API (no Python
//! in the loop), with steps landing on every communication point (the default) and with
//! `interpolate_communication_points`. Prints steps, f evaluations and wall time per run.
//!
//! cargo build --release --lib && cargo run --release --example comm_step_cost

#[allow(dead_code)]
#[path = "../build_fmu/importer.rs"]
mod importer;

use importer::{built_library_near, Library, Slave};
use std::time::Instant;
use vibtable::fmi2::types::Fmi2Status;
use vibtable::fmi2::variables::{by_name, guid};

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
    Ok(())
}
