//! The FMI cross-check package: the exported FMUs in the layout of the Modelica
//! Association's fmi-cross-check repository, each with the files an automated checker
//! (fmpy's `fmpy.cross_check`, the repository's CI) simulates and compares it by.
//!
//! `<out>/fmus/<2.0|3.0>/<cs|me>/linux64/vibratory-wrist/<version>/VibratoryWrist/` holds
//! `VibratoryWrist.fmu`, `VibratoryWrist_in.csv` (the inputs), `VibratoryWrist_ref.csv` (the
//! reference result), `VibratoryWrist_ref.opt` (start, stop, step, tolerance) and
//! `ReadMe.txt`. An interface type gets its folder when the FMU's model description declares
//! it, so `me` folders appear once the FMUs export Model Exchange.
//!
//! The reference comes from the project's own simulator (the library behind `wrist
//! simulate`), never from an importer, so that an importer's run compared with it is a real
//! cross-check.

use build_tools::error::{fail, ToolError};
use std::path::{Path, PathBuf};

use vibratory_wrist::fmi::{MODEL_IDENTIFIER, VERSION};
use vibratory_wrist::io::{data, write_atomically};
use vibratory_wrist::simulation::{self, Configuration, Trajectory};
use vibratory_wrist::variables;

use crate::fmu::Fmu;

/// The tool folder of the layout (the cross-check's tool ID).
const TOOL: &str = "vibratory-wrist";
/// The FMUs are built for x86_64 Linux, the cross-check's `linux64`.
const PLATFORM: &str = "linux64";

/// The reference run starts at 0: `simulation::simulate` starts there.
const START_TIME: f64 = 0.0;
/// Half a second for the start transient (the chambers fill from the mean pressure) to
/// settle into vibration, then each step and half a second after the last: 36 periods of
/// the 14 Hz carrier, a run of seconds for a checker.
const STOP_TIME: f64 = 2.5;
/// Output grid of the reference and communication step of a co-simulation importer
/// (fmpy steps a co-simulation FMU at this interval); the inputs change only on this grid.
/// 1/256 s: a binary fraction, so an importer's communication times (k h, or the sum of
/// the steps) and the native output times are the same numbers to the last bit; 641 rows,
/// under the 1000 samples beyond which fmpy's cross-check report flags a reference.
const STEP_SIZE: f64 = 1.0 / 256.0;

/// The input columns, in the order of the native input format.
const INPUTS: [&str; 4] = ["x.ref", "x.load", "y.ref", "y.load"];

/// A reference step and a load step on each axis: (time, input, value from then on); every
/// input is 0 before its step. Times on the communication grid, so that an importer that
/// holds the inputs over a step applies each change exactly when the reference does. The
/// loads push each axis' mean about 1.4 mm further (the default controller has Ki = 0, so
/// the offset stays); the vibration then peaks about 3 mm from mid-stroke, inside the
/// end stops at ±5 mm.
const STEPS: [(f64, &str, f64); 4] = [
    (0.5, "x.ref", 1.0e-3),
    (0.75, "y.ref", -0.8e-3),
    (1.5, "x.load", 10.0),
    (2.0, "y.load", -8.0),
];

/// The compared outputs: positions (m) and chamber pressures (Pa absolute) of both axes,
/// the signals an importer gets wrong first (the cross-check recommends at most 10).
const OUTPUTS: [&str; 6] = ["x.position", "y.position", "x.p1", "x.p2", "y.p1", "y.p2"];

/// The native input reader wants strictly increasing times and interpolates linearly
/// between rows; a step of the cross-check input (two rows at one time) is given to it as a
/// ramp this long. 1 ns is 2.6e-7 of the communication step, far below anything the
/// comparison resolves (1 us or 1 ps change the reference by 7.5e-8 m and 7.5e-11 m), and far
/// above the rounding of times near 2.5 s (4e-16 s).
const NATIVE_STEP_WIDTH: f64 = 1e-9;

/// The cross-check's size limits: an FMU at most 10 MB, every other file at most 1 MB.
const MAX_FMU_BYTES: u64 = 10_000_000;
const MAX_FILE_BYTES: u64 = 1_000_000;

