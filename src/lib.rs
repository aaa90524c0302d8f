//! # vibtable: the eccentric-pendulum vibration table as an FMI 2.0 and FMI 3.0 FMU
//!
//! The crate compiles to a C-ABI shared library (`cdylib`) that exports every FMI 2.0 function
//! of the common, Co-Simulation and Model Exchange sets and every FMI 3.0 function, and to an
//! `rlib` that the packager (`build_fmu.rs`), the tests and the benchmarks use.
//!
//! Data flows one way: importer -> exported function -> instance (state, inputs) -> solver ->
//! model.
//!
//! - [`model`]: the physics and nothing else: the parameter table, the 5-DOF mechanics (mass
//!   matrix, forces, exact Jacobian), the induction motor in rotor-flux form, and the derived
//!   outputs (accelerations, foundation loads, powers, energy). It knows nothing of FMI.
//! - [`solver`]: the Rosenbrock integrator. Its tableaus (Rodas4, Rodas4P, Rodas5P) are data;
//!   one step routine, error estimate, step-size controller and dense output serve them all. It
//!   knows nothing of vibration tables.
//! - [`simulation`]: the model as an ODE system with held or ramped inputs, the per-component
//!   tolerances, and one running simulation with its communication time.
//! - [`instance`]: the instance core both C boundaries share: the call-sequence state, the
//!   values, the logger sink, the table of variables (the single source of truth for value
//!   references, get/set dispatch, both XMLs and the docs) and the serialized FMU state.
//! - `boundary` (private), [`fmi2`], [`fmi3`]: the C boundaries and all of the crate's `unsafe`:
//!   the registry of live instances and FMU states and the one guarded entry (shared), then each
//!   standard's C types and exported functions, thin translations onto the core.
//! - [`component`]: the table's companions in a plant (induction-motor drive, frequency
//!   converter, foundation): small models on one shared instance core, FMUs of their own from
//!   this same library, picked at instantiation by the archive's GUID.
//! - [`description`]: modelDescription.xml rendered from the table of variables, with the
//!   ModelStructure dependencies found from the model's Jacobian.
//! - [`docs`]: the FMU's documentation page (sketch, equations, variables, start-up plot).
//! - [`math`]: sin, cos, pow, exp, hypot from the pure-Rust `libm` crate on every target, so
//!   that every platform computes the same bits.
//! - [`analysis`]: the figures of a run (harmonic amplitudes, run-up time, pendulum period, mean
//!   powers).
//!
//! Host-side code is not in this crate: the importer that loads a built library and drives it
//! through its C functions, and the main job on it, live with the packager (`build_fmu/`), and
//! the tests and examples include them from there. The shipped library is the FMU and nothing else.

pub mod analysis;
mod boundary;
pub mod companions;
pub mod contract;
pub mod description;
pub mod docs;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod math;
pub mod model;
pub mod simulation;
pub mod solver;
pub mod table;
