//! FMU states: what fmiXGetFMUState keeps ([`Saved`]: a copy of the instance's snapshot) and the
//! serialized form every model's state shares: explicit, versioned, pointer-free, little-endian.
//!
//! ```text
//! magic (8 bytes, the model family's) | format version u32 | payload length u32 | payload | FNV-1a 64 of payload
//! ```
//! Each model family writes its payload ([`table`], [`companion`]) with the same [`Writer`] and
//! reads it with the same [`Reader`]; a state saved in one process restores in another and steps
//! on bit for bit.

pub mod companion;
pub mod table;

use super::{states, Snapshot};
use crate::companions::Companion;
use crate::contract::Model;
use crate::solver::{Rosenbrock, Stats};
use nalgebra::SVector;

/// A saved FMU state (fmiXGetFMUState) of any model of the plant.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)] // held boxed in the state registry, copied as a whole
pub enum Saved {
    Table(Snapshot<crate::table::Table>),
    Companion(Snapshot<Companion>),
}

impl Saved {
    /// fmiXSerializeFMUState's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        match self {
            Saved::Table(s) => table::serialize(s),
            Saved::Companion(s) => companion::serialize(s),
        }
    }

    /// The call-sequence state it was saved in.
    pub fn call_state(&self) -> u32 {
        match self {
            Saved::Table(s) => s.state,
            Saved::Companion(s) => s.state,
        }
    }
}

/// A model whose instance's snapshot can be saved, serialized and read back.
pub trait Saves: Model {
    fn wrap(snapshot: Snapshot<Self>) -> Saved;
    fn unwrap(saved: &Saved) -> Option<&Snapshot<Self>>;
    /// Parse serialized bytes for an instance of the model `like` is.
    fn read(bytes: &[u8], like: &Self) -> Result<Snapshot<Self>, String>;
}

impl Saves for crate::table::Table {
    fn wrap(snapshot: Snapshot<Self>) -> Saved {
        Saved::Table(snapshot)
    }
    fn unwrap(saved: &Saved) -> Option<&Snapshot<Self>> {
        match saved {
            Saved::Table(s) => Some(s),
            Saved::Companion(_) => None,
        }
    }
    fn read(bytes: &[u8], _like: &Self) -> Result<Snapshot<Self>, String> {
        table::deserialize(bytes)
    }
}

impl Saves for Companion {
    fn wrap(snapshot: Snapshot<Self>) -> Saved {
        Saved::Companion(snapshot)
    }
    fn unwrap(saved: &Saved) -> Option<&Snapshot<Self>> {
        match saved {
            Saved::Companion(s) => Some(s),
            Saved::Table(_) => None,
        }
    }
    fn read(bytes: &[u8], like: &Self) -> Result<Snapshot<Self>, String> {
        companion::deserialize(bytes, like.kind)
    }
}

const HEADER: usize = 16;
const TRAILER: usize = 8;

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= b as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

pub(crate) struct Writer(pub(crate) Vec<u8>);

impl Writer {
    pub(crate) fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    pub(crate) fn bool(&mut self, v: bool) {
        self.u8(v as u8);
    }
    pub(crate) fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    pub(crate) fn opt(&mut self, v: Option<f64>) {
        self.bool(v.is_some());
        self.f64(v.unwrap_or(0.0));
    }
    pub(crate) fn vec<const N: usize>(&mut self, v: &SVector<f64, N>) {
        v.iter().for_each(|&x| self.f64(x));
    }
    /// A stepper's step-size history and counters: next h, largest h, the last accepted step
    /// (h, error; 0 for the error of an absent one) and the five counters. Every model's state
    /// has them in this order.
    pub(crate) fn history<const N: usize>(&mut self, integ: &Rosenbrock<N>) {
        self.opt(integ.stepping.h_next);
        self.f64(integ.stepping.h_max);
        self.opt(integ.last_accepted.map(|(h, _)| h));
        self.f64(integ.last_accepted.map(|(_, e)| e).unwrap_or(0.0));
        let st = &integ.stepping.stats;
        for c in
            [st.accepted_steps, st.rejected_steps, st.rhs_evaluations, st.jacobian_evaluations, st.lu_decompositions]
        {
            self.u64(c);
        }
    }
}

