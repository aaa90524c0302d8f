//! The companion FMUs (issue 22) through the library's C API, as an importer loads them: the
//! physics against closed forms derived here (not from the code under test), the refusal rules,
//! and FMU states that restore only into their own model.
#![allow(clippy::disallowed_methods)] // host side: closed forms with the platform's functions

mod common;

use common::importer::Slave;
use common::library;
use vibtable::companions::{Kind, KINDS};
use vibtable::fmi2::types::{Fmi2Status, FMI2_MODEL_EXCHANGE};
use vibtable::fmi3::types::Fmi3Status;

fn vr(kind: Kind, name: &str) -> u32 {
    kind.variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{name}")).vr
}

/// An initialized Co-Simulation instance of `kind` with the given start values.
fn started(kind: Kind, start: &[(&str, f64)], tolerance: f64) -> Slave<'static> {
    let s = Slave::instantiate(library(), "companion", kind.guid(), false).expect("instantiate");
    for (name, value) in start {
        assert_eq!(s.set_real(&[vr(kind, name)], &[*value]), Fmi2Status::Ok, "{name}: {}", s.last_message());
    }
    assert_eq!(s.setup_experiment(Some(tolerance), 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok, "{}", s.last_message());
    s
}

fn get(s: &Slave, kind: Kind, name: &str) -> f64 {
    let mut v = [0.0];
    assert_eq!(s.get_real(&[vr(kind, name)], &mut v), Fmi2Status::Ok, "{name}: {}", s.last_message());
    v[0]
}

fn steps(s: &Slave, from: f64, h: f64, n: usize) -> f64 {
    for k in 0..n {
        assert_eq!(s.do_step(from + k as f64 * h, h), Fmi2Status::Ok, "{}", s.last_message());
    }
    from + n as f64 * h
}

/// With the shaft speed held, the flux Z = X + iY obeys T_D Z' = psi - (1 + i a) Z (model-notes
/// 4b): Z(t) = Zs + (Z0 - Zs) exp(-(1 + i a) t / T_D), Zs = psi / (1 + i a).
#[test]
fn the_drive_flux_follows_the_closed_form_for_a_held_speed() {
    let k = Kind::Drive;
    let (w, omega0, u) = (250.0, 300.0, 0.95);
    let s = started(k, &[("shaft_speed", w), ("omega0", omega0), ("u_supply", u)], 1e-10);
    let (t_d, s_k, omega_nom, mmax) = (0.0072, 1.0 / (314.0 * 0.0072), 314.0, 18.7);
    let a = (omega0 - w) / (s_k * omega_nom);
    let psi = u * omega_nom / omega0;
    let mut t = 0.0;
    for _ in 0..8 {
        t = steps(&s, t, 0.005, 1);
        // Zs = psi (1 - i a) / (1 + a^2); Z0 = 0.
        let (zs_re, zs_im) = (psi / (1.0 + a * a), -psi * a / (1.0 + a * a));
        let decay = (-t / t_d).exp();
        let (c, sn) = ((a * t / t_d).cos(), (a * t / t_d).sin());
        // (Z0 - Zs) exp(-i a t/T_D) = -(zs_re + i zs_im)(c - i sn)
        let x = zs_re - decay * (zs_re * c + zs_im * sn);
        let y = zs_im - decay * (zs_im * c - zs_re * sn);
        let (gx, gy) = (get(&s, k, "flux_X"), get(&s, k, "flux_Y"));
        assert!((gx - x).abs() < 1e-8 && (gy - y).abs() < 1e-8, "t = {t}: ({gx}, {gy}) against ({x}, {y})");
        let torque = get(&s, k, "M");
        assert!((torque + 2.0 * mmax * psi * gy).abs() < 1e-12, "M = -2 Mmax psi Y");
        assert!((get(&s, k, "P_shaft") - torque * w).abs() < 1e-9);
    }
    // Long after, the static Kloss torque of model-notes 4b: 2 Mmax psi^2 a / (1 + a^2).
    steps(&s, t, 0.05, 10);
    let kloss = 2.0 * mmax * psi * psi * a / (1.0 + a * a);
    assert!((get(&s, k, "M") - kloss).abs() < 1e-8 * kloss, "{} against {kloss}", get(&s, k, "M"));
}

/// The load step on the shaft: M = M_motor - M_load r(t), r rising linearly from t_load over
/// t_rise (here 1.5 N m from 0.1 s over 0.02 s: none at 0.1, half at 0.11, all from 0.12).
#[test]
fn the_drive_load_torque_rises_as_declared() {
    let k = Kind::Drive;
    let start = [("shaft_speed", 280.0), ("M_load", 1.5), ("t_load", 0.1), ("t_rise", 0.02)];
    let s = started(k, &start, 1e-8);
    let mut t = 0.0;
    for (until, share) in [(0.1, 0.0), (0.11, 0.5), (0.12, 1.0), (0.2, 1.0)] {
        t = steps(&s, t, 0.01, ((until - t) / 0.01f64).round() as usize);
        let (net, motor) = (get(&s, k, "M"), get(&s, k, "M_motor"));
        assert!((net - (motor - 1.5 * share)).abs() < 1e-12, "t = {t}: M = {net}, M_motor = {motor}");
    }
}

