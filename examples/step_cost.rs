//! The stepper's own work, without the FMI layer: the table's start-up integrated by
//! `Simulation` with steps landing on every communication point, as a Co-Simulation master drives
//! it. Prints the run's steps and f evaluations, its wall time (best of the repeats) and a
//! fingerprint of the trajectory (the bits of every state at every communication point, FNV-1a),
//! so that a change meant to keep the arithmetic as it was can show it did.
//!
//! scripts/step_instructions.sh runs it under callgrind and splits the instructions into the
//! model's (f and its Jacobian) and the stepper's own (stage sums, solves, error control).
//!
//!     cargo run --release --example step_cost -- [rodas5p|auto] [STOP] [TOLERANCE] [REPEATS]
#![allow(clippy::disallowed_methods)] // host side: timing and printing

use std::hint::black_box;
use std::time::Instant;
use vibtable::model::{Inputs, State, VibrationTable};
use vibtable::simulation::{Simulation, SolverSettings};

/// Communication step of the run (fmusim_peer's output interval).
const STEP: f64 = 0.01;

fn run(auto: bool, stop: f64, tolerance: f64) -> (Simulation, u64) {
    let settings = SolverSettings { tolerance, auto, ..SolverSettings::default() };
    let mut sim = Simulation::new(VibrationTable::default(), Inputs::default(), &settings, 0.0, State::zeros());
    let mut fingerprint: u64 = 0xcbf2_9ce4_8422_2325;
    let n = (stop / STEP).round() as usize;
    for k in 1..=n {
        sim.advance_to(k as f64 * STEP).expect("the start-up integrates");
        for v in sim.state().iter() {
            for byte in v.to_bits().to_le_bytes() {
                fingerprint = (fingerprint ^ byte as u64).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    (sim, fingerprint)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let auto = match args.first().map(String::as_str) {
        None | Some("rodas5p") => false,
        Some("auto") => true,
        Some(other) => panic!("method {other}: rodas5p or auto"),
    };
    let stop: f64 = args.get(1).map_or(2.0, |s| s.parse().expect("STOP in seconds"));
    let tolerance: f64 = args.get(2).map_or(1e-6, |s| s.parse().expect("TOLERANCE"));
    let repeats: usize = args.get(3).map_or(1, |s| s.parse().expect("REPEATS"));
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeats {
        let start = Instant::now();
        let result = run(black_box(auto), black_box(stop), black_box(tolerance));
        best = best.min(start.elapsed().as_secs_f64());
        last = Some(result);
    }
    let (sim, fingerprint) = last.expect("at least one run");
    let stats = sim.integrator.stats;
    println!(
        "{} {stop} s at {tolerance:e}, landing every {STEP} s: {} steps ({} rejected), {} f, {} Jacobians, \
         {} switches; {:.3} ms (best of {repeats}); fingerprint {fingerprint:016x}",
        if auto { "auto" } else { "rodas5p" },
        stats.accepted_steps,
        stats.rejected_steps,
        stats.rhs_evaluations,
        stats.jacobian_evaluations,
        sim.integrator.switches,
        best * 1e3,
    );
}
