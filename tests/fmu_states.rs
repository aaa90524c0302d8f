//! FMU states written by release 0.2.0 are still read (issue 30). The files in
//! tests/fmu_states-0.2.0/ were serialized by 0.2.0's code (the table's format 5, the
//! companions' format 1) after the runs below. Today the same runs serialize in format 6, the
//! one format of every model; each file, deserialized into a fresh instance, must be exactly
//! today's state of the same run (it serializes to today's bytes) and step on as that does.

mod common;

use common::importer::Slave;
use common::{library, vr};
use vibtable::companions::KINDS;
use vibtable::fmi2::types::{Fmi2Status, FMI2_MODEL_EXCHANGE};
use vibtable::table::variables::guid;

fn seed(name: &str) -> Vec<u8> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fmu_states-0.2.0").join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn ok(s: &Slave, status: Fmi2Status) {
    assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
}

/// The table in Co-Simulation with `solver_method` = `method`, ten steps of 0.01 s.
fn table_run(method: i32) -> Slave<'static> {
    let s = Slave::instantiate(library(), "v020", guid(), false).unwrap();
    ok(&s, s.set_integer(&[vr("solver_method")], &[method]));
    ok(&s, s.enter_initialization_mode());
    ok(&s, s.exit_initialization_mode());
    common::advance(&s, 0.0, 0.1, 0.01);
    s
}

/// `bytes` restored into a fresh instance of the same model and interface is the state `from`
/// is in (the same bytes in today's format) and steps on as `from` does, to the bit.
fn steps_on_alike(from: &Slave, bytes: &[u8], guid: &str, t: f64) {
    let fresh = Slave::instantiate(library(), "restored", guid, false).unwrap();
    ok(&fresh, fresh.restore_serialized(bytes));
    let today = from.serialized_state().unwrap();
    assert_ne!(today, bytes, "today's format is 6");
    assert_eq!(fresh.serialized_state().unwrap(), today);
    for k in 0..5 {
        let t = t + k as f64 * 0.01;
        ok(from, from.do_step(t, 0.01));
        ok(&fresh, fresh.do_step(t, 0.01));
    }
    assert_eq!(fresh.serialized_state().unwrap(), from.serialized_state().unwrap());
}

#[test]
fn the_tables_co_simulation_states_of_0_2_0_are_read_and_step_on() {
    let _instances = common::shared();
    for (method, file) in [(0, "table-rodas5p-cs-0.1s.bin"), (3, "table-auto-cs-0.1s.bin")] {
        let old = seed(file);
        let s = table_run(method);
        steps_on_alike(&s, &old, guid(), 0.1);
    }
}

#[test]
fn the_tables_model_exchange_state_of_0_2_0_is_read() {
    let _instances = common::shared();
    let old = seed("table-me-0.25s.bin");
    let s = Slave::instantiate_as(library(), "v020", guid(), false, FMI2_MODEL_EXCHANGE).unwrap();
    ok(&s, s.enter_initialization_mode());
    ok(&s, s.exit_initialization_mode());
    // SAFETY: a live Model Exchange instance; 12 states.
    unsafe {
        ok(&s, (library().fns.enter_continuous_time_mode)(s.component));
        ok(&s, (library().fns.set_time)(s.component, 0.25));
        let mut x = [0.0; 12];
        (x[3], x[8], x[10], x[11]) = (1.5, 200.0, 0.3, -0.2);
        ok(&s, (library().fns.set_continuous_states)(s.component, x.as_ptr(), 12));
    }
    let fresh = Slave::instantiate_as(library(), "restored", guid(), false, FMI2_MODEL_EXCHANGE).unwrap();
    ok(&fresh, fresh.restore_serialized(&old));
    assert_eq!(fresh.serialized_state().unwrap(), s.serialized_state().unwrap());
    let names = ["phi2", "phi2_dot", "flux_X", "flux_Y", "phi2_ddot"];
    assert_eq!(common::get(&fresh, &names), common::get(&s, &names));
}

#[test]
fn the_companions_states_of_0_2_0_are_read_and_step_on() {
    let _instances = common::shared();
    for kind in KINDS {
        let file = format!("{}-cs-0.03s.bin", kind.model().interface().identifier);
        let old = seed(&file);
        let s = Slave::instantiate(library(), "v020", kind.guid(), false).unwrap();
        ok(&s, s.enter_initialization_mode());
        ok(&s, s.exit_initialization_mode());
        for k in 0..3 {
            ok(&s, s.do_step(k as f64 * 0.01, 0.01));
        }
        steps_on_alike(&s, &old, kind.guid(), 0.03);
    }
}
