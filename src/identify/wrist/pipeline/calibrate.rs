//! Step 1, calibrate: the paper's model fitted to the fit window with the uncertain
//! friction of Fig. 4 and the rig settings declared uncertain, and the rival "no effect, a
//! setting is off" that every effect must beat.

use super::calibrated::{BOUND_HIGH, BOUND_LOW, CALIBRATED, DEFAULT_UNCERTAINTY, SETTING_REACH};
use super::problem::{Bounds, Problem, Scored};
use super::starts::{equation_error_start, mean_start};
use super::{IdentifyError, Options};
use crate::identify::report::Values;
use crate::identify::wrist::names::value_of;
use crate::model::WristParams;
use crate::variables::AXIS_NAMES;

/// The settings calibrated on the measured `axes`: the per-axis defaults of
/// [`DEFAULT_UNCERTAINTY`] (with `defaults`) and every declared one, by FMU name, with
/// their relative uncertainties (a declared one replaces the default; 0 takes a default
/// out).
///
/// From the position alone the defaults are not calibrated with the baseline but make a
/// rival: the orifice area shapes the motion only through the chamber pressures, as every
/// leak, line and heat exchange does. Calibrated within +-10 % in the baseline it took half
/// of a seal leak's gain on the 8 s one-axis record (-26 % instead of -47 %,
/// tests/identify/identify_wrist_data.rs); held at its declared value with no rival, an orifice at
/// 0.8 of declared was named a line (tube_dynamics) on null and leak records of the survey.
/// So the baseline holds it, and the model "no effect, the orifice off" (within
/// [`SETTING_REACH`] uncertainties, `settings_rival`) is a rival every effect named from
/// the position must beat significantly.
pub(super) fn uncertain_settings(
    declared: &[(String, f64)],
    axes: &[usize],
    defaults: bool,
) -> Vec<(String, f64)> {
    let defaults: &[(&str, f64)] = if defaults { &DEFAULT_UNCERTAINTY } else { &[] };
    let mut out: Vec<(String, f64)> = axes
        .iter()
        .flat_map(|&i| {
            defaults
                .iter()
                .map(move |(p, u)| (format!("{}.{p}", AXIS_NAMES[i]), *u))
        })
        .collect();
    for (name, u) in declared {
        out.retain(|(n, _)| n != name);
        let axis_measured = name
            .split_once('.')
            .is_none_or(|(prefix, _)| axes.iter().any(|&i| AXIS_NAMES[i] == prefix));
        if *u > 0.0 && axis_measured {
            out.push((name.clone(), *u));
        }
    }
    out
}

/// The bounds of the uncertain `settings` (name, uncertainty): `reach` times the
/// uncertainty either side of the rig's value (relative, or absolute for
/// settings whose uncertainty is absolute, `variables::uncertainty_is_absolute`).
pub(super) fn setting_bounds<'s>(
    rig: &'s WristParams,
    settings: &'s [(String, f64)],
    reach: f64,
) -> impl Iterator<Item = (String, f64, f64)> + 's {
    settings.iter().map(move |(n, u)| {
        let v = value_of(rig, n);
        let r = reach * u;
        if crate::variables::uncertainty_is_absolute(n) {
            (n.clone(), v - r, v + r)
        } else {
            (n.clone(), v * (1.0 - r).max(0.05), v * (1.0 + r))
        }
    })
}

/// The calibrated baseline: the paper's model with the uncertain friction of each measured
/// axis and the settings declared uncertain fitted to the fit window.
pub(super) struct Baseline {
    pub scored: Scored,
    /// The parameters calibrated, by FMU name, and their values.
    pub names: Vec<String>,
    pub values: Vec<f64>,
    /// Those of them that ended at a bound of the calibration.
    pub at_bound: Vec<String>,
    /// The settings calibrated as uncertain (name, relative uncertainty), and those the
    /// settings' rival calibrates (from the position alone also the defaults the baseline
    /// holds).
    pub settings: Vec<(String, f64)>,
    pub rival_settings: Vec<(String, f64)>,
    /// The calibration's second start (with pressures the equation error of eq. 9), by
    /// name.
    pub second_start: Values,
    /// What the calibration did, for the report's method.
    pub note: String,
}

