//! The selection again from the settings' rival: when the baseline left a setting at the
//! edge of its uncertainty or held one, and the rival (the settings calibrated within
//! [`SETTING_REACH`] uncertainties, no effect) says the settings explain what an effect was
//! named for, or may change which effect it is.

use super::calibrate::{self, Baseline};
use super::calibrated::SETTING_REACH;
use super::decide::{self, criteria_for, validation_blocks};
use super::problem::{Problem, Scored};
use super::select::{self, Selection};
use super::state::Current;
use super::{rank, starts, Options};
use crate::identify::evidence::{Evidence, Rule};
use crate::model::WristParams;

/// The selection again from the settings' rival (`calibrate::settings_rival`), when the
/// baseline left a setting at the edge of its uncertainty (or held one, from the position
/// alone). A setting that is off and an effect may both be there, and every effect must
/// explain what the settings calibrated within their reach cannot. Adopted
///
/// - when the first effect named does not pass the decision rule against the rival (with
///   the rule's own effect-size floor; or the rival passes the rule against the baseline,
///   when none was named): the rival is a baseline an effect must beat as it must beat the
///   declared one (on a record of an orifice 20 % tight, a heat exchange of three exponents
///   an axis validated 7.8 % better than the orifice at 0.80, significant at p = 0.0099
///   over 14 blocks, below the 10 % an effect must gain);
/// - or, when the first effect does pass against it but a candidate of another effect
///   passed the rule in the first round too (the decision was contested), or the rival
///   passes the rule against the baseline with the rule's own effect-size floor (the
///   settings are off), when the selection from the rival names another first effect
///   that validates better by the rule, or leaves the record undecided with the settings
///   within their declared uncertainty ([`better_from_rival`]). An effect fitted
///   with the settings held where they are not takes up what they leave as well as what it
///   explains itself, and a flexible form of another effect may do that better than the
///   rig's own: a leak out of one chamber on two axes, seen from the positions with the
///   orifices at 0.815 of declared, was named a preloaded spring (78.6 % lower, the leak
///   73.7 %), and with the orifices at their true areas the leak validated best (92.7 %,
///   the spring 91.2 %).
///
/// The problem keeps the rival's bounds and settings when adopted; returns the selection,
/// its baseline and the candidates' ranks there.
#[allow(clippy::too_many_arguments)]
pub(super) fn from_settings_rival(
    problem: &mut Problem,
    rig: &WristParams,
    axes: &[usize],
    base: &Baseline,
    selection: &Selection,
    starts: &starts::Starts,
    options: &Options,
    method: &mut Vec<String>,
) -> Option<(Selection, Scored, Vec<usize>)> {
    let settings_at_bound = base.settings.iter().any(|(n, _)| base.at_bound.contains(n));
    let held = base.rival_settings.len() > base.settings.len();
    if !settings_at_bound && !held {
        return None;
    }
    let (wide, wide_bounds) = calibrate::settings_rival(
        problem,
        rig,
        &base.names,
        &base.values,
        &base.rival_settings,
    )?;
    let rule = criteria_for(&options.criteria, problem.observation).rule;
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    // Against the rival the effect size is the rule's own floor, not the position-only
    // one: that guards the baseline against the slack of the observer's pressures, which
    // the rival has as much of as the effect (with the 30 % floor, a strong wall heat
    // exchange seen from the position, right against the baseline, was reported as an
    // orifice 1.11 of declared).
    let against_rival = options.criteria.rule;
    let rival_passes = |rule: &Rule| {
        Evidence::between(&blocks(&base.scored), &blocks(&wide))
            .verdict(rule)
            .passes()
    };
    let (wins, against) = match selection.steps.first() {
        Some(first) => (
            !Evidence::between(&blocks(&wide), &blocks(&first.scored))
                .verdict(&against_rival)
                .passes(),
            format!("{} ({})", first.candidate.effect, first.candidate.form),
        ),
        None => (rival_passes(&rule), "the baseline".to_string()),
    };
    let what = format!(
        "{}: the settings calibrated within {SETTING_REACH} uncertainties, as a rival \
         without effect: ",
        if settings_at_bound {
            "a setting calibrated at the edge of its uncertainty"
        } else {
            "position only, the orifice areas held at their declared values"
        }
    );
    // The settings are off when calibrating them lowers the error by the rule's own floor,
    // as an effect must lower it against the rival; the decision was contested when a
    // candidate of another effect passed the rule in the first round as well.
    let contested = selection.steps.first().is_some_and(|first| {
        selection
            .first_round
            .iter()
            .any(|c| c.candidate.effect != first.candidate.effect && c.passes(&rule))
    });
    if !wins && selection.steps.is_empty() {
        method.push(format!(
            "{what}it does not pass the decision rule against the baseline"
        ));
        return None;
    }
    if !wins && !contested && !rival_passes(&against_rival) {
        method.push(format!(
            "{what}{against} passes the decision rule against it, no candidate of another \
             effect passed the rule, and the rival does not pass it against the baseline \
             ({})",
            Evidence::between(&blocks(&base.scored), &blocks(&wide)).describe()
        ));
        return None;
    }
    let narrow = (problem.bounds.clone(), problem.declared.clone());
    problem.bounds = wide_bounds;
    problem.declared = base
        .rival_settings
        .iter()
        .map(|(n, _)| (n.clone(), crate::identify::wrist::names::value_of(rig, n)))
        .collect();
    let current = Current::of(wide.clone(), Vec::new(), Vec::new());
    let scores = rank::residual_scores(problem, axes, &current, &[]);
    let retry = select::select(problem, axes, current, starts, &scores, &rule);
    let notes = retry
        .notes
        .iter()
        .map(|n| format!("from the settings' rival: {n}"));
    if wins {
        method.push(format!(
            "{what}it explains the record as well as {against}: the settings reported, and \
             the selection run again with it as the baseline"
        ));
        method.extend(notes);
        return Some((retry, wide, rank::ranks_of(&scores)));
    }
    let adopted = better_from_rival(
        problem,
        selection,
        (&retry, &wide),
        &base.rival_settings,
        (&rule, &against_rival),
    );
    method.push(format!(
        "{what}{against} passes the decision rule against it, but {}: the selection run \
         again with it as the baseline; {}",
        if contested {
            "a candidate of another effect passed the rule too"
        } else {
            "the rival passes the rule against the baseline (the settings are off)"
        },
        match &adopted {
            Choice::Adopted(why) => format!("adopted: {why}"),
            Choice::Kept(why) => format!("not adopted: {why}"),
        }
    ));
    method.extend(notes);
    if matches!(adopted, Choice::Kept(_)) {
        (problem.bounds, problem.declared) = narrow;
        return None;
    }
    Some((retry, wide, rank::ranks_of(&scores)))
}

