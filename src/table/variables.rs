//! The table of variables of the vibration table: the single source of truth for its value
//! references, get/set dispatch, the modelDescription.xml and the variables page.

pub use crate::contract::variables::*;
use crate::model::{idx, PARAMETERS};
use std::sync::OnceLock;

pub const TUNABLE: [&str; 2] = ["m_load", "k_load"];

pub const MODEL_IDENTIFIER: &str = "VibrationTable";

/// The value reference of every variable, given once and never changed within a release:
/// importers cache them. Since release 0.2.0 (issue 24) they are unique across all types and
/// equal in the FMI 2.0 and FMI 3.0 interfaces (PyFMI keys its results by the number alone), and
/// each equals the variable's 1-based position in both descriptions' `ModelVariables` (the XMLs
/// list the variables in this order; OMSimulator 3.0 reads FMI 3.0 `dependencies` and `derivative`
/// as positions where the standard says value references, so with the two equal both readings
/// agree; FMI 2.0's `ModelStructure` indices then equal the value references too). A new variable
/// takes the next free number, appended here. `tests/value_references.csv` (hand-written) and
/// `python/tests/test_model_description.py` hold these against the XML.
const VALUE_REFERENCES: &[(&str, u32)] = &[
    ("x1", 1),
    ("y1", 2),
    ("phi1", 3),
    ("phi2", 4),
    ("phi3", 5),
    ("x1_dot", 6),
    ("y1_dot", 7),
    ("phi1_dot", 8),
    ("phi2_dot", 9),
    ("phi3_dot", 10),
    ("M", 11),
    ("x1_ddot", 12),
    ("y1_ddot", 13),
    ("phi1_ddot", 14),
    ("phi2_ddot", 15),
    ("phi3_ddot", 16),
    ("overload", 17),
    ("F_found_x", 18),
    ("F_found_y", 19),
    ("M_found", 20),
    ("P_motor", 21),
    ("P_dissipated", 22),
    ("P_loss_isolators_x", 23),
    ("P_loss_isolators_y", 24),
    ("P_loss_rocking", 25),
    ("P_loss_bearing_12", 26),
    ("P_loss_bearing_23", 27),
    ("E_mech", 28),
    ("flux_X", 29),
    ("flux_Y", 30),
    ("der_flux_X", 31),
    ("der_flux_Y", 32),
    ("omega0", 33),
    ("u_supply", 34),
    ("M_ext", 35),
    ("x_found", 36),
    ("y_found", 37),
    ("phi_found", 38),
    ("x_found_dot", 39),
    ("y_found_dot", 40),
    ("phi_found_dot", 41),
    ("cx", 42),
    ("cy", 43),
    ("mux", 44),
    ("muy", 45),
    ("mu2", 46),
    ("mu3", 47),
    ("eps", 48),
    ("H12", 49),
    ("H23", 50),
    ("Hi3", 51),
    ("m1", 52),
    ("m2", 53),
    ("m3", 54),
    ("J1", 55),
    ("J2", 56),
    ("J3", 57),
    ("g", 58),
    ("Mmax", 59),
    ("T_D", 60),
    ("s_k", 61),
    ("m_load", 62),
    ("k_load", 63),
    ("omega_nom", 64),
    ("tolerance", 65),
    ("solver_method", 66),
    ("gravity_as_printed", 67),
    ("external_torque", 68),
    ("interpolate_communication_points", 69),
    ("exact_kinematics", 70),
    ("solver_steps", 71),
    ("solver_rejected_steps", 72),
    ("solver_rhs_evaluations", 73),
    ("solver_jacobians", 74),
    ("solver_lu_decompositions", 75),
];

/// The FMI 3.0 independent variable `time` (not an FMI 2.0 variable) takes the number after the
/// last FMI 2.0 variable and the last position of the FMI 3.0 `ModelVariables`.
pub const FMI3_TIME_VR: u32 = 76;

/// The FMI 3.0 independent variable `time` (FMI 3.0.2 section 2.4.7.4: exactly one variable
/// has causality independent). Not an FMI 2.0 variable, so not in [`variables`] (the FMI 2.0
/// XML and GUID do not see it); the packager's FMI 3.0 renderer writes it last.
pub static FMI3_TIME: Variable = time_variable(FMI3_TIME_VR);

