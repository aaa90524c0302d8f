//! The FMU-state deserializer on arbitrary bytes, for an instance of any model: it answers Ok or
//! an error, never panics, and what it accepts serializes back to the same bytes (a state of an
//! older format, still read, serializes in the current one: those bytes must read back as the
//! same state). The first byte chooses raw input (bit 0 clear: all of the framing checks) or a
//! framed payload (set: past the checksum, into the field parser and the range checks), and the
//! model whose instance reads them (bits 1-7 modulo 5: the table, then the four companions).
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibtable::companions::{Companion, KINDS};
use vibtable::instance::saved::{deserialize, frame, serialize, FORMAT_VERSION};
use vibtable::instance::Saves;
use vibtable::table::Table;

fn round_trip<M: Saves>(bytes: &[u8], like: &M) {
    if let Ok(snapshot) = deserialize(bytes, like) {
        let again = serialize(&snapshot);
        if bytes[..12] == frame(&[])[..12] && bytes[8..12] == FORMAT_VERSION.to_le_bytes() {
            assert_eq!(again, bytes, "an accepted state does not round-trip");
        } else {
            assert_eq!(deserialize(&again, like).ok(), Some(snapshot), "an older state does not read back the same");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else { return };
    let bytes = if mode & 1 == 0 { rest.to_vec() } else { frame(rest) };
    match usize::from(mode >> 1) % (KINDS.len() + 1) {
        0 => round_trip(&bytes, &Table::default()),
        k => round_trip(&bytes, &Companion::new(KINDS[k - 1])),
    }
});
