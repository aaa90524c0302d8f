//! The vibration table's part of a serialized FMU state (see [`super`]), and its formats 4 and 5
//! (release 0.2.0), which had magic and layout of their own.
//!
//! ```text
//! parameters (count u32, values) | gravity_as_printed, external_torque, exact_kinematics (bool) |
//! solver_method u32 | inputs | their rates | integrator | communication point (t, state) |
//! interpolate (bool) | stop time
//! ```

use super::{first_failed, unknown_format, Parse, Reader, Saves, Writer, MAGIC};
use crate::instance::Snapshot;
use crate::model::{Inputs, Params, State, VibrationTable, N_INPUTS, PARAMETERS};
use crate::simulation::Simulation;
use crate::solver::{Auto, Integrator, Rosenbrock, Switch, DENSE_ROWS};
use crate::table::Table;

/// Format 4: the six base-motion inputs of the foundation and their rates follow the three
/// inputs of 3. Format 5: stiffness switching (solver_method auto): the dense-output segment
/// holds six rows and says which method made it, and the switch's memory follows.
const LEGACY: std::ops::RangeInclusive<u32> = 4..=5;

impl Saves for Table {
    fn write(&self, w: &mut Writer) {
        let sim = &self.sim;
        write_parameters(w, sim.model.params());
        w.u32(self.method as u32);
        write_inputs(w, sim);
        w.integrator(sim.integrator.rosenbrock(), sim.integrator.switch());
        write_communication(w, sim);
    }
    /// The table's part of format 6.
    fn read(r: &mut Reader, _like: &Self, head: &Snapshot<()>) -> Parse<Table> {
        let params = read_parameters(r)?;
        let method = read_method(r)?;
        let (inputs, rates) = read_inputs(r, head, &params)?;
        let (rosenbrock, switch) = r.integrator()?;
        Table::restored(params, method, inputs, rates, rosenbrock, switch, read_communication(r)?)
    }
    fn read_legacy(magic: &[u8], version: u32, payload: &[u8], _like: &Self) -> Parse<Snapshot<Self>> {
        read_legacy(magic, version, payload)
    }
}

fn write_parameters(w: &mut Writer, params: &Params) {
    w.counted(&PARAMETERS.iter().map(|info| (info.get)(params)).collect::<Vec<_>>());
    w.bool(params.gravity_as_printed);
    w.bool(params.external_torque);
    w.bool(params.exact_kinematics);
}

fn write_inputs(w: &mut Writer, sim: &Simulation) {
    (0..N_INPUTS).for_each(|k| w.f64(sim.inputs.get(k)));
    sim.rates.iter().for_each(|&r| w.f64(r));
}

fn write_communication(w: &mut Writer, sim: &Simulation) {
    w.f64(sim.t_comm);
    w.vec(&sim.y_comm);
    w.bool(sim.interpolate);
    w.f64(sim.stop_time);
}

fn read_parameters(r: &mut Reader) -> Parse<Params> {
    let mut values = vec![0.0; PARAMETERS.len()];
    r.counted("parameters", &mut values)?;
    let mut params = Params::default();
    PARAMETERS.iter().zip(values).for_each(|(info, v)| (info.set)(&mut params, v));
    (params.gravity_as_printed, params.external_torque, params.exact_kinematics) = (r.bool()?, r.bool()?, r.bool()?);
    params.validate()?;
    Ok(params)
}

fn read_method(r: &mut Reader) -> Parse<usize> {
    let method = r.u32()? as usize;
    if crate::simulation::method_settings(method).is_none() {
        return Err(format!("solver_method {method} is unknown"));
    }
    Ok(method)
}

fn read_inputs(r: &mut Reader, head: &Snapshot<()>, params: &Params) -> Parse<(Inputs, [f64; N_INPUTS])> {
    let mut inputs = Inputs::default();
    for k in 0..N_INPUTS {
        inputs.set(k, r.f64()?);
    }
    if head.initialized() {
        inputs.validate_with(params)?;
    } else {
        // As fmi2SetReal: before initialization ends the supply is checked as a whole later.
        inputs.validate()?;
    }
    let mut rates = [0.0; N_INPUTS];
    for rate in rates.iter_mut() {
        *rate = r.f64()?;
    }
    first_failed(&[(rates.iter().all(|r| r.is_finite()), "an input derivative is not finite")])?;
    Ok((inputs, rates))
}

