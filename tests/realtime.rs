//! What a real-time host may rely on (issue 30): after initialization, DoStep, SetReal and
//! GetReal make no system call at all (no allocation that asks the kernel for memory, no lock
//! that sleeps, no file, clock or signal). A forked child of this test loads nothing new,
//! instantiates and initializes the FMU, then enters seccomp strict mode (Linux, prctl
//! PR_SET_SECCOMP with SECCOMP_MODE_STRICT: only read, write, _exit and sigreturn are allowed;
//! any other system call kills the process with SIGKILL) and makes 20,000 rounds of DoStep,
//! SetReal / SetFloat64 of an input and GetReal / GetFloat64 of the outputs. It must end with
//! its own exit code 0: a status other than OK exits with 1, a forbidden system call is a
//! SIGKILL. Both standards, Rodas5P and auto, communication steps of 1e-4, 1e-3 and 1e-2 s.
#![cfg(target_os = "linux")]

mod common;

use common::{library, vr};
use std::ffi::{c_char, c_void, CString};
use vibtable::fmi2::types::{Fmi2CallbackFunctions, Fmi2Status, FMI2_COSIMULATION};
use vibtable::fmi3::types::Fmi3Status;
use vibtable::table::variables::guid;

const ROUNDS: usize = 20_000;
const OUTPUTS: [&str; 6] = ["y1_ddot", "x1_ddot", "phi2_dot", "M", "P_dissipated", "F_found_y"];

/// Exit the child with `code` by the one exit call strict mode allows (SYS_exit; the C
/// library's _exit calls exit_group, which it does not).
fn exit_now(code: i32) -> ! {
    // SAFETY: SYS_exit ends the calling thread, the only one of the forked child.
    unsafe { libc::syscall(libc::SYS_exit, code) };
    unreachable!()
}

/// Run `rounds` in a forked child under seccomp strict mode; the child's exit status.
fn in_strict_mode(mut rounds: impl FnMut() -> bool) -> i32 {
    // SAFETY: the child only runs `rounds` (FMU calls on memory that exists before the fork)
    // and exits by the system call; the parent waits for it.
    let pid = unsafe { libc::fork() };
    assert!(pid >= 0, "fork failed");
    if pid == 0 {
        // SAFETY: the documented call that enters strict mode (seccomp(2)).
        if unsafe { libc::prctl(libc::PR_SET_SECCOMP, libc::SECCOMP_MODE_STRICT, 0, 0, 0) } != 0 {
            exit_now(2);
        }
        exit_now(if rounds() { 0 } else { 1 });
    }
    let mut status = 0;
    // SAFETY: waits for the child just made.
    assert_eq!(unsafe { libc::waitpid(pid, &mut status, 0) }, pid);
    status
}

fn describe(status: i32) -> String {
    if libc::WIFSIGNALED(status) {
        format!("killed by signal {} (a system call strict mode forbids)", libc::WTERMSIG(status))
    } else {
        format!("exit code {} (1: a call answered other than OK, 2: seccomp refused)", libc::WEXITSTATUS(status))
    }
}

fn fmi2_run(method: i32, h: f64) -> i32 {
    let lib = library();
    let fns = &lib.fns;
    let callbacks = Fmi2CallbackFunctions::none();
    let (name, token) = (CString::new("rt").unwrap(), CString::new(guid()).unwrap());
    // SAFETY: valid C strings and callbacks that outlive the instance.
    let c = unsafe {
        (fns.instantiate)(name.as_ptr(), FMI2_COSIMULATION, token.as_ptr(), std::ptr::null(), &callbacks, 0, 0)
    };
    assert!(!c.is_null());
    let outputs: Vec<u32> = OUTPUTS.iter().map(|n| vr(n)).collect();
    let omega0 = vr("omega0");
    let mut values = [0.0; OUTPUTS.len()];
    // SAFETY: a live instance; every array as long as its count.
    unsafe {
        assert_eq!((fns.set_integer)(c, &vr("solver_method"), 1, &method), Fmi2Status::Ok);
        assert_eq!((fns.enter_initialization_mode)(c), Fmi2Status::Ok);
        assert_eq!((fns.exit_initialization_mode)(c), Fmi2Status::Ok);
    }
    let status = in_strict_mode(|| {
        for k in 0..ROUNDS {
            let input = 314.0 - (k % 2) as f64 * 0.5;
            // SAFETY: as above.
            let ok = unsafe {
                (fns.do_step)(c, k as f64 * h, h, 1) == Fmi2Status::Ok
                    && (fns.set_real)(c, &omega0, 1, &input) == Fmi2Status::Ok
                    && (fns.get_real)(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()) == Fmi2Status::Ok
            };
            if !ok || !values.iter().all(|v| v.is_finite()) {
                return false;
            }
        }
        true
    });
    // SAFETY: the parent's instance, freed once.
    unsafe { (fns.free_instance)(c) };
    status
}

