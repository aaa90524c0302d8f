//! # vibtable: the eccentric-pendulum vibration table as an FMI 2.0 FMU
//!
//! The crate compiles to a C-ABI shared library (`cdylib`) that exports every FMI 2.0 function
//! of the common, Co-Simulation and Model Exchange sets, and to an `rlib` that the packager
//! (`build_fmu.rs`), the tests and the benchmarks use.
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
//! - [`fmi2`]: the C boundary and all of its `unsafe`: the C types, the exported functions, the
//!   instance with its call-sequence state machine and logger, the table of variables (the single
//!   source of truth for value references, get/set dispatch, the XML and the docs) and the
//!   serialized FMU state.
//! - [`description`]: modelDescription.xml rendered from the table of variables, with the
//!   ModelStructure dependencies found from the model's Jacobian.
//! - [`docs`]: the FMU's documentation page (sketch, equations, variables, start-up plot).
//! - [`analysis`]: the figures of a run (harmonic amplitudes, run-up time, pendulum period, mean
//!   powers).
//!
//! Host-side code is not in this crate: the importer that loads a built library and drives it
//! through its C functions, and the main job on it, live with the packager (`build_fmu/`), and
//! the tests and examples include them from there. The shipped library is the FMU and nothing else.

pub mod analysis;
mod boundary;
pub mod description;
pub mod docs;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod model;
pub mod simulation;
pub mod solver;
