//! What the records give the identification: the measured axes, each record's fit and
//! validation windows (`records.rs`), and the checks that records fitted together agree.

use super::calibrated::{CALIBRATED, DEFAULT_UNCERTAINTY};
use super::{IdentifyError, Options, RecordProblem};
use crate::identify::wrist::candidates::LIBRARY;
use crate::identify::wrist::records::Part;
use crate::identify::wrist::shooting::predict;
use crate::identify::wrist::Observation;
use crate::io::data::Record;
use crate::model::WristParams;

/// The start of the record the fit window leaves out, s: its restarts are wrong for every
/// model alike, and their squares would set the calibration.
/// - Position only, the chamber pressures there are the observer's (`shooting.rs`), which
///   starts from the rig's initial pressures, not the rig's: on the synthetic null record
///   (tests/identify/identify_wrist_data.rs) the first two 90 ms predictions were off by 700 and
///   160 um at the true parameters (15 um after), 95 % of the fit window's squares
///   (friction and viscous coefficients at their bounds on every position-only record).
/// - With pressures, the start transient (the first step of the reference from rest) is
///   where the restart velocity, smoothed over five samples, is furthest off: on the null
///   record the predictions at the true parameters were 57 um rms over the first 0.3 s and
///   8.6 um after it, and the calibration had put the x Coulomb friction at half the rig's,
///   stiction and viscous at twice (truth: 1.12, 0.9 and 1.25 times); without the start it
///   gives 4.20, 2.29 and 88.9 for the truth's 4.06, 2.38 and 91.9 (3 % friction drift).
pub const OBSERVER_WARM_UP: f64 = 0.3;

/// Sample index of the first time at or after `t`.
fn index_at(times: &[f64], t: f64) -> usize {
    times.partition_point(|&s| s < t)
}

/// Each record's part of the identification (`records.rs`): its settings beyond the first
/// record's (none of them a parameter the identification fits), its fit window (its first
/// `fit_fraction`, at most [`Options::max_fit_seconds`], less the first [`OBSERVER_WARM_UP`])
/// and validation window (the rest),
/// each long enough for one prediction. `rigs`: the records' settings with their initial
/// pressures.
pub(super) fn parts<'a>(
    records: &[(&'a Record, WristParams)],
    rigs: &[(WristParams, Vec<String>)],
    options: &Options,
    observation: Observation,
) -> Result<Vec<Part<'a>>, IdentifyError> {
    let rig = &rigs[0].0;
    let mut parts = Vec::new();
    let mut offset = 0;
    for (k, ((record, _), (own, _))) in records.iter().zip(rigs).enumerate() {
        let overrides = crate::identify::wrist::records::overrides(rig, own);
        if let Some((name, _)) = overrides.iter().find(|o| is_fitted(&o.0)) {
            return Err(IdentifyError::Record {
                record: k + 1,
                problem: RecordProblem::FittedSettingDiffers(name.clone()),
            });
        }
        let times = &record.times;
        let (t0, t1) = (times[0], times[times.len() - 1]);
        let split = index_at(times, t0 + fit_seconds(options, t1 - t0));
        let warm_up = index_at(times, t0 + OBSERVER_WARM_UP).min(split);
        let part = Part {
            record,
            overrides,
            fit: warm_up..split,
            validation: split..times.len(),
            offset,
        };
        let long_enough = [part.fit.clone(), part.validation.clone()].iter().all(|w| {
            predict(
                record,
                &part.params(rig),
                crate::solver::SolverSettings::default(),
                &options.shooting,
                w.clone(),
            )
            .is_some()
        });
        if !long_enough {
            let least = options.shooting.horizon_for(observation.pressures())
                + 2 * options.shooting.half_window
                + 1;
            return Err(IdentifyError::of_record(
                k,
                records.len(),
                RecordProblem::TooShort {
                    samples: times.len(),
                    fit_percent: 100.0 * options.fit_fraction,
                    least,
                },
            ));
        }
        offset += times.len();
        parts.push(part);
    }
    Ok(parts)
}

/// An error unless every record measures the columns of the first.
pub(super) fn same_columns(records: &[(&Record, WristParams)]) -> Result<(), IdentifyError> {
    let first = records[0].0;
    let measured_names = |r: &Record| r.measured.iter().map(|c| c.0.clone()).collect::<Vec<_>>();
    for (k, (r, _)) in records.iter().enumerate().skip(1) {
        if measured_names(r) != measured_names(first) {
            return Err(IdentifyError::Record {
                record: k + 1,
                problem: RecordProblem::OtherColumns {
                    columns: measured_names(r),
                    first: measured_names(first),
                },
            });
        }
    }
    Ok(())
}

/// Whether the identification may fit the parameter `name` (a baseline parameter, a
/// calibration extra, or a candidate's strength or companion).
fn is_fitted(name: &str) -> bool {
    let base = name.split_once('.').map_or(name, |(_, b)| b);
    CALIBRATED.contains(&base)
        || DEFAULT_UNCERTAINTY.iter().any(|e| e.0 == base)
        || LIBRARY
            .iter()
            .any(|c| c.parameter == base || c.free.iter().any(|f| f.name == base))
}

/// Seconds from a record's start to the end of its fit window, for a record of `length`
/// s: `fit_fraction` of it, at most the warm-up and `max_fit_seconds`.
fn fit_seconds(options: &Options, length: f64) -> f64 {
    (options.fit_fraction * length).min(longest_fit(options))
}

fn longest_fit(options: &Options) -> f64 {
    OBSERVER_WARM_UP + options.max_fit_seconds
}

/// The length of a record whose validation window (what [`fit_seconds`] leaves of it)
/// lasts `validation` s: the inverse of `length - fit_seconds(length)`, which grows with
/// the length.
pub(super) fn record_holding(options: &Options, validation: f64) -> f64 {
    let proportional = validation / (1.0 - options.fit_fraction);
    if options.fit_fraction * proportional <= longest_fit(options) {
        proportional
    } else {
        longest_fit(options) + validation
    }
}
