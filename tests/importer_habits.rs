//! What real importers do that the standard does not say, reproduced call for call through the
//! C ABI (issue 24, item 1).
//!
//! fmusim 0.0.39 (modelica/Reference-FMUs, tag v0.0.39, commit c8d4e6d9) saves and restores FMU
//! state files with these sequences, in `fmusim/FMIUtil.c`:
//!
//! - `FMISaveFMUStateToFile` (lines 650-706): `void* FMUState = NULL;`
//!   `GetFMUstate(S, &FMUState)`, `SerializedFMUstateSize(S, FMUState, &size)`,
//!   `SerializeFMUstate(S, FMUState, buffer, size)`, then `FreeFMUstate(S, FMUState)`: the
//!   handle itself where the standard asks for its address (FMI 2.0.4 section 2.1.8,
//!   FMI 3.0.2 section 2.2.6.4). Any status above OK aborts the run (`CALL`, line 7 of each
//!   simulation file).
//! - `FMIRestoreFMUStateFromFile` (lines 597-647): `DeSerializeFMUstate(S, bytes, size,
//!   &FMUState)`, `SetFMUstate(S, FMUState)`, `FreeFMUstate(S, FMUState)` (the handle again).
//! - Where: the save after the last step (`FMI2CSSimulation.c` lines 123-125,
//!   `FMI2MESimulation.c` 220-222, `FMI3CSSimulation.c` 248-250, `FMI3MESimulation.c` 234-236);
//!   the restore right after instantiation, in the Instantiated state, after which the
//!   initialization calls are skipped and the run goes on from the restored state
//!   (`FMI2CSSimulation.c` lines 43-54, `FMI2MESimulation.c` 67-94, `FMI3CSSimulation.c` 89-99,
//!   `FMI3MESimulation.c` 62-).
//!
//! The expected answers come from the standard (a live state passed by its address behaves as
//! before) and from an uninterrupted run of a second instance: the restarted run must continue
//! it bit for bit, since the state holds everything the FMU computes from.

mod common;

use common::fmi3::{Handle, Instance3};
use common::importer::Slave;
use common::*;
use std::ffi::{c_char, c_void};
use std::ptr::null_mut;
use vibtable::fmi2::types::{Fmi2FmuState, Fmi2Status, FMI2_MODEL_EXCHANGE};
use vibtable::fmi3::types::Fmi3Status;
use vibtable::model::N_STATES;
use vibtable::table::variables::guid;

/// The communication step and the save time: powers of two, so that the restarted run's
/// communication points (fmusim computes start + k h) are the very numbers of the uninterrupted
/// run's and the comparison can be exact.
const H: f64 = 1.0 / 1024.0;
const SAVE_AT: f64 = 10.0 * H;
const STEPS_AFTER: usize = 10;

/// The warning that names the tolerated mistake.
const TOLERATED: &str = "is the state handle itself, not the address";

// ---- FMI 2.0 ------------------------------------------------------------------------------

/// `FMISaveFMUStateToFile` for FMI 2.0, call for call; the statuses of the four calls.
fn fmusim_save2(s: &Slave) -> ([Fmi2Status; 4], Vec<u8>, Fmi2FmuState) {
    let fns = &s.lib.fns;
    let mut state: Fmi2FmuState = null_mut();
    let mut size = 0usize;
    // SAFETY: live instance; `state` is fmusim's local; the last call passes the handle as the
    // slot, which is the importer mistake under test (the FMU must not follow it).
    unsafe {
        let get = (fns.get_fmu_state)(s.component, &mut state);
        let sized = (fns.serialized_fmu_state_size)(s.component, state, &mut size);
        let mut bytes = vec![0u8; size];
        let serialized = (fns.serialize_fmu_state)(s.component, state, bytes.as_mut_ptr().cast(), size);
        let free = (fns.free_fmu_state)(s.component, state as *mut Fmi2FmuState);
        ([get, sized, serialized, free], bytes, state)
    }
}

/// `FMIRestoreFMUStateFromFile` for FMI 2.0, call for call.
fn fmusim_restore2(s: &Slave, bytes: &[u8]) -> [Fmi2Status; 3] {
    let fns = &s.lib.fns;
    let mut state: Fmi2FmuState = null_mut();
    // SAFETY: as in fmusim_save2.
    unsafe {
        let de = (fns.deserialize_fmu_state)(s.component, bytes.as_ptr().cast(), bytes.len(), &mut state);
        let set = (fns.set_fmu_state)(s.component, state);
        let free = (fns.free_fmu_state)(s.component, state as *mut Fmi2FmuState);
        [de, set, free]
    }
}

fn warned(messages: &[common::importer::Message], function: &str) -> bool {
    messages
        .iter()
        .any(|m| m.status == Fmi2Status::Warning as i32 && m.text.starts_with(function) && m.text.contains(TOLERATED))
}

