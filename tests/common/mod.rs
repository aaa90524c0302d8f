//! Shared helpers of the C-ABI tests: load the built library as an importer would.

#![allow(dead_code)]

use std::sync::{OnceLock, RwLock, RwLockReadGuard, RwLockWriteGuard};
use vibtable::fmi2::types::Fmi2Status;
use vibtable::table::variables::{self, guid};
#[path = "../../build_fmu/analysis.rs"]
pub mod analysis;
pub mod fmi3;
#[path = "../../build_fmu/importer.rs"]
pub mod importer;
pub mod importer_extra;
#[path = "../../build_fmu/main_job.rs"]
pub mod main_job;

use importer::{Library, Slave};
use importer_extra::{built_library_near, library_file_name};

/// The FMU library the tests load: the one cargo built next to the test executable, or the file
/// `VIBTABLE_LIBRARY` names (a packaged archive's binary, as scripts/cross_tests.sh runs it).
pub fn library() -> &'static Library {
    static LIB: OnceLock<Library> = OnceLock::new();
    LIB.get_or_init(|| {
        let path = match std::env::var_os("VIBTABLE_LIBRARY") {
            Some(path) => std::path::PathBuf::from(path),
            None => built_library_near(&std::env::current_exe().unwrap())
                .unwrap_or_else(|| panic!("{} next to the test executable (cargo builds it)", library_file_name())),
        };
        Library::load(&path).unwrap_or_else(|e| panic!("load the FMU library {}: {e}", path.display()))
    })
}

pub fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap_or_else(|| panic!("no variable {name}")).vr
}

pub fn slave() -> Slave<'static> {
    Slave::instantiate(library(), "test", guid(), false).expect("instantiate")
}

/// Instantiate, set start values, initialize.
pub fn initialized(start: &[(&str, f64)], tolerance: Option<f64>) -> Slave<'static> {
    let s = slave();
    for (name, value) in start {
        assert_eq!(s.set_real(&[vr(name)], &[*value]), Fmi2Status::Ok, "set {name}: {}", s.last_message());
    }
    assert_eq!(s.setup_experiment(tolerance, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok, "{}", s.last_message());
    s
}

pub fn get(s: &Slave, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut values = vec![0.0; names.len()];
    assert_eq!(s.get_real(&vrs, &mut values), Fmi2Status::Ok, "{}", s.last_message());
    values
}

/// First output derivatives of `vrs` (fmi2GetRealOutputDerivatives, order 1): status, values.
pub fn output_derivatives(s: &Slave, vrs: &[u32]) -> (Fmi2Status, Vec<f64>) {
    let orders = vec![1; vrs.len()];
    let mut values = vec![f64::NAN; vrs.len()];
    // SAFETY: three arrays of vrs.len() elements.
    let status = unsafe {
        (library().fns.get_real_output_derivatives)(
            s.component,
            vrs.as_ptr(),
            vrs.len(),
            orders.as_ptr(),
            values.as_mut_ptr(),
        )
    };
    (status, values)
}

/// Step from `t0` to `t1` in steps of `h`.
pub fn advance(s: &Slave, t0: f64, t1: f64, h: f64) {
    let n = ((t1 - t0) / h).round() as usize;
    for k in 0..n {
        let status = s.do_step(t0 + k as f64 * h, h);
        assert_eq!(status, Fmi2Status::Ok, "step {k}: {}", s.last_message());
    }
}

/// A test that cannot run (some of) its checks says so: libtest has no skip at run time, so the
/// test records the reason in `skipped.txt` of cargo's temporary directory for tests, and
/// scripts/test.sh prints that list with its summary (and fails nothing for it). Printed to
/// stderr too, for a run by hand.
pub fn skipped(test: &str, reason: &str) {
    use std::io::Write;
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("skipped.txt");
    eprintln!("SKIPPED {test}: {reason}");
    if let Ok(mut file) = std::fs::OpenOptions::new().create(true).append(true).open(path) {
        let _ = writeln!(file, "{test}: {reason}");
    }
}

/// A test that calls functions on a freed instance pointer runs alone in its binary: the freed
/// address may be handed to the instance another test thread makes next (`cargo test` runs a
/// binary's tests as threads of one process, as under Wine), and the call would then reach that
/// instance. Every other test of such a binary holds the shared side.
static INSTANCES: RwLock<()> = RwLock::new(());

pub fn shared() -> RwLockReadGuard<'static, ()> {
    INSTANCES.read().unwrap_or_else(|poisoned| poisoned.into_inner())
}

pub fn exclusive() -> RwLockWriteGuard<'static, ()> {
    INSTANCES.write().unwrap_or_else(|poisoned| poisoned.into_inner())
}

use vibtable::companions::{CState, Dynamics, Values};

/// Each model's generic points and points spread around them: states and inputs moved by up
/// to +-30 % (a fixed pseudo-random sequence), so that the checks of the derivatives and of the
/// ModelStructure see more than the points the XML's were found at.
pub fn points_around(model: &dyn Dynamics) -> Vec<(Values, CState)> {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        0.7 + 0.6 * (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut points = vec![];
    for (v, y) in model.generic_points() {
        points.push((v, y));
        for _ in 0..20 {
            let (mut v, mut y) = (v, y);
            v.u.iter_mut().for_each(|u| *u *= next());
            y.iter_mut().for_each(|x| *x *= next());
            points.push((v, y));
        }
    }
    points
}
