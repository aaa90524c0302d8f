//! The plant as SSP 1.0 packages (Modelica Association, System Structure and Parameterization
//! 1.0, 2019): `SystemStructure.ssd` (the system, its components with their connectors and
//! units, the connections, the default experiment), one parameter set (`.ssv`) per component
//! that sets anything, and the FMUs under `resources/` (issue 22). Element order and names as
//! the SSP 1.0 schemas SystemStructureDescription.xsd, SystemStructureCommon.xsd and
//! SystemStructureParameterValues.xsd define them; the Python tests validate the files
//! against those schemas (the copies fmpy ships).

use super::description::Xml;
use std::path::Path;
use vibtable::companions::Kind;
use vibtable::table::variables::{self, Causality, VarType, Variable};

const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// OMSimulator's namespace for its annotations, as its Snapshot.cpp writes it (acb56d9d).
const OMS: &str = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// A parameter or start value a package sets.
#[derive(Clone, Copy)]
pub enum Value {
    Real(f64),
    Boolean(bool),
}

/// One FMU of a package: its instance name, model identifier, and the values it is given.
pub struct Component {
    pub name: &'static str,
    pub model: &'static str,
    pub values: Vec<(&'static str, Value)>,
}

pub struct Package {
    /// The archive's stem: out/<name>.ssp.
    pub name: &'static str,
    pub description: &'static str,
    pub components: Vec<Component>,
    /// (from component, its output, to component, its input).
    pub connections: Vec<(&'static str, &'static str, &'static str, &'static str)>,
    pub stop_time: f64,
    /// The communication step the package is meant for (the manual's coupling studies), which
    /// OMSimulator takes from the system's annotation.
    pub step_size: f64,
}

impl Package {
    /// The SSD's name: the archive's stem as an identifier. OMSimulator names its model by it
    /// and refuses one that is not an identifier (`[NewModel] "..." is not a valid ident`).
    pub fn model_name(&self) -> String {
        self.name.replace(|c: char| !c.is_ascii_alphanumeric(), "_")
    }
}

/// The two packages of issue 22.
pub fn packages() -> Vec<Package> {
    let table = |values| Component { name: "table", model: variables::MODEL_IDENTIFIER, values };
    vec![
        Package {
            name: "VibrationTablePlant-drive",
            description: "The vibration table driven by its induction motor as an FMU of its own, fed by a V/f \
                          frequency converter whose PI controller runs the shaft up to 290 rad/s; at 4 s a load \
                          torque of 1.5 N m comes on the shaft (the converter holds the speed)",
            components: vec![
                table(vec![("external_torque", Value::Boolean(true))]),
                Component {
                    name: "drive",
                    model: "InductionMotorDrive",
                    values: vec![
                        ("M_load", Value::Real(1.5)),
                        ("t_load", Value::Real(4.0)),
                        ("t_rise", Value::Real(0.01)),
                    ],
                },
                Component {
                    name: "converter",
                    model: "FrequencyConverter",
                    values: vec![("speed_setpoint", Value::Real(290.0))],
                },
            ],
            connections: vec![
                ("table", "phi2_dot", "drive", "shaft_speed"),
                ("table", "phi2_dot", "converter", "speed"),
                ("drive", "M", "table", "M_ext"),
                ("converter", "omega0", "drive", "omega0"),
                ("converter", "u_supply", "drive", "u_supply"),
            ],
            stop_time: 6.0,
            step_size: 1e-3,
        },
        Package {
            name: "VibrationTablePlant-foundation",
            description: "The vibration table on a foundation block on soil springs and dampers, coupled both \
                          ways (model-notes 3b): the isolator forces drive the block, the block's motion drives \
                          the isolators",
            components: vec![
                table(vec![]),
                Component { name: "foundation", model: "Foundation", values: vec![("k_soil", Value::Real(1.0e6))] },
            ],
            connections: vec![
                ("table", "F_found_x", "foundation", "F_x"),
                ("table", "F_found_y", "foundation", "F_y"),
                ("table", "M_found", "foundation", "M"),
                ("foundation", "x", "table", "x_found"),
                ("foundation", "y", "table", "y_found"),
                ("foundation", "phi", "table", "phi_found"),
                ("foundation", "x_dot", "table", "x_found_dot"),
                ("foundation", "y_dot", "table", "y_found_dot"),
                ("foundation", "phi_dot", "table", "phi_found_dot"),
            ],
            stop_time: 2.0,
            step_size: 1e-3,
        },
    ]
}

/// The variables of model `model` (the table or a companion).
fn variables_of(model: &str) -> &'static [Variable] {
    Kind::by_identifier(model).map_or(variables::variables(), Kind::variables)
}