/// One axis of the foundation under a held force F: m q'' + c q' + k q = F from rest, with
/// c = 2 zeta sqrt(k m) (underdamped): q = F/k (1 - e^(-zeta wn t) (cos wd t + zeta wn / wd sin wd t)).
#[test]
fn a_foundation_axis_follows_the_damped_oscillator_under_a_held_force() {
    let k = Kind::Foundation;
    let force = 1000.0;
    let s = started(k, &[("F_y", force)], 1e-10);
    let (m, stiffness, zeta): (f64, f64, f64) = (2000.0, 1.0e6, 0.05);
    let wn = (stiffness / m).sqrt();
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let mut t = 0.0;
    let mut largest = 0.0f64;
    for _ in 0..40 {
        t = steps(&s, t, 0.01, 1);
        let e = (-zeta * wn * t).exp();
        let q = force / stiffness * (1.0 - e * ((wd * t).cos() + zeta * wn / wd * (wd * t).sin()));
        let rate = force / stiffness * e * (wn * wn / wd) * (wd * t).sin();
        largest = largest.max((get(&s, k, "y") - q).abs() / (force / stiffness));
        assert!((get(&s, k, "y_dot") - rate).abs() < 1e-7 * force / stiffness * wn, "t = {t}");
        // The other axes are not excited.
        assert_eq!((get(&s, k, "x"), get(&s, k, "phi")), (0.0, 0.0));
    }
    assert!(largest < 1e-7, "largest relative deviation of y: {largest:e}");
    // Energy: kinetic plus spring, from the states.
    let (q, v) = (get(&s, k, "y"), get(&s, k, "y_dot"));
    let energy = 0.5 * m * v * v + 0.5 * stiffness * q * q;
    assert!((get(&s, k, "E") - energy).abs() <= 1e-12 * energy.max(1e-300));
    let c = 2.0 * zeta * (stiffness * m).sqrt();
    assert!((get(&s, k, "P_soil") - c * v * v).abs() <= 1e-12 * (c * v * v).max(1e-300));
}

/// The converter's ramp, first-order response and anti-windup, each against its closed form.
#[test]
fn the_converter_ramps_responds_with_its_time_constant_and_does_not_wind_up() {
    let k = Kind::Converter;
    // Speed held 10 rad/s below the setpoint: the command 300 + 2*10 = 320 lies far above
    // omega0 = 10, so the ramp limits: omega0 = 10 + 300 t exactly, and the integral, held by
    // the anti-windup, stays 0 while the ramp limits.
    let s = started(k, &[("speed_setpoint", 300.0), ("speed", 290.0)], 1e-10);
    let mut t = 0.0;
    for _ in 0..9 {
        t = steps(&s, t, 0.1, 1);
        assert!((get(&s, k, "omega0") - (10.0 + 300.0 * t)).abs() < 1e-6, "t = {t}: {}", get(&s, k, "omega0"));
        assert_eq!(get(&s, k, "z"), 0.0, "t = {t}: the integral winds up during the ramp");
    }
    // Past the ramp the integral runs (z' = e = 10) until the command 320 + 10 z passes
    // omega_max = 360 by the anti-windup band, 1 rad/s, then stops: z = (361 - 320)/10 = 4.1,
    // omega0 -> 360, u_supply = 1.
    steps(&s, t, 0.1, 30);
    assert!((get(&s, k, "z") - 4.1).abs() < 1e-5, "z = {}", get(&s, k, "z"));
    assert!((get(&s, k, "omega0") - 360.0).abs() < 1e-5, "omega0 = {}", get(&s, k, "omega0"));
    assert_eq!(get(&s, k, "u_supply"), 1.0);
    assert_eq!(get(&s, k, "omega_command"), 360.0);

    // No error, z = 1: command 300 + 10 = 310; from omega0 = 305 the rate (310 - 305)/0.02 = 250
    // stays below the ramp: omega0 = 310 - 5 exp(-t / T_f), u_supply = omega0/314.
    let s = started(k, &[("speed_setpoint", 300.0), ("speed", 300.0), ("z", 1.0), ("omega0", 305.0)], 1e-10);
    let mut t = 0.0;
    for _ in 0..10 {
        t = steps(&s, t, 0.01, 1);
        let expected = 310.0 - 5.0 * (-t / 0.02).exp();
        assert!((get(&s, k, "omega0") - expected).abs() < 1e-7, "t = {t}");
        assert!((get(&s, k, "u_supply") - get(&s, k, "omega0") / 314.0).abs() < 1e-15);
        assert_eq!(get(&s, k, "z"), 1.0);
    }
}

