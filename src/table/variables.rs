//! The table of variables of the vibration table: the single source of truth for its value
//! references, get/set dispatch, the modelDescription.xml and the variables page.

pub use crate::contract::variables::*;
use crate::model::{idx, INPUT_NAMES, PARAMETERS, STATE_NAMES};
use std::sync::OnceLock;

pub const TUNABLE: [&str; 2] = ["m_load", "k_load"];

pub const MODEL_IDENTIFIER: &str = "VibrationTable";

// Value references: since release 0.2.0 (issue 24) unique across all types and equal in the
// FMI 2.0 and FMI 3.0 interfaces (PyFMI keys its results by the number alone), each the
// variable's 1-based position in both descriptions' `ModelVariables`, which list the variables
// in the order `build` pushes them (OMSimulator 3.0 reads FMI 3.0 `dependencies` and
// `derivative` as positions where the standard says value references, so with the two equal
// both readings agree; FMI 2.0's `ModelStructure` indices then equal the value references too).
// Importers cache them: a new variable goes last, taking the next number.
// `tests/value_references-0.2.0.csv` (hand-written) holds them against the XML.

/// The FMI 3.0 independent variable `time` (not an FMI 2.0 variable) takes the number after the
/// last FMI 2.0 variable and the last position of the FMI 3.0 `ModelVariables`.
pub const FMI3_TIME_VR: u32 = 76;

/// The FMI 3.0 independent variable `time` (FMI 3.0.2 section 2.4.7.4: exactly one variable
/// has causality independent). Not an FMI 2.0 variable, so not in [`variables`] (the FMI 2.0
/// XML and GUID do not see it); the packager's FMI 3.0 renderer writes it last.
pub static FMI3_TIME: Variable = time_variable(FMI3_TIME_VR);

