//! The selection again from the settings' rival: when the baseline left a setting at the
//! edge of its uncertainty or held one, and the rival (the settings calibrated within
//! [`SETTING_REACH`] uncertainties, no effect) says the settings explain what an effect was
//! named for, or may change which effect it is.

use super::calibrate::{self, Baseline};
use super::calibrated::SETTING_REACH;
use super::decide::{criteria_for, validation_blocks};
use super::problem::{at_bounds, Bounds, Problem, Scored};
use super::select::{self, Selection};
use super::state::Current;
use super::{rank, starts, Options};
use crate::identify::evidence::{Evidence, Rule};
use crate::identify::wrist::names::value_of;
use crate::model::WristParams;

/// The selection again from the settings' rival (`calibrate::settings_rival`), when the
/// baseline or the selection's final model left a setting at the edge of its uncertainty
/// (the effects' fits refit the settings: on a record of a line beside orifices 1.2 times
/// their declared areas the baseline left them inside +-10 % and the line and a leak took
/// them to the 1.10 edge), or held one, from the position alone. A setting that is off and
/// an effect may both be there, and every effect must explain what the settings calibrated
/// within their reach cannot. Adopted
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
///   that validates better by the rule ([`better_from_rival`]), or the same first effect
///   and fewer effects, none of them new, whose model validates as well
///   ([`fewer_from_rival`]). An effect fitted
///   with the settings held where they are not takes up what they leave as well as what it
///   explains itself, and a flexible form of another effect may do that better than the
///   rig's own: a leak out of one chamber on two axes, seen from the positions with the
///   orifices at 0.815 of declared, was named a preloaded spring (78.6 % lower, the leak
///   73.7 %), and with the orifices at their true areas the leak validated best (92.7 %,
///   the spring 91.2 %).
///
/// A rival whose settings end at the edge of their reach is not used ([`at_edge`]).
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
    let final_at_bound = selection
        .steps
        .last()
        .is_some_and(|s| !at_edge(&base.settings, &s.scored, &problem.bounds).is_empty());
    let settings_at_bound =
        final_at_bound || base.settings.iter().any(|(n, _)| base.at_bound.contains(n));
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
    let what = format!(
        "{}: the settings calibrated within {SETTING_REACH} uncertainties, as a rival \
         without effect: ",
        if settings_at_bound {
            "a setting calibrated at the edge of its uncertainty"
        } else {
            "position only, the orifice areas held at their declared values"
        }
    );
    let at_reach = at_edge(&base.rival_settings, &wide, &wide_bounds);
    if !at_reach.is_empty() {
        method.push(format!(
            "{what}{} calibrated at the edge of that reach: the settings do not explain the \
             record within it, and the rival is not used",
            at_reach.join(", ")
        ));
        return None;
    }
    let rule = criteria_for(&options.criteria, problem.observation).rule;
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    // Against the rival the effect size is the rule's own floor, not the position-only
    // one: that guards the baseline against the slack of the observer's pressures, which
    // the rival has as much of as the effect (with the 30 % floor, a strong wall heat
    // exchange seen from the position, right against the baseline, was reported as an
    // orifice 1.11 of declared).
    let against_rival = options.criteria.rule;
    let rival_evidence = Evidence::between(&blocks(&base.scored), &blocks(&wide));
    let rival_passes = |rule: &Rule| rival_evidence.verdict(rule).passes();
    let (wins, against) = match selection.steps.first() {
        Some(first) => (
            !Evidence::between(&blocks(&wide), &blocks(&first.scored))
                .verdict(&against_rival)
                .passes(),
            format!("{} ({})", first.candidate.effect, first.candidate.form),
        ),
        None => (rival_passes(&rule), "the baseline".to_string()),
    };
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
            rival_evidence.describe()
        ));
        return None;
    }
    let narrow = (problem.bounds.clone(), problem.declared.clone());
    problem.bounds = wide_bounds;
    problem.declared = base
        .rival_settings
        .iter()
        .map(|(n, _)| (n.clone(), value_of(rig, n)))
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
    let adopted = better_from_rival(problem, selection, &retry, &against_rival);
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

/// The `settings` that `scored` has at one of `bounds`: the baseline's at the edge of
/// their uncertainty, or the rival's at the edge of their reach ([`SETTING_REACH`]
/// uncertainties). A rival at the edge of its reach explains the record only with a setting off by more than
/// the declared uncertainty makes plausible, and it would have it further off if it could:
/// it is not an explanation within the prior, and it does not stand against an effect. On
/// a two-axis record with pressures of an isothermal process (a polytropic exponent of
/// 1), named `heat_transfer` in its polytropic form 69.1 % lower, the rival with both
/// orifices at 0.70 of declared (the 3-uncertainty edge) explained it as well, and no
/// effect was named.
pub(super) fn at_edge(settings: &[(String, f64)], scored: &Scored, bounds: &Bounds) -> Vec<String> {
    let (names, values): (Vec<String>, Vec<f64>) = settings
        .iter()
        .filter_map(|(n, _)| scored.values.get(n).map(|v| (n.clone(), *v)))
        .unzip();
    at_bounds(bounds, &names, &values)
}

