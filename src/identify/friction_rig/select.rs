//! The forward selection over the rig's effects, each step against the model before it
//! on the validation runs, and the report's confidence.

use super::*;

/// Ranking of the candidates before they are fitted: the share of the baseline residual
/// each candidate's terms explain beyond what the baseline's own sensitivities explain
/// (non-zero for those only through the kinks of the Fig. 4 law and parameters held at
/// their bounds).
pub(super) fn residual_scores(baseline: &Fitted, samples: &[Sample], mid: f64) -> Vec<f64> {
    let fit_used: Vec<&Sample> = samples.iter().filter(|s| s.used && !s.validation).collect();
    let fit_residual: Vec<f64> = samples
        .iter()
        .zip(&baseline.residual)
        .filter(|(s, _)| s.used && !s.validation)
        .map(|(_, r)| *r)
        .collect();
    let base_columns = baseline_parameters().len();
    let explained = |e: Effect, columns: usize| {
        let mut s = sensitivities(e, &baseline.params, &fit_used, mid);
        s.truncate(columns);
        residual::explained_fraction(&fit_residual, &s)
    };
    let baseline_explained = explained(Effect::ConstantLoad, base_columns);
    Effect::ALL
        .iter()
        .map(|&e| (explained(e, usize::MAX) - baseline_explained).max(0.0))
        .collect()
}

/// Sum of squared residuals of each validation run of each file: the blocks of the
/// decision rule (`evidence.rs`). A stroke is one pass of the seal over the bore, the
/// natural unit of repetition of the experiment.
pub(super) fn validation_blocks(samples: &[Sample], residual: &[f64]) -> Vec<f64> {
    let mut blocks: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
    for (s, r) in samples.iter().zip(residual) {
        if s.used && s.validation {
            *blocks.entry((s.file, s.run)).or_default() += r * r;
        }
    }
    blocks.into_values().collect()
}

/// Most effects the selection adds: the rig's force balance has two physical corrections
/// to the bore-area model (friction and force offsets that scale with pressure) and one
/// more for a load the experimenter did not declare.
pub(super) const MAX_EFFECTS: usize = 3;

/// What the forward selection found: each accepted model with its evidence against the
/// model before it, the first round's fits (one per [`Effect::ALL`], against the
/// baseline), and notes for the report's method.
pub(super) struct Selection {
    pub(super) steps: Vec<(Fitted, Evidence)>,
    pub(super) first_round: Vec<(Fitted, Evidence)>,
    pub(super) notes: Vec<String>,
}

/// Forward selection: from the baseline, each round fits every effect not yet in the model
/// together with it (every parameter refitted), keeps the one with the lowest validation
/// error among those the rule accepts against the current model, and stops when none
/// passes. Then each accepted effect must still pass against the model refitted without
/// it (backward check), or it is dropped.
pub(super) fn select(samples: &[Sample], mid: f64, baseline: &Fitted, rule: &Rule) -> Selection {
    let blocks = |m: &Fitted| validation_blocks(samples, &m.residual);
    let mut current = baseline.clone();
    let mut steps: Vec<(Fitted, Evidence)> = Vec::new();
    let mut first_round = Vec::new();
    let mut notes = Vec::new();
    while steps.len() < MAX_EFFECTS {
        let remaining: Vec<Effect> = Effect::ALL
            .into_iter()
            .filter(|e| !current.effects.contains(e))
            .collect();
        let reference = blocks(&current);
        let fits: Vec<(Fitted, Evidence)> = remaining
            .par_iter()
            .map(|&e| {
                let mut effects = current.effects.clone();
                effects.push(e);
                let m = fit_model(&effects, samples, mid, Some(&current.params));
                let evidence = Evidence::between(&reference, &blocks(&m));
                (m, evidence)
            })
            .collect();
        if first_round.is_empty() {
            first_round = fits.clone();
        }
        let best = fits
            .iter()
            .filter(|(_, e)| e.verdict(rule).passes())
            .min_by(|a, b| a.1.gain.total_cmp(&b.1.gain).reverse());
        let Some(best) = best.cloned() else {
            break;
        };
        notes.push(format!(
            "step {}: {} added ({})",
            steps.len() + 1,
            best.0.effects.last().expect("an effect").name(),
            best.1.describe()
        ));
        current = best.0.clone();
        steps.push(best);
    }
    // Backward check: an effect that a later one made redundant is dropped.
    while steps.len() > 1 {
        let full = &steps.last().expect("steps").0;
        let redundant = full.effects.iter().enumerate().find_map(|(i, e)| {
            let mut without = full.effects.clone();
            without.remove(i);
            let m = fit_model(&without, samples, mid, Some(&params_without(full, i)));
            let evidence = Evidence::between(&blocks(&m), &blocks(full));
            evidence.verdict(rule).reasons().map(|why| (*e, why))
        });
        let Some((effect, why)) = redundant else {
            break;
        };
        notes.push(format!(
            "backward check: {} dropped, the model without it is as good ({why})",
            effect.name()
        ));
        let kept: Vec<Effect> = full
            .effects
            .iter()
            .copied()
            .filter(|e| *e != effect)
            .collect();
        steps = cumulative(&kept, samples, mid, baseline, &blocks);
    }
    Selection {
        steps,
        first_round,
        notes,
    }
}

