//! Step 4, decide: the blocked test on the validation window (`evidence.rs`), which
//! candidate of a round may be named, and which rivals must be fitted in all their forms
//! before it is.

use super::problem::{Problem, Scored};
use super::state::FittedCandidate;
use crate::identify::evidence::{Evidence, Rule};
use crate::identify::report::Criteria;
use crate::identify::wrist::candidates::LIBRARY;
use crate::identify::wrist::cross_axis;
use crate::identify::wrist::estimate::POSITION_LAGS;
use crate::identify::wrist::shooting::Prediction;
use crate::identify::wrist::Observation;

/// The acceptance rule for this record. Position only, the effect-size floor is 30 %: the
/// pressures there are the model's own estimate, whose slack any leak-like candidate takes
/// up a little of everywhere (on the null record of the synthetic rig,
/// tests/identify/identify_wrist_data.rs, `external_leakage` gained 23 %), while the effects that
/// act on the motion gain 70-90 %.
pub fn criteria_for(criteria: &Criteria, observation: Observation) -> Criteria {
    let mut out = criteria.clone();
    if observation == Observation::PositionOnly {
        out.rule.min_gain = out.rule.min_gain.max(0.30);
    }
    out
}

/// The effects the position alone may confuse with `effect`
/// ([`crate::identify::wrist::estimate::POSITION_ALIASES`]).
fn lag_partners(effect: &str) -> impl Iterator<Item = &'static str> + '_ {
    crate::identify::wrist::estimate::POSITION_ALIASES
        .iter()
        .filter_map(move |&(a, b)| (effect == a).then_some(b).or((effect == b).then_some(a)))
}

/// The best passing candidate of `fitted` that may be named: from the position alone not
/// a form that needs the pressures, and a form that only refines ([`Candidate::opens`])
/// only where the model has its effect (`current`); both still stand as rivals.
pub(super) fn best_of<'f>(
    fitted: &'f [FittedCandidate],
    current: &[&str],
    rule: &Rule,
    observation: Observation,
) -> Option<&'f FittedCandidate> {
    fitted
        .iter()
        .filter(|f| f.passes(rule) && f.candidate.named(observation))
        .filter(|f| f.candidate.opens() || current.contains(&f.candidate.effect))
        .max_by(|a, b| a.evidence.gain.total_cmp(&b.evidence.gain))
}

/// Effects every form of which is fitted before a leak is named: a heat exchange with the
/// walls relaxes each chamber's pressure after a valve switch as a leak does (the air let
/// in cools and loses pressure, the air left after an exhaust warms and gains it), and the
/// score test, linearised at one probe value, may rank its best form below its others. On
/// survey record 17-047 (a weak wall heat exchange, one axis with pressures) only the
/// polytropic form was fitted in the first round, and a seal leak was named.
const LEAK_LOOKALIKES: [(&str, &str); 2] = [
    ("internal_leakage", "heat_transfer"),
    ("external_leakage", "heat_transfer"),
];

/// The library forms not in `fitted` of the effects that contend with the best of it: every
/// other effect with a form that passes the rule and, from the position alone, when the best
/// is a lag in the loop, the other lags ([`POSITION_LAGS`]), fitted or not in this round: a
/// lag left out by the round's score test could not stand as a rival. Effects the model has
/// already are left to the refinements.
pub(super) fn untried_forms(
    fitted: &[FittedCandidate],
    current: &[&str],
    rule: &Rule,
    observation: Observation,
) -> Vec<usize> {
    let Some(best) = best_of(fitted, current, rule, observation) else {
        return Vec::new();
    };
    let e = best.candidate.effect;
    let mut contenders: Vec<&str> = fitted
        .iter()
        .filter(|f| f.candidate.effect != e && f.passes(rule))
        .map(|f| f.candidate.effect)
        .collect();
    if observation == Observation::PositionOnly && POSITION_LAGS.contains(&e) {
        contenders.extend(POSITION_LAGS.iter().filter(|&&l| l != e));
    }
    contenders.extend(
        LEAK_LOOKALIKES
            .iter()
            .filter(|(best, _)| *best == e)
            .map(|(_, rival)| *rival),
    );
    (0..LIBRARY.len())
        .filter(|&i| {
            contenders.contains(&LIBRARY[i].effect)
                && !current.contains(&LIBRARY[i].effect)
                && LIBRARY[i].stands_alone()
        })
        .filter(|&i| {
            !fitted.iter().any(|f| {
                f.candidate.effect == LIBRARY[i].effect && f.candidate.form == LIBRARY[i].form
            })
        })
        .collect()
}

