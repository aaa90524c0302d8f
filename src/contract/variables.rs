//! The variables of an FMU as the instance, the descriptions and the documentation see them:
//! types, causality, variability, what each value reference reads and writes ([`Binding`]), and
//! the GUID that follows from an interface. Every model lists its own (`crate::table::variables`,
//! `crate::companions`).

use crate::model::ParamInfo;

/// Enums whose variants have a name in modelDescription.xml: the enum with `name()`.
macro_rules! xml_enum {
    ($(#[$doc:meta])* $ty:ident { $($(#[$vdoc:meta])* $variant:ident = $name:literal),* $(,)? }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $ty { $($(#[$vdoc])* $variant),* }

        impl $ty {
            /// The name in modelDescription.xml.
            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => $name),* }
            }
        }
    };
}

xml_enum!(VarType { Real = "Real", Integer = "Integer", Boolean = "Boolean" });
xml_enum!(Causality {
    Parameter = "parameter",
    Input = "input",
    Output = "output",
    Local = "local",
    /// FMI 3.0's `time` only.
    Independent = "independent",
});
xml_enum!(Variability {
    Fixed = "fixed",
    /// A parameter that may change at communication points (the load on the table).
    Tunable = "tunable",
    /// Changes only at communication points (the solver's counters).
    Discrete = "discrete",
    Continuous = "continuous",
});
xml_enum!(Initial { Exact = "exact", Calculated = "calculated" });

impl Variable {
    /// The start value as modelDescription.xml writes it (true/false, an integer, a real).
    pub fn start_text(&self) -> Option<String> {
        self.start.map(|s| match self.ty {
            VarType::Boolean => (if s != 0.0 { "true" } else { "false" }).to_string(),
            VarType::Integer => format!("{}", s as i64),
            VarType::Real => format!("{s}"),
        })
    }
}

/// Quantities computed from the state and the inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Derived {
    Torque,
    Accel(usize),
    Overload,
    Foundation(usize),
    DrivePower,
    Dissipated,
    Loss(usize),
    Energy,
    /// Time derivative of the motor flux state k (X, Y), for Model Exchange.
    FluxRate(usize),
}

/// What a value reference reads and writes.
#[derive(Debug, Clone, Copy)]
pub enum Binding {
    /// A state: an output (or local) whose start value is the initial condition.
    State(usize),
    Param(&'static ParamInfo),
    GravityAsPrinted,
    ExternalTorque,
    ExactKinematics,
    Tolerance,
    SolverMethod,
    InterpolateCommunicationPoints,
    /// Work counter k of the stepper: steps, rejected, f evaluations, Jacobians, LU.
    SolverStat(usize),
    /// The table's input k, in the order of its `INPUT_NAMES` (and of `Inputs::get`, the rates).
    Input(usize),
    Derived(Derived),
    /// The independent variable of FMI 3.0 (`time`): read only.
    Time,
    /// A companion's parameter, input, computed output or state derivative, by its position in
    /// the model's list (`companions::Dynamics`).
    CompanionParam(usize),
    ComponentInput(usize),
    ComponentOutput(usize),
    ComponentDerivative(usize),
}

#[derive(Debug, Clone)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub binding: Binding,
    pub unit: &'static str,
    pub description: &'static str,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// A named quantity of a model: its unit, meaning, start value and admissible range (the start
/// is not used where the variable is calculated).
#[derive(Debug, Clone, Copy)]
pub struct Quantity {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub start: f64,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// A quantity without an upper bound (all of the companions' are so).
pub const fn quantity(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    start: f64,
    min: Option<f64>,
) -> Quantity {
    Quantity { name, unit, description, start, min, max: None }
}

impl Quantity {
    /// The same quantity with an upper bound.
    pub const fn up_to(self, max: Option<f64>) -> Quantity {
        Quantity { max, ..self }
    }
}

/// A quantity with neither a start value nor bounds (the table's states start at 0).
pub const fn named(name: &'static str, unit: &'static str, description: &'static str) -> Quantity {
    quantity(name, unit, description, 0.0, None)
}

/// The one builder of a model's variable table (the table's and every companion's): each
/// variable takes the next value reference, its 1-based position, which is also its position in
/// both XMLs' ModelVariables (since release 0.2.0; tests/value_references-0.2.0.csv pins them).
#[derive(Default)]
pub struct Builder {
    pub vars: Vec<Variable>,
}

impl Builder {
    /// Any variable of the quantity `q`, with its bounds; a calculated one has no start value
    /// (FMI 2.0.4 section 2.2.7 and FMI 3.0.2 section 2.4.7.5: `start` is not allowed then).
    pub fn push(
        &mut self,
        q: Quantity,
        ty: VarType,
        causality: Causality,
        variability: Variability,
        initial: Option<Initial>,
        binding: Binding,
    ) -> &mut Variable {
        let (vr, start) = (self.vars.len() as u32 + 1, (initial != Some(Initial::Calculated)).then_some(q.start));
        let Quantity { name, unit, description, min, max, .. } = q;
        let v = Variable { name, vr, ty, causality, variability, initial, binding, unit, description, start, min, max };
        self.vars.push(v);
        self.vars.last_mut().unwrap()
    }

