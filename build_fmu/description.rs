//! modelDescription.xml, rendered from the table of variables.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use vibtable::companions::{Companion, Kind};
use vibtable::contract::variables::same_binding;
use vibtable::contract::Model;
use vibtable::instance::LOG_CATEGORIES;
use vibtable::model::{Inputs, Params, State, VibrationTable};
use vibtable::simulation::{Simulation, SolverSettings};
use vibtable::table::variables::{self, Binding, Causality, Initial, VarType, Variable};
use vibtable::table::Table;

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

/// The vibration table at the points where its <ModelStructure> is probed: a generic state
/// (every coordinate away from zero and symmetry), inputs away from zero (a moving foundation, a
/// torque on the shaft), in every structural variant of the model (gravity as printed or not,
/// built-in motor or external torque, small-angle or exact kinematics): the union is what any
/// parameter set may use.
fn table_points() -> Vec<Table> {
    let y = State::from_column_slice(&[
        1.1e-4, -2.3e-4, 1.7e-4, 0.83, 0.011, 0.027, 0.079, 0.063, 301.3, -0.019, 0.61, -0.43,
    ]);
    let base = vibtable::model::Base { q: [2.1e-5, -3.2e-5, 1.3e-5], qd: [1.1e-3, -2.3e-3, 4.7e-4] };
    let inputs = Inputs { m_ext: 2.5, base, ..Inputs::default() };
    let p = Params { m_load: 10.0, ..Params::default() };
    let variants = [
        p,
        Params { gravity_as_printed: true, ..p },
        Params { external_torque: true, ..p },
        Params { exact_kinematics: true, ..p },
    ];
    let settings = SolverSettings::default();
    variants
        .map(|p| Table { sim: Simulation::new(VibrationTable::new(p), inputs, &settings, 0.5, y), method: 0 })
        .into()
}

/// A companion at each of its model's generic points (`Dynamics::generic_points`), at t = 0.5.
fn companion_points(kind: Kind) -> Vec<Companion> {
    let points = kind.model().generic_points().into_iter();
    points
        .map(|(values, y)| {
            let mut c = Companion { values, ..Companion::new(kind) };
            c.set_states(&y.as_slice()[..c.n_states()]);
            c.set_time(0.5);
            c
        })
        .collect()
}

/// One unknown of <ModelStructure> with the knowns it depends on.
type Unknown<'a> = (&'a Variable, Vec<&'a Variable>);

