//! The identification report (JSON, `docs/formats.md` section 3), shared by every experiment kind
//! (wrist records and the friction rig), and the decision rule that accepts or rejects the
//! best candidate effect.
//!
//! Errors (`rmse`, `validation_rmse`) are per measured column in SI units; `rmse` is on the
//! fit part of the data, `validation_rmse` on the part the fit never saw.
//! `residual_whiteness` is the fraction of the residual's autocorrelation lags 1..=L inside
//! the 99 % band +-2.576/sqrt(N) (see [`super::residual::whiteness`]; L is given in
//! `whiteness_lags`).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::evidence::{Evidence, Rule};
use crate::io::{write_atomically, FileError};

/// A name -> value table (parameters, errors per column); sorted for stable output.
pub type Values = BTreeMap<String, f64>;

/// Where the data came from: one CSV (wrist records) or several files (friction rig).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum DataSource {
    One(String),
    Many(Vec<String>),
}

/// Which part of the data a fit or a score used: a time window [t0, t1] in s (wrist
/// records), or run numbers (1-based) of every file (friction rig).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Window {
    Time([f64; 2]),
    Runs {
        runs: Vec<usize>,
    },
    /// Several wrist records identified together: one window per record, in the order of
    /// `data`, each in its record's own time.
    Times(Vec<[f64; 2]>),
}

/// Errors and whiteness of one model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelSummary {
    pub parameters: Values,
    /// Standard error of each fitted parameter, by name, where the kind computes them
    /// (wrist records: `sigma^2 (J^T J)^-1` at the optimum, `identify::fit::standard_errors`).
    #[serde(default, skip_serializing_if = "Values::is_empty")]
    pub standard_errors: Values,
    pub rmse: Values,
    pub validation_rmse: Values,
    /// Fraction of lags 1..=L of the validation residual's autocorrelation inside the 99 %
    /// band, per column.
    pub residual_whiteness: Values,
    /// Mean r_k^2 over lags 1..=L, per column (lower is whiter; graded where the fraction
    /// is 0 for every model).
    pub residual_autocorrelation_mean_square: Values,
    /// Validation residual autocorrelation r_0..=r_L, per column (for plots and checks).
    pub residual_autocorrelation: BTreeMap<String, Vec<f64>>,
    /// BIC on the fit part, n ln(RSS/n) + k ln n (lower is better).
    pub bic: f64,
    /// What the two axes' residuals share: |mean Fisher z| of the correlation between the
    /// two axes' chamber pressure residuals over the fit and validation blocks (wrist
    /// records with both axes' pressures; `identify::wrist::cross_axis`). A model without
    /// an effect both axes share (the supply) leaves it high.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual_cross_axis: Option<f64>,
}

/// One candidate effect, fitted together with the baseline parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    pub effect: String,
    /// Which of the effect's forms this candidate is (`linear`, `polytropic`, ...).
    #[serde(default)]
    pub form: String,
    /// What the candidate adds, in words, with its equation.
    pub description: String,
    /// Every fitted parameter (baseline and the effect's own).
    pub parameters: Values,
    /// Their standard errors, as in [`ModelSummary::standard_errors`].
    #[serde(default, skip_serializing_if = "Values::is_empty")]
    pub standard_errors: Values,
    pub rmse: Values,
    pub validation_rmse: Values,
    pub residual_whiteness: Values,
    pub residual_autocorrelation_mean_square: Values,
    /// BIC on the fit part, n ln(RSS/n) + k ln n (lower is better).
    pub bic: f64,
    /// Share of the baseline residual explained by this candidate's own terms beyond what
    /// the baseline's sensitivities explain (score-test R^2, linearised at the baseline):
    /// the ranking, computed before the candidate was fitted.
    pub residual_score: f64,
    /// 1 = the candidate the residual pointed to first.
    pub rank: usize,
    /// Relative drop of the validation RMSE against the baseline (0.25 = 25 % lower).
    pub validation_improvement: f64,
    pub accepted: bool,
    /// Why it was accepted or not.
    pub verdict: String,
    /// Its blocked comparison with the baseline on the validation data (`evidence.rs`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence: Option<Evidence>,
}

