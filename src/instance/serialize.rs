//! The serialized FMU state: explicit, versioned, pointer-free, little-endian.
//!
//! ```text
//! magic "VTFMUSTA" (8 bytes) | format version u32 | payload length u32 | payload | FNV-1a 64 of payload
//! ```
//! The payload lists every field of a [`Snapshot`] in a fixed order (see `write_snapshot`):
//! call-sequence state, parameters (their count first, so a build with other parameters refuses
//! the bytes), solver settings, experiment, inputs and their rates, and the whole integrator
//! memory (time, state, next step size, controller history, counters, dense-output segment).
//! A state saved in one process restores in another and steps on bit for bit.

use super::{states, Experiment, Snapshot};
use crate::model::{Inputs, Params, VibrationTable, N_INPUTS, N_STATES, PARAMETERS};
use crate::simulation::Simulation;
use crate::solver::{tableau, DenseSegment, Rosenbrock, Stats, Tolerances, DENSE_ROWS};
use nalgebra::SVector;

const MAGIC: &[u8; 8] = b"VTFMUSTA";
/// 3: the motor parameter omega_nom joined the parameters (v2 states are refused: their
/// parameter set and motor law are another build's). 4: the six base-motion inputs of the
/// foundation and their rates follow the three inputs of v3. 5: stiffness switching
/// (solver_method auto): the dense-output segment holds six rows and says which method made it,
/// and the switch's memory follows (on or off, active method, its counters); v4 states, which
/// predate it, are still read (no switching, a Rosenbrock segment).
pub const FORMAT_VERSION: u32 = 5;
const OLDEST_READ: u32 = 4;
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
    pub(crate) fn vec(&mut self, v: &SVector<f64, N_STATES>) {
        v.iter().for_each(|&x| self.f64(x));
    }
    /// A stepper's step-size history and counters: next h, largest h, the last accepted step
    /// (h, error; 0 for the error of an absent one) and the five counters. Every model's state
    /// has them in this order.
    pub(crate) fn history<const N: usize>(&mut self, integ: &Rosenbrock<N>) {
        self.opt(integ.h_next);
        self.f64(integ.h_max);
        self.opt(integ.last_accepted.map(|(h, _)| h));
        self.f64(integ.last_accepted.map(|(_, e)| e).unwrap_or(0.0));
        let st = &integ.stats;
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
    pub(crate) fn vec(&mut self) -> Parse<SVector<f64, N_STATES>> {
        let mut v = SVector::<f64, N_STATES>::zeros();
        for x in v.iter_mut() {
            *x = self.f64()?;
        }
        Ok(v)
    }
}

