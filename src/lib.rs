//! # vibtable: the eccentric-pendulum vibration table as an FMI 2.0 and FMI 3.0 FMU
//!
//! The crate compiles to a C-ABI shared library (`cdylib`) that exports every FMI 2.0 function
//! of the common, Co-Simulation and Model Exchange sets and every FMI 3.0 function, and to an
//! `rlib` that the packager (`build_fmu.rs`), the tests and the benchmarks use.
//!
//! The modules form layers; each imports only from the layers below it:
//!
//! - [`fmi2`], [`fmi3`]: the C boundaries: each standard's C types, its exported functions (thin
//!   translations onto the instance) and its rules where the standards differ (a `Dialect` of
//!   names, a `Standard` for refusals and failed steps). `boundary` (private) holds what both
//!   share: the registry of live instances, the one guarded entry, FMU-state handles. All of the
//!   crate's `unsafe` is in these three and in `wasm` (private; only in the wasm32 build): the
//!   WebAssembly component of the draft layered standard fmi-ls-wasm, a WIT boundary that
//!   translates each WIT method into the FMI 3.0 C function of the same name, so it adds no rule.
//! - [`instance`]: one generic instance for every model: call sequence, logger, values and their
//!   checks, the guard against non-finite results, steps, Model Exchange, derivatives, FMU
//!   states and their bytes. It knows no FMI version.
//! - [`table`] and [`companions`]: the models, each implementing [`contract::Model`]; the
//!   table steps through [`simulation`], a companion through its own held-input system.
//! - [`contract`]: the model contract and the variable types.
//! - [`model`]: the table's physics (parameters, 5-DOF mechanics with its exact Jacobian, the
//!   induction motor, derived outputs); [`solver`]: the steppers behind one trait, Rosenbrock
//!   (tableaus as data), DOP853 and `auto` with the stiffness switch; neither knows FMI or the
//!   other's problem.
//! - [`math`]: sin, cos, pow, hypot from the pure-Rust `libm` crate on every target, so that
//!   every platform computes the same bits, and dual numbers for exact derivatives.
//!
//! Host-side code is not in this crate: rendering modelDescription.xml, the FMU's documentation
//! page and the variables page, the importer that loads a built library and drives it through
//! its C functions, and the main job on it live with the packager (`build_fmu/`), and the tests
//! and examples include what they need from there. The shipped library is the FMU and nothing
//! else.

// The wasm build compiles the C functions without exporting them (src/wasm calls them), and
// without `no_mangle` rustc asks their FMI names to be snake case.
#![cfg_attr(target_arch = "wasm32", allow(non_snake_case))]

mod boundary;
pub mod companions;
pub mod contract;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod math;
pub mod model;
pub mod simulation;
pub mod solver;
pub mod table;
#[cfg(target_arch = "wasm32")]
mod wasm;
