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

/// The acceptance rule, stated in the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Criteria {
    /// A candidate must lower the validation RMSE by at least this fraction.
    pub min_validation_improvement: f64,
    /// And have a lower BIC than the baseline.
    pub require_lower_bic: bool,
    /// And a whiter validation residual: mean r_k^2 lower, and, where the candidate's
    /// residual is nearly white ([`NEAR_WHITE`]), the whiteness fraction not lower by more
    /// than one lag in `whiteness_lags` (the fraction counts lags, so on a strongly coloured
    /// residual chance decides it: a sensor-lag fit with mean r^2 100 times lower was
    /// refused over 1 lag in 20).
    pub require_whiter_residual: bool,
    pub whiteness_lags: usize,
    /// The blocked out-of-sample rule (`evidence.rs`) of the forward selection, which the
    /// friction rig decides by (wrist records still by the margins above).
    pub rule: Rule,
}

impl Default for Criteria {
    /// 10 %: far above what the extra parameters of a wrong candidate gain on data they did
    /// not see (in the null test of `tests/identify_friction_rig.rs`, Fig. 4 friction with
    /// drift and coloured noise, every candidate gains less than 1 %), small enough not to
    /// miss an effect of half the size of the issue's 20-30 % cases.
    fn default() -> Self {
        Self {
            min_validation_improvement: 0.10,
            require_lower_bic: true,
            require_whiter_residual: true,
            whiteness_lags: super::residual::DEFAULT_LAGS,
            rule: Rule::default(),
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
    /// Correlation of the baseline's validation-and-fit residual with candidate signals
    /// (pressure, velocity, position, direction, ...), per column.
    pub residual_correlations: BTreeMap<String, Values>,
    /// The strongest lines of the baseline's fit-window residual spectrum, per column
    /// (wrist records; absent for the friction rig).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub residual_spectrum: BTreeMap<String, Vec<SpectralLine>>,
    pub candidates: Vec<Candidate>,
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

/// What the decision rule needs of a model, reduced to one scalar error (for several
/// columns the caller combines them, e.g. RMSE normalised by noise level).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    pub validation_rmse: f64,
    pub bic: f64,
    pub whiteness: f64,
    pub mean_square_autocorrelation: f64,
    /// What a white residual of the same length gives as `mean_square_autocorrelation`
    /// (1/N: each r_k of white noise has variance 1/N).
    pub white_mean_square: f64,
}

/// The verdict on each candidate and the index of the accepted one: the candidate with the
/// lowest validation error is accepted when it passes every criterion; otherwise none is
/// (a tool that always names an effect is wrong).
pub fn decide(
    criteria: &Criteria,
    baseline: &Score,
    candidates: &[Score],
) -> (Option<usize>, Vec<String>) {
    let verdicts: Vec<(bool, String)> = candidates
        .iter()
        .map(|c| check(criteria, baseline, c))
        .collect();
    let best = (0..candidates.len()).min_by(|&a, &b| {
        candidates[a]
            .validation_rmse
            .total_cmp(&candidates[b].validation_rmse)
    });
    let accepted = best.filter(|&i| verdicts[i].0);
    let texts = verdicts
        .into_iter()
        .enumerate()
        .map(|(i, (passes, text))| match (Some(i) == accepted, passes) {
            (true, _) => format!("accepted: {text}"),
            (false, true) => {
                format!("passes the criteria but another candidate validates better: {text}")
            }
            (false, false) => format!("rejected: {text}"),
        })
        .collect();
    (accepted, texts)
}

/// The count of lags inside the band says whether a residual is white only where it nearly
/// is: a mean r_k^2 within this factor of white noise's 1/N. Beyond it both models' lags
/// are far outside the band and the count is where an oscillating autocovariance happens
/// to cross zero (three runs at several supply pressures with a pressure-dependent
/// friction: the right candidate's mean r^2 31 times lower, yet 0.00 of its lags inside
/// against the baseline's 0.17, with mean r^2 some 10^5 times white noise's).
const NEAR_WHITE: f64 = 10.0;

fn check(criteria: &Criteria, baseline: &Score, c: &Score) -> (bool, String) {
    let improvement = improvement(baseline.validation_rmse, c.validation_rmse);
    let mut failed = Vec::new();
    if improvement < criteria.min_validation_improvement {
        failed.push(format!(
            "validation RMSE {:.1} % lower, needs {:.0} %",
            100.0 * improvement,
            100.0 * criteria.min_validation_improvement
        ));
    }
    if criteria.require_lower_bic && c.bic >= baseline.bic {
        failed.push(format!(
            "BIC {:.1} not below the baseline's {:.1}",
            c.bic, baseline.bic
        ));
    }
    let one_lag = 1.0 / criteria.whiteness_lags.max(1) as f64;
    let near_white = c.mean_square_autocorrelation <= NEAR_WHITE * c.white_mean_square;
    let fewer_inside = near_white && c.whiteness + one_lag < baseline.whiteness - 1e-12;
    if criteria.require_whiter_residual
        && (fewer_inside || c.mean_square_autocorrelation >= baseline.mean_square_autocorrelation)
    {
        failed.push(format!(
            "residual not whiter (whiteness {:.2} vs {:.2}, mean r^2 {:.3} vs {:.3})",
            c.whiteness,
            baseline.whiteness,
            c.mean_square_autocorrelation,
            baseline.mean_square_autocorrelation
        ));
    }
    if failed.is_empty() {
        (
            true,
            format!(
                "validation RMSE {:.1} % lower, BIC {:.1} lower, residual whiter",
                100.0 * improvement,
                baseline.bic - c.bic
            ),
        )
    } else {
        (false, failed.join("; "))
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

    /// A score of a validation window of 1000 samples.
    fn score(rmse: f64, bic: f64, white: f64, ms: f64) -> Score {
        Score {
            validation_rmse: rmse,
            bic,
            whiteness: white,
            mean_square_autocorrelation: ms,
            white_mean_square: 1e-3,
        }
    }

    #[test]
    fn accepts_only_a_clear_winner() {
        let criteria = Criteria::default();
        let baseline = score(1.0, 100.0, 0.2, 0.5);
        let good = score(0.7, 50.0, 0.3, 0.3);
        let small = score(0.95, 90.0, 0.3, 0.3);
        let (chosen, verdicts) = decide(&criteria, &baseline, &[small, good]);
        assert_eq!(chosen, Some(1));
        assert!(verdicts[0].starts_with("rejected"), "{verdicts:?}");
        let (chosen, _) = decide(&criteria, &baseline, &[small]);
        assert_eq!(chosen, None);
    }

    #[test]
    fn only_the_best_validating_candidate_is_accepted() {
        let criteria = Criteria::default();
        let baseline = score(1.0, 100.0, 0.2, 0.5);
        let good = score(0.8, 50.0, 0.3, 0.3);
        let better = score(0.6, 60.0, 0.3, 0.3);
        let (chosen, verdicts) = decide(&criteria, &baseline, &[good, better]);
        assert_eq!(chosen, Some(1));
        assert!(verdicts[0].starts_with("passes"), "{verdicts:?}");
    }

    #[test]
    fn a_better_error_with_a_more_coloured_residual_is_rejected() {
        let criteria = Criteria::default();
        let baseline = score(1.0, 100.0, 0.2, 0.5);
        let coloured = score(0.5, 10.0, 0.1, 0.6);
        assert_eq!(decide(&criteria, &baseline, &[coloured]).0, None);
    }

    #[test]
    fn a_nearly_white_residual_may_have_one_lag_fewer_inside_the_band_not_two() {
        let criteria = Criteria::default();
        let lag = 1.0 / criteria.whiteness_lags as f64;
        // Mean r_k^2 of 5e-3: five times white noise's 1/N.
        let baseline = score(1.0, 100.0, 0.9, 8e-3);
        let one_fewer = score(0.3, 10.0, 0.9 - lag, 5e-3);
        assert_eq!(decide(&criteria, &baseline, &[one_fewer]).0, Some(0));
        let two_fewer = score(0.3, 10.0, 0.9 - 2.0 * lag, 5e-3);
        assert_eq!(decide(&criteria, &baseline, &[two_fewer]).0, None);
    }

    #[test]
    fn far_from_white_the_lag_count_does_not_decide_only_the_coloured_power() {
        let criteria = Criteria::default();
        let baseline = score(1.0, 100.0, 0.17, 1832.0);
        let none_inside = score(0.45, 10.0, 0.0, 58.0);
        assert_eq!(decide(&criteria, &baseline, &[none_inside]).0, Some(0));
        let more_coloured = score(0.45, 10.0, 0.5, 1900.0);
        assert_eq!(decide(&criteria, &baseline, &[more_coloured]).0, None);
    }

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
