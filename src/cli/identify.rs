//! `wrist identify`: what does the paper's model miss in measured data, and how much better
//! is it once that is added. Two experiment kinds (`docs/formats.md` sections 3 and 4):
//!
//! ```text
//! wrist identify --data MEASURED.csv --config RIG.toml --report REPORT.json \
//!                [--plots DIR] [--calibrated CALIBRATED.toml]
//! wrist identify --data A.csv --config A.toml --data B.csv --config B.toml ... \
//!                --report REPORT.json          (several records of one rig, fitted together)
//! wrist identify --friction-rig FILE... --bore 0.025 --report REPORT.json [--plots DIR]
//! ```
//!
//! The report is written last and atomically: on any error there is no report file.

use std::path::PathBuf;

use crate::cli::error::{fail, CliError};
use crate::identify::friction_rig::{self, Options};
use crate::identify::report::{Criteria, Report};
use crate::identify::wrist::pipeline::IdentifyError;
use crate::plot::friction_rig as plots;

/// Identify the effect the model lacks from measured data, with evidence.
///
/// Fits the baseline model, ranks the candidate effects by how much of its residual each
/// explains, fits the best-ranked, scores them on data the fits never saw and adds the best
/// only when it clearly earns its place, effect after effect (`"effect": null` when none
/// does). Writes a JSON report and prints a before/after table.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("kind").required(true).args(["data", "friction_rig"])))]
pub struct Args {
    /// Measured wrist record (CSV, docs/formats.md section 1). Repeat it for several records of
    /// one rig (e.g. runs at several supply pressures): fitted together, each validated on
    /// its own last share (docs/identification.md).
    #[arg(long, value_name = "MEASURED.csv", requires = "config")]
    pub data: Vec<PathBuf>,
    /// Rig settings of the measured record (TOML, docs/formats.md section 2): one for every
    /// record, or one per --data in the same order. Records may differ only in settings
    /// the identification does not fit (supply pressure, initial pressures, gains, ...).
    #[arg(long, value_name = "RIG.toml", requires = "data")]
    pub config: Vec<PathBuf>,
    /// Where to write the calibrated rig settings (with --data).
    #[arg(long, value_name = "CALIBRATED.toml", requires = "data")]
    pub calibrated: Option<PathBuf>,
    /// Friction-rig files (docs/formats.md section 4), all pressure levels of one seal type;
    /// fitted jointly.
    #[arg(long = "friction-rig", value_name = "FILE", num_args = 1.., requires = "bore")]
    pub friction_rig: Vec<PathBuf>,
    /// Bore diameter of the friction-rig cylinder, m.
    #[arg(long, value_name = "M")]
    pub bore: Option<f64>,
    /// Friction rig: slowest speed fitted, m/s; slower samples (the reversals, where the
    /// seal is in pre-sliding) are left out.
    #[arg(long, value_name = "M/S", default_value_t = friction_rig::MIN_SPEED, requires = "bore")]
    pub min_speed: f64,
    /// Identification report (JSON, docs/formats.md section 3).
    #[arg(long, value_name = "REPORT.json")]
    pub report: PathBuf,
    /// Directory for PNG plots (created if missing).
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    if !args.data.is_empty() {
        return wrist_data(&args);
    }
    friction_rig(&args)
}

/// The chamber pressures of the first record's position-only axes as the Kalman filter
/// estimates them with the identified model, plotted into `dir` (none with pressures).
fn write_pressure_estimates(
    dir: &std::path::Path,
    record: &crate::io::data::Record,
    id: &crate::identify::wrist::pipeline::Identification,
    solver: crate::solver::SolverSettings,
) -> Result<(), CliError> {
    use crate::identify::wrist::shooting::{observed_pressures, Observer, Settings};
    let settings = Settings {
        observer: Observer::Kalman,
        ..Settings::default()
    };
    let params = id.after().params;
    let Some(estimates) = observed_pressures(record, &params, solver, &settings) else {
        eprintln!("the identified model cannot be run as the pressures' estimator: no plot");
        return Ok(());
    };
    let effect = id.effect().unwrap_or("none");
    crate::plot::wrist_identification::write_estimated_pressures(
        dir,
        &record.times,
        &estimates,
        effect,
    )?;
    Ok(())
}