fn build() -> Vec<Variable> {
    use Causality::*;
    use Variability::{Fixed, Tunable};
    let mut b = Builder::default();
    // Coordinates and velocities: outputs; their start values are the initial conditions. Their
    // names are the model's STATE_NAMES, in its layout (x1 .. phi3_dot), declared once there.
    let states = [
        ("m", "Horizontal displacement of the working body"),
        ("m", "Vertical displacement of the working body"),
        ("rad", "Rocking angle of the working body"),
        ("rad", "Absolute angle of the eccentric shaft (grows without bound)"),
        ("rad", "Swing angle of the pendulum"),
        ("m/s", "Horizontal velocity of the working body"),
        ("m/s", "Vertical velocity of the working body"),
        ("rad/s", "Rocking rate of the working body"),
        ("rad/s", "Shaft speed"),
        ("rad/s", "Swing rate of the pendulum"),
    ];
    for (i, (unit, description)) in states.into_iter().enumerate() {
        b.state(named(STATE_NAMES[idx::X1 + i], unit, description), idx::X1 + i, Output);
    }
    let derived = [
        ("M", Derived::Torque, Output, "N.m", "Torque on the shaft (motor's, or M_ext)"),
        ("x1_ddot", Derived::Accel(0), Output, "m/s2", "Horizontal acceleration of the working body"),
        ("y1_ddot", Derived::Accel(1), Output, "m/s2", "Vertical acceleration of the working body"),
        ("phi1_ddot", Derived::Accel(2), Output, "rad/s2", "Rocking acceleration of the working body"),
        ("phi2_ddot", Derived::Accel(3), Output, "rad/s2", "Shaft acceleration"),
        ("phi3_ddot", Derived::Accel(4), Output, "rad/s2", "Swing acceleration of the pendulum"),
        ("overload", Derived::Overload, Output, "1", "Vertical acceleration in units of g: y1_ddot/g"),
        ("F_found_x", Derived::Foundation(0), Output, "N", "Horizontal force on the foundation through the isolators"),
        ("F_found_y", Derived::Foundation(1), Output, "N", "Vertical force on the foundation through the isolators"),
        ("M_found", Derived::Foundation(2), Output, "N.m", "Moment on the foundation through the isolators"),
        ("P_motor", Derived::DrivePower, Output, "W", "Mechanical power delivered to the shaft: M*phi2_dot"),
        ("P_dissipated", Derived::Dissipated, Output, "W", "Power dissipated in isolators and bearings"),
        ("P_loss_isolators_x", Derived::Loss(0), Local, "W", "Dissipation of the isolators, horizontal"),
        ("P_loss_isolators_y", Derived::Loss(1), Local, "W", "Dissipation of the isolators, vertical"),
        ("P_loss_rocking", Derived::Loss(2), Local, "W", "Dissipation of the isolators in rocking"),
        ("P_loss_bearing_12", Derived::Loss(3), Local, "W", "Friction loss of the table-shaft bearing"),
        ("P_loss_bearing_23", Derived::Loss(4), Local, "W", "Friction loss of the shaft-pendulum bearing"),
        ("E_mech", Derived::Energy, Local, "J", "Kinetic plus potential energy (consistent gravity)"),
    ];
    for (name, d, causality, unit, description) in derived {
        b.computed(named(name, unit, description), Binding::Derived(d), causality);
    }
    b.state(named(STATE_NAMES[idx::FLUX_X], "1", "Motor rotor flux, real part (normalised)"), idx::FLUX_X, Local);
    let flux_y = "Motor rotor flux, imaginary part (normalised); M = -2 Mmax psi flux_Y with psi = \
                  u_supply*omega_nom/omega0";
    b.state(named(STATE_NAMES[idx::FLUX_Y], "1", flux_y), idx::FLUX_Y, Local);
    b.computed(named("der_flux_X", "1/s", "Time derivative of flux_X"), Binding::Derived(Derived::FluxRate(0)), Local);
    b.computed(named("der_flux_Y", "1/s", "Time derivative of flux_Y"), Binding::Derived(Derived::FluxRate(1)), Local);
    // In the model's order, named by its INPUT_NAMES (declared once there): unit, meaning, start.
    let inputs = [
        (
            "rad/s",
            "Synchronous speed of the supply (2 pi f for the 2-pole motor); a frequency \
             converter sets it",
            314.0,
        ),
        (
            "1",
            "Supply voltage ratio: 1 rated, 0 switched off; the stator flux ratio is \
             u_supply*omega_nom/omega0 (V/f drive: u_supply = omega0/omega_nom)",
            1.0,
        ),
        ("N.m", "External drive torque on the shaft, used when external_torque is true", 0.0),
        ("m", "Horizontal displacement of the foundation under the isolators", 0.0),
        ("m", "Vertical displacement of the foundation under the isolators", 0.0),
        ("rad", "Rocking angle of the foundation under the isolators", 0.0),
        (
            "m/s",
            "Horizontal velocity of the foundation (its model's output; not derived \
             from x_found)",
            0.0,
        ),
        (
            "m/s",
            "Vertical velocity of the foundation (its model's output; not derived \
             from y_found)",
            0.0,
        ),
        (
            "rad/s",
            "Rocking rate of the foundation (its model's output; not derived \
             from phi_found)",
            0.0,
        ),
    ];
    for (k, (unit, description, start)) in inputs.into_iter().enumerate() {
        b.input(quantity(INPUT_NAMES[k], unit, description, start, None), Binding::Input(k));
    }

    let real = VarType::Real;
    for info in PARAMETERS {
        let variability = if TUNABLE.contains(&info.name) { Tunable } else { Fixed };
        let upper = (info.range.upper < f64::MAX).then_some(info.range.upper);
        let q = quantity(info.name, info.unit, info.description, info.default, Some(info.range.lower)).up_to(upper);
        b.parameter(q, real, variability, Binding::Param(info));
    }
    let (lo, hi) = crate::simulation::TOLERANCE_RANGE;
    let tolerance = "Relative tolerance of the built-in Rosenbrock stepper, used when the master defines none";
    let q = quantity("tolerance", "1", tolerance, crate::simulation::DEFAULT_TOLERANCE, Some(lo)).up_to(Some(hi));
    b.parameter(q, real, Fixed, Binding::Tolerance);
    let method = "Stepper: 0 Rodas5P (default), 1 Rodas4, 2 Rodas4P (Rosenbrock methods), 3 auto: the explicit \
                  DOP853 where the problem is not stiff, switching to Rodas5P where it is (faster at the paper's \
                  parameters)";
    let q = quantity("solver_method", "", method, 0.0, Some(0.0)).up_to(Some((crate::simulation::METHODS - 1) as f64));
    b.parameter(q, VarType::Integer, Fixed, Binding::SolverMethod);
    let flags = [
        (
            "gravity_as_printed",
            Binding::GravityAsPrinted,
            "Use the paper's printed gravity terms (2.20) instead of the consistent ones",
        ),
        (
            "external_torque",
            Binding::ExternalTorque,
            "Drive the shaft with the input M_ext instead of the built-in induction motor",
        ),
        (
            "interpolate_communication_points",
            Binding::InterpolateCommunicationPoints,
            "Let the stepper take its natural steps past communication points and answer there from its \
             dense output (faster for communication steps shorter than the natural step); default: steps \
             land exactly on every communication point",
        ),
        (
            "exact_kinematics",
            Binding::ExactKinematics,
            "Use the un-linearised kinematics (2.3) of the paper instead of the small-angle mass matrix \
             (beyond the paper; the fast amplitudes agree to about 0.03 %)",
        ),
    ];
    for (name, binding, description) in flags {
        b.parameter(named(name, "", description), VarType::Boolean, Fixed, binding);
    }
    let counters = [
        ("solver_steps", "Accepted steps of the stepper since initialization"),
        ("solver_rejected_steps", "Rejected steps of the stepper since initialization"),
        ("solver_rhs_evaluations", "Evaluations of the right-hand side f(t, y) since initialization"),
        ("solver_jacobians", "Evaluations of the exact Jacobian since initialization"),
        ("solver_lu_decompositions", "LU decompositions of the iteration matrix since initialization"),
    ];
    for (k, (name, description)) in counters.into_iter().enumerate() {
        let (int, discrete, calculated) = (VarType::Integer, Variability::Discrete, Some(Initial::Calculated));
        b.push(named(name, "", description), int, Local, discrete, calculated, Binding::SolverStat(k));
    }
    b.vars
}

