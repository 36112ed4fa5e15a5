//! Task runner of the project (the "xtask" pattern): the README's two commands.
//!
//! - `cargo run --release -p build-tools -- all`: builds the FMUs and runs the demo studies
//!   into `out/`.
//! - `cargo run --release -p build-tools -- test`: every test: Rust (unit, integration, doc),
//!   then the Python tests against the built FMUs in a local venv it makes itself.
//! - `cargo run --release -p build-tools -- fmu [--config RIG.toml] [--out DIR]`: the two
//!   FMUs only (default `out/`).
//! - `cargo run --release -p build-tools -- ssp [--arm ARM.fmu] [--calibrated RIG.toml]
//!   [--out DIR]`: the FMUs and the SSP package of the wrist on an arm (system.rs).

use std::path::{Path, PathBuf};
use std::process::Command;

use clap::{Parser, Subcommand};

mod fmu;
mod system;

#[derive(Parser)]
#[command(about = "Builds, demos and tests vibratory-wrist")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Build the FMUs, the SSP package of the wrist on the robot arm and run the demo studies
    /// (Fig. 6 and Fig. 7) into `out/`.
    All,
    /// Run every test: cargo test, then the Python tests (fmpy, ...) in `target/venv`.
    Test,
    /// Rewrite the committed model descriptions modelDescription/fmi{2,3}/modelDescription.xml
    /// from the variable table (a test fails while they differ).
    ModelDescriptions,
    /// Build VibratoryWrist-fmi2.fmu and VibratoryWrist-fmi3.fmu.
    Fmu {
        /// Rig settings (TOML, docs/formats.md section 2) baked into the FMUs' start values.
        #[arg(long, value_name = "RIG.toml")]
        config: Option<PathBuf>,
        /// Folder for the .fmu files.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
    },
    /// Build the FMUs and `WristOnArm.ssp`: the wrist's FMI 2.0 FMU on an arm as an SSP 1.0
    /// system (docs/system.md).
    Ssp {
        /// The arm, an FMI 2.0 co-simulation FMU with the outputs x.ref, y.ref (m) and
        /// x.load, y.load (N); default: the robot arm of examples/robot_arm (pythonfmu).
        #[arg(long, value_name = "ARM.fmu")]
        arm: Option<PathBuf>,
        /// Rig settings of the Calibrated.ssd variant (e.g. `wrist identify --calibrated`
        /// output); default: identified from a record the build simulates.
        #[arg(long, value_name = "RIG.toml")]
        calibrated: Option<PathBuf>,
        /// Folder for the FMUs and the package.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
    },
}

