//! `build-tools speed`: whole-process speed of the wrist against a plain C reference.
//!
//! Three programs simulate the Fig. 7 case (default rig, references 0, no load) for the
//! same simulated time and write their outputs at the same interval to a CSV file:
//!
//! - the plain C reference `benches/c_reference/wrist_rk4.c` (the paper's RK4 at 0.2 ms,
//!   `cc -O2`, libm only; tests/model/c_reference.rs checks that it computes what the
//!   library computes);
//! - `wrist simulate --solver rk4 --step 0.2e-3`: the library's path of the same scheme;
//! - `wrist simulate` with the event solver at its default tolerance.
//!
//! Each is timed as a whole process (start-up, simulation, output file), the rows run
//! interleaved over the rounds so that a busy machine slows them alike, and the best wall
//! time of each row stands (the least disturbed run). The table is printed as Markdown and
//! written to `out/speed.csv`; then the same for both FMUs through fmpy
//! (benches/fmu_speed.py). The outputs are not compared here: the vibration amplifies
//! rounding differences about threefold per simulated second, so over the default 100 s
//! the C and the Rust RK4 part by as much as RK4 errs; tests/model/c_reference.rs compares
//! them over 2 s, where they agree to rounding.

use build_tools::commands::run;
use build_tools::error::{fail, ToolError};
use std::fmt::Write as _;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The paper's RK4 step, s (section 3), of the C reference and of `wrist simulate --solver
/// rk4`.
const STEP: &str = "0.2e-3";
/// The C reference's source, and where it is built (relative to the workspace root).
const C_SOURCE: &str = "benches/c_reference/wrist_rk4.c";
const C_EXECUTABLE: &str = "target/c_reference/wrist_rk4";
/// Where the timed runs write their outputs (overwritten by every run).
const SCRATCH: &str = "target/speed";

/// One row of the table: a program with its arguments, writing its output to `output`
/// (through its standard output when `to_stdout`, as the C reference prints its CSV).
struct Row {
    name: &'static str,
    program: String,
    args: Vec<String>,
    output: PathBuf,
    to_stdout: bool,
}

impl Row {
    /// Runs the row's program once; returns its wall time.
    fn time(&self, root: &Path) -> Result<Duration, ToolError> {
        let stdout = if self.to_stdout {
            let file = File::create(&self.output)
                .map_err(|e| format!("{}: {e}", self.output.display()))?;
            Stdio::from(file)
        } else {
            Stdio::null()
        };
        let start = Instant::now();
        let child = Command::new(&self.program)
            .args(&self.args)
            .current_dir(root)
            .stdout(stdout)
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|source| ToolError::NotStarted {
                program: self.program.clone(),
                source,
            })?;
        let finished = child
            .wait_with_output()
            .map_err(|e| format!("waiting for {}: {e}", self.program))?;
        let wall = start.elapsed();
        if !finished.status.success() {
            eprint!("{}", String::from_utf8_lossy(&finished.stderr));
            let args: Vec<&str> = self.args.iter().map(String::as_str).collect();
            return Err(ToolError::failed(&self.program, &args, finished.status));
        }
        Ok(wall)
    }
}

