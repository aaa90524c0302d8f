//! modelDescription.xml, rendered from the table of variables.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use vibtable::companions::{self, Kind};
use vibtable::instance::LOG_CATEGORIES;
use vibtable::model::{idx, Inputs, Params, State, VibrationTable, N_INPUTS, N_STATES};
use vibtable::table::variables::{self, Binding, Causality, Derived, Initial, InputId, VarType, Variable};

/// Where the committed copy lives, relative to the crate root.
pub const COMMITTED_PATH: &str = "modelDescription/modelDescription.xml";

/// SI base-unit exponents (kg, m, s, rad) of every unit the table uses.
pub fn base_unit(unit: &str) -> Option<[i32; 4]> {
    Some(match unit {
        "1" => [0, 0, 0, 0],
        "m" => [0, 1, 0, 0],
        "rad" => [0, 0, 0, 1],
        "kg" => [1, 0, 0, 0],
        "s" => [0, 0, 1, 0],
        "m/s" => [0, 1, -1, 0],
        "m/s2" => [0, 1, -2, 0],
        "rad/s" => [0, 0, -1, 1],
        "rad/s2" => [0, 0, -2, 1],
        "N" => [1, 1, -2, 0],
        "N.m" => [1, 2, -2, 0],
        "N/m" => [1, 0, -2, 0],
        "N.s/m" => [1, 0, -1, 0],
        "N.m.s/rad" => [1, 2, -1, -1],
        "kg.m2" => [1, 2, 0, 0],
        "m2" => [0, 2, 0, 0],
        "m2/s4" => [0, 2, -4, 0],
        "m2/s5" => [0, 2, -5, 0],
        "rad.s/m" => [0, -1, 1, 1],
        "rad/m" => [0, -1, 0, 1],
        "W" => [1, 2, -3, 0],
        "J" => [1, 2, -2, 0],
        "1/s" => [0, 0, -1, 0],
        _ => return None,
    })
}

/// The BaseUnit attributes of `unit`: its nonzero exponents of kg, m, s, rad (the same in FMI
/// and SSP).
pub fn base_unit_attributes(unit: &str) -> Option<Vec<(&'static str, String)>> {
    let exps = base_unit(unit)?;
    Some(
        ["kg", "m", "s", "rad"]
            .into_iter()
            .zip(exps)
            .filter(|(_, e)| *e != 0)
            .map(|(n, e)| (n, e.to_string()))
            .collect(),
    )
}

/// Which states and inputs each derived quantity depends on, found numerically at a generic
/// state (every coordinate away from zero and symmetry) for every structural variant of the
/// model (gravity as printed or not, built-in motor or external torque, small-angle or exact
/// kinematics): the union is what any
/// parameter set may use.
struct Sparsity {
    /// For each state derivative i: (states, inputs).
    derivative: Vec<(Vec<usize>, Vec<InputId>)>,
    /// Probe results for the derived outputs, per state: (perturbed outputs - base) != 0.
    outputs: Vec<Vec<(vibtable::model::Outputs, vibtable::model::Outputs)>>,
    /// The same per input (direct feedthrough).
    input_probes: Vec<Vec<(vibtable::model::Outputs, vibtable::model::Outputs)>>,
    /// The same per model parameter (a Real one moved by 1e-3 of its size, a Boolean flipped).
    parameters: Vec<(&'static Variable, Vec<(vibtable::model::Outputs, vibtable::model::Outputs)>)>,
}

const INPUTS: [InputId; N_INPUTS] = [
    InputId::Omega0,
    InputId::USupply,
    InputId::MExt,
    InputId::XFound,
    InputId::YFound,
    InputId::PhiFound,
    InputId::XFoundDot,
    InputId::YFoundDot,
    InputId::PhiFoundDot,
];

/// Inputs away from zero and symmetry (a moving foundation, a torque on the shaft).
fn generic_inputs() -> Inputs {
    let base = vibtable::model::Base { q: [2.1e-5, -3.2e-5, 1.3e-5], qd: [1.1e-3, -2.3e-3, 4.7e-4] };
    Inputs { m_ext: 2.5, base, ..Inputs::default() }
}

fn generic_state() -> State {
    State::from_column_slice(&[1.1e-4, -2.3e-4, 1.7e-4, 0.83, 0.011, 0.027, 0.079, 0.063, 301.3, -0.019, 0.61, -0.43])
}

fn variants() -> [Params; 4] {
    let base = Params { m_load: 10.0, ..Params::default() };
    [
        base,
        Params { gravity_as_printed: true, ..base },
        Params { external_torque: true, ..base },
        Params { exact_kinematics: true, ..base },
    ]
}

impl Sparsity {
    fn compute() -> Sparsity {
        let y = generic_state();
        let inputs = generic_inputs();
        let mut derivative = vec![(vec![], vec![]); N_STATES];
        let mut outputs = vec![vec![]; N_STATES];
        let mut input_probes = vec![vec![]; N_INPUTS];
        let mut parameters: Vec<_> =
            variables::variables().iter().filter(|v| is_model_parameter(v)).map(|v| (v, vec![])).collect();
        for p in variants() {
            let model = VibrationTable::new(p);
            let jac = model.jacobian(&y, &inputs);
            let sens = model.input_sensitivity(&y, &inputs);
            for (i, (states, ins)) in derivative.iter_mut().enumerate() {
                states.extend((0..N_STATES).filter(|&j| jac[(i, j)] != 0.0));
                ins.extend((0..N_INPUTS).filter(|&k| sens[(i, k)] != 0.0).map(|k| INPUTS[k]));
            }
            let base = model.outputs(&y, &inputs);
            for (j, probes) in outputs.iter_mut().enumerate() {
                let mut shifted = y;
                shifted[j] += 1e-3 * (y[j].abs() + vibtable::simulation::NOMINALS[j]);
                probes.push((base, model.outputs(&shifted, &inputs)));
            }
            for (k, probes) in input_probes.iter_mut().enumerate() {
                let mut moved = inputs;
                moved.set(k, inputs.get(k) + 1e-3 * (inputs.get(k).abs() + 1e-3));
                probes.push((base, model.outputs(&y, &moved)));
            }
            for (v, probes) in parameters.iter_mut() {
                let mut moved = p;
                match v.binding {
                    Binding::Param(info) => {
                        let value = (info.get)(&p);
                        (info.set)(&mut moved, value + 1e-3 * (value.abs() + 1.0));
                    }
                    Binding::GravityAsPrinted => moved.gravity_as_printed = !p.gravity_as_printed,
                    Binding::ExternalTorque => moved.external_torque = !p.external_torque,
                    Binding::ExactKinematics => moved.exact_kinematics = !p.exact_kinematics,
                    _ => unreachable!("not a model parameter"),
                }
                probes.push((base, VibrationTable::new(moved).outputs(&y, &inputs)));
            }
        }
        Sparsity { derivative, outputs, input_probes, parameters }
    }