/// A candidate of the first round that the score test ranked below the ones fitted: its
/// effect and form, the share of the baseline residual it explains (linearised) and its
/// rank.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScreenedOut {
    pub effect: String,
    pub form: String,
    pub residual_score: f64,
    pub rank: usize,
}

/// A rig setting declared with an uncertainty and calibrated: a setting that is off is
/// reported here, not as an effect.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Setting {
    pub name: String,
    /// The value the rig TOML declares (or the default).
    pub declared: f64,
    /// The value of the recommended model.
    pub calibrated: f64,
    /// Uncertainty it was declared with: relative (0.1: +-10 %), or absolute in the
    /// parameter's unit where `ratio` is null (a sensor's offset, declared 0).
    pub uncertainty: f64,
    /// `calibrated / declared`; null for a setting of absolute uncertainty.
    pub ratio: Option<f64>,
    /// Whether the calibration left the declared uncertainty.
    pub outside: bool,
    /// In words: "x.orifice_area 0.79 of declared, outside +-10 %", or
    /// "x.sensor_offset +0.00148 m from declared, outside +-0.0005 m".
    pub statement: String,
}

impl Setting {
    /// The setting `name` declared with a relative uncertainty.
    pub fn relative(name: &str, declared: f64, calibrated: f64, uncertainty: f64) -> Self {
        let ratio = calibrated / declared;
        let outside = (ratio - 1.0).abs() > uncertainty;
        Self {
            name: name.to_string(),
            declared,
            calibrated,
            uncertainty,
            ratio: Some(ratio),
            outside,
            statement: format!(
                "{name} {ratio:.2} of declared, {} +-{:.0} %",
                within(outside),
                100.0 * uncertainty
            ),
        }
    }

    /// The setting `name` (in `unit`) declared with an absolute uncertainty.
    pub fn absolute(
        name: &str,
        unit: &str,
        declared: f64,
        calibrated: f64,
        uncertainty: f64,
    ) -> Self {
        let change = calibrated - declared;
        let outside = change.abs() > uncertainty;
        Self {
            name: name.to_string(),
            declared,
            calibrated,
            uncertainty,
            ratio: None,
            outside,
            statement: format!(
                "{name} {change:+.3e} {unit} from declared, {} +-{uncertainty:.3e} {unit}",
                within(outside)
            ),
        }
    }
}

fn within(outside: bool) -> &'static str {
    if outside {
        "outside"
    } else {
        "within"
    }
}

/// The experiment predicted to separate two rivals the record could not tell apart
/// (`identify/wrist/experiment.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Suggestion {
    pub experiment: String,
    /// The two rivals.
    pub between: [String; 2],
    /// RMS of the second rival's prediction error on the first's simulated record under
    /// that experiment, in units of the noise (mean over the columns it measures): about
    /// 1 cannot separate them.
    pub separation: f64,
    /// The same for the experiment as it was recorded.
    pub separation_now: f64,
}

/// The record that would decide a candidate this one leaves short of the blocked test
/// (`Evidence::blocks_to_decide`): as many validation blocks as give the test the power
/// `power` if the rig is as this record shows it (same mean log ratio, same scatter).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LongerRecord {
    pub effect: String,
    pub form: String,
    /// Validation blocks of this record, and the number that would decide.
    pub blocks: usize,
    pub blocks_needed: usize,
    /// Seconds of record per validation block (one multiple-shooting prediction).
    pub block_seconds: f64,
    /// Length of one record of this rig and experiment that holds `blocks_needed`
    /// validation blocks after its warm-up and fit window, s.
    pub record_seconds: f64,
    /// Probability that such a record passes the test, if the rig is as this one shows.
    pub power: f64,
}

/// One effect of the forward selection, after it was added to the model before it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EffectStep {
    pub effect: String,
    pub form: String,
    /// The effect's own fitted parameters.
    pub parameters: Values,
    /// Validation RMSE of the model with this effect and every one before it.
    pub validation_rmse: Values,
    /// The model with it against the model before it, on the validation blocks.
    pub evidence: Evidence,
}

