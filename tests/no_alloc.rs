//! No heap allocation in a step: a counting global allocator watches the stepper, and the
//! exported C functions a Co-Simulation master calls between steps (fmi2DoStep / fmi3DoStep,
//! SetReal / SetFloat64 of an input, GetReal / GetFloat64 of an output, logging off), called
//! through their C signatures from the crate linked into this test (the shared library is the
//! same code; loaded with dlopen its allocations would bypass this allocator).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use vibtable::fmi2::functions as fmi2;
use vibtable::fmi2::types::{Fmi2CallbackFunctions, Fmi2Status, FMI2_COSIMULATION};
use vibtable::fmi3::functions as fmi3;
use vibtable::fmi3::types::FMI3_FALSE;
use vibtable::instance::Status;
use vibtable::model::{Inputs, State, VibrationTable};
use vibtable::simulation::{Simulation, SolverSettings};

struct Counting;

thread_local! {
    // Per thread, so that the test harness's own threads (output capture, timers) do not count;
    // const-initialised, so reading it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same layout contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr came from System.alloc with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by this thread while `f` runs.
fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn stepping_allocates_nothing() {
    let mut sim =
        Simulation::new(VibrationTable::default(), Inputs::default(), &SolverSettings::default(), 0.0, State::zeros());
    sim.run_to(0.01).unwrap();
    let n = allocations_during(|| {
        for k in 2..=1000 {
            sim.run_to(k as f64 * 1e-3).unwrap();
        }
    });
    assert!(vibtable::solver::Stepper::stepping(&sim.integrator).stats.accepted_steps > 900);
    assert_eq!(
        n,
        0,
        "{n} allocations in {} steps",
        vibtable::solver::Stepper::stepping(&sim.integrator).stats.accepted_steps
    );
}

fn vr(name: &str) -> u32 {
    vibtable::table::variables::by_name(name).unwrap().vr
}

/// 1000 rounds of DoStep, SetReal of omega0 (alternating, so that the input jumps) and GetReal
/// of y1_ddot through the FMI 2.0 functions, for solver_method `method`.
#[test]
fn fmi2_do_step_set_real_get_real_allocate_nothing() {
    for method in [0, 3] {
        let guid = std::ffi::CString::new(vibtable::table::variables::guid()).unwrap();
        let callbacks = Fmi2CallbackFunctions::none();
        // SAFETY: valid C strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2::fmi2Instantiate(
                c"alloc".as_ptr(),
                FMI2_COSIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        // SAFETY: c is a live instance; the arrays hold one element each.
        unsafe {
            assert_eq!(fmi2::fmi2SetInteger(c, &vr("solver_method"), 1, &method), Fmi2Status::Ok);
        }
        assert_eq!(fmi2::fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2::fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        let (omega0, y1) = (vr("omega0"), vr("y1_ddot"));
        let mut out = 0.0;
        let n = allocations_during(|| {
            for k in 0..1000 {
                assert_eq!(fmi2::fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1), Fmi2Status::Ok);
                let value = 314.0 - (k % 2) as f64;
                // SAFETY: one-element arrays.
                unsafe {
                    assert_eq!(fmi2::fmi2SetReal(c, &omega0, 1, &value), Fmi2Status::Ok);
                    assert_eq!(fmi2::fmi2GetReal(c, &y1, 1, &mut out), Fmi2Status::Ok);
                }
            }
        });
        fmi2::fmi2FreeInstance(c);
        assert!(out.is_finite());
        assert_eq!(n, 0, "solver_method {method}: {n} allocations in 1000 fmi2DoStep / SetReal / GetReal rounds");
    }
}

/// The same through the FMI 3.0 functions (DoStep, SetFloat64, GetFloat64).
#[test]
fn fmi3_do_step_set_float64_get_float64_allocate_nothing() {
    for method in [0, 3] {
        let token = std::ffi::CString::new(vibtable::table::variables::guid()).unwrap();
        // SAFETY: valid C strings; no callbacks.
        let c = unsafe {
            fmi3::fmi3InstantiateCoSimulation(
                c"alloc".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                FMI3_FALSE,
                FMI3_FALSE,
                FMI3_FALSE,
                FMI3_FALSE,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                std::ptr::null(),
            )
        };
        assert!(!c.is_null());
        // SAFETY: c is a live instance; the arrays hold one element each.
        unsafe {
            assert_eq!(fmi3::fmi3SetInt32(c, &vr("solver_method"), 1, &method, 1), Status::Ok);
        }
        assert_eq!(fmi3::fmi3EnterInitializationMode(c, FMI3_FALSE, 0.0, 0.0, FMI3_FALSE, 0.0), Status::Ok);
        assert_eq!(fmi3::fmi3ExitInitializationMode(c), Status::Ok);
        let (omega0, y1) = (vr("omega0"), vr("y1_ddot"));
        let (mut out, mut flags, mut last) = (0.0, [0u8; 3], 0.0);
        let n = allocations_during(|| {
            for k in 0..1000 {
                // SAFETY: valid out-pointers and one-element arrays.
                unsafe {
                    let [a, b, e] = &mut flags;
                    let status = fmi3::fmi3DoStep(c, k as f64 * 1e-3, 1e-3, 1, a, b, e, &mut last);
                    assert_eq!(status, Status::Ok);
                    let value = 314.0 - (k % 2) as f64;
                    assert_eq!(fmi3::fmi3SetFloat64(c, &omega0, 1, &value, 1), Status::Ok);
                    assert_eq!(fmi3::fmi3GetFloat64(c, &y1, 1, &mut out, 1), Status::Ok);
                }
            }
        });
        fmi3::fmi3FreeInstance(c);
        assert!(out.is_finite());
        assert_eq!(n, 0, "solver_method {method}: {n} allocations in 1000 fmi3DoStep / SetFloat64 / GetFloat64 rounds");
    }
}