/// Identification on wrist records (`docs/formats.md` section 3): every input is read and
/// checked first, the plots and the calibrated settings are written next, the report last
/// (atomically): on any error there is no report.
fn wrist_data(args: &Args) -> Result<(), CliError> {
    use crate::identify::wrist::pipeline::{identify_records, Options};
    use crate::plot::wrist_identification::write_plots;
    let data = &args.data;
    if args.config.len() != 1 && args.config.len() != data.len() {
        return fail(format!(
            "--config: give one rig TOML for all records or one per --data ({} records, {} \
             configs)",
            data.len(),
            args.config.len()
        ));
    }
    let mut records = Vec::new();
    let mut configurations = Vec::new();
    for (k, path) in data.iter().enumerate() {
        let config = &args.config[k.min(args.config.len() - 1)];
        let record = crate::io::data::load(path)?;
        let configuration = crate::io::rig::load(config)?;
        if record.times.is_empty() {
            return fail(format!("{}: no data rows", path.display()));
        }
        for notice in &record.notices {
            eprintln!("{}: {notice}", path.display());
        }
        records.push(record);
        configurations.push(configuration);
    }
    let options = Options {
        uncertainty: crate::io::rig::uncertainties(&args.config[0])?,
        ..Options::default()
    };
    let pairs: Vec<_> = records
        .iter()
        .zip(&configurations)
        .map(|(r, c)| (r, c.params))
        .collect();
    // An error about one record names its file ("record k: ..." from the pipeline).
    let names: Vec<String> = data.iter().map(|p| p.display().to_string()).collect();
    let id = identify_records(&pairs, &options).map_err(|e| name_record(&e, &names))?;
    let configuration = &configurations[0];
    if let Some(dir) = &args.plots {
        write_plots(dir, &id)?;
        write_pressure_estimates(dir, &records[0], &id, configuration.solver)?;
    }
    if let Some(path) = &args.calibrated {
        let calibrated = crate::simulation::Configuration {
            params: id.after().params,
            solver: configuration.solver,
        };
        let comment = format!(
            "Calibrated by `wrist identify --data {}` on the fit window [{:.3}, {:.3}] s{}; \
             effect: {}.",
            names.join(" --data "),
            id.windows[0][0][0],
            id.windows[0][0][1],
            if names.len() > 1 {
                " of the first record, with the first record's settings"
            } else {
                ""
            },
            id.effect().unwrap_or("none")
        );
        let text = crate::io::rig::to_toml(&calibrated, &comment);
        crate::io::write_atomically(path, |w| w.write_all(text.as_bytes()))?;
    }
    let report = id.report(
        &names,
        args.calibrated.as_deref(),
        options.criteria.whiteness_lags,
    );
    report.write(&args.report)?;
    print!("{}", wrist_table(&report));
    Ok(())
}

/// A pipeline error with the file it is about: one of record k names record k's file, any
/// other error the only file or all of them.
fn name_record(error: &IdentifyError, files: &[String]) -> String {
    if let IdentifyError::Record { record, problem } = error {
        if let Some(file) = files.get(record.wrapping_sub(1)) {
            return format!("{file}: {problem}");
        }
    }
    format!("{}: {error}", files.join(", "))
}

/// The before/after table of a wrist identification: per measured column, fit and
/// validation RMSE of the calibrated baseline and of the recommended model.
pub fn wrist_table(report: &Report) -> String {
    let mut out = format!(
        "{} samples predicted ({} fit, {} validation)\n",
        report.samples, report.fit_samples, report.validation_samples
    );
    let after_name = report.effect.as_deref().unwrap_or("none accepted");
    out += &format!(
        "{:<14}{:>16}{:>16}{:>16}{:>16}\n",
        "column", "fit baseline", "fit after", "valid. baseline", "valid. after"
    );
    for (column, base) in &report.baseline.validation_rmse {
        let get = |v: &crate::identify::report::Values| v.get(column).copied().unwrap_or(f64::NAN);
        out += &format!(
            "{:<14}{:>16.4e}{:>16.4e}{:>16.4e}{:>16.4e}\n",
            column,
            get(&report.baseline.rmse),
            get(&report.after.rmse),
            base,
            get(&report.after.validation_rmse)
        );
    }
    out += &effects_lines(report, after_name);
    for s in &report.settings {
        out += &format!("setting: {}\n", s.statement);
    }
    if let Some(s) = &report.suggested_experiment {
        out += &format!(
            "to tell {} from {}: {} (predicted separation {:.1} noise units, {:.1} now)\n",
            s.between[0], s.between[1], s.experiment, s.separation, s.separation_now
        );
    }
    if let Some(r) = &report.longer_record {
        out += &format!(
            "to decide {} ({}) against the model without it: a record of about {:.0} s ({} validation blocks of {:.2} s; \
             this one has {}), if the rig is as this record shows it ({:.0} % power)\n",
            r.effect,
            r.form,
            r.record_seconds,
            r.blocks_needed,
            r.block_seconds,
            r.blocks,
            100.0 * r.power
        );
    }
    out += &parameter_table(&report.after);
    out += "candidates (rank by residual score):\n";
    let mut candidates: Vec<_> = report.candidates.iter().collect();
    candidates.sort_by_key(|c| c.rank);
    for c in candidates {
        out += &format!(
            "  {}. {:<44} score {:.3}  validation {:+.1} %  {}\n",
            c.rank,
            format!("{} ({})", c.effect, c.form),
            c.residual_score,
            -100.0 * c.validation_improvement,
            if c.accepted { "ACCEPTED" } else { "" }
        );
    }
    out += &format!("{}\n", report.confidence.statement);
    out
}