/// The value of a derived quantity in the model's outputs (`g` for the overload).
pub fn derived_value(d: Derived, out: &crate::model::Outputs, g: f64) -> f64 {
    match d {
        Derived::Torque => out.torque,
        Derived::Accel(k) => out.accel[k],
        Derived::Overload => out.accel[1] / g,
        Derived::Foundation(k) => out.foundation[k],
        Derived::DrivePower => out.drive_power,
        Derived::Dissipated => out.dissipation.iter().sum(),
        Derived::Loss(k) => out.dissipation[k],
        Derived::Energy => out.energy,
        Derived::FluxRate(k) => out.flux_rate[k],
    }
}

/// The variable holding the time derivative of state i (Model Exchange: `derivative` attribute).
pub fn derivative_of_state(i: usize) -> Binding {
    match i {
        0..=4 => Binding::State(i + 5),
        5..=9 => Binding::Derived(Derived::Accel(i - 5)),
        _ => Binding::Derived(Derived::FluxRate(i - 10)),
    }
}

struct VariableTable {
    /// In value-reference order: the variable with value reference k sits at k - 1.
    vars: Vec<Variable>,
    guid: String,
}

/// The table, built once; it never changes afterwards.
fn table() -> &'static VariableTable {
    static TABLE: OnceLock<VariableTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        // The builder numbers the variables 1, 2, ... in order (tests/value_references-0.2.0.csv pins them).
        let vars = build();
        assert_eq!(vars.len() + 1, FMI3_TIME_VR as usize, "time takes the number after the last variable");
        let guid = guid_of(&vars);
        VariableTable { vars, guid }
    })
}

