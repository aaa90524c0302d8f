//! Work-precision against SUNDIALS CVODE in the same process, with no FMI and no Python in
//! between: CVODE (BDF, dense direct linear solver) integrates the model function of this crate
//! (`VibrationTable::derivatives`), once with its difference-quotient Jacobian and once with our
//! exact Jacobian (`VibrationTable::jacobian`); ours is the Co-Simulation stepper of the shipped
//! library through the C API. Tolerances 1e-4 ... 1e-10, each
//! method with rtol = tol and atol = tol * the FMU's state nominals.
//!
//! Error: over the whole trajectory, as a host sees it (issue 21): every method gives y1 on the
//! output grid of 0.01 s (CVODE: one CVode call per output point, as fmusim does; ours: one
//! fmi2DoStep per output point), and the error is the largest deviation of y1 on that grid from a
//! reference of a different method, relative to y1's amplitude: classical RK4 with fixed steps h
//! and h/2 on the same model function, Richardson-extrapolated point by point (its own error is
//! printed: the largest h, h/2 difference / 15). Runs: the 2 s start-up from rest, and 100 s of operation. The ratio CVODE time / our
//! time is interpolated at equal error in log-log. Then a profile of our step (f, Jacobian, W
//! factorisation, solves, the rest) from timing each part over the states of a real run.
//!
//!     bash scripts/setup_system.sh      # SUNDIALS' CVODE runtime library (Debian packages)
//!     cargo build --release --lib && cargo run --release --example cvode_peer [-- --quick | --profile]
//!
//! (`--quick`: the 2 s run only, one timing each; `--profile`: only the profile of our step.)
//! The full run writes benchmarks/cvode_peer.csv; python/benchmarks/plot_cvode_peer.py draws it.
//!
//! CVODE is loaded at run time (libloading): $CVODE_LIB if set, else the CVODE fmusim uses
//! (SUNDIALS 7.3.0, static, Release -O3, error checks off) linked into
//! target/sundials-7.3/libsundials_cvode.so by `bash scripts/cvode_from_fmusim.sh` if that is
//! there, else Debian's libsundials-cvode6 (SUNDIALS 6.4.1), which takes the very same steps about
//! 3 times slower (its build, not its method: the step, f and Jacobian counts and the errors are
//! equal). Each library also carries the serial N_Vector, the dense SUNMatrix and the dense
//! linear solver. The dozen C functions are declared here from the SUNDIALS 6 headers
//! (cvode/cvode.h, cvode/cvode_ls.h, sundials/sundials_context.h, nvector/nvector_serial.h,
//! sunmatrix/sunmatrix_dense.h, sunlinsol/sunlinsol_dense.h; sunindextype = int64_t there); the
//! one that changed in SUNDIALS 7, SUNContext_Create, takes a communicator first (`void *` in 6,
//! `SUNComm`, an int without MPI, in 7), and both take the zero passed here as "none".
#![allow(clippy::disallowed_methods)] // host side: references and figures with the platform's functions; the FMU uses vibtable::math

#[allow(dead_code)]
#[path = "../build_fmu/importer.rs"]
mod importer;
#[allow(dead_code)]
#[path = "../tests/common/importer_extra.rs"]
mod importer_extra;

use importer::{Library, Slave};
use importer_extra::built_library_near;
use libloading::Library as Dl;
use std::ffi::{c_int, c_long, c_void};
use std::hint::black_box;
use std::time::Instant;
use vibtable::fmi2::types::Fmi2Status;
use vibtable::model::{idx, Inputs, Jacobian, State, VibrationTable, N_STATES};
use vibtable::simulation::{tolerances, Plant, SolverSettings, NOMINALS};
use vibtable::solver::{Factorisation, FullLu, Goal, OdeSystem, Rosenbrock, SecondOrder, Stepper};
use vibtable::table::variables::{by_name, guid};

/// The output grid every method answers on.
const DT: f64 = 0.01;
const TOLERANCES: [f64; 7] = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
const TARGET_ERROR: f64 = 1e-6;

type Ptr = *mut c_void;
type RhsFn = extern "C" fn(f64, Ptr, Ptr, Ptr) -> c_int;
type JacFn = extern "C" fn(f64, Ptr, Ptr, Ptr, Ptr, Ptr, Ptr, Ptr) -> c_int;

