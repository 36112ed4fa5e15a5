//! `wrist simulate`: one run with given rig settings and inputs.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::error::{fail, CliError};
use crate::io::{check_output_path, data, output, rig};
use crate::model::Inputs;
use crate::simulation::{self, Configuration, InputSignal};
use crate::solver::{SolverKind, SolverSettings};
use crate::variables;

/// Simulate the wrist and write every output as CSV.
///
/// Without --input both references are 0 and there is no load: the wrist vibrates about
/// mid-stroke at its carrier frequencies (Fig. 7 of the paper with the default settings).
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Rig settings (TOML, `[parameters]` keyed by FMU parameter names); defaults: the paper.
    #[arg(long, value_name = "RIG.toml")]
    pub config: Option<PathBuf>,
    /// Inputs over time (CSV: time,x.ref[,x.load,y.ref,y.load]; m and N), linearly
    /// interpolated; two rows at the same time are a step (docs/formats.md section 1).
    #[arg(long, value_name = "INPUTS.csv")]
    pub input: Option<PathBuf>,
    /// Skip (with a notice) columns of --input that are not FMU inputs or outputs, instead
    /// of refusing the file.
    #[arg(long, requires = "input")]
    pub ignore_unknown_columns: bool,
    /// Simulated time, s.
    #[arg(long, allow_hyphen_values = true, value_name = "S")]
    pub duration: f64,
    /// Interval between output rows, s.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "S",
        default_value_t = 1e-3
    )]
    pub output_interval: f64,
    /// Output CSV: time, the inputs and every FMU output (SI); readable back by --input and
    /// by `wrist identify --data`.
    #[arg(long, value_name = "OUT.csv")]
    pub output: PathBuf,
    /// Also plot positions and pressures to this PNG.
    #[arg(long, value_name = "OUT.png")]
    pub plot: Option<PathBuf>,
    /// Integrator (overrides the rig settings' `solver`): `event` (default: Dormand-Prince
    /// 5(4) stepping exactly to every switch) or `rk4` (the paper's fixed step).
    #[arg(long, value_enum)]
    pub solver: Option<SolverChoice>,
    /// Step of the RK4 solver, s (overrides `step_size`; the paper's is 0.2e-3).
    #[arg(long, allow_hyphen_values = true, value_name = "S")]
    pub step: Option<f64>,
    /// Relative tolerance of the event solver (overrides `tolerance`).
    #[arg(long, allow_hyphen_values = true, value_name = "T")]
    pub tolerance: Option<f64>,
}

/// Values of `--solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SolverChoice {
    Event,
    Rk4,
}

/// The rig's solver settings with the command-line overrides applied; each value is
/// checked against the range of its variable (`step_size`, `tolerance`).
fn solver_settings(base: SolverSettings, args: &Args) -> Result<SolverSettings, CliError> {
    let mut s = base;
    if let Some(choice) = args.solver {
        s.kind = match choice {
            SolverChoice::Event => SolverKind::Event,
            SolverChoice::Rk4 => SolverKind::Rk4,
        };
    }
    for (flag, name, value) in [
        ("--step", "step_size", args.step),
        ("--tolerance", "tolerance", args.tolerance),
    ] {
        if let Some(v) = value {
            let variable = variables::by_name(name).expect("a solver variable");
            variable.check(v).map_err(|e| format!("{flag}: {e}"))?;
        }
    }
    if let Some(step) = args.step {
        s.step_size = step;
    }
    if let Some(tolerance) = args.tolerance {
        s.tolerance = tolerance;
    }
    Ok(s)
}

/// The most output rows a run may have: a row is about 300 bytes of CSV and 250 bytes of
/// memory, so this is about 3 GB of CSV. Longer runs need a longer --output-interval.
pub const MAX_OUTPUT_ROWS: f64 = 1e7;

/// Runs longer than this (simulated seconds) show a progress bar (on a terminal only).
const PROGRESS_AFTER_S: f64 = 100.0;

