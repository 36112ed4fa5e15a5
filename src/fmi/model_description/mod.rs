//! The `modelDescription.xml` of the FMI 2.0 and the FMI 3.0 FMU, generated from the
//! variable table with serde + quick-xml, and the GUID / instantiation token derived from
//! the same table.
//!
//! Element order is the one the standards' XSDs require:
//! - FMI 2.0 (`fmi2ModelDescription.xsd`): ModelExchange, CoSimulation, UnitDefinitions,
//!   LogCategories, DefaultExperiment, ModelVariables, ModelStructure (Outputs,
//!   Derivatives, InitialUnknowns).
//! - FMI 3.0 (`fmi3ModelDescription.xsd`): ModelExchange, CoSimulation, UnitDefinitions,
//!   LogCategories, DefaultExperiment, ModelVariables, ModelStructure (Output,
//!   ContinuousStateDerivative, InitialUnknown, EventIndicator).
//!
//! Model exchange: the continuous states are the `Local` state variables of the table, in
//! state-vector order (the order of the derivatives in the ModelStructure, which the
//! standards make the order of the state vector), each derivative variable naming its
//! state; the event indicators are the wrist's (`Wrist::event_indicators`). No
//! `dependencies` are written: an unknown without them depends on every known, which is
//! complete (the outputs and derivatives depend on states and inputs).
//!
//! No generation date is written here, so the output is a pure function of the table and the
//! start values (the committed files are compared with it by a test); the packager adds
//! `generationDateAndTime` to the copy in each FMU ([`with_generation_date`]).
//!
//! This file holds what both standards share (units, log categories, default experiment,
//! the order of states, derivatives and indicators, numbers, the GUID); `fmi2.rs` and
//! `fmi3.rs` each hold one standard's elements and the function writing its document.

use std::sync::OnceLock;

use serde::Serialize;

use super::error::DescriptionError;
use super::{LOG_CATEGORIES, MODEL_IDENTIFIER, TIME_VALUE_REFERENCE, VERSION};
use crate::simulation::Configuration;
use crate::variables::{self, Causality, ValueKind, Variability, Variable};

mod fmi2;
mod fmi3;

pub use fmi2::fmi2;
pub use fmi3::fmi3;

/// The default experiment of both model descriptions, s.
pub const DEFAULT_START: f64 = 0.0;
pub const DEFAULT_STOP: f64 = 2.0;
pub const DEFAULT_STEP: f64 = 1e-3;

const DESCRIPTION: &str = "PWM-controlled pneumatic vibratory wrist for robotic assembly (two axes: PI controller, PWM modulator, 3-way solenoid valves with delays, chambers, piston with friction)";

/// SI base-unit exponents of a unit symbol of the table, in the order of FMI's `BaseUnit`
/// attributes (kg, m, s, A, K). `None` for a symbol this list does not know: add it here.
pub fn base_unit(symbol: &str) -> Option<[i32; 5]> {
    Some(match symbol {
        "kg" => [1, 0, 0, 0, 0],
        "m" => [0, 1, 0, 0, 0],
        "m2" => [0, 2, 0, 0, 0],
        "m3" => [0, 3, 0, 0, 0],
        "s" => [0, 0, 1, 0, 0],
        "Hz" => [0, 0, -1, 0, 0],
        "K" => [0, 0, 0, 0, 1],
        "N" => [1, 1, -2, 0, 0],
        "Pa" => [1, -1, -2, 0, 0],
        "V" => [1, 2, -3, -1, 0],
        "V/m" => [1, 1, -3, -1, 0],
        "N.s/m" => [1, 0, -1, 0, 0],
        "N/m" => [1, 0, -2, 0, 0],
        "s/m" => [0, -1, 1, 0, 0],
        "m/s" => [0, 1, -1, 0, 0],
        "J/(kg.K)" => [0, 2, -2, 0, -1],
        // The model-exchange states' and derivatives' units.
        "V.s" => [1, 2, -2, -1, 0],
        "m/s2" => [0, 1, -2, 0, 0],
        "Pa/s" => [1, -1, -3, 0, 0],
        "1/s" => [0, 0, -1, 0, 0],
        "K/s" => [0, 0, -1, 0, 1],
        // Effects of the identification library.
        "N/Pa" => [0, 2, 0, 0, 0],
        "W/K" => [1, 2, -3, 0, -1],
        "kg/(s.Pa)" => [0, 1, 1, 0, 0],
        _ => return None,
    })
}

