//! FMU states: what fmiXGetFMUState keeps ([`Saved`]: a copy of the instance's snapshot) and the
//! one serialized form of every model's state: explicit, versioned, pointer-free, little-endian.
//!
//! ```text
//! magic "VTFMUSTA" | format version u32 | payload length u32 | payload | FNV-1a 64 of payload
//! payload (format 6): model identifier (length u32, UTF-8) | call-sequence state u32 |
//!          terminate, model exchange (bool) | experiment (tolerance?, start, stop?) |
//!          tolerance parameter | the model's part
//! ```
//! The instance's part is written and read here for every model; each model writes its own part
//! ([`table`], [`companion`]) with the same [`Writer`], its stepper's memory by
//! [`Writer::integrator`]. A state saved in one process restores in another and steps on bit for
//! bit, and only into an instance of the model that made it. The formats before 6 (the table's 4
//! and 5, the companions' 1: release 0.2.0) are still read.

pub mod companion;
pub mod table;

use super::{states, Experiment, Snapshot};
use crate::contract::Model;
use crate::solver::{tableau, DenseSegment, Rosenbrock, Stats, Switch, Tolerances, DENSE_ROWS};
use nalgebra::SVector;

const MAGIC: &[u8; 8] = b"VTFMUSTA";
/// The companions' format 1 had a magic of its own.
const COMPANION_MAGIC: &[u8; 8] = b"VTCOMPST";
/// 6: one format for every model (issue 30): the instance's part first, then the model's.
pub const FORMAT_VERSION: u32 = 6;

/// A saved FMU state (fmiXGetFMUState) of any model: its instance's [`Snapshot`], which only an
/// instance of the same model type can take back (`downcast_ref`).
pub type Saved = Box<dyn std::any::Any + Send>;

/// A model whose instance's snapshot can be saved, serialized and read back.
pub trait Saves: Model + Send {
    /// The model's part of the payload.
    fn write(&self, w: &mut Writer);
    /// The model's part for an instance of the model `like` is, in a snapshot whose instance's
    /// part `head` has been read (its call-sequence state decides what is checked).
    fn read(r: &mut Reader, like: &Self, head: &Snapshot<()>) -> Parse<Self>;
    /// A state of a format before 6 (`magic`, `version`, checked payload), or the reason it is
    /// none this model reads.
    fn read_legacy(magic: &[u8], version: u32, payload: &[u8], like: &Self) -> Parse<Snapshot<Self>>;
}

/// The bytes of any model's snapshot.
pub fn serialize<M: Saves>(s: &Snapshot<M>) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(1800));
    let id = s.model.identifier();
    w.u32(id.len() as u32);
    w.0.extend_from_slice(id.as_bytes());
    w.head(s);
    s.model.write(&mut w);
    frame(&w.0)
}

/// Parse and check bytes from [`serialize`] (or of an older format) for an instance of the model
/// `like` is; the error says what is wrong with them.
pub fn deserialize<M: Saves>(bytes: &[u8], like: &M) -> Parse<Snapshot<M>> {
    let (magic, version, payload) = unframe(bytes)?;
    if magic != MAGIC || version != FORMAT_VERSION {
        return M::read_legacy(magic, version, payload, like);
    }
    let mut r = Reader { bytes: payload, pos: 0 };
    let n = r.u32()? as usize;
    let id = like.identifier();
    let saved_id = r.take(n)?;
    if saved_id != id.as_bytes() {
        return Err(format!("the state is one of {}, this instance is {id}", String::from_utf8_lossy(saved_id)));
    }
    let head = r.head()?;
    let model = M::read(&mut r, like, &head)?;
    r.end()?;
    Ok(head.with(model))
}

/// A payload framed as [`deserialize`] reads it: magic, version, length, payload, checksum.
/// (Public for the fuzzers, which frame arbitrary payloads to get past the checksum.)
pub fn frame(payload: &[u8]) -> Vec<u8> {
    frame_with(MAGIC, payload, FORMAT_VERSION)
}

impl Snapshot<()> {
    fn with<M>(self, model: M) -> Snapshot<M> {
        let Snapshot { state, terminate_requested, model_exchange, experiment, tolerance_param, .. } = self;
        Snapshot { state, terminate_requested, model_exchange, experiment, tolerance_param, model }
    }

    /// Was initialization left (the whole model checked then, the stepper set up)?
    pub(crate) fn initialized(&self) -> bool {
        self.state & (states::INSTANTIATED | states::INITIALIZATION_MODE) == 0
    }

