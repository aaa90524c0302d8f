//! Across platforms (issues 9 and 24): the 2 s start-up figures, and an FMU state serialized on
//! one platform and restored on another. The serialized layout is explicit little-endian
//! (`src/instance/saved/`), so a state must restore anywhere; and since every platform
//! computes with the same mathematical functions (`src/math.rs`) and the same operations in the
//! same order, every platform must give the same bits: the same 17-digit figures, the same
//! serialized bytes at 1 s, and a state from one platform continues on another exactly as it
//! does at home. This proves it on the platforms that run here (Linux natively, Windows under
//! Wine); the macOS slices are built from the same code with no platform-dependent path (see
//! `src/math.rs`), which `python/tests/test_binaries.py` checks on their symbol tables.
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
const H: f64 = 1e-3;

fn exchange_dir() -> PathBuf {
    let dir = std::env::var_os("VIBTABLE_EXCHANGE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join(format!("vibtable-exchange-{}", std::process::id())));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_numbers(path: PathBuf, values: &[f64]) {
    // 17 significant digits: enough to tell any two doubles apart (IEEE 754 section 5.12.2).
    let text: String = values.iter().map(|v| format!("{v:.16e}\n")).collect();
    std::fs::write(path, text).unwrap();
}

fn read_numbers(path: PathBuf) -> Vec<f64> {
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines().map(|l| l.parse().unwrap()).collect()
}

/// The same bits, value by value.
fn identical(here: &[f64], there: &[f64], what: &str) {
    assert_eq!(here.len(), there.len(), "{what}: lengths");
    for (i, (x, y)) in here.iter().zip(there).enumerate() {
        assert_eq!(x.to_bits(), y.to_bits(), "{what} [{i}]: {x:.16e} here, {y:.16e} there");
    }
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

    let run = main_job::simulate(library(), 1e-4, 2.0, &[], 0.0).unwrap();
    let figures: Vec<f64> = Figures::of(&run.series, 9.81).table().iter().map(|row| row.3).collect();
    write_numbers(dir.join(format!("{os}-figures.txt")), &figures);

    let s = initialized(&[], None);
    advance(&s, 0.0, 1.0, H);
    let bytes = s.serialized_state().unwrap();
    let mine = bytes.clone();
    std::fs::write(dir.join(format!("{os}-state.bin")), &bytes).unwrap();
    advance(&s, 1.0, 1.5, H);
    let after = get(&s, &OUTPUTS);
    write_numbers(dir.join(format!("{os}-after.txt")), &after);
    // On this platform itself, a fresh instance restored from the bytes steps on bit for bit.
    assert_eq!(continue_from(&bytes), after);

    let peers: Vec<String> = std::env::var("VIBTABLE_EXCHANGE_PEERS")
        .map(|p| p.split(',').filter(|s| !s.is_empty()).map(String::from).collect())
        .unwrap_or_default();
    if peers.is_empty() {
        common::skipped(
            "exchange::figures_and_serialized_states_agree_across_platforms",
            "the comparison with other platforms: VIBTABLE_EXCHANGE_PEERS names none (scripts/wine_tests.sh sets it)",
        );
    }
    for peer in &peers {
        assert_ne!(peer, os, "VIBTABLE_EXCHANGE_PEERS names this platform");
        let state = dir.join(format!("{peer}-state.bin"));
        let bytes =
            std::fs::read(&state).unwrap_or_else(|e| panic!("{}: {e} (run the {peer} side first)", state.display()));
        let after = read_numbers(dir.join(format!("{peer}-after.txt")));
        identical(&continue_from(&bytes), &after, "outputs at 1.5 s from the peer's state");
        let theirs = read_numbers(dir.join(format!("{peer}-figures.txt")));
        identical(&figures, &theirs, "start-up figures");
        assert!(bytes == mine, "the state serialized at 1 s differs from {peer}'s");
        println!(
            "{os}: {peer}'s state at 1 s has the same {} bytes as this platform's, continues to the same bits at 1.5 s; \
             the same start-up figures to the last bit:",
            bytes.len()
        );
        for (name, value) in OUTPUTS.iter().zip(&after) {
            println!("  {name} at 1.5 s = {value:.16e}");
        }
    }
}