    /// A continuous state (an output or a local): its start value is the initial condition.
    pub fn state(&mut self, q: Quantity, i: usize, causality: Causality) -> &mut Variable {
        self.push(q, VarType::Real, causality, Variability::Continuous, Some(Initial::Exact), Binding::State(i))
    }

    /// A Real the model computes (an output, a local, a state derivative).
    pub fn computed(&mut self, q: Quantity, binding: Binding, causality: Causality) -> &mut Variable {
        self.push(q, VarType::Real, causality, Variability::Continuous, Some(Initial::Calculated), binding)
    }

    /// A continuous Real input.
    pub fn input(&mut self, q: Quantity, binding: Binding) -> &mut Variable {
        self.push(q, VarType::Real, Causality::Input, Variability::Continuous, None, binding)
    }

    /// A parameter with its start value.
    pub fn parameter(&mut self, q: Quantity, ty: VarType, variability: Variability, binding: Binding) -> &mut Variable {
        self.push(q, ty, Causality::Parameter, variability, Some(Initial::Exact), binding)
    }
}

impl Variable {
    /// Is it a count that needs 64 bits without sign (the stepper's counters), rather than an
    /// index or a small integer? A standard with typed integers gives it its unsigned 64-bit type.
    pub fn is_count(&self) -> bool {
        matches!(self.binding, Binding::SolverStat(_))
    }
}

/// FMI 3.0's independent variable `time` with value reference `vr` (the table's or a companion's).
pub const fn time_variable(vr: u32) -> Variable {
    Variable {
        name: "time",
        vr,
        ty: VarType::Real,
        causality: Causality::Independent,
        variability: Variability::Continuous,
        initial: None,
        binding: Binding::Time,
        unit: "s",
        description: "Simulation time",
        start: None,
        min: None,
        max: None,
    }
}

/// Does a binding denote the same quantity as another (bindings hold references, so compare
/// what they point at)?
pub fn same_binding(a: &Binding, b: &Binding) -> bool {
    match (a, b) {
        (Binding::State(i), Binding::State(j)) => i == j,
        (Binding::Derived(x), Binding::Derived(y)) => x == y,
        (Binding::Input(x), Binding::Input(y)) => x == y,
        (Binding::ComponentDerivative(i), Binding::ComponentDerivative(j)) => i == j,
        _ => false,
    }
}

/// A GUID from the interface of `vars`: for each variable the line
/// `name|valueReference|type|causality|variability|initial|unit` (as in modelDescription.xml,
/// empty where absent), in (type, value reference) order (the XML's order and the descriptions
/// do not matter). 128-bit FNV-1a (parameters from the FNV reference,
/// http://www.isthe.com/chongo/tech/comp/fnv/), written in the 8-4-4-4-12 form.
pub fn guid_of(vars: &[Variable]) -> String {
    let mut sorted: Vec<&Variable> = vars.iter().collect();
    sorted.sort_by_key(|v| (v.ty as u8, v.vr));
    let mut text = String::new();
    for v in sorted {
        text += &format!(
            "{}|{}|{}|{}|{}|{}|{}\n",
            v.name,
            v.vr,
            v.ty.name(),
            v.causality.name(),
            v.variability.name(),
            v.initial.map_or("", Initial::name),
            v.unit
        );
    }
    let h = format!("{:032x}", fnv1a_128(text.as_bytes()));
    format!("{{{}-{}-{}-{}-{}}}", &h[..8], &h[8..12], &h[12..16], &h[16..20], &h[20..])
}

/// The 128-bit FNV-1a hash (offset basis and prime from the FNV reference,
/// http://www.isthe.com/chongo/tech/comp/fnv/).
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013b;
    bytes.iter().fold(OFFSET, |hash, &byte| (hash ^ u128::from(byte)).wrapping_mul(PRIME))
}

impl Binding {
    /// The position of an input in its model's list of inputs (the table's or a companion's).
    pub fn input_index(self) -> Option<usize> {
        match self {
            Binding::Input(k) => Some(k),
            Binding::ComponentInput(k) => Some(k),
            _ => None,
        }
    }
}
