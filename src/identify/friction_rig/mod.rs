//! The friction-rig experiment (`docs/formats.md` section 4): a cylinder pulled in and out through
//! its stroke by a test machine at constant chamber pressure, one file per pressure level.
//!
//! # File format
//! Whitespace separated, no header, 7 numeric columns: time (ms), laser (V), pressure (V),
//! force (V), position (mm), chamber pressure (bar, gauge), machine force (N). Blank lines
//! are skipped; any other row with a non-numeric or non-finite cell, fewer or more than 7
//! cells, or a time that does not increase is an error naming the file and the line.
//! The first [`START_UP_SAMPLES`] rows are dropped as start-up values, as the data's authors
//! do (Zillen et al., README of the data).
//!
//! # Friction and its sign
//! The data's authors define friction as `p A - F` (A = pi (bore/2)^2, p = bar * 1e5 Pa). On
//! these files `p A - F` is negative while the position increases and positive while it
//! decreases: the machine pushes harder than the air while it drives the piston towards
//! larger positions. The force against the motion (eq. 9's `Fr`, which has the sign of the
//! velocity) is therefore `Fr = F - p A`, and that is the signal fitted here
//! (`pA_minus_F = -Fr`).
//!
//! # Velocity
//! The position (0.001 mm resolution, occasional single-sample spikes) is first median
//! filtered over 5 samples (removes the spikes), then differentiated by a local quadratic
//! least-squares fit over +-8 samples (about +-80 ms) at the actual sample times: the
//! Savitzky-Golay derivative, generalised to the rig's slightly uneven sampling.
//!
//! # What is fitted
//! Samples slower than [`MIN_SPEED`] (default of [`Options::min_speed`]) are left out: they are the reversals at the ends of the
//! stroke, where the seal is in pre-sliding (elastic) deformation and friction is not a
//! function of velocity at all, which no static friction-velocity law (Fig. 4 included) can
//! describe. Runs are found from the position signal (see [`split_runs`]); the last 30 % of
//! the runs of every file (runs 8-10 of ten) are the validation part, never used in a fit.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::evidence::{Evidence, Rule};
use super::fit::{self, Parameter};
use super::report::{
    Candidate, Confidence, Criteria, DataSource, EffectStep, ModelSummary, Report, Values, Window,
};
use super::residual;
use crate::io::{FileError, Location};
use crate::model::friction::FrictionLaw;

mod effects;
mod file;
mod fitting;
mod samples;
mod select;
mod summary;

pub use effects::*;
pub use file::*;
pub use fitting::*;
pub use samples::*;
use select::*;
pub use summary::*;

/// Rows dropped at the start of every file (the authors' start-up values).
pub const START_UP_SAMPLES: usize = 15;
/// Default slowest speed fitted, m/s (see the module documentation).
pub const MIN_SPEED: f64 = 2e-3;
/// Share of each file's runs held out for validation (rounded, at least one run).
pub const VALIDATION_FRACTION: f64 = 0.3;
/// Half-width of the median filter and of the derivative window, samples.
const MEDIAN_HALF_WIDTH: usize = 2;
const DERIVATIVE_HALF_WIDTH: usize = 8;
/// Name of the fitted column in the report.
pub const COLUMN: &str = "friction";

/// Options of the analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Bore diameter, m.
    pub bore: f64,
    /// Slowest speed fitted, m/s (default [`MIN_SPEED`]).
    pub min_speed: f64,
    pub criteria: Criteria,
}

/// A fitted model with its residuals on every sample.
#[derive(Debug, Clone)]
pub struct Fitted {
    /// The effects added to the baseline, in the order they were selected.
    pub effects: Vec<Effect>,
    pub names: Vec<String>,
    pub params: Vec<f64>,
    pub fit: fit::Fit,
    /// Standard error of each of `params` from the fit's Jacobian (`fit::standard_errors`;
    /// NaN where the fit samples do not determine it, e.g. a value held at its bound 0).
    pub standard_errors: Vec<f64>,
    /// `measured - model` for every sample (used or not).
    pub residual: Vec<f64>,
}

