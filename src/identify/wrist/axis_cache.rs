//! The fit-window predictions of recent parameter sets, per record and per axis.
//!
//! Without `supply_dynamics` the two axes of the wrist are independent: axis x's
//! prediction depends on the shared parameters and x's own, not on y's. A Levenberg-
//! Marquardt Jacobian by forward differences perturbs one parameter at a time, so for each
//! column one axis's prediction is that of the point the differences are taken at. Kept
//! here, it is not simulated again: on a two-axis record a Jacobian costs half the
//! simulation, the same numbers bit for bit (each axis is integrated on its own steps
//! either way, `solver/event/`).

use std::collections::VecDeque;
use std::sync::Mutex;

use super::shooting::Prediction;
use crate::model::WristParams;

/// Entries kept: a Jacobian's point for each fit running at once (one per core, a few
/// starts), with room to spare.
const CAPACITY: usize = 16;

/// One axis's prediction, stored under its record, its axis and the parameters it
/// depends on.
struct Entry {
    part: usize,
    axis: usize,
    key: WristParams,
    prediction: Prediction,
}

/// Recent one-axis predictions (shared by the fits running in parallel).
#[derive(Default)]
pub struct AxisCache {
    entries: Mutex<VecDeque<Entry>>,
}

/// What axis `axis`'s prediction depends on: `params` with the other axis's parameters
/// replaced by this axis's (so that they do not tell two keys apart).
fn key(params: &WristParams, axis: usize) -> WristParams {
    let mut k = *params;
    *k.axis_mut(1 - axis) = *params.axis(axis);
    k
}

impl AxisCache {
    /// The prediction of `axis` on record `part` under `params`, from the cache or from
    /// `compute`.
    pub fn get_or(
        &self,
        part: usize,
        axis: usize,
        params: &WristParams,
        compute: impl FnOnce() -> Option<Prediction>,
    ) -> Option<Prediction> {
        let key = key(params, axis);
        let found = self
            .entries
            .lock()
            .expect("no panic while holding the cache")
            .iter()
            .find(|e| e.part == part && e.axis == axis && e.key == key)
            .map(|e| e.prediction.clone());
        if found.is_some() {
            return found;
        }
        let prediction = compute()?;
        let mut entries = self
            .entries
            .lock()
            .expect("no panic while holding the cache");
        if entries.len() == CAPACITY {
            entries.pop_front();
        }
        entries.push_back(Entry {
            part,
            axis,
            key,
            prediction: prediction.clone(),
        });
        Some(prediction)
    }
}

/// One prediction of the per-axis predictions of a record (same samples and restarts),
/// their columns in axis order.
pub fn merge(per_axis: Vec<Prediction>) -> Option<Prediction> {
    let mut it = per_axis.into_iter();
    let mut out = it.next()?;
    for p in it {
        if p.samples != out.samples || p.segment_starts != out.segment_starts {
            return None;
        }
        out.columns.extend(p.columns);
        out.predicted.extend(p.predicted);
        out.residuals.extend(p.residuals);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::super::shooting::{Observed, Settings};
    use super::*;
    use crate::model::{AxisInput, Inputs};
    use crate::solver::SolverSettings;

    /// One second of the Fig. 7 rig with both axes holding 1 mm and -0.5 mm, sampled at
    /// 3 ms: the sensor positions, and the chamber pressures if `pressures`.
    fn record(pressures: bool) -> crate::io::data::Record {
        let inputs = Inputs {
            axes: [1e-3, -0.5e-3].map(|reference| AxisInput {
                reference,
                load: 0.0,
            }),
        };
        let times: Vec<f64> = (0..=333).map(|k| k as f64 * 3e-3).collect();
        super::super::experiment::simulated_record(
            &WristParams::default(),
            &times,
            &vec![inputs; times.len()],
            &[0, 1],
            pressures,
        )
        .expect("the Fig. 7 rig simulates")
    }

    /// The fact the cache rests on: each axis predicted alone gives the numbers of both
    /// predicted together, and changing the other axis's parameters changes nothing of it.
    #[test]
    fn one_axis_alone_predicts_as_both_together() {
        for pressures in [true, false] {
            let record = record(pressures);
            let mut params = WristParams::default();
            params.x.internal_leakage = 1e-11;
            let s = Settings::default();
            let observed = Observed::new(&record, &params, &s);
            let window = 60..record.times.len();
            let solver = SolverSettings::default();
            let both = observed
                .predict(&record, &params, solver, &s, window.clone(), None)
                .unwrap();
            let alone: Vec<Prediction> = [0, 1]
                .iter()
                .map(|&i| {
                    observed
                        .predict(&record, &params, solver, &s, window.clone(), Some(i))
                        .unwrap()
                })
                .collect();
            assert_eq!(merge(alone.clone()).unwrap(), both, "pressures {pressures}");
            let mut other = params;
            other.y.coulomb_friction *= 1.5;
            let x_again = observed
                .predict(&record, &other, solver, &s, window.clone(), Some(0))
                .unwrap();
            assert_eq!(x_again, alone[0]);
            let y_again = observed
                .predict(&record, &other, solver, &s, window.clone(), Some(1))
                .unwrap();
            assert_ne!(y_again.residuals, alone[1].residuals);
            // The cache hands the stored prediction back for the same axis parameters.
            let cache = AxisCache::default();
            let stored = cache.get_or(0, 0, &params, || Some(alone[0].clone()));
            let hit = cache.get_or(0, 0, &other, || panic!("y's parameters do not matter"));
            assert_eq!(stored, hit);
        }
    }
}
