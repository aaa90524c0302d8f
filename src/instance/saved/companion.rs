//! A companion's serialized FMU state: the frame of [`super`] with the companions' own magic, and a payload that names the model first, so that a state restores
//! only into an instance of the model that made it.
//!
//! ```text
//! payload: model u8 | call-sequence state u32 | terminate, model exchange (bool) | experiment |
//!          tolerance | parameters (count u32, values) | inputs (count u32, values) |
//!          integrator: t, states (count u32, values), next h, largest h, last step (h, error),
//!          counters (5 x u64)
//! ```

use super::{frame_with, restorable_state, unframe, Parse, Reader, Writer};
use crate::companions::{check_range, tolerances, CState, Companion, Kind, DEFAULT_TOLERANCE, KINDS};
use crate::instance::{states, Experiment, Snapshot};
use crate::solver::{tableau, Rosenbrock};

const MAGIC: &[u8; 8] = b"VTCOMPST";
pub const FORMAT_VERSION: u32 = 1;

pub fn serialize(s: &Snapshot<Companion>) -> Vec<u8> {
    let model = s.model.kind.model();
    let mut w = Writer(Vec::with_capacity(512));
    w.u8(s.model.kind as u8);
    w.u32(s.state);
    w.bool(s.terminate_requested);
    w.bool(s.model_exchange);
    w.opt(s.experiment.tolerance);
    w.f64(s.experiment.start_time);
    w.opt(s.experiment.stop_time);
    w.f64(s.tolerance_param);
    let (np, nu, nx) = (model.parameters().len(), model.inputs().len(), model.states().len());
    w.u32(np as u32);
    s.model.values.p[..np].iter().for_each(|&v| w.f64(v));
    w.u32(nu as u32);
    s.model.values.u[..nu].iter().for_each(|&v| w.f64(v));
    let integ = &s.model.integrator;
    w.f64(integ.stepping.t);
    w.u32(nx as u32);
    integ.stepping.y.as_slice()[..nx].iter().for_each(|&v| w.f64(v));
    w.history(integ);
    frame_with(MAGIC, &w.0, FORMAT_VERSION)
}

/// A count in the state that must be the model's.
fn count(r: &mut Reader, what: &str, expected: usize) -> Parse<()> {
    let n = r.u32()? as usize;
    if n == expected {
        Ok(())
    } else {
        Err(format!("the state has {n} {what}, this model {expected}"))
    }
}

/// A payload framed as [`deserialize`] reads it (for the fuzzer, past the checksum).
pub fn frame(payload: &[u8]) -> Vec<u8> {
    frame_with(MAGIC, payload, FORMAT_VERSION)
}

