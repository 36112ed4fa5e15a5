//! The XML of the SSD and SSV files, in the element order of the SSP 1.0 schemas.

use super::{BaseUnit, Component, Kind, Serialize, Type, Unit};

#[derive(Serialize)]
#[serde(rename = "ssd:SystemStructureDescription")]
pub struct Ssd {
    #[serde(rename = "@xmlns:ssd")]
    pub ssd: &'static str,
    #[serde(rename = "@xmlns:ssc")]
    pub ssc: &'static str,
    #[serde(rename = "@xmlns:osp")]
    pub osp: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@version")]
    pub version: &'static str,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "ssd:System")]
    pub system: System,
    #[serde(rename = "ssd:Units", skip_serializing_if = "Units::is_empty")]
    pub units: Units,
    #[serde(rename = "ssd:DefaultExperiment")]
    pub experiment: DefaultExperiment,
}

#[derive(Serialize)]
pub struct System {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "ssd:Elements")]
    pub elements: Elements,
    #[serde(rename = "ssd:Connections")]
    pub connections: Connections,
}

#[derive(Serialize)]
pub struct Elements {
    #[serde(rename = "ssd:Component")]
    pub components: Vec<ComponentXml>,
}

#[derive(Serialize)]
pub struct ComponentXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@source")]
    source: String,
    #[serde(rename = "ssd:Connectors")]
    connectors: Connectors,
    #[serde(
        rename = "ssd:ParameterBindings",
        skip_serializing_if = "Option::is_none"
    )]
    bindings: Option<ParameterBindings>,
}

#[derive(Serialize)]
struct Connectors {
    #[serde(rename = "ssd:Connector")]
    connectors: Vec<Connector>,
}

#[derive(Serialize)]
struct Connector {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@kind")]
    kind: &'static str,
    #[serde(rename = "$value")]
    value_type: ConnectorType,
}

#[derive(Serialize)]
struct Empty {}

#[derive(Serialize)]
enum ConnectorType {
    #[serde(rename = "ssc:Real")]
    Real(RealType),
    #[serde(rename = "ssc:Integer")]
    Integer(Empty),
    #[serde(rename = "ssc:Boolean")]
    Boolean(Empty),
    #[serde(rename = "ssc:String")]
    String(Empty),
}

#[derive(Serialize)]
struct RealType {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
}

#[derive(Serialize)]
struct ParameterBindings {
    #[serde(rename = "ssd:ParameterBinding")]
    binding: ParameterBinding,
}

#[derive(Serialize)]
struct ParameterBinding {
    #[serde(rename = "@source")]
    source: String,
}

pub fn component(c: &Component) -> ComponentXml {
    ComponentXml {
        name: c.name.clone(),
        source: c.source.clone(),
        connectors: Connectors {
            connectors: c
                .interface
                .connectors
                .iter()
                .map(|k| Connector {
                    name: k.name.clone(),
                    kind: match k.kind {
                        Kind::Input => "input",
                        Kind::Output => "output",
                    },
                    value_type: match k.value_type {
                        Type::Real => ConnectorType::Real(RealType {
                            unit: k.unit.clone(),
                        }),
                        Type::Integer => ConnectorType::Integer(Empty {}),
                        Type::Boolean => ConnectorType::Boolean(Empty {}),
                        Type::String => ConnectorType::String(Empty {}),
                    },
                })
                .collect(),
        },
        bindings: c.parameters.as_ref().map(|source| ParameterBindings {
            binding: ParameterBinding {
                source: source.clone(),
            },
        }),
    }
}

#[derive(Serialize)]
pub struct Connections {
    #[serde(rename = "ssd:Connection")]
    pub connections: Vec<Connection>,
}

#[derive(Serialize)]
pub struct Connection {
    #[serde(rename = "@startElement")]
    pub start_element: String,
    #[serde(rename = "@startConnector")]
    pub start_connector: String,
    #[serde(rename = "@endElement")]
    pub end_element: String,
    #[serde(rename = "@endConnector")]
    pub end_connector: String,
}

#[derive(Serialize)]
pub struct Units {
    #[serde(rename = "ssc:Unit")]
    units: Vec<UnitXml>,
}

impl Units {
    fn is_empty(&self) -> bool {
        self.units.is_empty()
    }
}

#[derive(Serialize)]
struct UnitXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "ssc:BaseUnit")]
    base: BaseUnit,
}

pub fn units(units: &[Unit]) -> Units {
    Units {
        units: units
            .iter()
            .map(|u| UnitXml {
                name: u.name.clone(),
                base: BaseUnit::new(u.exponents, u.factor, u.offset),
            })
            .collect(),
    }
}

#[derive(Serialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start: String,
    #[serde(rename = "@stopTime")]
    pub stop: String,
    #[serde(rename = "ssd:Annotations")]
    pub annotations: Annotations,
}

#[derive(Serialize)]
pub struct Annotations {
    #[serde(rename = "ssc:Annotation")]
    pub annotation: Annotation,
}

#[derive(Serialize)]
pub struct Annotation {
    #[serde(rename = "@type")]
    pub kind: &'static str,
    #[serde(rename = "osp:Algorithm")]
    pub algorithm: Algorithm,
}

#[derive(Serialize)]
pub struct Algorithm {
    #[serde(rename = "osp:FixedStepAlgorithm")]
    pub fixed_step: FixedStep,
}

#[derive(Serialize)]
pub struct FixedStep {
    #[serde(rename = "@baseStepSize")]
    pub step: String,
}

#[derive(Serialize)]
#[serde(rename = "ssv:ParameterSet")]
pub struct ParameterSet {
    #[serde(rename = "@xmlns:ssv")]
    pub ssv: &'static str,
    #[serde(rename = "@xmlns:ssc")]
    pub ssc: &'static str,
    #[serde(rename = "@version")]
    pub version: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "ssv:Parameters")]
    pub parameters: Parameters,
    #[serde(rename = "ssv:Units", skip_serializing_if = "Units::is_empty")]
    pub units: Units,
}

#[derive(Serialize)]
pub struct Parameters {
    #[serde(rename = "ssv:Parameter")]
    pub parameters: Vec<Parameter>,
}

#[derive(Serialize)]
pub struct Parameter {
    #[serde(rename = "@description")]
    pub description: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "$value")]
    pub value: ParameterValue,
}

#[derive(Serialize)]
pub enum ParameterValue {
    #[serde(rename = "ssv:Real")]
    Real(RealValue),
    #[serde(rename = "ssv:Integer")]
    Integer(IntegerValue),
}

#[derive(Serialize)]
pub struct RealValue {
    #[serde(rename = "@value")]
    pub value: String,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

#[derive(Serialize)]
pub struct IntegerValue {
    #[serde(rename = "@value")]
    pub value: String,
}