/// Noise-normalised sum of squares of each multiple-shooting prediction of `p`: the
/// blocks of the decision rule (`evidence.rs`). Each prediction restarts from the measured
/// state, so its error is its own.
pub fn validation_blocks(p: &Prediction, noise: &[f64]) -> Vec<f64> {
    let mut ends: Vec<usize> = p.segment_starts.iter().skip(1).copied().collect();
    ends.push(p.samples.len());
    p.segment_starts
        .iter()
        .zip(ends)
        .map(|(&a, b)| {
            p.residuals
                .iter()
                .zip(noise)
                .map(|(r, sigma)| r[a..b].iter().map(|e| (e / sigma).powi(2)).sum::<f64>())
                .sum()
        })
        .collect()
}

/// The effects that stay rivals of `best` among `fitted`: every other effect with a form
/// that passes the rule and does not validate significantly worse than `best`, and, from
/// the position alone, the other lag whenever a form of it lowers the validation error at
/// all: linearised, a lag in the loop is a lag in the loop (`estimate.rs`).
pub(super) fn rivals_of(
    best: &FittedCandidate,
    fitted: &[FittedCandidate],
    rule: &Rule,
    problem: &Problem,
) -> Vec<&'static str> {
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    let mut rivals: Vec<&'static str> = fitted
        .iter()
        .filter(|f| f.passes(rule))
        .filter(|f| f.candidate.effect != best.candidate.effect)
        .filter(|f| {
            !Evidence::between(&blocks(&best.scored), &blocks(&f.scored)).significantly_higher(rule)
        })
        .map(|f| f.candidate.effect)
        .collect();
    // One entry per effect, however many of its forms stay.
    let mut seen = Vec::new();
    rivals.retain(|e| {
        let first = !seen.contains(e);
        seen.push(*e);
        first
    });
    if problem.observation == Observation::PositionOnly {
        for partner in lag_partners(best.candidate.effect) {
            let open = fitted
                .iter()
                .any(|f| f.candidate.effect == partner && f.evidence.gain > 0.0);
            if open && !rivals.contains(&partner) {
                rivals.push(partner);
            }
        }
    }
    rivals
}

/// The candidates of a round that stopped undecided: `best` and the best passing form of
/// each of its `rivals`.
pub(super) fn contenders<'f>(
    best: &'f FittedCandidate,
    rivals: &[&'static str],
    fitted: &'f [FittedCandidate],
    rule: &Rule,
) -> Vec<&'f FittedCandidate> {
    let best_form = |effect: &str| {
        fitted
            .iter()
            .filter(|f| f.candidate.effect == effect && f.passes(rule))
            .max_by(|a, b| a.evidence.gain.total_cmp(&b.evidence.gain))
    };
    std::iter::once(best)
        .chain(rivals.iter().filter_map(|r| best_form(r)))
        .collect()
}

/// Effects that act on both axes at once: one supply feeds both (the paper's Fig. 2).
const SHARED: &[&str] = &["supply_dynamics"];

