//! SSP 1.0 files (System Structure and Parameterization, the Modelica Association standard
//! beside FMI) of a system that holds the wrist FMU: the System Structure Description
//! (`.ssd`) of the wrist coupled with another FMU, and the parameter set (`.ssv`) of a rig.
//!
//! The wrist's connectors and their units come from the variable table
//! ([`Interface::wrist`]); the other FMU's from its own `modelDescription.xml`
//! ([`Interface::of_model_description`]). The coupling is by name ([`couple`]): each input of
//! the wrist is fed by the output of the same name of the other FMU, which must exist and
//! carry the same unit (the engines met here, libcosim and fmpy, convert no units), and each
//! output of the wrist that the other FMU has as an input is fed to it.
//!
//! SSP 1.0 references FMI 1.0 and 2.0 FMUs, so the wrist enters as its FMI 2.0 FMU. The
//! namespace prefixes are always `ssd`, `ssc`, `ssv` and `osp`: libcosim (boost
//! property_tree) and ecos (pugixml) find elements by their prefixed names, not by their
//! namespaces.

mod md;
mod xml;

use serde::{Deserialize, Serialize};

use super::model_description::{base_unit, number, to_xml, unit_of, BaseUnit};
use crate::fmi::error::DescriptionError;
use crate::simulation::Configuration;
use crate::variables::{self, Causality, ValueKind};

const SSD_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSV_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// The Open Simulation Platform's annotations: libcosim takes the master algorithm and its
/// step from `osp:FixedStepAlgorithm` in the default experiment.
const OSP_NAMESPACE: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
const OSP_ANNOTATION: &str = "com.opensimulationplatform";

/// Direction of a connector (SSP `kind`; FMI 2.0 `causality`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Input,
    Output,
}

pub use crate::fmi::value_type::Type;

/// One connector of a component: a variable of its FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    pub name: String,
    pub kind: Kind,
    pub value_type: Type,
    /// Unit name, defined in the interface's `units`; `None` when the variable has none.
    pub unit: Option<String>,
}

/// A unit: SI base-unit exponents (kg, m, s, A, K, mol, cd, rad, the order of FMI 2.0 and
/// SSP 1.0 `BaseUnit`), factor and offset.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    pub name: String,
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
}

/// The inputs and outputs of an FMU, with the units they use.
#[derive(Debug, Clone, PartialEq)]
pub struct Interface {
    pub connectors: Vec<Connector>,
    pub units: Vec<Unit>,
}

/// A unit of the variable table.
fn table_unit(name: &str) -> Result<Unit, DescriptionError> {
    let e = base_unit(name).ok_or_else(|| DescriptionError::NoBaseUnit {
        variable: String::new(),
        unit: name.to_string(),
    })?;
    Ok(Unit {
        name: name.to_string(),
        exponents: [e[0], e[1], e[2], e[3], e[4], 0, 0, 0],
        factor: 1.0,
        offset: 0.0,
    })
}

/// The units named by `names` (each once, in order of first use), from `lookup`.
fn units_of<'a>(
    names: impl Iterator<Item = &'a str>,
    lookup: impl Fn(&str) -> Result<Unit, DescriptionError>,
) -> Result<Vec<Unit>, DescriptionError> {
    let mut units: Vec<Unit> = Vec::new();
    for name in names {
        if !units.iter().any(|u| u.name == name) {
            units.push(lookup(name)?);
        }
    }
    Ok(units)
}

impl Interface {
    /// The wrist's inputs and outputs, from the variable table (its parameters are set
    /// through parameter bindings, which SSP does not require to be connectors).
    pub fn wrist() -> Interface {
        let connectors: Vec<Connector> = variables::table()
            .iter()
            .filter_map(|v| {
                let kind = match v.causality() {
                    Causality::Input => Kind::Input,
                    Causality::Output => Kind::Output,
                    Causality::Parameter | Causality::Local => return None,
                };
                let value_type = match v.kind {
                    ValueKind::Real => Type::Real,
                    ValueKind::Integer => Type::Integer,
                };
                Some(Connector {
                    name: v.name.clone(),
                    kind,
                    value_type,
                    unit: unit_of(v),
                })
            })
            .collect();
        let units = units_of(
            connectors.iter().filter_map(|c| c.unit.as_deref()),
            table_unit,
        )
        .expect("every unit of the table has base units (model_description test)");
        Interface { connectors, units }
    }

