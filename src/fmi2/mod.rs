//! The FMI 2.0 C boundary: its C types and its exported functions, each a thin translation of C
//! arguments into a call on the shared instance core ([`crate::instance`]).

pub mod functions;
pub mod types;
