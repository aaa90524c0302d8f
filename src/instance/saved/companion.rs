//! A companion's part of a serialized FMU state (see [`super`]), and the companions' format 1
//! (release 0.2.0), which had a magic of its own and named the model by a number.
//!
//! ```text
//! parameters (count u32, values) | inputs (count u32, values) | integrator
//! format 1: model u8 | the instance's part | parameters | inputs | integrator: t, states
//!           (count u32, values), next h, largest h, last step (h, error), counters (5 x u64)
//! ```

use super::{first_failed, unknown_format, Parse, Reader, Saves, Writer, COMPANION_MAGIC};
use crate::companions::{check_range, tolerances, CState, Companion, Kind, Quantity, DEFAULT_TOLERANCE, KINDS};
use crate::instance::Snapshot;
use crate::solver::{tableau, Rosenbrock, Stats};

impl Saves for Companion {
    fn write(&self, w: &mut Writer) {
        let model = self.kind.model();
        w.counted(&self.values.p[..model.interface().parameters.len()]);
        w.counted(&self.values.u[..model.interface().inputs.len()]);
        w.integrator(&self.integrator, None);
    }
    fn read(r: &mut Reader, like: &Self, head: &Snapshot<()>) -> Parse<Companion> {
        let kind = like.kind;
        let mut c = read_values(r, kind, head)?;
        let (integrator, switch) = r.integrator::<{ crate::companions::COMPANION_STATES }>()?;
        let n = kind.model().interface().states.len();
        first_failed(&[
            (switch.is_none(), "a companion's stepper has no stiffness switch"),
            (
                integrator.stepping.y.iter().skip(n).all(|v| v.to_bits() == 0),
                "a state beyond the model's carries a value",
            ),
        ])?;
        c.integrator = integrator;
        Ok(c)
    }
    fn read_legacy(magic: &[u8], version: u32, payload: &[u8], like: &Self) -> Parse<Snapshot<Self>> {
        read_legacy(magic, version, payload, like.kind)
    }
}

/// Parameters and inputs, each checked against its range, and the whole when initialized.
fn read_values(r: &mut Reader, kind: Kind, head: &Snapshot<()>) -> Parse<Companion> {
    let model = kind.model();
    let mut c = Companion::new(kind);
    let (np, nu) = (model.interface().parameters.len(), model.interface().inputs.len());
    r.counted("parameters", &mut c.values.p[..np])?;
    r.counted("inputs", &mut c.values.u[..nu])?;
    let ranges = |qs: &[Quantity], vs: &[f64]| qs.iter().zip(vs).try_for_each(|(q, &v)| check_range(q, v));
    ranges(model.interface().parameters, &c.values.p)?;
    ranges(model.interface().inputs, &c.values.u)?;
    if head.initialized() {
        model.check(&c.values)?;
    }
    Ok(c)
}

/// A state of format 1.
fn read_legacy(magic: &[u8], version: u32, payload: &[u8], kind: Kind) -> Parse<Snapshot<Companion>> {
    if magic != COMPANION_MAGIC || version != 1 {
        return Err(unknown_format(magic, version, (COMPANION_MAGIC, 1..=1)));
    }
    let r = &mut Reader { bytes: payload, pos: 0 };
    let saved_kind = r.u8()? as usize;
    let saved_kind = *KINDS.get(saved_kind).ok_or(format!("model {saved_kind} is unknown"))?;
    if saved_kind != kind {
        let (saved, this) = (saved_kind.model().interface().identifier, kind.model().interface().identifier);
        return Err(format!("the state is one of {saved}, this instance is {this}"));
    }
    let head = r.head()?;
    let mut c = read_values(r, kind, &head)?;
    let t = r.f64()?;
    let mut y = CState::zeros();
    r.counted("states", &mut y.as_mut_slice()[..kind.model().interface().states.len()])?;
    let (h_next, h_max, last_h, last_err) = (r.opt()?, r.f64()?, r.opt()?, r.f64()?);
    let mut counters = [0; 5];
    for c in counters.iter_mut() {
        *c = r.u64()?;
    }
    r.end()?;
    first_failed(&[(last_h.is_some() || last_err.to_bits() == 0, "an absent last step carries an error value")])?;
    // Format 1 kept no weights: the default until initialization ends (fresh), then from the
    // experiment's tolerance or the parameter (exit_initialization_mode).
    let tolerance =
        if head.initialized() { head.experiment.tolerance.unwrap_or(head.tolerance_param) } else { DEFAULT_TOLERANCE };
    // Written in format 6 and read back, so that the checks are the same.
    let [accepted_steps, rejected_steps, rhs_evaluations, jacobian_evaluations, lu_decompositions] = counters;
    let stats = Stats { accepted_steps, rejected_steps, rhs_evaluations, jacobian_evaluations, lu_decompositions };
    let mut integrator = Rosenbrock::new(&tableau::RODAS5P, tolerances(kind.model(), tolerance), t, y);
    (integrator.stepping.h_next, integrator.stepping.h_max, integrator.stepping.stats) = (h_next, h_max, stats);
    integrator.last_accepted = last_h.map(|h| (h, last_err));
    let mut w = Writer(Vec::new());
    w.rosenbrock(&integrator);
    c.integrator = Reader { bytes: &w.0, pos: 0 }.rosenbrock()?;
    Ok(head.with(c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::saved::serialize;
    use crate::instance::{Core, Instance};

    fn deserialize(bytes: &[u8], kind: Kind) -> Parse<Snapshot<Companion>> {
        crate::instance::saved::deserialize(bytes, &Companion::new(kind))
    }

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
                assert!(deserialize(&bytes, other).unwrap_err().contains(kind.model().interface().identifier));
            }
        }
    }

    /// fuzz/seeds/deserialize: a mode byte (bit 0: framed payload; bits 1-7: the model, 0 the
    /// table, then the companions by kind + 1, modulo 5), then a state of each companion
    /// serialized by a running instance.
    #[test]
    fn the_fuzzing_seeds_are_states_of_this_format() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/deserialize");
        for kind in KINDS {
            let raw = std::fs::read(dir.join(format!("{}-raw", kind.model().interface().identifier))).unwrap();
            assert_eq!(raw[0] >> 1, kind as u8 + 1);
            assert_eq!(deserialize(&raw[1..], kind).unwrap(), running(kind));
            // A state in format 1 (release 0.2.0's) reads, and reads back the same in format 6.
            let v1 = std::fs::read(dir.join(format!("{}-raw-v1", kind.model().interface().identifier))).unwrap();
            let v1 = deserialize(&v1[1..], kind).unwrap();
            assert_eq!(deserialize(&serialize(&v1), kind).unwrap(), v1);
        }
    }
}
