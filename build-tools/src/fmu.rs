//! `build-tools fmu`: builds the shared library, writes the model descriptions and zips
//! `VibratoryWrist-fmi2.fmu` and `VibratoryWrist-fmi3.fmu`.
//!
//! Each FMU holds `modelDescription.xml`, the library under the platform folder of its
//! standard (`binaries/linux64/` for FMI 2.0, `binaries/x86_64-linux/` for FMI 3.0),
//! `documentation/index.html` (every variable, and the notes on the parameters' sources and
//! assumptions taken from `src/model/params.rs`) and, when rig settings are baked in,
//! `resources/rig.toml`: the binary starts from it, the XML carries the same start values.

use crate::error::ToolError;
use std::io::Write;
use std::path::{Path, PathBuf};

use vibratory_wrist::fmi::{model_description, resources, MODEL_IDENTIFIER};
use vibratory_wrist::io::rig;
use vibratory_wrist::simulation::Configuration;
use vibratory_wrist::variables::{self, Causality};

/// The two FMI versions: (file suffix, `fmiVersion`, platform folder, model description
/// generator, committed model description).
struct Flavour {
    suffix: &'static str,
    fmi_version: &'static str,
    platform: &'static str,
    generate: fn(&Configuration) -> Result<String, vibratory_wrist::fmi::error::DescriptionError>,
    committed: &'static str,
}

const FLAVOURS: [Flavour; 2] = [
    Flavour {
        suffix: "fmi2",
        fmi_version: "2.0",
        platform: "linux64",
        generate: model_description::fmi2,
        committed: "modelDescription/fmi2/modelDescription.xml",
    },
    Flavour {
        suffix: "fmi3",
        fmi_version: "3.0",
        platform: "x86_64-linux",
        generate: model_description::fmi3,
        committed: "modelDescription/fmi3/modelDescription.xml",
    },
];

/// Warns when a committed model description is not what the generator writes (the test
/// `committed_model_descriptions_are_the_generated_ones` fails then too).
fn warn_if_model_descriptions_are_stale(root: &Path) -> Result<(), ToolError> {
    for flavour in &FLAVOURS {
        let xml = (flavour.generate)(&Configuration::default()).map_err(|e| e.to_string())?;
        let committed = std::fs::read_to_string(root.join(flavour.committed)).unwrap_or_default();
        if committed != xml {
            eprintln!(
                "build-tools: warning: {} is stale; run `cargo run --release -p build-tools -- model-descriptions` and commit it",
                flavour.committed
            );
        }
    }
    Ok(())
}

/// The committed model descriptions (default start values), regenerated.
pub fn write_model_descriptions(root: &Path) -> Result<(), ToolError> {
    for flavour in &FLAVOURS {
        let xml = (flavour.generate)(&Configuration::default()).map_err(|e| e.to_string())?;
        let path = root.join(flavour.committed);
        std::fs::create_dir_all(path.parent().expect("a folder")).map_err(|e| e.to_string())?;
        vibratory_wrist::io::write_atomically(&path, |w| w.write_all(xml.as_bytes()))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// One FMU written by [`build`].
pub struct Fmu {
    pub path: PathBuf,
    /// `2.0` or `3.0`, as in the model description's `fmiVersion`.
    pub fmi_version: &'static str,
    /// The `modelDescription.xml` it holds.
    pub model_description: String,
}

/// Builds both FMUs into `out`, with the rig settings of `config` baked in when given.
pub fn build(root: &Path, config: Option<&Path>, out: &Path) -> Result<Vec<Fmu>, ToolError> {
    let built = crate::commands::cargo_build_fmu_library(root)?;
    let configuration = match config {
        Some(path) => rig::load(path).map_err(|e| e.to_string())?,
        None => Configuration::default(),
    };
    warn_if_model_descriptions_are_stale(root)?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let library = stripped_library(&built, out)?;
    let documentation = documentation(root, &configuration)?;
    let rig_file = config.map(|path| {
        rig::to_toml(
            &configuration,
            &format!(
                "Rig settings baked into this FMU by build-tools from {}",
                path.display()
            ),
        )
    });
    let mut written = Vec::new();
    for flavour in &FLAVOURS {
        let path = out.join(format!("{MODEL_IDENTIFIER}-{}.fmu", flavour.suffix));
        let model_description = model_description::with_generation_date(
            &(flavour.generate)(&configuration).map_err(|e| e.to_string())?,
            &generation_date(),
        );
        let mut entries: Vec<(String, Vec<u8>)> = vec![
            (
                "modelDescription.xml".into(),
                model_description.clone().into_bytes(),
            ),
            (
                format!("binaries/{}/{MODEL_IDENTIFIER}.so", flavour.platform),
                library.clone(),
            ),
            (
                "documentation/index.html".into(),
                documentation.clone().into_bytes(),
            ),
        ];
        if let Some(text) = &rig_file {
            entries.push((
                format!("resources/{}", resources::RIG_FILE),
                text.clone().into_bytes(),
            ));
        }
        zip_into(&path, &entries)?;
        eprintln!("build-tools: wrote {}", path.display());
        written.push(Fmu {
            path,
            fmi_version: flavour.fmi_version,
            model_description,
        });
    }
    Ok(written)
}

/// The packaging time for `generationDateAndTime`, UTC: `SOURCE_DATE_EPOCH` when set (for
/// reproducible builds), else now.
fn generation_date() -> String {
    let seconds = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs())
        });
    model_description::utc_date_time(seconds)
}

