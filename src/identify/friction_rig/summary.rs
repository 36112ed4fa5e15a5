//! What the report says of one fitted model: errors on the fit and validation runs,
//! residual whiteness, sensitivities and correlations.

use super::*;

/// Residual values of the used samples of one part, split into segments (contiguous used
/// samples of one run of one file).
pub(super) fn segments<'a>(
    samples: &[Sample],
    residual: &'a [f64],
    validation: bool,
) -> Vec<&'a [f64]> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    for i in 0..=samples.len() {
        let inside = i < samples.len() && samples[i].used && samples[i].validation == validation;
        let same = start.is_some_and(|s| {
            i < samples.len()
                && samples[s].file == samples[i].file
                && samples[s].run == samples[i].run
        });
        match (start, inside && (start.is_none() || same)) {
            (None, true) => start = Some(i),
            (Some(_), true) => {}
            (Some(s), false) => {
                out.push(&residual[s..i]);
                start = inside.then_some(i);
            }
            (None, false) => {}
        }
    }
    out
}

pub(super) fn rmse(samples: &[Sample], residual: &[f64], validation: bool) -> f64 {
    let (sum, n) = samples
        .iter()
        .zip(residual)
        .filter(|(s, _)| s.used && s.validation == validation)
        .fold((0.0, 0usize), |(sum, n), (_, r)| (sum + r * r, n + 1));
    (sum / n.max(1) as f64).sqrt()
}

pub(super) fn one(value: f64) -> Values {
    Values::from([(COLUMN.to_string(), value)])
}

pub(super) fn summary(m: &Fitted, samples: &[Sample], lags: usize) -> ModelSummary {
    let validation = segments(samples, &m.residual, true);
    let w = residual::whiteness(&validation, lags);
    let r = residual::autocorrelation(&validation, lags);
    ModelSummary {
        residual_cross_axis: None,
        parameters: m
            .names
            .iter()
            .cloned()
            .zip(m.params.iter().copied())
            .collect(),
        standard_errors: m
            .names
            .iter()
            .cloned()
            .zip(m.standard_errors.iter().copied())
            .filter(|(_, e)| e.is_finite())
            .collect(),
        rmse: one(rmse(samples, &m.residual, false)),
        validation_rmse: one(rmse(samples, &m.residual, true)),
        residual_whiteness: one(w.fraction_inside),
        residual_autocorrelation_mean_square: one(w.mean_square),
        residual_autocorrelation: [(COLUMN.to_string(), r)].into(),
        bic: m.fit.bic(),
    }
}

/// Sensitivities of the model output to every parameter of the candidate model (the
/// baseline's and the effect's own) at the fitted baseline with the effect absent, on the
/// used fit samples: the regressors of the score (Lagrange-multiplier) test. The baseline's
/// columns are included so that the effect's terms are judged net of what re-adjusting the
/// baseline parameters could do with them.
pub(super) fn sensitivities(
    effect: Effect,
    baseline: &[f64],
    samples: &[&Sample],
    mid: f64,
) -> Vec<Vec<f64>> {
    let mut parameters = baseline_parameters();
    parameters.extend(effect.parameters());
    let mut theta: Vec<f64> = baseline.to_vec();
    theta.extend(effect.parameters().iter().map(|p| p.start));
    (0..parameters.len())
        .map(|j| {
            let h = parameters[j].scale * 1e-4;
            let mut plus = theta.clone();
            plus[j] += h;
            samples
                .iter()
                .map(|s| {
                    (predict(&[effect], &plus, s, mid) - predict(&[effect], &theta, s, mid)) / h
                })
                .collect()
        })
        .collect()
}

/// Correlations of the baseline residual (used samples, fit and validation) with the
/// signals an engineer would look at first.
pub(super) fn correlations(samples: &[Sample], residual: &[f64]) -> Values {
    let used: Vec<(&Sample, f64)> = samples
        .iter()
        .zip(residual.iter().copied())
        .filter(|(s, _)| s.used)
        .collect();
    let e: Vec<f64> = used.iter().map(|u| u.1).collect();
    let signal = |f: fn(&Sample) -> f64| -> Vec<f64> { used.iter().map(|u| f(u.0)).collect() };
    let direction = |s: &Sample| s.velocity.signum();
    [
        ("pressure", signal(|s| s.pressure)),
        ("velocity", signal(|s| s.velocity)),
        ("position", signal(|s| s.position)),
        ("direction", signal(direction)),
        (
            "pressure_x_direction",
            signal(|s| s.pressure * s.velocity.signum()),
        ),
        (
            "position_x_direction",
            signal(|s| s.position * s.velocity.signum()),
        ),
    ]
    .into_iter()
    .map(|(name, sig)| (name.to_string(), residual::correlation(&e, &sig)))
    .collect()
}

/// The rule's thresholds in words, for the report's method.
pub fn rule_text(rule: &Rule) -> String {
    format!(
        "an effect must lower the pooled validation RMSE by {:.0} %, significantly over the blocks (one-sided paired t test on the log ratio of block sums of squares, p < {}) and in {:.0} % of them",
        100.0 * rule.min_gain,
        rule.alpha,
        100.0 * rule.min_share_improved
    )
}
