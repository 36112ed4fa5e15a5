//! The FMI 2.0 model description (`fmi2ModelDescription.xsd`): its elements as serde structs
//! and the generator; ModelStructure entries are 1-based indices into ModelVariables.

use super::*;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    pub model_name: &'static str,
    #[serde(rename = "@guid")]
    pub guid: &'static str,
    #[serde(rename = "@description")]
    pub description: &'static str,
    #[serde(rename = "@version")]
    pub version: &'static str,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    pub naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    pub event_indicators: usize,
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
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    pub completed_step_not_needed: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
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
    #[serde(rename = "@canInterpolateInputs")]
    pub interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    pub serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    pub directional_derivative: bool,
}

#[derive(Serialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    pub variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
pub struct ScalarVariable {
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
    #[serde(rename = "$value")]
    pub value: Value,
}

#[derive(Serialize)]
pub enum Value {
    Real(Real),
    Integer(Integer),
}

#[derive(Serialize)]
pub struct Real {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Index (1-based, in ModelVariables) of the state this is the derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    pub derivative: Option<usize>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

#[derive(Serialize)]
pub struct Integer {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

#[derive(Serialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs")]
    pub outputs: Unknowns,
    #[serde(rename = "Derivatives")]
    pub derivatives: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    pub initial_unknowns: Unknowns,
}

#[derive(Serialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown")]
    pub unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: usize,
}

pub fn variable(
    v: &Variable,
    configuration: &Configuration,
    index: impl Fn(&Variable) -> usize,
) -> ScalarVariable {
    let value = match v.kind {
        ValueKind::Real => Value::Real(Real {
            unit: unit_of(v),
            derivative: state_of(v).map(index),
            min: finite(v.min),
            max: finite(v.max),
            start: start_of(v, configuration),
        }),
        ValueKind::Integer => Value::Integer(Integer {
            min: integer_bound(v.min),
            max: integer_bound(v.max),
            start: start_of(v, configuration),
        }),
    };
    ScalarVariable {
        name: v.name.clone(),
        value_reference: v.value_reference,
        description: v.description,
        causality: causality_name(v.causality()),
        variability: variability_name(v.variability),
        initial: (v.causality() == Causality::Parameter).then_some("exact"),
        value,
    }
}

/// The FMI 2.0 model description with the parameters of `configuration` as start values.
pub fn fmi2(configuration: &Configuration) -> Result<String, DescriptionError> {
    let table = variables::table();
    // ModelStructure indices are 1-based positions in ModelVariables, which lists the
    // table in order.
    let index = |v: &Variable| {
        1 + table
            .iter()
            .position(|t| t.value_reference == v.value_reference)
            .expect("in the table")
    };
    let unknowns = |of: &mut dyn Iterator<Item = &'static Variable>| Unknowns {
        unknowns: of.map(|v| Unknown { index: index(v) }).collect(),
    };
    let description = ModelDescription {
        fmi_version: "2.0",
        model_name: MODEL_IDENTIFIER,
        guid: guid(),
        description: DESCRIPTION,
        version: VERSION,
        generation_tool: generation_tool(),
        naming: "structured",
        event_indicators: event_indicators().len(),
        model_exchange: ModelExchange {
            model_identifier: MODEL_IDENTIFIER,
            // The friction branches are held from event to event, not from step to step.
            completed_step_not_needed: true,
            get_set_state: true,
            serialize_state: true,
            // Of the derivatives with respect to the states and the real inputs, exact
            // (dual numbers on the held right-hand side, `solver::event::exchange`).
            directional_derivative: true,
        },
        co_simulation: CoSimulation {
            model_identifier: MODEL_IDENTIFIER,
            variable_step: true,
            interpolate_inputs: true,
            max_output_derivative_order: 0,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: false,
        },
        units: unit_definitions()?,
        log_categories: log_categories(),
        default_experiment: default_experiment(),
        variables: ModelVariables {
            variables: table
                .iter()
                .map(|v| variable(v, configuration, index))
                .collect(),
        },
        structure: ModelStructure {
            outputs: unknowns(&mut outputs()),
            derivatives: unknowns(&mut derivatives().into_iter()),
            initial_unknowns: unknowns(&mut initial_unknowns()),
        },
    };
    to_xml(&description, "model description")
}
