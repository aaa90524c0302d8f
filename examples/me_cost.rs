//! The cost of one Model Exchange evaluation as a tool's own solver pays it (fmpy, fmusim,
//! OMSimulator, PyFMI: `fmi2SetTime` + `fmi2SetContinuousStates` + `fmi2GetDerivatives` for
//! every f, FMI 3.0's `fmi3SetTime` + `fmi3SetContinuousStates` +
//! `fmi3GetContinuousStateDerivatives` likewise) against the model's own f
//! (`VibrationTable::derivatives`) on the same states, in instructions counted by callgrind:
//! `bash scripts/me_instructions.sh` runs this program with 0 and with N rounds under callgrind
//! and prints the difference per round, so that loading, instantiation and the run that makes
//! the states cancel out.
//!
//! The states are 1000 points of a real trajectory (a 1 s Co-Simulation run, sampled every
//! millisecond), visited in turn: every round sets states the FMU has not just seen, as a solver's
//! stages do.
//!
//! cargo run --release --example me_cost -- (fmi2|fmi3|f) ROUNDS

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

use common::fmi3::{Handle, Instance3};
use common::importer::{Library, Slave};
use common::importer_extra::built_library_near;
use vibtable::fmi2::types::{Fmi2Status, FMI2_MODEL_EXCHANGE};
use vibtable::fmi3::types::Fmi3Status;
use vibtable::model::{Inputs, Params, State, VibrationTable, N_STATES, STATE_NAMES};
use vibtable::table::variables::{by_name, guid};

/// 1000 states of the start-up, one per millisecond.
fn trajectory(lib: &Library) -> Vec<[f64; N_STATES]> {
    let s = Slave::instantiate(lib, "trajectory", guid(), false).expect("instantiate");
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    let vrs: Vec<u32> = STATE_NAMES.iter().map(|n| by_name(n).unwrap().vr).collect();
    (0..1000)
        .map(|k| {
            assert_eq!(s.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
            let mut x = [0.0; N_STATES];
            assert_eq!(s.get_real(&vrs, &mut x), Fmi2Status::Ok);
            x
        })
        .collect()
}

fn fmi2_rounds(lib: &Library, states: &[[f64; N_STATES]], rounds: usize) -> f64 {
    let s = Slave::instantiate_as(lib, "me", guid(), false, FMI2_MODEL_EXCHANGE).expect("instantiate");
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    let mut event_info = [0f64; 8]; // fmi2EventInfo, 32 bytes
    let fns = &lib.fns;
    let mut dx = [0.0; N_STATES];
    let mut sum = 0.0;
    // SAFETY: a live Model Exchange instance; arrays of N_STATES elements.
    unsafe {
        assert_eq!((fns.new_discrete_states)(s.component, event_info.as_mut_ptr().cast()), Fmi2Status::Ok);
        assert_eq!((fns.enter_continuous_time_mode)(s.component), Fmi2Status::Ok);
        for k in 0..rounds {
            let x = &states[k % states.len()];
            assert_eq!((fns.set_time)(s.component, k as f64 * 1e-6), Fmi2Status::Ok);
            assert_eq!((fns.set_continuous_states)(s.component, x.as_ptr(), N_STATES), Fmi2Status::Ok);
            assert_eq!((fns.get_derivatives)(s.component, dx.as_mut_ptr(), N_STATES), Fmi2Status::Ok);
            sum += dx[7];
        }
    }
    sum
}

type SetTime = unsafe extern "C" fn(Handle, f64) -> Fmi3Status;
type Vector = unsafe extern "C" fn(Handle, *const f64, usize) -> Fmi3Status;
type VectorMut = unsafe extern "C" fn(Handle, *mut f64, usize) -> Fmi3Status;

fn fmi3_rounds(states: &[[f64; N_STATES]], rounds: usize) -> f64 {
    let s = Instance3::model_exchange(false).initialized(&[]);
    assert_eq!(fmi3!("fmi3EnterContinuousTimeMode": fn(Handle) -> Fmi3Status; s.ptr), Fmi3Status::Ok);
    // Looked up once, as an importer does at load.
    let set_time = fmi3::symbol::<SetTime>("fmi3SetTime");
    let set_states = fmi3::symbol::<Vector>("fmi3SetContinuousStates");
    let get_derivatives = fmi3::symbol::<VectorMut>("fmi3GetContinuousStateDerivatives");
    let mut dx = [0.0; N_STATES];
    let mut sum = 0.0;
    for k in 0..rounds {
        let x = &states[k % states.len()];
        // SAFETY: a live instance in Continuous-Time Mode; arrays of N_STATES elements.
        unsafe {
            assert_eq!(set_time(s.ptr, k as f64 * 1e-6), Fmi3Status::Ok);
            assert_eq!(set_states(s.ptr, x.as_ptr(), N_STATES), Fmi3Status::Ok);
            assert_eq!(get_derivatives(s.ptr, dx.as_mut_ptr(), N_STATES), Fmi3Status::Ok);
        }
        sum += dx[7];
    }
    sum
}

/// One evaluation of f, out of line as every caller makes it (a stepper's stage, an importer's
/// GetDerivatives): inlined into the loop below, the compiler would hoist the parameters' part
/// of f out of it and count less than one evaluation costs.
#[inline(never)]
fn f(model: &VibrationTable, y: &State, inputs: &Inputs) -> State {
    model.derivatives(y, inputs)
}

fn f_rounds(states: &[[f64; N_STATES]], rounds: usize) -> f64 {
    let model = VibrationTable::new(Params::default());
    let inputs = Inputs::default();
    let mut sum = 0.0;
    for k in 0..rounds {
        let y = State::from_column_slice(&states[k % states.len()]);
        let dx = f(&model, std::hint::black_box(&y), &inputs);
        sum += dx[7];
    }
    sum
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (which, rounds) = match (args.next(), args.next().and_then(|n| n.parse::<usize>().ok())) {
        (Some(w), Some(n)) if ["fmi2", "fmi3", "f"].contains(&w.as_str()) => (w, n),
        _ => {
            eprintln!("usage: me_cost (fmi2|fmi3|f) ROUNDS");
            std::process::exit(2);
        }
    };
    let exe = std::env::current_exe().unwrap();
    let path = built_library_near(&exe).expect("the FMU library (cargo build --release --lib)");
    let lib = Library::load(&path).expect("load the FMU library");
    let states = trajectory(&lib);
    let sum = match which.as_str() {
        "fmi2" => fmi2_rounds(&lib, &states, rounds),
        "fmi3" => fmi3_rounds(&states, rounds),
        _ => f_rounds(&states, rounds),
    };
    println!("{which}: {rounds} rounds, checksum {sum:.17e}");
}
