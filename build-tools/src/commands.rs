//! Running the commands build-tools drives: a program in a folder, and the FMUs' library
//! built by cargo.

use crate::error::ToolError;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs a command in `dir`, failing with its description when it does not succeed.
pub fn run(dir: &Path, program: &str, args: &[&str]) -> Result<(), ToolError> {
    run_with_env(dir, program, args, &[])
}

/// Runs a command in `dir` with extra environment variables, failing with its description
/// when it does not succeed.
pub fn run_with_env(
    dir: &Path,
    program: &str,
    args: &[&str],
    env: &[(&str, &str)],
) -> Result<(), ToolError> {
    eprintln!("build-tools: {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .envs(env.iter().copied())
        .current_dir(dir)
        .status()
        .map_err(|source| ToolError::NotStarted {
            program: program.to_string(),
            source,
        })?;
    if status.success() {
        Ok(())
    } else {
        Err(ToolError::failed(program, args, status))
    }
}

/// Where [`cargo_build_fmu_library`] builds: a target folder of its own, because a cdylib's
/// file carries no hash of its features, so a build with them and one without would write
/// the same `libvibratory_wrist.so`, and cargo, finding the other build's newer file,
/// would take its own for fresh.
pub const FMU_TARGET: &str = "target/fmu-library";

/// `cargo build --release` of the FMUs' library alone, without the default feature `cli`:
/// the cdylib compiles neither clap, indicatif nor plotters and its font libraries.
/// Returns the library's path.
pub fn cargo_build_fmu_library(root: &Path) -> Result<PathBuf, ToolError> {
    run(
        root,
        "cargo",
        &[
            "build",
            "--release",
            "-p",
            "vibratory-wrist",
            "--lib",
            "--no-default-features",
            "--target-dir",
            FMU_TARGET,
        ],
    )?;
    Ok(root.join(FMU_TARGET).join("release/libvibratory_wrist.so"))
}