pub fn variables() -> &'static [Variable] {
    &table().vars
}

/// The FMU's GUID: derived from its interface, so that it changes exactly when the interface
/// does (an importer that cached value references then refuses the new FMU instead of writing
/// to the wrong variable).
pub fn guid() -> &'static str {
    &table().guid
}
pub fn by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_unique_across_types_and_found_again() {
        let mut vrs: Vec<u32> = variables().iter().map(|v| v.vr).chain([FMI3_TIME_VR]).collect();
        vrs.sort();
        let before = vrs.len();
        vrs.dedup();
        assert_eq!(vrs.len(), before, "a value reference given twice");
        // The instance finds value reference k at position k - 1 (`Model::variables`).
        for (k, v) in variables().iter().enumerate() {
            assert_eq!(v.vr as usize, k + 1, "{} is not at its value reference's position", v.name);
        }
        assert_eq!((FMI3_TIME.vr, FMI3_TIME.name), (FMI3_TIME_VR, "time"));
    }

    #[test]
    fn names_are_unique_and_the_contract_names_exist() {
        let mut names: Vec<&str> = variables().iter().map(|v| v.name).collect();
        names.sort();
        let before = names.len();
        names.dedup();
        assert_eq!(before, names.len(), "duplicate variable names");
        for name in [
            "x1", "y1", "phi1", "phi2", "phi3", "x1_dot", "y1_dot", "phi1_dot", "phi2_dot", "phi3_dot", "M", "cx",
            "cy", "mux", "muy", "mu2", "mu3", "eps", "H12", "H23", "Hi3", "m1", "m2", "m3", "J1", "J2", "J3", "g",
            "Mmax", "T_D", "s_k", "m_load", "k_load", "omega0",
        ] {
            assert!(by_name(name).is_some(), "missing variable {name}");
        }
        assert_eq!(by_name("omega0").unwrap().causality, Causality::Input);
        assert_eq!(by_name("omega0").unwrap().start, Some(314.0));
    }

    #[test]
    fn the_guid_changes_exactly_when_the_interface_does() {
        let vars = variables().to_vec();
        let base = guid_of(&vars);
        // The hash against the FNV reference's test vectors (the empty string hashes to the
        // offset basis; "a"), and the GUID against the one release 0.2.0 shipped in its
        // modelDescription.xml (the table's interface has not changed since).
        assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
        assert_eq!(guid(), "{6fc38e45-b819-c28f-9688-72ce59a74ee2}");
        assert!(base.len() == 38 && base.starts_with('{') && base.ends_with('}'), "{base}");
        // Not the interface: descriptions, start values, the order in the XML.
        let mut v = vars.clone();
        v[0].description = "another description";
        v[0].start = Some(1.0);
        v.reverse();
        assert_eq!(guid_of(&v), base);
        // The interface: each field of one variable.
        let changes: [fn(&mut Variable); 6] = [
            |x| x.name = "renamed",
            |x| x.vr += 1000,
            |x| x.unit = "km",
            |x| x.causality = Causality::Local,
            |x| x.variability = Variability::Fixed,
            |x| x.initial = None,
        ];
        for (k, change) in changes.iter().enumerate() {
            let mut v = vars.clone();
            change(&mut v[0]);
            assert_ne!(guid_of(&v), base, "change {k} kept the GUID");
        }
        // A new variable changes it too.
        let mut v = vars.clone();
        let mut extra = vars[0].clone();
        extra.name = "new_output";
        extra.vr = 999;
        v.push(extra);
        assert_ne!(guid_of(&v), base);
    }

    #[test]
    fn every_real_variable_has_a_unit_and_every_variable_a_description() {
        for v in variables() {
            assert!(!v.description.is_empty(), "{}", v.name);
            if v.ty == VarType::Real {
                assert!(!v.unit.is_empty(), "{} has no unit", v.name);
            }
        }
    }
}