    /// The inputs and outputs of an FMI 2.0 co-simulation FMU, from its `modelDescription.xml`
    /// (`xml`). Errors say what is missing; the caller names the file.
    pub fn of_model_description(xml: &str) -> Result<Interface, DescriptionError> {
        let md: md::ModelDescription =
            quick_xml::de::from_str(xml).map_err(|e| DescriptionError::NotRead(e.to_string()))?;
        if md.fmi_version != "2.0" {
            return Err(DescriptionError::NotFmi2(md.fmi_version));
        }
        if md.co_simulation.is_none() {
            return Err(DescriptionError::NoCoSimulation);
        }
        let mut connectors = Vec::new();
        for v in md.variables.variables {
            let kind = match v.causality.as_deref() {
                Some("input") => Kind::Input,
                Some("output") => Kind::Output,
                _ => continue,
            };
            let (value_type, unit) = match (&v.real, v.integer, v.boolean, v.string) {
                (Some(real), ..) => (Type::Real, real.unit.clone()),
                (None, Some(_), ..) => (Type::Integer, None),
                (None, None, Some(_), _) => (Type::Boolean, None),
                (None, None, None, Some(_)) => (Type::String, None),
                _ => return Err(DescriptionError::NoType(v.name)),
            };
            connectors.push(Connector {
                name: v.name,
                kind,
                value_type,
                unit,
            });
        }
        let declared = md.units.map(|u| u.units).unwrap_or_default();
        let units = units_of(
            connectors.iter().filter_map(|c| c.unit.as_deref()),
            |name| {
                let unit = declared
                    .iter()
                    .find(|u| u.name == name)
                    .ok_or_else(|| DescriptionError::UndeclaredUnit(name.to_string()))?;
                let b = unit.base.clone().unwrap_or_default();
                Ok(Unit {
                    name: name.to_string(),
                    exponents: [b.kg, b.m, b.s, b.a, b.k, b.mol, b.cd, b.rad],
                    factor: b.factor.unwrap_or(1.0),
                    offset: b.offset.unwrap_or(0.0),
                })
            },
        )?;
        Ok(Interface { connectors, units })
    }
}

/// A component of the system: an FMU in the package.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Instance name inside the system.
    pub name: String,
    /// The FMU, relative to the SSD (e.g. `resources/VibratoryWrist-fmi2.fmu`).
    pub source: String,
    pub interface: Interface,
    /// Parameter set bound to the component (an `.ssv` relative to the SSD), if any.
    pub parameters: Option<String>,
}

/// A connection from an output to an input: (component, connector) each.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    pub from: (String, String),
    pub to: (String, String),
}

/// The connections between the wrist and `other` (module documentation: by name, same
/// unit). A connector of `other` that declares no unit takes the wrist's, so the SSD states
/// the unit of both ends. Errors name the connector and say what the wrist needs.
pub fn couple(
    wrist: &Component,
    other: &mut Component,
) -> Result<Vec<Connection>, DescriptionError> {
    let mut connections = Vec::new();
    for ours in &wrist.interface.connectors {
        let (theirs, from, to) = match ours.kind {
            Kind::Input => (Kind::Output, &other.name, &wrist.name),
            Kind::Output => (Kind::Input, &wrist.name, &other.name),
        };
        let Some(index) = other
            .interface
            .connectors
            .iter()
            .position(|c| c.name == ours.name && c.kind == theirs)
        else {
            if ours.kind == Kind::Input {
                return Err(DescriptionError::MissingOutput {
                    component: other.name.clone(),
                    name: ours.name.clone(),
                    unit: ours.unit.as_deref().unwrap_or("no unit").to_string(),
                    needed: needed_outputs(wrist),
                });
            }
            continue;
        };
        let connector = &mut other.interface.connectors[index];
        if connector.value_type != ours.value_type {
            return Err(DescriptionError::OtherType {
                component: other.name.clone(),
                name: connector.name.clone(),
                theirs: connector.value_type,
                ours_name: ours.name.clone(),
                ours: ours.value_type,
            });
        }
        match (&connector.unit, &ours.unit) {
            (Some(a), Some(b)) if a != b => {
                return Err(DescriptionError::OtherUnit {
                    component: other.name.clone(),
                    name: connector.name.clone(),
                    theirs: a.clone(),
                    ours_name: ours.name.clone(),
                    ours: b.clone(),
                })
            }
            (None, Some(unit)) => {
                connector.unit = Some(unit.clone());
                if !other.interface.units.iter().any(|u| &u.name == unit) {
                    let definition = wrist.interface.units.iter().find(|u| &u.name == unit);
                    other.interface.units.extend(definition.cloned());
                }
            }
            _ => {}
        }
        connections.push(Connection {
            from: (from.clone(), ours.name.clone()),
            to: (to.clone(), ours.name.clone()),
        });
    }
    Ok(connections)
}

