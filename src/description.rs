//! modelDescription.xml, rendered from the table of variables.

use crate::instance::variables::{self, Binding, Causality, Derived, Initial, InputId, VarType, Variable};
use crate::instance::LOG_CATEGORIES;
use crate::model::{idx, Inputs, Params, State, VibrationTable, N_INPUTS, N_STATES};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

/// Where the committed copy lives, relative to the crate root.
pub const COMMITTED_PATH: &str = "modelDescription/modelDescription.xml";

/// SI base-unit exponents (kg, m, s, rad) of every unit the table uses.
fn base_unit(unit: &str) -> Option<[i32; 4]> {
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
        "W" => [1, 2, -3, 0],
        "J" => [1, 2, -2, 0],
        "1/s" => [0, 0, -1, 0],
        _ => return None,
    })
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
    outputs: Vec<Vec<(crate::model::Outputs, crate::model::Outputs)>>,
    /// The same per input (direct feedthrough).
    input_probes: Vec<Vec<(crate::model::Outputs, crate::model::Outputs)>>,
    /// The same per model parameter (a Real one moved by 1e-3 of its size, a Boolean flipped).
    parameters: Vec<(&'static Variable, Vec<(crate::model::Outputs, crate::model::Outputs)>)>,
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
    let base = crate::model::Base { q: [2.1e-5, -3.2e-5, 1.3e-5], qd: [1.1e-3, -2.3e-3, 4.7e-4] };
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
                shifted[j] += 1e-3 * (y[j].abs() + crate::simulation::NOMINALS[j]);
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
        let value = |o: &crate::model::Outputs| variables::derived_value(d, o, 9.81);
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
                let value = |o: &crate::model::Outputs| variables::derived_value(d, o, 9.81);
                let moves = |probes: &Vec<(crate::model::Outputs, crate::model::Outputs)>| {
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
        let derivatives = (0..crate::model::N_STATES)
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

struct Xml(Writer<Vec<u8>>);

impl Xml {
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.0.write_event(Event::Empty(element(name, attrs))).expect("writing to memory");
    }
    fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.0.write_event(Event::Start(element(name, attrs))).expect("writing to memory");
    }
    fn close(&mut self, name: &str) {
        self.0.write_event(Event::End(BytesEnd::new(name))).expect("writing to memory");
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
        let exps = base_unit(unit).unwrap_or_else(|| panic!("unit {unit} has no base-unit definition"));
        xml.open("Unit", &[("name", unit.into())]);
        let attrs: Vec<(&str, String)> = ["kg", "m", "s", "rad"]
            .iter()
            .zip(exps)
            .filter(|(_, e)| *e != 0)
            .map(|(n, e)| (*n, e.to_string()))
            .collect();
        xml.empty("BaseUnit", &attrs);
        for (_, name, factor) in display.iter().filter(|(u, _, _)| *u == unit) {
            xml.empty("DisplayUnit", &[("name", name.to_string()), ("factor", num(*factor))]);
        }
        xml.close("Unit");
    }
    xml.close("UnitDefinitions");
}

/// LogCategories and DefaultExperiment: the same elements in FMI 2.0 and 3.0.
fn write_log_categories_and_experiment(xml: &mut Xml) {
    xml.open("LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES {
        xml.empty("Category", &[("name", name.into()), ("description", description.into())]);
    }
    xml.close("LogCategories");

    xml.empty(
        "DefaultExperiment",
        &[
            ("startTime", "0".into()),
            ("stopTime", "2".into()),
            ("tolerance", num(crate::simulation::DEFAULT_TOLERANCE)),
            ("stepSize", "0.001".into()),
        ],
    );
}

/// What may differ between the committed description and a packaged one.
pub struct RenderOptions<'a> {
    pub model_identifier: &'a str,
    /// generationDateAndTime (xs:dateTime, UTC); left out of the committed copy so that it stays
    /// comparable, set in every packaged FMU.
    pub generated_at: Option<&'a str>,
}

