//! The importer's calls that only the tests and the benchmarks make, beside what the packager's
//! main job drives through build_fmu/importer.rs: the other typed accessors and reset, an FMU
//! state as bytes, and where cargo put the built library. Included as a sibling module of
//! `importer` wherever that is included (tests/common, the examples).

use super::importer::Slave;
use std::ffi::c_int;
use std::path::{Path, PathBuf};
use vibtable::fmi2::types::*;

impl Slave<'_> {
    pub fn set_boolean(&self, vrs: &[u32], values: &[bool]) -> Fmi2Status {
        let ints: Vec<c_int> = values.iter().map(|&b| b as c_int).collect();
        // SAFETY: both slices have vrs.len() elements.
        unsafe { (self.lib.fns.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), ints.as_ptr()) }
    }

    pub fn reset(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.lib.fns.reset)(self.component) }
    }

    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Fmi2Status {
        // SAFETY: both slices have vrs.len() elements.
        unsafe { (self.lib.fns.get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> Fmi2Status {
        // SAFETY: both slices have vrs.len() elements.
        unsafe { (self.lib.fns.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_boolean(&self, vrs: &[u32], values: &mut [i32]) -> Fmi2Status {
        // SAFETY: both slices have vrs.len() elements.
        unsafe { (self.lib.fns.get_boolean)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) }
    }

    /// fmi2GetFMUstate, then fmi2SerializeFMUstate: the instance's state as bytes (the FMU
    /// state is freed again).
    pub fn serialized_state(&self) -> Result<Vec<u8>, String> {
        let fns = &self.lib.fns;
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        let mut size = 0usize;
        let check = |status: Fmi2Status, what: &str| match status {
            Fmi2Status::Ok => Ok(()),
            other => Err(format!("{what}: fmi2{other:?} {}", self.last_message())),
        };
        // SAFETY: live instance; `state` is a slot for a new state, freed below.
        unsafe {
            check((fns.get_fmu_state)(self.component, &mut state), "fmi2GetFMUstate")?;
            let result =
                check((fns.serialized_fmu_state_size)(self.component, state, &mut size), "size").and_then(|_| {
                    let mut bytes = vec![0u8; size];
                    check(
                        (fns.serialize_fmu_state)(self.component, state, bytes.as_mut_ptr().cast(), size),
                        "serialize",
                    )
                    .map(|_| bytes)
                });
            check((fns.free_fmu_state)(self.component, &mut state), "fmi2FreeFMUstate")?;
            result
        }
    }

    /// fmi2DeSerializeFMUstate, then fmi2SetFMUstate: restore the instance from bytes.
    pub fn restore_serialized(&self, bytes: &[u8]) -> Fmi2Status {
        let fns = &self.lib.fns;
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: live instance; the bytes and their length; the new state is freed here.
        unsafe {
            let status = (fns.deserialize_fmu_state)(self.component, bytes.as_ptr().cast(), bytes.len(), &mut state);
            if status != Fmi2Status::Ok {
                return status;
            }
            let status = (fns.set_fmu_state)(self.component, state);
            (fns.free_fmu_state)(self.component, &mut state);
            status
        }
    }
}

/// File name of the FMU library cargo builds for the platform this code runs on
/// (`libvibtable.so`, `vibtable.dll`, `libvibtable.dylib`).
pub fn library_file_name() -> String {
    use std::env::consts::{DLL_PREFIX, DLL_SUFFIX};
    format!("{DLL_PREFIX}vibtable{DLL_SUFFIX}")
}

/// Path of the FMU library next to a test or example executable in `target/[<triple>/]<profile>/`.
pub fn built_library_near(exe: &Path) -> Option<PathBuf> {
    let mut dir = exe.parent()?;
    for _ in 0..3 {
        let candidate = dir.join(library_file_name());
        if candidate.exists() {
            return Some(candidate);
        }
        dir = dir.parent()?;
    }
    None
}