/// The calibrated baseline with its uncertain `settings` (name, relative uncertainty) free
/// within [`SETTING_REACH`] uncertainties instead of one, from the baseline's `values` of
/// `names`: the explanation "no effect, a setting is off" that an effect must beat. Also
/// the wide bounds, for a selection from it; the problem keeps its own.
pub(super) fn settings_rival(
    problem: &mut Problem,
    rig: &WristParams,
    names: &[String],
    values: &[f64],
    settings: &[(String, f64)],
) -> Option<(Scored, Bounds)> {
    let narrow = problem.bounds.clone();
    let wide: Vec<(String, f64, f64)> = setting_bounds(rig, settings, SETTING_REACH).collect();
    problem.bounds = narrow
        .iter()
        .map(|b| wide.iter().find(|w| w.0 == b.0).unwrap_or(b).clone())
        .collect();
    // A setting the baseline held at its declared value joins the calibration from there.
    let (mut names, mut values) = (names.to_vec(), values.to_vec());
    for w in &wide {
        if !names.contains(&w.0) {
            names.push(w.0.clone());
            values.push(value_of(rig, &w.0));
            problem.bounds.push(w.clone());
        }
    }
    let names = names.as_slice();
    let (params, theta) = problem.calibrate(rig, names, &[values], 12);
    let scored = problem
        .score(
            params,
            names.iter().cloned().zip(theta.iter().copied()).collect(),
        )
        .map(|mut scored| {
            scored.fitted_count = names.len();
            let scales: Vec<f64> = names.iter().map(|n| value_of(rig, n)).collect();
            scored.standard_errors =
                problem.standard_errors(rig, names, &theta, &scales, &|t: &[f64]| {
                    problem.bounded(names, t)
                });
            scored
        });
    let wide = std::mem::replace(&mut problem.bounds, narrow);
    scored.map(|s| (s, wide))
}

/// Calibrates the baseline on `axes` (Levenberg-Marquardt from the rig's values and a
/// second start: with pressures the equation-error estimate of eq. 9, from the position
/// alone the friction 20 % higher) and sets the problem's bounds and declared settings.
pub(super) fn baseline(
    problem: &mut Problem,
    rig: &WristParams,
    axes: &[usize],
    options: &Options,
) -> Result<Baseline, IdentifyError> {
    let pressures = problem.observation.pressures();
    let friction: Vec<String> = axes
        .iter()
        .flat_map(|&i| CALIBRATED.map(|p| format!("{}.{p}", AXIS_NAMES[i])))
        .collect();
    let settings = uncertain_settings(&options.uncertainty, axes, pressures);
    let rival_settings = uncertain_settings(&options.uncertainty, axes, true);
    let names: Vec<String> = friction
        .iter()
        .cloned()
        .chain(settings.iter().map(|s| s.0.clone()))
        .collect();
    let nominal: Vec<f64> = names.iter().map(|n| value_of(rig, n)).collect();
    problem.declared = settings
        .iter()
        .map(|(n, _)| (n.clone(), value_of(rig, n)))
        .collect();
    problem.bounds = friction
        .iter()
        .map(|n| {
            let v = value_of(rig, n);
            (n.clone(), BOUND_LOW * v, BOUND_HIGH * v)
        })
        .chain(setting_bounds(rig, &settings, 1.0))
        .collect();
    let second = if pressures {
        mean_start(problem.parts.iter().filter_map(|part| {
            equation_error_start(part.record, part.fit.end, &part.params(rig), &names)
        }))
    } else {
        None
    }
    .unwrap_or_else(|| {
        names
            .iter()
            .zip(&nominal)
            .map(|(n, v)| if friction.contains(n) { 1.2 * v } else { *v })
            .collect()
    });
    let second_start: Values = names.iter().cloned().zip(second.clone()).collect();
    let (calibrated, values) = problem.calibrate(rig, &names, &[nominal.clone(), second], 12);
    let note = format!(
        "baseline calibrated on the fit window (friction within {BOUND_LOW}-{BOUND_HIGH} x \
         the rig values; each setting declared uncertain within its uncertainty): {}",
        moved(&names, &nominal, &values)
    );
    let scored = scored_with_errors(problem, rig, calibrated, &names, &values)
        .ok_or(IdentifyError::BaselineNotSimulated)?;
    let at_bound = problem.at_bound(&names, &values);
    Ok(Baseline {
        scored,
        names,
        values,
        at_bound,
        settings,
        rival_settings,
        second_start,
        note,
    })
}

