//! A companion's FMU-state deserializer (issue 22) on arbitrary bytes: Ok or an error, never a
//! panic, and what it accepts serializes back to the same bytes. The first byte chooses raw
//! input (bit 0 clear: the framing checks) or a framed payload (set: past the checksum into the
//! field parser and the range checks), and the model whose instance reads them (bits 1-2,
//! modulo the number of models).
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibtable::instance::saved::companion::{deserialize, frame, serialize};
use vibtable::companions::KINDS;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else { return };
    let bytes = if mode & 1 == 0 { rest.to_vec() } else { frame(rest) };
    let kind = KINDS[usize::from(mode >> 1) % KINDS.len()];
    if let Ok(snapshot) = deserialize(&bytes, kind) {
        assert_eq!(serialize(&snapshot), bytes, "an accepted state does not round-trip");
    }
});
