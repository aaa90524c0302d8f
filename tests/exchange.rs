//! Across platforms (issue 9): the 2 s start-up figures, and an FMU state serialized on one
//! platform and restored on another. The serialized layout is explicit little-endian
//! (`src/fmi2/serialize.rs`), so a state must restore anywhere; this proves it on the platforms
//! that run here (Linux natively, Windows under Wine).
//!
//! Each run writes to the exchange folder `VIBTABLE_EXCHANGE_DIR` (default: a scratch folder of
//! its own) the files `<os>-figures.txt` (the start-up figures), `<os>-state.bin` (the state
//! serialized at t = 1 s) and `<os>-after.txt` (outputs at 1.5 s, stepping on from that state).
//! It then restores every other platform's state found there in a fresh instance, steps to 1.5 s
//! and compares with that platform's outputs, and compares that platform's figures with its own.
//! `VIBTABLE_EXCHANGE_PEERS` (comma-separated, e.g. `linux`) names the platforms whose files must
//! be there: `scripts/wine_tests.sh` runs Linux, then Windows with peer linux, then Linux again
//! with peer windows.

mod common;

use common::*;
use std::path::PathBuf;
use vibtable::analysis::Figures;
use vibtable::fmi2::types::Fmi2Status;

const OUTPUTS: [&str; 8] = ["x1", "y1", "phi1", "phi2", "phi3", "phi2_dot", "M", "P_motor"];
/// Scale of each output (its amplitude or steady size) for the comparison's absolute floor.
const SCALES: [f64; 8] = [1e-4, 3e-4, 2e-4, 300.0, 1.0, 300.0, 3.7, 1100.0];
/// The figure: the same numbers on every platform to 1e-9 relative. The code is the same;
/// only the platform's libm (sin, cos, exp) may differ in the last bit, and the model is not
/// chaotic, so round-off stays near 1e-13.
const REL: f64 = 1e-9;
const H: f64 = 1e-3;

fn exchange_dir() -> PathBuf {
    let dir = std::env::var_os("VIBTABLE_EXCHANGE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join(format!("vibtable-exchange-{}", std::process::id())));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_numbers(path: PathBuf, values: &[f64]) {
    let text: String = values.iter().map(|v| format!("{v:e}\n")).collect();
    std::fs::write(path, text).unwrap();
}

fn read_numbers(path: PathBuf) -> Vec<f64> {
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines().map(|l| l.parse().unwrap()).collect()
}

/// Checks agreement to REL; returns the largest relative difference seen.
fn close(a: &[f64], b: &[f64], scales: &[f64], what: &str) -> f64 {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let mut worst = 0.0f64;
    for (i, ((x, y), s)) in a.iter().zip(b).zip(scales).enumerate() {
        assert!((x - y).abs() <= REL * (y.abs() + s), "{what} [{i}]: {x:e} here, {y:e} there");
        worst = worst.max((x - y).abs() / (y.abs() + s));
    }
    worst
}

/// From 1 s on a state restored from `bytes`, step to 1.5 s; the outputs there.
fn continue_from(bytes: &[u8]) -> Vec<f64> {
    let s = initialized(&[], None);
    assert_eq!(s.restore_serialized(bytes), Fmi2Status::Ok, "{}", s.last_message());
    advance(&s, 1.0, 1.5, H);
    get(&s, &OUTPUTS)
}

#[test]
fn figures_and_serialized_states_agree_across_platforms() {
    let dir = exchange_dir();
    let os = std::env::consts::OS;

    let run = startup::simulate(library(), 1e-4, 2.0, &[], 0.0).unwrap();
    let figures: Vec<f64> = Figures::of(&run.series, 9.81).table().iter().map(|row| row.3).collect();
    write_numbers(dir.join(format!("{os}-figures.txt")), &figures);

    let s = initialized(&[], None);
    advance(&s, 0.0, 1.0, H);
    let bytes = s.serialized_state().unwrap();
    std::fs::write(dir.join(format!("{os}-state.bin")), &bytes).unwrap();
    advance(&s, 1.0, 1.5, H);
    let after = get(&s, &OUTPUTS);
    write_numbers(dir.join(format!("{os}-after.txt")), &after);
    // On this platform itself, a fresh instance restored from the bytes steps on bit for bit.
    assert_eq!(continue_from(&bytes), after);

    let peers: Vec<String> = std::env::var("VIBTABLE_EXCHANGE_PEERS")
        .map(|p| p.split(',').filter(|s| !s.is_empty()).map(String::from).collect())
        .unwrap_or_default();
    for peer in &peers {
        assert_ne!(peer, os, "VIBTABLE_EXCHANGE_PEERS names this platform");
        let state = dir.join(format!("{peer}-state.bin"));
        let bytes =
            std::fs::read(&state).unwrap_or_else(|e| panic!("{}: {e} (run the {peer} side first)", state.display()));
        let after = read_numbers(dir.join(format!("{peer}-after.txt")));
        let state_diff = close(&continue_from(&bytes), &after, &SCALES, "restored state");
        let theirs = read_numbers(dir.join(format!("{peer}-figures.txt")));
        let figure_diff = close(&figures, &theirs, &vec![0.0; figures.len()], "start-up figures");
        println!(
            "{os}: {peer}'s state ({} bytes) restored, outputs at 1.5 s within {state_diff:.1e}; start-up figures within {figure_diff:.1e} (relative)",
            bytes.len()
        );
    }
}
