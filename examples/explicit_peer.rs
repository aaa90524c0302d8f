//! `auto` (solver_method 3: DOP853 with stiffness switching to Rodas5P) against the best explicit
//! Rust integrator on the same f (issue 21): the `ode_solvers` crate's `Dop853`, and our default
//! Rodas5P, all in this process on `VibrationTable::derivatives` (no FMI in between).
//!
//! Each run produces the state on the output grid (every 0.01 s) from its dense output, the
//! steps being the method's own (ours: `Rosenbrock::advance` past the grid points, interpolated,
//! as `interpolate_communication_points` does in the FMU). Error = the largest deviation of y1
//! over the whole grid from a reference, relative to y1's amplitude; the reference is Rodas5P at
//! tolerance 1e-12 landing on every grid point (a third method beside the two explicit ones).
//! CPU time is the best of REPEATS. At errors 1e-6 and 1e-8 the time of each method is
//! interpolated in log-log between the two tolerances that bracket it, and the ratio
//! Dop853's time / auto's time printed (above 1: auto is faster).
//!
//!     cargo run --release --example explicit_peer [-- --quick]
//!
//! (`--quick`: the 2 s run only.) `ode_solvers` is a dev-dependency of x86_64 Linux, the benchmark
//! host (Cargo.toml says why): the FMU does not contain it.
//!
//! Then two stiff parameter sets, where `auto` must hand over to Rodas5P and cost at most 1.15 x
//! Rodas5P's time at equal error: a rotor time constant T_D = 2 us (the paper's 7.2 ms; the
//! critical slip 1/(omega_nom T_D) with it), and isolators 10^4 times as damped (mux, muy);
//! 0.5 s from rest, the same error measure.
#![allow(clippy::disallowed_methods)] // host side: figures with the platform's functions

use ode_solvers::{Dop853, System};
use std::time::Instant;
use vibtable::model::{idx, Inputs, State, VibrationTable, N_STATES};
use vibtable::simulation::{absolute_tolerances, tolerances, Plant, NOMINALS};
use vibtable::solver::{tableau, Auto, Goal, Integrator, Rosenbrock, Stepper};

type OState = ode_solvers::SVector<f64, N_STATES>;

const DT: f64 = 0.01;
const REPEATS: usize = 3;
const TARGETS: [f64; 2] = [1e-6, 1e-8];

/// The model in the FMU's scaled variables z_i = y_i / nominal_i: `ode_solvers` takes one scalar
/// rtol and atol, so with rtol = 0 and atol = tol on z every component gets our absolute weight
/// tol * nominal_i, and the ever-growing shaft angle is controlled absolutely as in the FMU (a
/// relative tolerance on it would let its absolute error grow with the angle, and with it the
/// phase of every vibration). The scaling costs 24 multiplications per f.
struct Table<'a> {
    model: &'a VibrationTable,
    inputs: Inputs,
}

impl System<f64, OState> for Table<'_> {
    fn system(&self, _t: f64, z: &OState, dz: &mut OState) {
        let y = State::from_iterator(z.iter().zip(NOMINALS).map(|(z, n)| z * n));
        let d = self.model.derivatives(&y, &self.inputs);
        for ((o, d), n) in dz.iter_mut().zip(d.iter()).zip(NOMINALS) {
            *o = d / n;
        }
    }
}

struct Run {
    y1: Vec<f64>,
    seconds: f64,
    f_evals: u64,
    steps: u64,
    /// auto's hand-overs between DOP853 and Rodas5P (0 for the others).
    switches: u64,
}

