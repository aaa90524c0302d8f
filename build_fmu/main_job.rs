//! The main job: the paper's 2 s start-up from rest, simulated through the FMU's C API as an
//! importer would, with the figures of model-notes section 5.

use super::analysis::Series;
use super::importer::{Library, Slave};
use std::fmt::Write as _;
use vibtable::fmi2::types::Fmi2Status;
use vibtable::table::variables::{self, guid};

/// Names of the Real variables recorded, in CSV column order after time.
pub const RECORDED: [&str; 18] = [
    "x1",
    "y1",
    "phi1",
    "phi2",
    "phi3",
    "x1_dot",
    "y1_dot",
    "phi1_dot",
    "phi2_dot",
    "phi3_dot",
    "M",
    "y1_ddot",
    "P_motor",
    "P_loss_isolators_x",
    "P_loss_isolators_y",
    "P_loss_rocking",
    "P_loss_bearing_12",
    "P_loss_bearing_23",
];

/// Record `names` (Real variables) every `step` from rest to `stop`, through the C API;
/// `start_values` are set before initialization. Returns one row per communication point from
/// `record_from` on (long runs keep only their end): time first, then the values.
pub fn record(
    lib: &Library,
    step: f64,
    stop: f64,
    names: &[&str],
    start_values: &[(&str, f64)],
    record_from: f64,
) -> Result<Vec<Vec<f64>>, String> {
    let slave =
        Slave::instantiate(lib, "record", guid(), false).map_err(|m| format!("fmi2Instantiate failed: {m:?}"))?;
    let check = |status: Fmi2Status, what: &str| {
        if status == Fmi2Status::Ok {
            Ok(())
        } else {
            Err(format!("{what} returned fmi2{status:?}: {}", slave.last_message()))
        }
    };
    for (name, value) in start_values {
        check(slave.set_real(&[vr(name)], &[*value]), &format!("fmi2SetReal({name})"))?;
    }
    check(slave.setup_experiment(None, 0.0, Some(stop)), "fmi2SetupExperiment")?;
    check(slave.enter_initialization_mode(), "fmi2EnterInitializationMode")?;
    check(slave.exit_initialization_mode(), "fmi2ExitInitializationMode")?;
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut values = vec![0.0; vrs.len()];
    let steps = (stop / step).round() as usize;
    let mut rows = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        if k > 0 {
            check(slave.do_step((k - 1) as f64 * step, step), "fmi2DoStep")?;
        }
        let t = k as f64 * step;
        if t < record_from - 0.5 * step {
            continue;
        }
        check(slave.get_real(&vrs, &mut values), "fmi2GetReal")?;
        rows.push(std::iter::once(t).chain(values.iter().copied()).collect());
    }
    check(slave.terminate(), "fmi2Terminate")?;
    Ok(rows)
}

/// A finished run: the series and the rows for the CSV.
pub struct Run {
    pub series: Series,
    pub csv: String,
    pub steps: usize,
}

fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap_or_else(|| panic!("variable {name}")).vr
}

/// Simulate from rest to `stop` with communication step `step`; `start_values` are set before
/// initialization (parameter or input name, value); samples before `record_from` are not kept.
pub fn simulate(
    lib: &Library,
    step: f64,
    stop: f64,
    start_values: &[(&str, f64)],
    record_from: f64,
) -> Result<Run, String> {
    let names = RECORDED;
    let rows = record(lib, step, stop, &names, start_values, record_from)?;
    let mut csv = std::iter::once("time").chain(names.iter().copied()).collect::<Vec<_>>().join(",");
    csv.push('\n');
    let mut series = Series::default();
    let column = |name: &str| 1 + names.iter().position(|n| *n == name).unwrap();
    let losses =
        ["P_loss_isolators_x", "P_loss_isolators_y", "P_loss_rocking", "P_loss_bearing_12", "P_loss_bearing_23"];
    for row in &rows {
        let _ = write!(csv, "{}", row[0]);
        for v in &row[1..] {
            let _ = write!(csv, ",{v:e}");
        }
        csv.push('\n');
        series.t.push(row[0]);
        for (target, name) in [
            (&mut series.x1, "x1"),
            (&mut series.y1, "y1"),
            (&mut series.phi1, "phi1"),
            (&mut series.phi2, "phi2"),
            (&mut series.phi3, "phi3"),
            (&mut series.phi2_dot, "phi2_dot"),
            (&mut series.torque, "M"),
            (&mut series.p_motor, "P_motor"),
        ] {
            target.push(row[column(name)]);
        }
        for (i, name) in losses.iter().enumerate() {
            series.losses[i].push(row[column(name)]);
        }
    }
    Ok(Run { series, csv, steps: (stop / step).round() as usize })
}