/// Which selection stands, and why in words.
enum Choice {
    /// The selection from the settings' rival.
    Adopted(String),
    /// The selection from the baseline.
    Kept(String),
}

/// Both selections name the same first effect: the rival's stands when it names fewer
/// effects, each of them named from the baseline too, and its final model does not
/// validate significantly worse than the baseline selection's (`rule`'s t test, one model
/// against one). The effects it lacks took up what the settings held at the edge of their
/// uncertainty left: on survey record 3-186 (a leak out of chamber 1, one axis with
/// pressures, the orifice at 0.82 of declared and calibrated at the 0.90 edge) the leak was
/// named 53.3 % lower, then a sensor lag (34.4 %) and a seal leak (53.4 %) on top; from
/// the rival the leak alone was 91.7 % lower, with the orifice at 0.82.
fn fewer_from_rival(
    selection: &Selection,
    retry: &Selection,
    rule: &Rule,
    blocks: &dyn Fn(&Scored) -> Vec<f64>,
) -> Choice {
    use Choice::{Adopted, Kept};
    let effects =
        |s: &Selection| -> Vec<&str> { s.steps.iter().map(|s| s.candidate.effect).collect() };
    let (held, freed) = (effects(selection), effects(retry));
    let same = format!("the same first effect, {}", held[0]);
    let fewer = freed.iter().all(|e| held.contains(e)) && held.iter().any(|e| !freed.contains(e));
    let (true, Some(last_held), Some(last_freed)) =
        (fewer, selection.steps.last(), retry.steps.last())
    else {
        return Kept(same);
    };
    let evidence = Evidence::between(&blocks(&last_held.scored), &blocks(&last_freed.scored));
    let models = format!(
        "{} with the settings calibrated, against {} with them held",
        freed.join(", "),
        held.join(", ")
    );
    if evidence.significantly_higher(rule) {
        Kept(format!(
            "{same}; {models}: significantly worse ({})",
            evidence.describe()
        ))
    } else {
        Adopted(format!(
            "{same}, and fewer effects: {models}: not significantly worse ({})",
            evidence.describe()
        ))
    }
}

/// Whether the selection from the settings' rival (`retry`) changes what the selection from
/// the baseline (`selection`) named first: adopted when the rival's first effect is another
/// effect and with it the model passes `rule` against the baseline's first (3-162: the
/// one-chamber leak with the orifices calibrated, against the preloaded spring with them
/// held).
///
/// One model is compared against one, as far as the baseline's selection goes past its
/// first effect and no further: its model with its second effect (named, or the best of
/// its second round's tie) when it has one, against the rival's with its own second
/// effect if it has one; otherwise the first effects' models. The rival's second step
/// alone is never set against the baseline's first: it has the settings' freedom on top
/// of its first effect, and from the position alone a seal leak passed there (31.5 %
/// lower) on a survey record of a tilt and a wall heat exchange whose first effect, the
/// tilt, both selections had named. The baseline's lag left undecided, on the other hand,
/// is part of what its selection explains: a tilt seen behind a lagging sensor, named a
/// load and then undecided between the sensor and the valves, lost to the rival's leak
/// with the orifice at 0.77 (the orifice's freedom took up the lag) when only the first
/// effects were compared; with the lag, the rival is 143 % worse. A rival's
/// selection that stays undecided is not adopted either, even with its settings within
/// their declared uncertainty: the freedom of three uncertainties leaves rivals level that
/// the declared settings tell apart, and on a survey record of an external leak seen from
/// two positions (31.5 s) the leak, named right with the orifices held (66.5 % lower), was
/// left undecided against a wall heat exchange.
fn better_from_rival(
    problem: &Problem,
    selection: &Selection,
    retry: &Selection,
    rule: &Rule,
) -> Choice {
    use Choice::{Adopted, Kept};
    let (Some(held), Some(freed)) = (selection.steps.first(), retry.steps.first()) else {
        return Kept("the rival's selection named nothing".into());
    };
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    if freed.candidate.effect == held.candidate.effect {
        return fewer_from_rival(selection, retry, rule, &blocks);
    }
    let (held_model, freed_model, held_second, freed_second) = match selection.second_slot() {
        Some(h) => match retry.second_slot() {
            Some(f) => (h, f, " and its second effect", " and its second effect"),
            None => (h, &freed.scored, " and its second effect", ""),
        },
        None => (&held.scored, &freed.scored, "", ""),
    };
    let named = format!(
        "{}{held_second} with the settings held",
        held.candidate.effect
    );
    let verdict = Evidence::between(&blocks(held_model), &blocks(freed_model)).verdict(rule);
    match verdict.reasons() {
        None => Adopted(format!(
            "{}{freed_second} with the settings calibrated validates better by the rule than {named}",
            freed.candidate.effect
        )),
        Some(why) => Kept(format!(
            "{}{freed_second} with the settings calibrated, against {named}: {why}",
            freed.candidate.effect
        )),
    }
}