/// Builds `wrist` and the C reference, times the three rows over `rounds` interleaved
/// rounds, prints the table and writes `out/speed.csv`.
pub fn run_speed(
    root: &Path,
    duration: f64,
    output_interval: f64,
    rounds: usize,
) -> Result<(), ToolError> {
    if !(duration > 0.0 && duration.is_finite()) {
        return fail(format!(
            "--duration must be a positive number of seconds, got {duration}"
        ));
    }
    if !(output_interval > 0.0 && output_interval <= duration) {
        return fail(format!(
            "--output-interval must be positive and at most --duration ({duration} s), got \
             {output_interval}"
        ));
    }
    if rounds == 0 {
        return fail("--rounds must be at least 1".to_string());
    }
    crate::cargo_build(root, &["--bin", "wrist"])?;
    let executable = root.join(C_EXECUTABLE);
    let scratch = root.join(SCRATCH);
    for dir in [executable.parent().expect("a folder"), scratch.as_path()] {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    run(root, "cc", &["-O2", "-o", C_EXECUTABLE, C_SOURCE, "-lm"])?;

    let rows = rows(root, &executable, &scratch, duration, output_interval);
    let mut best = vec![Duration::MAX; rows.len()];
    for round in 1..=rounds {
        for (row, best) in rows.iter().zip(&mut best) {
            let wall = row.time(root)?;
            eprintln!(
                "build-tools: speed round {round}/{rounds}: {} {:.1} ms",
                row.name,
                wall.as_secs_f64() * 1e3
            );
            *best = (*best).min(wall);
        }
    }

    let reference = best[0].as_secs_f64();
    let results: Vec<(&str, f64, f64, f64)> = rows
        .iter()
        .zip(&best)
        .map(|(row, wall)| {
            let wall = wall.as_secs_f64();
            (row.name, wall * 1e3, duration / wall, reference / wall)
        })
        .collect();
    let mut table = format!(
        "{duration} s simulated, output every {output_interval} s, best of {rounds} \
         interleaved rounds (whole processes)\n\n\
         | row | wall (ms) | simulated s per wall s | speed-up over C RK4 |\n|---|---|---|---|\n"
    );
    let mut csv = String::from(
        "row,wall_ms,simulated_s_per_wall_s,speedup_over_c_rk4,duration_s,output_interval_s,rounds\n",
    );
    for (name, wall_ms, speed, speedup) in &results {
        let _ = writeln!(
            table,
            "| {name} | {wall_ms:.1} | {speed:.0} | {speedup:.2} |"
        );
        let _ = writeln!(
            csv,
            "\"{name}\",{wall_ms:.3},{speed:.1},{speedup:.4},{duration},{output_interval},{rounds}"
        );
    }
    print!("{table}");
    let out = root.join("out");
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let path = out.join("speed.csv");
    vibratory_wrist::io::write_atomically(&path, |w| w.write_all(csv.as_bytes()))?;
    eprintln!("build-tools: wrote {}", path.display());
    fmu_speed(root, rounds)
}

/// The co-simulation FMUs' speed through fmpy (benches/fmu_speed.py: 60 s at 0.1 s
/// communication steps, the event solver against RK4 0.2 ms), each FMI version built
/// fresh into `target/fmu`; tables printed, written to `out/fmu_speed-fmi2.csv` and
/// `out/fmu_speed-fmi3.csv`.
fn fmu_speed(root: &Path, rounds: usize) -> Result<(), ToolError> {
    let fmus = crate::fmu::build(root, None, &root.join("target/fmu"))?;
    let python = crate::venv(root)?.join("bin/python");
    let rounds = rounds.to_string();
    for fmu in &fmus {
        let version = &fmu.fmi_version[..1];
        let csv = format!("out/fmu_speed-fmi{version}.csv");
        let path = fmu.path.to_str().expect("utf-8 path");
        run(
            root,
            python.to_str().expect("utf-8 path"),
            &[
                "benches/fmu_speed.py",
                path,
                "--rounds",
                &rounds,
                "--csv",
                &csv,
            ],
        )?;
    }
    Ok(())
}

/// The three rows: the C reference first (the ratios' reference), then `wrist simulate`
/// with RK4 and with the event solver.
fn rows(
    root: &Path,
    c_reference: &Path,
    scratch: &Path,
    duration: f64,
    output_interval: f64,
) -> Vec<Row> {
    let wrist = crate::wrist(root).to_string_lossy().into_owned();
    let (duration, interval) = (duration.to_string(), output_interval.to_string());
    let simulate = |output: &Path, solver: &[&str]| -> Vec<String> {
        let mut args: Vec<String> = vec!["simulate".into()];
        args.extend(solver.iter().map(|s| s.to_string()));
        args.extend([
            "--duration".into(),
            duration.clone(),
            "--output-interval".into(),
            interval.clone(),
            "--output".into(),
            output.to_string_lossy().into_owned(),
        ]);
        args
    };
    let rk4_csv = scratch.join("wrist_rk4.csv");
    let event_csv = scratch.join("wrist_event.csv");
    vec![
        Row {
            name: "C RK4 0.2 ms (cc -O2)",
            program: c_reference.to_string_lossy().into_owned(),
            args: vec![duration.clone(), interval.clone(), STEP.to_string()],
            output: scratch.join("c_rk4.csv"),
            to_stdout: true,
        },
        Row {
            name: "wrist simulate --solver rk4 --step 0.2e-3",
            program: wrist.clone(),
            args: simulate(&rk4_csv, &["--solver", "rk4", "--step", STEP]),
            output: rk4_csv.clone(),
            to_stdout: false,
        },
        Row {
            name: "wrist simulate (event solver at its default tolerance)",
            program: wrist,
            args: simulate(&event_csv, &[]),
            output: event_csv.clone(),
            to_stdout: false,
        },
    ]
}
