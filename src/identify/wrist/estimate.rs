//! Position-only records (issue 4: "position-only data needs output error with a state
//! estimate"): what the identification does differently when no chamber pressure is
//! measured.
//!
//! The state estimate is the model itself run as an observer of the pressures
//! ([`super::shooting`]): x and v held to the measured motion, the chamber pressures free.
//! Two consequences for the fit, both here:
//!
//! - the observer starts from the rig's initial pressures, so the fit window leaves out its
//!   warm-up ([`super::pipeline::OBSERVER_WARM_UP`]);
//! - the calibrated baseline has already traded its friction against whatever the paper's
//!   model lacks (a leak looks like more damping and less Coulomb friction through the
//!   position), and with no equation error to start a candidate elsewhere, the
//!   Levenberg-Marquardt run of a candidate from that baseline stays in its basin. The
//!   second start is the rig's own friction ([`rig_starts`]).

use super::candidates::LIBRARY;
use crate::identify::report::{Score, Values};
use crate::model::WristParams;
use crate::simulation::Configuration;
use crate::variables;

/// Second start of every candidate's fit on a position-only record: the calibrated
/// baseline parameters `names` at the rig's values (the candidate's strength as the first
/// start has it), by effect.
pub fn rig_starts(
    rig: &WristParams,
    names: &[String],
) -> std::collections::BTreeMap<&'static str, Values> {
    let c = Configuration {
        params: *rig,
        ..Configuration::default()
    };
    let values: Values = names
        .iter()
        .filter_map(|n| {
            let v = variables::by_name(n)?.parameter(&c)?;
            Some((n.clone(), v))
        })
        .collect();
    LIBRARY.iter().map(|c| (c.effect, values.clone())).collect()
}

/// How far apart, in validation RMSE, the accepted candidate and the runner-up must be on a
/// position-only record, as a fraction of the calibrated baseline's: a tenth. Less, and the
/// position alone does not say which of the two effects the rig has (both act on the
/// chambers, and the position sees them only through the motion).
pub const MIN_VALIDATION_MARGIN: f64 = 0.10;

/// How much lower another candidate's fit-window BIC may be than the accepted one's before
/// the two windows disagree about the effect: 10, "very strong" evidence on the scale of
/// Kass and Raftery (1995). On the internal-leak record before the observer warm-up
/// (`pipeline.rs`), heat transfer validated best (40 % lower) while the leak's fit-window
/// BIC was 600 lower: the wrong effect was named.
pub const MAX_BIC_DEFICIT: f64 = 10.0;

/// Pairs of candidates that the position alone does not tell apart: a first-order spool
/// (`valve_dynamics`) and a first-order sensor (`sensor_lag`) each add one lag inside the
/// position loop, one in the forward path, one in the feedback path, and the recorded
/// position sees both through the same closed loop. On the synthetic records
/// (tests/identify_wrist_data.rs survey) a second-order sensor gave sensor_lag 90 % and
/// valve_dynamics 31 % lower validation errors, a ramped valve sensor_lag 52 % and
/// valve_dynamics 14 %: the ranking of the two says nothing about which the rig has.
pub const POSITION_ALIASES: [(&str, &str); 1] = [("sensor_lag", "valve_dynamics")];