/// The GUID of the FMU (FMI 2.0 `guid`, FMI 3.0 `instantiationToken`): a name-based UUID
/// of every variable's name, value reference, type, causality and variability. Any change
/// to the interface changes it, so an FMU whose XML and binary disagree refuses to start.
pub fn guid() -> &'static str {
    static GUID: OnceLock<String> = OnceLock::new();
    GUID.get_or_init(|| {
        let mut key = String::from(MODEL_IDENTIFIER);
        for v in variables::table() {
            key.push_str(&format!(
                "\n{}|{}|{:?}|{:?}|{:?}",
                v.name,
                v.value_reference,
                v.kind,
                v.causality(),
                v.variability
            ));
        }
        let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, key.as_bytes());
        format!("{{{id}}}")
    })
}

/// An XML number: shortest text that reads back as the same `f64`.
pub(crate) fn number(value: f64) -> String {
    // Both forms are the shortest digits that round-trip; take the shorter text.
    let (plain, scientific) = (format!("{value}"), format!("{value:e}"));
    if plain.len() <= scientific.len() {
        plain
    } else {
        scientific
    }
}

fn finite(value: f64) -> Option<String> {
    value.is_finite().then(|| number(value))
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
    }
}

/// The unit attribute of a variable: none for dimensionless and integer variables.
pub(crate) fn unit_of(v: &Variable) -> Option<String> {
    (v.kind == ValueKind::Real && v.unit != "1").then(|| v.unit.to_string())
}

/// Start value of a variable in the model description: the parameter's value in
/// `configuration`, zero for inputs, none for outputs.
fn start_of(v: &Variable, configuration: &Configuration) -> Option<String> {
    let value = match v.causality() {
        Causality::Output | Causality::Local => return None,
        Causality::Input => v.start()?,
        Causality::Parameter => v.parameter(configuration)?,
    };
    Some(match v.kind {
        ValueKind::Real => number(value),
        ValueKind::Integer => format!("{}", value as i64),
    })
}

fn integer_bound(value: f64) -> Option<String> {
    value.is_finite().then(|| format!("{}", value as i64))
}

#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit")]
    base: BaseUnit,
}

/// The `BaseUnit` element of FMI 2.0 / 3.0 and SSP 1.0 (`ssc:BaseUnit`): SI base-unit
/// exponents, factor and offset, each left out at its default (exponent 0, factor 1,
/// offset 0).
#[derive(Serialize)]
pub(crate) struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none")]
    kg: Option<i32>,
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none")]
    m: Option<i32>,
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    s: Option<i32>,
    #[serde(rename = "@A", skip_serializing_if = "Option::is_none")]
    a: Option<i32>,
    #[serde(rename = "@K", skip_serializing_if = "Option::is_none")]
    k: Option<i32>,
    #[serde(rename = "@mol", skip_serializing_if = "Option::is_none")]
    mol: Option<i32>,
    #[serde(rename = "@cd", skip_serializing_if = "Option::is_none")]
    cd: Option<i32>,
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none")]
    rad: Option<i32>,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    factor: Option<String>,
    #[serde(rename = "@offset", skip_serializing_if = "Option::is_none")]
    offset: Option<String>,
}

impl BaseUnit {
    /// From the exponents of kg, m, s, A, K, mol, cd, rad (the standards' order).
    pub(crate) fn new(exponents: [i32; 8], factor: f64, offset: f64) -> BaseUnit {
        let e = exponents.map(|x| (x != 0).then_some(x));
        BaseUnit {
            kg: e[0],
            m: e[1],
            s: e[2],
            a: e[3],
            k: e[4],
            mol: e[5],
            cd: e[6],
            rad: e[7],
            factor: (factor != 1.0).then(|| number(factor)),
            offset: (offset != 0.0).then(|| number(offset)),
        }
    }
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

/// Every unit the variables use, in order of first use.
fn unit_definitions() -> Result<UnitDefinitions, DescriptionError> {
    let mut units: Vec<Unit> = Vec::new();
    for v in variables::table() {
        let Some(name) = unit_of(v) else { continue };
        if units.iter().any(|u| u.name == name) {
            continue;
        }
        let e = base_unit(&name).ok_or_else(|| DescriptionError::NoBaseUnit {
            variable: format!("{}: ", v.name),
            unit: name.clone(),
        })?;
        units.push(Unit {
            name,
            base: BaseUnit::new([e[0], e[1], e[2], e[3], e[4], 0, 0, 0], 1.0, 0.0),
        });
    }
    Ok(UnitDefinitions { units })
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

fn log_categories() -> LogCategories {
    LogCategories {
        categories: LOG_CATEGORIES
            .iter()
            .map(|&(name, description)| Category { name, description })
            .collect(),
    }
}

#[derive(Serialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start: String,
    #[serde(rename = "@stopTime")]
    stop: String,
    #[serde(rename = "@stepSize")]
    step: String,
}

fn default_experiment() -> DefaultExperiment {
    DefaultExperiment {
        start: number(DEFAULT_START),
        stop: number(DEFAULT_STOP),
        step: number(DEFAULT_STEP),
    }
}

/// Outputs are computed from the state: they are initial unknowns, as their default
/// `initial = calculated` requires.
fn outputs() -> impl Iterator<Item = &'static Variable> {
    variables::of_causality(Causality::Output)
}

