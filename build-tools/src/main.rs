//! Task runner of the project (the "xtask" pattern): the README's two commands.
//!
//! - `cargo run --release -p build-tools -- all`: builds the FMUs and their FMI cross-check
//!   package and runs the demo studies into `out/`.
//! - `cargo run --release -p build-tools -- test`: every test: Rust (unit, integration, doc),
//!   then the Python tests against the built FMUs in a local venv it makes itself.
//! - `cargo run --release -p build-tools -- fmu [--config RIG.toml] [--out DIR]`: the two
//!   FMUs only (default `out/`).
//! - `cargo run --release -p build-tools -- ssp [--arm ARM.fmu] [--calibrated RIG.toml]
//!   [--out DIR]`: the FMUs and the SSP package of the wrist on an arm (system.rs).
//! - `cargo run --release -p build-tools -- memcheck`: the FMUs' C-API walks and the fuzzer
//!   under valgrind memcheck (CI runs it after the tests).
//! - `cargo run --release -p build-tools -- survey [--cases N] [--seed S] [--out DIR]`:
//!   `wrist identify` on randomly drawn generator records, scored per class (survey.rs).
//! - `cargo run --release -p build-tools -- cross-check [--out DIR]`: the FMI cross-check
//!   package only (default `out/cross-check`).
//! - `cargo run --release -p build-tools -- speed [--duration 100] [--output-interval 0.1]
//!   [--rounds 5]`: whole-process wall time of the plain C reference of the paper's RK4
//!   (benches/c_reference/wrist_rk4.c) against `wrist simulate` with RK4 at 0.2 ms and with
//!   the event solver, best of interleaved rounds: a Markdown table, and `out/speed.csv`;
//!   then both FMUs through fmpy (benches/fmu_speed.py, `out/fmu_speed-fmi*.csv`) (speed.rs).

use build_tools::error::{fail, ToolError};
use std::path::{Path, PathBuf};
use std::process::Command;

use clap::{Parser, Subcommand};

mod cross_check;
mod speed;
mod system;

use build_tools::commands::{run, run_with_env};
use build_tools::fmu;

#[derive(Parser)]
#[command(about = "Builds, demos and tests vibratory-wrist")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Build the FMUs, their FMI cross-check package (`out/cross-check`) and the SSP package
    /// of the wrist on the robot arm, and run the demo studies (Fig. 6 and Fig. 7) into `out/`.
    All,
    /// Run every test: cargo test, then the Python tests (fmpy, ...) in `target/venv`.
    Test {
        /// Only the Python tests (tests/python), against freshly built FMUs.
        #[arg(long)]
        python_only: bool,
    },
    /// Run the FMUs' C-API walks (every function in every state, tests/fmu/fmi2_c_api/ and
    /// tests/fmu/fmi3_c_api.rs) and the call-sequence fuzzer (tests/robustness/, fewer
    /// sequences) under valgrind memcheck;
    /// any memcheck error fails the run. CI runs it after the tests.
    Memcheck,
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
    /// Write the FMI cross-check package: `fmus/<2.0|3.0>/cs/linux64/...` with each FMU, its
    /// inputs, reference result and options (the FMUs are built into `target/fmu`).
    CrossCheck {
        /// Folder for the `fmus` tree.
        #[arg(long, value_name = "DIR", default_value = "out/cross-check")]
        out: PathBuf,
    },
    /// `wrist identify` on generator records drawn at random (effect, strength, a setting
    /// off, carrier, axes, pressures, length), scored right / partial / missed / wrong per
    /// class: prints the table per class, writes `survey.csv` and `confusion.png` into --out
    /// (docs/identification.md).
    Survey {
        /// Number of records.
        #[arg(long, default_value_t = 200)]
        cases: usize,
        /// Seed of the draws: record k of a seed is the same whatever --cases.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Index of the first record (to redo one record of a survey: --first K --cases 1).
        #[arg(long, default_value_t = 0)]
        first: usize,
        /// Folder for the records, their reports and the results.
        #[arg(long, value_name = "DIR", default_value = "out/survey")]
        out: PathBuf,
    },
    /// Time whole processes: the plain C reference of the paper's RK4 at 0.2 ms
    /// (benches/c_reference/wrist_rk4.c, built with `cc -O2`), `wrist simulate --solver rk4
    /// --step 0.2e-3` and `wrist simulate` (event solver), interleaved over the rounds; prints
    /// the best wall time of each as a Markdown table and writes it to `out/speed.csv`; then
    /// both co-simulation FMUs through fmpy, event solver against RK4 (benches/fmu_speed.py,
    /// `out/fmu_speed-fmi2.csv`, `out/fmu_speed-fmi3.csv`).
    Speed {
        /// Simulated time of each run, s.
        #[arg(long, default_value_t = 100.0)]
        duration: f64,
        /// Interval between output rows, s.
        #[arg(long, default_value_t = 0.1)]
        output_interval: f64,
        /// Rounds over the three programs; the best time of each stands.
        #[arg(long, default_value_t = 5)]
        rounds: usize,
    },
}