/// The CVODE functions this benchmark calls (SUNDIALS 6.4 signatures).
struct Cvode {
    _lib: Dl,
    /// The library loaded and its SUNDIALS version, for the output.
    pub origin: String,
    context_create: unsafe extern "C" fn(Ptr, *mut Ptr) -> c_int,
    context_free: unsafe extern "C" fn(*mut Ptr) -> c_int,
    new_serial: unsafe extern "C" fn(i64, Ptr) -> Ptr,
    array: unsafe extern "C" fn(Ptr) -> *mut f64,
    destroy: unsafe extern "C" fn(Ptr),
    dense_matrix: unsafe extern "C" fn(i64, i64, Ptr) -> Ptr,
    matrix_data: unsafe extern "C" fn(Ptr) -> *mut f64,
    matrix_destroy: unsafe extern "C" fn(Ptr),
    dense_solver: unsafe extern "C" fn(Ptr, Ptr, Ptr) -> Ptr,
    solver_free: unsafe extern "C" fn(Ptr) -> c_int,
    create: unsafe extern "C" fn(c_int, Ptr) -> Ptr,
    init: unsafe extern "C" fn(Ptr, RhsFn, f64, Ptr) -> c_int,
    sv_tolerances: unsafe extern "C" fn(Ptr, f64, Ptr) -> c_int,
    set_user_data: unsafe extern "C" fn(Ptr, Ptr) -> c_int,
    set_max_steps: unsafe extern "C" fn(Ptr, c_long) -> c_int,
    set_linear_solver: unsafe extern "C" fn(Ptr, Ptr, Ptr) -> c_int,
    set_jac: unsafe extern "C" fn(Ptr, Option<JacFn>) -> c_int,
    solve: unsafe extern "C" fn(Ptr, f64, Ptr, *mut f64, c_int) -> c_int,
    num_steps: unsafe extern "C" fn(Ptr, *mut c_long) -> c_int,
    num_rhs: unsafe extern "C" fn(Ptr, *mut c_long) -> c_int,
    num_lin_rhs: unsafe extern "C" fn(Ptr, *mut c_long) -> c_int,
    num_jac: unsafe extern "C" fn(Ptr, *mut c_long) -> c_int,
    free: unsafe extern "C" fn(*mut Ptr),
}

const CV_BDF: c_int = 2;
const CV_NORMAL: c_int = 1;

impl Cvode {
    fn load() -> Result<Cvode, String> {
        let fmusims = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/sundials-7.3/libsundials_cvode.so");
        let name = std::env::var("CVODE_LIB").unwrap_or_else(|_| {
            if fmusims.is_file() {
                fmusims.display().to_string()
            } else {
                "libsundials_cvode.so.6".into()
            }
        });
        // SAFETY: loading a system library whose initialisers are plain C.
        let lib = unsafe { Dl::new(&name) }
            .map_err(|e| format!("{name}: {e}; install it with `bash scripts/setup_system.sh`"))?;
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the symbol has the C signature declared in the struct (SUNDIALS 6.4).
                *unsafe { lib.get(concat!($name, "\0").as_bytes()) }.map_err(|e| format!("{}: {e}", $name))?
            };
        }
        Ok(Cvode {
            context_create: sym!("SUNContext_Create"),
            context_free: sym!("SUNContext_Free"),
            new_serial: sym!("N_VNew_Serial"),
            array: sym!("N_VGetArrayPointer"),
            destroy: sym!("N_VDestroy"),
            dense_matrix: sym!("SUNDenseMatrix"),
            matrix_data: sym!("SUNDenseMatrix_Data"),
            matrix_destroy: sym!("SUNMatDestroy"),
            dense_solver: sym!("SUNLinSol_Dense"),
            solver_free: sym!("SUNLinSolFree"),
            create: sym!("CVodeCreate"),
            init: sym!("CVodeInit"),
            sv_tolerances: sym!("CVodeSVtolerances"),
            set_user_data: sym!("CVodeSetUserData"),
            set_max_steps: sym!("CVodeSetMaxNumSteps"),
            set_linear_solver: sym!("CVodeSetLinearSolver"),
            set_jac: sym!("CVodeSetJacFn"),
            solve: sym!("CVode"),
            num_steps: sym!("CVodeGetNumSteps"),
            num_rhs: sym!("CVodeGetNumRhsEvals"),
            num_lin_rhs: sym!("CVodeGetNumLinRhsEvals"),
            num_jac: sym!("CVodeGetNumJacEvals"),
            free: sym!("CVodeFree"),
            origin: {
                let get_version: unsafe extern "C" fn(*mut std::ffi::c_char, c_int) -> c_int =
                    sym!("SUNDIALSGetVersion");
                let mut buf = [0 as std::ffi::c_char; 32];
                // SAFETY: SUNDIALSGetVersion writes a NUL-terminated string of at most len bytes.
                let version = unsafe {
                    get_version(buf.as_mut_ptr(), buf.len() as c_int);
                    std::ffi::CStr::from_ptr(buf.as_ptr()).to_string_lossy().into_owned()
                };
                format!("{name} (SUNDIALS {version})")
            },
            _lib: lib,
        })
    }
}