/// The communication point: (t, state, interpolate, stop time).
type Communication = (f64, State, bool, f64);

fn read_communication(r: &mut Reader) -> Parse<Communication> {
    Ok((r.f64()?, r.vec()?, r.bool()?, r.f64()?))
}

impl Table {
    fn restored(
        params: Params,
        method: usize,
        inputs: Inputs,
        rates: [f64; N_INPUTS],
        rosenbrock: Rosenbrock<{ crate::model::N_STATES }>,
        switch: Option<Switch>,
        (t_comm, y_comm, interpolate, stop_time): Communication,
    ) -> Parse<Table> {
        let t = rosenbrock.stepping.t;
        first_failed(&[
            (
                t_comm.is_finite() && t_comm <= t && y_comm.iter().all(|v| v.is_finite()),
                "the saved time or state is not finite",
            ),
            (stop_time >= t_comm && !stop_time.is_nan(), "the stop time lies before the communication time"),
        ])?;
        let integrator = match switch {
            Some(switch) => Integrator::Auto(Auto { rosenbrock, switch }),
            None => Integrator::Rosenbrock(rosenbrock),
        };
        let model = VibrationTable::new(params);
        let sim = Simulation { model, inputs, rates, integrator, t_comm, y_comm, interpolate, stop_time };
        Ok(Table { sim, method })
    }
}

/// A state of format 4 or 5: the instance's part spread among the table's, the communication
/// point before the dense-output segment.
fn read_legacy(magic: &[u8], version: u32, payload: &[u8]) -> Parse<Snapshot<Table>> {
    if magic != MAGIC || !LEGACY.contains(&version) {
        return Err(unknown_format(magic, version, (MAGIC, LEGACY)));
    }
    let r = &mut Reader { bytes: payload, pos: 0 };
    let state = r.u32()?;
    let params = read_parameters(r)?;
    let tolerance_param = r.f64()?;
    let method = read_method(r)?;
    let experiment = r.experiment()?;
    let (terminate_requested, model_exchange) = (r.bool()?, r.bool()?);
    let head = Snapshot { state, terminate_requested, model_exchange, experiment, tolerance_param, model: () };
    let head = head.checked()?;
    let (inputs, rates) = read_inputs(r, &head, &params)?;
    let mut rosenbrock = r.rosenbrock()?;
    let communication = read_communication(r)?;
    let (rows, flagged) = if version >= 5 { (DENSE_ROWS, true) } else { (3, false) };
    rosenbrock.stepping.dense = r.dense(rows, flagged)?;
    let switch = if version >= 5 { r.switch()? } else { None };
    r.end()?;
    let table = Table::restored(params, method, inputs, rates, rosenbrock, switch, communication)?;
    Ok(head.with(table))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::saved::{frame, frame_with, serialize, FORMAT_VERSION};
    use crate::instance::{states, Experiment};
    use crate::solver::Stepper;

    /// A format-4 or -5 payload framed (the tests frame older payloads so).
    fn frame_as(payload: &[u8], version: u32) -> Vec<u8> {
        frame_with(MAGIC, payload, version)
    }

    fn deserialize(bytes: &[u8]) -> Parse<Snapshot<Table>> {
        crate::instance::saved::deserialize(bytes, &Table::default())
    }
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
        sim.run_to(0.05).unwrap();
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
        a.run_to(0.1).unwrap();
        b.run_to(0.1).unwrap();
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
        // A state in format 5 (release 0.2.0's) reads, and reads back the same in format 6.
        let v5 = deserialize(&include_bytes!("../../../fuzz/seeds/deserialize/state-raw-v5")[1..]).unwrap();
        assert_eq!(deserialize(&serialize(&v5)).unwrap(), v5);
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
    /// restores with Rodas5P, no switching, and steps on; it serializes again in the current format.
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