/// Parse and check bytes from [`serialize`] for an instance of model `kind`.
pub fn deserialize(bytes: &[u8], kind: Kind) -> Result<Snapshot<Companion>, String> {
    let (_, payload) = unframe(bytes, MAGIC, FORMAT_VERSION..=FORMAT_VERSION)?;
    let mut r = Reader { bytes: payload, pos: 0 };
    let saved_kind = r.u8()? as usize;
    let saved_kind = *KINDS.get(saved_kind).ok_or(format!("model {saved_kind} is unknown"))?;
    if saved_kind != kind {
        return Err(format!(
            "the state is one of {}, this instance is {}",
            saved_kind.model().identifier(),
            kind.model().identifier()
        ));
    }
    let model = kind.model();
    let mut s = Snapshot::fresh(Companion::new(kind), false);
    s.state = restorable_state(r.u32()?)?;
    s.terminate_requested = r.bool()?;
    s.model_exchange = r.bool()?;
    s.experiment = Experiment { tolerance: r.opt()?, start_time: r.f64()?, stop_time: r.opt()? };
    s.tolerance_param = r.f64()?;
    crate::simulation::check_tolerance(s.tolerance_param)?;
    if let Some(tol) = s.experiment.tolerance {
        crate::simulation::check_tolerance(tol)?;
    }
    let experiment_ok = s.experiment.start_time.is_finite()
        && s.experiment.stop_time.is_none_or(|t| t.is_finite() && t >= s.experiment.start_time);
    if !experiment_ok {
        return Err("the experiment's times are not finite or out of order".into());
    }
    count(&mut r, "parameters", model.parameters().len())?;
    for (k, q) in model.parameters().iter().enumerate() {
        s.model.values.p[k] = r.f64()?;
        check_range(q, s.model.values.p[k])?;
    }
    count(&mut r, "inputs", model.inputs().len())?;
    for (k, q) in model.inputs().iter().enumerate() {
        s.model.values.u[k] = r.f64()?;
        check_range(q, s.model.values.u[k])?;
    }
    if s.state & (states::INSTANTIATED | states::INITIALIZATION_MODE) == 0 {
        model.check(&s.model.values)?;
    }
    let t = r.f64()?;
    count(&mut r, "states", model.states().len())?;
    let mut y = CState::zeros();
    for v in y.iter_mut().take(model.states().len()) {
        *v = r.f64()?;
    }
    let (h_next, h_max, last_h, last_err, stats) = r.history()?;
    if r.pos != payload.len() {
        return Err(format!("{} bytes left over after the state", payload.len() - r.pos));
    }
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let checks = [
        (t.is_finite() && y.iter().all(|v| v.is_finite()), "the saved time or state is not finite"),
        (h_next.is_none_or(positive), "the next step size is not positive and finite"),
        (h_max > 0.0 && !h_max.is_nan(), "the largest step size is not positive"),
        (
            last_h.is_none_or(positive) && last_err.is_finite() && last_err >= 0.0,
            "the last step's size or error is out of range",
        ),
        (last_h.is_some() || last_err.to_bits() == 0, "an absent last step carries an error value"),
    ];
    if let Some((_, why)) = checks.iter().find(|(ok, _)| !ok) {
        return Err(why.to_string());
    }
    // The stepper's weights as the instance had them: the default until initialization ends
    // (fresh), then from the experiment's tolerance or the parameter (exit_initialization_mode).
    let tolerance = if s.state & (states::INSTANTIATED | states::INITIALIZATION_MODE) != 0 {
        DEFAULT_TOLERANCE
    } else {
        s.experiment.tolerance.unwrap_or(s.tolerance_param)
    };
    let mut integrator = Rosenbrock::new(&tableau::RODAS5P, tolerances(model, tolerance), t, y);
    integrator.stepping.h_next = h_next;
    integrator.stepping.h_max = h_max;
    integrator.last_accepted = last_h.map(|h| (h, last_err));
    integrator.stepping.stats = stats;
    s.model.integrator = integrator;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::{Core, Instance};

    /// A companion of `kind` initialized and stepped: a state with a history.
    fn running(kind: Kind) -> Snapshot<Companion> {
        let mut c =
            Instance::new(Core::new("s".into(), &crate::fmi2::DIALECT, None, false), Companion::new(kind), false);
        assert!(c.enter_initialization_mode().is_ok() && c.exit_initialization_mode().is_ok());
        for k in 0..3 {
            assert!(c.do_step(k as f64 * 0.01, 0.01).is_ok());
        }
        c.now
    }

    #[test]
    fn states_round_trip_and_every_flipped_byte_is_refused() {
        for kind in KINDS {
            let s = running(kind);
            let bytes = serialize(&s);
            assert_eq!(deserialize(&bytes, kind).unwrap(), s);
            for i in 0..bytes.len() {
                let mut b = bytes.clone();
                b[i] ^= 0x10;
                assert!(deserialize(&b, kind).is_err(), "{kind:?}: byte {i}");
            }
            for other in KINDS.into_iter().filter(|&k| k != kind) {
                assert!(deserialize(&bytes, other).unwrap_err().contains(kind.model().identifier()));
            }
        }
    }

    /// fuzz/seeds/deserialize_companion: a mode byte (bit 0: framed payload; bits 1-2: the model
    /// kind, taken modulo the number of models), then a state of each model serialized by a running instance.
    #[test]
    fn the_fuzzing_seeds_are_states_of_this_format() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/deserialize_companion");
        for kind in KINDS {
            let raw = std::fs::read(dir.join(format!("{}-raw", kind.model().identifier()))).unwrap();
            assert_eq!(raw[0] >> 1, kind as u8);
            assert!(deserialize(&raw[1..], kind).is_ok());
        }
    }
}