/// The acceptance rule, stated in the report: the blocked test of `evidence.rs` and the
/// lags of the whiteness diagnostics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Criteria {
    #[serde(flatten)]
    pub rule: Rule,
    /// Lags 1..=L of the residual autocorrelation reported as a diagnostic.
    pub whiteness_lags: usize,
}

impl Default for Criteria {
    fn default() -> Self {
        Self {
            rule: Rule::default(),
            whiteness_lags: super::residual::DEFAULT_LAGS,
        }
    }
}

/// How sure the tool is, in numbers and in words.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Confidence {
    pub statement: String,
    /// Validation improvement of the chosen (or best) candidate.
    pub best_improvement: f64,
    /// The best other candidate and its improvement: a close runner-up means the data do
    /// not separate the two explanations well.
    pub runner_up: Option<String>,
    pub runner_up_improvement: Option<f64>,
    /// Effects the data do not tell apart: the one that passed the decision rule first,
    /// then its rivals; `effect` is then `null`. Absent when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub not_distinguishable: Vec<String>,
}

/// One line of a residual's spectrum: its frequency (Hz) and its share of the residual's
/// power.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpectralLine {
    pub frequency: f64,
    pub share: f64,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// `wrist` or `friction_rig`.
    pub kind: String,
    pub data: DataSource,
    /// Samples used (fit + validation).
    pub samples: usize,
    pub fit_samples: usize,
    pub validation_samples: usize,
    pub fit_window: Window,
    pub validation_window: Window,
    /// How the data were prepared (exclusions, derivatives, sign conventions).
    pub method: Vec<String>,
    pub baseline: ModelSummary,
    /// Rig settings declared uncertain and calibrated (wrist records).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub settings: Vec<Setting>,
    /// Correlation of the baseline's validation-and-fit residual with candidate signals
    /// (pressure, velocity, position, direction, ...), per column.
    pub residual_correlations: BTreeMap<String, Values>,
    /// The strongest lines of the baseline's fit-window residual spectrum, per column
    /// (wrist records; absent for the friction rig).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub residual_spectrum: BTreeMap<String, Vec<SpectralLine>>,
    pub candidates: Vec<Candidate>,
    /// Candidates the first round's score test did not fit (wrist records).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub screened_out: Vec<ScreenedOut>,
    pub criteria: Criteria,
    /// The first effect of `effects`, or `null` when none earns its place.
    pub effect: Option<String>,
    /// Every effect the forward selection accepted, in order (`[]` when none).
    #[serde(default)]
    pub effects: Vec<EffectStep>,
    /// The model the tool recommends: the baseline extended by every effect of `effects`,
    /// or the baseline itself when none.
    pub after: ModelSummary,
    pub confidence: Confidence,
    /// When rivals stay indistinguishable: the experiment that would separate them best.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub suggested_experiment: Option<Suggestion>,
    /// When no effect is named and the best candidate falls short of the rule only by its
    /// t test or its number of blocks (wrist records): the record length that would decide.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub longer_record: Option<LongerRecord>,
    /// Path of the calibrated rig TOML (`docs/formats.md` section 2), or null when none is
    /// written (the friction rig's cylinder is not a wrist axis).
    pub calibrated_parameters: Option<String>,
}

impl Report {
    /// Writes the report as pretty JSON, atomically (whole or not at all).
    pub fn write(&self, path: &Path) -> Result<(), FileError> {
        write_atomically(path, |w| {
            serde_json::to_writer_pretty(&mut *w, self).map_err(std::io::Error::other)?;
            writeln!(w)
        })
    }
}

/// Relative drop from `before` to `after` (0.25 = 25 % lower).
pub fn improvement(before: f64, after: f64) -> f64 {
    if before > 0.0 {
        (before - after) / before
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn untagged_windows_serialise_as_the_format_says() {
        let time = serde_json::to_string(&Window::Time([0.0, 2.8])).unwrap();
        assert_eq!(time, "[0.0,2.8]");
        let runs = serde_json::to_string(&Window::Runs { runs: vec![1, 2] }).unwrap();
        assert_eq!(runs, r#"{"runs":[1,2]}"#);
        let one = serde_json::to_string(&DataSource::One("a.csv".into())).unwrap();
        assert_eq!(one, r#""a.csv""#);
    }
}
