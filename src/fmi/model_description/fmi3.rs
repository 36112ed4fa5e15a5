//! The FMI 3.0 model description (`fmi3ModelDescription.xsd`): its elements as serde structs
//! and the generator; ModelStructure entries are value references, and `time` is the
//! first variable.

use super::*;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    pub model_name: &'static str,
    #[serde(rename = "@instantiationToken")]
    pub token: &'static str,
    #[serde(rename = "@description")]
    pub description: &'static str,
    #[serde(rename = "@version")]
    pub version: &'static str,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    pub naming: &'static str,
    #[serde(rename = "ModelExchange")]
    pub model_exchange: ModelExchange,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    pub units: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    pub log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    pub variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub structure: ModelStructure,
}

#[derive(Serialize)]
pub struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: &'static str,
    #[serde(rename = "@needsCompletedIntegratorStep")]
    pub needs_completed_step: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    pub get_set_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    pub serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    pub directional_derivative: bool,
}

#[derive(Serialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: &'static str,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub variable_step: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    pub get_set_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    pub serialize_state: bool,
    #[serde(rename = "@hasEventMode")]
    pub event_mode: bool,
    #[serde(rename = "@providesIntermediateUpdate")]
    pub intermediate_update: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    pub return_early: bool,
}

#[derive(Serialize)]
pub struct ModelVariables {
    #[serde(rename = "$value")]
    pub variables: Vec<ModelVariable>,
}

#[derive(Serialize)]
pub enum ModelVariable {
    Float64(Float64),
    Int32(Int32),
}

#[derive(Serialize)]
pub struct Float64 {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description")]
    pub description: &'static str,
    #[serde(rename = "@causality")]
    pub causality: &'static str,
    #[serde(rename = "@variability")]
    pub variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<&'static str>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
    /// Value reference of the state this is the derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    pub derivative: Option<u32>,
}

#[derive(Serialize)]
pub struct Int32 {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description")]
    pub description: &'static str,
    #[serde(rename = "@causality")]
    pub causality: &'static str,
    #[serde(rename = "@variability")]
    pub variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

#[derive(Serialize)]
pub struct ModelStructure {
    #[serde(rename = "$value")]
    pub entries: Vec<StructureEntry>,
}

#[derive(Serialize)]
pub enum StructureEntry {
    Output(Reference),
    ContinuousStateDerivative(Reference),
    InitialUnknown(Reference),
    EventIndicator(Reference),
}

#[derive(Serialize)]
pub struct Reference {
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
}

/// The independent variable FMI 3.0 requires.
pub fn time() -> ModelVariable {
    ModelVariable::Float64(Float64 {
        name: "time".into(),
        value_reference: TIME_VALUE_REFERENCE,
        description: "simulation time",
        causality: "independent",
        variability: "continuous",
        initial: None,
        unit: Some("s".into()),
        min: None,
        max: None,
        start: None,
        derivative: None,
    })
}

pub fn variable(v: &Variable, configuration: &Configuration) -> ModelVariable {
    let initial = (v.causality() == Causality::Parameter).then_some("exact");
    let (name, vr) = (v.name.clone(), v.value_reference);
    let (causality, variability) = (
        causality_name(v.causality()),
        variability_name(v.variability),
    );
    match v.kind {
        ValueKind::Real => ModelVariable::Float64(Float64 {
            name,
            value_reference: vr,
            description: v.description,
            causality,
            variability,
            initial,
            unit: unit_of(v),
            min: finite(v.min),
            max: finite(v.max),
            start: start_of(v, configuration),
            derivative: state_of(v).map(|s| s.value_reference),
        }),
        ValueKind::Integer => ModelVariable::Int32(Int32 {
            name,
            value_reference: vr,
            description: v.description,
            causality,
            variability,
            initial,
            min: integer_bound(v.min),
            max: integer_bound(v.max),
            start: start_of(v, configuration),
        }),
    }
}

/// The FMI 3.0 model description with the parameters of `configuration` as start values.
pub fn fmi3(configuration: &Configuration) -> Result<String, DescriptionError> {
    let reference = |v: &Variable| Reference {
        value_reference: v.value_reference,
    };
    use StructureEntry::{ContinuousStateDerivative, EventIndicator, InitialUnknown, Output};
    let entries = outputs()
        .map(|v| Output(reference(v)))
        .chain(
            derivatives()
                .into_iter()
                .map(|v| ContinuousStateDerivative(reference(v))),
        )
        .chain(initial_unknowns().map(|v| InitialUnknown(reference(v))))
        .chain(
            event_indicators()
                .into_iter()
                .map(|v| EventIndicator(reference(v))),
        )
        .collect();
    let description = ModelDescription {
        fmi_version: "3.0",
        model_name: MODEL_IDENTIFIER,
        token: guid(),
        description: DESCRIPTION,
        version: VERSION,
        generation_tool: generation_tool(),
        naming: "structured",
        model_exchange: ModelExchange {
            model_identifier: MODEL_IDENTIFIER,
            // The friction branches are held from event to event, not from step to step.
            needs_completed_step: false,
            get_set_state: true,
            serialize_state: true,
            // Of the derivatives with respect to the states and the real inputs, exact
            // (dual numbers on the held right-hand side, `solver::event::exchange`).
            directional_derivative: true,
        },
        co_simulation: CoSimulation {
            model_identifier: MODEL_IDENTIFIER,
            variable_step: true,
            get_set_state: true,
            serialize_state: true,
            event_mode: false,
            intermediate_update: false,
            return_early: false,
        },
        units: unit_definitions()?,
        log_categories: log_categories(),
        default_experiment: default_experiment(),
        variables: ModelVariables {
            variables: std::iter::once(time())
                .chain(
                    variables::table()
                        .iter()
                        .map(|v| variable(v, configuration)),
                )
                .collect(),
        },
        structure: ModelStructure { entries },
    };
    to_xml(&description, "model description")
}