/// Least common part (|mean Fisher z| of the two axes' residual correlation over the
/// blocks, `cross_axis.rs`) for which a model is ruled out by its structure. The rig's own
/// per-axis effect, fitted in the candidates' forms, left 0.08-0.18 between the two axes'
/// pressure residuals on the survey's two-axis leak records with pressures (3-000, 3-060,
/// 3-064, 3-118, 3-145, 3-148, 3-168, 3-179: the shared reference and the carrier's timing
/// make part of any misfit common), and a line's own form 0.41 on a 3.3 s record of a line
/// (5-038), where the supply fitted instead left 0.89; a per-axis line fitted to a
/// regulator's sag left 0.70 (3-146), and a supply fitted to a record of a line and a
/// ramped valve 0.19-0.40 against the line's 0.12 (3-126). The floor keeps the paired test
/// from ruling out a model whose residuals are each axis's own.
const COMMON_PART: f64 = 0.3;

/// A tie between an effect of the shared supply and effects of each axis, settled by what
/// the two axes' residuals share: with both axes' pressures measured, a model that lacks a
/// shared effect leaves a common part in both axes' residuals, and one that has a shared
/// effect it does not need leaves one too. A contender (the best and the best passing form
/// of each rival effect) is ruled out when its common part is at least [`COMMON_PART`] and
/// significantly more (paired, block by block, p < the rule's alpha) than that of a
/// contender on the other side of the line between shared and per-axis effects. Settled
/// when one effect is left and every rival of its own ([`rivals_of`]) is ruled out: that
/// candidate, with the note saying why.
///
/// The blocks are the multiple-shooting predictions of the fit window and of the
/// validation window: the fit lowers each axis's errors, not their correlation, so the
/// fit window tests the structure as the validation window does (the cross-correlation
/// tests of system identification are taken on the estimation data). On a 3.6 s record
/// the validation window alone had 11 blocks, where a line's 0.61 against the supply's
/// 0.11 gave p = 0.014.
pub(super) fn settled_by_structure<'f>(
    best: &'f FittedCandidate,
    rivals: &[&'static str],
    fitted: &'f [FittedCandidate],
    rule: &Rule,
    problem: &Problem,
) -> Option<(&'f FittedCandidate, String)> {
    let contenders = contenders(best, rivals, fitted, rule);
    let shared = |f: &FittedCandidate| SHARED.contains(&f.candidate.effect);
    if contenders.iter().all(|f| shared(f)) || !contenders.iter().any(|f| shared(f)) {
        return None;
    }
    let z: Vec<Vec<f64>> = contenders
        .iter()
        .map(|f| cross_axis::of_model(&f.scored.fit, &f.scored.validation, &problem.noise))
        .collect::<Option<_>>()?;
    let ruled_out = |a: usize| {
        cross_axis::common_part(&z[a]) >= COMMON_PART
            && (0..contenders.len())
                .filter(|&b| shared(contenders[a]) != shared(contenders[b]))
                .any(|b| {
                    let test = cross_axis::leaves_more(&z[a], &z[b]);
                    test.blocks >= rule.min_blocks && test.p < rule.alpha
                })
    };
    let left: Vec<usize> = (0..contenders.len()).filter(|&a| !ruled_out(a)).collect();
    let &[winner] = left.as_slice() else {
        return None;
    };
    let out: Vec<&str> = (0..contenders.len())
        .filter(|&a| a != winner)
        .map(|a| contenders[a].candidate.effect)
        .collect();
    let chosen = contenders[winner];
    if rivals_of(chosen, fitted, rule, problem)
        .iter()
        .any(|r| !out.contains(r))
    {
        return None;
    }
    let parts: Vec<String> = (0..contenders.len())
        .map(|a| {
            format!(
                "{} ({}) {:.2}",
                contenders[a].candidate.effect,
                contenders[a].candidate.form,
                cross_axis::common_part(&z[a])
            )
        })
        .collect();
    let note = format!(
        "{} ({}) settles the tie by the two axes' residual structure: the common part each \
         leaves between the axes' pressure residuals (|mean Fisher z| over {} blocks) {}; \
         {} left at least {COMMON_PART} and significantly more",
        chosen.candidate.effect,
        chosen.candidate.form,
        z[winner].len(),
        parts.join(", "),
        out.join(", ")
    );
    Some((chosen, note))
}