/// What [`Writer::history`] writes: (next h, largest h, last h, last error, counters).
pub(crate) type History = (Option<f64>, f64, Option<f64>, f64, Stats);

pub(crate) struct Reader<'a> {
    pub(crate) bytes: &'a [u8],
    pub(crate) pos: usize,
}

pub(crate) type Parse<T> = Result<T, String>;

impl Reader<'_> {
    pub(crate) fn take(&mut self, n: usize) -> Parse<&[u8]> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or("the state ends early")?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    pub(crate) fn u8(&mut self) -> Parse<u8> {
        Ok(self.take(1)?[0])
    }
    pub(crate) fn bool(&mut self) -> Parse<bool> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("byte {b} where a boolean was expected")),
        }
    }
    pub(crate) fn u32(&mut self) -> Parse<u32> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    pub(crate) fn u64(&mut self) -> Parse<u64> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    pub(crate) fn f64(&mut self) -> Parse<f64> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    /// An optional value; an absent one is written as +0.0 and must read so (one byte string
    /// per state: what is accepted serializes back to the same bytes; found by fuzzing).
    pub(crate) fn opt(&mut self) -> Parse<Option<f64>> {
        let present = self.bool()?;
        let v = self.f64()?;
        if !present && v.to_bits() != 0 {
            return Err("an absent optional value carries a value".into());
        }
        Ok(present.then_some(v))
    }
    pub(crate) fn history(&mut self) -> Parse<History> {
        let (h_next, h_max, last_h, last_err) = (self.opt()?, self.f64()?, self.opt()?, self.f64()?);
        let stats = Stats {
            accepted_steps: self.u64()?,
            rejected_steps: self.u64()?,
            rhs_evaluations: self.u64()?,
            jacobian_evaluations: self.u64()?,
            lu_decompositions: self.u64()?,
        };
        Ok((h_next, h_max, last_h, last_err, stats))
    }
    pub(crate) fn vec<const N: usize>(&mut self) -> Parse<SVector<f64, N>> {
        let mut v = SVector::<f64, N>::zeros();
        for x in v.iter_mut() {
            *x = self.f64()?;
        }
        Ok(v)
    }
}

/// A saved call-sequence state, if an instance can be put back into it.
pub(crate) fn restorable_state(state: u32) -> Parse<u32> {
    let known = [
        states::INSTANTIATED,
        states::INITIALIZATION_MODE,
        states::STEP_COMPLETE,
        states::STEP_FAILED,
        states::STEP_CANCELED,
        states::TERMINATED,
        states::ERROR,
        states::EVENT_MODE,
        states::CONTINUOUS_TIME_MODE,
    ];
    if known.contains(&state) {
        Ok(state)
    } else {
        Err(format!("call-sequence state {state:#x} cannot be restored"))
    }
}

/// The version and payload of framed bytes with this `magic` and a version in `versions`; the
/// error says what is wrong with them.
pub(crate) fn unframe<'a>(
    bytes: &'a [u8],
    magic: &[u8; 8],
    versions: std::ops::RangeInclusive<u32>,
) -> Result<(u32, &'a [u8]), String> {
    if bytes.len() < HEADER + TRAILER {
        return Err(format!("{} bytes are too few for a serialized FMU state", bytes.len()));
    }
    if &bytes[..8] != magic {
        return Err("the bytes are not a serialized state of this FMU (wrong magic)".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    if !versions.contains(&version) {
        return Err(format!(
            "format version {version}; this FMU reads versions {} to {}",
            versions.start(),
            versions.end()
        ));
    }
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    if bytes.len() != HEADER + len + TRAILER {
        return Err(format!("{} bytes where the header announces {}", bytes.len(), HEADER + len + TRAILER));
    }
    let payload = &bytes[HEADER..HEADER + len];
    let sum = u64::from_le_bytes(bytes[HEADER + len..].try_into().unwrap());
    if fnv1a(payload) != sum {
        return Err("checksum mismatch: the state is corrupt".into());
    }
    Ok((version, payload))
}

/// The frame of every serialized state of this library: `magic` (the model's), version,
/// length, payload, checksum.
pub(crate) fn frame_with(magic: &[u8; 8], payload: &[u8], version: u32) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER + payload.len() + TRAILER);
    out.extend_from_slice(magic);
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv1a(payload).to_le_bytes());
    out
}