/// The amplitude controller on a held acceleration a = target / sqrt 2 (a sinusoid's RMS at the
/// target amplitude), from rest: mean_square = a^2 (1 - exp(-t/tau)), so the estimate is
/// target u with u = sqrt(1 - exp(-t/tau)), the error target (1 - u), and its integral
/// z = 2 tau target (u - ln(1 + u)) (substitute u; d/dt of the bracket is (1 - u)/(2 tau)). The
/// command 275 + e + 8 z stays below speed_max = 340, so no anti-windup acts.
#[test]
fn the_amplitude_controller_estimates_and_integrates_as_the_closed_form() {
    let k = Kind::Amplitude;
    let (target, tau) = (24.5f64, 0.1f64);
    let s = started(k, &[("acceleration", target / 2f64.sqrt())], 1e-10);
    let mut t = 0.0;
    for _ in 0..10 {
        t = steps(&s, t, 0.05, 1);
        let u = (1.0 - (-t / tau).exp()).sqrt();
        let z = 2.0 * tau * target * (u - (1.0 + u).ln());
        assert!((get(&s, k, "amplitude") - target * u).abs() < 1e-6 * target, "t = {t}");
        assert!((get(&s, k, "z") - z).abs() < 1e-6, "t = {t}: z = {} against {z}", get(&s, k, "z"));
        let setpoint = 275.0 + (target - get(&s, k, "amplitude")) + 8.0 * get(&s, k, "z");
        assert!((get(&s, k, "speed_setpoint") - setpoint).abs() < 1e-9);
    }
}

/// Model Exchange: the derivatives an importer's solver reads are those of the equations.
#[test]
fn model_exchange_gives_the_equations_derivatives() {
    let k = Kind::Foundation;
    let s = Slave::instantiate_as(library(), "me", k.guid(), false, FMI2_MODEL_EXCHANGE).expect("instantiate");
    assert_eq!(s.set_real(&[vr(k, "F_x")], &[500.0]), Fmi2Status::Ok);
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    let fns = &library().fns;
    let x = [1e-4, -2e-4, 3e-5, 1e-3, 2e-3, -1e-3];
    let mut dx = [0.0; 6];
    // SAFETY: live instance, arrays of the model's 6 states.
    unsafe {
        assert_eq!((fns.enter_continuous_time_mode)(s.component), Fmi2Status::Ok);
        assert_eq!((fns.set_continuous_states)(s.component, x.as_ptr(), 6), Fmi2Status::Ok);
        assert_eq!((fns.get_derivatives)(s.component, dx.as_mut_ptr(), 6), Fmi2Status::Ok);
        let mut wrong = [0.0; 12];
        assert_eq!((fns.get_derivatives)(s.component, wrong.as_mut_ptr(), 12), Fmi2Status::Error);
    }
    let (m, kk, zeta, j, arm2): (f64, f64, f64, f64, f64) = (2000.0, 1.0e6, 0.05, 2000.0 * 3.25 / 12.0, 0.1875);
    let c = 2.0 * zeta * (kk * m).sqrt();
    let (k_phi, c_phi) = (kk * arm2, 2.0 * zeta * (kk * arm2 * j).sqrt());
    let expected = [
        x[3],
        x[4],
        x[5],
        (500.0 - kk * x[0] - c * x[3]) / m,
        (-kk * x[1] - c * x[4]) / m,
        (-k_phi * x[2] - c_phi * x[5]) / j,
    ];
    for (got, want) in dx.iter().zip(expected) {
        assert!((got - want).abs() <= 1e-13 * want.abs().max(1e-12), "{dx:?} against {expected:?}");
    }
}

#[test]
fn bad_values_are_refused_with_a_reason_and_change_nothing() {
    let k = Kind::Drive;
    let s = started(k, &[("shaft_speed", 200.0)], 1e-8);
    steps(&s, 0.0, 0.01, 3);
    let before = s.serialized_state().unwrap();
    let (omega0, u, mmax) = (vr(k, "omega0"), vr(k, "u_supply"), vr(k, "Mmax"));
    let cases: [(&[u32], &[f64], &str); 4] = [
        (&[omega0], &[-1.0], "outside its admissible range"),
        (&[u], &[f64::NAN], "not finite"),
        (&[mmax], &[20.0], "can only be set before"),
        (&[vr(k, "M")], &[1.0], "calculated by the FMU"),
    ];
    for (vrs, values, why) in cases {
        assert_eq!(s.set_real(vrs, values), Fmi2Status::Error, "{why}");
        assert!(s.last_message().contains(why), "{why}: {}", s.last_message());
        assert_eq!(s.serialized_state().unwrap(), before, "{why}: the refused call changed the instance");
    }
    // A supply that is no operating point of the motor is taken (a master sets connected
    // inputs one at a time) and refused by the step, which then changes nothing.
    assert_eq!(s.set_real(&[u, omega0], &[1.0, 100.0]), Fmi2Status::Ok);
    let pending = s.serialized_state().unwrap();
    assert_eq!(s.do_step(0.03, 0.01), Fmi2Status::Error);
    assert!(s.last_message().contains("stator flux ratio"), "{}", s.last_message());
    assert_eq!(s.serialized_state().unwrap(), pending);
    // omega0 = 0 would make the flux ratio, and so the torque, infinite: refused where it is set.
    assert_eq!(s.set_real(&[omega0], &[0.0]), Fmi2Status::Error);
    assert!(s.last_message().contains("not finite"), "{}", s.last_message());
    assert_eq!(s.serialized_state().unwrap(), pending);
    assert_eq!(s.set_real(&[u, omega0], &[1.0, 314.0]), Fmi2Status::Ok);
    assert_eq!(s.do_step(0.03, 0.01), Fmi2Status::Ok);
    let before = s.serialized_state().unwrap();
    assert_eq!(s.get_integer(&[1], &mut [0]), Fmi2Status::Error);
    assert!(s.last_message().contains("Real"), "{}", s.last_message());
    assert_eq!(s.get_real(&[999], &mut [0.0]), Fmi2Status::Error);
    // A step that does not start at the FMU's time.
    assert_eq!(s.do_step(1.0, 0.01), Fmi2Status::Error);
    assert!(s.last_message().contains("does not match"), "{}", s.last_message());
    assert_eq!(s.serialized_state().unwrap(), before);
}