    /// The model parameters a derived quantity depends on (for <InitialUnknowns>).
    fn parameters_of(&self, d: Derived) -> Vec<&'static Variable> {
        let value = |o: &vibtable::model::Outputs| variables::derived_value(d, o, 9.81);
        self.parameters
            .iter()
            .filter(|(_, probes)| probes.iter().any(|(base, moved)| value(base) != value(moved)))
            .map(|(v, _)| *v)
            .collect()
    }

    /// (states, inputs) of a derived quantity: the inputs are its direct feedthrough.
    fn row(&self, d: Derived) -> (Vec<usize>, Vec<InputId>) {
        match d {
            Derived::Accel(k) => self.derivative[idx::X1_DOT + k].clone(),
            Derived::FluxRate(k) => self.derivative[idx::FLUX_X + k].clone(),
            _ => {
                let value = |o: &vibtable::model::Outputs| variables::derived_value(d, o, 9.81);
                let moves = |probes: &Vec<(vibtable::model::Outputs, vibtable::model::Outputs)>| {
                    probes.iter().any(|(base, probe)| value(base) != value(probe))
                };
                let states = (0..N_STATES).filter(|&j| moves(&self.outputs[j])).collect();
                let inputs = (0..N_INPUTS).filter(|&k| moves(&self.input_probes[k])).map(|k| INPUTS[k]).collect();
                (states, inputs)
            }
        }
    }
}

/// The dependency structure of the variable table, for either version's <ModelStructure>.
struct Structure<'a> {
    vars: &'a [Variable],
    sparsity: Sparsity,
    /// The derivative variable of each state, in state order.
    derivatives: Vec<&'a Variable>,
}

impl<'a> Structure<'a> {
    fn new(vars: &'a [Variable]) -> Structure<'a> {
        let derivatives = (0..vibtable::model::N_STATES)
            .map(|i| {
                let b = variables::derivative_of_state(i);
                vars.iter().find(|w| variables::same_binding(&w.binding, &b)).expect("derivative in table")
            })
            .collect();
        Structure { vars, sparsity: Sparsity::compute(), derivatives }
    }

    fn find(&self, wanted: impl Fn(&Binding) -> bool) -> &'a Variable {
        self.vars.iter().find(|w| wanted(&w.binding)).expect("variable in table")
    }

