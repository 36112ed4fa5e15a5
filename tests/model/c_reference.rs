//! The library's RK4 path against an independent plain C program of the same model
//! (`benches/c_reference/wrist_rk4.c`, written from the paper): the Fig. 7 case with every
//! optional effect off, the paper's RK4 at 0.2 ms, agrees at every output row to rounding,
//! so the Rust model, its discrete-update order and its output grid are the paper's model
//! as a plain reading of it computes it.

use std::path::{Path, PathBuf};
use std::process::Command;

use vibratory_wrist::model::{Inputs, WristParams};
use vibratory_wrist::simulation::{simulate, Trajectory};
use vibratory_wrist::solver::SolverSettings;

/// Simulated time, s. Short on purpose: the vibration amplifies a perturbation of the
/// state (y about 3 times per second, x about 1.8 times; measured between this C program
/// and the library over 100 s), so two programs that differ by rounding agree to rounding
/// for some 15 s, to 1e-9 m until about 20 s, and after 30 s only as two RK4 solutions of
/// the same run do (tens of um, a spool switched a step apart). 2 s is 27 periods of the
/// 14 Hz carrier and 240 spool movements, with the growth still below 10.
const DURATION: f64 = 2.0;
const INTERVAL: f64 = 1e-3;
const STEP: f64 = 0.2e-3;

/// Largest difference in position allowed at any row, m. The two programs take the same
/// steps on the same grid and make every discrete decision (comparator, spool movements,
/// stick/slip, end stops) from the same numbers; the only deliberate difference is eq. (8)'s
/// subsonic shape (pow() in C, a polynomial of relative error below 1e-12 in the library),
/// plus the last-bit rounding of libm and of a reassociated product. Measured: 4e-17 m
/// (positions reach 1.7 mm). 1e-9 m leaves room for another C compiler or libm, and is
/// still five orders below the RK4 error at 0.2 ms (51 um, the doc of `solver::DEFAULT_TOLERANCE`):
/// a switch landing one 0.2 ms step off on one side would break it at once.
const POSITION_TOLERANCE: f64 = 1e-9;
/// Largest difference in a chamber pressure allowed at any row, Pa. Measured: 2e-9 Pa of
/// 3.4e5 Pa (a few ulps). A spool switched one step late would leave a pressure some
/// 10^3 Pa off (the chambers' pressure rates reach about 1e7 Pa/s, times 0.2 ms); 1e-3 Pa
/// is six orders below that and six above the rounding.
const PRESSURE_TOLERANCE: f64 = 1e-3;

/// The compared columns, in the C program's order after `time`.
const COLUMNS: [&str; 6] = ["x.position", "x.p1", "x.p2", "y.position", "y.p1", "y.p2"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Compiles the C reference into `dir` as the benchmark does (`cc -O2 ... -lm`). A missing
/// compiler fails the test: the cross-check must not pass by not running.
fn compile(dir: &Path) -> PathBuf {
    let executable = dir.join("wrist_rk4");
    let source = "benches/c_reference/wrist_rk4.c";
    let output = Command::new("cc")
        .arg("-O2")
        .arg("-o")
        .arg(&executable)
        .arg(source)
        .arg("-lm")
        .current_dir(root())
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run `cc` ({e}): the C reference {source} needs a C compiler on PATH \
                 (e.g. `apt-get install gcc`); this cross-check fails rather than skip"
            )
        });
    let command = format!("`cc -O2 -o {} {source} -lm`", executable.display());
    assert_succeeded(&output, &command);
    executable
}

/// Fails the test with `what`, the exit status and the standard error unless `output`
/// is that of a successful run.
fn assert_succeeded(output: &std::process::Output, what: &str) {
    assert!(
        output.status.success(),
        "{what} failed ({}):\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
}

/// Runs the C reference; returns its rows: time, then the six `COLUMNS`.
fn run_c(executable: &Path) -> Vec<[f64; 7]> {
    let output = Command::new(executable)
        .args([DURATION, INTERVAL, STEP].map(|v| format!("{v:e}")))
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", executable.display()));
    assert_succeeded(&output, &executable.display().to_string());
    let text = String::from_utf8(output.stdout).expect("the C reference writes ASCII");
    let mut lines = text.lines();
    let header = lines.next().expect("a header line");
    assert_eq!(header, format!("time,{}", COLUMNS.join(",")));
    lines
        .map(|line| {
            let values: Vec<f64> = line
                .split(',')
                .map(|v| {
                    v.parse()
                        .unwrap_or_else(|e| panic!("{v:?} in {line:?}: {e}"))
                })
                .collect();
            values
                .try_into()
                .unwrap_or_else(|v: Vec<f64>| panic!("{} values in {line:?}", v.len()))
        })
        .collect()
}

/// The library's run: `simulation::simulate` with the paper's RK4 at 0.2 ms.
fn run_rust() -> Trajectory {
    let solver = SolverSettings {
        step_size: STEP,
        ..SolverSettings::paper()
    };
    simulate(
        WristParams::default(),
        solver,
        &Inputs::default(),
        DURATION,
        INTERVAL,
    )
    .expect("stays in the model's domain")
}

#[test]
fn the_rust_rk4_path_agrees_with_the_plain_c_reference_at_every_row() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let c = run_c(&compile(dir.path()));
    let rust = run_rust();
    assert_eq!(c.len(), rust.times.len(), "rows of C and Rust");
    assert_eq!(c.len(), 2001, "rows at 0, 1 ms, ..., 2 s");
    let mut worst = [0.0_f64; 6];
    for (row, (c_row, (&t, o))) in c
        .iter()
        .zip(rust.times.iter().zip(&rust.outputs))
        .enumerate()
    {
        assert!(
            (c_row[0] - t).abs() <= 1e-12,
            "row {row}: C at t = {}, Rust at {t}",
            c_row[0]
        );
        let ours = [
            o.axes[0].position,
            o.axes[0].p1,
            o.axes[0].p2,
            o.axes[1].position,
            o.axes[1].p1,
            o.axes[1].p2,
        ];
        for (j, name) in COLUMNS.iter().enumerate() {
            let difference = (c_row[j + 1] - ours[j]).abs();
            worst[j] = worst[j].max(difference);
            let tolerance = if name.ends_with("position") {
                POSITION_TOLERANCE
            } else {
                PRESSURE_TOLERANCE
            };
            assert!(
                difference <= tolerance,
                "{name} at t = {t}: C {} against Rust {} (difference {difference:e}, \
                 tolerance {tolerance:e})",
                c_row[j + 1],
                ours[j]
            );
        }
    }
    // The run must exercise the model: both axes vibrate (not a comparison of two rests).
    for (axis, name) in [(0, "x"), (1, "y")] {
        let travel = rust
            .signal(axis, |a| a.position)
            .iter()
            .fold(0.0_f64, |m, x| m.max(x.abs()));
        assert!(travel > 5e-4, "{name} moves only {travel:e} m");
    }
    eprintln!(
        "largest |C - Rust|: {}",
        COLUMNS
            .iter()
            .zip(worst)
            .map(|(n, w)| format!("{n} {w:.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
}
