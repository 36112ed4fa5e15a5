//! Step 2, rank: the score test of every candidate at the current model, the share of
//! the fit-window residual its sensitivity explains beyond the fitted parameters' own.

use rayon::prelude::*;

use super::problem::{Problem, STEP};
use super::state::Current;
use crate::identify::residual;
use crate::identify::wrist::candidates::LIBRARY;
use crate::identify::wrist::names::{candidate_names, probe, with_fixed, with_values};
use crate::model::WristParams;

/// Each library candidate's rank (1 = the highest residual score).
pub(super) fn ranks_of(scores: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let mut ranks = vec![0; scores.len()];
    for (r, &i) in order.iter().enumerate() {
        ranks[i] = r + 1;
    }
    ranks
}

/// The score test of every library candidate at the model `current`: the share of the fit-window residual its sensitivity explains beyond the
/// fitted parameters' own sensitivities (linearised, one simulation per candidate and per
/// parameter). Candidates of the forms in `skip` score 0 without a simulation.
pub(super) fn residual_scores(
    problem: &Problem,
    axes: &[usize],
    current: &Current,
    skip: &[&str],
) -> Vec<f64> {
    let (params, names, values) = (&current.scored.params, &current.names, &current.values);
    let residual_at = |p: &WristParams| {
        let mut out = vec![0.0; problem.n_fit];
        problem.residuals(p, &mut out);
        out
    };
    let r0 = residual_at(params);
    let sensitivities: Vec<Vec<f64>> = (0..names.len())
        .into_par_iter()
        .map(|j| {
            let mut v = values.to_vec();
            v[j] *= 1.0 + 5.0 * STEP;
            let r = residual_at(&with_values(params, names, &v));
            r.iter().zip(&r0).map(|(a, b)| a - b).collect()
        })
        .collect();
    let explained = residual::explained_fraction(&r0, &sensitivities);
    LIBRARY
        .par_iter()
        .map(|c| {
            if skip.contains(&c.form) {
                return 0.0;
            }
            let cnames = candidate_names(c, axes);
            let r = residual_at(&with_fixed(c, params, &cnames, probe(c)));
            let mut regressors = sensitivities.clone();
            regressors.push(r.iter().zip(&r0).map(|(a, b)| a - b).collect());
            (residual::explained_fraction(&r0, &regressors) - explained).max(0.0)
        })
        .collect()
}