/// "x.ref (m), ..." : the outputs a component coupled to the wrist must have.
fn needed_outputs(wrist: &Component) -> String {
    wrist
        .interface
        .connectors
        .iter()
        .filter(|c| c.kind == Kind::Input)
        .map(|c| format!("{} ({})", c.name, c.unit.as_deref().unwrap_or("1")))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A system of components, with its default experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    /// Name of the SSD (shown by tools that offer the variants of a package).
    pub name: String,
    pub description: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub stop_time: f64,
    /// Communication step of the fixed-step master, s.
    pub step: f64,
}

/// The System Structure Description of `system`.
pub fn ssd(system: &System) -> Result<String, DescriptionError> {
    let mut units: Vec<Unit> = Vec::new();
    for component in &system.components {
        for unit in &component.interface.units {
            match units.iter().find(|u| u.name == unit.name) {
                Some(known) if known != unit => {
                    return Err(DescriptionError::UnitDiffers {
                        unit: unit.name.clone(),
                        component: component.name.clone(),
                    })
                }
                Some(_) => {}
                None => units.push(unit.clone()),
            }
        }
    }
    for connection in &system.connections {
        for (element, connector) in [&connection.from, &connection.to] {
            let known = system
                .components
                .iter()
                .find(|c| &c.name == element)
                .is_some_and(|c| c.interface.connectors.iter().any(|k| &k.name == connector));
            if !known {
                return Err(DescriptionError::NoSuchConnector {
                    element: element.clone(),
                    connector: connector.clone(),
                });
            }
        }
    }
    let document = xml::Ssd {
        ssd: SSD_NAMESPACE,
        ssc: SSC_NAMESPACE,
        osp: OSP_NAMESPACE,
        name: system.name.clone(),
        version: "1.0",
        generation_tool: super::model_description::generation_tool(),
        system: xml::System {
            name: system.name.clone(),
            description: system.description.clone(),
            elements: xml::Elements {
                components: system.components.iter().map(xml::component).collect(),
            },
            connections: xml::Connections {
                connections: system
                    .connections
                    .iter()
                    .map(|c| xml::Connection {
                        start_element: c.from.0.clone(),
                        start_connector: c.from.1.clone(),
                        end_element: c.to.0.clone(),
                        end_connector: c.to.1.clone(),
                    })
                    .collect(),
            },
        },
        units: xml::units(&units),
        experiment: xml::DefaultExperiment {
            start: number(0.0),
            stop: number(system.stop_time),
            annotations: xml::Annotations {
                annotation: xml::Annotation {
                    kind: OSP_ANNOTATION,
                    algorithm: xml::Algorithm {
                        fixed_step: xml::FixedStep {
                            step: number(system.step),
                        },
                    },
                },
            },
        },
    };
    to_xml(&document, "SSP file")
}