    /// The states and inputs a variable depends on (Model Exchange reads the states,
    /// Co-Simulation only the inputs of the same lists), without duplicates, in table order.
    fn knowns(&self, v: &Variable) -> Vec<&'a Variable> {
        let (states, inputs): (Vec<usize>, Vec<InputId>) = match v.binding {
            Binding::State(i) => (vec![i], vec![]),
            Binding::Derived(d) => self.sparsity.row(d),
            _ => (vec![], vec![]),
        };
        let mut out: Vec<&Variable> = states
            .into_iter()
            .map(|i| self.find(|b| matches!(b, Binding::State(j) if *j == i)))
            .chain(inputs.into_iter().map(|id| self.find(|b| matches!(b, Binding::Input(i) if *i == id))))
            .collect();
        self.sort(&mut out);
        out
    }

    /// Calculated outputs and state derivatives: the unknowns of Initialization Mode.
    fn initial_unknowns(&self) -> impl Iterator<Item = &'a Variable> + '_ {
        self.vars.iter().filter(|v| {
            v.initial == Some(Initial::Calculated)
                && (v.causality == Causality::Output || self.derivatives.iter().any(|d| std::ptr::eq(*d, *v)))
        })
    }

    /// At initialization a calculated output or state derivative depends on the start values of
    /// the states it reads (initial="exact"), on the inputs it reads and on the model parameters
    /// that change it: the same sparsity as in Continuous-Time Mode plus the parameters' probes.
    fn initial_knowns(&self, v: &Variable) -> Vec<&'a Variable> {
        let Binding::Derived(d) = v.binding else { unreachable!("a calculated unknown is derived") };
        let mut out = self.knowns(v);
        out.extend(self.sparsity.parameters_of(d));
        self.sort(&mut out);
        out
    }

    fn sort(&self, list: &mut Vec<&'a Variable>) {
        let position = |v: &Variable| self.vars.iter().position(|w| std::ptr::eq(w, v)).unwrap();
        list.sort_by_key(|v| position(v));
        list.dedup_by(|a, b| std::ptr::eq(*a, *b));
    }
}

fn num(v: f64) -> String {
    format!("{v}")
}

/// Does this variable describe the model (as opposed to the solver)?
fn is_model_parameter(v: &Variable) -> bool {
    v.causality == Causality::Parameter
        && matches!(
            v.binding,
            Binding::Param(_) | Binding::GravityAsPrinted | Binding::ExternalTorque | Binding::ExactKinematics
        )
}

fn element<'a>(name: &'a str, attrs: &[(&'a str, String)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    e
}

/// An indented XML document in memory (also the packager's SSP files).
pub struct Xml(Writer<Vec<u8>>);

impl Xml {
    /// A new document with its declaration.
    pub fn new() -> Xml {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).expect("writing to memory");
        Xml(w)
    }
    pub fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.0.write_event(Event::Empty(element(name, attrs))).expect("writing to memory");
    }
    pub fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.0.write_event(Event::Start(element(name, attrs))).expect("writing to memory");
    }
    pub fn close(&mut self, name: &str) {
        self.0.write_event(Event::End(BytesEnd::new(name))).expect("writing to memory");
    }
    /// The text, ending with a newline.
    pub fn finish(self) -> String {
        let mut text = String::from_utf8(self.0.into_inner()).expect("XML is UTF-8");
        text.push('\n');
        text
    }
}

impl Default for Xml {
    fn default() -> Self {
        Xml::new()
    }
}

/// UnitDefinitions: every unit of a Real variable by its SI base units, with the given display
/// units (unit, name, factor).
fn write_units(xml: &mut Xml, vars: &[Variable], display: &[(&str, &str, f64)]) {
    let mut units: Vec<&str> = vars.iter().filter(|v| v.ty == VarType::Real).map(|v| v.unit).collect();
    units.push("s"); // the unit of time (FMI 3.0's independent variable)
    units.sort();
    units.dedup();
    xml.open("UnitDefinitions", &[]);
    for unit in units {
        let attrs = base_unit_attributes(unit).unwrap_or_else(|| panic!("unit {unit} has no base-unit definition"));
        xml.open("Unit", &[("name", unit.into())]);
        xml.empty("BaseUnit", &attrs);
        for (_, name, factor) in display.iter().filter(|(u, _, _)| *u == unit) {
            xml.empty("DisplayUnit", &[("name", name.to_string()), ("factor", num(*factor))]);
        }
        xml.close("Unit");
    }
    xml.close("UnitDefinitions");
}

/// LogCategories and DefaultExperiment: the same elements in FMI 2.0 and 3.0.
fn write_log_categories_and_experiment(xml: &mut Xml, doc: &Doc) {
    xml.open("LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES.iter().filter(|(name, _)| doc.table || *name != "logStepperSwitch") {
        xml.empty("Category", &[("name", name.to_string()), ("description", description.to_string())]);
    }
    xml.close("LogCategories");

    let (stop, tolerance, step) = doc.experiment;
    xml.empty(
        "DefaultExperiment",
        &[("startTime", "0".into()), ("stopTime", num(stop)), ("tolerance", num(tolerance)), ("stepSize", num(step))],
    );
}

