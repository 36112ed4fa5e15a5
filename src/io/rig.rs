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

/// The `[uncertainty]` table of a rig-settings file: relative uncertainties (>= 0; absolute
/// for `variables::uncertainty_is_absolute` ones) by parameter name, in file order; empty
/// when the file has none.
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
            let variable = variables::by_name(key)
                .filter(|v| v.causality() == Causality::Parameter)
                .ok_or_else(|| {
                    fail("unknown parameter (`wrist parameters` lists them all)".into())
                })?;
            // The solver's settings are the user's choice, not the rig's: nothing to calibrate.
            if variable
                .model_parameter(&crate::model::WristParams::default())
                .is_none()
            {
                return Err(fail(
                    "a solver setting, not a rig setting: it cannot be uncertain".into(),
                ));
            }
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
            if variables::uncertainty_is_absolute(key) {
                let span = 0.5 * (variable.max - variable.min);
                if !(0.0..=span).contains(&u) {
                    return Err(fail(format!(
                        "absolute uncertainty {u} {} must be between 0 and {span} \
                         (half the parameter's range)",
                        variable.unit
                    )));
                }
            } else if !(0.0..=1.0).contains(&u) {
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
            let dotted = value
                .as_table()
                .is_some_and(|t| t.keys().any(|k| is_parameter(&format!("{section}.{k}"))));
            let message = if (is_parameter(section) && !value.is_table()) || dotted {
                "a parameter outside the [parameters] table; put it under a `[parameters]` line"
            } else {
                "unknown section or key; rig settings go in a [parameters] table"
            };
            return Err(FileError::new(
                path,
                Location::Key(section.clone()),
                message,
            ));
        }
        let table = value.as_table().ok_or_else(|| {
            FileError::new(path, Location::Key(section.clone()), "must be a table")
        })?;
        for (key, value) in table {
            if let Some(sub) = value.as_table() {
                return Err(dotted_key(path, key, sub));
            }
            set(&mut configuration, key, value)
                .map_err(|m| FileError::new(path, Location::Key(key.clone()), m.to_string()))?;
        }
    }
    configuration
        .params
        .check_consistency()
        .map_err(|m| FileError::new(path, Location::File, m.to_string()))?;
    Ok(configuration)
}

fn is_parameter(name: &str) -> bool {
    variables::by_name(name).is_some_and(|v| v.causality() == Causality::Parameter)
}

/// The error for a table inside `[parameters]`: TOML reads the bare `x.mass = 2.15` as the
/// key `mass` of a table `x`, so the name must be quoted.
fn dotted_key(path: &Path, key: &str, table: &toml::Table) -> FileError {
    let (sub, value) = table
        .iter()
        .next()
        .map_or(("mass", None), |(k, v)| (k.as_str(), Some(v)));
    let full = format!("{key}.{sub}");
    let written = value.map_or("...".to_string(), |v| v.to_string());
    let message = if is_parameter(&full) {
        format!(
            "unknown parameter: a bare {full} = {written} is a TOML dotted key (a table \
             `{key}`); write the name in quotes: \"{full}\" = {written}"
        )
    } else {
        format!(
            "unknown parameter (`{full}` read as a TOML dotted key); parameter names are \
             written in quotes, e.g. \"x.mass\" = 2.15 (`wrist parameters` lists them all)"
        )
    };
    FileError::new(path, Location::Key(full), message)
}

