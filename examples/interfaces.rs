//! FMI 2.0 against FMI 3.0 on the same library, through the C API (no Python in the loop): the
//! 2 s start-up at communication steps of 1e-3 and 1e-4 s (each step: DoStep, then ten outputs
//! read), and Model Exchange evaluations (set the 12 states, get their derivatives), both
//! interfaces interleaved (each first in every other round), best of 6. Prints wall times, the FMI 3.0 / FMI 2.0 ratio and the
//! largest difference of the results (the same core: expected 0).
//!
//! cargo build --release --lib && cargo run --release --example interfaces
//! bash scripts/interfaces_instructions.sh   (instruction counts of one run each, callgrind)

#![allow(dead_code)]

#[path = "../build_fmu/importer.rs"]
mod importer;
#[path = "../tests/common/importer_extra.rs"]
mod importer_extra;
#[macro_use]
#[path = "../tests/common/fmi3.rs"]
mod fmi3;
/// The paths the shared test host expects.
mod common {
    pub(crate) use super::{fmi3, importer, importer_extra};
}

use common::fmi3::{vr3, Handle, Instance3};
use common::importer::{Library, Slave};
use common::importer_extra::built_library_near;
use std::time::Instant;
use vibtable::fmi2::types::{Fmi2Status, FMI2_MODEL_EXCHANGE};
use vibtable::fmi3::types::Fmi3Status;
use vibtable::table::variables::{by_name, guid};

const OUTPUTS: [&str; 10] = ["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot", "M", "y1_ddot", "F_found_y", "P_motor"];
const REPEATS: usize = 6;

