//! What the forward selection (`select.rs`) stands on and produces: the current model,
//! each effect added to it, and a candidate fitted on top of it. Shared by the steps that
//! read them (`decide.rs`, `rank.rs`, `backward.rs`).

use super::problem::Scored;
use crate::identify::evidence::{Evidence, Rule};
use crate::identify::wrist::candidates::{Candidate, Scale};
use crate::identify::wrist::names::{own_names, probe};

/// A fitted candidate with its scores.
#[derive(Debug, Clone)]
pub struct FittedCandidate {
    pub candidate: Candidate,
    pub scored: Scored,
    /// How its Levenberg-Marquardt fit went (start, evaluations, termination).
    pub fit_note: String,
    pub residual_score: f64,
    /// Against the model it was added to, on the validation blocks.
    pub evidence: Evidence,
    /// Its strength fitted to the end of its range where the effect vanishes
    /// ([`at_floor`]).
    pub at_floor: bool,
}

impl FittedCandidate {
    /// Whether it passes `rule` and was not fitted to its floor: a candidate the data ask
    /// for less of than its range allows cannot be what lowered the error. Whatever it
    /// gained came from the parameters refitted with it (a spool lag at its 0.1 ms floor
    /// beside a sensor lag gained 11.6 % on a survey record with a second-order sensor).
    pub fn passes(&self, rule: &Rule) -> bool {
        !self.at_floor && self.evidence.verdict(rule).passes()
    }
}

/// Whether every strength of `c` in `scored` sits at the lower end of a logarithmic range,
/// the end where an effect of one parameter vanishes (a lag of 0.1 ms). A linear range (a
/// load of either sign) vanishes inside it; a form with free companions does not vanish
/// with its strength (a line of the smallest volume still lags by its own time constant:
/// on a survey record of a segmented line, from the position alone, it lowered the error
/// by 54 % with the volume at its floor).
pub(super) fn at_floor(c: &Candidate, scored: &Scored) -> bool {
    if c.scale != Scale::Logarithmic || !c.free.is_empty() {
        return false;
    }
    let mut strengths = scored
        .values
        .iter()
        .filter(|(n, _)| n.split_once('.').is_some_and(|(_, b)| b == c.parameter))
        .map(|(_, &v)| v)
        .peekable();
    strengths.peek().is_some() && strengths.all(|v| at_strength_floor(c, v))
}

/// Whether the strength `v` of `c` is its range's floor on a logarithmic scale, where the
/// effect vanishes.
pub(super) fn at_strength_floor(c: &Candidate, v: f64) -> bool {
    c.scale == Scale::Logarithmic && v <= c.range.0 * (1.0 + 1e-6)
}

/// One effect of the forward selection: the candidate added and the model after it.
#[derive(Debug, Clone)]
pub struct Step {
    pub candidate: Candidate,
    pub scored: Scored,
    /// The model with it against the model before it.
    pub evidence: Evidence,
}

/// The model the selection stands on: its scores, every fitted parameter (baseline and
/// accepted effects) and the effects it has.
#[derive(Clone)]
pub(super) struct Current {
    pub scored: Scored,
    /// Its fitted parameters by FMU name, and their values (those of `scored.values`).
    pub names: Vec<String>,
    pub values: Vec<f64>,
    pub effects: Vec<&'static str>,
    /// The forms of the effects, in the order added.
    pub forms: Vec<&'static str>,
}

impl Current {
    /// The model `scored` with its `effects` in their `forms`.
    pub(super) fn of(scored: Scored, effects: Vec<&'static str>, forms: Vec<&'static str>) -> Self {
        let (names, values) = scored.values.iter().map(|(n, v)| (n.clone(), *v)).unzip();
        Current {
            scored,
            names,
            values,
            effects,
            forms,
        }
    }

    /// This model with `step`'s candidate added.
    pub(super) fn with(&self, step: &Step) -> Self {
        let c = step.candidate;
        let mut effects = self.effects.clone();
        if !effects.contains(&c.effect) {
            effects.push(c.effect);
        }
        let forms = [self.forms.as_slice(), &[c.form]].concat();
        Current::of(step.scored.clone(), effects, forms)
    }

    /// Whether `c` is another form of an effect the model has, fitted on top of it (a
    /// refinement): it must be a form the model does not have and share no parameter
    /// with it.
    pub(super) fn refined_by(&self, c: &Candidate) -> bool {
        self.effects.contains(&c.effect)
            && !self.forms.contains(&c.form)
            && own_names(c, &self.names).is_empty()
            && c.apply(&self.scored.params, probe(c))
                .check_consistency()
                .is_ok()
    }
}