/// The parameter set `name` with every parameter of the wrist at its value in
/// `configuration`, with units. Parameter names are the FMU's, for a binding on the wrist
/// component.
pub fn ssv(name: &str, configuration: &Configuration) -> Result<String, DescriptionError> {
    let parameters: Vec<_> = variables::of_causality(Causality::Parameter).collect();
    let names: Vec<String> = parameters.iter().filter_map(|v| unit_of(v)).collect();
    let units = units_of(names.iter().map(String::as_str), table_unit)?;
    let document = xml::ParameterSet {
        ssv: SSV_NAMESPACE,
        ssc: SSC_NAMESPACE,
        version: "1.0",
        name: name.to_string(),
        generation_tool: super::model_description::generation_tool(),
        parameters: xml::Parameters {
            parameters: parameters
                .iter()
                .map(|v| {
                    let value = v.parameter(configuration).expect("a parameter");
                    xml::Parameter {
                        name: v.name.clone(),
                        description: v.description,
                        value: match v.kind {
                            ValueKind::Real => xml::ParameterValue::Real(xml::RealValue {
                                value: number(value),
                                unit: unit_of(v),
                            }),
                            ValueKind::Integer => xml::ParameterValue::Integer(xml::IntegerValue {
                                value: format!("{}", value as i64),
                            }),
                        },
                    }
                })
                .collect(),
        },
        units: xml::units(&units),
    };
    to_xml(&document, "SSP file")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wrist() -> Component {
        Component {
            name: "wrist".into(),
            source: "resources/VibratoryWrist-fmi2.fmu".into(),
            interface: Interface::wrist(),
            parameters: None,
        }
    }

    fn other(xml: &str) -> Component {
        Component {
            name: "arm".into(),
            source: "resources/Arm.fmu".into(),
            interface: Interface::of_model_description(xml).unwrap(),
            parameters: None,
        }
    }

    /// An FMI 2.0 model description with these (name, causality, unit) Real variables.
    fn model_description(variables: &[(&str, &str, Option<&str>)], units: &str) -> String {
        let mut xml = String::from(
            "<?xml version=\"1.0\"?><fmiModelDescription fmiVersion=\"2.0\" modelName=\"A\" \
             guid=\"g\"><CoSimulation modelIdentifier=\"A\"/>",
        );
        xml += units;
        xml += "<ModelVariables>";
        for (k, (name, causality, unit)) in variables.iter().enumerate() {
            let unit = unit.map(|u| format!(" unit=\"{u}\"")).unwrap_or_default();
            xml += &format!(
                "<ScalarVariable name=\"{name}\" valueReference=\"{k}\" causality=\"{causality}\"><Real{unit}/></ScalarVariable>"
            );
        }
        xml + "</ModelVariables></fmiModelDescription>"
    }

    const ARM: [(&str, &str, Option<&str>); 7] = [
        ("x.ref", "output", None),
        ("y.ref", "output", None),
        ("x.load", "output", Some("N")),
        ("y.load", "output", None),
        ("x.position", "input", None),
        ("tip.x", "output", None),
        ("gain", "parameter", None),
    ];

    const NEWTON: &str =
        "<UnitDefinitions><Unit name=\"N\"><BaseUnit kg=\"1\" m=\"1\" s=\"-2\"/></Unit></UnitDefinitions>";

    fn connector<'a>(interface: &'a Interface, name: &str, kind: Kind) -> Option<&'a Connector> {
        interface
            .connectors
            .iter()
            .find(|c| c.name == name && c.kind == kind)
    }

    #[test]
    fn the_wrist_interface_is_the_tables_inputs_and_outputs() {
        let w = Interface::wrist();
        let inputs = variables::of_causality(Causality::Input).count();
        let outputs = variables::of_causality(Causality::Output).count();
        assert_eq!(w.connectors.len(), inputs + outputs);
        let load = connector(&w, "x.load", Kind::Input).unwrap();
        assert_eq!(load.unit.as_deref(), Some("N"));
        let valve = connector(&w, "x.valve1", Kind::Output).unwrap();
        assert_eq!(valve.unit, None);
        let newton = w.units.iter().find(|u| u.name == "N").unwrap();
        assert_eq!(newton.exponents, [1, 1, -2, 0, 0, 0, 0, 0]);
    }

    #[test]
    fn coupling_by_name_feeds_every_wrist_input_and_fills_in_units() {
        let wrist = wrist();
        let mut arm = other(&model_description(&ARM, NEWTON));
        let connections = couple(&wrist, &mut arm).unwrap();
        let pairs: Vec<String> = connections
            .iter()
            .map(|c| format!("{}.{}>{}.{}", c.from.0, c.from.1, c.to.0, c.to.1))
            .collect();
        assert_eq!(
            pairs,
            [
                "arm.x.ref>wrist.x.ref",
                "arm.x.load>wrist.x.load",
                "arm.y.ref>wrist.y.ref",
                "arm.y.load>wrist.y.load",
                "wrist.x.position>arm.x.position",
            ]
        );
        let unit = |name| {
            arm.interface
                .connectors
                .iter()
                .find(|c| c.name == name)
                .and_then(|c| c.unit.clone())
        };
        assert_eq!(unit("x.ref").as_deref(), Some("m"));
        assert_eq!(unit("y.load").as_deref(), Some("N"));
        assert_eq!(unit("tip.x"), None);
        // The parameter is no connector.
        assert!(arm.interface.connectors.iter().all(|c| c.name != "gain"));
    }

    #[test]
    fn a_missing_output_or_another_unit_is_refused_by_name() {
        let wrist = wrist();
        let mut arm = other(&model_description(&ARM[1..], NEWTON));
        let e = couple(&wrist, &mut arm).unwrap_err().to_string();
        assert!(e.contains("no output `x.ref` (m)"), "{e}");
        assert!(e.contains("x.load (N)"), "{e}");
        let kilo = "<UnitDefinitions><Unit name=\"kN\"><BaseUnit kg=\"1\" m=\"1\" s=\"-2\" \
                    factor=\"1000\"/></Unit></UnitDefinitions>";
        let mut arm = other(&model_description(
            &[("x.ref", "output", None), ("x.load", "output", Some("kN"))],
            kilo,
        ));
        let e = couple(&wrist, &mut arm).unwrap_err().to_string();
        assert!(e.contains("`arm.x.load` is in kN"), "{e}");
        let kilo = &arm.interface.units[0];
        assert_eq!((kilo.exponents[0], kilo.factor), (1, 1000.0));
    }

    #[test]
    fn the_ssd_has_the_connections_units_and_master_step() {
        let mut wrist = wrist();
        wrist.parameters = Some("resources/fig7.ssv".into());
        let mut arm = other(&model_description(&ARM, NEWTON));
        let connections = couple(&wrist, &mut arm).unwrap();
        let mut system = System {
            name: "S".into(),
            description: "d".into(),
            components: vec![arm, wrist],
            connections,
            stop_time: 2.0,
            step: 1e-3,
        };
        let text = ssd(&system).unwrap();
        for expected in [
            "<ssd:Connection startElement=\"arm\" startConnector=\"x.load\" endElement=\"wrist\" endConnector=\"x.load\"/>",
            "<ssd:ParameterBinding source=\"resources/fig7.ssv\"/>",
            "<ssd:DefaultExperiment startTime=\"0\" stopTime=\"2\">",
            "<osp:FixedStepAlgorithm baseStepSize=\"1e-3\"/>",
            "<ssc:Unit name=\"N\">\n      <ssc:BaseUnit kg=\"1\" m=\"1\" s=\"-2\"/>",
        ] {
            assert!(text.contains(expected), "{expected} not in\n{text}");
        }
        // Each unit is defined once, though both components use it.
        assert_eq!(text.matches("<ssc:Unit name=\"N\">").count(), 1);
        system.connections[0].to.1 = "x.nothing".into();
        let e = ssd(&system).unwrap_err().to_string();
        assert!(e.contains("`wrist.x.nothing`: no such connector"), "{e}");
    }

    #[test]
    fn only_fmi2_co_simulation_fmus_are_read() {
        let fmi3 = model_description(&ARM, "").replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"");
        let e = Interface::of_model_description(&fmi3)
            .unwrap_err()
            .to_string();
        assert!(e.contains("FMI 2.0"), "{e}");
        let no_units = model_description(&ARM, "");
        let e = Interface::of_model_description(&no_units)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unit \"N\" is used but not in UnitDefinitions"),
            "{e}"
        );
    }

    #[test]
    fn the_parameter_set_has_every_parameter_with_exact_values() {
        let mut c = Configuration::default();
        c.params.axis_mut(0).coulomb_friction = 0.1 + 0.2;
        let text = ssv("calibrated", &c).unwrap();
        let count = variables::of_causality(Causality::Parameter).count();
        assert_eq!(text.matches("<ssv:Parameter ").count(), count);
        assert!(text.contains(
            "name=\"x.coulomb_friction\">\n      <ssv:Real value=\"0.30000000000000004\" unit=\"N\"/>"
        ), "{text}");
        assert!(
            text.contains("name=\"solver\">\n      <ssv:Integer value=\"0\"/>"),
            "{text}"
        );
        assert!(text.contains("<ssc:Unit name=\"Pa\">"), "{text}");
    }
}