/// The parameters of `model` less those of its `i`-th effect: the start of its refit
/// without that effect (every other parameter where the full fit left it).
pub(super) fn params_without(model: &Fitted, i: usize) -> Vec<f64> {
    let base = baseline_parameters().len();
    let own = |e: &Effect| e.parameters().len();
    let start = base + model.effects[..i].iter().map(own).sum::<usize>();
    let end = start + own(&model.effects[i]);
    [&model.params[..start], &model.params[end..]].concat()
}

/// The models baseline + `effects[..=k]` for every k, refitted in turn, each with its
/// evidence against the one before it.
pub(super) fn cumulative(
    effects: &[Effect],
    samples: &[Sample],
    mid: f64,
    baseline: &Fitted,
    blocks: &dyn Fn(&Fitted) -> Vec<f64>,
) -> Vec<(Fitted, Evidence)> {
    let mut previous = baseline.clone();
    let mut steps = Vec::new();
    for k in 0..effects.len() {
        let m = fit_model(&effects[..=k], samples, mid, Some(&previous.params));
        let evidence = Evidence::between(&blocks(&previous), &blocks(&m));
        previous = m.clone();
        steps.push((m, evidence));
    }
    steps
}

/// The statement of the report: what was added and how firmly, or why nothing was.
pub(super) fn confidence(
    candidates: &[Candidate],
    effects: &[EffectStep],
    rule: &Rule,
) -> Confidence {
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    order.sort_by(|&a, &b| {
        candidates[b]
            .validation_improvement
            .total_cmp(&candidates[a].validation_improvement)
    });
    let best = order.first().map(|&i| &candidates[i]);
    let runner = order.get(1).map(|&i| &candidates[i]);
    let statement = if effects.is_empty() {
        match best {
            Some(b) => format!(
                "no candidate earns its place ({}): the best, {}, {}",
                rule_text(rule),
                b.effect,
                b.verdict
            ),
            None => "no candidates were fitted".to_string(),
        }
    } else {
        let steps: Vec<String> = effects
            .iter()
            .map(|e| format!("{} ({}: {})", e.effect, e.form, e.evidence.describe()))
            .collect();
        format!(
            "added in turn, each against the model before it on runs the fits never saw: {}. BIC values assume white errors and overstate the evidence; the blocked validation test is the one to trust.",
            steps.join("; then ")
        )
    };
    Confidence {
        statement,
        best_improvement: best.map_or(0.0, |c| c.validation_improvement),
        runner_up: runner.map(|r| r.effect.clone()),
        runner_up_improvement: runner.map(|r| r.validation_improvement),
        not_distinguishable: Vec::new(),
    }
}
