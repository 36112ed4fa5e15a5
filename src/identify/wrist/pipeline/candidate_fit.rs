//! One candidate fitted on top of the current model (the forward selection's unit of
//! work, `select.rs`): a grid over its strength and companions for the start, then
//! Levenberg-Marquardt on its parameters and every parameter fitted so far together.

use rayon::prelude::*;

use super::problem::{Problem, Scored, PATIENCE, PATIENCE_POSITION_ONLY, STEP, TOLERANCE};
use crate::identify::fit::{least_squares_with, Parameter};
use crate::identify::report::Values;
use crate::identify::wrist::candidates::{Candidate, Free, Scale};
use crate::identify::wrist::names::{candidate_names, range_of, with_fixed, with_values};
use crate::model::WristParams;
use crate::variables::AXIS_NAMES;

/// Candidate `c`: a grid over its strength with the baseline held, then Levenberg-Marquardt
/// on its strength and the baseline parameters together, from the best grid point, from
/// the best grid point of the settings at their declared values where the first is the
/// strength's floor and that one is not, and, if given, from the equation-error start
/// `from` (values by name; the others as at the grid point), in parallel; the lowest
/// fit-window error is kept. `baseline`: the calibrated parameters, the names of the
/// calibrated ones and their values.
pub(super) fn fit_candidate(
    problem: &Problem,
    c: &Candidate,
    axes: &[usize],
    baseline: (&WristParams, &[String], &[f64]),
    from: Option<&Values>,
) -> Option<(Scored, String)> {
    let (calibrated, names, values) = baseline;
    let cnames = candidate_names(c, axes);
    let (lo, hi) = c.range;
    let points = 7;
    let grid: Vec<f64> = (0..points)
        .map(|k| {
            let u = k as f64 / (points - 1) as f64;
            match c.scale {
                Scale::Logarithmic => (lo.ln() + u * (hi.ln() - lo.ln())).exp(),
                Scale::Linear => lo + u * (hi - lo),
            }
        })
        .collect();
    // A companion is per axis when the candidate is, else wrist-wide (the supply's volume).
    let prefixes: Vec<String> = if c.per_axis {
        axes.iter()
            .map(|&i| format!("{}.", AXIS_NAMES[i]))
            .collect()
    } else {
        vec![String::new()]
    };
    let companions: Vec<(String, f64, (f64, f64))> = c
        .free
        .iter()
        .flat_map(|f| {
            prefixes
                .iter()
                .map(move |p| (format!("{p}{}", f.name), f.start, f.range))
        })
        .collect();
    let companion_names: Vec<String> = companions.iter().map(|c| c.0.clone()).collect();
    // The grid runs over the strength and over every bounded companion (same value on
    // every axis): on a position-only line record the joint fit from the companion's
    // start alone stopped with the time constant at its floor and the line's error above
    // the baseline's.
    //
    // The grid runs from the current model and from the current model with the uncertain
    // settings back at their declared values: a setting the calibration moved to stand in
    // for the effect (an orifice area at 0.81 of declared on a record whose chambers
    // exchange heat) leaves the effect nothing to gain from the current model alone.
    let declared_values: Vec<f64> = names
        .iter()
        .zip(values)
        .map(|(n, &v)| {
            problem
                .declared
                .iter()
                .find(|d| d.0 == *n)
                .map_or(v, |d| d.1)
        })
        .collect();
    let declared_base = with_values(calibrated, names, &declared_values);
    let mut bases: Vec<(&WristParams, &[f64])> = vec![(calibrated, values)];
    if declared_values.as_slice() != values {
        bases.push((&declared_base, &declared_values));
    }
    let label = |b: usize| {
        if b == 0 {
            "calibrated-baseline"
        } else {
            "declared-settings"
        }
    };
    let at = |v: f64, combo: &[f64], base: &WristParams| -> WristParams {
        let per_axis: Vec<f64> = combo
            .iter()
            .flat_map(|&u| std::iter::repeat_n(u, prefixes.len()))
            .collect();
        with_values(
            &with_fixed(c, base, &cnames, v),
            &companion_names,
            &per_axis,
        )
    };
    let mut points = Vec::new();
    for combo in companion_grid(c.free) {
        for b in 0..bases.len() {
            points.extend(grid.iter().map(|&v| (v, combo.clone(), b)));
        }
    }
    let scored_points: Vec<(f64, Vec<f64>, usize, f64)> = points
        .into_iter()
        .map(|(v, combo, b)| {
            let ss = problem.sum_of_squares(&at(v, &combo, bases[b].0));
            (v, combo, b, ss)
        })
        .collect();
    let lowest = |of_base: Option<usize>| {
        scored_points
            .iter()
            .filter(|p| of_base.is_none_or(|b| p.2 == b))
            .min_by(|a, b| a.3.total_cmp(&b.3))
            .map(|(v, combo, b, _)| (*v, combo.clone(), *b))
    };
    let (best, best_combo, base) = lowest(None)?;
    // Where the best of all leaves the effect nothing (a strength on a logarithmic scale
    // at its floor, where the effect vanishes), the other base's own best point starts a
    // fit of its own if it is another: a calibration that took the effect up with the
    // friction and the settings together leaves the effect nothing to gain from the
    // current model, and Levenberg-Marquardt from there stays in that basin (survey
    // record 17-023, a weak wall heat exchange with pressures: from the calibrated
    // baseline the conductance's best was its floor, 8 % lower, and a seal leak was
    // named at 53 %; from the declared orifice its best was 0.03 W/K, and fitted from
    // there it validated 62 % lower). Only there: from the declared orifice of a record
    // whose orifice is 20 % tight, the heat exponents' fit took up the setting.
    let vanishes = super::state::at_strength_floor(c, best);
    let other_starts: Vec<(f64, Vec<f64>, usize)> = (0..bases.len())
        .filter(|&b| vanishes && b != base)
        .filter_map(|b| lowest(Some(b)))
        .filter(|(v, combo, _)| *v != best || *combo != best_combo)
        .collect();
    let (base_params, base_values) = bases[base];
    let start_params = at(best, &best_combo, base_params);
    // A strength or companion at the upper end of its range (the polytropic exponent at
    // k, "off") starts a little inside it: the forward difference there lands beyond the
    // range, where the clamped residual does not change, and Levenberg-Marquardt would
    // never move it.
    let below_top = |v: f64, (lo, hi): (f64, f64)| {
        if hi.is_finite() {
            v.min(hi - 0.05 * (hi - lo))
        } else {
            v
        }
    };
    let mut all_names: Vec<String> = cnames.clone();
    all_names.extend(companions.iter().map(|c| c.0.clone()));
    all_names.extend(names.iter().cloned());
    let start_at = |v: f64, combo: &[f64], base_values: &[f64]| {
        let mut start = vec![below_top(v, (lo, hi)); cnames.len()];
        start.extend(
            combo
                .iter()
                .zip(c.free)
                .flat_map(|(&u, f)| std::iter::repeat_n(below_top(u, f.range), prefixes.len())),
        );
        start.extend_from_slice(base_values);
        start
    };
    let start = start_at(best, &best_combo, base_values);
    // The candidate's strength and its free companions stay in their plausible ranges (a
    // line volume beyond the dead volume has no meaning, and the model would not run; a
    // line time constant near the solver's floor makes it crawl).
    // The effects accepted before keep theirs.
    let ranges: Vec<Option<(f64, f64)>> = std::iter::repeat_n(Some((lo, hi)), cnames.len())
        .chain(companions.iter().map(|c| Some(c.2)))
        .chain(names.iter().map(|n| range_of(n)))
        .collect();
    let clamp = |theta: &[f64]| -> Vec<f64> {
        let bounded = problem.bounded(&all_names, theta);
        bounded
            .iter()
            .zip(&ranges)
            .map(|(&v, r)| r.map_or(v, |r| v.clamp(r.0, r.1)))
            .collect()
    };
    let residual = |theta: &[f64], out: &mut [f64]| {
        problem.residuals(&with_values(&start_params, &all_names, &clamp(theta)), out);
    };
    let typical = match c.scale {
        Scale::Logarithmic => best,
        Scale::Linear => 0.1 * (hi - lo),
    };
    let parameters: Vec<Parameter> = all_names
        .iter()
        .zip(&start)
        .enumerate()
        .map(|(j, (n, &s))| {
            if j < cnames.len() && c.scale == Scale::Linear {
                Parameter::free(n, s, typical)
            } else if j < cnames.len() {
                Parameter::non_negative(n, s, typical)
            } else if j < cnames.len() + companions.len() && companions[j - cnames.len()].2 .0 < 0.0
            {
                // A companion of either sign (a spring's stiffness) starts at 0: its scale
                // from its range, as the strength's, or the difference step would be lost
                // in the solver's tolerance.
                let (lo, hi) = companions[j - cnames.len()].2;
                Parameter::free(n, s, s.abs().max(0.1 * (hi - lo)))
            } else if ranges[j].is_some_and(|r| r.0 < 0.0) {
                // An accepted effect of either sign (a constant load).
                Parameter::free(n, s, s.abs().max(1.0))
            } else {
                Parameter::non_negative(n, s, s.abs().max(1e-12))
            }
        })
        .collect();
    let mut starts = vec![(label(base), start.clone())];
    if let Some(from) = from {
        starts.push((
            "equation-error",
            all_names
                .iter()
                .zip(&start)
                .map(|(n, &s)| from.get(n).copied().unwrap_or(s))
                .collect(),
        ));
    }
    for (v, combo, b) in &other_starts {
        starts.push((label(*b), start_at(*v, combo, bases[*b].1)));
    }
    let (labels, starts): (Vec<&str>, Vec<Vec<f64>>) = starts
        .into_iter()
        .map(|(label, s)| (label, problem.interior(&all_names, &s)))
        .unzip();
    let (which, fit) = starts
        .par_iter()
        .enumerate()
        .map(|(k, s)| {
            let parameters = Parameter::started_at(&parameters, s);
            let patience = if problem.observation.pressures() {
                PATIENCE
            } else {
                PATIENCE_POSITION_ONLY
            };
            (
                k,
                least_squares_with(
                    &residual,
                    problem.n_fit,
                    &parameters,
                    STEP,
                    patience,
                    Some(TOLERANCE),
                ),
            )
        })
        .min_by(|a, b| a.1.sum_of_squares.total_cmp(&b.1.sum_of_squares))
        .expect("a start");
    let note = format!(
        "{} fit: {} parameters, from the {} start, {} evaluations, {}",
        c.effect,
        all_names.len(),
        labels[which],
        fit.evaluations,
        if fit.termination == "LostPatience" {
            "stopped at the evaluation budget".to_string()
        } else {
            format!("stopped: {}", fit.termination)
        }
    );
    let theta = clamp(&fit.params);
    let theta_for_errors = theta.clone();
    let params = with_values(&start_params, &all_names, &theta);
    let values: Values = all_names.iter().cloned().zip(theta).collect();
    let mut scored = problem.score(params, values)?;
    scored.fitted_count = all_names.len();
    let scales: Vec<f64> = parameters.iter().map(|p| p.scale).collect();
    scored.standard_errors = problem.standard_errors(
        &start_params,
        &all_names,
        &theta_for_errors,
        &scales,
        &clamp,
    );
    Some((scored, note))
}

/// The companion values the grid of a candidate tries, one entry per combination (in the
/// order of its free companions): every companion at its start, then each companion alone
/// at the ends of a bounded positive range and their geometric middle, the others at their
/// starts. One at a time, not every combination: the three exponents of
/// `charging_discharging` would make nine combinations of seven strengths each, more
/// simulations than the fit that follows; Levenberg-Marquardt moves them together.
fn companion_grid(free: &[Free]) -> Vec<Vec<f64>> {
    let starts: Vec<f64> = free.iter().map(|f| f.start).collect();
    let mut combos = vec![starts.clone()];
    for (i, f) in free.iter().enumerate() {
        let (lo, hi) = f.range;
        if !(lo > 0.0 && hi.is_finite()) {
            continue;
        }
        for v in [lo, (lo * hi).sqrt(), hi] {
            if v != f.start {
                let mut next = starts.clone();
                next[i] = v;
                combos.push(next);
            }
        }
    }
    combos
}
