//! The FMU-state deserializer on arbitrary bytes: it answers Ok or an error, never panics, and
//! what it accepts serializes back to the same bytes. The first byte chooses raw input (all of
//! the framing checks) or a framed payload (past the checksum, into the field parser and the
//! range checks).
#![no_main]

use libfuzzer_sys::fuzz_target;
use vibtable::instance::serialize::{deserialize, frame, serialize};

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else { return };
    let bytes = if mode & 1 == 0 { rest.to_vec() } else { frame(rest) };
    if let Ok(snapshot) = deserialize(&bytes) {
        assert_eq!(serialize(&snapshot), bytes, "an accepted state does not round-trip");
    }
});