/// What the callbacks see through CVODE's user-data pointer.
struct UserData<'a> {
    model: &'a VibrationTable,
    inputs: Inputs,
    array: unsafe extern "C" fn(Ptr) -> *mut f64,
    matrix_data: unsafe extern "C" fn(Ptr) -> *mut f64,
}

fn read(array: unsafe extern "C" fn(Ptr) -> *mut f64, v: Ptr) -> State {
    // SAFETY: v is a serial N_Vector of length N_STATES made by this benchmark.
    unsafe { State::from_column_slice(std::slice::from_raw_parts(array(v), N_STATES)) }
}

extern "C" fn rhs(_t: f64, y: Ptr, ydot: Ptr, user: Ptr) -> c_int {
    // SAFETY: user is the UserData passed to CVodeSetUserData, alive for the whole run.
    let u = unsafe { &*(user as *const UserData) };
    let dy = u.model.derivatives(&read(u.array, y), &u.inputs);
    // SAFETY: ydot is a serial N_Vector of length N_STATES.
    unsafe { std::slice::from_raw_parts_mut((u.array)(ydot), N_STATES).copy_from_slice(dy.as_slice()) };
    if dy.iter().all(|v| v.is_finite()) {
        0
    } else {
        1 // recoverable: CVODE retries with a smaller step
    }
}

extern "C" fn jacobian(_t: f64, y: Ptr, _fy: Ptr, jac: Ptr, user: Ptr, _t1: Ptr, _t2: Ptr, _t3: Ptr) -> c_int {
    // SAFETY: as in rhs; jac is a dense N x N SUNMatrix, column-major.
    let u = unsafe { &*(user as *const UserData) };
    let j: Jacobian = u.model.jacobian(&read(u.array, y), &u.inputs);
    unsafe { std::slice::from_raw_parts_mut((u.matrix_data)(jac), N_STATES * N_STATES).copy_from_slice(j.as_slice()) };
    0
}

#[derive(Clone)]
struct Run {
    /// y1 on the output grid, from t = 0.
    y1: Vec<f64>,
    seconds: f64,
    steps: i64,
    f_evals: i64,
    jacobians: i64,
}