/// The variables that have an index `of` (a state's, a derivative's, an indicator's), in
/// the order of that index.
fn in_order(of: fn(&Variable) -> Option<usize>) -> Vec<&'static Variable> {
    let mut found: Vec<_> = variables::table()
        .iter()
        .filter(|v| of(v).is_some())
        .collect();
    found.sort_by_key(|v| of(v));
    found
}

/// The state derivatives in state-vector order.
fn derivatives() -> Vec<&'static Variable> {
    in_order(Variable::derivative_of)
}

/// The state variable whose derivative `v` is.
fn state_of(v: &Variable) -> Option<&'static Variable> {
    let index = v.derivative_of()?;
    variables::states()
        .into_iter()
        .find(|s| s.state_index() == Some(index))
}

/// The initial unknowns, in table order: the outputs, the states and their derivatives
/// (all `initial = calculated`: the initial state follows from parameters and inputs).
fn initial_unknowns() -> impl Iterator<Item = &'static Variable> {
    variables::table().iter().filter(|v| {
        v.causality() == Causality::Output
            || v.state_index().is_some()
            || v.derivative_of().is_some()
    })
}

/// The event indicators in indicator order.
fn event_indicators() -> Vec<&'static Variable> {
    in_order(Variable::indicator_index)
}

/// `xml` with the attribute `generationDateAndTime="date"` after `generationTool` (the root
/// element of both standards carries both).
pub fn with_generation_date(xml: &str, date: &str) -> String {
    let tool = format!("generationTool=\"{}\"", generation_tool());
    xml.replacen(
        &tool,
        &format!("{tool} generationDateAndTime=\"{date}\""),
        1,
    )
}

/// Seconds since 1970-01-01T00:00:00Z as an `xs:dateTime` in UTC (`2026-01-02T03:04:05Z`).
pub fn utc_date_time(seconds: u64) -> String {
    let (days, rest) = (seconds / 86_400, seconds % 86_400);
    // Civil date from days since the epoch (H. Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}

pub(crate) fn generation_tool() -> String {
    format!("vibratory-wrist {VERSION}")
}

/// An XML document of `value`, indented; `what` names it in the error.
pub(crate) fn to_xml(
    value: &impl Serialize,
    what: &'static str,
) -> Result<String, DescriptionError> {
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut serializer = quick_xml::se::Serializer::new(&mut xml);
    serializer.indent(' ', 2);
    value
        .serialize(serializer)
        .map_err(|e| DescriptionError::NotWritten {
            what,
            message: e.to_string(),
        })?;
    xml.push('\n');
    Ok(xml)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generation_dates_are_utc_date_times() {
        assert_eq!(utc_date_time(0), "1970-01-01T00:00:00Z");
        assert_eq!(utc_date_time(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc_date_time(1_767_323_045), "2026-01-02T03:04:05Z");
        let xml = fmi2(&Configuration::default()).unwrap();
        assert!(!xml.contains("generationDateAndTime"));
        let dated = with_generation_date(&xml, "2026-01-02T03:04:05Z");
        assert!(dated.contains(&format!(
            "generationTool=\"{}\" generationDateAndTime=\"2026-01-02T03:04:05Z\"",
            generation_tool()
        )));
    }

    #[test]
    fn every_unit_of_the_table_has_base_units() {
        unit_definitions().unwrap();
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [
            0.0,
            2.0,
            1e-3,
            5.089e-8,
            0.1 + 0.2,
            588399.0,
            1e300,
            -3.25e-7,
        ] {
            assert_eq!(number(x).parse::<f64>().unwrap(), x, "{}", number(x));
        }
    }

    #[test]
    fn newtons_are_kg_m_per_s2() {
        assert_eq!(base_unit("N"), Some([1, 1, -2, 0, 0]));
        assert_eq!(base_unit("Pa"), Some([1, -1, -2, 0, 0]));
    }

    #[test]
    fn guid_has_the_braced_uuid_form() {
        let g = guid();
        assert!(
            g.starts_with('{') && g.ends_with('}') && g.len() == 38,
            "{g}"
        );
    }
}