/// A state restores into an instance of its own model only; there it goes on bit for bit.
#[test]
fn fmu_states_restore_into_their_own_model_and_go_on_bit_for_bit() {
    let drive = started(Kind::Drive, &[("shaft_speed", 280.0)], 1e-8);
    steps(&drive, 0.0, 0.01, 5);
    let saved = drive.serialized_state().unwrap();
    steps(&drive, 0.05, 0.01, 5);
    let uninterrupted = get(&drive, Kind::Drive, "M");

    let other = started(Kind::Drive, &[], 1e-8);
    assert_eq!(other.restore_serialized(&saved), Fmi2Status::Ok, "{}", other.last_message());
    steps(&other, 0.05, 0.01, 5);
    assert_eq!(get(&other, Kind::Drive, "M").to_bits(), uninterrupted.to_bits());

    let converter = started(Kind::Converter, &[], 1e-8);
    assert_eq!(converter.restore_serialized(&saved), Fmi2Status::Error);
    assert!(converter.last_message().contains("InductionMotorDrive"), "{}", converter.last_message());
    let table = common::initialized(&[], None);
    assert_eq!(table.restore_serialized(&saved), Fmi2Status::Error);
    let table_state = table.serialized_state().unwrap();
    assert_eq!(drive.restore_serialized(&table_state), Fmi2Status::Error);
    // Corrupt bytes.
    let mut corrupt = saved.clone();
    corrupt[30] ^= 1;
    assert_eq!(other.restore_serialized(&corrupt), Fmi2Status::Error);
    assert!(other.last_message().contains("checksum"), "{}", other.last_message());
}

#[test]
fn each_companion_answers_only_its_own_guid_and_tells_the_others() {
    for kind in vibtable::companions::KINDS {
        assert!(Slave::instantiate(library(), "ok", kind.guid(), false).is_ok());
    }
    let err = Slave::instantiate(library(), "x", "{00000000-0000-0000-0000-000000000000}", false).err().unwrap();
    let text = &err[0].text;
    for id in ["VibrationTable", "InductionMotorDrive", "FrequencyConverter", "Foundation"] {
        assert!(text.contains(id), "{text}");
    }
}

/// One Model Exchange instance of a companion through either standard's C functions: what the
/// directional-derivative test below needs (set states and inputs, read derivatives and
/// outputs, ask for a directional derivative).
trait MeInstance {
    fn set_states(&self, x: &[f64]);
    fn set_input(&self, vr: u32, value: f64);
    fn derivatives(&self, n: usize) -> Vec<f64>;
    fn reals(&self, vrs: &[u32]) -> Vec<f64>;
    fn directional(&self, unknowns: &[u32], known: u32) -> Vec<f64>;
}

struct Me2(Slave<'static>);

impl MeInstance for Me2 {
    fn set_states(&self, x: &[f64]) {
        // SAFETY: a live instance; x.len() states.
        let status = unsafe { (library().fns.set_continuous_states)(self.0.component, x.as_ptr(), x.len()) };
        assert_eq!(status, Fmi2Status::Ok, "{}", self.0.last_message());
    }
    fn set_input(&self, vr: u32, value: f64) {
        assert_eq!(self.0.set_real(&[vr], &[value]), Fmi2Status::Ok, "{}", self.0.last_message());
    }
    fn derivatives(&self, n: usize) -> Vec<f64> {
        let mut dx = vec![0.0; n];
        // SAFETY: a live instance; n derivatives.
        let status = unsafe { (library().fns.get_derivatives)(self.0.component, dx.as_mut_ptr(), n) };
        assert_eq!(status, Fmi2Status::Ok, "{}", self.0.last_message());
        dx
    }
    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut values = vec![0.0; vrs.len()];
        assert_eq!(self.0.get_real(vrs, &mut values), Fmi2Status::Ok, "{}", self.0.last_message());
        values
    }
    fn directional(&self, unknowns: &[u32], known: u32) -> Vec<f64> {
        let mut out = vec![0.0; unknowns.len()];
        // SAFETY: a live instance; the arrays' lengths as passed.
        let status = unsafe {
            (library().fns.get_directional_derivative)(
                self.0.component,
                unknowns.as_ptr(),
                unknowns.len(),
                &known,
                1,
                &1.0,
                out.as_mut_ptr(),
            )
        };
        assert_eq!(status, Fmi2Status::Ok, "{}", self.0.last_message());
        out
    }
}

struct Me3(common::fmi3::Handle, Box<common::fmi3::Sink>);

impl Drop for Me3 {
    fn drop(&mut self) {
        fmi3!("fmi3FreeInstance": fn(common::fmi3::Handle); self.0);
    }
}

