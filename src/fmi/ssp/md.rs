//! What is read from another FMU's `modelDescription.xml` (everything else is ignored).

use super::Deserialize;

#[derive(Deserialize)]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: Option<serde::de::IgnoredAny>,
    #[serde(rename = "UnitDefinitions")]
    pub units: Option<UnitDefinitions>,
    #[serde(rename = "ModelVariables")]
    pub variables: ModelVariables,
}

#[derive(Deserialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

#[derive(Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit")]
    pub base: Option<BaseUnit>,
}

#[derive(Deserialize, Clone, Default)]
pub struct BaseUnit {
    #[serde(rename = "@kg", default)]
    pub kg: i32,
    #[serde(rename = "@m", default)]
    pub m: i32,
    #[serde(rename = "@s", default)]
    pub s: i32,
    #[serde(rename = "@A", default)]
    pub a: i32,
    #[serde(rename = "@K", default)]
    pub k: i32,
    #[serde(rename = "@mol", default)]
    pub mol: i32,
    #[serde(rename = "@cd", default)]
    pub cd: i32,
    #[serde(rename = "@rad", default)]
    pub rad: i32,
    #[serde(rename = "@factor")]
    pub factor: Option<f64>,
    #[serde(rename = "@offset")]
    pub offset: Option<f64>,
}

#[derive(Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

#[derive(Deserialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@causality")]
    pub causality: Option<String>,
    #[serde(rename = "Real")]
    pub real: Option<Real>,
    #[serde(rename = "Integer")]
    pub integer: Option<serde::de::IgnoredAny>,
    #[serde(rename = "Boolean")]
    pub boolean: Option<serde::de::IgnoredAny>,
    #[serde(rename = "String")]
    pub string: Option<serde::de::IgnoredAny>,
}

#[derive(Deserialize)]
pub struct Real {
    #[serde(rename = "@unit")]
    pub unit: Option<String>,
}