/// The cross-check interface types and the model description element that declares each.
const INTERFACES: [(&str, &str, &str); 2] = [
    ("cs", "<CoSimulation", "co-simulation"),
    ("me", "<ModelExchange", "model exchange"),
];

/// Writes the cross-check folders of `fmus` under `out/fmus` (replacing what an earlier run
/// left there) and returns the model folders.
pub fn write(fmus: &[Fmu], out: &Path) -> Result<Vec<PathBuf>, ToolError> {
    let tree = out.join("fmus");
    if tree.exists() {
        std::fs::remove_dir_all(&tree)
            .map_err(|e| format!("cannot remove the old {}: {e}", tree.display()))?;
    }
    let input = input_csv();
    let mut folders = Vec::new();
    let mut reference = None;
    for fmu in fmus {
        for (interface, element, kind) in INTERFACES {
            if !fmu.model_description.contains(element) {
                continue;
            }
            let folder = tree
                .join(fmu.fmi_version)
                .join(interface)
                .join(PLATFORM)
                .join(TOOL)
                .join(VERSION)
                .join(MODEL_IDENTIFIER);
            std::fs::create_dir_all(&folder)
                .map_err(|e| format!("cannot create {}: {e}", folder.display()))?;
            let in_csv = folder.join(format!("{MODEL_IDENTIFIER}_in.csv"));
            write_text(&in_csv, &input)?;
            // From the input file as written, once: every folder has the same inputs.
            if reference.is_none() {
                reference = Some(reference_csv(&reference_run(&in_csv)?));
            }
            let reference = reference.as_deref().expect("computed above");
            write_text(
                &folder.join(format!("{MODEL_IDENTIFIER}_ref.csv")),
                reference,
            )?;
            write_text(
                &folder.join(format!("{MODEL_IDENTIFIER}_ref.opt")),
                &options(),
            )?;
            write_text(&folder.join("ReadMe.txt"), &read_me(fmu.fmi_version, kind))?;
            let copy = folder.join(format!("{MODEL_IDENTIFIER}.fmu"));
            std::fs::copy(&fmu.path, &copy).map_err(|e| {
                format!(
                    "cannot copy {} to {}: {e}",
                    fmu.path.display(),
                    copy.display()
                )
            })?;
            check_sizes(&folder)?;
            eprintln!("build-tools: wrote {}", folder.display());
            folders.push(folder);
        }
    }
    Ok(folders)
}

fn write_text(path: &Path, text: &str) -> Result<(), ToolError> {
    Ok(write_atomically(path, |w| w.write_all(text.as_bytes()))?)
}

/// A CSV in the cross-check's conventions: the names quoted in the first line, `time`
/// first, unquoted numbers (Rust's shortest round-trip form is a C floating-point literal).
fn csv(names: &[&str], rows: impl IntoIterator<Item = (f64, Vec<f64>)>) -> String {
    let mut text = String::from("\"time\"");
    for name in names {
        text.push_str(&format!(",\"{name}\""));
    }
    text.push('\n');
    for (time, values) in rows {
        text.push_str(&time.to_string());
        for value in values {
            text.push_str(&format!(",{value}"));
        }
        text.push('\n');
    }
    text
}

/// `VibratoryWrist_in.csv`: a row at the start, two rows at each step time (the value
/// before, then after: the cross-check's way of writing a step) and one at the stop time.
fn input_csv() -> String {
    let mut steps = STEPS;
    steps.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut values = vec![0.0; INPUTS.len()];
    let mut rows = vec![(START_TIME, values.clone())];
    for (time, name, value) in steps {
        let column = INPUTS
            .iter()
            .position(|&input| input == name)
            .expect("a step of an input column");
        rows.push((time, values.clone()));
        values[column] = value;
        rows.push((time, values.clone()));
    }
    rows.push((STOP_TIME, values));
    csv(&INPUTS, rows)
}

