//! Step 3, select: forward selection over the candidate library, each round fitting the
//! screened candidates on top of the current model and adding the one the decision rule
//! (`decide.rs`) names.

use rayon::prelude::*;

use super::backward::backward_check;
use super::decide::{
    best_of, contenders, rivals_of, settled_by_structure, untried_forms, validation_blocks,
};
use super::problem::{Problem, Scored};
use super::rank::residual_scores;
use super::starts::Starts;
use super::state::{at_floor, Current, FittedCandidate, Step};
use crate::identify::evidence::{Evidence, Rule};
use crate::identify::wrist::candidates::{Candidate, LIBRARY};
use crate::identify::wrist::estimate::POSITION_LAGS;
use crate::identify::wrist::Observation;

/// Most effects one record is asked to carry: beyond three the fits of a 4 s record have
/// more freedom than its validation window can check.
pub const MAX_EFFECTS: usize = 3;

/// What the forward selection found.
pub(super) struct Selection {
    pub steps: Vec<Step>,
    pub first_round: Vec<FittedCandidate>,
    /// The candidates the first round's score test left unfitted, with their scores.
    pub screened_out: Vec<(Candidate, f64)>,
    /// The best candidate of a round and the rivals of other effects it was not
    /// significantly better than, when that stopped the selection in its first round.
    pub not_distinguishable: Vec<&'static str>,
    /// The best candidate's model of a round after the first that stopped on a tie: the
    /// record needs one more effect there, and the round cannot say which.
    pub undecided: Option<Scored>,
    pub notes: Vec<String>,
}

impl Selection {
    /// The model after the selection's second effect, or the best of its second round's
    /// tie: what it explains with two effects, if it names or needs two.
    pub fn second_slot(&self) -> Option<&Scored> {
        match self.steps.len() {
            1 => self.undecided.as_ref(),
            n if n >= 2 => Some(&self.steps[1].scored),
            _ => None,
        }
    }
}

/// Candidates fitted in the first round: the best of the score test at the calibrated
/// baseline, and the best form of every other effect. The score test costs one simulation
/// per candidate where a fit costs hundreds; on the generator's records of
/// tests/identify/identify_wrist_data.rs the effect that was named ranked first and every candidate
/// that came near it within the first six (of thirteen forms then). The others are
/// reported as screened out, with their scores.
const FIRST_SCREENED: usize = 6;

/// Candidates fitted in each round after the first: a later round asks what the current
/// model still lacks, and only the effects it does not have yet compete.
const SCREENED: usize = 3;

/// The library candidates a round fits on `current`, by the round's `scores`, and (first
/// round) those the score test leaves out.
///
/// - The best-scoring forms of the effects the model does not have: [`FIRST_SCREENED`] in
///   the first round, [`SCREENED`] after it.
/// - The first round also fits every effect's best-ranked form: an effect no form of which
///   is fitted cannot stand as a rival, and the score test, linearised at one probe, ranks
///   some effects low that fit well (a wall heat exchange seen from the position alone
///   ranked below every leak form and the record was named a seal leak).
/// - The best-scoring refinement of each effect the model has: a new effect must explain
///   what another form of one already named cannot (a ramped valve fitted as a first-order
///   spool left a residual that the charging/discharging heat exchange took, 22 % lower
///   and significant, on a survey record with no heat exchange at all).
fn round_candidates(
    current: &Current,
    scores: &[f64],
    first_round: bool,
    observation: Observation,
) -> (Vec<usize>, Vec<(Candidate, f64)>) {
    let mut new: Vec<usize> = (0..LIBRARY.len())
        .filter(|&i| LIBRARY[i].opens() && !current.effects.contains(&LIBRARY[i].effect))
        .collect();
    new.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let kept = if first_round {
        FIRST_SCREENED
    } else {
        SCREENED
    };
    let mut fits: Vec<usize> = new.iter().copied().take(kept).collect();
    let mut screened_out = Vec::new();
    if first_round {
        for &i in &new {
            if !fits.iter().any(|&j| LIBRARY[j].effect == LIBRARY[i].effect) {
                fits.push(i);
            }
        }
        screened_out = new
            .iter()
            .filter(|i| !fits.contains(i))
            .map(|&i| (LIBRARY[i], scores[i]))
            .collect();
    }
    fits.extend(current.effects.iter().filter_map(|&effect| {
        (0..LIBRARY.len())
            .filter(|&i| LIBRARY[i].effect == effect && LIBRARY[i].named(observation))
            .filter(|&i| current.refined_by(&LIBRARY[i]) && scores[i] > 0.0)
            .max_by(|&a, &b| scores[a].total_cmp(&scores[b]))
    }));
    (fits, screened_out)
}