/// CVODE BDF with the dense solver from rest over `span` seconds; the best of `repeats` timings.
fn cvode_run(cv: &Cvode, model: &VibrationTable, tol: f64, span: f64, exact_jacobian: bool, repeats: usize) -> Run {
    let mut best: Option<Run> = None;
    for _ in 0..repeats {
        // SAFETY: the SUNDIALS objects are made, used and freed here in the documented order.
        let run = unsafe {
            let mut ctx: Ptr = std::ptr::null_mut();
            assert_eq!((cv.context_create)(std::ptr::null_mut(), &mut ctx), 0);
            let y = (cv.new_serial)(N_STATES as i64, ctx);
            let atol = (cv.new_serial)(N_STATES as i64, ctx);
            std::slice::from_raw_parts_mut((cv.array)(y), N_STATES).fill(0.0);
            for (a, n) in std::slice::from_raw_parts_mut((cv.array)(atol), N_STATES).iter_mut().zip(NOMINALS) {
                *a = tol * n;
            }
            let user = UserData { model, inputs: Inputs::default(), array: cv.array, matrix_data: cv.matrix_data };
            let mem = (cv.create)(CV_BDF, ctx);
            assert!(!mem.is_null());
            assert_eq!((cv.init)(mem, rhs, 0.0, y), 0);
            assert_eq!((cv.sv_tolerances)(mem, tol, atol), 0);
            assert_eq!((cv.set_user_data)(mem, &user as *const UserData as Ptr), 0);
            assert_eq!((cv.set_max_steps)(mem, 100_000_000), 0);
            let a = (cv.dense_matrix)(N_STATES as i64, N_STATES as i64, ctx);
            let ls = (cv.dense_solver)(y, a, ctx);
            assert_eq!((cv.set_linear_solver)(mem, ls, a), 0);
            if exact_jacobian {
                assert_eq!((cv.set_jac)(mem, Some(jacobian)), 0);
            }
            let mut t = 0.0;
            let n = (span / DT).round() as usize;
            let mut y1 = Vec::with_capacity(n + 1);
            y1.push(0.0);
            let start = Instant::now();
            for k in 1..=n {
                let flag = (cv.solve)(mem, k as f64 * DT, y, &mut t, CV_NORMAL);
                assert!(flag >= 0, "CVODE failed with flag {flag} at t = {t}");
                y1.push(*(cv.array)(y).add(idx::Y1));
            }
            let seconds = start.elapsed().as_secs_f64();
            let (mut steps, mut f, mut f_lin, mut jacs) = (0, 0, 0, 0);
            (cv.num_steps)(mem, &mut steps);
            (cv.num_rhs)(mem, &mut f);
            (cv.num_lin_rhs)(mem, &mut f_lin);
            (cv.num_jac)(mem, &mut jacs);
            let mut mem = mem;
            (cv.free)(&mut mem);
            (cv.solver_free)(ls);
            (cv.matrix_destroy)(a);
            (cv.destroy)(y);
            (cv.destroy)(atol);
            (cv.context_free)(&mut ctx);
            // c_long is 32 bits on Windows, 64 here.
            #[allow(clippy::unnecessary_cast)]
            let counts = (steps as i64, (f + f_lin) as i64, jacs as i64);
            Run { y1, seconds, steps: counts.0, f_evals: counts.1, jacobians: counts.2 }
        };
        if best.as_ref().is_none_or(|b| run.seconds < b.seconds) {
            best = Some(run);
        }
    }
    best.unwrap()
}

/// Our Co-Simulation stepper through the shipped library's C API: one fmi2DoStep per output point,
/// y1 read after each (as a host does).
fn our_run(lib: &Library, tol: f64, span: f64, repeats: usize) -> Run {
    let counters: Vec<u32> =
        ["solver_steps", "solver_rhs_evaluations", "solver_jacobians"].iter().map(|n| by_name(n).unwrap().vr).collect();
    let y1_vr = by_name("y1").unwrap().vr;
    let mut best: Option<Run> = None;
    for _ in 0..repeats {
        let s = Slave::instantiate(lib, "bench", guid(), false).expect("instantiate");
        assert_eq!(s.setup_experiment(Some(tol), 0.0, Some(span)), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
        let n = (span / DT).round() as usize;
        let mut y1 = Vec::with_capacity(n + 1);
        y1.push(0.0);
        let mut value = [0.0];
        let start = Instant::now();
        for k in 0..n {
            assert_eq!(s.do_step(k as f64 * DT, DT), Fmi2Status::Ok, "{}", s.last_message());
            assert_eq!(s.get_real(&[y1_vr], &mut value), Fmi2Status::Ok);
            y1.push(value[0]);
        }
        let seconds = start.elapsed().as_secs_f64();
        let mut c = [0; 3];
        assert_eq!(s.get_integer(&counters, &mut c), Fmi2Status::Ok);
        let run = Run { y1, seconds, steps: c[0] as i64, f_evals: c[1] as i64, jacobians: c[2] as i64 };
        if best.as_ref().is_none_or(|b| run.seconds < b.seconds) {
            best = Some(run);
        }
    }
    best.unwrap()
}

/// Classical RK4 with fixed step h over `span` from rest.
fn rk4(model: &VibrationTable, span: f64, h: f64) -> Vec<f64> {
    let inputs = Inputs::default();
    let f = |y: &State| model.derivatives(y, &inputs);
    let n = (span / DT).round() as usize;
    let per_point = (DT / h).round() as usize;
    let mut y = State::zeros();
    let mut y1 = vec![0.0];
    for _ in 0..n {
        for _ in 0..per_point {
            let k1 = f(&y);
            let k2 = f(&(y + k1 * (h / 2.0)));
            let k3 = f(&(y + k2 * (h / 2.0)));
            let k4 = f(&(y + k3 * h));
            y += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        }
        y1.push(y[idx::Y1]);
    }
    y1
}

/// The benchmark's error measure of `y1` against `reference` on the grid (see the module text).
fn error(y1: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(y1.len(), reference.len(), "output grids differ");
    let amplitude = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    y1.iter().zip(reference).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / amplitude
}

/// log-log interpolation of the cost at `target` error over (error, seconds) points; None when
/// the points do not bracket it.
fn cost_at(points: &[(f64, f64)], target: f64) -> Option<f64> {
    let mut p: Vec<(f64, f64)> = points.iter().copied().filter(|(e, _)| *e > 0.0).collect();
    p.sort_by(|a, b| b.0.total_cmp(&a.0));
    p.windows(2).find(|w| w[0].0 >= target && w[1].0 <= target).map(|w| {
        let (e0, t0, e1, t1) = (w[0].0.ln(), w[0].1.ln(), w[1].0.ln(), w[1].1.ln());
        let s = if e1 == e0 { 0.0 } else { (target.ln() - e0) / (e1 - e0) };
        (t0 + s * (t1 - t0)).exp()
    })
}

/// Seconds per call of `work`, the best of 15 rounds of `n` calls.
fn per_call(n: usize, mut work: impl FnMut(usize)) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..15 {
        let start = Instant::now();
        for i in 0..n {
            work(i);
        }
        best = best.min(start.elapsed().as_secs_f64() / n as f64);
    }
    best
}