    /// The instance's part in range: what the instance could have been in.
    pub(crate) fn checked(self) -> Parse<Self> {
        restorable_state(self.state)?;
        crate::simulation::check_tolerance(self.tolerance_param)?;
        let e = &self.experiment;
        if let Some(tol) = e.tolerance {
            crate::simulation::check_tolerance(tol)?;
        }
        first_failed(&[
            (e.start_time.is_finite(), "the experiment's start time is not finite"),
            (
                e.stop_time.is_none_or(|s| s.is_finite() && s >= e.start_time),
                "the stop time is not a finite time after the start",
            ),
        ])?;
        Ok(self)
    }
}

/// The first check that failed, as the error.
pub(crate) fn first_failed(checks: &[(bool, &str)]) -> Parse<()> {
    checks.iter().find(|(ok, _)| !ok).map_or(Ok(()), |(_, why)| Err(why.to_string()))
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

pub struct Writer(pub(crate) Vec<u8>);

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
    /// Values with their count first, so that a build with other lists refuses them.
    pub(crate) fn counted(&mut self, v: &[f64]) {
        self.u32(v.len() as u32);
        v.iter().for_each(|&x| self.f64(x));
    }
    /// The instance's part (the companions' format 1 had it in this order too).
    fn head<M>(&mut self, s: &Snapshot<M>) {
        self.u32(s.state);
        self.bool(s.terminate_requested);
        self.bool(s.model_exchange);
        self.experiment(&s.experiment);
        self.f64(s.tolerance_param);
    }
    pub(crate) fn experiment(&mut self, e: &Experiment) {
        self.opt(e.tolerance);
        self.f64(e.start_time);
        self.opt(e.stop_time);
    }
    /// A stepper's whole memory, every model's the same: [`Writer::rosenbrock`], the
    /// dense-output segment, the stiffness switch (absent but for `auto`).
    pub(crate) fn integrator<const N: usize>(&mut self, r: &Rosenbrock<N>, switch: Option<&Switch>) {
        self.rosenbrock(r);
        self.dense(r.stepping.dense.as_ref());
        self.switch(switch);
    }
    /// Tableau, weights, time, state, next h, largest h, the last accepted step (h, error; 0 for
    /// the error of an absent one) and the five counters.
    pub(crate) fn rosenbrock<const N: usize>(&mut self, integ: &Rosenbrock<N>) {
        let tab = tableau::ALL.iter().position(|t| t.name == integ.tableau.name).expect("a known tableau");
        self.u32(tab as u32);
        let st = &integ.stepping;
        self.vec(&st.tol.rtol);
        self.vec(&st.tol.atol);
        self.f64(st.t);
        self.vec(&st.y);
        self.opt(st.h_next);
        self.f64(st.h_max);
        self.opt(integ.last_accepted.map(|(h, _)| h));
        self.f64(integ.last_accepted.map(|(_, e)| e).unwrap_or(0.0));
        let s = &st.stats;
        for c in [s.accepted_steps, s.rejected_steps, s.rhs_evaluations, s.jacobian_evaluations, s.lu_decompositions] {
            self.u64(c);
        }
    }
    /// Present, then the segment (zeros when absent): t0, h, y0, y1, its rows, made by DOP853.
    pub(crate) fn dense<const N: usize>(&mut self, dense: Option<&DenseSegment<N>>) {
        self.bool(dense.is_some());
        let zero = SVector::zeros();
        self.f64(dense.map_or(0.0, |d| d.t0));
        self.f64(dense.map_or(0.0, |d| d.h));
        self.vec(dense.map_or(&zero, |d| &d.y0));
        self.vec(dense.map_or(&zero, |d| &d.y1));
        (0..DENSE_ROWS).for_each(|k| self.vec(dense.map_or(&zero, |d| &d.k[k])));
        self.bool(dense.is_some_and(|d| d.explicit));
    }
    /// Present, then the switch (at rest when absent).
    pub(crate) fn switch(&mut self, switch: Option<&Switch>) {
        let sw = switch.copied().unwrap_or_default();
        self.bool(switch.is_some());
        self.bool(sw.explicit);
        self.u32(sw.stiff_count);
        self.u32(sw.nonstiff_count);
        self.u64(sw.switches);
        self.opt(sw.last_switch.map(|(t, _)| t));
        self.f64(sw.last_switch.map(|(_, hl)| hl).unwrap_or(0.0));
    }
}