fn main() -> std::process::ExitCode {
    let root = workspace_root();
    let result = match Cli::parse().task {
        Task::All => all(&root),
        Task::Test => test(&root),
        Task::ModelDescriptions => fmu::write_model_descriptions(&root),
        Task::Fmu { config, out } => {
            let cwd = std::env::current_dir().unwrap_or_else(|_| root.clone());
            fmu::build(
                &root,
                config.map(|c| cwd.join(c)).as_deref(),
                &cwd.join(out),
            )
            .map(|_| ())
        }
        Task::Ssp {
            arm,
            calibrated,
            out,
        } => {
            let cwd = std::env::current_dir().unwrap_or_else(|_| root.clone());
            let out = cwd.join(out);
            fmu::build(&root, None, &out).and_then(|_| {
                system::build(
                    &root,
                    &out,
                    arm.map(|a| cwd.join(a)).as_deref(),
                    calibrated.map(|c| cwd.join(c)).as_deref(),
                )
                .map(|_| ())
            })
        }
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("build-tools: {message}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("build-tools sits in the workspace root")
        .to_path_buf()
}

/// Runs a command in `dir`, failing with its description when it does not succeed.
pub(crate) fn run(dir: &Path, program: &str, args: &[&str]) -> Result<(), String> {
    eprintln!("build-tools: {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .current_dir(dir)
        .status()
        .map_err(|e| format!("cannot start {program}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

fn wrist(root: &Path) -> PathBuf {
    root.join("target/release/wrist")
}

fn all(root: &Path) -> Result<(), String> {
    run(root, "cargo", &["build", "--release", "--bin", "wrist"])?;
    let out = root.join("out");
    fmu::build(root, None, &out)?;
    system::build(root, &out, None, None)?;
    let wrist = wrist(root);
    let wrist = wrist.to_str().expect("utf-8 path");
    run(root, wrist, &["sweep", "--output-dir", "out"])?;
    run(root, wrist, &["phase", "--output-dir", "out"])?;
    identify_friction_rig(root, wrist)?;
    eprintln!("build-tools: results in {}", out.display());
    Ok(())
}

/// `wrist identify` on the real friction-rig data of both seal types (tests/data/
/// zillen-friction, CC0) into out/identify/<seal>/: report and plots.
fn identify_friction_rig(root: &Path, wrist: &str) -> Result<(), String> {
    for seal in ["NAPN", "O-ring"] {
        let dir = format!("out/identify/{seal}");
        std::fs::create_dir_all(root.join(&dir)).map_err(|e| format!("{dir}: {e}"))?;
        let files: Vec<String> = [1, 3, 5, 7]
            .iter()
            .map(|bar| format!("tests/data/zillen-friction/{seal}_{bar}bar.csv"))
            .collect();
        let report = format!("{dir}/report.json");
        let mut args = vec!["identify", "--friction-rig"];
        args.extend(files.iter().map(String::as_str));
        args.extend(["--bore", "0.025", "--report", &report, "--plots", &dir]);
        run(root, wrist, &args)?;
    }
    Ok(())
}

fn test(root: &Path) -> Result<(), String> {
    let mut tally = Tally::default();
    let rust = run_counting(
        root,
        "cargo",
        &["test", "--release", "--workspace"],
        &mut tally,
    );
    // The Python tests step the FMUs and the SSP package of target/fmu, built by the code
    // the main job builds out/ with.
    let fmu_dir = root.join("target/fmu");
    let python = rust
        .and_then(|()| fmu::build(root, None, &fmu_dir))
        .and_then(|_fmus| python_tests(root, &fmu_dir, &mut tally));
    // One closing line over every runner, so a reader (or CI) sees the whole count.
    println!(
        "all tests: {} passed, {} failed",
        tally.passed, tally.failed
    );
    python
}

/// Tests counted over several runners, from their summary lines.
#[derive(Default)]
struct Tally {
    passed: u64,
    failed: u64,
}

impl Tally {
    /// Counts a cargo (`test result: ok. 7 passed; 0 failed; ...`) or pytest
    /// (`== 5 passed, 1 failed in 2.0s ==`) summary line.
    fn count(&mut self, line: &str) {
        // cargo: `test result: ...`; pytest: `== 5 passed, 1 failed in 2.0s ==`, or without
        // the rules under -q.
        let pytest = line.contains(" in ")
            && (line.contains(" passed") || line.contains(" failed") || line.contains(" error"))
            && !line.starts_with("test ");
        let is_summary = line.starts_with("test result:") || pytest;
        if !is_summary {
            return;
        }
        let words: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || c == ';' || c == ',')
            .filter(|w| !w.is_empty())
            .collect();
        for pair in words.windows(2) {
            let Ok(n) = pair[0].parse::<u64>() else {
                continue;
            };
            match pair[1] {
                "passed" => self.passed += n,
                "failed" | "error" | "errors" => self.failed += n,
                _ => {}
            }
        }
    }
}

/// Like `run`, echoing the command's standard output and counting its test summaries.
fn run_counting(dir: &Path, program: &str, args: &[&str], tally: &mut Tally) -> Result<(), String> {
    use std::io::{BufRead, BufReader};
    eprintln!("build-tools: {program} {}", args.join(" "));
    let mut child = Command::new(program)
        .args(args)
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {program}: {e}"))?;
    let stdout = child.stdout.take().expect("piped stdout");
    for line in BufReader::new(stdout).lines() {
        let line = line.map_err(|e| format!("reading {program}'s output: {e}"))?;
        println!("{line}");
        tally.count(&line);
    }
    let status = child
        .wait()
        .map_err(|e| format!("waiting for {program}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

/// The Python tests (tests/python) in the venv, after the SSP package of `fmu_dir`
/// (`system::build`).
fn python_tests(root: &Path, fmu_dir: &Path, tally: &mut Tally) -> Result<(), String> {
    let venv = venv(root)?;
    system::build(root, fmu_dir, None, None)?;
    let python = venv.join("bin/python");
    let python = python.to_str().expect("utf-8 path");
    run_counting(root, python, &["-m", "pytest", "-q", "tests/python"], tally)
}

/// The venv `target/venv` with tests/python/requirements.txt installed (the Python tests,
/// and pythonfmu, which makes the robot-arm FMU), made here when missing; pip runs once per
/// build-tools run.
pub(crate) fn venv(root: &Path) -> Result<PathBuf, String> {
    static READY: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    if let Some(venv) = READY.get() {
        return Ok(venv.clone());
    }
    let venv = root.join("target/venv");
    if !venv.join("bin/python").exists() {
        run(
            root,
            "python3",
            &["-m", "venv", venv.to_str().expect("utf-8 path")],
        )?;
    }
    let python = venv.join("bin/python");
    let python = python.to_str().expect("utf-8 path");
    run(
        root,
        python,
        &[
            "-m",
            "pip",
            "install",
            "--quiet",
            "-r",
            "tests/python/requirements.txt",
        ],
    )?;
    Ok(READY.get_or_init(|| venv).clone())
}
