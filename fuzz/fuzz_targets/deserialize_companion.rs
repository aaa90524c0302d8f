//! The FMU-state deserializer on arbitrary bytes, for a companion's instance (issue 22): Ok or
//! an error, never a panic, and what it accepts serializes back to the same bytes (a state of
//! format 1 must read back as the same state). The first byte chooses raw input (bit 0 clear:
//! the framing checks) or a framed payload (set: past the checksum into the field parser and the
//! range checks), and the model whose instance reads them (bits 1-2, modulo the number of models).
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibtable::companions::{Companion, KINDS};
use vibtable::instance::saved::{deserialize, frame, serialize, FORMAT_VERSION};

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else { return };
    let bytes = if mode & 1 == 0 { rest.to_vec() } else { frame(rest) };
    let like = Companion::new(KINDS[usize::from(mode >> 1) % KINDS.len()]);
    if let Ok(snapshot) = deserialize(&bytes, &like) {
        let again = serialize(&snapshot);
        if bytes[..12] == frame(&[])[..12] && bytes[8..12] == FORMAT_VERSION.to_le_bytes() {
            assert_eq!(again, bytes, "an accepted state does not round-trip");
        } else {
            assert_eq!(deserialize(&again, &like).ok(), Some(snapshot), "an older state does not read back the same");
        }
    }
});
