//! Faults, FMU states across "processes", threads, memory and random call sequences, all
//! through the C ABI.

mod common;

use common::importer::Slave;
use common::*;
use std::ffi::c_int;
use std::ptr::null_mut;
use vibtable::fmi2::types::*;

fn fns() -> &'static common::importer::Functions {
    &library().fns
}

fn real_status(s: &Slave, kind: c_int) -> (Fmi2Status, f64) {
    let mut v = f64::NAN;
    // SAFETY: live instance, writable value.
    (unsafe { (fns().get_real_status)(s.component, kind, &mut v) }, v)
}

fn terminated_status(s: &Slave) -> (Fmi2Status, c_int) {
    let mut v: c_int = -1;
    // SAFETY: live instance, writable value.
    (unsafe { (fns().get_boolean_status)(s.component, FMI2_TERMINATED, &mut v) }, v)
}

fn save(s: &Slave) -> Fmi2FmuState {
    let mut st = null_mut();
    // SAFETY: live instance, a slot.
    assert_eq!(unsafe { (fns().get_fmu_state)(s.component, &mut st) }, Fmi2Status::Ok);
    st
}

#[test]
fn stepper_failure_answers_discard_with_last_successful_time() {
    // Initial shaft speed 1e100 rad/s: every output is still finite (so the start value is
    // taken), but no step size meets the tolerance at the first step.
    let s = initialized(&[("phi2_dot", 1e100)], None);
    assert_eq!(s.do_step(0.0, 0.01), Fmi2Status::Discard);
    assert!(s.last_message().contains("step size underflow"), "{}", s.last_message());
    assert_eq!(real_status(&s, FMI2_LAST_SUCCESSFUL_TIME), (Fmi2Status::Ok, 0.0));
    assert_eq!(terminated_status(&s), (Fmi2Status::Ok, FMI2_TRUE));
    // StepFailed: no further DoStep, but outputs and termination are allowed.
    assert_eq!(s.do_step(0.0, 0.01), Fmi2Status::Error);
    assert!(s.last_message().contains("StepFailed"));
    assert_eq!(get(&s, &["phi2_dot"])[0], 1e100);
    assert_eq!(s.terminate(), Fmi2Status::Ok);
}

#[test]
fn after_a_discard_the_master_restores_an_earlier_state_and_goes_on() {
    let s = initialized(&[], None);
    advance(&s, 0.0, 0.05, 0.01);
    let mut good = save(&s);
    let reference = {
        advance(&s, 0.05, 0.1, 0.01);
        get(&s, &["y1", "phi2"])
    };
    // Bring the instance into StepFailed from a poisoned state made by deserializing bytes
    // with a huge shaft speed (the serialized form is explicit, so a test can write one).
    let poisoned = {
        let mut sim = vibtable::simulation::Simulation::new(
            Default::default(),
            Default::default(),
            &Default::default(),
            0.1,
            vibtable::model::State::zeros(),
        );
        vibtable::solver::Stepper::stepping_mut(&mut sim.integrator).y[vibtable::model::idx::PHI2_DOT] = 1e160;
        let snap = vibtable::instance::Snapshot {
            state: vibtable::instance::states::STEP_COMPLETE,
            tolerance_param: 1e-6,
            experiment: vibtable::instance::Experiment { tolerance: None, start_time: 0.0, stop_time: None },
            terminate_requested: false,
            model_exchange: false,
            model: vibtable::table::Table { sim, method: 0 },
        };
        vibtable::instance::saved::serialize(&snap)
    };
    let mut st = null_mut();
    // SAFETY: bytes and slot valid; states freed once each.
    unsafe {
        let status = (fns().deserialize_fmu_state)(s.component, poisoned.as_ptr() as *const _, poisoned.len(), &mut st);
        assert_eq!(status, Fmi2Status::Ok);
        assert_eq!((fns().set_fmu_state)(s.component, st), Fmi2Status::Ok);
        (fns().free_fmu_state)(s.component, &mut st);
    }
    assert_eq!(s.do_step(0.1, 0.01), Fmi2Status::Discard);
    assert_eq!(terminated_status(&s).1, FMI2_TRUE);
    // Restore the good state: the run goes on as if nothing had happened, bit for bit.
    // SAFETY: the state saved above.
    assert_eq!(unsafe { (fns().set_fmu_state)(s.component, good) }, Fmi2Status::Ok);
    assert_eq!(terminated_status(&s).1, FMI2_FALSE);
    advance(&s, 0.05, 0.1, 0.01);
    assert_eq!(get(&s, &["y1", "phi2"]), reference);
    // SAFETY: freed once.
    unsafe { (fns().free_fmu_state)(s.component, &mut good) };
}