/// Our integrator on the grid: `auto` or plain Rodas5P, natural steps, dense output at the grid.
fn ours(model: &VibrationTable, tol: f64, span: f64, auto: bool, land: bool) -> Run {
    let plant = Plant { model, inputs: Inputs::default(), rates: [0.0; vibtable::model::N_INPUTS], t_ref: 0.0 };
    let n = (span / DT).round() as usize;
    let mut best: Option<Run> = None;
    for _ in 0..REPEATS {
        // The weights the FMU gives each method (vibtable::simulation::Simulation::new).
        let weights = if auto { absolute_tolerances(tol) } else { tolerances(tol) };
        let rosenbrock = Rosenbrock::new(&tableau::RODAS5P, weights, 0.0, State::zeros());
        let mut integ = if auto { Integrator::Auto(Auto::new(rosenbrock)) } else { Integrator::Rosenbrock(rosenbrock) };
        let mut y1 = Vec::with_capacity(n + 1);
        y1.push(0.0);
        let start = Instant::now();
        for k in 1..=n {
            let t = k as f64 * DT;
            let land_at = if land { t } else { f64::INFINITY };
            integ.advance(&plant, Goal { t_end: t, land_at, dense_output: !land }).expect("integrates");
            let st = integ.stepping();
            let y = match (&st.dense, st.t > t) {
                (Some(d), true) => d.value(t),
                _ => st.y,
            };
            y1.push(y[idx::Y1]);
        }
        let seconds = start.elapsed().as_secs_f64();
        let run = Run {
            y1,
            seconds,
            f_evals: integ.stepping().stats.rhs_evaluations,
            steps: integ.stepping().stats.accepted_steps,
            switches: integ.switch().map_or(0, |s| s.switches),
        };
        if best.as_ref().is_none_or(|b| run.seconds < b.seconds) {
            best = Some(run);
        }
    }
    best.unwrap()
}

/// ode_solvers' Dop853 with its dense output on the grid, on the scaled variables (see [`Table`]):
/// rtol = 0, atol = tol; dop853.f's other defaults, no step limit. It integrates two output
/// intervals past the span and the grid is cut there: ode_solvers 0.6 fills the output point at
/// x_end itself from a step that does not contain it (off by about half the amplitude here).
fn dop853(model: &VibrationTable, tol: f64, span: f64) -> Run {
    let mut best: Option<Run> = None;
    for _ in 0..REPEATS {
        let system = Table { model, inputs: Inputs::default() };
        let mut stepper = Dop853::from_param(
            system,
            0.0,
            span + 2.0 * DT,
            DT,
            OState::zeros(),
            0.0,
            tol,
            0.9,
            0.0,
            0.333,
            6.0,
            span + 2.0 * DT,
            0.0,
            u32::MAX,
            1000,
            ode_solvers::dop_shared::OutputType::Dense,
        );
        let start = Instant::now();
        let stats = stepper.integrate().expect("Dop853 integrates");
        let seconds = start.elapsed().as_secs_f64();
        let n = (span / DT).round() as usize;
        let y1 = stepper.y_out().iter().take(n + 1).map(|z| z[idx::Y1] * NOMINALS[idx::Y1]).collect();
        let run = Run { y1, seconds, f_evals: stats.num_eval as u64, steps: stats.accepted_steps as u64, switches: 0 };
        if best.as_ref().is_none_or(|b| run.seconds < b.seconds) {
            best = Some(run);
        }
    }
    best.unwrap()
}

fn error(y1: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(y1.len(), reference.len(), "grids differ");
    let amplitude = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    y1.iter().zip(reference).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / amplitude
}

/// Time at error `target` by log-log interpolation between the bracketing points.
fn time_at(points: &[(f64, f64)], target: f64) -> Option<f64> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    sorted.windows(2).find(|w| w[0].0 <= target && target <= w[1].0 && w[0].0 > 0.0).map(|w| {
        let s = (target.ln() - w[0].0.ln()) / (w[1].0.ln() - w[0].0.ln());
        (w[0].1.ln() + s * (w[1].1.ln() - w[0].1.ln())).exp()
    })
}