fn write_snapshot(w: &mut Writer, s: &Snapshot) {
    w.u32(s.state);
    w.u32(PARAMETERS.len() as u32);
    for info in PARAMETERS {
        w.f64((info.get)(s.sim.model.params()));
    }
    w.bool(s.sim.model.params().gravity_as_printed);
    w.bool(s.sim.model.params().external_torque);
    w.bool(s.sim.model.params().exact_kinematics);
    w.f64(s.tolerance_param);
    w.u32(s.method as u32);
    w.opt(s.experiment.tolerance);
    w.f64(s.experiment.start_time);
    w.opt(s.experiment.stop_time);
    w.bool(s.terminate_requested);
    w.bool(s.model_exchange);
    let sim = &s.sim;
    (0..N_INPUTS).for_each(|k| w.f64(sim.inputs.get(k)));
    sim.rates.iter().for_each(|&r| w.f64(r));
    let integ = &sim.integrator;
    let tab = tableau::ALL.iter().position(|t| t.name == integ.tableau.name).expect("a known tableau");
    w.u32(tab as u32);
    w.vec(&integ.tol.rtol);
    w.vec(&integ.tol.atol);
    w.f64(integ.t);
    w.vec(&integ.y);
    w.history(integ);
    w.f64(sim.t_comm);
    w.vec(&sim.y_comm);
    w.bool(sim.interpolate);
    w.f64(sim.stop_time);
    w.bool(integ.dense.is_some());
    let dense = integ.dense.unwrap_or(DenseSegment {
        t0: 0.0,
        h: 0.0,
        y0: SVector::zeros(),
        y1: SVector::zeros(),
        k: [SVector::zeros(); DENSE_ROWS],
        explicit: false,
    });
    w.f64(dense.t0);
    w.f64(dense.h);
    w.vec(&dense.y0);
    w.vec(&dense.y1);
    // v4's three rows, then v5's.
    dense.k.iter().for_each(|k| w.vec(k));
    w.bool(dense.explicit);
    w.bool(integ.auto);
    w.bool(integ.explicit);
    w.u32(integ.stiff_count);
    w.u32(integ.nonstiff_count);
    w.u64(integ.switches);
    w.opt(integ.last_switch.map(|(t, _)| t));
    w.f64(integ.last_switch.map(|(_, hl)| hl).unwrap_or(0.0));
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

fn read_snapshot(r: &mut Reader, version: u32) -> Parse<Snapshot> {
    let state = restorable_state(r.u32()?)?;
    let n_params = r.u32()? as usize;
    if n_params != PARAMETERS.len() {
        return Err(format!("the state has {n_params} parameters, this FMU {}", PARAMETERS.len()));
    }
    let mut params = Params::default();
    for info in PARAMETERS {
        (info.set)(&mut params, r.f64()?);
    }
    params.gravity_as_printed = r.bool()?;
    params.external_torque = r.bool()?;
    params.exact_kinematics = r.bool()?;
    params.validate()?;
    let tolerance_param = r.f64()?;
    crate::simulation::check_tolerance(tolerance_param)?;
    let method = r.u32()? as usize;
    if method >= crate::simulation::METHODS {
        return Err(format!("solver_method {method} is unknown"));
    }
    let experiment = Experiment { tolerance: r.opt()?, start_time: r.f64()?, stop_time: r.opt()? };
    let terminate_requested = r.bool()?;
    let model_exchange = r.bool()?;
    let mut inputs = Inputs::default();
    for k in 0..N_INPUTS {
        inputs.set(k, r.f64()?);
    }
    if state & (states::INSTANTIATED | states::INITIALIZATION_MODE) != 0 {
        // As fmi2SetReal: before initialization ends the supply is checked as a whole later.
        inputs.validate()?;
    } else {
        inputs.validate_with(&params)?;
    }
    let mut rates = [0.0; N_INPUTS];
    for rate in rates.iter_mut() {
        *rate = r.f64()?;
    }
    let integ_tab = r.u32()? as usize;
    let integ_tab = *tableau::ALL.get(integ_tab).ok_or(format!("tableau {integ_tab} is unknown"))?;
    let tol = Tolerances { rtol: r.vec()?, atol: r.vec()? };
    let t = r.f64()?;
    let y = r.vec()?;
    let (h_next, h_max, last_h, last_err, stats) = r.history()?;
    let t_comm = r.f64()?;
    let y_comm = r.vec()?;
    let interpolate = r.bool()?;
    let stop_time = r.f64()?;
    let has_dense = r.bool()?;
    let (t0, h, y0, y1) = (r.f64()?, r.f64()?, r.vec()?, r.vec()?);
    let rows = if version >= 5 { DENSE_ROWS } else { 3 };
    let mut k = [SVector::zeros(); DENSE_ROWS];
    for row in k.iter_mut().take(rows) {
        *row = r.vec()?;
    }
    let segment_explicit = version >= 5 && r.bool()?;
    let dense = DenseSegment { t0, h, y0, y1, k, explicit: segment_explicit };
    let segment_values = || {
        [dense.t0, dense.h]
            .into_iter()
            .chain([&dense.y0, &dense.y1].into_iter().chain(dense.k.iter()).flat_map(|v| v.iter().copied()))
    };
    if !has_dense && (segment_explicit || segment_values().any(|v| v.to_bits() != 0)) {
        return Err("an absent dense-output segment carries values".into());
    }
    if !segment_explicit && dense.k[tableau::MAX_DENSE..].iter().any(|row| row.iter().any(|v| v.to_bits() != 0)) {
        return Err("a Rosenbrock dense-output segment carries DOP853's rows".into());
    }
    let (auto, explicit, stiff_count, nonstiff_count, switches, switch_t, switch_hl) = if version >= 5 {
        (r.bool()?, r.bool()?, r.u32()?, r.u32()?, r.u64()?, r.opt()?, r.f64()?)
    } else {
        (false, false, 0, 0, 0, None, 0.0)
    };
    let switch_checks = [
        (auto || !explicit, "DOP853 is active without stiffness switching"),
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
    ];
    if let Some((_, why)) = switch_checks.iter().find(|(ok, _)| !ok) {
        return Err(why.to_string());
    }
    if last_h.is_none() && last_err.to_bits() != 0 {
        // The writer saves 0 for the error of an absent last step: other bits would not survive
        // a round trip (found by fuzzing).
        return Err("an absent last step carries an error value".into());
    }
    if !t.is_finite() || !t_comm.is_finite() || t_comm > t || !y.iter().chain(y_comm.iter()).all(|v| v.is_finite()) {
        return Err("the saved time or state is not finite".into());
    }
    // Everything else the stepper will compute with must be in the range it could have produced.
    // (A checksum only proves that the bytes are as written, not that a writer wrote sense.)
    if let Some(tol) = experiment.tolerance {
        crate::simulation::check_tolerance(tol)?;
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let checks: [(bool, &str); 9] = [
        (experiment.start_time.is_finite(), "the experiment's start time is not finite"),
        (
            experiment.stop_time.is_none_or(|s| s.is_finite() && s >= experiment.start_time),
            "the stop time is not a finite time after the start",
        ),
        (rates.iter().all(|r| r.is_finite()), "an input derivative is not finite"),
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
        (stop_time >= t_comm && !stop_time.is_nan(), "the stop time lies before the communication time"),
        (
            !has_dense || (positive(dense.h) && segment_values().all(f64::is_finite)),
            "the dense-output segment is not finite",
        ),
    ];
    if let Some((_, why)) = checks.iter().find(|(ok, _)| !ok) {
        return Err(why.to_string());
    }
    let mut integrator = Rosenbrock::new(integ_tab, tol, t, y);
    integrator.h_next = h_next;
    integrator.h_max = h_max;
    integrator.last_accepted = last_h.map(|h| (h, last_err));
    integrator.stats = stats;
    integrator.dense = has_dense.then_some(dense);
    integrator.auto = auto;
    integrator.explicit = explicit;
    integrator.stiff_count = stiff_count;
    integrator.nonstiff_count = nonstiff_count;
    integrator.switches = switches;
    integrator.last_switch = switch_t.map(|t| (t, switch_hl));
    Ok(Snapshot {
        state,
        tolerance_param,
        method,
        experiment,
        sim: Simulation {
            model: VibrationTable::new(params),
            inputs,
            rates,
            integrator,
            t_comm,
            y_comm,
            interpolate,
            stop_time,
        },
        terminate_requested,
        model_exchange,
    })
}

/// The bytes of a snapshot.
pub fn serialize(s: &Snapshot) -> Vec<u8> {
    let mut payload = Writer(Vec::with_capacity(1600));
    write_snapshot(&mut payload, s);
    frame(&payload.0)
}

/// A payload framed as [`deserialize`] reads it: magic, version, length, payload, checksum.
/// (Public for the fuzzer, which frames arbitrary payloads to get past the checksum.)
pub fn frame(payload: &[u8]) -> Vec<u8> {
    frame_as(payload, FORMAT_VERSION)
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

/// A payload framed with the given format version (the tests frame older payloads so).
pub fn frame_as(payload: &[u8], version: u32) -> Vec<u8> {
    frame_with(MAGIC, payload, version)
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

/// Parse and check bytes from [`serialize`]; the error says what is wrong with them.
pub fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
    let (version, payload) = unframe(bytes, MAGIC, OLDEST_READ..=FORMAT_VERSION)?;
    let mut reader = Reader { bytes: payload, pos: 0 };
    let snapshot = read_snapshot(&mut reader, version)?;
    if reader.pos != payload.len() {
        return Err(format!("{} bytes left over after the state", payload.len() - reader.pos));
    }
    Ok(snapshot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::SolverSettings;

    fn running() -> Snapshot {
        let params = Params { m_load: 50.0, gravity_as_printed: true, ..Params::default() };
        let mut sim = Simulation::new(
            VibrationTable::new(params),
            Inputs::default(),
            &SolverSettings::default(),
            0.0,
            crate::model::State::zeros(),
        );
        // Interpolating, so that the state carries a dense-output segment too.
        sim.interpolate = true;
        sim.advance_to(0.05).unwrap();
        Snapshot {
            state: states::STEP_COMPLETE,
            tolerance_param: 1e-6,
            method: 0,
            experiment: Experiment { tolerance: Some(1e-7), start_time: 0.0, stop_time: None },
            sim,
            terminate_requested: false,
            model_exchange: false,
        }
    }

    #[test]
    fn round_trip_is_exact_and_steps_on_bit_for_bit() {
        let s = running();
        let back = deserialize(&serialize(&s)).unwrap();
        assert_eq!(back, s);
        let (mut a, mut b) = (s.sim, back.sim);
        a.advance_to(0.1).unwrap();
        b.advance_to(0.1).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_refused() {
        let bytes = serialize(&running());
        for n in 0..bytes.len() {
            assert!(deserialize(&bytes[..n]).is_err(), "truncated to {n}");
        }
        for i in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[i] ^= 0x40;
            assert!(deserialize(&bad).is_err(), "flipped byte {i}");
        }
    }

    /// Issue 10, item 10: values the stepper computes with are range-checked, each on its own
    /// (the bytes are re-serialized with a valid checksum, so only the range check can refuse).
    #[test]
    fn out_of_range_saved_values_are_refused() {
        type Poison = fn(&mut Snapshot);
        let poison: [(&str, Poison); 10] = [
            ("tolerance", |s| s.experiment.tolerance = Some(-1.0)),
            ("start time", |s| s.experiment.start_time = f64::NAN),
            ("stop time", |s| s.experiment.stop_time = Some(-5.0)),
            ("input derivative", |s| s.sim.rates[1] = f64::INFINITY),
            ("tolerance of the stepper", |s| s.sim.integrator.tol.atol[3] = 0.0),
            ("next step", |s| s.sim.integrator.h_next = Some(-1e-3)),
            ("largest step", |s| s.sim.integrator.h_max = f64::NAN),
            ("last step", |s| s.sim.integrator.last_accepted = Some((1e-3, f64::NAN))),
            ("stop time lies", |s| s.sim.stop_time = -1.0),
            ("dense-output", |s| s.sim.integrator.dense.as_mut().unwrap().k[1][4] = f64::NAN),
        ];
        for (what, change) in poison {
            let mut snap = running();
            assert!(snap.sim.integrator.dense.is_some());
            change(&mut snap);
            let err = deserialize(&serialize(&snap)).expect_err(what);
            assert!(err.contains(what), "{what}: {err}");
        }
    }

    #[test]
    fn foreign_bytes_and_other_versions_are_refused() {
        assert!(deserialize(b"definitely not an FMU state, just some text").unwrap_err().contains("magic"));
        let mut bytes = serialize(&running());
        bytes[8] = 99;
        assert!(deserialize(&bytes).unwrap_err().contains("version"));
    }

    #[test]
    fn the_fuzzing_seeds_are_states_of_this_format() {
        // fuzz/seeds/deserialize: a leading mode byte (0 raw, 1 framed payload), then a state
        // serialized by a running instance; the seeds must reach the field parser, not stop at
        // the version or the parameter count.
        let raw = include_bytes!("../../fuzz/seeds/deserialize/state-raw");
        assert!(deserialize(&raw[1..]).is_ok(), "{:?}", deserialize(&raw[1..]).err());
        let framed = include_bytes!("../../fuzz/seeds/deserialize/state-framed");
        assert!(deserialize(&frame(&framed[1..])).is_ok());
        // The regressions the fuzzer found are version 4 payloads.
        let regression = include_bytes!("../../fuzz/seeds/deserialize/regression-absent-optional-with-value");
        let err = deserialize(&frame_as(&regression[1..], 4)).unwrap_err();
        assert!(!err.contains("parameters") && !err.contains("version"), "{err}");
        // A state the fuzzer found accepted but not round-tripping: the error of an absent last
        // step set to a non-zero value. Refused now, for that reason.
        let found = include_bytes!("../../fuzz/seeds/deserialize/regression-absent-last-step-with-error");
        let err = deserialize(&frame_as(&found[1..], 4)).unwrap_err();
        assert!(err.contains("absent last step"), "{err}");
    }

    /// States of format version 4 (the one before stiffness switching) are still read (issue
    /// 21): `state-raw-v4` was serialized by a running instance of that format. It
    /// restores with Rodas5P, no switching, and steps on; it serializes again as version 5.
    #[test]
    fn a_version_4_state_is_still_read() {
        let old = include_bytes!("../../fuzz/seeds/deserialize/state-raw-v4");
        assert_eq!(u32::from_le_bytes(old[9..13].try_into().unwrap()), 4);
        let snap = deserialize(&old[1..]).expect("a v4 state");
        assert!(!snap.sim.integrator.auto && !snap.sim.integrator.explicit);
        let again = serialize(&snap);
        assert_eq!(u32::from_le_bytes(again[8..12].try_into().unwrap()), FORMAT_VERSION);
        assert_eq!(deserialize(&again).unwrap(), snap);
        let mut inst = super::super::Instance::new("v4".into(), super::super::Api::Fmi2, None, false, false);
        inst.now = snap;
        let t = inst.now.sim.t_comm;
        assert!(inst.do_step(t, 0.01).is_ok());
    }
}