pub struct Reader<'a> {
    pub(crate) bytes: &'a [u8],
    pub(crate) pos: usize,
}

pub type Parse<T> = Result<T, String>;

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
    pub(crate) fn vec<const N: usize>(&mut self) -> Parse<SVector<f64, N>> {
        let mut v = SVector::<f64, N>::zeros();
        for x in v.iter_mut() {
            *x = self.f64()?;
        }
        Ok(v)
    }
    /// A count that must be the model's (`expected` of `what`), then as many values into `out`.
    pub(crate) fn counted(&mut self, what: &str, out: &mut [f64]) -> Parse<()> {
        let n = self.u32()? as usize;
        if n != out.len() {
            return Err(format!("the state has {n} {what}, this model {}", out.len()));
        }
        for x in out.iter_mut() {
            *x = self.f64()?;
        }
        Ok(())
    }
    /// Nothing may follow the state.
    pub(crate) fn end(&self) -> Parse<()> {
        match self.bytes.len() - self.pos {
            0 => Ok(()),
            n => Err(format!("{n} bytes left over after the state")),
        }
    }
    fn head(&mut self) -> Parse<Snapshot<()>> {
        let (state, terminate_requested, model_exchange) = (self.u32()?, self.bool()?, self.bool()?);
        let (experiment, tolerance_param) = (self.experiment()?, self.f64()?);
        Snapshot { state, terminate_requested, model_exchange, experiment, tolerance_param, model: () }.checked()
    }
    pub(crate) fn experiment(&mut self) -> Parse<Experiment> {
        Ok(Experiment { tolerance: self.opt()?, start_time: self.f64()?, stop_time: self.opt()? })
    }
    /// What [`Writer::integrator`] wrote, checked.
    pub(crate) fn integrator<const N: usize>(&mut self) -> Parse<(Rosenbrock<N>, Option<Switch>)> {
        let mut r = self.rosenbrock()?;
        r.stepping.dense = self.dense(DENSE_ROWS, true)?;
        Ok((r, self.switch()?))
    }
    /// What [`Writer::rosenbrock`] wrote, every value in the range the stepper could have made
    /// (a checksum only proves that the bytes are as written, not that a writer wrote sense).
    pub(crate) fn rosenbrock<const N: usize>(&mut self) -> Parse<Rosenbrock<N>> {
        let tab = self.u32()? as usize;
        let tab = *tableau::ALL.get(tab).ok_or(format!("tableau {tab} is unknown"))?;
        let tol = Tolerances { rtol: self.vec::<N>()?, atol: self.vec()? };
        let (t, y) = (self.f64()?, self.vec::<N>()?);
        let (h_next, h_max, last_h, last_err) = (self.opt()?, self.f64()?, self.opt()?, self.f64()?);
        let stats = Stats {
            accepted_steps: self.u64()?,
            rejected_steps: self.u64()?,
            rhs_evaluations: self.u64()?,
            jacobian_evaluations: self.u64()?,
            lu_decompositions: self.u64()?,
        };
        let positive = |v: f64| v.is_finite() && v > 0.0;
        first_failed(&[
            // The writer saves 0 for the error of an absent last step: other bits would not
            // survive a round trip (found by fuzzing).
            (last_h.is_some() || last_err.to_bits() == 0, "an absent last step carries an error value"),
            (t.is_finite() && y.iter().all(|v| v.is_finite()), "the saved time or state is not finite"),
            // Relative weights may be zero (the shaft angle is weighted absolutely), absolute ones not.
            (
                tol.rtol.iter().all(|&v| v.is_finite() && v >= 0.0) && tol.atol.iter().all(|&v| positive(v)),
                "a tolerance of the stepper is out of range",
            ),
            (h_next.is_none_or(positive), "the next step size is not positive and finite"),
            (h_max > 0.0 && !h_max.is_nan(), "the largest step size is not positive"),
            (
                last_h.is_none_or(positive) && last_err.is_finite() && last_err >= 0.0,
                "the last step's size or error is out of range",
            ),
        ])?;
        let mut r = Rosenbrock::new(tab, tol, t, y);
        (r.stepping.h_next, r.stepping.h_max, r.stepping.stats) = (h_next, h_max, stats);
        r.last_accepted = last_h.map(|h| (h, last_err));
        Ok(r)
    }
    /// What [`Writer::dense`] wrote; format 4 had `rows` = 3 and no `explicit` flag.
    pub(crate) fn dense<const N: usize>(&mut self, rows: usize, flagged: bool) -> Parse<Option<DenseSegment<N>>> {
        let has_dense = self.bool()?;
        let (t0, h, y0, y1) = (self.f64()?, self.f64()?, self.vec()?, self.vec()?);
        let mut k = [SVector::zeros(); DENSE_ROWS];
        for row in k.iter_mut().take(rows) {
            *row = self.vec()?;
        }
        let explicit = flagged && self.bool()?;
        let d: DenseSegment<N> = DenseSegment { t0, h, y0, y1, k, explicit };
        let mut values =
            [d.t0, d.h].into_iter().chain([&d.y0, &d.y1].into_iter().chain(&d.k).flat_map(|v| v.iter()).copied());
        let rosenbrock_rows_only =
            explicit || d.k[tableau::MAX_DENSE..].iter().all(|row| row.iter().all(|v| v.to_bits() == 0));
        first_failed(&[
            (
                has_dense || (!explicit && values.clone().all(|v| v.to_bits() == 0)),
                "an absent dense-output segment carries values",
            ),
            (rosenbrock_rows_only, "a Rosenbrock dense-output segment carries DOP853's rows"),
            (
                !has_dense || (d.h.is_finite() && d.h > 0.0 && values.all(f64::is_finite)),
                "the dense-output segment is not finite",
            ),
        ])?;
        Ok(has_dense.then_some(d))
    }
    /// What [`Writer::switch`] wrote.
    pub(crate) fn switch(&mut self) -> Parse<Option<Switch>> {
        let (auto, explicit, stiff_count, nonstiff_count) = (self.bool()?, self.bool()?, self.u32()?, self.u32()?);
        let (switches, switch_t, switch_hl) = (self.u64()?, self.opt()?, self.f64()?);
        first_failed(&[
            (
                auto || (!explicit && stiff_count == 0 && nonstiff_count == 0 && switches == 0),
                "a stepper without stiffness switching carries the switch's state",
            ),
            (
                stiff_count < crate::solver::STIFF_TESTS && nonstiff_count <= crate::solver::NONSTIFF_RUN,
                "the stiffness switch's counters are out of range",
            ),
            (
                switch_t.is_none_or(|t| t.is_finite()) && switch_hl.is_finite() && switch_hl >= 0.0,
                "the last switch is not finite",
            ),
            (switch_t.is_some() || switch_hl.to_bits() == 0, "an absent last switch carries a value"),
            ((switches == 0) == switch_t.is_none(), "the switch count does not match the last switch"),
        ])?;
        let last_switch = switch_t.map(|t| (t, switch_hl));
        Ok(auto.then_some(Switch { explicit, stiff_count, nonstiff_count, switches, last_switch }))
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

/// The magic, version and payload of framed bytes; the error says what is wrong with them.
fn unframe(bytes: &[u8]) -> Parse<(&[u8], u32, &[u8])> {
    if bytes.len() < HEADER + TRAILER {
        return Err(format!("{} bytes are too few for a serialized FMU state", bytes.len()));
    }
    if &bytes[..8] != MAGIC && &bytes[..8] != COMPANION_MAGIC {
        return Err("the bytes are not a serialized state of this FMU (wrong magic)".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    if bytes.len() != HEADER + len + TRAILER {
        return Err(format!("{} bytes where the header announces {}", bytes.len(), HEADER + len + TRAILER));
    }
    let payload = &bytes[HEADER..HEADER + len];
    let sum = u64::from_le_bytes(bytes[HEADER + len..].try_into().unwrap());
    if fnv1a(payload) != sum {
        return Err("checksum mismatch: the state is corrupt".into());
    }
    Ok((&bytes[..8], version, payload))
}

/// The refusal of a state that neither this format nor an older one of the model's (`own`) is.
pub(crate) fn unknown_format(magic: &[u8], version: u32, own: (&[u8; 8], std::ops::RangeInclusive<u32>)) -> String {
    if magic != own.0 && !(magic == MAGIC && version > FORMAT_VERSION) {
        return "the state was made by an instance of another model".into();
    }
    let (first, last) = own.1.into_inner();
    format!("format version {version}; this FMU reads versions {first} to {last} and {FORMAT_VERSION}")
}

/// The frame of every serialized state: `magic`, version, length, payload, checksum.
pub(crate) fn frame_with(magic: &[u8; 8], payload: &[u8], version: u32) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER + payload.len() + TRAILER);
    out.extend_from_slice(magic);
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv1a(payload).to_le_bytes());
    out
}
