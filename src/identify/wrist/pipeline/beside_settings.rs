//! After the selection: an effect named after the first must explain what the settings,
//! calibrated within their reach, cannot.
//!
//! The calibrated baseline holds every uncertain setting within its declared uncertainty,
//! and so does every candidate's fit. When the rig's setting is further off (an orifice
//! at 0.88 of declared, calibrated at the 0.90 edge), the first effect explains what it
//! explains and a second one takes up what the setting held at its edge leaves: on
//! held-out survey records a regulator's sag beside orifices at 0.88 was named with a
//! line (13.8 % lower), and an external leak beside orifices at 0.84 with a heat exchange.
//! The settings' rival (`from_rival.rs`) asks this of the first effect, from the baseline;
//! this asks it of each later one, from the model before it.

use super::calibrate::{setting_bounds, Baseline};
use super::calibrated::SETTING_REACH;
use super::decide::validation_blocks;
use super::from_rival::at_edge;
use super::problem::{Problem, Scored, PATIENCE};
use super::select::Selection;
use crate::identify::evidence::{Evidence, Rule};
use crate::model::WristParams;

/// When the selection's final model has a setting at the edge of its uncertainty: for each
/// effect after the first, the model before it is refitted with the settings free within
/// [`SETTING_REACH`] uncertainties; if the effect does not pass `rule` against that model
/// (and the settings there did not end at the edge of their reach, where they do not
/// explain the record either), it and the effects after it are dropped, the model before
/// it stands as refitted (its settings reported outside their uncertainty), and a note
/// says so.
pub(super) fn check(
    problem: &mut Problem,
    rig: &WristParams,
    base: &Baseline,
    selection: &mut Selection,
    rule: &Rule,
    method: &mut Vec<String>,
) {
    let Some(last) = selection.steps.last() else {
        return;
    };
    let at_uncertainty = at_edge(&base.settings, &last.scored, &problem.bounds);
    if selection.steps.len() < 2 || at_uncertainty.is_empty() {
        return;
    }
    let wide: Vec<(String, f64, f64)> =
        setting_bounds(rig, &base.settings, SETTING_REACH).collect();
    let narrow = problem.bounds.clone();
    let widened: super::problem::Bounds = narrow
        .iter()
        .map(|b| wide.iter().find(|w| w.0 == b.0).unwrap_or(b).clone())
        .collect();
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    for j in 1..selection.steps.len() {
        let before = &selection.steps[j - 1].scored;
        problem.bounds = widened.clone();
        let refitted = refit(problem, before);
        let at_reach = refitted
            .as_ref()
            .map(|r| at_edge(&base.settings, r, &problem.bounds));
        problem.bounds = narrow.clone();
        let (Some(refitted), Some(at_reach)) = (refitted, at_reach) else {
            continue;
        };
        if !at_reach.is_empty() {
            continue;
        }
        let step = &selection.steps[j];
        let evidence = Evidence::between(&blocks(&refitted), &blocks(&step.scored));
        if let Some(why) = evidence.verdict(rule).reasons() {
            method.push(format!(
                "settings check: {} ({}) and the effects after it dropped: {} at the edge of \
                 its uncertainty, and against the model before it with the settings \
                 calibrated within {SETTING_REACH} uncertainties the effect does not pass \
                 the decision rule ({why})",
                step.candidate.effect,
                step.candidate.form,
                at_uncertainty.join(", "),
            ));
            // The model before it stands with its settings where the refit put them,
            // outside their uncertainty, and reported so; the problem keeps their reach.
            selection.steps.truncate(j);
            selection.steps[j - 1].scored = refitted;
            selection.undecided = None;
            problem.bounds = widened;
            return;
        }
    }
}

/// `model` refitted from its own values, every parameter it fitted free (within the
/// problem's bounds).
fn refit(problem: &Problem, model: &Scored) -> Option<Scored> {
    let names: Vec<String> = model.values.keys().cloned().collect();
    let start: Vec<f64> = names.iter().map(|n| model.values[n]).collect();
    let (params, theta) = problem.calibrate(&model.params, &names, &[start], PATIENCE);
    problem.score(params, names.into_iter().zip(theta).collect())
}
