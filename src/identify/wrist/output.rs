//! What a wrist identification hands back: the JSON report of `docs/formats.md` section 3 and
//! the calibrated rig settings (the PNG plots: `plots.rs`).

use std::collections::BTreeMap;
use std::path::Path;

use super::pipeline::{rmse, whiteness, Identification, Scored};
use crate::identify::report::{
    Candidate, Confidence, DataSource, EffectStep, ModelSummary, Report, ScreenedOut, Setting,
    SpectralLine, Values, Window,
};
use crate::identify::residual;

impl Identification {
    /// The scored model the tool recommends: the last accepted effect's, or the baseline.
    pub fn after(&self) -> &Scored {
        self.steps.last().map_or(&self.baseline, |s| &s.scored)
    }

    /// The fit (`which` 0) or validation (1) window of the report: the record's, or one
    /// per record.
    fn window(&self, which: usize) -> Window {
        match self.windows.as_slice() {
            [one] => Window::Time(one[which]),
            all => Window::Times(all.iter().map(|w| w[which]).collect()),
        }
    }

    /// The first accepted effect's name.
    pub fn effect(&self) -> Option<&'static str> {
        self.steps.first().map(|s| s.candidate.effect)
    }

    /// Every accepted effect's name, in order.
    pub fn effects(&self) -> Vec<&'static str> {
        self.steps.iter().map(|s| s.candidate.effect).collect()
    }

    /// The report (`docs/formats.md` section 3); `calibrated` is where the calibrated rig TOML
    /// is written, if anywhere.
    pub fn report(&self, data: &[String], calibrated: Option<&Path>, lags: usize) -> Report {
        let candidates: Vec<Candidate> = self
            .candidates
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let summary = summary(&f.scored, lags, &self.noise);
                Candidate {
                    effect: f.candidate.effect.to_string(),
                    form: f.candidate.form.to_string(),
                    description: f.candidate.description.to_string(),
                    parameters: summary.parameters,
                    standard_errors: summary.standard_errors,
                    rmse: summary.rmse,
                    validation_rmse: summary.validation_rmse,
                    residual_whiteness: summary.residual_whiteness,
                    residual_autocorrelation_mean_square: summary
                        .residual_autocorrelation_mean_square,
                    bic: summary.bic,
                    residual_score: f.residual_score,
                    rank: self.ranks[i],
                    validation_improvement: f.evidence.gain,
                    accepted: self.accepted == Some(i),
                    verdict: self.verdicts[i].clone(),
                    evidence: Some(f.evidence),
                }
            })
            .collect();
        // The runner-up: the best candidate other than the accepted one, or, when none is
        // accepted, other than the best.
        let mut ranked: Vec<&Candidate> = candidates.iter().collect();
        ranked.sort_by(|a, b| {
            b.validation_improvement
                .total_cmp(&a.validation_improvement)
        });
        let best = ranked
            .first()
            .map_or(f64::NEG_INFINITY, |c| c.validation_improvement);
        let chosen = self.accepted.map(|i| candidates[i].validation_improvement);
        let runner_up = match self.effect() {
            Some(e) => ranked.iter().find(|c| c.effect != e),
            None => ranked.get(1),
        }
        .map(|c| (*c).clone());
        let statement = confidence(self, chosen.unwrap_or(best), runner_up.as_ref());
        let fit_samples = self.baseline.fit.samples.len();
        let validation_samples = self.baseline.validation.samples.len();
        Report {
            kind: "wrist".to_string(),
            data: match data {
                [one] => DataSource::One(one.clone()),
                _ => DataSource::Many(data.to_vec()),
            },
            samples: fit_samples + validation_samples,
            fit_samples,
            validation_samples,
            fit_window: self.window(0),
            validation_window: self.window(1),
            method: self.method.clone(),
            baseline: summary(&self.baseline, lags, &self.noise),
            settings: self
                .settings
                .iter()
                .map(|(name, declared, u)| {
                    let calibrated = self.after().values.get(name).copied().unwrap_or(*declared);
                    if crate::variables::uncertainty_is_absolute(name) {
                        let unit = crate::variables::by_name(name).map_or("", |v| v.unit);
                        Setting::absolute(name, unit, *declared, calibrated, *u)
                    } else {
                        Setting::relative(name, *declared, calibrated, *u)
                    }
                })
                .collect(),
            residual_correlations: correlations(self),
            residual_spectrum: spectrum(self),
            candidates,
            screened_out: self
                .screened_out
                .iter()
                .map(|&(c, residual_score, rank)| ScreenedOut {
                    effect: c.effect.to_string(),
                    form: c.form.to_string(),
                    residual_score,
                    rank,
                })
                .collect(),
            criteria: super::pipeline::criteria_for(
                &crate::identify::report::Criteria {
                    whiteness_lags: lags,
                    ..Default::default()
                },
                self.observation,
            ),
            effect: self.effect().map(str::to_string),
            effects: self
                .steps
                .iter()
                .map(|step| {
                    let s = summary(&step.scored, lags, &self.noise);
                    let all: Vec<String> = s.parameters.keys().cloned().collect();
                    let own = super::names::own_names(&step.candidate, &all);
                    EffectStep {
                        effect: step.candidate.effect.to_string(),
                        form: step.candidate.form.to_string(),
                        parameters: own.iter().map(|n| (n.clone(), s.parameters[n])).collect(),
                        validation_rmse: s.validation_rmse,
                        evidence: step.evidence,
                    }
                })
                .collect(),
            after: summary(self.after(), lags, &self.noise),
            confidence: Confidence {
                statement,
                best_improvement: chosen.unwrap_or(best),
                runner_up_improvement: runner_up.as_ref().map(|c| c.validation_improvement),
                runner_up: runner_up.map(|c| c.effect),
                not_distinguishable: self
                    .not_distinguishable
                    .iter()
                    .map(|e| e.to_string())
                    .collect(),
            },
            suggested_experiment: self.suggested_experiment.clone(),
            longer_record: self.longer_record.clone(),
            calibrated_parameters: calibrated.map(|p| p.display().to_string()),
        }
    }
}