impl Me3 {
    fn new(kind: Kind) -> Me3 {
        use common::fmi3::{collect, Handle, Instance3, LogMessage, Sink};
        use std::ffi::{c_char, c_void, CString};
        let sink = Instance3::new_sink();
        let (name, token) = (CString::new("me3").unwrap(), CString::new(kind.guid()).unwrap());
        let ptr = fmi3!("fmi3InstantiateModelExchange": fn(
            *const c_char, *const c_char, *const c_char, u8, u8, *mut c_void, Option<LogMessage>) -> Handle;
            name.as_ptr(), token.as_ptr(), std::ptr::null(), 0, 0, &*sink as *const Sink as *mut c_void, Some(collect));
        assert!(!ptr.is_null());
        let me = Me3(ptr, sink);
        let ok = |s: Fmi3Status| assert_eq!(s, Fmi3Status::Ok, "{:?}", me.1.messages.lock().unwrap().last());
        ok(fmi3!("fmi3EnterInitializationMode": fn(Handle, u8, f64, f64, u8, f64) -> Fmi3Status;
            me.0, 0, 0.0, 0.0, 0, 0.0));
        ok(fmi3!("fmi3ExitInitializationMode": fn(Handle) -> Fmi3Status; me.0));
        ok(fmi3!("fmi3EnterContinuousTimeMode": fn(Handle) -> Fmi3Status; me.0));
        me
    }

    fn ok(&self, status: Fmi3Status) {
        assert_eq!(status, Fmi3Status::Ok, "{:?}", self.1.messages.lock().unwrap().last());
    }
}

impl MeInstance for Me3 {
    fn set_states(&self, x: &[f64]) {
        use common::fmi3::Handle;
        self.ok(fmi3!("fmi3SetContinuousStates": fn(Handle, *const f64, usize) -> Fmi3Status;
            self.0, x.as_ptr(), x.len()));
    }
    fn set_input(&self, vr: u32, value: f64) {
        use common::fmi3::Handle;
        self.ok(fmi3!("fmi3SetFloat64": fn(Handle, *const u32, usize, *const f64, usize) -> Fmi3Status;
            self.0, &vr, 1, &value, 1));
    }
    fn derivatives(&self, n: usize) -> Vec<f64> {
        use common::fmi3::Handle;
        let mut dx = vec![0.0; n];
        self.ok(fmi3!("fmi3GetContinuousStateDerivatives": fn(Handle, *mut f64, usize) -> Fmi3Status;
            self.0, dx.as_mut_ptr(), n));
        dx
    }
    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        use common::fmi3::Handle;
        let mut values = vec![0.0; vrs.len()];
        self.ok(fmi3!("fmi3GetFloat64": fn(Handle, *const u32, usize, *mut f64, usize) -> Fmi3Status;
            self.0, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), vrs.len()));
        values
    }
    fn directional(&self, unknowns: &[u32], known: u32) -> Vec<f64> {
        use common::fmi3::Handle;
        let mut out = vec![0.0; unknowns.len()];
        self.ok(fmi3!("fmi3GetDirectionalDerivative": fn(
            Handle, *const u32, usize, *const u32, usize, *const f64, usize, *mut f64, usize) -> Fmi3Status;
            self.0, unknowns.as_ptr(), unknowns.len(), &known, 1, &1.0, 1, out.as_mut_ptr(), unknowns.len()));
        out
    }
}

/// A known moved by h of its scale: the states and inputs there.
type Move = Box<dyn Fn(f64) -> (Vec<f64>, Vec<f64>)>;