type Instantiate3 = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    u8,
    u8,
    u8,
    u8,
    *const u32,
    usize,
    *mut c_void,
    *const c_void,
    *const c_void,
) -> *mut c_void;
type DoStep3 = unsafe extern "C" fn(*mut c_void, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> Fmi3Status;
type Values3 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64, usize) -> Fmi3Status;
type ValuesMut3 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> Fmi3Status;
type Int3 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const i32, usize) -> Fmi3Status;
type Init3 = unsafe extern "C" fn(*mut c_void, u8, f64, f64, u8, f64) -> Fmi3Status;
type Plain3 = unsafe extern "C" fn(*mut c_void) -> Fmi3Status;
type Free3 = unsafe extern "C" fn(*mut c_void);

/// An FMI 3.0 function, looked up before the child enters strict mode (a lookup may allocate).
fn symbol<T: Copy>(name: &str) -> T {
    common::fmi3::symbol(name)
}

fn fmi3_run(method: i32, h: f64) -> i32 {
    let instantiate: Instantiate3 = symbol("fmi3InstantiateCoSimulation");
    let (do_step, set_f64, get_f64): (DoStep3, Values3, ValuesMut3) =
        (symbol("fmi3DoStep"), symbol("fmi3SetFloat64"), symbol("fmi3GetFloat64"));
    let (set_i32, enter, exit, free): (Int3, Init3, Plain3, Free3) = (
        symbol("fmi3SetInt32"),
        symbol("fmi3EnterInitializationMode"),
        symbol("fmi3ExitInitializationMode"),
        symbol("fmi3FreeInstance"),
    );
    let (name, token) = (CString::new("rt3").unwrap(), CString::new(guid()).unwrap());
    let (no_path, no_list, no_callback) = (std::ptr::null(), std::ptr::null(), std::ptr::null());
    let environment = std::ptr::null_mut();
    // SAFETY: valid C strings; no logger.
    let c = unsafe {
        instantiate(
            name.as_ptr(),
            token.as_ptr(),
            no_path,
            0,
            0,
            0,
            0,
            no_list,
            0,
            environment,
            no_callback,
            no_callback,
        )
    };
    assert!(!c.is_null());
    let outputs: Vec<u32> = OUTPUTS.iter().map(|n| vr(n)).collect();
    let omega0 = vr("omega0");
    let mut values = [0.0; OUTPUTS.len()];
    let (mut flags, mut last) = ([0u8; 3], 0.0);
    // SAFETY: a live instance; every array as long as its count.
    unsafe {
        assert_eq!(set_i32(c, &vr("solver_method"), 1, &method, 1), Fmi3Status::Ok);
        assert_eq!(enter(c, 0, 0.0, 0.0, 0, 0.0), Fmi3Status::Ok);
        assert_eq!(exit(c), Fmi3Status::Ok);
    }
    let status = in_strict_mode(|| {
        for k in 0..ROUNDS {
            let input = 314.0 - (k % 2) as f64 * 0.5;
            let [a, b, e] = &mut flags;
            // SAFETY: as above.
            let ok = unsafe {
                do_step(c, k as f64 * h, h, 1, a, b, e, &mut last) == Fmi3Status::Ok
                    && set_f64(c, &omega0, 1, &input, 1) == Fmi3Status::Ok
                    && get_f64(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr(), values.len()) == Fmi3Status::Ok
            };
            if !ok || !values.iter().all(|v| v.is_finite()) {
                return false;
            }
        }
        true
    });
    // SAFETY: the parent's instance, freed once.
    unsafe { free(c) };
    status
}

#[test]
fn twenty_thousand_rounds_make_no_system_call() {
    for (standard, run) in [("FMI 2.0", fmi2_run as fn(i32, f64) -> i32), ("FMI 3.0", fmi3_run)] {
        for (method, name) in [(0, "Rodas5P"), (3, "auto")] {
            for h in [1e-4, 1e-3, 1e-2] {
                let status = run(method, h);
                assert!(
                    libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
                    "{standard}, {name}, communication step {h} s: {}",
                    describe(status)
                );
            }
        }
    }
}
