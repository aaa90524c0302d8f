//! The vibration table's serialized FMU state, magic "VTFMUSTA" in the frame of [`super`].
//!
//! The payload lists every field of a [`Snapshot`] in a fixed order (see `write_snapshot`):
//! call-sequence state, parameters (their count first, so a build with other parameters refuses
//! the bytes), solver settings, experiment, inputs and their rates, and the whole integrator
//! memory (time, state, next step size, controller history, counters, dense-output segment).
//! A state saved in one process restores in another and steps on bit for bit.

use super::{frame_with, restorable_state, unframe, Parse, Reader, Writer};
use crate::instance::{states, Experiment, Snapshot};
use crate::model::{Inputs, Params, State, VibrationTable, N_INPUTS, N_STATES, PARAMETERS};
use crate::simulation::Simulation;
use crate::solver::{tableau, Auto, DenseSegment, Integrator, Rosenbrock, Stepper, Switch, Tolerances, DENSE_ROWS};
use crate::table::Table;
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

fn write_snapshot(w: &mut Writer, s: &Snapshot<Table>) {
    w.u32(s.state);
    w.u32(PARAMETERS.len() as u32);
    for info in PARAMETERS {
        w.f64((info.get)(s.model.sim.model.params()));
    }
    w.bool(s.model.sim.model.params().gravity_as_printed);
    w.bool(s.model.sim.model.params().external_torque);
    w.bool(s.model.sim.model.params().exact_kinematics);
    w.f64(s.tolerance_param);
    w.u32(s.model.method as u32);
    w.opt(s.experiment.tolerance);
    w.f64(s.experiment.start_time);
    w.opt(s.experiment.stop_time);
    w.bool(s.terminate_requested);
    w.bool(s.model_exchange);
    let sim = &s.model.sim;
    (0..N_INPUTS).for_each(|k| w.f64(sim.inputs.get(k)));
    sim.rates.iter().for_each(|&r| w.f64(r));
    let rosenbrock = sim.integrator.rosenbrock();
    let st = sim.integrator.stepping();
    let tab = tableau::ALL.iter().position(|t| t.name == rosenbrock.tableau.name).expect("a known tableau");
    w.u32(tab as u32);
    w.vec(&st.tol.rtol);
    w.vec(&st.tol.atol);
    w.f64(st.t);
    w.vec(&st.y);
    w.history(rosenbrock);
    w.f64(sim.t_comm);
    w.vec(&sim.y_comm);
    w.bool(sim.interpolate);
    w.f64(sim.stop_time);
    w.bool(st.dense.is_some());
    let dense = st.dense.unwrap_or(DenseSegment {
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
    // A stepper without switching writes a switch at rest (as format 5 did).
    let switch = sim.integrator.switch();
    let sw = switch.copied().unwrap_or_default();
    w.bool(switch.is_some());
    w.bool(sw.explicit);
    w.u32(sw.stiff_count);
    w.u32(sw.nonstiff_count);
    w.u64(sw.switches);
    w.opt(sw.last_switch.map(|(t, _)| t));
    w.f64(sw.last_switch.map(|(_, hl)| hl).unwrap_or(0.0));
}

fn read_snapshot(r: &mut Reader, version: u32) -> Parse<Snapshot<Table>> {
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
    let tol = Tolerances { rtol: r.vec::<N_STATES>()?, atol: r.vec()? };
    let t = r.f64()?;
    let y: State = r.vec()?;
    let (h_next, h_max, last_h, last_err, stats) = r.history()?;
    let t_comm = r.f64()?;
    let y_comm: State = r.vec()?;
    let interpolate = r.bool()?;
    let stop_time = r.f64()?;
    let has_dense = r.bool()?;
    let (t0, h, y0, y1): (f64, f64, State, State) = (r.f64()?, r.f64()?, r.vec()?, r.vec()?);
    let rows = if version >= 5 { DENSE_ROWS } else { 3 };
    let mut k = [State::zeros(); DENSE_ROWS];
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
    let mut rosenbrock = Rosenbrock::new(integ_tab, tol, t, y);
    rosenbrock.stepping.h_next = h_next;
    rosenbrock.stepping.h_max = h_max;
    rosenbrock.last_accepted = last_h.map(|h| (h, last_err));
    rosenbrock.stepping.stats = stats;
    rosenbrock.stepping.dense = has_dense.then_some(dense);
    let integrator = if auto {
        let last_switch = switch_t.map(|t| (t, switch_hl));
        let switch = Switch { explicit, stiff_count, nonstiff_count, switches, last_switch };
        Integrator::Auto(Auto { rosenbrock, switch })
    } else {
        Integrator::Rosenbrock(rosenbrock)
    };
    let sim = Simulation {
        model: VibrationTable::new(params),
        inputs,
        rates,
        integrator,
        t_comm,
        y_comm,
        interpolate,
        stop_time,
    };
    Ok(Snapshot {
        state,
        tolerance_param,
        experiment,
        terminate_requested,
        model_exchange,
        model: Table { sim, method },
    })
}

/// The bytes of a snapshot.
pub fn serialize(s: &Snapshot<Table>) -> Vec<u8> {
    let mut payload = Writer(Vec::with_capacity(1600));
    write_snapshot(&mut payload, s);
    frame(&payload.0)
}

/// A payload framed as [`deserialize`] reads it: magic, version, length, payload, checksum.
/// (Public for the fuzzer, which frames arbitrary payloads to get past the checksum.)
pub fn frame(payload: &[u8]) -> Vec<u8> {
    frame_as(payload, FORMAT_VERSION)
}

/// A payload framed with the given format version (the tests frame older payloads so).
pub fn frame_as(payload: &[u8], version: u32) -> Vec<u8> {
    frame_with(MAGIC, payload, version)
}

/// Parse and check bytes from [`serialize`]; the error says what is wrong with them.
pub fn deserialize(bytes: &[u8]) -> Result<Snapshot<Table>, String> {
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

    fn running() -> Snapshot<Table> {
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
            experiment: Experiment { tolerance: Some(1e-7), start_time: 0.0, stop_time: None },
            terminate_requested: false,
            model_exchange: false,
            model: Table { sim, method: 0 },
        }
    }

    #[test]
    fn round_trip_is_exact_and_steps_on_bit_for_bit() {
        let s = running();
        let back = deserialize(&serialize(&s)).unwrap();
        assert_eq!(back, s);
        let (mut a, mut b) = (s.model.sim, back.model.sim);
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
        type Poison = fn(&mut Snapshot<Table>);
        let poison: [(&str, Poison); 10] = [
            ("tolerance", |s| s.experiment.tolerance = Some(-1.0)),
            ("start time", |s| s.experiment.start_time = f64::NAN),
            ("stop time", |s| s.experiment.stop_time = Some(-5.0)),
            ("input derivative", |s| s.model.sim.rates[1] = f64::INFINITY),
            ("tolerance of the stepper", |s| s.model.sim.integrator.stepping_mut().tol.atol[3] = 0.0),
            ("next step", |s| s.model.sim.integrator.stepping_mut().h_next = Some(-1e-3)),
            ("largest step", |s| s.model.sim.integrator.stepping_mut().h_max = f64::NAN),
            ("last step", |s| match &mut s.model.sim.integrator {
                Integrator::Rosenbrock(r) => r.last_accepted = Some((1e-3, f64::NAN)),
                Integrator::Auto(a) => a.rosenbrock.last_accepted = Some((1e-3, f64::NAN)),
            }),
            ("stop time lies", |s| s.model.sim.stop_time = -1.0),
            ("dense-output", |s| s.model.sim.integrator.stepping_mut().dense.as_mut().unwrap().k[1][4] = f64::NAN),
        ];
        for (what, change) in poison {
            let mut snap = running();
            assert!(snap.model.sim.integrator.stepping().dense.is_some());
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
        let raw = include_bytes!("../../../fuzz/seeds/deserialize/state-raw");
        assert!(deserialize(&raw[1..]).is_ok(), "{:?}", deserialize(&raw[1..]).err());
        let framed = include_bytes!("../../../fuzz/seeds/deserialize/state-framed");
        assert!(deserialize(&frame(&framed[1..])).is_ok());
        // The regressions the fuzzer found are version 4 payloads.
        let regression = include_bytes!("../../../fuzz/seeds/deserialize/regression-absent-optional-with-value");
        let err = deserialize(&frame_as(&regression[1..], 4)).unwrap_err();
        assert!(!err.contains("parameters") && !err.contains("version"), "{err}");
        // A state the fuzzer found accepted but not round-tripping: the error of an absent last
        // step set to a non-zero value. Refused now, for that reason.
        let found = include_bytes!("../../../fuzz/seeds/deserialize/regression-absent-last-step-with-error");
        let err = deserialize(&frame_as(&found[1..], 4)).unwrap_err();
        assert!(err.contains("absent last step"), "{err}");
    }

    /// States of format version 4 (the one before stiffness switching) are still read (issue
    /// 21): `state-raw-v4` was serialized by a running instance of that format. It
    /// restores with Rodas5P, no switching, and steps on; it serializes again as version 5.
    #[test]
    fn a_version_4_state_is_still_read() {
        let old = include_bytes!("../../../fuzz/seeds/deserialize/state-raw-v4");
        assert_eq!(u32::from_le_bytes(old[9..13].try_into().unwrap()), 4);
        let snap = deserialize(&old[1..]).expect("a v4 state");
        assert!(snap.model.sim.integrator.switch().is_none());
        let again = serialize(&snap);
        assert_eq!(u32::from_le_bytes(again[8..12].try_into().unwrap()), FORMAT_VERSION);
        assert_eq!(deserialize(&again).unwrap(), snap);
        let core = crate::instance::Core::new("v4".into(), &crate::fmi2::DIALECT, None, false);
        let mut inst = crate::instance::Instance::new(core, Table::default(), false);
        inst.now = snap;
        let t = inst.now.model.sim.t_comm;
        assert!(inst.do_step(t, 0.01).is_ok());
    }
}