/// What may differ between the committed description and a packaged one.
pub struct RenderOptions<'a> {
    pub model_identifier: &'a str,
    /// generationDateAndTime (xs:dateTime, UTC); left out of the committed copy so that it stays
    /// comparable, set in every packaged FMU.
    pub generated_at: Option<&'a str>,
}

/// One unknown of <ModelStructure> with the knowns it depends on.
type Unknown<'a> = (&'a Variable, Vec<&'a Variable>);

/// Everything either version's writer needs of one model: the vibration table or a companion.
pub struct Doc<'a> {
    description: &'static str,
    guid: &'a str,
    vars: &'a [Variable],
    /// For each variable (same position): the state it is the derivative of, and a state's
    /// nominal value.
    derivative_of: Vec<Option<&'a Variable>>,
    nominal: Vec<Option<f64>>,
    outputs: Vec<Unknown<'a>>,
    derivatives: Vec<Unknown<'a>>,
    initial_unknowns: Vec<Unknown<'a>>,
    /// DefaultExperiment: stop time, tolerance, step size.
    experiment: (f64, f64, f64),
    /// FMI 3.0's independent variable.
    time: Variable,
    /// The table (directional and adjoint derivatives, input and output derivatives, the
    /// stepper switch's log category) rather than a companion.
    table: bool,
}

/// The vibration table's description.
fn table_doc() -> Doc<'static> {
    let vars = variables::variables();
    let structure = Structure::new(vars);
    let derivative_of = vars
        .iter()
        .map(|v| {
            (0..vibtable::model::N_STATES)
                .find(|&i| variables::same_binding(&variables::derivative_of_state(i), &v.binding))
                .map(|i| vars.iter().find(|w| matches!(w.binding, Binding::State(j) if j == i)).unwrap())
        })
        .collect();
    let nominal = vars
        .iter()
        .map(|v| if let Binding::State(i) = v.binding { Some(vibtable::simulation::NOMINALS[i]) } else { None })
        .collect();
    let outputs = vars.iter().filter(|v| v.causality == Causality::Output).map(|v| (v, structure.knowns(v))).collect();
    let derivatives = structure.derivatives.iter().map(|v| (*v, structure.knowns(v))).collect();
    let initial_unknowns = structure.initial_unknowns().map(|v| (v, structure.initial_knowns(v))).collect();
    Doc {
        description: "Eccentric-pendulum vibration table (Lanets et al. 2020): 5-DOF mechanics, induction motor, \
             built-in Rosenbrock stepper",
        guid: variables::guid(),
        vars,
        derivative_of,
        nominal,
        outputs,
        derivatives,
        initial_unknowns,
        experiment: (2.0, vibtable::simulation::DEFAULT_TOLERANCE, 0.001),
        time: variables::FMI3_TIME.clone(),
        table: true,
    }
}

