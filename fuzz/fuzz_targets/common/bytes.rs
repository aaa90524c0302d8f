//! The fuzzer's bytes read as the numbers a master passes (shared by the call-sequence targets).

/// Reads the fuzzer's bytes as numbers; zeros once they run out.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    pub fn u8(&mut self) -> u8 {
        let Some((&b, rest)) = self.0.split_first() else { return 0 };
        self.0 = rest;
        b
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// A value a master might send: small steps, start values, specials (NaN, inf, huge).
    pub fn real(&mut self) -> f64 {
        match self.u8() % 8 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1e300,
            3 => 0.0,
            4 => 1e-3 * f64::from(self.u8()),
            5 => f64::from(self.u8()) - 64.0,
            _ => f64::from_bits(u64::from(self.u32()) << 32 | u64::from(self.u32())),
        }
    }
    /// A communication step: as `real`, but a positive finite one at most 50 ms, so that one
    /// input stays fast (a huge step is legal and ends at the stepper's per-call step limit,
    /// about a minute of work: tested in the solver's own tests, not worth fuzzing time).
    pub fn step(&mut self) -> f64 {
        let h = self.real();
        if h.is_finite() && h > 0.05 {
            0.05
        } else {
            h
        }
    }
    pub fn vr(&mut self) -> u32 {
        // Mostly value references of the table (1..=76 over all types, `time` last; 0 and the
        // few above are unknown), now and then any number.
        if self.u8() < 240 {
            u32::from(self.u8() % 80)
        } else {
            self.u32()
        }
    }
}