/// The library candidates `indices` fitted on top of `current` (in parallel), each with
/// its evidence against it.
fn fit_candidates(
    problem: &Problem,
    axes: &[usize],
    current: &Current,
    starts: &Starts,
    scores: &[f64],
    indices: &[usize],
) -> Vec<FittedCandidate> {
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    let reference = blocks(&current.scored);
    indices
        .par_iter()
        .filter_map(|&i| {
            let c = &LIBRARY[i];
            let (scored, fit_note) = super::candidate_fit::fit_candidate(
                problem,
                c,
                axes,
                (&current.scored.params, &current.names, &current.values),
                starts.get(c.effect),
            )?;
            let evidence = Evidence::between(&reference, &blocks(&scored));
            Some(FittedCandidate {
                candidate: *c,
                at_floor: at_floor(c, &scored),
                scored,
                fit_note,
                residual_score: scores[i],
                evidence,
            })
        })
        .collect()
}

/// The note of a round that adds nothing: the candidate that validates best against the
/// model before it, and what it falls short of (a user who expects a
/// second effect sees how near it came).
fn stopped_short(round: usize, fitted: &[FittedCandidate], rule: &Rule) -> String {
    // A candidate fitted to where its effect vanishes gained only through the parameters
    // refitted with it: not a near miss.
    let best = fitted
        .iter()
        .filter(|f| !f.at_floor)
        .max_by(|a, b| a.evidence.gain.total_cmp(&b.evidence.gain));
    match best {
        Some(f) => format!(
            "step {round}: none added; the best, {} ({}): {}",
            f.candidate.effect,
            f.candidate.form,
            f.evidence.verdict(rule).reasons().unwrap_or_else(|| {
                format!(
                    "{}, but not a form to name here (a refinement, or named only with the \
                     pressures)",
                    f.evidence.describe()
                )
            })
        ),
        None => format!("step {round}: none added; every candidate fitted to where it vanishes"),
    }
}

