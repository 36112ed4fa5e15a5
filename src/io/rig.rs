//! Rig settings, `docs/formats.md` section 2: a TOML file with a `[parameters]` table keyed
//! by FMU parameter names. Everything not given keeps its default (Table 1 / Fig. 4). An
//! optional `[uncertainty]` table gives the relative uncertainty of settings the
//! experimenter is not sure of (`"x.orifice_area" = 0.2`: +-20 %), which `wrist identify`
//! calibrates.

use std::path::Path;

use super::{FileError, Location};
use crate::simulation::Configuration;
use crate::variables::{self, Causality};

/// Size above which a file cannot be rig settings (every parameter is under 10 KiB).
pub const MAX_RIG_BYTES: u64 = 1 << 20;

/// Reads a rig-settings file on top of the default configuration.
pub fn load(path: &Path) -> Result<Configuration, FileError> {
    parse(&read(path)?, path, Configuration::default())
}

/// The text of a rig-settings file, refused when it is too large to be one.
fn read(path: &Path) -> Result<String, FileError> {
    let size = std::fs::metadata(path)
        .map_err(|e| FileError::new(path, Location::File, format!("cannot read: {e}")))?
        .len();
    if size > MAX_RIG_BYTES {
        return Err(FileError::new(
            path,
            Location::File,
            format!("{size} bytes: rig settings are a few hundred lines at most (limit {MAX_RIG_BYTES} bytes); is this the right file?"),
        ));
    }
    std::fs::read_to_string(path)
        .map_err(|e| FileError::new(path, Location::File, format!("cannot read: {e}")))
}

/// The `[uncertainty]` table of a rig-settings file: relative uncertainties (>= 0) by
/// parameter name, in file order; empty when the file has none.
pub fn uncertainties(path: &Path) -> Result<Vec<(String, f64)>, FileError> {
    let text = read(path)?;
    let document = document(&text, path)?;
    let Some(value) = document.get("uncertainty") else {
        return Ok(Vec::new());
    };
    let table = value.as_table().ok_or_else(|| {
        FileError::new(path, Location::Key("uncertainty".into()), "must be a table")
    })?;
    table
        .iter()
        .map(|(key, value)| {
            let fail = |m: String| FileError::new(path, Location::Key(key.clone()), m);
            variables::by_name(key)
                .filter(|v| v.causality() == Causality::Parameter)
                .ok_or_else(|| {
                    fail("unknown parameter (`wrist parameters` lists them all)".into())
                })?;
            let u = match value {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                other => {
                    return Err(fail(format!(
                        "expected a number, found {}",
                        other.type_str()
                    )))
                }
            };
            if !(0.0..=1.0).contains(&u) {
                return Err(fail(format!(
                    "relative uncertainty {u} must be between 0 and 1 (0.1: +-10 %)"
                )));
            }
            Ok((key.clone(), u))
        })
        .collect()
}

/// `text` parsed as TOML, an error naming the line where it is not.
fn document(text: &str, path: &Path) -> Result<toml::Table, FileError> {
    text.parse().map_err(|e: toml::de::Error| {
        let location = e
            .span()
            .map(|span| Location::Line(1 + text[..span.start].matches('\n').count()))
            .unwrap_or(Location::File);
        FileError::new(path, location, format!("not valid TOML: {}", e.message()))
    })
}

/// Applies the settings in `text` (from `path`, for messages) on top of `base`.
pub fn parse(text: &str, path: &Path, base: Configuration) -> Result<Configuration, FileError> {
    let document = document(text, path)?;
    let mut configuration = base;
    for (section, value) in &document {
        if section == "uncertainty" {
            // Read by `uncertainties`.
            continue;
        }
        if section != "parameters" {
            return Err(FileError::new(
                path,
                Location::Key(section.clone()),
                "unknown section or key; rig settings go in a [parameters] table",
            ));
        }
        let table = value.as_table().ok_or_else(|| {
            FileError::new(path, Location::Key(section.clone()), "must be a table")
        })?;
        for (key, value) in table {
            set(&mut configuration, key, value)
                .map_err(|m| FileError::new(path, Location::Key(key.clone()), m))?;
        }
    }
    configuration
        .params
        .check_consistency()
        .map_err(|m| FileError::new(path, Location::File, m))?;
    Ok(configuration)
}

fn set(configuration: &mut Configuration, key: &str, value: &toml::Value) -> Result<(), String> {
    let variable = variables::by_name(key)
        .filter(|v| v.causality() == Causality::Parameter)
        .ok_or_else(|| "unknown parameter (`wrist parameters` lists them all)".to_string())?;
    let number = match value {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        other => return Err(format!("expected a number, found {}", other.type_str())),
    };
    variable.check(number)?;
    variable.set_parameter(configuration, number);
    Ok(())
}

/// Every parameter of `configuration` as a rig-settings TOML, in table order.
pub fn to_toml(configuration: &Configuration, comment: &str) -> String {
    let mut text = String::new();
    for line in comment.lines() {
        text.push_str(&format!("# {line}\n"));
    }
    text.push_str("[parameters]\n");
    for variable in variables::of_causality(Causality::Parameter) {
        let value = variable.parameter(configuration).expect("a parameter");
        text.push_str(&format!(
            "\"{}\" = {:?}  # {}\n",
            variable.name, value, variable.unit
        ));
    }
    text
}
