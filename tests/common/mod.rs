//! Helpers shared by the integration tests: the synthetic rig-data generator, and the FMUs
//! built once per test binary with the project's own packager (`build_tools::fmu`), so
//! `cargo test` alone works on a clean checkout.

#![allow(dead_code)]

pub mod fmi2;
pub mod fmi3;
pub mod loaded;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// A new empty scratch directory `<temp>/<kind>-<name>-<random>`, kept after the test so
/// that a failing test's files can be read.
pub fn scratch(kind: &str, name: &str) -> PathBuf {
    tempfile::Builder::new()
        .prefix(&format!("{kind}-{name}-"))
        .tempdir()
        .expect("a scratch directory")
        .keep()
}

/// The names of the effects a report's `effects` list holds, in order.
pub fn effect_names(report: &serde_json::Value) -> Vec<&str> {
    report["effects"]
        .as_array()
        .expect("an effects list")
        .iter()
        .map(|e| e["effect"].as_str().expect("an effect name"))
        .collect()
}

/// Runs the built `wrist` command with `args`.
pub fn wrist(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wrist"))
        .args(args)
        .output()
        .expect("runs")
}

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Paths of `VibratoryWrist-fmi2.fmu` and `VibratoryWrist-fmi3.fmu`, built into
/// `target/fmu-tests/<name>` (one folder per test binary: they run in parallel).
/// With `WRIST_TEST_FMUS=DIR` (set by `build-tools memcheck`, which runs the tests under
/// valgrind) the FMUs already built in DIR.
pub fn fmus(name: &str) -> (PathBuf, PathBuf) {
    static BUILT: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    BUILT
        .get_or_init(|| match std::env::var_os("WRIST_TEST_FMUS") {
            Some(dir) => {
                let dir = PathBuf::from(dir);
                (
                    dir.join("VibratoryWrist-fmi2.fmu"),
                    dir.join("VibratoryWrist-fmi3.fmu"),
                )
            }
            None => build(name, None),
        })
        .clone()
}

/// Builds the FMUs into `target/fmu-tests/<name>` with the project's packager (the
/// library of `build-tools fmu`), with rig settings baked in when given.
pub fn build(name: &str, config: Option<&Path>) -> (PathBuf, PathBuf) {
    let out = root().join("target/fmu-tests").join(name);
    if let Err(e) = build_tools::fmu::build(root(), config, &out) {
        panic!("build-tools fmu failed: {e}");
    }
    (
        out.join("VibratoryWrist-fmi2.fmu"),
        out.join("VibratoryWrist-fmi3.fmu"),
    )
}

/// Unzips `fmu` into a fresh temporary folder.
pub fn unzip(fmu: &Path) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temporary folder");
    fmi_rs::zip::extract_zip_archive(fmu, &dir).expect("the FMU is a zip archive");
    dir
}