fn fmi2_run(lib: &Library, step: f64) -> (f64, Vec<f64>) {
    let s = Slave::instantiate(lib, "fmi2", guid(), false).expect("instantiate");
    assert_eq!(s.setup_experiment(None, 0.0, Some(2.0)), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    let vrs: Vec<u32> = OUTPUTS.iter().map(|n| by_name(n).unwrap().vr).collect();
    let mut values = vec![0.0; vrs.len()];
    let n = (2.0 / step).round() as usize;
    let start = Instant::now();
    for k in 0..n {
        assert_eq!(s.do_step(k as f64 * step, step), Fmi2Status::Ok);
        assert_eq!(s.get_real(&vrs, &mut values), Fmi2Status::Ok);
    }
    (start.elapsed().as_secs_f64(), values)
}

type DoStep = unsafe extern "C" fn(Handle, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> Fmi3Status;
type GetFloat64 = unsafe extern "C" fn(Handle, *const u32, usize, *mut f64, usize) -> Fmi3Status;

fn fmi3_run(step: f64) -> (f64, Vec<f64>) {
    let s = Instance3::co_simulation(false);
    assert_eq!(s.enter_initialization_mode(None, 0.0, Some(2.0)), Fmi3Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi3Status::Ok);
    // Looked up once, as the FMI 2.0 importer does at load.
    let (do_step, get) = (fmi3::symbol::<DoStep>("fmi3DoStep"), fmi3::symbol::<GetFloat64>("fmi3GetFloat64"));
    let vrs: Vec<u32> = OUTPUTS.iter().map(|n| vr3(n)).collect();
    let mut values = vec![0.0; vrs.len()];
    let (mut flags, mut last) = ([0u8; 3], 0.0);
    let n = (2.0 / step).round() as usize;
    let start = Instant::now();
    for k in 0..n {
        let [a, b, c] = &mut flags;
        // SAFETY: a live instance in Step Mode; pointers to locals of the sizes given.
        unsafe {
            assert_eq!(do_step(s.ptr, k as f64 * step, step, 0, a, b, c, &mut last), Fmi3Status::Ok);
            assert_eq!(get(s.ptr, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len()), Fmi3Status::Ok);
        }
    }
    (start.elapsed().as_secs_f64(), values)
}

const EVALUATIONS: usize = 200_000;

/// A state to evaluate at: shaft turning, table displaced, flux built up.
fn state(k: usize) -> [f64; 12] {
    [2e-4, -3e-4, 1e-3, 0.7 + k as f64 * 1e-6, 0.3, 0.01, -0.02, 0.05, 250.0, 4.0, 0.8, -0.3]
}

fn fmi2_evaluations(lib: &Library) -> (f64, f64) {
    let s = Slave::instantiate_as(lib, "me2", guid(), false, FMI2_MODEL_EXCHANGE).expect("instantiate");
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    // SAFETY: a live ME instance in Event Mode, arrays of the sizes given.
    unsafe {
        assert_eq!((lib.fns.enter_continuous_time_mode)(s.component), Fmi2Status::Ok);
        let (mut dx, mut sum) = ([0.0; 12], 0.0);
        let start = Instant::now();
        for k in 0..EVALUATIONS {
            let x = state(k);
            assert_eq!((lib.fns.set_continuous_states)(s.component, x.as_ptr(), 12), Fmi2Status::Ok);
            assert_eq!((lib.fns.get_derivatives)(s.component, dx.as_mut_ptr(), 12), Fmi2Status::Ok);
            sum += dx[8];
        }
        (start.elapsed().as_secs_f64(), sum)
    }
}

fn fmi3_evaluations() -> (f64, f64) {
    let s = Instance3::model_exchange(false);
    assert_eq!(s.enter_initialization_mode(None, 0.0, None), Fmi3Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi3Status::Ok);
    assert_eq!(fmi3!("fmi3EnterContinuousTimeMode": fn(Handle) -> Fmi3Status; s.ptr), Fmi3Status::Ok);
    let set = fmi3::symbol::<unsafe extern "C" fn(Handle, *const f64, usize) -> Fmi3Status>("fmi3SetContinuousStates");
    let get = fmi3::symbol::<unsafe extern "C" fn(Handle, *mut f64, usize) -> Fmi3Status>(
        "fmi3GetContinuousStateDerivatives",
    );
    let (mut dx, mut sum) = ([0.0; 12], 0.0);
    let start = Instant::now();
    for k in 0..EVALUATIONS {
        let x = state(k);
        // SAFETY: a live ME instance in Continuous-Time Mode, arrays of the sizes given.
        unsafe {
            assert_eq!(set(s.ptr, x.as_ptr(), 12), Fmi3Status::Ok);
            assert_eq!(get(s.ptr, dx.as_mut_ptr(), 12), Fmi3Status::Ok);
        }
        sum += dx[8];
    }
    (start.elapsed().as_secs_f64(), sum)
}

fn main() {
    let exe = std::env::current_exe().unwrap();
    let path = built_library_near(&exe).expect("build the library first: cargo build --release --lib");
    let lib = Library::load(&path).expect("load");
    // `--once fmi2|fmi3`: one Co-Simulation run at 1e-4 s only, for an instruction count
    // (scripts/interfaces_instructions.sh runs both under callgrind).
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--once") {
        let (_, values) =
            if args.get(i + 1).map(String::as_str) == Some("fmi3") { fmi3_run(1e-4) } else { fmi2_run(&lib, 1e-4) };
        println!("{values:?}");
        return;
    }
    println!("FMI 2.0 against FMI 3.0, one library ({}), best of {REPEATS}, interleaved\n", path.display());
    println!("| run | FMI 2.0 | FMI 3.0 | FMI 3.0 / FMI 2.0 | largest difference |");
    println!("|---|---|---|---|---|");
    for step in [1e-3, 1e-4] {
        let (mut t2, mut t3) = (f64::INFINITY, f64::INFINITY);
        let mut diff = 0.0f64;
        for repeat in 0..REPEATS {
            // Alternate which goes first, so that neither always runs on a warmer cache.
            let ((a, v2), (b, v3)) = if repeat % 2 == 0 {
                (fmi2_run(&lib, step), fmi3_run(step))
            } else {
                let third = fmi3_run(step);
                (fmi2_run(&lib, step), third)
            };
            t2 = t2.min(a);
            t3 = t3.min(b);
            diff = v2.iter().zip(&v3).map(|(x, y)| (x - y).abs()).fold(diff, f64::max);
        }
        let n = (2.0 / step).round();
        println!(
            "| Co-Simulation, 2 s at {step:e} s ({n} steps, 10 outputs each) | {:.1} ms | {:.1} ms | {:.3} | {diff:e} |",
            t2 * 1e3,
            t3 * 1e3,
            t3 / t2
        );
    }
    let (mut t2, mut t3) = (f64::INFINITY, f64::INFINITY);
    let mut diff = 0.0f64;
    for repeat in 0..REPEATS {
        let ((a, s2), (b, s3)) = if repeat % 2 == 0 {
            (fmi2_evaluations(&lib), fmi3_evaluations())
        } else {
            let third = fmi3_evaluations();
            (fmi2_evaluations(&lib), third)
        };
        t2 = t2.min(a);
        t3 = t3.min(b);
        diff = diff.max((s2 - s3).abs());
    }
    println!(
        "| Model Exchange, {EVALUATIONS} set states + get derivatives | {:.1} ns each | {:.1} ns each | {:.3} | {diff:e} |",
        t2 / EVALUATIONS as f64 * 1e9,
        t3 / EVALUATIONS as f64 * 1e9,
        t3 / t2
    );
}