/// The state variables and a few outputs, for bit-for-bit comparison.
const WATCHED: [&str; 5] = ["y1", "phi2_dot", "flux_Y", "M", "y1_ddot"];

#[test]
fn fmusim_state_files_in_co_simulation_fmi2() {
    let _guard = shared();
    let run = initialized(&[], None);
    advance(&run, 0.0, SAVE_AT, H);
    let (statuses, bytes, handle) = fmusim_save2(&run);
    assert_eq!(statuses, [Fmi2Status::Ok; 4], "{:?}", run.messages());
    assert!(warned(&run.messages(), "fmi2FreeFMUstate"), "{:?}", run.messages());
    // The state it named is gone: the handle is stale now (as after a correct free).
    // SAFETY: a stale handle, which the FMU looks up and never dereferences.
    assert_eq!(unsafe { (library().fns.set_fmu_state)(run.component, handle) }, Fmi2Status::Error);

    // The restarted run: instantiate, restore, no initialization, steps from SAVE_AT.
    let restarted = slave();
    assert_eq!(fmusim_restore2(&restarted, &bytes), [Fmi2Status::Ok; 3], "{:?}", restarted.messages());
    assert!(warned(&restarted.messages(), "fmi2FreeFMUstate"));
    for k in 0..STEPS_AFTER {
        let t = SAVE_AT + k as f64 * H;
        assert_eq!(run.do_step(t, H), Fmi2Status::Ok, "{}", run.last_message());
        assert_eq!(restarted.do_step(t, H), Fmi2Status::Ok, "{}", restarted.last_message());
        let (a, b) = (get(&run, &WATCHED), get(&restarted, &WATCHED));
        assert_eq!(a.map_bits(), b.map_bits(), "step {k} after the restart: {a:?} vs {b:?}");
    }
}

trait Bits {
    fn map_bits(&self) -> Vec<u64>;
}

impl Bits for Vec<f64> {
    fn map_bits(&self) -> Vec<u64> {
        self.iter().map(|x| x.to_bits()).collect()
    }
}

/// fmusim's explicit Euler on Model Exchange (`FMIEuler.c`): set time, states, read derivatives.
fn euler2(s: &Slave, t: f64, h: f64) -> Vec<f64> {
    let fns = &s.lib.fns;
    let mut x = vec![0.0; N_STATES];
    let mut dx = vec![0.0; N_STATES];
    // SAFETY: live instance in Continuous-Time Mode; arrays of N_STATES elements.
    unsafe {
        assert_eq!((fns.set_time)(s.component, t), Fmi2Status::Ok, "{}", s.last_message());
        assert_eq!((fns.get_continuous_states)(s.component, x.as_mut_ptr(), N_STATES), Fmi2Status::Ok);
        assert_eq!((fns.get_derivatives)(s.component, dx.as_mut_ptr(), N_STATES), Fmi2Status::Ok);
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += h * di;
        }
        assert_eq!((fns.set_time)(s.component, t + h), Fmi2Status::Ok);
        assert_eq!((fns.set_continuous_states)(s.component, x.as_ptr(), N_STATES), Fmi2Status::Ok);
    }
    x
}

