//! No heap allocation in a step: a counting global allocator watches the stepper and the FMI
//! instance's fmi2DoStep path (the same code the shared library runs) over many steps.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use vibtable::instance::{Api, Instance};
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
    sim.advance_to(0.01).unwrap();
    let n = allocations_during(|| {
        for k in 2..=1000 {
            sim.advance_to(k as f64 * 1e-3).unwrap();
        }
    });
    assert!(sim.integrator.stats.accepted_steps > 900);
    assert_eq!(n, 0, "{n} allocations in {} steps", sim.integrator.stats.accepted_steps);

    let mut inst = Instance::new("alloc".into(), Api::Fmi2, None, false, false);
    assert!(inst.enter_initialization_mode().is_ok() && inst.exit_initialization_mode().is_ok());
    let omega0 = vibtable::instance::variables::by_name("omega0").unwrap().vr;
    let y1 = vibtable::instance::variables::by_name("y1_ddot").unwrap().vr;
    let mut out = [0.0];
    let n = allocations_during(|| {
        for k in 0..1000 {
            assert!(inst.do_step(k as f64 * 1e-3, 1e-3).is_ok());
            // An input set each step and an output read, as a coupled master does.
            assert!(inst.set_real(&[omega0], &[314.0 - (k % 2) as f64]).is_ok());
            assert!(inst.get_real(&[y1], &mut out).is_ok());
        }
    });
    assert_eq!(n, 0, "{n} allocations in 1000 fmi2DoStep / SetReal / GetReal rounds");
}