/// The check that a named effect is the only explanation the record supports (made on
/// every record; with position only it is needed most): `accepted` (index into `candidates`, as the decision rule chose it) is kept
/// only if no other candidate validates within [`MIN_VALIDATION_MARGIN`] of it and none
/// has a fit-window BIC more than `max_bic_deficit` ([`MAX_BIC_DEFICIT`] with position
/// only) below it, and, if it is one of
/// `aliases` ([`POSITION_ALIASES`] with position only), its partner does not lower the
/// validation error at all. `effects`
/// names the candidates. Returns the kept index and the indices of the candidates it could
/// not be told apart from (empty when kept or when nothing was accepted).
pub fn separate(
    baseline: &Score,
    candidates: &[Score],
    effects: &[&str],
    accepted: Option<usize>,
    aliases: &[(&str, &str)],
    max_bic_deficit: f64,
) -> (Option<usize>, Vec<usize>) {
    let Some(i) = accepted else {
        return (None, Vec::new());
    };
    let best = &candidates[i];
    let margin = MIN_VALIDATION_MARGIN * baseline.validation_rmse;
    let rivals: Vec<usize> = (0..candidates.len())
        .filter(|&j| j != i)
        .filter(|&j| {
            let c = &candidates[j];
            let alias = aliases.iter().any(|&(a, b)| {
                (effects[i], effects[j]) == (a, b) || (effects[i], effects[j]) == (b, a)
            });
            c.validation_rmse < best.validation_rmse + margin
                || c.bic < best.bic - max_bic_deficit
                || (alias && c.validation_rmse < baseline.validation_rmse)
        })
        .collect();
    if rivals.is_empty() {
        (Some(i), rivals)
    } else {
        (None, rivals)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(validation_rmse: f64, bic: f64) -> Score {
        Score {
            validation_rmse,
            bic,
            whiteness: 0.5,
            mean_square_autocorrelation: 0.1,
            white_mean_square: 1e-3,
        }
    }

    /// The rule as position-only records get it.
    fn position_only(
        baseline: &Score,
        candidates: &[Score],
        effects: &[&str],
        accepted: Option<usize>,
    ) -> (Option<usize>, Vec<usize>) {
        separate(
            baseline,
            candidates,
            effects,
            accepted,
            &POSITION_ALIASES,
            MAX_BIC_DEFICIT,
        )
    }

    /// With pressures only the validation margin counts: a rival's better fit-window BIC
    /// (the supply's free volume on the external-leak record) does not veto a clear
    /// validation winner, and the two lags are no aliases.
    #[test]
    fn with_pressures_only_the_validation_margin_separates() {
        let baseline = score(1.0, 4147.0);
        let candidates = [score(0.96, 3120.0), score(0.35, 3728.0)];
        let effects = ["supply_dynamics", "external_leakage"];
        assert_eq!(
            separate(
                &baseline,
                &candidates,
                &effects,
                Some(1),
                &[],
                f64::INFINITY
            ),
            (Some(1), vec![])
        );
        let lags = [score(0.48, 0.0), score(0.86, 60.0)];
        let effects = ["sensor_lag", "valve_dynamics"];
        assert_eq!(
            separate(&baseline, &lags, &effects, Some(0), &[], f64::INFINITY),
            (Some(0), vec![])
        );
        assert_eq!(
            position_only(&baseline, &lags, &effects, Some(0)),
            (None, vec![1])
        );
    }

    /// The record of the defect: the best-validating candidate is beaten on the fit window
    /// by a physically different one, so the record does not say which effect it is.
    #[test]
    fn a_candidate_beaten_on_the_fit_window_is_not_named() {
        let baseline = score(1.0, 4147.0);
        let candidates = [
            score(1.10, 3120.0),
            score(0.60, 3728.0),
            score(0.95, 4077.0),
        ];
        let effects = ["internal_leakage", "heat_transfer", "constant_load"];
        assert_eq!(
            position_only(&baseline, &candidates, &effects, Some(1)),
            (None, vec![0])
        );
    }

    #[test]
    fn a_runner_up_within_the_margin_makes_the_answer_null() {
        let baseline = score(1.0, 100.0);
        let candidates = [score(0.50, 0.0), score(0.55, 5.0), score(0.90, 50.0)];
        let effects = ["constant_load", "internal_leakage", "heat_transfer"];
        assert_eq!(
            position_only(&baseline, &candidates, &effects, Some(0)),
            (None, vec![1])
        );
    }

    #[test]
    fn a_clear_winner_on_both_windows_is_kept() {
        let baseline = score(1.0, 100.0);
        let candidates = [score(0.95, 90.0), score(0.30, 0.0), score(0.85, 5.0)];
        let effects = ["valve_dynamics", "constant_load", "internal_leakage"];
        assert_eq!(
            position_only(&baseline, &candidates, &effects, Some(1)),
            (Some(1), vec![])
        );
        assert_eq!(
            position_only(&baseline, &candidates, &effects, None),
            (None, vec![])
        );
    }

    /// The ramped-valve record: sensor_lag validates far better than valve_dynamics, but
    /// both lower the error, and the position cannot say which lag the rig has.
    #[test]
    fn a_lag_is_not_named_when_the_other_lag_also_explains_part_of_the_record() {
        let baseline = score(1.0, 100.0);
        let candidates = [score(0.48, 0.0), score(0.86, 60.0), score(0.94, 90.0)];
        let effects = ["sensor_lag", "valve_dynamics", "internal_leakage"];
        assert_eq!(
            position_only(&baseline, &candidates, &effects, Some(0)),
            (None, vec![1])
        );
        // A partner that explains nothing leaves the lag named.
        let candidates = [score(0.48, 0.0), score(1.02, 110.0), score(0.94, 90.0)];
        assert_eq!(
            position_only(&baseline, &candidates, &effects, Some(0)),
            (Some(0), vec![])
        );
    }
}
