//! Benchmark: an hour of simulated operation in 1 ms communication steps, through the built
//! library's C API. Compares the steady figures at the end of the hour with those of the 2 s
//! start-up and the shaft angle with a run at a 100 x tighter tolerance.
//!
//! cargo build --release --lib && cargo run --release --example long_run [-- SECONDS]
//!
//! The default run (an hour) also writes what it prints to benchmarks/long_run.txt, which the
//! manual's Performance chapter includes.

#[allow(dead_code)]
#[path = "../build_fmu/analysis.rs"]
mod analysis;
#[allow(dead_code)]
#[path = "../build_fmu/importer.rs"]
mod importer;
#[allow(dead_code)]
#[path = "../tests/common/importer_extra.rs"]
mod importer_extra;
#[allow(dead_code)]
#[path = "../build_fmu/main_job.rs"]
mod main_job;

use analysis::Figures;
use importer::Library;
use importer_extra::built_library_near;
use std::fmt::Write as _;
use std::time::Instant;

fn main() -> Result<(), String> {
    let given = std::env::args().nth(1);
    let hours: f64 = given.as_deref().map(|s| s.parse().expect("seconds")).unwrap_or(3600.0);
    let mut report = String::new();
    // Each line goes to stdout and into the report.
    macro_rules! say {
        ($($arg:tt)*) => {{
            let line = format!($($arg)*);
            println!("{line}");
            writeln!(report, "{line}").unwrap();
        }};
    }
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let path = built_library_near(&exe).ok_or("build the library first: cargo build --release --lib")?;
    let lib = Library::load(&path)?;
    let step = 1e-3;
    let short = main_job::simulate(&lib, step, 2.0, &[], 0.0)?;
    let reference = Figures::of(&short.series, 9.81);
    let mut results = vec![];
    for tol in [1e-6, 1e-8] {
        let start = Instant::now();
        let run = main_job::simulate(&lib, step, hours, &[("tolerance", tol)], hours - 0.25)?;
        let wall = start.elapsed().as_secs_f64();
        let fig = Figures::of(&run.series, 9.81);
        let phi2 = *run.series.phi2.last().unwrap();
        say!(
            "tolerance {tol:e}: {hours} s simulated in {wall:.1} s wall ({:.0}x real time), phi2(end) = {phi2:.9} rad",
            hours / wall
        );
        results.push((tol, fig, phi2, wall));
    }
    let (_, fig, phi2, _) = results[0];
    let (_, _, phi2_tight, _) = results[1];
    say!("\nend of the run vs the 2 s start-up (tolerance 1e-6, last 0.2 s):");
    for (name, long, short) in [
        ("shaft speed", fig.shaft_speed, reference.shaft_speed),
        ("y1 amplitude", fig.y1_amplitude, reference.y1_amplitude),
        ("x1 amplitude", fig.x1_amplitude, reference.x1_amplitude),
        ("phi1 amplitude", fig.phi1_amplitude, reference.phi1_amplitude),
        ("motor torque", fig.torque, reference.torque),
    ] {
        say!("  {name:<15} {long:>14.6e} vs {short:>14.6e}  ({:+.4} %)", 100.0 * (long / short - 1.0));
    }
    say!(
        "shaft angle after {hours} s: {phi2:.6} rad; difference to the 1e-8 run {:.3e} rad ({:.2e} of a revolution)",
        (phi2 - phi2_tight).abs(),
        (phi2 - phi2_tight).abs() / std::f64::consts::TAU
    );
    if given.is_none() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/long_run.txt");
        std::fs::write(&path, report).map_err(|e| format!("writing {}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
