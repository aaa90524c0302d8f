//! The FMI 3.0 C boundary: its C types and its exported functions, a thin layer on the same
//! instance core as FMI 2.0 ([`crate::instance`]). Both sets of functions are exported by the
//! same shared library; the FMI 3.0 archive carries the FMI 3.0 modelDescription.xml.

pub mod functions;
pub mod types;