fn value_reference(name: &str) -> u32 {
    match VALUE_REFERENCES.iter().find(|(n, _)| *n == name) {
        Some(&(_, vr)) => vr,
        None => panic!("variable {name} has no value reference: give it the next free one in VALUE_REFERENCES"),
    }
}

struct Builder {
    vars: Vec<Variable>,
}

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: &'static str,
        ty: VarType,
        causality: Causality,
        variability: Variability,
        initial: Option<Initial>,
        binding: Binding,
        unit: &'static str,
        description: &'static str,
        start: Option<f64>,
    ) -> &mut Variable {
        let vr = value_reference(name);
        self.vars.push(Variable::new(name, vr, ty, causality, variability, initial, binding, unit, description, start));
        self.vars.last_mut().unwrap()
    }

    fn state(&mut self, name: &'static str, i: usize, causality: Causality, unit: &'static str, desc: &'static str) {
        self.push(
            name,
            VarType::Real,
            causality,
            Variability::Continuous,
            Some(Initial::Exact),
            Binding::State(i),
            unit,
            desc,
            Some(0.0),
        );
    }

    fn derived(
        &mut self,
        name: &'static str,
        d: Derived,
        causality: Causality,
        unit: &'static str,
        desc: &'static str,
    ) {
        self.push(
            name,
            VarType::Real,
            causality,
            Variability::Continuous,
            Some(Initial::Calculated),
            Binding::Derived(d),
            unit,
            desc,
            None,
        );
    }
}