/// Issue 30: every companion's Model Exchange directional derivatives of its state derivatives
/// and computed outputs, by every state and every Real input, agree to 1e-6 relative with
/// central differences of the same quantities read through the same standard's functions (a
/// different method), at each model's generic points, through FMI 2.0 and FMI 3.0.
#[test]
fn every_companions_directional_derivatives_agree_with_central_differences() {
    use vibtable::contract::variables::{Binding, Causality};
    let _instances = common::shared();
    for kind in KINDS {
        let model = kind.model();
        let n = model.interface().states.len();
        let vars = kind.variables();
        let of =
            |pick: fn(&Binding) -> bool| vars.iter().filter(|v| pick(&v.binding)).map(|v| v.vr).collect::<Vec<_>>();
        let derivatives = of(|b| matches!(b, Binding::ComponentDerivative(_)));
        let outputs = of(|b| matches!(b, Binding::ComponentOutput(_)));
        let unknowns: Vec<u32> = derivatives.iter().chain(&outputs).copied().collect();
        let inputs: Vec<(usize, u32)> = vars
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| (v.binding.input_index().unwrap(), v.vr))
            .collect();
        let me2 = || {
            let s = Slave::instantiate_as(library(), "me2", kind.guid(), false, FMI2_MODEL_EXCHANGE).unwrap();
            assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
            assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok, "{}", s.last_message());
            // SAFETY: a live Model Exchange instance in Event Mode.
            assert_eq!(unsafe { (library().fns.enter_continuous_time_mode)(s.component) }, Fmi2Status::Ok);
            Box::new(Me2(s)) as Box<dyn MeInstance>
        };
        let me3 = || Box::new(Me3::new(kind)) as Box<dyn MeInstance>;
        for (standard, make) in [("FMI 2.0", &me2 as &dyn Fn() -> Box<dyn MeInstance>), ("FMI 3.0", &me3)] {
            let inst = make();
            let (mut compared, mut kinks) = (0, 0);
            for (values, y) in model.generic_points() {
                let x = &y.as_slice()[..n];
                let put = |x: &[f64], u: &[f64]| {
                    inst.set_states(x);
                    for &(k, vr) in &inputs {
                        inst.set_input(vr, u[k]);
                    }
                };
                // All derivatives and outputs at the point (outputs read by value reference).
                let read = || {
                    let mut all = inst.derivatives(n);
                    all.extend(inst.reals(&outputs));
                    all
                };
                let mut knowns: Vec<(u32, Move)> = vec![];
                for (j, var) in vars.iter().enumerate().filter(|(_, v)| matches!(v.binding, Binding::State(_))) {
                    let (x0, u0) = (x.to_vec(), values.u.to_vec());
                    let scale = model.interface().states[j].nominal;
                    knowns.push((
                        var.vr,
                        Box::new(move |h| {
                            let mut x = x0.clone();
                            x[j] += h * scale;
                            (x, u0.clone())
                        }),
                    ));
                }
                for &(k, vr) in &inputs {
                    let (x0, u0) = (x.to_vec(), values.u.to_vec());
                    knowns.push((
                        vr,
                        Box::new(move |h| {
                            let mut u = u0.clone();
                            u[k] += h * u0[k].abs().max(1.0);
                            (x0.clone(), u)
                        }),
                    ));
                }
                for (known, moved) in &knowns {
                    let (x_up, u_up) = moved(1e-6);
                    let step = x_up
                        .iter()
                        .chain(&u_up)
                        .zip(x.iter().chain(&values.u))
                        .map(|(a, b)| a - b)
                        .find(|d| *d != 0.0)
                        .unwrap();
                    let (x_down, u_down) = moved(-1e-6);
                    put(&x_up, &u_up);
                    let up = read();
                    put(&x_down, &u_down);
                    let down = read();
                    put(x, &values.u);
                    let at = read();
                    let exact = inst.directional(&unknowns, *known);
                    for (i, &unknown) in unknowns.iter().enumerate() {
                        let fd = (up[i] - down[i]) / (2.0 * step);
                        // A generic point may sit on a kink (the amplitude's square root at a
                        // mean square of 0): there the one-sided differences disagree and there
                        // is no derivative to compare.
                        let (forward, backward) = ((up[i] - at[i]) / step, (at[i] - down[i]) / step);
                        if (forward - backward).abs() > 1e-3 * forward.abs().max(backward.abs()).max(1e-9) {
                            kinks += 1;
                            continue;
                        }
                        let scale = fd.abs().max(exact[i].abs()).max(1e-6);
                        assert!(
                            (fd - exact[i]).abs() <= 1e-6 * scale,
                            "{standard} {}: d {} / d {}: {} against central differences {fd}",
                            model.interface().identifier,
                            vars[unknown as usize - 1].name,
                            vars[*known as usize - 1].name,
                            exact[i]
                        );
                        compared += 1;
                    }
                }
            }
            assert!(
                kinks * 20 < compared,
                "{standard} {}: {kinks} kinks, {compared} compared",
                model.interface().identifier
            );
        }
    }
}

fn output_derivatives(s: &Slave, vrs: &[u32]) -> Vec<f64> {
    let (status, values) = common::output_derivatives(s, vrs);
    assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
    values
}

fn reals(s: &Slave, vrs: &[u32]) -> Vec<f64> {
    let mut values = vec![0.0; vrs.len()];
    assert_eq!(s.get_real(vrs, &mut values), Fmi2Status::Ok, "{}", s.last_message());
    values
}