/// The model without the q' = v structure declared: the stepper factorises the full 12 x 12 W
/// (the step as it was before the Schur complement), for the lever-by-lever comparison.
struct Unstructured<'a>(Plant<'a>);

impl OdeSystem<N_STATES> for Unstructured<'_> {
    type Factorisation = FullLu<N_STATES>;
    fn rhs(&self, t: f64, y: &State) -> State {
        self.0.rhs(t, y)
    }
    fn jacobian(&self, t: f64, y: &State, f: &State) -> (Jacobian, State) {
        self.0.jacobian(t, y, f)
    }
}

/// Seconds of one 2 s start-up of the bare stepper on `sys`, the best of `repeats`.
fn stepper_seconds(sys: &impl OdeSystem<N_STATES>, repeats: usize) -> (f64, u64) {
    let settings = SolverSettings::default();
    let mut best = (f64::INFINITY, 0);
    for _ in 0..repeats {
        let mut integ = Rosenbrock::new(settings.tableau, tolerances(settings.tolerance), 0.0, State::zeros());
        let start = Instant::now();
        // As fmi2DoStep steps without interpolation: no dense output.
        integ.advance(sys, Goal { t_end: 2.0, land_at: 2.0, dense_output: false }).unwrap();
        let t = start.elapsed().as_secs_f64();
        if t < best.0 {
            best = (t, integ.stepping.stats.accepted_steps);
        }
    }
    best
}

