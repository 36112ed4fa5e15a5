//! Step 5, explain: what the report says beyond the decision: the verdict of every
//! candidate fitted, the experiment that would separate rivals, and the residual
//! diagnostics (RMSE, whiteness).

use super::problem::{Problem, Scored};
use super::select::{Selection, MAX_EFFECTS};
use super::setup::OBSERVER_WARM_UP;
use super::state::FittedCandidate;
use super::{Identification, Options};
use crate::identify::evidence::{Rule, DECIDING_POWER};
use crate::identify::report::{LongerRecord, Values};
use crate::identify::residual;
use crate::identify::wrist::candidates::{Candidate, LIBRARY};
use crate::identify::wrist::names::value_of;
use crate::identify::wrist::shooting::Prediction;
use crate::io::data::Record;
use crate::model::WristParams;

/// The experiment that would separate the first two of `rivals` (effect names) best, from
/// their best-validating fits of the first round (`experiment.rs`), on the first record.
fn suggestion(
    problem: &Problem,
    fitted: &[FittedCandidate],
    rivals: &[&'static str],
) -> Option<crate::identify::report::Suggestion> {
    let fit_of = |effect: &str| {
        fitted
            .iter()
            .filter(|f| f.candidate.effect == effect)
            .max_by(|a, b| a.evidence.gain.total_cmp(&b.evidence.gain))
    };
    let (a, b) = (fit_of(rivals.first()?)?, fit_of(rivals.get(1)?)?);
    let part = &problem.parts[0];
    let position_noise = problem.noise.first().copied()?;
    crate::identify::wrist::experiment::suggest(
        part.record,
        [a.candidate.effect, b.candidate.effect],
        &part.params(&a.scored.params),
        &part.params(&b.scored.params),
        position_noise,
        problem.observation.pressures(),
    )
}

/// Where nothing is named and no rivals stay: the first round's candidate that a longer
/// record would decide soonest (fewest blocks), and that record's length, from the
/// records' validation windows and the window rule of `setup.rs`.
fn longer_record(
    problem: &Problem,
    fitted: &[FittedCandidate],
    rule: &Rule,
) -> Option<LongerRecord> {
    let (f, needed) = fitted
        .iter()
        .filter(|f| !f.at_floor && f.candidate.named(problem.observation))
        .filter_map(|f| Some((f, f.evidence.blocks_to_decide(rule, DECIDING_POWER)?)))
        .min_by_key(|&(_, needed)| needed)?;
    let validation_seconds: f64 = windows(problem)
        .iter()
        .map(|[_, validation]| validation[1] - validation[0])
        .sum();
    let block_seconds = validation_seconds / f.evidence.blocks as f64;
    Some(LongerRecord {
        effect: f.candidate.effect.to_string(),
        form: f.candidate.form.to_string(),
        blocks: f.evidence.blocks,
        blocks_needed: needed,
        block_seconds,
        record_seconds: super::setup::record_holding(
            problem.options,
            needed as f64 * block_seconds,
        ),
        power: DECIDING_POWER,
    })
}

/// Per-column RMSE of a prediction, SI.
pub fn rmse(p: &Prediction) -> Values {
    p.rms().into_iter().collect()
}

/// Per-column whiteness fraction, mean r_k^2 and autocorrelation of the residual.
pub fn whiteness(
    p: &Prediction,
    lags: usize,
) -> (Values, Values, std::collections::BTreeMap<String, Vec<f64>>) {
    let mut fraction = Values::new();
    let mut mean_square = Values::new();
    let mut acf = std::collections::BTreeMap::new();
    for (c, name) in p.columns.iter().enumerate() {
        let segments = p.segments(c);
        let w = residual::whiteness(&segments, lags);
        fraction.insert(name.clone(), w.fraction_inside);
        mean_square.insert(name.clone(), w.mean_square);
        acf.insert(name.clone(), residual::autocorrelation(&segments, lags));
    }
    (fraction, mean_square, acf)
}

/// The report's method, as far as the records set it: the multiple shooting with each
/// column's noise level, what the observation allows, the initial pressures of each record
/// (`rigs`, with their notes) and how several records are joined.
pub(super) fn method_preamble(
    problem: &Problem,
    rigs: &[(WristParams, Vec<String>)],
    options: &Options,
) -> Vec<String> {
    let mut method = vec![
        format!(
            "multiple shooting: restart from the measured state every {} samples, prediction \
             error per measured column; residuals divided by each column's noise level \
             (median absolute m-th difference / (0.6745 sqrt C(2m, m)), smallest over m = 2..=6): {}",
            options.shooting.horizon_for(problem.observation.pressures()),
            problem
                .columns
                .iter()
                .zip(&problem.noise)
                .map(|(c, s)| format!("{c} {s:.3e}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        if problem.observation.pressures() {
            format!(
                "pressures measured: valves reconstructed from position, reference and \
                 carrier; baseline start from the equation error of eq. (9), then \
                 Levenberg-Marquardt on the multiple-shooting error; the first \
                 {OBSERVER_WARM_UP} s (the start transient) is left out of the fit window"
            )
        } else {
            format!(
                "position only: chamber pressures carried over by the model between restarts \
                 (the model as observer), whose first {OBSERVER_WARM_UP} s (its warm-up from \
                 the rig's initial pressures) the fit window leaves out; Levenberg-Marquardt \
                 from the rig values and from all +20 %"
            )
        },
    ];
    let several = rigs.len() > 1;
    for (k, (_, notes)) in rigs.iter().enumerate() {
        let of = if several {
            format!(" (record {})", k + 1)
        } else {
            String::new()
        };
        method.extend(notes.iter().map(|n| format!("initial pressures{of}: {n}")));
    }
    if several {
        method.push(format!(
            "{} records identified together (records.rs): shared model parameters, each \
             record with its own settings ({}), fit on its first {:.0} % (at most {} s after \
             the warm-up), validated on the rest",
            rigs.len(),
            problem
                .parts
                .iter()
                .enumerate()
                .map(|(k, p)| format!(
                    "record {}: {}",
                    k + 1,
                    if p.overrides.is_empty() {
                        "as record 1".to_string()
                    } else {
                        p.overrides
                            .iter()
                            .map(|(n, v)| format!("{n} = {v:.6e}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                ))
                .collect::<Vec<_>>()
                .join("; "),
            100.0 * options.fit_fraction,
            options.max_fit_seconds
        ));
    }
    method
}

/// The verdict of each first-round candidate: accepted (the one at `accepted`), not
/// distinguishable from the best, passing but beaten, or rejected with the rule's reason.
fn verdicts(
    fitted: &[FittedCandidate],
    accepted: Option<usize>,
    not_distinguishable: &[&str],
    rule: &Rule,
) -> Vec<String> {
    fitted
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let text = f.evidence.describe();
            match (Some(i) == accepted, f.evidence.verdict(rule).reasons()) {
                (_, None) if f.at_floor => {
                    format!("rejected: fitted at the floor of its range ({text})")
                }
                (true, None) => format!("accepted: {text}"),
                (false, None) if not_distinguishable.contains(&f.candidate.effect) => {
                    format!("not distinguishable from the best: {text}")
                }
                (false, None) => {
                    format!("passes the rule but another candidate validates better: {text}")
                }
                (_, Some(why)) => format!("rejected: {why}"),
            }
        })
        .collect()
}

/// The decision rule in words, for the report's method.
fn decision_note(rule: &Rule) -> String {
    format!(
        "decision: forward selection, each step the candidate with the lowest validation error \
         among those that pass the blocked test against the model before it (each \
         multiple-shooting prediction of the validation window is a block; {}), \
         named only if every passing candidate of another effect validates significantly \
         worse in the same test; then a backward check that every effect still passes \
         against the model refitted without it; at most {MAX_EFFECTS} effects; whiteness \
         and spectra are diagnostics only",
        crate::identify::friction_rig::rule_text(rule)
    )
}

/// Each record's fit and validation windows in its own time, s.
fn windows(problem: &Problem) -> Vec<[[f64; 2]; 2]> {
    problem
        .parts
        .iter()
        .map(|p| {
            let t = &p.record.times;
            [
                [t[p.fit.start], t[p.fit.end.saturating_sub(1)]],
                [t[p.validation.start.min(t.len() - 1)], t[t.len() - 1]],
            ]
        })
        .collect()
}

/// The identification as reported: the selection's result from `baseline`, with the
/// `settings` calibrated as uncertain, the candidates' `ranks` in the library's order, the
/// verdicts, the suggested experiment and the signals the residual is compared with.
#[allow(clippy::too_many_arguments)]
pub(super) fn identification(
    problem: &Problem,
    records: &[(&Record, WristParams)],
    selection: Selection,
    baseline: Scored,
    settings: &[(String, f64)],
    ranks: &[usize],
    rule: &Rule,
    mut method: Vec<String>,
    rig: &WristParams,
) -> Identification {
    let fitted = selection.first_round;
    let first = selection.steps.first().map(|s| s.candidate);
    let accepted = first.and_then(|c| {
        fitted
            .iter()
            .position(|f| f.candidate.effect == c.effect && f.candidate.form == c.form)
    });
    let not_distinguishable = selection.not_distinguishable;
    let rank_of = |c: &Candidate| {
        ranks[LIBRARY
            .iter()
            .position(|l| l.effect == c.effect && l.form == c.form)
            .expect("from the library")]
    };
    let all: Vec<&Record> = records.iter().map(|r| r.0).collect();
    method.push(decision_note(rule));
    Identification {
        times: crate::identify::wrist::records::joined_times(&all),
        columns: problem.columns.clone(),
        noise: problem.noise.clone(),
        windows: windows(problem),
        observation: problem.observation,
        baseline,
        verdicts: verdicts(&fitted, accepted, &not_distinguishable, rule),
        suggested_experiment: suggestion(problem, &fitted, &not_distinguishable),
        longer_record: (selection.steps.is_empty() && not_distinguishable.is_empty())
            .then(|| longer_record(problem, &fitted, rule))
            .flatten(),
        ranks: fitted.iter().map(|f| rank_of(&f.candidate)).collect(),
        screened_out: selection
            .screened_out
            .iter()
            .map(|&(c, score)| (c, score, rank_of(&c)))
            .collect(),
        candidates: fitted,
        steps: selection.steps,
        settings: settings
            .iter()
            .map(|(n, u)| (n.clone(), value_of(rig, n), *u))
            .collect(),
        accepted,
        not_distinguishable,
        method,
        signals: crate::identify::wrist::signals::of_records(
            records,
            problem.options.shooting.half_window,
            problem.options.shooting.comparator_grid,
        ),
    }
}