/// `auto` against Rodas5P on a stiff parameter set: (auto's time / Rodas5P's) at equal error.
fn stiff_case(name: &str, model: &VibrationTable, span: f64) {
    let reference = ours(model, 1e-11, span, false, true).y1;
    println!(
        "
{name}: {span} s from rest, output every {DT} s"
    );
    println!("  {:<34} {:>7} {:>9} {:>10} {:>10} {:>9}", "method", "tol", "steps", "f evals", "ms", "error");
    let tols = [1e-5, 1e-6, 1e-7, 1e-8];
    let mut curves = vec![];
    for (auto, label) in [(true, "ours: auto (DOP853 / Rodas5P)"), (false, "ours: Rodas5P (default)")] {
        let mut points = vec![];
        for tol in tols {
            let run = ours(model, tol, span, auto, false);
            let err = error(&run.y1, &reference);
            println!(
                "  {label:<34} {tol:>7.0e} {:>9} {:>10} {:>10.3} {err:>9.2e} {:>9}",
                run.steps,
                run.f_evals,
                run.seconds * 1e3,
                run.switches
            );
            points.push((err, run.seconds));
        }
        curves.push(points);
    }
    for target in [1e-5, 1e-6] {
        match (time_at(&curves[0], target), time_at(&curves[1], target)) {
            (Some(a), Some(r)) => println!(
                "  at error {target:.0e}: auto {:.3} ms, Rodas5P {:.3} ms: auto / Rodas5P = {:.2}",
                a * 1e3,
                r * 1e3,
                a / r
            ),
            _ => println!("  at error {target:.0e}: not bracketed by both methods' runs"),
        }
    }
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let model = VibrationTable::default();
    let mut stiff_motor = VibrationTable::default();
    stiff_motor.update_params(|p| {
        p.T_D = 2e-6;
        p.s_k = 1.0 / (p.omega_nom * p.T_D);
    });
    stiff_case("stiff motor (T_D = 2 us)", &stiff_motor, 0.5);
    let mut damped = VibrationTable::default();
    damped.update_params(|p| {
        p.mux *= 1e4;
        p.muy *= 1e4;
    });
    stiff_case("heavily damped isolators (mux, muy x 1e4)", &damped, 0.5);
    let spans: &[f64] = if quick { &[2.0] } else { &[2.0, 100.0] };
    for &span in spans {
        let reference = ours(&model, 1e-12, span, false, true).y1;
        println!("\n{span} s from rest, output every {DT} s; error = max |y1 - y1_ref| / max |y1_ref|");
        println!("  {:<34} {:>7} {:>9} {:>10} {:>10} {:>9}", "method", "tol", "steps", "f evals", "ms", "error");
        let methods: [(&str, &[f64]); 3] = [
            ("ours: auto (DOP853 / Rodas5P)", &[1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]),
            ("ode_solvers 0.6 Dop853", &[1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]),
            ("ours: Rodas5P (default)", &[1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]),
        ];
        let mut curves = vec![];
        for (m, (name, tols)) in methods.iter().enumerate() {
            let mut points = vec![];
            for &tol in *tols {
                let run = match m {
                    0 => ours(&model, tol, span, true, false),
                    1 => dop853(&model, tol, span),
                    _ => ours(&model, tol, span, false, false),
                };
                let err = error(&run.y1, &reference);
                println!(
                    "  {name:<34} {tol:>7.0e} {:>9} {:>10} {:>10.3} {err:>9.2e}",
                    run.steps,
                    run.f_evals,
                    run.seconds * 1e3
                );
                points.push((err, run.seconds));
            }
            curves.push(points);
        }
        for target in TARGETS {
            let t: Vec<Option<f64>> = curves.iter().map(|c| time_at(c, target)).collect();
            match (t[0], t[1], t[2]) {
                (Some(auto), Some(dop), rodas) => println!(
                    "  at error {target:.0e}: auto {:.3} ms, Dop853 {:.3} ms, Rodas5P {}: Dop853 / auto = {:.2}",
                    auto * 1e3,
                    dop * 1e3,
                    rodas.map_or("-".to_string(), |r| format!("{:.3} ms", r * 1e3)),
                    dop / auto
                ),
                _ => println!("  at error {target:.0e}: not bracketed by every method's runs"),
            }
        }
    }
}