/// Time each part of our step over the states of a real 2 s run at tolerance 1e-6.
fn profile(model: &VibrationTable, repeats: usize) {
    let settings = SolverSettings::default();
    let plant = Plant { model, inputs: Inputs::default(), rates: [0.0; vibtable::model::N_INPUTS], t_ref: 0.0 };
    // The states and step sizes of a run, one step per call (advance to just past the current
    // time, landing only on 2 s).
    let mut integ = Rosenbrock::new(settings.tableau, tolerances(settings.tolerance), 0.0, State::zeros());
    integ.stepping.h_next = Some(1e-4);
    let (mut states, mut h) = (vec![], vec![]);
    while integ.stepping.t < 2.0 {
        let t = integ.stepping.t;
        states.push(integ.stepping.y);
        integ.advance(&plant, Goal { t_end: t + 1e-12, land_at: 2.0, dense_output: false }).unwrap();
        h.push(integ.stepping.t - t);
    }
    let steps = states.len();
    let stages = settings.tableau.stages;
    let (total, run_steps) = stepper_seconds(&plant, repeats);
    let (total_plain, _) = stepper_seconds(&Unstructured(Plant { ..plant }), repeats);
    let per_step = total / run_steps as f64;
    let mut sink = 0.0;
    let fs: Vec<State> = states.iter().map(|y| plant.rhs(0.0, y)).collect();
    let t_f = per_call(steps, |i| sink += plant.rhs(0.0, black_box(&states[i]))[8]);
    let t_j = per_call(steps, |i| sink += plant.jacobian(0.0, &states[i], &fs[i]).0[(8, 8)]);
    let t_j_plain = per_call(steps, |i| sink += model.jacobian(&states[i], &Inputs::default())[(8, 8)]);
    let jacs: Vec<Jacobian> = (0..steps).map(|i| plant.jacobian(0.0, &states[i], &fs[i]).0).collect();
    let gamma = settings.tableau.gamma;
    type Schur = SecondOrder<N_STATES, 5, 7>;
    let alpha = |i: usize| 1.0 / (h[i] * gamma);
    let t_lu = per_call(steps, |i| {
        black_box(Schur::new(black_box(&jacs[i]), alpha(i)));
    });
    let t_lu_plain = per_call(steps, |i| {
        black_box(FullLu::new(black_box(&jacs[i]), alpha(i)));
    });
    let schur: Vec<Schur> = (0..steps).map(|i| Schur::new(&jacs[i], alpha(i)).unwrap()).collect();
    let plain: Vec<FullLu<N_STATES>> = (0..steps).map(|i| FullLu::new(&jacs[i], alpha(i)).unwrap()).collect();
    let t_solve = per_call(steps, |i| {
        black_box(schur[i].solve(black_box(&fs[i])));
    });
    let t_solve_plain = per_call(steps, |i| {
        black_box(plain[i].solve(black_box(&fs[i])));
    });
    let f_per_step = 8.0;
    let parts = [
        ("f (8 per step)", f_per_step * t_f),
        ("Jacobian", t_j),
        ("W factorisation (7 x 7 Schur complement)", t_lu),
        ("solves (8 per step)", stages as f64 * t_solve),
    ];
    let rest = per_step - parts.iter().map(|p| p.1).sum::<f64>();
    println!(
        "\nProfile of our step (Rodas5P, tolerance 1e-6, 2 s start-up: {run_steps} steps, {:.3} ms per run):",
        total * 1e3
    );
    println!("  {:<48} {:>9} {:>10} {:>7}", "part", "us/step", "ms/run", "share");
    for (name, t) in parts.iter().copied().chain([("stage sums, error control, dense output (rest)", rest)]) {
        println!("  {:<48} {:>9.3} {:>10.3} {:>6.1}%", name, t * 1e6, t * run_steps as f64 * 1e3, 100.0 * t / per_step);
    }
    println!("  {:<48} {:>9.3} {:>10.3}", "whole step", per_step * 1e6, total * 1e3);
    println!("Levers, one by one (the same states):");
    println!(
        "  W: 12 x 12 LU {:.0} ns -> 7 x 7 Schur complement {:.0} ns; a solve {:.0} ns -> {:.0} ns",
        t_lu_plain * 1e9,
        t_lu * 1e9,
        t_solve_plain * 1e9,
        t_solve * 1e9
    );
    println!(
        "  Jacobian: solving for the accelerations again {:.0} ns -> taking them from f {:.0} ns",
        t_j_plain * 1e9,
        t_j * 1e9
    );
    println!(
        "  whole 2 s run: full W {:.3} ms -> Schur complement {:.3} ms ({:.2} x){}",
        total_plain * 1e3,
        total * 1e3,
        total_plain / total,
        if sink.is_nan() { " " } else { "" }
    );
}