/// The variable `name` of model `model`.
fn variable(model: &str, name: &str) -> Result<&'static Variable, String> {
    variables_of(model).iter().find(|v| v.name == name).ok_or(format!("{model} has no variable {name}"))
}

/// The ssc type element of a variable: ssc:Real with its unit, ssc:Boolean, ssc:Integer.
fn type_element(xml: &mut Xml, v: &Variable) {
    match v.ty {
        VarType::Real => xml.empty("ssc:Real", &[("unit", v.unit.to_string())]),
        VarType::Boolean => xml.empty("ssc:Boolean", &[]),
        VarType::Integer => xml.empty("ssc:Integer", &[]),
    }
}

fn kind_of(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Input => "input",
        Causality::Output => "output",
        _ => "parameter",
    }
}

/// The name of every component's parameter set. Ecos (ecospy 0.7.2) applies, at
/// `init(parameter_set=...)`, the sets of that name, and none without one; libcosim applies every
/// binding. One name over all components makes the package's values one set: "default".
pub const PARAMETER_SET: &str = "default";

/// The parameter set of one component.
pub fn ssv(component: &Component) -> Result<String, String> {
    let mut xml = Xml::new();
    xml.open(
        "ssv:ParameterSet",
        &[
            ("xmlns:ssv", SSV.into()),
            ("xmlns:ssc", SSC.into()),
            ("version", "1.0".into()),
            ("name", PARAMETER_SET.into()),
        ],
    );
    xml.open("ssv:Parameters", &[]);
    for (name, value) in &component.values {
        let v = variable(component.model, name)?;
        xml.open("ssv:Parameter", &[("name", name.to_string())]);
        match (value, v.ty) {
            (Value::Real(x), VarType::Real) => {
                xml.empty("ssv:Real", &[("value", format!("{x:?}")), ("unit", v.unit.to_string())])
            }
            (Value::Boolean(b), VarType::Boolean) => xml.empty("ssv:Boolean", &[("value", b.to_string())]),
            _ => return Err(format!("{}.{name}: the value's type is not the variable's", component.name)),
        }
        xml.close("ssv:Parameter");
    }
    xml.close("ssv:Parameters");
    xml.close("ssv:ParameterSet");
    Ok(xml.finish())
}

fn ssv_path(component: &Component) -> String {
    format!("resources/{}.ssv", component.name)
}