#[test]
fn a_serialized_state_restores_in_a_fresh_instance_bit_for_bit() {
    let a = initialized(&[("m_load", 80.0)], Some(1e-7));
    advance(&a, 0.0, 0.3, 1e-3);
    let mut st = save(&a);
    let mut size = 0usize;
    let mut bytes;
    // SAFETY: live instance and state, a buffer of the announced size.
    unsafe {
        assert_eq!((fns().serialized_fmu_state_size)(a.component, st, &mut size), Fmi2Status::Ok);
        bytes = vec![0u8; size];
        assert_eq!((fns().serialize_fmu_state)(a.component, st, bytes.as_mut_ptr() as *mut _, size), Fmi2Status::Ok);
        (fns().free_fmu_state)(a.component, &mut st);
    }
    advance(&a, 0.3, 0.6, 1e-3);
    let expected = get(&a, &["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot", "M", "m_load"]);
    // Another instance, never initialized, takes the bytes (as another process would).
    let b = slave();
    let mut st_b = null_mut();
    // SAFETY: bytes of the announced size, a slot; freed once.
    unsafe {
        let status = (fns().deserialize_fmu_state)(b.component, bytes.as_ptr() as *const _, bytes.len(), &mut st_b);
        assert_eq!(status, Fmi2Status::Ok, "{}", b.last_message());
        assert_eq!((fns().set_fmu_state)(b.component, st_b), Fmi2Status::Ok);
        (fns().free_fmu_state)(b.component, &mut st_b);
    }
    advance(&b, 0.3, 0.6, 1e-3);
    assert_eq!(get(&b, &["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot", "M", "m_load"]), expected);
}

/// A 0.5 s run with its own parameters; returns the final outputs.
fn run_alone(m_load: f64) -> Vec<f64> {
    let s = initialized(&[("m_load", m_load)], None);
    advance(&s, 0.0, 0.5, 1e-3);
    get(&s, &["x1", "y1", "phi2", "phi2_dot", "M"])
}

#[test]
fn eight_instances_on_eight_threads_match_single_runs() {
    let loads: Vec<f64> = (0..8).map(|i| 20.0 * i as f64).collect();
    let alone: Vec<Vec<f64>> = loads.iter().map(|&m| run_alone(m)).collect();
    let threaded: Vec<Vec<f64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = loads.iter().map(|&m| scope.spawn(move || run_alone(m))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(alone, threaded);
    // And instances interleaved on one thread do not disturb each other either.
    let slaves: Vec<_> = loads.iter().map(|&m| initialized(&[("m_load", m)], None)).collect();
    for k in 0..500 {
        for s in &slaves {
            assert_eq!(s.do_step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
        }
    }
    let interleaved: Vec<Vec<f64>> = slaves.iter().map(|s| get(s, &["x1", "y1", "phi2", "phi2_dot", "M"])).collect();
    assert_eq!(alone, interleaved);
}

fn resident_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

fn one_cycle(k: usize) {
    let s = initialized(&[("m_load", (k % 7) as f64)], None);
    advance(&s, 0.0, 0.005, 1e-3);
    let mut st = save(&s);
    // SAFETY: freed once.
    unsafe { (fns().free_fmu_state)(s.component, &mut st) };
    assert_eq!(s.terminate(), Fmi2Status::Ok);
}

#[test]
fn ten_thousand_life_cycles_do_not_grow_memory() {
    // Under valgrind the resident size is valgrind's own; its leak check (scripts/valgrind_c_abi.sh)
    // is the stricter test there, and it reports every leaked block of a few hundred cycles.
    if std::env::var_os("UNDER_VALGRIND").is_some() {
        (0..300).for_each(one_cycle);
        common::skipped(
            "ten_thousand_life_cycles_do_not_grow_memory",
            "under valgrind the resident size is valgrind's: 300 cycles for its leak check instead",
        );
        return;
    }
    for k in 0..1_000 {
        one_cycle(k);
    }
    let warm = resident_kib();
    for k in 0..10_000 {
        one_cycle(k);
    }
    let after = resident_kib();
    // An instance is ~3 KiB; leaking one per cycle would add ~30 MiB. Allow allocator noise.
    assert!(after < warm + 1024, "resident memory grew from {warm} KiB to {after} KiB");
}

/// xorshift64*: a small deterministic generator, so a failing sequence can be replayed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn value(&mut self) -> f64 {
        match self.below(8) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1.0,
            3 => 0.0,
            4 => 1e300,
            _ => (self.below(1000) as f64) * 0.5,
        }
    }
}