/// The reference run: the native event-accurate simulator with the FMU's default
/// parameters and solver, from the cross-check input file at `path`.
fn reference_run(path: &Path) -> Result<Trajectory, ToolError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let record =
        data::parse(native_input(&text, path)?.as_bytes(), path).map_err(|e| e.to_string())?;
    let configuration = Configuration::default();
    simulation::simulate(
        configuration.params,
        configuration.solver,
        &record.input_table(),
        STOP_TIME,
        STEP_SIZE,
    )
    .map_err(|e| format!("the reference run from {}: {e}", path.display()).into())
}

/// The cross-check input as the native reader takes it: a row at the time of the row before
/// it (the after-value of a step) moves [`NATIVE_STEP_WIDTH`] later. Rows stay where they
/// were, so the native reader's line numbers are the file's.
fn native_input(text: &str, path: &Path) -> Result<String, ToolError> {
    let mut lines = text.lines();
    let mut native = lines.next().unwrap_or_default().to_string();
    native.push('\n');
    let mut last = f64::NEG_INFINITY;
    for (index, line) in lines.enumerate() {
        let (time, rest) = line.split_once(',').unwrap_or((line, ""));
        let time: f64 = time.trim().parse().map_err(|_| {
            format!(
                "{}, line {}: `{time}` is not a time",
                path.display(),
                index + 2
            )
        })?;
        let time = if time <= last {
            last + NATIVE_STEP_WIDTH
        } else {
            time
        };
        native.push_str(&format!("{time},{rest}\n"));
        last = time;
    }
    Ok(native)
}

/// `VibratoryWrist_ref.csv`: time and [`OUTPUTS`] at every point of the output grid.
fn reference_csv(trajectory: &Trajectory) -> String {
    let columns: Vec<_> = OUTPUTS
        .iter()
        .map(|&name| variables::by_name(name).expect("an FMU output"))
        .collect();
    csv(
        &OUTPUTS,
        trajectory
            .times
            .iter()
            .zip(&trajectory.outputs)
            .map(|(&t, o)| {
                let values = columns
                    .iter()
                    .map(|v| v.output(o).expect("an output"))
                    .collect();
                (t, values)
            }),
    )
}

/// `VibratoryWrist_ref.opt`: the run's start, stop, output (communication) step and the
/// relative tolerance of the FMU's default event solver, which the reference ran with.
fn options() -> String {
    let tolerance = Configuration::default().solver.tolerance;
    format!(
        "StartTime, {START_TIME}\nStopTime, {STOP_TIME}\nStepSize, {STEP_SIZE}\nRelTol, {tolerance}\n"
    )
}

