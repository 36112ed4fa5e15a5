//! `wrist simulate`: one run with given rig settings and inputs.

use std::path::PathBuf;

use crate::io::{data, output, rig};
use crate::model::Inputs;
use crate::simulation::{self, Configuration, InputSignal};
use crate::solver::{SolverKind, SolverSettings};
use crate::variables;

/// Simulate the wrist and write every output as CSV.
///
/// Without --input both references are 0 and there is no load: the wrist vibrates about
/// mid-stroke at its carrier frequencies (Fig. 7 of the paper with the default settings).
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Rig settings (TOML, `[parameters]` keyed by FMU parameter names); defaults: the paper.
    #[arg(long, value_name = "RIG.toml")]
    pub config: Option<PathBuf>,
    /// Inputs over time (CSV: time,x.ref[,x.load,y.ref,y.load]), linearly interpolated.
    #[arg(long, value_name = "INPUTS.csv")]
    pub input: Option<PathBuf>,
    /// Simulated time, s.
    #[arg(long, value_name = "S")]
    pub duration: f64,
    /// Interval between output rows, s.
    #[arg(long, value_name = "S", default_value_t = 1e-3)]
    pub output_interval: f64,
    /// Output CSV: time and every FMU output (SI).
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
    #[arg(long, value_name = "S")]
    pub step: Option<f64>,
    /// Relative tolerance of the event solver (overrides `tolerance`).
    #[arg(long, value_name = "T")]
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
fn solver_settings(base: SolverSettings, args: &Args) -> Result<SolverSettings, String> {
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

pub fn run(args: Args) -> Result<(), String> {
    if !(args.duration > 0.0 && args.duration.is_finite()) {
        return Err(format!(
            "--duration must be a positive number of seconds, got {}",
            args.duration
        ));
    }
    if !(args.output_interval > 0.0 && args.output_interval.is_finite()) {
        return Err(format!(
            "--output-interval must be positive, got {}",
            args.output_interval
        ));
    }
    let mut configuration = match &args.config {
        Some(path) => rig::load(path).map_err(|e| e.to_string())?,
        None => Configuration::default(),
    };
    configuration.solver = solver_settings(configuration.solver, &args)?;
    let trajectory = match &args.input {
        Some(path) => {
            let record = data::load(path).map_err(|e| e.to_string())?;
            for notice in &record.notices {
                eprintln!("notice: {notice}");
            }
            run_with(configuration, &record.input_table(), &args)
        }
        None => run_with(configuration, &Inputs::default(), &args),
    };
    output::write_csv(&args.output, &trajectory).map_err(|e| e.to_string())?;
    if let Some(plot) = &args.plot {
        crate::plot::time_responses(plot, &trajectory).map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn run_with(
    configuration: Configuration,
    inputs: &impl InputSignal,
    args: &Args,
) -> simulation::Trajectory {
    simulation::simulate(
        configuration.params,
        configuration.solver,
        inputs,
        args.duration,
        args.output_interval,
    )
}