fn main() -> Result<(), String> {
    let quick = std::env::args().any(|a| a == "--quick");
    if std::env::args().any(|a| a == "--profile") {
        profile(&VibrationTable::default(), 15);
        return Ok(());
    }
    let cv = Cvode::load()?;
    println!("CVODE: {}", cv.origin);
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let lib = Library::load(&built_library_near(&exe).ok_or("build the library first: cargo build --release --lib")?)?;
    let model = VibrationTable::default();
    let _ = tolerances(1e-6);
    let repeats = if quick { 1 } else { 5 };
    let spans: &[f64] = if quick { &[2.0] } else { &[2.0, 100.0] };
    let mut csv = String::from("span_s,method,tolerance,steps,f_evaluations,jacobians,milliseconds,error\n");
    for &span in spans {
        // Reference: RK4 at h and h/2 in parallel, Richardson-extrapolated.
        let h = if span > 10.0 { 1e-5 } else { 5e-6 };
        let (coarse, fine) = std::thread::scope(|s| {
            let a = s.spawn(|| rk4(&model, span, h));
            let b = s.spawn(|| rk4(&model, span, h / 2.0));
            (a.join().unwrap(), b.join().unwrap())
        });
        let reference: Vec<f64> = fine.iter().zip(&coarse).map(|(f, c)| f + (f - c) / 15.0).collect();
        println!(
            "\n{span} s from rest, y1 on a {DT} s grid; reference RK4 h = {h:e} and {:e}, extrapolated; \
             its error estimate {:.1e}",
            h / 2.0,
            error(&fine, &coarse) / 15.0
        );
        println!(
            "  {:<30} {:>7} {:>9} {:>9} {:>6} {:>10} {:>9}",
            "method", "tol", "steps", "f evals", "jac", "ms", "error"
        );
        let names = ["ours: Rodas5P, DoStep per point", "CVODE BDF, DQ Jacobian", "CVODE BDF, exact Jacobian"];
        // The three methods run in turn, `repeats` rounds, each keeping its best time: a slow
        // moment of this shared machine then costs every method alike.
        let mut runs: Vec<Vec<Run>> = vec![vec![]; 3];
        for &tol in &TOLERANCES {
            let mut best: [Option<Run>; 3] = [None, None, None];
            for _ in 0..repeats {
                let round = [
                    our_run(&lib, tol, span, 1),
                    cvode_run(&cv, &model, tol, span, false, 1),
                    cvode_run(&cv, &model, tol, span, true, 1),
                ];
                for (b, r) in best.iter_mut().zip(round) {
                    if b.as_ref().is_none_or(|b| r.seconds < b.seconds) {
                        *b = Some(r);
                    }
                }
            }
            for (m, b) in best.into_iter().enumerate() {
                runs[m].push(b.unwrap());
            }
        }
        let mut curves: Vec<(&str, Vec<(f64, f64)>)> = vec![];
        for (m, name) in names.into_iter().enumerate() {
            let mut points = vec![];
            for (run, &tol) in runs[m].iter().zip(&TOLERANCES) {
                let err = error(&run.y1, &reference);
                points.push((err, run.seconds));
                csv += &format!(
                    "{span},\"{name}\",{tol:e},{},{},{},{:.4},{err:.4e}\n",
                    run.steps,
                    run.f_evals,
                    run.jacobians,
                    run.seconds * 1e3
                );
                println!(
                    "  {:<30} {:>7.0e} {:>9} {:>9} {:>6} {:>10.3} {:>9.2e}",
                    name,
                    tol,
                    run.steps,
                    run.f_evals,
                    run.jacobians,
                    run.seconds * 1e3,
                    err
                );
            }
            curves.push((name, points));
        }
        let ours = cost_at(&curves[0].1, TARGET_ERROR);
        println!("  at equal error {TARGET_ERROR:e} (log-log interpolation):");
        for (name, points) in &curves {
            match (cost_at(points, TARGET_ERROR), ours) {
                (Some(t), Some(o)) => println!("    {name:<30} {:>9.3} ms   {:.2} x our time", t * 1e3, t / o),
                _ => println!("    {name:<30} does not bracket the error {TARGET_ERROR:e}"),
            }
        }
        // Where we stand at every tolerance: CVODE's cost at the error we reach there.
        println!("  CVODE (the faster configuration) time / ours at our error, tolerance by tolerance:");
        for (k, &(err, t_ours)) in curves[0].1.iter().enumerate() {
            let peer = [cost_at(&curves[1].1, err), cost_at(&curves[2].1, err)].into_iter().flatten().reduce(f64::min);
            match peer {
                Some(t) => println!("    tol {:.0e}: error {err:.1e}, ratio {:.2}", TOLERANCES[k], t / t_ours),
                None => println!("    tol {:.0e}: error {err:.1e}, outside CVODE's measured range", TOLERANCES[k]),
            }
        }
    }
    if !quick {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/cvode_peer.csv");
        std::fs::write(&path, csv).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("\nwrote {} (plot: .venv/bin/python python/benchmarks/plot_cvode_peer.py)", path.display());
    }
    profile(&model, 15);
    Ok(())
}