/// SystemStructure.ssd of a package.
pub fn ssd(package: &Package) -> Result<String, String> {
    let mut xml = Xml::new();
    xml.open(
        "ssd:SystemStructureDescription",
        &[
            ("xmlns:ssd", SSD.into()),
            ("xmlns:ssc", SSC.into()),
            ("xmlns:ssv", SSV.into()),
            ("xmlns:oms", OMS.into()),
            ("version", "1.0".into()),
            ("name", package.model_name()),
            ("generationTool", format!("vibtable-fmu {} build_fmu", env!("CARGO_PKG_VERSION"))),
        ],
    );
    xml.open("ssd:System", &[("name", "Plant".into()), ("description", package.description.into())]);
    xml.open("ssd:Elements", &[]);
    let mut units: Vec<&str> = vec![];
    for c in &package.components {
        // Every variable the package connects or sets, in the FMU's order.
        let used = |v: &&Variable| {
            package
                .connections
                .iter()
                .any(|(a, out, b, inp)| (*a == c.name && *out == v.name) || (*b == c.name && *inp == v.name))
                || c.values.iter().any(|(n, _)| *n == v.name)
        };
        let vars: Vec<&Variable> = variables_of(c.model).iter().filter(used).collect();
        xml.open(
            "ssd:Component",
            &[
                ("name", c.name.into()),
                ("type", "application/x-fmu-sharedlibrary".into()),
                ("source", format!("resources/{}.fmu", c.model)),
            ],
        );
        xml.open("ssd:Connectors", &[]);
        for v in &vars {
            xml.open("ssd:Connector", &[("name", v.name.into()), ("kind", kind_of(v).into())]);
            type_element(&mut xml, v);
            xml.close("ssd:Connector");
            if v.ty == VarType::Real {
                units.push(v.unit);
            }
        }
        xml.close("ssd:Connectors");
        if !c.values.is_empty() {
            xml.open("ssd:ParameterBindings", &[]);
            xml.empty(
                "ssd:ParameterBinding",
                &[("type", "application/x-ssp-parameter-set".into()), ("source", ssv_path(c))],
            );
            xml.close("ssd:ParameterBindings");
        }
        xml.close("ssd:Component");
    }
    xml.close("ssd:Elements");
    xml.open("ssd:Connections", &[]);
    for (a, out, b, inp) in &package.connections {
        let (from, to) = (variable(model_of(package, a)?, out)?, variable(model_of(package, b)?, inp)?);
        if from.causality != Causality::Output || to.causality != Causality::Input || from.unit != to.unit {
            return Err(format!("{a}.{out} -> {b}.{inp}: not an output to an input of the same unit"));
        }
        xml.empty(
            "ssd:Connection",
            &[
                ("startElement", a.to_string()),
                ("startConnector", out.to_string()),
                ("endElement", b.to_string()),
                ("endConnector", inp.to_string()),
            ],
        );
    }
    xml.close("ssd:Connections");
    // OMSimulator takes a system's kind (here a weakly coupled co-simulation, its fixed-step
    // master "oms-ma") only from its vendor annotation, in the form its own export writes
    // (SystemWC::exportToSSD_SimulationInformation); without it the import fails with
    // `[NewSystem] internal error`. Other tools skip an annotation of a type they do not know
    // (SSP 1.0 section 4.3).
    openmodelica_annotation(&mut xml, |xml| {
        xml.open("oms:SimulationInformation", &[]);
        xml.empty(
            "oms:FixedStepMaster",
            &[
                ("description", "oms-ma".into()),
                ("stepSize", format!("{:?}", package.step_size)),
                ("relativeTolerance", "1e-6".into()),
            ],
        );
        xml.close("oms:SimulationInformation");
    });
    xml.close("ssd:System");
    units.sort();
    units.dedup();
    xml.open("ssd:Units", &[]);
    for unit in units {
        let attrs = super::description::base_unit_attributes(unit).ok_or(format!("unit {unit} has no definition"))?;
        xml.open("ssc:Unit", &[("name", unit.into())]);
        xml.empty("ssc:BaseUnit", &attrs);
        xml.close("ssc:Unit");
    }
    xml.close("ssd:Units");
    // OMSimulator warns of "deprecated content" for a DefaultExperiment without its
    // annotation (Model::importFromSnapshot); this one names its result file.
    xml.open("ssd:DefaultExperiment", &[("startTime", "0".into()), ("stopTime", format!("{:?}", package.stop_time))]);
    openmodelica_annotation(&mut xml, |xml| {
        xml.empty(
            "oms:SimulationInformation",
            &[
                ("resultFile", format!("{}_res.csv", package.model_name())),
                ("loggingInterval", "0".into()),
                ("bufferSize", "10".into()),
            ],
        );
    });
    xml.close("ssd:DefaultExperiment");
    xml.close("ssd:SystemStructureDescription");
    Ok(xml.finish())
}

/// An `ssd:Annotations` element holding OMSimulator's annotation (type `org.openmodelica`, its
/// `oms:Annotations` root) with what `body` writes.
fn openmodelica_annotation(xml: &mut Xml, body: impl FnOnce(&mut Xml)) {
    xml.open("ssd:Annotations", &[]);
    xml.open("ssc:Annotation", &[("type", "org.openmodelica".into())]);
    xml.open("oms:Annotations", &[]);
    body(xml);
    xml.close("oms:Annotations");
    xml.close("ssc:Annotation");
    xml.close("ssd:Annotations");
}

fn model_of<'a>(package: &'a Package, component: &str) -> Result<&'a str, String> {
    package.components.iter().find(|c| c.name == component).map(|c| c.model).ok_or(format!("no component {component}"))
}

/// The archive's entries: SystemStructure.ssd, the parameter sets, and the FMUs (FMI 2.0
/// archives, which every SSP master here imports): the table's from `table_fmu`, the
/// companions' from beside it.
pub fn entries(package: &Package, table_fmu: &Path) -> Result<Vec<(String, Vec<u8>)>, String> {
    let fmu_dir = table_fmu.parent().unwrap_or(Path::new("."));
    let mut out = vec![("SystemStructure.ssd".to_string(), ssd(package)?.into_bytes())];
    for c in &package.components {
        if !c.values.is_empty() {
            out.push((ssv_path(c), ssv(c)?.into_bytes()));
        }
        let fmu = if c.model == variables::MODEL_IDENTIFIER {
            table_fmu.to_path_buf()
        } else {
            fmu_dir.join(format!("{}.fmu", c.model))
        };
        let bytes = std::fs::read(&fmu).map_err(|e| format!("reading {}: {e}", fmu.display()))?;
        out.push((format!("resources/{}.fmu", c.model), bytes));
    }
    Ok(out)
}