/// Why a setting of the rig TOML was not taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum SettingError {
    #[error("unknown parameter (did you mean \"{0}\"? `wrist parameters` lists them all)")]
    UnknownNear(String),
    #[error("unknown parameter (`wrist parameters` lists them all)")]
    Unknown,
    #[error("expected a number, found {0}")]
    NotANumber(&'static str),
    #[error(transparent)]
    Value(#[from] crate::variables::BadValue),
}

fn set(
    configuration: &mut Configuration,
    key: &str,
    value: &toml::Value,
) -> Result<(), SettingError> {
    let variable = variables::by_name(key)
        .filter(|v| v.causality() == Causality::Parameter)
        .ok_or_else(|| {
            match variables::closest_name(key, |v| v.causality() == Causality::Parameter) {
                Some(near) => SettingError::UnknownNear(near.to_string()),
                None => SettingError::Unknown,
            }
        })?;
    let number = match value {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        other => return Err(SettingError::NotANumber(other.type_str())),
    };
    variable.check(number)?;
    variable.set_parameter(configuration, number);
    Ok(())
}

/// `configuration` as a rig-settings TOML, in table order: the parameters that differ from
/// the paper's defaults as settings (exact values), every other one as a comment with its
/// default, so the file says what was changed and still lists everything.
pub fn to_toml(configuration: &Configuration, comment: &str) -> String {
    let default = Configuration::default();
    let mut text = String::new();
    for line in comment.lines() {
        text.push_str(&format!("# {line}\n"));
    }
    text.push_str(
        "# Settings that differ from the paper's defaults; the others, commented out, keep\n",
    );
    text.push_str("# their defaults (`wrist parameters` describes every one).\n");
    text.push_str("[parameters]\n");
    for variable in variables::of_causality(Causality::Parameter) {
        let value = variable.parameter(configuration).expect("a parameter");
        let unchanged = variable.parameter(&default).expect("a parameter");
        if value.to_bits() == unchanged.to_bits() {
            text.push_str(&format!(
                "# \"{}\" = {}  # {}, default\n",
                variable.name,
                super::short_number(value),
                variable.unit
            ));
        } else {
            text.push_str(&format!(
                "\"{}\" = {:?}  # {}\n",
                variable.name, value, variable.unit
            ));
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_changed_parameters_are_settings_and_the_file_reads_back() {
        let mut configuration = Configuration::default();
        configuration.params.x.carrier_frequency = 15.0;
        configuration.params.y.orifice_area = 1.2345e-7;
        let text = to_toml(&configuration, "best of a design");
        let settings: Vec<&str> = text
            .lines()
            .filter(|l| !l.starts_with('#') && *l != "[parameters]")
            .collect();
        assert_eq!(
            settings,
            [
                "\"x.carrier_frequency\" = 15.0  # Hz",
                "\"y.orifice_area\" = 1.2345e-7  # m2"
            ],
            "{text}"
        );
        assert!(
            text.contains("# \"x.piston_area\" = 1.131e-4  # m2, default"),
            "{text}"
        );
        let back = parse(&text, Path::new("best.toml"), Configuration::default()).unwrap();
        assert_eq!(back, configuration);
    }

    /// `[uncertainty]` read from `text` in a scratch file named `rig.toml`.
    fn uncertainty_of(text: &str) -> Result<Vec<(String, f64)>, FileError> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rig.toml");
        std::fs::write(&path, text).unwrap();
        uncertainties(&path)
    }

    #[test]
    fn declared_uncertainties_are_read_and_bad_ones_name_their_key() {
        let good = uncertainty_of(
            "[uncertainty]\n\"x.mass\" = 0.2\n\"supply_pressure\" = 0\n\"y.sensor_offset\" = 5e-4\n",
        );
        assert_eq!(
            good.unwrap(),
            [
                ("supply_pressure".to_string(), 0.0),
                ("x.mass".to_string(), 0.2),
                ("y.sensor_offset".to_string(), 5e-4)
            ]
        );
        for (text, key, says) in [
            ("\"x.nass\" = 0.2", "x.nass", "unknown parameter"),
            (
                "\"x.mass\" = \"a lot\"",
                "x.mass",
                "expected a number, found string",
            ),
            ("\"x.mass\" = 1.5", "x.mass", "must be between 0 and 1"),
            // An offset's uncertainty is absolute, in metres: at most half its range.
            (
                "\"x.sensor_offset\" = 0.01",
                "x.sensor_offset",
                "absolute uncertainty 0.01 m must be between 0 and 0.005",
            ),
            (
                "\"tolerance\" = 0.1",
                "tolerance",
                "a solver setting, not a rig setting",
            ),
            ("\"x.position\" = 0.1", "x.position", "unknown parameter"),
        ] {
            let e = uncertainty_of(&format!("[uncertainty]\n{text}\n"))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("rig.toml") && e.contains(key) && e.contains(says),
                "{e}"
            );
        }
        let e = uncertainty_of("uncertainty = 3\n").unwrap_err().to_string();
        assert!(e.contains("must be a table"), "{e}");
    }
}