pub fn run(args: Args) -> Result<(), CliError> {
    if !(args.duration > 0.0 && args.duration.is_finite()) {
        return fail(format!(
            "--duration must be a positive number of seconds, got {}",
            args.duration
        ));
    }
    if !(args.output_interval > 0.0 && args.output_interval.is_finite()) {
        return fail(format!(
            "--output-interval must be a positive number of seconds, got {}",
            args.output_interval
        ));
    }
    let rows = args.duration / args.output_interval;
    if rows > MAX_OUTPUT_ROWS {
        return fail(format!(
            "--duration {} s at --output-interval {} s is {rows:.3e} output rows, more than \
             the {MAX_OUTPUT_ROWS:.0e} allowed (about 3 GB of CSV): raise --output-interval \
             or shorten --duration",
            args.duration, args.output_interval
        ));
    }
    check_output_path("--output", &args.output)?;
    if let Some(plot) = &args.plot {
        check_output_path("--plot", plot)?;
    }
    let mut configuration = match &args.config {
        Some(path) => rig::load(path)?,
        None => Configuration::default(),
    };
    configuration.solver = solver_settings(configuration.solver, &args)?;
    let trajectory = match &args.input {
        Some(path) => {
            let options = data::Options {
                ignore_unknown_columns: args.ignore_unknown_columns,
            };
            let record = data::load_with(path, options)?;
            for notice in &record.notices {
                eprintln!("notice: {notice}");
            }
            for warning in reference_warnings(&record, &configuration, path) {
                eprintln!("warning: {warning}");
            }
            run_with(configuration, &record.input_table(), &args)
        }
        None => run_with(configuration, &Inputs::default(), &args),
    }?;
    output::write_csv(&args.output, &trajectory)?;
    let mut wrote = args.output.display().to_string();
    if let Some(plot) = &args.plot {
        crate::plot::time_responses(plot, &trajectory)?;
        wrote = format!("{wrote} and {}", plot.display());
    }
    eprintln!(
        "wrote {wrote} ({} rows, {} s simulated)",
        trajectory.times.len(),
        args.duration
    );
    Ok(())
}

/// One warning per axis whose reference leaves the stroke: the piston then sits at its end
/// stop, which a reference in mm instead of m gives (the range check lets up to 1 m pass).
pub fn reference_warnings(
    record: &data::Record,
    configuration: &Configuration,
    path: &std::path::Path,
) -> Vec<String> {
    let mut warnings = Vec::new();
    for (axis, prefix) in variables::AXIS_NAMES.iter().enumerate() {
        let half = 0.5 * configuration.params.axis(axis).stroke;
        let outside = record
            .inputs
            .iter()
            .position(|i| i.axes[axis].reference.abs() > half);
        if let Some(row) = outside {
            let value = record.inputs[row].axes[axis].reference;
            warnings.push(format!(
                "{}, line {}: {prefix}.ref = {value} m is outside the stroke (end stops at \
                 +-{half} m, {prefix}.stroke = {} m): the piston will sit at its end stop; \
                 references are in m (1 mm = 0.001)",
                path.display(),
                row + 2,
                2.0 * half
            ));
        }
    }
    warnings
}

fn run_with(
    configuration: Configuration,
    inputs: &impl InputSignal,
    args: &Args,
) -> Result<simulation::Trajectory, CliError> {
    let bar = if args.duration > PROGRESS_AFTER_S {
        ProgressBar::new(args.duration.ceil() as u64).with_style(
            ProgressStyle::with_template(
                "simulating {bar:40} {pos}/{len} s simulated, {elapsed} elapsed, about {eta} left",
            )
            .expect("valid template"),
        )
    } else {
        ProgressBar::hidden()
    };
    let trajectory = simulation::simulate_with_progress(
        configuration.params,
        configuration.solver,
        inputs,
        args.duration,
        args.output_interval,
        // Whole seconds only: a call per output row would read the clock every row.
        |t| {
            let seconds = t as u64;
            if seconds != bar.position() {
                bar.set_position(seconds);
            }
            true
        },
    )
    .map_err(|e| format!("{e}; check the rig settings"))?
    .expect("runs to the end");
    bar.finish_and_clear();
    Ok(trajectory)
}