/// The <ModelStructure> of any model, found by perturbation at `points`: an unknown (a computed
/// output, a state derivative) depends on a known (a state, an input; at initialization also a
/// parameter) whose move by 1e-6 of its size (at least 1e-9) changes it at any of the points, or
/// that `declared` names (a switch's condition: the unknown jumps where the known moves, which
/// no perturbation finds); `derivatives` holds each state's derivative variable. Returns the
/// unknowns of Outputs, Derivatives and InitialUnknowns.
fn model_structure<M: Model>(
    points: &[M],
    derivatives: &[&'static Variable],
    declared: &[(&str, &[&str])],
) -> [Vec<Unknown<'static>>; 3] {
    let vars = points[0].variables();
    let bases: Vec<M::Evaluation> = points.iter().map(|m| m.evaluate()).collect();
    let value = |m: &M, e: &M::Evaluation, v: &Variable| match v.binding {
        Binding::State(i) => m.states()[i],
        b => m.computed(b, e).unwrap_or(0.0),
    };
    // For each known, the unknowns (by position in `vars`) it moves at any of the points.
    let step = |x: f64| 1e-6 * x.abs().max(1e-3);
    let moved: Vec<Vec<bool>> = vars
        .iter()
        .map(|known| {
            let mut moved = vec![false; vars.len()];
            for (m, e) in points.iter().zip(&bases) {
                let mut k = *m;
                match known.binding {
                    Binding::State(i) => k.set_state(i, m.states()[i] + step(m.states()[i])),
                    b if known.ty == VarType::Boolean && m.boolean(b).is_some() => {
                        k.set_boolean(known, !m.boolean(b).unwrap()).expect("a Boolean parameter")
                    }
                    b if m.stored(b).is_some() => {
                        // Up, or down from an upper bound.
                        let x = m.stored(b).unwrap();
                        k.store(known, x + step(x)).or_else(|_| k.store(known, x - step(x))).expect("a probe in range");
                    }
                    _ => return moved,
                }
                let f = k.evaluate();
                for (flag, v) in moved.iter_mut().zip(vars) {
                    *flag |= value(m, e, v) != value(&k, &f, v);
                }
            }
            moved
        })
        .collect();
    let knowns_of = |(u, unknown): (usize, &'static Variable), with_parameters: bool| -> Unknown<'static> {
        if let Binding::State(_) = unknown.binding {
            return (unknown, vec![unknown]);
        }
        let knowns = vars.iter().zip(&moved).filter(|(w, moved)| {
            let eligible = matches!(w.binding, Binding::State(_))
                || w.causality == Causality::Input
                || (with_parameters && w.causality == Causality::Parameter);
            let listed = declared.iter().any(|(name, ks)| *name == unknown.name && ks.contains(&w.name));
            eligible && (moved[u] || listed)
        });
        (unknown, knowns.map(|(w, _)| w).collect())
    };
    let position = |v: &Variable| vars.iter().position(|w| std::ptr::eq(w, v)).unwrap();
    let is_derivative = |v: &Variable| derivatives.iter().any(|d| std::ptr::eq(*d, v));
    let indexed = vars.iter().enumerate();
    [
        indexed.clone().filter(|(_, v)| v.causality == Causality::Output).map(|u| knowns_of(u, false)).collect(),
        derivatives.iter().map(|v| knowns_of((position(v), v), false)).collect(),
        indexed
            .filter(|(_, v)| {
                v.initial == Some(Initial::Calculated) && (v.causality == Causality::Output || is_derivative(v))
            })
            .map(|u| knowns_of(u, true))
            .collect(),
    ]
}

fn num(v: f64) -> String {
    format!("{v}")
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

/// The description of `fmu`, its structure probed at `points`.
fn doc_of<M: Model>(fmu: Fmu, points: &[M]) -> Doc<'static> {
    let no_switches: &[(&str, &[&str])] = &[];
    let (description, guid, (stop, step), declared) = match fmu {
        Fmu::Table => (
            "Eccentric-pendulum vibration table (Lanets et al. 2020): 5-DOF mechanics, induction motor, built-in \
             Rosenbrock stepper",
            variables::guid(),
            (2.0, 0.001),
            no_switches,
        ),
        Fmu::Companion(kind) => {
            let model = kind.model();
            (model.interface().description, kind.guid(), model.default_experiment(), model.switching_dependencies())
        }
    };
    let m = &points[0];
    let vars = m.variables();
    // The variable holding each state's time derivative, in state order.
    let derivatives: Vec<&'static Variable> = (0..m.n_states())
        .map(|i| {
            let b = m.derivative_binding(i);
            vars.iter().find(|v| same_binding(&v.binding, &b)).expect("every state has a derivative variable")
        })
        .collect();
    let [outputs, derivative_unknowns, initial_unknowns] = model_structure(points, &derivatives, declared);
    let state = |i: usize| vars.iter().find(|w| matches!(w.binding, Binding::State(j) if j == i)).unwrap();
    let derivative_of = vars.iter().map(|v| derivatives.iter().position(|d| std::ptr::eq(*d, v)).map(state)).collect();
    let nominal =
        vars.iter().map(|v| if let Binding::State(i) = v.binding { Some(m.nominals()[i]) } else { None }).collect();
    Doc {
        description,
        guid,
        vars,
        derivative_of,
        nominal,
        outputs,
        derivatives: derivative_unknowns,
        initial_unknowns,
        experiment: (stop, m.default_tolerance(), step),
        time: m.time_variable().clone(),
        table: fmu == Fmu::Table,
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

/// The attributes every variable's element begins with, in both versions.
fn variable_attributes(v: &Variable) -> Vec<(&'static str, String)> {
    let mut attrs = vec![
        ("name", v.name.to_string()),
        ("valueReference", v.vr.to_string()),
        ("description", v.description.to_string()),
        ("causality", v.causality.name().into()),
        ("variability", v.variability.name().into()),
    ];
    attrs.extend(v.initial.map(|initial| ("initial", initial.name().to_string())));
    attrs
}

/// A <ModelStructure> entry's attributes: the unknown (FMI 2.0 by index, FMI 3.0 by value
/// reference) and its dependencies, sorted, each once.
fn unknown_attributes(unknown: (&'static str, usize), mut deps: Vec<usize>) -> Vec<(&'static str, String)> {
    deps.sort_unstable();
    deps.dedup();
    let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
    let mut attrs = vec![(unknown.0, unknown.1.to_string()), ("dependencies", list.join(" "))];
    if !list.is_empty() {
        attrs.push(("dependenciesKind", vec!["dependent"; list.len()].join(" ")));
    }
    attrs
}

/// The FMUs of this library: the vibration table and each of its companions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fmu {
    Table,
    Companion(Kind),
}

impl Fmu {
    pub fn all() -> impl Iterator<Item = Fmu> {
        std::iter::once(Fmu::Table).chain(vibtable::companions::KINDS.map(Fmu::Companion))
    }

    /// Its default model identifier.
    pub fn identifier(self) -> &'static str {
        match self {
            Fmu::Table => variables::MODEL_IDENTIFIER,
            Fmu::Companion(kind) => kind.model().interface().identifier,
        }
    }

    /// Where the committed copy of its description lives, relative to the crate root.
    pub fn committed_path(self, fmi3: bool) -> String {
        let stem = if self == Fmu::Table { "modelDescription" } else { self.identifier() };
        format!("modelDescription/{stem}{}.xml", if fmi3 { "-fmi3" } else { "" })
    }

    /// The committed description: default model identifier, no generation time.
    pub fn committed(self, fmi3: bool) -> String {
        render(self, fmi3, &RenderOptions { model_identifier: self.identifier(), generated_at: None })
    }
}

/// The modelDescription.xml of `fmu`, FMI 2.0 or FMI 3.0, from the same variable table: the
/// same variables with the same value references (FMI 3.0 adds the independent `time`, last),
/// FMI 3.0's dependencies by value reference (section 2.4.8), which are also the positions.
pub fn render(fmu: Fmu, fmi3: bool, opts: &RenderOptions) -> String {
    let doc = match fmu {
        Fmu::Table => doc_of(fmu, &table_points()),
        Fmu::Companion(kind) => doc_of(fmu, &companion_points(kind)),
    };
    if fmi3 {
        render_fmi3(&doc, opts)
    } else {
        render_fmi2(&doc, opts)
    }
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
            ("canInterpolateInputs", doc.table.to_string()),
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
        let attrs = variable_attributes(v);
        xml.open("ScalarVariable", &attrs);
        let mut type_attrs = vec![];
        if v.ty == VarType::Real {
            type_attrs.push(("unit", v.unit.to_string()));
            type_attrs.extend(doc.derivative_of[k].map(|state| ("derivative", index_of(state).to_string())));
        }
        type_attrs.extend(v.min.map(|min| ("min", num(min))));
        type_attrs.extend(v.max.map(|max| ("max", num(max))));
        // The same nominals as fmi2GetNominalsOfContinuousStates and the stepper's weights.
        type_attrs.extend(doc.nominal[k].map(|nominal| ("nominal", num(nominal))));
        type_attrs.extend(v.start_text().map(|start| ("start", start)));
        xml.empty(v.ty.name(), &type_attrs);
        xml.close("ScalarVariable");
    }
    xml.close("ModelVariables");

    let unknown = |xml: &mut Xml, (v, deps): &Unknown| {
        let deps = deps.iter().map(|d| index_of(d)).collect();
        xml.empty("Unknown", &unknown_attributes(("index", index_of(v)), deps));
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

/// Display units offered in the FMI 3.0 description: (unit, display unit, factor), display
/// value = factor * value (FMI 3.0 section 2.4.3).
const DISPLAY_UNITS: [(&str, &str, f64); 3] =
    [("m", "mm", 1e3), ("rad", "deg", 180.0 / std::f64::consts::PI), ("rad/s", "rpm", 30.0 / std::f64::consts::PI)];

fn render_fmi3(doc: &Doc, opts: &RenderOptions) -> String {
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
        let mut attrs = variable_attributes(v);
        if v.ty == VarType::Real {
            attrs.push(("unit", v.unit.to_string()));
            if let Some((_, display, _)) = DISPLAY_UNITS.iter().find(|(u, _, _)| *u == v.unit) {
                attrs.push(("displayUnit", display.to_string()));
            }
            attrs.extend(doc.derivative_of[k].map(|state| ("derivative", state.vr.to_string())));
            attrs.extend(doc.nominal[k].map(|nominal| ("nominal", num(nominal))));
        }
        attrs.extend(v.min.map(|min| ("min", num(min))));
        attrs.extend(v.max.map(|max| ("max", num(max))));
        attrs.extend(v.start_text().map(|start| ("start", start)));
        xml.empty(vibtable::fmi3::type_name(v), &attrs);
    }
    // The independent variable last: its value reference is the number after the last FMI 2.0
    // variable and equals its position, like every other (issue 24).
    let time = &doc.time;
    let mut attrs = variable_attributes(time);
    attrs.push(("unit", time.unit.to_string()));
    xml.empty(vibtable::fmi3::type_name(time), &attrs);
    xml.close("ModelVariables");

    let unknown = |xml: &mut Xml, element: &str, (v, deps): &Unknown| {
        let deps = deps.iter().map(|d| d.vr as usize).collect();
        xml.empty(element, &unknown_attributes(("valueReference", v.vr as usize), deps));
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
        out += &format!("\n## {}\n\n{}\n\n", model.interface().identifier, model.interface().description);
        out += &variables_table(kind.variables());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_model_descriptions_are_current() {
        for fmu in Fmu::all() {
            for fmi3 in [false, true] {
                let path = fmu.committed_path(fmi3);
                let committed = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(&path));
                assert!(
                    committed.ok() == Some(fmu.committed(fmi3)),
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