/// A companion's description. Its <ModelStructure> is found by perturbation at the model's
/// generic point (`Model::generic_point`): an unknown depends on a known whose move by 1e-6 of
/// its size (at least 1e-9) changes it.
fn component_doc(kind: Kind) -> Doc<'static> {
    let model = kind.model();
    let vars = kind.variables();
    let points = model.generic_points();
    let n = model.states().len();
    // The unknowns' values at a point: every state derivative, then every computed output.
    let evaluate = |v: &companions::Values, y: &companions::CState| -> Vec<f64> {
        let d = model.derivatives(v, y);
        let o = model.output_values(0.5, v, y);
        d.iter().take(n).chain(o.iter().take(model.outputs().len())).copied().collect()
    };
    let shifted = |x: f64| x + 1e-6 * x.abs().max(1e-3);
    // For each known variable (a state, an input or a parameter), the unknowns it moves at any
    // of the points.
    let moved_by = |known: &Variable| -> Vec<bool> {
        let mut moved = vec![false; n + model.outputs().len()];
        for (values, y) in &points {
            let base = evaluate(values, y);
            let (mut v, mut z) = (*values, *y);
            match known.binding {
                Binding::State(i) => z[i] = shifted(z[i]),
                Binding::ComponentInput(k) => v.u[k] = shifted(v.u[k]),
                Binding::ComponentParam(k) => v.p[k] = shifted(v.p[k]),
                _ => return moved,
            }
            for (m, (a, b)) in moved.iter_mut().zip(evaluate(&v, &z).iter().zip(&base)) {
                *m |= a != b;
            }
        }
        moved
    };
    let declared = |unknown: &Variable, known: &Variable| {
        model.switching_dependencies().iter().any(|(u, ks)| *u == unknown.name && ks.contains(&known.name))
    };
    let row = |binding: &Binding| match binding {
        Binding::ComponentDerivative(i) => Some(*i),
        Binding::ComponentOutput(k) => Some(n + k),
        _ => None,
    };
    // Every known's probes once, by position in the table.
    let moved: Vec<Vec<bool>> = vars.iter().map(moved_by).collect();
    let knowns_of = |v: &'static Variable, with_parameters: bool| -> Vec<&'static Variable> {
        match (v.binding, row(&v.binding)) {
            (Binding::State(_), _) => vec![v],
            (_, Some(r)) => vars
                .iter()
                .zip(&moved)
                .filter(|(w, moved)| {
                    let eligible = match w.binding {
                        Binding::State(_) | Binding::ComponentInput(_) => true,
                        Binding::ComponentParam(_) => with_parameters,
                        _ => false,
                    };
                    eligible && (moved[r] || declared(v, w))
                })
                .map(|(w, _)| w)
                .collect(),
            _ => vec![],
        }
    };
    let derivative_of = vars
        .iter()
        .map(|v| if let Binding::ComponentDerivative(i) = v.binding { Some(&vars[i]) } else { None })
        .collect();
    let nominal = vars
        .iter()
        .map(|v| if let Binding::State(i) = v.binding { Some(model.states()[i].nominal) } else { None })
        .collect();
    let outputs = vars.iter().filter(|v| v.causality == Causality::Output).map(|v| (v, knowns_of(v, false))).collect();
    let derivatives: Vec<Unknown> = vars
        .iter()
        .filter(|v| matches!(v.binding, Binding::ComponentDerivative(_)))
        .map(|v| (v, knowns_of(v, false)))
        .collect();
    let initial_unknowns = vars
        .iter()
        .filter(|v| v.initial == Some(Initial::Calculated) && row(&v.binding).is_some())
        .map(|v| (v, knowns_of(v, true)))
        .collect();
    let (stop, step) = model.default_experiment();
    Doc {
        description: model.description(),
        guid: kind.guid(),
        vars,
        derivative_of,
        nominal,
        outputs,
        derivatives,
        initial_unknowns,
        experiment: (stop, companions::DEFAULT_TOLERANCE, step),
        time: Variable { vr: kind.time_vr(), ..variables::FMI3_TIME.clone() },
        table: false,
    }
}

/// A new document with the root element open: the attributes both versions share, then the
/// version's own (FMI 2.0's guid and event-indicator count, FMI 3.0's instantiationToken).
fn open_description(
    doc: &Doc,
    opts: &RenderOptions,
    version: &str,
    token: (&str, String),
    extra: &[(&str, &str)],
) -> Xml {
    let mut xml = Xml::new();
    let attrs: Vec<(&str, String)> = [
        ("fmiVersion", version.to_string()),
        ("modelName", opts.model_identifier.into()),
        token,
        ("description", doc.description.into()),
        ("author", env!("CARGO_PKG_AUTHORS").into()),
        ("version", env!("CARGO_PKG_VERSION").into()),
        ("generationTool", format!("vibtable-fmu {} build_fmu", env!("CARGO_PKG_VERSION"))),
        ("variableNamingConvention", "flat".into()),
    ]
    .into_iter()
    .chain(extra.iter().map(|(k, v)| (*k, v.to_string())))
    .chain(opts.generated_at.map(|g| ("generationDateAndTime", g.to_string())))
    .collect();
    xml.open("fmiModelDescription", &attrs);
    xml
}

fn flag(b: bool) -> String {
    b.to_string()
}

/// The committed modelDescription.xml: default model identifier, no generation time.
pub fn render() -> String {
    render_with(&RenderOptions { model_identifier: variables::MODEL_IDENTIFIER, generated_at: None })
}

/// The complete modelDescription.xml.
pub fn render_with(opts: &RenderOptions) -> String {
    render_fmi2(&table_doc(), opts)
}

/// A companion's FMI 2.0 modelDescription.xml.
pub fn render_component(kind: Kind, opts: &RenderOptions) -> String {
    render_fmi2(&component_doc(kind), opts)
}

/// A companion's FMI 3.0 modelDescription.xml.
pub fn render_component_fmi3(kind: Kind, opts: &RenderOptions) -> String {
    render_fmi3_of(&component_doc(kind), opts)
}

/// Where the committed copies of the companions' descriptions live, relative to the crate root
/// (FMI 2.0; FMI 3.0 with `-fmi3` before `.xml`).
pub fn committed_component_path(kind: Kind, fmi3: bool) -> String {
    format!("modelDescription/{}{}.xml", kind.model().identifier(), if fmi3 { "-fmi3" } else { "" })
}