/// A new document with the root element open: the attributes both versions share, then the
/// version's own (FMI 2.0's guid and event-indicator count, FMI 3.0's instantiationToken).
fn open_description(opts: &RenderOptions, version: &str, token: (&str, String), extra: &[(&str, &str)]) -> Xml {
    let mut xml = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    xml.0.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).expect("writing to memory");
    let attrs: Vec<(&str, String)> = [
        ("fmiVersion", version.to_string()),
        ("modelName", opts.model_identifier.into()),
        token,
        (
            "description",
            "Eccentric-pendulum vibration table (Lanets et al. 2020): 5-DOF mechanics, induction motor, \
             built-in Rosenbrock stepper"
                .into(),
        ),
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

/// The committed modelDescription.xml: default model identifier, no generation time.
pub fn render() -> String {
    render_with(&RenderOptions { model_identifier: variables::MODEL_IDENTIFIER, generated_at: None })
}

/// The complete modelDescription.xml.
pub fn render_with(opts: &RenderOptions) -> String {
    let vars = variables::variables();
    let index_of = |v: &Variable| vars.iter().position(|w| std::ptr::eq(w, v)).unwrap() + 1;
    let mut xml =
        open_description(opts, "2.0", ("guid", variables::guid().into()), &[("numberOfEventIndicators", "0")]);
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
            ("canInterpolateInputs", "true".into()),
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
    write_log_categories_and_experiment(&mut xml);

    xml.open("ModelVariables", &[]);
    for v in vars {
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
            if let Some(i) = (0..crate::model::N_STATES)
                .find(|&i| variables::same_binding(&variables::derivative_of_state(i), &v.binding))
            {
                let state = vars.iter().position(|w| matches!(w.binding, Binding::State(j) if j == i)).unwrap() + 1;
                type_attrs.push(("derivative", state.to_string()));
            }
        }
        if let Some(min) = v.min {
            type_attrs.push(("min", num(min)));
        }
        if let Some(max) = v.max {
            type_attrs.push(("max", num(max)));
        }
        if let Binding::State(i) = v.binding {
            // The same nominals as fmi2GetNominalsOfContinuousStates and the stepper's weights.
            type_attrs.push(("nominal", num(crate::simulation::NOMINALS[i])));
        }
        if let Some(start) = v.start_text() {
            type_attrs.push(("start", start));
        }
        xml.empty(v.ty.name(), &type_attrs);
        xml.close("ScalarVariable");
    }
    xml.close("ModelVariables");

    let structure = Structure::new(vars);
    let knowns = |v: &Variable| -> Vec<usize> { structure.knowns(v).into_iter().map(index_of).collect() };
    let unknown = |xml: &mut Xml, v: &Variable, deps: Vec<usize>| {
        let mut deps = deps;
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
    xml.open("Outputs", &[]);
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        unknown(&mut xml, v, knowns(v));
    }
    xml.close("Outputs");
    xml.open("Derivatives", &[]);
    for v in &structure.derivatives {
        unknown(&mut xml, v, knowns(v));
    }
    xml.close("Derivatives");
    // At initialization: a calculated output or state derivative depends on the start values of
    // the states it reads (initial="exact"), on the inputs it reads and on the model parameters
    // that change it: the same sparsity as in Continuous-Time Mode plus the parameters' probes.
    xml.open("InitialUnknowns", &[]);
    for v in structure.initial_unknowns() {
        unknown(&mut xml, v, structure.initial_knowns(v).into_iter().map(index_of).collect());
    }
    xml.close("InitialUnknowns");
    xml.close("ModelStructure");
    xml.close("fmiModelDescription");
    let mut text = String::from_utf8(xml.0.into_inner()).expect("XML is UTF-8");
    text.push('\n');
    text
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
    let vars = variables::variables();
    let mut xml = open_description(opts, "3.0", ("instantiationToken", variables::guid().into()), &[]);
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
    write_log_categories_and_experiment(&mut xml);

    xml.open("ModelVariables", &[]);
    for v in vars {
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
            if let Some(i) = (0..crate::model::N_STATES)
                .find(|&i| variables::same_binding(&variables::derivative_of_state(i), &v.binding))
            {
                let state = vars.iter().find(|w| matches!(w.binding, Binding::State(j) if j == i)).unwrap();
                attrs.push(("derivative", state.vr.to_string()));
            }
            if let Binding::State(i) = v.binding {
                attrs.push(("nominal", num(crate::simulation::NOMINALS[i])));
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
        xml.empty(v.fmi3_type(), &attrs);
    }
    // The independent variable last: its value reference is the number after the last FMI 2.0
    // variable and equals its position, like every other (issue 24).
    let time = &variables::FMI3_TIME;
    xml.empty(
        time.fmi3_type(),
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

    let structure = Structure::new(vars);
    let unknown = |xml: &mut Xml, element: &str, v: &Variable, deps: Vec<&Variable>| {
        let list: Vec<String> = deps.iter().map(|d| d.vr.to_string()).collect();
        let mut attrs = vec![("valueReference", v.vr.to_string()), ("dependencies", list.join(" "))];
        if !list.is_empty() {
            attrs.push(("dependenciesKind", vec!["dependent"; list.len()].join(" ")));
        }
        xml.empty(element, &attrs);
    };
    xml.open("ModelStructure", &[]);
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        unknown(&mut xml, "Output", v, structure.knowns(v));
    }
    for v in &structure.derivatives {
        unknown(&mut xml, "ContinuousStateDerivative", v, structure.knowns(v));
    }
    for v in structure.initial_unknowns() {
        unknown(&mut xml, "InitialUnknown", v, structure.initial_knowns(v));
    }
    xml.close("ModelStructure");
    xml.close("fmiModelDescription");
    let mut text = String::from_utf8(xml.0.into_inner()).expect("XML is UTF-8");
    text.push('\n');
    text
}

/// Markers around the generated variable list in README.md.
pub const README_BEGIN: &str = "<!-- variables:begin (generated by build_fmu from the table of variables) -->";
pub const README_END: &str = "<!-- variables:end -->";

/// The variable list as a Markdown table, for the README.
pub fn variables_markdown() -> String {
    let mut out = String::from("| name | causality | type | unit | start | description |\n|---|---|---|---|---|---|\n");
    for v in variables::variables() {
        out += &format!(
            "| `{}` | {} | {:?} | {} | {} | {} |\n",
            v.name,
            v.causality.name(),
            v.ty,
            v.unit,
            v.start_text().unwrap_or_default(),
            v.description
        );
    }
    out
}

/// `readme` with its generated section replaced by the current one (None without markers).
pub fn refresh_readme(readme: &str) -> Option<String> {
    let begin = readme.find(README_BEGIN)? + README_BEGIN.len();
    let end = readme[begin..].find(README_END)? + begin;
    Some(format!("{}\n{}{}", &readme[..begin], variables_markdown(), &readme[end..]))
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn readme_lists_the_current_variables() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
        let readme = std::fs::read_to_string(path).expect("README.md");
        let refreshed = refresh_readme(&readme).expect("README.md has the variables markers");
        assert!(refreshed == readme, "README.md's variable list is stale: run build_fmu and commit");
    }

    #[test]
    fn every_unit_has_a_definition() {
        for v in variables::variables().iter().filter(|v| v.ty == VarType::Real) {
            assert!(base_unit(v.unit).is_some(), "{}: unit {}", v.name, v.unit);
        }
    }
}