/// The effect line of a table, and one line per effect of the forward selection.
fn effects_lines(report: &Report, after_name: &str) -> String {
    let mut out = format!("effect: {after_name}\n");
    for (k, e) in report.effects.iter().enumerate() {
        out += &format!(
            "  {}. {} ({}): {}\n",
            k + 1,
            e.effect,
            e.form,
            e.evidence.describe()
        );
    }
    out
}

/// The fitted parameters of `model` with their standard errors (`identify::fit::
/// standard_errors`; "-" where the fit does not determine one).
fn parameter_table(model: &crate::identify::report::ModelSummary) -> String {
    let mut out = format!(
        "fitted parameters:\n  {:<36}{:>12}  {:<16}{}\n",
        "name", "value", "+- std. error", "unit"
    );
    for (name, value) in &model.parameters {
        let error = model.standard_errors.get(name).filter(|e| e.is_finite());
        let (value, error) = match error {
            Some(e) => (format!("{value:.4e}"), format!("+- {e:.2e}")),
            // Friction-rig values at their bound are exactly 0 (`friction_rig/fitting.rs`).
            None if *value == 0.0 => ("0".to_string(), "(at bound)".to_string()),
            None => (format!("{value:.4e}"), "(not determined)".to_string()),
        };
        let unit = crate::variables::by_name(name)
            .map(|v| v.unit)
            .or_else(|| friction_rig::unit_of(name))
            .unwrap_or("");
        out += &format!("  {name:<36}{value:>12}  {error:<16}{unit}\n");
    }
    out
}

fn friction_rig(args: &Args) -> Result<(), CliError> {
    let bore = args.bore.unwrap_or(f64::NAN);
    if !(bore > 0.0 && bore.is_finite()) {
        return fail(format!(
            "--bore must be a positive diameter in m, got {bore}"
        ));
    }
    if !(args.min_speed >= 0.0 && args.min_speed.is_finite()) {
        return fail(format!(
            "--min-speed must be a speed >= 0 in m/s, got {}",
            args.min_speed
        ));
    }
    let files = args
        .friction_rig
        .iter()
        .map(|path| friction_rig::load(path))
        .collect::<Result<Vec<_>, _>>()?;
    let options = Options {
        bore,
        min_speed: args.min_speed,
        criteria: Criteria::default(),
    };
    let identification = friction_rig::identify(&files, &options)?;
    if let Some(dir) = &args.plots {
        plots::write(dir, &identification)?;
    }
    identification.report.write(&args.report)?;
    print!("{}", table(&identification.report));
    Ok(())
}

/// The short before/after table printed after a run.
pub fn table(report: &Report) -> String {
    let column = friction_rig::COLUMN;
    let after_name = report.effect.as_deref().unwrap_or("none accepted");
    let get =
        |values: &crate::identify::report::Values| values.get(column).copied().unwrap_or(f64::NAN);
    let mut out = format!(
        "{} samples ({} fit, {} validation); column {column} (N)\n",
        report.samples, report.fit_samples, report.validation_samples
    );
    out += &format!("{:<22}{:>14}{:>14}\n", "", "baseline", "after");
    out += &format!(
        "{:<22}{:>14.4}{:>14.4}\n",
        "fit RMSE",
        get(&report.baseline.rmse),
        get(&report.after.rmse)
    );
    out += &format!(
        "{:<22}{:>14.4}{:>14.4}\n",
        "validation RMSE",
        get(&report.baseline.validation_rmse),
        get(&report.after.validation_rmse)
    );
    out += &format!(
        "{:<22}{:>14.3}{:>14.3}\n",
        "residual whiteness",
        get(&report.baseline.residual_whiteness),
        get(&report.after.residual_whiteness)
    );
    out += &format!(
        "{:<22}{:>14.3}{:>14.3}\n",
        "residual mean r_k^2",
        get(&report.baseline.residual_autocorrelation_mean_square),
        get(&report.after.residual_autocorrelation_mean_square)
    );
    out += &effects_lines(report, after_name);
    out += &parameter_table(&report.after);
    out += "candidates (rank by residual score):\n";
    let mut candidates: Vec<_> = report.candidates.iter().collect();
    candidates.sort_by_key(|c| c.rank);
    for c in candidates {
        out += &format!(
            "  {}. {:<30} score {:.3}  validation RMSE {:.4} ({:+.1} %)  {}\n",
            c.rank,
            c.effect,
            c.residual_score,
            get(&c.validation_rmse),
            -100.0 * c.validation_improvement,
            if c.accepted { "ACCEPTED" } else { "" }
        );
    }
    out += &format!("{}\n", report.confidence.statement);
    out
}