/// Forward selection over the library from `current` (the model after `steps`): each round fits every candidate whose effect the
/// model does not have yet on top of the current model (its strength, companions and every
/// parameter fitted so far together), and adds the one with the lowest validation error
/// among those the rule accepts against the current model, provided every passing
/// candidate of another effect validates significantly worse than it (or, in a tie of the
/// shared supply with per-axis effects, the two axes' residual structure rules the others
/// out: [`settled_by_structure`]); it stops when none
/// passes, when rivals stay, or at [`MAX_EFFECTS`]. Forms of one effect compete inside
/// the round; the best one is the form reported. A backward check then refits the model
/// without each effect in turn and drops an effect the others made redundant.
fn forward(
    problem: &Problem,
    axes: &[usize],
    mut current: Current,
    mut steps: Vec<Step>,
    starts: &Starts,
    scores: &[f64],
    rule: &Rule,
) -> Run {
    let mut first_round = Vec::new();
    let mut not_distinguishable = Vec::new();
    let mut notes = Vec::new();
    let mut screened_out = Vec::new();
    let mut tie = Vec::new();
    let mut undecided = None;
    while steps.len() < MAX_EFFECTS {
        let round = steps.len() + 1;
        let round_scores = if steps.is_empty() {
            scores.to_vec()
        } else {
            residual_scores(problem, axes, &current, &current.forms)
        };
        let (chosen, screened) = round_candidates(
            &current,
            &round_scores,
            steps.is_empty(),
            problem.observation,
        );
        if steps.is_empty() {
            screened_out = screened;
        }
        notes.push(format!(
            "step {round}: screened by the score test at the current model, fitted: {}",
            chosen
                .iter()
                .map(|&i| format!(
                    "{} ({}) {:.3}",
                    LIBRARY[i].effect, LIBRARY[i].form, round_scores[i]
                ))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        let fit = |indices: &[usize]| {
            fit_candidates(problem, axes, &current, starts, &round_scores, indices)
        };
        let mut fitted = fit(&chosen);
        let mut tried = chosen.clone();
        // An effect is ruled out as a rival of the best only by its best form: the forms
        // of every contending effect not fitted yet are fitted before the decision (on a
        // survey record a tilt with a stiffening spring, fitted in its constant form only,
        // lost to a one-chamber leak, 72.6 % against 75.3 %, and the leak was named).
        loop {
            let mut missing = untried_forms(&fitted, &current.effects, rule, problem.observation);
            // A form whose fit gave nothing is not asked for again.
            missing.retain(|i| !tried.contains(i));
            tried.extend(&missing);
            if missing.is_empty() {
                break;
            }
            notes.push(format!(
                "step {round}: the other forms of the contending effects fitted: {}",
                missing
                    .iter()
                    .map(|&i| format!("{} ({})", LIBRARY[i].effect, LIBRARY[i].form))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            fitted.extend(fit(&missing));
        }
        notes.extend(fitted.iter().map(|f| {
            format!(
                "step {round}: {} ({}) {}",
                f.candidate.effect, f.candidate.form, f.fit_note
            )
        }));
        if first_round.is_empty() {
            // A form screened out but fitted as a contender is reported with the fits.
            screened_out.retain(|(c, _): &(Candidate, f64)| {
                !fitted
                    .iter()
                    .any(|f| f.candidate.effect == c.effect && f.candidate.form == c.form)
            });
            first_round = fitted.clone();
        }
        let Some(best) = best_of(&fitted, &current.effects, rule, problem.observation) else {
            notes.push(stopped_short(round, &fitted, rule));
            break;
        };
        let rivals = rivals_of(best, &fitted, rule, problem);
        let settled = (!rivals.is_empty())
            .then(|| settled_by_structure(best, &rivals, &fitted, rule, problem))
            .flatten();
        let best = match settled {
            Some((winner, note)) => {
                notes.push(format!("step {round}: {note}"));
                winner
            }
            None if rivals.is_empty() => best,
            None => {
                notes.push(format!(
                    "step {round}: {} validates best but not significantly better than {}: stopped",
                    best.candidate.effect,
                    rivals.join(", ")
                ));
                if steps.is_empty() {
                    not_distinguishable.push(best.candidate.effect);
                    for r in &rivals {
                        if !not_distinguishable.contains(r) {
                            not_distinguishable.push(r);
                        }
                    }
                    // Only a first round's tie is settled (`settle`).
                    tie = contenders(best, &rivals, &fitted, rule)
                        .into_iter()
                        .cloned()
                        .collect();
                } else {
                    undecided = Some(best.scored.clone());
                }
                break;
            }
        };
        notes.push(format!(
            "step {round}: {} ({}) added: {}",
            best.candidate.effect,
            best.candidate.form,
            best.evidence.describe()
        ));
        let step = Step {
            candidate: best.candidate,
            scored: best.scored.clone(),
            evidence: best.evidence,
        };
        current = current.with(&step);
        steps.push(step);
    }
    Run {
        selection: Selection {
            steps,
            first_round,
            screened_out,
            not_distinguishable,
            undecided,
            notes,
        },
        current,
        tie,
    }
}

/// A forward selection's result, the model it ended on, and the candidates that stopped its
/// first round undecided (empty when it stopped otherwise).
struct Run {
    selection: Selection,
    current: Current,
    tie: Vec<FittedCandidate>,
}

/// Forward selection ([`forward`]) from the calibrated `baseline`, a tie settled by the
/// continuations of its contenders ([`settle`]), then the backward check.
pub(super) fn select(
    problem: &Problem,
    axes: &[usize],
    baseline: Current,
    starts: &Starts,
    scores: &[f64],
    rule: &Rule,
) -> Selection {
    let run = forward(
        problem,
        axes,
        baseline.clone(),
        Vec::new(),
        starts,
        scores,
        rule,
    );
    let mut selection = settle(problem, axes, run, starts, scores, rule);
    let named = selection.steps.len();
    backward_check(
        problem,
        &baseline,
        &mut selection.steps,
        &mut selection.notes,
        rule,
    );
    if selection.steps.len() < named {
        // The tie's model had the effect dropped.
        selection.undecided = None;
    }
    exchange_first(
        problem,
        axes,
        &baseline,
        &mut selection,
        starts,
        scores,
        rule,
    );
    selection
}

/// Forward selection is greedy: the first effect is the one that explains most alone, and
/// where the rig has two effects a third that mimics their sum can win the first round
/// and keep one of the two out (survey record 17-085, a seal leak and a leak of both
/// chambers on one axis with the pressures: a regulator's sag 65.9 % lower, the leak to
/// the atmosphere 45 %; then the seal leak, and the leak to the atmosphere added nothing
/// beside the sag). So when two effects or more are named, the first is exchanged: the
/// second step's model refitted without it must pass the rule against the baseline, and
/// the selection goes on from it (the floating search of P. Pudil, J. Novovicova,
/// J. Kittler, "Floating search methods in feature selection", Pattern Recognition
/// Letters 15, 1994, its conditional exclusion of the first feature). The continuation
/// replaces the selection only when it ends with other effects and the selection's final
/// model validates significantly worse than the continuation's (the t test of one model
/// against one, as [`settle`] compares continuations); a continuation that stopped
/// undecided does not.
fn exchange_first(
    problem: &Problem,
    axes: &[usize],
    baseline: &Current,
    selection: &mut Selection,
    starts: &Starts,
    scores: &[f64],
    rule: &Rule,
) {
    use crate::identify::wrist::names::{own_names, value_of, with_values};
    let steps = &selection.steps;
    if steps.len() < 2
        || steps[1..]
            .iter()
            .any(|s| s.candidate.effect == steps[0].candidate.effect)
    {
        return;
    }
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    let second = &steps[1].scored;
    let all: Vec<String> = second.values.keys().cloned().collect();
    let own = own_names(&steps[0].candidate, &all);
    let kept: Vec<String> = all.iter().filter(|n| !own.contains(n)).cloned().collect();
    let defaults: Vec<f64> = own
        .iter()
        .map(|n| value_of(&baseline.scored.params, n))
        .collect();
    let without = with_values(&second.params, &own, &defaults);
    let start: Vec<f64> = kept.iter().map(|n| second.values[n]).collect();
    let (params, theta) = problem.calibrate(&without, &kept, &[start], super::problem::PATIENCE);
    let Some(alone) = problem.score(params, kept.into_iter().zip(theta).collect()) else {
        return;
    };
    let evidence = Evidence::between(&blocks(&baseline.scored), &blocks(&alone));
    if !evidence.verdict(rule).passes() {
        return;
    }
    let step = Step {
        candidate: steps[1].candidate,
        scored: alone,
        evidence,
    };
    let run = forward(
        problem,
        axes,
        baseline.with(&step),
        vec![step],
        starts,
        scores,
        rule,
    );
    let sorted = |steps: &[Step]| {
        let mut e: Vec<&str> = steps.iter().map(|s| s.candidate.effect).collect();
        e.sort_unstable();
        e.dedup();
        e
    };
    let (original, exchanged) = (
        &selection.steps.last().expect("two steps").scored,
        &run.current.scored,
    );
    let name = |steps: &[Step]| sorted(steps).join(" + ");
    if run.selection.undecided.is_some() || sorted(&run.selection.steps) == sorted(&selection.steps)
    {
        return;
    }
    let better =
        Evidence::between(&blocks(exchanged), &blocks(original)).significantly_higher(rule);
    selection.notes.push(format!(
        "exchange of the first effect: from {} alone the selection ends with {}, {}",
        selection.steps[1].candidate.effect,
        name(&run.selection.steps),
        if better {
            format!(
                "which validates significantly better than {}: adopted",
                name(&selection.steps)
            )
        } else {
            format!(
                "not significantly better than {}: kept",
                name(&selection.steps)
            )
        }
    ));
    if better {
        selection
            .notes
            .extend(run.selection.notes.iter().map(|n| format!("exchange: {n}")));
        selection.steps = run.selection.steps;
    }
}

/// A round that stopped because its best candidate was not significantly better than a
/// rival of another effect is looked at one step further: each contender is added in turn
/// and the selection goes on from it. Two effects that are both in the rig each explain
/// part of what the model lacks, so alone neither may stand out (on a survey record with a
/// ramped valve and a one-chamber leak, the valve's delays form and a line stayed level and
/// the leak, hidden under them, was never tried); with one of them in the model, the other
/// does. The round's best candidate's own continuation is adopted only if it validates
/// significantly better than every continuation that ends with other effects (one that
/// stopped undecided itself is compared at the model it stopped at). A rival's
/// continuation can keep the record undecided but not win it: that would overturn the
/// round's own ranking (on a survey record of directional heat exchange the valve's
/// delays with a polytropic exponent validated better than the charging/discharging heat
/// form alone, and there was no valve effect in the rig). Otherwise the record stays
/// undecided as the round left it. Continuations do not branch again, and only the first
/// round's tie is settled: a tie after an effect was named is between two ways to take up
/// what the named effect's form left, and stops the selection as before. From the
/// position alone the lags in the loop are not told apart this way either
/// ([`POSITION_LAGS`]): linearised they are one lag, and what follows either is the same.
fn settle(
    problem: &Problem,
    axes: &[usize],
    run: Run,
    starts: &Starts,
    scores: &[f64],
    rule: &Rule,
) -> Selection {
    let Run {
        mut selection,
        current,
        tie,
    } = run;
    let lags = tie
        .iter()
        .filter(|f| POSITION_LAGS.contains(&f.candidate.effect))
        .count();
    if tie.len() < 2 || (problem.observation == Observation::PositionOnly && lags > 1) {
        return selection;
    }
    let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
    let sse = |s: &Scored| blocks(s).iter().sum::<f64>();
    let branches: Vec<Run> = tie
        .iter()
        .map(|f| {
            let step = Step {
                candidate: f.candidate,
                scored: f.scored.clone(),
                evidence: f.evidence,
            };
            let steps = [selection.steps.clone(), vec![step.clone()]].concat();
            forward(
                problem,
                axes,
                current.with(&step),
                steps,
                starts,
                scores,
                rule,
            )
        })
        .collect();
    let effects_of = |r: &Run| {
        let mut e = r.current.effects.clone();
        e.sort_unstable();
        e
    };
    // The best's own continuation against one model per other set of effects (its
    // best-validating continuation); those that end as the best's does are its model.
    let own = &branches[0];
    let mut others: Vec<&Run> = Vec::new();
    for b in branches[1..]
        .iter()
        .filter(|b| effects_of(b) != effects_of(own))
    {
        match others.iter_mut().find(|m| effects_of(m) == effects_of(b)) {
            Some(m) if sse(&b.current.scored) < sse(&m.current.scored) => *m = b,
            Some(_) => {}
            None => others.push(b),
        }
    }
    let worse = |m: &Run| {
        Evidence::between(&blocks(&own.current.scored), &blocks(&m.current.scored))
            .significantly_higher(rule)
    };
    let name = |r: &Run| effects_of(r).join(" + ");
    let names = |runs: &[&Run]| runs.iter().map(|m| name(m)).collect::<Vec<_>>().join("; ");
    if !others.iter().all(|m| worse(m)) {
        selection.notes.push(format!(
            "the contenders' continuations stay undecided: the best's, {}, is not significantly better than {}",
            name(own),
            names(&others)
        ));
        return selection;
    }
    selection.notes.push(if others.is_empty() {
        format!("the contenders' continuations all end with {}", name(own))
    } else {
        format!(
            "the contenders' continuations: the best's, {}, validates significantly better than {}",
            name(own),
            names(&others)
        )
    });
    for (b, f) in branches.iter().zip(&tie) {
        let from = f.candidate.effect;
        selection.notes.extend(
            b.selection
                .notes
                .iter()
                .map(|n| format!("continuation from {from}: {n}")),
        );
    }
    selection.steps = own.selection.steps.clone();
    selection.undecided = own.selection.undecided.clone();
    selection.not_distinguishable.clear();
    selection
}
