//! The stepper's own work, without the FMI layer: the table's start-up integrated by
//! `Simulation` with steps landing on every communication point, as a Co-Simulation master drives
//! it. Prints the run's steps and f evaluations, its wall time (best of the repeats) and a
//! fingerprint of the trajectory (the bits of every state at every communication point, FNV-1a),
//! so that a change meant to keep the arithmetic as it was can show it did.
//!
//! With `replay`, after the runs it evaluates the model's f and Jacobian as many times as the
//! last run did, on the run's states at its communication points: scripts/step_instructions.sh
//! counts instructions with and without the replay under callgrind, which splits a step into the
//! model's work (f and its Jacobian) and the stepper's own (stage sums, solves, error control).
//!
//!     cargo run --release --example step_cost -- [rodas5p|auto] [STOP] [TOLERANCE] [REPEATS] [replay]
#![allow(clippy::disallowed_methods)] // host side: timing and printing

use std::hint::black_box;
use std::time::Instant;
use vibtable::model::{Inputs, State, VibrationTable};
use vibtable::simulation::{Simulation, SolverSettings};

/// Communication step of the run (fmusim_peer's output interval).
const STEP: f64 = 0.01;

fn run(auto: bool, stop: f64, tolerance: f64) -> (Simulation, u64, Vec<State>) {
    let settings = SolverSettings { tolerance, auto, ..SolverSettings::default() };
    let mut sim = Simulation::new(VibrationTable::default(), Inputs::default(), &settings, 0.0, State::zeros());
    let mut fingerprint: u64 = 0xcbf2_9ce4_8422_2325;
    let n = (stop / STEP).round() as usize;
    let mut states = Vec::with_capacity(n);
    for k in 1..=n {
        sim.run_to(k as f64 * STEP).expect("the start-up integrates");
        states.push(*sim.state());
        for v in sim.state().iter() {
            for byte in v.to_bits().to_le_bytes() {
                fingerprint = (fingerprint ^ byte as u64).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    (sim, fingerprint, states)
}

/// The model's work of a run: `f` evaluations of f and `jacobians` of the Jacobian (given f, as
/// the stepper asks for it), over the run's states in turn.
fn replay(sim: &Simulation, states: &[State], f: u64, jacobians: u64) -> f64 {
    let mut sink = 0.0;
    let mut fs = Vec::with_capacity(states.len());
    for i in 0..f as usize {
        let y = black_box(&states[i % states.len()]);
        let d = sim.model.derivatives(y, &sim.inputs);
        sink += d[8];
        if fs.len() < states.len() {
            fs.push(d);
        }
    }
    for i in 0..jacobians as usize {
        let k = i % fs.len();
        sink += sim.model.jacobian_with(black_box(&states[k]), &sim.inputs, Some(&fs[k]))[(8, 8)];
    }
    sink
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
    let with_replay = args.get(4).is_some_and(|s| s == "replay");
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeats {
        let start = Instant::now();
        let result = run(black_box(auto), black_box(stop), black_box(tolerance));
        best = best.min(start.elapsed().as_secs_f64());
        last = Some(result);
    }
    let (sim, fingerprint, states) = last.expect("at least one run");
    let stats = vibtable::solver::Stepper::stepping(&sim.integrator).stats;
    if with_replay {
        // Fewer f evaluations than states in a replay would leave Jacobians without their f.
        assert!(stats.rhs_evaluations as usize >= states.len() || stats.jacobian_evaluations == 0);
        black_box(replay(&sim, &states, stats.rhs_evaluations, stats.jacobian_evaluations));
    }
    println!(
        "{} {stop} s at {tolerance:e}, landing every {STEP} s: {} steps ({} rejected), {} f, {} Jacobians, \
         {} switches; {:.3} ms (best of {repeats}); fingerprint {fingerprint:016x}",
        if auto { "auto" } else { "rodas5p" },
        stats.accepted_steps,
        stats.rejected_steps,
        stats.rhs_evaluations,
        stats.jacobian_evaluations,
        sim.integrator.switch().map_or(0, |s| s.switches),
        best * 1e3,
    );
}