/// Which selection stands, and why in words.
enum Choice {
    /// The selection from the settings' rival.
    Adopted(String),
    /// The selection from the baseline.
    Kept(String),
}

/// Whether the selection from the settings' rival (`retry`, from `wide`) changes what the
/// selection from the baseline (`selection`) named first, both run by `selection_rule`.
/// Only the first effect is compared, one model against one: a later step of the rival's
/// selection has the settings' freedom on top of the first effect, and from the position
/// alone a seal leak passed there (31.5 % lower) on a survey record of a tilt and a wall
/// heat exchange whose first effect, the tilt, both selections had named. Adopted when
///
/// - the rival's first effect is another effect, and with it the model passes `rule`
///   against the baseline's first (3-162: the one-chamber leak with the orifices
///   calibrated, against the preloaded spring with them held);
/// - or the rival's first round was undecided, the best of the rivals it could not tell
///   apart is not significantly worse by `rule` than the baseline's first effect, and the
///   `settings` (name, relative uncertainty) stay within their declared uncertainty, in
///   that best and in the rival the record is then answered with: what the settings
///   explain within what the rig declares leaves the record undecided (a one-chamber leak
///   and a spring, from two positions with a line). Within three uncertainties instead,
///   an orifice calibrated at 0.89 of declared left two lags in the loop level on a
///   position-only record of a line that the orifice held had named right.
fn better_from_rival(
    problem: &Problem,
    selection: &Selection,
    (retry, wide): (&Selection, &Scored),
    settings: &[(String, f64)],
    (selection_rule, rule): (&Rule, &Rule),
) -> Choice {
    use Choice::{Adopted, Kept};
    let Some(held) = selection.steps.first() else {
        return Kept("the baseline's selection named nothing".into());
    };
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    let named = format!("{} with the settings held", held.candidate.effect);
    if let Some(freed) = retry.steps.first() {
        if freed.candidate.effect == held.candidate.effect {
            return Kept(format!("the same first effect, {}", held.candidate.effect));
        }
        let verdict =
            Evidence::between(&blocks(&held.scored), &blocks(&freed.scored)).verdict(rule);
        return match verdict.reasons() {
            None => Adopted(format!(
                "{} with the settings calibrated validates better by the rule than {named}",
                freed.candidate.effect
            )),
            Some(why) => Kept(format!(
                "{} with the settings calibrated, against {named}: {why}",
                freed.candidate.effect
            )),
        };
    }
    let undecided = retry.not_distinguishable.join(", ");
    let Some(best) = decide::best_of(&retry.first_round, &[], selection_rule, problem.observation)
        .filter(|_| !retry.not_distinguishable.is_empty())
    else {
        return Kept("no effect passed the rule with the settings calibrated".into());
    };
    if Evidence::between(&blocks(&best.scored), &blocks(&held.scored))
        .verdict(rule)
        .passes()
    {
        return Kept(format!(
            "{named} validates better by the rule than {undecided}, which the settings \
             calibrated leave undecided"
        ));
    }
    // The record would then be answered with the rival's settings: they too must be within.
    let within = |s: &Scored| within_declared(s, settings, &problem.declared);
    if !within(&best.scored) || !within(wide) {
        return Kept(format!(
            "{undecided} undecided with the settings calibrated beyond their declared \
             uncertainty"
        ));
    }
    Adopted(format!(
        "with the settings calibrated within their declared uncertainty {undecided} are not \
         distinguishable, and validate as well as {named}"
    ))
}

/// Whether every one of `settings` (name, relative uncertainty) in `scored` is within its
/// uncertainty of its `declared` value.
fn within_declared(
    scored: &Scored,
    settings: &[(String, f64)],
    declared: &[(String, f64)],
) -> bool {
    settings.iter().all(|(name, u)| {
        let value = scored.values.get(name);
        let at = declared.iter().find(|(n, _)| n == name).map(|d| d.1);
        match (value, at) {
            (Some(v), Some(d)) if d != 0.0 => (v / d - 1.0).abs() <= u * (1.0 + 1e-9),
            _ => true,
        }
    })
}
