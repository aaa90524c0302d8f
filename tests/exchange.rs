//! Across platforms (issues 9, 24 and 31): the 2 s start-up figures, and an FMU state serialized
//! on one platform and restored on another. The serialized layout is explicit little-endian
//! (`src/instance/saved/`), so a state must restore anywhere; and since every platform
//! computes with the same mathematical functions (`src/math.rs`) and the same operations in the
//! same order, every platform must give the same bits: the same 17-digit figures, the same
//! serialized bytes at 1 s, and a state from one platform continues on another exactly as it
//! does at home. This proves it on the platforms that run here: Linux x86_64 natively, Windows
//! x86_64 under Wine, Linux aarch64 under qemu-user (`scripts/cross_tests.sh`).
//!
//! A platform is named by its FMI 3.0 tuple, `<arch>-<os>` (`x86_64-linux`, `aarch64-linux`,
//! `x86_64-windows`). Each run writes to the exchange folder `VIBTABLE_EXCHANGE_DIR` (default: a
//! scratch folder of its own) the files `<me>-figures.txt` (the start-up figures),
//! `<me>-state.bin` (the state serialized at t = 1 s) and `<me>-after.txt` (outputs at 1.5 s,
//! stepping on from that state). It then restores every other platform's state named by
//! `VIBTABLE_EXCHANGE_PEERS` (comma-separated; their files must be there) in a fresh instance,
//! steps to 1.5 s, compares with that platform's outputs and figures, and serializes the state
//! it reached as `<me>-from-<peer>.bin`: the state on its way back. A peer named in
//! `VIBTABLE_EXCHANGE_RETURNS` must have left `<peer>-from-<me>.bin`: this platform's state,
//! stepped on there from 1 s to 1.5 s; restored here and stepped to 2 s it must give the bits
//! of the uninterrupted run at home.

mod common;

use common::analysis::Figures;
use common::*;
use std::path::PathBuf;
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

/// On a state restored from `bytes` at `from`, step to `to`; the outputs there and the state
/// serialized at `to`.
fn continue_from(bytes: &[u8], from: f64, to: f64) -> (Vec<f64>, Vec<u8>) {
    let s = initialized(&[], None);
    assert_eq!(s.restore_serialized(bytes), Fmi2Status::Ok, "{}", s.last_message());
    advance(&s, from, to, H);
    (get(&s, &OUTPUTS), s.serialized_state().unwrap())
}

/// This platform's name: its FMI 3.0 platform tuple (FMI 3.0.2 section 2.5.1.4).
fn platform() -> String {
    format!("{}-{}", std::env::consts::ARCH, std::env::consts::OS)
}

fn names(variable: &str) -> Vec<String> {
    std::env::var(variable)
        .map(|p| p.split(',').filter(|s| !s.is_empty()).map(String::from).collect())
        .unwrap_or_default()
}

#[test]
fn figures_and_serialized_states_agree_across_platforms() {
    let dir = exchange_dir();
    let os = platform();
    if let Some(path) = std::env::var_os("VIBTABLE_LIBRARY") {
        println!("{os}: the library under test is {}", std::path::Path::new(&path).display());
    }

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
    advance(&s, 1.5, 2.0, H);
    let at_two = get(&s, &OUTPUTS);
    // On this platform itself, a fresh instance restored from the bytes steps on bit for bit.
    assert_eq!(continue_from(&bytes, 1.0, 1.5).0, after);

    let peers = names("VIBTABLE_EXCHANGE_PEERS");
    if peers.is_empty() {
        common::skipped(
            "exchange::figures_and_serialized_states_agree_across_platforms",
            "the comparison with other platforms: VIBTABLE_EXCHANGE_PEERS names none (scripts/cross_tests.sh sets it)",
        );
    }
    for peer in &peers {
        assert_ne!(*peer, os, "VIBTABLE_EXCHANGE_PEERS names this platform");
        let state = dir.join(format!("{peer}-state.bin"));
        let bytes =
            std::fs::read(&state).unwrap_or_else(|e| panic!("{}: {e} (run the {peer} side first)", state.display()));
        let after = read_numbers(dir.join(format!("{peer}-after.txt")));
        let (continued, onward) = continue_from(&bytes, 1.0, 1.5);
        identical(&continued, &after, "outputs at 1.5 s from the peer's state");
        std::fs::write(dir.join(format!("{os}-from-{peer}.bin")), onward).unwrap();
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
    for peer in names("VIBTABLE_EXCHANGE_RETURNS") {
        let path = dir.join(format!("{peer}-from-{os}.bin"));
        let bytes = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (run {peer} with VIBTABLE_EXCHANGE_PEERS={os} first)", path.display()));
        let (back, _) = continue_from(&bytes, 1.5, 2.0);
        identical(&back, &at_two, "outputs at 2 s of this platform's state, stepped on by the peer and brought back");
        println!("{os}: its state, stepped from 1 s to 1.5 s on {peer} and restored here, reaches 2 s with the bits of the run at home");
    }
}