fn build() -> Vec<Variable> {
    use Causality::*;
    let mut b = Builder { vars: vec![] };
    // Coordinates and velocities: outputs; their start values are the initial conditions.
    b.state("x1", idx::X1, Output, "m", "Horizontal displacement of the working body");
    b.state("y1", idx::Y1, Output, "m", "Vertical displacement of the working body");
    b.state("phi1", idx::PHI1, Output, "rad", "Rocking angle of the working body");
    b.state("phi2", idx::PHI2, Output, "rad", "Absolute angle of the eccentric shaft (grows without bound)");
    b.state("phi3", idx::PHI3, Output, "rad", "Swing angle of the pendulum");
    b.state("x1_dot", idx::X1_DOT, Output, "m/s", "Horizontal velocity of the working body");
    b.state("y1_dot", idx::Y1_DOT, Output, "m/s", "Vertical velocity of the working body");
    b.state("phi1_dot", idx::PHI1_DOT, Output, "rad/s", "Rocking rate of the working body");
    b.state("phi2_dot", idx::PHI2_DOT, Output, "rad/s", "Shaft speed");
    b.state("phi3_dot", idx::PHI3_DOT, Output, "rad/s", "Swing rate of the pendulum");
    b.derived("M", Derived::Torque, Output, "N.m", "Torque on the shaft (motor's, or M_ext)");
    b.derived("x1_ddot", Derived::Accel(0), Output, "m/s2", "Horizontal acceleration of the working body");
    b.derived("y1_ddot", Derived::Accel(1), Output, "m/s2", "Vertical acceleration of the working body");
    b.derived("phi1_ddot", Derived::Accel(2), Output, "rad/s2", "Rocking acceleration of the working body");
    b.derived("phi2_ddot", Derived::Accel(3), Output, "rad/s2", "Shaft acceleration");
    b.derived("phi3_ddot", Derived::Accel(4), Output, "rad/s2", "Swing acceleration of the pendulum");
    b.derived("overload", Derived::Overload, Output, "1", "Vertical acceleration in units of g: y1_ddot/g");
    b.derived(
        "F_found_x",
        Derived::Foundation(0),
        Output,
        "N",
        "Horizontal force on the foundation through the isolators",
    );
    b.derived(
        "F_found_y",
        Derived::Foundation(1),
        Output,
        "N",
        "Vertical force on the foundation through the isolators",
    );
    b.derived("M_found", Derived::Foundation(2), Output, "N.m", "Moment on the foundation through the isolators");
    b.derived("P_motor", Derived::DrivePower, Output, "W", "Mechanical power delivered to the shaft: M*phi2_dot");
    b.derived("P_dissipated", Derived::Dissipated, Output, "W", "Power dissipated in isolators and bearings");
    b.derived("P_loss_isolators_x", Derived::Loss(0), Local, "W", "Dissipation of the isolators, horizontal");
    b.derived("P_loss_isolators_y", Derived::Loss(1), Local, "W", "Dissipation of the isolators, vertical");
    b.derived("P_loss_rocking", Derived::Loss(2), Local, "W", "Dissipation of the isolators in rocking");
    b.derived("P_loss_bearing_12", Derived::Loss(3), Local, "W", "Friction loss of the table-shaft bearing");
    b.derived("P_loss_bearing_23", Derived::Loss(4), Local, "W", "Friction loss of the shaft-pendulum bearing");
    b.derived("E_mech", Derived::Energy, Local, "J", "Kinetic plus potential energy (consistent gravity)");
    b.state("flux_X", idx::FLUX_X, Local, "1", "Motor rotor flux, real part (normalised)");
    b.state(
        "flux_Y",
        idx::FLUX_Y,
        Local,
        "1",
        "Motor rotor flux, imaginary part (normalised); M = -2 Mmax psi flux_Y with psi = u_supply*omega_nom/omega0",
    );
    b.derived("der_flux_X", Derived::FluxRate(0), Local, "1/s", "Time derivative of flux_X");
    b.derived("der_flux_Y", Derived::FluxRate(1), Local, "1/s", "Time derivative of flux_Y");

    b.push(
        "omega0",
        VarType::Real,
        Input,
        Variability::Continuous,
        None,
        Binding::Input(InputId::Omega0),
        "rad/s",
        "Synchronous speed of the supply (2 pi f for the 2-pole motor); a frequency converter sets it",
        Some(314.0),
    );
    b.push(
        "u_supply",
        VarType::Real,
        Input,
        Variability::Continuous,
        None,
        Binding::Input(InputId::USupply),
        "1",
        "Supply voltage ratio: 1 rated, 0 switched off; the stator flux ratio is u_supply*omega_nom/omega0 (V/f drive: u_supply = omega0/omega_nom)",
        Some(1.0),
    );
    b.push(
        "M_ext",
        VarType::Real,
        Input,
        Variability::Continuous,
        None,
        Binding::Input(InputId::MExt),
        "N.m",
        "External drive torque on the shaft, used when external_torque is true",
        Some(0.0),
    );
    // The foundation's motion under the isolators (model-notes 3b): a foundation or building
    // model outputs its displacement and its rate; the isolators act on the relative motion.
    let base_inputs: [(&str, InputId, &str, &str); 6] = [
        ("x_found", InputId::XFound, "m", "Horizontal displacement of the foundation under the isolators"),
        ("y_found", InputId::YFound, "m", "Vertical displacement of the foundation under the isolators"),
        ("phi_found", InputId::PhiFound, "rad", "Rocking angle of the foundation under the isolators"),
        (
            "x_found_dot",
            InputId::XFoundDot,
            "m/s",
            "Horizontal velocity of the foundation (its model's output; not derived from x_found)",
        ),
        (
            "y_found_dot",
            InputId::YFoundDot,
            "m/s",
            "Vertical velocity of the foundation (its model's output; not derived from y_found)",
        ),
        (
            "phi_found_dot",
            InputId::PhiFoundDot,
            "rad/s",
            "Rocking rate of the foundation (its model's output; not derived from phi_found)",
        ),
    ];
    for (name, id, unit, desc) in base_inputs {
        b.push(name, VarType::Real, Input, Variability::Continuous, None, Binding::Input(id), unit, desc, Some(0.0));
    }

    for info in PARAMETERS {
        let v = b.push(
            info.name,
            VarType::Real,
            Parameter,
            if TUNABLE.contains(&info.name) { Variability::Tunable } else { Variability::Fixed },
            Some(Initial::Exact),
            Binding::Param(info),
            info.unit,
            info.description,
            Some(info.default),
        );
        v.min = Some(info.range.lower);
        if info.range.upper < f64::MAX {
            v.max = Some(info.range.upper);
        }
    }
    let tol = b.push(
        "tolerance",
        VarType::Real,
        Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        Binding::Tolerance,
        "1",
        "Relative tolerance of the built-in Rosenbrock stepper, used when the master defines none",
        Some(crate::simulation::DEFAULT_TOLERANCE),
    );
    (tol.min, tol.max) = (Some(crate::simulation::TOLERANCE_RANGE.0), Some(crate::simulation::TOLERANCE_RANGE.1));
    let method = b.push(
        "solver_method",
        VarType::Integer,
        Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        Binding::SolverMethod,
        "",
        "Stepper: 0 Rodas5P (default), 1 Rodas4, 2 Rodas4P (Rosenbrock methods), 3 auto: the explicit DOP853 where the problem is not stiff, switching to Rodas5P where it is (faster at the paper's parameters)",
        Some(0.0),
    );
    method.min = Some(0.0);
    method.max = Some((crate::simulation::METHODS - 1) as f64);
    b.push(
        "gravity_as_printed",
        VarType::Boolean,
        Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        Binding::GravityAsPrinted,
        "",
        "Use the paper's printed gravity terms (2.20) instead of the consistent ones",
        Some(0.0),
    );
    b.push(
        "external_torque",
        VarType::Boolean,
        Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        Binding::ExternalTorque,
        "",
        "Drive the shaft with the input M_ext instead of the built-in induction motor",
        Some(0.0),
    );
    b.push(
        "interpolate_communication_points",
        VarType::Boolean,
        Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        Binding::InterpolateCommunicationPoints,
        "",
        "Let the stepper take its natural steps past communication points and answer there from its \
         dense output (faster for communication steps shorter than the natural step); default: steps \
         land exactly on every communication point",
        Some(0.0),
    );
    b.push(
        "exact_kinematics",
        VarType::Boolean,
        Parameter,
        Variability::Fixed,
        Some(Initial::Exact),
        Binding::ExactKinematics,
        "",
        "Use the un-linearised kinematics (2.3) of the paper instead of the small-angle mass matrix \
         (beyond the paper; the fast amplitudes agree to about 0.03 %)",
        Some(0.0),
    );
    for (k, (name, description)) in [
        ("solver_steps", "Accepted steps of the stepper since initialization"),
        ("solver_rejected_steps", "Rejected steps of the stepper since initialization"),
        ("solver_rhs_evaluations", "Evaluations of the right-hand side f(t, y) since initialization"),
        ("solver_jacobians", "Evaluations of the exact Jacobian since initialization"),
        ("solver_lu_decompositions", "LU decompositions of the iteration matrix since initialization"),
    ]
    .into_iter()
    .enumerate()
    {
        b.push(
            name,
            VarType::Integer,
            Local,
            Variability::Discrete,
            Some(Initial::Calculated),
            Binding::SolverStat(k),
            "",
            description,
            None,
        );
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

struct Table {
    /// In value-reference order: the variable with value reference k sits at k - 1.
    vars: Vec<Variable>,
    guid: String,
}

/// The table, built once; it never changes afterwards.
fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut vars = build();
        vars.sort_by_key(|v| v.vr);
        for (i, v) in vars.iter().enumerate() {
            assert_eq!(
                v.vr as usize,
                i + 1,
                "value references must run 1, 2, ... without gaps or repeats ({})",
                v.name
            );
        }
        assert_eq!(vars.len() + 1, FMI3_TIME_VR as usize, "time takes the number after the last variable");
        let guid = guid_of(&vars);
        Table { vars, guid }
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
/// The variable behind a value reference (of any type; FMI 2.0's `time` is none).
pub fn find(vr: u32) -> Option<&'static Variable> {
    (vr as usize).checked_sub(1).and_then(|i| table().vars.get(i))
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
        for v in variables() {
            assert_eq!(find(v.vr).unwrap().name, v.name);
        }
        assert!(find(FMI3_TIME_VR).is_none(), "time is not an FMI 2.0 variable");
        assert_eq!((FMI3_TIME.vr, FMI3_TIME.name), (FMI3_TIME_VR, "time"));
        assert!(find(0).is_none());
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