/// How much lower the fit window's sum of squares must be for [`polished`] to replace the
/// baseline: one per cent, far above the fits' own tolerance ([`super::problem::TOLERANCE`]).
pub(super) const POLISH_MARGIN: f64 = 0.01;

/// The baseline calibrated again from the first round's fits, when one of them shows that
/// the calibration stopped short: each candidate's fit refits the baseline's parameters
/// too, and those values, with no effect, may fit the fit window better than the calibrated
/// baseline (the friction levels stuck at a bound of the calibration from both its starts,
/// on a survey record where every candidate, a leak fitted to nothing among them, gained
/// about 30 % over it, and none could be told apart). Then Levenberg-Marquardt runs again
/// from the best of those values, and the result replaces the baseline when its fit-window
/// sum of squares is lower by [`POLISH_MARGIN`]; only the fit window decides.
pub(super) fn polished(
    problem: &Problem,
    rig: &WristParams,
    base: &Baseline,
    fits: &[super::state::FittedCandidate],
) -> Option<Baseline> {
    use rayon::prelude::*;
    let reference = base.scored.fit_sum_of_squares;
    let starts: Vec<Vec<f64>> = fits
        .iter()
        .map(|f| {
            base.names
                .iter()
                .zip(&base.values)
                .map(|(n, &v)| f.scored.values.get(n).copied().unwrap_or(v))
                .collect()
        })
        .collect();
    let (start, ss) = starts
        .par_iter()
        .map(|s| {
            let params =
                crate::identify::wrist::names::with_values(&base.scored.params, &base.names, s);
            (s, problem.sum_of_squares(&params))
        })
        .filter(|(_, ss)| ss.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    if ss >= (1.0 - POLISH_MARGIN) * reference {
        return None;
    }
    let (params, values) = problem.calibrate(rig, &base.names, std::slice::from_ref(start), 12);
    let scored = scored_with_errors(problem, rig, params, &base.names, &values)?;
    if scored.fit_sum_of_squares >= (1.0 - POLISH_MARGIN) * reference {
        return None;
    }
    let note = format!(
        "the baseline calibrated again from the first round's fits (its fit-window sum of \
         squares {reference:.4e} -> {:.4e}): {}",
        scored.fit_sum_of_squares,
        moved(&base.names, &base.values, &values)
    );
    Some(Baseline {
        at_bound: problem.at_bound(&base.names, &values),
        scored,
        values,
        names: base.names.clone(),
        settings: base.settings.clone(),
        rival_settings: base.rival_settings.clone(),
        second_start: base.second_start.clone(),
        note,
    })
}

/// A calibrated baseline `params` (`values` of `names`) scored on both windows, with its
/// standard errors (differences scaled by the rig's values); `None` when it cannot be
/// simulated.
fn scored_with_errors(
    problem: &Problem,
    rig: &WristParams,
    params: WristParams,
    names: &[String],
    values: &[f64],
) -> Option<Scored> {
    let mut scored = problem.score(params, names.iter().cloned().zip(values.to_vec()).collect())?;
    scored.fitted_count = names.len();
    let nominal: Vec<f64> = names.iter().map(|n| value_of(rig, n)).collect();
    scored.standard_errors =
        problem.standard_errors(rig, names, values, &nominal, &|t: &[f64]| {
            problem.bounded(names, t)
        });
    Some(scored)
}

/// `name from -> to` for each calibrated parameter, for the method's notes.
fn moved(names: &[String], from: &[f64], to: &[f64]) -> String {
    names
        .iter()
        .zip(from.iter().zip(to))
        .map(|(n, (a, b))| format!("{n} {a:.4e} -> {b:.4e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