fn render_fmi2(doc: &Doc, opts: &RenderOptions) -> String {
    let vars = doc.vars;
    let index_of = |v: &Variable| vars.iter().position(|w| std::ptr::eq(w, v)).unwrap() + 1;
    let mut xml = open_description(doc, opts, "2.0", ("guid", doc.guid.into()), &[("numberOfEventIndicators", "0")]);
    xml.empty(
        "ModelExchange",
        &[
            ("modelIdentifier", opts.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("completedIntegratorStepNotNeeded", "true".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "true".into()),
        ],
    );
    xml.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", opts.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", flag(doc.table)),
            ("maxOutputDerivativeOrder", "1".into()),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "true".into()),
        ],
    );

    write_units(&mut xml, vars, &[]);
    write_log_categories_and_experiment(&mut xml, doc);

    xml.open("ModelVariables", &[]);
    for (k, v) in vars.iter().enumerate() {
        let mut attrs = vec![
            ("name", v.name.to_string()),
            ("valueReference", v.vr.to_string()),
            ("description", v.description.to_string()),
            ("causality", v.causality.name().into()),
            ("variability", v.variability.name().into()),
        ];
        if let Some(initial) = v.initial {
            attrs.push(("initial", initial.name().into()));
        }
        xml.open("ScalarVariable", &attrs);
        let mut type_attrs = vec![];
        if v.ty == VarType::Real {
            type_attrs.push(("unit", v.unit.to_string()));
            if let Some(state) = doc.derivative_of[k] {
                type_attrs.push(("derivative", index_of(state).to_string()));
            }
        }
        if let Some(min) = v.min {
            type_attrs.push(("min", num(min)));
        }
        if let Some(max) = v.max {
            type_attrs.push(("max", num(max)));
        }
        if let Some(nominal) = doc.nominal[k] {
            // The same nominals as fmi2GetNominalsOfContinuousStates and the stepper's weights.
            type_attrs.push(("nominal", num(nominal)));
        }
        if let Some(start) = v.start_text() {
            type_attrs.push(("start", start));
        }
        xml.empty(v.ty.name(), &type_attrs);
        xml.close("ScalarVariable");
    }
    xml.close("ModelVariables");

    let unknown = |xml: &mut Xml, (v, deps): &Unknown| {
        let mut deps: Vec<usize> = deps.iter().map(|d| index_of(d)).collect();
        deps.sort_unstable();
        deps.dedup();
        let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
        let mut attrs = vec![("index", index_of(v).to_string()), ("dependencies", list.join(" "))];
        if !list.is_empty() {
            attrs.push(("dependenciesKind", vec!["dependent"; list.len()].join(" ")));
        }
        xml.empty("Unknown", &attrs);
    };
    xml.open("ModelStructure", &[]);
    for (element, unknowns) in
        [("Outputs", &doc.outputs), ("Derivatives", &doc.derivatives), ("InitialUnknowns", &doc.initial_unknowns)]
    {
        xml.open(element, &[]);
        for u in unknowns {
            unknown(&mut xml, u);
        }
        xml.close(element);
    }
    xml.close("ModelStructure");
    xml.close("fmiModelDescription");
    xml.finish()
}

/// Where the committed FMI 3.0 copy lives, relative to the crate root.
pub const COMMITTED_PATH_FMI3: &str = "modelDescription/modelDescription-fmi3.xml";

/// Display units offered in the FMI 3.0 description: (unit, display unit, factor), display
/// value = factor * value (FMI 3.0 section 2.4.3).
const DISPLAY_UNITS: [(&str, &str, f64); 3] =
    [("m", "mm", 1e3), ("rad", "deg", 180.0 / std::f64::consts::PI), ("rad/s", "rpm", 30.0 / std::f64::consts::PI)];

/// The committed FMI 3.0 modelDescription.xml: default model identifier, no generation time.
pub fn render_fmi3() -> String {
    render_fmi3_with(&RenderOptions { model_identifier: variables::MODEL_IDENTIFIER, generated_at: None })
}

/// The FMI 3.0 modelDescription.xml, from the same variable table as FMI 2.0's: the same
/// variables with the same value references (plus the independent `time`, last), dependencies
/// by value reference (FMI 3.0 section 2.4.8), which are also the variables' positions.
pub fn render_fmi3_with(opts: &RenderOptions) -> String {
    render_fmi3_of(&table_doc(), opts)
}

