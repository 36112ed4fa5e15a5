//! The committed model descriptions are what the generator writes from the variable table,
//! and they say what the standards require of them.

use vibratory_wrist::fmi::model_description;
use vibratory_wrist::simulation::Configuration;
use vibratory_wrist::variables::{self, Causality};

fn committed(version: &str) -> String {
    let path = format!(
        "{}/modelDescription/{version}/modelDescription.xml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn committed_model_descriptions_are_the_generated_ones() {
    let defaults = Configuration::default();
    for (version, generated) in [
        ("fmi2", model_description::fmi2(&defaults).unwrap()),
        ("fmi3", model_description::fmi3(&defaults).unwrap()),
    ] {
        assert!(
            committed(version) == generated,
            "modelDescription/{version}/modelDescription.xml is stale: run \
             `cargo run --release -p build-tools -- model-descriptions` and commit it"
        );
    }
}

#[test]
fn every_variable_of_the_table_is_declared_with_its_value_reference() {
    for version in ["fmi2", "fmi3"] {
        let xml = committed(version);
        for v in variables::table() {
            let declaration = format!(
                "name=\"{}\" valueReference=\"{}\"",
                v.name, v.value_reference
            );
            assert!(xml.contains(&declaration), "{version}: {declaration}");
        }
        assert!(xml.contains(model_description::guid()));
    }
}

/// The continuous states of model exchange: one per component of the wrist's state
/// vector, each with one derivative variable naming it.
fn states() -> usize {
    vibratory_wrist::model::wrist::STATES
}

#[test]
fn fmi2_lists_outputs_derivatives_and_initial_unknowns_by_index() {
    let xml = committed("fmi2");
    let structure = &xml[xml.find("<ModelStructure>").unwrap()..];
    let section = |name: &str| {
        let start = structure.find(&format!("<{name}>")).unwrap();
        let end = structure.find(&format!("</{name}>")).unwrap();
        structure[start..end].matches("<Unknown index=").count()
    };
    let outputs = variables::of_causality(Causality::Output).count();
    assert_eq!(section("Outputs"), outputs);
    assert_eq!(section("Derivatives"), states());
    // Outputs, states and derivatives are all calculated at initialization.
    assert_eq!(section("InitialUnknowns"), outputs + 2 * states());
    assert_eq!(xml.matches(" derivative=\"").count(), states());
    assert!(xml.contains("numberOfEventIndicators=\"8\""), "4 per axis");
    // Each derivative names (by 1-based index) a state variable of the same name.
    let table = variables::table();
    for v in table.iter().filter(|v| v.name.starts_with("der(")) {
        let declaration = &xml[xml.find(&format!("name=\"{}\"", v.name)).unwrap()..];
        let at = declaration.find("derivative=\"").unwrap();
        let index: usize = declaration[at..]
            .split('"')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap();
        let state = &table[index - 1];
        assert_eq!(format!("der({})", state.name), v.name);
    }
    // Element order required by fmi2ModelDescription.xsd.
    let order = [
        "<ModelExchange",
        "<CoSimulation",
        "<UnitDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<Derivatives>",
        "<InitialUnknowns>",
    ];
    let positions: Vec<usize> = order.iter().map(|e| xml.find(e).unwrap()).collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}");
}

#[test]
fn fmi3_declares_the_independent_time_and_the_capabilities() {
    let xml = committed("fmi3");
    assert!(xml.contains("causality=\"independent\""));
    // Model exchange before co-simulation (fmi3ModelDescription.xsd), and the ModelStructure
    // of model exchange: a derivative per state, the event indicators, in the XSD's order.
    assert!(xml.find("<ModelExchange").unwrap() < xml.find("<CoSimulation").unwrap());
    assert_eq!(xml.matches("<ContinuousStateDerivative ").count(), states());
    assert_eq!(xml.matches("<EventIndicator ").count(), 8);
    let last_output = xml.rfind("<Output ").unwrap();
    let first_derivative = xml.find("<ContinuousStateDerivative ").unwrap();
    let first_initial = xml.find("<InitialUnknown ").unwrap();
    let first_indicator = xml.find("<EventIndicator ").unwrap();
    assert!(last_output < first_derivative && first_derivative < first_initial);
    assert!(xml.rfind("<InitialUnknown ").unwrap() < first_indicator);
    for flag in [
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canGetAndSetFMUState=\"true\"",
        "canSerializeFMUState=\"true\"",
        "hasEventMode=\"false\"",
        "needsCompletedIntegratorStep=\"false\"",
    ] {
        assert!(xml.contains(flag), "{flag}");
    }
    for category in [
        "logEvents",
        "logStatusWarning",
        "logStatusError",
        "logStatusFatal",
        "logAll",
    ] {
        assert!(xml.contains(&format!("<Category name=\"{category}\"")));
    }
}

/// The dependency tree of the library with and without the default feature `cli`
/// (`cargo tree`, normal and build edges): the crates the FMU's cdylib compiles.
fn library_dependencies(features: &[&str]) -> String {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "tree",
            "-p",
            "vibratory-wrist",
            "--edges",
            "normal,build",
            "--prefix",
            "none",
        ])
        .args(features)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn the_fmu_library_compiles_no_command_line_plotting_or_font_crate() {
    let crates = |tree: &str, name: &str| tree.lines().any(|l| l.starts_with(&format!("{name} ")));
    let fmu = library_dependencies(&["--no-default-features"]);
    let command = library_dependencies(&[]);
    for name in [
        "clap",
        "indicatif",
        "plotters",
        "font-kit",
        "yeslogic-fontconfig-sys",
    ] {
        assert!(!crates(&fmu, name), "the FMU's library depends on {name}");
        assert!(
            crates(&command, name),
            "the command does not depend on {name}"
        );
    }
}