fn summary(s: &Scored, lags: usize, noise: &[f64]) -> ModelSummary {
    let (fraction, mean_square, acf) = whiteness(&s.validation, lags);
    let n: usize = s.fit.residuals.iter().map(Vec::len).sum();
    ModelSummary {
        parameters: s.values.clone(),
        standard_errors: s.standard_errors.clone(),
        rmse: rmse(&s.fit),
        validation_rmse: rmse(&s.validation),
        residual_whiteness: fraction,
        residual_autocorrelation_mean_square: mean_square,
        residual_autocorrelation: acf,
        bic: crate::identify::fit::bic(s.fit_sum_of_squares, n, s.fitted_count),
        residual_cross_axis: super::cross_axis::of_model(&s.fit, &s.validation, noise)
            .map(|z| super::cross_axis::common_part(&z)),
    }
}

/// Correlation of the baseline's fit residual (per column) with model signals: measured
/// position, its rate, and the other columns.
fn correlations(id: &Identification) -> BTreeMap<String, Values> {
    let p = &id.baseline.fit;
    let mut out = BTreeMap::new();
    for (c, name) in p.columns.iter().enumerate() {
        let mut values = Values::new();
        for (d, other) in p.columns.iter().enumerate() {
            values.insert(
                format!("predicted {other}"),
                residual::correlation(&p.residuals[c], &p.predicted[d]),
            );
        }
        let steps: Vec<f64> = (0..p.samples.len())
            .map(|k| {
                let s = p.segment_starts.partition_point(|&a| a <= k);
                (k - p.segment_starts[s - 1]) as f64
            })
            .collect();
        values.insert(
            "samples since restart".to_string(),
            residual::correlation(&p.residuals[c], &steps),
        );
        for (signal, series) in &id.signals {
            let at: Vec<f64> = p.samples.iter().map(|&k| series[k]).collect();
            values.insert(signal.clone(), residual::correlation(&p.residuals[c], &at));
        }
        out.insert(name.clone(), values);
    }
    out
}

/// The median sampling interval of the records, s.
pub fn sampling_interval(times: &[f64]) -> f64 {
    let mut d: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The three strongest lines of the baseline's fit-window residual, per column.
fn spectrum(id: &Identification) -> BTreeMap<String, Vec<SpectralLine>> {
    let dt = sampling_interval(&id.times);
    let p = &id.baseline.fit;
    p.columns
        .iter()
        .zip(&p.residuals)
        .map(|(name, r)| {
            let lines = super::signals::strongest_lines(r, dt, 3)
                .into_iter()
                .map(|l| SpectralLine {
                    frequency: l.frequency,
                    share: l.share,
                })
                .collect();
            (name.clone(), lines)
        })
        .collect()
}

fn confidence(id: &Identification, chosen: f64, runner_up: Option<&Candidate>) -> String {
    let data = if id.observation.pressures() {
        "position and pressures measured (restarts from the full state)"
    } else {
        "position only (pressures estimated by the model between restarts: an effect that \
         acts only on the pressures is seen through the position alone, less sure)"
    };
    let runner = runner_up.map_or(String::new(), |c| {
        format!(
            "; runner-up {} at {:.1} %",
            c.effect,
            100.0 * c.validation_improvement
        )
    });
    if let Some((first, rivals)) = id.not_distinguishable.split_first() {
        return format!(
            "no effect named: {first} passes the decision rule (validation error {:.1} % \
             lower) but the record does not tell it apart from {}; {data}",
            100.0 * chosen,
            rivals.join(", ")
        );
    }
    match id.effect() {
        Some(_) => format!(
            "added in turn, each against the model before it on the validation window: {}{runner}; {data}",
            id.steps
                .iter()
                .map(|s| format!(
                    "{} ({}: {})",
                    s.candidate.effect,
                    s.candidate.form,
                    s.evidence.describe()
                ))
                .collect::<Vec<_>>()
                .join("; then ")
        ),
        None => format!(
            "no effect earns its place: the best candidate lowers the validation error by \
             {:.1} %{runner}; {data}",
            100.0 * chosen
        ),
    }
}