/// Everything the analysis found: the report (without file paths of outputs) and what the
/// plots need.
#[derive(Debug, Clone)]
pub struct Identification {
    pub report: Report,
    pub min_speed: f64,
    pub samples: Vec<Sample>,
    pub baseline: Fitted,
    pub after: Fitted,
    pub mid_position: f64,
    pub pressure_levels: Vec<f64>,
}

/// Runs the whole analysis on the files of one seal type (all pressure levels jointly).
pub fn identify(files: &[RigFile], options: &Options) -> Result<Identification, FileError> {
    let area = std::f64::consts::PI * (0.5 * options.bore).powi(2);
    let mut samples = Vec::new();
    let mut method = vec![
        format!("friction Fr = F - p A with A = pi (bore/2)^2 = {area:.4e} m^2 (the force against the motion; the authors' p A - F is -Fr)"),
        format!("first {START_UP_SAMPLES} rows of each file dropped (start-up values)"),
        "velocity: 5-sample median of the position, then the derivative of a local quadratic least-squares fit over +-8 samples".to_string(),
        format!("samples slower than {} mm/s left out (reversals, pre-sliding)", options.min_speed * 1e3),
        "baseline: Fig. 4 law + B v, fitted to all pressure levels jointly; multi-start Levenberg-Marquardt".to_string(),
        format!("whiteness over lags 1..={} of the validation residual, 99 % band 2.576/sqrt(N)", options.criteria.whiteness_lags),
    ];
    let mut all_fit_runs = std::collections::BTreeSet::new();
    let mut all_validation_runs = std::collections::BTreeSet::new();
    for (index, file) in files.iter().enumerate() {
        let (prepared, runs) = prepare(file, index, area, options.min_speed)?;
        let first_validation = prepared
            .iter()
            .find(|s| s.validation)
            .map_or(runs, |s| s.run);
        all_fit_runs.extend(1..=first_validation);
        all_validation_runs.extend(first_validation + 1..=runs);
        method.push(format!(
            "{}: {runs} runs, fit runs 1-{first_validation}, validation runs {}-{runs}, mean pressure {:.3} bar",
            file.path.display(),
            first_validation + 1,
            prepared.iter().map(|s| s.pressure).sum::<f64>() / prepared.len() as f64 * 1e-5
        ));
        samples.extend(prepared);
    }
    let count = |validation: bool| {
        samples
            .iter()
            .filter(|s| s.used && s.validation == validation)
            .count()
    };
    let (fit_samples, validation_samples) = (count(false), count(true));
    let min_samples = 50;
    if fit_samples < min_samples || validation_samples < min_samples {
        let path = files.first().map_or_else(PathBuf::new, |f| f.path.clone());
        return Err(FileError::new(
            &path,
            Location::File,
            format!("only {fit_samples} fit and {validation_samples} validation samples faster than {} mm/s; need {min_samples} of each", options.min_speed * 1e3),
        ));
    }
    let mut speeds: Vec<f64> = samples
        .iter()
        .filter(|s| s.used)
        .map(|s| s.velocity.abs())
        .collect();
    speeds.sort_by(f64::total_cmp);
    let percentile = |q: f64| speeds[((speeds.len() - 1) as f64 * q) as usize] * 1e3;
    method.push(format!(
        "fitted speeds: 5-95 % range {:.1}-{:.1} mm/s; where the data hold few distinct speeds the Fig. 4 shape (fs, fv and the split between Fcoul and Fstic) is weakly identified: read it as a fit, not as the seal's Stribeck curve",
        percentile(0.05),
        percentile(0.95)
    ));
    let used_positions: Vec<f64> = samples
        .iter()
        .filter(|s| s.used)
        .map(|s| s.position)
        .collect();
    let mid = used_positions.iter().sum::<f64>() / used_positions.len() as f64;
    let lags = options.criteria.whiteness_lags;

    let baseline = fit_model(&[], &samples, mid, None);
    let baseline_summary = summary(&baseline, &samples, lags);
    let scores = residual_scores(&baseline, &samples, mid);
    let rule = options.criteria.rule;
    let selection = select(&samples, mid, &baseline, &rule);
    method.push(format!(
        "decision: forward selection, each step the candidate with the lowest validation RMSE among those that pass the blocked test against the model before it (validation runs as blocks; {}), then a backward check that every effect still passes against the model without it; whiteness and spectra are diagnostics only",
        rule_text(&rule)
    ));
    method.extend(selection.notes.iter().cloned());
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let first = selection.steps.first().map(|s| s.0.effects[0]);
    let candidates: Vec<Candidate> = selection
        .first_round
        .iter()
        .enumerate()
        .map(|(i, (fitted, evidence))| {
            let e = Effect::ALL[i];
            let s = summary(fitted, &samples, lags);
            let text = evidence.describe();
            let verdict = match (Some(e) == first, evidence.verdict(&rule).reasons()) {
                (true, None) => format!("accepted: {text}"),
                (false, None) => {
                    format!("passes the rule but another candidate validates better: {text}")
                }
                (_, Some(why)) => format!("rejected: {why}"),
            };
            Candidate {
                effect: e.name().to_string(),
                form: e.form().to_string(),
                description: e.description().to_string(),
                parameters: s.parameters.clone(),
                standard_errors: s.standard_errors.clone(),
                rmse: s.rmse.clone(),
                validation_rmse: s.validation_rmse.clone(),
                residual_whiteness: s.residual_whiteness.clone(),
                residual_autocorrelation_mean_square: s
                    .residual_autocorrelation_mean_square
                    .clone(),
                bic: s.bic,
                residual_score: scores[i],
                rank: order.iter().position(|&o| o == i).unwrap_or(0) + 1,
                validation_improvement: evidence.gain,
                accepted: Some(e) == first,
                verdict,
                evidence: Some(*evidence),
            }
        })
        .collect();
    let after = selection
        .steps
        .last()
        .map_or_else(|| baseline.clone(), |s| s.0.clone());
    let after_summary = summary(&after, &samples, lags);
    let effects: Vec<EffectStep> = selection
        .steps
        .iter()
        .map(|(model, evidence)| {
            let added = *model.effects.last().expect("a step adds an effect");
            let s = summary(model, &samples, lags);
            let own: Values = added
                .parameters()
                .iter()
                .map(|p| (p.name.clone(), s.parameters[&p.name]))
                .collect();
            EffectStep {
                effect: added.name().to_string(),
                form: added.form().to_string(),
                parameters: own,
                validation_rmse: s.validation_rmse,
                evidence: *evidence,
            }
        })
        .collect();
    let confidence = confidence(&candidates, &effects, &rule);
    let mut pressure_levels: Vec<f64> = (0..files.len())
        .map(|f| {
            let p: Vec<f64> = samples
                .iter()
                .filter(|s| s.file == f)
                .map(|s| s.pressure)
                .collect();
            p.iter().sum::<f64>() / p.len().max(1) as f64
        })
        .collect();
    pressure_levels.sort_by(f64::total_cmp);
    let report = Report {
        kind: "friction_rig".to_string(),
        data: DataSource::Many(files.iter().map(|f| f.path.display().to_string()).collect()),
        samples: fit_samples + validation_samples,
        fit_samples,
        validation_samples,
        fit_window: Window::Runs {
            runs: all_fit_runs.into_iter().collect(),
        },
        validation_window: Window::Runs {
            runs: all_validation_runs.into_iter().collect(),
        },
        method,
        baseline: baseline_summary,
        settings: Vec::new(),
        residual_correlations: [(
            COLUMN.to_string(),
            correlations(&samples, &baseline.residual),
        )]
        .into(),
        residual_spectrum: Default::default(),
        candidates,
        screened_out: Vec::new(),
        criteria: options.criteria.clone(),
        effect: effects.first().map(|e| e.effect.clone()),
        effects,
        after: after_summary,
        confidence,
        suggested_experiment: None,
        longer_record: None,
        calibrated_parameters: None,
    };
    Ok(Identification {
        report,
        min_speed: options.min_speed,
        samples,
        baseline,
        after,
        mid_position: mid,
        pressure_levels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_counts_are_the_lengths_of_the_parameter_lists_and_each_has_a_unit() {
        assert_eq!(BASELINE_COUNT, baseline_parameters().len());
        for p in baseline_parameters() {
            assert!(unit_of(&p.name).is_some(), "{}", p.name);
        }
        for e in Effect::ALL {
            assert_eq!(e.parameter_count(), e.parameters().len(), "{e:?}");
            for p in e.parameters() {
                assert!(unit_of(&p.name).is_some(), "{}", p.name);
            }
        }
    }

    #[test]
    fn parses_si_units_and_drops_the_start_up_rows() {
        let text: String = (0..40)
            .map(|i| {
                format!(
                    "{}\t3.5\t0.5\t1.0\t{}\t2.0\t100.0\n",
                    i * 10,
                    i as f64 * 0.5
                )
            })
            .collect();
        let file = parse(Path::new("f.csv"), &text).unwrap();
        assert_eq!(file.rows.len(), 40 - START_UP_SAMPLES);
        let first = file.rows[0];
        assert!((first.time - 0.15).abs() < 1e-12); // 150 ms
        assert!((first.position - 7.5e-3).abs() < 1e-12); // 7.5 mm
        assert!((first.pressure - 2e5).abs() < 1e-9); // 2 bar gauge
    }

    #[test]
    fn errors_name_the_line() {
        let good = "0 1 1 1 1 1 1\n";
        let e = parse(Path::new("f.csv"), &format!("{good}10 1 1 x 1 1 1\n")).unwrap_err();
        assert_eq!(e.location, Location::Line(2));
        let e = parse(Path::new("f.csv"), &format!("{good}{good}")).unwrap_err();
        assert_eq!(e.location, Location::Line(2));
        let e = parse(Path::new("f.csv"), &format!("{good}\n20 1 1 1 1 1\n")).unwrap_err();
        assert_eq!(e.location, Location::Line(3));
        assert_eq!(
            parse(Path::new("f.csv"), "").unwrap_err().location,
            Location::File
        );
    }

    #[test]
    fn derivative_of_a_parabola_is_exact_at_uneven_times() {
        let t: Vec<f64> = (0..40)
            .map(|i| i as f64 * 0.01 + if i % 3 == 0 { 0.002 } else { 0.0 })
            .collect();
        let x: Vec<f64> = t.iter().map(|t| 1.0 + 2.0 * t - 3.0 * t * t).collect();
        let v = local_quadratic_derivative(&t, &x);
        for (t, v) in t.iter().zip(v) {
            assert!((v - (2.0 - 6.0 * t)).abs() < 1e-9);
        }
    }

    #[test]
    fn finds_every_stroke_of_a_triangle_wave() {
        // Five in-out strokes, starting part-way up the first.
        let x: Vec<f64> = (0..1000)
            .map(|i| {
                let phase = (i as f64 / 200.0 + 0.3).fract();
                if phase < 0.5 {
                    phase
                } else {
                    1.0 - phase
                }
            })
            .collect();
        let bounds = split_runs(&x);
        assert_eq!(bounds.len() - 1, 5, "{bounds:?}");
        for b in &bounds[1..bounds.len() - 1] {
            assert!(x[*b] < 0.01, "boundary at x = {}", x[*b]);
        }
    }
}
