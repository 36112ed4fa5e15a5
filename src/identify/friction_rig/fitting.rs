//! Fitting a friction model: starts, Levenberg-Marquardt, parameters at their bounds.

use super::*;

/// Starts of the multi-start fit: the Fig. 4 law is not convex in (fs, fv) (the plateau
/// edge moves across the data), so a grid over them, the levels from the data.
pub(super) fn starts(
    parameters: &[Parameter],
    friction_level: f64,
    from: Option<&[f64]>,
) -> Vec<Vec<f64>> {
    let mut starts = Vec::new();
    for (rate, plateau) in [
        (30.0, 1e-3),
        (30.0, 5e-3),
        (300.0, 1e-3),
        (300.0, 5e-3),
        (3000.0, 5e-3),
    ] {
        {
            let mut s: Vec<f64> = parameters.iter().map(|p| p.start).collect();
            s[0] = 0.5 * friction_level;
            s[1] = 0.5 * friction_level;
            s[2] = rate;
            s[3] = plateau;
            starts.push(s);
        }
    }
    if let Some(previous) = from {
        let mut s: Vec<f64> = parameters.iter().map(|p| p.start).collect();
        s[..previous.len()].copy_from_slice(previous);
        starts.push(s);
    }
    starts
}

/// Whether the fitted value `v` of `p` sits at its bound 0 (within a millionth of its
/// scale): a one-sided estimate without a standard error.
pub(super) fn at_bound(p: &Parameter, v: f64) -> bool {
    p.non_negative && v <= p.scale * 1e-6
}

/// The baseline extended by `effects`, fitted to the fit samples, from the grid of
/// [`starts`] and, if given, from `previous` (the parameters of a model with the first
/// effects of `effects`; the rest start at "absent").
pub(super) fn fit_model(
    effects: &[Effect],
    samples: &[Sample],
    mid: f64,
    previous: Option<&[f64]>,
) -> Fitted {
    let mut parameters = baseline_parameters();
    for e in effects {
        parameters.extend(e.parameters());
    }
    let fitted: Vec<&Sample> = samples.iter().filter(|s| s.used && !s.validation).collect();
    let residual = |theta: &[f64], out: &mut [f64]| {
        for (o, s) in out.iter_mut().zip(&fitted) {
            *o = s.friction - predict(effects, theta, s, mid);
        }
    };
    let level = median(fitted.iter().map(|s| s.friction.abs()).collect());
    // A model that extends a fitted one by a further effect starts where that one ended
    // (its Fig. 4 shape is found; the grid is for the baseline's non-convex (fs, fv)).
    let starts = match previous {
        Some(p) if effects.len() > 1 => {
            let mut s: Vec<f64> = parameters.iter().map(|q| q.start).collect();
            s[..p.len()].copy_from_slice(p);
            vec![s]
        }
        _ => starts(&parameters, level, previous),
    };
    let fit = fit::multi_start(&residual, fitted.len(), &parameters, &starts);
    let steps: Vec<f64> = parameters
        .iter()
        .zip(&fit.params)
        .map(|(p, v)| (v.abs() * 1e-4).max(p.scale * 1e-6))
        .collect();
    let standard_errors = fit::standard_errors(&residual, fitted.len(), &fit.params, &steps);
    let standard_errors = parameters
        .iter()
        .zip(&fit.params)
        .zip(standard_errors)
        .map(|((p, &v), e)| if at_bound(p, v) { f64::NAN } else { e })
        .collect();
    // A value at its bound is the bound (what is left is the transformation's rounding).
    let params: Vec<f64> = parameters
        .iter()
        .zip(&fit.params)
        .map(|(p, &v)| if at_bound(p, v) { 0.0 } else { v })
        .collect();
    let residual = samples
        .iter()
        .map(|s| s.friction - predict(effects, &params, s, mid))
        .collect();
    Fitted {
        effects: effects.to_vec(),
        names: parameters.iter().map(|p| p.name.clone()).collect(),
        params,
        fit,
        standard_errors,
        residual,
    }
}

/// The baseline (Fig. 4 law + B v) and `effect` fitted to friction samples from another
/// source than the rig's files (the sliding samples of a wrist record,
/// `identify/wrist/equation_error.rs`), as [`identify`] fits them: multi-start
/// Levenberg-Marquardt, the effect's fit started from the baseline's. Returns the
/// effect's fit: parameter names (the baseline's, then the effect's) and values.
pub fn fit_friction(effect: Effect, samples: &[Sample]) -> Option<(Vec<String>, Vec<f64>)> {
    let used: Vec<f64> = samples
        .iter()
        .filter(|s| s.used && !s.validation)
        .map(|s| s.position)
        .collect();
    if used.len() < 2 * (baseline_parameters().len() + effect.parameters().len()) {
        return None;
    }
    let mid = used.iter().sum::<f64>() / used.len() as f64;
    let baseline = fit_model(&[], samples, mid, None);
    let fitted = fit_model(&[effect], samples, mid, Some(&baseline.params));
    Some((fitted.names, fitted.params))
}

pub(super) fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
