//! Several records of one rig identified together (`wrist identify --data A.csv --data
//! B.csv ...`): the calibrated baseline and each candidate's parameters are shared, every
//! record keeps its own rig settings (what the experimenter changed between runs, e.g. the
//! supply pressure), its own fit and validation windows (each record's first share fits,
//! the rest validates) and its own multiple-shooting predictions, which never run from one
//! record into the next.
//!
//! Why: some effects cannot be told apart from the baseline within one run. A seal friction
//! that grows with the chamber pressures is a constant Coulomb level as long as the summed
//! chamber pressure stays near its mean, and with the wrist's complementary PWM valves it
//! does (on a synthetic record with the effect: 810 +- 32 kPa gauge, 4 %); across runs at
//! several supply pressures it moves by a factor of two, which is how the friction rig of
//! `docs/formats.md` section 4 measures the same effect.
//!
//! Predictions of all records are joined into one, numbered by a joined sample index
//! (record k's sample j is `offset_k + j`), so that everything downstream (scores, report,
//! plots) reads one prediction. The joined time axis puts each record after the previous
//! one, shifted by a constant, so that a plot shows the records side by side.

use std::ops::Range;

use super::shooting::Prediction;
use crate::io::data::Record;
use crate::model::WristParams;
use crate::variables::{self, Causality};

/// One record in a joint identification.
#[derive(Debug, Clone)]
pub struct Part<'a> {
    pub record: &'a Record,
    /// Parameters to which this record's rig settings give other values than the first
    /// record's, by FMU name: applied to every model scored on this record.
    pub overrides: Vec<(String, f64)>,
    pub fit: Range<usize>,
    pub validation: Range<usize>,
    /// Joined index of this record's first sample.
    pub offset: usize,
}

impl Part<'_> {
    /// `params` (the shared model) with this record's own settings.
    pub fn params(&self, params: &WristParams) -> WristParams {
        let names: Vec<String> = self.overrides.iter().map(|o| o.0.clone()).collect();
        let values: Vec<f64> = self.overrides.iter().map(|o| o.1).collect();
        super::names::with_values(params, &names, &values)
    }
}

/// The parameters (FMU names and values) in which `rig` differs from `first`.
pub fn overrides(first: &WristParams, rig: &WristParams) -> Vec<(String, f64)> {
    variables::of_causality(Causality::Parameter)
        .filter_map(|v| {
            let (x, y) = (v.model_parameter(first)?, v.model_parameter(rig)?);
            (x != y).then(|| (v.name.clone(), y))
        })
        .collect()
}

/// The records' times joined into one increasing axis: each record follows the previous
/// one by its own first sampling interval.
pub fn joined_times(records: &[&Record]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for r in records {
        let gap = r.times.get(1).map_or(0.0, |t1| t1 - r.times[0]);
        let shift = out.last().map_or(0.0, |&last| last + gap - r.times[0]);
        out.extend(r.times.iter().map(|t| t + shift));
    }
    out
}

/// One prediction of the predictions of every record (each with its part's offset).
pub fn join(predictions: Vec<(Prediction, usize)>) -> Option<Prediction> {
    let mut it = predictions.into_iter();
    let (mut out, offset) = it.next()?;
    out.samples.iter_mut().for_each(|s| *s += offset);
    for (p, offset) in it {
        if p.columns != out.columns {
            return None;
        }
        let start = out.samples.len();
        out.segment_starts
            .extend(p.segment_starts.iter().map(|s| s + start));
        out.samples.extend(p.samples.iter().map(|s| s + offset));
        for (a, b) in out.predicted.iter_mut().zip(p.predicted) {
            a.extend(b);
        }
        for (a, b) in out.residuals.iter_mut().zip(p.residuals) {
            a.extend(b);
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prediction(samples: Vec<usize>, residual: Vec<f64>) -> Prediction {
        Prediction {
            columns: vec!["x.position".to_string()],
            predicted: vec![residual.clone()],
            residuals: vec![residual],
            segment_starts: vec![0, samples.len() / 2],
            samples,
        }
    }

    #[test]
    fn joined_predictions_number_samples_and_segments_across_records() {
        let a = prediction(vec![1, 2, 3, 4], vec![1.0, 2.0, 3.0, 4.0]);
        let b = prediction(vec![0, 1], vec![5.0, 6.0]);
        let j = join(vec![(a, 0), (b, 10)]).unwrap();
        assert_eq!(j.samples, vec![1, 2, 3, 4, 10, 11]);
        assert_eq!(j.segment_starts, vec![0, 2, 4, 5]);
        assert_eq!(j.residuals[0], vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        // The segments are cut where each record's restarts were.
        assert_eq!(
            j.segments(0),
            vec![&[1.0, 2.0][..], &[3.0, 4.0], &[5.0], &[6.0]]
        );
    }

    #[test]
    fn a_rig_differing_in_its_supply_pressure_overrides_only_that() {
        let first = WristParams::default();
        let mut rig = first;
        rig.supply_pressure = 4.0e5;
        assert_eq!(
            overrides(&first, &rig),
            vec![("supply_pressure".to_string(), 4.0e5)]
        );
        assert!(overrides(&first, &first).is_empty());
    }
}