#[test]
fn fmusim_state_files_in_model_exchange_fmi2() {
    let _guard = shared();
    let run = Slave::instantiate_as(library(), "me", guid(), false, FMI2_MODEL_EXCHANGE).unwrap();
    assert_eq!(run.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(run.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(run.exit_initialization_mode(), Fmi2Status::Ok);
    let mut event_info = [0f64; 8]; // fmi2EventInfo: 5 fmi2Boolean and an fmi2Real, 32 bytes
                                    // SAFETY: live instance; a buffer larger than fmi2EventInfo.
    unsafe {
        assert_eq!((library().fns.new_discrete_states)(run.component, event_info.as_mut_ptr().cast()), Fmi2Status::Ok);
        assert_eq!((library().fns.enter_continuous_time_mode)(run.component), Fmi2Status::Ok);
    }
    // Many small Euler steps (the start-up is fast): 0.1 ms.
    let h = H / 8.0;
    for k in 0..80 {
        euler2(&run, k as f64 * h, h);
    }
    let (statuses, bytes, _) = fmusim_save2(&run);
    assert_eq!(statuses, [Fmi2Status::Ok; 4], "{:?}", run.messages());
    assert!(warned(&run.messages(), "fmi2FreeFMUstate"));

    let restarted = Slave::instantiate_as(library(), "me2", guid(), false, FMI2_MODEL_EXCHANGE).unwrap();
    assert_eq!(fmusim_restore2(&restarted, &bytes), [Fmi2Status::Ok; 3], "{:?}", restarted.messages());
    for k in 80..100 {
        let (a, b) = (euler2(&run, k as f64 * h, h), euler2(&restarted, k as f64 * h, h));
        assert_eq!(a.map_bits(), b.map_bits(), "Euler step {k}");
    }
}

#[test]
fn a_handle_passed_to_get_or_deserialize_stores_into_the_state_it_names_fmi2() {
    let _guard = shared();
    let s = initialized(&[], None);
    let fns = &library().fns;
    let mut state: Fmi2FmuState = null_mut();
    advance(&s, 0.0, 0.01, 0.01);
    // SAFETY: live instance; slots are locals, or a handle where the mistake is under test.
    unsafe {
        assert_eq!((fns.get_fmu_state)(s.component, &mut state), Fmi2Status::Ok);
        let first = state;
        advance(&s, 0.01, 0.02, 0.01);
        let later = get(&s, &["y1", "phi2"]);
        let later_bytes = s.serialized_state().unwrap();
        // Get with the handle by value: the named state now holds t = 0.02.
        assert_eq!((fns.get_fmu_state)(s.component, state as *mut Fmi2FmuState), Fmi2Status::Ok);
        assert!(warned(&s.messages(), "fmi2GetFMUstate"), "{:?}", s.messages());
        assert_eq!(state, first, "the importer's variable is not written");
        advance(&s, 0.02, 0.03, 0.01);
        assert_eq!((fns.set_fmu_state)(s.component, state), Fmi2Status::Ok);
        assert_eq!(get(&s, &["y1", "phi2"]).map_bits(), later.map_bits());

        // DeSerialize with the handle by value: the named state takes the bytes.
        let early = {
            let fresh = initialized(&[], None);
            fresh.serialized_state().unwrap()
        };
        let status = (fns.deserialize_fmu_state)(
            s.component,
            early.as_ptr() as *const c_char,
            early.len(),
            state as *mut Fmi2FmuState,
        );
        assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
        assert!(warned(&s.messages(), "fmi2DeSerializeFMUstate"));
        assert_eq!((fns.set_fmu_state)(s.component, state), Fmi2Status::Ok);
        assert_eq!(s.serialized_state().unwrap(), early);
        assert_ne!(early, later_bytes);
        assert_eq!((fns.free_fmu_state)(s.component, &mut state), Fmi2Status::Ok);
        assert!(state.is_null());
    }
}

#[test]
fn a_handle_that_names_no_live_state_of_the_instance_is_refused_and_changes_nothing() {
    let _guard = shared();
    let s = initialized(&[], None);
    let other = initialized(&[], None);
    let fns = &library().fns;
    let mut theirs: Fmi2FmuState = null_mut();
    // SAFETY: live instances; the slots under test are handle values, never followed.
    unsafe {
        assert_eq!((fns.get_fmu_state)(other.component, &mut theirs), Fmi2Status::Ok);
        let before = s.serialized_state().unwrap();
        let never: Fmi2FmuState = (0x4000_0000_0000_0000usize + 0x7fff_ffff) as *mut c_void;
        for handle in [never, theirs] {
            let slot = handle as *mut Fmi2FmuState;
            assert_eq!((fns.free_fmu_state)(s.component, slot), Fmi2Status::Error);
            assert_eq!((fns.get_fmu_state)(s.component, slot), Fmi2Status::Error);
            let status = (fns.deserialize_fmu_state)(s.component, before.as_ptr().cast(), before.len(), slot);
            assert_eq!(status, Fmi2Status::Error);
            assert!(s.last_message().contains("is a state handle, not the address"), "{}", s.last_message());
        }
        assert_eq!(s.serialized_state().unwrap(), before);
        // The other instance's state is still live and its own.
        assert_eq!((fns.set_fmu_state)(other.component, theirs), Fmi2Status::Ok);
        assert_eq!((fns.free_fmu_state)(other.component, &mut theirs), Fmi2Status::Ok);
    }
    assert_eq!(s.do_step(0.0, 0.01), Fmi2Status::Ok);
}

// ---- FMI 3.0 ------------------------------------------------------------------------------

fn fmusim_save3(s: &Instance3) -> ([Fmi3Status; 4], Vec<u8>) {
    let mut state: *mut c_void = null_mut();
    let mut size = 0usize;
    let get = fmi3!("fmi3GetFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; s.ptr, &mut state);
    let sized = fmi3!("fmi3SerializedFMUStateSize": fn(Handle, *mut c_void, *mut usize) -> Fmi3Status;
        s.ptr, state, &mut size);
    let mut bytes = vec![0u8; size];
    let serialized = fmi3!("fmi3SerializeFMUState": fn(Handle, *mut c_void, *mut u8, usize) -> Fmi3Status;
        s.ptr, state, bytes.as_mut_ptr(), size);
    let free = fmi3!("fmi3FreeFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; s.ptr, state as *mut *mut c_void);
    ([get, sized, serialized, free], bytes)
}

fn fmusim_restore3(s: &Instance3, bytes: &[u8]) -> [Fmi3Status; 3] {
    let mut state: *mut c_void = null_mut();
    let de = fmi3!("fmi3DeserializeFMUState": fn(Handle, *const u8, usize, *mut *mut c_void) -> Fmi3Status;
        s.ptr, bytes.as_ptr(), bytes.len(), &mut state);
    let set = fmi3!("fmi3SetFMUState": fn(Handle, *mut c_void) -> Fmi3Status; s.ptr, state);
    let free = fmi3!("fmi3FreeFMUState": fn(Handle, *mut *mut c_void) -> Fmi3Status; s.ptr, state as *mut *mut c_void);
    [de, set, free]
}

fn warned3(s: &Instance3, function: &str) -> bool {
    s.messages()
        .iter()
        .any(|m| m.status == Fmi3Status::Warning as i32 && m.text.starts_with(function) && m.text.contains(TOLERATED))
}

#[test]
fn fmusim_state_files_in_co_simulation_fmi3() {
    let _guard = shared();
    let run = Instance3::co_simulation(false).initialized(&[]);
    run.advance(0.0, SAVE_AT, H);
    let (statuses, bytes) = fmusim_save3(&run);
    assert_eq!(statuses, [Fmi3Status::Ok; 4], "{:?}", run.messages());
    assert!(warned3(&run, "fmi3FreeFMUState"), "{:?}", run.messages());
    let restarted = Instance3::co_simulation(false);
    assert_eq!(fmusim_restore3(&restarted, &bytes), [Fmi3Status::Ok; 3], "{:?}", restarted.messages());
    for k in 0..STEPS_AFTER {
        let t = SAVE_AT + k as f64 * H;
        assert_eq!(run.do_step(t, H).0, Fmi3Status::Ok);
        assert_eq!(restarted.do_step(t, H).0, Fmi3Status::Ok, "{}", restarted.last_message());
        assert_eq!(run.get(&WATCHED).map_bits(), restarted.get(&WATCHED).map_bits(), "step {k}");
    }
}

fn euler3(s: &Instance3, t: f64, h: f64) -> Vec<f64> {
    let mut x = vec![0.0; N_STATES];
    let mut dx = vec![0.0; N_STATES];
    assert_eq!(fmi3!("fmi3SetTime": fn(Handle, f64) -> Fmi3Status; s.ptr, t), Fmi3Status::Ok);
    let g =
        fmi3!("fmi3GetContinuousStates": fn(Handle, *mut f64, usize) -> Fmi3Status; s.ptr, x.as_mut_ptr(), N_STATES);
    let d = fmi3!("fmi3GetContinuousStateDerivatives": fn(Handle, *mut f64, usize) -> Fmi3Status;
        s.ptr, dx.as_mut_ptr(), N_STATES);
    assert_eq!((g, d), (Fmi3Status::Ok, Fmi3Status::Ok), "{}", s.last_message());
    for (xi, di) in x.iter_mut().zip(&dx) {
        *xi += h * di;
    }
    assert_eq!(fmi3!("fmi3SetTime": fn(Handle, f64) -> Fmi3Status; s.ptr, t + h), Fmi3Status::Ok);
    let set =
        fmi3!("fmi3SetContinuousStates": fn(Handle, *const f64, usize) -> Fmi3Status; s.ptr, x.as_ptr(), N_STATES);
    assert_eq!(set, Fmi3Status::Ok);
    x
}

#[test]
fn fmusim_state_files_in_model_exchange_fmi3() {
    let _guard = shared();
    let run = Instance3::model_exchange(false).initialized(&[]);
    // FMI 3.0 Model Exchange leaves Initialization Mode for Event Mode (FMI 3.0.2 section 3.2.1).
    assert_eq!(fmi3!("fmi3EnterContinuousTimeMode": fn(Handle) -> Fmi3Status; run.ptr), Fmi3Status::Ok);
    let h = H / 8.0;
    for k in 0..80 {
        euler3(&run, k as f64 * h, h);
    }
    let (statuses, bytes) = fmusim_save3(&run);
    assert_eq!(statuses, [Fmi3Status::Ok; 4], "{:?}", run.messages());
    let restarted = Instance3::model_exchange(false);
    assert_eq!(fmusim_restore3(&restarted, &bytes), [Fmi3Status::Ok; 3], "{:?}", restarted.messages());
    assert!(warned3(&restarted, "fmi3FreeFMUState"));
    for k in 80..100 {
        assert_eq!(euler3(&run, k as f64 * h, h).map_bits(), euler3(&restarted, k as f64 * h, h).map_bits(), "{k}");
    }
}