fn read_me(fmi_version: &str, kind: &str) -> String {
    let steps: Vec<String> = STEPS
        .iter()
        .map(|(time, name, value)| format!("  {name} steps from 0 to {value} at {time} s"))
        .collect();
    let Configuration { params, solver } = Configuration::default();
    let (fx, fy) = (params.x.carrier_frequency, params.y.carrier_frequency);
    let tolerance = solver.tolerance;
    format!(
        "{MODEL_IDENTIFIER} {VERSION}: FMI {fmi_version} {kind} FMU exported by {TOOL} {VERSION}

The model: the PWM-controlled pneumatic vibratory wrist for robotic assembly of
\"Development of a Pneumatic Vibratory Wrist for Robotic Assembly\". Two axes (x, y), each
a PI controller, a pulse width modulator comparing the controller's output with a
triangular carrier (x {fx} Hz, y {fy} Hz), two 3-way solenoid valves with opening and
closing delays, flow-control orifices, two adiabatic chambers and a piston with viscous,
Coulomb and stiction friction. The wrist vibrates at the carrier frequencies about its
reference. SI units, pressures absolute, x = 0 and y = 0 at mid-stroke. Default parameters
(the FMU's documentation/index.html lists them all). The FMU integrates with its own
event-accurate Dormand-Prince 5(4) solver (parameter `solver` = 0) at relative tolerance
{tolerance} (parameter `tolerance`; the importer's tolerance is not used).

Inputs ({MODEL_IDENTIFIER}_in.csv): x.ref, y.ref (m), x.load, y.load (N), 0 until their
step:
{}
Every step lies on the communication grid, so an importer that holds the inputs over each
communication step (taking the value after a step at its time) gives the FMU exactly the
inputs of the reference.

Reference ({MODEL_IDENTIFIER}_ref.csv): x.position, y.position (m), x.p1, x.p2, y.p1, y.p2
(Pa absolute) every {STEP_SIZE} s (1/256 s) from {START_TIME} s to {STOP_TIME} s, computed by
{TOOL}'s native simulator (the library behind `wrist simulate`) with the same solver and
tolerance, not by an importer. Its input reader takes strictly increasing times, so each
step was given to it as a linear ramp over {NATIVE_STEP_WIDTH:e} s.

Options ({MODEL_IDENTIFIER}_ref.opt): StartTime and StopTime of the run; StepSize, the
output interval and the communication step of a co-simulation run; RelTol, the FMU's
solver tolerance.

Tolerance expected: the cross-check's band (fmpy.cross_check.validate_result: 10 % of each
signal's range vertically, 1 % of the duration horizontally, at most 10 % of the samples
outside). A correct importer is far inside it: no sample outside the band, and every signal
within 2 % of its range of the reference ({TOOL}'s tests assert both with fmpy). What
differs is the solver's tolerance: the FMU restarts its integration at each step of the
inputs, where the native run stepped through the ramp.
",
        steps.join("\n")
    )
}

/// Fails, naming the file, when a file of `folder` exceeds the cross-check's size limits.
fn check_sizes(folder: &Path) -> Result<(), ToolError> {
    let entries =
        std::fs::read_dir(folder).map_err(|e| format!("cannot list {}: {e}", folder.display()))?;
    for entry in entries {
        let path = entry
            .map_err(|e| format!("cannot list {}: {e}", folder.display()))?
            .path();
        let size = std::fs::metadata(&path)
            .map_err(|e| format!("{}: {e}", path.display()))?
            .len();
        let limit = if path.extension().is_some_and(|x| x == "fmu") {
            MAX_FMU_BYTES
        } else {
            MAX_FILE_BYTES
        };
        if size > limit {
            return fail(format!(
                "{} has {size} bytes, over the cross-check's limit of {limit}",
                path.display()
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_input_writes_each_step_as_two_rows_at_its_time() {
        let text = input_csv();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("\"time\",\"x.ref\",\"x.load\",\"y.ref\",\"y.load\"")
        );
        let times: Vec<f64> = lines
            .map(|line| line.split(',').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(times.len(), 2 + 2 * STEPS.len());
        assert_eq!((times[0], times[times.len() - 1]), (START_TIME, STOP_TIME));
        for (time, _, _) in STEPS {
            assert_eq!(times.iter().filter(|&&t| t == time).count(), 2, "{time}");
        }
    }

    #[test]
    fn the_native_input_turns_each_step_into_a_short_ramp_row_for_row() {
        let path = Path::new("VibratoryWrist_in.csv");
        let native =
            native_input("\"time\",\"x.ref\"\n0,0\n0.5,0\n0.5,0.001\n2,0.001\n", path).unwrap();
        assert_eq!(
            native,
            format!(
                "\"time\",\"x.ref\"\n0,0\n0.5,0\n{},0.001\n2,0.001\n",
                0.5 + NATIVE_STEP_WIDTH
            )
        );
        // The native reader takes it, times strictly increasing, the step complete 1 ns on.
        let record = data::parse(native.as_bytes(), path).unwrap();
        assert_eq!(record.times, [0.0, 0.5, 0.5 + NATIVE_STEP_WIDTH, 2.0]);
        assert_eq!(record.inputs[2].axes[0].reference, 0.001);
    }

    #[test]
    fn a_bad_time_is_an_error_naming_the_file_and_line() {
        let error = native_input("\"time\",\"x.ref\"\n0,0\nsoon,1\n", Path::new("in.csv"));
        assert_eq!(
            error.unwrap_err().to_string(),
            "in.csv, line 3: `soon` is not a time"
        );
    }
}