fn render_fmi3_of(doc: &Doc, opts: &RenderOptions) -> String {
    let vars = doc.vars;
    let mut xml = open_description(doc, opts, "3.0", ("instantiationToken", doc.guid.into()), &[]);
    let common = [
        ("modelIdentifier", opts.model_identifier.to_string()),
        ("needsExecutionTool", "false".into()),
        ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
        ("canGetAndSetFMUState", "true".into()),
        ("canSerializeFMUState", "true".into()),
        ("providesDirectionalDerivatives", "true".into()),
        ("providesAdjointDerivatives", "true".into()),
    ];
    let me =
        [("needsCompletedIntegratorStep", "false".to_string()), ("providesEvaluateDiscreteStates", "false".into())];
    xml.empty("ModelExchange", &common.iter().cloned().chain(me).collect::<Vec<_>>());
    let cs = [
        ("canHandleVariableCommunicationStepSize", "true".to_string()),
        ("maxOutputDerivativeOrder", "1".into()),
        // No Event Mode in Co-Simulation, no intermediate update (issue: not needed).
        ("hasEventMode", "false".into()),
        ("providesIntermediateUpdate", "false".into()),
        ("mightReturnEarlyFromDoStep", "false".into()),
        ("canReturnEarlyAfterIntermediateUpdate", "false".into()),
    ];
    xml.empty("CoSimulation", &common.iter().cloned().chain(cs).collect::<Vec<_>>());
    write_units(&mut xml, vars, &DISPLAY_UNITS);
    write_log_categories_and_experiment(&mut xml, doc);

    xml.open("ModelVariables", &[]);
    for (k, v) in vars.iter().enumerate() {
        let mut attrs = vec![
            ("name", v.name.to_string()),
            ("valueReference", v.vr.to_string()),
            ("description", v.description.to_string()),
            ("causality", v.causality.name().into()),
            ("variability", v.variability.name().into()),
        ];
        if let Some(initial) = v.initial {
            attrs.push(("initial", initial.name().into()));
        }
        if v.ty == VarType::Real {
            attrs.push(("unit", v.unit.to_string()));
            if let Some((_, display, _)) = DISPLAY_UNITS.iter().find(|(u, _, _)| *u == v.unit) {
                attrs.push(("displayUnit", display.to_string()));
            }
            if let Some(state) = doc.derivative_of[k] {
                attrs.push(("derivative", state.vr.to_string()));
            }
            if let Some(nominal) = doc.nominal[k] {
                attrs.push(("nominal", num(nominal)));
            }
        }
        if let Some(min) = v.min {
            attrs.push(("min", num(min)));
        }
        if let Some(max) = v.max {
            attrs.push(("max", num(max)));
        }
        if let Some(start) = v.start_text() {
            attrs.push(("start", start));
        }
        xml.empty(vibtable::fmi3::type_name(v), &attrs);
    }
    // The independent variable last: its value reference is the number after the last FMI 2.0
    // variable and equals its position, like every other (issue 24).
    let time = &doc.time;
    xml.empty(
        vibtable::fmi3::type_name(time),
        &[
            ("name", time.name.to_string()),
            ("valueReference", time.vr.to_string()),
            ("description", time.description.to_string()),
            ("causality", time.causality.name().into()),
            ("variability", time.variability.name().into()),
            ("unit", time.unit.to_string()),
        ],
    );
    xml.close("ModelVariables");

    let unknown = |xml: &mut Xml, element: &str, (v, deps): &Unknown| {
        let mut deps: Vec<u32> = deps.iter().map(|d| d.vr).collect();
        deps.sort_unstable();
        deps.dedup();
        let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
        let mut attrs = vec![("valueReference", v.vr.to_string()), ("dependencies", list.join(" "))];
        if !list.is_empty() {
            attrs.push(("dependenciesKind", vec!["dependent"; list.len()].join(" ")));
        }
        xml.empty(element, &attrs);
    };
    xml.open("ModelStructure", &[]);
    for (element, unknowns) in [
        ("Output", &doc.outputs),
        ("ContinuousStateDerivative", &doc.derivatives),
        ("InitialUnknown", &doc.initial_unknowns),
    ] {
        for u in unknowns {
            unknown(&mut xml, element, u);
        }
    }
    xml.close("ModelStructure");
    xml.close("fmiModelDescription");
    xml.finish()
}

/// The book's page of variables, written by build_fmu from the same tables as the XMLs (so it
/// cannot drift from them; a test compares the committed page with this).
pub const BOOK_VARIABLES_PATH: &str = "docs/book/src/variables.md";

/// A variable list as a Markdown table with the XML's value references.
fn variables_table(vars: &[variables::Variable]) -> String {
    let mut out = String::from(
        "| name | value reference | causality | variability | type | unit | start | description |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for v in vars {
        out += &format!(
            "| `{}` | {} | {} | {} | {:?} | {} | {} | {} |\n",
            v.name,
            v.vr,
            v.causality.name(),
            v.variability.name(),
            v.ty,
            v.unit,
            v.start_text().unwrap_or_default(),
            v.description.replace('|', "\\|")
        );
    }
    out
}