/// The release cdylib without debug information (`objcopy --strip-debug`), or as built
/// when objcopy is missing.
fn stripped_library(built: &Path, out: &Path) -> Result<Vec<u8>, ToolError> {
    // In the output folder: builds into different folders may run at the same time.
    let stripped = out.join(".VibratoryWrist.stripped.so");
    let ok = std::process::Command::new("objcopy")
        .arg("--strip-debug")
        .arg(built)
        .arg(&stripped)
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    let source = if ok { stripped.as_path() } else { built };
    let bytes = std::fs::read(source).map_err(|e| format!("cannot read {}: {e}", source.display()));
    let _ = std::fs::remove_file(&stripped);
    Ok(bytes?)
}

pub fn zip_into(path: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), ToolError> {
    vibratory_wrist::io::write_atomically(path, |w| {
        let mut buffer = std::io::Cursor::new(Vec::new());
        {
            let mut zip = zip::ZipWriter::new(&mut buffer);
            let options = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated)
                .unix_permissions(0o644);
            for (name, bytes) in entries {
                zip.start_file(name.as_str(), options)
                    .map_err(std::io::Error::other)?;
                zip.write_all(bytes)?;
            }
            zip.finish().map_err(std::io::Error::other)?;
        }
        w.write_all(buffer.get_ref())
    })?;
    Ok(())
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `documentation/index.html`: the variables (from the table) and the notes on every
/// parameter's source and assumptions (the doc comments of `src/model/params.rs`, where
/// each assumption is written once).
fn documentation(root: &Path, configuration: &Configuration) -> Result<String, ToolError> {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>VibratoryWrist</title>\
         <style>body{font-family:sans-serif}td,th{border:1px solid #aaa;padding:2px 6px}\
         table{border-collapse:collapse}</style></head><body>\n<h1>VibratoryWrist</h1>\n\
         <p>The PWM-controlled pneumatic vibratory wrist of <i>Development of a Pneumatic \
         Vibratory Wrist for Robotic Assembly</i>: two axes, each a PI controller (eq. 1), a \
         PWM modulator (eqs. 2-3), two 3-way solenoid valves with opening and closing \
         delays, flow-control orifices (eq. 8), two adiabatic chambers (eq. 7) and a piston \
         with viscous, Coulomb and stiction friction (eq. 9, Fig. 4). By default \
         (<code>solver</code> = 0) it is integrated by an event-accurate Dormand-Prince 5(4) \
         with relative tolerance <code>tolerance</code> that steps exactly to every PWM \
         comparator crossing, valve transition, stick/slip change and end stop; \
         communication points are output points of that one integration. \
         <code>solver</code> = 1 selects the paper's fixed-step RK4 with step \
         <code>step_size</code>. SI units; pressures absolute; x = 0 is mid-stroke. Inputs \
         are held over a communication step (FMI 2.0: extrapolated with the input \
         derivatives when the importer sets them). For model exchange the master integrates \
         the continuous states (the <code>state.</code> variables, their <code>der(...)</code> \
         derivatives) and locates the events of the <code>indicator.</code> variables (the \
         comparator, stick/slip and friction-branch switches, end stops); the valve \
         transitions tau_on / tau_off after a command and the carrier's corners are time \
         events. Warnings and errors always reach the \
         importer's logger, naming the call and the variable; the <code>logEvents</code> \
         messages only when logging is on.</p>\n<h2>Variables</h2>\n<table><tr><th>name</th>\
         <th>value reference</th><th>causality</th><th>variability</th><th>type</th>\
         <th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>\n",
    );
    for v in variables::table() {
        let start = match v.causality() {
            Causality::Parameter => v.parameter(configuration).map(|x| format!("{x:e}")),
            Causality::Input => v.start().map(|x| format!("{x:e}")),
            Causality::Output | Causality::Local => None,
        };
        let bound = |x: f64| {
            if x.is_finite() {
                format!("{x:e}")
            } else {
                String::new()
            }
        };
        html.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{:?}</td>\
             <td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.value_reference,
            v.causality(),
            v.variability,
            v.kind,
            v.unit,
            start.unwrap_or_default(),
            bound(v.min),
            bound(v.max),
            escape(v.description)
        ));
    }
    html.push_str(
        "</table>\n<h2>Parameters: sources and assumptions</h2>\n<p>From the documentation \
         of the parameters in the source (<code>src/model/params.rs</code>):</p>\n<ul>\n",
    );
    for note in parameter_notes(root)? {
        html.push_str(&format!("<li>{}</li>\n", escape(&note)));
    }
    html.push_str("</ul>\n</body></html>\n");
    Ok(html)
}

/// The doc comments of the fields of `src/model/params.rs`, each joined with the field name.
fn parameter_notes(root: &Path) -> Result<Vec<String>, ToolError> {
    let path = root.join("src/model/params.rs");
    let source = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut notes = Vec::new();
    let mut comment = Vec::new();
    for line in source.lines().map(str::trim) {
        if let Some(text) = line.strip_prefix("///") {
            comment.push(text.trim().to_string());
            continue;
        }
        if let Some(field) = line
            .strip_prefix("pub ")
            .and_then(|rest| rest.split_once(':'))
            .map(|(name, _)| name)
            .filter(|name| !name.contains(' ') && !comment.is_empty())
        {
            notes.push(format!("{field}: {}", comment.join(" ")));
        }
        comment.clear();
    }
    Ok(notes)
}