#[test]
fn random_call_sequences_always_get_a_status() {
    let seed = std::env::var("FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x5eed_1234_u64);
    let mut rng = Rng(seed);
    let mut slaves: Vec<Slave> = (0..4).map(|_| slave()).collect();
    let mut statuses = [0usize; 6];
    for call in 0..20_000 {
        let i = rng.below(slaves.len() as u64) as usize;
        let s = &slaves[i];
        let vr = rng.below(70) as u32;
        let status = match rng.below(16) {
            0 => s.setup_experiment(if rng.below(2) == 0 { Some(rng.value()) } else { None }, rng.value(), None),
            1 => s.enter_initialization_mode(),
            2 => s.exit_initialization_mode(),
            3..=5 => {
                let t = get_time(s);
                // Step sizes: valid small ones and every kind of invalid one (huge but valid
                // steps would only make the run long).
                let h = [1e-3, 1e-2, 0.0, -1.0, f64::NAN, f64::INFINITY][rng.below(6) as usize];
                s.do_step(if rng.below(4) == 0 { rng.value() } else { t }, h)
            }
            6 => s.set_real(&[vr], &[rng.value()]),
            7 => s.get_real(&[vr], &mut [0.0]),
            8 => s.set_integer(&[vr % 3], &[rng.below(5) as i32 - 1]),
            9 => s.set_boolean(&[vr % 3], &[rng.below(2) == 0]),
            10 => s.terminate(),
            11 => s.reset(),
            12 => {
                let mut st = null_mut();
                // SAFETY: live instance; the state is freed right away.
                unsafe {
                    let a = (fns().get_fmu_state)(s.component, &mut st);
                    let b = (fns().set_fmu_state)(s.component, st);
                    (fns().free_fmu_state)(s.component, &mut st);
                    a.max(b)
                }
            }
            13 => {
                let order = rng.below(3) as c_int;
                let v = rng.value();
                // SAFETY: one element each.
                unsafe { (fns().set_real_input_derivatives)(s.component, &vr, 1, &order, &v) }
            }
            14 => {
                let mut v = 0.0;
                let kind = rng.below(5) as c_int;
                // SAFETY: writable value.
                unsafe { (fns().get_real_status)(s.component, kind, &mut v) }
            }
            _ => {
                // Replace the instance now and then: free and instantiate anew.
                slaves[i] = slave();
                Fmi2Status::Ok
            }
        };
        assert_ne!(status, Fmi2Status::Fatal, "call {call}: a panic reached the boundary");
        statuses[status as usize] += 1;
    }
    // The sequence exercised both accepted and refused calls.
    assert!(statuses[0] > 1000 && statuses[3] > 1000, "{statuses:?}");
}

/// The instance's time, read through fmi2GetRealStatus where allowed.
fn get_time(s: &Slave) -> f64 {
    let (status, t) = real_status(s, FMI2_LAST_SUCCESSFUL_TIME);
    if status == Fmi2Status::Ok {
        t
    } else {
        0.0
    }
}

/// Issue 10, item 1: a freed state's handle is refused even when the allocator would hand the
/// same memory to the next state, and nothing reads freed memory (valgrind runs this suite).
/// Before the fix the handle was the state's address, so a stale one restored another state.
#[test]
fn a_stale_or_foreign_fmu_state_handle_is_refused() {
    let s = initialized(&[], None);
    advance(&s, 0.0, 0.05, 1e-3);
    let mut stale = save(&s);
    let old = stale;
    // SAFETY: live instance and the state made above; the slot is cleared by the free.
    assert_eq!(unsafe { (fns().free_fmu_state)(s.component, &mut stale) }, Fmi2Status::Ok);
    assert!(stale.is_null());
    // A new state: with handles as addresses this one would often sit where the freed one was.
    advance(&s, 0.05, 0.1, 1e-3);
    let mut live = save(&s);
    assert_ne!(live, old, "a handle is never reused");
    let y1 = get(&s, &["y1"]);
    let mut size = 0usize;
    let mut slot = old;
    // SAFETY: the stale handle is only looked up by the FMU; the slot and size are ours.
    unsafe {
        assert_eq!((fns().set_fmu_state)(s.component, old), Fmi2Status::Error);
        assert!(s.last_message().contains("not a live state"), "{}", s.last_message());
        assert_eq!((fns().serialized_fmu_state_size)(s.component, old, &mut size), Fmi2Status::Error);
        assert_eq!((fns().free_fmu_state)(s.component, &mut slot), Fmi2Status::Error);
        assert_eq!(slot, old, "a refused free leaves the slot alone");
    }
    // A foreign pointer (the address of a local) and a small integer.
    let mut local = 0u64;
    for foreign in [&mut local as *mut u64 as Fmi2FmuState, 8 as Fmi2FmuState] {
        // SAFETY: the foreign values are only looked up.
        assert_eq!(unsafe { (fns().set_fmu_state)(s.component, foreign) }, Fmi2Status::Error);
    }
    assert_eq!(local, 0);
    assert_eq!(get(&s, &["y1"]), y1, "refused calls changed nothing");
    // SAFETY: the live state made above.
    unsafe {
        assert_eq!((fns().set_fmu_state)(s.component, live), Fmi2Status::Ok);
        assert_eq!((fns().free_fmu_state)(s.component, &mut live), Fmi2Status::Ok);
    }
    // Another instance cannot free this instance's state.
    let other = initialized(&[], None);
    let mut mine = save(&s);
    // SAFETY: a live state of `s`, offered to `other`.
    assert_eq!(unsafe { (fns().free_fmu_state)(other.component, &mut mine) }, Fmi2Status::Error);
    // SAFETY: the same state, freed by its own instance.
    assert_eq!(unsafe { (fns().free_fmu_state)(s.component, &mut mine) }, Fmi2Status::Ok);
}

/// Issue 10, item 2: fmi2DeSerializeFMUstate with a non-NULL `*FMUstate`. A live state of this
/// instance is re-used (FMI 2.0.4 section 2.1.8: the importer may hand one back); anything else
/// is never dereferenced (before the fix, garbage there crashed the host): a new state is made.
#[test]
fn deserializing_into_a_garbage_slot_allocates_a_new_state() {
    let s = initialized(&[], None);
    advance(&s, 0.0, 0.05, 1e-3);
    let bytes = s.serialized_state().unwrap();
    for garbage in [0xdead_beef_usize as Fmi2FmuState, usize::MAX as Fmi2FmuState, 16 as Fmi2FmuState] {
        let mut slot = garbage;
        // SAFETY: our bytes; the slot holds garbage, which the FMU must not follow.
        let status =
            unsafe { (fns().deserialize_fmu_state)(s.component, bytes.as_ptr().cast(), bytes.len(), &mut slot) };
        assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
        assert_ne!(slot, garbage);
        // SAFETY: the new state.
        unsafe {
            assert_eq!((fns().set_fmu_state)(s.component, slot), Fmi2Status::Ok);
            assert_eq!((fns().free_fmu_state)(s.component, &mut slot), Fmi2Status::Ok);
        }
    }
    // Re-use: the live state handed in is overwritten in place, its handle kept.
    let mut reused = save(&s);
    let handle = reused;
    // SAFETY: our bytes and a live state of this instance.
    unsafe {
        let status = (fns().deserialize_fmu_state)(s.component, bytes.as_ptr().cast(), bytes.len(), &mut reused);
        assert_eq!(status, Fmi2Status::Ok);
        assert_eq!(reused, handle);
        assert_eq!((fns().free_fmu_state)(s.component, &mut reused), Fmi2Status::Ok);
    }
}