/// The book's variables page: the table's variables, then each companion's.
pub fn book_variables_page() -> String {
    let mut out = String::from(
        "# Variables\n\n\
         <!-- Generated by build_fmu from the variable tables (src/table/variables.rs, src/companions/):\n\
         do not edit; `cargo run --release --bin build_fmu` rewrites it. -->\n\n\
         Every variable of the FMUs, in the order and with the value references of their\n\
         `modelDescription.xml` (the same numbers in the FMI 2.0 and the FMI 3.0 archive; FMI 3.0's\n\
         types are Float64 for Real, Int32 for `solver_method` and UInt64 for the counters, and it\n\
         adds `time`). Units are the XML's unit names.\n\n## VibrationTable\n\n",
    );
    out += &variables_table(variables::variables());
    for kind in vibtable::companions::KINDS {
        let model = kind.model();
        out += &format!("\n## {}\n\n{}\n\n", model.identifier(), model.description());
        out += &variables_table(kind.variables());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No unknown moves with a known that its ModelStructure entry (found at the generic points)
    /// leaves out, at any of the points around them.
    #[test]
    fn the_description_lists_every_dependency_seen_around_the_generic_points() {
        for kind in vibtable::companions::KINDS {
            let model = kind.model();
            let xml =
                render_component(kind, &RenderOptions { model_identifier: model.identifier(), generated_at: None });
            let listed = |index: u32| -> Vec<u32> {
                let tag = format!("<Unknown index=\"{index}\" dependencies=\"");
                let outputs_and_derivatives = &xml[..xml.find("<InitialUnknowns>").unwrap()];
                let at = outputs_and_derivatives.rfind(&tag).unwrap_or_else(|| panic!("{index} not listed"));
                let rest = &outputs_and_derivatives[at + tag.len()..];
                rest[..rest.find('"').unwrap()].split_whitespace().map(|d| d.parse().unwrap()).collect()
            };
            let n = model.states().len();
            for (v, y) in vibtable::companions::points_around(model) {
                let base_d = model.derivatives(&v, &y);
                let base_o = model.output_values(0.5, &v, &y);
                for known in kind.variables() {
                    let (mut w, mut z) = (v, y);
                    match known.binding {
                        Binding::State(i) => z[i] += 1e-6 * z[i].abs().max(1e-3),
                        Binding::ComponentInput(k) => w.u[k] += 1e-6 * w.u[k].abs().max(1e-3),
                        _ => continue,
                    }
                    let (d, o) = (model.derivatives(&w, &z), model.output_values(0.5, &w, &z));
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
                                model.identifier(),
                                unknown.name,
                                known.name
                            );
                        }
                    }
                    assert!(n <= vibtable::companions::MAX_STATES);
                }
            }
        }
    }

    #[test]
    fn committed_model_description_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(COMMITTED_PATH);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == render(),
            "{COMMITTED_PATH} is stale: run `cargo run --release --bin build_fmu` and commit the result"
        );
    }

    #[test]
    fn committed_fmi3_model_description_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(COMMITTED_PATH_FMI3);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == render_fmi3(),
            "{COMMITTED_PATH_FMI3} is stale: run `cargo run --release --bin build_fmu` and commit the result"
        );
    }

    #[test]
    fn committed_companion_descriptions_are_current() {
        for kind in vibtable::companions::KINDS {
            let opts = RenderOptions { model_identifier: kind.model().identifier(), generated_at: None };
            for (fmi3, xml) in [(false, render_component(kind, &opts)), (true, render_component_fmi3(kind, &opts))] {
                let path = committed_component_path(kind, fmi3);
                let committed = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(&path));
                assert!(
                    committed.ok().as_deref() == Some(xml.as_str()),
                    "{path} is stale: run `cargo run --release --bin build_fmu` and commit the result"
                );
            }
        }
    }

    #[test]
    fn the_books_variables_page_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(BOOK_VARIABLES_PATH);
        let page = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            page == book_variables_page(),
            "{BOOK_VARIABLES_PATH} is stale: run `cargo run --release --bin build_fmu` and commit"
        );
    }

    #[test]
    fn every_unit_has_a_definition() {
        let companions = vibtable::companions::KINDS.iter().flat_map(|k| k.variables());
        for v in variables::variables().iter().chain(companions).filter(|v| v.ty == VarType::Real) {
            assert!(base_unit(v.unit).is_some(), "{}: unit {}", v.name, v.unit);
        }
    }
}