fn main() -> std::process::ExitCode {
    let root = workspace_root();
    // Paths given on the command line are relative to where it was typed.
    let cwd = std::env::current_dir().unwrap_or_else(|_| root.clone());
    let result = match Cli::parse().task {
        Task::All => all(&root),
        Task::Test { python_only } => test(&root, python_only),
        Task::Memcheck => memcheck(&root),
        Task::ModelDescriptions => fmu::write_model_descriptions(&root),
        Task::Fmu { config, out } => fmu::build(
            &root,
            config.map(|c| cwd.join(c)).as_deref(),
            &cwd.join(out),
        )
        .map(|_| ()),
        Task::Survey {
            cases,
            seed,
            first,
            out,
        } => build_tools::survey::run(seed, first, cases, &cwd.join(out)).map(|_| ()),
        Task::Speed {
            duration,
            output_interval,
            rounds,
        } => speed::run_speed(&root, duration, output_interval, rounds),
        Task::CrossCheck { out } => fmu::build(&root, None, &root.join("target/fmu"))
            .and_then(|fmus| cross_check::write(&fmus, &cwd.join(out)))
            .map(|_| ()),
        Task::Ssp {
            arm,
            calibrated,
            out,
        } => {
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

/// `cargo build --release` of `target` (`--bin wrist`) with the packages of `cargo run -p
/// build-tools` selected, so that every build resolves the same features and shares one
/// build of the library (another selection rebuilds it, about a minute).
pub(crate) fn cargo_build(root: &Path, target: &[&str]) -> Result<(), ToolError> {
    let mut args = vec![
        "build",
        "--release",
        "-p",
        "vibratory-wrist",
        "-p",
        "build-tools",
    ];
    args.extend(target);
    run(root, "cargo", &args)
}

fn wrist(root: &Path) -> PathBuf {
    root.join("target/release/wrist")
}

fn all(root: &Path) -> Result<(), ToolError> {
    cargo_build(root, &["--bin", "wrist"])?;
    let out = root.join("out");
    let fmus = fmu::build(root, None, &out)?;
    cross_check::write(&fmus, &out.join("cross-check"))?;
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
fn identify_friction_rig(root: &Path, wrist: &str) -> Result<(), ToolError> {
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

fn test(root: &Path, python_only: bool) -> Result<(), ToolError> {
    let mut tally = Tally::default();
    let rust = if python_only {
        Ok(())
    } else {
        run_counting(
            root,
            "cargo",
            &["test", "--release", "--workspace", "--no-fail-fast"],
            &mut tally,
        )
    };
    // The Python tests step the FMUs and the SSP package of target/fmu, built by the code
    // the main job builds out/ with, and check their cross-check package target/cross-check.
    let fmu_dir = root.join("target/fmu");
    let python = rust
        .and_then(|()| fmu::build(root, None, &fmu_dir))
        .and_then(|fmus| cross_check::write(&fmus, &root.join("target/cross-check")))
        .and_then(|_folders| python_tests(root, &fmu_dir, &mut tally));
    // One closing line over every runner, so a reader (or CI) sees the whole count.
    println!(
        "all tests: {} passed, {} failed",
        tally.passed, tally.failed
    );
    python
}

/// Sequences per FMI version the fuzzer runs under valgrind (20 000 natively).
const MEMCHECK_FUZZ_SEQUENCES: &str = "1000";

/// The test binaries memcheck runs, each with its test-name filter.
const MEMCHECK_TESTS: [(&str, &str); 5] = [
    (
        "fmu",
        "fmi2_c_api::co_simulation::every_function_in_every_state",
    ),
    ("fmu", "fmi3_c_api::every_function_in_every_state"),
    (
        "fmu",
        "fmi2_c_api::model_exchange::every_function_in_every_model_exchange_state",
    ),
    (
        "fmu",
        "fmi3_c_api::every_function_in_every_model_exchange_state",
    ),
    ("robustness", "random_fmi2_and_fmi3_call_sequences"),
];

/// The C-API walks and the fuzzer under valgrind memcheck (`--error-exitcode`: an invalid
/// read or write, a use of uninitialised memory or a bad free fails the test binary). Leaks
/// are left to the resident-set tests of tests/robustness/: the harness leaks on purpose
/// (callbacks of refused instantiations). The FMUs are built first and handed to the tests
/// (`WRIST_TEST_FMUS`), and the test binaries run directly: no cargo inside valgrind, and
/// the library is built once for the FMUs and once for the tests.
fn memcheck(root: &Path) -> Result<(), ToolError> {
    let start = std::time::Instant::now();
    let fmus = root.join("target/fmu-memcheck");
    fmu::build(root, None, &fmus)?;
    // The test command's package selection (`--workspace`): with another one cargo unifies
    // other features and builds the library and these tests again.
    let mut args = vec![
        "test",
        "--release",
        "--workspace",
        "--no-run",
        "--message-format=json",
    ];
    for (k, (test, _)) in MEMCHECK_TESTS.iter().enumerate() {
        if MEMCHECK_TESTS[..k].iter().all(|(t, _)| t != test) {
            args.extend(["--test", test]);
        }
    }
    eprintln!("build-tools: cargo {}", args.join(" "));
    let built = Command::new("cargo")
        .args(&args)
        .current_dir(root)
        .stderr(std::process::Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot start cargo: {e}"))?;
    if !built.status.success() {
        return fail(format!(
            "`cargo {}` failed ({})",
            args.join(" "),
            built.status
        ));
    }
    let messages = String::from_utf8_lossy(&built.stdout);
    let built_at = std::time::Instant::now();
    let fmus = fmus.to_str().expect("utf-8 path");
    for (test, filter) in MEMCHECK_TESTS {
        let executable = test_executable(&messages, test)
            .ok_or_else(|| format!("cargo did not report the test binary {test}"))?;
        run_with_env(
            root,
            "valgrind",
            &[
                "--error-exitcode=97",
                "--quiet",
                "--leak-check=no",
                &executable,
                filter,
                "--test-threads=1",
            ],
            &[
                ("WRIST_TEST_FMUS", fmus),
                ("WRIST_FUZZ_SEQUENCES", MEMCHECK_FUZZ_SEQUENCES),
                ("WRIST_MEMCHECK", "1"),
            ],
        )?;
    }
    eprintln!(
        "build-tools: memcheck: no errors ({:.0} s in all, {:.0} s under valgrind)",
        start.elapsed().as_secs_f64(),
        built_at.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The path of integration test `name`'s binary in cargo's JSON messages.
fn test_executable(messages: &str, name: &str) -> Option<String> {
    let target = format!("\"name\":\"{name}\"");
    let line = messages.lines().find(|l| {
        l.contains("\"reason\":\"compiler-artifact\"")
            && l.contains("\"kind\":[\"test\"]")
            && l.contains(&target)
    })?;
    let at = line.find("\"executable\":\"")? + "\"executable\":\"".len();
    let end = line[at..].find('"')?;
    Some(line[at..at + end].to_string())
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
fn run_counting(
    dir: &Path,
    program: &str,
    args: &[&str],
    tally: &mut Tally,
) -> Result<(), ToolError> {
    use std::io::{BufRead, BufReader};
    eprintln!("build-tools: {program} {}", args.join(" "));
    let mut child = Command::new(program)
        .args(args)
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .map_err(|source| ToolError::NotStarted {
            program: program.to_string(),
            source,
        })?;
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
        Err(ToolError::failed(program, args, status))
    }
}

/// The Python tests (tests/python) in the venv, after the SSP package of `fmu_dir`
/// (`system::build`).
fn python_tests(root: &Path, fmu_dir: &Path, tally: &mut Tally) -> Result<(), ToolError> {
    let venv = venv(root)?;
    system::build(root, fmu_dir, None, None)?;
    let python = venv.join("bin/python");
    let python = python.to_str().expect("utf-8 path");
    run_counting(root, python, &["-m", "pytest", "-q", "tests/python"], tally)
}

/// The venv `target/venv` with tests/python/requirements.txt installed (the Python tests,
/// and pythonfmu, which makes the robot-arm FMU), made here when missing; pip runs once per
/// build-tools run.
pub(crate) fn venv(root: &Path) -> Result<PathBuf, ToolError> {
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
