//! The backward check after the forward selection: each effect named must still earn its
//! place against the final model refitted without it.

use super::decide::validation_blocks;
use super::problem::{Problem, Scored, PATIENCE};
use super::state::{Current, Step};
use crate::identify::evidence::{Evidence, Rule};
use crate::identify::report::Values;
use crate::identify::wrist::candidates::Candidate;
use crate::identify::wrist::names::{own_names, value_of, with_values};

/// Drops from `steps` each effect the model without it explains as well: the final
/// model's parameters less the effect's (back at their "off" defaults), refitted, must
/// fail the rule against the final model for the effect to be dropped, else it is kept.
/// A form that a later step refines (delays on top of a first-order spool) is not dropped
/// while the refinement stays: the refinement was fitted on top of it, and alone it is a
/// form that may not open an effect. The chain is then rebuilt without the dropped
/// effects, and a kept step that no longer passes the rule against the model before it is
/// dropped too, until every step passes (a supply sag added at 13 % beside a spool that
/// the backward check dropped stayed at 3.3 % against the baseline on a survey record).
pub(super) fn backward_check(
    problem: &Problem,
    baseline: &Current,
    steps: &mut Vec<Step>,
    notes: &mut Vec<String>,
    rule: &Rule,
) {
    if steps.len() < 2 {
        return;
    }
    let noise = &problem.noise;
    let blocks = |s: &Scored| validation_blocks(&s.validation, noise);
    let last = steps.last().expect("steps").scored.clone();
    // "Off" is the baseline's value: a strength's off value, a delay's declared one.
    let off = baseline.scored.params;
    let refined_later = |k: usize| {
        (k + 1..steps.len()).any(|j| steps[j].candidate.effect == steps[k].candidate.effect)
    };
    let mut redundant: Vec<usize> = (0..steps.len())
        .filter(|&k| !refined_later(k))
        .filter(|&k| {
            let c = &steps[k].candidate;
            let all: Vec<String> = last.values.keys().cloned().collect();
            let own = own_names(c, &all);
            let kept: Vec<String> = all.iter().filter(|n| !own.contains(n)).cloned().collect();
            let defaults: Vec<f64> = own.iter().map(|n| value_of(&off, n)).collect();
            let without = with_values(&last.params, &own, &defaults);
            let start: Vec<f64> = kept.iter().map(|n| last.values[n]).collect();
            let (params, theta) = problem.calibrate(&without, &kept, &[start], PATIENCE);
            let Some(refitted) = problem.score(params, kept.iter().cloned().zip(theta).collect())
            else {
                return false;
            };
            let evidence = Evidence::between(&blocks(&refitted), &blocks(&last));
            match evidence.verdict(rule).reasons() {
                None => false,
                Some(why) => {
                    notes.push(format!(
                        "backward check: {} dropped, the model refitted without it is as good ({why})",
                        c.effect
                    ));
                    true
                }
            }
        })
        .collect();
    if redundant.is_empty() {
        return;
    }
    loop {
        let kept = rebuilt(problem, baseline, steps, &redundant);
        // A form that only refines stands only on a kept form of its effect before it.
        let alone = |i: usize| {
            let c = kept[i].1.candidate;
            !c.opens()
                && !kept[..i]
                    .iter()
                    .any(|(_, s)| s.candidate.effect == c.effect)
        };
        let failing =
            (0..kept.len()).find(|&i| alone(i) || !kept[i].1.evidence.verdict(rule).passes());
        match failing {
            Some(i) => {
                let (k, step) = &kept[i];
                notes.push(format!(
                    "backward check: {} ({}) dropped, it no longer passes the rule against the model before it ({})",
                    step.candidate.effect,
                    step.candidate.form,
                    step.evidence.describe()
                ));
                redundant.push(*k);
            }
            None => {
                *steps = kept.into_iter().map(|(_, step)| step).collect();
                return;
            }
        }
    }
}

/// The chain of `steps` rebuilt from the baseline without the steps `dropped` (their
/// effects switched off in each kept step's model), each kept step with its index and its
/// evidence against the kept step before it.
fn rebuilt(
    problem: &Problem,
    baseline: &Current,
    steps: &[Step],
    dropped_steps: &[usize],
) -> Vec<(usize, Step)> {
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    let off = baseline.scored.params;
    let mut previous = baseline.scored.clone();
    let dropped: Vec<Candidate> = dropped_steps.iter().map(|&k| steps[k].candidate).collect();
    let mut kept_steps = Vec::new();
    for (k, step) in steps.iter().enumerate() {
        if dropped_steps.contains(&k) {
            continue;
        }
        let all: Vec<String> = step.scored.values.keys().cloned().collect();
        let own: Vec<String> = dropped.iter().flat_map(|c| own_names(c, &all)).collect();
        let defaults: Vec<f64> = own.iter().map(|n| value_of(&off, n)).collect();
        let params = with_values(&step.scored.params, &own, &defaults);
        let values: Values = step
            .scored
            .values
            .iter()
            .filter(|(n, _)| !own.contains(n))
            .map(|(n, v)| (n.clone(), *v))
            .collect();
        let Some(scored) = problem.score(params, values) else {
            continue;
        };
        let evidence = Evidence::between(&blocks(&previous), &blocks(&scored));
        previous = scored.clone();
        kept_steps.push((
            k,
            Step {
                candidate: step.candidate,
                scored,
                evidence,
            },
        ));
    }
    kept_steps
}