/// In Initialization Mode a companion's parameters are knowns of its directional derivatives
/// (FMI 2.0.4 section 2.1.9: the knowns of <InitialUnknowns>), as the table's are. The drive's
/// torque M = M_motor = -2 Mmax psi flux_Y with psi = u_supply omega_nom / omega0 (model-notes
/// 4b; no load) gives them in closed form: dM/dMmax = -2 psi flux_Y, dM/domega_nom = -2 Mmax
/// (u_supply / omega0) flux_Y.
#[test]
fn a_companions_parameters_are_knowns_in_initialization_mode() {
    let k = Kind::Drive;
    let (mmax, omega_nom, omega0, u, flux_y) = (20.0, 320.0, 300.0, 0.9, -0.4);
    let s = Slave::instantiate(library(), "drive", k.guid(), false).expect("instantiate");
    let start = [("Mmax", mmax), ("omega_nom", omega_nom), ("omega0", omega0), ("u_supply", u), ("flux_Y", flux_y)];
    for (name, value) in start {
        assert_eq!(s.set_real(&[vr(k, name)], &[value]), Fmi2Status::Ok, "{name}: {}", s.last_message());
    }
    assert_eq!(s.setup_experiment(None, 0.0, None), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    let psi = u * omega_nom / omega0;
    for (known, expected) in [("Mmax", -2.0 * psi * flux_y), ("omega_nom", -2.0 * mmax * u / omega0 * flux_y)] {
        let mut out = [f64::NAN];
        // SAFETY: one unknown, one known, one seed, one result.
        let status = unsafe {
            (library().fns.get_directional_derivative)(
                s.component,
                &vr(k, "M"),
                1,
                &vr(k, known),
                1,
                &1.0,
                out.as_mut_ptr(),
            )
        };
        assert_eq!(status, Fmi2Status::Ok, "{}", s.last_message());
        // Richardson-extrapolated differences in the parameter: ~1e-12 relative.
        assert!((out[0] - expected).abs() < 1e-9 * expected.abs(), "dM/d{known} = {}, expected {expected}", out[0]);
    }
}

/// The companions' output derivatives (maxOutputDerivativeOrder = 1) against time derivatives
/// derived from their equations: the foundation's energy balance dE/dt = F_x x' + F_y y' + M
/// phi' - P_soil (the soil springs store, the dampers dissipate), and the drive's torque
/// M_motor = -2 Mmax psi flux_Y, so dM_motor/dt = -2 Mmax psi flux_Y', with M = M_motor - M_load r(t)
/// inside the load's rise adding -M_load / t_rise; states' derivatives are their rates.
#[test]
fn output_derivatives_follow_the_equations() {
    let _instances = common::shared();
    let k = Kind::Foundation;
    let s = started(k, &[("F_x", 300.0), ("F_y", -800.0), ("M", 40.0)], 1e-8);
    steps(&s, 0.0, 0.01, 5);
    let v = |name| vr(k, name);
    let d = output_derivatives(&s, &[v("E"), v("x"), v("phi")]);
    let r = reals(&s, &[v("x_dot"), v("y_dot"), v("phi_dot"), v("P_soil"), v("F_x"), v("F_y"), v("M")]);
    let balance = r[4] * r[0] + r[5] * r[1] + r[6] * r[2] - r[3];
    assert!((d[0] - balance).abs() <= 1e-9 * balance.abs().max(1e-9), "dE/dt {} against {balance}", d[0]);
    assert_eq!((d[1], d[2]), (r[0], r[2]));

    let k = Kind::Drive;
    let (m_load, t_load, t_rise) = (2.0, 0.02, 0.05);
    let start = [("shaft_speed", 250.0), ("M_load", m_load), ("t_load", t_load), ("t_rise", t_rise)];
    let s = started(k, &start, 1e-8);
    let v = |name| vr(k, name);
    let t = steps(&s, 0.0, 0.01, 4);
    let d = output_derivatives(&s, &[v("M"), v("M_motor")]);
    let r = reals(&s, &[v("der_flux_Y"), v("Mmax"), v("u_supply"), v("omega_nom"), v("omega0")]);
    let psi = r[2] * r[3] / r[4];
    let motor = -2.0 * r[1] * psi * r[0];
    assert!(t > t_load && t < t_load + t_rise);
    assert!((d[1] - motor).abs() <= 1e-12 * motor.abs(), "dM_motor/dt {} against {motor}", d[1]);
    let with_load = motor - m_load / t_rise;
    assert!((d[0] - with_load).abs() <= 1e-12 * with_load.abs(), "dM/dt {} against {with_load}", d[0]);
}

/// Issue 30's examples: the Foundation driven by M = 1e300 and the table given x_found = 1e300.
/// No model answers OK with a non-finite value: the table refuses the set value itself (its
/// isolators' energy and forces would overflow; nothing changes), the Foundation takes the
/// moment, steps (its states stay finite) and then refuses to answer the energy that overflowed,
/// naming it, while its finite outputs are still answered.
#[test]
fn no_model_answers_ok_with_a_non_finite_value() {
    let _instances = common::shared();
    let table = common::initialized(&[], None);
    common::advance(&table, 0.0, 0.01, 1e-3);
    let before = table.serialized_state().unwrap();
    assert_eq!(table.set_real(&[common::vr("x_found")], &[1e300]), Fmi2Status::Error);
    assert!(table.last_message().contains("not finite"), "{}", table.last_message());
    assert_eq!(table.serialized_state().unwrap(), before);

    let k = Kind::Foundation;
    let s = started(k, &[], 1e-8);
    assert_eq!(s.set_real(&[vr(k, "M")], &[1e300]), Fmi2Status::Ok, "{}", s.last_message());
    steps(&s, 0.0, 1e-3, 100);
    let mut phi = [0.0];
    assert_eq!(s.get_real(&[vr(k, "phi")], &mut phi), Fmi2Status::Ok);
    assert!(phi[0].is_finite() && phi[0] > 1e290, "{}", phi[0]);
    for output in ["E", "P_soil"] {
        let mut value = [0.0];
        assert_eq!(s.get_real(&[vr(k, output)], &mut value), Fmi2Status::Error, "{output} = {}", value[0]);
        assert!(
            s.last_message().contains(output) && s.last_message().contains("cannot be evaluated"),
            "{}",
            s.last_message()
        );
    }
}

/// The partials of the dual numbers against central differences of the derivatives and
/// outputs (a different method), by every state, every input and time.
#[test]
fn every_partial_matches_central_differences() {
    use vibtable::companions::{CState, Point, Values, COMPANION_STATES, MAX_OUTPUTS, TIME};
    let t = 0.5;
    // (analytic, value below, at, above the point, step): where the one-sided differences
    // disagree the function has a kink there (the amplitude's square root at 0, a clamp's
    // corner) and no derivative to compare; elsewhere the central difference must agree.
    let (compared, kinks) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let close = |what: &str, analytic: f64, (down, at, up, h): (f64, f64, f64, f64)| {
        let (forward, backward, fd) = ((up - at) / h, (at - down) / h, (up - down) / (2.0 * h));
        let scale = fd.abs().max(analytic.abs()).max(1e-9);
        if (forward - backward).abs() <= 1e-3 * forward.abs().max(backward.abs()).max(1e-9) {
            assert!((fd - analytic).abs() <= 1e-5 * scale, "{what}: {analytic} against {fd}");
            compared.set(compared.get() + 1);
        } else {
            kinks.set(kinks.get() + 1);
        }
    };
    for kind in KINDS {
        let model = kind.model();
        let (n, m, o) =
            (model.interface().states.len(), model.interface().inputs.len(), model.interface().outputs.len());
        let values = |t: f64, v: &Values, y: &CState| model.values(t, v, y);
        for (v, y) in common::points_around(model) {
            let Point((f, out)) = model.at(t, &v, &y);
            let id = model.interface().identifier;
            // The plain evaluation is the same operations as the dual numbers' values.
            let (plain_f, plain_out) = values(t, &v, &y);
            assert!(f.iter().zip(&plain_f).all(|(d, p)| d.value.to_bits() == p.to_bits()), "{id}: f");
            assert!(out.iter().zip(&plain_out).all(|(d, p)| d.value.to_bits() == p.to_bits()), "{id}: outputs");
            // Every partial, by the position of its known, against differences at (below, at, above).
            let compare = |known: String, j: usize, (f_down, o_down), (f_at, o_at), (f_up, o_up), h| {
                let (f_down, f_at, f_up): (CState, CState, CState) = (f_down, f_at, f_up);
                let (o_down, o_at, o_up): ([f64; MAX_OUTPUTS], [f64; MAX_OUTPUTS], [f64; MAX_OUTPUTS]) =
                    (o_down, o_at, o_up);
                for i in 0..COMPANION_STATES {
                    close(&format!("{id} d f{i}/d {known}"), f[i].partials[j], (f_down[i], f_at[i], f_up[i], h));
                }
                for i in 0..o {
                    close(&format!("{id} d out{i}/d {known}"), out[i].partials[j], (o_down[i], o_at[i], o_up[i], h));
                }
            };
            for j in 0..n {
                let h = 1e-6 * y[j].abs().max(model.interface().states[j].nominal);
                let (mut up, mut down) = (y, y);
                up[j] += h;
                down[j] -= h;
                compare(format!("y{j}"), j, values(t, &v, &down), values(t, &v, &y), values(t, &v, &up), h);
            }
            for k in 0..m {
                let h = 1e-6 * v.u[k].abs().max(1e-3);
                let (mut up, mut down) = (v, v);
                up.u[k] += h;
                down.u[k] -= h;
                let at = values(t, &v, &y);
                compare(format!("u{k}"), COMPANION_STATES + k, values(t, &down, &y), at, values(t, &up, &y), h);
            }
            let h = 1e-7;
            compare("t".into(), TIME, values(t - h, &v, &y), values(t, &v, &y), values(t + h, &v, &y), h);
        }
    }
    // Kinks are rare: the points lie inside the models' smooth regions but for a few.
    assert!(kinks.get() * 50 < compared.get(), "{} kinks against {} compared", kinks.get(), compared.get());
}

/// No unknown moves with a known that its ModelStructure entry (found at the generic points)
/// leaves out, at any of the points around them.
#[test]
fn the_description_lists_every_dependency_seen_around_the_generic_points() {
    use vibtable::contract::variables::Binding;
    for kind in vibtable::companions::KINDS {
        let model = kind.model();
        let path = format!("{}/modelDescription/{}.xml", env!("CARGO_MANIFEST_DIR"), model.interface().identifier);
        let xml = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let listed = |index: u32| -> Vec<u32> {
            let tag = format!("<Unknown index=\"{index}\" dependencies=\"");
            let outputs_and_derivatives = &xml[..xml.find("<InitialUnknowns>").unwrap()];
            let at = outputs_and_derivatives.rfind(&tag).unwrap_or_else(|| panic!("{index} not listed"));
            let rest = &outputs_and_derivatives[at + tag.len()..];
            rest[..rest.find('"').unwrap()].split_whitespace().map(|d| d.parse().unwrap()).collect()
        };
        let n = model.interface().states.len();
        for (v, y) in common::points_around(model) {
            let (base_d, base_o) = model.values(0.5, &v, &y);
            for known in kind.variables() {
                let (mut w, mut z) = (v, y);
                match known.binding {
                    Binding::State(i) => z[i] += 1e-6 * z[i].abs().max(1e-3),
                    Binding::ComponentInput(k) => w.u[k] += 1e-6 * w.u[k].abs().max(1e-3),
                    _ => continue,
                }
                let (d, o) = model.values(0.5, &w, &z);
                for unknown in kind.variables() {
                    let moved = match unknown.binding {
                        Binding::ComponentDerivative(i) => d[i] != base_d[i],
                        Binding::ComponentOutput(k) => o[k] != base_o[k],
                        _ => false,
                    };
                    if moved {
                        assert!(
                            listed(unknown.vr).contains(&known.vr),
                            "{}: {} moves with {} (not listed)",
                            model.interface().identifier,
                            unknown.name,
                            known.name
                        );
                    }
                }
                assert!(n <= vibtable::companions::COMPANION_STATES);
            }
        }
    }
}
